"""The report's ``coverage`` object (``docs/outputs.md``)."""

from __future__ import annotations

from pipescan.planning.checks.report import Jsonable
from pipescan.planning.coverage.result import Coverage, SideCoverage

__all__ = ["coverage_summary"]

Summary = dict[str, Jsonable]


def _side(side: SideCoverage) -> Summary:
    worst = side.max_pitch
    vol, vol_u = side.volume_min
    skew, _ = side.skew_max
    return {
        "stations": side.stations,
        "mount_deg": side.mount_deg,
        "band_m": [float(side.band[:, 0].min()), float(side.band[:, 1].max())],
        "max_pitch_m": None if worst is None else worst[0],
        "max_pitch_u_m": None if worst is None else worst[1],
        "min_overlap": side.min_overlap,
        "volume_min": vol,
        "volume_min_u_m": vol_u,
        "skew_max_deg": skew,
    }


def coverage_summary(coverage: Coverage) -> Summary:
    """``{sides: {<side>: {stations, mount_deg, band_m, max_pitch_m, max_pitch_u_m,
    min_overlap, volume_min, volume_min_u_m, skew_max_deg}}, combined: {volume_min,
    volume_min_u_m}}``."""
    vol, u = coverage.combined.volume_min
    return {
        "sides": {s.side: _side(s) for s in coverage.sides},
        "combined": {"volume_min": vol, "volume_min_u_m": u},
    }
