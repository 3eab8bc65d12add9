"""Benchmark of the plan pictures: CPU seconds of ``write_plan_figures`` beside the 1 s target.

Run: ``python benchmarks/bench_plots.py [--repeat N] [--no-large] [--against REV]``. Prints,
from one run:

* the CPU time (``time.process_time``) of the four pictures of the built-in default plan
  (``scene.png``, ``joints.png``, ``margins.png``, ``spacing.png``), and of each picture alone,
  target 1 s; and of the first call, which also imports matplotlib and loads its fonts;
* the same for a large plan: the default with ``motion.sample_time = 0.0005`` and
  ``scan.spacing = 0.01`` (millions of samples), whose time series are decimated to the pixel
  columns they fill, so it should draw in about the time of the default.

Times are the best of ``--repeat`` runs (default 3); planning is not timed.

``--against REV`` compares with the source of a git revision instead (``git archive`` of its
``src`` into a temporary directory): ``--rounds`` rounds (default 3), each running one fresh
process of this source and one of REV's, alternately, so that both see the same load on the
machine; each process times the first call and ``--repeat`` more calls of the four pictures
(and of the large plan's unless ``--no-large``), and the medians over all calls are printed.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
import tomllib
from importlib import resources
from io import BytesIO
from pathlib import Path

import pipescan
from pipescan.io.config import config_from_dict, load_config
from pipescan.planning.planner import Plan, plan_scan
from pipescan.plotting import plan as pictures

TARGET_S = 1.0


def _cpu(fn, repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        t0 = time.process_time()
        fn()
        best = min(best, time.process_time() - t0)
    return best


def _large_plan() -> Plan:
    text = resources.files("pipescan.data").joinpath("default.toml").read_text()
    data = tomllib.loads(text)
    data["motion"]["sample_time"] = 0.0005
    data["scan"]["spacing"] = 0.01
    return plan_scan(config_from_dict(data))


def _report(name: str, plan: Plan, out: Path, repeat: int) -> None:
    n = len(plan.trajectory.t)
    total = _cpu(lambda: pictures.write_plan_figures(plan, out), repeat)
    mark = "ok" if total <= TARGET_S else "OVER"
    print(f"{name}: {n} samples, four pictures {total:.3f} s CPU (target {TARGET_S:.1f} s: {mark})")
    parts = (
        ("scene.png", pictures.scene_figure),
        ("joints.png", pictures.joints_figure),
        ("margins.png", pictures.margins_figure),
        ("spacing.png", pictures.spacing_figure),
    )
    for file, build in parts:

        def one(build=build, file=file) -> None:
            fig = build(plan)
            if fig is not None:
                pictures.save_figure(fig, out / file)

        print(f"  {file:12s} {_cpu(one, repeat):.3f} s")


def _child(repeat: int, large: bool) -> None:
    """Time the first call and ``repeat`` calls (of the large plan too); print them as JSON."""
    result: dict[str, list[float]] = {}
    with tempfile.TemporaryDirectory() as d:
        plans = [("default", plan_scan(load_config(None)))]
        if large:
            plans.append(("large", _large_plan()))
        for name, plan in plans:
            times = []
            for _ in range(repeat + 1):
                t0 = time.process_time()
                pictures.write_plan_figures(plan, Path(d))
                times.append(time.process_time() - t0)
            result[f"{name} first"], result[name] = times[:1], times[1:]
    print(json.dumps(result))


def _against(rev: str, rounds: int, repeat: int, large: bool) -> None:
    """Alternate fresh processes of this source and of ``rev``'s; print the medians."""
    here = Path(pipescan.__file__).resolve().parents[1]
    archive = subprocess.run(
        ["git", "archive", rev, "src"], cwd=here.parent, capture_output=True, check=True
    ).stdout
    with tempfile.TemporaryDirectory() as d:
        with tarfile.open(fileobj=BytesIO(archive)) as tar:
            tar.extractall(d, filter="data")
        sources = {"this": here, rev: Path(d) / "src"}
        times: dict[str, dict[str, list[float]]] = {k: {} for k in sources}
        for _ in range(rounds):
            for key, src in sources.items():
                args = [sys.executable, __file__, "--child", "--repeat", str(repeat)]
                env = {**os.environ, "PYTHONPATH": str(src)}
                run = subprocess.run(args + ([] if large else ["--no-large"]), env=env,
                                     capture_output=True, text=True, check=True)  # fmt: skip
                for name, values in json.loads(run.stdout).items():
                    times[key].setdefault(name, []).extend(values)
    for name in times["this"]:
        cells = [f"{key} {statistics.median(times[key][name]):.3f} s" for key in sources]
        print(f"{name:14s} median CPU: " + ", ".join(cells))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--no-large", action="store_true", help="skip the large plan")
    parser.add_argument("--against", metavar="REV", help="compare with a git revision's source")
    parser.add_argument("--rounds", type=int, default=3, help="rounds of --against")
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        _child(args.repeat, not args.no_large)
        return
    if args.against:
        _against(args.against, args.rounds, args.repeat, not args.no_large)
        return
    with tempfile.TemporaryDirectory() as d:
        out = Path(d)
        plan = plan_scan(load_config(None))
        t0 = time.process_time()
        pictures.write_plan_figures(plan, out)  # the first call also imports matplotlib
        first = time.process_time() - t0
        print(f"default plan, first call in this process (imports, fonts): {first:.3f} s CPU")
        _report("default plan", plan, out, args.repeat)
        if not args.no_large:
            t0 = time.perf_counter()
            large = _large_plan()
            print(f"(large plan planned in {time.perf_counter() - t0:.1f} s, not timed below)")
            _report("large plan", large, out, args.repeat)


if __name__ == "__main__":
    main()
