"""The margins picture: singularity margins and probe tilt along the trajectory."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from pipescan.io.config import key_of
from pipescan.plotting.canvas import new_figure
from pipescan.plotting.series import (
    LIMIT_COLOUR,
    Layout,
    hline,
    in_view_ticks,
    move_spans,
    plot_series,
    shade_moves,
    time_axis,
)

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from pipescan.planning.planner import Plan

__all__ = ["MARGINS_LAYOUT", "margins_figure"]

#: Margins of the four rows in the 15 x 10 inch figure: the legends stand right of the plots.
MARGINS_LAYOUT = Layout(left=0.047, right=0.758, bottom=0.059, top=0.91, hspace=0.125)


def _threshold(ax: Axes, parameter: str, value: float, unit: str) -> None:
    """The dashed threshold line of ``ChecksSpec.<parameter>``, named by its config key."""
    label = f"threshold {key_of('ChecksSpec', parameter)} = {value:g} {unit}"
    hline(ax, value, color=LIMIT_COLOUR, lw=1.0, label=label)


def _finish(ax: Axes, ylabel: str) -> None:
    """Y label, y from 0, grid, and the legend outside the axes on the right."""
    ax.set_ylabel(ylabel)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    in_view_ticks(ax)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.005, 1.0))


def _margin_row(
    ax: Axes,
    t: NDArray[np.float64],
    vals: NDArray[np.float64],
    label: str,
    threshold: tuple[str, float],
) -> None:
    """A joint-space margin [m], the threshold ``(key, value)`` and its smallest value marked."""
    unit = "m"
    plot_series(ax, t, vals, color="#1f77b4", lw=1.1, label=label)
    _threshold(ax, *threshold, unit)
    i = int(np.nanargmin(vals))
    mark = f"minimum {vals[i]:.4g} {unit} at t = {t[i]:.1f} s"
    ax.plot(t[i], vals[i], "o", color=LIMIT_COLOUR, ms=4, label=mark)


def margins_figure(plan: Plan) -> Figure:
    """Singularity margins and probe tilt along the path, with the plan's thresholds.

    Rows: ``|d3|`` (type 2) and ``|rho|`` (type 1) in joint space [m], each with its smallest
    value marked; task-space distances to the type-1 cylinder and to the type-2 circle of the
    current ``phi`` [m]; probe tilt [deg]. Long series are drawn decimated to the pixel
    columns of their axes.

    Returns
    -------
    matplotlib.figure.Figure
        15 x 10 inches; ``fig.axes`` are the four rows.

    References
    ----------
    ``det J = -d3 rho`` and the varieties of paper eqs. 15-18.
    """
    from pipescan.kinematics.singularity import distance_to_type1, distance_to_type2, joint_margins

    traj = plan.trajectory
    design = plan.manipulator.design
    checks = plan.config.checks
    t = np.asarray(traj.t)
    d3, rho = (np.asarray(a) for a in joint_margins(design, np.asarray(traj.q)))
    x = np.asarray(traj.x)
    fig = new_figure(figsize=(15, 10))
    axes = fig.subplots(4, 1)
    fig.subplots_adjust(**vars(MARGINS_LAYOUT))
    fig.suptitle("Singularity margins and probe tilt along the trajectory", fontsize=13)
    spans = move_spans(traj)
    for ax in axes:
        shade_moves(ax, spans)
    label0 = "type-2 margin |d\u2083| (prismatic retraction)"
    _margin_row(axes[0], t, d3, label0, ("min_d3", checks.min_d3))
    label1 = "type-1 margin |\u03c1| (radial coordinate)"
    _margin_row(axes[1], t, rho, label1, ("min_rho", checks.min_rho))
    for ax, ylabel in zip(axes[:2], ("|d\u2083| [m]", "|\u03c1| [m]"), strict=True):
        _finish(ax, ylabel)
    label_t1 = "distance to type-1 cylinder X\u00b2 + Y\u00b2 = z\u2096\u00b2"
    plot_series(axes[2], t, distance_to_type1(design, x), color="#e377c2", lw=1.1, label=label_t1)
    label2 = "distance to type-2 circle of the current \u03c6"
    plot_series(axes[2], t, distance_to_type2(design, x), color="#8c564b", lw=1.1, label=label2)
    _finish(axes[2], "task-space distance [m]")
    tilt = np.degrees(np.asarray(traj.tilt))
    label3 = "probe tilt (angle between x\u2091 and the surface normal)"
    plot_series(axes[3], t, tilt, color="#2ca02c", lw=1.1, label=label3)
    _threshold(axes[3], "tilt_limit_deg", checks.tilt_limit_deg, "deg")
    _finish(axes[3], "probe tilt [deg]")
    time_axis(axes, float(t[0]), float(t[-1]))
    axes[3].set_xlabel("time t [s]")
    return fig
