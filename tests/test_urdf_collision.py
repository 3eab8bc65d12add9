"""The URDF's collision geometry is the clearance check's bodies, placed by the URDF's chain."""

from __future__ import annotations

import io
import re

import numpy as np
import pytest
from bodies_ref import holder_corners_from_chain, same_points
from conftest import small_config_text

from pipescan.cli import main
from pipescan.geometry.welds import Side
from pipescan.io.config import config_from_text, example_config
from pipescan.io.urdf import urdf_from_design
from pipescan.kinematics.bodies import link_segments
from pipescan.planning.arm_clearance import ArmClearance
from pipescan.planning.planner import stream_plan
from pipescan.planning.samples import SIDE_CODES

yourdfpy = pytest.importorskip("yourdfpy")

Q = np.array([[0.0, 2.9, 0.3, 0.2], [1.1, 2.2, 0.5, -0.7], [-2.5, 3.6, 0.12, 1.3]])


def _model(mount_deg=0.0):
    config = config_from_text(example_config("circumferential"))
    arm = ArmClearance.build(config.manipulator.design, config.weld, config.part, config.probe,
                             config.bodies, mounts_deg={"above": mount_deg})  # fmt: skip
    text = urdf_from_design(config.manipulator.design, config.manipulator.limits, bodies=arm)
    robot = yourdfpy.URDF.load(io.BytesIO(text.encode()), build_scene_graph=True, load_meshes=False,
                               build_collision_scene_graph=False)  # fmt: skip
    return config, arm, robot


def _shapes(robot, q, link):
    robot.update_cfg(dict(zip(("theta1", "theta2", "d3", "theta4"), q, strict=True)))
    frame = robot.get_transform(frame_to=link)
    out = []
    for c in robot.link_map[link].collisions:
        pose = frame @ (np.eye(4) if c.origin is None else c.origin)
        out.append((c.geometry, pose))
    return out


def _capsule(shapes):
    """(radius, end a, end b, cylinder axis ends) of a cylinder with two end spheres."""
    spheres = [(g.sphere.radius, p[:3, 3]) for g, p in shapes if g.sphere is not None]
    cyls = [(g.cylinder, p) for g, p in shapes if g.cylinder is not None]
    assert len(spheres) == 2 and len(cyls) == 1
    cyl, pose = cyls[0]
    ends = [pose[:3, 3] + s * 0.5 * cyl.length * pose[:3, 2] for s in (-1, 1)]
    assert cyl.radius == pytest.approx(spheres[0][0]) == pytest.approx(spheres[1][0])
    return cyl.radius, spheres[0][1], spheres[1][1], ends


def _same_set(a, b):
    ok = np.allclose(a[0], b[0], atol=1e-9) and np.allclose(a[1], b[1], atol=1e-9)
    return ok or (np.allclose(a[0], b[1], atol=1e-9) and np.allclose(a[1], b[0], atol=1e-9))


@pytest.mark.parametrize("q", Q)
def test_links_1_and_3_are_the_capsules(q):
    config, arm, robot = _model()
    seg = link_segments(config.manipulator.design, q, r0=arm.link1_start)
    for urdf_link, i in (("link1", 0), ("link4", 2)):
        radius, a, b, ends = _capsule(_shapes(robot, q, urdf_link))
        assert radius == pytest.approx(arm.link_radius[i])
        assert _same_set((a, b), (seg[i, 0], seg[i, 1]))
        assert _same_set(ends, (seg[i, 0], seg[i, 1]))


@pytest.mark.parametrize("q", Q)
def test_the_slide_is_covered_over_the_stroke(q):
    config, arm, robot = _model()
    seg = link_segments(config.manipulator.design, q, r0=arm.link1_start)
    radius, a, b, _ = _capsule(_shapes(robot, q, "link3"))
    assert radius == pytest.approx(arm.link_radius[1])
    j2, j4 = seg[1, 0], seg[1, 1]
    # the capsule's axis is the slide's line; it ends at J4 and reaches the longest stroke back
    near, far = (a, b) if np.linalg.norm(a - j4) < np.linalg.norm(b - j4) else (b, a)
    assert np.allclose(near, j4, atol=1e-9)
    stroke = config.manipulator.limits.position_max[2]
    assert np.linalg.norm(far - j4) == pytest.approx(stroke)
    direction = (j2 - j4) / np.linalg.norm(j2 - j4)
    assert np.allclose(far, j4 + stroke * direction, atol=1e-9)


@pytest.mark.parametrize("mount", [0.0, 90.0, 180.0])
@pytest.mark.parametrize("q", Q)
def test_the_holder_is_the_box(q, mount):
    config, arm, robot = _model(mount)
    centre, axes, half = arm._box(q[None, :], 0.0, np.zeros(1, np.int64))
    shapes = _shapes(robot, q, "transducer")
    boxes = [(g.box, p) for g, p in shapes if g.box is not None]
    assert len(boxes) == 1
    box, pose = boxes[0]
    assert np.allclose(pose[:3, 3], centre[0], atol=1e-9)
    assert np.linalg.det(pose[:3, :3]) == pytest.approx(1.0)
    # each box edge (URDF local axis, half size) matches one of the check's axes and half sizes
    mine = sorted(zip(np.asarray(box.size) / 2, pose[:3, :3].T, strict=True), key=lambda t: t[0])
    theirs = sorted(zip(half, axes[0], strict=True), key=lambda t: t[0])
    for (h1, u1), (h2, u2) in zip(mine, theirs, strict=True):
        assert h1 == pytest.approx(h2)
        assert abs(float(np.dot(u1, u2))) == pytest.approx(1.0)


def test_the_clamp_ring_is_the_ring_solid():
    config, arm, robot = _model()
    shapes = _shapes(robot, Q[1], "base_link")
    assert len(shapes) == 1 and shapes[0][0].cylinder is not None
    cyl, pose = shapes[0][0].cylinder, shapes[0][1]
    # the config's ring: outside the clamped pipe by its thickness, its width centred on Z = 0
    thickness, width = config.bodies.clamp_ring
    assert cyl.radius == pytest.approx(config.weld.clamped_radius + thickness)
    assert cyl.length == pytest.approx(width)
    np.testing.assert_allclose(pose[:3, 2], [0, 0, 1], atol=1e-12)  # about the pipe axis z0
    # the URDF cylinder's surface is the surface of the solid the clearance check measures
    t = np.linspace(0.0, 2 * np.pi, 37)
    r, h = cyl.radius, cyl.length / 2

    def on(pose, radius, z):
        local = np.stack([radius * np.cos(t), radius * np.sin(t), np.full_like(t, z),
                          np.ones_like(t)], axis=-1)  # fmt: skip
        return (local @ pose.T)[:, :3]

    for d in (0.0, 1e-3, -1e-3):  # on the surface, 1 mm outside, 1 mm inside
        side = on(pose, r + d, 0.3 * h)
        faces = np.concatenate([on(pose, 0.5 * r, h + d), on(pose, 0.5 * r, -h - d)])
        np.testing.assert_allclose(arm.ring.distance(side), d, atol=1e-9)
        np.testing.assert_allclose(arm.ring.distance(faces), d, atol=1e-9)


def _box_corners(robot, q):
    """The 8 corners (8, 3) of the transducer link's collision box at ``q``."""
    boxes = [(g.box, p) for g, p in _shapes(robot, q, "transducer") if g.box is not None]
    assert len(boxes) == 1
    box, pose = boxes[0]
    half = np.asarray(box.size) / 2
    signs = np.array(np.meshgrid([-1, 1], [-1, 1], [-1, 1])).reshape(3, -1).T
    return pose[:3, 3] + (signs * half) @ pose[:3, :3].T


def _write_config(tmp_path, extra=""):
    path = tmp_path / "girth.toml"
    path.write_text(small_config_text() + extra, encoding="utf-8")
    return path


@pytest.mark.parametrize(("option", "side", "mount"), [
    ([], "above", 0.0),  # the config's first side
    (["--side", "above"], "above", 0.0),
    (["--side", "below"], "below", 180.0),
])  # fmt: skip
def test_the_cli_writes_the_bodies_of_the_side_asked_for(tmp_path, capsys, option, side, mount):
    # skew_deg = "auto": on a girth weld the probe looks down on the side above the weld (mount
    # 0) and up on the side below it (mount 180), docs/coverage.md
    path = _write_config(tmp_path)
    config = config_from_text(path.read_text(encoding="utf-8"))
    assert config.probe.skew_deg == "auto"
    out = tmp_path / "robot.urdf"
    assert main(["urdf", str(path), "-o", str(out), *option]) == 0
    robot = yourdfpy.URDF.load(str(out), load_meshes=False)
    design = config.manipulator.design
    size = config.bodies.holder_size(config.probe)
    for q in Q:
        want = holder_corners_from_chain(design, q, size, config.probe.index_to_front, mount)
        assert same_points(_box_corners(robot, q), want)
        other = holder_corners_from_chain(design, q, size, config.probe.index_to_front,
                                          180.0 - mount)  # fmt: skip
        assert not same_points(_box_corners(robot, q), other)  # the side matters
    # the ring and the capsules come with it
    ring = [c for c in robot.link_map["base_link"].collisions if c.geometry.cylinder is not None]
    assert len(ring) == 1
    for link in ("link1", "link3", "link4"):
        assert len(robot.link_map[link].collisions) == 3


def test_the_cli_mount_is_the_plans(tmp_path):
    path = _write_config(tmp_path)
    config = config_from_text(path.read_text(encoding="utf-8"))
    plan = stream_plan(config)
    planned = {s.side: s.mount_deg for s in plan.coverage.sides}
    assert plan.arm is not None
    for word in ("above", "below"):
        code = SIDE_CODES.index(Side(word))
        assert plan.arm.mounts_deg[code] == planned[word]
        out = tmp_path / f"{word}.urdf"
        assert main(["urdf", str(path), "-o", str(out), "--side", word]) == 0
        robot = yourdfpy.URDF.load(str(out), load_meshes=False)
        for q in Q:
            centre, axes, half = plan.arm.holder_box(q[None, :], code)
            signs = np.array(np.meshgrid([-1, 1], [-1, 1], [-1, 1])).reshape(3, -1).T
            corners = centre[0] + (signs * half) @ axes[0]
            assert same_points(_box_corners(robot, q), corners)


@pytest.mark.parametrize(("extra", "value", "rule"), [
    ("", "cw", "must be a side the config scans (above, below)"),
    ("", "", "must be a side the config scans (above, below)"),
    ("SIDES", "below", "must be a side the config scans (above)"),
])  # fmt: skip
def test_a_bad_side_is_bad_input(tmp_path, capsys, extra, value, rule):
    path = _write_config(tmp_path)
    if extra == "SIDES":  # a side of the weld that the config does not scan
        text = re.sub(r"(?m)^sides = .*$", 'sides = ["above"]', path.read_text(encoding="utf-8"))
        path.write_text(text, encoding="utf-8")
    out = tmp_path / "robot.urdf"
    assert main(["urdf", str(path), "-o", str(out), "--side", value]) == 2
    err = capsys.readouterr().err
    assert err == f"pipescan: error: --side {value!r}: {rule}\n"
    assert not out.exists()


def test_a_fixed_mount_is_the_configs_on_every_side(tmp_path):
    path = _write_config(tmp_path)
    text = re.sub(r"(?m)^skew_deg = .*$", "skew_deg = 90", path.read_text(encoding="utf-8"))
    path.write_text(text, encoding="utf-8")
    config = config_from_text(text)
    size = config.bodies.holder_size(config.probe)
    for word in ("above", "below"):
        out = tmp_path / f"{word}.urdf"
        assert main(["urdf", str(path), "-o", str(out), "--side", word]) == 0
        robot = yourdfpy.URDF.load(str(out), load_meshes=False)
        for q in Q:
            want = holder_corners_from_chain(config.manipulator.design, q, size,
                                             config.probe.index_to_front, 90.0)  # fmt: skip
            assert same_points(_box_corners(robot, q), want)
