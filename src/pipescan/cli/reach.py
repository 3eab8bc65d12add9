"""`pipescan reach`: where along the clamped pipe the manipulator may clamp.

``pipescan reach CONFIG [-o DIR] [--workers N] [--design KEY=LO:HI:N] [--range M]
[--steps N]`` plans the config with its clamp position moved along the pipe (see
:mod:`pipescan.io.config.reach_grid` for the keys and ranges; quickly: a coarse sample time
and a short scan, nothing written per placement) on a local process pool, and writes
``DIR/reach.csv`` (a column per varied key, ``ok``, ``cause``) and ``DIR/reach.png`` (the
map). Exit 0 when the config's own placement passes, 1 otherwise, 2 on bad input.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from pathlib import Path

__all__ = ["REACH_COLUMNS", "ReachJob", "register", "run_placement"]

#: The columns after the varied keys in ``reach.csv``.
REACH_COLUMNS = ("ok", "cause")
#: The most samples one placement's plan may take.
STUDY_BUDGET = 5_000_000


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``reach`` to ``sub``."""
    from pipescan.cli.batch import _positive

    p = sub.add_parser(
        "reach",
        help="plan a config at many clamp positions along the pipe; map where it passes",
        description=(
            "Move the clamp along the pipe (the weld's position key; the tee's gamma too) "
            "around the config's own placement, plan each placement quickly (coarse sample "
            "time, short scan, no files) and write DIR/reach.csv and DIR/reach.png. Exit 0: "
            "the config's own placement passes; 1: it does not; 2: bad input."
        ),
    )
    p.add_argument("config", nargs="?", metavar="CONFIG",
                   help="the plan config (TOML); the built-in default without it")  # fmt: skip
    p.add_argument("-o", "--out", default="pipescan-reach", metavar="DIR",
                   help="output directory (default: pipescan-reach)")  # fmt: skip
    p.add_argument("--workers", type=_positive, metavar="N",
                   help="local worker processes (default: every core)")  # fmt: skip
    p.add_argument(
        "--design",
        metavar="KEY=LO:HI:N",
        help="also vary a design key over N values (e.g. a1=0.35:0.6:6)",
    )
    p.add_argument("--range", type=float, default=0.4, metavar="M", dest="half_range",
                   help="the clamp moves this far either way [m] (default: 0.4)")  # fmt: skip
    p.add_argument("--steps", type=_positive, default=9, metavar="N",
                   help="clamp positions (default: 9)")  # fmt: skip
    p.set_defaults(func=_reach)


@dataclass(frozen=True)
class ReachJob:
    """One placement: its config tables and a source name for messages."""

    tables: dict[str, dict[str, object]]
    source: str


def run_placement(job: ReachJob) -> tuple[bool, str]:
    """Plan one placement without files: (passes, the first cause's kind or the error line).

    Never raises: an error is the placement's result.
    """
    from pipescan.errors import PipescanError

    try:
        from pipescan.errors import (
            LimitError,
            ParameterError,
            SingularityError,
            UnreachableError,
        )
        from pipescan.io.config import as_config_error, config_from_dict
        from pipescan.planning.planner import stream_plan
        from pipescan.planning.sampling import SampleBudget

        config = config_from_dict(job.tables, source=job.source)
        try:
            streamed = stream_plan(config, budget=SampleBudget(STUDY_BUDGET, "of a reach study"))
        except (ParameterError, UnreachableError, SingularityError, LimitError) as exc:
            raise as_config_error(exc) from None
        report = streamed.report
        # the study's sweeps are sparse: their surface overlap is not judged (module text)
        causes = [c for c in report.causes if c.check != "overlap"]
        broken = [v for v in report.violations if v.check != "overlap"]
        if not broken:
            return True, ""
        return False, causes[0].kind if causes else broken[0].check
    except PipescanError as exc:
        return False, _line(str(exc))
    except Exception as exc:  # noqa: BLE001 - one placement's failure, the others go on
        return False, _line(f"internal error: {type(exc).__name__}: {exc}")


def _line(text: str) -> str:
    from pipescan.cli import one_line

    return one_line(text, 200)


def _csv_text(columns: tuple[str, ...], rows: list[tuple[tuple[float, ...], bool, str]]) -> str:
    import csv
    import io

    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow([*columns, *REACH_COLUMNS])
    for values, ok, cause in rows:
        writer.writerow([*(f"{v:.9g}" for v in values), "true" if ok else "false", cause])
    return buf.getvalue()


def _reach(args: argparse.Namespace) -> int:
    from pipescan.cli.executor import run_jobs
    from pipescan.errors import InputError
    from pipescan.io.atomic import atomic_write_text
    from pipescan.io.config import config_from_dict
    from pipescan.io.config.reach_grid import axis_label, map_cause, reach_study
    from pipescan.plotting.reach_map import save_reach_map

    study = reach_study(args.config, args.design, half_range=args.half_range, steps=args.steps)
    config_from_dict(study.tables, source=study.source)  # the config itself is valid
    out = Path(args.out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"-o {out}: cannot make the folder: {exc.strerror or exc}") from None
    placements = study.placements()
    own = study.own_values()
    jobs = [ReachJob(study.tables_at(v), f"{study.source} at {v}") for v in placements]
    inside = own in placements
    if not inside:  # an even number of steps: the config's own placement is planned too
        jobs.append(ReachJob(study.tables_at(own), f"{study.source} as given"))
    results: list[tuple[bool, str]] = [(False, "")] * len(jobs)
    for k, result in run_jobs(run_placement, jobs, workers=args.workers, desc="placements"):
        results[k] = result
    own_result = results[placements.index(own)] if inside else results.pop()
    rows = [(v, ok, cause) for v, (ok, cause) in zip(placements, results, strict=True)]
    atomic_write_text(out / "reach.csv", _csv_text(study.columns, rows))
    first = study.axes[0]
    x = [v[0] for v in placements]
    second = study.axes[1] if len(study.axes) > 1 else None
    y = None if second is None else [v[len(first.columns)] for v in placements]
    own_y = None if second is None else own[len(first.columns)]
    third = study.axes[2] if len(study.axes) > 2 else None
    at = len(first.columns) + (0 if second is None else len(second.columns))
    save_reach_map(out / "reach.png", x, [r[0] for r in results], y=y, own=(own[0], own_y),
                   x_label=axis_label(first.columns[0]),
                   y_label="" if second is None else axis_label(second.columns[0]),
                   causes=[map_cause(cause) for _, cause in results],
                   panel=None if third is None else [v[at] for v in placements],
                   panel_label="" if third is None else third.columns[0],
                   own_panel=None if third is None else own[at])  # fmt: skip
    passing = sum(ok for ok, _ in results)
    own_text = "passes" if own_result[0] else f"fails ({own_result[1]})"
    print(f"{passing} of {len(results)} placements pass; the config's own placement "
          f"{own_text}; wrote {out / 'reach.csv'} and {out / 'reach.png'}")  # fmt: skip
    return 0 if own_result[0] else 1
