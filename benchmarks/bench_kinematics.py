"""Throughput of the kinematic model against the same formulas as bare numpy expressions.

Run: ``python benchmarks/bench_kinematics.py [N] [REPEATS]`` (default 1e6 configurations,
best of 5). For each of forward, inverse and jacobian it prints the package's rate, the bare
numpy rate measured in the same run (the two alternate, so that a busy machine slows both
alike), and their ratio (target >= 0.7). The bare versions skip validation, error masks and
singularity checks; they produce the same arrays.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable

import numpy as np

from pipescan.kinematics.design import Design
from pipescan.kinematics.forward import forward
from pipescan.kinematics.inverse import inverse
from pipescan.kinematics.rates import jacobian


def bare_forward(d: Design, q: np.ndarray) -> np.ndarray:
    t1, t2, d3, t4 = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    g = t2 + t4
    c1, s1 = np.cos(t1), np.sin(t1)
    cg, sg = np.cos(g), np.sin(g)
    a = d.xk + d.a4
    rho = d.a1 + d3 * np.sin(t2) + (a * cg - d.yk * sg)
    out = np.empty(q.shape)
    out[..., 0] = rho * c1 - d.zk * s1
    out[..., 1] = rho * s1 + d.zk * c1
    out[..., 2] = d3 * np.cos(t2) + (-a * sg - d.yk * cg)
    out[..., 3] = g + d.phik
    return out


def bare_inverse(d: Design, x: np.ndarray) -> np.ndarray:
    X, Y, Z, phi = x[..., 0], x[..., 1], x[..., 2], x[..., 3]
    a = d.xk + d.a4
    v = np.sqrt(X * X + Y * Y - d.zk * d.zk)
    out = np.empty(x.shape)
    out[..., 0] = np.arctan2(Y * v - X * d.zk, X * v + Y * d.zk)
    g = phi - d.phik
    cg, sg = np.cos(g), np.sin(g)
    p = v - d.a1 - (a * cg - d.yk * sg)
    c = Z - (-a * sg - d.yk * cg)
    out[..., 1] = np.arctan2(p, c)
    out[..., 2] = np.sqrt(p * p + c * c)
    t4 = g - out[..., 1]
    out[..., 3] = t4 - 2.0 * math.pi * np.ceil((t4 - math.pi) / (2.0 * math.pi))
    return out


def bare_jacobian(d: Design, q: np.ndarray) -> np.ndarray:
    t1, t2, d3, t4 = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    g = t2 + t4
    a = d.xk + d.a4
    c1, s1 = np.cos(t1), np.sin(t1)
    c2, s2 = np.cos(t2), np.sin(t2)
    cg, sg = np.cos(g), np.sin(g)
    rg = a * cg - d.yk * sg
    zg = -a * sg - d.yk * cg
    rho = d.a1 + d3 * s2 + rg
    z = d3 * c2 + zg
    jac = np.zeros(q.shape + (4,))
    jac[..., 0, 0] = -(rho * s1 + d.zk * c1)
    jac[..., 0, 1] = z * c1
    jac[..., 0, 2] = s2 * c1
    jac[..., 0, 3] = zg * c1
    jac[..., 1, 0] = rho * c1 - d.zk * s1
    jac[..., 1, 1] = z * s1
    jac[..., 1, 2] = s2 * s1
    jac[..., 1, 3] = zg * s1
    jac[..., 2, 1] = d.a1 - rho
    jac[..., 2, 2] = c2
    jac[..., 2, 3] = -rg
    jac[..., 3, 1] = 1.0
    jac[..., 3, 3] = 1.0
    return jac


def best_times(
    ours: Callable[[], np.ndarray], bare: Callable[[], np.ndarray], repeats: int
) -> tuple[float, float]:
    """Best wall times [s] of ``ours`` and ``bare``, run alternately so that load hits both."""
    ours(), bare()  # warm up
    t_ours, t_bare = [], []
    for _ in range(repeats):
        for f, times in ((ours, t_ours), (bare, t_bare)):
            t0 = time.perf_counter()
            f()
            times.append(time.perf_counter() - t0)
    return min(t_ours), min(t_bare)


def main(argv: list[str]) -> int:
    n = int(float(argv[0])) if argv else 1_000_000
    repeats = int(argv[1]) if len(argv) > 1 else 5
    d = Design(yk=0.01)  # a non-zero yk, so that every term of the model is exercised
    rng = np.random.default_rng(0)
    q = np.column_stack(
        [
            rng.uniform(-7.0, 7.0, n),
            rng.uniform(1.2, 5.1, n),
            rng.uniform(0.05, 0.95, n),
            rng.uniform(-2.6, 2.6, n),
        ]
    )
    x = forward(d, q)
    # the two sides must agree before they are timed
    np.testing.assert_allclose(forward(d, q), bare_forward(d, q), rtol=0, atol=0)
    np.testing.assert_allclose(inverse(d, x), bare_inverse(d, x), rtol=0, atol=0)
    np.testing.assert_allclose(jacobian(d, q), bare_jacobian(d, q), rtol=0, atol=0)

    cases = [
        ("forward", lambda: forward(d, q), lambda: bare_forward(d, q)),
        ("inverse", lambda: inverse(d, x), lambda: bare_inverse(d, x)),
        ("jacobian", lambda: jacobian(d, q), lambda: bare_jacobian(d, q)),
    ]
    print(f"{n} configurations, best of {repeats}, numpy {np.__version__}")
    print(f"{'':10s} {'pipescan [M/s]':>15s} {'bare numpy [M/s]':>17s} {'ratio':>7s}")
    worst = math.inf
    for name, ours, bare in cases:
        t_ours, t_bare = best_times(ours, bare, repeats)
        ratio = t_bare / t_ours
        worst = min(worst, ratio)
        print(f"{name:10s} {n / t_ours / 1e6:15.2f} {n / t_bare / 1e6:17.2f} {ratio:7.2f}")
    print(f"worst ratio {worst:.2f} (target >= 0.70): {'ok' if worst >= 0.7 else 'MISSED'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
