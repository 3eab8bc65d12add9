"""Pitch: how far apart adjacent sweeps of one side are, compared at equal distance along them.

The pitch at a level ``v`` is the distance between two adjacent sweeps' points at that ``v``.
It is measured as the straight chord, which is within 1e-3 (relative) of the distance on the
surface for the gaps met in practice: on a pipe of radius ``R`` the chord of an arc ``s`` is
``2 R sin(s / 2R)``, short by about ``(s / R)^2 / 24``, below 1e-3 while ``s < 0.15 R`` (7e-4
for an 11 mm gap on a 6-inch pipe, ``R = 84 mm``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import InputError

__all__ = ["pitch", "track_positions"]

FloatArray = NDArray[np.float64]


def pitch(points: ArrayLike, closed: bool = False) -> FloatArray:
    """Chord distances between adjacent sweeps at equal ``v``.

    Parameters
    ----------
    points : array_like, shape (..., m, nv, 3) [m]
        ``points[k, j]``: where sweep ``k`` is at the ``j``-th ``v`` level.
    closed : bool
        The sweeps go round a full turn of a closed weld: a last row compares the last sweep
        with the first (the closing gap; only with ``m >= 2``).

    Returns
    -------
    ndarray, shape (..., m - 1 + closed, nv) [m]
        ``|points[k + 1, j] - points[k, j]|``, then ``|points[0, j] - points[m - 1, j]|`` if
        ``closed``.

    Raises
    ------
    InputError
        ``points`` not of shape ``(..., m, nv, 3)`` with ``m >= 1``, or not finite.
    """
    p = np.asarray(points, dtype=float)
    if p.ndim < 3 or p.shape[-1] != 3 or p.shape[-3] < 1:
        raise InputError(f"points must have shape (..., m, nv, 3) with m >= 1, got {p.shape}")
    if not np.all(np.isfinite(p)):
        raise InputError("points must be finite")
    gaps = np.linalg.norm(np.diff(p, axis=-3), axis=-1)
    if closed and p.shape[-3] >= 2:
        last = np.linalg.norm(p[..., 0, :, :] - p[..., -1, :, :], axis=-1)
        gaps = np.concatenate([gaps, last[..., None, :]], axis=-2)
    return gaps


def track_positions(pitch: ArrayLike, closed: bool = False) -> FloatArray:
    """Where each sweep lies along each ``v`` level: the cumulative pitch, first row zero.

    Parameters
    ----------
    pitch : array_like, shape (..., m - 1 + closed, nv) [m]
        As :func:`pitch` returns it.
    closed : bool
        ``pitch`` has the closing row, which is left out (it leads back to the first sweep).

    Returns
    -------
    ndarray, shape (..., m, nv) [m]
        ``x[0] = 0``, ``x[k] = sum_{i < k} pitch[i]``.
    """
    gaps = np.asarray(pitch, dtype=float)
    if gaps.ndim < 2:
        raise InputError(f"pitch must have shape (..., rows, nv), got {gaps.shape}")
    if closed and gaps.shape[-2] >= 1:
        gaps = gaps[..., :-1, :]
    zero = np.zeros((*gaps.shape[:-2], 1, gaps.shape[-1]))
    return np.concatenate([zero, np.cumsum(gaps, axis=-2)], axis=-2)
