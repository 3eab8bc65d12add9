"""The joints picture: positions, speeds and accelerations against time, with the limits."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from pipescan.planning.segments import SegmentKind
from pipescan.plotting.canvas import axes_columns, new_figure
from pipescan.plotting.decimate import decimate_series
from pipescan.plotting.kinds import KIND_COLOURS
from pipescan.plotting.series import (
    LIMIT_COLOUR,
    Layout,
    draw_decimated,
    in_view_ticks,
    limit_lines,
    move_spans,
    shade_moves,
    time_axis,
)

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from pipescan.kinematics import JointLimits
    from pipescan.planning.planner import Plan

__all__ = ["JOINTS_LAYOUT", "joints_figure"]

#: Margins of the 4 x 3 grid in the 15 x 10 inch figure: the title and the column titles
#: above, the legend below, a y label and tick labels left of each column.
JOINTS_LAYOUT = Layout(left=0.052, right=0.99, bottom=0.091, top=0.902, wspace=0.19, hspace=0.19)

_JOINT_LABELS = ("\u03b8\u2081", "\u03b8\u2082", "d\u2083", "\u03b8\u2084")  # θ₁ θ₂ d₃ θ₄
_TITLES = ("position", "speed", "acceleration")
_LINE = "#1f77b4"


def _bounds(lim: JointLimits, j: int) -> tuple[tuple[float, float], ...]:
    """Lower and upper limits of joint ``j``: position, speed, acceleration."""
    return (
        (float(lim.position_min[j]), float(lim.position_max[j])),
        (-float(lim.velocity[j]), float(lim.velocity[j])),
        (-float(lim.acceleration[j]), float(lim.acceleration[j])),
    )


def _legend(fig: Figure) -> None:
    from matplotlib.lines import Line2D
    from matplotlib.patches import Rectangle

    handles = [
        Line2D([], [], color=_LINE, lw=1.0, label="joint trajectory"),
        Line2D([], [], color=LIMIT_COLOUR, ls="--", lw=1.0, label="joint limit"),
        Rectangle(
            (0, 0), 1, 1, color=KIND_COLOURS[SegmentKind.APPROACH], alpha=0.25, label="approach"
        ),
        Rectangle(
            (0, 0), 1, 1, color=KIND_COLOURS[SegmentKind.RETRACT], alpha=0.25, label="retract"
        ),
    ]
    fig.legend(handles=handles, loc="lower center", ncol=4, fontsize=9, bbox_to_anchor=(0.5, 0.0))


def joints_figure(plan: Plan) -> Figure:
    """Joint positions, speeds and accelerations against time, one row per joint, limits dashed.

    Angles in degrees (deg, deg/s, deg/s^2), ``d3`` in metres (m, m/s, m/s^2). A limit far
    outside the motion is named above its plot instead of drawn; approach and retract are
    shaded. Long series are drawn decimated to the pixel columns of their axes.

    Returns
    -------
    matplotlib.figure.Figure
        15 x 10 inches; ``fig.axes[:12]`` are the plots, row by row.
    """
    traj = plan.trajectory
    lim = plan.manipulator.limits
    t = np.asarray(traj.t)
    fig = new_figure(figsize=(15, 10))
    axes = fig.subplots(4, 3)
    fig.subplots_adjust(**vars(JOINTS_LAYOUT))
    fig.suptitle("Joint positions, speeds and accelerations against time", fontsize=13)
    # every plot is as wide: each quantity's four joints are decimated in one batch, then
    # scaled (a positive scale keeps the extremes where they are)
    scales = np.array([180.0 / math.pi, 180.0 / math.pi, 1.0, 180.0 / math.pi])
    columns = axes_columns(axes[0, 0])
    series = []
    for values in (traj.q, traj.dq, traj.ddq):
        tt, yy = decimate_series(t, values, columns, axis=0)
        series.append((tt.T, (yy * scales).T))
    spans = move_spans(traj)
    for j in range(4):
        revolute = j != 2
        base = "deg" if revolute else "m"
        units = (base, f"{base}/s", f"{base}/s\u00b2")
        for c, bounds in enumerate(_bounds(lim, j)):
            ax: Axes = axes[j, c]
            shade_moves(ax, spans)
            tt, drawn = series[c][0][j], series[c][1][j]
            draw_decimated(ax, tt, drawn, color=_LINE, lw=1.0)
            limit_lines(ax, drawn, [b * scales[j] for b in bounds], units[c])
            ax.set_ylabel(f"{_JOINT_LABELS[j]} {_TITLES[c]} [{units[c]}]", fontsize=9)
            ax.grid(alpha=0.3)
            ax.tick_params(labelsize=8)
            in_view_ticks(ax)
            if j == 0:  # at y = 1: nothing of the axes stands above it to make room for
                ax.set_title(_TITLES[c].capitalize(), fontsize=11, y=1.0)
    for c in range(3):
        time_axis(axes[:, c], float(t[0]), float(t[-1]))
        axes[3, c].set_xlabel("time t [s]")
    _legend(fig)
    return fig
