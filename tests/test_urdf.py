"""The URDF model: loaded by an independent library, its kinematics must reproduce ours."""

from __future__ import annotations

import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
import yourdfpy
from hypothesis import given, settings
from hypothesis import strategies as st

from pipescan.cli import main
from pipescan.errors import InputError
from pipescan.io.urdf import (
    JOINT_NAMES,
    chain_transforms,
    link_points,
    urdf_from_design,
    write_urdf,
)
from pipescan.kinematics.manipulator import Design, JointLimits, Manipulator


def _closed_form(design, q: np.ndarray) -> np.ndarray:
    """The direct geometric model of spec/KINEMATICS.md, written out independently."""
    t1, t2, d3, t4 = q
    u = (design.xk + design.a4) * math.cos(t4) - design.yk * math.sin(t4)
    w = d3 - design.yk * math.cos(t4) - (design.xk + design.a4) * math.sin(t4)
    rho = design.a1 + w * math.sin(t2) + u * math.cos(t2)
    return np.array(
        [
            rho * math.cos(t1) - design.zk * math.sin(t1),
            rho * math.sin(t1) + design.zk * math.cos(t1),
            w * math.cos(t2) - u * math.sin(t2),
            t2 + t4 + design.phik,
        ]
    )


def _random_q(rng: np.random.Generator, limits, n: int) -> np.ndarray:
    lo, hi = np.asarray(limits.position_min), np.asarray(limits.position_max)
    return rng.uniform(lo, hi, size=(n, 4))


def _load(tmp_path: Path, manipulator: Manipulator) -> yourdfpy.URDF:
    path = tmp_path / "robot.urdf"
    write_urdf(manipulator, path)
    return yourdfpy.URDF.load(str(path), load_meshes=False)


def _round_trip(robot: yourdfpy.URDF, manipulator: Manipulator, qs: np.ndarray) -> None:
    x = manipulator.forward(qs)
    for q, xq in zip(qs, x, strict=True):  # yourdfpy evaluates one configuration at a time
        robot.update_cfg(q)
        pose = robot.get_transform("transducer")
        ref = _closed_form(manipulator.design, q)
        np.testing.assert_allclose(pose[:3, 3], xq[:3], rtol=0, atol=1e-9)
        np.testing.assert_allclose(pose[:3, 3], ref[:3], rtol=0, atol=1e-9)
        t1, phi = q[0], xq[3]
        axis = np.array(
            [math.cos(t1) * math.cos(phi), math.sin(t1) * math.cos(phi), -math.sin(phi)]
        )
        np.testing.assert_allclose(pose[:3, 0], axis, rtol=0, atol=1e-12)
        # the whole rotation is Rz(theta1) Ry(phi): y axis along the joint-2 axis
        np.testing.assert_allclose(pose[:3, 1], [-math.sin(t1), math.cos(t1), 0], atol=1e-12)


def test_round_trip_default_design(tmp_path):
    m = Manipulator.default()
    robot = _load(tmp_path, m)
    assert robot.actuated_joint_names == list(JOINT_NAMES)
    _round_trip(robot, m, _random_q(np.random.default_rng(20261213), m.limits, 200))


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_round_trip_random_designs(tmp_path, seed):
    rng = np.random.default_rng(seed)
    a1, a4, xk, yk, zk = rng.uniform(0.05, 0.6, 5) * rng.choice([-1, 1], 5)
    design = Design(a1=abs(a1), a4=abs(a4), xk=xk, yk=yk, zk=zk, phik=rng.uniform(-1, 1))
    m = Manipulator(design, Manipulator.default().limits)
    _round_trip(_load(tmp_path, m), m, _random_q(rng, m.limits, 40))


def test_joint_types_axes_and_limits(tmp_path):
    m = Manipulator.default()
    robot = _load(tmp_path, m)
    joints = robot.robot.joints
    by_name = {j.name: j for j in joints}
    assert [by_name[n].type for n in JOINT_NAMES] == [
        "revolute",
        "revolute",
        "prismatic",
        "revolute",
    ]
    np.testing.assert_array_equal(by_name["theta1"].axis, [0, 0, 1])
    np.testing.assert_array_equal(by_name["theta2"].axis, [0, 1, 0])
    np.testing.assert_array_equal(by_name["d3"].axis, [0, 0, 1])
    np.testing.assert_array_equal(by_name["theta4"].axis, [0, 1, 0])
    for i, n in enumerate(JOINT_NAMES):
        lim = by_name[n].limit
        assert lim.lower == float(m.limits.position_min[i])
        assert lim.upper == float(m.limits.position_max[i])
        assert lim.velocity == float(m.limits.velocity[i])
    fixed = [j for j in joints if j.type == "fixed"]
    assert [j.child for j in fixed] == ["transducer"]
    assert robot.validate()  # yourdfpy's own consistency checks
    # every link has visual geometry, so the model shows in RViz: 8 shapes in all
    assert len(robot.scene.geometry) == 8


def test_text_reads_back_exactly():
    design = SimpleNamespace(a1=0.1 + 0.2, a4=1 / 3, xk=-1e-7, yk=2.5e-3, zk=0.0, phik=-0.7)
    limits = Manipulator.default().limits
    text = urdf_from_design(design, limits, name="probe_arm")
    assert '<robot name="probe_arm">' in text
    assert f'xyz="{design.a1!r} 0 0"' in text  # 0.30000000000000004 survives the round trip


def test_link_points_end_at_forward_and_batch_equals_loop():
    m = Manipulator.default()
    rng = np.random.default_rng(7)
    qs = _random_q(rng, m.limits, 24).reshape(2, 3, 4, 4)
    pts = link_points(m.design, qs)
    assert pts.shape == (2, 3, 4, 6, 3)
    np.testing.assert_allclose(pts[..., -1, :], m.forward(qs)[..., :3], rtol=0, atol=1e-12)
    # joint 2 sits at radius a1 in the base plane, the wrist d3 further along the slide
    np.testing.assert_allclose(np.linalg.norm(pts[..., 1, :], axis=-1), m.design.a1, atol=1e-12)
    np.testing.assert_allclose(
        np.linalg.norm(pts[..., 2, :] - pts[..., 1, :], axis=-1), qs[..., 2], atol=1e-12
    )
    flat = qs.reshape(-1, 4)
    loop = np.stack([link_points(m.design, q) for q in flat])
    np.testing.assert_array_equal(loop.reshape(pts.shape), pts)
    assert link_points(m.design, flat[0]).shape == (6, 3)
    assert link_points(m.design, flat[:1]).shape == (1, 6, 3)
    frames = chain_transforms(m.design, flat[0])
    np.testing.assert_allclose(frames[-1, :3, :3].T @ frames[-1, :3, :3], np.eye(3), atol=1e-14)


@pytest.mark.parametrize(
    ("q", "match"),
    [
        (np.zeros(3), r"q: must have shape \(\.\.\., 4\)"),
        (np.zeros((2, 5)), r"q: must have shape"),
        (5.0, r"q: must have shape"),
        (
            np.array([0.0, np.nan, 0.3, 0.0]),
            r"q = .*: component theta2 is nan; every value must be finite",
        ),
    ],
)
def test_bad_q(q, match):
    with pytest.raises(InputError, match=match):
        link_points(Manipulator.default().design, q)


def test_bad_urdf_arguments():
    m = Manipulator.default()
    with pytest.raises(InputError, match=r"name = '': must be a non-empty robot name"):
        urdf_from_design(m.design, m.limits, name="")
    with pytest.raises(InputError, match=r"effort\[2\] = -1.0: must be a finite number >= 0"):
        urdf_from_design(m.design, m.limits, effort=(0, 0, -1, 0))
    with pytest.raises(InputError, match=r"effort: must be 1 or 4 values, got 2"):
        urdf_from_design(m.design, m.limits, effort=(1, 2))
    bad = SimpleNamespace(
        **{**vars(SimpleNamespace(a1=0.45, a4=0.1, xk=0.05, yk=0, zk=0.02)), "phik": math.inf}
    )
    with pytest.raises(InputError, match=r"Design\.phik = inf: must be a finite number"):
        urdf_from_design(bad, m.limits)


def test_write_urdf_is_atomic_and_cli(tmp_path, capsys):
    out = tmp_path / "robot.urdf"
    assert main(["urdf", "-o", str(out)]) == 0
    assert "wrote" in capsys.readouterr().out
    m = Manipulator.default()
    assert out.read_text(encoding="utf-8") == urdf_from_design(m.design, m.limits)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["robot.urdf"]  # no temp files left
    assert main(["urdf", "-o", "-"]) == 0
    assert capsys.readouterr().out.startswith("<?xml")
    assert main(["urdf", "-o", str(tmp_path / "missing" / "r.urdf")]) == 2
    assert "-o: directory" in capsys.readouterr().err


def test_cli_bad_config(tmp_path, capsys):
    assert main(["urdf", str(tmp_path / "nope.toml"), "-o", str(tmp_path / "r.urdf")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("pipescan: error:") and err.count("\n") == 1
    assert not (tmp_path / "r.urdf").exists()


def test_joint_limits_type_is_used(tmp_path):
    limits = JointLimits(
        position_min=(-3.0, 1.0, 0.1, -2.0),
        position_max=(3.0, 5.0, 0.8, 2.0),
        velocity=(0.1, 0.2, 0.3, 0.4),
        acceleration=(1.0, 1.0, 1.0, 1.0),
        jerk=(2.0, 2.0, 2.0, 2.0),
    )
    m = Manipulator(Manipulator.default().design, limits)
    robot = _load(tmp_path, m)
    lims = [j.limit for j in robot.robot.joints if j.type != "fixed"]
    assert [lim.velocity for lim in lims] == [0.1, 0.2, 0.3, 0.4]
    assert [lim.lower for lim in lims] == [-3.0, 1.0, 0.1, -2.0]


def test_cli_uses_the_config_design_and_limits(tmp_path):
    config = tmp_path / "plan.toml"
    config.write_text(
        "[design]\na1 = 0.5\nzk = -0.01\nphik = 0.2\n"
        "[limits]\nvelocity = [0.5, 0.9, 0.2, 1.2]\n"
        '[weld]\ntype = "circumferential"\n',
        encoding="utf-8",
    )
    out = tmp_path / "robot.urdf"
    assert main(["urdf", str(config), "-o", str(out), "--name", "custom"]) == 0
    robot = yourdfpy.URDF.load(str(out), load_meshes=False)
    assert robot.robot.name == "custom"
    by_name = {j.name: j for j in robot.robot.joints}
    np.testing.assert_array_equal(by_name["theta2"].origin[:3, 3], [0.5, 0, 0])
    assert [by_name[n].limit.velocity for n in JOINT_NAMES] == [0.5, 0.9, 0.2, 1.2]
    q = np.array([0.4, 3.0, 0.35, -0.2])
    robot.update_cfg(q)
    design = Design(a1=0.5, a4=0.10, xk=0.05, yk=0.0, zk=-0.01, phik=0.2)
    ref = _closed_form(design, q)
    np.testing.assert_allclose(robot.get_transform("transducer")[:3, 3], ref[:3], atol=1e-12)


@settings(max_examples=80, deadline=None, derandomize=True)
@given(
    q=st.lists(st.floats(-7.0, 7.0), min_size=4, max_size=4),
    offsets=st.lists(st.floats(-0.3, 0.3), min_size=4, max_size=4),
    phik=st.floats(-3.0, 3.0),
)
def test_link_points_follow_the_chain_geometry(q, offsets, phik):
    xk, yk, zk, a4 = offsets
    design = Design(a1=0.45, a4=abs(a4) + 0.01, xk=xk, yk=yk, zk=zk, phik=phik)
    qa = np.array(q)
    p = link_points(design, qa)
    seg = np.linalg.norm(np.diff(p, axis=0), axis=1)
    # the links have the design's lengths: a1, |d3|, |a4 + xk|, |zk|, |yk|
    expected = [design.a1, abs(qa[2]), abs(design.a4 + xk), abs(zk), abs(yk)]
    np.testing.assert_allclose(seg, expected, rtol=0, atol=1e-12)
    assert p[0].tolist() == [0.0, 0.0, 0.0] and abs(p[1, 2]) < 1e-15  # joint 2 in the base plane
    # the zk offset runs along the joint-2 axis Rz(theta1) y0, out of the arm plane
    y_axis = np.array([-np.sin(qa[0]), np.cos(qa[0]), 0.0])
    np.testing.assert_allclose(p[4] - p[3], zk * y_axis, atol=1e-12)
    forward = Manipulator(design, Manipulator.default().limits).forward(qa)
    np.testing.assert_allclose(p[-1], forward[:3], atol=1e-12)
