"""Straight lines and circle arcs, and a translated copy of any curve.

All positions are in the base frame F0 (``z0`` is the axis of the pipe the manipulator is
clamped around), in metres. Lines and circles have a constant speed ``|Phi'(u)|``, so their arc
length and its inverse are closed-form.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import InputError
from pipescan.geometry.curves.base import (
    TWO_PI,
    Z0,
    Curve,
    _params,
    _positive,
    _stack,
    _unit,
    _vec3,
    check_range,
)

__all__ = ["Line", "AxialLine", "CircleArc", "ShiftedCurve"]


@dataclass(frozen=True)
class Line(Curve):
    """Straight segment from ``start`` to ``end``, parametrized by arc length ``u``.

    The parameter interval is ``[0, length]``.

    Parameters
    ----------
    start, end : array_like, shape (3,) [m]
    """

    start: NDArray[np.float64]
    end: NDArray[np.float64]

    def __post_init__(self) -> None:
        start = _vec3("Line.start", self.start)
        end = _vec3("Line.end", self.end)
        if np.linalg.norm(end - start) < 1e-12:
            raise InputError("Line.end must differ from Line.start (zero-length line)")
        object.__setattr__(self, "start", start)
        object.__setattr__(self, "end", end)

    @property
    def length(self) -> float:
        """Length of the segment [m]."""
        return float(np.linalg.norm(self.end - self.start))

    @property
    def direction(self) -> NDArray[np.float64]:
        """Unit direction from ``start`` to ``end``, shape (3,)."""
        return (self.end - self.start) / self.length

    @property
    def interval(self) -> tuple[float, float]:
        return (0.0, self.length)

    @property
    def nominal_speed(self) -> float:
        return 1.0

    @property
    def constant_speed(self) -> float:
        """``|Phi'(u)|``, the same at every ``u`` (1: the parameter is the arc length)."""
        return 1.0

    def point(self, u: ArrayLike) -> NDArray[np.float64]:
        u = _params(u)
        return self.start + u[..., None] * self.direction

    def d1(self, u: ArrayLike) -> NDArray[np.float64]:
        u = _params(u)
        return np.broadcast_to(self.direction, u.shape + (3,)).copy()

    def d2(self, u: ArrayLike) -> NDArray[np.float64]:
        u = _params(u)
        return np.zeros(u.shape + (3,))


@dataclass(frozen=True)
class AxialLine(Curve):
    """The line ``(x, y, Z)`` parallel to ``z0``, parametrized by its height ``Z`` in ``[z0, z1]``.

    Parameters
    ----------
    x, y : float [m]
    z0, z1 : float [m]
        ``z0 < z1``.
    """

    x: float
    y: float
    z0: float
    z1: float

    def __post_init__(self) -> None:
        check_range(self.z0, self.z1, "AxialLine")

    @property
    def interval(self) -> tuple[float, float]:
        return (float(self.z0), float(self.z1))

    @property
    def nominal_speed(self) -> float:
        return 1.0

    @property
    def constant_speed(self) -> float:
        """``|Phi'(u)|``, the same at every ``u`` (1: the parameter is the height)."""
        return 1.0

    @property
    def length(self) -> float:
        """Length of the segment [m]."""
        return float(self.z1 - self.z0)

    def point(self, u: ArrayLike) -> NDArray[np.float64]:
        z = _params(u)
        return _stack(self.x, self.y, z)

    def d1(self, u: ArrayLike) -> NDArray[np.float64]:
        z = _params(u)
        return np.broadcast_to(Z0, z.shape + (3,)).copy()

    def d2(self, u: ArrayLike) -> NDArray[np.float64]:
        z = _params(u)
        return np.zeros(z.shape + (3,))


@dataclass(frozen=True)
class CircleArc(Curve):
    """Circle ``centre + radius (cos u e1 + sin u e2)`` for ``u`` in ``[u0, u1]`` [rad].

    Parameters
    ----------
    centre : array_like, shape (3,) [m]
    radius : float [m]
    e1, e2 : array_like, shape (3,)
        Orthonormal in-plane axes (normalized here; ``e2`` is orthogonalized against ``e1``).
    u0, u1 : float [rad]
        The parameter interval, ``u0 < u1``.
    """

    centre: NDArray[np.float64]
    radius: float
    e1: NDArray[np.float64]
    e2: NDArray[np.float64]
    u0: float = 0.0
    u1: float = TWO_PI

    def __post_init__(self) -> None:
        object.__setattr__(self, "centre", _vec3("CircleArc.centre", self.centre))
        object.__setattr__(self, "radius", _positive("CircleArc.radius", self.radius))
        e1 = _unit("CircleArc.e1", self.e1)
        e2 = _vec3("CircleArc.e2", self.e2)
        e2 = e2 - np.dot(e2, e1) * e1
        if np.linalg.norm(e2) < 1e-9:
            raise InputError("CircleArc.e2 must not be parallel to CircleArc.e1")
        object.__setattr__(self, "e1", e1)
        object.__setattr__(self, "e2", e2 / np.linalg.norm(e2))
        if not (np.isfinite(self.u0) and np.isfinite(self.u1) and self.u0 < self.u1):
            raise InputError(f"CircleArc needs u0 < u1, got u0={self.u0!r}, u1={self.u1!r}")

    @property
    def interval(self) -> tuple[float, float]:
        return (float(self.u0), float(self.u1))

    @property
    def period(self) -> float | None:
        return TWO_PI

    @property
    def nominal_speed(self) -> float:
        return self.radius

    @property
    def constant_speed(self) -> float:
        """``|Phi'(u)|``, the same at every ``u``: the radius [m/rad]."""
        return self.radius

    def point(self, u: ArrayLike) -> NDArray[np.float64]:
        u = _params(u)[..., None]
        return self.centre + self.radius * (np.cos(u) * self.e1 + np.sin(u) * self.e2)

    def d1(self, u: ArrayLike) -> NDArray[np.float64]:
        u = _params(u)[..., None]
        return self.radius * (-np.sin(u) * self.e1 + np.cos(u) * self.e2)

    def d2(self, u: ArrayLike) -> NDArray[np.float64]:
        u = _params(u)[..., None]
        return -self.radius * (np.cos(u) * self.e1 + np.sin(u) * self.e2)


@dataclass(frozen=True)
class ShiftedCurve(Curve):
    """``base.point(w) + shift`` for ``w`` in ``[w0, w1]`` (a translated copy of a curve)."""

    base: Curve
    shift: NDArray[np.float64]
    w0: float
    w1: float

    def __post_init__(self) -> None:
        check_range(self.w0, self.w1, "ShiftedCurve")
        object.__setattr__(self, "shift", np.asarray(self.shift, dtype=float).reshape(3))

    @property
    def interval(self) -> tuple[float, float]:
        return (float(self.w0), float(self.w1))

    @property
    def nominal_speed(self) -> float:
        return self.base.nominal_speed

    def point(self, u: ArrayLike) -> NDArray[np.float64]:
        return self.base.point(u) + self.shift

    def d1(self, u: ArrayLike) -> NDArray[np.float64]:
        return self.base.d1(u)

    def d2(self, u: ArrayLike) -> NDArray[np.float64]:
        return self.base.d2(u)

    def derivatives(
        self, u: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        p, d1, d2 = self.base.derivatives(u)
        return p + self.shift, d1, d2
