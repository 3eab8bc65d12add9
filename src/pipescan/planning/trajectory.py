"""The timed trajectory of a scan: task and joint samples on one global time grid.

:func:`build_trajectory` samples the passes of a plan (a scan path per side), each with its
approach and retract and the pause before it (the timeline of :mod:`pipescan.planning.timeline`,
sampled by :mod:`pipescan.planning.sampling`) and collects the blocks into one in-memory
:class:`Trajectory`. Streaming consumers iterate a
:class:`~pipescan.planning.sampling.TrajectoryStream` instead and never hold the whole plan.

All samples lie on the grid ``t = k T_S``; a sample belongs to the segment running at its time;
the last sample is at or just after the end, at rest at ``home``.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from pipescan.errors import InputError
from pipescan.kinematics.manipulator import Manipulator
from pipescan.planning.motion_spec import MotionSpec
from pipescan.planning.orientation import orientation_from_normal, tilt_angle
from pipescan.planning.passes import PassSpec
from pipescan.planning.samples import (
    KIND_CODES,
    MotionKind,
    SampleBlock,
    SegmentTiming,
    concatenate_blocks,
)
from pipescan.planning.sampling import TrajectoryStream
from pipescan.planning.segments import SegmentKind

__all__ = [
    "KIND_CODES",
    "Trajectory",
    "build_trajectory",
    "collect_trajectory",
    "orientation_from_normal",
    "tilt_angle",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Trajectory(SampleBlock):
    """A whole sampled scan trajectory: one :class:`SampleBlock` of every sample, from 0.

    The per-sample arrays are those of :class:`SampleBlock` (``t, segment, kind, side, s, x,
    dx, ddx, q, dq, ddq, u, v, tilt``, read-only; ``start`` is 0); the trajectory adds what is
    known of each segment.

    Attributes
    ----------
    kinds : tuple of SegmentKind
        Kind of each segment (the code of sample ``k`` is the index of
        ``kinds[segment[k]]`` in :data:`KIND_CODES`).
    segment_start, segment_duration : ndarray, shape (m,) [s]
        Start time and duration of each segment.
    segment_length : ndarray, shape (m,) [m]
        Path length of each Cartesian segment (NaN for a joint-space move, which has none).
    sample_time : float
        ``T_S`` [s].
    motions : tuple of MotionKind
        How each segment moves: along a curve, or a joint-space move (when not given: a
        joint-space move where the segment has no length).
    passes : tuple of int
        The pass of each segment, from 0 (when not given: every segment in pass 0).
    """

    kinds: tuple[SegmentKind, ...]
    segment_start: FloatArray
    segment_duration: FloatArray
    segment_length: FloatArray
    sample_time: float
    motions: tuple[MotionKind, ...] = ()
    passes: tuple[int, ...] = ()

    def __post_init__(self) -> None:
        for name in ("motions", "passes"):
            given = getattr(self, name)
            if given and len(given) != len(self.kinds):
                raise InputError(
                    f"Trajectory.{name}: {len(given)} given for {len(self.kinds)} segments"
                )
        if not self.passes:
            object.__setattr__(self, "passes", (0,) * len(self.kinds))
        if not self.motions:
            motions = tuple(MotionKind.JOINT_SPACE if np.isnan(n) else MotionKind.CARTESIAN
                            for n in np.asarray(self.segment_length, dtype=float))  # fmt: skip
            object.__setattr__(self, "motions", motions)
        super().__post_init__()  # every array read-only

    @property
    def duration(self) -> float:
        """Total duration of the motion, sum of the segment durations [s]."""
        return float(self.segment_start[-1] + self.segment_duration[-1])

    @property
    def segments(self) -> int:
        """Number of segments."""
        return len(self.kinds)

    def segment_kind(self, i: int) -> SegmentKind:
        """Kind of segment ``i``."""
        return self.kinds[i]

    def timings(self) -> tuple[SegmentTiming, ...]:
        """The :class:`SegmentTiming` of every segment."""
        return tuple(
            SegmentTiming(k, m, float(a), float(d), None if np.isnan(n) else float(n), p)
            for k, m, a, d, n, p in zip(self.kinds, self.motions, self.segment_start,
                                        self.segment_duration, self.segment_length, self.passes,
                                        strict=True)
        )  # fmt: skip

    def blocks(self, rows: int = 65536) -> Iterator[SampleBlock]:
        """The samples as consecutive blocks of at most ``rows`` samples (views, no copies)."""
        for a in range(0, len(self), rows):
            yield self.rows(a, a + rows)


def collect_trajectory(
    blocks: Iterable[SampleBlock], timings: Sequence[SegmentTiming], sample_time: float
) -> Trajectory:
    """One in-memory :class:`Trajectory` from a plan's blocks and its segment timings.

    ``timings`` is read after ``blocks`` is exhausted (a stream completes it as it goes).
    """
    arrays = concatenate_blocks(blocks)
    return Trajectory(
        0,
        **arrays,  # type: ignore[arg-type]
        kinds=tuple(tm.kind for tm in timings),
        segment_start=np.array([tm.start for tm in timings]),
        segment_duration=np.array([tm.duration for tm in timings]),
        segment_length=np.array([np.nan if tm.length is None else tm.length for tm in timings]),
        sample_time=sample_time,
        motions=tuple(tm.motion for tm in timings),
        passes=tuple(tm.pass_index for tm in timings),
    )


def build_trajectory(
    manipulator: Manipulator,
    passes: Sequence[PassSpec],
    motion: MotionSpec,
    *,
    progress: Callable[[int, int], None] | None = None,
) -> Trajectory:
    """Time the passes of a plan and sample them, with approach, retract and pauses.

    Parameters
    ----------
    manipulator : Manipulator
        Kinematics and joint limits (the joint-space moves use the joint limits).
    passes : sequence of PassSpec
        The passes in time order, each a scan path on one side and the pause before it
        (:func:`pipescan.planning.passes.plan_passes`; one pass: ``(PassSpec(path),)``).
    motion : MotionSpec
        Path limits, sample time, home configuration and stand-off distance.
    progress : callable (done, total), optional
        Called after each segment is sampled.

    Returns
    -------
    Trajectory

    Raises
    ------
    InputError
        No passes, or a pause before the first.
    UnreachableError, SingularityError
        A path or stand-off pose the manipulator cannot reach regularly.
    ParameterError
        ``MotionSpec.sample_time`` so long that a segment gets no sample.
    """
    stream = TrajectoryStream(manipulator, passes, motion, progress=progress)
    return collect_trajectory(stream, stream.timings, motion.sample_time)
