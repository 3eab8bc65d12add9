"""The part, probe and coverage keys: from the file to validated domain objects, and every bad
value as one line naming the key, the value and the rule."""

from __future__ import annotations

import pytest

from pipescan.errors import ConfigError, ParameterError
from pipescan.geometry.welds import CircumferentialWeld, SweepGeometry
from pipescan.io.config import config_from_dict, config_from_text
from pipescan.planning.checks_spec import ChecksSpec
from pipescan.planning.coverage import AUTO, PartSpec, ProbeSpec
from pipescan.planning.scan import build_scan
from pipescan.planning.scan_spec import ScanSpec


def _cfg(**tables):
    return {"weld": {"type": "circumferential"}, **tables}


BAD = [
    (dict(part={"wall_thickness": 0}), r"^part\.wall_thickness = 0: must be > 0 m$"),
    (dict(part={"branch_wall_thickness": -0.02}),
     r"^part\.branch_wall_thickness = -0\.02: must be > 0 m$"),
    (dict(part={"cap_width": "wide"}), r"^part\.cap_width = 'wide': must be a number$"),
    (dict(part={"cap_height": -0.001}), r"^part\.cap_height = -0\.001: must be >= 0 m$"),
    (dict(part={"root_gap": 0.03}), r"^part\.root_gap = 0\.03: must be >= 0 and <= 0\.026 m$"),
    (dict(part={"haz_width": True}), r"^part\.haz_width = true: must be a number$"),
    (dict(part={"haz": 0.006}), r"^part\.haz: unknown key \(valid: wall_thickness, "
     r"branch_wall_thickness, cap_width, cap_height, root_gap, haz_width\)$"),
    (dict(probe={"footprint": 0.0}), r"^probe\.footprint = 0\.0: must be > 0 m$"),
    (dict(probe={"angles_deg": 60}), r"^probe\.angles_deg = 60: must be a list of 1 or 2 numbers$"),
    (dict(probe={"angles_deg": []}),
     r"^probe\.angles_deg = \[\]: must be a list of 1 or 2 numbers \(got 0\)$"),
    (dict(probe={"angles_deg": [45, 60, 70]}),
     r"^probe\.angles_deg = \[45, 60, 70\]: must be a list of 1 or 2 numbers \(got 3\)$"),
    (dict(probe={"angles_deg": [45, "60"]}), r"^probe\.angles_deg\[1\] = '60': must be a number$"),
    (dict(probe={"angles_deg": [90]}),
     r"^probe\.angles_deg\[0\] = 90: must be >= 0 and < 90 deg$"),
    (dict(probe={"angles_deg": [60, 40]}),
     r"^probe\.angles_deg\[1\] = 40\.0: must be > angles_deg\[0\] = 60 deg"),
    (dict(probe={"skew_deg": 45}), r'^probe\.skew_deg = 45: must be "auto", 0, 90, 180 or 270$'),
    (dict(probe={"skew_deg": "best"}), r'^probe\.skew_deg = \'best\': must be a number or "auto"$'),
    (dict(probe={"wedge_length": -1}), r"^probe\.wedge_length = -1: must be > 0 m$"),
    (dict(probe={"wedge_width": [0.02]}), r"^probe\.wedge_width = \[0\.02\]: must be a number$"),
    (dict(probe={"index_to_front": 0.05}),
     r"^probe\.index_to_front = 0\.05: must be >= 0 and <= 0\.03 m$"),
    (dict(scan={"spacing": "automatic"}),
     r'^scan\.spacing = \'automatic\': must be a number or "auto"$'),
    (dict(scan={"offset": -0.01}), r"^scan\.offset = -0\.01: must be >= 0 m$"),
    (dict(scan={"sweep_length": [0.1]}),
     r'^scan\.sweep_length = \[0\.1\]: must be a number or "auto"$'),
    (dict(scan={"sweep_length": float("nan")}), r"^scan\.sweep_length = nan: must be a finite"),
    (dict(scan={"overlap": 1.0}), r"^scan\.overlap = 1\.0: must be >= 0 and < 1$"),
    (dict(scan={"overlap": "auto"}), r"^scan\.overlap = 'auto': must be a number$"),
    (dict(scan={"sweep_geometry": "oblique"}),
     r"^scan\.sweep_geometry = 'oblique': must be one of 'normal' or 'paper'$"),
    (dict(checks={"min_overlap": -0.1}), r"^checks\.min_overlap = -0\.1: must be >= 0 and <= 1$"),
    (dict(checks={"min_volume_coverage": 1.5}),
     r"^checks\.min_volume_coverage = 1\.5: must be >= 0 and <= 1$"),
    (dict(checks={"max_skew_error_deg": 200}),
     r"^checks\.max_skew_error_deg = 200: must be >= 0 and <= 180 deg$"),
]  # fmt: skip


@pytest.mark.parametrize("tables, match", BAD, ids=[m for _, m in BAD])
def test_a_bad_value_is_one_line_naming_key_value_and_rule(tables, match):
    with pytest.raises(ConfigError, match=match) as info:
        config_from_dict(_cfg(**tables))
    assert "\n" not in str(info.value)


def test_part_and_probe_from_the_file_integers_accepted():
    cfg = config_from_text(
        '[weld]\ntype = "branch"\n'
        "[part]\nwall_thickness = 0.012\nbranch_wall_thickness = 0.008\ncap_width = 0.018\n"
        "cap_height = 0\nroot_gap = 0\nhaz_width = 0.004\n"
        "[probe]\nfootprint = 0.01\nangles_deg = [40, 70]\nskew_deg = 90\nwedge_length = 0.025\n"
        "wedge_width = 0.015\nindex_to_front = 0.008\n"
        '[scan]\noffset = "auto"\nspacing = 0.004\noverlap = 0\nsweep_geometry = "paper"\n'
        "[checks]\nmin_overlap = 0\nmin_volume_coverage = 1\nmax_skew_error_deg = 30\n"
    )
    assert cfg.part == PartSpec(0.012, 0.008, 0.018, 0.0, 0.0, 0.004)
    assert cfg.probe == ProbeSpec(0.01, (40.0, 70.0), 90.0, 0.025, 0.015, 0.008)
    assert type(cfg.probe.angles_deg[0]) is float and type(cfg.probe.skew_deg) is float
    assert cfg.scan.offset == AUTO and cfg.scan.sweep_length == AUTO
    assert cfg.scan.spacing == 0.004 and cfg.scan.overlap == 0.0
    assert cfg.scan.sweep_geometry is SweepGeometry.PAPER
    assert cfg.checks == ChecksSpec(min_overlap=0.0, min_volume_coverage=1.0,
                                    max_skew_error_deg=30.0)  # fmt: skip
    assert cfg.tables["part"]["root_gap"] == 0.0 and cfg.tables["probe"]["angles_deg"] == [40, 70]
    assert cfg.tables["probe"]["skew_deg"] == 90.0 and cfg.tables["scan"]["offset"] == "auto"
    assert cfg.tables["scan"]["sweep_geometry"] == "paper"
    assert list(cfg.tables) == ["design", "limits", "weld", "part", "probe", "scan", "motion",
                                "checks", "acquisition", "bodies"]  # fmt: skip


def test_one_angle_and_auto_skew_are_the_defaults():
    cfg = config_from_dict(_cfg(probe={"angles_deg": [45]}))
    assert cfg.probe.angles_deg == (45.0,) and cfg.probe.skew_deg == AUTO
    assert cfg.tables["probe"]["angles_deg"] == [45.0] and cfg.tables["probe"]["skew_deg"] == "auto"


def test_scan_spec_auto_and_numbers():
    spec = ScanSpec(offset=0, sweep_length=1, spacing="auto", overlap=0)
    assert (spec.offset, spec.sweep_length, spec.spacing) == (0.0, 1.0, AUTO)
    assert type(spec.offset) is float and type(spec.overlap) is float
    # the taylor resolution is checked only against a numeric spacing
    ScanSpec(method="taylor", resolution=0.5)
    with pytest.raises(ParameterError, match=r"resolution = 0\.5: must not exceed the spacing"):
        ScanSpec(method="taylor", resolution=0.5, spacing=0.03)
    with pytest.raises(ParameterError, match=r"^ScanSpec\.offset = \'AUTO\': must be a number or"):
        ScanSpec(offset="AUTO")
    with pytest.raises(ParameterError, match=r"^ScanSpec\.sweep_geometry = 'x': must be one of"):
        ScanSpec(sweep_geometry="x")
    assert ScanSpec(sweep_geometry="paper").sweep_geometry is SweepGeometry.PAPER


@pytest.mark.parametrize(
    "kwargs, field",
    [
        (dict(offset=AUTO, sweep_length=0.05, spacing=0.03), "offset"),
        (dict(offset=0.01, sweep_length=AUTO, spacing=0.03), "sweep_length"),
        (dict(offset=0.01, sweep_length=0.05, spacing=AUTO), "spacing"),
        (dict(offset=AUTO, pattern="simple"), "offset"),
    ],
)
def test_build_scan_refuses_auto_values(kwargs, field):
    with pytest.raises(ParameterError, match=rf"^ScanSpec\.{field} = 'auto': resolve auto values "
                       r"first") as info:  # fmt: skip
        build_scan(CircumferentialWeld(), ScanSpec(**kwargs))
    assert info.value.parameter == field


def test_a_simple_scan_needs_only_its_offset():
    path = build_scan(CircumferentialWeld(), ScanSpec(pattern="simple", offset=0.02, span=0.1))
    assert len(path.segments) == 1


def test_a_config_leaving_out_the_spacing_gets_it_from_the_coverage_model():
    from pipescan.planning.planner import plan_scan

    plan = plan_scan(config_from_dict(_cfg(scan={"offset": 0.01, "sweep_length": 0.07,
                                                 "span": 0.3})))  # fmt: skip
    assert plan.scan is not None and plan.scan.spacing != "auto"
    assert (plan.scan.offset, plan.scan.sweep_length) == (0.01, 0.07)
    side = plan.coverage.sides[0]
    # the largest spacing whose max pitch is the footprint less the overlap, to 2e-3
    assert side.max_pitch[0] == pytest.approx(0.0127 * 0.9, rel=2e-3)
    assert side.max_pitch[0] <= 0.0127 * 0.9


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(min_overlap=1.2), r"ChecksSpec\.min_overlap = 1\.2: must be >= 0 and <= 1$"),
        (dict(min_volume_coverage=-0.5), r"ChecksSpec\.min_volume_coverage = -0\.5: must be >= 0"),
        (dict(max_skew_error_deg="35"), r"ChecksSpec\.max_skew_error_deg = '35': must be a number"),
    ],
)
def test_checks_spec_rejects_bad_coverage_limits(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        ChecksSpec(**kwargs)
