"""Reproduction of the paper's section 3.1 comparison of arc-length spacing methods.

Sweep feet are spaced ``d`` apart along the branch weld centreline (eq. 19) for one turn from
``phi_start``, by each :class:`~pipescan.geometry.arclength.ArcLengthMethod`; the true arc
length of every
full segment between consecutive feet is measured by accurate quadrature, and the errors and
spread of the segment lengths are gathered. The shorter closing segment of the turn is reported
apart and left out of the statistics.

The paper's case is ``R1 = 0.3 m, R2 = 0.35 m, z0k = -0.8 m, gamma = 0, d = 0.03 m,
N = 0.006 m``. The figures the paper prints are kept in :data:`PAPER_PRINTED` for comparison;
nothing here is fitted to them.

References
----------
Paper section 3.1, eqs. 19, 20, 25, 26.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np
from numpy.typing import NDArray

from pipescan.geometry.arclength import ArcLengthMethod, Spacing, SpacingMode, spacing_parameters
from pipescan.geometry.curves import CylinderIntersection

__all__ = [
    "PaperCase",
    "PrintedFigures",
    "PAPER_PRINTED",
    "MethodFigures",
    "PaperComparison",
    "compare_spacing_methods",
]


@dataclass(frozen=True)
class PaperCase:
    """Inputs of the comparison; the defaults are the paper's case.

    Attributes
    ----------
    r1, r2 : float
        Branch and run pipe radii [m], ``r1 < r2``.
    z0k : float
        Height of the run pipe's axis on ``z0`` [m].
    gamma : float
        Turn of the run pipe about ``z0`` [rad].
    d : float
        Sweep spacing [m].
    resolution : float
        Taylor step ``N`` [m], ``0 < N <= d``.
    phi_start : float
        Weld parameter of the first foot [rad].
    """

    r1: float = 0.3
    r2: float = 0.35
    z0k: float = -0.8
    gamma: float = 0.0
    d: float = 0.03
    resolution: float = 0.006
    phi_start: float = 0.0

    def to_dict(self) -> dict[str, float]:
        """The inputs keyed by name (SI units)."""
        return {
            "r1": self.r1,
            "r2": self.r2,
            "z0k": self.z0k,
            "gamma": self.gamma,
            "d": self.d,
            "resolution": self.resolution,
            "phi_start": self.phi_start,
        }


@dataclass(frozen=True)
class PrintedFigures:
    """Figures the paper prints for one method (``None`` where it prints none).

    ``spread_mm`` is the quantity the paper labels ``Var(d_i*)`` and gives in mm.
    """

    e_abs_mm: float | None
    e_rel_pct: float | None
    spread_mm: float | None

    def to_dict(self) -> dict[str, float | None]:
        return {
            "e_abs_mm": self.e_abs_mm,
            "e_rel_pct": self.e_rel_pct,
            "var_label_mm": self.spread_mm,
        }


#: What the paper prints in section 3.1 ("simplified algorithm" and "proposed algorithm").
PAPER_PRINTED: MappingProxyType[ArcLengthMethod, PrintedFigures] = MappingProxyType(
    {
        ArcLengthMethod.EQUIDISTANT: PrintedFigures(4.6, 15.3, 4.45),
        ArcLengthMethod.TAYLOR: PrintedFigures(0.005, 0.02, 0.01),
        ArcLengthMethod.EXACT: PrintedFigures(None, None, None),
    }
)


@dataclass(frozen=True)
class MethodFigures:
    """Measured figures of one method over the full segments of one turn.

    Attributes
    ----------
    method : ArcLengthMethod
    spacing : Spacing
        The feet and true gaps behind the figures.
    segments : int
        Number of full segments.
    e_abs_mm : float
        ``max |d_i* - d|`` [mm].
    e_rel_pct : float
        ``100 e_abs / d`` [%].
    std_mm : float
        Standard deviation of the segment lengths ``d_i*`` (population, ``ddof = 0``) [mm].
    var_mm2 : float
        Their variance (population) [mm^2].
    range_mm : float
        ``max d_i* - min d_i*`` [mm].
    closing_gap_mm : float
        The shorter closing segment back to the first foot [mm] (not in the statistics).
    """

    method: ArcLengthMethod
    spacing: Spacing = field(repr=False)
    segments: int
    e_abs_mm: float
    e_rel_pct: float
    std_mm: float
    var_mm2: float
    range_mm: float
    closing_gap_mm: float

    @property
    def errors_mm(self) -> NDArray[np.float64]:
        """Per-segment error ``d_i* - d`` [mm], shape (segments,)."""
        return (self.spacing.gaps - self.spacing.d) * 1e3

    def to_dict(self) -> dict[str, float | int]:
        """The figures under the keys of ``pipescan paper --json``."""
        return {
            "segments": self.segments,
            "e_abs_mm": self.e_abs_mm,
            "e_rel_pct": self.e_rel_pct,
            "std_mm": self.std_mm,
            "var_mm2": self.var_mm2,
        }


@dataclass(frozen=True)
class PaperComparison:
    """The comparison: the case and one :class:`MethodFigures` per method (paper's order)."""

    case: PaperCase
    results: tuple[MethodFigures, ...]

    def result(self, method: ArcLengthMethod) -> MethodFigures:
        """The figures of ``method``."""
        for r in self.results:
            if r.method is method:
                return r
        raise KeyError(method)

    def to_dict(self) -> dict[str, Mapping[str, float] | Mapping[str, Mapping[str, float | None]]]:
        """``{"methods": {name: figures}, "case": inputs, "paper": printed figures}``."""
        return {
            "methods": {r.method.value: r.to_dict() for r in self.results},
            "case": self.case.to_dict(),
            "paper": {m.value: p.to_dict() for m, p in PAPER_PRINTED.items()},
        }


def _figures(method: ArcLengthMethod, spacing: Spacing) -> MethodFigures:
    gaps_mm = spacing.gaps * 1e3
    return MethodFigures(
        method=method,
        spacing=spacing,
        segments=int(gaps_mm.size),
        e_abs_mm=spacing.e_abs * 1e3,
        e_rel_pct=spacing.e_rel_pct,
        std_mm=float(np.std(gaps_mm)),
        var_mm2=float(np.var(gaps_mm)),
        range_mm=float(np.ptp(gaps_mm)) if gaps_mm.size else 0.0,
        closing_gap_mm=spacing.closing_gap * 1e3,
    )


def compare_spacing_methods(case: PaperCase | None = None) -> PaperComparison:
    """Space feet ``d`` apart over one turn of the branch weld by each method, and measure them.

    Each method is called as the planner calls it:
    :func:`~pipescan.geometry.arclength.spacing_parameters`
    with ``SpacingMode.FIXED`` over one full turn from ``phi_start``. ``TAYLOR`` steps foot to
    foot with eq. 25 (``S = d``), ``EQUIDISTANT`` with ``Delta phi = d / R1``.

    Parameters
    ----------
    case : PaperCase, optional
        Defaults to the paper's case.

    Returns
    -------
    PaperComparison

    Raises
    ------
    InputError
        Bad case values (for example ``r1 >= r2`` or ``N > d``).

    References
    ----------
    Paper section 3.1.
    """
    case = PaperCase() if case is None else case
    curve = CylinderIntersection(case.r1, case.r2, case.z0k, case.gamma)
    results = []
    for method in (ArcLengthMethod.EQUIDISTANT, ArcLengthMethod.TAYLOR, ArcLengthMethod.EXACT):
        spacing = spacing_parameters(
            curve,
            case.d,
            u_start=case.phi_start,
            mode=SpacingMode.FIXED,
            method=method,
            resolution=case.resolution if method is ArcLengthMethod.TAYLOR else None,
        )
        results.append(_figures(method, spacing))
    return PaperComparison(case=case, results=tuple(results))
