"""The 3D scene picture: pipes, weld, path by segment kind, singular varieties, the arm's
bodies at a few poses."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from pipescan.kinematics.bodies import link_segments
from pipescan.kinematics.chain import link_points
from pipescan.planning.arm_clearance import body_phrase, solid_phrase
from pipescan.plotting.bodies3d import (
    HOLDER_ALPHA,
    HOLDER_RGB,
    LINK_RGB,
    box_faces,
    draw_bodies,
    draw_clamp_ring,
    light_from_view,
)
from pipescan.plotting.canvas import new_figure
from pipescan.plotting.kinds import SCAN_KINDS, scan_mask
from pipescan.plotting.scene3d import (
    PIPE_COLOURS,
    PathExtent,
    draw_centreline,
    draw_manipulator,
    draw_path,
    draw_pipes,
    joint2_circle,
    label_3d,
    path_extent,
    path_samples,
    pipe_meshes,
    set_equal_3d,
    view_azimuth,
)

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure
    from mpl_toolkits.mplot3d.axes3d import Axes3D

    from pipescan.geometry.welds import Mesh
    from pipescan.planning.arm_clearance import ArmClearance
    from pipescan.planning.planner import Plan

__all__ = ["SCENE_POSES", "front_pose", "pose_indices", "scene_figure", "tightest_pose"]

#: How many poses of the manipulator the 3D scene draws.
SCENE_POSES = 4
#: Camera elevations of the overview and the close-up [deg].
_ELEV, _CLOSE_ELEV = 18.0, 20.0
#: Rings of facets along a capsule's cylinder in the close-up (whose box cuts the capsules).
_CLOSE_ALONG = 8
#: The path is drawn through points about this fraction of the scan's size apart (well under
#: a pixel: the close-up is about 700 pixels wide).
_PATH_STEP = 1.0 / 4000


def pose_indices(
    plan: Plan, n: int = SCENE_POSES, *, facing: float | None = None
) -> NDArray[np.intp]:
    """Sample indices of the poses the 3D scene draws: spread evenly over the scan in time.

    Parameters
    ----------
    plan : Plan
        The plan.
    n : int
        Number of poses.
    facing : float, optional
        Camera azimuth [deg]. If given, only scan samples whose transducer point lies within
        75 deg of it (on the side of the pipe facing the camera) are chosen from, when there
        are at least ``n`` of them.

    Returns
    -------
    ndarray of int, shape (n,)
        Indices into the trajectory's samples, within the scan segments (the whole trajectory
        if it has none).
    """
    traj = plan.trajectory
    idx = np.flatnonzero(scan_mask(traj))
    if idx.size == 0:
        idx = np.arange(len(traj.t))
    if facing is not None:
        x = np.asarray(traj.x)
        azimuth = np.arctan2(x[idx, 1], x[idx, 0]) - math.radians(facing)
        off = (azimuth + math.pi) % (2 * math.pi) - math.pi  # wrapped to [-pi, pi)
        front = idx[np.abs(off) <= math.radians(75.0)]
        if front.size >= n:
            idx = front
    picks = np.linspace(0, idx.size - 1, n).round().astype(int)
    return idx[picks]


def front_pose(plan: Plan, facing: float, *, aside: float = 25.0) -> int:
    """The scan sample the close-up draws the bodies at, on the side of the pipe facing the
    camera at azimuth ``facing`` [deg].

    Of the scan samples within 75 deg of ``facing`` (all of them if none), the one whose
    transducer point's azimuth about the pipe axis is nearest ``facing + aside`` (a little to
    one side, so that the arm does not hide the middle of a full turn), that target kept
    between the quartiles of the samples' azimuths (so that on a short arc the arm stands on
    the scan, not at its end).
    """
    traj = plan.trajectory
    idx = np.flatnonzero(scan_mask(traj))
    if idx.size == 0:
        idx = np.arange(len(traj.t))
    x = np.asarray(traj.x)
    off = np.arctan2(x[idx, 1], x[idx, 0]) - math.radians(facing)
    off = (off + math.pi) % (2 * math.pi) - math.pi  # wrapped to [-pi, pi)
    front = np.abs(off) <= math.radians(75.0)
    if front.any():
        idx, off = idx[front], off[front]
    lo, hi = np.quantile(off, [0.25, 0.75])
    target = min(max(math.radians(aside), float(lo)), float(hi))
    return int(idx[int(np.argmin(np.abs(off - target)))])


def tightest_pose(plan: Plan) -> tuple[int, str] | None:
    """The sample where a moving body of the arm comes nearest to the part (link 1, on the
    clamp ring, is left out), and a phrase saying so; None without the clearance's places.

    From ``report.clearance_at`` (the time of each body's smallest clearance) and
    ``report.clearance_m``; the sample is the one nearest that time.
    """
    at, clear = plan.report.clearance_at, plan.report.clearance_m
    if not at or not clear:
        return None
    moving = [b for b in ("link2", "link3", "holder") if b in at and clear.get(b) is not None]
    if not moving:
        return None
    body = min(moving, key=lambda b: float(clear[b]))  # type: ignore[arg-type]
    t = np.asarray(plan.trajectory.t)
    i = int(np.argmin(np.abs(t - float(at[body]["t_s"]))))
    name = body_phrase(body)
    solid = solid_phrase(str(at[body]["solid"]))
    return i, f"{name} {1e3 * float(clear[body]):.1f} mm off {solid}"  # type: ignore[arg-type]


def draw_singular_varieties(
    ax: Axes3D, plan: Plan, z_range: tuple[float, float], phi_range: tuple[float, float]
) -> None:
    """Type-1 cylinder (radius ``|zk|``) over ``z_range`` [m] and type-2 circles for the
    smallest, middle and largest orientation ``phi`` of ``phi_range`` [rad] (the scan's;
    paper eqs. 17 and 18)."""
    from pipescan.kinematics.singularity import type2_circle

    design = plan.manipulator.design
    r1 = abs(design.zk)
    z = np.linspace(z_range[0], z_range[1], 2)
    a = np.linspace(0.0, 2 * math.pi, 40)
    if r1 > 0:
        aa, zz = np.meshgrid(a, z)
        ax.plot_wireframe(
            r1 * np.cos(aa), r1 * np.sin(aa), zz, color="#e377c2", lw=0.7, alpha=0.6,
            rstride=1, cstride=4,
        )  # fmt: skip
    label = f"type-1 singular cylinder (r = {r1 * 1e3:.0f} mm)"
    ax.plot([], [], [], color="#e377c2", lw=1.2, label=label)
    ax.plot([0, 0], [0, 0], list(z), color="#e377c2", lw=0.8, ls=":")
    lo, hi = phi_range
    phis = [lo] if hi - lo < 1e-3 else [lo, 0.5 * (lo + hi), hi]
    for i, p in enumerate(phis):
        c = np.asarray(type2_circle(design, p, n=160))
        name = "type-2 singular circles (scan \u03c6 range)" if i == 0 else None
        ax.plot(c[:, 0], c[:, 1], c[:, 2], color="#8c564b", lw=1.1, ls="--", label=name)


def _frame_scene(
    ax: Axes3D,
    plan: Plan,
    meshes: Sequence[Mesh],
    extent: PathExtent,
    extra: NDArray[np.float64],
) -> None:
    """Equal-aspect limits around the pipes, the path, the clamp ring and ``extra`` points
    (k, 3), and the camera looking at the scan."""
    mesh_pts = np.concatenate(
        [np.stack([m[1].ravel(), m[2].ravel(), m[3].ravel()], -1) for m in meshes]
    )
    corners = np.stack([extent.lo, extent.hi])
    ring = joint2_circle(plan.manipulator.design)
    set_equal_3d(ax, np.concatenate([mesh_pts, corners, ring, np.asarray(extra).reshape(-1, 3)]))
    ax.view_init(elev=_ELEV, azim=view_azimuth(extent.scan_lo, extent.scan_hi))


def _body_legend(ax: Axes3D, arm: ArmClearance, poses: int) -> None:
    """Legend entries of the arm's bodies."""
    radii = ", ".join(f"{r * 1e3:.0f}" for r in arm.link_radius)
    ax.plot([], [], [], color=LINK_RGB, lw=6, solid_capstyle="butt",
            label=f"arm at {poses} poses: links (r = {radii} mm)")  # fmt: skip
    ax.plot([], [], [], "s", color=(*HOLDER_RGB, HOLDER_ALPHA), mec="#731408", ms=8,
            label="probe holder box")  # fmt: skip


def _refine(grid: NDArray[np.float64], factor: int) -> NDArray[np.float64]:
    """Bilinear upsampling of a 2-D grid by ``factor`` in both directions."""
    for axis in (0, 1):
        n = grid.shape[axis]
        pos = np.linspace(0.0, n - 1, factor * (n - 1) + 1)
        i0 = np.minimum(np.floor(pos).astype(int), n - 2)
        w = pos - i0
        a, b = np.take(grid, i0, axis=axis), np.take(grid, i0 + 1, axis=axis)
        w = w[:, None] if axis == 0 else w[None, :]
        grid = a * (1 - w) + b * w
    return grid


def _closeup_meshes(
    meshes: Sequence[Mesh], lo: NDArray[np.float64], hi: NDArray[np.float64], facets: int = 24
) -> list[Mesh]:
    """The part of each pipe mesh near the box ``lo..hi``, refined to about ``facets`` facets
    across the box (so that clipping to the axes does not leave holes)."""
    out: list[Mesh] = []
    span = float(np.max(hi - lo))
    for label, x, y, z in meshes:
        if min(x.shape) < 2:
            continue
        p = np.stack([x, y, z], axis=-1)
        step = max(
            float(np.max(np.linalg.norm(np.diff(p, axis=0), axis=-1))),
            float(np.max(np.linalg.norm(np.diff(p, axis=1), axis=-1))),
        )
        near = np.all((p >= lo - step) & (p <= hi + step), axis=-1)
        if not near.any():
            continue
        rows, cols = np.flatnonzero(near.any(axis=1)), np.flatnonzero(near.any(axis=0))
        r0, r1 = max(rows[0] - 1, 0), min(rows[-1] + 2, x.shape[0])
        c0, c1 = max(cols[0] - 1, 0), min(cols[-1] + 2, x.shape[1])
        if r1 - r0 < 2 or c1 - c0 < 2:
            continue
        factor = int(min(max(math.ceil(step / (span / facets)), 1), 12))
        gx, gy, gz = (_refine(g[r0:r1, c0:c1], factor) for g in (x, y, z))
        out.append((label, gx, gy, gz))
    return out


def _overview(
    ax: Axes3D,
    plan: Plan,
    meshes: Sequence[Mesh],
    extent: PathExtent,
    samples: NDArray[np.intp],
    poses: int,
) -> None:
    """The left panel: the whole scene with the arm at ``poses`` poses."""
    traj = plan.trajectory
    design = plan.manipulator.design
    q = np.asarray(traj.q)
    draw_pipes(ax, plan.weld, meshes=meshes)
    draw_centreline(ax, plan.weld)
    draw_path(ax, traj, lw=1.0, samples=samples)
    ring = joint2_circle(design)
    label = f"joint-2 circle (a1 = {design.a1:.2f} m)"
    ax.plot(*ring.T, color="#303030", lw=1.0, ls="--", label=label)
    azim = view_azimuth(extent.scan_lo, extent.scan_hi)
    idx = pose_indices(plan, poses, facing=azim)
    arm = plan.arm
    if arm is None:  # no bodies: the arm as thick lines
        for i in idx:
            draw_manipulator(ax, design, q[i], gid=f"manipulator-pose-{int(i)}")
        ax.plot([], [], [], color="#303030", lw=3.2, label=f"manipulator at {len(idx)} poses")
    else:
        light = light_from_view(_ELEV, azim)
        draw_clamp_ring(ax, arm, light)
        side = np.asarray(traj.side)
        for i in idx:
            draw_bodies(ax, arm, q[i], int(side[i]), light, gid=f"bodies-pose-{int(i)}")
            draw_manipulator(ax, design, q[i], gid=f"manipulator-pose-{int(i)}", lw=1.0, ms=4.0)
        _body_legend(ax, arm, len(idx))
    near = (float(extent.lo[2]) - 0.1, float(extent.hi[2]) + 0.1)
    draw_singular_varieties(ax, plan, near, extent.phi_range)
    _frame_scene(ax, plan, meshes, extent, link_points(design, q[idx]).reshape(-1, 3))
    label_3d(ax)
    ax.set_title("Pipes, weld, path and manipulator poses", fontsize=11)
    ax.legend(loc="upper center", fontsize=8, framealpha=0.9, ncol=3, bbox_to_anchor=(0.5, -0.02))


def _near_probe(arm: ArmClearance, q: NDArray[np.float64], side: int) -> NDArray[np.float64]:
    """Points (k, 3) [m] the close-up keeps in view: the holder box's corners and link 3's
    capsule's ends, widened by its radius, at ``q`` (4,) on side code ``side``."""
    centre, axes, half = arm.holder_box(q[None, :], side)
    corners = box_faces(centre[0], axes[0], half).reshape(-1, 3)
    link3 = link_segments(arm.design, q)[2]
    r = arm.link_radius[2]
    return np.concatenate([corners, link3 - r, link3 + r])


def _closeup(
    ax: Axes3D,
    plan: Plan,
    meshes: Sequence[Mesh],
    extent: PathExtent,
    samples: NDArray[np.intp],
) -> None:
    """The right panel: the scan path on the weld, pipes clipped to a box around the scan (and
    around the probe holder and link 3 at the pose whose bodies it draws)."""
    traj = plan.trajectory
    lo, hi = extent.scan_lo, extent.scan_hi
    azim = view_azimuth(lo, hi) - 10
    tight = None if plan.arm is None else tightest_pose(plan)
    pose = None if plan.arm is None else front_pose(plan, azim) if tight is None else tight[0]
    if tight is not None:  # face the pose where the arm comes nearest to the part
        x = np.asarray(traj.x)[tight[0]]
        azim = math.degrees(math.atan2(x[1], x[0])) + 20.0
    if plan.arm is not None and pose is not None:
        near = _near_probe(plan.arm, traj.q[pose], int(traj.side[pose]))
        lo, hi = np.minimum(lo, near.min(axis=0)), np.maximum(hi, near.max(axis=0))
    # a box around them, no axis squashed to less than 0.55 of the longest
    half = 0.5 * (hi - lo)
    half = np.maximum(half, 0.55 * max(float(half.max()), 0.01)) * 1.15
    box_lo, box_hi = 0.5 * (lo + hi) - half, 0.5 * (lo + hi) + half
    for i, (_, mx, my, mz) in enumerate(_closeup_meshes(meshes, box_lo, box_hi)):
        ax.plot_surface(
            mx, my, mz, color=PIPE_COLOURS[i % len(PIPE_COLOURS)], alpha=0.22, linewidth=0.2,
            edgecolor=(0.45, 0.5, 0.6, 0.05), rcount=mx.shape[0], ccount=mx.shape[1],
            shade=False, axlim_clip=True,
        )  # fmt: skip
    curve = plan.weld.centreline
    u0, u1 = curve.interval
    cl = np.asarray(curve.point(np.linspace(u0, u1, 2000)))
    inside = np.all((cl >= box_lo) & (cl <= box_hi), axis=1)
    cl = np.where(inside[:, None], cl, np.nan)
    ax.plot(cl[:, 0], cl[:, 1], cl[:, 2], color="#d62728", lw=2.2, label="weld centreline")
    draw_path(ax, traj, lw=1.4, kinds=SCAN_KINDS, samples=samples)
    title = "Scan path on the weld (close-up), by segment kind"
    if plan.arm is not None and pose is not None:  # the bodies at one pose, cut to the box
        i = pose
        side = int(np.asarray(traj.side)[i])
        light = light_from_view(_CLOSE_ELEV, azim)
        draw_bodies(ax, plan.arm, traj.q[i], side, light, along=_CLOSE_ALONG,
                    box=(box_lo, box_hi), gid=f"closeup-bodies-{i}")  # fmt: skip
        title = (f"Close-up: scan path by segment kind, the arm's bodies at "
                 f"t = {float(traj.t[i]) - float(traj.t[0]):.1f} s")  # fmt: skip
        if tight is not None:  # the nearest the arm comes to the part
            title = (f"Close-up at t = {float(traj.t[i]) - float(traj.t[0]):.1f} s, the arm "
                     f"nearest the part: {tight[1]}")  # fmt: skip
    set_equal_3d(ax, np.stack([box_lo, box_hi]), pad=0.0, zoom=0.9)
    ax.view_init(elev=_CLOSE_ELEV, azim=azim)
    label_3d(ax)
    ax.set_title(title, fontsize=11)
    ax.legend(loc="upper center", fontsize=8, framealpha=0.9, ncol=4, bbox_to_anchor=(0.5, -0.05))


def scene_figure(plan: Plan, *, poses: int = SCENE_POSES) -> Figure:
    """The 3D scene: pipes, weld, path by segment kind, singular varieties, arm at a few poses.

    Left: the whole scene with the manipulator at ``poses`` poses spread over the scan (each
    arm line has ``gid = "manipulator-pose-<sample index>"``). Right: a close-up of the scan
    path on the weld, coloured by segment kind.

    Parameters
    ----------
    plan : Plan
        The plan (uses ``manipulator``, ``weld`` and ``trajectory``).
    poses : int
        Number of manipulator poses drawn.

    Returns
    -------
    matplotlib.figure.Figure
        15 x 8 inches.
    """
    traj = plan.trajectory
    fig = new_figure(figsize=(15, 8))
    fig.suptitle(
        f"Scan plan: {plan.weld.weld_type} weld, {len(traj.kinds)} segments, "
        f"{traj.duration:.1f} s",
        fontsize=13,
    )
    meshes = pipe_meshes(plan.weld)
    extent = path_extent(traj)
    # both panels draw the path through the same samples, well under a pixel of the close-up
    samples = path_samples(traj, float(np.max(extent.scan_hi - extent.scan_lo)) * _PATH_STEP)
    left = fig.add_subplot(1, 2, 1, projection="3d", computed_zorder=False)
    right = fig.add_subplot(1, 2, 2, projection="3d", computed_zorder=False)
    for ax in (left, right):  # each panel sets its limits once, after drawing
        ax.set_autoscale_on(False)
    _overview(left, plan, meshes, extent, samples, poses)
    _closeup(right, plan, meshes, extent, samples)
    fig.subplots_adjust(left=0.0, right=0.98, bottom=0.15, top=0.92, wspace=0.02)
    return fig
