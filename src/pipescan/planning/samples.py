"""A block of trajectory samples: what flows from the trajectory to the checks and the writers.

A plan's samples lie on one global grid ``t = k T_S``. They are produced, checked and written
block by block, so that memory does not grow with the plan; a block holds the samples of whole
segments (or a slice of a :class:`~pipescan.planning.trajectory.Trajectory`).
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np
from numpy.typing import NDArray

from pipescan.planning.segments import SegmentKind

__all__ = ["KIND_CODES", "SAMPLE_FIELDS", "SampleBlock"]

FloatArray = NDArray[np.float64]

#: The integer code of each segment kind in :attr:`SampleBlock.kind` (its position here).
KIND_CODES: tuple[SegmentKind, ...] = tuple(SegmentKind)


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
    s : ndarray, shape (n,) [m]
        Distance the transducer point has travelled within the segment.
    x, dx, ddx : ndarray, shape (n, 4) [m, m, m, rad] and rates
        Task trajectory ``X, Y, Z, phi`` (``phi`` unwrapped) and its derivatives.
    q, dq, ddq : ndarray, shape (n, 4) [rad, rad, m, rad] and rates
        Joint trajectory (revolute joints unwrapped).
    u, v : ndarray, shape (n,) [m]
        Weld coordinates of scan samples; NaN for approach and retract samples.
    tilt : ndarray, shape (n,) [rad]
        Angle between the transducer axis and the inward surface normal (NaN during the
        joint-space moves).
    """

    start: int
    t: FloatArray
    segment: NDArray[np.int64]
    kind: NDArray[np.int64]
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

    def kind_words(self) -> list[str]:
        """The CSV word of each sample's kind (``approach``, ``sweep``...)."""
        words = [k.value for k in KIND_CODES]
        return [words[c] for c in self.kind.tolist()]


#: The per-sample array fields of a block, in order.
SAMPLE_FIELDS: tuple[str, ...] = tuple(f.name for f in fields(SampleBlock) if f.name != "start")
