"""The pictures of a scan plan: 3D scene, joint motion, singularity margins, sweep spacing.

Each picture has its module (:mod:`~pipescan.plotting.scene`, :mod:`~pipescan.plotting.joints`,
:mod:`~pipescan.plotting.margins`, :mod:`~pipescan.plotting.spacing`); this one writes them
all and re-exports their builders, and those of the coverage pictures
(:mod:`~pipescan.plotting.coverage_map`, :mod:`~pipescan.plotting.cross_section`), which take a
plan's coverage result rather than the plan. matplotlib is imported inside the functions (figures on
their own Agg canvas, outside pyplot), so importing this module costs nothing. Every file is
written atomically.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

from pipescan.errors import InputError
from pipescan.plotting.canvas import new_figure, paused_gc, save_figure
from pipescan.plotting.coverage_map import coverage_map_figure, write_coverage_map
from pipescan.plotting.cross_section import cross_section_figure, write_cross_section
from pipescan.plotting.joints import joints_figure
from pipescan.plotting.kinds import KIND_COLOURS
from pipescan.plotting.margins import margins_figure
from pipescan.plotting.scene import SCENE_POSES, pose_indices, scene_figure
from pipescan.plotting.spacing import spacing_figure

if TYPE_CHECKING:  # pragma: no cover
    from pipescan.planning.planner import Plan

__all__ = [
    "KIND_COLOURS",
    "SCENE_POSES",
    "coverage_map_figure",
    "cross_section_figure",
    "joints_figure",
    "margins_figure",
    "new_figure",
    "pose_indices",
    "save_figure",
    "scene_figure",
    "spacing_figure",
    "write_coverage_map",
    "write_cross_section",
    "write_plan_figures",
]


def write_plan_figures(plan: Plan, out_dir: str | os.PathLike[str]) -> list[Path]:
    """Write the plan's pictures as PNG files into ``out_dir`` (created if missing).

    Files: ``scene.png`` (3D scene), ``joints.png`` (joint positions, speeds, accelerations
    against time with limits), ``margins.png`` (singularity margins and probe tilt with
    thresholds) and, for meandering scans, ``spacing.png`` (sweep spacing error per gap).

    Parameters
    ----------
    plan : Plan
        A computed plan.
    out_dir : path-like
        Output directory.

    Returns
    -------
    list of Path
        The files written, in the order above.

    Raises
    ------
    InputError
        If ``out_dir`` exists and is not a directory.
    """
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise InputError(f"pictures: {str(out)!r} exists and is not a directory")
    out.mkdir(parents=True, exist_ok=True)
    with paused_gc():  # the figures' cycles are collected once, after the last one
        return _write_all(plan, out)


def _write_all(plan: Plan, out: Path) -> list[Path]:
    """The pictures into the directory ``out``; no figure outlives the call."""
    written = [
        save_figure(scene_figure(plan), out / "scene.png"),
        save_figure(joints_figure(plan), out / "joints.png"),
        save_figure(margins_figure(plan), out / "margins.png"),
    ]
    fig = spacing_figure(plan)
    if fig is not None:
        written.append(save_figure(fig, out / "spacing.png"))
    return written
