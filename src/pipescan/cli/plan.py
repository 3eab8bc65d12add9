"""`pipescan` sub-commands: ``plan`` and ``example-config``.

``pipescan plan [CONFIG] [-o DIR] [--no-plots] [--binary] [--animate FILE.gif]`` plans the scan of
CONFIG (the built-in default without it) and writes ``DIR/trajectory.csv`` (and
``DIR/trajectory.h5``) block by block while planning, then ``DIR/report.json``, the pictures
and ``DIR/plan.html`` (the plan page).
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
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from pipescan.cli.summary import summary

if TYPE_CHECKING:
    from pipescan.io.atomic import PendingFile
    from pipescan.planning.plan_config import PlanConfig
    from pipescan.planning.planner import SampleBudget, StreamedPlan

__all__ = ["plan_into", "register"]


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``plan`` and ``example-config`` to ``sub``."""
    p = sub.add_parser(
        "plan",
        help="plan a weld scan: trajectory.csv, report.json and pictures",
        description=(
            "Plan the scan of CONFIG (the built-in default -- the paper's branch weld, "
            "meandering scans on both sides -- without it). Exit 0: every check passes; "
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


def _shown(path: Path | str) -> str:
    """A path for an error line: at most about 80 characters."""
    text = str(path)
    return text if len(text) <= 80 else text[:37] + "[...]" + text[-38:]


#: Room a name needs beside it in its directory for the staging and temporary names.
_NAME_ROOM = 40


def _check_path_length(option: str, path: Path, existing: Path) -> None:
    """Refuse a path the system could not name, with its staging names beside it."""
    from pipescan.errors import InputError

    try:
        name_max = os.pathconf(existing, "PC_NAME_MAX")
        path_max = os.pathconf(existing, "PC_PATH_MAX")
    except (OSError, ValueError):
        name_max, path_max = 255, 4096
    longest = max((len(os.fsencode(part)) for part in path.parts), default=0)
    if longest > name_max - _NAME_ROOM:
        raise InputError(f"{option} {_shown(path)}: a name of {longest} bytes is too long "
                         f"(at most {name_max - _NAME_ROOM} here)")  # fmt: skip
    if len(os.fsencode(os.path.abspath(path))) > path_max - 2 * _NAME_ROOM:
        raise InputError(f"{option} {_shown(path)}: the path is too long "
                         f"(at most {path_max - 2 * _NAME_ROOM} bytes here)")  # fmt: skip


def _nearest_existing(option: str, path: Path) -> Path:
    """The path itself or its nearest parent that exists."""
    from pipescan.errors import InputError

    try:
        return next(d for d in (path, *path.parents) if d.exists())
    except OSError as exc:  # a name the system refuses
        raise InputError(f"{option} {_shown(path)}: {exc.strerror or exc}") from None


def _check_output_dir(out: Path) -> None:
    """Refuse an output directory that cannot be made or written, before any planning.

    A write that fails later all the same (a full disk) is still caught where it happens.
    """
    from pipescan.errors import InputError

    existing = _nearest_existing("-o", out)
    _check_path_length("-o", out, existing)
    if not existing.is_dir():
        reason = f"{_shown(existing)!r} is not a directory"
    elif not os.access(existing, os.W_OK | os.X_OK):
        reason = f"{_shown(existing)!r} is not writable"
    elif existing == out and not os.access(out.parent, os.W_OK | os.X_OK):
        reason = f"its parent {_shown(out.parent)!r} is not writable (the plan is staged there)"
    else:
        return
    raise InputError(f"-o {_shown(out)}: cannot write the plan there: {reason}")


def _check_animation_path(path: Path, out: Path) -> None:
    """Refuse an ``--animate`` target that cannot be written, before any planning or file.

    Its directory must exist, or be the output directory ``out`` (created with the plan).
    """
    from pipescan.errors import InputError
    from pipescan.io.atomic import check_replaceable_file

    if path.suffix.lower() != ".gif":
        raise InputError(f"--animate must name a .gif file, got {_shown(path)!r}")
    _check_path_length("--animate", path, _nearest_existing("--animate", path))
    in_out = path.parent.resolve() == out.resolve()
    if in_out:
        return
    if not path.parent.is_dir():
        raise InputError(f"--animate {_shown(path)!r}: directory {_shown(path.parent)!r} "
                         "does not exist")  # fmt: skip
    if not os.access(path.parent, os.W_OK | os.X_OK):
        raise InputError(f"--animate {_shown(path)!r}: directory {_shown(path.parent)!r} "
                         "is not writable")  # fmt: skip
    try:
        check_replaceable_file(path)
    except InputError as exc:
        raise InputError(f"--animate {exc}") from None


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


def _run_id() -> str:
    """A new run's id: UTC time, process id and a random part (``20261215T151700Z-4242-1f2e``)."""
    import secrets
    import time

    stamp = time.strftime("%Y%m%dT%H%M%SZ", time.gmtime())
    return f"{stamp}-{os.getpid()}-{secrets.token_hex(3)}"


def _plan(args: argparse.Namespace) -> int:
    from pipescan.errors import InputError
    from pipescan.io.config import load_config

    if not args.out:
        raise InputError("-o '': must name a directory")
    out = Path(args.out)
    _check_output_dir(out)
    gif = Path(args.animate) if args.animate else None
    if gif is not None:
        _check_animation_path(gif, out)
    config = load_config(args.config)
    update, close = _progress_bar()
    try:
        code, streamed, written = plan_into(config, out, plots=not args.no_plots,
                                            binary=args.binary, animate=gif,
                                            progress=update)  # fmt: skip
    finally:
        close()
    print(summary(streamed, written))
    return code


def plan_into(
    config: PlanConfig,
    out: Path,
    *,
    plots: bool = True,
    binary: bool = False,
    animate: Path | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> tuple[int, StreamedPlan, list[Path]]:
    """Plan ``config`` into the directory ``out`` as ``pipescan plan`` does (``pipescan batch``
    plans each row with it).

    Returns the exit code (0 pass, 1 fail), the plan and the files written; bad input raises
    :class:`~pipescan.errors.InputError` (exit 2) and leaves ``out`` as it was.
    """
    from pipescan.errors import (
        InputError,
        LimitError,
        ParameterError,
        SingularityError,
        UnreachableError,
    )
    from pipescan.io import export
    from pipescan.io.atomic import PendingFile
    from pipescan.io.config import as_config_error
    from pipescan.io.dirlock import DirectoryBusyError

    _check_output_dir(out)
    gif = animate
    if gif is not None:
        _check_animation_path(gif, out)
    _check_replaceable(out)
    args = argparse.Namespace(no_plots=not plots, binary=binary)
    where = [f"-o {_shown(out)}"]
    written: list[Path] = []
    outside = gif is not None and gif.parent.resolve() != out.resolve()
    try:
        with contextlib.ExitStack() as stack:
            pending = stack.enter_context(PendingFile(gif)) if outside and gif else None
            with export.staged_directory(out) as stage:
                streamed = _write_plan(args, config, stage, out, gif, pending,
                                       progress or _no_progress, written, where)  # fmt: skip
            if pending is not None:  # right after the plan it belongs to
                pending.commit()
    except DirectoryBusyError as exc:
        raise InputError(f"-o {_shown(out)}: {exc}") from None
    except (ParameterError, UnreachableError, SingularityError, LimitError) as exc:
        raise as_config_error(exc) from None
    except OSError as exc:
        reason = exc.strerror or exc
        raise InputError(f"{where[-1]}: cannot write the plan there: {reason}") from None
    return (0 if streamed.report.ok else 1), streamed, written


def _no_progress(done: int, total: int) -> None:
    """No progress bar."""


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
    pending: PendingFile | None,
    progress: Callable[[int, int], None],
    written: list[Path],
    where: list[str],
) -> StreamedPlan:
    """Plan into the staging directory: CSV (and HDF5) while planning, then report and pictures.

    ``written`` gets the final paths of the files (in ``out``), ``where`` the option whose
    target is being written (for the error line). An animation outside ``out`` is written to
    ``pending``, put in place by the caller once the plan is.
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
    run_id = _run_id()
    if args.binary:
        _stamp_h5(stage / "trajectory.h5", run_id)
    export.write_report_json({**streamed.report.to_dict(), "run_id": run_id},
                             stage / "report.json")  # fmt: skip
    written.append(out / "report.json")
    if keep is None:
        return streamed
    plan = streamed.with_trajectory(keep.trajectory(streamed.timings, config.motion.sample_time))
    if pictures:
        from pipescan.plotting.plan import write_plan_figures

        written.extend(out / p.name for p in write_plan_figures(plan, stage))
        from pipescan.plotting.page import PAGE_NAME, write_plan_page

        written.append(out / write_plan_page(plan, stage / PAGE_NAME).name)
    if gif is not None:
        from pipescan.plotting.animation import write_animation

        where.append(f"--animate {_shown(gif)}")
        write_animation(plan, stage / gif.name if pending is None else pending.path)
        written.append(gif)
    return streamed


def _stamp_h5(path: Path, run_id: str) -> None:
    """Name the run in ``trajectory.h5`` (its ``run_id`` attribute, as in report.json)."""
    import h5py

    with h5py.File(path, "r+") as f:
        f.attrs["run_id"] = run_id
