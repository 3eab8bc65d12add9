"""The longitudinal seam along the clamped pipe."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import ParameterError
from pipescan.geometry.curves.base import Z0
from pipescan.geometry.curves.primitives import AxialLine, CircleArc
from pipescan.geometry.solids import Cylinder, HalfSpace, Intersection, Slab, Solid
from pipescan.geometry.surfaces import CylinderSurface
from pipescan.geometry.welds.base import (
    SCAN,
    AffineOffset,
    Mesh,
    Side,
    Sweep,
    SweepGeometry,
    Weld,
    check_geometry,
    check_offsets,
    check_range,
    cylinder_mesh,
    oriented,
)
from pipescan.geometry.welds.registry import register_weld
from pipescan.validation import check_number, set_number

__all__ = ["LongitudinalWeld"]


@register_weld
@dataclass(frozen=True)
class LongitudinalWeld(Weld):
    """A straight seam along ``z0`` on the clamped pipe at ``azimuth``, ``z_start <= Z <= z_end``.

    Weld parameter: the height ``Z`` [m] (arc length along the seam = ``Z - z_start``). Sides
    ``ccw`` (towards increasing azimuth) and ``cw``. Sweep: the horizontal circle arc at the
    foot's height from azimuth ``azimuth +- v0 / R`` to ``azimuth +- v1 / R``. Offset curve: the
    line along ``z0`` at azimuth ``azimuth +- v / R``. An offset past half the circumference
    (``v > pi R``) is refused. The sweeps leave the seam at right angles along geodesics, so
    both :class:`SweepGeometry` values give these curves.

    Parameters
    ----------
    radius : float [m]
        Outer radius of the pipe, ``> 0``.
    azimuth : float [rad]
    z_start, z_end : float [m]
        ``z_start < z_end``.
    """

    radius: float = 0.30
    azimuth: float = 0.0
    z_start: float = -0.60
    z_end: float = -0.30

    weld_type: ClassVar[str] = "longitudinal"
    sides: ClassVar[tuple[Side, ...]] = (Side.CCW, Side.CW)
    field_units: ClassVar[Mapping[str, str]] = {
        "radius": "m",
        "azimuth": "rad",
        "z_start": "m",
        "z_end": "m",
    }
    clamped_radius_field: ClassVar[str | None] = "radius"

    def __post_init__(self) -> None:
        set_number(self, "radius", gt=0.0, unit="m")
        set_number(self, "azimuth")
        zs = set_number(self, "z_start")
        ze = set_number(self, "z_end")
        if not zs < ze:
            raise ParameterError(type(self).__name__, "z_end", ze, f"must be > z_start = {zs!r} m")

    @property
    def closed(self) -> bool:
        return False

    @property
    def default_start(self) -> float:
        return float(self.z_start)

    @property
    def length(self) -> float:
        """Length of the seam [m]."""
        return float(self.z_end - self.z_start)

    def max_span(self, start: float) -> float:
        return float(self.z_end - start)

    def check_start(self, start: float) -> None:
        s = check_number(SCAN, "start_angle", start)
        if not self.z_start <= s < self.z_end:
            raise ParameterError(
                SCAN,
                "start_angle",
                s,
                f"the longitudinal weld's start is a height Z [m] on the seam, "
                f"z_start <= Z < z_end = [{self.z_start!r}, {self.z_end!r})",
            )

    @property
    def centreline(self) -> AxialLine:
        c, s = math.cos(self.azimuth), math.sin(self.azimuth)
        return AxialLine(self.radius * c, self.radius * s, self.z_start, self.z_end)

    def weld_arc_length(self, w0: float, w: ArrayLike) -> NDArray[np.float64]:
        """Arc length along the seam from ``w0`` to ``w`` [m], ``w - w0``."""
        return np.asarray(w, dtype=float) - w0

    def _sign(self, side: Side) -> float:
        return 1.0 if self.check_side(side) is Side.CCW else -1.0

    def surface(self, side: Side) -> CylinderSurface:
        self.check_side(side)
        return CylinderSurface(self.radius)

    def check_extent(
        self,
        side: Side,
        v: float,
        w0: float,
        w1: float,
        parameter: str,
        *,
        geometry: SweepGeometry = SweepGeometry.PAPER,
    ) -> None:
        check_geometry(geometry)
        self.check_side(side)
        if v > math.pi * self.radius:
            raise ParameterError(
                SCAN,
                parameter,
                v,
                f"an offset of {v!r} m from the seam wraps past half the circumference "
                f"(pi R = {math.pi * self.radius:.6g} m)",
            )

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
        v0, v1 = check_offsets(v0, v1, "LongitudinalWeld.sweep")
        lo, hi = min(v0, v1), max(v0, v1)
        c, s = math.cos(self.azimuth), math.sin(self.azimuth)
        arc = CircleArc(
            centre=np.array([0.0, 0.0, float(foot)]),
            radius=self.radius,
            e1=np.array([c, s, 0.0]),
            e2=sign * np.array([-s, c, 0.0]),
            u0=lo / self.radius,
            u1=hi / self.radius,
        )
        return oriented(arc, AffineOffset(0.0, self.radius, 0.0), foot, v0, v1)

    def offset_curve(
        self,
        side: Side,
        v: float,
        w0: float,
        w1: float,
        *,
        geometry: SweepGeometry = SweepGeometry.PAPER,
    ) -> AxialLine:
        check_geometry(geometry)
        sign = self._sign(side)
        w0, w1 = check_range(w0, w1, "LongitudinalWeld.offset_curve")
        a = self.azimuth + sign * float(v) / self.radius
        return AxialLine(self.radius * math.cos(a), self.radius * math.sin(a), w0, w1)

    def weld_coordinates(
        self, side: Side, points: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Weld coordinates of points on the pipe (see ``Weld.weld_coordinates``), closed form on
        the unrolled cylinder: ``w`` the height ``Z`` clipped to the seam, ``v_perp`` the plane
        distance from the point to the seam, ``R |a - azimuth|`` (the arc along the circle, the
        azimuth difference taken within half a turn) beside it and the distance to the nearer
        end beyond it; ``toward`` along the circle (and ``z0``) towards the seam."""
        sign = self._sign(side)
        p = np.asarray(points, dtype=float)
        a = np.arctan2(p[..., 1], p[..., 0])
        da = np.mod(a - self.azimuth + math.pi, 2.0 * math.pi) - math.pi
        arc = self.radius * da
        w = np.clip(p[..., 2], self.z_start, self.z_end)
        dz = p[..., 2] - w
        v_perp = np.hypot(arc, dz)
        on = v_perp <= 1e-15
        safe = np.where(on, 1.0, v_perp)
        circ = np.stack([-np.sin(a), np.cos(a), np.zeros_like(a)], axis=-1)
        toward = -(arc / safe)[..., None] * circ - (dz / safe)[..., None] * Z0
        toward = np.where(on[..., None], -sign * circ, toward)
        return w, v_perp, toward

    def clearance(self, points: ArrayLike) -> NDArray[np.float64]:
        """Signed distance of points from the part, the pipe taken as a solid [m], shape (...).

        Positive outside the pipe, negative inside it (where the probe would collide).
        """
        return CylinderSurface(self.radius).distance(points)

    @property
    def clamped_radius(self) -> float:
        return self.radius

    def solids(self, cap_width: float = 0.0, cap_height: float = 0.0) -> tuple[Solid, ...]:
        """The pipe (an infinite cylinder) and the cap: the seam's strip ``cap_width`` wide (an
        azimuth wedge of half-angle ``cap_width / (2 radius)``), ``cap_height`` proud, from
        ``z_start`` to ``z_end``."""
        pipe = Cylinder("pipe", self.radius)
        if cap_width <= 0.0 or cap_height <= 0.0:
            return (pipe,)
        a, half = self.azimuth, min(0.5 * cap_width / self.radius, 0.5 * math.pi)
        origin = np.zeros(3)
        plus = np.array([-math.sin(a + half), math.cos(a + half), 0.0])
        minus = np.array([math.sin(a - half), -math.cos(a - half), 0.0])
        mid = np.array([0.0, 0.0, 0.5 * (self.z_start + self.z_end)])
        cap = Intersection("cap", (
            Cylinder("cap", self.radius + cap_height), HalfSpace("cap", origin, plus),
            HalfSpace("cap", origin, minus),
            Slab("cap", mid, Z0, 0.5 * (self.z_end - self.z_start)),
        ))  # fmt: skip
        return pipe, cap

    def meshes(self, side: Side | None = None, extent: float = 0.15) -> list[Mesh]:
        if side is not None:
            side = self.check_side(side)
        return [cylinder_mesh("pipe", self.radius, self.z_start - extent, self.z_end + extent)]
