"""The spacing picture: the achieved spacing error of each gap between sweep feet."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from pipescan.plotting.canvas import new_figure
from pipescan.plotting.series import Layout, hline

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from pipescan.geometry.arclength import Spacing
    from pipescan.planning.planner import Plan

__all__ = ["SPACING_LAYOUT", "spacing_figure"]

#: Margins of the 11 x 5 inch figure: a two-line x label (the closing gap) below.
SPACING_LAYOUT = Layout(left=0.075, right=0.985, bottom=0.157, top=0.90)


def _closing_note(spacing: Spacing) -> str:
    """The closing gap, told under the axis (where it covers no bar), or ``""``."""
    closing = spacing.closing_gap
    if not np.isfinite(closing):
        return ""
    # a full turn closes back on the first foot; a partial span ends short of its end
    where = (
        "last foot back to the first" if spacing.full_turn else "last foot to the end of the span"
    )
    return f"\nclosing gap ({where}): {float(closing) * 1e3:.3f} mm, not a sweep spacing"


def _bars(ax: Axes, heights: NDArray[np.float64], label: str) -> None:
    """Bars 0.8 wide at ``k = 1, 2, ...`` from 0 to ``heights``, like ``Axes.bar``, as one
    artist (``bar`` makes and draws one patch per gap)."""
    from matplotlib.collections import PolyCollection

    k = np.arange(1, heights.size + 1, dtype=float)
    x0, x1 = k - 0.4, k + 0.4
    zero = np.zeros_like(heights)
    verts = np.stack(
        [np.stack([x0, zero], -1), np.stack([x0, heights], -1),
         np.stack([x1, heights], -1), np.stack([x1, zero], -1)], axis=1,
    )  # fmt: skip
    bars = PolyCollection(list(verts), facecolors="#1f77b4", edgecolors="none", linewidths=0,
                          label=label)  # fmt: skip
    bars.sticky_edges.y.append(0.0)  # as bar's: no margin below a baseline at the data's edge
    ax.add_collection(bars)


def spacing_figure(plan: Plan) -> Figure | None:
    """Achieved sweep spacing error (true gap - d) per gap [mm], for meandering scans.

    Returns None when the plan has no sweep spacing (a simple scan).

    Returns
    -------
    matplotlib.figure.Figure or None
        11 x 5 inches.

    References
    ----------
    Paper section 3.1 (spacing accuracy of the arc-length methods).
    """
    spacing = plan.path.spacing
    if spacing is None or np.atleast_1d(spacing.gaps).size == 0:
        return None
    gaps = np.asarray(spacing.gaps, dtype=float)
    d = float(spacing.d)
    err_mm = (gaps - d) * 1e3
    fig = new_figure(figsize=(11, 5))
    ax = fig.subplots()
    fig.subplots_adjust(**vars(SPACING_LAYOUT))
    label = "true gap \u2212 d, between sweeps k\u22121 and k"
    _bars(ax, err_mm, label)
    hline(ax, 0.0, color="k", lw=0.8, ls="-")
    ax.set_title(
        f"Achieved sweep spacing: d = {d * 1e3:.3f} mm, method = {spacing.method.value}, "
        f"max |error| = {spacing.e_abs * 1e3:.3g} mm ({spacing.e_rel_pct:.3g} %)",
        fontsize=11,
        y=1.0,
    )
    ax.set_xlabel("gap number k (along the weld)" + _closing_note(spacing))
    ax.set_ylabel("spacing error (true arc length - d) [mm]")
    ax.grid(alpha=0.3, axis="y")
    ax.legend(fontsize=9)
    ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 3))
    return fig
