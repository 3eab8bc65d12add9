"""The page's time plots: joint motion with its limits, and the singularity margins and tilt.

Plotly figures as plain dicts. Each series is decimated to :data:`COLUMNS` pixel columns
(:func:`~pipescan.plotting.decimate.decimate_series`: per column its smallest and largest
sample), so every peak and every crossing of a limit is drawn while the page stays light.
Approach and retract moves are shaded; limits and thresholds are dashed red lines (a limit
far outside the motion is named in the plot's title instead of drawn).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from pipescan.io.config import key_of
from pipescan.plotting.decimate import decimate_series
from pipescan.plotting.kinds import KIND_COLOURS
from pipescan.plotting.page.data import values
from pipescan.plotting.series import LIMIT_COLOUR, move_spans

if TYPE_CHECKING:  # pragma: no cover
    from pipescan.planning.planner import Plan

__all__ = ["COLUMNS", "joints_chart", "margins_chart"]

#: Pixel columns a time series is decimated to (a plot up to this wide shows every peak).
COLUMNS = 1500
_LINE = "#1f77b4"
_JOINTS = ("\u03b8\u2081", "\u03b8\u2082", "d\u2083", "\u03b8\u2084")
_QUANTITIES = ("position", "speed", "acceleration")
Figure = dict[str, object]


def _axis(n: int, letter: str) -> str:
    """Plotly's name of the n-th axis (from 1) in traces (``x``, ``x2``...)."""
    return letter if n == 1 else f"{letter}{n}"


def _shading(plan: Plan, axes: int) -> list[dict[str, object]]:
    """A light band behind each approach and retract move, in each of ``axes`` subplots."""
    shapes: list[dict[str, object]] = []
    for t0, t1, kind in move_spans(plan.trajectory):
        for n in range(1, axes + 1):
            shapes.append({"type": "rect", "xref": _axis(n, "x"), "yref": f"{_axis(n, 'y')} domain",
                           "x0": t0, "x1": t1, "y0": 0, "y1": 1, "line": {"width": 0},
                           "fillcolor": KIND_COLOURS[kind], "opacity": 0.12,
                           "layer": "below"})  # fmt: skip
    return shapes


def _line(
    t: NDArray[np.float64],
    y: NDArray[np.float64],
    n: int,
    name: str,
    *,
    colour: str = _LINE,
    legend: bool = False,
    dash: str | None = None,
) -> Figure:
    line: dict[str, object] = {"color": colour, "width": 1.2}
    if dash:
        line["dash"] = dash
    return {"type": "scatter", "mode": "lines", "name": name, "x": values(t), "y": values(y),
            "xaxis": _axis(n, "x"), "yaxis": _axis(n, "y"), "line": line,
            "showlegend": legend, "hoverinfo": "x+y+name"}  # fmt: skip


def _limit(t_span: tuple[float, float], value: float, n: int, name: str, legend: bool) -> Figure:
    t = np.array(t_span)
    return _line(t, np.full(2, value), n, name, colour=LIMIT_COLOUR, legend=legend, dash="dash")


def _drawn_limits(y: NDArray[np.float64], limits: tuple[float, float]) -> tuple[list[float], str]:
    """The limits to draw (within 0.8 of the range of ``y`` beyond it), and a note on the rest."""
    finite = y[np.isfinite(y)]
    lo, hi = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 0.0)
    span = max(hi - lo, 1e-9)
    drawn = [v for v in limits if lo - 0.8 * span <= v <= hi + 0.8 * span]
    off = [v for v in limits if v not in drawn]
    if not off:
        return drawn, ""
    if len(off) == 2 and math.isclose(off[0], -off[1]):
        return drawn, f" (limits \u00b1{abs(off[0]):.3g}, off scale)"
    return drawn, " (limit " + ", ".join(f"{v:.3g}" for v in off) + ", off scale)"


def joints_chart(plan: Plan) -> Figure:
    """Joint positions, speeds and accelerations against time: 4 rows (joints) x 3 columns.

    Angles in degrees (deg, deg/s, deg/s^2), ``d3`` in metres; the limits dashed.
    """
    traj = plan.trajectory
    lim = plan.manipulator.limits
    t = np.asarray(traj.t)
    span = (float(t[0]), float(t[-1]))
    scales = np.array([180.0 / math.pi, 180.0 / math.pi, 1.0, 180.0 / math.pi])
    data: list[Figure] = []
    layout: dict[str, object] = {}
    for c, arr in enumerate((traj.q, traj.dq, traj.ddq)):
        # per joint its own kept times: tt and yy both (m, 4)
        tt, yy = decimate_series(t, np.asarray(arr) * scales, COLUMNS, axis=0)
        for j in range(4):
            n = 3 * j + c + 1
            bounds = ((float(lim.position_min[j]), float(lim.position_max[j])),
                      (-float(lim.velocity[j]), float(lim.velocity[j])),
                      (-float(lim.acceleration[j]), float(lim.acceleration[j])))[c]  # fmt: skip
            scaled = (bounds[0] * scales[j], bounds[1] * scales[j])
            drawn, note = _drawn_limits(yy[:, j], scaled)
            name = f"{_JOINTS[j]} {_QUANTITIES[c]}"
            data.append(_line(tt[:, j], yy[:, j], n, name, legend=n == 1))
            for v in drawn:
                data.append(
                    _limit(
                        span,
                        v,
                        n,
                        "joint limit",
                        legend=not any(
                            d.get("name") == "joint limit" and d.get("showlegend") for d in data
                        ),
                    )
                )
            base = "deg" if j != 2 else "m"
            unit = (base, f"{base}/s", f"{base}/s\u00b2")[c]
            layout[f"yaxis{n if n > 1 else ''}"] = {
                "title": {"text": f"{_JOINTS[j]} [{unit}]{note}", "font": {"size": 10}}
            }
            layout[f"xaxis{n if n > 1 else ''}"] = {"matches": "x", "showticklabels": j == 3,
                                                    **({"title": {"text": "time t [s]"}}
                                                       if j == 3 else {})}  # fmt: skip
    annotations = [{"text": q.capitalize(), "xref": "paper", "yref": "paper", "x": (c + 0.5) / 3,
                    "y": 1.04, "showarrow": False, "font": {"size": 13}}
                   for c, q in enumerate(_QUANTITIES)]  # fmt: skip
    layout.update({"grid": {"rows": 4, "columns": 3, "pattern": "independent"},
                   "shapes": _shading(plan, 12), "annotations": annotations, "height": 820,
                   "margin": {"l": 60, "r": 20, "t": 50, "b": 50},
                   "legend": {"orientation": "h", "y": -0.08}})  # fmt: skip
    return {"data": data, "layout": layout}


def margins_chart(plan: Plan) -> Figure:
    """Singularity margins ``|d3|``, ``|rho|``, the task-space distances to the singular
    varieties, and the probe tilt, against time, with the plan's thresholds."""
    from pipescan.kinematics.singularity import distance_to_type1, distance_to_type2, joint_margins

    traj = plan.trajectory
    design = plan.manipulator.design
    checks = plan.config.checks
    t = np.asarray(traj.t)
    span = (float(t[0]), float(t[-1]))
    d3, rho = (np.abs(np.asarray(a)) for a in joint_margins(design, np.asarray(traj.q)))
    x = np.asarray(traj.x)
    rows = [
        [("type-2 margin |d\u2083|", d3, "#1f77b4")],
        [("type-1 margin |\u03c1|", rho, "#1f77b4")],
        [("distance to the type-1 cylinder", np.asarray(distance_to_type1(design, x)), "#e377c2"),
         ("distance to the type-2 circle", np.asarray(distance_to_type2(design, x)), "#8c564b")],
        [("probe tilt", np.degrees(np.asarray(traj.tilt)), "#2ca02c")],
    ]  # fmt: skip
    thresholds = [("min_d3", checks.min_d3, "m"), ("min_rho", checks.min_rho, "m"), None,
                  ("tilt_limit_deg", checks.tilt_limit_deg, "deg")]  # fmt: skip
    titles = ("|d\u2083| [m]", "|\u03c1| [m]", "distance [m]", "tilt [deg]")
    data: list[Figure] = []
    layout: dict[str, object] = {}
    for r, (series, thr) in enumerate(zip(rows, thresholds, strict=True)):
        n = r + 1
        for name, y, colour in series:
            tt, yy = decimate_series(t, y, COLUMNS)
            data.append(_line(tt, yy, n, name, colour=colour, legend=True))
        if thr is not None:
            key, value, unit = thr
            data.append(_limit(span, value, n, f"{key_of('ChecksSpec', key)} = {value:g} {unit}",
                               legend=True))  # fmt: skip
        layout[f"yaxis{n if n > 1 else ''}"] = {"title": {"text": titles[r]}, "rangemode": "tozero"}
        layout[f"xaxis{n if n > 1 else ''}"] = {"matches": "x", "showticklabels": r == 3,
                                                **({"title": {"text": "time t [s]"}}
                                                   if r == 3 else {})}  # fmt: skip
    layout.update({"grid": {"rows": 4, "columns": 1, "pattern": "independent"},
                   "shapes": _shading(plan, 4), "height": 760,
                   "margin": {"l": 60, "r": 20, "t": 30, "b": 50}})  # fmt: skip
    return {"data": data, "layout": layout}
