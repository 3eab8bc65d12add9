"""Causes: violations grouped by reason, worst first, with hints whose amounts are enough.

The amounts are checked against independent computations: the joint-rate time scaling by hand,
the overlap spacing from the pitch, and the clamp shift of an unreachable weld by planning the
weld again where the hint says to move it.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from pipescan.cli import main
from pipescan.kinematics import JointLimits
from pipescan.planning.checks import CauseContext, Violation, causes_of
from pipescan.planning.motion_spec import MotionSpec
from pipescan.planning.samples import MotionKind

CART, JOINT = MotionKind.CARTESIAN, MotionKind.JOINT_SPACE


def _v(check, value, limit, t=1.0, segment=1, joint=None):
    return Violation(check=check, segment=segment, t=t, value=value, limit=limit, message=check,
                     joint=joint)  # fmt: skip


def _ctx(**kw):
    kw.setdefault("motions", (JOINT, CART, CART, JOINT))
    return CauseContext(JointLimits(), **kw)


def test_violations_group_by_kind_joint_and_side_of_the_limit_worst_first():
    vs = [
        _v("joint_velocity", 0.9, 0.6, t=3.0, joint="theta1"),
        _v("joint_velocity", 0.7, 0.6, t=2.0, segment=2, joint="theta1"),
        _v("tilt", 50.0, 40.0, t=5.0),
        _v("joint_position", 1.2, 0.95, t=4.0, joint="d3"),
        _v("joint_position", 1.0, 0.95, t=0.5, segment=0, joint="d3"),  # the approach to it
        _v("joint_position", 0.01, 0.05, t=6.0, segment=2, joint="d3"),
        _v("overlap", -0.2, 0.1, t=None, segment=None),
        _v("volume_coverage", 0.9, 1.0, t=None, segment=None),
    ]
    poses = {(2, True): np.array([0.0, math.pi, 1.2, 0.0]),
             (2, False): np.array([0.0, math.pi, 0.01, 0.0])}  # fmt: skip
    causes = causes_of(vs, _ctx(scan_poses=poses, spacing_d=0.01))
    kinds = [c.kind for c in causes]
    assert kinds[:2] == ["out_of_reach", "out_of_reach"]  # before anything else
    assert sorted(kinds) == sorted(["out_of_reach"] * 2 + ["joint_rate", "tilt"] + ["coverage"] * 2)
    over = next(c for c in causes if c.kind == "out_of_reach" and c.worst > c.limit)
    assert (over.count, over.worst, over.first_t_s, over.unit) == (2, 1.2, 0.5, "m")
    rate = next(c for c in causes if c.kind == "joint_rate")
    assert (rate.count, rate.worst, rate.first_t_s, rate.unit) == (2, 0.9, 2.0, "rad/s")
    # worst first after the reach: relative excess 3.0 (overlap), 0.5 (rate), 0.25, 0.1
    rest = [c.check for c in causes[2:]]
    assert rest == ["overlap", "joint_velocity", "tilt", "volume_coverage"]
    assert all(c.hint for c in causes)


def test_a_joint_limit_off_the_reach_joints_is_joint_limit():
    vs = [_v("joint_position", 7.5, 7.0, joint="theta1"),
          _v("joint_position", -3.0, -2.6, joint="theta4"),
          _v("joint_position", 5.3, 5.1, segment=0, joint="theta2")]  # approach only  # fmt: skip
    causes = causes_of(vs, _ctx(motion=MotionSpec()))
    assert [c.kind for c in causes] == ["joint_limit"] * 3
    theta1 = next(c for c in causes if c.joint == "theta1")
    assert "ScanSpec.start_angle" in theta1.hint and "0.5 rad earlier" in theta1.hint
    approach = next(c for c in causes if c.joint == "theta2")
    assert "MotionSpec.home[1]" in approach.hint


@pytest.mark.parametrize(("check", "n"), [("joint_velocity", 1), ("joint_acceleration", 2),
                                          ("joint_jerk", 3)])  # fmt: skip
def test_joint_rate_hint_times_the_scan_slower_by_enough(check, n):
    motion = MotionSpec(speed=0.03, acceleration=0.2, jerk=1.5)
    value, limit = 2.7, 1.5
    (cause,) = causes_of([_v(check, value, limit, joint="theta1")], _ctx(motion=motion))
    c = (limit / value) ** (1 / n)  # q-dot, q-ddot, q-dddot scale by c, c^2, c^3
    wanted = {"speed": 0.03 * c, "acceleration": 0.2 * c**2, "jerk": 1.5 * c**3}
    for i, name in enumerate(("speed", "acceleration", "jerk")):
        if i >= n:
            assert f"MotionSpec.{name}" not in cause.hint
            continue
        text = cause.hint.split(f"MotionSpec.{name} to ")[1].split()[0]
        assert wanted[name] * 0.99 <= float(text) <= wanted[name]  # enough, not much more


def test_overlap_hint_gives_the_spacing_that_meets_it():
    f, d, limit = 0.0127, 0.02, 0.1
    pitch = d  # on a cylinder, axial sweeps: pitch = chord of the gap ~ gap
    overlap = 1 - pitch / f
    (cause,) = causes_of([_v("overlap", overlap, limit, t=None, segment=None)],
                         _ctx(spacing_d=d))  # fmt: skip
    spacing = float(cause.hint.split("at most ")[1].split()[0])
    assert f * (1 - limit) * 0.99 <= spacing <= f * (1 - limit)  # pitch = f (1 - min_overlap)


UNREACHABLE = """
[weld]
type = "circumferential"
z_weld = {z}
[scan]
sides = ["above"]
span = 0.15
"""


def _plan(tmp_path, text, name):
    cfg = tmp_path / f"{name}.toml"
    cfg.write_text(text)
    rc = main(["plan", str(cfg), "--no-plots", "-o", str(tmp_path / name)])
    return rc, json.loads((tmp_path / name / "report.json").read_text())


def test_an_unreachable_weld_is_out_of_reach_first_and_the_clamp_shift_suffices(tmp_path, capsys):
    z = -2.0
    rc, report = _plan(tmp_path, UNREACHABLE.format(z=z), "far")
    assert rc == 1
    cause = report["causes"][0]
    assert cause["kind"] == "out_of_reach" and cause["joint"] == "d3"
    assert cause["count"] == len(report["violations"])
    assert cause["limit"] == 0.95 and cause["worst"] > 1.9
    hint = cause["hint"]
    assert hint.startswith(f"d3 would need {cause['worst']:.2f} m, the limit is 0.95 m")
    assert "limits.position_max[2]" in hint and "JointLimits" not in hint  # file keys
    out = capsys.readouterr().out
    assert hint in out
    shift = float(hint.split("move the clamp ")[1].split(" m toward the weld")[0])
    # Moved by the hint's amount, the weld is in reach; 2 cm less, it is not.
    rc, near = _plan(tmp_path, UNREACHABLE.format(z=z + shift), "near")
    assert not [c for c in near["causes"] if c["kind"] == "out_of_reach"], near["causes"]
    rc, short = _plan(tmp_path, UNREACHABLE.format(z=z + shift - 0.02), "short")
    assert short["causes"][0]["kind"] == "out_of_reach"


MANY = """
[weld]
type = "branch"
[scan]
sides = ["run", "branch"]
span = 0.12
spacing = 0.03
sweep_length = 0.02
[motion]
speed = 0.3
acceleration = 2.0
jerk = 20.0
[checks]
tilt_limit_deg = 2.0
min_d3 = 0.5
min_rho = 0.5
max_skew_error_deg = 1.0
"""


def test_the_summary_of_a_plan_that_breaks_many_checks_stays_short(tmp_path, capsys):
    rc, report = _plan(tmp_path, MANY, "many")
    assert rc == 1
    out = capsys.readouterr().out
    kinds = {c["kind"] for c in report["causes"]}
    # (joint rates along the scan are held by the timing itself: no joint_rate cause here)
    assert {"singularity", "tilt", "coverage", "skew"} <= kinds
    assert len(report["violations"]) > 40 and len(report["causes"]) >= 6
    lines = out.strip().splitlines()
    assert len(lines) <= 20, out
    assert f"{len(report['violations'])} violations from {len(report['causes'])} causes" in out
    assert ("more causes in report.json" in out) == (len(report["causes"]) > 6)
    assert [c["kind"] for c in report["causes"]].count("out_of_reach") == 0
    for c in report["causes"]:
        assert set(c) >= {"kind", "count", "worst", "limit", "first_t_s", "hint"}
        assert "Spec." not in c["hint"] and "JointLimits." not in c["hint"]
    assert sum(c["count"] for c in report["causes"]) == len(report["violations"])
