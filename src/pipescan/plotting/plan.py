"""The pictures of a scan plan: 3D scene, joint motion, singularity margins, sweep spacing.

matplotlib is imported inside the functions (figures on their own Agg canvas, outside pyplot), so
importing this module costs nothing. Every file is written atomically.

The manipulator is drawn from :func:`pipescan.io.urdf.link_points`, the chain that the URDF
export uses and whose end is the forward model's transducer point, so the drawn arm reaches
the path point of its pose.
"""

from __future__ import annotations

import io
import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from pipescan.errors import InputError
from pipescan.io.export import atomic_writer
from pipescan.io.urdf import link_points
from pipescan.planning.segments import SegmentKind

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from mpl_toolkits.mplot3d.axes3d import Axes3D

    from pipescan.planning.planner import Plan

__all__ = [
    "KIND_COLOURS",
    "SCENE_POSES",
    "joints_figure",
    "margins_figure",
    "pose_indices",
    "save_figure",
    "scene_figure",
    "spacing_figure",
    "write_plan_figures",
]

#: Colour of each segment kind in every picture.
KIND_COLOURS: dict[SegmentKind, str] = {
    SegmentKind.APPROACH: "#7f7f7f",
    SegmentKind.SWEEP: "#1f77b4",
    SegmentKind.INDEX: "#ff7f0e",
    SegmentKind.PATH: "#2ca02c",
    SegmentKind.RETRACT: "#9467bd",
}
#: How many poses of the manipulator the 3D scene draws.
SCENE_POSES = 4

_SCAN_KINDS = (SegmentKind.SWEEP, SegmentKind.INDEX, SegmentKind.PATH)
_JOINT_LABELS = (r"$\theta_1$", r"$\theta_2$", r"$d_3$", r"$\theta_4$")
_PIPE_COLOURS = ("#b0b8c8", "#c8bca8", "#b8c8b0", "#c8b0b8")
_DPI = 110


def new_figure(**kwargs: Any) -> Figure:
    """A matplotlib figure on its own Agg canvas, outside pyplot.

    The caller's backend and pyplot state are left alone (no ``matplotlib.use``, no figure
    registered with pyplot), so the pictures can be made from a notebook or a GUI session.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(**kwargs)
    FigureCanvasAgg(fig)
    return fig


def save_figure(fig: Figure, path: str | os.PathLike[str]) -> Path:
    """Save ``fig`` as PNG to ``path`` atomically and close it; returns the path."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=_DPI)
    target = Path(path)
    with atomic_writer(target, "wb") as fh:
        fh.write(buf.getvalue())
    return target


# ---------------------------------------------------------------------------------------------
# helpers shared with the animation


def sample_kinds(traj: Any) -> list[SegmentKind]:
    """The segment kind of each sample of a trajectory."""
    kinds = tuple(traj.kinds)
    return [kinds[int(i)] for i in np.asarray(traj.segment)]


def _scan_mask(traj: Any) -> NDArray[np.bool_]:
    kinds = tuple(traj.kinds)
    scan_segments = np.array([k in _SCAN_KINDS for k in kinds])
    return scan_segments[np.asarray(traj.segment, dtype=int)]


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
    idx = np.flatnonzero(_scan_mask(traj))
    if idx.size == 0:
        idx = np.arange(len(traj.t))
    if facing is not None:
        x = np.asarray(traj.x)[idx]
        off = np.angle(np.exp(1j * (np.arctan2(x[:, 1], x[:, 0]) - math.radians(facing))))
        front = idx[np.abs(off) <= math.radians(75.0)]
        if front.size >= n:
            idx = front
    picks = np.linspace(0, idx.size - 1, n).round().astype(int)
    return idx[picks]


_DEFAULT_EXTENT = 0.15
_TOP = 0.05  # the clamped pipe is drawn up to this height [m], just above the base plane


def _meshes(weld: Any) -> list[tuple[str, Any, Any, Any]]:
    """The weld's pipe meshes, and the clamped pipe continued up to the base plane.

    The clamped pipe (axis ``z0``) is the mesh with the highest point; if it stops below
    ``Z = 0.05`` m, a plain cylinder of its radius continues it, so the clamp ring of the
    manipulator sits on a pipe.
    """
    out = [
        (str(lbl), np.asarray(x), np.asarray(y), np.asarray(z))
        for lbl, x, y, z in weld.meshes(extent=_DEFAULT_EXTENT)
    ]
    label, x, y, z = max(out, key=lambda m: float(np.max(m[3])))
    top = float(np.max(z))
    if top < _TOP:
        radius = float(np.median(np.hypot(x, y)[z >= top - 1e-9]))
        a, zz = np.meshgrid(
            np.linspace(0.0, 2 * math.pi, 73), np.linspace(top, _TOP, 9), indexing="ij"
        )
        out.append((f"{label} (continued)", radius * np.cos(a), radius * np.sin(a), zz))
    return out


def draw_pipes(
    ax: Axes3D,
    weld: Any,
    *,
    alpha: float = 0.16,
    counts: tuple[int, int] = (48, 16),
    clip: bool = False,
) -> list[Any]:
    """Pipes as light, semi-transparent surfaces with a faint wire grid; returns the artists.

    ``counts`` caps the facets drawn per mesh (around, along); ``clip`` hides what lies outside
    the axes' limits (for close-ups).
    """
    artists = []
    for i, (label, x, y, z) in enumerate(_meshes(weld)):
        artists.append(
            ax.plot_surface(
                x,
                y,
                z,
                color=_PIPE_COLOURS[i % len(_PIPE_COLOURS)],
                alpha=alpha,
                linewidth=0.2,
                edgecolor=(0.45, 0.5, 0.6, 0.12),
                rcount=counts[0],
                ccount=counts[1],
                shade=False,
                axlim_clip=clip,
                label=None if label.endswith("(continued)") else label,
            )
        )
    return artists


def draw_centreline(ax: Axes3D, weld: Any, *, n: int = 400, clip: bool = False) -> Any:
    """The weld centreline over its parameter interval (``clip``: hidden outside the limits)."""
    curve = weld.centreline
    u0, u1 = curve.interval
    pts = np.asarray(curve.point(np.linspace(u0, u1, n)))
    (line,) = ax.plot(*pts.T, color="#d62728", lw=2.2, label="weld centreline", axlim_clip=clip)
    return line


def draw_path(
    ax: Axes3D,
    traj: Any,
    *,
    lw: float = 1.3,
    kinds: Sequence[SegmentKind] | None = None,
    alpha: float = 1.0,
    clip: bool = False,
) -> None:
    """The transducer path, one line per segment coloured by its kind; one legend entry per kind."""
    x = np.asarray(traj.x)
    seg = np.asarray(traj.segment, dtype=int)
    seg_kinds = tuple(traj.kinds)
    bounds = np.flatnonzero(np.diff(seg)) + 1
    starts = np.concatenate([[0], bounds])
    ends = np.concatenate([bounds, [len(seg)]])
    labelled: set[SegmentKind] = set()
    for a, b in zip(starts, ends, strict=True):
        kind = seg_kinds[seg[a]]
        if kinds is not None and kind not in kinds:
            continue
        stop = min(b + 1, len(seg))  # join each segment to the next one's first sample
        label = kind.value if kind not in labelled else None
        labelled.add(kind)
        ax.plot(
            x[a:stop, 0], x[a:stop, 1], x[a:stop, 2], color=KIND_COLOURS[kind], lw=lw, label=label
        )


def draw_manipulator(
    ax: Axes3D, design: Any, q: NDArray[np.float64], *, gid: str | None = None, alpha: float = 1.0
) -> list[Any]:
    """The arm at configuration ``q`` as thick lines and joint markers (from :func:`link_points`).

    The first point (the base origin on the pipe axis) is not drawn: the arm starts at joint 2,
    on the clamp ring of radius ``a1``. The line's last vertex is the transducer point.
    """
    pts = link_points(design, q)[1:]
    (arm,) = ax.plot(
        pts[:, 0],
        pts[:, 1],
        pts[:, 2],
        color="#303030",
        lw=3.2,
        alpha=alpha,
        solid_capstyle="round",
        gid=gid,
    )
    joints = ax.scatter(
        pts[:2, 0],
        pts[:2, 1],
        pts[:2, 2],
        s=28,
        color="#ff9f1c",
        edgecolor="k",
        linewidths=0.6,
        alpha=alpha,
        depthshade=False,
        zorder=5,
    )
    tip = ax.scatter(
        pts[-1:, 0],
        pts[-1:, 1],
        pts[-1:, 2],
        s=36,
        marker="v",
        color="#e41a1c",
        edgecolor="k",
        linewidths=0.6,
        alpha=alpha,
        depthshade=False,
        zorder=6,
    )
    return [arm, joints, tip]


def clamp_ring(design: Any, n: int = 120) -> NDArray[np.float64]:
    """Points (n, 3) of the circle joint 2 runs on (radius ``a1`` about the pipe axis, Z = 0)."""
    a = np.linspace(0.0, 2 * math.pi, n)
    return np.stack([design.a1 * np.cos(a), design.a1 * np.sin(a), np.zeros(n)], axis=-1)


def draw_singular_varieties(ax: Axes3D, plan: Plan, z_range: tuple[float, float]) -> None:
    """Type-1 cylinder (radius ``|zk|``) over the scene's Z range and type-2 circles for the
    orientations the scan uses (paper eqs. 17 and 18)."""
    from pipescan.kinematics.singularity import type2_circle

    design = plan.manipulator.design
    traj = plan.trajectory
    r1 = abs(design.zk)
    z = np.linspace(z_range[0], z_range[1], 2)
    a = np.linspace(0.0, 2 * math.pi, 40)
    if r1 > 0:
        aa, zz = np.meshgrid(a, z)
        ax.plot_wireframe(
            r1 * np.cos(aa),
            r1 * np.sin(aa),
            zz,
            color="#e377c2",
            lw=0.7,
            alpha=0.6,
            rstride=1,
            cstride=4,
        )
    ax.plot(
        [],
        [],
        [],
        color="#e377c2",
        lw=1.2,
        label=f"type-1 singular cylinder (r = {r1 * 1e3:.0f} mm)",
    )
    ax.plot([0, 0], [0, 0], list(z), color="#e377c2", lw=0.8, ls=":")
    phi = np.asarray(traj.x)[_scan_mask(traj), 3]
    if phi.size == 0:
        phi = np.asarray(traj.x)[:, 3]
    lo, hi = float(np.min(phi)), float(np.max(phi))
    phis = [lo] if hi - lo < 1e-3 else [lo, 0.5 * (lo + hi), hi]
    for i, p in enumerate(phis):
        c = np.asarray(type2_circle(design, p, n=160))
        ax.plot(
            c[:, 0],
            c[:, 1],
            c[:, 2],
            color="#8c564b",
            lw=1.1,
            ls="--",
            label="type-2 singular circles (scan $\\varphi$ range)" if i == 0 else None,
        )


def _set_equal_3d(
    ax: Axes3D, points: NDArray[np.float64], pad: float = 0.04, zoom: float = 1.0
) -> None:
    """Limits around ``points`` (k, 3) with one scale on all three axes (equal aspect)."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    span = np.maximum(hi - lo, 1e-6)
    lo, hi = lo - pad * span.max(), hi + pad * span.max()
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect((float(hi[0] - lo[0]), float(hi[1] - lo[1]), float(hi[2] - lo[2])), zoom=zoom)


def _label_3d(ax: Axes3D) -> None:
    ax.set_xlabel("X [m]", labelpad=6)
    ax.set_ylabel("Y [m]", labelpad=6)
    ax.set_zlabel("Z [m]", labelpad=6)
    ax.tick_params(labelsize=7, pad=4)
    from matplotlib.ticker import MaxNLocator

    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(6))


def scan_region(traj: Any) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Lower and upper corners (3,) of the box around the scan segments' points [m]."""
    x = np.asarray(traj.x)
    mask = _scan_mask(traj)
    region = x[mask, :3] if mask.any() else x[:, :3]
    return region.min(axis=0), region.max(axis=0)


def view_azimuth(lo: NDArray[np.float64], hi: NDArray[np.float64]) -> float:
    """Camera azimuth [deg] looking at the box ``lo..hi`` from outside the pipe, a little aside."""
    mid = 0.5 * (lo + hi)
    if math.hypot(mid[0], mid[1]) < 0.25 * float(np.max(hi - lo)):  # all around the pipe
        return -60.0
    return math.degrees(math.atan2(mid[1], mid[0])) + 35.0


def frame_scene(ax: Axes3D, plan: Plan, extra: NDArray[np.float64]) -> None:
    """Equal-aspect limits around the pipes, the path, the clamp ring and ``extra`` points
    (k, 3), and the camera looking at the scan."""
    meshes = _meshes(plan.weld)
    mesh_pts = np.concatenate(
        [np.stack([m[1].ravel(), m[2].ravel(), m[3].ravel()], -1) for m in meshes]
    )
    x = np.asarray(plan.trajectory.x)[:, :3]
    ring = clamp_ring(plan.manipulator.design)
    _set_equal_3d(ax, np.concatenate([mesh_pts, x, ring, np.asarray(extra).reshape(-1, 3)]))
    ax.view_init(elev=18, azim=view_azimuth(*scan_region(plan.trajectory)))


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
    weld: Any, lo: NDArray[np.float64], hi: NDArray[np.float64], facets: int = 24
) -> list[tuple[str, Any, Any, Any]]:
    """The part of each pipe mesh near the box ``lo..hi``, refined to about ``facets`` facets
    across the box (so that clipping to the axes does not leave holes)."""
    out = []
    span = float(np.max(hi - lo))
    for label, x, y, z in _meshes(weld):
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


def _weld_name(plan: Plan) -> str:
    weld = plan.weld
    name = getattr(weld, "weld_type", None) or type(weld).__name__
    return str(getattr(name, "value", name))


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
    """
    traj = plan.trajectory
    design = plan.manipulator.design
    x = np.asarray(traj.x)
    q = np.asarray(traj.q)
    fig = new_figure(figsize=(15, 8))
    fig.suptitle(
        f"Scan plan: {_weld_name(plan)} weld, {len(traj.kinds)} segments, {traj.duration:.1f} s",
        fontsize=13,
    )

    # overview
    ax = fig.add_subplot(1, 2, 1, projection="3d", computed_zorder=False)
    draw_pipes(ax, plan.weld)
    draw_centreline(ax, plan.weld)
    draw_path(ax, traj, lw=1.0)
    ring = clamp_ring(design)
    ax.plot(
        *ring.T, color="#303030", lw=1.0, ls="--", label=f"joint-2 ring (a1 = {design.a1:.2f} m)"
    )
    idx = pose_indices(plan, poses, facing=view_azimuth(*scan_region(traj)))
    for i in idx:
        draw_manipulator(ax, design, q[i], gid=f"manipulator-pose-{int(i)}")
    ax.plot([], [], [], color="#303030", lw=3.2, label=f"manipulator at {len(idx)} poses")
    near = (float(x[:, 2].min()) - 0.1, float(x[:, 2].max()) + 0.1)
    draw_singular_varieties(ax, plan, near)
    frame_scene(ax, plan, link_points(design, q[idx]).reshape(-1, 3))
    _label_3d(ax)
    ax.set_title("Pipes, weld, path and manipulator poses", fontsize=11)
    ax.legend(loc="upper center", fontsize=8, framealpha=0.9, ncol=3, bbox_to_anchor=(0.5, -0.02))

    # close-up of the scan region
    ax2 = fig.add_subplot(1, 2, 2, projection="3d", computed_zorder=False)
    lo, hi = scan_region(traj)
    # a box around the scan, no axis squashed to less than 0.55 of the longest
    half = 0.5 * (hi - lo)
    half = np.maximum(half, 0.55 * max(float(half.max()), 0.01)) * 1.15
    box_lo, box_hi = 0.5 * (lo + hi) - half, 0.5 * (lo + hi) + half
    for i, (_, mx, my, mz) in enumerate(_closeup_meshes(plan.weld, box_lo, box_hi)):
        ax2.plot_surface(
            mx,
            my,
            mz,
            color=_PIPE_COLOURS[i % len(_PIPE_COLOURS)],
            alpha=0.22,
            linewidth=0.2,
            edgecolor=(0.45, 0.5, 0.6, 0.05),
            rcount=mx.shape[0],
            ccount=mx.shape[1],
            shade=False,
            axlim_clip=True,
        )
    curve = plan.weld.centreline
    u0, u1 = curve.interval
    cl = np.asarray(curve.point(np.linspace(u0, u1, 2000)))
    inside = np.all((cl >= box_lo) & (cl <= box_hi), axis=1)
    cl = np.where(inside[:, None], cl, np.nan)
    ax2.plot(cl[:, 0], cl[:, 1], cl[:, 2], color="#d62728", lw=2.2, label="weld centreline")
    draw_path(ax2, traj, lw=1.4, kinds=_SCAN_KINDS)
    _set_equal_3d(ax2, np.stack([box_lo, box_hi]), pad=0.0, zoom=0.9)
    ax2.view_init(elev=20, azim=view_azimuth(lo, hi) - 10)
    _label_3d(ax2)
    ax2.set_title("Scan path on the weld (close-up), by segment kind", fontsize=11)
    ax2.legend(loc="upper center", fontsize=8, framealpha=0.9, ncol=4, bbox_to_anchor=(0.5, -0.05))
    fig.subplots_adjust(left=0.0, right=0.98, bottom=0.15, top=0.92, wspace=0.02)
    return fig


# ---------------------------------------------------------------------------------------------
# time plots


def _finish_margin_axis(ax: Axes, ylabel: str) -> None:
    """Y label, y from 0, and the legend outside the axes on the right."""
    ax.set_ylabel(ylabel)
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.005, 1.0))


def _shade_segments(ax: Axes, traj: Any) -> None:
    """Light bands behind the approach and retract moves."""
    t = np.asarray(traj.t)
    seg = np.asarray(traj.segment, dtype=int)
    for i, kind in enumerate(traj.kinds):
        if kind in (SegmentKind.APPROACH, SegmentKind.RETRACT):
            sel = np.flatnonzero(seg == i)
            if sel.size:
                ax.axvspan(
                    t[sel[0]],
                    t[min(sel[-1] + 1, len(t) - 1)],
                    color=KIND_COLOURS[kind],
                    alpha=0.12,
                    lw=0,
                )


def _limit_lines(ax: Axes, values: NDArray[np.float64], limits: Sequence[float], unit: str) -> None:
    """Dashed limit lines; a limit far outside the data is named in a note, not drawn."""
    finite = values[np.isfinite(values)]
    vmin, vmax = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 0.0)
    span = max(vmax - vmin, 1e-9)
    lo_view, hi_view = vmin - 0.8 * span, vmax + 0.8 * span
    off = []
    for lim in limits:
        if lo_view <= lim <= hi_view:
            ax.axhline(lim, color="#d62728", ls="--", lw=1.0)
        else:
            off.append(lim)
    if off:
        if len(off) == 2 and math.isclose(off[0], -off[1]):
            text = f"limits \u00b1{abs(off[0]):.3g}"
        else:
            text = ("limits " if len(off) > 1 else "limit ") + ", ".join(f"{v:.3g}" for v in off)
        ax.text(
            1.0,
            1.01,
            f"{text} {unit} (off scale)",
            transform=ax.transAxes,
            ha="right",
            va="bottom",
            fontsize=7.5,
            color="#d62728",
        )


def joints_figure(plan: Plan) -> Figure:
    """Joint positions, speeds and accelerations against time, one row per joint, limits dashed.

    Angles in degrees (deg, deg/s, deg/s^2), ``d3`` in metres (m, m/s, m/s^2).
    """
    traj = plan.trajectory
    lim = plan.manipulator.limits
    t = np.asarray(traj.t)
    series = (np.asarray(traj.q), np.asarray(traj.dq), np.asarray(traj.ddq))
    fig = new_figure(figsize=(15, 10))
    axes = fig.subplots(4, 3, sharex=True)
    fig.suptitle("Joint positions, speeds and accelerations against time", fontsize=13)
    titles = ("position", "speed", "acceleration")
    for j in range(4):
        revolute = j != 2
        scale = 180.0 / math.pi if revolute else 1.0
        base = "deg" if revolute else "m"
        units = (base, f"{base}/s", f"{base}/s$^2$")
        bounds = (
            (lim.position_min[j], lim.position_max[j]),
            (-lim.velocity[j], lim.velocity[j]),
            (-lim.acceleration[j], lim.acceleration[j]),
        )
        for c in range(3):
            ax = axes[j, c]
            vals = series[c][:, j] * scale
            _shade_segments(ax, traj)
            ax.plot(t, vals, color="#1f77b4", lw=1.0)
            _limit_lines(ax, vals, [float(b) * scale for b in bounds[c]], units[c])
            ax.set_ylabel(f"{_JOINT_LABELS[j]} {titles[c]} [{units[c]}]", fontsize=9)
            ax.grid(alpha=0.3)
            ax.tick_params(labelsize=8)
            if j == 0:
                ax.set_title(titles[c].capitalize(), fontsize=11)
    for c in range(3):
        axes[3, c].set_xlabel("time t [s]")
    from matplotlib.lines import Line2D
    from matplotlib.patches import Rectangle

    handles = [
        Line2D([], [], color="#1f77b4", lw=1.0, label="joint trajectory"),
        Line2D([], [], color="#d62728", ls="--", lw=1.0, label="joint limit"),
        Rectangle(
            (0, 0), 1, 1, color=KIND_COLOURS[SegmentKind.APPROACH], alpha=0.25, label="approach"
        ),
        Rectangle(
            (0, 0), 1, 1, color=KIND_COLOURS[SegmentKind.RETRACT], alpha=0.25, label="retract"
        ),
    ]
    fig.legend(handles=handles, loc="lower center", ncol=4, fontsize=9, bbox_to_anchor=(0.5, 0.0))
    fig.tight_layout(rect=(0, 0.035, 1, 0.97))
    return fig


def _threshold(plan: Plan, name: str) -> float | None:
    checks = getattr(getattr(plan, "config", None), "checks", None)
    value = getattr(checks, name, None)
    return None if value is None else float(value)


def margins_figure(plan: Plan) -> Figure:
    """Singularity margins and probe tilt along the path, with the plan's thresholds.

    Rows: ``|d3|`` (type 2) and ``|rho|`` (type 1) in joint space [m]; task-space distances to
    the type-1 cylinder and to the type-2 circle of the current ``phi`` [m]; probe tilt [deg].

    References
    ----------
    ``det J = -d3 rho`` and the varieties of paper eqs. 15-18.
    """
    from pipescan.kinematics.singularity import distance_to_type1, distance_to_type2, joint_margins

    traj = plan.trajectory
    design = plan.manipulator.design
    t = np.asarray(traj.t)
    d3, rho = (np.asarray(a) for a in joint_margins(design, np.asarray(traj.q)))
    x = np.asarray(traj.x)
    dist1 = np.asarray(distance_to_type1(design, x))
    dist2 = np.asarray(distance_to_type2(design, x))
    tilt = np.degrees(np.asarray(traj.tilt))
    fig = new_figure(figsize=(15, 10))
    axes = fig.subplots(4, 1, sharex=True)
    fig.suptitle("Singularity margins and probe tilt along the trajectory", fontsize=13)
    rows = (
        (d3, "min_d3", r"$|d_3|$ [m]", "type-2 margin $|d_3|$ (prismatic retraction)", 1.0),
        (rho, "min_rho", r"$|\rho|$ [m]", r"type-1 margin $|\rho|$ (radial coordinate)", 1.0),
    )
    for ax, (vals, key, ylabel, label, _) in zip(axes[:2], rows, strict=True):
        _shade_segments(ax, traj)
        ax.plot(t, vals, color="#1f77b4", lw=1.1, label=label)
        thr = _threshold(plan, key)
        if thr is not None:
            ax.axhline(
                thr, color="#d62728", ls="--", lw=1.0, label=f"threshold checks.{key} = {thr:g} m"
            )
        i = int(np.nanargmin(vals))
        ax.plot(
            t[i],
            vals[i],
            "o",
            color="#d62728",
            ms=4,
            label=f"minimum {vals[i]:.4g} m at t = {t[i]:.1f} s",
        )
        _finish_margin_axis(ax, ylabel)
    ax = axes[2]
    _shade_segments(ax, traj)
    ax.plot(t, dist1, color="#e377c2", lw=1.1, label="distance to type-1 cylinder $X^2+Y^2=z_k^2$")
    ax.plot(
        t,
        dist2,
        color="#8c564b",
        lw=1.1,
        label=r"distance to type-2 circle of the current $\varphi$",
    )
    _finish_margin_axis(ax, "task-space distance [m]")
    ax = axes[3]
    _shade_segments(ax, traj)
    ax.plot(
        t,
        tilt,
        color="#2ca02c",
        lw=1.1,
        label="probe tilt (angle between $x_e$ and the surface normal)",
    )
    thr = _threshold(plan, "tilt_limit_deg")
    if thr is not None:
        ax.axhline(
            thr,
            color="#d62728",
            ls="--",
            lw=1.0,
            label=f"threshold checks.tilt_limit_deg = {thr:g} deg",
        )
    _finish_margin_axis(ax, "probe tilt [deg]")
    ax.set_xlabel("time t [s]")
    for a in axes:
        a.grid(alpha=0.3)
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    return fig


def spacing_figure(plan: Plan) -> Figure | None:
    """Achieved sweep spacing error (true gap - d) per gap [mm], for meandering scans.

    Returns None when the plan has no sweep spacing (a simple scan).

    References
    ----------
    Paper section 3.1 (spacing accuracy of the arc-length methods).
    """
    spacing = getattr(plan.path, "spacing", None)
    if spacing is None or len(np.atleast_1d(spacing.gaps)) == 0:
        return None
    gaps = np.asarray(spacing.gaps, dtype=float)
    d = float(spacing.d)
    err_mm = (gaps - d) * 1e3
    fig = new_figure(figsize=(11, 5))
    ax = fig.subplots()
    k = np.arange(1, gaps.size + 1)
    ax.bar(
        k, err_mm, color="#1f77b4", width=0.8, label="true gap $-$ d, between sweeps k$-$1 and k"
    )
    closing = getattr(spacing, "closing_gap", None)
    closing_note = ""
    if closing is not None and np.isfinite(closing):
        # a full turn closes back on the first foot; a partial span ends short of its end.
        # Told under the axis, where it covers no bar.
        where = (
            "last foot back to the first"
            if getattr(spacing, "full_turn", False)
            else "last foot to the end of the span"
        )
        closing_note = (
            f"\nclosing gap ({where}): {float(closing) * 1e3:.3f} mm, not a sweep spacing"
        )
    ax.axhline(0.0, color="k", lw=0.8)
    method = getattr(getattr(plan.path, "spec", None), "method", None)
    method_name = getattr(method, "value", method)
    e_abs = getattr(spacing, "e_abs", float("nan"))
    e_rel = getattr(spacing, "e_rel_pct", float("nan"))
    ax.set_title(
        f"Achieved sweep spacing: d = {d * 1e3:.3f} mm, method = {method_name}, "
        f"max |error| = {float(e_abs) * 1e3:.3g} mm ({float(e_rel):.3g} %)",
        fontsize=11,
    )
    ax.set_xlabel("gap number k (along the weld)" + closing_note)
    ax.set_ylabel("spacing error (true arc length - d) [mm]")
    ax.grid(alpha=0.3, axis="y")
    ax.legend(fontsize=9)
    ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 3))
    fig.tight_layout()
    return fig


def write_plan_figures(plan: Plan, out_dir: str | os.PathLike[str]) -> list[Path]:
    """Write the plan's pictures as PNG files into ``out_dir`` (created if missing).

    Files: ``scene.png`` (3D scene), ``joints.png`` (joint positions, speeds, accelerations
    against time with limits), ``margins.png`` (singularity margins and probe tilt with
    thresholds) and, for meandering scans, ``spacing.png`` (sweep spacing error per gap).

    Parameters
    ----------
    plan : Plan
        A computed plan.
    out_dir : path-like
        Output directory.

    Returns
    -------
    list of Path
        The files written, in the order above.

    Raises
    ------
    InputError
        If ``out_dir`` exists and is not a directory.
    """
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise InputError(f"pictures: {str(out)!r} exists and is not a directory")
    out.mkdir(parents=True, exist_ok=True)
    written = [
        save_figure(scene_figure(plan), out / "scene.png"),
        save_figure(joints_figure(plan), out / "joints.png"),
        save_figure(margins_figure(plan), out / "margins.png"),
    ]
    fig = spacing_figure(plan)
    if fig is not None:
        written.append(save_figure(fig, out / "spacing.png"))
    return written
