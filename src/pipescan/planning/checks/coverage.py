"""The coverage checks: ``overlap``, ``volume_coverage`` and ``skew`` (whole-plan checks).

They read the plan's :class:`~pipescan.planning.coverage.result.Coverage` (measured on the path's
geometry, ``docs/coverage.md``), not the samples, so they are made once, when the report is. Each
gives at most one violation per side (the combined coverage for ``volume_coverage``), at the
worst station, naming the side, the station's ``u`` and how many stations fail.
"""

from __future__ import annotations

import numpy as np

from pipescan.planning.checks.report import Violation
from pipescan.planning.checks_spec import ChecksSpec
from pipescan.planning.coverage.result import Coverage, SideCoverage

__all__ = ["COVERAGE_TOL", "coverage_violations"]

#: A coverage limit is met when the value is at least the limit less this.
COVERAGE_TOL = 1e-6


def _overlap(side: SideCoverage, limit: float) -> Violation | None:
    if side.pitch.size == 0:
        return None
    overlap = 1.0 - side.pitch.max(axis=1) / side.footprint  # per adjacent pair
    bad = overlap < limit - COVERAGE_TOL
    if not bad.any():
        return None
    k = int(np.argmin(overlap))
    value, u = float(overlap[k]), float(side.u[k])
    strip = "" if value >= 0 else f", a {-value * side.footprint * 1e3:.3g} mm unexamined strip"
    return Violation(
        check="overlap", segment=None, t=None, value=value, limit=limit, side=side.side,
        station=k, u_m=u,
        message=(
            f"overlap: side {side.side}, sweeps {k} and {k + 1} (u = {u:.4g} m): overlap "
            f"{value:.3g} < {limit:.3g} (pitch {side.pitch[k].max() * 1e3:.4g} mm, footprint "
            f"{side.footprint * 1e3:.4g} mm{strip}); {int(bad.sum())} of {bad.size} pairs fail: "
            "a smaller ScanSpec.spacing, or ScanSpec.spacing = \"auto\""
        ),
    )  # fmt: skip


def _volume(coverage: Coverage, limit: float) -> Violation | None:
    vol = coverage.combined.volume
    bad = vol < limit - COVERAGE_TOL
    if not bad.any():
        return None
    k = int(np.argmin(vol))
    value, u = float(vol[k]), float(coverage.combined.u[k])
    names = " + ".join(s.side for s in coverage.sides)
    where = f"side {names}" if len(coverage.sides) == 1 else f"sides {names} combined"
    return Violation(
        check="volume_coverage", segment=None, t=None, value=value, limit=limit,
        side=names, station=k, u_m=u,
        message=(
            f"volume_coverage: {where}, station {k} (u = {u:.4g} m): the beam covers "
            f"{100 * value:.4g} % of the weld + HAZ cross-section < {100 * limit:.4g} %; "
            f"{int(bad.sum())} of {bad.size} stations fail: a longer ScanSpec.sweep_length, "
            "another ScanSpec.offset or ProbeSpec.angles_deg, or ScanSpec.sweep_length = "
            "\"auto\""
        ),
    )  # fmt: skip


def _skew(side: SideCoverage, limit: float) -> Violation | None:
    bad = side.skew_deg > limit + 1e-9
    if not bad.any():
        return None
    value, u = side.skew_max
    k = int(np.argmax(side.skew_deg))
    return Violation(
        check="skew", segment=None, t=None, value=value, limit=limit, side=side.side,
        station=k, u_m=u,
        message=(
            f"skew: side {side.side}, station {k} (u = {u:.4g} m): the beam heads {value:.3g} "
            f"deg off the direction across the weld (probe mounted at {side.mount_deg:g} deg) "
            f"> {limit:.3g} deg; {int(bad.sum())} of {bad.size} stations: ProbeSpec.skew_deg = "
            "\"auto\", or another mount"
        ),
    )  # fmt: skip


def coverage_violations(coverage: Coverage, checks: ChecksSpec) -> list[Violation]:
    """The violations of the coverage limits: per side ``overlap`` and ``skew``, and the
    combined ``volume_coverage``."""
    out = [_overlap(s, checks.min_overlap) for s in coverage.sides]
    out.append(_volume(coverage, checks.min_volume_coverage))
    out += [_skew(s, checks.max_skew_error_deg) for s in coverage.sides]
    return [v for v in out if v is not None]
