"""Branch and bound: the lowest signed distance over sets of patches, refined where it matters.

A body (a capsule's segment, a box's faces) is cut into patches, parallelograms ``c + a u + b v``
with ``|a|, |b| <= 1`` (a segment's patches have ``v = 0``). A solid's
:meth:`~pipescan.geometry.solids.base.Solid.patch_distance` gives, for each patch, a lower bound
of its signed distance over the patch and its value at one point of the patch (so an upper bound
of the smallest value). :func:`lowest_on_patches` keeps a body's smallest value found, ``best``;
a patch whose bound is below ``best - slack`` (and below ``far``) is cut in two (a segment's) or
four (a face's) and bounded again, down to patches ``floor`` long; the answer is the smallest
bound of the patches left. It is a lower bound of the smallest distance over the body (each
patch's bound is), and no more than ``slack`` below it unless a patch of the floor's size
itself is bounded more loosely than that (a patch set aside has a bound at least
``best - slack``, and ``best`` is a value the solid takes on the body), or the answer is
``far`` or more.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

__all__ = ["PatchBound", "lowest_on_patches"]

FloatArray = NDArray[np.float64]

#: ``(centre, u, v) -> (lower, point, value)``: the shape of ``Solid.patch_distance``.
PatchBound = Callable[
    [FloatArray, FloatArray, FloatArray], tuple[FloatArray, FloatArray, FloatArray]
]

#: Refinements at most (each halves the patches; 2 mm patches from a 1 km segment take 19).
_LEVELS = 48

_HALVES = np.array([[-0.5, 0.0], [0.5, 0.0]])
_QUARTERS = np.array([[-0.5, -0.5], [-0.5, 0.5], [0.5, -0.5], [0.5, 0.5]])


def lowest_on_patches(
    bound: PatchBound,
    row: NDArray[np.intp],
    centre: FloatArray,
    u: FloatArray,
    v: FloatArray,
    n: int,
    *,
    far: FloatArray,
    slack: float,
    floor: float,
) -> FloatArray:
    """Lower bound of the smallest signed distance over each body's patches (module text).

    Parameters
    ----------
    bound : callable
        A solid's ``patch_distance``.
    row : ndarray of int, shape (m,)
        The body (``0 <= row < n``) each patch belongs to; every body has at least one.
    centre, u, v : ndarray, shape (m, 3) [m]
        The patches' centres and half edges (``v`` zero everywhere: segments, cut in two).
    n : int
        Number of bodies.
    far : ndarray, shape (n,) [m]
        A patch bounded at least this far off is not refined.
    slack : float [m]
        A patch bounded within this of the body's smallest value found is not refined.
    floor : float [m]
        Patches whose longest edge is this long or shorter are not refined.

    Returns
    -------
    ndarray, shape (n,) [m]
    """
    pieces = _HALVES if not np.any(v) else _QUARTERS
    low = np.full(n, np.inf)  # the smallest bound of the patches set aside
    best = np.full(n, np.inf)  # the smallest value found
    for level in range(_LEVELS + 1):
        if row.size == 0:
            break
        lower, _, value = bound(centre, u, v)
        np.minimum.at(best, row, value)
        edge = 2.0 * np.sqrt(np.maximum(np.einsum("ij,ij->i", u, u), np.einsum("ij,ij->i", v, v)))
        cut = (lower < np.minimum(best[row] - slack, far[row])) & (edge > floor)
        if level == _LEVELS:
            cut[:] = False
        np.minimum.at(low, row[~cut], lower[~cut])
        row, c, hu, hv = row[cut], centre[cut], 0.5 * u[cut], 0.5 * v[cut]
        k = len(pieces)
        centre = (c[:, None, :] + pieces[None, :, 0, None] * u[cut][:, None, :]
                  + pieces[None, :, 1, None] * v[cut][:, None, :]).reshape(-1, 3)  # fmt: skip
        u, v, row = np.repeat(hu, k, axis=0), np.repeat(hv, k, axis=0), np.repeat(row, k)
    return low
