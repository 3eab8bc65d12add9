"""The map of a reach study: where along the pipe a clamped manipulator's plan passes."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from pipescan.plotting.canvas import new_figure, save_figure

__all__ = ["save_reach_map"]


def save_reach_map(
    path: str | os.PathLike[str],
    x: Sequence[float],
    ok: Sequence[bool],
    *,
    y: Sequence[float] | None = None,
    own: tuple[float, float | None],
    x_label: str,
    y_label: str = "",
) -> Path:
    """Write the study's map as a PNG: a green dot where the plan passes, a red cross where not.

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
    """
    xs = np.asarray(x, dtype=float)
    ys = np.zeros_like(xs) if y is None else np.asarray(y, dtype=float)
    good = np.asarray(ok, dtype=bool)
    fig = new_figure(figsize=(7.0, 3.0 if y is None else 4.5), layout="constrained")
    ax = fig.add_subplot()
    ax.scatter(xs[good], ys[good], s=60, c="tab:green", marker="o", label="plan passes")
    ax.scatter(xs[~good], ys[~good], s=60, c="tab:red", marker="x", label="plan fails")
    oy = 0.0 if own[1] is None or y is None else own[1]
    ax.scatter([own[0]], [oy], s=220, facecolors="none", edgecolors="black", linewidths=1.5,
               label="the config's placement")  # fmt: skip
    ax.set_xlabel(x_label)
    if y is None:
        ax.set_yticks([])
    else:
        ax.set_ylabel(y_label)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.25 if y is None else -0.15), ncol=3,
              fontsize="small", frameon=False)  # fmt: skip
    ax.set_title("Where the plan passes")
    return save_figure(fig, path)
