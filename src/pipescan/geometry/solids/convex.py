"""Convex solids with closed-form distances: cylinder, half-space, slab; inflated and
intersected solids."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import InputError
from pipescan.geometry.solids.base import (
    _EDGES,
    _SIGNS,
    DEFAULT_STEP,
    FloatArray,
    Solid,
    point_segment_2d,
    taylor_patch,
    unit_vector,
)

__all__ = ["Cylinder", "HalfSpace", "Slab", "Inflated", "Intersection"]


@dataclass(frozen=True)
class Cylinder(Solid):
    """An infinite solid cylinder: points within ``radius`` of the line through ``origin``
    along ``axis``. Points, capsules and boxes in closed form, exact."""

    name: str
    radius: float
    origin: FloatArray = field(default_factory=lambda: np.zeros(3))
    axis: FloatArray = field(default_factory=lambda: np.array([0.0, 0.0, 1.0]))
    across: FloatArray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if not (math.isfinite(self.radius) and self.radius > 0.0):
            raise InputError(f"Cylinder.radius must be > 0, got {self.radius!r}")
        object.__setattr__(self, "radius", float(self.radius))
        object.__setattr__(self, "origin", np.asarray(self.origin, dtype=float).reshape(3))
        axis = unit_vector("Cylinder.axis", self.axis)
        object.__setattr__(self, "axis", axis)
        e1 = np.cross(axis, [1.0, 0.0, 0.0] if abs(axis[0]) < 0.9 else [0.0, 1.0, 0.0])
        e1 /= np.linalg.norm(e1)
        object.__setattr__(self, "across", np.stack([e1, np.cross(axis, e1)], axis=-1))

    def _plane(self, points: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Coordinates of points in the plane across the axis, origin on the axis."""
        xy = (np.asarray(points, dtype=float) - self.origin) @ self.across
        return xy[..., 0], xy[..., 1]

    @property
    def convex(self) -> bool:
        return True

    def distance(self, points: ArrayLike) -> FloatArray:
        x, y = self._plane(points)
        return np.hypot(x, y) - self.radius

    def patch_distance(
        self, centre: FloatArray, u: FloatArray, v: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The distance is convex: bounded below by its tangent plane at the centre (a
        subgradient, zero on the axis). Shapes and units as :meth:`Solid.patch_distance`."""
        x, y = self._plane(centre)
        rad = np.hypot(x, y)
        scale = np.where(rad > 0.0, 1.0 / np.where(rad > 0.0, rad, 1.0), 0.0)
        gradient = (scale * x)[:, None] * self.across[:, 0] \
            + (scale * y)[:, None] * self.across[:, 1]  # fmt: skip
        return taylor_patch(self.distance, centre, u, v, rad - self.radius, gradient,
                            np.zeros(rad.shape))  # fmt: skip

    def capsule_distance(
        self,
        a: ArrayLike,
        b: ArrayLike,
        radius: float,
        *,
        step: float = DEFAULT_STEP,
        far: float | FloatArray = math.inf,
    ) -> FloatArray:
        (ax, ay), (bx, by) = self._plane(a), self._plane(b)
        return point_segment_2d(ax, ay, bx, by) - self.radius - radius

    def box_distance(
        self,
        centre: ArrayLike,
        axes: ArrayLike,
        half: ArrayLike,
        *,
        step: float = DEFAULT_STEP,
        far: float | FloatArray = math.inf,
    ) -> FloatArray:
        cen = np.asarray(centre, dtype=float)
        c = (cen - self.origin) @ self.across  # (n, 2)
        h = np.asarray(half, dtype=float).reshape(3)
        bound = np.hypot(c[:, 0], c[:, 1]) - self.radius - float(np.linalg.norm(h))
        rows = np.flatnonzero(bound < far)  # the rest: its bounding sphere's distance
        if rows.size == 0:
            return bound
        ax = np.asarray(axes, dtype=float)[rows]
        # the box projected across the axis: its vertices' coordinates there, (m, 8, 2)
        xy = c[rows, None, :] + np.matmul(_SIGNS, (ax @ self.across) * h[:, None])
        i, j = _EDGES[:, 0], _EDGES[:, 1]  # the twelve edges, projected across the axis
        x, y = xy[..., 0], xy[..., 1]
        best = point_segment_2d(x[:, i], y[:, i], x[:, j], y[:, j]).min(axis=-1)
        # where the axis runs through the box its projection holds the axis: nearest at 0
        best = np.where(_line_meets_box(self.origin, self.axis, cen[rows], ax, h), 0.0, best)
        out = bound.copy()
        out[rows] = best - self.radius
        return out


def _line_meets_box(
    origin: FloatArray, direction: FloatArray, centre: FloatArray, axes: FloatArray,
    half: FloatArray,
) -> NDArray[np.bool_]:
    """Whether the line ``origin + t direction`` meets each box (slab test), shape (n,)."""
    o = np.einsum("nij,nj->ni", axes, origin - centre)  # the line in each box's frame
    d = axes @ direction
    safe = np.where(np.abs(d) > 1e-15, d, 1.0)
    t0, t1 = (-half - o) / safe, (half - o) / safe
    lo = np.where(np.abs(d) > 1e-15, np.minimum(t0, t1), -np.inf)
    hi = np.where(np.abs(d) > 1e-15, np.maximum(t0, t1), np.inf)
    parallel_out = (np.abs(d) <= 1e-15) & (np.abs(o) > half)
    return np.asarray((lo.max(axis=1) <= hi.min(axis=1)) & ~parallel_out.any(axis=1))


@dataclass(frozen=True)
class HalfSpace(Solid):
    """The points behind the plane through ``point`` with outward unit ``normal``:
    ``(p - point) . normal <= 0``. Exact for points, capsules and boxes."""

    name: str
    point: FloatArray
    normal: FloatArray

    def __post_init__(self) -> None:
        object.__setattr__(self, "point", np.asarray(self.point, dtype=float).reshape(3))
        object.__setattr__(self, "normal", unit_vector("HalfSpace.normal", self.normal))

    @property
    def convex(self) -> bool:
        return True

    def distance(self, points: ArrayLike) -> FloatArray:
        return (np.asarray(points, dtype=float) - self.point) @ self.normal

    def patch_distance(
        self, centre: FloatArray, u: FloatArray, v: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Exact: the corner lowest along the normal. As :meth:`Solid.patch_distance`."""
        nu, nv = u @ self.normal, v @ self.normal
        point = centre - np.sign(nu)[:, None] * u - np.sign(nv)[:, None] * v
        lower = self.distance(centre) - np.abs(nu) - np.abs(nv)
        return lower, point, lower

    def capsule_distance(
        self,
        a: ArrayLike,
        b: ArrayLike,
        radius: float,
        *,
        step: float = DEFAULT_STEP,
        far: float | FloatArray = math.inf,
    ) -> FloatArray:
        return np.minimum(self.distance(a), self.distance(b)) - radius

    def box_distance(
        self,
        centre: ArrayLike,
        axes: ArrayLike,
        half: ArrayLike,
        *,
        step: float = DEFAULT_STEP,
        far: float | FloatArray = math.inf,
    ) -> FloatArray:
        reach = np.abs(np.asarray(axes, dtype=float) @ self.normal) @ np.asarray(half, dtype=float)
        return self.distance(centre) - reach


@dataclass(frozen=True)
class Slab(Solid):
    """The points within ``half_width`` of the plane through ``point`` across unit ``normal``.
    Exact for points, capsules and boxes."""

    name: str
    point: FloatArray
    normal: FloatArray
    half_width: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "point", np.asarray(self.point, dtype=float).reshape(3))
        object.__setattr__(self, "normal", unit_vector("Slab.normal", self.normal))
        object.__setattr__(self, "half_width", float(self.half_width))

    def _height(self, points: ArrayLike) -> FloatArray:
        return (np.asarray(points, dtype=float) - self.point) @ self.normal

    @property
    def convex(self) -> bool:
        return True

    def distance(self, points: ArrayLike) -> FloatArray:
        return np.abs(self._height(points)) - self.half_width

    def patch_distance(
        self, centre: FloatArray, u: FloatArray, v: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Exact: the patch's heights span ``h -+ (|n . u| + |n . v|)``; the point is one of
        the height nearest the mid-plane. As :meth:`Solid.patch_distance`."""
        h, nu, nv = self._height(centre), u @ self.normal, v @ self.normal
        reach = np.abs(nu) + np.abs(nv)
        want = np.clip(0.0, h - reach, h + reach) - h  # the height change to the nearest
        a = np.clip(want / np.where(nu != 0.0, nu, 1.0), -1.0, 1.0) * (nu != 0.0)
        b = np.clip((want - a * nu) / np.where(nv != 0.0, nv, 1.0), -1.0, 1.0) * (nv != 0.0)
        point = centre + a[:, None] * u + b[:, None] * v
        return self._interval(h - reach, h + reach), point, self.distance(point)

    def _interval(self, lo: FloatArray, hi: FloatArray) -> FloatArray:
        """Distance of the height interval ``[lo, hi]`` from the slab."""
        return np.where((lo <= 0.0) & (hi >= 0.0), 0.0, np.minimum(np.abs(lo), np.abs(hi))) \
            - self.half_width  # fmt: skip

    def capsule_distance(
        self,
        a: ArrayLike,
        b: ArrayLike,
        radius: float,
        *,
        step: float = DEFAULT_STEP,
        far: float | FloatArray = math.inf,
    ) -> FloatArray:
        ha, hb = self._height(a), self._height(b)
        return self._interval(np.minimum(ha, hb), np.maximum(ha, hb)) - radius

    def box_distance(
        self,
        centre: ArrayLike,
        axes: ArrayLike,
        half: ArrayLike,
        *,
        step: float = DEFAULT_STEP,
        far: float | FloatArray = math.inf,
    ) -> FloatArray:
        reach = np.abs(np.asarray(axes, dtype=float) @ self.normal) @ np.asarray(half, dtype=float)
        h = self._height(centre)
        return self._interval(h - reach, h + reach)


@dataclass(frozen=True)
class Inflated(Solid):
    """The points within ``by`` of another solid (its distance less ``by``)."""

    name: str
    solid: Solid
    by: float

    @property
    def convex(self) -> bool:
        return self.solid.convex

    def distance(self, points: ArrayLike) -> FloatArray:
        return self.solid.distance(points) - self.by

    def patch_distance(
        self, centre: FloatArray, u: FloatArray, v: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        lower, point, value = self.solid.patch_distance(centre, u, v)
        return lower - self.by, point, value - self.by

    def capsule_distance(
        self,
        a: ArrayLike,
        b: ArrayLike,
        radius: float,
        *,
        step: float = DEFAULT_STEP,
        far: float | FloatArray = math.inf,
    ) -> FloatArray:
        return (
            self.solid.capsule_distance(a, b, radius, step=step, far=np.asarray(far) + self.by)
            - self.by
        )

    def box_distance(
        self,
        centre: ArrayLike,
        axes: ArrayLike,
        half: ArrayLike,
        *,
        step: float = DEFAULT_STEP,
        far: float | FloatArray = math.inf,
    ) -> FloatArray:
        return (
            self.solid.box_distance(centre, axes, half, step=step, far=np.asarray(far) + self.by)
            - self.by
        )


@dataclass(frozen=True)
class Intersection(Solid):
    """The points in every one of ``parts``; the distance of a point is the largest of the
    parts' (a lower bound, exact except off an edge where two parts meet).

    For a capsule near the solid (closer than ``far`` by the parts' own bounds) whose parts are
    all convex, the largest of the parts' point distances, a convex function along the segment,
    is minimized by golden-section search; boxes take the largest of the parts' box distances.
    Where a part is not convex, the body is refined on patches against the solid as a whole
    (:meth:`patch_distance`, the base class's refinement), that part bounded by its body's
    bounding sphere alone before.
    """

    name: str
    parts: Sequence[Solid]

    @property
    def convex(self) -> bool:
        return all(p.convex for p in self.parts)

    def distance(self, points: ArrayLike) -> FloatArray:
        return np.max([p.distance(points) for p in self.parts], axis=0)

    def patch_distance(
        self, centre: FloatArray, u: FloatArray, v: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The largest of the parts' bounds; the point is that of the part bounded highest.
        As :meth:`Solid.patch_distance`."""
        each = [p.patch_distance(centre, u, v) for p in self.parts]
        lower = np.array([e[0] for e in each])
        top = lower.argmax(axis=0)
        points = np.array([e[1] for e in each])
        point = np.take_along_axis(points, top[None, :, None], axis=0)[0]
        return lower.max(axis=0), point, self.distance(point)

    def capsule_distance(
        self,
        a: ArrayLike,
        b: ArrayLike,
        radius: float,
        *,
        step: float = DEFAULT_STEP,
        far: float | FloatArray = math.inf,
    ) -> FloatArray:
        # a part that is not convex: its bounding sphere's bound (far = -inf); refined below
        each = np.array([p.capsule_distance(a, b, radius, step=step,
                                            far=far if p.convex else -math.inf)
                         for p in self.parts])  # fmt: skip
        bound = each.max(axis=0)
        limit = np.broadcast_to(np.asarray(far, dtype=float), bound.shape)
        rows = np.flatnonzero(bound < limit)
        if rows.size == 0:
            return bound
        pa, pb = np.asarray(a, dtype=float)[rows], np.asarray(b, dtype=float)[rows]
        if self.convex:  # exact already where the deciding part is above the others everywhere:
            ends = np.array([np.maximum(p.distance(pa), p.distance(pb)) for p in self.parts])
            top = each[:, rows].argmax(axis=0)  # a convex part is largest at an end
            others = np.where(np.arange(len(self.parts))[:, None] == top, -np.inf, ends).max(0)
            loose = bound[rows] + radius < others
            rows, pa, pb = rows[loose], pa[loose], pb[loose]
            if rows.size == 0:
                return bound
        out = bound.copy()
        if self.convex:
            found = _golden_min(self.distance, pa, pb) - radius
        else:  # refined along the segment (the base class's bound)
            found = Solid.capsule_distance(self, pa, pb, radius, step=step, far=limit[rows])
        out[rows] = np.maximum(bound[rows], found)
        return out

    def box_distance(
        self,
        centre: ArrayLike,
        axes: ArrayLike,
        half: ArrayLike,
        *,
        step: float = DEFAULT_STEP,
        far: float | FloatArray = math.inf,
    ) -> FloatArray:
        # a part that is not convex: its bounding sphere's bound (far = -inf); refined below
        bound = np.max([p.box_distance(centre, axes, half, step=step,
                                       far=far if p.convex else -math.inf)
                        for p in self.parts], axis=0)  # fmt: skip
        limit = np.broadcast_to(np.asarray(far, dtype=float), bound.shape)
        rows = np.flatnonzero(bound < limit)
        if rows.size == 0 or self.convex:
            return bound
        c, ax = np.asarray(centre, dtype=float)[rows], np.asarray(axes, dtype=float)[rows]
        out = bound.copy()  # not convex: refined on the faces (the base class's bound)
        found = Solid.box_distance(self, c, ax, half, step=step, far=limit[rows])
        out[rows] = np.maximum(bound[rows], found)
        return out


def _golden_min(
    f: Callable[[FloatArray], FloatArray], a: FloatArray, b: FloatArray, iterations: int = 40
) -> FloatArray:
    """Lower bound of the minimum of a convex 1-Lipschitz ``f`` on the segments ``a b``, (n,):
    the golden-section search's best value less the length of its last bracket."""
    d = b - a
    length = np.linalg.norm(d, axis=-1)
    ratio = (math.sqrt(5.0) - 1.0) / 2.0
    lo, hi = np.zeros(len(a)), np.ones(len(a))
    x1, x2 = hi - ratio, lo + ratio
    f1, f2 = f(a + x1[:, None] * d), f(a + x2[:, None] * d)
    for _ in range(iterations):
        left = f1 <= f2
        hi = np.where(left, x2, hi)
        lo = np.where(left, lo, x1)
        x1n = np.where(left, hi - ratio * (hi - lo), x2)
        x2n = np.where(left, x1, lo + ratio * (hi - lo))
        new = np.where(left, x1n, x2n)
        fn = f(a + new[:, None] * d)
        f1, f2 = np.where(left, fn, f2), np.where(left, f1, fn)
        x1, x2 = x1n, x2n
    ends = np.minimum(f(a), f(b))
    return np.minimum(np.minimum(f1, f2), ends) - (hi - lo) * length
