"""The singularity checks: the joint-space margins ``|d3|`` (type 2) and ``|rho|`` (type 1).

Checks ``singularity_d3`` and ``singularity_rho``: each at least its threshold on every sample.
The task-space distances to both singular varieties are measured too (for the report).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from pipescan.kinematics import singularity
from pipescan.kinematics.manipulator import Design
from pipescan.planning.checks.report import Violation
from pipescan.planning.checks.worst import Check, WorstPerSegment
from pipescan.planning.samples import MotionKind, SampleBlock

__all__ = ["SingularityCheck"]


class SingularityCheck(Check):
    """``|d3| >= min_d3`` and ``|rho| >= min_rho`` on every sample.

    Attributes
    ----------
    min_d3_m, min_rho_m : float
        The smallest ``|d3|``, ``|rho|`` seen [m] (inf before any sample).
    min_distance_type1_m, min_distance_type2_m : float
        The smallest task-space distances to the type-1 and type-2 varieties [m].
    """

    def __init__(self, design: Design, min_d3: float, min_rho: float) -> None:
        self.design = design
        self.min_d3, self.min_rho = float(min_d3), float(min_rho)
        self.min_d3_m = self.min_rho_m = np.inf
        self.min_distance_type1_m = self.min_distance_type2_m = np.inf
        self._d3 = WorstPerSegment("singularity_d3", self.min_d3, "|d3| [m]")
        self._rho = WorstPerSegment("singularity_rho", self.min_rho, "|rho| [m]")

    def update(self, block: SampleBlock, motions: Sequence[MotionKind]) -> None:
        if not len(block):
            return
        abs_d3, abs_rho = singularity.joint_margins(self.design, block.q)
        abs_d3 = np.asarray(abs_d3, dtype=float)
        abs_rho = np.asarray(abs_rho, dtype=float)
        self._d3.update(block, self.min_d3 - abs_d3, abs_d3)
        self._rho.update(block, self.min_rho - abs_rho, abs_rho)
        dist1 = np.asarray(singularity.distance_to_type1(self.design, block.x), dtype=float)
        dist2 = np.asarray(singularity.distance_to_type2(self.design, block.x), dtype=float)
        self.min_d3_m = min(self.min_d3_m, float(np.min(abs_d3)))
        self.min_rho_m = min(self.min_rho_m, float(np.min(abs_rho)))
        self.min_distance_type1_m = min(self.min_distance_type1_m, float(np.min(dist1)))
        self.min_distance_type2_m = min(self.min_distance_type2_m, float(np.min(dist2)))

    def violations(self) -> list[Violation]:
        return self._d3.violations() + self._rho.violations()
