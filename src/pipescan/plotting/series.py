"""What the pictures against time share: decimated lines, shaded moves, limit lines."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.planning.segments import SegmentKind
from pipescan.plotting.canvas import axes_columns
from pipescan.plotting.decimate import decimate_series
from pipescan.plotting.kinds import KIND_COLOURS, segment_runs
from pipescan.plotting.ticks import in_view_locator

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.lines import Line2D

    from pipescan.planning.trajectory import Trajectory

__all__ = [
    "LIMIT_COLOUR",
    "Layout",
    "draw_decimated",
    "hline",
    "in_view_ticks",
    "limit_lines",
    "move_spans",
    "plot_series",
    "shade_moves",
    "time_axis",
]

#: Colour of limit and threshold lines.
LIMIT_COLOUR = "#d62728"


@dataclass(frozen=True)
class Layout:
    """Fixed margins of a figure, as fractions of its size (``Figure.subplots_adjust``).

    Fixed for each picture, with room for its labels and tick labels of up to about seven
    characters, instead of measuring every text on each draw (``tight_layout``).
    """

    left: float
    right: float
    bottom: float
    top: float
    wspace: float = 0.2
    hspace: float = 0.2


def in_view_ticks(ax: Axes) -> None:
    """Give both axes of ``ax`` the default ticks, only those inside the view."""
    ax.xaxis.set_major_locator(in_view_locator())
    ax.yaxis.set_major_locator(in_view_locator())


def time_axis(
    axes: Sequence[Axes], t0: float, t1: float, *, grid_alpha: float = 0.3
) -> None:
    """One time range on a column of axes, as ``sharex`` gives it, with fewer artists.

    The range is what autoscaling gives data from ``t0`` to ``t1``: widened if empty, then
    by the ``axes.xmargin`` margins. The bottom axes has the time ticks and their labels
    (those inside the view). The others draw the same ticks without labels: their grid lines
    as ``Axes.grid`` draws them and their tick marks as the axis draws them, each set as one
    artist, instead of a tick object (two lines, a grid line and two texts) per tick and
    axes. For axes with a grid (``Axes.grid``), once they have their final position.

    Parameters
    ----------
    axes : sequence of Axes
        The plots of one column, top to bottom.
    t0, t1 : float
        First and last time of the data [s].
    grid_alpha : float
        Opacity of the grid lines, as given to ``Axes.grid``.
    """
    from matplotlib import rcParams
    from matplotlib.collections import LineCollection
    from matplotlib.lines import Line2D
    from matplotlib.markers import TICKDOWN, TICKUP, MarkerStyle
    from matplotlib.ticker import NullLocator

    bottom = axes[-1]
    locator = in_view_locator()
    bottom.xaxis.set_major_locator(locator)
    lo, hi = locator.nonsingular(t0, t1)  # as autoscaling does, then the margins
    margin = float(rcParams["axes.xmargin"]) * (hi - lo)
    for ax in axes:
        ax.set_xlim(lo - margin, hi + margin)
    locs = np.asarray(bottom.xaxis.get_majorticklocs(), dtype=float)
    colour = rcParams["xtick.color"]
    mark = MarkerStyle(TICKUP if rcParams["xtick.direction"] == "in" else TICKDOWN)
    for ax in axes[:-1]:
        ax.xaxis.set_major_locator(NullLocator())
        grid = LineCollection(
            [[(x, 0.0), (x, 1.0)] for x in locs], colors=rcParams["grid.color"],
            linewidths=rcParams["grid.linewidth"], linestyles=rcParams["grid.linestyle"],
            alpha=grid_alpha, transform=ax.get_xaxis_transform(), zorder=ax.xaxis.get_zorder(),
        )  # fmt: skip
        ax.add_collection(grid, autolim=False)
        marks = Line2D(
            locs, np.zeros_like(locs), linestyle="none", marker=mark,
            color=colour, markeredgecolor=colour, markersize=rcParams["xtick.major.size"],
            markeredgewidth=rcParams["xtick.major.width"], transform=ax.get_xaxis_transform(),
            zorder=ax.xaxis.get_zorder(),
        )  # fmt: skip
        ax.add_artist(marks)
        marks.set_clip_on(False)


def plot_series(
    ax: Axes, t: ArrayLike, y: ArrayLike, *, color: str, lw: float, label: str | None = None
) -> tuple[Line2D, NDArray[np.float64]]:
    """Draw ``y`` (n,) against ``t`` (n,) decimated to the pixel columns of ``ax``.

    The line goes through the minimum and maximum of each pixel column in time order (see
    :func:`pipescan.plotting.decimate.decimate_series`), so it fills the same pixels as the
    full series. The axes must already have their final position. Returns the line and the
    values drawn (which have the series' extremes).
    """
    tt, yy = decimate_series(t, y, axes_columns(ax))
    return draw_decimated(ax, tt, yy, color=color, lw=lw, label=label), yy


def draw_decimated(
    ax: Axes,
    t: NDArray[np.float64],
    y: NDArray[np.float64],
    *,
    color: str,
    lw: float,
    label: str | None = None,
) -> Line2D:
    """Draw a series already decimated (:func:`decimate_series`); returns the line."""
    (line,) = ax.plot(t, y, color=color, lw=lw, label=label)
    return line


def hline(
    ax: Axes, y: float, *, color: str, lw: float, ls: str = "--", label: str | None = None
) -> Line2D:
    """A horizontal line across ``ax`` at ``y`` (data), like ``axhline``, that widens the
    y range to include ``y`` without autoscaling the axes on the spot."""
    from matplotlib.lines import Line2D

    line = Line2D(
        [0.0, 1.0], [y, y], transform=ax.get_yaxis_transform(), color=color, lw=lw, ls=ls,
        label=label,
    )  # fmt: skip
    ax.add_line(line)
    return line


def move_spans(traj: Trajectory) -> list[tuple[float, float, SegmentKind]]:
    """Start and end time [s] of each run of approach or retract segments, with its kind.

    Consecutive segments of one kind (the joint-space move, the touch-down) form one run.
    """
    t = np.asarray(traj.t)
    seg = np.asarray(traj.segment)
    starts, ends = segment_runs(traj)
    spans: list[tuple[float, float, SegmentKind]] = []
    for a, b in zip(starts, ends, strict=True):
        kind = traj.kinds[int(seg[a])]
        if kind not in (SegmentKind.APPROACH, SegmentKind.RETRACT):
            continue
        t0, t1 = float(t[a]), float(t[min(b, len(t) - 1)])
        if spans and spans[-1][2] is kind and spans[-1][1] == t0:
            t0 = spans.pop()[0]
        spans.append((t0, t1, kind))
    return spans


def shade_moves(ax: Axes, spans: Sequence[tuple[float, float, SegmentKind]]) -> None:
    """Light bands behind the approach and retract moves (from :func:`move_spans`), over the
    whole height of ``ax``; one artist for all of them."""
    from matplotlib.collections import PolyCollection

    if not spans:
        return
    verts = [[(t0, 0.0), (t0, 1.0), (t1, 1.0), (t1, 0.0)] for t0, t1, _ in spans]
    colours = [KIND_COLOURS[kind] for _, _, kind in spans]
    bands = PolyCollection(
        verts, facecolors=colours, alpha=0.12, linewidths=0, transform=ax.get_xaxis_transform()
    )
    ax.add_collection(bands, autolim=False)


def limit_lines(ax: Axes, values: NDArray[np.float64], limits: Sequence[float], unit: str) -> None:
    """Dashed limit lines; a limit far outside ``values`` is named in a note, not drawn.

    A limit is far outside when it lies more than 0.8 of the values' range beyond them.
    """
    finite = values[np.isfinite(values)]
    vmin, vmax = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 0.0)
    span = max(vmax - vmin, 1e-9)
    lo_view, hi_view = vmin - 0.8 * span, vmax + 0.8 * span
    off = []
    for lim in limits:
        if lo_view <= lim <= hi_view:
            hline(ax, lim, color=LIMIT_COLOUR, lw=1.0)
        else:
            off.append(lim)
    if not off:
        return
    if len(off) == 2 and math.isclose(off[0], -off[1]):
        text = f"limits \u00b1{abs(off[0]):.3g}"
    else:
        text = ("limits " if len(off) > 1 else "limit ") + ", ".join(f"{v:.3g}" for v in off)
    ax.text(
        1.0, 1.01, f"{text} {unit} (off scale)", transform=ax.transAxes, ha="right",
        va="bottom", fontsize=7.5, color=LIMIT_COLOUR,
    )  # fmt: skip
