"""Benchmark of the coverage model's geometry: weld coordinates of 100k surface points on the
tee, and the coverage measurement of the default plan.

Run: ``python benchmarks/bench_coverage.py [--repeat N]``. Prints, from one run:

* ``BranchWeld.weld_coordinates`` on 100 000 points of normal sweeps, each side, beside a numpy
  reference doing the least work such a search can do (one distance from every point to a
  256-point polyline of the weld's unrolled image, then the argmin) -- target: at most 2x;
* the coverage measurement of the built-in default plan (both sides), beside planning it.

Times are the best of ``--repeat`` runs (default 3).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from pipescan.geometry.welds import BranchWeld, Side, SweepGeometry
from pipescan.io.config import load_config
from pipescan.planning.coverage.evaluate import measure
from pipescan.planning.coverage.resolve import resolve_scan
from pipescan.planning.planner import plan_scan
from pipescan.planning.scan import build_passes


def _best(fn, repeat):
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    weld = BranchWeld()
    rng = np.random.default_rng(0)
    feet, v = rng.uniform(0, 2 * np.pi, 100), rng.uniform(0, 0.15, (100, 1000))
    for side in (Side.RUN, Side.BRANCH):
        pts = np.concatenate([
            weld.sweep(side, f, 0.0, 0.15, geometry=SweepGeometry.NORMAL).curve.point(x)
            for f, x in zip(feet, v, strict=True)
        ])  # fmt: skip
        ours = _best(lambda s=side, p=pts: weld.weld_coordinates(s, p), args.repeat)
        poly = weld.centreline.point(np.linspace(0, 2 * np.pi, 256))

        def reference(pts=pts, poly=poly):
            for chunk in np.array_split(pts, 20):
                d = np.linalg.norm(chunk[:, None, :] - poly[None, :, :], axis=-1)
                d.argmin(axis=1)

        ref = _best(reference, args.repeat)
        print(f"weld_coordinates, {side.value} side, 100k points: {ours:.3f} s vs "
              f"{ref:.3f} s nearest of 256 = {ours / ref:.2f} x")  # fmt: skip
    cfg = load_config(None)
    scan = resolve_scan(cfg.weld, cfg.scan, cfg.part, cfg.probe, cfg.checks)
    paths = build_passes(cfg.weld, scan)
    cov = _best(lambda: measure(cfg.manipulator, paths, cfg.part, cfg.probe), args.repeat)
    res = _best(lambda: resolve_scan(cfg.weld, cfg.scan, cfg.part, cfg.probe, cfg.checks), 1)
    whole = _best(lambda: plan_scan(cfg), 1)
    print(f"default plan: coverage measured in {cov:.2f} s, auto values resolved in {res:.2f} s, "
          f"whole plan {whole:.2f} s")  # fmt: skip


if __name__ == "__main__":
    main()
