"""The cumulative arc-length table of a curve, and the Newton inversion ``u(s)`` on it.

A table holds the arc length ``s(u)`` at the edges of adaptively refined panels of the curve's
interval (6-point Gauss-Legendre on each panel, about 1e-14 relative). Between edges, ``s(u)`` is
one short quadrature from the panel's start; ``u(s)`` is a safeguarded Newton iteration on that
quadrature, started from the inverse cubic Hermite interpolant of the edges.

A curve builds its table once, lazily, and keeps it (:attr:`pipescan.geometry.curves.Curve.
arc_table`); nothing here caches.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.polynomial.legendre import leggauss
from numpy.typing import NDArray

if TYPE_CHECKING:
    from pipescan.geometry.curves.base import Curve

__all__ = ["ArcTable", "build_table", "NEWTON_MAX_ITERATIONS"]

_X_TAB, _W_TAB = leggauss(6)
_EPS = float(np.finfo(float).eps)

_TABLE_RTOL = 1e-14  # per-panel target, relative to the curve length
_TABLE_MAX_PANELS = 400_000
_TABLE_MIN_PANELS = 128  # before refinement; finer panels give better Newton starting points
#: Iteration cap of the inversion (it converges in 2-4 where the integrand is smooth).
NEWTON_MAX_ITERATIONS = 30


def _panel_integral(
    curve: Curve, lo: NDArray[np.float64], u: NDArray[np.float64]
) -> NDArray[np.float64]:
    """6-point Gauss-Legendre of ``|Phi'|`` over ``[lo, u]``, elementwise."""
    half = 0.5 * (u - lo)
    nodes = lo[..., None] + half[..., None] * (_X_TAB + 1.0)
    return half * (curve.speed(nodes) @ _W_TAB)


@dataclass(frozen=True)
class ArcTable:
    """Cumulative arc length on adaptively refined panels of ``[edges[0], edges[-1]]``.

    Attributes
    ----------
    edges : ndarray, shape (M + 1,)
        Panel edges (curve parameters), increasing.
    cum : ndarray, shape (M + 1,) [m]
        Arc length from ``edges[0]`` to each edge, ``cum[0] = 0``.
    speed : ndarray, shape (M + 1,) [m per unit of u]
        ``|Phi'|`` at the edges.
    """

    edges: NDArray[np.float64]
    cum: NDArray[np.float64]
    speed: NDArray[np.float64]

    @property
    def length(self) -> float:
        """Arc length over the whole table [m]."""
        return float(self.cum[-1])

    def panel_integral(
        self, curve: Curve, lo: NDArray[np.float64], u: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        """Arc length from ``lo`` to ``u`` by one 6-point rule (both inside one panel) [m]."""
        return _panel_integral(curve, lo, u)

    def s_at(self, curve: Curve, u: NDArray[np.float64]) -> NDArray[np.float64]:
        """Arc length from ``edges[0]`` to ``u`` (``u`` inside the table) [m], same shape."""
        j = np.clip(np.searchsorted(self.edges, u, side="right") - 1, 0, self.edges.size - 2)
        return self.cum[j] + _panel_integral(curve, self.edges[j], u)

    def u_at(self, curve: Curve, s: NDArray[np.float64]) -> NDArray[np.float64]:
        """Parameter at arc length ``s`` from ``edges[0]`` (``0 <= s <= length``), same shape."""
        return self.invert(curve, s)[0]

    def invert(self, curve: Curve, s: NDArray[np.float64]) -> tuple[NDArray[np.float64], int]:
        """``u(s)`` and the number of Newton iterations the slowest target took.

        Newton stops where the residual ``|s(u) - s|`` is within its rounding floor: a few ulps
        of the arc lengths involved (``s``, the panel's start) plus a few ulps of ``u`` times the
        speed (a change of ``u`` smaller than its ulp cannot be made). Below that floor a
        tolerance cannot be met; a floor that ignored it (``1e-14`` of the table length alone)
        let calls on short curves run to the iteration cap.
        """
        s = np.clip(np.asarray(s, dtype=float), 0.0, self.cum[-1])
        j = np.clip(np.searchsorted(self.cum, s, side="right") - 1, 0, self.edges.size - 2)
        lo, hi = self.edges[j].ravel(), self.edges[j + 1].ravel()
        c0 = self.cum[j].ravel()
        dc = self.cum[j + 1].ravel() - c0
        target = s.ravel() - c0
        u = self._hermite_guess(lo, hi, dc, target, j.ravel())
        blo, bhi = lo.copy(), hi.copy()
        rel_tol = _TABLE_RTOL * max(self.length, 1e-300)
        active = np.arange(u.size)
        iterations = 0
        while active.size and iterations < NEWTON_MAX_ITERATIONS:
            iterations += 1
            ua, la = u[active], lo[active]
            f = _panel_integral(curve, la, ua) - target[active]
            d1, d2 = curve.d1(ua), curve.d2(ua)
            g2 = np.einsum("...i,...i->...", d1, d1)
            g = np.sqrt(g2)
            floor = 4.0 * _EPS * (np.abs(s.ravel()[active]) + np.abs(c0[active]) + g * np.abs(ua))
            tol = np.maximum(rel_tol, floor)
            done = np.abs(f) <= tol
            below = f < 0.0
            blo[active] = np.where(below, ua, blo[active])
            bhi[active] = np.where(below, bhi[active], ua)
            un = ua - f / g
            bl, bh = blo[active], bhi[active]
            inside = (un > bl) & (un < bh)
            # Newton's residual after this step is about s'' f^2 / (2 s'^2): when that is below
            # the tolerance (and the step is small, so the quadratic model holds) stop here.
            curv = np.abs(np.einsum("...i,...i->...", d1, d2)) / g  # |s''(u)|
            final = inside & (curv * f * f <= 0.5 * tol * g2) & (np.abs(f) <= 1e-4 * dc[active])
            un = np.where(inside, un, 0.5 * (bl + bh))
            u[active] = np.where(done, ua, un)
            tiny = (bh - bl) <= 4.0 * _EPS * np.maximum(np.abs(bh), 1.0)
            active = active[~(done | final | tiny)]
        return u.reshape(s.shape), iterations

    def _hermite_guess(
        self,
        lo: NDArray[np.float64],
        hi: NDArray[np.float64],
        dc: NDArray[np.float64],
        target: NDArray[np.float64],
        j: NDArray[np.intp],
    ) -> NDArray[np.float64]:
        """Inverse cubic Hermite interpolation on the panel, ``du/ds = 1/|Phi'|`` at its edges."""
        t = np.where(dc > 0.0, target / np.where(dc > 0.0, dc, 1.0), 0.0)
        t2, t3 = t * t, t * t * t
        u = (
            (2 * t3 - 3 * t2 + 1) * lo
            + (t3 - 2 * t2 + t) * dc / self.speed[j]
            + (-2 * t3 + 3 * t2) * hi
            + (t3 - t2) * dc / self.speed[j + 1]
        )
        return np.asarray(np.clip(u, lo, hi), dtype=float)


def build_table(curve: Curve, a: float, b: float) -> ArcTable:
    """The cumulative arc-length table of ``curve`` over ``[a, b]``.

    Panels are halved until each one's 6-point result agrees with its two halves to
    ``1e-14`` of the total (scaled by the panel's share) or to what an ulp of its ends is worth.
    """
    lo = np.linspace(a, b, _TABLE_MIN_PANELS + 1)
    hi = lo[1:]
    lo = lo[:-1]
    width = b - a
    coarse = _panel_integral(curve, lo, hi)
    total = float(np.sum(coarse))
    acc_lo: list[NDArray[np.float64]] = []
    acc_i: list[NDArray[np.float64]] = []
    n_panels = 0
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        left, right = _panel_integral(curve, lo, mid), _panel_integral(curve, mid, hi)
        fine = left + right
        # The floor is what an ulp of the panel's ends is worth (ulp times the mean speed): finer
        # panels would only chase the integrand's rounding noise (e.g. next to a singularity).
        h = hi - lo
        ulp_floor = 8.0 * _EPS * np.maximum(np.abs(hi), width) * np.abs(fine) / h
        tol = _TABLE_RTOL * total * h / width + 1e-15 * np.abs(fine) + ulp_floor
        ok = np.abs(coarse - fine) <= tol
        if n_panels + 2 * lo.size > _TABLE_MAX_PANELS or (hi - lo).max() <= 1e-14 * width:
            ok[:] = True
        acc_lo += [lo[ok], mid[ok]]
        acc_i += [left[ok], right[ok]]
        n_panels += 2 * int(ok.sum())
        bad = ~ok
        if not bad.any():
            break
        lo, mid_b, hi = lo[bad], mid[bad], hi[bad]
        lo, hi = np.concatenate([lo, mid_b]), np.concatenate([mid_b, hi])
        coarse = np.concatenate([left[bad], right[bad]])
    starts = np.concatenate(acc_lo)
    vals = np.concatenate(acc_i)
    order = np.argsort(starts, kind="stable")
    edges = np.append(starts[order], b)
    cum = np.concatenate([[0.0], np.cumsum(vals[order])])
    return ArcTable(edges=edges, cum=cum, speed=curve.speed(edges))
