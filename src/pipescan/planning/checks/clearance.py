"""The clearance check: every body of the arm stays ``min_clearance`` off the part on every sample.

The bodies and solids are :class:`~pipescan.planning.arm_clearance.ArmClearance`'s. Samples
are measured in strides: every ``stride``-th sample of a block exactly, and each sample between
by a bound, the distance of its stride's measured sample less the most any point of the arm can
have moved between the two configurations,

    |dp| <= L1 |d theta1| + L2 |d theta2| + |d d3| + L4 |d theta4|,

with ``L1`` the largest distance of a body point from the pipe axis, ``L2`` and ``L4`` from the
joint-2 and joint-4 axes (a point moves at most its lever arm times the angle; the triangle
inequality adds the joints). Where a bound falls below ``min_clearance``, or below the
smallest distance measured of that body so far in the block, the sample is measured exactly
too. So the check misses no sample closer than ``min_clearance``, and each body's reported
minimum is a measured one.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from pipescan.planning.arm_clearance import BODY_NAMES, ArmClearance
from pipescan.planning.checks.report import Violation
from pipescan.planning.checks.worst import Check, WorstPerSegment
from pipescan.planning.samples import MotionKind, SampleBlock

__all__ = ["CLEARANCE_TOL", "STRIDE", "ClearanceCheck", "bounded_distances"]

FloatArray = NDArray[np.float64]

#: How far [m] below ``min_clearance`` a body may come before the check reports it (rounding).
CLEARANCE_TOL = 1e-9

#: Every how many samples the bodies are measured exactly.
STRIDE = 8


def _levers(arm: ArmClearance, d3_max: float) -> FloatArray:
    """Weights ``(L1, L2, 1, L4)`` of the joint displacements in the motion bound [m/rad]."""
    d = arm.design
    tip = (abs(d.a4) + abs(d.xk) + abs(d.yk) + abs(d.zk) + math.hypot(*arm.holder)
           + max(arm.link_radius))  # fmt: skip
    return np.array([abs(d.a1) + d3_max + tip, d3_max + tip, 1.0, tip])


def bounded_distances(
    arm: ArmClearance,
    q: FloatArray,
    on_surface: NDArray[np.bool_],
    side: NDArray[np.int64],
    limit: float,
    *,
    stride: int = STRIDE,
) -> FloatArray:
    """Each body's distance on every sample, measured or bounded from below (module text).

    Parameters
    ----------
    arm : ArmClearance
    q : ndarray, shape (n, 4)
    on_surface : ndarray of bool, shape (n,)
    side : ndarray of int, shape (n,)
    limit : float [m]
        Samples whose bound is below it are measured.
    stride : int

    Returns
    -------
    ndarray, shape (n, 4) [m]
        Exact where the value is below ``limit`` or is a body's smallest; a lower bound
        elsewhere.
    """
    n = q.shape[0]
    if n == 0:
        return np.zeros((0, 4))
    anchor = np.minimum((np.arange(n) + stride // 2) // stride * stride, n - 1)
    measured = np.unique(anchor)
    out = np.empty((n, 4))
    out[measured] = arm.distances(q[measured], on_surface=on_surface[measured],
                                  side=side[measured])  # fmt: skip
    w = _levers(arm, float(np.max(np.abs(q[:, 2]))))
    moved = np.abs(q - q[anchor]) @ w
    bound = out[anchor] - moved[:, None]
    same = (on_surface == on_surface[anchor]) & (side == side[anchor])
    low = np.maximum(limit, out[measured].min(axis=0))
    todo = np.flatnonzero((~same | np.any(bound < low, axis=1)) & (np.arange(n) != anchor))
    rest = np.setdiff1d(np.arange(n), np.concatenate([measured, todo]))
    out[rest] = bound[rest]
    if todo.size:
        out[todo] = arm.distances(q[todo], on_surface=on_surface[todo], side=side[todo])
    return out


class ClearanceCheck(Check):
    """Every body at least ``min_clearance`` off the part on every sample (check ``clearance``).

    Parameters
    ----------
    arm : ArmClearance
    min_clearance : float [m]

    Attributes
    ----------
    min_clearance_m : dict of str to float or None
        The smallest signed distance of each body (:data:`BODY_NAMES`) over the samples fed
        [m]; None before any.
    """

    def __init__(self, arm: ArmClearance, min_clearance: float) -> None:
        self.arm = arm
        self.limit = float(min_clearance)
        self.min_clearance_m: dict[str, float | None] = dict.fromkeys(BODY_NAMES)
        self._worst = [WorstPerSegment("clearance", self.limit, f"clearance of {b} [m]")
                       for b in BODY_NAMES]  # fmt: skip

    def update(self, block: SampleBlock, motions: Sequence[MotionKind]) -> None:
        if len(block) == 0:
            return
        cartesian = np.array([m is MotionKind.CARTESIAN for m in motions], dtype=bool)
        on_surface = cartesian[block.segment]
        d = bounded_distances(self.arm, np.asarray(block.q), on_surface,
                              np.asarray(block.side), self.limit)  # fmt: skip
        for i, body in enumerate(BODY_NAMES):
            low = float(d[:, i].min())
            old = self.min_clearance_m[body]
            self.min_clearance_m[body] = low if old is None else min(old, low)
            self._worst[i].update(block, self.limit - d[:, i] - CLEARANCE_TOL, d[:, i])

    def violations(self) -> list[Violation]:
        return [v for w in self._worst for v in w.violations()]
