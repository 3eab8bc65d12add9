"""Benchmark of the default plan: compute, CSV and report beside numpy.savetxt, and peak memory.

Run: ``python benchmarks/bench_plan.py [--repeat N]``. Prints, from one run:

* compute time of the built-in default plan (config, path, trajectory, checks; no files);
* time to write its ``trajectory.csv`` and ``report.json``; samples per second;
* the end-to-end time (config to both files, no pictures) beside the time ``numpy.savetxt``
  takes to write an array of the same shape with ``fmt="%.12g"`` -- target: at most 2x;
* peak traced memory of the end-to-end run (tracemalloc) beside the size of the trajectory's
  arrays -- target: at most 4x (the interpreter's own memory is not traced).

Times are the best of ``--repeat`` runs (default 3).
"""

from __future__ import annotations

import argparse
import tempfile
import time
import tracemalloc
from dataclasses import fields
from pathlib import Path

import numpy as np

from pipescan.io.config import load_config
from pipescan.io.export import CSV_COLUMNS, write_report_json, write_trajectory_csv
from pipescan.planning.planner import plan_scan


def _best(fn, repeat: int) -> tuple[float, object]:
    best, out = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def _trajectory_bytes(tr) -> int:
    return sum(
        getattr(tr, f.name).nbytes
        for f in fields(tr)
        if isinstance(getattr(tr, f.name), np.ndarray)
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as d:
        out = Path(d)
        t_compute, plan = _best(lambda: plan_scan(load_config(None)), args.repeat)
        tr = plan.trajectory
        n = len(tr)
        t_csv, _ = _best(lambda: write_trajectory_csv(tr, out / "trajectory.csv"), args.repeat)
        t_json, _ = _best(lambda: write_report_json(plan.report, out / "report.json"), args.repeat)

        def end_to_end():
            p = plan_scan(load_config(None))
            write_trajectory_csv(p.trajectory, out / "e2e.csv")
            write_report_json(p.report, out / "e2e.json")

        t_e2e, _ = _best(end_to_end, args.repeat)
        shape = (n, len(CSV_COLUMNS))
        array = np.random.default_rng(0).standard_normal(shape)  # full 12-digit numbers
        uv = np.nan_to_num(np.column_stack([tr.u, tr.v]))
        like = np.column_stack(
            [tr.t, tr.segment, tr.kind, tr.s, tr.x, tr.dx, tr.ddx, tr.q, tr.dq, tr.ddq, uv]
        )
        t_savetxt, _ = _best(
            lambda: np.savetxt(out / "savetxt.csv", like, fmt="%.12g", delimiter=","), args.repeat
        )
        t_savetxt_rand, _ = _best(
            lambda: np.savetxt(out / "rand.csv", array, fmt="%.12g", delimiter=","), args.repeat
        )
        csv_mb = (out / "trajectory.csv").stat().st_size / 1e6

        tracemalloc.start()
        end_to_end()
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
    arrays = _trajectory_bytes(tr)

    print(f"default plan: {n} samples x {len(CSV_COLUMNS)} columns, {tr.segments} segments, "
          f"{tr.duration:.1f} s of motion, CSV {csv_mb:.1f} MB")  # fmt: skip
    print(f"  compute (config -> plan, no files)   {t_compute:8.3f} s   "
          f"{n / t_compute:10.0f} samples/s")  # fmt: skip
    print(f"  write trajectory.csv                 {t_csv:8.3f} s   {n / t_csv:10.0f} rows/s")
    print(f"  write report.json                    {t_json:8.3f} s")
    print(f"  end to end (config -> CSV + report)  {t_e2e:8.3f} s")
    print(f"  numpy.savetxt same shape, %.12g      {t_savetxt:8.3f} s   (random data: "
          f"{t_savetxt_rand:.3f} s)")  # fmt: skip
    ratio = t_e2e / t_savetxt
    print(f"  end to end / savetxt                 {ratio:8.2f}     target <= 2   "
          f"{'OK' if ratio <= 2 else 'MISSED'}")  # fmt: skip
    mem = peak / arrays
    print(f"  peak traced memory                   {peak / 1e6:8.1f} MB  trajectory arrays "
          f"{arrays / 1e6:.1f} MB  ratio {mem:.2f}  target <= 4   "
          f"{'OK' if mem <= 4 else 'MISSED'}")  # fmt: skip


if __name__ == "__main__":
    main()
