"""Benchmark of the default plan: end to end beside numpy.savetxt, and peak memory.

Run: ``python benchmarks/bench_plan.py [--repeat N]``. Prints, from one run:

* compute time of the built-in default plan (config, path, trajectory, checks; no files);
* time to write its ``trajectory.csv`` alone, and ``report.json``;
* the end-to-end time of ``pipescan plan --no-plots`` (config to both files, streamed into a
  staged output directory), and with ``--binary`` (plus ``trajectory.h5``), beside the time
  ``numpy.savetxt`` takes to write the same array with ``fmt="%.12g"`` -- target: at most 1.5x;
* the peak RSS of a fresh process running ``pipescan plan --no-plots``, beside the size of the
  trajectory's arrays -- target: at most 4x the arrays + 250 MB.

Times are the best of ``--repeat`` runs (default 3), in one process (imports warm).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from dataclasses import fields
from pathlib import Path

import numpy as np

from pipescan.cli import main as cli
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


def _fresh_rss_mb(out: Path) -> float:
    code = (
        "import sys\n"
        "from pipescan.cli import main\n"
        f"main(['plan', '--no-plots', '-o', {str(out)!r}])\n"
        "hwm = [ln for ln in open('/proc/self/status') if ln.startswith('VmHWM')][0]\n"
        "print(int(hwm.split()[1]) / 1024.0, file=sys.stderr)\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return float(proc.stderr.strip().splitlines()[-1])


def _baseline_rss_mb() -> float:
    code = ("import numpy\n"
            "hwm = [ln for ln in open('/proc/self/status') if ln.startswith('VmHWM')]\n"
            "print(hwm[0].split()[1])")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return float(proc.stdout) / 1024.0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    quiet = open("/dev/null", "w")  # noqa: SIM115 - the CLI's summary is not part of the output
    with tempfile.TemporaryDirectory() as d:
        out = Path(d)
        t_compute, plan = _best(lambda: plan_scan(load_config(None)), args.repeat)
        tr = plan.trajectory
        n = len(tr)
        t_csv, _ = _best(lambda: write_trajectory_csv(tr, out / "trajectory.csv"), args.repeat)
        t_json, _ = _best(lambda: write_report_json(plan.report, out / "report.json"), args.repeat)

        def end_to_end(*flags: str):
            stdout, sys.stdout = sys.stdout, quiet
            try:
                return cli(["plan", "--no-plots", "-o", str(out / "plan"), *flags])
            finally:
                sys.stdout = stdout

        t_e2e, _ = _best(end_to_end, args.repeat)
        t_bin, _ = _best(lambda: end_to_end("--binary"), args.repeat)
        uv = np.nan_to_num(np.column_stack([tr.u, tr.v]))
        like = np.column_stack(
            [tr.t, tr.segment, tr.kind, tr.s, tr.x, tr.dx, tr.ddx, tr.q, tr.dq, tr.ddq, uv]
        )
        t_savetxt, _ = _best(
            lambda: np.savetxt(out / "savetxt.csv", like, fmt="%.12g", delimiter=","), args.repeat
        )
        csv_mb = (out / "trajectory.csv").stat().st_size / 1e6
        h5_mb = (out / "plan" / "trajectory.h5").stat().st_size / 1e6
        rss = _fresh_rss_mb(out / "fresh")
    base = _baseline_rss_mb()
    arrays = _trajectory_bytes(tr) / 1e6

    print(f"default plan: {n} samples x {len(CSV_COLUMNS)} columns, {tr.segments} segments, "
          f"{tr.duration:.1f} s of motion, CSV {csv_mb:.1f} MB, HDF5 {h5_mb:.1f} MB")  # fmt: skip
    print(f"  compute (config -> plan, no files)     {t_compute:8.3f} s   "
          f"{n / t_compute:10.0f} samples/s")  # fmt: skip
    print(f"  write trajectory.csv                   {t_csv:8.3f} s   {n / t_csv:10.0f} rows/s")
    print(f"  write report.json                      {t_json:8.3f} s")
    print(f"  pipescan plan --no-plots               {t_e2e:8.3f} s")
    print(f"  pipescan plan --no-plots --binary      {t_bin:8.3f} s")
    print(f"  numpy.savetxt same array, %.12g        {t_savetxt:8.3f} s")
    ratio = t_e2e / t_savetxt
    print(f"  end to end / savetxt                   {ratio:8.2f}     target <= 1.5   "
          f"{'OK' if ratio <= 1.5 else 'MISSED'}")  # fmt: skip
    limit = 4 * arrays + 250
    print(f"  peak RSS, fresh process                {rss:8.1f} MB  (python + numpy alone "
          f"{base:.0f} MB)  trajectory arrays {arrays:.1f} MB  target <= {limit:.0f} MB   "
          f"{'OK' if rss <= limit else 'MISSED'}")  # fmt: skip
    print(json.dumps({"e2e_s": t_e2e, "savetxt_s": t_savetxt, "rss_mb": rss, "arrays_mb": arrays}))


if __name__ == "__main__":
    main()
