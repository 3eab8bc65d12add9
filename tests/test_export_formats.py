"""``pipescan export ros|pvt|nde``: the outputs read back with independent libraries (yaml,
rosbags, scipy, jsonschema, h5py) and compared with the plan's own trajectory.csv."""

from __future__ import annotations

import json
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import polars as pl
import pytest
from scipy.interpolate import BPoly, CubicHermiteSpline

from pipescan.cli import main
from pipescan.io.config import example_config

REFERENCE = Path("/work/shared/reference/nde-open-format")
Q = ["q1", "q2", "q3", "q4"]
DQ = ["dq1", "dq2", "dq3", "dq4"]
DDQ = ["ddq1", "ddq2", "ddq3", "ddq4"]

#: Small plans of every weld type: (weld, span, sides); one pass unless two sides are given.
PLANS = {
    "circumferential": (0.12, '["above", "below"]'),
    "longitudinal": (0.03, '["ccw"]'),
    "elbow": (0.1, '["pipe"]'),
    "branch": (0.1, '["run"]'),
}


def _config_text(weld: str, span: float, sides: str, pattern: str = "meander") -> str:
    text = example_config(weld, pattern)
    text = re.sub(r"(?m)^span = .*$", f"span = {span}", text)
    text = re.sub(r"(?m)^sides = .*$", f"sides = {sides}", text)
    return re.sub(r"(?m)^remount_time = .*$", "remount_time = 2.0", text)


@pytest.fixture(scope="module")
def plans(tmp_path_factory):
    """Plan directories by weld type (and ``simple``: a one-line phased-array scan)."""
    root = tmp_path_factory.mktemp("plans")
    out = {}
    cases = {w: _config_text(w, span, sides) for w, (span, sides) in PLANS.items()}
    cases["simple"] = _config_text("circumferential", 0.1, '["above"]', "simple")
    for name, text in cases.items():
        cfg = root / f"{name}.toml"
        cfg.write_text(text, encoding="utf-8")
        assert main(["plan", str(cfg), "-o", str(root / name), "--no-plots"]) in (0, 1)
        out[name] = root / name
    return out


def _csv(plan_dir: Path) -> pl.DataFrame:
    return pl.read_csv(plan_dir / "trajectory.csv", infer_schema_length=None,
                       schema_overrides={"u": pl.Float64, "v": pl.Float64})  # fmt: skip


# ------------------------------------------------------------------------------------------
# pvt
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("tolerance", [1e-5, 1e-7])
def test_pvt_knots_reproduce_every_sample_by_cubic_hermite(plans, tmp_path, tolerance):
    out = tmp_path / "knots.csv"
    assert main(["export", "pvt", str(plans["branch"]), "-o", str(out),
                 "--tolerance", str(tolerance)]) == 0  # fmt: skip
    knots, samples = pl.read_csv(out), _csv(plans["branch"])
    assert knots.columns == ["t", *Q, *DQ]
    t = samples["t"].to_numpy()
    assert knots["t"][0] == t[0] and knots["t"][-1] == t[-1]
    assert len(knots) < len(samples) / 4
    spline = CubicHermiteSpline(knots["t"].to_numpy(), knots.select(Q).to_numpy(),
                                knots.select(DQ).to_numpy())  # fmt: skip
    err = np.abs(spline(t) - samples.select(Q).to_numpy())
    assert err.max() <= tolerance * (1 + 1e-9)


def test_pvt_units_and_counts_scale_the_table(plans, tmp_path):
    base, scaled = tmp_path / "a.csv", tmp_path / "b.csv"
    assert main(["export", "pvt", str(plans["elbow"]), "-o", str(base)]) == 0
    assert main(["export", "pvt", str(plans["elbow"]), "-o", str(scaled), "--units", "deg,mm",
                 "--counts-per-unit", "10,10,2,10"]) == 0  # fmt: skip
    a, b = pl.read_csv(base), pl.read_csv(scaled)
    factor = np.array([1800 / np.pi, 1800 / np.pi, 2000.0, 1800 / np.pi])
    np.testing.assert_allclose(b.select(Q).to_numpy(), a.select(Q).to_numpy() * factor,
                               rtol=1e-12, atol=1e-12)  # fmt: skip
    np.testing.assert_allclose(b.select(DQ).to_numpy(), a.select(DQ).to_numpy() * factor,
                               rtol=1e-12, atol=1e-12)  # fmt: skip


# ------------------------------------------------------------------------------------------
# ros
# ------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def ros_out(plans, tmp_path_factory):
    out = tmp_path_factory.mktemp("ros") / "ros"
    assert main(["export", "ros", str(plans["circumferential"]), "-o", str(out)]) == 0
    return out


def _urdf_joint_names(tmp_path: Path) -> list[str]:
    from pipescan.io.config import load_config
    from pipescan.io.urdf import urdf_from_design

    m = load_config(None).manipulator
    root = ET.fromstring(urdf_from_design(m.design, m.limits))
    return [j.get("name") for j in root.iter("joint") if j.get("type") != "fixed"]


def test_ros_yaml_matches_the_plan_at_its_points(plans, ros_out, tmp_path):
    yaml = pytest.importorskip("yaml")
    msg = yaml.safe_load((ros_out / "joint_trajectory.yaml").read_text())
    assert msg["joint_names"] == _urdf_joint_names(tmp_path)
    samples = _csv(plans["circumferential"])
    t = samples["t"].to_numpy()
    pts = msg["points"]
    times = np.array([p["time_from_start"]["sec"] + 1e-9 * p["time_from_start"]["nanosec"]
                      for p in pts])  # fmt: skip
    k = np.searchsorted(t, times - 1e-7)
    assert np.all(np.abs(t[k] - times) <= 1e-9) and k[0] == 0 and k[-1] == len(t) - 1
    for field, cols in (("positions", Q), ("velocities", DQ), ("accelerations", DDQ)):
        got = np.array([p[field] for p in pts])
        np.testing.assert_allclose(got, samples.select(cols).to_numpy()[k], rtol=0, atol=1e-6)
    # the controller's quintic splines between the points reproduce every sample
    ends = np.stack([np.array([p[f] for p in pts])
                     for f in ("positions", "velocities", "accelerations")], axis=1)  # fmt: skip
    spline = BPoly.from_derivatives(times, ends)
    err = np.abs(spline(t) - samples.select(Q).to_numpy())
    assert err.max() <= 1e-5 * (1 + 1e-6)
    assert len(pts) < len(t) / 4


def test_ros_bag_reads_back_with_rosbags(ros_out):
    yaml = pytest.importorskip("yaml")
    from rosbags.rosbag2 import Reader
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS2_HUMBLE)
    msg = yaml.safe_load((ros_out / "joint_trajectory.yaml").read_text())
    with Reader(ros_out / "joint_trajectory_bag") as reader:
        conns = list(reader.connections)
        assert [c.topic for c in conns] == ["/joint_trajectory_controller/joint_trajectory"]
        assert conns[0].msgtype == "trajectory_msgs/msg/JointTrajectory"
        rows = list(reader.messages())
    assert len(rows) == 1
    bag = store.deserialize_cdr(rows[0][2], conns[0].msgtype)
    assert list(bag.joint_names) == msg["joint_names"]
    assert len(bag.points) == len(msg["points"])
    for a, b in zip(bag.points, msg["points"], strict=True):
        np.testing.assert_array_equal(a.positions, b["positions"])
        np.testing.assert_array_equal(a.accelerations, b["accelerations"])
        assert (a.time_from_start.sec, a.time_from_start.nanosec) == (
            b["time_from_start"]["sec"],
            b["time_from_start"]["nanosec"],
        )


def test_ros_limits_and_controller_parameters(plans, ros_out):
    yaml = pytest.importorskip("yaml")
    report = json.loads((plans["circumferential"] / "report.json").read_text())
    limits = yaml.safe_load((ros_out / "joint_limits.yaml").read_text())["joint_limits"]
    names = ["theta1", "theta2", "d3", "theta4"]
    assert list(limits) == names
    for j, name in enumerate(names):
        entry = limits[name]
        assert entry["has_acceleration_limits"] and entry["has_jerk_limits"]
        assert entry["max_acceleration"] == report["limits"]["acceleration"][j]
        assert entry["max_jerk"] == report["limits"]["jerk"][j]
        assert entry["max_velocity"] == report["limits"]["velocity"][j]
    ctl = yaml.safe_load((ros_out / "controllers.yaml").read_text())
    params = ctl["joint_trajectory_controller"]["ros__parameters"]
    assert params["joints"] == names and params["interpolation_method"] == "splines"
    rate = ctl["controller_manager"]["ros__parameters"]["update_rate"]
    assert rate == round(1 / report["motion"]["sample_time"])


# ------------------------------------------------------------------------------------------
# nde
# ------------------------------------------------------------------------------------------
def _draft4(schema_name: str):
    jsonschema = pytest.importorskip("jsonschema")
    import attrs
    import referencing
    import referencing.jsonschema as rj

    path = REFERENCE / schema_name
    if not path.is_file():
        pytest.skip(f"no reference schema {schema_name}")
    schema = json.loads(path.read_text())
    legacy = rj.DRAFT4.id_of

    def id_of(contents):  # the schema has properties named "id": not string ids
        return legacy(contents) if isinstance(contents.get("id", None), str | None) else None

    spec = attrs.evolve(rj.DRAFT4, id_of=id_of)
    registry = referencing.Registry().with_resource(
        "urn:schema", referencing.Resource(contents=schema, specification=spec)
    )
    return jsonschema.Draft4Validator({"$ref": "urn:schema"}, registry=registry)


def _export_nde(plan_dir: Path, out: Path, *extra: str) -> Path:
    assert main(["export", "nde", str(plan_dir), "-o", str(out), *extra]) == 0
    return out


@pytest.mark.parametrize("weld", [*PLANS, "simple"])
def test_nde_setup_and_file_validate_against_the_schemas(plans, tmp_path, weld):
    import h5py

    out = _export_nde(plans[weld], tmp_path / "nde")
    setup_schema, props_schema = _draft4("Setup-Schema-4.3.0.json"), _draft4(
        "Properties-Schema-4.3.0.json")  # fmt: skip
    setup = json.loads((out / "setup.json").read_text())
    setup_schema.validate(setup)
    with h5py.File(out / "scan-plan.nde", "r") as f:
        props_schema.validate(json.loads(f["Properties"][()]))
        assert json.loads(f["Public/Setup"][()]) == setup
    specimen = setup["specimens"][0]
    report = json.loads((plans[weld] / "report.json").read_text())
    assert specimen["pipeGeometry"]["thickness"] == report["part"]["wall_thickness"]
    grid = setup["dataMappings"][0]["discreteGrid"]
    assert grid["scanPattern"] == ("OneLineScan" if weld == "simple" else "RasterScan")


@pytest.mark.parametrize("weld", ["circumferential", "longitudinal", "elbow", "simple"])
def test_nde_triggers_follow_the_plan(plans, tmp_path, weld):
    step = 0.002
    out = _export_nde(plans[weld], tmp_path / "nde", "--scan-step", str(step))
    trig, samples = pl.read_csv(out / "triggers.csv"), _csv(plans[weld])
    assert trig.columns == ["sweep", "side", "t", "u", "v", *Q, "sample"]
    t = samples["t"].to_numpy()
    spline = CubicHermiteSpline(t, samples.select(Q).to_numpy(), samples.select(DQ).to_numpy())
    np.testing.assert_allclose(trig.select(Q).to_numpy(), spline(trig["t"].to_numpy()),
                               rtol=0, atol=1e-9)  # fmt: skip
    k = trig["sample"].to_numpy()
    assert np.all(t[k] <= trig["t"].to_numpy() + 1e-12)
    assert np.all(trig["t"].to_numpy() <= t[np.minimum(k + 1, len(t) - 1)] + 1e-12)
    # these sweeps meet the weld at right angles: |v| and u are the plan's own, interpolated
    u = np.interp(trig["t"].to_numpy(), t, samples["u"].fill_null(np.nan).to_numpy())
    v = np.interp(trig["t"].to_numpy(), t, samples["v"].fill_null(np.nan).to_numpy())
    ok = np.isfinite(u)
    np.testing.assert_allclose(trig["u"].to_numpy()[ok], u[ok], atol=1e-6)
    np.testing.assert_allclose(np.abs(trig["v"].to_numpy())[ok], v[ok], atol=1e-6)
    # one trigger every step of the distance along a sweep, a shorter last step allowed
    for _, sweep in trig.group_by("sweep"):
        pos = sweep["u"].to_numpy() if weld == "simple" else sweep["v"].to_numpy()
        gaps = np.abs(np.diff(pos))
        if gaps.size > 2:
            np.testing.assert_allclose(gaps[1:-1], step, rtol=2e-3)
            assert gaps[-1] <= step * (1 + 2e-3)


def test_nde_v_is_signed_so_that_u_cross_v_points_into_the_part(plans, tmp_path):
    out = _export_nde(plans["circumferential"], tmp_path / "nde")
    trig, samples = pl.read_csv(out / "triggers.csv"), _csv(plans["circumferential"])
    t = samples["t"].to_numpy()
    xyz = CubicHermiteSpline(t, samples.select("x", "y", "z").to_numpy(),
                             samples.select("dx", "dy", "dz").to_numpy())  # fmt: skip
    signs = {}
    for (side,), rows in trig.group_by("side"):
        rows = rows.sort("t")
        p = xyz(rows["t"].to_numpy())
        v = rows["v"].to_numpy()
        a, b = np.argmin(np.abs(v)), np.argmax(np.abs(v))
        v_hat = (p[b] - p[a]) * np.sign(v[b] - v[a])  # towards increasing v
        radial = p[a] * [1.0, 1.0, 0.0]
        u_hat = np.cross([0.0, 0.0, 1.0], radial)  # the weld turns about +z, u increasing
        inward = -radial / np.linalg.norm(radial)
        n = np.cross(u_hat, v_hat)
        assert n @ inward > 0.9 * np.linalg.norm(n)
        signs[side] = np.sign(np.median(v))
    assert sorted(signs.values()) == [-1.0, 1.0]  # the two sides of the weld: opposite signs


def test_nde_triggers_on_the_tee_are_the_distances_from_the_weld(plans, tmp_path):
    """On the branch weld NDE |v| is the distance to the nearest weld point; on the plan's
    normal sweeps (the default geometry) it is also the plan's v, the distance along the sweep."""
    from pipescan.geometry.welds import Side
    from pipescan.io.plan_dir import read_plan_dir

    out = _export_nde(plans["branch"], tmp_path / "nde")
    trig, samples = pl.read_csv(out / "triggers.csv"), _csv(plans["branch"])
    weld = read_plan_dir(plans["branch"]).config.weld
    t = samples["t"].to_numpy()
    xyz = CubicHermiteSpline(
        t, samples.select("x", "y", "z").to_numpy(), samples.select("dx", "dy", "dz").to_numpy()
    )(trig["t"].to_numpy())
    # an independent distance to the weld: the nearest of a fine polyline of the centreline
    w = np.linspace(-0.2, 0.4, 60001)
    line = weld.centreline.point(w)
    d = np.linalg.norm(xyz[:, None, :] - line[None, ::50, :], axis=-1)
    chord = d.min(axis=1)
    assert np.all(np.abs(trig["v"].to_numpy()) >= chord - 1e-6)  # a surface path >= the chord
    assert np.all(np.abs(trig["v"].to_numpy()) <= chord * 1.02 + 1e-6)
    v_plan = np.interp(trig["t"].to_numpy(), t, samples["v"].fill_null(np.nan).to_numpy())
    assert np.nanmax(np.abs(np.abs(trig["v"].to_numpy()) - v_plan)) < 1e-6
    assert Side.RUN in weld.sides


# ------------------------------------------------------------------------------------------
# bad input
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["pvt", "{missing}"], "no such plan directory"),
        (["pvt", "{empty}"], "not a plan directory"),
        (["gcode", "{plan}"], "unknown export format 'gcode'"),
        (["nde", "{plan}", "--scan-step", "-1"], "--scan-step must be > 0"),
        (["pvt", "{plan}", "--tolerance", "-1"], "--tolerance must be >= 0"),
        (["pvt", "{plan}", "--units", "deg"], "--units must be ANGLE,LENGTH"),
    ],
)
def test_bad_input_is_one_line_exit_2_and_nothing_written(plans, tmp_path, capsys, args,
                                                          message):  # fmt: skip
    (tmp_path / "empty").mkdir()
    names = {"missing": tmp_path / "nope", "empty": tmp_path / "empty", "plan": plans["elbow"]}
    argv = [a.format(**names) for a in args]
    out = tmp_path / "out"
    assert main(["export", *argv, "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err
    assert not out.exists()
