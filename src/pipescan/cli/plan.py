"""`pipescan` sub-commands: ``plan`` and ``example-config``.

``pipescan plan [CONFIG] [-o DIR] [--no-plots] [--animate FILE.gif]`` plans the scan of CONFIG
(the built-in default without it) and writes ``DIR/trajectory.csv``, ``DIR/report.json`` and the
pictures, only once the whole plan is computed (bad input writes nothing). Exit 0 if the plan
passes every check, 1 if it violates one (files still written), 2 on bad input.

``pipescan example-config WELD [--pattern simple|meander]`` prints a commented, working config.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
from collections import Counter
from collections.abc import Callable
from pathlib import Path
from typing import Any

__all__ = ["register"]

#: Violations listed in the summary (all are in report.json).
SUMMARY_VIOLATIONS = 5


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``plan`` and ``example-config`` to ``sub``."""
    p = sub.add_parser(
        "plan",
        help="plan a weld scan: trajectory.csv, report.json and pictures",
        description=(
            "Plan the scan of CONFIG (the built-in default -- the paper's branch weld, "
            "meandering scan on the run pipe -- without it). Exit 0: every check passes; "
            "1: the plan violates a check (files still written); 2: bad input (no files)."
        ),
    )
    p.add_argument("config", nargs="?", metavar="CONFIG", help="TOML config file")
    p.add_argument(
        "-o", "--out", default="pipescan-out", metavar="DIR",
        help="output directory, created if missing (default: pipescan-out)",
    )  # fmt: skip
    p.add_argument("--no-plots", action="store_true", help="write no pictures")
    p.add_argument("--animate", metavar="FILE.gif", help="also write an animation of the scan")
    p.set_defaults(func=_plan)

    e = sub.add_parser(
        "example-config",
        help="print a commented, working example config for a weld type",
        description="Print a commented example config (TOML) for WELD.",
    )
    e.add_argument("weld", metavar="WELD", choices=("circumferential", "longitudinal", "elbow",
                                                    "branch"),
                   help="circumferential, longitudinal, elbow or branch")  # fmt: skip
    e.add_argument("--pattern", choices=("simple", "meander"), default="meander")
    e.set_defaults(func=_example)


def _example(args: argparse.Namespace) -> int:
    from pipescan.io.config import example_config

    sys.stdout.write(example_config(args.weld, args.pattern))
    return 0


def _progress_bar() -> tuple[Callable[[int, int], None], Callable[[], None]]:
    """A tqdm bar on stderr that shows only if planning takes more than 1.5 s, on a terminal.

    When stderr is not a terminal (a log, a pipe, a test) the bar is off, so that stderr holds
    nothing but the error line of bad input.
    """
    from tqdm import tqdm

    state: dict[str, Any] = {}

    def update(done: int, total: int) -> None:
        bar = state.get("bar")
        if bar is None:
            bar = state["bar"] = tqdm(
                total=total, desc="planning", unit="segment", delay=1.5, file=sys.stderr,
                leave=False, disable=None,
            )  # fmt: skip
        bar.update(done - bar.n)

    def close() -> None:
        if "bar" in state:
            state["bar"].close()

    return update, close


def _check_output_dir(out: Path) -> None:
    """Refuse an output directory that cannot be made or written, before any planning.

    A write that fails later all the same (a full disk) is still caught where it happens.
    """
    from pipescan.errors import InputError

    existing = next(d for d in (out, *out.parents) if d.exists())
    if not existing.is_dir():
        reason = f"{str(existing)!r} is not a directory"
    elif not os.access(existing, os.W_OK | os.X_OK):
        reason = f"{str(existing)!r} is not writable"
    else:
        return
    raise InputError(f"-o {out}: cannot write the plan there: {reason}")


def _check_animation_path(path: Path, out: Path) -> None:
    """Refuse an ``--animate`` target that cannot be written, before any planning or file.

    Its directory must exist, or be the output directory ``out`` (created with the plan).
    """
    from pipescan.errors import InputError

    if path.suffix.lower() != ".gif":
        raise InputError(f"--animate must name a .gif file, got {str(path)!r}")
    in_out = path.parent.resolve() == out.resolve()
    if not (path.parent.is_dir() or in_out):
        raise InputError(f"--animate {str(path)!r}: directory {str(path.parent)!r} does not exist")
    if path.is_dir():
        raise InputError(f"--animate {str(path)!r}: is a directory")


def _plan(args: argparse.Namespace) -> int:
    from pipescan.errors import InputError
    from pipescan.io.config import load_config
    from pipescan.io.export import write_report_json, write_trajectory_csv
    from pipescan.planning.planner import plan_scan

    config = load_config(args.config)
    out = Path(args.out)
    _check_output_dir(out)
    if args.animate:
        _check_animation_path(Path(args.animate), out)
    update, close = _progress_bar()
    try:
        plan = plan_scan(config, progress=update)
    finally:
        close()

    created = [d for d in (out, *out.parents) if not d.exists()]  # deepest first
    written: list[Path] = []
    where = f"-o {out}"
    try:
        out.mkdir(parents=True, exist_ok=True)
        written.append(write_trajectory_csv(plan.trajectory, out / "trajectory.csv"))
        written.append(write_report_json(plan.report, out / "report.json"))
        if not args.no_plots:
            from pipescan.plotting.plan import write_plan_figures

            written.extend(write_plan_figures(plan, out))
        if args.animate:
            from pipescan.plotting.animation import write_animation

            where = f"--animate {args.animate}"
            written.append(write_animation(plan, Path(args.animate)))
    except OSError as exc:
        _remove(written, created)  # bad input leaves no files, not half a plan
        raise InputError(f"{where}: cannot write the plan there: {exc.strerror or exc}") from None
    print(_summary(plan, written))
    return 0 if plan.report.ok else 1


def _remove(files: list[Path], dirs: list[Path]) -> None:
    """Remove the files this run wrote and the directories it created (deepest first)."""
    for path in files:
        with contextlib.suppress(OSError):
            path.unlink()
    for d in dirs:
        with contextlib.suppress(OSError):
            d.rmdir()  # only if empty: never anything this run did not write


def _summary(plan: Any, written: list[Path]) -> str:
    """A short human summary of a plan."""
    rep = plan.report
    tr = plan.trajectory
    cfg = plan.config
    counts = Counter(k.value for k in tr.kinds)
    parts = ", ".join(f"{n} {kind}" for kind, n in counts.items())
    sp = rep.spacing
    lines = [
        f"pipescan plan: {cfg.weld.weld_type} weld, {cfg.scan.pattern.value} scan on the "
        f"{cfg.side.value} side ({cfg.source})",
        f"  segments  {rep.segments} ({parts})",
        f"  duration  {rep.duration_s:.2f} s, {rep.samples} samples at T_S = {tr.sample_time:g} s",
        f"  path      {rep.path_length_m:.4f} m (scan path, without approach and retract)",
        f"  margins   min |d3| = {rep.min_d3_m:.4f} m (>= {cfg.checks.min_d3:g}), "
        f"min |rho| = {rep.min_rho_m:.4f} m (>= {cfg.checks.min_rho:g})",
    ]
    if rep.max_tilt_t_s is not None:
        lines.append(
            f"  tilt      max {rep.max_tilt_deg:.2f} deg at t = {rep.max_tilt_t_s:.2f} s, "
            f"segment {rep.max_tilt_segment} (<= {cfg.checks.tilt_limit_deg:g})"
        )
    if rep.min_transit_clearance_m is not None:
        lines.append(
            f"  clearance min {rep.min_transit_clearance_m:.4f} m off the pipes during the "
            "approach and retract moves (>= 0)"
        )
    if sp.get("e_abs_m") is not None:
        lines.append(
            f"  spacing   d = {sp['d_m']:.6g} m, e_abs = {sp['e_abs_m']:.3g} m "
            f"({sp['e_rel_pct']:.3g} %, {sp['method']})"
        )
    if rep.ok:
        lines.append("  result    PASS: every check holds")
    else:
        lines.append(f"  result    FAIL: {len(rep.violations)} violation(s)")
        for v in rep.violations[:SUMMARY_VIOLATIONS]:
            lines.append(f"    - {v.message}")
        if len(rep.violations) > SUMMARY_VIOLATIONS:
            lines.append(f"    ... {len(rep.violations) - SUMMARY_VIOLATIONS} more in report.json")
    lines.append("  wrote     " + ", ".join(str(p) for p in written))
    return "\n".join(lines)
