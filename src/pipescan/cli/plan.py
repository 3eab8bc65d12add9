"""`pipescan` sub-commands: ``plan`` and ``example-config``.

``pipescan plan [CONFIG] [-o DIR] [--no-plots] [--binary] [--animate FILE.gif]`` plans the scan of
CONFIG (the built-in default without it) and writes ``DIR/trajectory.csv`` (and
``DIR/trajectory.h5``) block by block while planning, then ``DIR/report.json`` and the pictures.
Every file goes into a staging directory beside ``DIR`` that replaces ``DIR`` whole at the end,
so ``DIR`` never mixes two runs; bad input leaves nothing. Exit 0 if the plan passes every
check, 1 if it violates one (files still written), 2 on bad input.

``pipescan example-config WELD [--pattern simple|meander]`` prints a commented, working config.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import os
import shutil
import sys
from collections import Counter
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from pipescan.planning.plan_config import PlanConfig
    from pipescan.planning.planner import SampleBudget, StreamedPlan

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
    p.add_argument("--binary", action="store_true",
                   help="also write trajectory.h5, the trajectory's columns in HDF5")  # fmt: skip
    p.set_defaults(func=_plan)

    e = sub.add_parser(
        "example-config",
        help="print a commented, working example config for a weld type",
        description="Print a commented example config (TOML) for WELD.",
    )
    # the weld types come from the registry when the command runs (the parser stays light);
    # an unknown word is refused there with the list of the registered ones
    e.add_argument("weld", metavar="WELD",
                   help="a weld type: circumferential, longitudinal, elbow, branch, or another "
                        "registered one")  # fmt: skip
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

    bars: list[tqdm[None]] = []  # made at the first update, when the total is known

    def update(done: int, total: int) -> None:
        if not bars:
            bars.append(tqdm(
                total=total, desc="planning", unit="segment", delay=1.5, file=sys.stderr,
                leave=False, disable=None,
            ))  # fmt: skip
        bars[0].total = total  # the retract's moves are counted once they are timed
        bars[0].update(done - bars[0].n)

    def close() -> None:
        for bar in bars:
            bar.close()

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


#: Files a plan directory may hold (besides pictures, ``*.png``, and an animation, ``*.gif``).
_PLAN_FILES = frozenset({"trajectory.csv", "report.json", "trajectory.h5", "plan.html"})


def _is_plan_report(path: Path) -> bool:
    """Whether ``path`` is a plan's ``report.json`` (its ``schema`` is pipescan's)."""
    import json

    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError):
        return False
    return isinstance(data, dict) and str(data.get("schema", "")).startswith("pipescan.report/")


def _check_replaceable(out: Path) -> None:
    """Refuse an existing output directory that is not empty and not a plan's directory.

    The plan directory is replaced as a whole, so only an empty directory or one that holds a
    plan -- a pipescan ``report.json`` and nothing but a plan's files -- may be replaced; a
    directory of other files (``-o .``, a folder of pictures) must not be taken for one.
    """
    from pipescan.errors import InputError

    if not out.is_dir():
        return
    entries = sorted(out.iterdir())
    if not entries:
        return
    hint = "the plan directory is replaced whole: give a new directory, an empty one or a plan's"
    for entry in entries:
        plan_file = entry.name in _PLAN_FILES or entry.suffix.lower() in (".png", ".gif")
        if not (plan_file and entry.is_file()):
            raise InputError(f"-o {out}: holds {entry.name!r}, which is not a file of a plan; "
                             + hint)  # fmt: skip
    if not _is_plan_report(out / "report.json"):
        raise InputError(f"-o {out}: is not empty and holds no plan (no pipescan report.json); "
                         + hint)  # fmt: skip


def _plan(args: argparse.Namespace) -> int:
    from pipescan.errors import InputError, ParameterError, SingularityError, UnreachableError
    from pipescan.io import export
    from pipescan.io.config import as_config_error, load_config

    config = load_config(args.config)
    out = Path(args.out)
    _check_output_dir(out)
    _check_replaceable(out)
    gif = Path(args.animate) if args.animate else None
    if gif is not None:
        _check_animation_path(gif, out)
    update, close = _progress_bar()
    where = [f"-o {out}"]
    written: list[Path] = []
    try:
        with export.staged_directory(out) as stage:
            streamed = _write_plan(args, config, stage, out, gif, update, written, where)
    except (ParameterError, UnreachableError, SingularityError) as exc:
        raise as_config_error(exc) from None
    except OSError as exc:
        if gif is not None and gif in written and gif.parent.resolve() != out.resolve():
            with contextlib.suppress(OSError):
                gif.unlink()  # the plan did not land: no animation of it either
        reason = exc.strerror or exc
        raise InputError(f"{where[-1]}: cannot write the plan there: {reason}") from None
    finally:
        close()
    print(_summary(streamed, written))
    return 0 if streamed.report.ok else 1


#: Fewest bytes a sample takes in the files (a CSV row of 30 numbers, an HDF5 row of 30).
_CSV_ROW_BYTES, _H5_ROW_BYTES = 300, 233


#: The share of the output file system's free space a plan's files may take.
_DISK_SHARE = 0.5


def _disk_budget(stage: Path, *, binary: bool) -> SampleBudget:
    """The samples whose files fit in half the free space of the output's file system.

    Half, so that a plan never fills a disk (a length given in millimetres would otherwise
    run until it does).
    """
    from pipescan.planning.planner import SampleBudget

    free = shutil.disk_usage(stage).free
    row = _CSV_ROW_BYTES + (_H5_ROW_BYTES if binary else 0)
    reason = f"whose files fit in half the {free / 1e9:.3g} GB free there ({row} bytes a sample)"
    return SampleBudget(int(_DISK_SHARE * free // row), reason)


def _write_plan(
    args: argparse.Namespace,
    config: PlanConfig,
    stage: Path,
    out: Path,
    gif: Path | None,
    progress: Callable[[int, int], None],
    written: list[Path],
    where: list[str],
) -> StreamedPlan:
    """Plan into the staging directory: CSV (and HDF5) while planning, then report and pictures.

    ``written`` gets the final paths of the files (in ``out``), ``where`` the option whose
    target is being written (for the error line).
    """
    from pipescan.io import export
    from pipescan.planning import planner
    from pipescan.planning.decimate import DecimatingSink
    from pipescan.planning.samples import BlockSink

    pictures = not args.no_plots
    keep = DecimatingSink() if (pictures or gif is not None) else None
    from pipescan.io.background import BackgroundSink

    with contextlib.ExitStack() as files:
        csv_file = files.enter_context(open(stage / "trajectory.csv", "wb"))
        writers: list[BlockSink] = [export.CsvWriter(csv_file)]
        if args.binary:
            from pipescan.io.trajectory_h5 import H5Writer

            writers.append(files.enter_context(H5Writer(stage / "trajectory.h5",
                                                        config.motion.sample_time)))  # fmt: skip
        # the files are written on background threads while the next blocks are computed
        sinks: list[BlockSink] = [files.enter_context(BackgroundSink(w)) for w in writers]
        if keep is not None:
            sinks.append(keep)
        budget = _disk_budget(stage, binary=args.binary)
        streamed = planner.stream_plan(config, sinks, progress=progress, budget=budget)
    from pipescan.io.config.report_keys import report_for_file

    assert streamed.scan is not None  # the planner always resolves the scan
    streamed = dataclasses.replace(streamed, report=report_for_file(streamed.report,
                                                                    streamed.scan))  # fmt: skip
    written.append(out / "trajectory.csv")
    if args.binary:
        written.append(out / "trajectory.h5")
    export.write_report_json(streamed.report, stage / "report.json")
    written.append(out / "report.json")
    if keep is None:
        return streamed
    plan = streamed.with_trajectory(keep.trajectory(streamed.timings, config.motion.sample_time))
    if pictures:
        from pipescan.plotting.plan import write_plan_figures

        written.extend(out / p.name for p in write_plan_figures(plan, stage))
    if gif is not None:
        from pipescan.plotting.animation import write_animation

        where.append(f"--animate {gif}")
        inside = gif.parent.resolve() == out.resolve()
        write_animation(plan, stage / gif.name if inside else gif)
        written.append(gif)
    return streamed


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


def _summary(streamed: StreamedPlan, written: list[Path]) -> str:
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
        bodies = ", ".join(f"{k} {v * 1e3:.1f}" for k, v in rep.clearance_m.items()
                           if v is not None)  # fmt: skip
        lines.append(f"  clearance min mm off the part: {bodies} (>= "
                     f"{cfg.checks.min_clearance * 1e3:g})")  # fmt: skip
    if sp.get("e_abs_m") is not None:
        lines.append(
            f"  spacing   d = {sp['d_m']:.6g} m, e_abs = {sp['e_abs_m']:.3g} m "
            f"({sp['e_rel_pct']:.3g} %, {sp['method']})"
        )
    lines.extend(_coverage_lines(streamed))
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
