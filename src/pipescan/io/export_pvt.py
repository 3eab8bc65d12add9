"""``pipescan export pvt``: a position-velocity-time table of knots for a motion controller.

The table has the header ``t,q1,q2,q3,q4,dq1,dq2,dq3,dq4`` and one row per knot: the first and
the last sample of the plan and as few samples between as keep cubic Hermite interpolation
between consecutive knots (what a PVT motion controller does) within the tolerance of every
sample (:func:`~pipescan.io.knots.select_knots`). Positions are in rad (``q1, q2, q4``) and m
(``q3``) unless other units are asked for (degrees, millimetres), and may be scaled to encoder
counts; velocities follow in the same units per second. The tolerance is in the plan's units
(rad and m), whatever the table's units.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pipescan.errors import InputError
from pipescan.io.atomic import atomic_writer
from pipescan.io.knots import KnotSelection, select_knots
from pipescan.io.plan_dir import PlanDirectory

__all__ = ["PVT_COLUMNS", "PvtUnits", "PvtExport", "joint_units", "parse_units", "write_pvt"]

#: The columns of the table, in order.
PVT_COLUMNS = ("t", "q1", "q2", "q3", "q4", "dq1", "dq2", "dq3", "dq4")

#: Which joints are revolute (``True``) and which prismatic, in joint order.
_REVOLUTE = (True, True, False, True)
_ANGLE = {"rad": 1.0, "deg": 180.0 / math.pi}
_LENGTH = {"m": 1.0, "mm": 1000.0}


@dataclass(frozen=True)
class PvtUnits:
    """The table's units: the angle and length words and the encoder counts per unit.

    Attributes
    ----------
    angle : {"rad", "deg"}
    length : {"m", "mm"}
    counts_per_unit : tuple of 4 floats or None
        Encoder counts per table unit of each joint (``None``: no scaling to counts).
    """

    angle: str = "rad"
    length: str = "m"
    counts_per_unit: tuple[float, float, float, float] | None = None

    def __post_init__(self) -> None:
        if self.angle not in _ANGLE:
            raise InputError(f"--units: the angle unit must be rad or deg, got {self.angle!r}")
        if self.length not in _LENGTH:
            raise InputError(f"--units: the length unit must be m or mm, got {self.length!r}")
        counts = self.counts_per_unit
        if counts is not None and (
            len(counts) != 4 or not all(math.isfinite(c) and c > 0 for c in counts)
        ):
            raise InputError(f"--counts-per-unit must be 1 or 4 numbers > 0, got {counts!r}")

    @property
    def scale(self) -> np.ndarray:
        """Table value per plan value (rad or m) of each joint, shape (4,)."""
        base = np.array([_ANGLE[self.angle] if r else _LENGTH[self.length] for r in _REVOLUTE])
        return base if self.counts_per_unit is None else base * np.asarray(self.counts_per_unit)


def parse_units(units: str | None, counts: str | None) -> PvtUnits:
    """The :class:`PvtUnits` of the ``--units`` word pair and ``--counts-per-unit`` list.

    ``units`` is ``"ANGLE,LENGTH"`` (``rad`` or ``deg``, ``m`` or ``mm``, default
    ``rad,m``); ``counts`` one number for every joint or four comma-separated numbers.
    """
    angle, length = "rad", "m"
    if units:
        words = [w.strip() for w in units.split(",")]
        if len(words) != 2:
            raise InputError(f"--units must be ANGLE,LENGTH (e.g. deg,mm), got {units!r}")
        angle, length = words
    per: tuple[float, float, float, float] | None = None
    if counts:
        try:
            values = [float(c) for c in counts.split(",")]
        except ValueError:
            raise InputError(f"--counts-per-unit must be numbers, got {counts!r}") from None
        if len(values) == 1:
            values *= 4
        if len(values) != 4:
            raise InputError(f"--counts-per-unit must be 1 or 4 numbers, got {counts!r}")
        per = (values[0], values[1], values[2], values[3])
    return PvtUnits(angle, length, per)


@dataclass(frozen=True)
class PvtExport:
    """What :func:`write_pvt` wrote: the file, the knots and the units."""

    path: Path
    knots: KnotSelection
    samples: int
    units: PvtUnits


def _table_text(t: np.ndarray, q: np.ndarray, dq: np.ndarray) -> str:
    lines = [",".join(PVT_COLUMNS)]
    for k in range(t.size):
        values = (t[k], *q[k], *dq[k])
        lines.append(",".join(repr(float(x)) for x in values))
    return "\n".join(lines) + "\n"


def write_pvt(
    plan: PlanDirectory,
    path: str | os.PathLike[str],
    *,
    tolerance: float = 1e-5,
    units: PvtUnits | None = None,
) -> PvtExport:
    """Write the PVT knot table of a plan, atomically.

    Parameters
    ----------
    plan : PlanDirectory
    path : path-like
        The CSV file; its directory must exist.
    tolerance : float, default 1e-5
        Largest deviation of the cubic Hermite interpolation from any sample, per joint
        [rad or m]; ``0`` keeps every sample.
    units : PvtUnits, optional
        The table's units (default rad, m, no counts).

    Returns
    -------
    PvtExport
    """
    units = units if units is not None else PvtUnits()
    knots = select_knots(plan.t, plan.q, plan.dq, tolerance=tolerance)
    k = knots.index
    scale = units.scale
    text = _table_text(plan.t[k], plan.q[k] * scale, plan.dq[k] * scale)
    target = Path(path)
    with atomic_writer(target) as fh:
        fh.write(text)
    return PvtExport(target, knots, len(plan), units)


def joint_units(units: PvtUnits) -> Sequence[str]:
    """The unit word of each joint's position column (e.g. ``deg``, ``mm``, ``counts``)."""
    if units.counts_per_unit is not None:
        return ("counts",) * 4
    return tuple(units.angle if r else units.length for r in _REVOLUTE)
