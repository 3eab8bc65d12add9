"""The path speed the joints allow: joint path derivatives and the time-scaling factor of a piece.

A Cartesian piece (a sweep, an index move, a simple path, a touch-down or a lift-off) is timed by
a rest-to-rest profile ``s(t)`` of its arc length. Along the piece, the joints follow ``q(s)``,
so with ``q' = dq/ds``, ``q'' = d2q/ds2``, ``q''' = d3q/ds3``::

    dq   = q' sdot
    ddq  = q' sddot + q'' sdot^2
    dddq = q' sdddot + 3 q'' sdot sddot + q''' sdot^3

and a profile held to ``|sdot| <= v``, ``|sddot| <= a``, ``|sdddot| <= j`` moves each joint at
most at ``|q'| v``, ``|q'| a + |q''| v^2`` and ``|q'| j + 3 |q''| v a + |q'''| v^3``. Scaling the
profile in time by ``k <= 1`` (limits ``k v, k^2 a, k^3 j``) scales these bounds by ``k, k^2,
k^3``; :func:`speed_factor` takes the largest ``k`` that keeps every bound within
:data:`LIMIT_MARGIN` of the joint's limit. :func:`path_limits` starts from there and gives back
what the joints leave: the speed first (the cruise speed), then the jerk, then the acceleration,
each the largest that keeps every bound within the margin. Often a joint's jerk or acceleration
limit binds only while the path speeds up and slows down, and the cruise speed stays
``MotionSpec.speed``.

``q'`` and ``q''`` come from the instantaneous models with the path as the time (``sdot = 1``,
``sddot = 0``): ``q' = J^-1 x'``, ``q'' = J^-1 (x'' - Jdot(q, q') q')``, with ``x'`` and ``x''``
the arc-length derivatives of the pose (the curve's point and the orientation rule's ``phi``);
``q'''`` is the central difference of ``q''`` along the piece.
"""

from __future__ import annotations

import enum
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from pipescan.geometry.curves import Curve
from pipescan.kinematics.manipulator import JOINT_NAMES, Manipulator
from pipescan.planning.orientation import orientation_from_normal, orientation_rates
from pipescan.planning.segments import Surface

__all__ = [
    "LIMIT_MARGIN",
    "POINT_STEP",
    "MIN_POINTS",
    "MAX_POINTS",
    "Quantity",
    "Slowdown",
    "PathDerivatives",
    "joint_path_derivatives",
    "speed_factor",
    "PathLimits",
    "path_limits",
]

FloatArray = NDArray[np.float64]

#: The fraction of each joint limit the bounds may reach: 3 % is kept back for what lies between
#: the points the derivatives are taken at (tests show the bounds move by far less between a
#: piece's points and ten times as many).
LIMIT_MARGIN = 0.97
#: The largest arc-length step between the points of a piece the derivatives are taken at [m].
POINT_STEP = 0.002
#: The fewest points per piece.
MIN_POINTS = 33
#: The most points per piece (a piece longer than 8 m gets them farther apart than
#: :data:`POINT_STEP`; a memory bound, far beyond a weld's scan pieces).
MAX_POINTS = 4097


class Quantity(enum.Enum):
    """What a slowdown keeps within its limit (the report's ``quantity``)."""

    VELOCITY = "velocity"
    ACCELERATION = "acceleration"
    JERK = "jerk"
    #: The ultrasonic instrument's data rate (the speed cap of the acquisition).
    DATA_RATE = "data_rate"


@dataclass(frozen=True)
class Slowdown:
    """One reason a piece moves slower than the motion limits: a joint's rate, or the data rate.

    Attributes
    ----------
    quantity : Quantity
    factor : float
        In ``(0, 1)``. From :func:`speed_factor`: the time-scaling factor the quantity allows
        (limits ``factor``, ``factor^2``, ``factor^3`` times those asked for). On a timed piece
        (:func:`pipescan.planning.timeline.time_path`): the piece's duration before the
        slowdown over its duration after it.
    joint : str or None
        The limiting joint's name (None for the data rate).
    """

    quantity: Quantity
    factor: float
    joint: str | None = None


@dataclass(frozen=True)
class PathDerivatives:
    """The joint path along a piece and its derivatives with respect to arc length.

    Attributes
    ----------
    s : ndarray, shape (n,) [m]
        Arc length of the points from the piece's start (trapezoidal).
    q : ndarray, shape (n, 4) [rad, rad, m, rad]
    q1, q2, q3 : ndarray, shape (n, 4)
        ``dq/ds`` [rad/m, rad/m, m/m, rad/m], ``d2q/ds2`` [per m^2], ``d3q/ds3`` [per m^3].
    """

    s: FloatArray
    q: FloatArray
    q1: FloatArray
    q2: FloatArray
    q3: FloatArray


def _points(length: float) -> int:
    return int(np.clip(np.ceil(length / POINT_STEP) + 1, MIN_POINTS, MAX_POINTS))


def joint_path_derivatives(
    manipulator: Manipulator,
    curve: Curve,
    surface: Surface,
    *,
    fixed_phi: float | None = None,
    points: int | None = None,
) -> PathDerivatives:
    """``q(s)`` and its first three arc-length derivatives at points spread along a curve.

    Parameters
    ----------
    manipulator : Manipulator
    curve : Curve
        Moved along over its whole interval; ``|d1| > 0`` everywhere.
    surface : Surface
        For the orientation rule's normal (unused with ``fixed_phi``).
    fixed_phi : float, optional
        ``phi`` [rad] held along the curve (touch-down and lift-off lines); without it ``phi``
        follows the orientation rule of the surface's normal.
    points : int, optional
        Number of points, evenly spaced in the curve parameter, at least 5; by default one every
        :data:`POINT_STEP` of arc length, at least :data:`MIN_POINTS` and at most
        :data:`MAX_POINTS`.

    Returns
    -------
    PathDerivatives

    Raises
    ------
    UnreachableError, SingularityError
        A point the manipulator cannot reach regularly.
    """
    u0, u1 = curve.interval
    n = _points(float(curve.length)) if points is None else max(5, int(points))
    u = np.linspace(u0, u1, n)
    pos, d1, d2 = curve.derivatives(u)
    speed = np.linalg.norm(d1, axis=-1)
    # arc length as the time: udot = 1 / |d1|, uddot = -(d1 . d2) / |d1|^4
    udot = 1.0 / speed
    uddot = -np.sum(d1 * d2, axis=-1) * udot**4
    x, x1, x2 = np.empty((n, 4)), np.empty((n, 4)), np.empty((n, 4))
    x[:, :3] = pos
    x1[:, :3] = d1 * udot[:, None]
    x2[:, :3] = d2 * (udot**2)[:, None] + d1 * uddot[:, None]
    if fixed_phi is not None:
        x[:, 3], x1[:, 3], x2[:, 3] = fixed_phi, 0.0, 0.0
    else:
        normals, n1, n2 = surface.inward_normal_derivatives(pos, d1, d2)
        phi_u, phi_uu = orientation_rates(manipulator, pos, d1, d2, normals, n1, n2)
        x[:, 3] = np.unwrap(orientation_from_normal(manipulator, pos, normals))
        x1[:, 3] = phi_u * udot
        x2[:, 3] = phi_uu * udot**2 + phi_u * uddot
    q = manipulator.inverse_path(x)
    q1 = manipulator.joint_velocity(q, x1)
    q2 = manipulator.joint_acceleration(q, q1, x1, x2)
    q3 = np.gradient(q2, u, axis=0, edge_order=2) * udot[:, None]
    steps = 0.5 * (speed[1:] + speed[:-1]) * np.diff(u)
    s = np.concatenate([[0.0], np.cumsum(steps)])
    return PathDerivatives(s, q, q1, q2, q3)


def speed_factor(
    derivatives: PathDerivatives,
    limits: tuple[FloatArray, FloatArray, FloatArray],
    speed: float,
    acceleration: float,
    jerk: float,
    *,
    margin: float = LIMIT_MARGIN,
) -> Slowdown | None:
    """The largest time-scaling factor ``k <= 1`` of a piece's profile that the joints allow.

    Parameters
    ----------
    derivatives : PathDerivatives
        Along the piece.
    limits : (velocity, acceleration, jerk)
        The joint limits, shape (4,) each.
    speed, acceleration, jerk : float
        The profile's limits on ``|sdot|`` [m/s], ``|sddot|`` [m/s^2], ``|sdddot|`` [m/s^3].
    margin : float
        The fraction of each joint limit the bounds may reach, in ``(0, 1]``.

    Returns
    -------
    Slowdown or None
        None when ``k = 1`` (the profile keeps every joint within ``margin`` of its limits);
        else the factor, with the joint and the quantity that set it.
    """
    v, a, j = float(speed), float(acceleration), float(jerk)
    d1 = np.abs(derivatives.q1)
    d2 = np.abs(derivatives.q2)
    d3 = np.abs(derivatives.q3)
    vel, acc, jrk = (margin * np.asarray(lim, dtype=float) for lim in limits)
    bound_v = np.max(d1 * v, axis=0)
    bound_a = np.max(d1 * a + d2 * v * v, axis=0)
    bound_j = np.max(d1 * j + 3.0 * d2 * v * a + d3 * v**3, axis=0)
    with np.errstate(divide="ignore"):
        factors = np.stack([
            np.where(bound_v > 0.0, vel / bound_v, np.inf),
            np.sqrt(np.where(bound_a > 0.0, acc / bound_a, np.inf)),
            np.cbrt(np.where(bound_j > 0.0, jrk / bound_j, np.inf)),
        ])  # fmt: skip
    row, joint = np.unravel_index(int(np.argmin(factors)), factors.shape)
    k = float(factors[row, joint])
    if k >= 1.0:
        return None
    quantity = (Quantity.VELOCITY, Quantity.ACCELERATION, Quantity.JERK)[int(row)]
    return Slowdown(quantity, k, JOINT_NAMES[int(joint)])


@dataclass(frozen=True)
class PathLimits:
    """The limits of a piece's profile the joints allow, and what set them.

    Attributes
    ----------
    speed, acceleration, jerk : float
        Limits on ``|sdot|`` [m/s], ``|sddot|`` [m/s^2], ``|sdddot|`` [m/s^3], each at most the
        one asked for.
    limiting : Slowdown
        The joint and quantity that bind first, with the time-scaling factor they alone allow.
    """

    speed: float
    acceleration: float
    jerk: float
    limiting: Slowdown


_BISECTIONS = 30


def path_limits(
    derivatives: PathDerivatives,
    limits: tuple[FloatArray, FloatArray, FloatArray],
    speed: float,
    acceleration: float,
    jerk: float,
    *,
    margin: float = LIMIT_MARGIN,
) -> PathLimits | None:
    """The largest path limits, speed first, that keep every joint within ``margin`` of its limits.

    From the time-scaled limits of :func:`speed_factor` (``k v, k^2 a, k^3 j``) the acceleration
    and jerk are first lowered to those of the time scale ``k / 2``; then the speed, the jerk
    and the acceleration are raised in turn, each by bisection towards the one asked for, as far
    as every bound stays within the margin (each bound grows with each limit, so every step
    keeps the limits feasible).

    Parameters
    ----------
    As :func:`speed_factor`.

    Returns
    -------
    PathLimits or None
        None when the limits asked for keep the joints within the margin.
    """
    limiting = speed_factor(derivatives, limits, speed, acceleration, jerk, margin=margin)
    if limiting is None:
        return None
    d1 = np.abs(derivatives.q1)
    d2 = np.abs(derivatives.q2)
    d3 = np.abs(derivatives.q3)
    vel, acc, jrk = (margin * np.asarray(lim, dtype=float) for lim in limits)

    def feasible(v: float, a: float, j: float) -> bool:
        return bool(
            np.all(d1 * v <= vel)
            and np.all(d1 * a + d2 * v * v <= acc)
            and np.all(d1 * j + 3.0 * d2 * v * a + d3 * v**3 <= jrk)
        )

    def raised(lo: float, hi: float, at: Callable[[float], bool]) -> float:
        if at(hi):
            return hi
        for _ in range(_BISECTIONS):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if at(mid) else (lo, mid)
        return lo

    k = limiting.factor
    v = raised(k * speed, speed, lambda x: feasible(x, k**2 * acceleration / 4.0,
                                                   k**3 * jerk / 8.0))  # fmt: skip
    j = raised(k**3 * jerk / 8.0, jerk, lambda x: feasible(v, k**2 * acceleration / 4.0, x))
    a = raised(k**2 * acceleration / 4.0, acceleration, lambda x: feasible(v, x, j))
    return PathLimits(v, a, j, limiting)
