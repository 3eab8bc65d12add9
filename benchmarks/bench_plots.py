"""Benchmark of the plan pictures: CPU seconds of ``write_plan_figures`` beside the 1 s target.

Run: ``python benchmarks/bench_plots.py [--repeat N] [--no-large]``. Prints, from one run:

* the CPU time (``time.process_time``) of the four pictures of the built-in default plan
  (``scene.png``, ``joints.png``, ``margins.png``, ``spacing.png``), and of each picture alone,
  target 1 s; and of the first call, which also imports matplotlib and loads its fonts;
* the same for a large plan: the default with ``motion.sample_time = 0.0005`` and
  ``scan.spacing = 0.01`` (millions of samples), whose time series are decimated to the pixel
  columns they fill, so it should draw in about the time of the default.

Times are the best of ``--repeat`` runs (default 3); planning is not timed.
"""

from __future__ import annotations

import argparse
import tempfile
import time
import tomllib
from importlib import resources
from pathlib import Path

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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--no-large", action="store_true", help="skip the large plan")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as d:
        out = Path(d)
        plan = plan_scan(load_config(None))
        t0 = time.process_time()
        pictures.write_plan_figures(plan, out)  # the first call also imports matplotlib
        first = time.process_time() - t0
        print(f"default plan, first call in this process (imports, fonts): {first:.3f} s CPU")
        _report("default plan", plan, out, args.repeat)
        if not args.no_large:
            text = resources.files("pipescan.data").joinpath("default.toml").read_text()
            data = tomllib.loads(text)
            data["motion"]["sample_time"] = 0.0005
            data["scan"]["spacing"] = 0.01
            cfg = config_from_dict(data)
            t0 = time.perf_counter()
            large = plan_scan(cfg)
            print(f"(large plan planned in {time.perf_counter() - t0:.1f} s, not timed below)")
            _report("large plan", large, out, args.repeat)


if __name__ == "__main__":
    main()
