"""Part surfaces: the outer surfaces of pipes and pipe bends the probe rides on.

A :class:`Surface` gives the signed distance of points from it (positive outside the
material), the unit inward normal (into the material), and that normal along a curve with its
first two derivatives in the curve parameter, which the trajectory needs for the probe's
orientation and its rates. Positions in the base frame F0, in metres.
"""

from __future__ import annotations

import abc
import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import InputError
from pipescan.geometry.curves.base import Z0
from pipescan.geometry.curves.torus import Torus

__all__ = ["Surface", "CylinderSurface", "TorusSurface", "unit_derivatives"]


class Surface(abc.ABC):
    """A part surface the probe rides on."""

    @abc.abstractmethod
    def distance(self, points: ArrayLike) -> NDArray[np.float64]:
        """Signed distance from the surface [m], positive outside the material.

        Parameters
        ----------
        points : array_like, shape (..., 3) [m]

        Returns
        -------
        ndarray, shape (...)
        """

    @abc.abstractmethod
    def inward_normal(self, points: ArrayLike) -> NDArray[np.float64]:
        """Unit inward normal (into the material) at surface points, shape (..., 3)."""

    @abc.abstractmethod
    def inward_normal_derivatives(
        self, points: ArrayLike, d1: ArrayLike, d2: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Inward normal ``n`` along a curve and its derivatives ``n'``, ``n''``.

        Parameters
        ----------
        points, d1, d2 : array_like, shape (..., 3)
            Curve points ``Phi(u)`` [m] and their derivatives ``Phi'(u)``, ``Phi''(u)``.

        Returns
        -------
        n, dn, ddn : ndarray, shape (..., 3)
            ``n(Phi(u))`` and its first and second derivatives in ``u``.
        """


def unit_derivatives(
    m: NDArray[np.float64], m1: NDArray[np.float64], m2: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """``f = m / |m|`` and its first two derivatives along a curve, from those of ``m``.

    With ``r = |m|``: ``r' = f.m'``, ``r'' = (m'.m' + m.m'' - r'^2) / r``,
    ``f' = (m' - f r') / r``, ``f'' = (m'' - 2 f' r' - f r'') / r``. Shapes ``(..., 3)``.
    """
    with np.errstate(invalid="ignore", divide="ignore"):
        r = np.sqrt(np.einsum("...i,...i->...", m, m))[..., None]
        f = m / r
        r1 = np.einsum("...i,...i->...", f, m1)[..., None]
        r2 = (
            np.einsum("...i,...i->...", m1, m1)[..., None]
            + np.einsum("...i,...i->...", m, m2)[..., None]
            - r1 * r1
        ) / r
        f1 = (m1 - f * r1) / r
        f2 = (m2 - 2.0 * f1 * r1 - f * r2) / r
    return f, f1, f2


@dataclass(frozen=True)
class CylinderSurface(Surface):
    """Outer surface of a pipe: the cylinder of ``radius`` about the line ``origin + t axis``.

    The whole infinite cylinder; the part of it that a pipe junction hides (inside the other
    pipe) is not excluded. On the axis itself the normal is undefined (NaN).

    Parameters
    ----------
    radius : float [m]
    origin : array_like, shape (3,) [m]
        A point of the axis.
    axis : array_like, shape (3,)
        Direction of the axis (normalized here).
    """

    radius: float
    origin: NDArray[np.float64] = field(default_factory=lambda: np.zeros(3))
    axis: NDArray[np.float64] = field(default_factory=lambda: Z0.copy())

    def __post_init__(self) -> None:
        if not (math.isfinite(self.radius) and self.radius > 0.0):
            raise InputError(f"CylinderSurface.radius must be > 0, got {self.radius!r}")
        origin = np.asarray(self.origin, dtype=float).reshape(3)
        axis = np.asarray(self.axis, dtype=float).reshape(3)
        norm = float(np.linalg.norm(axis))
        if not (np.all(np.isfinite(origin)) and math.isfinite(norm) and norm > 1e-12):
            raise InputError("CylinderSurface needs a finite origin and a non-zero axis")
        object.__setattr__(self, "radius", float(self.radius))
        object.__setattr__(self, "origin", origin)
        object.__setattr__(self, "axis", axis / norm)

    def _perp(self, points: ArrayLike) -> NDArray[np.float64]:
        p = np.asarray(points, dtype=float) - self.origin
        return p - (p @ self.axis)[..., None] * self.axis

    def distance(self, points: ArrayLike) -> NDArray[np.float64]:
        """Signed distance from the cylinder, positive outside [m].

        Parameters
        ----------
        points : array_like, shape (..., 3) [m]

        Returns
        -------
        ndarray, shape (...)
        """
        return np.linalg.norm(self._perp(points), axis=-1) - self.radius

    def inward_normal(self, points: ArrayLike) -> NDArray[np.float64]:
        """Unit normal pointing into the pipe wall (towards the axis), shape (..., 3)."""
        perp = self._perp(points)
        with np.errstate(invalid="ignore", divide="ignore"):
            return -perp / np.linalg.norm(perp, axis=-1, keepdims=True)

    def inward_normal_derivatives(
        self, points: ArrayLike, d1: ArrayLike, d2: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """As :meth:`Surface.inward_normal_derivatives`, analytic: the normal is the unit vector
        of the point's offset from the axis, differentiated with the axial parts of ``d1``,
        ``d2`` removed."""
        a = self.axis
        m1 = np.asarray(d1, dtype=float)
        m2 = np.asarray(d2, dtype=float)
        m1 = m1 - (m1 @ a)[..., None] * a
        m2 = m2 - (m2 @ a)[..., None] * a
        f, f1, f2 = unit_derivatives(self._perp(points), m1, m2)
        return -f, -f1, -f2


@dataclass(frozen=True)
class TorusSurface(Surface):
    """Outer surface of a pipe bend: the whole torus of :class:`~pipescan.geometry.curves.Torus`.

    Distances are measured to the full torus (every bend angle), not only to the elbow's
    ``[0, bend_angle]`` part.
    """

    torus: Torus

    def _local(self, points: ArrayLike) -> tuple[NDArray[np.float64], ...]:
        q = np.asarray(points, dtype=float) - self.torus.centre
        x1, x2, x3 = q @ self.torus.e1, q @ self.torus.e2, q @ self.torus.e3
        rho = np.hypot(x1, x2)
        return x1, x2, x3, rho

    def distance(self, points: ArrayLike) -> NDArray[np.float64]:
        """Signed distance from the torus, positive outside the tube [m], shape (...)."""
        _, _, x3, rho = self._local(points)
        return np.hypot(rho - self.torus.bend_radius, x3) - self.torus.tube_radius

    def inward_normal(self, points: ArrayLike) -> NDArray[np.float64]:
        """Unit normal pointing into the tube (towards its centreline circle), shape (..., 3)."""
        x1, x2, x3, rho = self._local(points)
        t = self.torus
        with np.errstate(invalid="ignore", divide="ignore"):
            radial = (rho - t.bend_radius) / rho
            g = (
                (radial * x1)[..., None] * t.e1
                + (radial * x2)[..., None] * t.e2
                + x3[..., None] * t.e3
            )
            return -g / np.linalg.norm(g, axis=-1, keepdims=True)

    def inward_normal_derivatives(
        self, points: ArrayLike, d1: ArrayLike, d2: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """As :meth:`Surface.inward_normal_derivatives`, analytic: the outward normal is the
        direction of ``q - R_b w_hat`` (``q`` the point relative to the bend centre, ``w_hat``
        the unit projection of ``q`` onto the bend plane)."""
        t = self.torus
        e3 = t.e3
        q = np.asarray(points, dtype=float) - t.centre
        q1 = np.asarray(d1, dtype=float)
        q2 = np.asarray(d2, dtype=float)
        w, w1, w2 = (x - (x @ e3)[..., None] * e3 for x in (q, q1, q2))
        h, h1, h2 = unit_derivatives(w, w1, w2)
        rb = t.bend_radius
        f, f1, f2 = unit_derivatives(q - rb * h, q1 - rb * h1, q2 - rb * h2)
        return -f, -f1, -f2
