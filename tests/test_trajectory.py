"""The timed trajectory, for every weld type, both patterns and both sides.

Every reference is independent of the code under test: the direct model for the joint samples,
finite differences of the CSV's columns for the rates, the part surface for the positions,
scipy quadrature of the weld centreline for the sweep spacing, the profile's closed form for
the cruise speed.
"""

from __future__ import annotations

import dataclasses
import functools
import io
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from pipescan.io.config import config_from_dict
from pipescan.io.export import CSV_COLUMNS, write_trajectory_csv
from pipescan.planning.planner import plan_scan
from pipescan.planning.samples import KIND_CODES
from pipescan.planning.segments import SegmentKind

SPANS = {"circumferential": 0.2, "longitudinal": 0.08, "elbow": 0.2, "branch": 0.2}
SIDES = {
    "circumferential": ("above", "below"),
    "longitudinal": ("ccw", "cw"),
    "elbow": ("pipe", "elbow"),
    "branch": ("run", "branch"),
}
CASES = [(w, side, pat) for w, ss in SIDES.items() for side in ss for pat in ("simple", "meander")]
SPEED, ACCEL, JERK, TS = 0.03, 0.2, 1.5, 0.01
OFFSET, SWEEP = 0.01, 0.03

#: Explicit scan lengths (the scan keys default to "auto", which the path builder refuses).
LENGTHS = {"offset": 0.01, "sweep_length": 0.10, "spacing": 0.03}

#: These tests look at the motion of short scans; coverage has its own tests. A wide footprint
#: and no volume target keep the coverage checks out of the way.
MOTION_ONLY = {"probe": {"footprint": 0.05}, "checks": {"min_volume_coverage": 0.0}}


@functools.cache
def planned(weld: str, side: str, pattern: str):
    cfg = config_from_dict(
        {
            "weld": {"type": weld},
            "scan": {
                "side": side,
                "pattern": pattern,
                "span": SPANS[weld],
                "offset": OFFSET,
                "sweep_length": SWEEP,
                "spacing": 0.03,
                # the paper's sweep curves, which the geometry tests below check (the normal
                # sweeps are checked in test_scan.py and test_weld_geometry.py)
                "sweep_geometry": "paper",
            },
            "motion": {"speed": SPEED, "acceleration": ACCEL, "jerk": JERK, "sample_time": TS},
            **MOTION_ONLY,
        }  # fmt: skip
    )
    return plan_scan(cfg)


@functools.cache
def csv_table(weld: str, side: str, pattern: str) -> dict[str, np.ndarray]:
    """The plan's CSV, written and read back column by column (u, v empty -> NaN)."""
    plan = planned(weld, side, pattern)
    with tempfile.TemporaryDirectory() as d:
        path = write_trajectory_csv(plan.trajectory, Path(d) / "trajectory.csv")
        text = path.read_text()
    lines = text.splitlines()
    assert lines[0] == ",".join(CSV_COLUMNS)
    words = [ln.split(",", 3)[2] for ln in lines[1:]]
    body = "\n".join(ln.replace(f",{w},", ",0,", 1) for ln, w in zip(lines[1:], words, strict=True))
    data = np.genfromtxt(io.StringIO(body), delimiter=",", missing_values="", filling_values=np.nan)
    table = {name: data[:, i] for i, name in enumerate(CSV_COLUMNS)}
    table["kind"] = np.array(words)
    return table


def cols(table, names):
    return np.stack([table[n] for n in names], axis=-1)


X = ["x", "y", "z", "phi"]
DX = ["dx", "dy", "dz", "dphi"]
DDX = ["ddx", "ddy", "ddz", "ddphi"]
Q = ["q1", "q2", "q3", "q4"]
DQ = ["dq1", "dq2", "dq3", "dq4"]
DDQ = ["ddq1", "ddq2", "ddq3", "ddq4"]


@pytest.mark.parametrize("weld, side, pattern", CASES)
def test_forward_model_of_joint_samples_reproduces_task_samples(weld, side, pattern):
    plan = planned(weld, side, pattern)
    tr = plan.trajectory
    x_fk = plan.manipulator.forward(tr.q)
    np.testing.assert_allclose(x_fk[:, :3], tr.x[:, :3], atol=1e-9, rtol=0)
    np.testing.assert_allclose(x_fk[:, 3], tr.x[:, 3], atol=1e-9, rtol=0)  # phi, unwrapped
    dx_fk = plan.manipulator.task_velocity(tr.q, tr.dq)
    np.testing.assert_allclose(dx_fk, tr.dx, atol=1e-9, rtol=0)


def _interior(table, width=1):
    """Samples whose neighbours within ``width`` lie in the same segment."""
    seg = table["segment"]
    ok = np.ones(seg.shape, bool)
    for k in range(1, width + 1):
        ok[k:] &= seg[k:] == seg[:-k]
        ok[:-k] &= seg[:-k] == seg[k:]
    ok[:width] = ok[-width:] = False
    return ok


@pytest.mark.parametrize("weld, side, pattern", CASES)
@pytest.mark.parametrize("space", ["task", "joint"])
def test_finite_differences_of_csv_reproduce_rates(weld, side, pattern, space):
    table = csv_table(weld, side, pattern)
    names = (X, DX, DDX) if space == "task" else (Q, DQ, DDQ)
    p, v, a = (cols(table, n) for n in names)
    h = TS
    inner = _interior(table)[1:-1]
    fd_v = (p[2:] - p[:-2]) / (2 * h)
    fd_a = (v[2:] - v[:-2]) / (2 * h)
    # Bound the third derivative from the data itself: jerk ~ max |a[k+1] - a[k]| / h.
    jerk = np.max(np.abs(np.diff(a, axis=0)) / h, axis=0)
    # Central differences: |fd_v - v| <= jerk h^2 / 6; |fd_a - a| <= jerk h / 2 where the
    # jerk jumps; 12 printed digits add |p| 1e-12 / h. Factor 2 for the estimate of jerk.
    tol_v = 2 * jerk * h * h / 6 + 1e-11 * (1 + np.abs(p).max(axis=0)) / h
    tol_a = 2 * jerk * h / 2 + 1e-11 * (1 + np.abs(v).max(axis=0)) / h
    err_v = np.abs(fd_v - v[1:-1])[inner]
    err_a = np.abs(fd_a - a[1:-1])[inner]
    assert np.all(err_v <= tol_v), (err_v.max(axis=0), tol_v)
    assert np.all(err_a <= tol_a), (err_a.max(axis=0), tol_a)
    # and the rates are not trivially zero
    assert np.max(np.abs(v)) > 1e-3


@pytest.mark.parametrize("weld, side, pattern", CASES)
def test_speed_along_path_is_configured_speed_in_cruise_and_within_limits(weld, side, pattern):
    plan = planned(weld, side, pattern)
    tr = plan.trajectory
    scan_kinds = {KIND_CODES.index(k) for k in (SegmentKind.SWEEP, SegmentKind.PATH)}
    speed = np.linalg.norm(tr.dx[:, :3], axis=1)
    for i, kind in enumerate(tr.kinds):
        if kind not in (SegmentKind.SWEEP, SegmentKind.PATH, SegmentKind.INDEX):
            continue
        sel = tr.segment == i
        if not np.any(sel):
            continue
        assert np.all(speed[sel] <= SPEED * (1 + 1e-9))
        if KIND_CODES.index(kind) in scan_kinds:
            # v >= a^2/j: cruise lasts T - 2 (v/a + a/j) (closed form of the profile)
            length = tr.segment_length[i]
            cruise_time = length / SPEED - (SPEED / ACCEL + ACCEL / JERK)
            at_speed = np.abs(speed[sel] - SPEED) < 1e-9
            assert at_speed.sum() * TS == pytest.approx(cruise_time, abs=2.5 * TS)
    # path acceleration and jerk along the path: from the s column by differences
    for i in range(tr.segments):
        sel = tr.segment == i
        kind = tr.kinds[i]
        if kind in (SegmentKind.APPROACH, SegmentKind.RETRACT) or sel.sum() < 3:
            continue
        s = tr.s[sel]
        assert np.all(np.diff(s) / TS <= SPEED * (1 + 1e-9))
        acc = np.diff(s, 2) / TS**2
        assert np.all(np.abs(acc) <= ACCEL * (1 + 1e-6))


@pytest.mark.parametrize("weld, side, pattern", CASES)
def test_joint_rates_within_limits_and_report_passes(weld, side, pattern):
    plan = planned(weld, side, pattern)
    tr = plan.trajectory
    lim = plan.manipulator.limits
    assert np.all(np.abs(tr.dq) <= np.asarray(lim.velocity) * (1 + 1e-9))
    assert np.all(np.abs(tr.ddq) <= np.asarray(lim.acceleration) * (1 + 1e-9))
    dddq = np.diff(tr.ddq, axis=0) / TS
    assert np.all(np.abs(dddq) <= np.asarray(lim.jerk) * (1 + 1e-9))
    assert np.all(tr.q >= np.asarray(lim.position_min)) and np.all(
        tr.q <= np.asarray(lim.position_max)
    )
    assert plan.report.ok, [v.message for v in plan.report.violations]


@pytest.mark.parametrize("weld, side, pattern", CASES)
def test_grid_rest_to_rest_home_and_continuity(weld, side, pattern):
    plan = planned(weld, side, pattern)
    tr = plan.trajectory
    k = np.arange(len(tr))
    np.testing.assert_allclose(tr.t, k * TS, rtol=0, atol=1e-12)
    assert np.all(np.diff(tr.t) > 0)
    assert tr.t[-1] >= tr.duration - 1e-9 and tr.t[-1] < tr.duration + TS
    home = np.asarray(plan.config.motion.home)
    np.testing.assert_array_equal(tr.q[0], home)
    np.testing.assert_array_equal(tr.q[-1], home)
    np.testing.assert_array_equal(tr.dq[-1], 0.0)
    np.testing.assert_array_equal(tr.ddq[-1], 0.0)
    # segment indices non-decreasing, each sample in the segment running at its time
    assert np.all(np.diff(tr.segment) >= 0)
    starts = tr.segment_start[tr.segment]
    ends = starts + tr.segment_duration[tr.segment]
    body = tr.segment < tr.segments - 1
    assert np.all(tr.t[body] >= starts[body] - 1e-9) and np.all(tr.t[body] < ends[body] + 1e-9)
    # continuity: no joint or phi step larger than the speed limit allows
    vmax = np.asarray(plan.manipulator.limits.velocity)
    assert np.all(np.abs(np.diff(tr.q, axis=0)) <= vmax * TS * (1 + 1e-6))
    assert np.max(np.abs(np.diff(tr.x[:, 3]))) < 0.1
    # kinds: approach first, retract last, scan kinds in between
    assert tr.kinds[0] is SegmentKind.APPROACH and tr.kinds[1] is SegmentKind.APPROACH
    assert tr.kinds[-1] is SegmentKind.RETRACT and tr.kinds[-2] is SegmentKind.RETRACT
    np.testing.assert_array_equal(tr.kind, [KIND_CODES.index(tr.kinds[s]) for s in tr.segment])
    with pytest.raises(ValueError):
        tr.q[0, 0] = 1.0


@pytest.mark.parametrize("weld, side, pattern", CASES)
def test_scan_samples_on_surface_with_weld_coordinates(weld, side, pattern):
    plan = planned(weld, side, pattern)
    tr = plan.trajectory
    surface = plan.weld.surface(plan.path.side)
    scan = np.isin(tr.kind, [KIND_CODES.index(k) for k in
                             (SegmentKind.SWEEP, SegmentKind.INDEX, SegmentKind.PATH)])  # fmt: skip
    np.testing.assert_allclose(surface.distance(tr.x[scan, :3]), 0.0, atol=1e-6)
    assert np.all(np.isfinite(tr.u[scan])) and np.all(np.isfinite(tr.v[scan]))
    assert np.all(np.isnan(tr.u[~scan])) and np.all(np.isnan(tr.v[~scan]))
    assert np.all(tr.v[scan] >= OFFSET - 1e-9)
    assert np.all(tr.v[scan] <= OFFSET + SWEEP + 1e-9)
    sweep_code = KIND_CODES.index(SegmentKind.SWEEP)
    if pattern == "simple":
        np.testing.assert_allclose(tr.v[scan], OFFSET, atol=1e-9)
        return
    # on sweeps v runs from c to c + L (or back) with the distance s travelled
    feet_u = []
    for i, kind in enumerate(tr.kinds):
        sel = tr.segment == i
        if kind is not SegmentKind.SWEEP or not np.any(sel):
            continue
        n_sweep = sum(1 for k in tr.kinds[:i] if k is SegmentKind.SWEEP)
        expect = OFFSET + tr.s[sel] if n_sweep % 2 == 0 else OFFSET + SWEEP - tr.s[sel]
        np.testing.assert_allclose(tr.v[sel], expect, atol=1e-9)
        assert np.ptp(tr.u[sel]) < 1e-12
        feet_u.append(tr.u[sel][0])
    assert np.all(tr.kind[tr.kind == sweep_code] == sweep_code)
    # feet d apart along the weld centreline: the test's own quadrature of |Phi'|
    feet = plan.path.feet
    curve = plan.weld.centreline
    gaps = [
        quad(lambda w: float(np.linalg.norm(curve.d1(w))), a, b, epsabs=1e-14, epsrel=1e-13)[0]
        for a, b in zip(feet[:-1], feet[1:], strict=True)
    ]
    np.testing.assert_allclose(gaps, 0.03, atol=1e-9)
    np.testing.assert_allclose(np.diff(feet_u), 0.03, atol=1e-9)


@pytest.mark.parametrize("weld, side, pattern", [CASES[0], CASES[-1], ("branch", "run", "meander")])
def test_tilt_is_angle_between_axis_and_normal(weld, side, pattern):
    plan = planned(weld, side, pattern)
    tr = plan.trajectory
    surface = plan.weld.surface(plan.path.side)
    scan = np.isfinite(tr.u)
    q = tr.q[scan]
    phi = q[:, 1] + q[:, 3] + plan.manipulator.design.phik
    axis = np.stack(
        [np.cos(q[:, 0]) * np.cos(phi), np.sin(q[:, 0]) * np.cos(phi), -np.sin(phi)], axis=1
    )
    n = surface.inward_normal(tr.x[scan, :3])
    ref = np.arccos(np.clip(np.sum(axis * n, axis=1), -1, 1))
    np.testing.assert_allclose(tr.tilt[scan], ref, atol=1e-7)
    # the orientation rule leaves no tilt inside the arm plane: n's arm-plane part is along x_e
    arm = np.stack([np.cos(q[:, 0]), np.sin(q[:, 0]), np.zeros(len(q))], axis=1)
    n_r = np.sum(n * arm, axis=1)
    rule = np.arctan2(-n[:, 2], n_r)
    np.testing.assert_allclose(np.angle(np.exp(1j * (rule - phi))), 0.0, atol=1e-9)


@pytest.mark.parametrize("shape", [(), (5,), (2, 3, 2)])
def test_orientation_rule_and_tilt_batch_equal_loop(shape):
    from pipescan.kinematics.manipulator import Manipulator
    from pipescan.planning.trajectory import orientation_from_normal, tilt_angle

    m = Manipulator.default()
    rng = np.random.default_rng(7)
    az = rng.uniform(-np.pi, np.pi, size=shape)
    pts = np.stack([0.3 * np.cos(az), 0.3 * np.sin(az), rng.uniform(-0.6, -0.3, size=shape)], -1)
    n = rng.normal(size=shape + (3,))
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    phi = orientation_from_normal(m, pts, n)
    axis = rng.normal(size=shape + (3,))
    axis /= np.linalg.norm(axis, axis=-1, keepdims=True)
    tilt = tilt_angle(axis, n)
    assert phi.shape == shape and tilt.shape == shape
    for idx in np.ndindex(*shape):
        assert orientation_from_normal(m, pts[idx], n[idx]) == pytest.approx(phi[idx], abs=1e-15)
        assert tilt_angle(axis[idx], n[idx]) == pytest.approx(tilt[idx], abs=1e-15)
        # independent: the angle from the dot product
        ref = np.arccos(np.clip(np.dot(axis[idx], n[idx]), -1.0, 1.0))
        assert tilt[idx] == pytest.approx(ref, abs=1e-7)


def test_orientation_rule_on_a_cylinder_points_radially_inward():
    from pipescan.kinematics.manipulator import Manipulator
    from pipescan.planning.trajectory import orientation_from_normal

    m = Manipulator.default()
    # with zk = 0 the arm plane contains the point: phi = pi exactly (probe pointing at z0)
    from pipescan.kinematics.manipulator import Design

    m0 = Manipulator(Design(zk=0.0), m.limits)
    az = np.linspace(-3, 3, 7)
    pts = np.stack([0.3 * np.cos(az), 0.3 * np.sin(az), np.full(7, -0.4)], -1)
    n = -pts.copy()
    n[:, 2] = 0.0
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    phi = orientation_from_normal(m0, pts, n)
    np.testing.assert_allclose(np.abs(phi), np.pi, atol=1e-12)


def test_build_trajectory_needs_passes_with_segments():
    from pipescan.errors import InputError
    from pipescan.kinematics.manipulator import Manipulator
    from pipescan.planning.motion_spec import MotionSpec
    from pipescan.planning.passes import PassSpec
    from pipescan.planning.trajectory import build_trajectory

    with pytest.raises(InputError, match="the plan has no passes"):
        build_trajectory(Manipulator.default(), (), MotionSpec())
    plan = planned("circumferential", "above", "meander")
    empty = dataclasses.replace(plan.path, segments=())
    with pytest.raises(InputError, match="scan path has no segments"):
        build_trajectory(Manipulator.default(), (PassSpec(empty),), MotionSpec())
    with pytest.raises(InputError, match="the first pass starts the plan"):
        build_trajectory(Manipulator.default(), (PassSpec(plan.path, 1.0),), MotionSpec())


def test_progress_is_reported_per_segment():
    from pipescan.planning.passes import PassSpec
    from pipescan.planning.trajectory import build_trajectory

    plan = planned("circumferential", "above", "meander")
    calls = []
    tr = build_trajectory(plan.manipulator, (PassSpec(plan.path),), plan.config.motion,
                          progress=lambda done, total: calls.append((done, total)))  # fmt: skip
    assert calls[-1] == (tr.segments, tr.segments)
    assert [c[0] for c in calls] == sorted(c[0] for c in calls)


@settings(max_examples=8, deadline=None, derandomize=True)
@given(
    weld=st.sampled_from(["branch", "circumferential", "elbow"]),
    start=st.floats(-3.0, 3.0),
    span=st.floats(0.05, 0.3),
    offset=st.floats(0.0, 0.03),
    pattern=st.sampled_from(["simple", "meander"]),
)
def test_random_scans_fk_and_surface(weld, start, span, offset, pattern):
    cfg = config_from_dict(
        {
            "weld": {"type": weld},
            "scan": {
                "pattern": pattern,
                "start_angle": start,
                "span": span,
                "offset": offset,
                "sweep_length": 0.03,
                "spacing": 0.03,
            },
            "motion": {"sample_time": 0.02},
        }  # fmt: skip
    )
    plan = plan_scan(cfg)
    tr = plan.trajectory
    np.testing.assert_allclose(plan.manipulator.forward(tr.q), tr.x, atol=1e-9, rtol=0)
    scan = np.isfinite(tr.u)
    surface = plan.weld.surface(plan.path.side)
    np.testing.assert_allclose(surface.distance(tr.x[scan, :3]), 0.0, atol=1e-6)
    assert np.all(tr.v[scan] >= offset - 1e-9)


@pytest.mark.parametrize(
    "weld, side",
    [("circumferential", "above"), ("circumferential", "below"), ("elbow", "pipe"),
     ("branch", "run"), ("branch", "branch"), ("longitudinal", "ccw"), ("longitudinal", "cw")],
)  # fmt: skip
def test_sweeps_follow_their_sweep_curves(weld, side):
    """Independent geometry of the sweep curves: vertical planes through z0 at the foot's
    azimuth (girth and branch welds), circles of constant height (the seam)."""
    plan = planned(weld, side, "meander")
    tr = plan.trajectory
    feet = plan.path.feet
    n_sweep = 0
    for i, kind in enumerate(tr.kinds):
        sel = tr.segment == i
        if kind is not SegmentKind.SWEEP:
            continue
        pts = tr.x[sel, :3]
        foot = feet[n_sweep]
        n_sweep += 1
        if weld == "longitudinal":
            np.testing.assert_allclose(pts[:, 2], foot, atol=1e-9)  # at the foot's height
            np.testing.assert_allclose(np.hypot(pts[:, 0], pts[:, 1]), 0.30, atol=1e-9)
        else:
            azimuth = np.arctan2(pts[:, 1], pts[:, 0])
            np.testing.assert_allclose(np.angle(np.exp(1j * (azimuth - foot))), 0.0, atol=1e-9)
    assert n_sweep == len(feet)


@pytest.mark.parametrize("start", [2.0, 3.0, -3.0])
def test_full_turn_from_any_start_keeps_theta1_inside_its_limits(start):
    """A full turn whose first foot is far from theta1 = 0 is taken at the 2 pi-equivalent that
    fits the theta1 range (otherwise, from 2.0 rad, it would end above the +7 rad limit)."""
    cfg = config_from_dict(
        {
            "weld": {"type": "circumferential"},
            "scan": {"pattern": "simple", "start_angle": start, "offset": 0.01},
            "motion": {"sample_time": 0.02},
            **MOTION_ONLY,
        }
    )
    plan = plan_scan(cfg)
    limits = plan.manipulator.limits
    theta1 = plan.trajectory.q[:, 0]
    assert theta1.max() - theta1.min() > 2 * np.pi - 0.1  # it really is a full turn
    assert limits.position_min[0] <= theta1.min() and theta1.max() <= limits.position_max[0]
    assert plan.report.ok, plan.report.violations


def _inward_normal_field(weld):
    """Independent inward normal of the scanned surface as an analytic (complex-safe) field."""
    if weld.weld_type == "branch":  # run pipe V2: axis Rz(gamma) y0 through (0, 0, z0k)
        axis = np.array([-np.sin(weld.gamma), np.cos(weld.gamma), 0.0])

        def field(p):
            q = p - np.array([0.0, 0.0, weld.z0k])
            m = q - (q @ axis)[..., None] * axis
            return -m / np.sqrt(np.sum(m * m, axis=-1))[..., None]

        return field
    # elbow torus: bend centre z_weld z0 + R_b e_b, bend plane spanned by e_b and z0
    e_b = np.array([np.cos(weld.bend_azimuth), np.sin(weld.bend_azimuth), 0.0])
    e3 = np.array([e_b[1], -e_b[0], 0.0])
    centre = weld.z_weld * np.array([0.0, 0.0, 1.0]) + weld.bend_radius * e_b

    def field(p):
        q = p - centre
        w = q - (q @ e3)[..., None] * e3
        m = q - weld.bend_radius * w / np.sqrt(np.sum(w * w, axis=-1))[..., None]
        return -m / np.sqrt(np.sum(m * m, axis=-1))[..., None]

    return field


@pytest.mark.parametrize("weld, side", [("branch", "run"), ("elbow", "elbow")])
def test_orientation_rates_match_cauchy_integral_reference(weld, side):
    """dphi/dt and d2phi/dt2 of scan samples against the orientation rule differentiated
    independently: phi along the local quadratic c(tau) = p + tau pdot + tau^2 pddot / 2 is
    analytic in tau, so Cauchy's integral formula on a circle in the complex tau plane (the
    trapezoidal rule, spectrally accurate) gives both derivatives to about 1e-13."""
    plan = planned(weld, side, "meander")
    tr = plan.trajectory
    zk = plan.manipulator.design.zk
    field = _inward_normal_field(plan.weld)
    on = np.isin(
        tr.kind, [KIND_CODES.index(SegmentKind.SWEEP), KIND_CODES.index(SegmentKind.INDEX)]
    )
    p, v, a = tr.x[on, :3], tr.dx[on, :3], tr.ddx[on, :3]

    def phi_along(tau):  # tau: complex, broadcast per sample
        c = p + tau[:, None] * v + 0.5 * tau[:, None] ** 2 * a
        n = field(c)
        x, y = c[:, 0], c[:, 1]
        big_v = np.sqrt(x * x + y * y - zk * zk)  # arm plane direction (x V + y zk, y V - x zk)
        n_r = (n[:, 0] * (x * big_v + y * zk) + n[:, 1] * (y * big_v - x * zk)) / (x * x + y * y)
        return np.arctan(-n[:, 2] / n_r)  # atan2(-n_z, n_r) up to a constant, analytic

    radius, m = 0.1, 24  # [s]; phi(c(tau)) is analytic far beyond this radius
    omega = np.exp(2j * np.pi * np.arange(m) / m)
    vals = np.stack([phi_along(np.full(len(p), radius * w)) for w in omega])  # (m, n)
    d1 = np.real(np.einsum("j,jn->n", omega**-1, vals)) / (m * radius)
    d2 = 2.0 * np.real(np.einsum("j,jn->n", omega**-2, vals)) / (m * radius**2)
    # WELDS.md asks for 1e-8 relative; the analytic chain rule is at rounding level
    np.testing.assert_allclose(tr.dx[on, 3], d1, rtol=0, atol=1e-10 * np.abs(d1).max())
    np.testing.assert_allclose(tr.ddx[on, 3], d2, rtol=0, atol=1e-10 * np.abs(d2).max())
    assert np.abs(d2).max() > 1e-3  # phi does turn along these scans


@pytest.mark.parametrize("weld, side", [("branch", "run"), ("elbow", "elbow")])
def test_sweep_offset_v_is_the_distance_from_the_weld_along_the_sweep(weld, side):
    """v of sweep samples against independent geometry: the run pipe's section length from
    r = r1 by scipy quadrature, or the torus circle's radius times the bend angle."""
    plan = planned(weld, side, "meander")
    tr, w = plan.trajectory, plan.weld
    sweep = np.flatnonzero(tr.kind == KIND_CODES.index(SegmentKind.SWEEP))[::7]
    p = tr.x[sweep, :3]
    if weld == "branch":
        c2 = np.cos(np.arctan2(p[:, 1], p[:, 0]) - w.gamma) ** 2
        ref = [
            quad(
                lambda r, k=k: np.sqrt(1.0 + (r * k / np.sqrt(w.r2**2 - r * r * k)) ** 2),
                w.r1, float(np.hypot(*pi[:2])), epsabs=1e-15, epsrel=1e-13,
            )[0]
            for pi, k in zip(p, c2, strict=True)
        ]  # fmt: skip
    else:
        e_b = np.array([np.cos(w.bend_azimuth), np.sin(w.bend_azimuth), 0.0])
        q = p - (w.z_weld * np.array([0.0, 0.0, 1.0]) + w.bend_radius * e_b)
        x1, x2 = q @ -e_b, -q[:, 2]
        ref = np.hypot(x1, x2) * np.arctan2(x2, x1)
    np.testing.assert_allclose(tr.v[sweep], ref, rtol=0, atol=1e-9)


def _branch_solid_distance(weld, p):
    """Signed distance of points from the branch pipe and the run pipe taken as solids [m]
    (positive outside), written out here independently of the weld classes."""
    axis = np.array([-np.sin(weld.gamma), np.cos(weld.gamma), 0.0])
    rel = p - np.array([0.0, 0.0, weld.z0k])
    to_run_axis = np.linalg.norm(rel - np.outer(rel @ axis, axis), axis=1)
    run = to_run_axis - weld.r2
    branch = np.where(p[:, 2] > weld.z0k, np.hypot(p[:, 0], p[:, 1]) - weld.r1, np.inf)
    return np.minimum(run, branch)


@pytest.mark.parametrize("side", ["run", "branch"])
def test_approach_and_retract_stay_clear_of_the_pipes(side):
    """The joint-space moves turn theta1 in the parked posture and change the posture at a fixed
    azimuth, so the probe never passes through the run pipe (a straight joint-space move
    from the end of a full turn back to home swept it 9 cm into the run pipe)."""
    cfg = config_from_dict({"weld": {"type": "branch"}, "scan": {"side": side, **LENGTHS},
                            "motion": {"sample_time": 0.02}})  # fmt: skip
    plan = plan_scan(cfg)
    tr = plan.trajectory
    moving = np.isin(tr.kind, [KIND_CODES.index(SegmentKind.APPROACH),
                               KIND_CODES.index(SegmentKind.RETRACT)])  # fmt: skip
    clearance = _branch_solid_distance(plan.weld, tr.x[moving, :3])
    assert clearance.min() > -1e-9
    # the turn of theta1 happens in the home posture
    home = np.asarray(cfg.motion.home)
    joint_space = np.isnan(np.asarray(tr.segment_length)[tr.segment])  # not touch-down/lift-off
    turning = joint_space & (np.abs(tr.dq[:, 0]) > 1e-9)
    assert turning.sum() > 10
    np.testing.assert_allclose(tr.q[turning, 1:], np.broadcast_to(home[1:], (turning.sum(), 3)),
                               atol=1e-9)  # fmt: skip
