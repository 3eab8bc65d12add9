"""Solids without closed-form body distances (sampled), and the girth weld's cap."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from pipescan.geometry.solids.base import FloatArray, Solid
from pipescan.geometry.solids.convex import Cylinder, Intersection, Slab

__all__ = ["SolidTorus", "PointSolid", "girth_cap"]


@dataclass(frozen=True)
class SolidTorus(Solid):
    """A solid torus: points within ``tube_radius`` of the circle of ``bend_radius`` about
    ``centre`` in the plane of unit ``e1, e2`` (axis ``e3``). Points in closed form; capsules and
    boxes sampled."""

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


@dataclass(frozen=True)
class PointSolid(Solid):
    """A solid known only by a signed distance function of points (1-Lipschitz); capsules
    and boxes sampled."""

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
