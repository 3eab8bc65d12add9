"""Solids without closed-form body distances (sampled), and the girth weld's cap."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from pipescan.geometry.solids.base import FloatArray, Solid, patch_reach, taylor_patch
from pipescan.geometry.solids.convex import Cylinder, Intersection, Slab

__all__ = ["SolidTorus", "PointSolid", "girth_cap"]


@dataclass(frozen=True)
class SolidTorus(Solid):
    """A solid torus: points within ``tube_radius`` of the circle of ``bend_radius`` about
    ``centre`` in the plane of unit ``e1, e2`` (axis ``e3``).
    Points in closed form; capsules and boxes refined on patches bounded to second order
    (:meth:`patch_distance`)."""

    name: str
    centre: FloatArray
    e1: FloatArray
    e2: FloatArray
    e3: FloatArray
    bend_radius: float
    tube_radius: float

    def distance(self, points: ArrayLike) -> FloatArray:
        q = np.asarray(points, dtype=float) - self.centre
        ring = np.hypot(q @ self.e1, q @ self.e2) - self.bend_radius
        return np.hypot(ring, q @ self.e3) - self.tube_radius

    def patch_distance(
        self, centre: FloatArray, u: FloatArray, v: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """A lower bound of the distance over parallelograms, to second order.

        The distance is ``f = rho - tube_radius``, ``rho`` the distance from the centre circle
        and ``s`` from the axis. Off the circle and the axis it is smooth; in the frame of the
        meridian plane its Hessian is ``(I - n n^T) / rho`` there (no negative curvature) and
        ``f_s / s`` along the circle, with ``|f_s| <= 1`` and ``f_s < 0`` only where
        ``s < bend_radius``. A patch within ``reach`` of its centre keeps ``s`` and ``rho``
        above their centre values less ``reach``; where both stay positive, the second
        derivatives are at least ``-1 / (s - reach)``, or 0 if ``s - reach >= bend_radius``,
        and :func:`~pipescan.geometry.solids.base.taylor_patch` bounds the patch; elsewhere the
        1-Lipschitz bound does. Shapes and units as :meth:`Solid.patch_distance`.
        """
        q = np.asarray(centre, dtype=float) - self.centre
        x, y, z = q @ self.e1, q @ self.e2, q @ self.e3
        s = np.hypot(x, y)
        ring = s - self.bend_radius
        rho = np.hypot(ring, z)
        reach = patch_reach(u, v)
        smooth = (s > reach) & (rho > reach)
        inner = np.where(smooth, s - reach, 1.0)
        bend = np.where(smooth, np.where(inner >= self.bend_radius, 0.0, 1.0 / inner), np.inf)
        ss, rr = np.where(smooth, s, 1.0), np.where(smooth, rho, 1.0)
        radial = np.where(smooth, ring / (rr * ss), 0.0)
        gradient = ((radial * x)[:, None] * self.e1 + (radial * y)[:, None] * self.e2
                    + np.where(smooth, z / rr, 0.0)[:, None] * self.e3)  # fmt: skip
        return taylor_patch(self.distance, centre, u, v, rho - self.tube_radius, gradient, bend)


@dataclass(frozen=True)
class PointSolid(Solid):
    """A solid known only by a signed distance function of points (1-Lipschitz); capsules
    and boxes refined with patches bounded from their centres' values."""

    name: str
    function: Callable[[ArrayLike], FloatArray]

    def distance(self, points: ArrayLike) -> FloatArray:
        return np.asarray(self.function(points), dtype=float)


def girth_cap(radius: float, z: float, width: float, height: float) -> Solid:
    """The cap of a girth weld on a pipe about ``z0``: a band ``width`` wide along the pipe,
    standing ``height`` proud of its surface (radius ``radius``), centred at height ``z`` [m].

    The band is the intersection of the cylinder of radius ``radius + height`` and the slab
    ``|Z - z| <= width / 2``: a weld cap's profile, rounded in practice, lies inside it.
    """
    return Intersection("cap", (Cylinder("cap", radius + height),
                                Slab("cap", np.array([0.0, 0.0, z]), np.array([0.0, 0.0, 1.0]),
                                     0.5 * width)))  # fmt: skip
