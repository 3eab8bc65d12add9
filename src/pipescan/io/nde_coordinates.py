"""The NDE open format's surface coordinates of a plan's points: ``u`` along the weld, ``v``
across it, signed so that ``N = u_hat x v_hat`` points into the part.

pipescan's own ``u, v`` columns are the weld arc length of a sweep's foot and the distance along
the sweep from it (unsigned, beside the ``side`` word). The NDE format wants surface-orthogonal
coordinates instead: ``u`` the weld arc length (from the same datum, the scan's first foot) of
the nearest weld point and ``|v|`` the surface distance to the weld centreline. Where the sweeps
leave the weld at right angles the two agree; on oblique sweeps (the paper's sweeps of the
branch weld) they differ. The sign of ``v`` is fixed per side from the geometry: with ``u_hat``
the weld's tangent (increasing ``u``) and ``v_hat`` pointing away from the weld, ``v > 0`` on
the side where ``u_hat x v_hat`` is the inward normal of the part surface.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.geometry.welds import Side, Weld

__all__ = ["side_sign", "nde_coordinates"]

FloatArray = NDArray[np.float64]


def _handedness(weld: Weld, side: Side, points: FloatArray) -> tuple[FloatArray, ...]:
    w, v_perp, toward = weld.weld_coordinates(side, points)
    tangent = weld.centreline.d1(w)
    tangent = tangent / np.linalg.norm(tangent, axis=-1, keepdims=True)
    normal = weld.surface(side).inward_normal(points)
    turn = np.sum(np.cross(tangent, -toward) * normal, axis=-1)
    return w, v_perp, turn


def side_sign(weld: Weld, side: Side, points: ArrayLike) -> float:
    """``+1`` or ``-1``: the sign the NDE format gives ``v`` on ``side``.

    Parameters
    ----------
    weld : Weld
    side : Side
    points : array_like, shape (m, 3) [m]
        Points of the scan on that side's surface (those off the weld centreline decide).
    """
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    _, v_perp, turn = _handedness(weld, side, p)
    off = v_perp > 1e-9
    if not np.any(off):
        return 1.0
    return 1.0 if float(np.median(turn[off])) >= 0.0 else -1.0


def nde_coordinates(
    weld: Weld, side: Side, points: ArrayLike, start: float, span: float, sign: float
) -> tuple[FloatArray, FloatArray]:
    """``(u, v)`` of surface points in the NDE convention [m].

    Parameters
    ----------
    weld : Weld
    side : Side
    points : array_like, shape (..., 3) [m]
        Points on the surface of ``side``.
    start, span : float
        The scan's first foot (weld parameter, the datum ``u = 0``) and its span.
    sign : float
        :func:`side_sign` of the side.

    Returns
    -------
    u : ndarray, shape (...) [m]
        Weld arc length from ``start`` to the nearest weld point (negative before ``start``).
    v : ndarray, shape (...) [m]
        ``sign`` times the surface distance to the weld centreline.
    """
    p = np.asarray(points, dtype=float)
    w, v_perp, _ = weld.weld_coordinates(side, p)
    w = np.asarray(w, dtype=float)
    if weld.closed:  # the weld parameter of a closed weld is periodic: measure from start
        rel = np.mod(w - start, 2 * math.pi)
        back = rel > span + 0.5 * (2 * math.pi - span)  # just before the first foot
        w = start + np.where(back, rel - 2 * math.pi, rel)
    u = np.asarray(weld.weld_arc_length(start, w), dtype=float)
    return u, sign * np.asarray(v_perp, dtype=float)
