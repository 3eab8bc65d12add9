"""The clearance check: every body of the arm stays ``min_clearance`` off the part on every sample.

The bodies and solids are :class:`~pipescan.planning.arm_clearance.ArmClearance`'s. Samples
are measured in strides (:func:`stride_for`: every 32 ms of the grid or so): every
``stride``-th sample of the plan exactly, and each sample after
it, up to the next, by a bound: the measured distance less the most any point of that body can
have moved between the two configurations,

    |dp| <= L1 |d theta1| + L2 |d theta2| + |d d3| + L4 |d theta4|,

with ``L1`` the largest distance of a body point from the pipe axis, ``L2`` and ``L4`` from the
joint-2 and joint-4 axes (a point moves at most its lever arm times the angle; the triangle
inequality adds the joints). Where a bound falls below ``min_clearance``, or the probe goes on
or off the surface or changes side since the measured sample, the sample is measured exactly
too. So the check misses no sample closer than ``min_clearance``, each violation is a measured
sample, and each body's reported minimum is the smallest measured one. Which samples are
measured depends on the plan alone, not on how its samples are cut into blocks, so neither
does the report.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import cast

import numpy as np
from numpy.typing import NDArray

from pipescan.planning.arm_clearance import BODY_NAMES, ArmClearance, solid_phrase
from pipescan.planning.checks.report import Violation
from pipescan.planning.checks.worst import Check, WorstPerSegment
from pipescan.planning.samples import MotionKind, SampleBlock

__all__ = [
    "CLEARANCE_TOL", "STRIDE", "STRIDE_TIME", "stride_for", "Anchor", "ClearanceCheck",
    "bounded_distances",
]  # fmt: skip

FloatArray = NDArray[np.float64]

#: How far [m] below ``min_clearance`` a body may come before the check reports it (rounding).
CLEARANCE_TOL = 1e-9

#: Every how many samples the bodies are measured exactly, by default.
STRIDE = 8

#: The time [s] between measured samples on a plan's grid (:func:`stride_for`).
STRIDE_TIME = 0.032


def stride_for(sample_time: float) -> int:
    """Every how many samples of a grid of ``sample_time`` [s] the bodies are measured: one
    every :data:`STRIDE_TIME` or so (8 on the default 4 ms grid, 32 on a 1 ms one), the arm
    moving about as far between them on any grid."""
    return max(1, round(STRIDE_TIME / sample_time)) if sample_time > 0 else STRIDE


def _levers(arm: ArmClearance) -> tuple[FloatArray, FloatArray]:
    """Weights of the joint displacements in each body's motion bound: ``W0 + D W1``, shapes
    (4, 4) each [m/rad], for a slide no longer than ``D`` [m] between the two configurations.

    Row ``b`` is body ``b``'s ``(L1, L2, 1, L4)``: its points' largest distance from the pipe
    axis (``theta1`` turns the whole arm about it), from the joint-2 axis and from the joint-4
    axis; ``d3`` moves links 2 and 3 and the holder by as much as itself. Link 1 moves with
    ``theta1`` alone, link 2 not with ``theta4``. A capsule's distance is its segment's less the
    radius, so the segments' points are what move.
    """
    d = arm.design
    a1, a4 = abs(d.a1), abs(d.a4)
    tip = a4 + abs(d.xk) + abs(d.yk) + abs(d.zk) + math.hypot(*arm.holder)
    w0 = np.array([
        [max(a1, abs(arm.link1_start)), 0.0, 0.0, 0.0],
        [a1, 0.0, 1.0, 0.0],
        [a1 + a4, a4, 1.0, a4],
        [a1 + tip, tip, 1.0, tip],
    ])  # fmt: skip
    w1 = np.array([[0.0, 0.0, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0],
                   [1.0, 1.0, 0.0, 0.0]])  # fmt: skip
    return w0, w1


@dataclass(frozen=True)
class Anchor:
    """A measured sample that the next samples are bounded from: its configuration (4,), where
    the probe was, its side code and its bodies' distances (4,) [m]."""

    q: FloatArray
    on_surface: bool
    side: int
    distance: FloatArray


def bounded_distances(
    arm: ArmClearance,
    q: FloatArray,
    on_surface: NDArray[np.bool_],
    side: NDArray[np.int64],
    limit: float,
    *,
    stride: int = STRIDE,
    offset: int = 0,
    carry: Anchor | None = None,
) -> tuple[FloatArray, NDArray[np.bool_], Anchor | None]:
    """Each body's distance on every sample, measured or bounded from below (module text).

    The samples measured depend on the samples alone, not on how they are cut into blocks:
    every ``stride``-th of the plan (by its index ``offset + i``), each sample between bounded
    from the last of those before it (``carry``, from the block before, for the block's first).

    Parameters
    ----------
    arm : ArmClearance
    q : ndarray, shape (n, 4)
    on_surface : ndarray of bool, shape (n,)
    side : ndarray of int, shape (n,)
    limit : float [m]
        Samples whose bound is below it are measured.
    stride : int
    offset : int
        The plan's index of the first sample.
    carry : Anchor, optional
        The last sample of the plan before ``offset`` with an index a multiple of ``stride``
        (None: the first sample is measured and bounds the next).

    Returns
    -------
    distance : ndarray, shape (n, 4) [m]
        Exact where measured, a lower bound elsewhere (never below ``limit`` there).
    measured : ndarray of bool, shape (n,)
        The samples measured.
    carry : Anchor or None
        The anchor to pass with the next block.
    """
    n = q.shape[0]
    if n == 0:
        return np.zeros((0, 4)), np.zeros(0, bool), carry
    own = (offset + np.arange(n)) % stride == 0
    if carry is None:
        own[0] = True
    rows = np.flatnonzero(own)
    out = np.empty((n, 4))
    out[rows] = arm.distances(q[rows], on_surface=on_surface[rows], side=side[rows])
    # the anchor of each sample: the last own one at or before it, else the carried one (row n)
    anchor = np.maximum.accumulate(np.where(own, np.arange(n), -1))
    anchor[anchor < 0] = n
    if carry is None:
        qx, sx, cx, dx = q, on_surface, side, out
    else:
        qx = np.vstack([q, carry.q[None]])
        sx = np.append(on_surface, carry.on_surface)
        cx = np.append(side, carry.side)
        dx = np.vstack([out, carry.distance[None]])
    step = np.abs(q - qx[anchor])
    slide = np.maximum(np.abs(q[:, 2]), np.abs(qx[anchor, 2]))[:, None]
    w0, w1 = _levers(arm)
    bound = dx[anchor] - (step @ w0.T + slide * (step @ w1.T))
    same = (on_surface == sx[anchor]) & (side == cx[anchor])
    measured = own.copy()
    todo = np.flatnonzero(~own & (~same | np.any(bound < limit, axis=1)))
    out[~own] = bound[~own]
    if todo.size:
        out[todo] = arm.distances(q[todo], on_surface=on_surface[todo], side=side[todo])
        measured[todo] = True
    if rows.size == 0:  # no sample of this block starts a stride
        return out, measured, carry
    last = rows[-1]
    return out, measured, Anchor(q[last].copy(), bool(on_surface[last]), int(side[last]),
                                 out[last].copy())  # fmt: skip


class ClearanceCheck(Check):
    """Every body at least ``min_clearance`` off the part on every sample (check ``clearance``).

    Each violation names the body (``Violation.body``) and the solid it comes nearest to there
    (``Violation.solid``: a name of ``Weld.solids`` or ``"clamp ring"``).

    Parameters
    ----------
    arm : ArmClearance
    min_clearance : float [m]
    stride : int
        Every how many samples the bodies are measured (:func:`stride_for`).

    Attributes
    ----------
    min_clearance_m : dict of str to float or None
        The smallest signed distance of each body (:data:`BODY_NAMES`) over the samples fed
        [m]; None before any. :meth:`nearest_places` says where.
    """

    def __init__(self, arm: ArmClearance, min_clearance: float, *, stride: int = STRIDE) -> None:
        self.arm = arm
        self.limit = float(min_clearance)
        self.stride = int(stride)
        self.min_clearance_m: dict[str, float | None] = dict.fromkeys(BODY_NAMES)
        self._worst = [WorstPerSegment("clearance", self.limit, f"clearance of {b} [m]")
                       for b in BODY_NAMES]  # fmt: skip
        self._carry: Anchor | None = None
        # per body: (t, segment, q, on surface, side) of its smallest clearance
        self._nearest: list[tuple[float, int, FloatArray, bool, int] | None] = [None] * 4

    def update(self, block: SampleBlock, motions: Sequence[MotionKind]) -> None:
        if len(block) == 0:
            return
        cartesian = np.array([m is MotionKind.CARTESIAN for m in motions], dtype=bool)
        on_surface = cartesian[block.segment]
        q, side = np.asarray(block.q), np.asarray(block.side)
        d, measured, self._carry = bounded_distances(self.arm, q, on_surface, side, self.limit,
                                                     stride=self.stride, offset=block.start,
                                                     carry=self._carry)
        for i, body in enumerate(BODY_NAMES):
            if measured.any():
                rows = np.flatnonzero(measured)
                k = int(rows[np.argmin(d[rows, i])])
                low, old = float(d[k, i]), self.min_clearance_m[body]
                if old is None or low < old:  # the first of equal minima stays
                    self.min_clearance_m[body] = low
                    self._nearest[i] = (float(block.t[k]), int(block.segment[k]), q[k].copy(),
                                        bool(on_surface[k]), int(side[k]))  # fmt: skip
            excess = self.limit - d[:, i] - CLEARANCE_TOL
            # each segment's worst sample keeps its pose, to name the solid it comes near
            self._worst[i].update(block, excess, d[:, i],
                                  keep=lambda k: (q[k].copy(), bool(on_surface[k]),
                                                  int(side[k])))  # fmt: skip

    def nearest_places(self) -> dict[str, dict[str, float | int | str]] | None:
        """Where each body comes nearest to the part: ``{body: {"t_s", "segment", "solid"}}``
        (the time [s] and segment of its smallest clearance, and the solid it is nearest to
        there); None before any sample."""
        if any(n is None for n in self._nearest):
            return None
        out: dict[str, dict[str, float | int | str]] = {}
        for i, body in enumerate(BODY_NAMES):
            t, seg, q, surf, side = self._nearest[i]  # type: ignore[misc]
            solid = self.arm.nearest_solids(q, on_surface=[surf], side=[side])[0][i]
            out[body] = {"t_s": t, "segment": seg, "solid": solid}
        return out

    def violations(self) -> list[Violation]:
        out = []
        for i, body in enumerate(BODY_NAMES):
            for v in self._worst[i].violations():
                assert v.segment is not None  # one violation per segment
                pose = cast("tuple[FloatArray, bool, int]", self._worst[i].kept(v.segment))
                q, surf, side = pose
                solid = self.arm.nearest_solids(q, on_surface=[surf], side=[side])[0][i]
                what = f"clearance of {body} from {solid_phrase(solid)} [m]"
                out.append(replace(v, body=body, solid=solid,
                                   message=v.message.replace(self._worst[i].what, what, 1)))
        return out
