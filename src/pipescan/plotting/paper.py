"""Figure of the paper's section 3.1 comparison: the per-segment spacing error of each method."""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from pipescan.io.export import atomic_writer

if TYPE_CHECKING:
    from pipescan.planning.paper import PaperComparison

__all__ = ["write_paper_figure"]

# Each method's errors differ by orders of magnitude: one panel each, in a unit that suits it.
_UNITS = (("mm", 1.0), ("µm", 1e3), ("nm", 1e6), ("pm", 1e9), ("fm", 1e12))
_COLOURS = {"equidistant": "tab:red", "taylor": "tab:blue", "exact": "tab:green"}


def _unit_for(e_abs_mm: float) -> tuple[str, float]:
    """The largest unit in which ``e_abs`` is at least 1 (mm down to fm)."""
    for unit, scale in _UNITS:
        if e_abs_mm * scale >= 1.0:
            return unit, scale
    return _UNITS[-1]


def write_paper_figure(comparison: PaperComparison, path: str | os.PathLike[str]) -> Path:
    """Write a PNG of the per-segment error ``d_i* - d`` of each method along the weld.

    Parameters
    ----------
    comparison : PaperComparison
        From :func:`pipescan.planning.paper.compare_spacing_methods`.
    path : path-like
        The PNG file to write (atomically); its directory must exist.

    Returns
    -------
    Path
        ``path``.

    References
    ----------
    Paper section 3.1.
    """
    from pipescan.plotting.canvas import new_figure

    case = comparison.case
    fig = new_figure(figsize=(9.0, 8.0), layout="constrained")
    axes = fig.subplots(len(comparison.results), 1, sharex=True)
    for ax, r in zip(np.atleast_1d(axes), comparison.results, strict=True):
        name = r.method.value
        unit, scale = _unit_for(r.e_abs_mm)
        feet = np.asarray(r.spacing.params)
        mid_deg = np.degrees(0.5 * (feet[:-1] + feet[1:]))
        err = r.errors_mm * scale
        ax.axhline(0.0, color="0.6", lw=0.8)
        ax.plot(mid_deg, err, "o-", ms=3.5, lw=1.0, color=_COLOURS.get(name, "k"))
        ax.set_ylabel(f"d_i* - d [{unit}]")
        ax.set_title(
            f"{name}: {r.segments} full segments, e_abs = {r.e_abs_mm * scale:.3g} {unit} "
            f"({r.e_rel_pct:.3g} %), closing segment {r.closing_gap_mm:.2f} mm",
            fontsize=10,
            loc="left",
        )
        ax.grid(True, alpha=0.3)
    last = np.atleast_1d(axes)[-1]
    last.set_xlabel("weld parameter phi at the segment's middle [deg]")
    last.set_xlim(np.degrees(case.phi_start), np.degrees(case.phi_start) + 360.0)
    last.set_xticks(np.degrees(case.phi_start) + np.arange(0.0, 361.0, 45.0))
    fig.suptitle(
        f"Segment length error along the branch weld (R1 = {case.r1:g} m, R2 = {case.r2:g} m, "
        f"d = {case.d * 1e3:g} mm, N = {case.resolution * 1e3:g} mm)",
        fontsize=11,
    )
    target = Path(path)
    with atomic_writer(target, "wb") as fh:
        fig.savefig(fh, format="png", dpi=110)
    return target
