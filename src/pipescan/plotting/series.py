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

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.lines import Line2D

    from pipescan.planning.trajectory import Trajectory

__all__ = ["Layout", "limit_lines", "move_spans", "plot_series", "shade_moves"]

_LIMIT_COLOUR = "#d62728"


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
    (line,) = ax.plot(tt, yy, color=color, lw=lw, label=label)
    return line, yy


def move_spans(traj: Trajectory) -> list[tuple[float, float, SegmentKind]]:
    """Start and end time [s] of each approach and retract move, with its kind."""
    t = np.asarray(traj.t)
    seg = np.asarray(traj.segment)
    starts, ends = segment_runs(traj)
    spans: list[tuple[float, float, SegmentKind]] = []
    for a, b in zip(starts, ends, strict=True):
        kind = traj.kinds[int(seg[a])]
        if kind in (SegmentKind.APPROACH, SegmentKind.RETRACT):
            spans.append((float(t[a]), float(t[min(b, len(t) - 1)]), kind))
    return spans


def shade_moves(ax: Axes, spans: Sequence[tuple[float, float, SegmentKind]]) -> None:
    """Light bands behind the approach and retract moves (from :func:`move_spans`)."""
    for t0, t1, kind in spans:
        ax.axvspan(t0, t1, color=KIND_COLOURS[kind], alpha=0.12, lw=0)


def limit_lines(
    ax: Axes, values: NDArray[np.float64], limits: Sequence[float], unit: str
) -> None:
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
            ax.axhline(lim, color=_LIMIT_COLOUR, ls="--", lw=1.0)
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
        va="bottom", fontsize=7.5, color=_LIMIT_COLOUR,
    )  # fmt: skip
