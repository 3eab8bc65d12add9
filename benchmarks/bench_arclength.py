"""Benchmark of the arc-length layer: spacing one turn of the paper's branch weld, and inverting
many arc lengths on one curve, by each method, side by side in one run; then the u(s) inversion
of a whole meander's segments per sweep, for 100 and 1,000 sweeps side by side (it must grow
linearly with the number of sweeps).

Run: ``python benchmarks/bench_arclength.py [--repeat R]``. Times are the median of R runs.
"cold" builds a new curve object every run (the planner's case: one new weld curve per plan, so
the exact method's cumulative table is built inside the timing); "warm" reuses one curve.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable

import numpy as np

from pipescan.geometry.arclength import (
    ArcLengthMethod,
    arc_length,
    curve_length,
    parameter_at_arc_length,
    spacing_parameters,
)
from pipescan.geometry.curves import Curve, CylinderIntersection
from pipescan.geometry.welds import BranchWeld, Side

CASE = dict(r1=0.3, r2=0.35, z0k=-0.8, gamma=0.0)
D, N = 0.03, 0.006


def _median_time(fn: Callable[[], object], repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def _new_curve() -> CylinderIntersection:
    return CylinderIntersection(**CASE)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=15)
    args = parser.parse_args()
    rep = args.repeat
    warm = _new_curve()

    print("1. spacing_parameters: one turn of the paper's case (d = 30 mm, N = 6 mm), as the")
    print("   planner calls it (feet + true gaps by quadrature + errors)")
    print(
        f"   {'method':<12} {'feet':>5} {'cold [ms]':>10} {'warm [ms]':>10} {'per foot [us]':>14}"
    )
    rows = {}
    for method in ArcLengthMethod:
        res = N if method is ArcLengthMethod.TAYLOR else None

        def cold(method: ArcLengthMethod = method, res: float | None = res) -> object:
            return spacing_parameters(_new_curve(), D, u_start=0.0, method=method, resolution=res)

        def hot(method: ArcLengthMethod = method, res: float | None = res) -> object:
            return spacing_parameters(warm, D, u_start=0.0, method=method, resolution=res)

        feet = spacing_parameters(warm, D, u_start=0.0, method=method, resolution=res).count
        tc, tw = _median_time(cold, rep), _median_time(hot, rep)
        rows[method] = tc
        per_foot = tc / feet * 1e6
        print(
            f"   {method.value:<12} {feet:>5d} {tc * 1e3:>10.3f} {tw * 1e3:>10.3f}{per_foot:>13.1f}"
        )
    ratio = rows[ArcLengthMethod.EXACT] / rows[ArcLengthMethod.TAYLOR]
    print(f"   exact / taylor (cold) = {ratio:.3f}   (target <= 2)")

    print("\n2. feet only (no gap measurement): exact = one vectorized inversion of k d;")
    print("   taylor = eq. 25 foot to foot; equidistant = k d / R1")
    perimeter = curve_length(warm)
    s_feet = np.arange(int(np.ceil(perimeter / D))) * D

    def exact_feet() -> object:
        return parameter_at_arc_length(_new_curve(), 0.0, s_feet)

    def taylor_feet() -> object:
        c, u, out = _new_curve(), 0.0, [0.0]
        for _ in range(s_feet.size - 1):
            u = float(parameter_at_arc_length(c, u, D, method=ArcLengthMethod.TAYLOR, resolution=N))
            out.append(u)
        return out

    def equi_feet() -> object:
        return parameter_at_arc_length(
            _new_curve(), 0.0, s_feet, method=ArcLengthMethod.EQUIDISTANT
        )

    te, tt, tq = (_median_time(f, rep) for f in (exact_feet, taylor_feet, equi_feet))
    n = s_feet.size
    print(f"   {'exact':<12} {te * 1e3:>8.3f} ms  {te / n * 1e6:>8.1f} us/foot")
    print(f"   {'taylor':<12} {tt * 1e3:>8.3f} ms  {tt / n * 1e6:>8.1f} us/foot")
    print(f"   {'equidistant':<12} {tq * 1e3:>8.3f} ms  {tq / n * 1e6:>8.1f} us/foot")
    print(f"   exact / taylor = {te / tt:.3f}")

    print("\n3. parameter_at_arc_length, 10 000 targets over 1.5 turns of one curve")
    s = np.linspace(0.0, 1.5 * perimeter, 10_000)
    t_cold = _median_time(lambda: parameter_at_arc_length(_new_curve(), 0.3, s), rep)
    parameter_at_arc_length(warm, 0.3, s)
    t_warm = _median_time(lambda: parameter_at_arc_length(warm, 0.3, s), rep)
    t_tay = _median_time(
        lambda: parameter_at_arc_length(warm, 0.3, s, method=ArcLengthMethod.TAYLOR, resolution=N),
        max(3, rep // 3),
    )
    per = t_cold / s.size * 1e6
    print(f"   exact cold  {t_cold * 1e3:8.2f} ms  ({per:.2f} us/target; target < 50 ms)")
    print(f"   exact warm  {t_warm * 1e3:8.2f} ms  ({t_warm / s.size * 1e6:.2f} us/target)")
    steps = int(1.5 * perimeter / N)
    print(f"   taylor      {t_tay * 1e3:8.2f} ms  (N = 6 mm, {steps} sequential steps)")

    print("\n4. arc_length over 10 000 short intervals (gaps of 30 mm, rtol 1e-10)")
    u0 = np.linspace(0.0, 2 * np.pi, 10_000)
    u1 = u0 + 0.1
    t_al = _median_time(lambda: arc_length(warm, u0, u1), max(3, rep // 3))
    print(f"   {t_al * 1e3:8.2f} ms  ({t_al / u0.size * 1e6:.2f} us/interval)")

    sweeps_section(rep)


def _meander_curves(n_sweeps: int) -> list[Curve]:
    """Fresh sweep and index curves of a run-side meander on the paper's weld with ``n_sweeps``
    feet over one turn (sweeps from c = 10 mm to c + L = 60 mm)."""
    weld = BranchWeld(**CASE)
    feet = spacing_parameters(
        weld.centreline, curve_length(weld.centreline) / n_sweeps, u_start=0.0
    ).params
    c, far = 0.01, 0.06
    curves: list[Curve] = []
    for k, foot in enumerate(feet):
        if k:
            v = far if k % 2 else c
            curves.append(weld.offset_curve(Side.RUN, v, float(feet[k - 1]), float(foot)))
        v0, v1 = (c, far) if k % 2 == 0 else (far, c)
        curves.append(weld.sweep(Side.RUN, float(foot), v0, v1).curve)
    return curves


def _invert_all(curves: list[Curve], targets: int = 50) -> int:
    """Invert ``targets`` arc lengths on every curve (cold tables); the most Newton iterations."""
    worst = 0
    for curve in curves:
        length = curve.length
        a = curve.interval[0]
        parameter_at_arc_length(curve, a, np.linspace(0.0, length, targets))
        table = curve.arc_table
        s0 = float(table.s_at(curve, np.asarray(a)))
        worst = max(worst, table.invert(curve, s0 + np.linspace(0.0, length, targets))[1])
    return worst


def sweeps_section(repeat: int) -> None:
    print("\n5. u(s) of every segment of a run-side meander (50 targets per segment, the")
    print("   segment curves built fresh, so their tables are built inside the timing)")
    print(
        f"   {'sweeps':>7} {'segments':>9} {'total [ms]':>11} {'per sweep [ms]':>15} {'Newton':>7}"
    )
    per = {}
    for n in (100, 1000):
        reps = max(1, repeat // (3 if n < 1000 else 15))
        times, worst, segments = [], 0, 0
        for _ in range(reps):
            curves = _meander_curves(n)
            segments = len(curves)
            t0 = time.perf_counter()
            for curve in curves:
                parameter_at_arc_length(
                    curve, curve.interval[0], np.linspace(0.0, curve.length, 50)
                )
            times.append(time.perf_counter() - t0)
            worst = max(worst, _invert_all(curves[:60]))
        t = statistics.median(times)
        per[n] = t / n
        print(f"   {n:>7d} {segments:>9d} {t * 1e3:>11.1f} {t / n * 1e3:>15.3f} {worst:>7d}")
    print(f"   per-sweep time, 1000 / 100 sweeps = {per[1000] / per[100]:.2f}   (linear: about 1)")


if __name__ == "__main__":
    main()
