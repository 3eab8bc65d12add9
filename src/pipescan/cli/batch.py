"""`pipescan batch`: plan every weld of a plant's weld list.

``pipescan batch WELDS.csv -o DIR [--workers N] [--scheduler ADDRESS]`` plans each row of
WELDS.csv (see :mod:`pipescan.io.config.weld_list`) into ``DIR/<id>/`` exactly as
``pipescan plan`` does (:func:`pipescan.cli.plan.plan_into`), on a local process pool (all
cores by default) or a Dask cluster, then writes ``DIR/summary.csv`` (a row per weld, in the
list's order) and ``DIR/index.html`` (a link to every plan page). A bad row is reported in
the summary and does not stop the others. A row whose config (as resolved) and pipescan
version hash as in the previous summary, and whose plan is still there, is not planned again.
Exit 0 if every row passes, 1 otherwise, 2 when the list itself cannot be read.
"""

from __future__ import annotations

import argparse
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from pipescan.planning.planner import StreamedPlan

__all__ = ["SUMMARY_COLUMNS", "RowJob", "register", "run_row"]

#: The columns of ``summary.csv``.
SUMMARY_COLUMNS = ("id", "status", "exit", "causes", "duration_s", "samples", "coverage", "hash")
#: The exit code of a row that failed inside pipescan (not bad input): EX_SOFTWARE.
INTERNAL_ERROR = 70


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``batch`` to ``sub``."""
    p = sub.add_parser(
        "batch",
        help="plan every weld of a weld list (CSV) into a folder each, with a summary",
        description=(
            "Plan each row of WELDS.csv (columns: id, optionally config, and table.key "
            "columns setting config keys) into DIR/<id>/, as 'pipescan plan' does; write "
            "DIR/summary.csv and DIR/index.html. Unchanged rows are not planned again. "
            "Exit 0: every row passes; 1: a row fails or errs; 2: the list is unreadable."
        ),
    )
    p.add_argument("welds", metavar="WELDS.csv", help="the weld list")
    p.add_argument("-o", "--out", default="pipescan-batch", metavar="DIR",
                   help="output directory (default: pipescan-batch)")  # fmt: skip
    p.add_argument("--workers", type=_positive, metavar="N",
                   help="local worker processes (default: every core)")  # fmt: skip
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="plan on this Dask scheduler's cluster (tcp://host:8786); needs "
                        "pip install 'pipescan[dask]'")  # fmt: skip
    p.set_defaults(func=_batch)


def _positive(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1:
        raise argparse.ArgumentTypeError(f"must be a whole number >= 1, got {text!r}")
    return n


@dataclass(frozen=True)
class RowJob:
    """One row to plan: its id, config tables, source text and plan directory."""

    id: str
    tables: Mapping[str, object]
    source: str
    out: str
    hash: str


def _causes_text(report: Mapping[str, object]) -> str:
    """``kind xN; ...`` of the report's causes, else of its violations' checks."""
    from collections import Counter

    causes = report.get("causes")
    if isinstance(causes, list) and causes:
        return "; ".join(f"{c.get('kind')} x{c.get('count')}" for c in causes
                         if isinstance(c, dict))  # fmt: skip
    violations = report.get("violations")
    if not isinstance(violations, list):
        return ""
    counts = Counter(str(v.get("check")) for v in violations if isinstance(v, dict))
    return "; ".join(f"{check} x{n}" for check, n in counts.items())


def _row_of(job: RowJob, code: int, streamed: StreamedPlan) -> dict[str, str]:
    report = streamed.report.to_dict()
    cov = streamed.coverage
    return {
        "id": job.id, "status": "pass" if code == 0 else "fail", "exit": str(code),
        "causes": _causes_text(report), "duration_s": f"{streamed.report.duration_s:.3f}",
        "samples": str(streamed.report.samples),
        "coverage": "" if cov is None else f"{cov.combined.volume_min[0]:.4f}",
        "hash": job.hash,
    }  # fmt: skip


def error_row(weld_id: str, message: str, code: int = 2, row_hash: str = "") -> dict[str, str]:
    """The summary row of a weld that could not be planned."""
    return {"id": weld_id, "status": "error", "exit": str(code), "causes": message,
            "duration_s": "", "samples": "", "coverage": "", "hash": row_hash}  # fmt: skip


def run_row(job: RowJob) -> dict[str, str]:
    """Plan one row into its folder; its summary row. Never raises: a failure is the row's."""
    from pipescan.errors import PipescanError

    try:
        from pipescan.cli.plan import plan_into
        from pipescan.io.config import config_from_dict

        config = config_from_dict(job.tables, source=job.source)
        code, streamed, _ = plan_into(config, Path(job.out))
        return _row_of(job, code, streamed)
    except PipescanError as exc:
        return error_row(job.id, str(exc), 2, job.hash)
    except Exception as exc:  # noqa: BLE001 - reported as the row's error, the others go on
        return error_row(job.id, f"internal error: {type(exc).__name__}: {exc}",
                         INTERNAL_ERROR, job.hash)  # fmt: skip


def _row_hash(tables: Mapping[str, object]) -> str:
    import hashlib

    from pipescan.io.identity import config_hash
    from pipescan.version import __version__

    return hashlib.sha256(f"{config_hash(tables)}:{__version__}".encode()).hexdigest()[:16]


def _previous(summary: Path) -> dict[str, dict[str, str]]:
    """The rows of a previous ``summary.csv`` by id (none if it is missing or unreadable)."""
    import csv

    try:
        with open(summary, encoding="utf-8", newline="") as fh:
            return {r["id"]: r for r in csv.DictReader(fh) if r.get("id")}
    except (OSError, UnicodeDecodeError, csv.Error, KeyError):
        return {}


def _jobs(args: argparse.Namespace, out: Path
          ) -> tuple[list[dict[str, str] | None], list[tuple[int, RowJob]], int]:  # fmt: skip
    """The summary rows known before planning (errors, reused rows; None for the rest), the
    jobs to run with their row index, and how many rows were reused."""
    from pipescan.errors import PipescanError
    from pipescan.io.config import config_from_dict
    from pipescan.io.config.weld_list import read_weld_list, row_tables

    welds = Path(args.welds)
    rows = read_weld_list(welds)
    previous = _previous(out / "summary.csv")
    known: list[dict[str, str] | None] = []
    jobs: list[tuple[int, RowJob]] = []
    reused = 0
    for i, row in enumerate(rows):
        source = f"{welds}:{row.line} ({row.id})"
        try:
            tables = row_tables(row)
            config = config_from_dict(tables, source=source)
        except PipescanError as exc:
            known.append(error_row(row.id, f"{source}: {exc}"))
            continue
        row_hash = _row_hash(config.tables)
        old = previous.get(row.id, {})
        planned = old.get("status") in ("pass", "fail")
        if planned and old.get("hash") == row_hash and (out / row.id / "report.json").is_file():
            known.append({c: old.get(c, "") for c in SUMMARY_COLUMNS})
            reused += 1
            continue
        known.append(None)
        jobs.append((i, RowJob(row.id, tables, source, str(out / row.id), row_hash)))
    return known, jobs, reused


def _batch(args: argparse.Namespace) -> int:
    import time

    from pipescan.cli.executor import run_jobs
    from pipescan.errors import InputError

    start = time.perf_counter()
    out = Path(args.out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"-o {out}: cannot make the batch folder: {exc.strerror or exc}") from None
    known, jobs, reused = _jobs(args, out)
    results = list(known)
    for k, row in run_jobs(run_row, [job for _, job in jobs], workers=args.workers,
                           scheduler=args.scheduler, desc="welds"):  # fmt: skip
        results[jobs[k][0]] = row
    summary = [r for r in results if r is not None]
    _write_summary(out, summary)
    counts = {s: sum(r["status"] == s for r in summary) for s in ("pass", "fail", "error")}
    print(f"pipescan batch: {len(summary)} welds: {counts['pass']} pass, {counts['fail']} fail, "
          f"{counts['error']} error ({reused} unchanged, not planned again) in "
          f"{time.perf_counter() - start:.1f} s")  # fmt: skip
    for r in summary:
        if r["status"] == "error":
            print(f"  error   {r['id']}: {r['causes']}")
    print(f"  wrote   {out / 'summary.csv'}, {out / 'index.html'}")
    return 0 if summary and counts["pass"] == len(summary) else 1


def _write_summary(out: Path, rows: list[dict[str, str]]) -> None:
    """``summary.csv`` and ``index.html``, atomically."""
    import csv
    import io

    from pipescan.io.atomic import atomic_write_text
    from pipescan.plotting.batch_index import index_page

    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=SUMMARY_COLUMNS, lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    atomic_write_text(out / "summary.csv", buf.getvalue())
    pages = {r["id"]: (out / r["id"] / "plan.html").is_file() for r in rows}
    atomic_write_text(out / "index.html", index_page(rows, pages))
