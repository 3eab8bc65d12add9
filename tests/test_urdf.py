"""The URDF model: loaded by an independent library, its kinematics must reproduce ours."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
import yourdfpy

from pipescan.cli import main
from pipescan.errors import InputError
from pipescan.io.urdf import JOINT_NAMES, urdf_from_design, write_urdf
from pipescan.kinematics import Design, JointLimits, Manipulator


def _closed_form(design, q: np.ndarray) -> np.ndarray:
    """The direct geometric model (``docs/kinematics.md``), written out independently."""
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
    # the default manipulator's joints, limits and visuals, and the bodies' collision geometry
    root = ET.fromstring(out.read_text(encoding="utf-8"))
    collisions = sum(len(link.findall("collision")) for link in root.iter("link"))
    assert collisions == 1 + 3 * 3 + 1  # the ring, three capsules, the holder box
    for link in root.iter("link"):
        for col in link.findall("collision"):
            link.remove(col)
    plain = ET.fromstring(urdf_from_design(m.design, m.limits))
    assert ET.canonicalize(ET.tostring(root), strip_text=True) == ET.canonicalize(
        ET.tostring(plain), strip_text=True)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["robot.urdf"]  # no temp files left
    assert main(["urdf", "-o", "-"]) == 0
    assert capsys.readouterr().out.startswith("<?xml")
    assert main(["urdf", "-o", str(tmp_path / "missing" / "r.urdf")]) == 2
    assert "directory" in (err := capsys.readouterr().err) and "does not exist" in err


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
