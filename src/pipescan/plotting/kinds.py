"""The colours of the segment kinds, and which samples of a trajectory belong to the scan."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from pipescan.planning.segments import SegmentKind

if TYPE_CHECKING:  # pragma: no cover
    from pipescan.planning.trajectory import Trajectory

__all__ = ["KIND_COLOURS", "SCAN_KINDS", "scan_mask", "segment_runs"]

#: Colour of each segment kind in every picture.
KIND_COLOURS: dict[SegmentKind, str] = {
    SegmentKind.APPROACH: "#7f7f7f",
    SegmentKind.SWEEP: "#1f77b4",
    SegmentKind.INDEX: "#ff7f0e",
    SegmentKind.PATH: "#2ca02c",
    SegmentKind.RETRACT: "#9467bd",
    SegmentKind.PAUSE: "#bcbd22",
}
#: The kinds of the scan itself (not the moves from and to home).
SCAN_KINDS: tuple[SegmentKind, ...] = (SegmentKind.SWEEP, SegmentKind.INDEX, SegmentKind.PATH)


def scan_mask(traj: Trajectory) -> NDArray[np.bool_]:
    """Whether each sample, shape (n,), lies on a scan segment (sweep, index or path)."""
    scan_segments = np.array([k in SCAN_KINDS for k in traj.kinds], dtype=bool)
    return scan_segments[np.asarray(traj.segment, dtype=np.intp)]


def segment_runs(traj: Trajectory) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """First sample and one past the last sample of each segment's run, shapes (m,) each."""
    seg = np.asarray(traj.segment)
    bounds = np.flatnonzero(np.diff(seg)) + 1
    starts = np.concatenate([[0], bounds]).astype(np.intp)
    ends = np.concatenate([bounds, [seg.size]]).astype(np.intp)
    return starts, ends
