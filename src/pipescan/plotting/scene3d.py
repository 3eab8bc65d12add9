"""3D drawing primitives shared by the scene picture and the animation.

Pipes, weld centreline, transducer path by segment kind, the manipulator (from
:func:`pipescan.kinematics.chain.link_points`, the chain the URDF export uses, whose end is the
forward model's transducer point), the circle joint 2 runs on (:func:`joint2_circle`, radius
``a1``; the clamp ring's band itself is drawn by :mod:`pipescan.plotting.bodies3d`),
equal-aspect limits and the camera azimuth.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from pipescan.kinematics.chain import link_points
from pipescan.planning.segments import SegmentKind
from pipescan.plotting.kinds import KIND_COLOURS, SCAN_KINDS, segment_runs
from pipescan.plotting.ticks import in_view_locator

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.artist import Artist
    from mpl_toolkits.mplot3d.art3d import Line3D, Poly3DCollection
    from mpl_toolkits.mplot3d.axes3d import Axes3D

    from pipescan.geometry.welds import Mesh, Weld
    from pipescan.kinematics import Design
    from pipescan.planning.trajectory import Trajectory

__all__ = [
    "PIPE_COLOURS",
    "PathExtent",
    "joint2_circle",
    "draw_centreline",
    "draw_manipulator",
    "draw_path",
    "draw_pipes",
    "label_3d",
    "path_extent",
    "path_samples",
    "pipe_meshes",
    "scan_region",
    "set_equal_3d",
    "thin_path",
    "view_azimuth",
]

PIPE_COLOURS = ("#b0b8c8", "#c8bca8", "#b8c8b0", "#c8b0b8")
_DEFAULT_EXTENT = 0.15
_TOP = 0.05  # the clamped pipe is drawn up to this height [m], just above the base plane


def pipe_meshes(weld: Weld) -> list[Mesh]:
    """The weld's pipe meshes, and the clamped pipe continued up to the base plane.

    The clamped pipe (axis ``z0``) is the mesh with the highest point; if it stops below
    ``Z = 0.05`` m, a plain cylinder of its radius continues it, so the clamp ring of the
    manipulator sits on a pipe.
    """
    out: list[Mesh] = [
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
    weld: Weld,
    *,
    alpha: float = 0.16,
    counts: tuple[int, int] = (48, 16),
    clip: bool = False,
    meshes: Sequence[Mesh] | None = None,
) -> list[Poly3DCollection]:
    """Pipes as light, semi-transparent surfaces with a faint wire grid; returns the artists.

    ``counts`` caps the facets drawn per mesh (around, along); ``clip`` hides what lies outside
    the axes' limits (for close-ups); ``meshes`` are :func:`pipe_meshes` of ``weld`` if given.
    """
    artists = []
    for i, (label, x, y, z) in enumerate(pipe_meshes(weld) if meshes is None else meshes):
        artists.append(
            ax.plot_surface(
                x,
                y,
                z,
                color=PIPE_COLOURS[i % len(PIPE_COLOURS)],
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


def draw_centreline(ax: Axes3D, weld: Weld, *, n: int = 400, clip: bool = False) -> Line3D:
    """The weld centreline over its parameter interval (``clip``: hidden outside the limits)."""
    curve = weld.centreline
    u0, u1 = curve.interval
    pts = np.asarray(curve.point(np.linspace(u0, u1, n)))
    (line,) = ax.plot(*pts.T, color="#d62728", lw=2.2, label="weld centreline", axlim_clip=clip)
    return line


def thin_path(
    x: NDArray[np.float64], step: float, *, keep: NDArray[np.intp] | None = None
) -> NDArray[np.intp]:
    """Indices of the points of a polyline ``x`` (n, 3) [m] kept to draw it at ``step`` [m].

    A point is kept where the distance travelled along the line passes a multiple of
    ``step``; the first and the last point, and the indices ``keep``, are always kept. A line
    sampled much finer than ``step`` (a millisecond trajectory) keeps about one point per
    ``step`` of length, and a straight or gently curved stretch is drawn the same to well
    under ``step``. Returns increasing indices.
    """
    n = x.shape[0]
    if n <= 2 or not step > 0:
        return np.arange(n, dtype=np.intp)
    d = np.diff(x, axis=0)
    travelled = np.concatenate([[0.0], np.cumsum(np.sqrt(np.einsum("ij,ij->i", d, d)))])
    bucket = np.floor(travelled / step)
    mask = np.empty(n, dtype=bool)
    mask[0] = mask[-1] = True
    mask[1:-1] = bucket[1:-1] != bucket[:-2]
    if keep is not None:
        mask[keep] = True
    return np.flatnonzero(mask)


def path_samples(traj: Trajectory, step: float) -> NDArray[np.intp]:
    """Indices of the samples that draw the transducer path at ``step`` [m] (see
    :func:`thin_path`), the first and last sample of every segment among them."""
    starts, ends = segment_runs(traj)
    x = np.asarray(traj.x)[:, :3]
    return thin_path(x, step, keep=np.concatenate([starts, ends - 1]))


def draw_path(
    ax: Axes3D,
    traj: Trajectory,
    *,
    lw: float = 1.3,
    kinds: Sequence[SegmentKind] | None = None,
    alpha: float = 1.0,
    clip: bool = False,
    samples: NDArray[np.intp] | None = None,
) -> list[Line3D]:
    """The transducer path coloured by segment kind: one line per kind, one legend entry each.

    Each segment is joined to the next one's first sample, and segments of one kind are
    separated by a break (NaN) in their line. ``samples`` (from :func:`path_samples`) draws
    the path through those samples only (default: every sample); ``kinds`` restricts the
    kinds drawn. Returns the lines, in the order the kinds first occur.
    """
    x = np.asarray(traj.x)[:, :3]
    seg = np.asarray(traj.segment)
    starts, ends = segment_runs(traj)
    kept = np.arange(len(seg), dtype=np.intp) if samples is None else samples
    lo = np.searchsorted(kept, starts)
    hi = np.searchsorted(kept, np.minimum(ends, len(seg) - 1), side="right")
    pieces: dict[SegmentKind, list[NDArray[np.intp]]] = {}
    gap = np.array([-1], dtype=np.intp)  # a break in the line
    for a, i0, i1 in zip(starts, lo, hi, strict=True):
        kind = traj.kinds[int(seg[a])]
        if kinds is None or kind in kinds:
            # each segment's kept points, up to the next segment's first sample
            pieces.setdefault(kind, []).extend([kept[i0:i1], gap])
    padded = np.concatenate([x, np.full((1, 3), np.nan)])  # index -1: the break
    lines = []
    for kind, parts in pieces.items():
        pts = padded[np.concatenate(parts[:-1])]
        (line,) = ax.plot(
            pts[:, 0],
            pts[:, 1],
            pts[:, 2],
            color=KIND_COLOURS[kind],
            lw=lw,
            alpha=alpha,
            label=kind.value,
            axlim_clip=clip,
        )
        lines.append(line)
    return lines


def draw_manipulator(
    ax: Axes3D,
    design: Design,
    q: NDArray[np.float64],
    *,
    gid: str | None = None,
    alpha: float = 1.0,
    lw: float = 3.2,
    ms: float = 5.3,
) -> list[Artist]:
    """The arm at configuration ``q`` (4,) as lines (``lw`` points wide) and joint markers.

    The points are :func:`link_points` of ``q``. The first one (the base origin on the pipe
    axis) is not drawn: the arm starts at joint 2, on the circle of radius ``a1``. The
    line's last vertex is the transducer point; the line carries ``gid``. Drawn over the
    bodies (:mod:`pipescan.plotting.bodies3d`), a thin line is the chain's axis.
    """
    pts = link_points(design, q)[1:]
    (arm,) = ax.plot(
        pts[:, 0],
        pts[:, 1],
        pts[:, 2],
        color="#303030",
        lw=lw,
        alpha=alpha,
        solid_capstyle="round",
        gid=gid,
        zorder=3,
    )
    (joints,) = ax.plot(
        pts[:2, 0], pts[:2, 1], pts[:2, 2], "o", color="#ff9f1c", mec="k", mew=0.6, ms=ms,
        alpha=alpha, zorder=5,
    )  # fmt: skip
    (tip,) = ax.plot(
        pts[-1:, 0], pts[-1:, 1], pts[-1:, 2], "v", color="#e41a1c", mec="k", mew=0.6, ms=6.0,
        alpha=alpha, zorder=6,
    )  # fmt: skip
    return [arm, joints, tip]


def joint2_circle(design: Design, n: int = 120) -> NDArray[np.float64]:
    """Points (n, 3) of the circle joint 2 runs on (radius ``a1`` about the pipe axis, Z = 0)."""
    a = np.linspace(0.0, 2 * math.pi, n)
    return np.stack([design.a1 * np.cos(a), design.a1 * np.sin(a), np.zeros(n)], axis=-1)


def set_equal_3d(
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


def label_3d(ax: Axes3D, *, ticks: int = 6, labelpad: float = 6, pad: float = 4) -> None:
    """Axis labels in metres and at most ``ticks`` ticks per axis (``MaxNLocator``'s, only
    those inside the view: see :func:`~pipescan.plotting.ticks.in_view_locator`)."""
    ax.set_xlabel("X [m]", labelpad=labelpad)
    ax.set_ylabel("Y [m]", labelpad=labelpad)
    ax.set_zlabel("Z [m]", labelpad=labelpad)
    ax.tick_params(labelsize=7, pad=pad)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(in_view_locator(ticks))


@dataclass(frozen=True)
class PathExtent:
    """The box around a trajectory's transducer points and around its scan part.

    Attributes
    ----------
    lo, hi : ndarray, shape (3,) [m]
        Corners of the box around every sample.
    scan_lo, scan_hi : ndarray, shape (3,) [m]
        Corners of the box around the scan segments' samples (every sample if none).
    phi_range : (float, float) [rad]
        Smallest and largest orientation ``phi`` of the scan samples (of every sample if none).
    """

    lo: NDArray[np.float64]
    hi: NDArray[np.float64]
    scan_lo: NDArray[np.float64]
    scan_hi: NDArray[np.float64]
    phi_range: tuple[float, float]


def path_extent(traj: Trajectory) -> PathExtent:
    """The :class:`PathExtent` of ``traj``, from one pass over its samples per bound."""
    x = np.asarray(traj.x)
    starts, _ = segment_runs(traj)
    seg_lo = np.minimum.reduceat(x, starts, axis=0)  # (m, 4), per segment
    seg_hi = np.maximum.reduceat(x, starts, axis=0)
    segment = np.asarray(traj.segment)
    scan = np.array([traj.kinds[int(segment[a])] in SCAN_KINDS for a in starts], dtype=bool)
    if not scan.any():
        scan[:] = True
    lo, hi = seg_lo[scan].min(axis=0), seg_hi[scan].max(axis=0)
    return PathExtent(
        seg_lo[:, :3].min(axis=0),
        seg_hi[:, :3].max(axis=0),
        lo[:3],
        hi[:3],
        (float(lo[3]), float(hi[3])),
    )


def scan_region(traj: Trajectory) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Lower and upper corners (3,) of the box around the scan segments' points [m]."""
    extent = path_extent(traj)
    return extent.scan_lo, extent.scan_hi


def view_azimuth(lo: NDArray[np.float64], hi: NDArray[np.float64]) -> float:
    """Camera azimuth [deg] looking at the box ``lo..hi`` from outside the pipe, a little aside."""
    mid = 0.5 * (lo + hi)
    if math.hypot(mid[0], mid[1]) < 0.25 * float(np.max(hi - lo)):  # all around the pipe
        return -60.0
    return math.degrees(math.atan2(mid[1], mid[0])) + 35.0
