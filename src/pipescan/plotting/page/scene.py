"""The page's 3D scene: pipes, weld, transducer path by kind, coverage tracks, and the arm.

Everything is a plotly trace as a plain dict (the page's script draws them): pipe meshes as
semi-transparent triangle meshes (a ``mesh3d`` redraws far faster than a ``surface`` when the
arm moves), the weld centreline, the path through the samples that draw it at
1 mm (:func:`~pipescan.plotting.scene3d.path_samples`), each side's probe tracks as a ribbon
one footprint wide, the circle joint 2 runs on, and the manipulator (from
:func:`~pipescan.kinematics.chain.link_points`) at the poses the time slider steps through.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from pipescan.kinematics.chain import link_points
from pipescan.planning.samples import SIDE_CODES
from pipescan.planning.segments import SegmentKind
from pipescan.plotting.kinds import KIND_COLOURS, segment_runs
from pipescan.plotting.page.data import coords, values
from pipescan.plotting.scene3d import (
    PIPE_COLOURS,
    joint2_circle,
    path_extent,
    path_samples,
    pipe_meshes,
    thin_path,
)

if TYPE_CHECKING:  # pragma: no cover
    from pipescan.planning.coverage.result import SideCoverage
    from pipescan.planning.planner import Plan
    from pipescan.planning.trajectory import Trajectory

__all__ = [
    "ARM_TRACE",
    "DRAW_STEP",
    "POSES",
    "arm_poses",
    "grid_mesh",
    "scene_figure",
    "track_ribbon",
]

#: Length of path drawn between two kept samples [m].
DRAW_STEP = 1e-3
#: Poses of the arm the time slider steps through (at most).
POSES = 600
#: Name of the arm's trace (the page's script finds it by name).
ARM_TRACE = "manipulator"
_MESH_MAX = (49, 17)  # grid points drawn per pipe mesh, around and along
_TRACK_STEP = 2e-3  # ribbon vertex spacing along a sweep [m]
_TRACK_WIDTH = 32  # ribbon grid points in a run along a segment
_LIFT = 3e-4  # ribbons drawn this far off the surface, so the pipe does not hide them [m]


def _thin_grid(a: NDArray[np.float64]) -> NDArray[np.float64]:
    """A mesh grid with at most ``_MESH_MAX`` points per direction (first and last kept)."""
    idx = [np.unique(np.linspace(0, n - 1, min(n, m)).round().astype(int))
           for n, m in zip(a.shape, _MESH_MAX, strict=True)]  # fmt: skip
    return a[np.ix_(*idx)]


def grid_mesh(grid: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """A grid of points (r, c, 3) as a triangle mesh: its finite points, and two triangles for
    each cell whose four corners are finite (a row of NaN breaks the surface there).

    Returns
    -------
    vertices : ndarray, shape (n, 3)
    triangles : ndarray, shape (k, 3) of int
        Indices into ``vertices``.
    """
    r, c = grid.shape[:2]
    finite = np.all(np.isfinite(grid), axis=-1)
    index = np.full((r, c), -1, dtype=np.int64)
    index[finite] = np.arange(int(finite.sum()))
    a, b, d, e = index[:-1, :-1], index[:-1, 1:], index[1:, :-1], index[1:, 1:]
    cell = (a >= 0) & (b >= 0) & (d >= 0) & (e >= 0)
    tri = np.concatenate([np.stack([a[cell], b[cell], d[cell]], -1),
                          np.stack([b[cell], e[cell], d[cell]], -1)])  # fmt: skip
    return grid[finite], tri


def _mesh(name: str, grid: NDArray[np.float64], colour: str, opacity: float,
          legend: bool = True) -> dict[str, object]:  # fmt: skip
    """A plotly ``mesh3d`` trace of a grid (see :func:`grid_mesh`), one flat colour."""
    v, tri = grid_mesh(grid)
    return {"type": "mesh3d", "name": name, "showlegend": legend, "x": coords(v[:, 0]),
            "y": coords(v[:, 1]), "z": coords(v[:, 2]), "i": tri[:, 0].tolist(),
            "j": tri[:, 1].tolist(), "k": tri[:, 2].tolist(), "color": colour,
            "opacity": opacity, "flatshading": True, "hoverinfo": "name",
            "lighting": {"ambient": 0.85, "diffuse": 0.3, "specular": 0.05}}  # fmt: skip


def _pipes(plan: Plan) -> list[dict[str, object]]:
    traces: list[dict[str, object]] = []
    for i, (label, x, y, z) in enumerate(pipe_meshes(plan.weld)):
        grid = np.stack([_thin_grid(np.asarray(a, dtype=float)) for a in (x, y, z)], axis=-1)
        traces.append(_mesh(label, grid, PIPE_COLOURS[i % len(PIPE_COLOURS)], 0.35,
                            legend=not label.endswith("(continued)")))  # fmt: skip
    return traces


def _centreline(plan: Plan) -> dict[str, object]:
    curve = plan.weld.centreline
    u0, u1 = curve.interval
    pts = np.asarray(curve.point(np.linspace(u0, u1, 400)))
    return {"type": "scatter3d", "mode": "lines", "name": "weld centreline",
            "x": coords(pts[:, 0]), "y": coords(pts[:, 1]), "z": coords(pts[:, 2]),
            "line": {"color": "#d62728", "width": 5}}  # fmt: skip


def _path(traj: Trajectory) -> list[dict[str, object]]:
    """One line per segment kind through the kept samples, segments split by gaps."""
    x = np.asarray(traj.x)[:, :3]
    seg = np.asarray(traj.segment)
    kept = path_samples(traj, DRAW_STEP)
    starts, ends = segment_runs(traj)
    lo = np.searchsorted(kept, starts)
    hi = np.searchsorted(kept, np.minimum(ends, len(seg) - 1), side="right")
    pieces: dict[SegmentKind, list[NDArray[np.intp]]] = {}
    gap = np.array([-1], dtype=np.intp)
    for a, i0, i1 in zip(starts, lo, hi, strict=True):
        pieces.setdefault(traj.kinds[int(seg[a])], []).extend([kept[i0:i1], gap])
    padded = np.concatenate([x, np.full((1, 3), np.nan)])
    traces: list[dict[str, object]] = []
    for kind, parts in pieces.items():
        pts = padded[np.concatenate(parts[:-1])]
        traces.append({"type": "scatter3d", "mode": "lines", "name": f"path: {kind.value}",
                       "x": coords(pts[:, 0]), "y": coords(pts[:, 1]), "z": coords(pts[:, 2]),
                       "line": {"color": KIND_COLOURS[kind], "width": 3}})  # fmt: skip
    return traces


def _chunks(pts: NDArray[np.float64], width: int) -> list[NDArray[np.float64]]:
    """``pts`` (n, ...) cut into runs of ``width`` points that share their end points, the
    last run padded with its last point."""
    out = []
    for a in range(0, max(len(pts) - 1, 1), width - 1):
        run = pts[a : a + width]
        out.append(np.concatenate([run, np.repeat(run[-1:], width - len(run), axis=0)]))
    return out


def track_ribbon(plan: Plan, side: SideCoverage) -> NDArray[np.float64]:
    """The band each scan segment of ``side`` examines, as a grid of points on the surface.

    Along a sweep the band is the footprint wide along the weld; along a line scan (``path``
    segments) it is the footprint wide across the weld. The edges are the transducer points
    moved half a footprint along the surface's tangent (across the weld: the direction to the
    weld centreline; along it: that direction turned about the surface normal), lifted a
    little off the surface. The points along a segment are those 2 mm apart on its path.

    Returns
    -------
    ndarray, shape (3 r, w, 3) [m]
        For each run of ``w`` points of a segment, its left edge, its right edge and a row of
        NaN (a break, which a surface plot leaves open).
    """
    traj = plan.trajectory
    code = next(i for i, s in enumerate(SIDE_CODES) if s.value == side.side)
    weld_side = SIDE_CODES[code]
    seg = np.asarray(traj.segment)
    x = np.asarray(traj.x)[:, :3]
    starts, ends = segment_runs(traj)
    pieces: list[tuple[NDArray[np.float64], bool]] = []  # (points, along a sweep)
    for a, b in zip(starts, ends, strict=True):
        kind = traj.kinds[int(seg[a])]
        if kind not in (SegmentKind.SWEEP, SegmentKind.PATH) or int(traj.side[a]) != code:
            continue
        pts = x[a:b][thin_path(x[a:b], _TRACK_STEP)]
        if len(pts) >= 2:
            pieces.append((pts, kind is SegmentKind.SWEEP))
    rows: list[NDArray[np.float64]] = []
    if pieces:  # the surface's directions at every point at once
        every = np.concatenate([p for p, _ in pieces])
        _, _, toward_all = plan.weld.weld_coordinates(weld_side, every)
        normal_all = plan.weld.surface(weld_side).inward_normal(every)
        bounds = np.cumsum([0] + [len(p) for p, _ in pieces])
        for (pts, sweep), i0, i1 in zip(pieces, bounds[:-1], bounds[1:], strict=True):
            toward, normal = toward_all[i0:i1], normal_all[i0:i1]
            across = np.cross(normal, toward) if sweep else toward
            half = 0.5 * side.footprint * across
            lifted = pts - _LIFT * normal
            edges = np.stack([lifted - half, lifted + half, np.full_like(pts, np.nan)], axis=1)
            rows.extend(_chunks(edges, _TRACK_WIDTH))
    if not rows:
        return np.zeros((0, _TRACK_WIDTH, 3))
    return np.concatenate([r.transpose(1, 0, 2) for r in rows])


def _tracks(plan: Plan) -> list[dict[str, object]]:
    if plan.coverage is None:
        return []
    traces: list[dict[str, object]] = []
    for side in plan.coverage.sides:
        grid = track_ribbon(plan, side)
        if len(grid):
            traces.append(_mesh(f"coverage track: {side.side}", grid, "#1f77b4", 0.45))
    return traces


def arm_poses(plan: Plan, poses: int = POSES) -> dict[str, object]:
    """The arm at up to ``poses`` times spread evenly over the trajectory.

    Returns
    -------
    dict
        ``t`` (p,) [s], ``x``, ``y``, ``z`` (p, 5) [m]: the points of
        :func:`~pipescan.kinematics.chain.link_points` but the base origin (joint 2 on the
        clamp ring first, the transducer point last), and ``segment`` (p,) the kind of the
        segment running at each time.
    """
    traj = plan.trajectory
    t = np.asarray(traj.t)
    times = np.linspace(float(t[0]), float(t[-1]), max(2, min(poses, len(t))))
    idx = np.clip(np.searchsorted(t, times), 0, len(t) - 1)
    pts = link_points(plan.manipulator.design, np.asarray(traj.q)[idx])[:, 1:]
    seg = np.asarray(traj.segment)[idx]
    return {"t": values(t[idx]), "x": coords(pts[..., 0]), "y": coords(pts[..., 1]),
            "z": coords(pts[..., 2]),
            "kind": [traj.kinds[int(s)].value for s in seg]}  # fmt: skip


def _arm(poses: dict[str, object]) -> list[dict[str, object]]:
    first = {k: poses[k][0] for k in ("x", "y", "z")}  # type: ignore[index]
    return [
        {
            "type": "scatter3d",
            "mode": "lines+markers",
            "name": ARM_TRACE,
            **first,
            "line": {"color": "#303030", "width": 9},
            "marker": {"size": 4, "color": "#ff9f1c", "line": {"color": "#000", "width": 1}},
        }
    ]


def scene_figure(plan: Plan, poses: dict[str, object]) -> dict[str, object]:
    """The 3D scene as a plotly figure ``{data, layout}``; the arm at the first of ``poses``.

    The arm's trace is named :data:`ARM_TRACE`; the view is the box around the path, with
    one scale on all three axes.
    """
    ring = joint2_circle(plan.manipulator.design)
    name = f"joint-2 circle (a1 = {plan.manipulator.design.a1:g} m)"
    data = [*_pipes(plan), _centreline(plan), *_path(plan.trajectory), *_tracks(plan),
            {"type": "scatter3d", "mode": "lines", "name": name,
             "x": coords(ring[:, 0]), "y": coords(ring[:, 1]), "z": coords(ring[:, 2]),
             "line": {"color": "#606060", "width": 4}}, *_arm(poses)]  # fmt: skip
    ext = path_extent(plan.trajectory)
    arm = np.stack([np.asarray(poses[k], dtype=float) for k in ("x", "y", "z")], axis=-1)
    pts = np.concatenate([ext.lo[None], ext.hi[None], arm.reshape(-1, 3), ring])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    span = float(np.max(hi - lo)) * 1.08
    mid = 0.5 * (lo + hi)
    axes = {f"{a}axis": {"title": {"text": f"{a.upper()} [m]"},
                        "range": [float(m - span / 2), float(m + span / 2)]}
            for a, m in zip("xyz", mid, strict=True)}  # fmt: skip
    layout = {"scene": {**axes, "aspectmode": "cube"}, "margin": {"l": 0, "r": 0, "t": 30, "b": 0},
              "legend": {"x": 0, "y": 1, "bgcolor": "rgba(255,255,255,0.7)"},
              "uirevision": "scene", "title": {"text": "Scan scene"}}  # fmt: skip
    return {"data": data, "layout": layout}
