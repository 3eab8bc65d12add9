"""The nearest point of a curve to points in space: a coarse grid, then Newton's method.

Positions are in the base frame F0, in metres.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.geometry.curves.base import Curve

__all__ = ["nearest_on_curve"]


def nearest_on_curve(
    curve: Curve, points: ArrayLike, *, grid: int = 64, tol: float = 1e-13, max_iter: int = 30
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Parameter and position of the point of ``curve`` nearest to each point.

    The squared distance is sampled at ``grid`` parameters over the curve's interval (its
    period on a closed curve); Newton's method on ``(Phi(u) - p) . Phi'(u) = 0`` then starts at
    the best sample, each step clipped to one grid cell and to the interval of an open curve.

    Parameters
    ----------
    curve : Curve
    points : array_like, shape (..., 3) [m]
    grid : int
        Samples of the coarse search.
    tol : float
        Stop when every parameter step is below ``tol`` times the interval's length.
    max_iter : int

    Returns
    -------
    u : ndarray, shape (...)
        Parameters inside the curve's interval (wrapped into it on a closed curve).
    foot : ndarray, shape (..., 3) [m]
        ``curve.point(u)``.
    """
    p = np.asarray(points, dtype=float)
    a, b = curve.interval
    closed = curve.closed
    samples = np.linspace(a, b, grid, endpoint=not closed)
    ref = curve.point(samples)
    flat = p.reshape(-1, 3)
    d2 = np.sum((flat[:, None, :] - ref[None, :, :]) ** 2, axis=-1)
    u = samples[np.argmin(d2, axis=1)]
    cell = (b - a) / grid
    for _ in range(max_iter):
        d = curve.point(u) - flat
        t1, t2 = curve.d1(u), curve.d2(u)
        g = np.sum(d * t1, axis=-1)
        h = np.sum(t1 * t1, axis=-1) + np.sum(d * t2, axis=-1)
        step = np.where(h > 0.0, -g / np.where(h > 0.0, h, 1.0), -np.sign(g) * cell)
        new = u + np.clip(step, -cell, cell)
        if not closed:
            new = np.clip(new, a, b)
        step, u = new - u, new
        if np.all(np.abs(step) <= tol * (b - a)):
            break
    if closed:
        u = a + np.mod(u - a, b - a)
    u = u.reshape(p.shape[:-1])
    return u, curve.point(u)
