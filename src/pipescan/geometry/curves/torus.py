"""The torus of a pipe bend, its circles of constant tube azimuth, and its offset curves.

All positions are in the base frame F0, in metres; angles in radians.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import InputError
from pipescan.geometry.curves.base import (
    TWO_PI,
    Curve,
    _params,
    _positive,
    _unit,
    _vec3,
    check_range,
)

__all__ = ["Torus", "TorusCircle", "TorusOffsetCurve"]


@dataclass(frozen=True)
class Torus:
    """A torus: the surface of a pipe bend.

    A point at bend angle ``theta`` and tube azimuth ``alpha`` is
    ``centre + (bend_radius + tube_radius cos alpha) (cos theta e1 + sin theta e2)
    + tube_radius sin alpha e3``. ``alpha = 0`` is the extrados (away from the bend centre).

    Parameters
    ----------
    centre : array_like, shape (3,) [m]
        The bend centre.
    e1, e2 : array_like, shape (3,)
        Orthonormal axes of the bend plane; ``e1`` points from the bend centre to the tube
        centreline at ``theta = 0``, ``e2`` is the direction the bend turns towards.
    e3 : array_like, shape (3,)
        Unit normal of the bend plane (either sign; it fixes the sense of ``alpha``).
    bend_radius, tube_radius : float [m]
        Radius of the tube centreline about the bend centre, and of the tube;
        ``bend_radius > tube_radius``.
    """

    centre: NDArray[np.float64]
    e1: NDArray[np.float64]
    e2: NDArray[np.float64]
    e3: NDArray[np.float64]
    bend_radius: float
    tube_radius: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "centre", _vec3("Torus.centre", self.centre))
        e1 = _unit("Torus.e1", self.e1)
        e2 = _unit("Torus.e2", self.e2)
        e3 = _unit("Torus.e3", self.e3)
        basis = np.stack([e1, e2, e3])
        if np.max(np.abs(basis @ basis.T - np.eye(3))) > 1e-9:
            raise InputError("Torus.e1, e2, e3 must be mutually orthogonal")
        object.__setattr__(self, "e1", e1)
        object.__setattr__(self, "e2", e2)
        object.__setattr__(self, "e3", e3)
        rb = _positive("Torus.bend_radius", self.bend_radius)
        rt = _positive("Torus.tube_radius", self.tube_radius)
        if rb <= rt:
            raise InputError(f"Torus.bend_radius must exceed tube_radius, got {rb!r} <= {rt!r}")
        object.__setattr__(self, "bend_radius", rb)
        object.__setattr__(self, "tube_radius", rt)

    def point(self, theta: ArrayLike, alpha: ArrayLike) -> NDArray[np.float64]:
        """Surface point at bend angle ``theta``, tube azimuth ``alpha`` [rad], shape (..., 3)."""
        theta, alpha = np.broadcast_arrays(_params(theta), _params(alpha))
        theta, alpha = theta[..., None], alpha[..., None]
        ring = self.bend_radius + self.tube_radius * np.cos(alpha)
        return (
            self.centre
            + ring * (np.cos(theta) * self.e1 + np.sin(theta) * self.e2)
            + self.tube_radius * np.sin(alpha) * self.e3
        )

    def outward_normal(self, theta: ArrayLike, alpha: ArrayLike) -> NDArray[np.float64]:
        """Unit outward normal at ``(theta, alpha)``, shape (..., 3)."""
        theta, alpha = np.broadcast_arrays(_params(theta), _params(alpha))
        theta, alpha = theta[..., None], alpha[..., None]
        return (
            np.cos(alpha) * (np.cos(theta) * self.e1 + np.sin(theta) * self.e2)
            + np.sin(alpha) * self.e3
        )


@dataclass(frozen=True)
class TorusCircle(Curve):
    """Circle of constant tube azimuth ``alpha`` on a :class:`Torus`, parameter ``theta``.

    Its radius is ``bend_radius + tube_radius cos(alpha)``; ``theta`` runs over
    ``[theta0, theta1]``.
    """

    torus: Torus
    alpha: float
    theta0: float
    theta1: float

    def __post_init__(self) -> None:
        if not (np.isfinite(self.alpha) and np.isfinite(self.theta0) and np.isfinite(self.theta1)):
            raise InputError("TorusCircle.alpha, theta0 and theta1 must be finite")
        if not self.theta0 < self.theta1:
            raise InputError(
                f"TorusCircle needs theta0 < theta1, got {self.theta0!r}, {self.theta1!r}"
            )

    @property
    def radius(self) -> float:
        """Radius of the circle about the bend axis [m]."""
        return self.torus.bend_radius + self.torus.tube_radius * float(np.cos(self.alpha))

    @property
    def interval(self) -> tuple[float, float]:
        return (float(self.theta0), float(self.theta1))

    @property
    def period(self) -> float | None:
        return TWO_PI

    @property
    def nominal_speed(self) -> float:
        return self.radius

    @property
    def constant_speed(self) -> float:
        """``|Phi'(u)|``, the same at every ``u``: the circle's radius [m/rad]."""
        return self.radius

    def point(self, u: ArrayLike) -> NDArray[np.float64]:
        u = _params(u)
        return self.torus.point(u, np.full_like(u, self.alpha))

    def d1(self, u: ArrayLike) -> NDArray[np.float64]:
        u = _params(u)[..., None]
        t = self.torus
        return self.radius * (-np.sin(u) * t.e1 + np.cos(u) * t.e2)

    def d2(self, u: ArrayLike) -> NDArray[np.float64]:
        u = _params(u)[..., None]
        t = self.torus
        return -self.radius * (np.cos(u) * t.e1 + np.sin(u) * t.e2)


@dataclass(frozen=True)
class TorusOffsetCurve(Curve):
    """Points of a torus at arc distance ``v`` from its circle ``theta = 0``, along torus circles.

    With tube azimuth ``alpha = w + alpha_shift`` (``w`` the weld parameter), the point is the
    torus point at bend angle ``theta(w) = v / (R_b + R cos alpha)``: a closed-form curve, not
    planar, with analytic derivatives by the chain rule.

    Parameters
    ----------
    torus : Torus
    v : float [m]
        Arc distance along the torus circles from ``theta = 0``, ``>= 0``.
    alpha_shift : float [rad]
        ``alpha - w``.
    w0, w1 : float [rad]
        Parameter interval.
    """

    torus: Torus
    v: float
    alpha_shift: float
    w0: float
    w1: float

    def __post_init__(self) -> None:
        check_range(self.w0, self.w1, "TorusOffsetCurve")
        if not (math.isfinite(self.v) and self.v >= 0.0):
            raise InputError(f"TorusOffsetCurve.v must be >= 0, got {self.v!r}")

    @property
    def interval(self) -> tuple[float, float]:
        return (float(self.w0), float(self.w1))

    @property
    def nominal_speed(self) -> float:
        return self.torus.tube_radius

    def _parts(self, u: ArrayLike) -> tuple[NDArray[np.float64], ...]:
        t = self.torus
        a = _params(u) + self.alpha_shift
        ca, sa = np.cos(a), np.sin(a)
        ring = t.bend_radius + t.tube_radius * ca
        theta = self.v / ring
        dtheta = self.v * t.tube_radius * sa / ring**2
        ddtheta = self.v * t.tube_radius * (ca / ring**2 + 2.0 * t.tube_radius * sa**2 / ring**3)
        return a, ca, sa, ring, theta, dtheta, ddtheta

    def point(self, u: ArrayLike) -> NDArray[np.float64]:
        a, *_, theta, _, _ = self._parts(u)
        return self.torus.point(theta, a)

    def d1(self, u: ArrayLike) -> NDArray[np.float64]:
        t = self.torus
        _, ca, sa, ring, theta, dth, _ = self._parts(u)
        e = np.cos(theta)[..., None] * t.e1 + np.sin(theta)[..., None] * t.e2
        f = -np.sin(theta)[..., None] * t.e1 + np.cos(theta)[..., None] * t.e2
        p_theta = ring[..., None] * f
        p_alpha = -t.tube_radius * sa[..., None] * e + t.tube_radius * ca[..., None] * t.e3
        return p_theta * dth[..., None] + p_alpha

    def d2(self, u: ArrayLike) -> NDArray[np.float64]:
        t = self.torus
        _, ca, sa, ring, theta, dth, ddth = self._parts(u)
        e = np.cos(theta)[..., None] * t.e1 + np.sin(theta)[..., None] * t.e2
        f = -np.sin(theta)[..., None] * t.e1 + np.cos(theta)[..., None] * t.e2
        rt = t.tube_radius
        p_theta = ring[..., None] * f
        p_tt = -ring[..., None] * e
        p_ta = -rt * sa[..., None] * f
        p_aa = -rt * ca[..., None] * e - rt * sa[..., None] * t.e3
        dth, ddth = dth[..., None], ddth[..., None]
        return p_tt * dth**2 + 2.0 * p_ta * dth + p_aa + p_theta * ddth
