"""Config: defaults, the catalogue of bad configs (exit 2, one line naming the key, no files),
and the example configs (each loads and plans)."""

from __future__ import annotations

import math
import subprocess
import sys
import tomllib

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
    return SMALL.format(weld=weld, weld_keys=weld_keys, scan_keys=scan_keys, extra=extra,
                        span=span)  # fmt: skip


# (label, config text, regex the one-line message must match)
CATALOGUE = [
    ("negative spacing", _toml(scan_keys="spacing = -0.01"),
     r"^pipescan: error: scan\.spacing = -0\.01: must be > 0$"),
    ("spacing of wrong type", _toml(scan_keys='spacing = "wide"'),
     r"scan\.spacing = 'wide': must be a number"),
    ("bool for a number", _toml(extra="[design]\na1 = true"),
     r"design\.a1 = True: must be a number"),
    ("missing weld.type", "[weld]\nradius = 0.3\n", r"weld\.type: missing"),
    ("no weld table", "[scan]\nspacing = 0.03\n", r"weld\.type: missing"),
    ("unknown weld type", '[weld]\ntype = "tee"\n', r"weld\.type = 'tee': must be one of"),
    ("unknown scan key", _toml(scan_keys="spcing = 0.03"),
     r"scan\.spcing: unknown key \(valid: pattern, side, offset, .*spacing"),
    ("unknown table", _toml(extra="[foo]\nbar = 1"), r"foo: unknown key \(valid: design, limits"),
    ("key of another weld type", _toml(weld_keys="r1 = 0.3"),
     r"weld\.r1: unknown key \(valid: type, radius, z_weld\)"),
    ("r1 = r2", _toml(weld="branch", weld_keys="r1 = 0.35\nr2 = 0.35"), r"weld\.r1: must be < "),
    ("r1 > r2", _toml(weld="branch", weld_keys="r1 = 0.4"), r"weld\.r1: must be < weld\.r2"),
    ("N > d with taylor", _toml(scan_keys='arc_length_method = "taylor"\nresolution = 0.05'),
     r"scan\.resolution: N = 0\.05 m must not exceed"),
    ("zero speed", _toml(extra="[motion]\nspeed = 0"), r"motion\.speed = 0: must be > 0"),
    ("negative speed", _toml(extra="[motion]\nspeed = -0.02"),
     r"motion\.speed = -0\.02: must be > 0"),
    ("zero sample time", _toml(extra="[motion]\nsample_time = 0.0"),
     r"motion\.sample_time = 0\.0: must be > 0"),
    ("negative sample time", _toml(extra="[motion]\nsample_time = -0.01"), r"motion\.sample_time"),
    ("zero jerk", _toml(extra="[motion]\njerk = 0.0"), r"motion\.jerk = 0\.0: must be > 0"),
    ("sweep past the side of the run pipe",
     _toml(weld="branch", span=0.1).replace("sweep_length = 0.03", "sweep_length = 0.5"),
     r"scan\.sweep_length: .*side of the run"),
    ("offset past the elbow's end", _toml(weld="elbow", scan_keys='side = "elbow"\noffset = 0.3'),
     r"scan\.offset: .*past its end"),
    ("start off the seam", _toml(weld="longitudinal", scan_keys="start_angle = -0.9", span=0.05),
     r"scan\.start_angle"),
    ("span beyond a turn", _toml(span=7.0), r"scan\.span: must be <= one turn"),
    ("empty side", _toml(scan_keys='side = ""'),
     r"scan\.side: '' is not a side of a circumferential weld"),
    ("side of another weld", _toml(scan_keys='side = "run"'),
     r"scan\.side: 'run' is not a side of a circumferential weld"),
    ("unknown pattern", _toml(scan_keys='pattern = "zigzag"'),
     r"scan\.pattern = 'zigzag': must be one of 'simple' or 'meander'"),
    ("three limits", _toml(extra="[limits]\nvelocity = [1.0, 2.0, 3.0]"),
     r"limits\.velocity = \[1\.0, 2\.0, 3\.0\]: must have 4 values"),
    ("negative joint limit", _toml(extra="[limits]\njerk = [8.0, -15.0, 3.0, 20.0]"),
     r"limits\.jerk\[1\] = -15\.0: must be > 0"),
    ("position_min >= position_max",
     _toml(extra="[limits]\nposition_min = [-7.0, 1.2, 0.5, -2.6]\n"
                 "position_max = [7.0, 5.1, 0.4, 2.6]"),
     r"limits\.position_min\[d3\] = 0\.5.*must be < position_max"),
    ("home outside the limits", _toml(extra="[motion]\nhome = [0.0, 3.14, 0.01, 0.0]"),
     r"motion\.home\[2\] = 0\.01: must lie within the joint limits"),
    ("tilt limit of 120 deg", _toml(extra="[checks]\ntilt_limit_deg = 120.0"),
     r"checks\.tilt_limit_deg = 120\.0: must be < 90"),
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
     r"motion\.home\[0\] = True: must be a number"),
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
     r"limits\.position_min\[d3\] = 0\.5.*must be < position_max"),
    ("span of zero", _toml(span=0.0), r"scan\.span = 0\.0: must be > 0"),
    ("zero standoff", _toml(scan_keys="standoff = 0.0"), r"scan\.standoff = 0\.0: must be > 0"),
    ("transducer offset out of the arm plane wider than the pipe",
     _toml(extra="[design]\nzk = 0.5"), r"unreachable.*design\.zk"),
    # far more samples than any disk holds (petabytes of CSV): refused before any is taken
    ("tiny sample time: too many samples", _toml(extra="[motion]\nsample_time = 1e-12"),
     r"motion\.sample_time = 1e-12: .* samples, more than the .* samples whose files fit"),
    ("tiny path jerk: too many samples", _toml(extra="[motion]\njerk = 1e-30"),
     r"motion\.sample_time = .*samples, more than the .*motion\.jerk"),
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
    assert proc.stderr.strip() == "pipescan: error: motion.speed = -1.0: must be > 0"
    assert "Traceback" not in proc.stderr
    assert not out.exists()


def test_missing_config_file(tmp_path, capsys):
    rc = main(["plan", str(tmp_path / "nope.toml"), "-o", str(tmp_path / "out")])
    assert rc == 2
    assert "cannot read the config" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_config_error_names_key():
    with pytest.raises(ConfigError, match=r"^scan\.spacing = -0\.01: must be > 0$") as info:
        config_from_text(_toml(scan_keys="spacing = -0.01"))
    assert info.value.key == "scan.spacing"


def test_builtin_default_is_the_paper_branch_weld_meandering_on_the_run_pipe():
    cfg = load_config(None)
    assert isinstance(cfg.weld, BranchWeld)
    assert (cfg.weld.r1, cfg.weld.r2, cfg.weld.z0k, cfg.weld.gamma) == (0.30, 0.35, -0.80, 0.0)
    assert cfg.scan.pattern is Pattern.MEANDER and cfg.side is Side.RUN
    assert cfg.scan.spacing == 0.03 and cfg.scan.resolution == 0.006
    # the shipped default file states the model defaults: only weld.type is needed
    assert config_from_dict({"weld": {"type": "branch"}}).tables == cfg.tables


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
    with pytest.raises(SystemExit):
        main(["example-config", "tee"])


def test_config_file_with_a_byte_order_mark_loads(tmp_path):
    cfg = tmp_path / "bom.toml"
    cfg.write_bytes(b"\xef\xbb\xbf" + b'[weld]\ntype = "elbow"\n')
    assert load_config(cfg).weld.weld_type == "elbow"
