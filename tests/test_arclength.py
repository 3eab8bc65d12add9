"""Tests of arc length, the parameter at arc length (three methods) and spacing of feet.

Every reference length comes from ``scipy.integrate.quad`` at ``epsrel = 1e-13`` (or a closed
form), never from the package's own quadrature.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from pipescan.errors import InputError
from pipescan.geometry.arclength import (
    ArcLengthMethod,
    Spacing,
    SpacingMode,
    arc_length,
    curve_length,
    is_closed,
    parameter_at_arc_length,
    spacing_parameters,
)
from pipescan.geometry.curves import (
    CircleArc,
    Curve,
    CylinderIntersection,
    Line,
    Reversed,
    RunPipeSection,
    Torus,
    TorusCircle,
)

EXACT, TAYLOR, EQUI = ArcLengthMethod.EXACT, ArcLengthMethod.TAYLOR, ArcLengthMethod.EQUIDISTANT
PAPER = CylinderIntersection(0.3, 0.35, -0.8, 0.0)
TORUS = Torus([0.0, 0.0, -0.35], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0], 0.45, 0.3)


def ref_length(curve: Curve, u0: float, u1: float) -> float:
    """Independent reference: adaptive Gauss-Kronrod (QUADPACK) at relative accuracy 1e-13."""
    if u1 == u0:
        return 0.0

    def speed(x: float) -> float:
        return float(np.linalg.norm(curve.d1(x)))

    val, _ = quad(speed, u0, u1, epsabs=0.0, epsrel=1e-13, limit=200)
    return float(val)


CURVES: dict[str, Curve] = {
    "paper_branch": PAPER,
    "branch_turned": CylinderIntersection(0.2, 0.5, -0.6, 0.7),
    "branch_tight": CylinderIntersection(0.3, 0.31, -0.8, -0.4),
    "line": Line([0.1, 0.2, -0.3], [0.4, -0.2, 0.9]),
    "circle": CircleArc([0.0, 0.0, -0.4], 0.3, [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
    "arc": CircleArc([0.1, 0.0, 0.2], 0.25, [1.0, 1.0, 0.0], [0.0, 0.3, 1.0], -1.0, 2.0),
    "torus_circle": TorusCircle(TORUS, 2.5, 0.0, np.pi / 2),
    "run_section": RunPipeSection(0.35, -0.8, 0.0, 0.6, 0.3, 0.4),
    "run_section_steep": RunPipeSection(0.35, -0.8, 0.0, 0.3, 0.3, 0.3649),
    "run_section_cos0": RunPipeSection(0.35, -0.8, 0.0, np.pi / 2, 0.3, 0.9),
    "reversed_section": Reversed(RunPipeSection(0.35, -0.8, 0.1, 0.6, 0.3, 0.4)),
    "reversed_branch": Reversed(CylinderIntersection(0.3, 0.35, -0.8, 0.2)),
}


# ---------------------------------------------------------------------------------------------
# arc_length


@pytest.mark.parametrize("name", sorted(CURVES))
def test_arc_length_matches_reference(name: str) -> None:
    c = CURVES[name]
    a, b = c.interval
    u0 = np.array([a, a + 0.3 * (b - a), a + 0.01 * (b - a)])
    u1 = np.array([b, a + 0.35 * (b - a), a + 0.9 * (b - a)])
    got = arc_length(c, u0, u1)
    ref = np.array([ref_length(c, x, y) for x, y in zip(u0, u1, strict=True)])
    np.testing.assert_allclose(got, ref, rtol=1e-12, atol=0)
    np.testing.assert_allclose(arc_length(c, u1, u0), -ref, rtol=1e-12)


@pytest.mark.parametrize("shape", [(), (4,), (2, 3, 2)])
def test_arc_length_batch_equals_loop(shape: tuple[int, ...]) -> None:
    rng = np.random.default_rng(7)
    u1 = rng.uniform(0, 2 * np.pi, size=shape)
    got = arc_length(PAPER, 0.3, u1)
    assert got.shape == shape
    loop = np.array([float(arc_length(PAPER, 0.3, x)) for x in np.ravel(u1)]).reshape(shape)
    np.testing.assert_allclose(got, loop, rtol=1e-13, atol=1e-15)


@pytest.mark.parametrize(
    "name", ["paper_branch", "branch_tight", "run_section", "arc", "reversed_branch"]
)
def test_arc_length_long_batches_short_and_multi_turn_intervals(name: str) -> None:
    # Long batches go through the cached cumulative table; short intervals keep their
    # relative accuracy and closed curves may span several turns.
    c = CURVES[name]
    a, b = c.interval
    rng = np.random.default_rng(5)
    steps = rng.choice([1e-9, 1e-6, 1e-3, 0.1, 0.9], size=40)
    if is_closed(c):
        u0 = rng.uniform(-10.0, 10.0, size=40)
        u1 = u0 + np.where(np.arange(40) % 5 == 0, 13.0, steps)
    else:
        u0 = rng.uniform(a, a + 0.5 * (b - a), size=40)
        u1 = u0 + steps * 0.5 * (b - a)
    got = arc_length(c, u0, u1)
    ref = np.array([ref_length(c, float(x), float(y)) for x, y in zip(u0, u1, strict=True)])
    np.testing.assert_allclose(got, ref, rtol=1e-12, atol=0)
    single = np.array([float(arc_length(c, x, y)) for x, y in zip(u0, u1, strict=True)])
    np.testing.assert_allclose(got, single, rtol=1e-12, atol=0)


def test_arc_length_near_the_side_of_the_run_pipe() -> None:
    # |Phi'| grows like 1/sqrt(distance to the side): the locally adaptive fallback copes.
    sec = RunPipeSection(0.35, -0.8, 0.0, 0.5, 0.3, 0.35 / np.cos(0.5) - 1e-6)
    a, b = sec.interval
    assert curve_length(sec) == pytest.approx(ref_length(sec, a, b), rel=1e-12)


def test_arc_length_zero_interval() -> None:
    assert float(arc_length(PAPER, 1.0, 1.0)) == 0.0


# ---------------------------------------------------------------------------------------------
# exact method


def _steps(remaining: float) -> np.ndarray:
    return np.concatenate([[0.0, 1e-4, 3e-4, 1e-3, 1e-2], np.linspace(0.0, remaining, 6)[1:]])


@pytest.mark.parametrize("name", sorted(CURVES))
def test_exact_error_below_1e10_m_from_1e4_m_to_the_full_curve(name: str) -> None:
    c = CURVES[name]
    a, b = c.interval
    for frac in (0.0, 0.37):
        u0 = a + frac * (b - a)
        remaining = curve_length(c) if is_closed(c) else ref_length(c, u0, b)
        s = _steps(remaining * (1 - 1e-13))
        u = parameter_at_arc_length(c, u0, s)
        assert np.all(np.diff(u) >= 0)
        err = [abs(ref_length(c, u0, float(x)) - si) for x, si in zip(u, s, strict=True)]
        assert max(err) <= 1e-10, (name, frac, max(err))


def test_exact_on_the_paper_case_many_targets_and_turns() -> None:
    perimeter = ref_length(PAPER, 0.0, 2 * np.pi)
    s = np.linspace(0.0, 2.5 * perimeter, 41)
    u = parameter_at_arc_length(PAPER, 0.4, s)
    for x, si in zip(u, s, strict=True):
        turns = math.floor((x - 0.4) / (2 * np.pi))
        here = ref_length(PAPER, 0.4, float(x) - 2 * np.pi * turns) + turns * perimeter
        assert abs(here - si) <= 1e-10


def test_exact_wraps_the_start_on_closed_curves() -> None:
    s = np.array([0.0, 0.1, 1.7])
    base = parameter_at_arc_length(PAPER, 0.3, s)
    for shift in (2 * np.pi, -2 * np.pi, 6 * np.pi):
        got = parameter_at_arc_length(PAPER, 0.3 + shift, s)
        np.testing.assert_allclose(got - shift, base, rtol=0, atol=1e-12)


@pytest.mark.parametrize("method", list(ArcLengthMethod))
@pytest.mark.parametrize("shape", [(), (5,), (2, 3, 2)])
def test_parameter_at_arc_length_batch_equals_loop(
    method: ArcLengthMethod, shape: tuple[int, ...]
) -> None:
    s = np.random.default_rng(11).uniform(0.0, 1.5, size=shape)
    got = parameter_at_arc_length(PAPER, 0.2, s, method=method, resolution=0.006)
    assert got.shape == shape
    loop = [
        float(parameter_at_arc_length(PAPER, 0.2, x, method=method, resolution=0.006))
        for x in np.ravel(s)
    ]
    np.testing.assert_allclose(got, np.reshape(loop, shape), rtol=0, atol=1e-12)


@st.composite
def curves_and_targets(draw):  # type: ignore[no-untyped-def]
    kind = draw(st.sampled_from(["branch", "section", "circle", "torus", "line"]))
    f = st.floats
    if kind == "branch":
        r1 = draw(f(0.05, 0.6))
        r2 = r1 * draw(f(1.02, 3.0))
        curve: Curve = CylinderIntersection(r1, r2, draw(f(-1.0, 0.0)), draw(f(-3.0, 3.0)))
    elif kind == "section":
        r2 = draw(f(0.1, 0.6))
        az = draw(f(-3.0, 3.0))
        side = r2 / max(abs(math.cos(az)), 1e-300)
        r0 = draw(f(0.0, 0.5)) * min(side, 10.0)
        r_end = r0 + draw(f(0.05, 0.95)) * (min(side, 10.0) * 0.97 - r0)
        curve = RunPipeSection(r2, -0.8, draw(f(-1.0, 1.0)), az, r0, r_end)
    elif kind == "circle":
        u0 = draw(f(-3.0, 3.0))
        curve = CircleArc(
            [0, 0, 0], draw(f(0.05, 1.0)), [1, 0, 0], [0, 1, 1], u0, u0 + draw(f(0.1, 6.0))
        )
    elif kind == "torus":
        curve = TorusCircle(TORUS, draw(f(-3.1, 3.1)), 0.0, draw(f(0.1, 3.0)))
    else:
        curve = Line([0, 0, 0], [draw(f(0.01, 2.0)), draw(f(-1.0, 1.0)), 0.3])
    if draw(st.booleans()):
        curve = Reversed(curve)
    a, b = curve.interval
    u_start = a + draw(f(0.0, 0.9)) * (b - a)
    frac = draw(f(0.0, 1.0))
    return curve, u_start, frac


@settings(
    max_examples=60, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)
@given(curves_and_targets())
def test_property_length_to_parameter_at_s_is_s(case) -> None:  # type: ignore[no-untyped-def]
    curve, u_start, frac = case
    _, b = curve.interval
    remaining = 1.3 * curve_length(curve) if is_closed(curve) else ref_length(curve, u_start, b)
    s = frac * remaining * (1 - 1e-12)
    u = float(parameter_at_arc_length(curve, u_start, s))
    if is_closed(curve):
        p = float(curve.period)
        turns = math.floor((u - u_start) / p)
        got = ref_length(curve, u_start, u - turns * p) + turns * ref_length(curve, 0.0, p)
    else:
        got = ref_length(curve, u_start, u)
    assert abs(got - s) <= 1e-10


# ---------------------------------------------------------------------------------------------
# equidistant and taylor


def test_equidistant_steps_are_d_over_r1() -> None:
    s = np.arange(5) * 0.03
    np.testing.assert_allclose(
        parameter_at_arc_length(PAPER, 0.25, s, method=EQUI), 0.25 + s / 0.3, rtol=0, atol=1e-15
    )
    sp = spacing_parameters(PAPER, 0.03, u_start=0.0, method=EQUI)
    np.testing.assert_allclose(np.diff(sp.params), 0.1, rtol=0, atol=1e-14)
    assert sp.count == 63  # 0, 0.1, ..., 6.2 < 2 pi


def _taylor_by_hand(curve: Curve, u: float, S: float, N: float) -> float:
    """Eq. 25 written out, step by step, with the remainder step (independent of the package)."""
    n = int(round(S / N)) if abs(S / N - round(S / N)) < 1e-9 else int(S // N)
    steps = [N] * n + ([S - n * N] if S - n * N > 1e-12 * N else [])
    for h in steps:
        t, a = curve.d1(u), curve.d2(u)
        g = math.sqrt(float(t @ t))
        u += (h - float(t @ a) / (2 * g**3) * h * h) / g
    return u


@pytest.mark.parametrize(("S", "N"), [(0.03, 0.006), (0.03, 0.007), (0.3, 0.011), (0.004, 0.006)])
def test_taylor_matches_eq_25_by_hand(S: float, N: float) -> None:
    got = float(parameter_at_arc_length(PAPER, 0.7, S, method=TAYLOR, resolution=N))
    assert got == pytest.approx(_taylor_by_hand(PAPER, 0.7, S, N), abs=1e-14)


def test_taylor_error_order_in_n() -> None:
    # Global error per unit length falls like N^2: fit the log-log slope.
    def err(S: float, N: float) -> float:
        u = float(parameter_at_arc_length(PAPER, 0.2, S, method=TAYLOR, resolution=N))
        return abs(ref_length(PAPER, 0.2, u) - S) / S

    for S, ns in [
        (0.3, [0.03, 0.015, 0.0075, 0.00375, 0.001875]),  # N divides S
        (0.29, [0.03, 0.017, 0.011, 0.007, 0.004]),  # with remainder steps
    ]:
        errs = [err(S, n) for n in ns]
        slope = np.polyfit(np.log(ns), np.log(errs), 1)[0]
        assert slope >= 1.9, slope  # measured 2.00 (paper: O(N^3) per step)


def test_taylor_spacing_is_foot_to_foot() -> None:
    sp = spacing_parameters(PAPER, 0.03, u_start=0.0, method=TAYLOR, resolution=0.006)
    u, feet = 0.0, [0.0]
    while True:
        u = _taylor_by_hand(PAPER, u, 0.03, 0.006)
        if u >= 2 * np.pi:
            break
        feet.append(u)
    np.testing.assert_allclose(sp.params, feet, rtol=0, atol=1e-12)


class _Exp(Curve):
    """``Phi(u) = (exp(5 u), 0, 0)`` on [0, 1]: speed grows fast, so eq. 25 can step backwards."""

    interval = (0.0, 1.0)
    period = None
    nominal_speed = 1.0

    def point(self, u):  # type: ignore[no-untyped-def]
        u = np.asarray(u, dtype=float)
        return np.stack([np.exp(5 * u), 0 * u, 0 * u], axis=-1)

    def d1(self, u):  # type: ignore[no-untyped-def]
        return 5 * self.point(u) * np.array([1.0, 0.0, 0.0])

    def d2(self, u):  # type: ignore[no-untyped-def]
        return 25 * self.point(u) * np.array([1.0, 0.0, 0.0])


def test_taylor_refuses_to_step_backwards() -> None:
    # Delta u = (x / 5)(1 - x / 2) with x = N exp(-5 u): no progress once N >= 2 exp(5 u).
    with pytest.raises(InputError, match=r"does not advance from u=0\.0 with a step of 3\.0 m"):
        parameter_at_arc_length(_Exp(), 0.0, 3.0, method=TAYLOR, resolution=3.0)
    with pytest.raises(InputError, match="resolution is too coarse"):
        spacing_parameters(_Exp(), 3.0, u_start=0.0, method=TAYLOR, resolution=3.0)
    u = float(parameter_at_arc_length(_Exp(), 0.0, 3.0, method=TAYLOR, resolution=1e-3))
    assert math.exp(5 * u) - 1.0 == pytest.approx(3.0, rel=1e-5)


def test_taylor_spacing_stops_before_the_side_of_the_run_pipe() -> None:
    side = 0.35 / math.cos(0.5)
    sec = RunPipeSection(0.35, -0.8, 0.0, 0.5, 0.3, side - 1e-5)
    exact = spacing_parameters(sec, 0.0201, u_start=0.3)
    for n in (0.0201, 0.005):
        sp = spacing_parameters(sec, 0.0201, u_start=0.3, method=TAYLOR, resolution=n)
        assert sp.count == exact.count and np.all(np.diff(sp.params) > 0)
        assert sp.params[-1] <= side - 1e-5


# ---------------------------------------------------------------------------------------------
# spacing


def test_fixed_spacing_full_turn() -> None:
    sp = spacing_parameters(PAPER, 0.03, u_start=0.5)
    assert isinstance(sp, Spacing) and sp.full_turn and sp.mode is SpacingMode.FIXED
    perimeter = ref_length(PAPER, 0.0, 2 * np.pi)
    m = math.ceil(perimeter / 0.03)
    assert sp.count == m and sp.gaps.size == m - 1
    gaps = [
        ref_length(PAPER, float(x), float(y))
        for x, y in zip(sp.params[:-1], sp.params[1:], strict=True)
    ]
    np.testing.assert_allclose(gaps, 0.03, rtol=0, atol=1e-10)
    np.testing.assert_allclose(sp.gaps, gaps, rtol=0, atol=1e-12)
    closing = ref_length(PAPER, float(sp.params[-1]), 0.5 + 2 * np.pi)
    assert sp.closing_gap == pytest.approx(closing, abs=1e-12)
    assert sp.closing_gap == pytest.approx(perimeter - (m - 1) * 0.03, abs=1e-10)
    assert 0 < sp.closing_gap <= 0.03
    assert sp.e_abs <= 1e-10 and sp.e_rel_pct == pytest.approx(100 * sp.e_abs / 0.03)
    assert sp.params[0] == 0.5 and sp.length == pytest.approx(perimeter, rel=1e-13)
    with pytest.raises(ValueError):
        sp.params[0] = 1.0  # read-only


@pytest.mark.parametrize("method", list(ArcLengthMethod))
def test_even_spacing_closes_evenly(method: ArcLengthMethod) -> None:
    sp = spacing_parameters(
        PAPER, 0.03, u_start=0.0, mode=SpacingMode.EVEN, method=method, resolution=0.006
    )
    perimeter = ref_length(PAPER, 0.0, 2 * np.pi)
    n = math.ceil(perimeter / 0.03)
    assert sp.d == pytest.approx(perimeter / n, rel=1e-12) and sp.d <= 0.03
    if method is EXACT:
        assert sp.count == n
        assert sp.closing_gap == pytest.approx(sp.d, abs=1e-10)
        assert sp.e_abs <= 1e-10


def test_spacing_of_an_exact_multiple() -> None:
    circle = CircleArc([0, 0, 0], 0.3, [1, 0, 0], [0, 1, 0])
    d = 2 * np.pi * 0.3 / 10
    for mode in SpacingMode:
        sp = spacing_parameters(circle, d, u_start=0.0, mode=mode)
        assert sp.count == 10
        assert sp.closing_gap == pytest.approx(d, abs=1e-12)
        np.testing.assert_allclose(sp.params, np.arange(10) * 0.2 * np.pi, atol=1e-12)


def test_partial_span_and_open_curves() -> None:
    sp = spacing_parameters(PAPER, 0.03, u_start=1.0, span=1.0)
    length = ref_length(PAPER, 1.0, 2.0)
    assert not sp.full_turn
    assert sp.count == math.floor(length / 0.03) + 1
    assert sp.closing_gap == pytest.approx(length - (sp.count - 1) * 0.03, abs=1e-10)
    even = spacing_parameters(PAPER, 0.03, u_start=1.0, span=1.0, mode=SpacingMode.EVEN)
    assert even.params[-1] == pytest.approx(2.0, abs=1e-12) and even.closing_gap < 1e-12
    np.testing.assert_allclose(even.gaps, length / math.ceil(length / 0.03), atol=1e-10)
    line = Line([0, 0, 0], [1.0, 0, 0])
    sp = spacing_parameters(line, 0.3, u_start=0.05)
    np.testing.assert_allclose(sp.params, [0.05, 0.35, 0.65, 0.95], atol=1e-12)
    assert sp.closing_gap == pytest.approx(0.05, abs=1e-12)
    sec = CURVES["run_section"]
    for method in ArcLengthMethod:
        sp = spacing_parameters(sec, 0.01, u_start=0.3, method=method, resolution=0.002)
        assert sp.params[-1] <= 0.4 + 1e-12 and np.all(np.diff(sp.params) > 0)


def test_paper_case_spacing_errors_by_method() -> None:
    figures = {
        m: spacing_parameters(PAPER, 0.03, u_start=0.0, method=m, resolution=0.006)
        for m in ArcLengthMethod
    }
    for m, sp in figures.items():
        gaps = [
            ref_length(PAPER, float(x), float(y))
            for x, y in zip(sp.params[:-1], sp.params[1:], strict=True)
        ]
        assert sp.e_abs == pytest.approx(np.max(np.abs(np.subtract(gaps, 0.03))), abs=1e-12), m
    assert figures[EXACT].e_abs < 1e-10 < figures[TAYLOR].e_abs < figures[EQUI].e_abs


# ---------------------------------------------------------------------------------------------
# bad input


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: parameter_at_arc_length(PAPER, 0.0, -0.1), r"s = -0\.1 m must be >= 0"),
        (
            lambda: parameter_at_arc_length(PAPER, 0.0, [0.1, -1.0]),
            r"s\[1\] = -1\.0 m must be >= 0",
        ),
        (lambda: parameter_at_arc_length(PAPER, 0.0, [0.1, np.nan]), r"s\[1\] = .*must be finite"),
        (lambda: parameter_at_arc_length(PAPER, np.inf, 0.1), "u_start must be a finite number"),
        (lambda: parameter_at_arc_length(PAPER, "x", 0.1), "u_start must be a finite number"),
        (lambda: parameter_at_arc_length(CURVES["line"], 5.0, 0.1), r"u_start=5\.0 lies outside"),
        (lambda: parameter_at_arc_length(CURVES["line"], -0.1, 0.1), "lies outside"),
        (
            lambda: parameter_at_arc_length(CURVES["line"], 0.0, [0.1, 9.0]),
            r"target 9\.0 m runs past the end",
        ),
        (
            lambda: parameter_at_arc_length(
                CURVES["run_section"], 0.3, 1.0, method=TAYLOR, resolution=0.01
            ),
            "runs past the end",
        ),
        (
            lambda: parameter_at_arc_length(CURVES["arc"], 0.0, 10.0, method=EQUI),
            "runs past the end",
        ),
        (
            lambda: parameter_at_arc_length(PAPER, 0.0, 0.1, method=TAYLOR),
            "resolution .* is required",
        ),
        (
            lambda: parameter_at_arc_length(PAPER, 0.0, 0.1, method=TAYLOR, resolution=0.0),
            "resolution must be > 0",
        ),
        (
            lambda: parameter_at_arc_length(PAPER, 0.0, 0.1, method=TAYLOR, resolution=np.nan),
            "resolution must be a finite",
        ),
        (
            lambda: parameter_at_arc_length(PAPER, 0.0, 0.1, method="exact"),
            "method must be an ArcLengthMethod",
        ),
        (
            lambda: parameter_at_arc_length(PAPER, 0.0, 100.0, method=TAYLOR, resolution=1e-5),
            "Taylor steps",
        ),
        (lambda: arc_length(PAPER, 0.0, 1.0, rtol=0.0), "rtol must be > 0"),
        (lambda: arc_length(PAPER, 0.0, 1.0, rtol=0.1), "rtol must be <= 1e-3"),
        (lambda: arc_length(PAPER, 0.0, np.nan), "u1 must be finite"),
        (lambda: arc_length(CURVES["line"], 0.0, 3.0), r"u1=3\.0 lies outside"),
        (lambda: arc_length(PAPER, [0.0, 1.0], [1.0, 2.0, 3.0]), "broadcastable"),
        (lambda: spacing_parameters(PAPER, 0.0, u_start=0.0), "spacing d must be > 0"),
        (lambda: spacing_parameters(PAPER, np.nan, u_start=0.0), "spacing d must be a finite"),
        (
            lambda: spacing_parameters(PAPER, 0.03, u_start=0.0, method=TAYLOR),
            "resolution .* is required",
        ),
        (
            lambda: spacing_parameters(PAPER, 0.03, u_start=0.0, method=TAYLOR, resolution=0.04),
            r"resolution N=0\.04 m must not exceed the spacing d=0\.03 m",
        ),
        (
            lambda: spacing_parameters(PAPER, 0.03, u_start=0.0, span=7.0),
            "must not exceed one period",
        ),
        (lambda: spacing_parameters(PAPER, 0.03, u_start=0.0, span=-1.0), "span must be > 0"),
        (
            lambda: spacing_parameters(CURVES["line"], 0.03, u_start=0.0, span=5.0),
            "runs past the end",
        ),
        (
            lambda: spacing_parameters(CURVES["line"], 0.03, u_start=CURVES["line"].length),
            "nothing to space",
        ),
        (lambda: spacing_parameters(PAPER, 1e-7, u_start=0.0), "more than 1000000 feet"),
        (
            lambda: spacing_parameters(PAPER, 0.03, u_start=0.0, mode="even"),
            "mode must be a SpacingMode",
        ),
        (lambda: spacing_parameters(PAPER, 0.03, u_start=0.0, method="taylor"), "method must be"),
    ],
)
def test_bad_input_raises(call, match: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(InputError, match=match):
        call()


@pytest.mark.parametrize("mode", [SpacingMode.FIXED, SpacingMode.EVEN])
def test_spacing_longer_than_a_closed_curve_leaves_one_foot(mode):
    """d far beyond the perimeter: one foot (one sweep), the whole perimeter as the closing gap."""
    curve = CylinderIntersection(0.3, 0.35, -0.8, 0.0)
    perimeter = quad(lambda u: np.linalg.norm(curve.d1(u)), 0.0, 2 * np.pi, epsabs=0, epsrel=1e-13)[
        0
    ]
    for d in (10.0, 1e12):
        sp = spacing_parameters(curve, d, u_start=0.5, mode=mode)
        assert np.asarray(sp.params).shape == (1,)
        assert float(sp.params[0]) == 0.5
        assert abs(float(sp.closing_gap) - perimeter) < 1e-9
