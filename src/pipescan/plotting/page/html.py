"""The plan page: one self-contained HTML file, every script and picture inlined.

:func:`plan_page` writes the page of a plan as a string; :func:`write_plan_page` writes it to
a file, atomically. The page needs no network: plotly.js, the page's own script, the data and
the pictures are all inside it. Its sections: the 3D scene with the arm at the time slider's
pose, the joint and margin plots, the coverage pictures, the checks and causes, the inputs,
and the scan-plan document (what the print stylesheet prints).
"""

from __future__ import annotations

import html
import os
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING

from pipescan.io.atomic import atomic_writer
from pipescan.io.identity import plan_identity
from pipescan.plotting.page.assets import PAGE_CSS, PAGE_SCRIPT, plotly_js
from pipescan.plotting.page.charts import joints_chart, margins_chart
from pipescan.plotting.page.data import script_json
from pipescan.plotting.page.document import scan_plan_document
from pipescan.plotting.page.images import coverage_pictures
from pipescan.plotting.page.scene import ARM_TRACE, arm_poses, scene_figure
from pipescan.plotting.page.tables import INPUT_TABLES, key_value_table, report_tables

if TYPE_CHECKING:  # pragma: no cover
    from pipescan.planning.planner import Plan

__all__ = ["PAGE_NAME", "plan_page", "write_plan_page"]

#: The page's file name in a plan directory.
PAGE_NAME = "plan.html"


def _inputs(report: Mapping[str, object]) -> str:
    parts = []
    for name in INPUT_TABLES:
        table = report.get(name)
        if isinstance(table, Mapping):
            parts.append(f"<div><h3>[{html.escape(name)}]</h3>{key_value_table(table)}</div>")
    return '<div class="inputs">' + "".join(parts) + "</div>"


def plan_page(plan: Plan) -> str:
    """The plan page of ``plan`` as HTML text (a few MB: plotly.js is most of it)."""
    report = plan.report.to_dict()
    identity = plan_identity(report, plan.report.inputs)
    poses = arm_poses(plan)
    data = {"scene": scene_figure(plan, poses), "poses": poses, "armTrace": ARM_TRACE,
            "joints": joints_chart(plan), "margins": margins_chart(plan)}  # fmt: skip
    pictures = "".join(
        f'<figure><img alt="{html.escape(p.caption)}" src="{p.uri}"><figcaption>'
        f"{html.escape(p.caption)}</figcaption></figure>"
        for p in coverage_pictures(plan)
    )
    tables = report_tables(report)
    cfg = plan.config
    title = f"pipescan plan: {cfg.weld.weld_type} weld, {cfg.scan.pattern.value} scan"
    doc = scan_plan_document(plan, report, identity)
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<meta name="generator" content="pipescan {html.escape(identity["version"])}">
<title>{html.escape(title)}</title>
<style>{PAGE_CSS}</style>
</head><body>
<header><h1>{html.escape(title)}</h1>{tables["result"]}
<nav><a href="#scene">Scene</a><a href="#charts">Joints and margins</a>
<a href="#coverage">Coverage</a><a href="#checks">Checks</a><a href="#inputs">Inputs</a>
<a href="#scan-plan">Scan plan</a></nav></header>
<main>
<section id="scene" class="screen-only"><h2>Scene</h2>
<div class="controls"><button id="play" type="button">Play</button>
<input id="time" type="range" min="0" max="0" step="1" value="0" aria-label="time">
<span id="time-label"></span></div>
<div id="scene-plot"></div></section>
<section id="charts" class="screen-only"><h2>Joints and margins</h2>
<div id="joints-plot"></div><div id="margins-plot"></div></section>
<section id="coverage"><h2>Coverage</h2>{pictures or "<p>No coverage measured.</p>"}</section>
<section id="checks" class="screen-only"><h2>Checks</h2>{tables["result"]}
<h3>Causes</h3>{tables["causes"]}<h3>Violations</h3>{tables["violations"]}
<h3>Measurements</h3>{tables["measurements"]}</section>
<section id="inputs" class="screen-only"><h2>Inputs</h2>{_inputs(report)}</section>
{doc}
</main>
<script>{plotly_js()}</script>
<script>window.PIPESCAN = {script_json(data)};</script>
<script>{PAGE_SCRIPT}</script>
</body></html>
"""


def write_plan_page(plan: Plan, path: str | os.PathLike[str]) -> Path:
    """Write :func:`plan_page` of ``plan`` to ``path`` (atomically); returns the path."""
    target = Path(path)
    text = plan_page(plan)
    with atomic_writer(target, "w") as fh:
        fh.write(text)
    return target
