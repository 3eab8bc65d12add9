"""Config units: every angle key's ``_deg`` twin, and unit slips refused as the config is read."""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pipescan.cli import main
from pipescan.errors import ConfigError
from pipescan.geometry.welds import WELD_TYPES
from pipescan.io.config import KEYS, config_from_dict, example_config, weld_keys
from pipescan.io.config.files import config_from_text
from pipescan.io.config.slips import arm_reach

DEG = math.pi / 180.0  # the reference conversion


def _twin_keys():
    """``(weld type, table, key)`` of every key with a twin in degrees."""
    out = []
    for table, keys in KEYS.items():
        for key in keys:
            if key.twin is not None:
                out.append(("circumferential", table, key))
    for word, cls in WELD_TYPES.items():
        for key in weld_keys(cls):
            if key.twin is not None:
                out.append((word, "weld", key))
    return out


TWINS = _twin_keys()


def test_every_radian_key_has_a_twin():
    names = {f"{k.table}.{k.twin}" for _, _, k in TWINS}
    assert names == {
        "design.phik_deg", "limits.position_min_deg", "limits.position_max_deg",
        "limits.velocity_deg", "limits.acceleration_deg", "limits.jerk_deg",
        "scan.start_angle_deg", "scan.span_deg", "motion.home_deg", "weld.azimuth_deg",
        "weld.bend_azimuth_deg", "weld.bend_angle_deg", "weld.gamma_deg",
    }  # fmt: skip


#: A value in degrees for each twin that the key's rules take (joint lists: d3 in metres).
SAMPLE_DEG = {
    "phik": 30.0, "start_angle": 45.0, "span": 90.0, "azimuth": 20.0, "bend_azimuth": -35.0,
    "bend_angle": 60.0, "gamma": 15.0, "home": [10.0, 170.0, 0.3, 5.0],
    "position_min": [-380.0, 70.0, 0.05, -140.0], "position_max": [380.0, 290.0, 0.95, 140.0],
    "velocity": [30.0, 50.0, 0.25, 80.0], "acceleration": [80.0, 160.0, 0.6, 220.0],
    "jerk": [450.0, 850.0, 3.0, 1100.0],
}  # fmt: skip


def _in_radians(value):
    if isinstance(value, list):  # joint order: d3 (index 2) in metres
        return [v if j == 2 else v * DEG for j, v in enumerate(value)]
    return value * DEG


@pytest.mark.parametrize(("weld", "table", "key"), TWINS,
                         ids=[f"{t}.{k.twin}" for _, t, k in TWINS])  # fmt: skip
def test_a_twin_in_degrees_builds_what_its_key_in_radians_builds(weld, table, key):
    value = SAMPLE_DEG[key.name]
    base = {"weld": {"type": weld}}
    rest = base.get(table, {})
    by_twin = config_from_dict({**base, table: {**rest, key.twin: value}})
    by_key = config_from_dict({**base, table: {**rest, key.name: _in_radians(value)}})
    assert by_twin.tables == by_key.tables  # the report's inputs: radians
    got = by_twin.tables[table][key.name]
    want = _in_radians(value)
    assert got == pytest.approx(want, rel=1e-15, abs=0)
    assert key.twin not in by_twin.tables[table]


def test_the_report_keeps_radians():
    cfg = config_from_dict({"weld": {"type": "circumferential"},
                            "scan": {"span_deg": 360, "start_angle_deg": -90}})  # fmt: skip
    assert cfg.scan.span == pytest.approx(2 * math.pi, abs=1e-15)
    assert cfg.tables["scan"]["span"] == pytest.approx(2 * math.pi, abs=1e-15)
    assert cfg.tables["scan"]["start_angle"] == pytest.approx(-math.pi / 2, abs=1e-15)


DICT_CATALOGUE = [
    ("both a key and its twin", {"scan": {"span": 1.0, "span_deg": 57.0}},
     r"^scan\.span: given twice, also as scan\.span_deg \(in degrees\): give one of them$"),
    ("both joint lists", {"motion": {"home_deg": [0, 170, 0.3, 10], "home": [0, 3, 0.3, 0.2]}},
     r"^motion\.home: given twice, also as motion\.home_deg"),
    ("a twin names itself", {"scan": {"span_deg": "full"}},
     r"^scan\.span_deg = 'full': must be a number$"),
    ("a twin's list names itself", {"motion": {"home_deg": [0, 170, 0.3]}},
     r"^motion\.home_deg = \[0, 170, 0\.3\]: must have 4 values"),
    ("a twin's rule, in radians", {"scan": {"span_deg": -10}}, r"^scan\.span = -0\.17453"),
    ("a twin of a length on the seam", {"weld": {"type": "longitudinal"},
                                        "scan": {"span_deg": 10}},
     r"^scan\.span_deg: on a longitudinal weld scan\.span is a length \[m\] .*give scan\.span "
     r"in metres$"),
    ("start on the seam", {"weld": {"type": "longitudinal"}, "scan": {"start_angle_deg": 0}},
     r"^scan\.start_angle_deg: on a longitudinal weld scan\.start_angle is a length"),
    ("a twin of another weld type", {"weld": {"type": "circumferential", "gamma_deg": 1}},
     r"^weld\.gamma_deg: unknown key"),
    # degrees given as radians
    ("span = 360", {"scan": {"span": 360}},
     r"^scan\.span = 360: must be <= one turn \(6\.28319 rad\); angles are radians: did you "
     r"mean span_deg = 360\?$"),
    ("start angle = 90", {"scan": {"start_angle": 90}},
     r"^scan\.start_angle = 90: must be within one turn of 0.*did you mean "
     r"start_angle_deg = 90\?$"),
    ("more than a turn, not degrees either", {"scan": {"span": 1000}},
     r"^scan\.span = 1000: must be <= one turn \(6\.28319 rad\)$"),
    ("bend angle = 90", {"weld": {"type": "elbow", "bend_angle": 90}},
     r"^weld\.bend_angle = 90: .*did you mean bend_angle_deg = 90\?$"),
    ("gamma = 30", {"weld": {"type": "branch", "gamma": -30}},
     r"^weld\.gamma = -30: .*did you mean gamma_deg = -30\?$"),
    ("phik = 90", {"design": {"phik": 90}}, r"^design\.phik = 90: .*phik_deg = 90\?$"),
    ("home in degrees", {"motion": {"home": [0, 168.5, 0.3, 11.5]}},
     r"^motion\.home\[1\] = 168\.5: must be within 2 turns of 0, \|value\| <= 12\.5664 rad; "
     r"angles are radians: did you mean home_deg = \[0, 168\.5, 0\.3, 11\.5\]\?$"),
    ("limits in degrees", {"limits": {"position_max": [400, 292, 0.95, 149]}},
     r"^limits\.position_max\[0\] = 400: .*position_max_deg = \[400, 292, 0\.95, 149\]\?$"),
    # lengths given in millimetres
    ("radius in mm", {"weld": {"type": "circumferential", "radius": 300}},
     r"^weld\.radius = 300: the clamped pipe must fit inside the arm: radius < design\.a1 = "
     r"0\.45 m \(the pipe axis to the joint-2 axis\); did you mean 0\.3 m \(300 mm\)\?$"),
    ("a pipe the arm cannot hold", {"weld": {"type": "branch", "r1": 0.5, "r2": 0.6}},
     r"^weld\.r1 = 0\.5: the clamped pipe must fit inside the arm.*; a pipe this size needs a "
     r"larger arm \(design\.a1\)$"),
    ("height in mm", {"weld": {"type": "circumferential", "z_weld": -400}},
     r"^weld\.z_weld = -400: -400 m is more than 10 times the arm's reach \(1\.57 m from the "
     r"pipe axis\), too far to be metres; did you mean -0\.4 m \(-400 mm\)\?$"),
    ("run pipe in mm", {"weld": {"type": "branch", "r2": 350}}, r"^weld\.r2 = 350: .*0\.35 m"),
    ("seam end in mm", {"weld": {"type": "longitudinal", "z_end": 300}}, r"^weld\.z_end = 300"),
    ("sweep in mm", {"scan": {"sweep_length": 100}},
     r"^scan\.sweep_length = 100: a sweep reaching 100 m from the weld is longer than the arm "
     r"reaches across \(3\.14 m\), too long to be metres; did you mean 0\.1 m \(100 mm\)\?$"),
    ("sweep in mm after an offset", {"scan": {"sweep_length": 64, "offset": 0.024}},
     r"^scan\.sweep_length = 64: with the offset 0\.024 m, a sweep reaching 64\.024 m .*0\.064 m"),
    ("spacing in mm", {"scan": {"spacing": 30}},
     r"^scan\.spacing = 30: 30 m is longer than the weld \(1\.88496 m\); did you mean 0\.03 m "
     r"\(30 mm\)\?$"),
    ("spacing in mm on a seam", {"weld": {"type": "longitudinal"}, "scan": {"spacing": 0.5}},
     r"^scan\.spacing = 0\.5: 0\.5 m is longer than the weld \(0\.3 m\); did you mean"),
    ("offset in mm", {"scan": {"offset": 24}},
     r"^scan\.offset = 24: 24 m is longer than the arm reaches across \(3\.14 m\)"),
    ("standoff in mm", {"scan": {"standoff": 20}}, r"^scan\.standoff = 20: .*0\.02 m \(20 mm\)"),
    ("wall in mm", {"part": {"wall_thickness": 20}},
     r"^part\.wall_thickness = 20: 20 m is larger than the arm's whole reach \(1\.57 m\), too "
     r"large to be metres; did you mean 0\.02 m \(20 mm\)\?$"),
    ("root gap in mm", {"part": {"root_gap": 2, "cap_width": 26}}, r"^part\.cap_width = 26"),
    ("probe in mm", {"probe": {"footprint": 12.7}}, r"^probe\.footprint = 12\.7: .*0\.0127 m"),
    ("wedge in mm", {"probe": {"wedge_length": 30}}, r"^probe\.wedge_length = 30"),
]  # fmt: skip


@pytest.mark.parametrize(("label", "data", "match"), DICT_CATALOGUE,
                         ids=[c[0] for c in DICT_CATALOGUE])  # fmt: skip
def test_bad_units_are_one_config_error_line(label, data, match):
    data = {"weld": {"type": "circumferential"}, **data}
    with pytest.raises(ConfigError) as info:
        config_from_dict(data)
    text = str(info.value)
    assert "\n" not in text and re.search(match, text), text


def test_a_unit_slip_stops_the_plan_at_once_with_exit_2_and_no_files(tmp_path, capsys):
    cfg = tmp_path / "slip.toml"
    cfg.write_text('[weld]\ntype = "circumferential"\n[scan]\nsweep_length = 100\n')
    out = tmp_path / "out"
    assert main(["plan", str(cfg), "--no-plots", "-o", str(out)]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.count("\n") == 1
    assert captured.err.startswith("pipescan: error: scan.sweep_length = 100: ")
    assert "did you mean 0.1 m (100 mm)?" in captured.err
    assert not out.exists() and list(tmp_path.iterdir()) == [cfg]


def test_an_unreachable_weld_in_metres_is_no_unit_slip():
    # 2 m below the clamp is out of the arm's reach, but metres: it is planned (and reported)
    cfg = config_from_dict({"weld": {"type": "circumferential", "z_weld": -2.0}})
    assert cfg.weld.z_weld == -2.0


def test_the_reach_bounds_the_transducer_point():
    # S from the design and the slide, against the forward model on a grid of configurations
    import numpy as np

    cfg = config_from_dict({"weld": {"type": "circumferential"},
                            "design": {"xk": 0.07, "yk": 0.03, "zk": 0.04}})  # fmt: skip
    m = cfg.manipulator
    t2, d3, t4 = np.meshgrid(np.linspace(0, 2 * np.pi, 61), np.linspace(0.05, 0.95, 31),
                             np.linspace(-2.6, 2.6, 61), indexing="ij")  # fmt: skip
    q = np.stack([np.zeros_like(t2), t2, d3, t4], axis=-1)
    x = m.forward(q)
    radial = np.hypot(x[..., 0], x[..., 1])
    s = arm_reach(m)
    assert radial.max() <= s and radial.max() > 0.97 * s


EXAMPLES = [(w, p) for w in ("circumferential", "longitudinal", "elbow", "branch")
            for p in ("simple", "meander")]  # fmt: skip


@pytest.mark.parametrize(("weld", "pattern"), EXAMPLES)
def test_the_example_configs_are_no_unit_slips(weld, pattern):
    config_from_text(example_config(weld, pattern))


@settings(max_examples=40, deadline=None, derandomize=True)
@given(
    radius=st.floats(0.02, 1.2),
    gap=st.floats(0.2, 0.5),  # the arm clear of the pipe and its clamp ring in the home posture
    z=st.floats(-2.0, -0.05),
    wall=st.floats(0.005, 0.05),
    sweep=st.floats(0.02, 0.3),
    spacing=st.floats(0.008, 0.05),  # in mm, longer than a 1.2 m pipe's girth weld
    weld=st.sampled_from(["circumferential", "elbow"]),
)
def test_real_pipes_load_and_their_lengths_in_mm_are_refused(
    radius, gap, z, wall, sweep, spacing, weld
):
    """Any pipe up to 1.2 m radius on an arm that holds it loads; each of its lengths typed in
    millimetres is refused, naming its key and the metres meant."""
    lengths = {("weld", "radius"): radius, ("weld", "z_weld"): z,
               ("part", "wall_thickness"): wall, ("scan", "sweep_length"): sweep,
               ("scan", "spacing"): spacing}  # fmt: skip

    def data(scaled=None):
        out = {"weld": {"type": weld}, "design": {"a1": radius + gap}, "part": {},
               "scan": {"offset": 0.02}}  # fmt: skip
        if weld == "elbow":
            out["weld"]["bend_radius"] = 1.5 * 2 * radius
        for (table, key), v in lengths.items():
            out[table][key] = v * 1000 if (table, key) == scaled else v
        return out

    config_from_dict(data())
    for table, key in lengths:
        with pytest.raises(ConfigError, match=rf"^{table}\.{key} = ") as info:
            config_from_dict(data((table, key)))
        assert "m (" in str(info.value) and "mm)?" in str(info.value), str(info.value)


def test_the_docs_list_every_twin():
    page = (Path(__file__).resolve().parents[1] / "docs" / "config.md").read_text()
    section = page.split("## Angles in degrees", 1)[1].split("\n## ", 1)[0]
    for _, table, key in TWINS:
        assert f"`{table}.{key.twin}`" in section, key.twin
