"""Each check alone on small synthetic blocks: reference values computed here, and the same
result however the samples are cut into blocks."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pipescan.kinematics import singularity
from pipescan.kinematics.manipulator import Design, JointLimits, Manipulator
from pipescan.planning.checks import (
    ClearanceCheck,
    JointJerkCheck,
    JointPositionCheck,
    PlanChecks,
    SingularityCheck,
    SpacingSummary,
    TiltCheck,
    spacing_violation,
)
from pipescan.planning.checks.joints import joint_rate_checks
from pipescan.planning.checks_spec import ChecksSpec
from pipescan.planning.samples import MotionKind

TS = 0.01
MOTIONS = (MotionKind.JOINT_SPACE, MotionKind.CARTESIAN, MotionKind.JOINT_SPACE)


def _feed(check, blocks, motions=MOTIONS):
    for b in blocks:
        check.update(b, motions)
    return check


def test_joint_position_flags_worst_sample_per_segment(make_block):
    q = np.tile([0.0, 3.0, 0.3, 0.2], (20, 1))  # inside every limit
    limits = JointLimits()
    qmax0 = float(limits.position_max[0])
    q[3, 0], q[7, 0], q[15, 0] = qmax0 + 0.1, qmax0 + 0.3, qmax0 + 0.2
    block = make_block(20, q=q)
    found = _feed(JointPositionCheck(limits), [block]).violations()
    assert [(v.segment, v.t, v.joint) for v in found] == [(0, 7 * TS, "theta1"),
                                                          (1, 15 * TS, "theta1")]  # fmt: skip
    assert found[0].value == pytest.approx(qmax0 + 0.3) and found[0].limit == qmax0
    assert "segment 0 (approach)" in found[0].message


def test_jerk_needs_the_last_ddq_of_the_previous_block(make_block, split):
    ddq = np.zeros((20, 4))
    ddq[10:, 0] = 1.0  # a step at sample 10: jerk 1 / TS there, nothing else
    block = make_block(20, ddq=ddq)
    limits = JointLimits()
    for sizes in ([20], [10], [3, 7, 1]):
        check = _feed(JointJerkCheck(np.asarray(limits.jerk), TS), split(block, sizes))
        assert check.max_abs[0] == pytest.approx(1.0 / TS, rel=1e-12)
        assert np.all(check.max_abs[1:] == 0.0)
    tight = np.array([50.0, 1.0, 1.0, 1.0])
    found = _feed(JointJerkCheck(tight, TS), split(block, [10])).violations()
    assert [(v.segment, v.t, v.joint) for v in found] == [(1, 10 * TS, "theta1")]


def test_rate_checks_track_the_largest_rate(make_block, split):
    block = make_block(30, seed=3, dq=np.linspace(-2, 1, 120).reshape(30, 4))
    vel, acc, jerk = joint_rate_checks(JointLimits(), TS)
    for b in split(block, [4, 11]):
        vel.update(b, MOTIONS)
    np.testing.assert_array_equal(vel.max_abs, np.abs(block.dq).max(axis=0))


def test_singularity_margins_and_distances(make_block):
    design = Design()
    q = np.tile([0.0, 3.0, 0.3, 0.2], (20, 1))
    q[5, 2] = 0.01  # |d3| 0.01 < 0.05
    block = make_block(20, q=q)
    check = _feed(SingularityCheck(design, 0.05, 0.05), [block])
    d3, rho = singularity.joint_margins(design, q)
    assert check.min_d3_m == pytest.approx(float(np.min(np.abs(d3))))
    assert check.min_d3_m == pytest.approx(0.01)
    assert check.min_rho_m == pytest.approx(float(np.min(np.abs(rho))))
    dist2 = singularity.distance_to_type2(design, block.x)
    assert check.min_distance_type2_m == pytest.approx(float(np.min(dist2)))
    found = check.violations()
    assert [(v.check, v.segment, v.t) for v in found] == [("singularity_d3", 0, 5 * TS)]


def test_tilt_is_measured_where_defined(make_block, split):
    tilt = np.full(20, np.radians(10.0))
    tilt[:10] = np.nan
    tilt[13] = np.radians(45.0)
    tilt[17] = np.radians(45.0)  # equal: the first wins
    block = make_block(20, tilt=tilt)
    for sizes in ([20], [14], [5, 9, 3]):
        check = _feed(TiltCheck(40.0), split(block, sizes))
        assert check.max_tilt_deg == pytest.approx(45.0)
        assert check.max_tilt_t_s == pytest.approx(13 * TS) and check.max_tilt_segment == 1
        assert [(v.segment, v.t) for v in check.violations()] == [(1, 13 * TS)]
    empty = _feed(TiltCheck(40.0), [make_block(5, tilt=np.full(5, np.nan))])
    assert math.isnan(empty.max_tilt_deg) and empty.max_tilt_t_s is None


class _Floor:
    """Bodies whose distance from the part is ``d3 - z0`` (1-Lipschitz in ``d3``), the holder's
    ``contact`` more while on the surface; every body nearest to the one solid, "floor"."""

    def __init__(self, z0: float, contact: float = 0.0) -> None:
        from pipescan.kinematics import Design

        self.z0, self.contact = z0, contact
        self.design = Design()
        self.holder, self.link_radius = (0.03, 0.02, 0.04), (0.02, 0.02, 0.02)
        self.link1_start = 0.2

    def nearest_solids(self, q, *, on_surface=None, side=None):
        return [("floor",) * 4 for _ in np.asarray(q).reshape(-1, 4)]

    def distances(self, q, *, on_surface=None, side=None):
        d = np.repeat((np.asarray(q)[:, 2] - self.z0)[:, None], 4, axis=1)
        d[:, 3] += self.contact * np.asarray(on_surface, dtype=float)
        return d


def test_clearance_on_every_sample_of_every_body(make_block, split):
    q = np.zeros((30, 4))
    q[:, 2] = 0.1 + 0.001 * np.arange(30)
    q[5, 2] = -0.02  # inside, joint-space segment 0
    q[15, 2] = -0.5  # deeper, on the Cartesian segment 1: measured too (every sample)
    q[25, 2] = 0.003  # nearer than the 5 mm asked, joint-space segment 2
    seg = np.repeat([0, 1, 2], 10)
    block = make_block(30, q=q, segments=tuple(seg), kinds=("approach", "sweep", "retract"))
    check = _feed(ClearanceCheck(_Floor(0.0, contact=0.7), 0.005), [block])
    assert check.min_clearance_m == {
        "link1": pytest.approx(-0.5),
        "link2": pytest.approx(-0.5),
        "link3": pytest.approx(-0.5),
        "holder": pytest.approx(-0.02),
    }
    holder = [(v.segment, v.t, v.value) for v in check.violations() if v.body == "holder"]
    assert {v.solid for v in check.violations()} == {"floor"}
    assert all("from the floor" in v.message for v in check.violations())
    assert holder == [(0, pytest.approx(5 * TS), pytest.approx(-0.02)),
                      (2, pytest.approx(25 * TS), pytest.approx(0.003))]  # fmt: skip
    assert len(check.violations()) == 3 * 3 + 2
    # fed in pieces, the same
    pieces = _feed(ClearanceCheck(_Floor(0.0, contact=0.7), 0.005), split(block, [7, 13, 10]))
    assert pieces.min_clearance_m == check.min_clearance_m
    assert pieces.violations() == check.violations()


def test_spacing_violation_from_a_typed_summary():
    assert spacing_violation(None, 1e-3) is None
    assert spacing_violation(SpacingSummary("exact"), 1e-3) is None
    assert spacing_violation(SpacingSummary("exact", 0.03, 5e-4, 1.7, 0.02), 1e-3) is None
    v = spacing_violation(SpacingSummary("taylor", 0.03, 2e-3, 6.7, 0.02), 1e-3)
    assert v is not None and v.check == "spacing" and v.segment is None and v.value == 2e-3
    assert "method taylor" in v.message


def test_whole_report_is_the_same_however_the_blocks_are_cut(make_block, split):
    rng = np.random.default_rng(7)
    n = 60
    q = np.tile([0.0, 3.0, 0.3, 0.2], (n, 1)) + 0.05 * rng.standard_normal((n, 4))
    ddq = 3.0 * rng.standard_normal((n, 4))
    seg = np.repeat([0, 1, 2], 20)
    block = make_block(n, q=q, ddq=ddq, dq=rng.standard_normal((n, 4)),
                       segments=tuple(seg), kinds=("approach", "sweep", "retract"))  # fmt: skip
    m = Manipulator.default()
    spec = ChecksSpec(tilt_limit_deg=4.0)

    def report(sizes):
        run = PlanChecks(m, spec, TS, _Floor(-0.1))  # type: ignore[arg-type]
        for b in split(block, sizes):
            run.update(b, MOTIONS)
        return run.report(duration=n * TS, segments=3, path_length=1.0,
                          spacing=SpacingSummary("exact", 0.03, 0.0, 0.0, 0.03))  # fmt: skip

    whole = report([n])
    assert whole.violations  # jerk and tilt break their limits
    for sizes in ([1], [7, 13], [19, 1, 1, 30]):
        assert report(sizes) == whole
