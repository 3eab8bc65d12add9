"""Clearance of the whole arm: solids, bodies, the check, re-planned transits, refused arms."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pipescan.errors import ConfigError
from pipescan.geometry.solids import Cylinder, HalfSpace, Intersection, Slab, SolidTorus
from pipescan.geometry.welds import CircumferentialWeld
from pipescan.kinematics import Manipulator
from pipescan.kinematics.bodies import link_segments, transducer_frame
from pipescan.kinematics.chain import chain_transforms
from pipescan.planning.arm_clearance import ArmClearance
from pipescan.planning.bodies_spec import BodiesSpec
from pipescan.planning.coverage.part import PartSpec, ProbeSpec
from pipescan.planning.profile import joint_move
from pipescan.planning.transit import TransitGuard, clear_transit

coord = st.floats(-0.6, 0.6)
point = st.tuples(coord, coord, coord).map(np.array)


def _fine(a, b, n=20001):
    t = np.linspace(0.0, 1.0, n)[:, None]
    return a + t * (b - a)


# --- solids: closed forms against fine sampling -------------------------------------------------
@settings(max_examples=40, deadline=None)
@given(point, point, st.floats(0.005, 0.05), st.tuples(coord, coord, st.floats(0.2, 1.0)))
def test_capsule_against_a_cylinder_is_the_segment_distance_to_the_axis(a, b, r, axis):
    cyl = Cylinder("pipe", 0.3, np.array([0.05, -0.02, 0.1]), np.array(axis))
    u = cyl.axis
    pts = _fine(a, b) - cyl.origin
    perp = pts - (pts @ u)[:, None] * u
    ref = np.linalg.norm(perp, axis=1).min() - 0.3 - r
    got = float(cyl.capsule_distance(a[None], b[None], r)[0])
    assert ref - 1e-4 <= got <= ref + 1e-12  # the sampled reference is never below the truth


def _box_points(centre, axes, half, n=41):
    g = np.linspace(-1.0, 1.0, n)
    out = []
    for i in range(3):
        j, k = [m for m in range(3) if m != i]
        u, v = np.meshgrid(g, g, indexing="ij")
        for s in (-1.0, 1.0):
            local = np.zeros(u.shape + (3,))
            local[..., i], local[..., j], local[..., k] = s, u, v
            out.append((local * half).reshape(-1, 3) @ axes + centre)
    return np.concatenate(out)


@settings(max_examples=25, deadline=None)
@given(point, st.floats(0, 2 * math.pi), st.floats(0, math.pi), st.floats(0, 2 * math.pi))
def test_box_against_a_cylinder_slab_and_half_space_as_dense_face_sampling(c, a1, a2, a3):
    def rz(t):
        c, s_ = math.cos(t), math.sin(t)
        return np.array([[c, -s_, 0], [s_, c, 0], [0, 0, 1]])

    def ry(t):
        c, s_ = math.cos(t), math.sin(t)
        return np.array([[c, 0, s_], [0, 1, 0], [-s_, 0, c]])

    axes = (rz(a1) @ ry(a2) @ rz(a3)).T  # rows: the box axes
    half = np.array([0.02, 0.015, 0.01])
    pts = _box_points(c, axes, half)
    cyl = Cylinder("pipe", 0.2, np.zeros(3), np.array([0.0, 1.0, 0.0]))
    n = np.array([0.3, -0.4, 0.866])
    n = n / np.linalg.norm(n)
    for solid in (cyl, HalfSpace("h", np.array([0.1, 0, 0]), n),
                  Slab("s", np.array([0, 0, 0.05]), n, 0.03)):  # fmt: skip
        ref = float(solid.distance(pts).min())
        got = float(solid.box_distance(c[None], axes[None], half)[0])
        if ref > 0.0:  # outside: exact (dense sampling is within 1e-3 of the true minimum)
            assert ref - 1e-3 <= got <= ref + 1e-12, solid.name
        else:
            assert got <= 1e-12, solid.name


@settings(max_examples=30, deadline=None)
@given(point, point)
def test_finite_ring_and_torus_are_lower_bounds_close_to_the_truth(a, b):
    """A ring (cylinder and slab) and a torus: never above the exact point distances of a fine
    polyline, at most a few mm below (the ring's edge, the torus's sampling)."""
    ring = Intersection(
        "ring", (Cylinder("c", 0.33), Slab("s", np.zeros(3), np.array([0, 0, 1.0]), 0.04))
    )
    pts = _fine(a, b)
    rho, z = np.hypot(pts[:, 0], pts[:, 1]), np.abs(pts[:, 2])
    out_r, out_z = np.maximum(rho - 0.33, 0), np.maximum(z - 0.04, 0)
    exact = np.where((out_r > 0) | (out_z > 0), np.hypot(out_r, out_z),
                     np.maximum(rho - 0.33, z - 0.04)).min()  # fmt: skip
    got = float(ring.capsule_distance(a[None], b[None], 0.01)[0]) + 0.01
    assert got <= exact + 1e-9
    assert got >= exact - max(0.3 * max(exact, 0.0), 1e-4)  # only the rim's corner is rounded down
    torus = SolidTorus("t", np.array([0.45, 0, -0.3]), np.array([-1.0, 0, 0]),
                       np.array([0, 0, -1.0]), np.array([0, 1.0, 0]), 0.45, 0.3)  # fmt: skip
    q = pts - torus.centre
    ref = (np.hypot(np.hypot(q @ torus.e1, q @ torus.e2) - 0.45, q @ torus.e3) - 0.3).min()
    got = float(torus.capsule_distance(a[None], b[None], 0.0)[0])
    assert ref - 0.003 <= got <= ref + 1e-9


# --- the arm's bodies --------------------------------------------------------------------------
def test_link_segments_and_transducer_frame_follow_the_chain():
    m = Manipulator.default()
    q = np.random.default_rng(3).uniform([-3, 1.5, 0.1, -2], [3, 4.5, 0.9, 2], (7, 2, 4))
    frames = chain_transforms(m.design, q)  # the 4x4 chain, an independent derivation
    seg = link_segments(m.design, q, r0=0.33)
    np.testing.assert_allclose(seg[..., 0, 1, :], frames[..., 1, :3, 3], atol=1e-14)  # joint 2
    np.testing.assert_allclose(seg[..., 1, 1, :], frames[..., 3, :3, 3], atol=1e-14)  # joint 4
    a4_end = frames[..., 3, :3, 3] + m.design.a4 * frames[..., 4, :3, 0]
    np.testing.assert_allclose(seg[..., 2, 1, :], a4_end, atol=1e-14)
    np.testing.assert_allclose(np.linalg.norm(seg[..., 0, 0, :], axis=-1), 0.33, atol=1e-14)
    p, axes = transducer_frame(m.design, q)
    np.testing.assert_allclose(p, frames[..., -1, :3, 3], atol=1e-14)
    np.testing.assert_allclose(np.swapaxes(axes, -1, -2), frames[..., -1, :3, :3], atol=1e-14)


def test_slide_clearance_on_a_girth_weld_is_the_segment_distance_to_the_axis_less_the_radii():
    m = Manipulator.default()
    weld = CircumferentialWeld(radius=0.3, z_weld=-0.3)
    bodies = BodiesSpec(link_radius=(0.02, 0.018, 0.012))
    pipe = weld.solids()[0]
    rng = np.random.default_rng(5)
    q = rng.uniform([-3, 2.6, 0.1, -2], [3, 3.6, 0.9, 2], (50, 4))
    seg = link_segments(m.design, q)
    got = pipe.capsule_distance(seg[:, 1, 0], seg[:, 1, 1], 0.018)
    ref = [np.hypot(*_fine(a, b)[:, :2].T).min() - 0.3 - 0.018 for a, b in seg[:, 1]]
    np.testing.assert_allclose(got, ref, atol=1e-6)
    arm = ArmClearance.build(m.design, weld, PartSpec(cap_height=0.0), ProbeSpec(), bodies)
    # the arm's link-2 column is that distance wherever the pipe is the nearest solid
    ring = [float(arm.ring.capsule_distance(a[None], b[None], 0.018)[0]) for a, b in seg[:, 1]]
    d, ref = arm.distances(q)[:, 1], np.minimum(got, ring)
    near = ref < 0.05  # exact there; farther off, lower bounds
    assert near.sum() > 10 and np.all(d <= ref + 1e-9)
    np.testing.assert_allclose(d[near], ref[near], atol=1e-9)


# --- plans ---------------------------------------------------------------------------------------
def _tee(**tables):
    from pipescan.io.config import config_from_dict

    data = {"weld": {"type": "branch"}, "motion": {"sample_time": 0.02},
            "scan": {"sides": ["run"], "start_angle": 1.3, "span": 0.5}}  # fmt: skip
    for k, v in tables.items():
        data.setdefault(k, {}).update(v)
    return config_from_dict(data)


def test_the_default_tee_passes_with_every_body_clear():
    from pipescan.planning.planner import plan_scan

    plan = plan_scan(_tee())
    assert plan.report.ok, [v.message for v in plan.report.violations]
    clear = plan.report.clearance_m
    assert clear is not None and min(clear.values()) >= 0.005  # type: ignore[type-var]
    assert plan.report.to_dict()["clearance_m"] == clear


def test_a_thick_slide_hits_the_branch_pipe_and_fails_with_clearance():
    from pipescan.planning.planner import plan_scan

    plan = plan_scan(_tee(bodies={"link_radius": [0.025, 0.03, 0.012]}))
    hits = [v for v in plan.report.violations if v.check == "clearance"]
    assert hits and not plan.report.ok
    assert all("link2" in v.message for v in hits)
    assert plan.report.clearance_m["link2"] < 0.0  # type: ignore[index]


def _run_pipe_distance_of_the_slide(plan, t, radius):
    """Link 2's distance from the tee's run pipe at time ``t``, from the chain's frames and a
    finely sampled segment (independent of the solids' closed forms)."""
    traj = plan.trajectory
    k = int(np.argmin(np.abs(traj.t - t)))
    frames = chain_transforms(plan.manipulator.design, traj.q[k])
    # the slide runs from the joint-2 axis (after Tx(a1)) to the joint-4 axis (after Tz(d3))
    j2, j4 = frames[1][:3, 3], frames[3][:3, 3]
    weld = plan.weld
    pts = _fine(j2, j4) - np.array([0.0, 0.0, weld.z0k])
    u = weld.run_axis / np.linalg.norm(weld.run_axis)
    perp = pts - (pts @ u)[:, None] * u
    return float(np.linalg.norm(perp, axis=1).min()) - weld.r2 - radius


def test_a_thick_slide_on_the_branch_side_hits_the_run_pipe_and_fails_with_clearance():
    from pipescan.planning.planner import plan_scan

    plan = plan_scan(_tee(bodies={"link_radius": [0.025, 0.04, 0.012]},
                          scan={"sides": ["branch"]}))  # fmt: skip
    hits = [v for v in plan.report.violations if v.check == "clearance"]
    assert hits and not plan.report.ok
    assert {(v.body, v.solid) for v in hits} == {("link2", "run")}
    worst = min(hits, key=lambda v: v.value)
    assert worst.value < 0.0 and "link2 from the run pipe" in worst.message
    ref = _run_pipe_distance_of_the_slide(plan, worst.t, 0.04)
    assert abs(worst.value - ref) < 1e-5  # the sampled reference: 1e-5 m apart at most
    cause = [c for c in plan.report.causes if c.kind == "clearance"][0]
    assert "inside the run pipe" in cause.hint and "link_radius[1]" in cause.hint


def test_the_reported_clearance_is_close_to_the_smallest_over_every_sample():
    from pipescan.planning.checks.clearance import STRIDE
    from pipescan.planning.planner import plan_scan
    from pipescan.planning.samples import MotionKind

    plan = plan_scan(_tee(motion={"sample_time": 0.004}, scan={"sides": ["run", "branch"]}))
    cfg, traj = plan.config, plan.trajectory
    assert len(traj) > 20 * STRIDE
    arm = ArmClearance.build(plan.manipulator.design, cfg.weld, cfg.part, cfg.probe, cfg.bodies,
                             mounts_deg={s.side: s.mount_deg for s in plan.coverage.sides},
                             min_clearance=cfg.checks.min_clearance,
                             standoff=cfg.motion.standoff)  # fmt: skip
    cartesian = np.array([m is MotionKind.CARTESIAN for m in traj.motions])
    every = arm.distances(traj.q, on_surface=cartesian[traj.segment], side=traj.side)
    assert len(np.unique(traj.side)) == 2  # both sides, two mounts
    reported = plan.report.clearance_m
    for i, body in enumerate(("link1", "link2", "link3", "holder")):
        # the smallest of the samples measured: never below the smallest of all, and within
        # the little the distance dips between two measured samples of a smooth motion
        assert every[:, i].min() - 1e-12 <= reported[body] <= every[:, i].min() + 1e-6, body
    # where: the sample at clearance_at's time has that clearance, off the solid named (link 2
    # measured against each solid on its own, with the solids' own capsule distances)
    at = plan.report.clearance_at
    for i, body in enumerate(("link1", "link2", "link3", "holder")):
        k = int(np.argmin(np.abs(traj.t - at[body]["t_s"])))
        assert traj.segment[k] == at[body]["segment"]
        assert every[k, i] == pytest.approx(reported[body], abs=1e-12)
    k = int(np.argmin(np.abs(traj.t - at["link2"]["t_s"])))
    a, b = link_segments(plan.manipulator.design, traj.q[k], r0=arm.link1_start)[1]
    apart = {s.name: float(s.capsule_distance(a[None], b[None], cfg.bodies.link_radius[1])[0])
             for s in (*arm.solids, arm.ring)}
    assert min(apart, key=apart.get) == at["link2"]["solid"]


def test_a_retract_through_the_pipe_is_lifted_along_the_normal_first():
    m = Manipulator.default()
    weld = CircumferentialWeld(radius=0.3, z_weld=-0.3)
    arm = ArmClearance.build(m.design, weld, PartSpec(), ProbeSpec(), BodiesSpec(),
                             min_clearance=0.005, standoff=0.02)  # fmt: skip
    guard = TransitGuard(m, arm, 0.005)
    lim = tuple(np.asarray(v, float) for v in (m.limits.velocity, m.limits.acceleration,
                                                 m.limits.jerk))  # fmt: skip
    q_standoff = np.asarray(m.inverse([0.32, 0.0, -0.3, math.pi], near=[0, 3.0, 0.3, 0.0]))
    home = np.array([0.0, 3.5347374890075924, 0.2751538135675721, -1.9976385512465682])

    def plain(a, b, posture=None):
        return [joint_move(a, b, *lim)]

    assert not guard.clear(plain(q_standoff, home))  # the straight move passes too near
    moves = clear_transit(plain, q_standoff, home, approach=False, guard=guard,
                          normal=np.array([-1.0, 0.0, 0.0]), limits=lim)  # fmt: skip
    assert len(moves) == 2 and guard.clear(moves)
    np.testing.assert_allclose(moves[0].start, q_standoff)
    np.testing.assert_allclose(moves[-1].target, home)
    lifted = np.asarray(m.forward(moves[0].target))
    assert lifted[0] > 0.32 + 0.02 and abs(lifted[1]) < 0.03 and abs(lifted[2] + 0.3) < 1e-9
    t = np.linspace(0, moves[0].duration, 400)
    assert arm.distances(moves[0].evaluate(t)[0]).min() >= 0.005


def test_a1_inside_the_clamped_pipe_is_refused_with_one_line(tmp_path):
    cfg = tmp_path / "small.toml"
    cfg.write_text('[weld]\ntype = "circumferential"\nradius = 0.0845\n[design]\na1 = 0.05\n')
    out = tmp_path / "out"
    proc = subprocess.run([sys.executable, "-m", "pipescan", "plan", str(cfg), "-o", str(out)],
                          capture_output=True, text=True)  # fmt: skip
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "design.a1 = 0.05" in lines[0] and "inside" in lines[0]
    assert not out.exists()


def test_a1_within_the_clamp_ring_and_a_home_inside_the_run_pipe_are_bad_input():
    with pytest.raises(ConfigError, match=r"^design\.a1 = 0\.45: must exceed the clamped pipe"):
        _tee(weld={"r1": 0.4, "r2": 0.5})
    with pytest.raises(ConfigError, match=r"^motion\.home = .*: puts \w+ [\d.]+ mm inside"):
        _tee(motion={"home": [0.0, math.pi, 0.75, 0.0]})


def test_clearance_causes_split_by_body_solid_and_scan_or_transit():
    from pipescan.planning.checks.causes import CauseContext, causes_of
    from pipescan.planning.checks.report import Violation
    from pipescan.planning.samples import MotionKind

    def v(seg, value, body, solid):
        return Violation("clearance", seg, 1.0, value, 0.005, "m", body=body, solid=solid)

    ctx = CauseContext(Manipulator.default().limits,
                       motions=(MotionKind.JOINT_SPACE, MotionKind.CARTESIAN),
                       link_radius=(0.025, 0.015, 0.012))  # fmt: skip
    found = causes_of([v(1, 0.001, "link2", "clamp ring"), v(1, -0.002, "link3", "clamp ring"),
                       v(1, -0.003, "link3", "clamp ring"), v(0, -0.1, "holder", "run"),
                       v(1, 0.004, "holder", "run"), v(1, -0.02, "link3", "branch")], ctx)
    assert [c.count for c in found] == [1, 1, 2, 1, 1]  # worst first: the transit 0.1 m deep
    assert "during an approach or retract" in found[0].hint and "run pipe" in found[0].hint
    # 25 mm short of the limit with a 12 mm link: thinning cannot clear it
    assert "link3 comes 20.0 mm inside the branch pipe" in found[1].hint
    assert "link_radius" not in found[1].hint and "another design" in found[1].hint
    assert "link3 comes 3.0 mm inside the clamp ring while scanning" in found[2].hint
    assert "link_radius[2] less by at least 8.0 mm" in found[2].hint
    assert "BodiesSpec.clamp_ring" in found[2].hint
    assert "link2 comes within 1.0 mm of the clamp ring" in found[3].hint
    assert "probe holder comes within 4.0 mm of the run pipe" in found[4].hint
    assert "holder_width" in found[4].hint


def test_where_turning_in_the_home_posture_hits_the_run_pipe_the_turn_is_made_tucked():
    from pipescan.planning.planner import plan_scan
    from pipescan.planning.samples import KIND_CODES, SegmentKind

    # a tee nearly as wide as its run pipe: the home posture, clear at its own azimuth, dips
    # into the run pipe a quarter turn away, where this scan starts
    plan = plan_scan(_tee(weld={"r1": 0.5, "r2": 0.6}, design={"a1": 0.65},
                          scan={"sides": ["run"], "start_angle": 2.0, "span": 0.3,
                                "spacing": 0.008}))  # fmt: skip
    cfg, traj = plan.config, plan.trajectory
    arm = ArmClearance.build(plan.manipulator.design, cfg.weld, cfg.part, cfg.probe, cfg.bodies)
    home = np.asarray(cfg.motion.home)
    turn = np.column_stack([np.linspace(home[0], 2.0, 50), np.tile(home[1:], (50, 1))])
    assert arm.distances(turn).min() < -0.05  # the plain transit's turn: 5 cm deep at least
    assert not [v for v in plan.report.violations if v.check == "clearance"]
    assert plan.report.clearance_m["holder"] >= 0.005  # type: ignore[index]
    approach = np.flatnonzero(traj.kind == KIND_CODES.index(SegmentKind.APPROACH))
    q = traj.q[approach]
    # half way round, theta1 turns with the slide horizontal and drawn in, the last link out
    k = int(np.argmin(np.abs(q[:, 0] - 0.5 * (home[0] + 2.0))))
    assert abs(q[k, 0] - 0.5 * (home[0] + 2.0)) < 0.05
    np.testing.assert_allclose(q[k, 1:], [math.pi / 2, 0.06, -math.pi / 2], atol=1e-6)


def test_the_clearance_check_is_the_same_however_a_real_plan_is_cut(split):
    from pipescan.planning.checks.clearance import ClearanceCheck
    from pipescan.planning.planner import plan_scan

    plan = plan_scan(_tee(bodies={"link_radius": [0.025, 0.03, 0.012]}))  # the slide hits
    cfg, traj = plan.config, plan.trajectory
    arm = ArmClearance.build(plan.manipulator.design, cfg.weld, cfg.part, cfg.probe, cfg.bodies,
                             mounts_deg={s.side: s.mount_deg for s in plan.coverage.sides},
                             min_clearance=0.005, standoff=cfg.motion.standoff)  # fmt: skip

    def fed(sizes):
        check = ClearanceCheck(arm, 0.005)
        for block in split(traj, sizes):
            check.update(block, traj.motions)
        return check.min_clearance_m, check.violations()

    whole = fed([len(traj)])
    assert whole[1] and whole[0]["link2"] < 0.0  # type: ignore[operator]
    assert whole[0] == plan.report.clearance_m
    for sizes in ([1, 5, 3, 700], [37] * 200, [8] * 40 + [1001]):
        assert fed(sizes) == whole


def test_a_box_the_pipe_axis_runs_through_is_a_pipe_radius_inside():
    # a 4 cm cube on the axis of a 0.3 m pipe, turned every way: its deepest point is on the axis
    cyl = Cylinder("pipe", 0.3, np.zeros(3), np.array([0.0, 0.0, 1.0]))
    rng = np.random.default_rng(3)
    for _ in range(20):
        axes = np.linalg.qr(rng.standard_normal((3, 3)))[0]
        centre = np.array([0.01, -0.005, 0.2])
        got = float(cyl.box_distance(centre[None], axes[None], np.full(3, 0.02))[0])
        pts = _box_points(centre, axes, np.full(3, 0.02), n=61)
        inner = np.linspace(-0.02, 0.02, 41)  # the box's inside too: the axis passes there
        grid = np.stack(np.meshgrid(inner, inner, inner, indexing="ij"), -1).reshape(-1, 3)
        ref = float(cyl.distance(np.concatenate([pts, grid @ axes + centre])).min())
        assert ref - 1e-3 <= got <= ref + 1e-12 and got < -0.299
