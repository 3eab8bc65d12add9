"""Benchmark of a large plan streamed end to end, beside numpy.savetxt, with peak memory.

Run: ``python benchmarks/bench_large_plan.py [--binary] [--sample-time T]``. The plan is the
built-in default (the paper's tee, both sides) with ``scan.spacing = 0.0025``,
``scan.sweep_length = 0.1`` and ``motion.sample_time = 0.001`` (about 6.7 million samples), a
plan that passes every check. Prints, from one run, each part in a fresh process:

* the end-to-end time of ``pipescan plan --no-plots`` on it (config to ``trajectory.csv`` and
  ``report.json`` in a staged output directory) and the process's peak RSS -- targets: at most
  600 MB, and at most 1.5x the next line;
* the time ``numpy.savetxt`` (``fmt="%.12g"``) takes to write as many rows of 30 columns
  (written in slices of 65536 rows, so that it needs no 1.6 GB array);
* the clearance check's share: the time spent in it (the check on every block, and the
  transit moves' own tests) during the plan, and the plan again with the check switched off
  (``--clearance-off`` skips the second plan run unless given ``--compare``).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

OVERRIDES = {
    "scan": {"spacing": 0.0025, "sweep_length": 0.1},
    "motion": {"sample_time": 0.001},
}


def large_config_text(sample_time: float) -> str:
    """The default config's TOML with the large plan's keys overridden."""
    import tomllib
    from importlib import resources

    data = tomllib.loads((resources.files("pipescan") / "data" / "default.toml").read_text())
    for table, keys in OVERRIDES.items():
        data.setdefault(table, {}).update(keys)
    data["motion"]["sample_time"] = sample_time
    lines = []
    for table, keys in data.items():
        lines.append(f"[{table}]")
        lines += [f"{k} = {json.dumps(v)}" for k, v in keys.items()]
    return "\n".join(lines) + "\n"


def _peak_rss_mb() -> float:
    """Peak resident memory of this process [MB] (VmHWM: reset by exec, unlike ru_maxrss)."""
    with open("/proc/self/status") as fh:
        hwm = next(ln for ln in fh if ln.startswith("VmHWM"))
    return int(hwm.split()[1]) / 1024.0


def _time_clearance(off: bool) -> list[float]:
    """Wrap the clearance check and the transits' tests: their time accumulates in the list;
    ``off`` makes them no-ops (the plan without the check)."""
    from pipescan.planning.checks.clearance import ClearanceCheck
    from pipescan.planning.transit import TransitGuard

    spent = [0.0]

    def timed(fn, skip):  # type: ignore[no-untyped-def]
        def wrapper(*a, **k):  # type: ignore[no-untyped-def]
            if off:
                return skip
            t = time.perf_counter()
            try:
                return fn(*a, **k)
            finally:
                spent[0] += time.perf_counter() - t

        return wrapper

    ClearanceCheck.update = timed(ClearanceCheck.update, None)  # type: ignore[method-assign]
    TransitGuard.clear = timed(TransitGuard.clear, True)  # type: ignore[method-assign]
    return spent


def run_plan(config: Path, out: Path, binary: bool, clearance_off: bool = False) -> None:
    from pipescan.cli import main

    spent = _time_clearance(clearance_off)
    t0 = time.perf_counter()
    argv = ["plan", str(config), "--no-plots", "-o", str(out)] + (["--binary"] if binary else [])
    code = main(argv)
    wall = time.perf_counter() - t0
    report = json.loads((out / "report.json").read_text())
    size = (out / "trajectory.csv").stat().st_size / 1e6
    print(json.dumps({"wall_s": wall, "rss_mb": _peak_rss_mb(), "exit": code,
                      "samples": report["samples"], "csv_mb": size,
                      "clearance_s": spent[0]}), file=sys.stderr)  # fmt: skip


def run_savetxt(rows: int, path: Path) -> None:
    import numpy as np

    chunk = np.random.default_rng(0).standard_normal((65536, 30))
    t0 = time.perf_counter()
    with open(path, "wb") as fh:
        for a in range(0, rows, len(chunk)):
            np.savetxt(fh, chunk[: min(len(chunk), rows - a)], fmt="%.12g", delimiter=",")
    print(json.dumps({"wall_s": time.perf_counter() - t0, "rss_mb": _peak_rss_mb()}),
          file=sys.stderr)  # fmt: skip


def _child(*args: str) -> dict[str, float]:
    proc = subprocess.run([sys.executable, __file__, *args], capture_output=True, text=True,
                          check=True)  # fmt: skip
    return json.loads(proc.stderr.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--binary", action="store_true", help="also write trajectory.h5")
    parser.add_argument("--sample-time", type=float, default=0.001)
    parser.add_argument("--compare", action="store_true",
                        help="also plan with the clearance check off, side by side")
    parser.add_argument("--child", nargs="+", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        kind, *rest = args.child
        if kind == "plan":
            run_plan(Path(rest[0]), Path(rest[1]), rest[2] == "1", rest[3:] == ["off"])
        else:
            run_savetxt(int(rest[0]), Path(rest[1]))
        return
    with tempfile.TemporaryDirectory() as d:
        cfg = Path(d) / "large.toml"
        cfg.write_text(large_config_text(args.sample_time))
        binary = "1" if args.binary else "0"
        plan = _child("--child", "plan", str(cfg), str(Path(d) / "out"), binary)
        save = _child("--child", "savetxt", str(int(plan["samples"])), str(Path(d) / "s.csv"))
        off = (_child("--child", "plan", str(cfg), str(Path(d) / "off"), binary, "off")
               if args.compare else None)  # fmt: skip
    ratio = plan["wall_s"] / save["wall_s"]
    print(f"large plan: {int(plan['samples'])} samples x 30 columns, CSV {plan['csv_mb']:.0f} MB, "
          f"exit {int(plan['exit'])}{', with trajectory.h5' if args.binary else ''}")
    print(f"  pipescan plan --no-plots (end to end) {plan['wall_s']:8.1f} s   peak RSS "
          f"{plan['rss_mb']:6.0f} MB  target <= 600 MB  "
          f"{'OK' if plan['rss_mb'] <= 600 else 'MISSED'}")
    print(f"  numpy.savetxt same rows, %.12g       {save['wall_s']:8.1f} s   peak RSS "
          f"{save['rss_mb']:6.0f} MB")
    print(f"  plan / savetxt                        {ratio:8.2f}     target <= 1.5   "
          f"{'OK' if ratio <= 1.5 else 'MISSED'}")
    share = plan["clearance_s"] / plan["wall_s"]
    print(f"  clearance check (every sample)        {plan['clearance_s']:8.1f} s   "
          f"{100 * share:5.1f} % of the plan")
    if off is not None:
        print(f"  the plan with the check off           {off['wall_s']:8.1f} s")


if __name__ == "__main__":
    main()
