"""The weld cross-section at a station: the wall, the single-V weld and its HAZ, the beams, and
which part of the region of interest (ROI, weld + HAZ) the beams reach.

In the plane across the weld, ``s`` is the distance across the weld (``s > 0`` on the probe's
side) and ``z`` the depth below the outer surface, ``0 <= z <= t``. The covered set of a side is
the union of its two legs (direct and after the back wall) over the index-point band ``[v0,
v1]`` and the beam angles ``[b1, b2]``; both ends of each leg are linear in ``z``, so between
the depths where two ends (or an end and an ROI edge) cross, every covered and every uncovered
piece of the ROI is a trapezoid. The picture draws those trapezoids: its areas are the exact
ones :func:`~pipescan.planning.coverage.volume.volume_coverage` gives. Lengths are drawn in mm.
"""

from __future__ import annotations

import itertools
import os
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import InputError
from pipescan.planning.coverage.volume import (
    crossing_depths,
    joined_intervals,
    roi_half_width,
    volume_coverage,
)
from pipescan.plotting.canvas import new_figure, save_figure
from pipescan.plotting.coverage_map import GAP_COLOUR

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from pipescan.planning.coverage.part import PartSpec, ProbeSpec

__all__ = [
    "COVERED_COLOUR",
    "cross_section_figure",
    "section_pieces",
    "trapezoid_area",
    "write_cross_section",
]

FloatArray = NDArray[np.float64]

#: Fill of the covered part of the ROI (semi-transparent over the weld and HAZ colours).
COVERED_COLOUR = "#2ca02c"
_WALL_COLOUR = "#e6ecf2"
_WELD_COLOUR = "#c8b89a"
_HAZ_COLOUR = "#ffd59e"
_SIDE_COLOURS = ("#1f4e9c", "#7b3294")
_MM = 1e3
#: Size of the figure [in].
_SIZE = (14.0, 8.0)


def _merge(lo: FloatArray, hi: FloatArray, tol: float) -> list[tuple[int, int]]:
    """Merge intervals ``[lo, hi]`` (n,) at one depth: ``(first, reach)`` index pairs, the
    interval whose start begins each merged piece and the one whose end closes it."""
    keep = [i for i in np.argsort(lo, kind="stable") if hi[i] - lo[i] > tol]
    pieces: list[tuple[int, int]] = []
    for i in keep:
        if pieces and lo[i] <= hi[pieces[-1][1]] + tol:
            first, reach = pieces[-1]
            pieces[-1] = (first, i if hi[i] > hi[reach] else reach)
        else:
            pieces.append((int(i), int(i)))
    return pieces


def section_pieces(
    part: PartSpec,
    thickness: float,
    angles: tuple[float, float],
    band: ArrayLike,
    other_band: ArrayLike | None = None,
) -> tuple[FloatArray, FloatArray]:
    """The covered and the uncovered parts of the ROI at one station, as trapezoids.

    Parameters
    ----------
    part : PartSpec
    thickness : float [m]
        Wall thickness ``t`` under the probe.
    angles : (b1, b2) [rad]
        The beam angles from the surface normal, ``b1 <= b2``.
    band : array_like, shape (2,) [m]
        ``[v0, v1]`` of the index point.
    other_band : array_like, shape (2,), optional
        The other side's band (its covered set mirrored, ``s -> -s``, and joined).

    Returns
    -------
    covered, uncovered : ndarray, shape (n, 4, 2) [m]
        Trapezoids ``(s, z)``: at the top of a depth slab the left and right ends, then the
        same at its bottom. Together they tile the ROI; the covered ones' area over the ROI's
        is the station's volume coverage.
    """
    t = float(thickness)
    b = np.asarray(band, dtype=float)
    o = None if other_band is None else np.asarray(other_band, dtype=float)
    knots = np.unique(crossing_depths(part, t, angles, b, o)[0])
    tol = 1e-9 * t
    covered: list[FloatArray] = []
    uncovered: list[FloatArray] = []
    for za, zb in itertools.pairwise(knots):
        z = np.array([za, 0.5 * (za + zb), zb])
        h = roi_half_width(part, t, z)[:, None]
        cut = np.clip(joined_intervals(t, angles, b, z, o), -h[..., None], h[..., None])
        lo, hi = cut[..., 0], cut[..., 1]  # (3, n): top, middle, bottom of the slab
        start = -h[:, 0]
        for first, reach in _merge(lo[1], hi[1], tol):
            _add(uncovered, za, zb, start, lo[:, first], tol)
            _add(covered, za, zb, lo[:, first], hi[:, reach], tol)
            start = hi[:, reach]
        _add(uncovered, za, zb, start, h[:, 0], tol)
    empty = np.zeros((0, 4, 2))
    return (np.array(covered) if covered else empty, np.array(uncovered) if uncovered else empty)


def _add(out: list[FloatArray], za: float, zb: float, left: FloatArray, right: FloatArray,
         tol: float) -> None:  # fmt: skip
    """Append the trapezoid between ``left`` and ``right`` (top, middle, bottom) if not empty."""
    if right[1] - left[1] > tol:
        out.append(np.array([[left[0], za], [right[0], za], [right[2], zb], [left[2], zb]]))


def trapezoid_area(pieces: FloatArray) -> float:
    """Total area of trapezoids ``(n, 4, 2)`` as :func:`section_pieces` gives them [m^2]."""
    p = np.asarray(pieces, dtype=float)
    if p.size == 0:
        return 0.0
    top = p[:, 1, 0] - p[:, 0, 0]
    bottom = p[:, 2, 0] - p[:, 3, 0]
    return float(np.sum(0.5 * (top + bottom) * (p[:, 2, 1] - p[:, 0, 1])))


def _check_band(name: str, band: ArrayLike) -> FloatArray:
    b = np.asarray(band, dtype=float)
    if b.shape != (2,) or not np.all(np.isfinite(b)) or b[0] > b[1]:
        raise InputError(f"cross section: {name} = {np.asarray(band).tolist()!r}: must be two "
                         "finite numbers [v0, v1] with v0 <= v1 (m)")  # fmt: skip
    return b


def _weld(ax: Axes, part: PartSpec, t: float, s_range: tuple[float, float]) -> None:
    """Wall, weld metal with its cap, HAZ on both sides and the ROI outline, in mm."""
    from matplotlib.patches import Polygon, Rectangle

    w, g, e = part.cap_width * _MM / 2, part.root_gap * _MM / 2, part.haz_width * _MM
    tm = t * _MM
    ax.add_patch(Rectangle((s_range[0], 0.0), s_range[1] - s_range[0], tm, fc=_WALL_COLOUR,
                           ec="#556677", lw=1.0, label="pipe wall"))  # fmt: skip
    s = np.linspace(-w, w, 41)
    cap = -part.cap_height * _MM * (1.0 - (s / w) ** 2)
    weld = np.concatenate([np.stack([s, cap], -1), [[g, tm], [-g, tm]]])
    ax.add_patch(Polygon(weld, closed=True, fc=_WELD_COLOUR, ec="#6b5a3e", lw=1.0,
                         label="weld metal (single V, cap on top)"))  # fmt: skip
    if e > 0:
        for sign in (-1.0, 1.0):
            haz = sign * np.array([[w, 0.0], [w + e, 0.0], [g + e, tm], [g, tm]])
            haz[:, 1] = np.abs(haz[:, 1])
            ax.add_patch(Polygon(haz, closed=True, fc=_HAZ_COLOUR, ec="none",
                                 label="HAZ" if sign > 0 else None))  # fmt: skip
    for sign in (-1.0, 1.0):  # the fusion faces, over the coverage shading
        ax.plot([sign * w, sign * g], [0.0, tm], color="#6b5a3e", lw=1.0, zorder=6)
    roi = np.array([[-(w + e), 0.0], [w + e, 0.0], [g + e, tm], [-(g + e), tm]])
    ax.add_patch(Polygon(roi, closed=True, fc="none", ec="k", lw=1.4, ls="--", zorder=6,
                         label="region of interest (weld + HAZ)"))  # fmt: skip


def _coverage(ax: Axes, covered: FloatArray, uncovered: FloatArray) -> None:
    from matplotlib.collections import PolyCollection

    ax.add_collection(PolyCollection(list(covered * _MM), facecolors=COVERED_COLOUR, alpha=0.5,
                                     edgecolors="none", zorder=4,
                                     label="covered by the beams"))  # fmt: skip
    if len(uncovered):
        ax.add_collection(PolyCollection(list(uncovered * _MM), facecolors=GAP_COLOUR,
                                         edgecolors=GAP_COLOUR, linewidths=0.3, zorder=5,
                                         label="not covered"))  # fmt: skip


def _beams(ax: Axes, probe: ProbeSpec, t: float, band: FloatArray, sign: float, colour: str,
           name: str) -> None:  # fmt: skip
    """The extreme rays, mirrored by ``sign``: from ``v0`` at ``b2`` and from ``v1`` at ``b1``
    (the edges of the covered set; leg 1 solid, leg 2 dashed), the index points with their
    angles, and the wedges (length to scale, height drawn as a third of it)."""
    from matplotlib.patches import Rectangle

    tm = t * _MM
    b1, b2 = probe.angle_range
    degs = f"{np.degrees(b2):.4g} and {np.degrees(b1):.4g}" if b1 != b2 else f"{np.degrees(b1):.4g}"
    for j, (v, a) in enumerate(zip(band * _MM, (b2, b1), strict=True)):
        foot, back = v - tm * np.tan(a), v - 2 * tm * np.tan(a)
        ax.plot(
            sign * np.array([v, foot]),
            [0.0, tm],
            color=colour,
            lw=1.2,
            zorder=7,
            label=f"{name}: leg 1, from v0 and v1 at {degs} deg" if j == 0 else None,
        )
        ax.plot(
            sign * np.array([foot, back]),
            [tm, 0.0],
            color=colour,
            lw=1.2,
            ls="--",
            zorder=7,
            label=f"{name}: leg 2 (after the back wall)" if j == 0 else None,
        )
        ax.text(sign * (v - 0.3 * tm * np.tan(a)) + sign * 1.0, 0.3 * tm,
                f"{np.degrees(a):.4g}\u00b0", color=colour, fontsize=8, clip_on=True,
                ha="left" if sign > 0 else "right", va="center", zorder=8)  # fmt: skip
        front = v - probe.index_to_front * _MM
        length = probe.wedge_length * _MM
        x0 = sign * front if sign > 0 else sign * (front + length)
        ax.add_patch(Rectangle((x0, -length / 3), length, length / 3, fc="none", ec=colour,
                               lw=0.9, ls=":", zorder=7))  # fmt: skip
        ax.plot(sign * v, 0.0, marker="v", color=colour, ms=7, zorder=8)
        ax.text(sign * v, -length / 3, f"v{j} = {v:.1f}", ha="center", va="bottom",
                fontsize=8, color=colour, clip_on=True)  # fmt: skip


def _extent(part: PartSpec, probe: ProbeSpec, t: float, bands: list[tuple[FloatArray, float]]
            ) -> tuple[float, float]:  # fmt: skip
    """The ``s`` range [mm] holding the weld, the wedges and every ray drawn."""
    tan = np.tan(np.asarray(probe.angle_range)[::-1])  # v0 at b2, v1 at b1
    half = roi_half_width(part, t, 0.0).item() * _MM
    xs = [-half, half]
    for band, sign in bands:
        pts = np.concatenate([band, band - probe.index_to_front + probe.wedge_length,
                              band - 2 * t * tan])  # fmt: skip
        xs += list(sign * pts * _MM)
    pad = 0.04 * (max(xs) - min(xs))
    return min(xs) - pad, max(xs) + pad


def _panel(
    ax: Axes,
    part: PartSpec,
    probe: ProbeSpec,
    t: float,
    pieces: tuple[FloatArray, FloatArray],
    bands: list[tuple[FloatArray, float]],
    s_range: tuple[float, float],
) -> None:
    """One view of the section: weld, coverage, beams, in mm, depth downward, equal scale."""
    _weld(ax, part, t, s_range)
    _coverage(ax, pieces[0], pieces[1])
    for i, (band, sign) in enumerate(bands):
        name = "probe side" if sign > 0 else "other side (mirrored)"
        _beams(ax, probe, t, band, sign, _SIDE_COLOURS[i], name)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("s: distance across the weld (probe side > 0) [mm]")
    ax.set_ylabel("z: depth [mm]")


def cross_section_figure(
    part: PartSpec,
    probe: ProbeSpec,
    thickness: float,
    band: ArrayLike,
    *,
    other_band: ArrayLike | None = None,
    title: str | None = None,
) -> Figure:
    """The weld and HAZ cross-section at a station, with what the beams cover of it.

    Top, the whole section: the wall (depth downward), the single-V weld with its cap, the HAZ
    beyond each fusion face, the ROI outline (dashed), the extreme rays (the band's ends ``v0``,
    ``v1`` at the beam angles ``b1``, ``b2``; leg 1 solid down to the back wall, leg 2 dashed
    back up), the index points and the wedges; with ``other_band``, the other side's rays
    mirrored. Below, the ROI close up. The covered part of the ROI is shaded green, the part no
    beam reaches red. The title gives the volume coverage (the covered fraction of the ROI's
    area).

    Parameters
    ----------
    part : PartSpec
    probe : ProbeSpec
        Its beam angles, index-to-front distance and wedge length are drawn.
    thickness : float [m]
        Wall thickness ``t`` under the probe (the run or the branch pipe's), > 0.
    band : array_like, shape (2,) [m]
        ``[v0, v1]`` of the index point at the station.
    other_band : array_like, shape (2,), optional
        The other side's band at the paired station, for a two-sided plan.
    title : str, optional
        First title line (for example the side and the station); the second gives the
        coverage.

    Returns
    -------
    matplotlib.figure.Figure
        14 x 8 inches; ``fig.axes`` are the whole section and the close-up, in mm.

    Raises
    ------
    InputError
        If ``thickness`` is not > 0 or a band is not ``[v0, v1]`` with ``v0 <= v1``.
    """
    t = float(thickness)
    if not np.isfinite(t) or t <= 0.0:
        raise InputError(f"cross section: thickness = {thickness!r}: must be > 0 m")
    b = _check_band("band", band)
    o = None if other_band is None else _check_band("other_band", other_band)
    angles = probe.angle_range
    frac = float(volume_coverage(part, t, angles, b[None], None if o is None else o[None])[0])
    pieces = section_pieces(part, t, angles, b, o)
    bands = [(b, 1.0)] + ([] if o is None else [(o, -1.0)])
    s_range = _extent(part, probe, t, bands)
    z_range = (t * _MM * 1.06, -probe.wedge_length * _MM / 3 * 1.3)
    fig = new_figure(figsize=_SIZE)
    top, zoom = _layout(fig, s_range, z_range)
    _panel(top, part, probe, t, pieces, bands, s_range)
    top.set_xlim(*s_range)
    top.set_ylim(*z_range)
    half = roi_half_width(part, t, 0.0).item() * _MM
    _panel(zoom, part, probe, t, pieces, bands, s_range)
    zoom.set_xlim(-1.35 * half, 1.35 * half)
    zoom.set_ylim(t * _MM * 1.04, -max(part.cap_height * _MM, 0.0) - 0.06 * t * _MM)
    zoom.set_title("the region of interest close up", fontsize=10)
    for ax in (top, zoom):
        ax.grid(alpha=0.2)
    _notes(zoom, part, t, frac)
    handles, labels = top.get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper left", fontsize=9,
               bbox_to_anchor=(0.63, zoom.get_position().y1 + 0.04))  # fmt: skip
    angle_text = " to ".join(f"{np.degrees(a):.4g}" for a in sorted(set(angles)))
    sides = "" if o is None else f"; other side v = {o[0] * _MM:.1f} to {o[1] * _MM:.1f} mm"
    second = (f"volume coverage {frac * 100:.1f} % of the weld + HAZ; beam {angle_text} deg, "
              f"t = {t * _MM:.1f} mm, index point v = {b[0] * _MM:.1f} to {b[1] * _MM:.1f} mm"
              f"{sides}")  # fmt: skip
    fig.suptitle(f"{title or 'Weld and HAZ cross-section'}\n{second}", fontsize=11, y=0.98)
    return fig


def _layout(fig: Figure, s_range: tuple[float, float], z_range: tuple[float, float]
            ) -> tuple[Axes, Axes]:  # fmt: skip
    """The whole section across the top, as tall as its equal scale makes it (up to 3 in),
    and the close-up below on the left, the legend beside it."""
    width_in, height_in = _SIZE
    h = min(0.92 * width_in * abs(z_range[0] - z_range[1]) / (s_range[1] - s_range[0]), 3.0)
    top_y = 0.895 - h / height_in
    top = fig.add_axes((0.06, top_y, 0.92, h / height_in))
    zoom = fig.add_axes((0.06, 0.075, 0.53, top_y - 0.075 - 0.105))
    zoom.set_anchor("W")
    return top, zoom


def _notes(ax: Axes, part: PartSpec, t: float, frac: float) -> None:
    """The joint's dimensions and the covered fraction, on the close-up."""
    text = (f"cap width w = {part.cap_width * _MM:.1f} mm, root gap g = "
            f"{part.root_gap * _MM:.1f} mm,\nHAZ e = {part.haz_width * _MM:.1f} mm, wall t = "
            f"{t * _MM:.1f} mm; covered {frac * 100:.1f} %")  # fmt: skip
    ax.text(1.03, 0.0, text, transform=ax.transAxes, ha="left", va="bottom", fontsize=9)


def write_cross_section(
    part: PartSpec,
    probe: ProbeSpec,
    thickness: float,
    band: ArrayLike,
    path: str | os.PathLike[str],
    *,
    other_band: ArrayLike | None = None,
    title: str | None = None,
) -> Path:
    """Write :func:`cross_section_figure` as a PNG file (atomically); returns the path
    (1540 x 880 pixels)."""
    fig = cross_section_figure(part, probe, thickness, band, other_band=other_band, title=title)
    return save_figure(fig, path)
