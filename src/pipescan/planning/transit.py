"""Approach and retract moves clear of the part: lift along the surface normal first if needed.

The plain transit (:func:`pipescan.planning.timeline`'s) turns ``theta1`` at the home posture
and changes the posture at the stand-off's azimuth. When one of its moves would bring a body
of the arm within ``min_clearance`` of the part, the transit is planned again through a lifted
pose: the stand-off point moved further out along the outward surface normal, by each of
:data:`LIFTS` in turn, ``phi`` held. The approach then runs home -> turn -> lifted pose ->
stand-off, the retract stand-off -> lifted pose -> home posture -> home; the first lift whose
moves are all clear is kept. When none is, the plain transit stays and the ``clearance``
check reports it: the move is blocked.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from pipescan.errors import SingularityError, UnreachableError
from pipescan.kinematics.manipulator import Manipulator
from pipescan.planning.arm_clearance import ArmClearance
from pipescan.planning.profile import MotionProfile, joint_move

__all__ = ["LIFTS", "TransitGuard", "clear_transit"]

FloatArray = NDArray[np.float64]

#: The extra lifts [m] beyond the stand-off tried, in order.
LIFTS: tuple[float, ...] = (0.03, 0.06, 0.1, 0.15, 0.2, 0.3, 0.4)

#: Time step [s] at which a candidate move is measured.
CHECK_STEP = 0.01


@dataclass(frozen=True)
class TransitGuard:
    """What a transit must keep clear of, and how to lift off the surface.

    Attributes
    ----------
    manipulator : Manipulator
    arm : ArmClearance
    min_clearance : float [m]
    """

    manipulator: Manipulator
    arm: ArmClearance
    min_clearance: float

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
    plain: Callable[[FloatArray, FloatArray], list[MotionProfile]],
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
    plain : callable (q_a, q_b) -> list of MotionProfile
        The plain transit between two configurations (home and a pose off the surface).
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
    for lift in LIFTS:
        try:
            q_lift = guard.lifted(standoff, normal, lift)
        except (UnreachableError, SingularityError):
            continue
        if approach:
            candidate = plain(q_from, q_lift) + [joint_move(q_lift, q_to, *limits)]
        else:
            candidate = [joint_move(q_from, q_lift, *limits)] + plain(q_lift, q_to)
        if guard.clear(candidate):
            return candidate
    return moves
