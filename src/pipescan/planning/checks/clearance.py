"""The clearance check: the probe point stays outside the part during the joint-space moves.

The touch-down and lift-off run along the surface normal and the scan on the surface, so only
the approach and retract transits (joint-space moves) are measured.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.planning.checks.report import Violation
from pipescan.planning.checks.worst import Check, WorstPerSegment
from pipescan.planning.samples import MotionKind, SampleBlock

__all__ = ["CLEARANCE_TOL", "Part", "ClearanceCheck"]

#: How far [m] the probe point may dip into a pipe during a joint-space move before the
#: ``clearance`` check reports it (rounding only).
CLEARANCE_TOL = 1e-9


class Part(Protocol):
    """A part whose solids the probe must keep clear of (a weld's pipes)."""

    def clearance(self, points: ArrayLike) -> NDArray[np.float64]:
        """Signed distance of points from the part, positive outside [m], shape (...)."""
        ...


class ClearanceCheck(Check):
    """Clearance ``>= 0`` on every joint-space sample (check ``clearance``).

    Attributes
    ----------
    min_clearance_m : float or None
        The smallest clearance seen on a joint-space sample [m] (None before any).
    """

    def __init__(self, part: Part) -> None:
        self.part = part
        self.min_clearance_m: float | None = None
        self._worst = WorstPerSegment("clearance", 0.0, "clearance of the probe from the pipes [m]")

    def update(self, block: SampleBlock, motions: Sequence[MotionKind]) -> None:
        joint_space = np.array([m is MotionKind.JOINT_SPACE for m in motions], dtype=bool)
        transit = joint_space[block.segment]
        if not np.any(transit):
            return
        clearance = np.full(len(block), np.inf)
        clearance[transit] = np.asarray(self.part.clearance(block.x[transit, :3]), dtype=float)
        low = float(np.min(clearance[transit]))
        self.min_clearance_m = low if self.min_clearance_m is None else min(self.min_clearance_m,
                                                                            low)  # fmt: skip
        self._worst.update(block, -clearance - CLEARANCE_TOL, clearance)

    def violations(self) -> list[Violation]:
        return self._worst.violations()
