"""The coverage pictures of a plan as inline PNG images (``data:`` URIs) for the page.

The coverage map of each side (:func:`~pipescan.plotting.coverage_map.coverage_map_figure`)
and the weld cross-section (:func:`~pipescan.plotting.cross_section.cross_section_figure`) at
the station the plan covers least: the first side's station of the smallest combined volume
coverage, with the other side's band at its paired station (nearest in ``u``) on a two-sided
plan, as the combined coverage pairs them.
"""

from __future__ import annotations

import base64
import io
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from pipescan.plotting.canvas import DPI
from pipescan.plotting.coverage_map import coverage_map_figure
from pipescan.plotting.cross_section import cross_section_figure

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from pipescan.planning.planner import Plan

__all__ = ["Picture", "coverage_pictures", "png_data_uri"]


@dataclass(frozen=True)
class Picture:
    """An inline picture: its caption and its ``data:image/png;base64,...`` URI."""

    caption: str
    uri: str


def png_data_uri(fig: Figure) -> str:
    """``fig`` drawn as a PNG, as a ``data:`` URI."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI)
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii")


def coverage_pictures(plan: Plan) -> list[Picture]:
    """The coverage map of each side, then the cross-section at the least covered station.

    Empty for a plan without coverage. The figures are closed (dropped) once drawn.
    """
    from pipescan.planning.coverage.evaluate import thickness_of
    from pipescan.planning.samples import SIDE_CODES

    cov = plan.coverage
    if cov is None:
        return []
    part, probe = plan.config.part, plan.config.probe
    out = [Picture(f"Coverage map, {side.side} side", png_data_uri(coverage_map_figure(
        side, part=part))) for side in cov.sides]  # fmt: skip
    first = cov.sides[0]
    k = int(np.argmin(cov.combined.volume))
    other = None
    if len(cov.sides) > 1:
        second = cov.sides[1]
        other = second.band[int(np.abs(second.u - first.u[k]).argmin())]
    side = next(s for s in SIDE_CODES if s.value == first.side)
    title = (f"Weld and HAZ cross-section at the least covered station: {first.side} side, "
             f"station {k}, u = {first.u[k] * 1e3:.0f} mm")  # fmt: skip
    fig = cross_section_figure(part, probe, thickness_of(part, side), first.band[k],
                               other_band=other, title=title)  # fmt: skip
    out.append(Picture("Cross-section at the least covered station", png_data_uri(fig)))
    return out
