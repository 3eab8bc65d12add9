"""Checks: a plan crossing a margin or limit is flagged at the right sample, once per segment."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

from pipescan.io.config import config_from_dict
from pipescan.kinematics import Manipulator
from pipescan.planning.checks import REPORT_SCHEMA, Violation, check_trajectory, jsonable
from pipescan.planning.planner import plan_scan

#: Explicit scan lengths (the scan keys default to "auto", which the path builder refuses).
LENGTHS = {"offset": 0.01, "sweep_length": 0.10, "spacing": 0.03}

#: A short scan whose coverage is left out of the way (a wide footprint, no volume target):
#: these tests look at the motion's checks; the coverage checks have their own tests.
BASE = {
    "weld": {"type": "circumferential"},
    "scan": {
        "span": 0.2,
        "sweep_length": 0.03,
        "pattern": "meander",
        "offset": 0.01,
        "spacing": 0.03,
    },
    "probe": {"footprint": 0.05},
    "checks": {"min_volume_coverage": 0.0},
}


def _plan(**tables):
    data = {k: dict(v) for k, v in BASE.items()}
    for name, table in tables.items():
        data.setdefault(name, {}).update(table)
    return plan_scan(config_from_dict(data))


def _checked_under(plan, **limits):
    """The plan's trajectory checked against other joint limits than it was timed for.

    A plan is timed within its own joint limits, so the joint-rate checks are tested on a
    trajectory held to lower limits after it was planned.
    """
    lim = dataclasses.replace(plan.manipulator.limits, **limits)
    manipulator = Manipulator(plan.manipulator.design, lim)
    report = check_trajectory(plan.trajectory, manipulator, plan.config.checks,
                              path_length=plan.path.length)  # fmt: skip
    return dataclasses.replace(plan, report=report)


def _expected_worst(tr, values, broken, worst="max"):
    """{segment: time of its worst broken sample}, computed here from the trajectory columns."""
    out = {}
    for i in np.unique(tr.segment[broken]):
        sel = np.flatnonzero((tr.segment == i) & broken)
        k = sel[np.argmax(values[sel])] if worst == "max" else sel[np.argmin(values[sel])]
        out[int(i)] = float(tr.t[k])
    return out


def _found(report, check, joint=None):
    return {
        v.segment: v.t
        for v in report.violations
        if v.check == check and (joint is None or v.joint == joint)
    }


def test_default_like_plan_passes_and_report_is_json():
    plan = _plan()
    rep = plan.report
    assert rep.ok and rep.violations == ()
    d = rep.to_dict()
    text = json.dumps(d, allow_nan=False)
    back = json.loads(text)
    assert back["schema"] == REPORT_SCHEMA
    for key in ("ok", "violations", "duration_s", "path_length_m", "samples", "segments",
                "min_d3_m", "min_rho_m", "max_tilt_deg", "max_abs_dq", "max_abs_ddq",
                "design", "limits", "weld", "scan", "motion", "checks", "spacing"):  # fmt: skip
        assert key in back, key
    assert set(back["spacing"]) >= {"method", "d_m", "e_abs_m", "e_rel_pct", "closing_gap_m"}
    assert back["samples"] == len(plan.trajectory)
    assert back["segments"] == plan.trajectory.segments
    assert len(back["max_abs_dq"]) == 4 and len(back["max_abs_ddq"]) == 4
    # measured values agree with the trajectory's own columns
    assert back["min_d3_m"] == pytest.approx(np.min(np.abs(plan.trajectory.q[:, 2])))
    assert back["max_tilt_deg"] == pytest.approx(np.degrees(np.nanmax(plan.trajectory.tilt)))
    assert back["path_length_m"] == pytest.approx(sum(s.length for s in plan.path.segments))
    assert back["weld"]["type"] == "circumferential"


def test_singularity_margin_d3_flagged_at_worst_sample():
    ref = _plan().trajectory
    d3 = np.abs(ref.q[:, 2])
    threshold = float(np.median(d3))  # part of the scan lies below it
    plan = _plan(checks={"min_d3": threshold})
    tr = plan.trajectory
    d3 = np.abs(tr.q[:, 2])
    expect = _expected_worst(tr, d3, d3 < threshold, worst="min")
    assert expect
    found = _found(plan.report, "singularity_d3")
    assert found.keys() == expect.keys()
    for seg, t in expect.items():
        assert found[seg] == pytest.approx(t, abs=1e-12)
    assert not plan.report.ok
    v = next(v for v in plan.report.violations if v.check == "singularity_d3")
    assert v.limit == threshold and v.value < threshold
    assert "singularity_d3" in v.message and f"segment {v.segment}" in v.message


def test_singularity_margin_rho_flagged():
    tr0 = _plan().trajectory
    design = _plan().manipulator.design
    q = tr0.q
    g = q[:, 1] + q[:, 3]
    rho = np.abs(design.a1 + q[:, 2] * np.sin(q[:, 1]) + (design.xk + design.a4) * np.cos(g)
                 - design.yk * np.sin(g))  # fmt: skip
    threshold = float(np.percentile(rho, 30))
    plan = _plan(checks={"min_rho": threshold})
    expect = _expected_worst(plan.trajectory, rho, rho < threshold, worst="min")
    found = _found(plan.report, "singularity_rho")
    assert found.keys() == expect.keys() and expect
    for seg, t in expect.items():
        assert found[seg] == pytest.approx(t, abs=1e-12)


def test_joint_position_limit_flagged_at_worst_sample():
    ref = _plan().trajectory
    d3 = ref.q[:, 2]
    scan = np.isfinite(ref.u)
    q3_max = 0.5 * (d3[scan].min() + d3[scan].max())  # above home (0.30), inside the scan
    assert q3_max > 0.3
    limits = {"position_max": [7.0, 5.1, q3_max, 2.6]}
    plan = _plan(limits=limits)
    tr = plan.trajectory
    expect = _expected_worst(tr, tr.q[:, 2], tr.q[:, 2] > q3_max)
    found = _found(plan.report, "joint_position", "d3")
    assert expect and found.keys() == expect.keys()
    for seg, t in expect.items():
        assert found[seg] == pytest.approx(t, abs=1e-12)
    assert all(v.limit == q3_max for v in plan.report.violations if v.check == "joint_position")


def test_joint_velocity_limit_flagged_once_per_segment():
    ref = _plan().trajectory
    scan = np.isfinite(ref.u)
    peak = np.max(np.abs(ref.dq[scan, 0]))
    vmax = 0.5 * peak
    plan = _checked_under(_plan(), velocity=(vmax, 1.0, 0.25, 1.5))
    tr = plan.trajectory
    w = np.abs(tr.dq[:, 0])
    expect = _expected_worst(tr, w, w > vmax * (1 + 1e-9))
    found = _found(plan.report, "joint_velocity", "theta1")
    assert expect and found.keys() == expect.keys()
    for seg, t in expect.items():
        assert found[seg] == pytest.approx(t, abs=1e-12)
    keys = [(v.check, v.joint, v.segment) for v in plan.report.violations]
    assert len(keys) == len(set(keys))


def test_tilt_limit_flagged_at_largest_tilt():
    ref = _plan(weld={"type": "branch"}).report
    limit = ref.max_tilt_deg - 0.5
    plan = _plan(weld={"type": "branch"}, checks={"tilt_limit_deg": limit})
    tr = plan.trajectory
    tilt = np.degrees(tr.tilt)
    broken = np.isfinite(tilt) & (tilt > limit)
    expect = _expected_worst(tr, np.nan_to_num(tilt, nan=-1), broken)
    found = _found(plan.report, "tilt")
    assert expect and found.keys() == expect.keys()
    worst = max(v.value for v in plan.report.violations if v.check == "tilt")
    assert worst == pytest.approx(plan.report.max_tilt_deg)
    assert plan.report.max_tilt_t_s == pytest.approx(tr.t[np.nanargmax(tilt)])


def test_equidistant_spacing_breaks_spacing_check_on_branch_weld():
    plan = _plan(weld={"type": "branch"}, scan={"arc_length_method": "equidistant", "span": 1.0})
    bad = [v for v in plan.report.violations if v.check == "spacing"]
    assert len(bad) == 1
    assert bad[0].value > 1e-3 and bad[0].segment is None and bad[0].t is None
    assert plan.report.spacing["method"] == "equidistant"
    d = bad[0].to_dict()
    assert set(d) >= {"check", "segment", "t", "value", "limit", "message"}


def test_simple_scan_has_null_spacing_numbers():
    plan = _plan(scan={"pattern": "simple"})
    sp = plan.report.to_dict()["spacing"]
    assert sp["d_m"] is None and sp["e_abs_m"] is None


def test_jsonable_converts_nan_numpy_and_enums():
    from pipescan.planning.segments import SegmentKind

    out = jsonable({"a": np.float64("nan"), "b": np.arange(3), "c": SegmentKind.SWEEP,
                    "d": (np.int64(2), math.inf), "e": np.bool_(True)})  # fmt: skip
    assert out == {"a": None, "b": [0, 1, 2], "c": "sweep", "d": [2, None], "e": True}
    assert Violation("x", None, None, 1.0, 0.5, "m").to_dict()["segment"] is None


@pytest.mark.parametrize(
    "check, key, order, defaults",
    [
        ("joint_acceleration", "acceleration", 2, [1.5, 3.0, 0.6, 4.0]),
        ("joint_jerk", "jerk", 3, [8.0, 15.0, 3.0, 20.0]),
    ],
)
def test_joint_acceleration_and_jerk_limits_flagged_at_worst_sample(check, key, order, defaults):
    ref = _plan().trajectory
    scan = np.isfinite(ref.u)

    def rate(tr):  # |ddq| of theta1, or the jerk as the backward difference of ddq on the grid
        if order == 2:
            return np.abs(tr.ddq[:, 0])
        return np.abs(np.concatenate([[0.0], np.diff(tr.ddq[:, 0])]) / tr.sample_time)

    cap = 0.5 * float(np.max(rate(ref)[scan]))
    plan = _checked_under(_plan(), **{key: (cap, *defaults[1:])})
    tr = plan.trajectory
    w = rate(tr)
    expect = _expected_worst(tr, w, w > cap * (1 + 1e-9))
    found = _found(plan.report, check, "theta1")
    assert expect and found.keys() == expect.keys()
    for seg, t in expect.items():
        assert found[seg] == pytest.approx(t, abs=1e-12)
    for v in plan.report.violations:
        if v.check == check:
            assert v.limit == cap and v.value > cap and v.joint == "theta1"


def test_a_home_posture_inside_the_pipe_is_refused_as_bad_input():
    """Home leaning in by 0.2 rad parks the probe at rho = a1 - 0.3 sin(0.2) - 0.15 = 0.240 m,
    inside the 0.30 m pipe: no plan, the one-line error names motion.home."""
    from pipescan.errors import ConfigError
    from pipescan.io.config import config_from_dict

    with pytest.raises(ConfigError, match=r"^motion\.home = \[.*\]: puts \w+ [\d.]+ mm inside"):
        config_from_dict({"weld": {"type": "circumferential"},
                          "motion": {"home": [0.0, math.pi + 0.2, 0.30, -0.2]}})  # fmt: skip


def test_default_plans_keep_clear_of_the_pipes():
    from pipescan.io.config import config_from_dict
    from pipescan.planning.planner import plan_scan

    for weld in ("circumferential", "elbow", "branch"):
        plan = plan_scan(config_from_dict({"weld": {"type": weld}, "scan": {"span": 1.0},
                                           "motion": {"sample_time": 0.02}}))  # fmt: skip
        assert plan.report.ok, plan.report.violations
        clear = plan.report.clearance_m
        assert clear is not None and set(clear) == {"link1", "link2", "link3", "holder"}
        assert all(v is not None and v >= 0.005 for v in clear.values()), clear
