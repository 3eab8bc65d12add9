"""Curves on a cylinder drawn in its unrolled plane: geodesics and parallel curves.

A cylinder of radius ``r`` (:class:`CylinderMap`) unrolls isometrically onto the plane of
coordinates ``q = (t, sigma)``: ``t`` the axial position and ``sigma = r b`` the arc length
about the axis (``b`` the angle from ``e1`` towards ``e2``). Surface distances on the cylinder
are plane distances there (between points whose straight segment stays on the part), a
geodesic is a straight line (a helix on the cylinder), and the curve at surface distance ``v``
from a curve is its plane parallel curve. Positions are in the base frame F0, in metres.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import InputError
from pipescan.geometry.curves.base import Curve, _params, _positive, check_range

__all__ = ["CylinderMap", "CylinderGeodesic", "UnrolledParallelCurve", "Jets", "plane_curvature"]

#: ``jets(w)`` -> the unrolled curve and its first three derivatives in ``w``,
#: shape ``(4,) + w.shape + (2,)`` (``[c, c', c'', c''']``, each ``(t, sigma)`` [m]).
Jets = Callable[[NDArray[np.float64]], NDArray[np.float64]]


def _cross(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.asarray(a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0])


def _dot(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.asarray(np.sum(a * b, axis=-1))


def _left(a: NDArray[np.float64]) -> NDArray[np.float64]:
    """``a`` turned by +90 degrees in the ``(t, sigma)`` plane."""
    return np.stack([-a[..., 1], a[..., 0]], axis=-1)


def plane_curvature(jet: NDArray[np.float64]) -> NDArray[np.float64]:
    """Signed curvature ``(c' x c'') / |c'|^3`` [1/m] of a plane curve from its jet (``jets(w)``);
    positive where the curve turns towards its left normal."""
    c1, c2 = jet[1], jet[2]
    return np.asarray(_cross(c1, c2) / _dot(c1, c1) ** 1.5)


@dataclass(frozen=True)
class CylinderMap:
    """The unrolling of the cylinder ``origin + t axis + radius (cos b e1 + sin b e2)``.

    Parameters
    ----------
    radius : float [m]
    origin, axis, e1, e2 : ndarray, shape (3,)
        A point on the axis, the unit axis and two unit vectors completing a right-handed or
        left-handed orthonormal frame (the unrolling is an isometry either way).
    """

    radius: float
    origin: NDArray[np.float64]
    axis: NDArray[np.float64]
    e1: NDArray[np.float64]
    e2: NDArray[np.float64]

    def __post_init__(self) -> None:
        _positive("CylinderMap.radius", self.radius)
        basis = np.stack([self.axis, self.e1, self.e2]).astype(float)
        if basis.shape != (3, 3) or np.max(np.abs(basis @ basis.T - np.eye(3))) > 1e-12:
            raise InputError("CylinderMap.axis, e1, e2 must be an orthonormal frame")

    def _frame(self, sigma: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Radial and circumferential unit vectors at ``sigma``, shape (..., 3)."""
        b = np.asarray(sigma, dtype=float)[..., None] / self.radius
        c, s = np.cos(b), np.sin(b)
        return c * self.e1 + s * self.e2, -s * self.e1 + c * self.e2

    def point(self, q: ArrayLike) -> NDArray[np.float64]:
        """Cylinder points of unrolled points ``q``, shape (..., 2) -> (..., 3) [m]."""
        q = np.asarray(q, dtype=float)
        radial, _ = self._frame(q[..., 1])
        return self.origin + q[..., 0:1] * self.axis + self.radius * radial

    def vector(self, q: ArrayLike, dq: ArrayLike) -> NDArray[np.float64]:
        """The tangent vector at ``q`` whose unrolled image is ``dq`` (the map's differential),
        shapes (..., 2) -> (..., 3)."""
        q, dq = np.asarray(q, dtype=float), np.asarray(dq, dtype=float)
        _, circ = self._frame(q[..., 1])
        return dq[..., 0:1] * self.axis + dq[..., 1:2] * circ

    def second(self, q: ArrayLike, dq: ArrayLike, ddq: ArrayLike) -> NDArray[np.float64]:
        """Second derivative of the cylinder curve whose unrolled image has derivatives
        ``dq, ddq`` at ``q``, shape (..., 3)."""
        q, dq, ddq = (np.asarray(x, dtype=float) for x in (q, dq, ddq))
        radial, circ = self._frame(q[..., 1])
        return (
            ddq[..., 0:1] * self.axis
            + ddq[..., 1:2] * circ
            - (dq[..., 1:2] ** 2 / self.radius) * radial
        )

    def jet(
        self, q: ArrayLike, dq: ArrayLike, ddq: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """:meth:`point`, :meth:`vector` and :meth:`second` at once (one frame), (..., 3) each."""
        q, dq, ddq = (np.asarray(x, dtype=float) for x in (q, dq, ddq))
        radial, circ = self._frame(q[..., 1])
        point = self.origin + q[..., 0:1] * self.axis + self.radius * radial
        first = dq[..., 0:1] * self.axis + dq[..., 1:2] * circ
        second = (ddq[..., 0:1] * self.axis + ddq[..., 1:2] * circ
                  - (dq[..., 1:2] ** 2 / self.radius) * radial)  # fmt: skip
        return point, first, second

    def unroll(self, points: ArrayLike, sigma_centre: float = 0.0) -> NDArray[np.float64]:
        """Unrolled coordinates ``(t, sigma)`` of points on (or near) the cylinder, shape
        (..., 3) -> (..., 2), ``sigma`` in ``(sigma_centre - pi r, sigma_centre + pi r]``."""
        d = np.asarray(points, dtype=float) - self.origin
        b = np.arctan2(d @ self.e2, d @ self.e1)
        bc = sigma_centre / self.radius
        b = bc - np.mod(bc - b + math.pi, 2.0 * math.pi) + math.pi
        return np.stack([d @ self.axis, self.radius * b], axis=-1)


@dataclass(frozen=True, eq=False)
class CylinderGeodesic(Curve):
    """A geodesic of a cylinder: the straight line ``q(s) = start + s direction`` unrolled.

    Parametrized by arc length ``s`` (unit speed) over ``[s0, s1]``; on the cylinder it is a
    helix (a circle if ``direction`` is circumferential, a line if it is axial), with exact
    derivatives.

    Parameters
    ----------
    cylinder : CylinderMap
    start, direction : ndarray, shape (2,)
        Unrolled point at ``s = 0`` [m] and unit direction.
    s0, s1 : float [m]
        Parameter interval, ``s0 < s1``.
    """

    cylinder: CylinderMap
    start: NDArray[np.float64]
    direction: NDArray[np.float64]
    s0: float
    s1: float

    def __post_init__(self) -> None:
        check_range(self.s0, self.s1, "CylinderGeodesic")
        d = np.asarray(self.direction, dtype=float)
        if d.shape != (2,) or abs(float(np.hypot(*d)) - 1.0) > 1e-12:
            raise InputError(f"CylinderGeodesic.direction must be a unit 2-vector, got {d!r}")

    @property
    def interval(self) -> tuple[float, float]:
        return (float(self.s0), float(self.s1))

    @property
    def nominal_speed(self) -> float:
        return 1.0

    @property
    def constant_speed(self) -> float:
        """Unit speed: the parameter is the arc length."""
        return 1.0

    @property
    def length(self) -> float:
        return float(self.s1 - self.s0)

    def _q(self, u: ArrayLike) -> NDArray[np.float64]:
        return np.asarray(self.start + _params(u)[..., None] * self.direction)

    def point(self, u: ArrayLike) -> NDArray[np.float64]:
        return self.cylinder.point(self._q(u))

    def d1(self, u: ArrayLike) -> NDArray[np.float64]:
        q = self._q(u)
        return self.cylinder.vector(q, np.broadcast_to(self.direction, q.shape))

    def d2(self, u: ArrayLike) -> NDArray[np.float64]:
        q = self._q(u)
        dq = np.broadcast_to(self.direction, q.shape)
        return self.cylinder.second(q, dq, np.zeros_like(q))


@dataclass(frozen=True, eq=False)
class UnrolledParallelCurve(Curve):
    """The curve at surface distance ``v`` beside a curve of a cylinder, parameter ``w``.

    With the unrolled curve ``c(w)``, its unit tangent ``T``, signed curvature ``kappa``
    (:func:`plane_curvature`) and the unit normal ``n = side J T`` (``J`` the turn by +90
    degrees, ``side = +-1``), the parallel curve is ``p(w) = c(w) + v n(w)``, with

    ``p' = (1 - side v kappa) c'`` and ``p'' = (1 - side v kappa) c'' - side v kappa' c'``,

    ``kappa' = (c' x c''') / |c'|^3 - 3 (c' x c'')(c' . c'') / |c'|^5``; mapped onto the cylinder
    by the chain rule. It is regular while ``side v kappa < 1`` (the caller checks it).

    Parameters
    ----------
    cylinder : CylinderMap
    jets : callable
        ``jets(w)``: the unrolled curve and its first three derivatives (see :data:`Jets`).
    side : float
        ``+1`` or ``-1``: the normal is the left or the right one of the curve.
    v : float [m]
        Distance from the curve, ``>= 0``.
    w0, w1 : float
        Parameter interval.
    nominal : float [m per unit of w]
        What the ``equidistant`` spacing method assumes for ``|p'|``.
    """

    cylinder: CylinderMap
    jets: Jets
    side: float
    v: float
    w0: float
    w1: float
    nominal: float = 1.0

    def __post_init__(self) -> None:
        check_range(self.w0, self.w1, "UnrolledParallelCurve")
        if not (math.isfinite(self.v) and self.v >= 0.0) or self.side not in (1.0, -1.0):
            raise InputError(
                f"UnrolledParallelCurve needs v >= 0 and side = +-1, got {self.v!r}, {self.side!r}"
            )

    @property
    def interval(self) -> tuple[float, float]:
        return (float(self.w0), float(self.w1))

    @property
    def nominal_speed(self) -> float:
        return float(self.nominal)

    def unrolled(self, u: ArrayLike) -> tuple[NDArray[np.float64], ...]:
        """``(p, p', p'')`` in the unrolled plane, each shape (..., 2)."""
        jet = self.jets(_params(u))
        c, c1, c2, c3 = jet
        speed2 = _dot(c1, c1)
        cross12 = _cross(c1, c2)
        kappa = cross12 / speed2**1.5
        dkappa = _cross(c1, c3) / speed2**1.5 - 3.0 * cross12 * _dot(c1, c2) / speed2**2.5
        normal = self.side * _left(c1) / np.sqrt(speed2)[..., None]
        f = (1.0 - self.side * self.v * kappa)[..., None]
        p = c + self.v * normal
        return p, f * c1, f * c2 - (self.side * self.v * dkappa)[..., None] * c1

    def point(self, u: ArrayLike) -> NDArray[np.float64]:
        return self.cylinder.point(self.unrolled(u)[0])

    def d1(self, u: ArrayLike) -> NDArray[np.float64]:
        p, dp, _ = self.unrolled(u)
        return self.cylinder.vector(p, dp)

    def d2(self, u: ArrayLike) -> NDArray[np.float64]:
        return self.cylinder.second(*self.unrolled(u))

    def derivatives(
        self, u: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        return self.cylinder.jet(*self.unrolled(u))
