"""The short human summary ``pipescan plan`` prints: the plan's figures, its coverage and its
causes (every violation is in ``report.json``)."""

from __future__ import annotations

from collections import Counter
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from pipescan.planning.checks import Report
    from pipescan.planning.planner import StreamedPlan

__all__ = ["SUMMARY_CAUSES", "summary"]

#: Causes listed in the summary (all are in report.json, with every violation).
SUMMARY_CAUSES = 6


def _sides_text(streamed: StreamedPlan) -> str:
    """``run side``, or ``run and branch sides`` for a plan over several sides."""
    words = [path.side.value for path in streamed.paths]
    if len(words) == 1:
        return f"{words[0]} side"
    return f"{', '.join(words[:-1])} and {words[-1]} sides"


def _coverage_lines(streamed: StreamedPlan) -> list[str]:
    """The summary's coverage lines: per side the pitch, volume and skew, then combined."""
    cov = streamed.coverage
    if cov is None:
        return []
    checks = streamed.config.checks
    lines = []
    for side in cov.sides:
        worst = side.max_pitch
        pitch = "" if worst is None else (
            f"max pitch {1e3 * worst[0]:.2f} mm (overlap {side.min_overlap:.3f}, at least "
            f"{checks.min_overlap:g}), "
        )  # fmt: skip
        vol, _ = side.volume_min
        skew, _ = side.skew_max
        lines.append(
            f"  coverage  {side.side}: {side.stations} stations, {pitch}volume >= "
            f"{100 * vol:.1f} %, skew <= {skew:.1f} deg (mount {side.mount_deg:g} deg)"
        )
    if len(cov.sides) > 1:
        vol, _ = cov.combined.volume_min
        lines.append(f"  coverage  both sides: volume >= {100 * vol:.1f} % "
                     f"(>= {100 * checks.min_volume_coverage:g} %)")  # fmt: skip
    return lines


def _cause_lines(rep: Report) -> list[str]:
    """The summary's FAIL line and one line per cause (worst first), at most
    :data:`SUMMARY_CAUSES`."""
    n_v, n_c = len(rep.violations), len(rep.causes)
    lines = [f"  result    FAIL: {n_v} violation{'s' * (n_v != 1)} from {n_c} "
             f"cause{'s' * (n_c != 1)}"]  # fmt: skip
    for c in rep.causes[:SUMMARY_CAUSES]:
        lines.append(f"    - {c.kind} ({c.count}x {c.check}): {c.hint}")
    if n_c > SUMMARY_CAUSES:
        lines.append(f"    ... {n_c - SUMMARY_CAUSES} more causes in report.json")
    return lines


def _speed_line(streamed: StreamedPlan) -> str:
    """How the path speed was held: the slowdowns by cause, and the acquisition's cap."""
    cfg = streamed.config
    slow = streamed.report.slowdowns
    by_cause = Counter(f"{s['joint']} {s['quantity']}" if s["joint"] else str(s["quantity"])
                       for s in slow)  # fmt: skip
    causes = ", ".join(f"{n} by {cause}" for cause, n in by_cause.most_common(3))
    factors = [float(s["factor"]) for s in slow]  # type: ignore[arg-type]
    least = f", least factor {min(factors):.3g}" if slow else ""
    cap = cfg.acquisition.speed_cap
    binds = "binding" if any(s["quantity"] == "data_rate" for s in slow) else "not binding"
    return (f"  speed     {cfg.motion.speed:g} m/s; {len(slow)} segment slowdown(s)"
            f"{' (' + causes + least + ')' if slow else ''}; data-rate cap {cap:.4g} m/s "
            f"({binds})")  # fmt: skip


def summary(streamed: StreamedPlan, written: list[Path]) -> str:
    """A short human summary of a plan."""
    rep = streamed.report
    cfg = streamed.config
    counts = Counter(tm.kind.value for tm in streamed.timings)
    parts = ", ".join(f"{n} {kind}" for kind, n in counts.items())
    sp = rep.spacing
    lines = [
        f"pipescan plan: {cfg.weld.weld_type} weld, {cfg.scan.pattern.value} scan on the "
        f"{_sides_text(streamed)} ({cfg.source})",
        f"  segments  {rep.segments} ({parts})",
        f"  duration  {rep.duration_s:.2f} s, {rep.samples} samples at "
        f"T_S = {cfg.motion.sample_time:g} s",
        f"  path      {rep.path_length_m:.4f} m (scan path, without approach and retract)",
        f"  margins   min |d3| = {rep.min_d3_m:.4f} m (>= {cfg.checks.min_d3:g}), "
        f"min |rho| = {rep.min_rho_m:.4f} m (>= {cfg.checks.min_rho:g})",
    ]
    if rep.max_tilt_t_s is not None:
        lines.append(
            f"  tilt      max {rep.max_tilt_deg:.2f} deg at t = {rep.max_tilt_t_s:.2f} s, "
            f"segment {rep.max_tilt_segment} (<= {cfg.checks.tilt_limit_deg:g})"
        )
    if rep.clearance_m is not None:
        at = rep.clearance_at or {}
        bodies = ", ".join(
            f"{k} {v * 1e3:.1f}" + (f" ({at[k]['solid']})" if k in at else "")
            for k, v in rep.clearance_m.items() if v is not None
        )  # fmt: skip
        lines.append(f"  clearance min mm off the part: {bodies} (>= "
                     f"{cfg.checks.min_clearance * 1e3:g})")  # fmt: skip
    if sp.get("e_abs_m") is not None:
        lines.append(
            f"  spacing   d = {sp['d_m']:.6g} m, e_abs = {sp['e_abs_m']:.3g} m "
            f"({sp['e_rel_pct']:.3g} %, {sp['method']})"
        )
    lines.extend(_coverage_lines(streamed))
    lines.append(_speed_line(streamed))
    if rep.ok:
        lines.append("  result    PASS: every check holds")
    else:
        lines.extend(_cause_lines(rep))
    lines.append("  wrote     " + ", ".join(str(p) for p in written))
    return "\n".join(lines)
