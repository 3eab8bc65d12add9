"""Config: defaults, the catalogue of bad configs (exit 2, one line naming the key, no files),
and the example configs (each loads and plans)."""

from __future__ import annotations

import math
import subprocess
import sys
import tomllib
from typing import ClassVar  # at module level: a dataclass reads the string annotation here

import pytest

from pipescan.cli import main
from pipescan.errors import ConfigError
from pipescan.geometry.welds import BranchWeld, Side
from pipescan.io.config import (
    WELD_TYPE_NAMES,
    config_from_dict,
    config_from_text,
    example_config,
    load_config,
)
from pipescan.planning.planner import plan_scan
from pipescan.planning.scan_spec import Pattern

SMALL = """
[weld]
type = "{weld}"
{weld_keys}
[scan]
span = {span}
sweep_length = 0.03
{scan_keys}
{extra}
"""


def _toml(weld="circumferential", weld_keys="", scan_keys="", extra="", span=0.1):
    # numeric lengths unless the case gives its own (the keys default to "auto")
    for key, value in (("offset", 0.01), ("spacing", 0.03)):
        if f"{key} =" not in scan_keys:
            scan_keys += f"\n{key} = {value}"
    return SMALL.format(weld=weld, weld_keys=weld_keys, scan_keys=scan_keys, extra=extra,
                        span=span)  # fmt: skip


# (label, config text, regex the one-line message must match)
CATALOGUE = [
    ("negative spacing", _toml(scan_keys="spacing = -0.01"),
     r"^pipescan: error: scan\.spacing = -0\.01: must be > 0 m$"),
    ("spacing of wrong type", _toml(scan_keys='spacing = "wide"'),
     r"scan\.spacing = 'wide': must be a number"),
    ("bool for a number", _toml(extra="[design]\na1 = true"),
     r"design\.a1 = true: must be a number"),
    ("missing weld.type", "[weld]\nradius = 0.3\n", r"weld\.type: missing"),
    ("no weld table", "[scan]\nspacing = 0.03\n", r"weld\.type: missing"),
    ("unknown weld type", '[weld]\ntype = "tee"\n', r"weld\.type = 'tee': must be one of"),
    ("unknown scan key", _toml(scan_keys="spcing = 0.03"),
     r"scan\.spcing: unknown key \(valid: pattern, side, sides, offset, .*spacing"),
    ("unknown table", _toml(extra="[foo]\nbar = 1"), r"foo: unknown key \(valid: design, limits"),
    ("key of another weld type", _toml(weld_keys="r1 = 0.3"),
     r"weld\.r1: unknown key \(valid: type, radius, z_weld\)"),
    ("r1 = r2", _toml(weld="branch", weld_keys="r1 = 0.35\nr2 = 0.35"),
     r"weld\.r1 = 0\.35: must be < r2 = 0\.35"),
    ("r1 > r2", _toml(weld="branch", weld_keys="r1 = 0.4"),
     r"weld\.r1 = 0\.4: must be < r2 = 0\.35"),
    ("N > d with taylor", _toml(scan_keys='arc_length_method = "taylor"\nresolution = 0.05'),
     r"scan\.resolution = 0\.05: must not exceed the spacing d = 0\.03 m with the taylor"),
    ("zero speed", _toml(extra="[motion]\nspeed = 0"), r"motion\.speed = 0: must be > 0"),
    ("negative speed", _toml(extra="[motion]\nspeed = -0.02"),
     r"motion\.speed = -0\.02: must be > 0"),
    ("zero sample time", _toml(extra="[motion]\nsample_time = 0.0"),
     r"motion\.sample_time = 0\.0: must be > 0"),
    ("negative sample time", _toml(extra="[motion]\nsample_time = -0.01"), r"motion\.sample_time"),
    ("zero jerk", _toml(extra="[motion]\njerk = 0.0"), r"motion\.jerk = 0\.0: must be > 0"),
    ("sweep past the side of the run pipe",
     _toml(weld="branch", span=0.1, scan_keys='sweep_geometry = "paper"').replace(
         "sweep_length = 0.03", "sweep_length = 0.5"),
     r"scan\.sweep_length = 0\.5: with the offset 0\.01 m, .*side of the run"),
    ("normal sweep past the bottom of the run pipe",
     _toml(weld="branch", span=0.1).replace("sweep_length = 0.03", "sweep_length = 0.8"),
     r"scan\.sweep_length = 0\.8: with the offset 0\.01 m, .*bottom of the run pipe"),
    ("offset past the elbow's end", _toml(weld="elbow", scan_keys='side = "elbow"\noffset = 0.3'),
     r"scan\.offset = 0\.3: .*past its end"),
    ("start off the seam", _toml(weld="longitudinal", scan_keys="start_angle = -0.9", span=0.05),
     r"scan\.start_angle = -0\.9: "),
    ("span beyond a turn", _toml(span=7.0), r"scan\.span = 7\.0: must be <= one turn"),
    ("empty side", _toml(scan_keys='side = ""'),
     r"scan\.side = '': must be a side of a circumferential weld"),
    ("side of another weld", _toml(scan_keys='side = "run"'),
     r"scan\.side = 'run': must be a side of a circumferential weld"),
    ("unknown pattern", _toml(scan_keys='pattern = "zigzag"'),
     r"scan\.pattern = 'zigzag': must be one of 'simple' or 'meander'"),
    ("three limits", _toml(extra="[limits]\nvelocity = [1.0, 2.0, 3.0]"),
     r"limits\.velocity = \[1\.0, 2\.0, 3\.0\]: must have 4 values"),
    ("negative joint limit", _toml(extra="[limits]\njerk = [8.0, -15.0, 3.0, 20.0]"),
     r"limits\.jerk\[1\] = -15\.0: must be > 0"),
    ("position_min >= position_max",
     _toml(extra="[limits]\nposition_min = [-7.0, 1.2, 0.5, -2.6]\n"
                 "position_max = [7.0, 5.1, 0.4, 2.6]"),
     r"limits\.position_min\[2\] = 0\.5.*must be < position_max"),
    ("home outside the limits", _toml(extra="[motion]\nhome = [0.0, 3.14, 0.01, 0.0]"),
     r"motion\.home\[2\] = 0\.01: must lie within the joint limits"),
    ("tilt limit of 120 deg", _toml(extra="[checks]\ntilt_limit_deg = 120.0"),
     r"checks\.tilt_limit_deg = 120\.0: must be > 0 and < 90 deg"),
    ("z_end below z_start", _toml(weld="longitudinal", weld_keys="z_start = -0.3\nz_end = -0.6"),
     r"weld\.z_end"),
    ("infinite value", _toml(scan_keys="offset = inf"), r"scan\.offset = inf: must be a finite"),
    ("negative offset", _toml(scan_keys="offset = -0.01"), r"scan\.offset = -0\.01: must be >= 0"),
    ("not TOML", "[weld\ntype = 1\n", r"not valid TOML"),
    ("weld type a list", '[weld]\ntype = ["branch"]\n',
     r"^pipescan: error: weld\.type = \['branch'\]: must be one of 'circumferential'"),
    ("weld type a number", "[weld]\ntype = 3\n", r"weld\.type = 3: must be one of"),
    ("NaN in TOML", _toml(scan_keys="offset = nan"), r"scan\.offset = nan: must be a finite"),
    ("NaN in a joint list", _toml(extra="[limits]\njerk = [nan, 1.0, 1.0, 1.0]"),
     r"limits\.jerk\[0\] = nan: must be a finite"),
    ("bool in a joint list", _toml(extra="[motion]\nhome = [true, 3.0, 0.3, 0.2]"),
     r"motion\.home\[0\] = true: must be a number"),
    ("string in a joint list", _toml(extra='[limits]\nvelocity = [1.0, 1.0, "a", 1.0]'),
     r"limits\.velocity\[2\] = 'a': must be a number"),
    ("number for a joint list", _toml(extra="[limits]\nvelocity = 1.0"),
     r"limits\.velocity = 1\.0: must be a list of 4 numbers"),
    ("string for a number", _toml(scan_keys='spacing = "0.03"'),
     r"scan\.spacing = '0\.03': must be a number"),
    ("unknown design key", _toml(extra="[design]\na2 = 0.1"), r"design\.a2: unknown key"),
    ("unknown limits key", _toml(extra="[limits]\nvel = [1, 1, 1, 1]"),
     r"limits\.vel: unknown key"),
    ("unknown motion key", _toml(extra="[motion]\nsped = 0.03"), r"motion\.sped: unknown key"),
    ("unknown checks key", _toml(extra="[checks]\nmin_d2 = 0.05"),
     r"checks\.min_d2: unknown key"),
    ("a sub-table in a table", _toml(extra="[scan.sub]\nx = 1"), r"scan\.sub: unknown key"),
    ("weld not a table", 'weld = "branch"\n', r"weld = 'branch': must be a table"),
    ("array of weld tables", '[[weld]]\ntype = "branch"\n', r"weld = \[.*\]: must be a table"),
    ("equal position limits",
     _toml(extra="[limits]\nposition_min = [-7.0, 1.2, 0.5, -2.6]\n"
                 "position_max = [7.0, 5.1, 0.5, 2.6]"),
     r"limits\.position_min\[2\] = 0\.5.*must be < position_max"),
    ("span of zero", _toml(span=0.0), r"scan\.span = 0\.0: must be > 0"),
    ("zero standoff", _toml(scan_keys="standoff = 0.0"), r"scan\.standoff = 0\.0: must be > 0"),
    ("transducer offset out of the arm plane wider than the pipe",
     _toml(extra="[design]\nzk = 0.5"), r"unreachable.*design\.zk"),
    # far more samples than any disk holds (petabytes of CSV): refused before any is taken
    ("tiny sample time: too many samples", _toml(extra="[motion]\nsample_time = 1e-12"),
     r"motion\.sample_time = 1e-12: .* samples, more than the .* samples whose files fit in half"),
    ("tiny path jerk: too many samples", _toml(extra="[motion]\njerk = 1e-30"),
     r"motion\.sample_time = .*samples, more than the .*motion\.jerk"),
    # sweep lengths no arm reaches: named as a unit slip, at once, with the unit where it fits
    ("sweep length of 30 km",
     _toml(span=0.1).replace("sweep_length = 0.03", "sweep_length = 30000.0"),
     r"^pipescan: error: scan\.sweep_length = 30000\.0: with the offset 0\.01 m, a sweep reaching "
     r"30000 m from the weld is longer than the arm reaches across \(3\.14 m\), too long to be "
     r"metres; lengths are in metres$"),
    ("sweep length in millimetres",
     _toml(span=0.1).replace("sweep_length = 0.03", "sweep_length = 100"),
     r"^pipescan: error: scan\.sweep_length = 100: .* did you mean 0\.1 m \(100 mm\)\?$"),
]  # fmt: skip


@pytest.mark.parametrize("label, text, match", CATALOGUE, ids=[c[0] for c in CATALOGUE])
def test_bad_config_exits_2_with_one_line_and_no_files(tmp_path, capsys, label, text, match):
    cfg = tmp_path / "bad.toml"
    cfg.write_text(text)
    out = tmp_path / "out"
    rc = main(["plan", str(cfg), "--no-plots", "-o", str(out)])
    captured = capsys.readouterr()
    assert rc == 2
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err
    assert __import__("re").search(match, lines[0]), lines[0]
    assert not out.exists()
    assert captured.out == ""


def test_bad_config_in_a_subprocess(tmp_path):
    cfg = tmp_path / "bad.toml"
    cfg.write_text(_toml(extra="[motion]\nspeed = -1.0"))
    out = tmp_path / "out"
    proc = subprocess.run(
        [sys.executable, "-m", "pipescan", "plan", str(cfg), "--no-plots", "-o", str(out)],
        capture_output=True, text=True, timeout=60,
    )  # fmt: skip
    assert proc.returncode == 2
    assert proc.stderr.strip() == "pipescan: error: motion.speed = -1.0: must be > 0 m/s"
    assert "Traceback" not in proc.stderr
    assert not out.exists()


def test_missing_config_file(tmp_path, capsys):
    rc = main(["plan", str(tmp_path / "nope.toml"), "-o", str(tmp_path / "out")])
    assert rc == 2
    assert "cannot read the config" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_config_error_names_key():
    with pytest.raises(ConfigError, match=r"^scan\.spacing = -0\.01: must be > 0 m$") as info:
        config_from_text(_toml(scan_keys="spacing = -0.01"))
    assert info.value.key == "scan.spacing"


def test_builtin_default_is_the_paper_branch_weld_meandering_on_both_sides():
    cfg = load_config(None)
    assert isinstance(cfg.weld, BranchWeld)
    assert (cfg.weld.r1, cfg.weld.r2, cfg.weld.z0k, cfg.weld.gamma) == (0.30, 0.35, -0.80, 0.0)
    assert cfg.scan.pattern is Pattern.MEANDER and cfg.side is Side.RUN
    assert cfg.scan.sides == (Side.RUN, Side.BRANCH)
    assert cfg.scan.spacing == cfg.scan.offset == cfg.scan.sweep_length == "auto"
    # the shipped default file states the model defaults (only weld.type is needed), but for
    # the sides, which it lists (the model's default is the weld's first side alone)
    both = {"weld": {"type": "branch"}, "scan": {"sides": ["run", "branch"]}}
    assert config_from_dict(both).tables == cfg.tables


def test_every_key_has_a_default_except_weld_type():
    for weld in WELD_TYPE_NAMES:
        cfg = config_from_dict({"weld": {"type": weld}})
        assert cfg.weld.weld_type == weld
        assert cfg.side is cfg.weld.sides[0]
    used = config_from_dict({"weld": {"type": "longitudinal"}}).tables
    assert used["scan"]["start_angle"] == -0.60 and used["scan"]["span"] == pytest.approx(0.30)
    used = config_from_dict({"weld": {"type": "elbow"}}).tables
    assert used["weld"]["bend_angle"] == pytest.approx(math.pi / 2)
    assert used["scan"]["span"] == pytest.approx(2 * math.pi)


@pytest.mark.parametrize("weld", WELD_TYPE_NAMES)
@pytest.mark.parametrize("pattern", ["simple", "meander"])
def test_example_configs_load_and_plan(weld, pattern, capsys):
    assert main(["example-config", weld, "--pattern", pattern]) == 0
    text = capsys.readouterr().out
    assert text.lstrip().startswith("#")  # commented
    data = tomllib.loads(text)
    assert data["weld"]["type"] == weld and data["scan"]["pattern"] == pattern
    cfg = config_from_text(text)
    assert cfg.scan.pattern.value == pattern
    # plan a short span of it (the full example is a full scan)
    data["scan"]["span"] = 0.05 if weld == "longitudinal" else 0.1
    plan = plan_scan(config_from_dict(data))
    assert plan.report.ok, [v.message for v in plan.report.violations]


@pytest.mark.parametrize("weld", WELD_TYPE_NAMES)
def test_example_config_pattern_comment_keeps_its_column(weld):
    def comment_column(pattern):
        line = next(
            ln for ln in example_config(weld, pattern).splitlines() if ln.startswith("pattern =")
        )
        return line.index("#")

    assert comment_column("simple") == comment_column("meander")


def test_example_config_rejects_unknown_names(capsys):
    with pytest.raises(ConfigError, match=r"weld\.type = 'tee'"):
        example_config("tee")
    with pytest.raises(ConfigError, match=r"scan\.pattern = 'spiral'"):
        example_config("branch", "spiral")
    capsys.readouterr()
    assert main(["example-config", "tee"]) == 2  # bad input: exit 2, one line, the valid words
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "weld.type = 'tee': must be one of" in err[0]
    assert all(w in err[0] for w in WELD_TYPE_NAMES)


def test_config_file_with_a_byte_order_mark_loads(tmp_path):
    cfg = tmp_path / "bom.toml"
    cfg.write_bytes(b"\xef\xbb\xbf" + b'[weld]\ntype = "elbow"\n')
    assert load_config(cfg).weld.weld_type == "elbow"


# --------------------------------------------------------------------------------------------
# config_from_dict: every kind of bad input, one line naming the key, the value and the rule
# --------------------------------------------------------------------------------------------
def _cfg(**tables):
    return {"weld": {"type": "circumferential"}, **tables}


DICT_CATALOGUE = [
    ("not a table of tables", ["weld"], r"^the config must be a table of tables, got \['weld'\]$"),
    ("unknown table", _cfg(prob={}),
     r"^prob: unknown key \(valid: design, limits, weld, part, probe, scan, motion, checks, "
     r"acquisition, bodies\)$"),
    ("unknown key", _cfg(motion={"sped": 1}),
     r"^motion\.sped: unknown key \(valid: speed, acceleration, jerk, sample_time, home, "
     r"remount_time\)$"),
    ("unknown scan key lists every scan key", _cfg(scan={"L": 1}),
     r"^scan\.L: unknown key \(valid: pattern, side, sides, offset, sweep_length, spacing, "
     r"overlap, resolution, start_angle, span, spacing_mode, standoff, arc_length_method, "
     r"sweep_geometry, overlap_past_start\)$"),
    ("unknown checks key", _cfg(checks={"min_d2": 1}),
     r"^checks\.min_d2: unknown key \(valid: min_d3, min_rho, tilt_limit_deg, "
     r"max_spacing_error, min_overlap, min_volume_coverage, max_skew_error_deg, "
     r"min_clearance\)$"),
    ("table not a table", _cfg(scan=[1, 2]), r"^scan = \[1, 2\]: must be a table$"),
    ("a huge unknown key", _cfg(scan={"x" * 10**5: 1}), r"^scan\.x{35}\[\.\.\.\]: unknown key"),
    ("a huge unknown table", _cfg(**{"t" * 10**5: {}}), r"^t{35}\[\.\.\.\]: unknown key"),
    ("a huge list", _cfg(limits={"jerk": list(range(10**5))}),
     r"^limits\.jerk = \[0, 1, 2, .*\[\.\.\.\]: must have 4 values, one per joint \(got 100000\)$"),
    ("string for a number", _cfg(design={"a4": "0.1"}), r"^design\.a4 = '0\.1': must be a number$"),
    ("None for a number", _cfg(motion={"speed": None}),
     r"^motion\.speed = None: must be a number$"),
    ("list for a number", _cfg(checks={"min_d3": [0.1]}),
     r"^checks\.min_d3 = \[0\.1\]: must be a number$"),
    ("bool for a number", _cfg(scan={"offset": False}),
     r'^scan\.offset = false: must be a number or "auto"$'),
    ("bool in a list", _cfg(limits={"jerk": [1, 1, True, 1]}),
     r"^limits\.jerk\[2\] = true: must be a number$"),
    ("too short a list", _cfg(motion={"home": [0, 3, 0.3]}),
     r"^motion\.home = \[0, 3, 0\.3\]: must have 4 values, one per joint \(got 3\)$"),
    ("too long a list", _cfg(limits={"velocity": [1, 1, 1, 1, 1]}),
     r"^limits\.velocity = \[1, 1, 1, 1, 1\]: must have 4 values, one per joint \(got 5\)$"),
    ("string for a list", _cfg(limits={"velocity": "1, 1, 1, 1"}),
     r"^limits\.velocity = '1, 1, 1, 1': must be a list of 4 numbers, one per joint$"),
    ("NaN", _cfg(design={"a1": math.nan}), r"^design\.a1 = nan: must be a finite number$"),
    ("inf", _cfg(motion={"jerk": math.inf}), r"^motion\.jerk = inf: must be a finite number$"),
    ("-inf in a list", _cfg(limits={"position_min": [-math.inf, 1.2, 0.05, -2.6]}),
     r"^limits\.position_min\[0\] = -inf: must be a finite number$"),
    ("huge int", _cfg(scan={"spacing": 10**400}),
     r"^scan\.spacing = 1000000000000000000000000000000000000000000000000000000\[\.\.\.\]: "
     r"must be a finite number$"),
    ("huge int in a list", _cfg(motion={"home": [0, 3, 10**400, 0]}),
     r"^motion\.home\[2\] = 1000.*\[\.\.\.\]: must be a finite number$"),
    ("bad choice", _cfg(scan={"arc_length_method": "simpson"}),
     r"^scan\.arc_length_method = 'simpson': must be one of 'equidistant', 'taylor' or 'exact'$"),
    ("number for a choice", _cfg(scan={"spacing_mode": 1}),
     r"^scan\.spacing_mode = 1: must be one of 'fixed' or 'even'$"),
    ("number for the side", _cfg(scan={"side": 1}), r"^scan\.side = 1: must be a string$"),
    ("bad weld type", {"weld": {"type": "tee"}},
     r"^weld\.type = 'tee': must be one of 'circumferential', 'longitudinal', 'elbow' or "
     r"'branch'$"),
    ("missing weld type", {"scan": {}},
     r"^weld\.type: missing \(required; one of 'circumferential', 'longitudinal', 'elbow' or "
     r"'branch'\)$"),
    ("out of range", _cfg(scan={"sweep_length": -100}),
     r"^scan\.sweep_length = -100: must be > 0 m$"),
    ("out of range, the file's word for the parameter", _cfg(scan={"standoff": 0}),
     r"^scan\.standoff = 0: must be > 0 m$"),
    ("out of range in checks", _cfg(checks={"tilt_limit_deg": 90}),
     r"^checks\.tilt_limit_deg = 90: must be > 0 and < 90 deg$"),
    ("out of range in motion", _cfg(motion={"sample_time": -1}),
     r"^motion\.sample_time = -1: must be > 0 s$"),
    ("taylor with N > d",
     _cfg(scan={"arc_length_method": "taylor", "resolution": 0.05, "spacing": 0.03}),
     r"^scan\.resolution = 0\.05: must not exceed the spacing d = 0\.03 m with the taylor "
     r"method$"),
    ("home outside the limits", _cfg(motion={"home": [0, 3, 0.3, 2.7]}),
     r"^motion\.home\[3\] = 2\.7: must lie within the joint limits \[-2\.6, 2\.6\]$"),
    ("home outside given limits",
     _cfg(limits={"position_max": [7, 5.1, 0.25, 2.6]}),
     r"^motion\.home\[2\] = 0\.3: must lie within the joint limits \[0\.05, 0\.25\]$"),
]  # fmt: skip


@pytest.mark.parametrize("label, data, match", DICT_CATALOGUE, ids=[c[0] for c in DICT_CATALOGUE])
def test_bad_config_dict_is_one_config_error_line(label, data, match):
    with pytest.raises(ConfigError, match=match) as info:
        config_from_dict(data)
    assert "\n" not in str(info.value)
    assert len(str(info.value)) < 300  # the longest: the list of the scan keys


def test_config_error_key_and_index():
    with pytest.raises(ConfigError) as info:
        config_from_dict(_cfg(motion={"home": [0, 3, 0.3, 2.7]}))
    assert (info.value.key, info.value.index, info.value.value) == ("motion.home", 3, 2.7)
    with pytest.raises(ConfigError) as info:
        config_from_dict(_cfg(scan={"arc_length_method": "simpson"}))
    assert info.value.key == "scan.arc_length_method"


def test_ints_are_numbers_and_become_floats():
    cfg = config_from_dict(
        {"weld": {"type": "branch", "r2": 1, "z0k": -2}, "design": {"a1": 1}, "scan": {"offset": 0},
         "limits": {"jerk": [8, 15, 3, 20]}, "motion": {"speed": 1, "home": [0, 3, 0.3, 0]}}
    )  # fmt: skip
    assert type(cfg.manipulator.design.a1) is float and cfg.manipulator.design.a1 == 1.0
    assert all(type(v) is float for v in cfg.manipulator.limits.jerk)
    assert type(cfg.weld.r2) is float and type(cfg.scan.offset) is float
    assert type(cfg.motion.speed) is float and cfg.motion.home == (0.0, 3.0, 0.3, 0.0)
    assert cfg.tables["weld"]["r2"] == 1.0 and type(cfg.tables["weld"]["r2"]) is float


def test_optional_keys_may_be_none_in_a_dict():
    cfg = config_from_dict(_cfg(scan={"side": None, "start_angle": None, "span": None}))
    assert cfg.side is Side.ABOVE and cfg.scan.start_angle is None
    assert cfg.tables["scan"]["span"] == pytest.approx(2 * math.pi)


# --------------------------------------------------------------------------------------------
# the one table: (owner, parameter) <-> key
# --------------------------------------------------------------------------------------------
def test_every_field_of_the_specs_has_exactly_one_key():
    from dataclasses import fields

    from pipescan.io.config import KEYS
    from pipescan.kinematics import Design, JointLimits
    from pipescan.planning.checks_spec import ChecksSpec
    from pipescan.planning.motion_spec import MotionSpec
    from pipescan.planning.scan_spec import ScanSpec

    pairs = [(k.owner, k.parameter) for keys in KEYS.values() for k in keys]
    assert len(pairs) == len(set(pairs))
    for cls in (Design, JointLimits, ScanSpec, MotionSpec, ChecksSpec):
        assert {p for o, p in pairs if o is cls} == {f.name for f in fields(cls) if f.init}, cls
    dotted = [k.dotted for keys in KEYS.values() for k in keys]
    assert len(dotted) == len(set(dotted))


@pytest.mark.parametrize(
    "owner, parameter, index, key",
    [
        ("ScanSpec", "sweep_length", None, "scan.sweep_length"),
        ("ScanSpec", "method", None, "scan.arc_length_method"),
        ("MotionSpec", "standoff", None, "scan.standoff"),
        ("MotionSpec", "sample_time", None, "motion.sample_time"),
        ("MotionSpec", "home", 2, "motion.home[2]"),
        ("JointLimits", "jerk", 1, "limits.jerk[1]"),
        ("Design", "zk", None, "design.zk"),
        ("ChecksSpec", "min_rho", None, "checks.min_rho"),
        ("BranchWeld", "r1", None, "weld.r1"),
        ("ElbowWeld", "bend_angle", None, "weld.bend_angle"),
        ("LongitudinalWeld", "z_end", None, "weld.z_end"),
        ("CircumferentialWeld", "radius", None, "weld.radius"),
        ("CylinderSplineCurve", "knots", None, "CylinderSplineCurve.knots"),  # not a file key
        ("ScanSpec", "nonsense", None, "ScanSpec.nonsense"),
    ],
)
def test_as_config_error_names_the_file_key(owner, parameter, index, key):
    from pipescan.errors import ParameterError
    from pipescan.io.config import as_config_error

    err = as_config_error(ParameterError(owner, parameter, 0.3, "runs past the side", index))
    assert isinstance(err, ConfigError)
    assert str(err) == f"{key} = 0.3: runs past the side"
    assert err.key == key.split("[")[0] and err.index == index


def test_as_config_error_shortens_a_huge_value():
    from pipescan.errors import ParameterError
    from pipescan.io.config import as_config_error

    err = as_config_error(ParameterError("ScanSpec", "span", list(range(10**5)), "must be > 0"))
    assert len(str(err)) < 100 and str(err).startswith("scan.span = [0, 1, 2")


# --------------------------------------------------------------------------------------------
# weld keys from the weld registry: a registered weld type needs no edit of the config layer
# --------------------------------------------------------------------------------------------
@pytest.fixture
def ring_weld(monkeypatch):
    """A fifth weld type, registered for the test: a circumferential weld with a cap width."""
    from dataclasses import dataclass

    from pipescan.geometry.welds import WELD_TYPES, CircumferentialWeld
    from pipescan.validation import set_number

    @dataclass(frozen=True)
    class RingWeld(CircumferentialWeld):
        weld_type: ClassVar[str] = "ring"
        cap_width: float = 0.02

        def __post_init__(self) -> None:
            super().__post_init__()
            set_number(self, "cap_width", gt=0.0, unit="m")

    monkeypatch.setitem(WELD_TYPES, "ring", RingWeld)
    return RingWeld


def test_a_registered_weld_type_loads_with_its_keys(ring_weld):
    cfg = config_from_dict({"weld": {"type": "ring", "radius": 0.25, "cap_width": 0.03},
                            "checks": {"min_volume_coverage": 0.0},  # the keys are tested here
                            "scan": {"span": 0.1, "sweep_length": 0.03, "offset": 0.01,
                                     "spacing": 0.03}})  # fmt: skip
    assert type(cfg.weld) is ring_weld
    assert (cfg.weld.radius, cfg.weld.z_weld, cfg.weld.cap_width) == (0.25, -0.4, 0.03)
    assert cfg.tables["weld"] == {"type": "ring", "radius": 0.25, "z_weld": -0.4, "cap_width": 0.03}
    assert cfg.side is Side.ABOVE
    # its defaults are the class's
    assert config_from_dict({"weld": {"type": "ring"}}).tables["weld"]["cap_width"] == 0.02
    plan = plan_scan(cfg)
    assert plan.report.ok, [v.message for v in plan.report.violations]


def test_a_registered_weld_type_has_its_errors(ring_weld):
    with pytest.raises(ConfigError, match=r"^weld\.width: unknown key \(valid: type, radius, "
                       r"z_weld, cap_width\)$"):  # fmt: skip
        config_from_dict({"weld": {"type": "ring", "width": 0.03}})
    with pytest.raises(ConfigError, match=r"^weld\.cap_width = -0\.01: must be > 0 m$"):
        config_from_dict({"weld": {"type": "ring", "cap_width": -0.01}})
    with pytest.raises(ConfigError, match=r"^weld\.cap_width = 'wide': must be a number$"):
        config_from_dict({"weld": {"type": "ring", "cap_width": "wide"}})
    with pytest.raises(ConfigError, match=r"^weld\.type = 'tee': must be one of 'circumferential'"
                       r", 'longitudinal', 'elbow', 'branch' or 'ring'$"):  # fmt: skip
        config_from_dict({"weld": {"type": "tee"}})
    # no example file ships for it
    with pytest.raises(ConfigError, match=r"^weld\.type = 'ring': has no example config$"):
        example_config("ring")


def test_weld_type_names_follow_the_registry(ring_weld):
    from pipescan.io import config

    assert config.WELD_TYPE_NAMES[-1] == "ring" and config.weld_type_names()[-1] == "ring"
    assert set(config.WELD_TYPE_NAMES) == {"circumferential", "longitudinal", "elbow", "branch",
                                           "ring"}  # fmt: skip


# --------------------------------------------------------------------------------------------
# one set of defaults: the dataclasses'
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("weld", WELD_TYPE_NAMES)
def test_a_config_of_only_the_weld_type_takes_the_dataclass_defaults(weld):
    from dataclasses import fields

    from pipescan.geometry.welds import WELD_TYPES
    from pipescan.kinematics import DEFAULT_HOME, Design, JointLimits
    from pipescan.planning.checks_spec import ChecksSpec
    from pipescan.planning.coverage.part import PartSpec, ProbeSpec
    from pipescan.planning.motion_spec import MotionSpec
    from pipescan.planning.scan_spec import ScanSpec

    cfg = config_from_dict({"weld": {"type": weld}})
    assert cfg.manipulator.design == Design() and cfg.manipulator.limits == JointLimits()
    assert cfg.weld == WELD_TYPES[weld]()
    assert cfg.scan == ScanSpec(side=cfg.weld.sides[0])
    assert cfg.motion == MotionSpec() and cfg.motion.home == DEFAULT_HOME
    assert cfg.checks == ChecksSpec()
    assert cfg.part == PartSpec() and cfg.probe == ProbeSpec()
    assert cfg.tables["scan"]["sweep_length"] == "auto"
    assert cfg.tables["probe"] == {"footprint": 0.0127, "angles_deg": [60.0], "skew_deg": "auto",
                                   "wedge_length": 0.030, "wedge_width": 0.020,
                                   "index_to_front": 0.010}  # fmt: skip
    for f in fields(PartSpec):
        assert cfg.tables["part"][f.name] == f.default
    for f in fields(ChecksSpec):
        assert cfg.tables["checks"][f.name] == f.default


def test_the_config_layer_does_not_import_pydantic():
    code = ("import sys, pipescan.io.config; "
            "print('pydantic' in sys.modules or 'pydantic_core' in sys.modules)")  # fmt: skip
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.stdout.strip() == "False", out.stderr


def test_a_key_of_the_table_is_consistent():
    from pipescan.io.config import Key, Shape
    from pipescan.planning.scan_spec import Pattern, ScanSpec

    with pytest.raises(TypeError, match="CHOICE"):
        Key("scan", "pattern", ScanSpec, "pattern", Shape.CHOICE)
    with pytest.raises(TypeError, match="CHOICE"):
        Key("scan", "pattern", ScanSpec, "pattern", Shape.WORD, choices=Pattern)
    with pytest.raises(TypeError, match="NUMBERS"):
        Key("scan", "offset", ScanSpec, "offset", Shape.NUMBERS)
    with pytest.raises(LookupError, match="ScanSpec has no field 'nope'"):
        _ = Key("scan", "nope", ScanSpec, "nope").default
