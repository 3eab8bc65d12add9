"""Sweep geometries and weld coordinates: the normal geodesic sweeps of the tee, their parallel
curves, and the surface distance of points to the weld line.

References are independent of the code under test: the tee's cylinders are unrolled here by
hand (axial position and angle about the axis), distances to the weld are brute-force minima
over dense points of the centreline of eq. 19 unrolled the same way, arc lengths come from
``scipy.integrate.quad`` and derivatives from central differences.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.integrate import quad, solve_ivp

from pipescan.errors import ParameterError
from pipescan.geometry.curves import CylinderIntersection
from pipescan.geometry.welds import (
    BranchWeld,
    CircumferentialWeld,
    ElbowWeld,
    LongitudinalWeld,
    Side,
    SweepGeometry,
    Weld,
)
from pipescan.geometry.welds.base import check_geometry

NORMAL, PAPER = SweepGeometry.NORMAL, SweepGeometry.PAPER


# --------------------------------------------------------------------------------------------
# references written out here


def unroll(weld: BranchWeld, side: Side, p: np.ndarray) -> np.ndarray:
    """(along, around) [m] of points on the side's cylinder, by hand."""
    c, s = math.cos(weld.gamma), math.sin(weld.gamma)
    if side is Side.BRANCH:
        return np.stack([p[..., 2], weld.r1 * np.arctan2(p[..., 1], p[..., 0])], axis=-1)
    along = -s * p[..., 0] + c * p[..., 1]
    across = c * p[..., 0] + s * p[..., 1]
    beta = np.arctan2(p[..., 2] - weld.z0k, across)
    beta = np.where(beta < -0.5 * np.pi, beta + 2 * np.pi, beta)  # within half a turn of the top
    return np.stack([along, weld.r2 * beta], axis=-1)


def brute_distance(weld: BranchWeld, side: Side, p: np.ndarray, n: int = 200_000):
    """(distance, weld parameter) to the nearest of ``n`` centreline points, on the unrolled
    cylinder, refined by a parabola through the three best samples."""
    u = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    ref = unroll(weld, side, CylinderIntersection(weld.r1, weld.r2, weld.z0k, weld.gamma).point(u))
    period = 2 * np.pi * weld.r1 if side is Side.BRANCH else None
    out_d, out_u = [], []
    for q in unroll(weld, side, np.atleast_2d(p)):
        diff = q - ref
        if period is not None:
            diff[:, 1] -= period * np.rint(diff[:, 1] / period)
        d2 = np.sum(diff**2, axis=1)
        i = int(np.argmin(d2))
        a, b, c = d2[i - 1], d2[i], d2[(i + 1) % n]
        shift = 0.5 * (a - c) / (a - 2 * b + c)
        h = u[1] - u[0]
        out_d.append(math.sqrt(max(b - 0.25 * (a - c) * shift, 0.0)))
        out_u.append(u[i] + shift * h)
    return np.array(out_d), np.array(out_u)


def fd(f, x: float, h: float = 1e-5) -> np.ndarray:
    return (f(x + h) - f(x - h)) / (2 * h)


def on_cylinder(weld: BranchWeld, side: Side, p: np.ndarray) -> np.ndarray:
    return weld.surface(side).distance(p)


tees = st.tuples(
    st.floats(0.1, 0.4),  # r1
    st.floats(1.05, 2.0),  # r2 / r1
    st.floats(-1.0, 0.0),  # z0k
    st.floats(-np.pi, np.pi),  # gamma
).map(lambda a: BranchWeld(r1=a[0], r2=a[0] * a[1], z0k=a[2], gamma=a[3]))

SLOW = settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])


# --------------------------------------------------------------------------------------------
# the choice


def test_sweep_geometry_words_and_refusal():
    assert [g.value for g in SweepGeometry] == ["normal", "paper"]
    assert check_geometry("normal") is NORMAL and check_geometry(PAPER) is PAPER
    with pytest.raises(ParameterError, match=r"ScanSpec\.sweep_geometry = 'skew': must be one"):
        check_geometry("skew")
    with pytest.raises(ParameterError, match="sweep_geometry"):
        BranchWeld().sweep(Side.RUN, 0.3, 0.0, 0.1, geometry="skew")  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("weld", "side"),
    [
        (CircumferentialWeld(), Side.ABOVE),
        (CircumferentialWeld(), Side.BELOW),
        (LongitudinalWeld(), Side.CCW),
        (ElbowWeld(), Side.PIPE),
        (ElbowWeld(), Side.ELBOW),
        (BranchWeld(gamma=0.4), Side.RUN),
        (BranchWeld(gamma=0.4), Side.BRANCH),
    ],
)
def test_the_paper_geometry_is_the_default_and_the_other_welds_are_the_same_in_both(weld, side):
    foot = weld.default_start + 0.3
    x = np.linspace(0.0, 1.0, 7)
    a = weld.sweep(side, foot, 0.01, 0.05)
    b = weld.sweep(side, foot, 0.01, 0.05, geometry=PAPER)
    p0, p1 = (s.curve.point(s.curve.interval[0] + x * np.ptp(s.curve.interval)) for s in (a, b))
    np.testing.assert_array_equal(p0, p1)
    oc = weld.offset_curve(side, 0.03, foot, foot + 0.2)
    np.testing.assert_array_equal(
        oc.point(foot + 0.2 * x),
        weld.offset_curve(side, 0.03, foot, foot + 0.2, geometry=PAPER).point(foot + 0.2 * x),
    )
    if not isinstance(weld, BranchWeld):
        n = weld.sweep(side, foot, 0.01, 0.05, geometry=NORMAL)
        p2 = n.curve.point(n.curve.interval[0] + x * np.ptp(n.curve.interval))
        np.testing.assert_array_equal(p0, p2)


# --------------------------------------------------------------------------------------------
# normal sweeps of the tee


@SLOW
@given(tees, st.floats(0.0, 2 * np.pi), st.sampled_from([Side.RUN, Side.BRANCH]))
def test_normal_sweeps_are_unit_speed_geodesics_leaving_the_weld_at_right_angles(weld, foot, side):
    reach = min(0.8 * weld.normal_reach(side, 0.0, 2 * np.pi)[0], 0.5 * weld.r1)
    sweep = weld.sweep(side, foot, 0.0, reach, geometry=NORMAL)
    curve = sweep.curve
    s = np.linspace(0.0, reach, 9)
    p = curve.point(s)
    assert np.max(np.abs(on_cylinder(weld, side, p))) < 1e-12
    np.testing.assert_allclose(p[0], weld.centreline.point(foot), atol=1e-13)
    # Perpendicular to the weld at the foot, tangent to the surface, and pointing away.
    tangent = weld.centreline.d1(foot)
    d = curve.d1(0.0)
    assert abs(np.dot(tangent, d)) / np.linalg.norm(tangent) < 1e-12
    assert abs(np.dot(d, weld.surface(side).inward_normal(p[0]))) < 1e-12
    if side is Side.BRANCH:
        assert np.all(np.diff(p[:, 2]) > 0.0)  # up the branch pipe, away from the run pipe
    else:
        # away from the branch pipe: outside it, or below the run pipe's axis
        outside = np.hypot(p[1:, 0], p[1:, 1]) > weld.r1
        assert np.all(outside | (p[1:, 2] < weld.z0k))
        assert np.hypot(*curve.d1(0.0)[:2]) > 0.0 and np.dot(curve.d1(0.0)[:2], p[0, :2]) > 0.0
    # Unit speed, length by quadrature, offset map v = arc length.
    np.testing.assert_allclose(np.linalg.norm(curve.d1(s), axis=-1), 1.0, atol=1e-13)
    length = quad(lambda x: float(np.linalg.norm(curve.d1(x))), 0.0, reach, epsrel=1e-12)[0]
    assert abs(length - curve.length) < 1e-11 and curve.length == pytest.approx(reach)
    np.testing.assert_allclose(sweep.offset(s), s, atol=1e-15)
    # Derivatives by central differences.
    for x in (0.3 * reach, 0.7 * reach):
        np.testing.assert_allclose(curve.d1(x), fd(curve.point, x), atol=1e-9)
        np.testing.assert_allclose(curve.d2(x), fd(curve.d1, x), atol=1e-8)
    # The geodesic distance from the weld is the offset (brute force on the unrolled cylinder).
    dist, u = brute_distance(weld, side, p[1:])
    np.testing.assert_allclose(dist, s[1:], atol=2e-9)
    np.testing.assert_allclose(np.angle(np.exp(1j * (u - foot))), 0.0, atol=1e-6)


def test_a_backward_normal_sweep_runs_to_the_weld():
    weld = BranchWeld()
    out = weld.sweep(Side.RUN, 0.7, 0.02, 0.1, geometry=NORMAL)
    back = weld.sweep(Side.RUN, 0.7, 0.1, 0.02, geometry=NORMAL)
    a, b = back.curve.interval
    np.testing.assert_allclose(back.curve.point(a), out.curve.point(0.1), atol=1e-15)
    np.testing.assert_allclose(back.offset(np.array([a, b])), [0.1, 0.02], atol=1e-15)


@SLOW
@given(tees, st.floats(0.0, 2 * np.pi), st.sampled_from([Side.RUN, Side.BRANCH]))
def test_normal_offset_curves_are_the_sweep_ends_at_distance_v(weld, w0, side):
    v = min(0.7 * weld.normal_reach(side, 0.0, 2 * np.pi)[0], 0.4 * weld.r1)
    curve = weld.offset_curve(side, v, w0, w0 + 1.5, geometry=NORMAL)
    w = w0 + np.linspace(0.0, 1.5, 7)
    p = curve.point(w)
    assert np.max(np.abs(on_cylinder(weld, side, p))) < 1e-12
    ends = np.array([weld.sweep(side, x, 0.0, v, geometry=NORMAL).curve.point(v) for x in w])
    np.testing.assert_allclose(p, ends, atol=1e-13)
    dist, _ = brute_distance(weld, side, p)
    np.testing.assert_allclose(dist, v, atol=2e-9)
    for x in w[1:-1:2]:
        np.testing.assert_allclose(curve.d1(x), fd(curve.point, x), atol=2e-9)
        np.testing.assert_allclose(curve.d2(x), fd(curve.d1, x), atol=2e-8)


def test_normal_offsets_are_refused_where_the_parallel_curves_would_fold_or_wrap():
    weld = BranchWeld()
    # Branch side: the valley at u = 0 has radius of curvature sqrt(r2^2 - r1^2) on V1.
    radius = math.sqrt(weld.r2**2 - weld.r1**2)
    limit, _ = weld.normal_reach(Side.BRANCH, 0.0, 1.0)
    assert limit == pytest.approx(radius, rel=1e-9)
    with pytest.raises(ParameterError, match=r"ScanSpec\.offset = 0\.19: .*radius of curvature"):
        weld.offset_curve(Side.BRANCH, 0.19, 0.0, 1.0, geometry=NORMAL)
    with pytest.raises(ParameterError, match=r"ScanSpec\.sweep_length = 0\.2: .*0\.180278 m"):
        weld.sweep(Side.BRANCH, 2.0, 0.0, 0.2, geometry=NORMAL)
    # Just short of it, the parallel curve over the valley is still at distance v.
    v = 0.98 * radius
    valley = weld.offset_curve(Side.BRANCH, v, -0.2, 0.2, geometry=NORMAL)
    p = valley.point(np.linspace(-0.2, 0.2, 5))
    np.testing.assert_allclose(brute_distance(weld, Side.BRANCH, p)[0], v, atol=1e-8)
    # Beyond it the curve folds: points come nearer the weld than v.
    q = weld._unrolled[Side.BRANCH].parallel(1.2 * radius, -0.2, 0.2, weld.r1).point(0.05)
    assert brute_distance(weld, Side.BRANCH, q)[0] < 1.2 * radius - 1e-4
    # Run side: convex, limited by the bottom of the run pipe (from u = 0, the saddle's low
    # point, straight down the run pipe: r2 (acos(r1 / r2) + pi / 2)).
    bottom = weld.r2 * (math.acos(weld.r1 / weld.r2) + 0.5 * math.pi)
    assert weld.normal_reach(Side.RUN, -0.1, 0.1)[0] == pytest.approx(bottom, rel=1e-12)
    with pytest.raises(ParameterError, match="bottom of the run pipe"):
        weld.check_extent(Side.RUN, 0.75, 0.0, 1.0, "offset", geometry=NORMAL)
    weld.check_extent(Side.RUN, 0.3, 0.0, 2 * np.pi, "offset", geometry=NORMAL)  # past the side
    with pytest.raises(ParameterError, match="past the side"):
        weld.check_extent(Side.RUN, 0.3, 0.0, 2 * np.pi, "offset")  # the paper's sections


# --------------------------------------------------------------------------------------------
# weld coordinates


@SLOW
@given(tees, st.sampled_from([Side.RUN, Side.BRANCH]), st.integers(0, 2**32 - 1))
def test_branch_weld_coordinates_invert_the_normal_sweeps(weld, side, seed):
    rng = np.random.default_rng(seed)
    reach = min(0.9 * weld.normal_reach(side, 0.0, 2 * np.pi)[0], 0.5 * weld.r1)
    feet, v = rng.uniform(0.0, 2 * np.pi, 40), rng.uniform(0.0, reach, 40)
    sweeps = [weld.sweep(side, f, 0.0, reach, geometry=NORMAL).curve for f in feet]
    p = np.array([s.point(x) for s, x in zip(sweeps, v, strict=True)])
    w, v_perp, toward = weld.weld_coordinates(side, p)
    np.testing.assert_allclose(v_perp, v, atol=1e-12)
    np.testing.assert_allclose(np.angle(np.exp(1j * (w - feet))), 0.0, atol=1e-9)
    assert np.all((w >= 0.0) & (w < 2 * np.pi))
    back = -np.array([s.d1(x) for s, x in zip(sweeps, v, strict=True)])
    np.testing.assert_allclose(toward, back, atol=1e-9)


def test_branch_weld_coordinates_of_any_surface_point_match_a_brute_force_minimum():
    weld = BranchWeld(r1=0.25, r2=0.35, z0k=-0.8, gamma=0.7)
    rng = np.random.default_rng(3)
    for side in (Side.RUN, Side.BRANCH):
        a = rng.uniform(-np.pi, np.pi, 30)
        if side is Side.BRANCH:
            z = weld.centreline.point(a - weld.gamma)[:, 2] + rng.uniform(0.0, 0.15, 30)
            p = np.stack([weld.r1 * np.cos(a), weld.r1 * np.sin(a), z], axis=-1)
        else:
            axial = rng.uniform(-0.5, 0.5, 30)
            keep = np.abs(axial) > weld.r1  # beside the branch pipe's footprint, any angle
            a = np.where(keep, a, rng.uniform(-2.0, -1.0, 30))  # else on the lower half
            run = weld.surface(Side.RUN)
            e1 = np.array([math.cos(weld.gamma), math.sin(weld.gamma), 0.0])
            p = (
                run.origin
                + axial[:, None] * weld.run_axis
                + weld.r2 * (np.cos(a)[:, None] * e1 + np.sin(a)[:, None] * np.array([0, 0, 1.0]))
            )
        w, v_perp, toward = weld.weld_coordinates(side, p)
        dist, u = brute_distance(weld, side, p)
        np.testing.assert_allclose(v_perp, dist, atol=2e-9)
        np.testing.assert_allclose(np.angle(np.exp(1j * (w - u))), 0.0, atol=1e-6)
        # toward: a unit tangent vector of the surface.
        normal = weld.surface(side).inward_normal(p)
        np.testing.assert_allclose(np.linalg.norm(toward, axis=-1), 1.0, atol=1e-12)
        np.testing.assert_allclose(np.sum(toward * normal, axis=-1), 0.0, atol=1e-12)


def test_weld_coordinates_are_batch_first():
    """Batches of any shape, 100k points at a time (their speed is measured by
    benchmarks/bench_coverage.py, not here)."""
    weld = BranchWeld()
    rng = np.random.default_rng(0)
    feet, v = rng.uniform(0, 2 * np.pi, 100), rng.uniform(0, 0.15, (100, 1000))
    for side in (Side.RUN, Side.BRANCH):
        p = np.concatenate(
            [
                weld.sweep(side, f, 0.0, 0.15, geometry=NORMAL).curve.point(x)
                for f, x in zip(feet, v, strict=True)
            ]
        )
        _, v_perp, _ = weld.weld_coordinates(side, p)
        np.testing.assert_allclose(v_perp, v.ravel(), atol=1e-12)
    w, d, t = weld.weld_coordinates(Side.RUN, p[:24].reshape(2, 3, 4, 3))
    assert w.shape == d.shape == (2, 3, 4) and t.shape == (2, 3, 4, 3)
    w0, d0, t0_ = weld.weld_coordinates(Side.RUN, p[5])
    assert w0.shape == d0.shape == () and t0_.shape == (3,)
    np.testing.assert_allclose(d0, d.reshape(-1)[5], atol=0)


def test_girth_and_seam_weld_coordinates_in_closed_form():
    girth = CircumferentialWeld(radius=0.3, z_weld=-0.4)
    a = np.array([0.2, -2.0, 3.0])
    z = np.array([-0.35, -0.3, -0.4])
    p = np.stack([0.3 * np.cos(a), 0.3 * np.sin(a), z], axis=-1)
    w, v, t = girth.weld_coordinates(Side.ABOVE, p)
    np.testing.assert_allclose(w, np.mod(a, 2 * np.pi))
    np.testing.assert_allclose(v, [0.05, 0.1, 0.0], atol=1e-15)
    np.testing.assert_array_equal(t, np.tile([0.0, 0.0, -1.0], (3, 1)))
    assert np.all(girth.weld_coordinates(Side.BELOW, p)[2][2] == [0.0, 0.0, 1.0])

    seam = LongitudinalWeld(radius=0.3, azimuth=0.5, z_start=-0.6, z_end=-0.3)
    a = np.array([0.6, 0.5 - 0.2, 0.5 + 3.5, 0.7])
    z = np.array([-0.5, -0.4, -0.45, -0.2])  # the last beyond the seam's end
    p = np.stack([0.3 * np.cos(a), 0.3 * np.sin(a), z], axis=-1)
    w, v, t = seam.weld_coordinates(Side.CCW, p)
    np.testing.assert_allclose(w, [-0.5, -0.4, -0.45, -0.3])
    np.testing.assert_allclose(v, [0.03, 0.06, 0.3 * (2 * np.pi - 3.5), math.hypot(0.06, 0.1)])
    circ = np.stack([-np.sin(a), np.cos(a), np.zeros(4)], axis=-1)
    np.testing.assert_allclose(t[0], -circ[0], atol=1e-15)
    np.testing.assert_allclose(t[2], circ[2], atol=1e-15)  # shorter the other way round
    np.testing.assert_allclose(t[3], -(0.06 * circ[3] + 0.1 * np.array([0, 0, 1.0])) / v[3])

    elbow = ElbowWeld()
    w, v, t = elbow.weld_coordinates(Side.PIPE, np.array([0.0, 0.3, -0.3]))
    assert (float(w), float(v)) == pytest.approx((np.pi / 2, 0.05))


def test_the_generic_fallback_is_exact_where_chord_and_geodesic_agree():
    # Beside a girth weld the shortest surface path runs along z0: a straight chord.
    girth = CircumferentialWeld()
    rng = np.random.default_rng(1)
    a, h = rng.uniform(-np.pi, np.pi, 50), rng.uniform(0.0, 0.2, 50)
    p = np.stack([0.3 * np.cos(a), 0.3 * np.sin(a), girth.z_weld + h], axis=-1)
    w, v, t = Weld.weld_coordinates(girth, Side.ABOVE, p)
    exact = girth.weld_coordinates(Side.ABOVE, p)
    np.testing.assert_allclose(np.angle(np.exp(1j * (w - exact[0]))), 0.0, atol=1e-10)
    np.testing.assert_allclose(v, exact[1], atol=1e-12)
    np.testing.assert_allclose(t, exact[2], atol=1e-10)


def _torus_geodesic_end(weld: ElbowWeld, alpha_f: float, s: float) -> tuple[float, float]:
    """(theta, alpha) after arc length s along the torus geodesic leaving the weld circle
    (theta = 0) at tube azimuth alpha_f at right angles (Euler-Lagrange equations)."""
    rb, r = weld.bend_radius, weld.radius

    def rhs(_s, y):
        th, al, dth, dal = y
        rho = rb + r * math.cos(al)
        rho_a = -r * math.sin(al)
        return [dth, dal, -2.0 * rho_a / rho * dth * dal, rho * rho_a * dth**2 / r**2]

    rho0 = rb + r * math.cos(alpha_f)
    sol = solve_ivp(rhs, (0, s), [0.0, alpha_f, 1.0 / rho0, 0.0], rtol=1e-12, atol=1e-14)
    return float(sol.y[0, -1]), float(sol.y[1, -1])


def test_elbow_side_coordinates_follow_the_torus_circles_within_the_measured_bound():
    """On the elbow the torus circles meet the weld at right angles but are not geodesics: at
    the end of a true geodesic of length s the circle's arc is a little longer. Measured on the
    default elbow (R = 0.30 m, R_b = 0.45 m) for s <= 0.15 m: at most 4.6e-3 m longer
    (docs/welds.md)."""
    weld = ElbowWeld()
    worst = 0.0
    for alpha_f in np.linspace(0.0, 2 * np.pi, 13)[:-1]:
        for s in (0.05, 0.15):
            theta, alpha = _torus_geodesic_end(weld, alpha_f, s)
            p = weld.torus.point(theta, alpha)
            w, v, t = weld.weld_coordinates(Side.ELBOW, p)
            assert v >= s - 1e-9  # the geodesic is the shortest path
            worst = max(worst, v - s)
            # toward: unit, tangent to the torus
            n = weld.surface(Side.ELBOW).inward_normal(p)
            assert abs(np.dot(t, n)) < 1e-12 and np.linalg.norm(t) == pytest.approx(1.0)
    assert 4.0e-3 < worst < 4.6e-3
    # On the extrados the circle is the geodesic: exact.
    p = weld.sweep(Side.ELBOW, weld.bend_azimuth + np.pi, 0.0, 0.1).curve
    w, v, _ = weld.weld_coordinates(Side.ELBOW, p.point(p.interval[1]))
    assert float(v) == pytest.approx(0.1, abs=1e-14)
    assert float(w) == pytest.approx(weld.bend_azimuth + np.pi, abs=1e-14)
