"""The branch weld's centreline unrolled onto each of its two cylinders.

Both pipes of a tee are cylinders, so each side unrolls isometrically onto a plane
(:class:`~pipescan.geometry.curves.geodesics.CylinderMap`), where the weld centreline has a
closed form, its surface distances are plane distances, the geodesics leaving it at right
angles are its normal lines and the curves at distance ``v`` from it are its parallel curves.

- Run pipe V2 (radius ``r2``, axis ``a = Rz(gamma) y0`` through ``(0, 0, z0k)``, angle ``b``
  from ``e1 = Rz(gamma) x0`` towards ``z0``): the centreline is
  ``c(u) = (t, sigma) = (r1 sin u, r2 acos(k cos u))``, ``k = r1 / r2``: a convex oval around
  the branch pipe's footprint, centred on ``sigma = pi r2 / 2`` (the top of V2).
- Branch pipe V1 (radius ``r1``, axis ``z0``, angle from ``x0``): the centreline is
  ``c(u) = (t, sigma) = (z0k + r2 sqrt(Q), r1 (u + gamma))``, ``Q = 1 - k^2 cos^2 u``: a wave,
  periodic in ``sigma`` with period ``2 pi r1``, lowest at ``u = 0, pi`` (the valleys, where
  the side above it is concave).

On both sides the normal pointing away from the other pipe is the right-hand one
(``side = -1`` of :class:`~pipescan.geometry.curves.geodesics.UnrolledParallelCurve`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.geometry.curves.base import TWO_PI, Z0
from pipescan.geometry.curves.geodesics import (
    CylinderGeodesic,
    CylinderMap,
    UnrolledParallelCurve,
    plane_curvature,
)

__all__ = ["UnrolledSide", "run_side", "branch_side"]

FloatArray = NDArray[np.float64]


def _q_terms(k: float, u: FloatArray) -> tuple[FloatArray, ...]:
    """``Q = 1 - k^2 cos^2 u`` and its first three derivatives."""
    k2 = k * k
    return (
        1.0 - k2 * np.cos(u) ** 2,
        k2 * np.sin(2.0 * u),
        2.0 * k2 * np.cos(2.0 * u),
        -4.0 * k2 * np.sin(2.0 * u),
    )


def _turn(u: FloatArray) -> FloatArray:
    """``u`` wrapped into ``[0, 2 pi)`` (a tiny negative ``u`` gives 0, not ``2 pi``)."""
    w = np.mod(u, TWO_PI)
    return np.where(w >= TWO_PI, 0.0, w)


@dataclass(frozen=True)
class RunJets:
    """``c(u) = (r1 sin u, r2 acos(k cos u))`` and its derivatives up to ``order`` (3 by
    default), shape ``(order + 1,) + u.shape + (2,)``."""

    r1: float
    r2: float

    def __call__(self, u: FloatArray, order: int = 3) -> FloatArray:
        r1, r2 = self.r1, self.r2
        su, cu = np.sin(u), np.cos(u)
        t = [r1 * su, r1 * cu, -r1 * su, -r1 * cu][: order + 1]
        s = [r2 * np.arccos(r1 / r2 * cu)]
        if order >= 1:
            q, q1, q2, _ = _q_terms(r1 / r2, u)
            a, b = q**-0.5, q**-1.5
            s += [r1 * su * a, r1 * (cu * a - 0.5 * su * q1 * b)]
            s += [r1 * (-su * a - cu * q1 * b - 0.5 * su * q2 * b + 0.75 * su * q1**2 * q**-2.5)]
        return np.stack([np.stack(t), np.stack(s[: order + 1])], axis=-1)


@dataclass(frozen=True)
class BranchJets:
    """``c(u) = (z0k + r2 sqrt(Q), r1 (u + gamma))`` and its derivatives up to ``order`` (3 by
    default), shape ``(order + 1,) + u.shape + (2,)``."""

    r1: float
    r2: float
    z0k: float
    gamma: float

    def __call__(self, u: FloatArray, order: int = 3) -> FloatArray:
        r1, r2 = self.r1, self.r2
        q, q1, q2, q3 = _q_terms(r1 / r2, u)
        a, b, c = q**0.5, q**-0.5, q**-1.5
        t = [self.z0k + r2 * a]
        if order >= 1:
            t += [0.5 * r2 * q1 * b, r2 * (0.5 * q2 * b - 0.25 * q1**2 * c)]
            t += [r2 * (0.5 * q3 * b - 0.75 * q1 * q2 * c + 0.375 * q1**3 * q**-2.5)]
        zero = np.zeros_like(u)
        s = [r1 * (u + self.gamma), np.full_like(u, r1), zero, zero]
        return np.stack([np.stack(t[: order + 1]), np.stack(s[: order + 1])], axis=-1)


@dataclass(frozen=True, eq=False)
class UnrolledSide:
    """One side of a branch weld, unrolled: its cylinder, centreline jets and normal side.

    Parameters
    ----------
    cylinder : CylinderMap
    jets : RunJets or BranchJets
    period : float or None [m]
        Period of the centreline in ``sigma`` (the branch pipe's circumference), or None.
    sigma_centre : float [m]
        Centre of the ``sigma`` window points are unrolled into.
    """

    cylinder: CylinderMap
    jets: RunJets | BranchJets
    period: float | None
    sigma_centre: float

    #: The normal away from the other pipe is the right-hand one on both sides.
    side: float = -1.0

    def normal(self, u: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Unrolled centreline points and unit normals away from the other pipe, (..., 2)."""
        jet = self.jets(np.asarray(u, dtype=float))
        c1 = jet[1]
        n = self.side * np.stack([-c1[..., 1], c1[..., 0]], axis=-1)
        return jet[0], n / np.linalg.norm(c1, axis=-1, keepdims=True)

    def sweep(self, foot: float, lo: float, hi: float) -> CylinderGeodesic:
        """The geodesic leaving the weld at ``foot`` at right angles, arc length ``lo..hi``."""
        c, n = self.normal(foot)
        return CylinderGeodesic(self.cylinder, c, n, lo, hi)

    def parallel(self, v: float, w0: float, w1: float, nominal: float) -> UnrolledParallelCurve:
        """The curve at distance ``v`` from the centreline, weld parameters ``[w0, w1]``."""
        return UnrolledParallelCurve(self.cylinder, self.jets, self.side, v, w0, w1, nominal)

    @cached_property
    def focal_limit(self) -> tuple[float, float]:
        """``(v_max, u)``: the smallest radius of curvature of the unrolled centreline on the
        side's concave parts and where it is (``(inf, nan)`` where the side is convex)."""
        u = np.linspace(0.0, TWO_PI, 20001)
        bend = self.side * plane_curvature(self.jets(u))
        i = int(np.argmax(bend))
        if bend[i] <= 0.0:
            return math.inf, math.nan
        return float(1.0 / bend[i]), float(u[i])

    def _newton(self, q: FloatArray, u: FloatArray, cell: float) -> tuple[FloatArray, FloatArray]:
        """Newton's method on ``(q - c(u)) . c'(u) = 0`` from ``u``, steps clipped to ``cell``;
        returns ``u`` and ``q - c(u)`` (its ``sigma`` part taken within half a period)."""
        for _ in range(40):
            c, c1, c2 = self.jets(u, 2)
            d = self._wrap(q - c)
            g = np.einsum("...i,...i->...", d, c1)
            h = np.einsum("...i,...i->...", c1, c1) - np.einsum("...i,...i->...", d, c2)
            step = np.where(h > 0.0, g / np.where(h > 0.0, h, 1.0), np.sign(g) * cell)
            step = np.clip(step, -cell, cell)
            u = u + step
            if np.max(np.abs(step), initial=0.0) <= 1e-12:
                break
        return u, self._wrap(q - self.jets(u, 0)[0])

    def _wrap(self, d: FloatArray) -> FloatArray:
        if self.period is not None:
            d[..., 1] -= self.period * np.rint(d[..., 1] / self.period)
        return d

    def _grid_start(self, q: FloatArray, n: int = 32) -> tuple[FloatArray, FloatArray]:
        """The best of ``n`` weld parameters for each unrolled point and its squared distance
        (in blocks of points, so that the temporaries stay small)."""
        grid = np.linspace(0.0, TWO_PI, n, endpoint=False)
        ref = self.jets(grid, 0)[0]
        start, best = np.empty(q.shape[0]), np.empty(q.shape[0])
        for i in range(0, q.shape[0], 4096):
            block = q[i : i + 4096]
            ds = block[:, 1:2] - ref[:, 1]
            if self.period is not None:
                ds -= self.period * np.rint(ds * (1.0 / self.period))
            d2 = (block[:, 0:1] - ref[:, 0]) ** 2 + ds * ds
            k = np.argmin(d2, axis=1)
            start[i : i + 4096] = grid[k]
            best[i : i + 4096] = d2[np.arange(k.size), k]
        return start, best

    def coordinates(self, points: ArrayLike, guess: FloatArray) -> tuple[FloatArray, ...]:
        """``(w, v_perp, toward)`` of surface points, shape (..., 3) (see
        ``Weld.weld_coordinates``). Newton's method starts from the better of the best of 32
        weld parameters and ``guess`` (the weld parameters of the points' own azimuths)."""
        p = np.asarray(points, dtype=float)
        q = self.cylinder.unroll(p, self.sigma_centre).reshape(-1, 2)
        start, best = self._grid_start(q)
        guess = np.asarray(guess, dtype=float).reshape(-1)
        near = self._wrap(q - self.jets(guess, 0)[0])
        start = np.where(np.sum(near**2, axis=-1) < best, guess, start)
        u, d = self._newton(q, start, TWO_PI / 32)
        dist = np.linalg.norm(d, axis=-1)
        _, n = self.normal(u)
        on = dist <= 1e-15
        toward_q = np.where(on[:, None], -n, -d / np.where(on, 1.0, dist)[:, None])
        toward = self.cylinder.vector(q, toward_q)
        shape = p.shape[:-1]
        return (
            _turn(u).reshape(shape),
            dist.reshape(shape),
            toward.reshape(shape + (3,)),
        )


def run_side(r1: float, r2: float, z0k: float, gamma: float) -> UnrolledSide:
    """The run pipe V2 unrolled (``sigma`` window centred on its top, ``pi r2 / 2``)."""
    c, s = math.cos(gamma), math.sin(gamma)
    cylinder = CylinderMap(
        r2, np.array([0.0, 0.0, z0k]), np.array([-s, c, 0.0]), np.array([c, s, 0.0]), Z0.copy()
    )
    return UnrolledSide(cylinder, RunJets(r1, r2), None, 0.5 * math.pi * r2)


def branch_side(r1: float, r2: float, z0k: float, gamma: float) -> UnrolledSide:
    """The branch pipe V1 unrolled (``t = Z``, ``sigma = r1`` times the base-frame azimuth)."""
    cylinder = CylinderMap(
        r1, np.zeros(3), Z0.copy(), np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])
    )
    return UnrolledSide(cylinder, BranchJets(r1, r2, z0k, gamma), TWO_PI * r1, 0.0)
