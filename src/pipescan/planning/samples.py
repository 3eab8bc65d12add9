"""A block of trajectory samples: what flows from the trajectory to the checks and the writers.

A plan's samples lie on one global grid ``t = k T_S``. They are produced, checked and written
block by block, so that memory does not grow with the plan; a block holds the samples of whole
segments (or a slice of a :class:`~pipescan.planning.trajectory.Trajectory`).
"""

from __future__ import annotations

import enum
from collections.abc import Iterable
from dataclasses import dataclass, fields
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from pipescan.geometry.welds import Side
from pipescan.planning.segments import SegmentKind

__all__ = [
    "KIND_CODES",
    "SIDE_CODES",
    "SAMPLE_FIELDS",
    "BlockSink",
    "MotionKind",
    "SampleBlock",
    "SegmentTiming",
    "concatenate_blocks",
]

FloatArray = NDArray[np.float64]

#: The integer code of each segment kind in :attr:`SampleBlock.kind` (its position here).
KIND_CODES: tuple[SegmentKind, ...] = tuple(SegmentKind)

#: The integer code of each side in :attr:`SampleBlock.side` (its position here): one code for
#: every weld type, so that a sample's side reads without knowing the weld.
SIDE_CODES: tuple[Side, ...] = tuple(Side)


class MotionKind(enum.Enum):
    """How a segment moves the manipulator."""

    #: Along a curve in task space (scan segments, touch-down, lift-off), timed by its arc length.
    CARTESIAN = "cartesian"
    #: A joint-space move between two configurations (the approach and retract transits).
    JOINT_SPACE = "joint_space"


@dataclass(frozen=True)
class SegmentTiming:
    """One segment of a plan's timeline.

    Attributes
    ----------
    kind : SegmentKind
        What the segment is in the CSV's ``kind`` column.
    motion : MotionKind
        Along a curve or a joint-space move.
    start, duration : float [s]
        Start time on the plan's clock and duration.
    length : float or None [m]
        Path length of a Cartesian segment; None for a joint-space move.
    pass_index : int
        The pass the segment belongs to, from 0 (a pass is the scan of one side, with its
        approach, retract and the pause before it).
    """

    kind: SegmentKind
    motion: MotionKind
    start: float
    duration: float
    length: float | None
    pass_index: int = 0


@dataclass(frozen=True)
class SampleBlock:
    """Consecutive samples of a plan (all arrays read-only, first axis the sample).

    Attributes
    ----------
    start : int
        Index of the block's first sample in the whole plan.
    t : ndarray, shape (n,) [s]
        ``k T_S``, strictly increasing.
    segment : ndarray of int, shape (n,)
        Segment index of each sample, from 0 in time order.
    kind : ndarray of int, shape (n,)
        Kind code of each sample: the index of its :class:`SegmentKind` in :data:`KIND_CODES`.
    side : ndarray of int, shape (n,)
        Side code of each sample: the index of the side of the weld it serves in
        :data:`SIDE_CODES` (approach, retract and pause samples take the side of their pass).
    s : ndarray, shape (n,) [m]
        Distance the transducer point has travelled within the segment.
    x, dx, ddx : ndarray, shape (n, 4) [m, m, m, rad] and rates
        Task trajectory ``X, Y, Z, phi`` (``phi`` unwrapped) and its derivatives.
    q, dq, ddq : ndarray, shape (n, 4) [rad, rad, m, rad] and rates
        Joint trajectory (revolute joints unwrapped).
    u, v : ndarray, shape (n,) [m]
        Weld coordinates of scan samples; NaN for approach, retract and pause samples.
    tilt : ndarray, shape (n,) [rad]
        Angle between the transducer axis and the inward surface normal (NaN during the
        joint-space moves).
    """

    start: int
    t: FloatArray
    segment: NDArray[np.int64]
    kind: NDArray[np.int64]
    side: NDArray[np.int64]
    s: FloatArray
    x: FloatArray
    dx: FloatArray
    ddx: FloatArray
    q: FloatArray
    dq: FloatArray
    ddq: FloatArray
    u: FloatArray
    v: FloatArray
    tilt: FloatArray

    def __post_init__(self) -> None:
        for f in fields(self):
            arr = getattr(self, f.name)
            if isinstance(arr, np.ndarray) and arr.flags.writeable:
                arr = arr.view()
                arr.setflags(write=False)
                object.__setattr__(self, f.name, arr)

    def __len__(self) -> int:
        return int(self.t.shape[0])

    def rows(self, start: int, stop: int) -> SampleBlock:
        """The samples ``start:stop`` of this block, as a block of their own (views)."""
        sl = slice(start, stop)
        return SampleBlock(
            self.start + start, **{name: getattr(self, name)[sl] for name in SAMPLE_FIELDS}
        )

    def kind_words(self) -> list[str]:
        """The CSV word of each sample's kind (``approach``, ``sweep``...)."""
        words = [k.value for k in KIND_CODES]
        return [words[c] for c in self.kind.tolist()]

    def side_words(self) -> list[str]:
        """The CSV word of each sample's side (``run``, ``branch``...)."""
        words = [side.value for side in SIDE_CODES]
        return [words[c] for c in self.side.tolist()]


#: The per-sample array fields of a block, in order.
SAMPLE_FIELDS: tuple[str, ...] = tuple(f.name for f in fields(SampleBlock) if f.name != "start")


class BlockSink(Protocol):
    """Anything that consumes a plan's samples block by block, in time order (a file writer)."""

    def write(self, block: SampleBlock) -> None:
        """Take the next block (its arrays are read-only and may be dropped after the call)."""
        ...


def concatenate_blocks(blocks: Iterable[SampleBlock]) -> dict[str, NDArray[np.generic]]:
    """The per-sample fields of consecutive blocks, joined: ``{field: array}``.

    Raises
    ------
    ValueError
        If there are no blocks.
    """
    parts: dict[str, list[NDArray[np.generic]]] = {name: [] for name in SAMPLE_FIELDS}
    for block in blocks:
        for name in SAMPLE_FIELDS:
            parts[name].append(getattr(block, name))
    if not parts["t"]:
        raise ValueError("no blocks to concatenate")
    return {name: np.concatenate(arrays) for name, arrays in parts.items()}
