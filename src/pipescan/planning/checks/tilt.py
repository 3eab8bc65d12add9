"""The tilt check: the probe axis within ``tilt_limit_deg`` of the inward normal.

Measured on the samples that have a tilt (scan, touch-down and lift-off); the joint-space moves
have none.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from pipescan.planning.checks.report import Violation
from pipescan.planning.checks.worst import LIMIT_RTOL, Check, WorstPerSegment
from pipescan.planning.samples import MotionKind, SampleBlock

__all__ = ["TiltCheck"]


class TiltCheck(Check):
    """``tilt <= tilt_limit_deg`` (check ``tilt``).

    Attributes
    ----------
    max_tilt_deg : float
        The largest tilt seen [deg] (NaN when no sample has one).
    max_tilt_t_s : float or None
        Its time [s] (the first sample of the largest).
    max_tilt_segment : int or None
        Its segment.
    """

    def __init__(self, tilt_limit_deg: float) -> None:
        self.limit = float(tilt_limit_deg)
        self.max_tilt_deg = float("nan")
        self.max_tilt_t_s: float | None = None
        self.max_tilt_segment: int | None = None
        self._worst = WorstPerSegment("tilt", self.limit, "probe tilt [deg]")

    def update(self, block: SampleBlock, motions: Sequence[MotionKind]) -> None:
        tilt_deg = np.degrees(block.tilt)
        has_tilt = np.isfinite(tilt_deg)
        if not np.any(has_tilt):
            return
        k = int(np.argmax(np.where(has_tilt, tilt_deg, -np.inf)))
        if self.max_tilt_t_s is None or tilt_deg[k] > self.max_tilt_deg:
            self.max_tilt_deg = float(tilt_deg[k])
            self.max_tilt_t_s, self.max_tilt_segment = float(block.t[k]), int(block.segment[k])
        excess = np.where(has_tilt, tilt_deg - self.limit * (1.0 + LIMIT_RTOL), -1.0)
        self._worst.update(block, excess, tilt_deg)

    def violations(self) -> list[Violation]:
        return self._worst.violations()
