"""The branch weld: a branch pipe set on a run pipe (paper section 3).

scipy is imported only inside the functions that need it (the run-pipe section's elliptic
integrals, the offset curves' splines), never when the package is imported.

References
----------
Paper eq. 19 (centreline), eq. 27 (run-pipe sections).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import ParameterError
from pipescan.geometry.curves.base import TWO_PI, Z0, Curve, _stack
from pipescan.geometry.curves.cylinders import (
    CylinderIntersection,
    CylinderSplineCurve,
    RunPipeSection,
)
from pipescan.geometry.curves.primitives import Line, ShiftedCurve
from pipescan.geometry.solids import Cylinder, HalfSpace, Inflated, Intersection, Solid
from pipescan.geometry.surfaces import CylinderSurface
from pipescan.geometry.welds.base import (
    SCAN,
    AffineOffset,
    ArcOffset,
    Mesh,
    Side,
    Sweep,
    SweepGeometry,
    Weld,
    check_geometry,
    check_offsets,
    check_range,
    oriented,
)
from pipescan.geometry.welds.branch_unrolled import UnrolledSide, branch_side, run_side
from pipescan.geometry.welds.registry import register_weld
from pipescan.validation import set_number

__all__ = ["BranchWeld"]


def _angle_interval_max_abs_cos(w0: float, w1: float) -> float:
    """``max |cos w|`` over ``[w0, w1]`` (1 if the interval holds a multiple of pi)."""
    k = math.ceil(w0 / math.pi)
    if k * math.pi <= w1:
        return 1.0
    return max(abs(math.cos(w0)), abs(math.cos(w1)))


def _section_radius_at(
    r1: float, r2: float, u: NDArray[np.float64], s: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Radial distance ``r`` at section arc length ``s`` from the weld point ``r = r1``.

    Closed form of the run-pipe section's arc length (an ellipse with semi-axes
    ``a = r2 / |cos u|`` in ``r`` and ``r2`` in ``z``): with ``r = a sin(psi)``,
    ``s(psi) = a (E(psi | m) - E(psi1 | m))``, ``m = sin^2 u``, ``E`` the incomplete elliptic
    integral of the second kind; inverted by Newton's method from below (``s(psi)`` is concave,
    so the iterates increase monotonically to the root).
    At ``cos u = 0`` the section is the straight line ``r = r1 + s``. Vectorized over ``u, s``.
    """
    from scipy import special  # imported here: only the branch weld needs scipy

    u, s = np.broadcast_arrays(np.asarray(u, dtype=float), np.asarray(s, dtype=float))
    cu = np.abs(np.cos(u))
    straight = cu < 1e-300
    cu_safe = np.where(straight, 1.0, cu)
    a = r2 / cu_safe
    m = np.minimum(np.sin(u) ** 2, 1.0)
    psi1 = np.arcsin(np.minimum(r1 / a, 1.0))
    e1 = special.ellipeinc(psi1, m)
    psi = psi1.copy()
    for _ in range(60):
        f = a * (special.ellipeinc(psi, m) - e1) - s
        df = a * np.sqrt(1.0 - m * np.sin(psi) ** 2)
        step = -f / df
        psi = np.minimum(psi + step, 0.5 * np.pi)
        if np.all(np.abs(step) <= 1e-14 * np.abs(psi)):  # quadratic: next step ~1e-28
            break
    return np.where(straight, r1 + s, a * np.sin(psi))


def _section_length_to_side(r1: float, r2: float, max_abs_cos: float) -> float:
    """Run-pipe section length from the weld to the side of V2 [m] (inf at ``cos u = 0``)."""
    if max_abs_cos <= 0.0:
        return math.inf
    from scipy import special  # imported here: only the branch weld needs scipy

    a = r2 / max_abs_cos
    m = 1.0 - max_abs_cos**2
    psi1 = math.asin(min(r1 / a, 1.0))
    return float(a * (special.ellipe(m) - special.ellipeinc(psi1, m)))


@register_weld
@dataclass(frozen=True)
class BranchWeld(Weld):
    """The branch weld of the paper: branch pipe V1 (radius ``r1``, axis ``z0``) on a run pipe V2.

    V2 (radius ``r2 > r1``) has its axis along ``Rz(gamma) y0`` through ``(0, 0, z0k)``. Weld
    parameter: ``u`` of eq. 19 (the base-frame azimuth is ``u + gamma``). Sides ``run`` (on V2;
    sweeps are the vertical sections of eq. 27, from section arc length ``v0`` to ``v1``) and
    ``branch`` (on V1; sweeps are vertical lines going up from the weld).

    With ``geometry=SweepGeometry.NORMAL`` the sweeps of both sides are instead the geodesics
    of the side's cylinder leaving the weld at right angles (helices, straight lines on the
    unrolled cylinder; :mod:`~pipescan.geometry.welds.branch_unrolled`), the offset ``v`` is
    their arc length, which is the surface distance from the weld, and the offset curves are
    the curves at that distance (exact, closed form).

    The run side's surface is V2's whole cylinder (points inside V1 are not part of the real
    surface but are not excluded). Its offset curves have no closed form: they are
    :class:`CylinderSplineCurve` fits through exact offset points, on V2 to rounding and at the
    intended offset to better than ``1e-9`` m. A run-side sweep or offset past the side of V2
    (where the section turns vertical) is refused.

    Parameters
    ----------
    r1, r2 : float [m]
        Outer radii of the branch and run pipes, ``r1 < r2``.
    z0k : float [m]
        Height at which V2's axis crosses ``z0``.
    gamma : float [rad]
        Turn of V2's axis about ``z0``.

    References
    ----------
    Paper eq. 19 (centreline), eq. 27 (run-pipe sections).
    """

    r1: float = 0.30
    r2: float = 0.35
    z0k: float = -0.80
    gamma: float = 0.0

    weld_type: ClassVar[str] = "branch"
    sides: ClassVar[tuple[Side, ...]] = (Side.RUN, Side.BRANCH)
    field_units: ClassVar[Mapping[str, str]] = {"r1": "m", "r2": "m", "z0k": "m", "gamma": "rad"}
    clamped_radius_field: ClassVar[str | None] = "r1"

    #: Tolerance of the run-side offset-curve fits [m].
    spline_tol: ClassVar[float] = 1e-9

    def __post_init__(self) -> None:
        r1 = set_number(self, "r1", gt=0.0, unit="m")
        r2 = set_number(self, "r2", gt=0.0, unit="m")
        if r1 >= r2:
            why = (
                "; an equal tee (r1 = r2) has a kinked centreline, which is not supported"
                if r1 == r2
                else ""
            )
            raise ParameterError(
                type(self).__name__,
                "r1",
                r1,
                f"must be < r2 = {r2!r} m (the branch pipe thinner than the run pipe){why}",
            )
        set_number(self, "z0k")
        set_number(self, "gamma")

    @cached_property
    def centreline(self) -> CylinderIntersection:
        # One object per weld, so that its arc-length table (kept by the curve) is built once,
        # not at every call of weld_arc_length.
        return CylinderIntersection(self.r1, self.r2, self.z0k, self.gamma)

    @property
    def run_axis(self) -> NDArray[np.float64]:
        """Unit axis of V2, ``Rz(gamma) y0``, shape (3,)."""
        return np.array([-math.sin(self.gamma), math.cos(self.gamma), 0.0])

    def surface(self, side: Side) -> CylinderSurface:
        if self.check_side(side) is Side.BRANCH:
            return CylinderSurface(self.r1)
        return CylinderSurface(self.r2, np.array([0.0, 0.0, self.z0k]), self.run_axis)

    def clearance(self, points: ArrayLike) -> NDArray[np.float64]:
        """Signed distance from the branch pipe V1 (above the run pipe's axis) and the run pipe
        V2, both as solids [m]; positive outside both, negative inside (a collision)."""
        p = np.asarray(points, dtype=float)
        run = self.surface(Side.RUN).distance(p)
        branch = np.where(p[..., 2] > self.z0k, self.surface(Side.BRANCH).distance(p), np.inf)
        return np.minimum(run, branch)

    @property
    def clamped_radius(self) -> float:
        return self.r1

    def solids(self, cap_width: float = 0.0, cap_height: float = 0.0) -> tuple[Solid, ...]:
        """The run pipe V2 (an infinite cylinder), the branch pipe V1 (the cylinder above V2's
        axis) and the cap: the corner between them filled to ``cap_height`` off both pipes
        and to ``cap_width / 2`` off each (the points that near to both)."""
        axis_plane = np.array([0.0, 0.0, self.z0k])
        run = Cylinder("run", self.r2, axis_plane, self.run_axis)
        branch = Intersection("branch", (Cylinder("branch", self.r1),
                                         HalfSpace("branch", axis_plane, -Z0)))  # fmt: skip
        if cap_width <= 0.0 or cap_height <= 0.0:
            return run, branch
        reach = min(cap_height, 0.5 * cap_width)
        cap = Intersection("cap", (Inflated("cap", run, reach), Inflated("cap", branch, reach)))
        return run, branch, cap

    def length_to_side(self, w0: float, w1: float) -> float:
        """Shortest run-side section length from the weld to V2's side over ``[w0, w1]`` [m]."""
        return _section_length_to_side(self.r1, self.r2, _angle_interval_max_abs_cos(w0, w1))

    def unrolled(self, side: Side) -> UnrolledSide:
        """The cylinder of ``side`` unrolled, with the weld centreline on it."""
        make = branch_side if self.check_side(side) is Side.BRANCH else run_side
        return make(self.r1, self.r2, self.z0k, self.gamma)

    @cached_property
    def _unrolled(self) -> dict[Side, UnrolledSide]:
        return {s: self.unrolled(s) for s in self.sides}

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
        s = self.check_side(side)
        if check_geometry(geometry) is SweepGeometry.NORMAL:
            self._check_normal_extent(s, v, w0, w1, parameter)
            return
        if s is Side.BRANCH:
            return
        limit = self.length_to_side(w0, w1)
        if not v < limit * (1.0 - 1e-9):
            raise ParameterError(
                SCAN,
                parameter,
                v,
                f"an offset of {v!r} m along the run pipe's section runs past the side of the run "
                f"pipe (the section from the weld to the side is {limit:.6g} m long at its "
                "shortest in the scanned range)",
            )

    def normal_reach(self, side: Side, w0: float, w1: float) -> tuple[float, str]:
        """The largest offset the normal sweeps may reach over feet ``[w0, w1]`` [m] and why.

        On the branch side the parallel curves of the (unrolled) weld line stay simple only
        short of its smallest radius of curvature on the side's concave parts (the valleys at
        ``u = 0, pi``), over the whole weld line: beyond it a point's nearest weld point is no
        longer its own foot. The run side is convex (the oval around the branch pipe); there
        the geodesics must not wrap past the bottom of the run pipe, where they meet those
        from the other side of the branch.
        """
        side = self.check_side(side)
        unrolled = self._unrolled[side]
        if side is Side.BRANCH:
            limit, where = unrolled.focal_limit
            return limit, (
                f"the smallest radius of curvature of the weld line unrolled on the branch "
                f"pipe, on its concave side, is {limit:.6g} m (at u = {where:.6g} rad); the "
                "parallel curves beyond it intersect themselves"
            )
        feet = np.linspace(w0, w1, max(2, math.ceil((w1 - w0) / 0.002) + 1))
        c, n = unrolled.normal(feet)
        r2 = self.r2
        with np.errstate(divide="ignore"):
            down = np.where(n[:, 1] < 0.0, (c[:, 1] + 0.5 * math.pi * r2) / -n[:, 1], np.inf)
            up = np.where(n[:, 1] > 0.0, (1.5 * math.pi * r2 - c[:, 1]) / n[:, 1], np.inf)
        reach = np.minimum(down, up)
        i = int(np.argmin(reach))
        limit = float(reach[i])
        return limit, (
            f"the normal geodesics reach the bottom of the run pipe after {limit:.6g} m at the "
            f"shortest in the scanned range (from the foot at u = {feet[i]:.6g} rad)"
        )

    def _check_normal_extent(self, side: Side, v: float, w0: float, w1: float, name: str) -> None:
        limit, why = self.normal_reach(side, w0, w1)
        if not v < limit * (1.0 - 1e-9):
            raise ParameterError(
                SCAN,
                name,
                v,
                f"an offset of {v!r} m along the normal sweeps on the {side.value} side is too "
                f"far: {why}",
            )

    def section_radius(self, foot: ArrayLike, v: ArrayLike) -> NDArray[np.float64]:
        """Radial distance of the run-side point at section distance ``v`` from the weld [m].

        Parameters
        ----------
        foot : array_like, shape (...) [rad]
            Weld parameters.
        v : array_like, shape (...) [m]
            Section arc lengths from the weld, ``>= 0``, short of the side of V2.
        """
        return _section_radius_at(self.r1, self.r2, np.asarray(foot, float), np.asarray(v, float))

    def _section(self, foot: float, r_start: float, r_end: float) -> RunPipeSection:
        return RunPipeSection(self.r2, self.z0k, self.gamma, foot, r_start, r_end)

    def sweep(
        self,
        side: Side,
        foot: float,
        v0: float,
        v1: float,
        *,
        geometry: SweepGeometry = SweepGeometry.PAPER,
    ) -> Sweep:
        s = self.check_side(side)
        v0, v1 = check_offsets(v0, v1, "BranchWeld.sweep")
        lo, hi = min(v0, v1), max(v0, v1)
        foot = float(foot)
        if check_geometry(geometry) is SweepGeometry.NORMAL:
            self._check_normal_extent(s, hi, foot, foot, "sweep_length")
            geodesic = self._unrolled[s].sweep(foot, lo, hi)
            return oriented(geodesic, AffineOffset(0.0, 1.0, 0.0), foot, v0, v1)
        if s is Side.BRANCH:
            base = self.centreline.point(foot)
            line = Line(base + lo * Z0, base + hi * Z0)
            return oriented(line, AffineOffset(lo, 1.0, 0.0), foot, v0, v1)
        self.check_extent(s, hi, foot, foot, "sweep_length")
        r_lo, r_hi = self._radii(foot, lo, hi)
        section = self._section(foot, r_lo, r_hi)
        return oriented(section, ArcOffset(section, lo), foot, v0, v1)

    def _radii(self, foot: float, lo: float, hi: float) -> tuple[float, float]:
        """Section radii at offsets ``lo < hi`` (closed form of the section's arc length)."""
        r = self.section_radius(foot, np.array([lo, hi]))
        return float(r[0]) if lo > 0.0 else self.r1, float(r[1])

    def _cylinder_coords(
        self, w: NDArray[np.float64], r: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Axial position along V2 and angle about V2's axis of the section point ``(w, r)``."""
        t = r * np.sin(w)
        height = np.sqrt(np.maximum(self.r2**2 - (r * np.cos(w)) ** 2, 0.0))
        return t, np.arctan2(height, r * np.cos(w))

    def offset_curve(
        self,
        side: Side,
        v: float,
        w0: float,
        w1: float,
        *,
        geometry: SweepGeometry = SweepGeometry.PAPER,
    ) -> Curve:
        s = self.check_side(side)
        w0, w1 = check_range(w0, w1, "BranchWeld.offset_curve")
        v = float(v)
        if check_geometry(geometry) is SweepGeometry.NORMAL:
            self._check_normal_extent(s, v, w0, w1, "offset")
            return self._unrolled[s].parallel(v, w0, w1, self.r1)
        if s is Side.BRANCH:
            return ShiftedCurve(self.centreline, v * Z0, w0, w1)
        self.check_extent(s, v, w0, w1, "offset")
        c, sn = math.cos(self.gamma), math.sin(self.gamma)
        origin, e1 = np.array([0.0, 0.0, self.z0k]), np.array([c, sn, 0.0])
        n = max(8, math.ceil((w1 - w0) / 0.05) + 1)
        while True:
            nodes = np.linspace(w0, w1, n)
            t, b = self._cylinder_coords(nodes, self.section_radius(nodes, np.full(n, v)))
            curve = CylinderSplineCurve(self.r2, origin, self.run_axis, e1, Z0.copy(), nodes, t, b)
            mid = 0.5 * (nodes[1:] + nodes[:-1])
            exact = self.section_point(mid, self.section_radius(mid, np.full(mid.shape, v)))
            err = float(np.max(np.linalg.norm(curve.point(mid) - exact, axis=-1)))
            if err <= self.spline_tol or n > 20000:
                return curve
            n = 2 * n - 1

    def weld_coordinates(
        self, side: Side, points: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Weld coordinates of points on the pipe of ``side`` (see ``Weld.weld_coordinates``).

        Exact: on the unrolled cylinder, the nearest point of the weld line's closed-form image
        (Newton's method from a grid of 32 weld parameters and from the point's own azimuth,
        the better of the two; to about 1e-12 m). On the run side a point's angle about V2's
        axis is taken within half a turn of the top of V2, so that the shortest path does not
        wrap past the bottom.
        """
        s = self.check_side(side)
        p = np.asarray(points, dtype=float)
        if s is Side.BRANCH:
            guess = np.arctan2(p[..., 1], p[..., 0]) - self.gamma
        else:
            c, sn = math.cos(self.gamma), math.sin(self.gamma)
            along = -sn * p[..., 0] + c * p[..., 1]
            across = c * p[..., 0] + sn * p[..., 1]
            guess = np.arctan2(along, across)
        w, v_perp, toward = self._unrolled[s].coordinates(p, guess)
        return w, v_perp, toward

    def section_point(self, foot: ArrayLike, r: ArrayLike) -> NDArray[np.float64]:
        """The run-side point at weld parameter ``foot`` and radial distance ``r``, (..., 3) [m]."""
        foot, r = np.broadcast_arrays(np.asarray(foot, float), np.asarray(r, float))
        a = foot + self.gamma
        z = self.z0k + np.sqrt(self.r2**2 - (r * np.cos(foot)) ** 2)
        return _stack(r * np.cos(a), r * np.sin(a), z)

    def meshes(self, side: Side | None = None, extent: float = 0.15) -> list[Mesh]:
        if side is not None:
            side = self.check_side(side)
        out: list[Mesh] = []
        if side in (None, Side.BRANCH):
            a = np.linspace(0.0, TWO_PI, 145)
            zw = self.centreline.point(a - self.gamma)[..., 2]
            top = float(np.max(zw)) + extent
            frac = np.linspace(0.0, 1.0, 9)
            aa, ff = np.meshgrid(a, frac, indexing="ij")
            zz = zw[:, None] + ff * (top - zw[:, None])
            out.append(("branch pipe", self.r1 * np.cos(aa), self.r1 * np.sin(aa), zz))
        if side in (None, Side.RUN):
            half = self.r1 + extent
            b, t = np.meshgrid(
                np.linspace(0.0, TWO_PI, 97), np.linspace(-half, half, 25), indexing="ij"
            )
            c, s = math.cos(self.gamma), math.sin(self.gamma)
            e1 = np.array([c, s, 0.0])
            p = (
                np.array([0.0, 0.0, self.z0k])
                + t[..., None] * self.run_axis
                + self.r2 * (np.cos(b)[..., None] * e1 + np.sin(b)[..., None] * Z0)
            )
            out.append(("run pipe", p[..., 0], p[..., 1], p[..., 2]))
        return out
