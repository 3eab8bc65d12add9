"""The inspection model: the part and the probe, and the coverage a scan gives
(``docs/coverage.md``)."""

from pipescan.planning.coverage.auto import (
    CAP_CLEARANCE,
    auto_offset,
    auto_sweep_length,
    longest_useful_sweep,
)
from pipescan.planning.coverage.part import AUTO, MOUNTS_DEG, PartSpec, ProbeSpec
from pipescan.planning.coverage.pitch import pitch, track_positions
from pipescan.planning.coverage.result import CombinedCoverage, Coverage, SideCoverage
from pipescan.planning.coverage.skew import beam_heading, best_mount, skew_error_deg
from pipescan.planning.coverage.volume import (
    covered_intervals,
    roi_half_width,
    union_length,
    volume_coverage,
)

__all__ = [
    "AUTO",
    "MOUNTS_DEG",
    "PartSpec",
    "ProbeSpec",
    "roi_half_width",
    "covered_intervals",
    "union_length",
    "volume_coverage",
    "CAP_CLEARANCE",
    "auto_offset",
    "auto_sweep_length",
    "longest_useful_sweep",
    "pitch",
    "track_positions",
    "beam_heading",
    "skew_error_deg",
    "best_mount",
    "SideCoverage",
    "CombinedCoverage",
    "Coverage",
]
