"""The drawn bodies are the clearance check's bodies: capsules, holder box and clamp ring.

References come from the chain's frames (``tests/bodies_ref.py``), not from the functions that
place the bodies for the check (``link_segments``, ``ArmClearance.holder_box``).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from bodies_ref import (
    distance_to_segment,
    holder_corners_from_chain,
    same_points,
    segments_from_chain,
)
from conftest import small_config_text
from PIL import Image

from pipescan.io.config import config_from_text
from pipescan.planning.arm_clearance import ArmClearance
from pipescan.planning.planner import plan_scan
from pipescan.plotting.animation import write_animation
from pipescan.plotting.bodies3d import (
    AROUND,
    CAP,
    LINK_RGB,
    body_mesh,
    box_faces,
    capsule_quads,
    clip_to_box,
    ring_quads,
    update_bodies,
)
from pipescan.plotting.scene import scene_figure

Q = np.array([[0.0, 2.9, 0.3, 0.2], [1.1, 2.2, 0.5, -0.7], [-2.5, 3.6, 0.12, 1.3]])
LIGHT = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])


@pytest.fixture(scope="module")
def config():
    return config_from_text(small_config_text())


def _arm(config, mounts):
    return ArmClearance.build(config.manipulator.design, config.weld, config.part, config.probe,
                              config.bodies, mounts_deg=mounts)  # fmt: skip


def _check_capsules(quads, config, q, along=1, around=AROUND, cap=CAP):
    """The first three capsules of ``quads`` lie on the capsules of the chain's links."""
    design, bodies = config.manipulator.design, config.bodies
    r0 = config.weld.clamped_radius + bodies.clamp_ring[0] + bodies.link_radius[0]
    seg = segments_from_chain(design, q, r0)
    per = (2 * cap + along) * around
    for i, r in enumerate(bodies.link_radius):
        pts = quads[i * per : (i + 1) * per].reshape(-1, 3)
        np.testing.assert_allclose(distance_to_segment(pts, *seg[i]), r, rtol=0, atol=1e-12)
        # the capsule reaches r beyond each end, along the segment (its poles)
        axis = (seg[i, 1] - seg[i, 0]) / np.linalg.norm(seg[i, 1] - seg[i, 0])
        for end, sign in ((seg[i, 0], -1), (seg[i, 1], 1)):
            assert np.min(np.linalg.norm(pts - (end + sign * r * axis), axis=1)) < 1e-12
    return 3 * per


@pytest.mark.parametrize(("around", "cap", "along"), [(AROUND, CAP, 1), (AROUND, CAP, 5),
                                                    (8, 2, 1)])  # fmt: skip
@pytest.mark.parametrize("mount", [0.0, 90.0, 180.0, 270.0])
@pytest.mark.parametrize("q", Q)
def test_the_mesh_is_the_bodies(config, q, mount, around, cap, along):
    arm = _arm(config, {"below": mount})
    code = 1  # "below" in SIDE_CODES
    assert arm.mounts_deg[code] == mount
    mesh = body_mesh(arm, q, code, LIGHT, around=around, cap=cap, along=along)
    n = _check_capsules(mesh.quads, config, q, along, around, cap)
    assert mesh.quads.shape == (n + 6, 4, 3)
    size = config.bodies.holder_size(config.probe)
    want = holder_corners_from_chain(config.manipulator.design, q, size,
                                     config.probe.index_to_front, mount)  # fmt: skip
    corners = np.unique(mesh.quads[n:].reshape(-1, 3).round(12), axis=0)
    assert same_points(corners, want)
    # each face is a face of the box: its 4 corners share one of the box's 6 planes
    for face in mesh.quads[n:]:
        normal = np.cross(face[1] - face[0], face[3] - face[0])
        assert np.allclose((face - face[0]) @ normal, 0.0, atol=1e-15)
    assert mesh.faces.shape == (n + 6, 4) and mesh.edges.shape == (n + 6, 4)
    assert np.all((mesh.faces >= 0) & (mesh.faces <= 1))
    assert np.all(mesh.faces[:n, 3] == 1.0) and np.all(mesh.faces[n:, 3] < 1.0)  # box translucent


def test_a_zero_length_capsule_is_a_sphere():
    quads = capsule_quads(np.ones(3), np.ones(3), 0.2)
    np.testing.assert_allclose(np.linalg.norm(quads.reshape(-1, 3) - 1.0, axis=1), 0.2)


def test_capsules_and_boxes_batch_as_a_loop():
    rng = np.random.default_rng(3)
    a, b = rng.normal(size=(2, 4, 5, 3))
    batch = capsule_quads(a, b, 0.1)
    for idx in np.ndindex(4, 5):
        np.testing.assert_allclose(batch[idx], capsule_quads(a[idx], b[idx], 0.1), atol=1e-15)
    centre = rng.normal(size=(4, 3))
    axes = np.linalg.qr(rng.normal(size=(4, 3, 3)))[0].transpose(0, 2, 1)
    half = np.array([0.1, 0.2, 0.3])
    faces = box_faces(centre, axes, half)
    for k in range(4):
        np.testing.assert_allclose(faces[k], box_faces(centre[k], axes[k], half), atol=1e-15)
        # the corners are the centre plus or minus each half size along each axis
        local = (faces[k].reshape(-1, 3) - centre[k]) @ axes[k].T
        np.testing.assert_allclose(np.abs(local), np.broadcast_to(half, local.shape), atol=1e-14)


def test_the_ring_is_the_clamp_band(config):
    arm = _arm(config, {})
    inner = config.weld.clamped_radius
    outer = inner + config.bodies.clamp_ring[0]
    width = config.bodies.clamp_ring[1]
    quads = ring_quads(*arm.ring_radii, arm.ring_width, around=24)
    pts = quads.reshape(-1, 3)
    radius = np.hypot(pts[:, 0], pts[:, 1])
    # every vertex is on the band's outer face or on a side face (Z = +-width/2, between radii)
    on_outer = np.isclose(radius, outer, atol=1e-12) & (np.abs(pts[:, 2]) <= width / 2 + 1e-12)
    on_side = np.isclose(np.abs(pts[:, 2]), width / 2, atol=1e-12) & (
        radius >= inner - 1e-12) & (radius <= outer + 1e-12)  # fmt: skip
    assert np.all(on_outer | on_side)
    assert np.isclose(radius.min(), inner) and np.isclose(radius.max(), outer)
    assert np.isclose(pts[:, 2].min(), -width / 2) and np.isclose(pts[:, 2].max(), width / 2)
    # and the ring solid of the check has the same outside: distance 0 on the outer face
    np.testing.assert_allclose(arm.ring.distance(pts[on_outer]), 0.0, atol=1e-12)


@pytest.fixture(scope="module")
def plan(config):
    return plan_scan(config)


def test_the_scene_draws_the_bodies_at_each_pose(plan, config):
    import matplotlib.pyplot as plt

    fig = scene_figure(plan)
    traj = plan.trajectory
    colls = [c for ax in fig.axes for c in ax.collections
             if (c.get_gid() or "").startswith("bodies-pose-")]  # fmt: skip
    assert len(colls) == 4  # the four poses of the overview
    size = config.bodies.holder_size(config.probe)
    mounts = {s.side: s.mount_deg for s in plan.coverage.sides}
    for coll in colls:
        i = int(coll.get_gid().rsplit("-", 1)[1])
        q, code = traj.q[i], int(traj.side[i])
        faces = np.asarray(coll._faces)  # the collection's 3D facets (matplotlib's own store)
        n = _check_capsules(faces, config, q)
        want = holder_corners_from_chain(config.manipulator.design, q, size,
                                         config.probe.index_to_front,
                                         mounts[("above", "below")[code]])  # fmt: skip
        assert same_points(np.unique(faces[n:].reshape(-1, 3).round(12), axis=0), want)
    rings = [c for c in fig.axes[0].collections if c.get_label().startswith("clamp ring")]
    assert len(rings) == 1
    # the close-up: one pose, cut to the panel's box; every vertex on a facet of a capsule
    # (between the facets' chords and the radius) or on the holder box, and inside the box
    ax = fig.axes[1]
    (close,) = [c for c in ax.collections if (c.get_gid() or "").startswith("closeup-bodies-")]
    i = int(close.get_gid().rsplit("-", 1)[1])
    # at the sample where a moving body comes nearest to the part, as the report says
    at, clear = plan.report.clearance_at, plan.report.clearance_m
    body = min(("link2", "link3", "holder"), key=lambda b: clear[b])
    assert abs(traj.t[i] - at[body]["t_s"]) < 1e-9
    assert f"{1e3 * clear[body]:.1f} mm" in ax.get_title()
    pts = np.asarray(close._faces)[~np.asarray(close._invalid_vertices, bool)].reshape(-1, 3)
    lo = np.array([ax.get_xlim()[0], ax.get_ylim()[0], ax.get_zlim()[0]])
    hi = np.array([ax.get_xlim()[1], ax.get_ylim()[1], ax.get_zlim()[1]])
    assert len(pts) > 100 and np.all((pts >= lo - 1e-12) & (pts <= hi + 1e-12))
    bodies = config.bodies
    r0 = config.weld.clamped_radius + bodies.clamp_ring[0] + bodies.link_radius[0]
    seg = segments_from_chain(config.manipulator.design, traj.q[i], r0)
    chord = np.cos(np.pi / AROUND)
    on_capsule = np.zeros(len(pts), bool)
    for k, r in enumerate(bodies.link_radius):
        d = distance_to_segment(pts, *seg[k])
        on_capsule |= (d >= r * chord * np.cos(np.pi / (2 * CAP)) - 1e-12) & (d <= r + 1e-12)
    corners = holder_corners_from_chain(config.manipulator.design, traj.q[i], size,
                                        config.probe.index_to_front,
                                        mounts[("above", "below")[int(traj.side[i])]])  # fmt: skip
    origin, edges = corners[0], corners[[4, 2, 1]] - corners[0]  # along x_e, beam, across
    local = np.linalg.solve(edges.T, (pts - origin).T).T  # in [0, 1]^3 inside the box
    in_box = np.all((local >= -1e-9) & (local <= 1 + 1e-9), axis=1)
    on_face = in_box & np.any((np.abs(local) < 1e-9) | (np.abs(local - 1) < 1e-9), axis=1)
    assert np.all(on_capsule | on_face)
    plt.close(fig)


def test_clipping_to_a_box():
    # a unit square in the plane z = 0.5, half of it inside the box x <= 0.5
    square = np.array([[[0, 0, 0.5], [1, 0, 0.5], [1, 1, 0.5], [0, 1, 0.5]]], dtype=float)
    polys, kept = clip_to_box(square, [-1, -1, -1], [0.5, 2, 2])
    assert kept.tolist() == [0] and len(polys) == 1
    assert same_points(polys[0], [[0, 0, 0.5], [0.5, 0, 0.5], [0.5, 1, 0.5], [0, 1, 0.5]])
    # wholly inside: unchanged; wholly outside: dropped
    polys, kept = clip_to_box(np.concatenate([square, square + 5]), [-1, -1, -1], [2, 2, 2])
    assert kept.tolist() == [0]
    np.testing.assert_array_equal(polys[0], square[0])
    # a corner cut off: a pentagon, every vertex inside and on the square's plane
    polys, _ = clip_to_box(square, [0.25, -1, -1], [2, 0.75, 2])
    assert len(polys[0]) == 4 and np.allclose(polys[0][:, 2], 0.5)
    polys, _ = clip_to_box(np.array([[[0, 0, 0], [1, 0, 0], [0, 1, 0]]], float), [-1, -1, -1],
                           [0.6, 0.6, 1])  # fmt: skip
    assert len(polys[0]) == 5
    assert np.all(polys[0][:, :2] <= 0.6 + 1e-15) and np.all(polys[0].sum(axis=1) <= 1 + 1e-15)


def test_update_moves_the_bodies(plan):
    from pipescan.plotting.bodies3d import draw_bodies
    from pipescan.plotting.canvas import new_figure

    fig = new_figure(figsize=(4, 3))
    ax = fig.add_subplot(projection="3d")
    coll = draw_bodies(ax, plan.arm, Q[0], 0, LIGHT)
    update_bodies(coll, plan.arm, Q[2], 1, LIGHT)
    np.testing.assert_array_equal(coll._faces, body_mesh(plan.arm, Q[2], 1, LIGHT).quads)


def _link_pixels(path) -> list[int]:
    """Per frame, the pixels of the links' shaded colour (their hue, a dark or light blue)."""
    rgb = np.asarray(LINK_RGB)
    out = []
    with Image.open(path) as im:
        for k in range(im.n_frames):
            im.seek(k)
            px = np.asarray(im.convert("RGB"), dtype=float) / 255.0
            level = px.sum(axis=-1) / rgb.sum()
            close = np.linalg.norm(px - level[..., None] * rgb, axis=-1) < 0.04
            out.append(int((close & (level > 0.3)).sum()))
    return out


def test_the_animation_draws_the_bodies(plan, tmp_path):
    with_bodies = _link_pixels(write_animation(plan, tmp_path / "a.gif", fps=4, seconds=1.0))
    bare = dataclasses.replace(plan, arm=None)
    without = _link_pixels(write_animation(bare, tmp_path / "b.gif", fps=4, seconds=1.0))
    assert len(with_bodies) == len(without) >= 2
    assert all(a > b + 150 for a, b in zip(with_bodies, without, strict=True))
