"""The elbow weld: the girth weld joining the clamped straight pipe to a pipe bend (a torus)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import ParameterError
from pipescan.geometry.curves.base import TWO_PI, Z0, Curve
from pipescan.geometry.curves.primitives import CircleArc, Line
from pipescan.geometry.curves.torus import Torus, TorusCircle, TorusOffsetCurve
from pipescan.geometry.solids import Cylinder, HalfSpace, Intersection, Solid, SolidTorus, girth_cap
from pipescan.geometry.surfaces import CylinderSurface, Surface, TorusSurface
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
    circle_z,
    cylinder_mesh,
    girth_coordinates,
    oriented,
)
from pipescan.geometry.welds.registry import register_weld
from pipescan.validation import set_number

__all__ = ["ElbowWeld"]


def _angle_interval_min_cos(a0: float, a1: float) -> float:
    """``min cos a`` over ``[a0, a1]`` (-1 if the interval holds an odd multiple of pi)."""
    k = math.ceil((a0 - math.pi) / TWO_PI)
    if math.pi + k * TWO_PI <= a1:
        return -1.0
    return min(math.cos(a0), math.cos(a1))


@register_weld
@dataclass(frozen=True)
class ElbowWeld(Weld):
    """The girth weld joining the clamped straight pipe (``Z > z_weld``) to a pipe elbow below.

    Weld parameter: the base-frame azimuth ``w`` of the foot [rad]. The weld is the circle of
    ``radius`` at ``z_weld``. Sides ``pipe`` (the straight pipe: as a circumferential weld's
    ``above``) and ``elbow`` (the torus).

    The torus (:attr:`torus`) has its centre at the bend centre, ``z_weld z0 + bend_radius e_b``
    with ``e_b = (cos bend_azimuth, sin bend_azimuth, 0)``; ``e1 = -e_b`` (from the bend centre
    to the pipe axis), ``e2 = -z0`` (the elbow leaves the weld downwards) and
    ``e3 = (sin bend_azimuth, -cos bend_azimuth, 0)``, so that the tube azimuth measured from the
    extrados is ``alpha = w - bend_azimuth - pi``. Elbow-side sweeps are the torus circles of
    constant ``alpha``, bend angle ``theta`` from ``v0 / (R_b + R cos alpha)`` to
    ``v1 / (R_b + R cos alpha)``; offset curves are :class:`TorusOffsetCurve`.

    Both :class:`SweepGeometry` values give these curves: the sweeps of both sides leave the
    weld at right angles. On the pipe side they are geodesics (lines along ``z0``); on the
    elbow they are parallels of the torus, perpendicular to the weld but not geodesics (except
    on the extrados and the intrados), so there ``v`` is a little more than the surface
    distance from the weld.

    Parameters
    ----------
    radius : float [m]
        Outer radius of the straight pipe and the elbow.
    bend_radius : float [m]
        Radius of the elbow's centreline about the bend centre, ``> radius``.
    bend_azimuth : float [rad]
        Base-frame direction from the pipe axis to the bend centre.
    bend_angle : float [rad]
        Bend angle of the elbow, in ``(0, pi]``.
    z_weld : float [m]
    """

    radius: float = 0.30
    bend_radius: float = 0.45
    bend_azimuth: float = 0.0
    bend_angle: float = math.pi / 2
    z_weld: float = -0.35

    weld_type: ClassVar[str] = "elbow"
    sides: ClassVar[tuple[Side, ...]] = (Side.PIPE, Side.ELBOW)
    field_units: ClassVar[Mapping[str, str]] = {
        "radius": "m",
        "bend_radius": "m",
        "bend_azimuth": "rad",
        "bend_angle": "rad",
        "z_weld": "m",
    }
    clamped_radius_field: ClassVar[str | None] = "radius"

    def __post_init__(self) -> None:
        r = set_number(self, "radius", gt=0.0, unit="m")
        rb = set_number(self, "bend_radius", gt=0.0, unit="m")
        if rb <= r:
            raise ParameterError(
                type(self).__name__, "bend_radius", rb, f"must exceed radius = {r!r} m"
            )
        set_number(self, "bend_angle", gt=0.0, le=math.pi, unit="rad")
        set_number(self, "bend_azimuth")
        set_number(self, "z_weld")

    @property
    def torus(self) -> Torus:
        """The elbow's outer surface (see the class docstring for its frame)."""
        cb, sb = math.cos(self.bend_azimuth), math.sin(self.bend_azimuth)
        e_b = np.array([cb, sb, 0.0])
        return Torus(
            centre=self.z_weld * Z0 + self.bend_radius * e_b,
            e1=-e_b,
            e2=-Z0,
            e3=np.array([sb, -cb, 0.0]),
            bend_radius=self.bend_radius,
            tube_radius=self.radius,
        )

    @property
    def alpha_shift(self) -> float:
        """Tube azimuth minus weld parameter, ``alpha - w = -bend_azimuth - pi`` [rad]."""
        return -self.bend_azimuth - math.pi

    @property
    def centreline(self) -> CircleArc:
        return circle_z(self.radius, self.z_weld, 0.0, TWO_PI)

    def weld_arc_length(self, w0: float, w: ArrayLike) -> NDArray[np.float64]:
        """Arc length along the weld from ``w0`` to ``w`` [m], ``R (w - w0)``."""
        return self.radius * (np.asarray(w, dtype=float) - w0)

    def surface(self, side: Side) -> Surface:
        if self.check_side(side) is Side.PIPE:
            return CylinderSurface(self.radius)
        return TorusSurface(self.torus)

    def _ring(self, w: float) -> float:
        return self.bend_radius + self.radius * math.cos(w + self.alpha_shift)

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
        if self.check_side(side) is Side.PIPE:
            return
        min_cos = _angle_interval_min_cos(w0 + self.alpha_shift, w1 + self.alpha_shift)
        ring = self.bend_radius + self.radius * min_cos
        if v / ring > self.bend_angle:
            raise ParameterError(
                SCAN,
                parameter,
                v,
                f"an offset of {v!r} m along the elbow runs past its end: it needs a bend angle "
                f"of {v / ring:.6g} rad (on the torus circle of radius {ring:.6g} m) > the "
                f"elbow's bend_angle = {self.bend_angle!r} rad",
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
        s = self.check_side(side)
        v0, v1 = check_offsets(v0, v1, "ElbowWeld.sweep")
        lo, hi = min(v0, v1), max(v0, v1)
        foot = float(foot)
        if s is Side.PIPE:
            base = np.array([self.radius * np.cos(foot), self.radius * np.sin(foot), self.z_weld])
            line = Line(base + lo * Z0, base + hi * Z0)
            return oriented(line, AffineOffset(lo, 1.0, 0.0), foot, v0, v1)
        ring = self._ring(foot)
        if hi / ring > self.bend_angle * (1.0 + 1e-12):
            raise ParameterError(
                SCAN,
                "sweep_length",
                hi - lo,
                f"the sweep to offset {hi!r} m needs bend angle {hi / ring:.6g} rad > the "
                f"elbow's bend_angle = {self.bend_angle!r} rad",
            )
        circle = TorusCircle(self.torus, foot + self.alpha_shift, lo / ring, hi / ring)
        return oriented(circle, AffineOffset(0.0, ring, 0.0), foot, v0, v1)

    def offset_curve(
        self,
        side: Side,
        v: float,
        w0: float,
        w1: float,
        *,
        geometry: SweepGeometry = SweepGeometry.PAPER,
    ) -> Curve:
        check_geometry(geometry)
        s = self.check_side(side)
        w0, w1 = check_range(w0, w1, "ElbowWeld.offset_curve")
        if s is Side.PIPE:
            return circle_z(self.radius, self.z_weld + float(v), w0, w1)
        return TorusOffsetCurve(self.torus, float(v), self.alpha_shift, w0, w1)

    def weld_coordinates(
        self, side: Side, points: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Weld coordinates of points on the pipe or the elbow (see ``Weld.weld_coordinates``).

        Pipe side, closed form: ``w`` the azimuth, ``v_perp = |Z - z_weld|``, ``toward = -z0``.
        Elbow side: ``w`` the foot of the torus circle through the point (the sweep through
        it), ``v_perp = (R_b + R cos alpha) |theta|``, the length of that circle's arc from the
        weld, and ``toward`` along it. The arc meets the weld at right angles but is not a
        geodesic (except on the extrados and the intrados), so this ``v_perp`` is an upper
        bound of the surface distance; ``docs/welds.md`` gives the difference measured.
        """
        s = self.check_side(side)
        p = np.asarray(points, dtype=float)
        if s is Side.PIPE:
            return girth_coordinates(p, self.z_weld, 1.0)
        t = self.torus
        q = p - t.centre
        x, y = q @ t.e1, q @ t.e2
        theta = np.arctan2(y, x)
        alpha = np.arctan2(q @ t.e3, np.hypot(x, y) - t.bend_radius)
        ring = t.bend_radius + t.tube_radius * np.cos(alpha)
        w = np.mod(alpha - self.alpha_shift, TWO_PI)
        w = np.where(w >= TWO_PI, 0.0, w)
        circ = -np.sin(theta)[..., None] * t.e1 + np.cos(theta)[..., None] * t.e2
        away = np.where(theta >= 0.0, 1.0, -1.0)[..., None]
        return w, ring * np.abs(theta), -away * circ

    def clearance(self, points: ArrayLike) -> NDArray[np.float64]:
        """Signed distance from the straight pipe (``Z >= z_weld``) and the elbow (bend angles
        ``[0, bend_angle]``), both as solids [m]; positive outside both. The pipe that goes on
        from the elbow's outlet is not modelled: beyond the outlet's plane only the straight
        pipe counts. Negative inside (a collision)."""
        p = np.asarray(points, dtype=float)
        pipe = np.where(p[..., 2] >= self.z_weld, CylinderSurface(self.radius).distance(p), np.inf)
        t = self.torus
        q = p - t.centre
        theta = np.arctan2(q @ t.e2, q @ t.e1)
        on_bend = (theta >= 0.0) & (theta <= self.bend_angle)
        bend = np.where(on_bend, TorusSurface(t).distance(p), np.inf)
        return np.minimum(pipe, bend)

    @property
    def clamped_radius(self) -> float:
        return self.radius

    def solids(self, cap_width: float = 0.0, cap_height: float = 0.0) -> tuple[Solid, ...]:
        """The straight pipe (the cylinder above ``z_weld``), the elbow (the solid torus between
        the planes of bend angle 0 and ``bend_angle``; no pipe beyond its outlet) and the cap,
        a band around the girth weld (:func:`girth_cap`)."""
        t = self.torus
        weld_plane = np.array([0.0, 0.0, self.z_weld])
        pipe = Intersection("pipe", (Cylinder("pipe", self.radius),
                                     HalfSpace("pipe", weld_plane, -Z0)))  # fmt: skip
        b = self.bend_angle
        torus = SolidTorus("elbow", t.centre, t.e1, t.e2, t.e3, t.bend_radius, t.tube_radius)
        elbow = Intersection("elbow", (
            torus, HalfSpace("elbow", t.centre, -t.e2),
            HalfSpace("elbow", t.centre, -(math.sin(b) * t.e1 - math.cos(b) * t.e2)),
        ))  # fmt: skip
        if cap_width <= 0.0 or cap_height <= 0.0:
            return pipe, elbow
        return pipe, elbow, girth_cap(self.radius, self.z_weld, cap_width, cap_height)

    def meshes(self, side: Side | None = None, extent: float = 0.15) -> list[Mesh]:
        if side is not None:
            side = self.check_side(side)
        out: list[Mesh] = []
        if side in (None, Side.PIPE):
            out.append(cylinder_mesh("pipe", self.radius, self.z_weld, self.z_weld + extent))
        if side in (None, Side.ELBOW):
            theta, alpha = np.meshgrid(
                np.linspace(0.0, self.bend_angle, 25), np.linspace(0.0, TWO_PI, 73), indexing="ij"
            )
            p = self.torus.point(theta, alpha)
            out.append(("elbow", p[..., 0], p[..., 1], p[..., 2]))
        return out
