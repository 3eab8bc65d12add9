"""The map of a reach study: where along the pipe a clamped manipulator's plan passes."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from matplotlib.artist import Artist

from pipescan.plotting.canvas import new_figure, save_figure

__all__ = ["CAUSE_MARKERS", "save_reach_map"]


#: How a failing placement is marked, by the kind of its first cause (others: the last entry).
CAUSE_MARKERS: dict[str, tuple[str, str, str]] = {
    "out_of_reach": ("x", "tab:red", "out of reach"),
    "clearance": ("^", "tab:orange", "clearance"),
    "joint_limit": ("s", "tab:purple", "joint limit"),
    "home": ("v", "tab:brown", "home posture inside the part"),
    "": ("P", "tab:gray", "another cause, or not plannable (reach.csv)"),
}


def _marker(cause: str) -> tuple[str, str, str]:
    return CAUSE_MARKERS.get(cause, CAUSE_MARKERS[""])


def save_reach_map(
    path: str | os.PathLike[str],
    x: Sequence[float],
    ok: Sequence[bool],
    *,
    y: Sequence[float] | None = None,
    own: tuple[float, float | None],
    x_label: str,
    y_label: str = "",
    causes: Sequence[str] | None = None,
    panel: Sequence[float] | None = None,
    panel_label: str = "",
    own_panel: float | None = None,
) -> Path:
    """Write the study's map as a PNG: a green dot where the plan passes, a mark per cause where
    it does not (:data:`CAUSE_MARKERS`).

    Parameters
    ----------
    path : path-like
        The PNG file (written atomically).
    x : sequence of float, shape (n,)
        The clamp position of each placement [m].
    ok : sequence of bool, shape (n,)
        Whether its plan passes.
    y : sequence of float, shape (n,), optional
        A second varied value (the tee's gamma [rad] or a design key); all placements on one
        line without it.
    own : (float, float or None)
        The config's own placement, marked by a black ring (its y None: on the line).
    x_label, y_label : str
        The axes' labels.
    causes : sequence of str, shape (n,), optional
        The kind of each failing placement's first cause (``""`` where it passes).
    panel : sequence of float, shape (n,), optional
        A third varied value (a design key beside the tee's gamma): one panel per value.
    panel_label : str
        Its name, for the panels' titles.
    own_panel : float, optional
        The config's own value of it (its panel carries the ring; None: every panel).
    """
    xs = np.asarray(x, dtype=float)
    ys = np.zeros_like(xs) if y is None else np.asarray(y, dtype=float)
    good = np.asarray(ok, dtype=bool)
    kinds = np.array(["" if c is None else str(c) for c in (causes or [""] * xs.size)])
    values = np.zeros_like(xs) if panel is None else np.asarray(panel, dtype=float)
    levels = np.unique(values)
    cols = min(levels.size, 3)
    rows = -(-levels.size // cols)
    height = (3.0 if y is None else 4.5) if levels.size == 1 else 1.0 + 3.0 * rows
    fig = new_figure(figsize=(7.0 if cols == 1 else 4.2 * cols, height), layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False, sharex=True, sharey=True).ravel()
    handles: dict[str, Artist] = {}
    for ax, level in zip(axes, levels, strict=False):
        here = values == level
        h = ax.scatter(xs[here & good], ys[here & good], s=60, c="tab:green", marker="o")
        handles.setdefault("plan passes", h)
        bad = here & ~good
        for kind in dict.fromkeys(kinds[bad]):
            marker, colour, label = _marker(kind)
            pick = bad & (kinds == kind)
            h = ax.scatter(xs[pick], ys[pick], s=60, c=colour, marker=marker)
            handles.setdefault(f"fails: {label}", h)
        if own_panel is None or panel is None or np.isclose(level, own_panel):
            oy = 0.0 if own[1] is None or y is None else own[1]
            h = ax.scatter([own[0]], [oy], s=220, facecolors="none", edgecolors="black",
                           linewidths=1.5)  # fmt: skip
            handles.setdefault("the config's placement", h)
        ax.set_xlabel(x_label)
        ax.tick_params(labelbottom=True, labelleft=True)  # on every panel, shared or not
        if y is None:
            ax.set_yticks([])
        else:
            ax.set_ylabel(y_label)
        ax.grid(True, alpha=0.3)
        if panel is not None:
            ax.set_title(f"{panel_label} = {level:.4g}", fontsize="medium")
    for ax in axes[levels.size :]:
        ax.set_visible(False)
    fig.legend(list(handles.values()), list(handles), loc="outside lower center",
               ncol=min(len(handles), 3), fontsize="small", frameon=False)  # fmt: skip
    fig.suptitle("Where the plan passes")
    return save_figure(fig, path)
