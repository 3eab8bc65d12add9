"""Tests of the curve primitives: derivatives, closed-form and independent arc lengths, errors."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.special import ellipe, ellipeinc

from pipescan.errors import InputError
from pipescan.geometry.arclength import arc_length, curve_length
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

TORUS = Torus([0.1, -0.2, -0.35], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0], 0.45, 0.3)


def _curves() -> dict[str, Curve]:
    return {
        "line": Line([0.1, 0.2, -0.3], [0.4, -0.2, 0.9]),
        "circle": CircleArc([0.0, 0.0, -0.4], 0.3, [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        "arc_tilted": CircleArc([0.1, 0.0, 0.2], 0.25, [1.0, 1.0, 0.0], [0.0, 0.3, 1.0], -1.0, 2.0),
        "torus_circle": TorusCircle(TORUS, 0.7, 0.0, np.pi / 2),
        "branch": CylinderIntersection(0.3, 0.35, -0.8, 0.0),
        "branch_turned": CylinderIntersection(0.2, 0.5, -0.6, 0.7),
        "branch_tight": CylinderIntersection(0.3, 0.31, -0.8, -0.4),
        "run_section": RunPipeSection(0.35, -0.8, 0.0, 0.6, 0.3, 0.4),
        "run_section_turned": RunPipeSection(0.5, -0.6, 0.3, 2.5, 0.2, 0.55),
        "run_section_cos0": RunPipeSection(0.35, -0.8, 0.0, np.pi / 2, 0.3, 0.9),
        "reversed_branch": Reversed(CylinderIntersection(0.3, 0.35, -0.8, 0.2)),
        "reversed_section": Reversed(RunPipeSection(0.35, -0.8, 0.1, 0.6, 0.3, 0.4)),
    }


CURVES = _curves()


def _sample(curve: Curve, n: int = 11) -> np.ndarray:
    a, b = curve.interval
    return np.linspace(a + 0.01 * (b - a), b - 0.01 * (b - a), n)


def _richardson(f, u: np.ndarray, h: float) -> np.ndarray:
    """Central difference with one Richardson step: error O(h^4)."""
    d_h = (f(u + h) - f(u - h)) / (2 * h)
    d_2h = (f(u + 2 * h) - f(u - 2 * h)) / (4 * h)
    return (4 * d_h - d_2h) / 3


@pytest.mark.parametrize("name", sorted(CURVES))
def test_first_derivative_matches_finite_differences(name: str) -> None:
    c = CURVES[name]
    u = _sample(c)
    h = 2e-4 * (c.interval[1] - c.interval[0])
    fd = _richardson(c.point, u, h)
    np.testing.assert_allclose(c.d1(u), fd, rtol=0, atol=1e-8 * np.abs(fd).max())


@pytest.mark.parametrize("name", sorted(CURVES))
def test_second_derivative_matches_finite_differences(name: str) -> None:
    c = CURVES[name]
    u = _sample(c)
    h = 2e-4 * (c.interval[1] - c.interval[0])
    fd = _richardson(c.d1, u, h)
    np.testing.assert_allclose(c.d2(u), fd, rtol=0, atol=1e-7 * max(np.abs(fd).max(), 1.0))


@pytest.mark.parametrize("name", sorted(CURVES))
@pytest.mark.parametrize("shape", [(), (5,), (2, 3, 4)])
def test_batch_equals_loop(name: str, shape: tuple[int, ...]) -> None:
    c = CURVES[name]
    a, b = c.interval
    u = np.random.default_rng(3).uniform(a, b, size=shape)
    for f in (c.point, c.d1, c.d2):
        out = f(u)
        assert out.shape == shape + (3,)
        loop = np.array([f(float(x)) for x in np.ravel(u)]).reshape(shape + (3,))
        np.testing.assert_allclose(out, loop, rtol=0, atol=1e-15)


def test_line_and_circle_lengths_closed_form() -> None:
    line = CURVES["line"]
    exact = float(np.linalg.norm(np.subtract([0.4, -0.2, 0.9], [0.1, 0.2, -0.3])))
    assert curve_length(line) == pytest.approx(exact, rel=1e-14)
    assert line.length == pytest.approx(exact, rel=1e-15)
    assert curve_length(CURVES["circle"]) == pytest.approx(2 * np.pi * 0.3, rel=1e-13)
    assert curve_length(CURVES["arc_tilted"]) == pytest.approx(3.0 * 0.25, rel=1e-13)
    u0 = np.array([0.1, -0.5, 1.0])
    u1 = np.array([0.4, 1.9, 1.5])
    np.testing.assert_allclose(
        arc_length(CURVES["arc_tilted"], u0, u1), 0.25 * (u1 - u0), rtol=1e-13
    )


def test_torus_circle_length_closed_form() -> None:
    tc = CURVES["torus_circle"]
    radius = 0.45 + 0.3 * np.cos(0.7)
    assert tc.radius == pytest.approx(radius, rel=1e-15)
    assert curve_length(tc) == pytest.approx(radius * np.pi / 2, rel=1e-13)
    # Its points lie on the torus at the stated tube azimuth.
    theta = _sample(tc)
    p = tc.point(theta) - TORUS.centre
    ring = np.hypot(p @ TORUS.e1, p @ TORUS.e2)
    np.testing.assert_allclose(np.hypot(ring - 0.45, p @ TORUS.e3), 0.3, atol=1e-15)


def _section_length_elliptic(r2: float, azimuth: float, r0: float, r1: float) -> float:
    """Length of the run-pipe section between radial distances r0 < r1 from elliptic integrals.

    The section is the ellipse r = (r2/c) sin(psi), z - z0k = r2 cos(psi) with c = |cos(azimuth)|;
    |dPhi/dpsi| = (r2/c) sqrt(1 - m sin^2 psi), m = 1 - c^2, so s = (r2/c) [E(psi1|m) - E(psi0|m)].
    """
    c = abs(np.cos(azimuth))
    m = 1.0 - c * c
    psi0, psi1 = np.arcsin(r0 * c / r2), np.arcsin(r1 * c / r2)
    return float((r2 / c) * (ellipeinc(psi1, m) - ellipeinc(psi0, m)))


@pytest.mark.parametrize(
    ("r2", "azimuth", "r0", "r1"),
    [
        (0.35, 0.6, 0.3, 0.4),
        (0.35, 0.0, 0.3, 0.34),
        (0.5, 2.5, 0.2, 0.55),
        (0.35, 1.2, 0.0, 0.9),
        (0.35, -1.5, 0.3, 4.0),
    ],
)
def test_run_pipe_section_length_matches_incomplete_elliptic_integral(
    r2: float, azimuth: float, r0: float, r1: float
) -> None:
    c = RunPipeSection(r2, -0.8, 0.3, azimuth, r0, r1)
    ref = _section_length_elliptic(r2, azimuth, r0, r1)
    assert curve_length(c) == pytest.approx(ref, rel=1e-12)


def test_run_pipe_section_quarter_matches_complete_elliptic_integral() -> None:
    # From r = 0 to just short of the side, plus the (vertical, radius r2) tail: a quarter of
    # the ellipse, (r2/c) E(m).
    r2, az = 0.35, 0.8
    c = np.cos(az)
    side = r2 / c
    r_end = side * (1.0 - 1e-8)
    sec = RunPipeSection(r2, -0.8, 0.0, az, 0.0, r_end)
    x = r_end * c / r2
    psi_gap = np.arccos(x)  # pi/2 - psi1, about 1.4e-4
    tail = r2 * psi_gap  # |dPhi/dpsi| = r2 at psi = pi/2; the tail is O(psi_gap^3) off
    quarter = (r2 / c) * ellipe(1.0 - c * c)
    assert curve_length(sec) + tail == pytest.approx(quarter, abs=1e-10)


@pytest.mark.parametrize("azimuth", [np.pi / 2, -np.pi / 2, 3 * np.pi / 2])
def test_run_pipe_section_is_a_line_at_cos_zero(azimuth: float) -> None:
    sec = RunPipeSection(0.35, -0.8, 0.2, azimuth, 0.3, 5.0)
    assert sec.side_radius > 1e15
    r = np.linspace(0.3, 5.0, 9)
    p = sec.point(r)
    np.testing.assert_allclose(p[:, 2], -0.8 + 0.35, atol=1e-15)
    np.testing.assert_allclose(np.hypot(p[:, 0], p[:, 1]), r, rtol=1e-15)
    np.testing.assert_allclose(sec.d2(r), 0.0, atol=1e-30)
    assert curve_length(sec) == pytest.approx(4.7, rel=1e-14)


def test_run_pipe_section_exactly_zero_cosine() -> None:
    # An exactly zero cosine cannot come from np.cos of a float azimuth; force it via k = 0.
    class ZeroCos(RunPipeSection):
        def _k(self) -> float:
            return 0.0

        @property
        def side_radius(self) -> float:
            return float("inf")

    sec = ZeroCos(0.35, -0.8, 0.0, np.pi / 2, 0.0, 2.0)
    r = np.linspace(0.0, 2.0, 5)
    assert np.all(np.isfinite(sec.d2(r)))
    np.testing.assert_allclose(sec.d1(r)[:, 2], 0.0, atol=0)
    assert curve_length(sec) == pytest.approx(2.0, rel=1e-15)


def test_run_pipe_section_lies_on_the_run_pipe() -> None:
    r2, z0k, gamma = 0.5, -0.6, 0.3
    sec = CURVES["run_section_turned"]
    p = sec.point(_sample(sec))
    axis = np.array([-np.sin(gamma), np.cos(gamma), 0.0])  # Rz(gamma) y0
    rel = p - np.array([0.0, 0.0, z0k])
    radial = rel - np.outer(rel @ axis, axis)
    np.testing.assert_allclose(np.linalg.norm(radial, axis=1), r2, rtol=1e-14)


def _branch_speed(r1: float, r2: float, u: np.ndarray) -> np.ndarray:
    """|dPhi/du| of eq. 19 derived by hand: r1^2 + (r1^2 sin(2u) / (2 w))^2, w the z offset."""
    w = np.sqrt(r2**2 - r1**2 * np.cos(u) ** 2)
    return np.sqrt(r1**2 + (0.5 * r1**2 * np.sin(2 * u) / w) ** 2)


@pytest.mark.parametrize(("r1", "r2"), [(0.3, 0.35), (0.2, 0.5), (0.3, 0.31), (0.1, 0.1001)])
def test_branch_perimeter_matches_periodic_trapezoid(r1: float, r2: float) -> None:
    # The trapezoid rule on a periodic analytic integrand converges exponentially; compare two
    # resolutions to show it has converged, then against the package.
    def trap(n: int) -> float:
        u = np.arange(n) * (2 * np.pi / n)
        return float(_branch_speed(r1, r2, u).sum() * (2 * np.pi / n))

    ref = trap(1 << 16)
    assert abs(ref - trap(1 << 15)) < 1e-14
    c = CylinderIntersection(r1, r2, -0.8, 0.4)
    assert curve_length(c) == pytest.approx(ref, rel=1e-13)
    quad_ref, _ = quad(
        lambda x: _branch_speed(r1, r2, x), 0, 2 * np.pi, epsabs=0, epsrel=1e-13, limit=400
    )
    assert ref == pytest.approx(quad_ref, rel=1e-12)


def test_branch_centreline_lies_on_both_cylinders() -> None:
    r1, r2, z0k, gamma = 0.2, 0.5, -0.6, 0.7
    c = CURVES["branch_turned"]
    p = c.point(np.linspace(0, 2 * np.pi, 17))
    np.testing.assert_allclose(np.hypot(p[:, 0], p[:, 1]), r1, rtol=1e-15)
    axis = np.array([-np.sin(gamma), np.cos(gamma), 0.0])
    rel = p - np.array([0.0, 0.0, z0k])
    radial = rel - np.outer(rel @ axis, axis)
    np.testing.assert_allclose(np.linalg.norm(radial, axis=1), r2, rtol=1e-14)
    # u = 0 points along Rz(gamma) x0, at the saddle's lowest point.
    np.testing.assert_allclose(c.point(0.0)[:2], r1 * np.array([np.cos(gamma), np.sin(gamma)]))
    assert c.point(0.0)[2] == pytest.approx(z0k + np.sqrt(r2**2 - r1**2))


def test_reversed_traverses_backwards() -> None:
    base = CURVES["run_section"]
    rev = Reversed(base)
    a, b = base.interval
    u = _sample(base)
    np.testing.assert_allclose(rev.point(u), base.point(a + b - u))
    np.testing.assert_allclose(rev.point(a), base.point(b))
    assert curve_length(rev) == pytest.approx(curve_length(base), rel=1e-13)


@pytest.mark.parametrize(
    ("factory", "match"),
    [
        (lambda: CylinderIntersection(0.3, 0.3, -0.8), "equal tee"),
        (lambda: CylinderIntersection(0.4, 0.3, -0.8), "r1 < r2"),
        (lambda: CylinderIntersection(-0.3, 0.35, -0.8), "r1 must be"),
        (lambda: CylinderIntersection(0.3, 0.35, float("nan")), "finite"),
        (lambda: RunPipeSection(0.35, -0.8, 0.0, 0.0, 0.3, 0.35), "side of the run pipe"),
        (lambda: RunPipeSection(0.35, -0.8, 0.0, 0.5, 0.3, 0.2), "r_start < r_end"),
        (
            lambda: RunPipeSection(0.35, -0.8, 0.0, float("inf"), 0.3, 0.32),
            "azimuth must be finite",
        ),
        (lambda: Line([0, 0, 0], [0, 0, 0]), "zero-length"),
        (lambda: Line([0, 0], [0, 0, 1]), "3 finite numbers"),
        (lambda: CircleArc([0, 0, 0], 0.0, [1, 0, 0], [0, 1, 0]), "radius must be"),
        (lambda: CircleArc([0, 0, 0], 1.0, [1, 0, 0], [2, 0, 0]), "parallel"),
        (lambda: CircleArc([0, 0, 0], 1.0, [1, 0, 0], [0, 1, 0], 1.0, 0.5), "u0 < u1"),
        (lambda: Torus([0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], 0.3, 0.3), "exceed"),
        (lambda: Torus([0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 0, 1], 0.45, 0.3), "orthogonal"),
        (lambda: TorusCircle(TORUS, 0.0, 1.0, 1.0), "theta0 < theta1"),
    ],
)
def test_bad_curve_parameters_raise(factory, match: str) -> None:
    with pytest.raises(InputError, match=match):
        factory()


def test_non_finite_parameter_raises() -> None:
    with pytest.raises(InputError, match="finite"):
        CURVES["branch"].point([0.0, float("nan")])
