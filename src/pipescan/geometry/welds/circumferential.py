"""The circumferential (girth) weld around the clamped pipe."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.geometry.curves.base import TWO_PI, Z0
from pipescan.geometry.curves.primitives import CircleArc, Line
from pipescan.geometry.solids import Cylinder, Solid, girth_cap
from pipescan.geometry.surfaces import CylinderSurface
from pipescan.geometry.welds.base import (
    AffineOffset,
    Mesh,
    Side,
    Sweep,
    SweepGeometry,
    Weld,
    check_geometry,
    check_offsets,
    check_range,
    circle_z,
    cylinder_mesh,
    girth_coordinates,
    oriented,
)
from pipescan.geometry.welds.registry import register_weld
from pipescan.validation import set_number

__all__ = ["CircumferentialWeld"]


@register_weld
@dataclass(frozen=True)
class CircumferentialWeld(Weld):
    """A girth weld around the clamped pipe: the circle of ``radius`` at height ``z_weld``.

    Weld parameter: the base-frame azimuth ``w`` [rad]. Sides ``above`` (towards ``+z0``) and
    ``below``. Sweep: the line along ``z0`` at the foot's azimuth from ``z_weld +- v0`` to
    ``z_weld +- v1``. Offset curve: the circle at ``Z = z_weld +- v``. The sweeps leave the weld
    at right angles along geodesics, so both :class:`SweepGeometry` values give these curves.

    Parameters
    ----------
    radius : float [m]
        Outer radius of the pipe, ``> 0``.
    z_weld : float [m]
        Height of the weld centreline.
    """

    radius: float = 0.30
    z_weld: float = -0.40

    weld_type: ClassVar[str] = "circumferential"
    sides: ClassVar[tuple[Side, ...]] = (Side.ABOVE, Side.BELOW)
    field_units: ClassVar[Mapping[str, str]] = {"radius": "m", "z_weld": "m"}
    clamped_radius_field: ClassVar[str | None] = "radius"

    def __post_init__(self) -> None:
        set_number(self, "radius", gt=0.0, unit="m")
        set_number(self, "z_weld")

    @property
    def centreline(self) -> CircleArc:
        return circle_z(self.radius, self.z_weld, 0.0, TWO_PI)

    def weld_arc_length(self, w0: float, w: ArrayLike) -> NDArray[np.float64]:
        """Arc length along the weld from ``w0`` to ``w`` [m], ``R (w - w0)``."""
        return self.radius * (np.asarray(w, dtype=float) - w0)

    def _sign(self, side: Side) -> float:
        return 1.0 if self.check_side(side) is Side.ABOVE else -1.0

    def surface(self, side: Side) -> CylinderSurface:
        self.check_side(side)
        return CylinderSurface(self.radius)

    def sweep(
        self,
        side: Side,
        foot: float,
        v0: float,
        v1: float,
        *,
        geometry: SweepGeometry = SweepGeometry.PAPER,
    ) -> Sweep:
        check_geometry(geometry)
        sign = self._sign(side)
        v0, v1 = check_offsets(v0, v1, "CircumferentialWeld.sweep")
        lo, hi = min(v0, v1), max(v0, v1)
        base = np.array([self.radius * np.cos(foot), self.radius * np.sin(foot), self.z_weld])
        line = Line(base + sign * lo * Z0, base + sign * hi * Z0)
        return oriented(line, AffineOffset(lo, 1.0, 0.0), foot, v0, v1)

    def offset_curve(
        self,
        side: Side,
        v: float,
        w0: float,
        w1: float,
        *,
        geometry: SweepGeometry = SweepGeometry.PAPER,
    ) -> CircleArc:
        check_geometry(geometry)
        sign = self._sign(side)
        w0, w1 = check_range(w0, w1, "CircumferentialWeld.offset_curve")
        return circle_z(self.radius, self.z_weld + sign * float(v), w0, w1)

    def weld_coordinates(
        self, side: Side, points: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Weld coordinates of points on the pipe (see ``Weld.weld_coordinates``), closed form:
        ``w`` the azimuth in ``[0, 2 pi)``, ``v_perp = |Z - z_weld|`` (along ``z0``, the
        shortest path on the cylinder), ``toward = -+z0``."""
        sign = self._sign(side)
        return girth_coordinates(np.asarray(points, dtype=float), self.z_weld, sign)

    def clearance(self, points: ArrayLike) -> NDArray[np.float64]:
        """Signed distance of points from the part, the pipe taken as a solid [m], shape (...).

        Positive outside the pipe, negative inside it (where the probe would collide).
        """
        return CylinderSurface(self.radius).distance(points)

    @property
    def clamped_radius(self) -> float:
        return self.radius

    def solids(self, cap_width: float = 0.0, cap_height: float = 0.0) -> tuple[Solid, ...]:
        """The pipe (an infinite cylinder) and the cap, a band around it (:func:`girth_cap`)."""
        pipe = Cylinder("pipe", self.radius)
        if cap_width <= 0.0 or cap_height <= 0.0:
            return (pipe,)
        return pipe, girth_cap(self.radius, self.z_weld, cap_width, cap_height)

    def meshes(self, side: Side | None = None, extent: float = 0.15) -> list[Mesh]:
        if side is not None:
            side = self.check_side(side)
        lo = self.z_weld - extent if side in (None, Side.BELOW) else self.z_weld
        hi = self.z_weld + extent if side in (None, Side.ABOVE) else self.z_weld
        return [cylinder_mesh("pipe", self.radius, lo, hi)]
