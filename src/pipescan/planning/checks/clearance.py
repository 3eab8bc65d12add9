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
from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from pipescan.planning.arm_clearance import BODY_NAMES, ArmClearance
from pipescan.planning.checks.report import Violation
from pipescan.planning.checks.worst import Check, WorstPerSegment, worst_per_segment
from pipescan.planning.samples import MotionKind, SampleBlock

__all__ = ["CLEARANCE_TOL", "STRIDE", "ClearanceCheck", "bounded_distances", "solid_phrase"]

FloatArray = NDArray[np.float64]

#: How far [m] below ``min_clearance`` a body may come before the check reports it (rounding).
CLEARANCE_TOL = 1e-9

#: Every how many samples the bodies are measured exactly.
STRIDE = 8


def _levers(arm: ArmClearance, d3_max: float) -> FloatArray:
    """Weights of the joint displacements in each body's motion bound, shape (4, 4) [m/rad].

    Row ``b`` is body ``b``'s ``(L1, L2, 1, L4)``: its points' largest distance from the pipe
    axis (``theta1`` turns the whole arm about it), from the joint-2 axis and from the joint-4
    axis; ``d3`` moves links 2 and 3 and the holder by as much as itself. Link 1 moves with
    ``theta1`` alone, link 2 not with ``theta4``. A capsule's distance is its segment's less the
    radius, so the segments' points are what move.
    """
    d = arm.design
    a1, a4 = abs(d.a1), abs(d.a4)
    tip = a4 + abs(d.xk) + abs(d.yk) + abs(d.zk) + math.hypot(*arm.holder)
    reach = a1 + d3_max
    return np.array([
        [max(a1, abs(arm.link1_start)), 0.0, 0.0, 0.0],
        [reach, d3_max, 1.0, 0.0],
        [reach + a4, d3_max + a4, 1.0, a4],
        [reach + tip, d3_max + tip, 1.0, tip],
    ])  # fmt: skip


def bounded_distances(
    arm: ArmClearance,
    q: FloatArray,
    on_surface: NDArray[np.bool_],
    side: NDArray[np.int64],
    limit: float,
    *,
    stride: int = STRIDE,
) -> tuple[FloatArray, NDArray[np.bool_]]:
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
    distance : ndarray, shape (n, 4) [m]
        Exact where measured, a lower bound elsewhere (never below ``limit`` there).
    measured : ndarray of bool, shape (n,)
        The samples measured.
    """
    n = q.shape[0]
    if n == 0:
        return np.zeros((0, 4)), np.zeros(0, bool)
    index = np.arange(n)
    anchor = np.minimum((index + stride // 2) // stride * stride, n - 1)
    measured = np.zeros(n, bool)
    measured[anchor] = True
    out = np.empty((n, 4))
    rows = np.flatnonzero(measured)
    out[rows] = arm.distances(q[rows], on_surface=on_surface[rows], side=side[rows])
    moved = np.abs(q - q[anchor]) @ _levers(arm, float(np.max(np.abs(q[:, 2])))).T
    bound = out[anchor] - moved
    same = (on_surface == on_surface[anchor]) & (side == side[anchor])
    todo = ~measured & (~same | np.any(bound < limit, axis=1))
    for b in range(4):  # the strides either side of each body's nearest measured sample
        near = rows[np.argmin(out[rows, b])]
        todo[max(0, near - stride) : near + stride + 1] = True
    todo &= ~measured
    out[~measured] = bound[~measured]
    extra = np.flatnonzero(todo)
    if extra.size:
        out[extra] = arm.distances(q[extra], on_surface=on_surface[extra], side=side[extra])
        measured[extra] = True
    return out, measured


def solid_phrase(name: str) -> str:
    """A solid's name as a message says it (``"run"`` -> ``"the run pipe"``)."""
    return {"run": "the run pipe", "branch": "the branch pipe", "cap": "the weld cap"}.get(
        name, f"the {name}"
    )


class ClearanceCheck(Check):
    """Every body at least ``min_clearance`` off the part on every sample (check ``clearance``).

    Each violation names the body (``Violation.body``) and the solid it comes nearest to there
    (``Violation.solid``: a name of ``Weld.solids`` or ``"clamp ring"``).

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
        # per body: segment -> (excess, q, on surface, side) of its worst sample
        self._where: list[dict[int, tuple[float, FloatArray, bool, int]]] = [
            {} for _ in BODY_NAMES
        ]

    def update(self, block: SampleBlock, motions: Sequence[MotionKind]) -> None:
        if len(block) == 0:
            return
        cartesian = np.array([m is MotionKind.CARTESIAN for m in motions], dtype=bool)
        on_surface = cartesian[block.segment]
        q, side = np.asarray(block.q), np.asarray(block.side)
        d, measured = bounded_distances(self.arm, q, on_surface, side, self.limit)
        for i, body in enumerate(BODY_NAMES):
            low = float(d[measured, i].min())
            old = self.min_clearance_m[body]
            self.min_clearance_m[body] = low if old is None else min(old, low)
            excess = self.limit - d[:, i] - CLEARANCE_TOL
            self._worst[i].update(block, excess, d[:, i])
            for k in worst_per_segment(excess, block.segment):
                seg, e = int(block.segment[k]), float(excess[k])
                if seg not in self._where[i] or e > self._where[i][seg][0]:
                    self._where[i][seg] = (e, q[k].copy(), bool(on_surface[k]), int(side[k]))

    def violations(self) -> list[Violation]:
        out = []
        for i, body in enumerate(BODY_NAMES):
            for v in self._worst[i].violations():
                _, q, surf, side = self._where[i][v.segment]  # type: ignore[index]
                solid = self.arm.nearest_solids(q, on_surface=[surf], side=[side])[0][i]
                what = f"clearance of {body} from {solid_phrase(solid)} [m]"
                out.append(replace(v, body=body, solid=solid,
                                   message=v.message.replace(self._worst[i].what, what, 1)))
        return out
