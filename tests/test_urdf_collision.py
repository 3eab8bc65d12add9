"""The URDF's collision geometry is the clearance check's bodies, placed by the URDF's chain."""

from __future__ import annotations

import io

import numpy as np
import pytest

from pipescan.io.config import config_from_text, example_config
from pipescan.io.urdf import urdf_from_design
from pipescan.kinematics.bodies import link_segments
from pipescan.planning.arm_clearance import ArmClearance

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
