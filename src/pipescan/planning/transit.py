"""Approach and retract moves clear of the part: lift along the surface normal first if needed.

The plain transit (:func:`pipescan.planning.timeline`'s) turns ``theta1`` at the home posture
and changes the posture at the stand-off's azimuth. When one of its moves would bring a body
of the arm within ``min_clearance`` of the part, the transit is planned again through a lifted
pose: the stand-off point moved further out along the outward surface normal, by each of
:data:`LIFTS` in turn, ``phi`` held. The approach then runs home -> turn -> lifted pose ->
stand-off, the retract stand-off -> lifted pose -> home posture -> home. Where turning in the
home posture itself hits the part (a home posture clear at its own azimuth but not at every
one, on a tee whose run pipe comes up to the arm), ``theta1`` turns in another posture: the
lifted pose's own, then the tucked posture (:func:`tucked_posture`: the slide drawn in,
pointing out from the pipe, the last link too), from the stand-off itself or a lifted pose. A
lifted pose outside the joint limits is not tried. The first candidate whose moves are all
clear is kept. When none is, the plain transit stays and the ``clearance`` check reports it:
the move is blocked.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from pipescan.errors import SingularityError, UnreachableError
from pipescan.kinematics.design import JointLimits
from pipescan.kinematics.manipulator import Manipulator
from pipescan.planning.arm_clearance import ArmClearance
from pipescan.planning.profile import MotionProfile, joint_move

__all__ = ["LIFTS", "TUCK_MARGIN", "TransitGuard", "clear_transit", "tucked_posture"]

FloatArray = NDArray[np.float64]

#: The extra lifts [m] beyond the stand-off tried, in order.
LIFTS: tuple[float, ...] = (0.03, 0.06, 0.1, 0.15, 0.2, 0.3, 0.4)

#: How far [m] the tucked slide stays above its lower limit and the ``min_d3`` margin.
TUCK_MARGIN = 0.01

#: Time step [s] at which a candidate move is measured.
CHECK_STEP = 0.01


def tucked_posture(limits: JointLimits, min_d3: float) -> FloatArray:
    """The posture ``theta2, d3, theta4`` (3,) in which ``theta1`` can turn clear of the part:
    the slide horizontal and pointing out from the pipe (``theta2 = pi/2``), drawn in to
    :data:`TUCK_MARGIN` above its lower limit and the ``min_d3`` margin, the last link pointing
    out too (``theta2 + theta4 = 0``); each clipped into its limits."""
    lo, hi = np.asarray(limits.position_min, float), np.asarray(limits.position_max, float)
    theta2 = float(np.clip(0.5 * np.pi, lo[1], hi[1]))
    d3 = float(min(max(lo[2], min_d3) + TUCK_MARGIN, hi[2]))
    return np.array([theta2, d3, float(np.clip(-theta2, lo[3], hi[3]))])


@dataclass(frozen=True)
class TransitGuard:
    """What a transit must keep clear of, and how to lift off the surface.

    Attributes
    ----------
    manipulator : Manipulator
    arm : ArmClearance
    min_clearance : float [m]
    tuck : ndarray, shape (3,), optional
        The tucked turn posture ``theta2, d3, theta4`` [rad, m, rad] (None: not tried).
    """

    manipulator: Manipulator
    arm: ArmClearance
    min_clearance: float
    tuck: FloatArray | None = None

    def within_limits(self, q: FloatArray) -> bool:
        """Whether ``q`` (4,) lies within the joint position limits."""
        lim = self.manipulator.limits
        return bool(np.all(q >= np.asarray(lim.position_min))
                    and np.all(q <= np.asarray(lim.position_max)))  # fmt: skip

    def clear(self, moves: Sequence[MotionProfile]) -> bool:
        """Whether every body stays ``min_clearance`` off the part along the moves."""
        for move in moves:
            t = np.linspace(0.0, move.duration, max(3, int(move.duration / CHECK_STEP) + 2))
            q = move.evaluate(t)[0]
            if float(self.arm.distances(q).min()) < self.min_clearance:
                return False
        return True

    def lifted(self, q_standoff: FloatArray, normal: FloatArray, lift: float) -> FloatArray:
        """The configuration ``lift`` metres further out along ``-normal`` (the inward normal
        given), ``phi`` held, near ``q_standoff``."""
        x = np.asarray(self.manipulator.forward(q_standoff), dtype=float)
        x[:3] -= lift * np.asarray(normal, dtype=float)
        return np.asarray(self.manipulator.inverse(x, near=q_standoff), dtype=float)


def clear_transit(
    plain: Callable[..., list[MotionProfile]],
    q_from: FloatArray,
    q_to: FloatArray,
    *,
    approach: bool,
    guard: TransitGuard | None,
    normal: FloatArray | None,
    limits: tuple[FloatArray, FloatArray, FloatArray],
) -> list[MotionProfile]:
    """The transit from ``q_from`` to ``q_to``, lifted first where the plain one is not clear.

    Parameters
    ----------
    plain : callable (q_a, q_b[, posture]) -> list of MotionProfile
        The plain transit between two configurations (home and a pose off the surface),
        turning ``theta1`` in ``posture`` (``theta2, d3, theta4``, shape (3,); the home
        posture when not given).
    q_from, q_to : ndarray, shape (4,)
        The approach runs from home to the stand-off, the retract from the stand-off home.
    approach : bool
        Which of the two this is.
    guard : TransitGuard or None
        Without it, the plain transit.
    normal : ndarray, shape (3,) or None
        The inward surface normal at the stand-off's foot.
    limits : (velocity, acceleration, jerk)
        The joint limits, shape (4,) each, for the lift move.

    Returns
    -------
    list of MotionProfile
    """
    moves = plain(q_from, q_to)
    if guard is None or normal is None or guard.clear(moves):
        return moves
    standoff = q_to if approach else q_from
    lifts = []
    for lift in LIFTS:
        try:
            q_lift = guard.lifted(standoff, normal, lift)
        except (UnreachableError, SingularityError):
            continue
        if guard.within_limits(q_lift):
            lifts.append(q_lift)
    # where theta1 turns: in the home posture (None), the lifted pose's own, the tucked one
    turns: list[Callable[[FloatArray], FloatArray | None]] = [lambda q: None, lambda q: q[1:]]
    if guard.tuck is not None:
        tucked = np.asarray(guard.tuck, dtype=float)
        turns.append(lambda q: tucked)
    for turn in turns:
        # in another posture, the turn may clear from the stand-off itself (no lift)
        for q_lift in lifts if turn is turns[0] else [standoff, *lifts]:
            held = turn(q_lift)
            extra = [] if q_lift is standoff else [
                joint_move(q_lift, q_to, *limits) if approach else
                joint_move(q_from, q_lift, *limits)]  # fmt: skip
            if approach:
                candidate = plain(q_from, q_lift, held) + extra
            else:
                candidate = extra + plain(q_lift, q_to, held)
            if guard.clear(candidate):
                return candidate
    return moves
