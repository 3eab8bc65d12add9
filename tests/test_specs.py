"""The scan, motion and checks specs and the plan bundle: their rules, raised as ParameterError
naming the owner and the parameter, and their defaults (one source: the dataclasses)."""

from __future__ import annotations

import math
import pickle

import pytest

from pipescan.errors import ConfigError, InputError, ParameterError
from pipescan.geometry.arclength import ArcLengthMethod, SpacingMode
from pipescan.geometry.welds import CircumferentialWeld, Side
from pipescan.kinematics import DEFAULT_HOME, JointLimits, Manipulator
from pipescan.planning.checks_spec import ChecksSpec
from pipescan.planning.motion_spec import MotionSpec
from pipescan.planning.plan_config import PlanConfig
from pipescan.planning.scan_spec import Pattern, ScanSpec


@pytest.mark.parametrize(
    ("kwargs", "parameter", "rule"),
    [
        ({"offset": -0.001}, "offset", ">= 0"),
        ({"offset": float("nan")}, "offset", "finite"),
        ({"offset": "0.01"}, "offset", "number"),
        ({"sweep_length": 0.0}, "sweep_length", "> 0"),
        ({"sweep_length": True}, "sweep_length", "number"),
        ({"spacing": 0.0}, "spacing", "> 0"),
        ({"spacing": -1.0}, "spacing", "> 0"),
        ({"resolution": 0.0}, "resolution", "> 0"),
        (
            {"resolution": 0.04, "spacing": 0.03, "method": ArcLengthMethod.TAYLOR},
            "resolution",
            "must not exceed",
        ),
        ({"span": 0.0}, "span", "> 0"),
        ({"span": -1.0}, "span", "> 0"),
        ({"start_angle": float("inf")}, "start_angle", "finite"),
        ({"pattern": "zigzag"}, "pattern", "one of"),
        ({"side": "left"}, "side", "one of"),
        ({"spacing_mode": "odd"}, "spacing_mode", "one of"),
        ({"method": "simpson"}, "method", "one of"),
    ],
)
def test_bad_scan_spec(kwargs, parameter, rule):
    with pytest.raises(ParameterError, match=rf"^ScanSpec\.{parameter} = .*{rule}") as info:
        ScanSpec(**kwargs)
    assert (info.value.owner, info.value.parameter) == ("ScanSpec", parameter)
    assert not isinstance(info.value, ConfigError)  # the domain knows no file keys


def test_scan_spec_messages_name_value_rule_and_unit():
    with pytest.raises(ParameterError, match=r"^ScanSpec\.sweep_length = -100: must be > 0 m$"):
        ScanSpec(sweep_length=-100)
    with pytest.raises(ParameterError, match=r"^ScanSpec\.method = 'simpson': must be one of "
                       r"'equidistant', 'taylor' or 'exact'$"):  # fmt: skip
        ScanSpec(method="simpson")
    with pytest.raises(ParameterError, match=r"^ScanSpec\.resolution = 0\.05: must not exceed "
                       r"the spacing d = 0\.03 m with the taylor method$"):  # fmt: skip
        ScanSpec(resolution=0.05, spacing=0.03, method="taylor")


def test_scan_spec_accepts_config_words():
    spec = ScanSpec(pattern="simple", side="run", spacing_mode="even", method="taylor")
    assert spec.pattern is Pattern.SIMPLE and spec.side is Side.RUN
    assert spec.spacing_mode is SpacingMode.EVEN and spec.method is ArcLengthMethod.TAYLOR
    # N > d is fine when the method does not use N.
    ScanSpec(resolution=0.05, spacing=0.03)


def test_scan_spec_stores_floats():
    spec = ScanSpec(offset=0, sweep_length=1, spacing=1, resolution=1, start_angle=0, span=2)
    values = (spec.offset, spec.sweep_length, spec.spacing, spec.resolution, spec.start_angle,
              spec.span)  # fmt: skip
    assert all(type(v) is float for v in values)


def test_scan_spec_lengths_default_to_auto():
    spec = ScanSpec()
    assert (spec.offset, spec.sweep_length, spec.spacing) == ("auto", "auto", "auto")
    assert spec.overlap == 0.10 and spec.sweep_geometry.value == "normal"


@pytest.mark.parametrize(
    "kwargs, parameter, match",
    [
        (dict(sample_time=0.0), "sample_time", r"MotionSpec\.sample_time = 0\.0: must be > 0 s$"),
        (dict(sample_time=float("nan")), "sample_time", r"MotionSpec\.sample_time = nan"),
        (dict(sample_time="a"), "sample_time", r"MotionSpec\.sample_time = 'a': must be a num"),
        (dict(sample_time=None), "sample_time", r"MotionSpec\.sample_time = None: must be a"),
        (dict(home=(0.0, 1.0, 0.3)), "home", r"MotionSpec\.home = .*must be a list of 4 joint"),
        (dict(home=(0.0, 1.0, math.inf, 0.0)), "home", r"MotionSpec\.home\[2\] = inf: .*finite"),
        (dict(home=3.0), "home", r"MotionSpec\.home = 3\.0: must be a list of 4"),
        (dict(standoff=-0.01), "standoff", r"MotionSpec\.standoff = -0\.01: must be > 0 m$"),
        (dict(speed=0.0), "speed", r"MotionSpec\.speed = 0\.0: must be > 0 m/s$"),
        (dict(acceleration=-2), "acceleration", r"MotionSpec\.acceleration = -2: must be > 0"),
        (dict(jerk=-1.0), "jerk", r"MotionSpec\.jerk = -1\.0: must be > 0 m/s\^3$"),
        (dict(jerk=True), "jerk", r"MotionSpec\.jerk = True: must be a number"),
    ],
)
def test_motion_spec_rejects_bad_values(kwargs, parameter, match):
    with pytest.raises(ParameterError, match=match) as info:
        MotionSpec(**kwargs)
    assert (info.value.owner, info.value.parameter) == ("MotionSpec", parameter)


def test_motion_spec_sample_time_of_wrong_type_is_a_package_error():
    # was a bare ValueError from float("a")
    with pytest.raises(InputError):
        MotionSpec(sample_time="a")


def test_motion_spec_home_is_the_kinematics_default_home():
    assert MotionSpec().home == DEFAULT_HOME
    home = MotionSpec(home=[0, 3, 0.3, 0]).home
    assert home == (0.0, 3.0, 0.3, 0.0) and all(type(h) is float for h in home)


@pytest.mark.parametrize(
    "kwargs, parameter, match",
    [
        (dict(min_d3=0.0), "min_d3", r"ChecksSpec\.min_d3 = 0\.0: must be > 0"),
        (dict(min_rho=-1.0), "min_rho", r"ChecksSpec\.min_rho = -1\.0: must be > 0"),
        (dict(tilt_limit_deg=95.0), "tilt_limit_deg",
         r"ChecksSpec\.tilt_limit_deg = 95\.0: must be > 0 and < 90 deg$"),
        (dict(tilt_limit_deg=0), "tilt_limit_deg", r"ChecksSpec\.tilt_limit_deg = 0: must be > 0"),
        (dict(max_spacing_error=math.nan), "max_spacing_error", r"ChecksSpec\.max_spacing_error"),
        (dict(min_d3="wide"), "min_d3", r"ChecksSpec\.min_d3 = 'wide': must be a number"),
        (dict(min_rho=None), "min_rho", r"ChecksSpec\.min_rho = None: must be a number"),
        (dict(tilt_limit_deg=True), "tilt_limit_deg",
         r"ChecksSpec\.tilt_limit_deg = True: must be a number"),
        (dict(min_d3=10**400), "min_d3", r"ChecksSpec\.min_d3 = 1000.*\[\.\.\.\]: must be a fin"),
    ],
)  # fmt: skip
def test_checks_spec_rejects_bad_thresholds(kwargs, parameter, match):
    with pytest.raises(ParameterError, match=match) as info:
        ChecksSpec(**kwargs)
    assert (info.value.owner, info.value.parameter) == ("ChecksSpec", parameter)
    assert len(str(info.value)) < 120  # a huge value is never echoed whole


def _bundle(home, limits=None):
    return PlanConfig(
        manipulator=Manipulator(limits=limits or JointLimits()),
        weld=CircumferentialWeld(),
        side=Side.ABOVE,
        scan=ScanSpec(),
        motion=MotionSpec(home=home),
        checks=ChecksSpec(),
    )


def test_plan_config_holds_home_within_the_joint_limits():
    _bundle(DEFAULT_HOME)
    lo, hi = JointLimits().position_min[2], JointLimits().position_max[2]
    _bundle((0.0, 3.0, lo, 0.0))  # on a bound is within
    _bundle((0.0, 3.0, hi, 0.0))
    with pytest.raises(ParameterError, match=r"^MotionSpec\.home\[2\] = 0\.01: must lie within "
                       r"the joint limits \[0\.05, 0\.95\]$") as info:  # fmt: skip
        _bundle((0.0, 3.0, 0.01, 0.0))
    assert (info.value.owner, info.value.parameter, info.value.index) == ("MotionSpec", "home", 2)
    with pytest.raises(ParameterError, match=r"MotionSpec\.home\[0\] = 7\.5"):
        _bundle((7.5, 3.0, 0.3, 0.0))


def test_parameter_and_config_errors_survive_pickling():
    err = ParameterError("JointLimits", "jerk", -3, "must be > 0", index=1)
    back = pickle.loads(pickle.dumps(err))
    assert str(back) == str(err) == "JointLimits.jerk[1] = -3: must be > 0"
    assert (back.owner, back.parameter, back.value, back.index) == ("JointLimits", "jerk", -3, 1)
    cfg = ConfigError("limits.jerk", "must be > 0", value=-3, index=1)
    back = pickle.loads(pickle.dumps(cfg))
    assert str(back) == str(cfg) == "limits.jerk[1] = -3: must be > 0"
    assert back.key == "limits.jerk" and back.index == 1
    plain = pickle.loads(pickle.dumps(ConfigError("", "not valid TOML")))
    assert str(plain) == "not valid TOML"
