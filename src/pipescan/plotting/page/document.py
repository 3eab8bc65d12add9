"""The scan-plan document: what an inspection engineer checks and signs, as an HTML section.

It lists the plan's identity (plan id, config hash, pipescan version), the part, the probe
and wedge, each pass per side (offset, sweep length, index step, probe mount and skew,
speed), the coverage (surface and volume, the minimum and where), the limits and margins
against their thresholds, the causes of a failure, and lines to sign. The page's print
stylesheet prints this section alone, so a browser's *Print* (or *Save as PDF*) gives the
document.
"""

from __future__ import annotations

import html
import math
from collections.abc import Mapping
from typing import TYPE_CHECKING

import numpy as np

from pipescan.plotting.page.tables import format_value, key_value_table, records_table

if TYPE_CHECKING:  # pragma: no cover
    from pipescan.planning.planner import Plan

__all__ = ["pass_rows", "scan_plan_document"]

_MM = 1e3


def _mm(value: object) -> str:
    return f"{float(value) * _MM:.2f} mm" if isinstance(value, int | float) else format_value(value)


def _pct(value: object) -> str:
    return f"{100 * float(value):.1f} %" if isinstance(value, int | float) else "\u2013"


def _table(obj: object) -> str:
    return key_value_table(obj) if isinstance(obj, Mapping) else "<p>&ndash;</p>"


def pass_rows(plan: Plan, report: Mapping[str, object]) -> list[dict[str, str]]:
    """One row per pass (side), in scan order: side, mount, offset, sweep length, index step,
    skew error, speed, stations, index-point band and the pass's scan time."""
    scan: dict[str, object] = dict(report.get("scan") or {})  # type: ignore[call-overload]
    if plan.scan is not None:  # the values as planned, "auto" resolved
        scan.update(offset=plan.scan.offset, sweep_length=plan.scan.sweep_length,
                    spacing=plan.scan.spacing)  # fmt: skip
    motion = report.get("motion") if isinstance(report.get("motion"), Mapping) else {}
    assert isinstance(motion, Mapping)
    traj = plan.trajectory
    passes = np.asarray(traj.passes if traj.passes else [0] * len(traj.kinds))
    kinds = [k.value for k in traj.kinds]
    scan_kind = np.isin(kinds, ["sweep", "index", "path"])
    sides = plan.coverage.sides if plan.coverage is not None else ()
    rows = []
    for i, path in enumerate(plan.paths):
        cov = next((s for s in sides if s.side == path.side.value), None)
        duration = float(np.sum(np.asarray(traj.segment_duration)[(passes == i) & scan_kind]))
        row = {
            "pass": str(i + 1), "side": path.side.value,
            "probe mount [deg]": "\u2013" if cov is None else f"{cov.mount_deg:g}",
            "offset": _mm(scan.get("offset")),
            "sweep length": _mm(scan.get("sweep_length")),
            "index step": _mm(scan.get("spacing")),
            "max skew error": "\u2013" if cov is None else f"{cov.skew_max[0]:.1f} deg",
            "speed": _mm(motion.get("speed")).replace(" mm", " mm/s"),
            "stations": "\u2013" if cov is None else str(cov.stations),
            "index-point band": "\u2013" if cov is None else
            f"{cov.band.min() * _MM:.1f} to {cov.band.max() * _MM:.1f} mm",
            "scan time": f"{duration:.1f} s",
        }  # fmt: skip
        rows.append(row)
    return rows


def _coverage(plan: Plan, report: Mapping[str, object]) -> str:
    cov = plan.coverage
    checks = report.get("checks") if isinstance(report.get("checks"), Mapping) else {}
    assert isinstance(checks, Mapping)
    if cov is None:
        return "<p>No coverage measured.</p>"
    rows = []
    for side in cov.sides:
        pitch = side.max_pitch
        vol, vol_u = side.volume_min
        rows.append({
            "side": side.side,
            "surface: max pitch": "line scan" if pitch is None else
            f"{pitch[0] * _MM:.2f} mm at u = {pitch[1] * _MM:.0f} mm",
            "surface: min overlap": "\u2013" if side.min_overlap is None else
            f"{side.min_overlap:.3f} (at least {format_value(checks.get('min_overlap'))})",
            "volume: min": f"{_pct(vol)} at u = {vol_u * _MM:.0f} mm",
        })  # fmt: skip
    vol, u = cov.combined.volume_min
    both = (
        ""
        if len(cov.sides) == 1
        else (
            f"<p>Both sides together: volume coverage at least <b>{_pct(vol)}</b> (at u = "
            f"{u * _MM:.0f} mm; required {_pct(checks.get('min_volume_coverage'))}).</p>"
        )
    )
    return records_table(rows) + both


def _limits(plan: Plan, report: Mapping[str, object]) -> str:
    checks = report.get("checks") if isinstance(report.get("checks"), Mapping) else {}
    assert isinstance(checks, Mapping)
    lim = plan.manipulator.limits

    def num(key: str) -> float:
        v = report.get(key)
        return float(v) if isinstance(v, int | float) else math.nan

    rows = [
        {"quantity": "min |d3| (type-2 margin)", "value": f"{num('min_d3_m'):.4f} m",
         "limit": f"\u2265 {format_value(checks.get('min_d3'))} m"},
        {"quantity": "min |rho| (type-1 margin)", "value": f"{num('min_rho_m'):.4f} m",
         "limit": f"\u2265 {format_value(checks.get('min_rho'))} m"},
        {"quantity": "max probe tilt", "value": f"{num('max_tilt_deg'):.2f} deg",
         "limit": f"\u2264 {format_value(checks.get('tilt_limit_deg'))} deg"},
    ]  # fmt: skip
    clearance, least = report.get("clearance_m"), checks.get("min_clearance")
    if isinstance(clearance, Mapping) and isinstance(least, int | float):
        for body, value in clearance.items():  # each body of the arm, over every sample
            if isinstance(value, int | float):
                rows.append({"quantity": f"min clearance of {body} off the part",
                             "value": f"{value * _MM:.1f} mm",
                             "limit": f"\u2265 {least * _MM:.3g} mm"})  # fmt: skip
    speeds = report.get("max_abs_dq")
    if isinstance(speeds, list):
        for j, v in enumerate(speeds[:4]):
            unit = "m/s" if j == 2 else "rad/s"
            rows.append({"quantity": f"max joint {j + 1} speed", "value": f"{float(v):.4g} {unit}",
                         "limit": f"\u2264 {float(lim.velocity[j]):.4g} {unit}"})  # fmt: skip
    return records_table(rows)


def scan_plan_document(plan: Plan, report: Mapping[str, object],
                       identity: Mapping[str, str]) -> str:  # fmt: skip
    """The scan-plan document as an HTML ``<section id="scan-plan">``.

    Parameters
    ----------
    plan : Plan
    report : mapping
        The plan's ``report.json`` object (its inputs in the file's words).
    identity : mapping
        ``run_id``, ``version`` and ``config_hash`` (:func:`pipescan.io.identity.plan_identity`).
    """
    weld = report.get("weld") if isinstance(report.get("weld"), Mapping) else {}
    assert isinstance(weld, Mapping)
    causes = report.get("causes") or report.get("violations") or []
    ok = bool(report.get("ok"))
    result = "PASS: every check holds" if ok else "FAIL: see the causes"
    ident = " &middot; ".join(f"{html.escape(k)} <code>{html.escape(v)}</code>"
                              for k, v in (("plan id", identity["run_id"]),
                                           ("config hash", identity["config_hash"]),
                                           ("pipescan", identity["version"])))  # fmt: skip
    cause_html = (records_table(causes) if isinstance(causes, list) and causes
                  else "<p>None: the plan passes every check.</p>")  # fmt: skip
    return f"""<section id="scan-plan" class="document">
<h2>Scan plan</h2>
<p class="ident">{ident}</p>
<p class="result {"pass" if ok else "fail"}">{result}</p>
<h3>Part</h3>
<p>{html.escape(str(weld.get("type", "weld")))} weld; source
<code>{html.escape(str(plan.config.source))}</code></p>
<div class="pair">{_table(weld)}{_table(report.get("part"))}</div>
<h3>Probe and wedge</h3>
{_table(report.get("probe"))}
<h3>Passes</h3>
{records_table(pass_rows(plan, report))}
<h3>Coverage</h3>
{_coverage(plan, report)}
<h3>Limits and margins</h3>
{_limits(plan, report)}
<h3>Causes</h3>
{cause_html}
<table class="sign"><tr><th>Prepared by</th><td></td><th>Date</th><td></td></tr>
<tr><th>Approved (Level III)</th><td></td><th>Date</th><td></td></tr></table>
</section>"""
