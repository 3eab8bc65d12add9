"""The coverage map: one side's probe tracks in weld coordinates, the gaps between them in red.

``x`` is the position along the weld of each sweep at each ``v`` level (the side's
``track_x``: ``u`` at ``v = 0``, the cumulative pitch further out), ``y`` is ``v`` across the
weld. Each sweep examines a band ``footprint`` wide centred on its track; where two adjacent
tracks are further apart than the footprint, the strip between them is unexamined and filled
red. Lengths are drawn in mm.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from pipescan.errors import InputError
from pipescan.plotting.canvas import new_figure, save_figure
from pipescan.plotting.series import Layout, in_view_ticks

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from pipescan.planning.coverage.part import PartSpec
    from pipescan.planning.coverage.result import SideCoverage

__all__ = [
    "COVERAGE_MAP_LAYOUT",
    "GAP_COLOUR",
    "TRACK_COLOUR",
    "coverage_map_figure",
    "gap_polygons",
    "track_polygons",
    "write_coverage_map",
]

#: Margins of the 14 x 6 inch figure: a two-line title above, the legend right of the map.
COVERAGE_MAP_LAYOUT = Layout(left=0.06, right=0.79, bottom=0.115, top=0.865)
#: Fill of an unexamined strip (pure red: no other mark of the pictures uses it).
GAP_COLOUR = "#ff0000"
#: Fill of the probe tracks (semi-transparent: where two overlap it is darker).
TRACK_COLOUR = "#1f77b4"
_CAP_COLOUR = "#b0b0b0"
_HAZ_COLOUR = "#ffd59e"
_MM = 1e3
#: Smallest distance between two sweep numbers on the map [pixels].
_LABEL_PX = 30.0
#: Smallest distance between sweeps for their centre lines to be drawn [pixels].
_CENTRE_PX = 10.0


def track_polygons(track_x: NDArray[np.float64], v_levels: NDArray[np.float64],
                   footprint: float) -> NDArray[np.float64]:  # fmt: skip
    """The band each sweep examines, as a polygon in the ``(x, v)`` plane.

    Parameters
    ----------
    track_x : ndarray, shape (m, nv) [m]
        Position of each sweep at each ``v`` level.
    v_levels : ndarray, shape (nv,) [m]
    footprint : float [m]

    Returns
    -------
    ndarray, shape (m, 2 nv, 2) [m]
        Up the left edge ``track_x - footprint / 2``, down the right edge ``+ footprint / 2``.
    """
    x = np.asarray(track_x, dtype=float)
    v = np.broadcast_to(np.asarray(v_levels, dtype=float), x.shape)
    half = 0.5 * footprint
    left = np.stack([x - half, v], axis=-1)
    right = np.stack([x + half, v], axis=-1)[:, ::-1]
    return np.concatenate([left, right], axis=1)


def gap_polygons(track_x: NDArray[np.float64], pitch: NDArray[np.float64],
                 v_levels: NDArray[np.float64], footprint: float
                 ) -> tuple[NDArray[np.int64], NDArray[np.float64]]:  # fmt: skip
    """The unexamined strips between adjacent sweeps, as polygons in the ``(x, v)`` plane.

    Parameters
    ----------
    track_x : ndarray, shape (m, nv) [m]
    pitch : ndarray, shape (p, nv) [m]
        ``p = m - 1``, or ``m`` with the closing pair (the last sweep and the first) last.
    v_levels : ndarray, shape (nv,) [m]
    footprint : float [m]

    Returns
    -------
    pairs : ndarray, shape (g,) of int
        ``k`` of each pair (sweeps ``k`` and ``k + 1``, the last one with the first on the
        closing row) with ``pitch > footprint`` at some level.
    polygons : ndarray, shape (g, 2 nv, 2) [m]
        From the right edge of sweep ``k`` to the left edge of the next, ``track_x[k] +
        pitch[k] - footprint / 2``; zero wide at the levels without a gap.
    """
    x = np.asarray(track_x, dtype=float)
    p = np.asarray(pitch, dtype=float)
    pairs = np.flatnonzero(np.any(p > footprint, axis=-1)) if p.size else np.zeros(0, np.int64)
    left = x[pairs] + 0.5 * footprint
    right = np.maximum(x[pairs] + p[pairs] - 0.5 * footprint, left)
    v = np.broadcast_to(np.asarray(v_levels, dtype=float), left.shape)
    polygons = np.concatenate(
        [np.stack([left, v], axis=-1), np.stack([right, v], axis=-1)[:, ::-1]], axis=1
    )
    return pairs.astype(np.int64), polygons


def _label_step(n_sweeps: int, x_span_px: float) -> int:
    """Every how many sweeps a number fits: 1, 2, 5, 10, 20, 50, ..."""
    per_sweep = x_span_px / max(n_sweeps, 1)
    step = 1
    while step * per_sweep < _LABEL_PX:
        step = step * 5 // 2 if str(step)[0] == "2" else step * 2
    return step


def _title(side: SideCoverage) -> str:
    """Side and mount; max pitch, min overlap and the smallest volume coverage, with where."""
    head = f"Coverage map, {side.side} side (probe mount {side.mount_deg:g} deg)"
    pitch = np.asarray(side.pitch, dtype=float)
    overlap = side.min_overlap
    if pitch.size == 0 or overlap is None:
        what = f"a line scan, no pitch: {side.stations} stations"
    else:
        k = int(np.unravel_index(int(np.argmax(pitch)), pitch.shape)[0])
        nxt = (k + 1) % side.stations
        what = (
            f"max pitch {pitch.max() * _MM:.2f} mm (sweeps {k}-{nxt}, u = {side.u[k] * _MM:.0f}"
            f" mm), min overlap {overlap * 100:.1f} % of {side.footprint * _MM:.1f} mm"
        )
    j = int(np.argmin(side.volume))
    vol = float(side.volume[j])
    where = f"station {j}" if pitch.size == 0 else f"sweep {j}"
    return (
        f"{head}\n{what}; min volume coverage {vol * 100:.1f} % ({where}, u = "
        f"{side.u[j] * _MM:.0f} mm)"
    )


def _weld_bands(ax: Axes, part: PartSpec | None) -> float:
    """The weld line, and the cap and HAZ bands of ``part``; returns the lowest ``v`` drawn."""
    from matplotlib.collections import PolyCollection

    ax.axhline(0.0, color="k", lw=1.2, label="weld centreline (v = 0)", zorder=3)
    if part is None:
        return 0.0
    cap = 0.5 * part.cap_width * _MM
    haz = cap + part.haz_width * _MM
    tf = ax.get_yaxis_transform()
    bands = [[(0, -cap), (1, -cap), (1, cap), (0, cap)]]
    ax.add_collection(PolyCollection(bands, facecolors=_CAP_COLOUR, alpha=0.6, linewidths=0,
                                     transform=tf, label=f"weld cap, {cap * 2:.1f} mm wide"),
                      autolim=False)  # fmt: skip
    if part.haz_width > 0:
        hz = [[(0, lo), (1, lo), (1, hi), (0, hi)] for lo, hi in ((-haz, -cap), (cap, haz))]
        ax.add_collection(PolyCollection(hz, facecolors=_HAZ_COLOUR, alpha=0.8, linewidths=0,
                                         transform=tf, label=f"HAZ, {part.haz_width * _MM:.1f} mm"
                                         " beyond the fusion faces"), autolim=False)  # fmt: skip
    return -haz


def _tracks(ax: Axes, side: SideCoverage, px_per_mm: float) -> tuple[float, float]:
    """Tracks, gaps, centre lines and sweep numbers; returns the x range drawn [mm]."""
    from matplotlib.collections import LineCollection, PolyCollection

    f = side.footprint
    x = np.asarray(side.track_x, dtype=float)
    v = np.asarray(side.v_levels, dtype=float)
    pitch = np.asarray(side.pitch, dtype=float)
    m = x.shape[0]
    ax.add_collection(PolyCollection(
        list(track_polygons(x, v, f) * _MM), facecolors=TRACK_COLOUR, alpha=0.32, linewidths=0,
        label=f"sweep track, {f * _MM:.1f} mm wide (darker: overlap)", zorder=2,
    ))  # fmt: skip
    span_px = (float(x.max() - x.min()) + f) * _MM * px_per_mm
    if span_px / max(m, 1) >= _CENTRE_PX:  # centre lines while they do not fill the map
        centres = np.stack([x * _MM, np.broadcast_to(v * _MM, x.shape)], axis=-1)
        ax.add_collection(LineCollection(list(centres), colors=TRACK_COLOUR, linewidths=0.6,
                                         zorder=2.5))  # fmt: skip
    x_hi = float(x.max() + 0.5 * f) * _MM
    closing = pitch.shape[0] == m and m > 1
    if closing:  # the first sweep again, one turn on
        again = (x[-1] + pitch[-1]) * _MM
        ax.plot(again, v * _MM, color=TRACK_COLOUR, lw=0.9, ls="--", zorder=2.5,
                label="sweep 0 again, after the full turn")  # fmt: skip
        x_hi = max(x_hi, float(again.max()) + 0.5 * f * _MM)
    pairs, gaps = gap_polygons(x, pitch, v, f)
    if pairs.size:
        ax.add_collection(PolyCollection(
            list(gaps * _MM), facecolors=GAP_COLOUR, edgecolors="none", linewidths=0, zorder=4,
            label="gap, unexamined (pitch > footprint)",
        ))  # fmt: skip
        widest = np.argmax(pitch[pairs], axis=-1)
        mid = x[pairs, widest] + 0.5 * pitch[pairs, widest]
        ax.plot(mid * _MM, np.full(mid.shape, 1.0), "v", color=GAP_COLOUR, ms=5, clip_on=False,
                transform=ax.get_xaxis_transform(), zorder=5)  # fmt: skip
    step = _label_step(m, (x_hi - float(x.min()) * _MM) * px_per_mm)
    top = float(v.max()) * _MM
    for k in range(0, m, step):
        ax.text(x[k, -1] * _MM, top, f" {k}", rotation=90, ha="center", va="bottom",
                fontsize=7, color="#333333", zorder=5)  # fmt: skip
    return float(x.min() - 0.5 * f) * _MM, x_hi


def _line_scan(ax: Axes, side: SideCoverage) -> tuple[float, float]:
    """A simple plan: its one track along ``u`` at ``v`` = the offset, and its stations."""
    u = np.asarray(side.u, dtype=float) * _MM
    v = np.asarray(side.band, dtype=float)[:, 0] * _MM
    ax.plot(u, v, color=TRACK_COLOUR, lw=1.5, zorder=3, label="probe line (index point)")
    ax.plot(u, v, "o", color=TRACK_COLOUR, ms=2.5, zorder=3, label=f"stations ({u.size})")
    pad = max(0.02 * float(u.max() - u.min()), 1.0)
    return float(u.min()) - pad, float(u.max()) + pad


def _check(side: SideCoverage) -> None:
    x = np.asarray(side.track_x)
    nv = np.asarray(side.v_levels).size
    if np.asarray(side.u).size == 0:
        raise InputError(f"coverage map: side {side.side!r} has no stations")
    if nv and (x.ndim != 2 or x.shape != (side.stations, nv)):
        raise InputError(f"coverage map: track_x has shape {x.shape}, expected "
                         f"({side.stations}, {nv}) (stations, v levels)")  # fmt: skip
    p = np.asarray(side.pitch)
    if nv and (p.ndim != 2 or p.shape[1] != nv or p.shape[0] not in (x.shape[0] - 1, x.shape[0])):
        raise InputError(f"coverage map: pitch has shape {p.shape}, expected ({side.stations - 1}"
                         f" or {side.stations}, {nv}) (adjacent pairs, v levels)")  # fmt: skip


def coverage_map_figure(side: SideCoverage, *, part: PartSpec | None = None) -> Figure:
    """The coverage map of one side: probe tracks and unexamined gaps in weld coordinates.

    Each sweep's track is a semi-transparent band ``footprint`` wide centred on its
    ``track_x`` line over the side's ``v`` levels; the strip between two adjacent tracks
    further apart than the footprint is filled red and marked by a red triangle above the map
    (so a gap narrower than a pixel is still seen). Sweeps are numbered from 0 (every one, or
    every n-th when they would crowd); a full turn also shows the first sweep again after the
    last (dashed) and the closing gap. Marked: the datum ``u = 0``, the travel direction, the
    weld centreline ``v = 0`` and, with ``part``, the weld cap and the HAZ beside it. A simple
    plan (no ``v`` levels) shows its probe line at the offset and its stations.

    Parameters
    ----------
    side : SideCoverage
    part : PartSpec, optional
        The weld joint, for the cap and HAZ bands.

    Returns
    -------
    matplotlib.figure.Figure
        14 x 6 inches; ``fig.axes[0]`` is the map, in mm.

    Raises
    ------
    InputError
        If the side has no stations or its ``track_x`` does not match its stations and levels.
    """
    _check(side)
    fig = new_figure(figsize=(14, 6))
    ax = fig.subplots()
    fig.subplots_adjust(**vars(COVERAGE_MAP_LAYOUT))
    width_px = ax.get_position().width * fig.get_figwidth() * fig.dpi
    v_low = _weld_bands(ax, part)
    if np.asarray(side.v_levels).size:
        x = np.asarray(side.track_x, dtype=float)
        span_mm = max(float(x.max() - x.min()) + 2 * side.footprint, 1e-6) * _MM
        x0, x1 = _tracks(ax, side, width_px / span_mm)
        v_top = float(np.max(side.v_levels)) * _MM
    else:
        x0, x1 = _line_scan(ax, side)
        v_top = float(np.max(side.band)) * _MM
    pad = 0.04 * (x1 - x0)
    ax.set_xlim(x0 - pad, x1 + pad)
    v_span = max(v_top - v_low, 1.0)
    ax.set_ylim(v_low - 0.05 * v_span, v_top + 0.14 * v_span)  # room for the sweep numbers
    ax.axvline(0.0, color="#6a3d9a", lw=1.2, ls="-.", zorder=3,
               label="datum u = 0 (the first foot)")  # fmt: skip
    ax.annotate("", xy=(0.99, -0.085), xytext=(0.86, -0.085), xycoords="axes fraction",
                arrowprops={"arrowstyle": "-|>", "color": "k", "lw": 1.3})  # fmt: skip
    ax.text(0.85, -0.085, "travel direction", transform=ax.transAxes, ha="right",
            va="center", fontsize=9)  # fmt: skip
    ax.set_title(_title(side), fontsize=11)
    if np.asarray(side.v_levels).size:
        ax.set_xlabel("x: position along the weld (u at v = 0, cumulative pitch beyond) [mm]")
    else:
        ax.set_xlabel("u: position along the weld [mm]")
    ax.set_ylabel("v: distance from the weld line [mm]")
    ax.grid(alpha=0.25)
    in_view_ticks(ax)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.005, 1.0))
    return fig


def write_coverage_map(side: SideCoverage, path: str | os.PathLike[str], *,
                       part: PartSpec | None = None) -> Path:  # fmt: skip
    """Write :func:`coverage_map_figure` of ``side`` as a PNG file (atomically); returns the
    path (1540 x 660 pixels)."""
    return save_figure(coverage_map_figure(side, part=part), path)
