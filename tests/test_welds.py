"""Weld geometry: parameters, surfaces and normals, sweep and offset curves, meshes.

Every reference here is computed independently of :mod:`pipescan.geometry.welds`: signed
distances and
offsets from formulas re-derived in this file, arc lengths by ``scipy.integrate.quad``,
derivatives by finite differences.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from pipescan.errors import InputError, ParameterError
from pipescan.geometry.welds import (
    AxialLine,
    BranchWeld,
    CircumferentialWeld,
    CylinderSurface,
    ElbowWeld,
    LongitudinalWeld,
    ShiftedCurve,
    Side,
    TorusOffsetCurve,
    TorusSurface,
)

WELDS = [
    CircumferentialWeld(),
    LongitudinalWeld(),
    ElbowWeld(),
    BranchWeld(),
    # Non-default frames, so that no axis happens to line up with x0.
    ElbowWeld(radius=0.25, bend_radius=0.40, bend_azimuth=0.7, bend_angle=2.0, z_weld=-0.3),
    BranchWeld(r1=0.2, r2=0.33, z0k=-0.7, gamma=0.4),
    LongitudinalWeld(radius=0.28, azimuth=2.5, z_start=-0.5, z_end=-0.2),
]
CASES = [(w, s) for w in WELDS for s in w.sides]


def case_id(case: tuple) -> str:
    weld, side = case
    return f"{weld.weld_type}-{side.value}"


# --------------------------------------------------------------------------------------------
# Independent references
# --------------------------------------------------------------------------------------------


def wrap(a: np.ndarray) -> np.ndarray:
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def branch_z(weld: BranchWeld, u: np.ndarray) -> np.ndarray:
    """Height of the branch weld at weld parameter u (eq. 19, re-derived)."""
    return weld.z0k + np.sqrt(weld.r2**2 - (weld.r1 * np.cos(u)) ** 2)


def weld_point(weld, w: np.ndarray) -> np.ndarray:
    """Centreline point at weld parameter w, from the geometry (not from the package)."""
    w = np.asarray(w, dtype=float)
    if isinstance(weld, BranchWeld):
        a = w + weld.gamma
        return np.stack([weld.r1 * np.cos(a), weld.r1 * np.sin(a), branch_z(weld, w)], -1)
    if isinstance(weld, LongitudinalWeld):
        x, y = weld.radius * math.cos(weld.azimuth), weld.radius * math.sin(weld.azimuth)
        return np.stack([np.full_like(w, x), np.full_like(w, y), w], -1)
    return np.stack(
        [weld.radius * np.cos(w), weld.radius * np.sin(w), np.full_like(w, weld.z_weld)], -1
    )


def weld_speed(weld, w: float) -> float:
    """|Phi'(w)| of the weld centreline, derived by hand."""
    if isinstance(weld, BranchWeld):
        dz = (
            weld.r1**2
            * math.sin(2 * w)
            / (2 * math.sqrt(weld.r2**2 - (weld.r1 * math.cos(w)) ** 2))
        )
        return math.hypot(weld.r1, dz)
    if isinstance(weld, LongitudinalWeld):
        return 1.0
    return weld.radius


def weld_length(weld, w0: float, w1: float) -> float:
    """Arc length along the weld centreline by scipy quad."""
    val, _ = quad(lambda w: weld_speed(weld, w), w0, w1, epsabs=1e-14, epsrel=1e-13, limit=200)
    return val


def section_length(weld: BranchWeld, u: float, r: float) -> float:
    """Run-pipe section length from the weld (r = r1) to radial distance r (quad, eq. 27)."""
    k = math.cos(u) ** 2
    c = math.sqrt(k)
    if c > 0.1:
        # the paper's ellipse angle psi, r = (r2 / c) sin(psi), z = z0k + r2 cos(psi): a smooth
        # integrand even next to the side of the run pipe, where dz/dr blows up
        a = weld.r2 / c

        def speed_psi(psi: float) -> float:
            return math.hypot(a * math.cos(psi), weld.r2 * math.sin(psi))

        lo, hi = math.asin(weld.r1 / a), math.asin(min(r / a, 1.0))
        val, _ = quad(speed_psi, lo, hi, epsabs=1e-14, epsrel=1e-13, limit=200)
        return val

    def speed(x: float) -> float:  # near cos u = 0 the side is far away: r is a fine parameter
        return math.sqrt(1.0 + (x * k) ** 2 / (weld.r2**2 - x * x * k))

    val, _ = quad(speed, weld.r1, r, epsabs=1e-14, epsrel=1e-13, limit=200)
    return val


def elbow_frame(weld: ElbowWeld):
    b = weld.bend_azimuth
    e_b = np.array([math.cos(b), math.sin(b), 0.0])
    e_p = np.array([-math.sin(b), math.cos(b), 0.0])
    centre = weld.bend_radius * e_b + np.array([0.0, 0.0, weld.z_weld])
    return centre, e_b, e_p


def elbow_coords(weld: ElbowWeld, p: np.ndarray):
    """(ring, theta, out-of-plane) of points relative to the bend (bend plane = span{e_b, z0})."""
    centre, e_b, e_p = elbow_frame(weld)
    q = np.asarray(p) - centre
    a, b = -(q @ e_b), -q[..., 2]
    return np.hypot(a, b), np.arctan2(b, a), q @ e_p


def ref_distance(weld, side: Side, p: np.ndarray) -> np.ndarray:
    """Signed distance from the part surface on that side, positive outside."""
    p = np.asarray(p, dtype=float)
    if isinstance(weld, BranchWeld) and side is Side.RUN:
        axis = np.array([-math.sin(weld.gamma), math.cos(weld.gamma), 0.0])
        q = p - np.array([0.0, 0.0, weld.z0k])
        return np.linalg.norm(np.cross(q, axis), axis=-1) - weld.r2
    if isinstance(weld, ElbowWeld) and side is Side.ELBOW:
        ring, _, out = elbow_coords(weld, p)
        return np.hypot(ring - weld.bend_radius, out) - weld.radius
    radius = weld.r1 if isinstance(weld, BranchWeld) else weld.radius
    return np.hypot(p[..., 0], p[..., 1]) - radius


def ref_offset(weld, side: Side, feet: np.ndarray, p: np.ndarray):
    """Offset v of points p along the sweep curves of the given feet, and their distance off
    those sweep curves (both [m]), shape (n,) each."""
    feet = np.atleast_1d(np.asarray(feet, dtype=float))
    p = np.atleast_2d(np.asarray(p, dtype=float))
    foot_pts = weld_point(weld, feet)
    if isinstance(weld, CircumferentialWeld) or (isinstance(weld, ElbowWeld) and side is Side.PIPE):
        sign = -1.0 if side is Side.BELOW else 1.0
        v = sign * (p[:, 2] - weld.z_weld)
        off = np.linalg.norm(p[:, :2] - foot_pts[:, :2], axis=-1)
    elif isinstance(weld, LongitudinalWeld):
        sign = 1.0 if side is Side.CCW else -1.0
        v = sign * weld.radius * wrap(np.arctan2(p[:, 1], p[:, 0]) - weld.azimuth)
        off = np.abs(p[:, 2] - feet)
    elif isinstance(weld, ElbowWeld):
        ring, theta, out = elbow_coords(weld, p)
        ring_f, _, out_f = elbow_coords(weld, foot_pts)
        v = ring * theta
        off = np.hypot(ring - ring_f, out - out_f)
    elif side is Side.BRANCH:
        v = p[:, 2] - branch_z(weld, feet)
        off = np.linalg.norm(p[:, :2] - foot_pts[:, :2], axis=-1)
    else:  # run side: the vertical plane at azimuth u + gamma
        r = np.hypot(p[:, 0], p[:, 1])
        v = np.array([section_length(weld, f, ri) for f, ri in zip(feet, r, strict=True)])
        off = r * np.abs(np.sin(np.arctan2(p[:, 1], p[:, 0]) - feet - weld.gamma))
    return v, off


def fd_length(curve) -> float:
    """Length of a curve by scipy quad on |Phi'| (Phi' itself is checked against finite
    differences by :func:`check_derivatives`)."""
    a, b = curve.interval

    def speed(t: float) -> float:
        return float(np.linalg.norm(curve.d1(t)))

    val, _ = quad(speed, a, b, epsabs=1e-14, epsrel=1e-13, limit=200)
    return val


def check_derivatives(curve, n: int = 15, tol: float = 1e-6) -> None:
    """d1 and d2 against central differences of point and d1."""
    a, b = curve.interval
    u = np.linspace(a, b, n)[1:-1]
    h = 1e-5 * (b - a)
    d1_fd = (curve.point(u + h) - curve.point(u - h)) / (2 * h)
    d2_fd = (curve.d1(u + h) - curve.d1(u - h)) / (2 * h)
    scale1 = np.max(np.linalg.norm(curve.d1(u), axis=-1))
    scale2 = max(1.0, np.max(np.linalg.norm(curve.d2(u), axis=-1)))
    assert np.max(np.abs(curve.d1(u) - d1_fd)) <= tol * scale1
    assert np.max(np.abs(curve.d2(u) - d2_fd)) <= tol * scale2


def feet_range(weld) -> tuple[float, float]:
    if isinstance(weld, LongitudinalWeld):
        return weld.z_start, weld.z_end
    return 0.0, 2 * math.pi


# --------------------------------------------------------------------------------------------
# Parameters
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("make", "key"),
    [
        (lambda: CircumferentialWeld(radius=0.0), "CircumferentialWeld.radius"),
        (lambda: CircumferentialWeld(radius=-0.3), "CircumferentialWeld.radius"),
        (lambda: CircumferentialWeld(radius=float("nan")), "CircumferentialWeld.radius"),
        (lambda: CircumferentialWeld(radius="0.3"), "CircumferentialWeld.radius"),
        (lambda: CircumferentialWeld(z_weld=float("inf")), "CircumferentialWeld.z_weld"),
        (lambda: CircumferentialWeld(z_weld=True), "CircumferentialWeld.z_weld"),
        (lambda: LongitudinalWeld(z_start=-0.3, z_end=-0.3), "LongitudinalWeld.z_end"),
        (lambda: LongitudinalWeld(z_start=-0.2, z_end=-0.3), "LongitudinalWeld.z_end"),
        (lambda: LongitudinalWeld(azimuth=float("nan")), "LongitudinalWeld.azimuth"),
        (lambda: LongitudinalWeld(radius=0), "LongitudinalWeld.radius"),
        (lambda: ElbowWeld(bend_radius=0.30), "ElbowWeld.bend_radius"),
        (lambda: ElbowWeld(bend_radius=0.2), "ElbowWeld.bend_radius"),
        (lambda: ElbowWeld(bend_angle=0.0), "ElbowWeld.bend_angle"),
        (lambda: ElbowWeld(bend_angle=3.5), "ElbowWeld.bend_angle"),
        (lambda: ElbowWeld(bend_azimuth=float("nan")), "ElbowWeld.bend_azimuth"),
        (lambda: BranchWeld(r1=0.35, r2=0.35), "BranchWeld.r1"),
        (lambda: BranchWeld(r1=0.4, r2=0.35), "BranchWeld.r1"),
        (lambda: BranchWeld(r1=-0.1), "BranchWeld.r1"),
        (lambda: BranchWeld(r2=0.0), "BranchWeld.r2"),
        (lambda: BranchWeld(z0k=float("nan")), "BranchWeld.z0k"),
        (lambda: BranchWeld(gamma=None), "BranchWeld.gamma"),
    ],
)
def test_bad_weld_parameters(make, key):
    with pytest.raises(ParameterError, match=key.replace(".", r"\.") + " = ") as info:
        make()
    owner, parameter = key.split(".")
    assert (info.value.owner, info.value.parameter) == (owner, parameter)


def test_equal_tee_message():
    with pytest.raises(ParameterError, match="equal tee"):
        BranchWeld(r1=0.3, r2=0.3)


@pytest.mark.parametrize("weld", WELDS[:4], ids=lambda w: w.weld_type)
def test_wrong_side_lists_valid_sides(weld):
    wrong = next(s for s in Side if s not in weld.sides)
    with pytest.raises(
        ParameterError, match="valid sides: " + ", ".join(repr(s.value) for s in weld.sides)
    ):
        weld.surface(wrong)
    with pytest.raises(ParameterError, match=r"ScanSpec\.side = 'sideways'") as info:
        weld.check_side("sideways")
    assert (info.value.owner, info.value.parameter) == ("ScanSpec", "side")
    assert weld.check_side(weld.sides[1].value) is weld.sides[1]


def test_weld_types_and_defaults():
    assert [w.weld_type for w in WELDS[:4]] == [
        "circumferential",
        "longitudinal",
        "elbow",
        "branch",
    ]
    assert BranchWeld() == BranchWeld(0.30, 0.35, -0.80, 0.0)
    with pytest.raises(AttributeError):
        BranchWeld().r1 = 0.2  # type: ignore[misc]


# --------------------------------------------------------------------------------------------
# Centrelines
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("weld", WELDS, ids=lambda w: w.weld_type)
def test_centreline_matches_the_geometry(weld):
    a, b = feet_range(weld)
    w = np.linspace(a, b, 41)
    assert np.max(np.abs(weld.centreline.point(w) - weld_point(weld, w))) <= 1e-14
    for side in weld.sides:
        assert np.max(np.abs(ref_distance(weld, side, weld.centreline.point(w)))) <= 1e-12
    check_derivatives(weld.centreline)


@pytest.mark.parametrize("weld", WELDS, ids=lambda w: w.weld_type)
def test_weld_arc_length_against_quad(weld):
    a, b = feet_range(weld)
    w = np.array([a + 0.1 * (b - a), a + 0.55 * (b - a), b])
    got = weld.weld_arc_length(a, w)
    ref = [weld_length(weld, a, x) for x in w]
    assert np.allclose(got, ref, rtol=0, atol=1e-10)


# --------------------------------------------------------------------------------------------
# Surfaces and normals
# --------------------------------------------------------------------------------------------


def surface_samples(weld, side: Side, rng: np.random.Generator, n: int = 40):
    """Surface points with two independent tangent generators (a parametrization of our own)."""
    if isinstance(weld, BranchWeld) and side is Side.RUN:
        axis = np.array([-math.sin(weld.gamma), math.cos(weld.gamma), 0.0])
        e1 = np.array([math.cos(weld.gamma), math.sin(weld.gamma), 0.0])
        e2 = np.array([0.0, 0.0, 1.0])

        def param(s, t):
            return (
                np.array([0.0, 0.0, weld.z0k])
                + np.multiply.outer(t, axis)
                + weld.r2 * (np.multiply.outer(np.cos(s), e1) + np.multiply.outer(np.sin(s), e2))
            )

        s, t = rng.uniform(0.2, np.pi - 0.2, n), rng.uniform(-0.4, 0.4, n)
    elif isinstance(weld, ElbowWeld) and side is Side.ELBOW:
        centre, e_b, e_p = elbow_frame(weld)

        def param(th, al):
            ring = weld.bend_radius + weld.radius * np.cos(al)
            inplane = np.multiply.outer(-np.cos(th), e_b) + np.multiply.outer(
                -np.sin(th), np.array([0.0, 0.0, 1.0])
            )
            return (
                centre
                + ring[..., None] * inplane
                + np.multiply.outer(weld.radius * np.sin(al), e_p)
            )

        s, t = rng.uniform(0.0, weld.bend_angle, n), rng.uniform(-np.pi, np.pi, n)
    else:
        radius = weld.r1 if isinstance(weld, BranchWeld) else weld.radius

        def param(a, z):
            return np.stack([radius * np.cos(a), radius * np.sin(a), z], -1)

        s, t = rng.uniform(-np.pi, np.pi, n), rng.uniform(-1.0, 0.0, n)
    h = 1e-6
    p = param(s, t)
    t1 = (param(s + h, t) - param(s - h, t)) / (2 * h)
    t2 = (param(s, t + h) - param(s, t - h)) / (2 * h)
    return p, t1, t2


@pytest.mark.parametrize("case", CASES, ids=case_id)
def test_normals_inward_unit_and_orthogonal(case):
    weld, side = case
    rng = np.random.default_rng(7)
    surface = weld.surface(side)
    p, t1, t2 = surface_samples(weld, side, rng)
    n = surface.inward_normal(p)
    assert np.allclose(np.linalg.norm(n, axis=-1), 1.0, atol=1e-14)
    t1 /= np.linalg.norm(t1, axis=-1, keepdims=True)
    t2 /= np.linalg.norm(t2, axis=-1, keepdims=True)
    assert np.max(np.abs(np.einsum("ij,ij->i", n, t1))) <= 1e-8
    assert np.max(np.abs(np.einsum("ij,ij->i", n, t2))) <= 1e-8
    # Inward: a step along n goes into the material by exactly that much.
    eps = 1e-3
    assert np.allclose(ref_distance(weld, side, p + eps * n), -eps, atol=1e-12)
    assert np.allclose(ref_distance(weld, side, p - eps * n), eps, atol=1e-12)
    assert np.max(np.abs(surface.distance(p))) <= 1e-12


@pytest.mark.parametrize("case", CASES, ids=case_id)
def test_signed_distance_against_reference(case):
    weld, side = case
    rng = np.random.default_rng(3)
    pts = rng.uniform([-0.8, -0.8, -1.4], [0.8, 0.8, 0.2], size=(200, 3))
    got = weld.surface(side).distance(pts)
    assert np.allclose(got, ref_distance(weld, side, pts), rtol=0, atol=1e-12)


@pytest.mark.parametrize("case", CASES[:8], ids=case_id)
@pytest.mark.parametrize("shape", [(), (5,), (2, 3, 4)])
def test_surface_batch_equals_loop(case, shape):
    weld, side = case
    surface = weld.surface(side)
    pts = np.random.default_rng(11).uniform(-0.7, 0.2, size=shape + (3,))
    d, n = surface.distance(pts), surface.inward_normal(pts)
    assert d.shape == shape and n.shape == shape + (3,)
    flat = pts.reshape(-1, 3)
    d_loop = np.array([surface.distance(x) for x in flat]).reshape(shape)
    n_loop = np.array([surface.inward_normal(x) for x in flat]).reshape(shape + (3,))
    assert np.array_equal(d, d_loop) and np.array_equal(n, n_loop)


def test_surface_constructors_reject_bad_input():
    with pytest.raises(InputError, match="radius"):
        CylinderSurface(0.0)
    with pytest.raises(InputError, match="axis"):
        CylinderSurface(0.3, axis=np.zeros(3))
    assert isinstance(ElbowWeld().surface(Side.ELBOW), TorusSurface)


# --------------------------------------------------------------------------------------------
# Sweep curves
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("case", CASES, ids=case_id)
def test_sweep_curves_on_surface_and_at_exact_offsets(case):
    weld, side = case
    a, b = feet_range(weld)
    feet = np.linspace(a, b, 5)[:-1] + 0.1 * (b - a) / 4
    if isinstance(weld, BranchWeld):
        feet = np.append(feet, [np.pi / 2, 3 * np.pi / 2])  # cos u = 0: straight sections
    v0, v1 = 0.012, 0.047
    for foot in feet:
        for lo, hi in ((v0, v1), (v1, v0)):
            sweep = weld.sweep(side, foot, lo, hi)
            curve = sweep.curve
            ca, cb = curve.interval
            p = curve.point(np.linspace(ca, cb, 201))
            assert np.max(np.abs(ref_distance(weld, side, p))) <= 1e-9
            params = np.linspace(ca, cb, 6)
            v_ref, off = ref_offset(weld, side, np.full(6, foot), curve.point(params))
            assert np.max(off) <= 1e-9, "off the intended sweep curve"
            assert abs(v_ref[0] - lo) <= 1e-9 and abs(v_ref[-1] - hi) <= 1e-9
            assert np.allclose(sweep.offset(params), v_ref, rtol=0, atol=1e-9)
            assert abs(fd_length(curve) - abs(hi - lo)) <= 1e-9
            assert sweep.length == pytest.approx(abs(hi - lo), abs=1e-15)
            check_derivatives(curve)


def test_sweep_curve_matches_sweep():
    weld = BranchWeld()
    c1 = weld.sweep_curve(Side.RUN, 0.3, 0.01, 0.05)
    c2 = weld.sweep(Side.RUN, 0.3, 0.01, 0.05).curve
    assert np.array_equal(
        c1.point(np.linspace(*c1.interval, 5)), c2.point(np.linspace(*c2.interval, 5))
    )


@pytest.mark.parametrize("weld", [WELDS[3], WELDS[5]], ids=["paper", "turned"])
def test_run_section_radius_against_quad(weld):
    u = np.array([0.0, 0.3, 1.2, np.pi / 2, 2.0, np.pi, 4.0])
    s = np.array([0.0, 0.02, 0.07, 0.15, 0.01, 0.1, 0.05])
    r = weld.section_radius(u, s)
    ref = [section_length(weld, ui, ri) for ui, ri in zip(u, r, strict=True)]
    assert np.allclose(ref, s, rtol=0, atol=1e-11)


def test_run_side_sweep_at_cos_u_zero_is_a_horizontal_line():
    weld = BranchWeld()
    curve = weld.sweep_curve(Side.RUN, np.pi / 2, 0.01, 0.06)
    p = curve.point(np.linspace(*curve.interval, 7))
    assert np.allclose(p[:, 2], weld.z0k + weld.r2, atol=1e-15)
    assert np.allclose(p[:, 1], weld.r1 + np.linspace(0.01, 0.06, 7), atol=1e-12)


@pytest.mark.parametrize(
    ("weld", "side", "v", "key"),
    [
        (BranchWeld(), Side.RUN, 0.25, "ScanSpec.sweep_length"),
        (ElbowWeld(), Side.ELBOW, 0.30, "ScanSpec.sweep_length"),
    ],
)
def test_sweep_past_the_part_is_refused(weld, side, v, key):
    with pytest.raises(ParameterError, match=key.replace(".", r"\.")) as info:
        weld.sweep(side, 0.0, 0.01, v)
    assert (info.value.owner, info.value.parameter) == tuple(key.split("."))


def test_extent_checks_name_the_key():
    limit = BranchWeld().length_to_side(0.0, 0.0)
    # Independent: the quarter ellipse from r1 to the side at u = 0 is a circle arc.
    assert limit == pytest.approx(0.35 * math.acos(0.30 / 0.35), abs=1e-12)
    with pytest.raises(ParameterError, match=r"ScanSpec\.offset.*side of the run pipe"):
        BranchWeld().check_extent(Side.RUN, limit * 1.001, 0.0, 0.1, "offset")
    BranchWeld().check_extent(Side.RUN, 0.5, 1.4, 1.7, "offset")  # long near cos u = 0
    with pytest.raises(ParameterError, match=r"ScanSpec\.sweep_length.*half the circumference"):
        LongitudinalWeld().check_extent(Side.CW, 1.0, -0.5, -0.4, "sweep_length")
    # Elbow: the intrados (alpha = pi, at w = bend_azimuth) is the shortest torus circle.
    elbow = ElbowWeld()
    v_ok = 0.99 * (elbow.bend_radius - elbow.radius) * elbow.bend_angle
    elbow.check_extent(Side.ELBOW, v_ok, -0.1, 0.1, "offset")
    with pytest.raises(ParameterError, match=r"ScanSpec\.offset.*bend angle"):
        elbow.check_extent(Side.ELBOW, v_ok / 0.98, -0.1, 0.1, "offset")
    elbow.check_extent(Side.ELBOW, v_ok / 0.98, 2.0, 4.0, "offset")  # extrados side


def test_bad_sweep_arguments():
    with pytest.raises(InputError, match="v0"):
        CircumferentialWeld().sweep(Side.ABOVE, 0.0, 0.02, 0.02)
    with pytest.raises(InputError, match="v0"):
        CircumferentialWeld().sweep(Side.ABOVE, 0.0, -0.01, 0.02)
    with pytest.raises(InputError, match="w0 < w1"):
        CircumferentialWeld().offset_curve(Side.ABOVE, 0.01, 1.0, 1.0)


# --------------------------------------------------------------------------------------------
# Offset curves
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("case", CASES, ids=case_id)
def test_offset_curves_on_surface_at_offset(case):
    weld, side = case
    a, b = feet_range(weld)
    ranges = [(a, b), (a + 0.3 * (b - a), a + 0.34 * (b - a))]
    for w0, w1 in ranges:
        for v in (0.0, 0.013, 0.06):
            curve = weld.offset_curve(side, v, w0, w1)
            assert curve.interval == pytest.approx((w0, w1), abs=1e-15)
            w = np.linspace(w0, w1, 401)
            assert np.max(np.abs(ref_distance(weld, side, curve.point(w)))) <= 1e-12
            ws = np.linspace(w0, w1, 9)
            v_ref, off = ref_offset(weld, side, ws, curve.point(ws))
            assert np.max(np.abs(v_ref - v)) <= 1e-9
            assert np.max(off) <= 1e-9
            check_derivatives(curve, tol=1e-6)


@pytest.mark.parametrize(
    ("w0", "w1", "v"),
    [
        (0.0, 2 * np.pi, 0.05),
        (np.pi / 2 - 0.3, np.pi / 2 + 0.3, 0.12),  # through cos u = 0
        (-0.05, 0.05, 0.185),  # near the side of the run pipe at u = 0
        (1.0, 1.001, 0.03),  # a tiny range
        (np.pi / 2 - 0.01, np.pi / 2 + 0.01, 0.4),  # far out along a nearly straight section
    ],
)
def test_run_side_spline_offset_curve_extremes(w0, w1, v):
    weld = BranchWeld()
    curve = weld.offset_curve(Side.RUN, v, w0, w1)
    w = np.linspace(w0, w1, 2001)
    assert np.max(np.abs(ref_distance(weld, Side.RUN, curve.point(w)))) <= 1e-12
    ws = np.linspace(w0, w1, 23)
    v_ref, off = ref_offset(weld, Side.RUN, ws, curve.point(ws))
    assert np.max(np.abs(v_ref - v)) <= 1e-6
    assert np.max(off) <= 1e-6
    check_derivatives(curve, n=31, tol=1e-5)


def test_torus_offset_curve_closed_form():
    weld = ElbowWeld(radius=0.25, bend_radius=0.40, bend_azimuth=0.7, bend_angle=2.0)
    v = 0.07
    curve = weld.offset_curve(Side.ELBOW, v, -1.0, 5.0)
    assert isinstance(curve, TorusOffsetCurve)
    w = np.linspace(-1.0, 5.0, 13)
    ring, theta, _ = elbow_coords(weld, curve.point(w))
    assert np.allclose(ring * theta, v, atol=1e-14)
    # alpha measured from the extrados: the foot at w = bend_azimuth + pi is the extrados.
    ring_x, _, _ = elbow_coords(weld, weld_point(weld, np.array([0.7 + np.pi])))
    assert ring_x[0] == pytest.approx(weld.bend_radius + weld.radius, abs=1e-14)
    check_derivatives(curve, n=41)


def test_own_curves_derivatives_and_lengths():
    line = AxialLine(0.1, -0.2, -0.5, -0.1)
    check_derivatives(line)
    assert fd_length(line) == pytest.approx(line.length, abs=1e-12)
    shifted = ShiftedCurve(BranchWeld().centreline, np.array([0.0, 0.0, 0.03]), 0.2, 1.9)
    check_derivatives(shifted)
    with pytest.raises(InputError, match="z0 < z1|w0 < w1"):
        AxialLine(0.0, 0.0, 1.0, 0.0)


# --------------------------------------------------------------------------------------------
# Meshes
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("weld", WELDS, ids=lambda w: w.weld_type)
def test_meshes_lie_on_the_surfaces(weld):
    meshes = weld.meshes()
    assert len(meshes) == (1 if isinstance(weld, CircumferentialWeld | LongitudinalWeld) else 2)
    for label, x, y, z in meshes:
        assert x.shape == y.shape == z.shape and x.ndim == 2
        p = np.stack([x, y, z], -1)
        if isinstance(weld, CircumferentialWeld | LongitudinalWeld):
            sides = weld.sides[:1]
        else:
            sides = [s for s in weld.sides if s.value in label]
        assert sides, label
        assert np.max(np.abs(ref_distance(weld, sides[0], p))) <= 1e-12
    for side in weld.sides:
        assert 1 <= len(weld.meshes(side=side, extent=0.05)) <= 2


@settings(max_examples=25, deadline=None)
@given(
    foot=st.floats(-7.0, 7.0),
    v0=st.floats(0.0, 0.08),
    length=st.floats(1e-4, 0.08),
)
def test_branch_run_sweep_property(foot, v0, length):
    """Any foot (wrapped azimuth), any short sweep: on V2 and exactly length long."""
    weld = BranchWeld()
    curve = weld.sweep_curve(Side.RUN, foot, v0, v0 + length)
    p = curve.point(np.linspace(*curve.interval, 11))
    assert np.max(np.abs(ref_distance(weld, Side.RUN, p))) <= 1e-9
    v_ref, off = ref_offset(weld, Side.RUN, np.full(2, foot), p[[0, -1]])
    assert np.allclose(v_ref, [v0, v0 + length], atol=1e-9) and np.max(off) <= 1e-9


@pytest.mark.parametrize(
    "make",
    [
        lambda: ElbowWeld(bend_azimuth=0.4).offset_curve(Side.ELBOW, 0.05, 0.2, 3.0),
        lambda: BranchWeld().offset_curve(Side.RUN, 0.05, 0.2, 3.0),
        lambda: BranchWeld().offset_curve(Side.BRANCH, 0.05, 0.2, 3.0),
        lambda: LongitudinalWeld().offset_curve(Side.CW, 0.05, -0.5, -0.4),
        lambda: BranchWeld().sweep(Side.RUN, 0.5, 0.06, 0.01).curve,
    ],
)
@pytest.mark.parametrize("shape", [(), (5,), (2, 3, 4)])
def test_curves_batch_equals_loop(make, shape):
    curve = make()
    a, b = curve.interval
    u = np.random.default_rng(5).uniform(a, b, size=shape)
    for f in (curve.point, curve.d1, curve.d2):
        got = f(u)
        assert got.shape == shape + (3,)
        loop = np.array([f(x) for x in np.ravel(u)]).reshape(shape + (3,))
        assert np.allclose(got, loop, rtol=0, atol=1e-15)


@pytest.mark.parametrize("case", CASES, ids=case_id)
def test_normal_derivatives_along_curves_match_finite_differences(case):
    """n', n'' along a sweep and an offset curve against Richardson differences of n(Phi(u))."""
    weld, side = case
    surface = weld.surface(side)
    start = weld.default_start
    span = 0.05 if not weld.closed else 0.3
    curves = [
        weld.sweep_curve(side, start + 0.5 * span, 0.01, 0.04),
        weld.offset_curve(side, 0.02, start, start + span),
    ]
    for curve in curves:
        a, b = curve.interval
        u = np.linspace(a + 0.1 * (b - a), b - 0.1 * (b - a), 7)
        h = 1e-3 * (b - a)

        def normal(x, curve=curve):
            return surface.inward_normal(curve.point(x))

        def normal_rate(x, curve=curve):
            return surface.inward_normal_derivatives(curve.point(x), curve.d1(x), curve.d2(x))[1]

        def rich(f, x, h=h):
            d_h = (f(x + h) - f(x - h)) / (2 * h)
            d_2h = (f(x + 2 * h) - f(x - 2 * h)) / (4 * h)
            return (4 * d_h - d_2h) / 3

        n, dn, ddn = surface.inward_normal_derivatives(curve.point(u), curve.d1(u), curve.d2(u))
        np.testing.assert_allclose(n, normal(u), rtol=0, atol=1e-15)
        fd1 = rich(normal, u)
        fd2 = rich(normal_rate, u)
        scale1 = max(np.abs(fd1).max(), 1e-3)
        np.testing.assert_allclose(dn, fd1, rtol=0, atol=1e-8 * scale1)
        # and n'' against differences of n' (checked just above)
        np.testing.assert_allclose(ddn, fd2, rtol=0, atol=1e-7 * max(np.abs(fd2).max(), 1e-3))


# --- clearance: signed distance from the pipes as solids -------------------------------------


def _brute_elbow_distance(weld: ElbowWeld, p: np.ndarray) -> np.ndarray:
    """Distance from the tube around the elbow's whole centreline (the pipe axis above the weld,
    then the bend arc), by dense sampling of the arc, minus the tube radius."""
    b = weld.bend_azimuth
    eb = np.array([math.cos(b), math.sin(b), 0.0])
    centre = np.array([0.0, 0.0, weld.z_weld]) + weld.bend_radius * eb
    theta = np.linspace(0.0, weld.bend_angle, 40001)
    arc = centre + weld.bend_radius * (
        -np.cos(theta)[:, None] * eb - np.sin(theta)[:, None] * np.array([0.0, 0.0, 1.0])
    )
    to_arc = np.min(np.linalg.norm(p[:, None, :] - arc[None, :, :], axis=-1), axis=1)
    r = np.hypot(p[:, 0], p[:, 1])
    dz = np.minimum(p[:, 2] - weld.z_weld, 0.0)
    to_axis = np.hypot(r, dz)  # distance from the half line Z >= z_weld of the pipe axis
    return np.minimum(to_arc, to_axis) - weld.radius


def test_elbow_clearance_against_dense_sampling_of_its_centreline():
    weld = ElbowWeld(radius=0.3, bend_radius=0.45, bend_azimuth=0.7, bend_angle=math.pi / 2,
                     z_weld=-0.35)  # fmt: skip
    rng = np.random.default_rng(7)
    p = rng.uniform([-0.8, -0.8, -1.0], [0.8, 0.8, 0.2], size=(400, 3))
    ours = weld.clearance(p)
    ref = _brute_elbow_distance(weld, p)
    # compare on this side of the outlet's plane (through the bend axis, across e_b): beyond it
    # the nearest part is the elbow's open outlet end, where the next pipe (not modelled) goes on
    eb = np.array([math.cos(0.7), math.sin(0.7), 0.0])
    q = p - (np.array([0.0, 0.0, -0.35]) + 0.45 * eb)
    theta = np.arctan2(-q[:, 2], -(q @ eb))
    keep = np.abs(theta) < math.pi / 2 - 0.05
    assert keep.sum() > 200
    np.testing.assert_allclose(ours[keep], ref[keep], atol=1e-8)
    assert np.any(ours[keep] < 0) and np.any(ours[keep] > 0)


def test_branch_and_pipe_clearance_against_closed_forms():
    rng = np.random.default_rng(11)
    p = rng.uniform([-0.7, -0.7, -1.3], [0.7, 0.7, 0.0], size=(500, 3))
    weld = BranchWeld(r1=0.3, r2=0.35, z0k=-0.8, gamma=0.4)
    axis = np.array([-math.sin(0.4), math.cos(0.4), 0.0])  # the run pipe's axis, Rz(gamma) y0
    rel = p - np.array([0.0, 0.0, -0.8])
    run = np.linalg.norm(np.cross(rel, axis), axis=1) - 0.35
    branch = np.where(p[:, 2] > -0.8, np.hypot(p[:, 0], p[:, 1]) - 0.3, np.inf)
    np.testing.assert_allclose(weld.clearance(p), np.minimum(run, branch), atol=1e-14)
    for plain in (CircumferentialWeld(radius=0.25), LongitudinalWeld(radius=0.25)):
        np.testing.assert_allclose(plain.clearance(p), np.hypot(p[:, 0], p[:, 1]) - 0.25,
                                   atol=1e-14)  # fmt: skip


@pytest.mark.parametrize("shape", [(), (5,), (2, 3, 2)])
def test_clearance_batch_equals_loop(shape):
    rng = np.random.default_rng(3)
    p = rng.uniform(-0.6, 0.2, size=shape + (3,))
    for weld in (BranchWeld(), ElbowWeld(), CircumferentialWeld()):
        batch = weld.clearance(p)
        assert batch.shape == shape
        flat = p.reshape(-1, 3)
        loop = np.array([weld.clearance(x) for x in flat]).reshape(shape)
        np.testing.assert_array_equal(batch, loop)
