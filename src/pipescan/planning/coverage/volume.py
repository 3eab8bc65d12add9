"""Beam coverage of the weld + HAZ cross-section: the 2-D flat-plate model, exact areas.

In the plane across the weld at a station, ``s`` is the signed distance across the weld (``s > 0``
on the probe's side) and ``z`` the depth, ``0 <= z <= t``. The region of interest (ROI) is
``|s| <= h(z) + e`` with ``h(z) = g/2 + (w - g)/2 (1 - z/t)`` (a single-V weld, cap width ``w``,
root gap ``g``, HAZ ``e``). With the index point anywhere in the band ``[v0, v1]`` and beam
angles in ``[b1, b2]``, the covered set at depth ``z`` is the union of

- leg 1: ``s in [v0 - z tan b2, v1 - z tan b1]``,
- leg 2 (after the back wall): ``s in [v0 - (2t - z) tan b2, v1 - (2t - z) tan b1]``.

Every interval end is linear in ``z``, so the covered length of the ROI at depth ``z`` is
piecewise linear between the depths where two ends cross; the trapezoid rule on those depths
is exact. ``docs/coverage.md`` states the model.
"""

from __future__ import annotations

import itertools

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.planning.coverage.part import PartSpec

__all__ = ["roi_half_width", "covered_intervals", "joined_intervals", "crossing_depths",
           "volume_coverage", "union_length"]  # fmt: skip

FloatArray = NDArray[np.float64]


def roi_half_width(part: PartSpec, thickness: float, z: ArrayLike) -> FloatArray:
    """ROI half-width ``h(z) + e`` [m] at depths ``z`` (shape of ``z``) in a wall ``thickness``."""
    z = np.asarray(z, dtype=float)
    g, w = part.root_gap, part.cap_width
    return g / 2 + (w - g) / 2 * (1.0 - z / thickness) + part.haz_width


def covered_intervals(
    thickness: float, angles: tuple[float, float], band: ArrayLike, z: ArrayLike
) -> FloatArray:
    """The two covered intervals of one side at depths ``z``.

    Parameters
    ----------
    thickness : float [m]
    angles : (b1, b2) [rad]
        The beam angles from the surface normal, ``b1 <= b2``.
    band : array_like, shape (..., 2) [m]
        ``[v0, v1]`` of the index point.
    z : array_like [m]
        Depths, broadcast against ``band[..., 0]``.

    Returns
    -------
    ndarray, shape (broadcast, 2, 2) [m]
        ``[..., leg, (lo, hi)]`` with leg 0 the direct beam and leg 1 the reflected one.
    """
    band = np.asarray(band, dtype=float)
    z = np.asarray(z, dtype=float)
    t1, t2 = np.tan(angles[0]), np.tan(angles[1])
    v0, v1 = band[..., 0], band[..., 1]
    d1, d2 = z, 2.0 * thickness - z
    leg1 = np.stack(np.broadcast_arrays(v0 - d1 * t2, v1 - d1 * t1), axis=-1)
    leg2 = np.stack(np.broadcast_arrays(v0 - d2 * t2, v1 - d2 * t1), axis=-1)
    return np.stack([leg1, leg2], axis=-2)


def union_length(intervals: ArrayLike, lo: ArrayLike, hi: ArrayLike) -> FloatArray:
    """Length of the union of intervals clipped to ``[lo, hi]``.

    Parameters
    ----------
    intervals : array_like, shape (..., n, 2)
        ``(start, end)`` pairs; an interval with ``end < start`` is empty.
    lo, hi : array_like, shape (...)
        The window.

    Returns
    -------
    ndarray, shape (...)
    """
    iv = np.asarray(intervals, dtype=float)
    lo = np.asarray(lo, dtype=float)[..., None]
    hi = np.asarray(hi, dtype=float)[..., None]
    a = np.clip(iv[..., 0], lo, hi)
    b = np.clip(iv[..., 1], lo, hi)
    b = np.maximum(a, b)
    order = np.argsort(a, axis=-1)
    a = np.take_along_axis(a, order, axis=-1)
    b = np.take_along_axis(b, order, axis=-1)
    total = np.zeros(a.shape[:-1])
    reach = np.full(a.shape[:-1], -np.inf)
    for k in range(a.shape[-1]):
        total += np.maximum(0.0, b[..., k] - np.maximum(a[..., k], reach))
        reach = np.maximum(reach, b[..., k])
    return total


def _ends(thickness: float, angles: tuple[float, float], band: FloatArray, mirror: bool
          ) -> list[tuple[FloatArray, FloatArray]]:  # fmt: skip
    """Each interval end as ``(value at z = 0, slope in z)``, shapes (m,)."""
    t1, t2 = np.tan(angles[0]), np.tan(angles[1])
    v0, v1 = band[:, 0], band[:, 1]
    two_t = 2.0 * thickness
    ends = [(v0, -t2 + 0 * v0), (v1, -t1 + 0 * v1), (v0 - two_t * t2, t2 + 0 * v0),
            (v1 - two_t * t1, t1 + 0 * v1)]  # fmt: skip
    return [(-c, -k) for c, k in ends] if mirror else ends


def joined_intervals(
    thickness: float,
    angles: tuple[float, float],
    band: ArrayLike,
    z: ArrayLike,
    other: ArrayLike | None = None,
    other_angles: tuple[float, float] | None = None,
) -> FloatArray:
    """The covered intervals of one side at depths ``z``, joined by the other side's, mirrored.

    As :func:`covered_intervals` (shape ``(broadcast, 2, 2)``), with ``other`` (the other
    side's band, broadcast like ``band``) a shape ``(broadcast, 4, 2)``: its intervals
    mirrored, ``s -> -s``, after this side's.
    """
    iv = covered_intervals(thickness, angles, band, z)
    if other is None:
        return iv
    ov = covered_intervals(thickness, other_angles or angles, other, z)
    return np.concatenate([iv, -ov[..., ::-1]], axis=-2)


def crossing_depths(
    part: PartSpec,
    thickness: float,
    angles: tuple[float, float],
    bands: ArrayLike,
    other: ArrayLike | None = None,
    other_angles: tuple[float, float] | None = None,
) -> FloatArray:
    """Sorted depths, ``0`` and ``t`` among them, where two of the linear functions of ``z``
    that bound the covered set or the ROI cross inside ``(0, t)``: the covered length of the
    ROI is linear between consecutive ones.

    Parameters as :func:`volume_coverage`.

    Returns
    -------
    ndarray, shape (m, K) [m]
        ``K`` the same for every station; a pair that does not cross adds a depth ``0``.
    """
    bands = np.atleast_2d(np.asarray(bands, dtype=float))
    t = float(thickness)
    g, w, e = part.root_gap, part.cap_width, part.haz_width
    slope_h = -(w - g) / (2.0 * t)
    h0 = g / 2 + (w - g) / 2 + e
    m = bands.shape[0]
    lines = [(np.full(m, h0), np.full(m, slope_h)), (np.full(m, -h0), np.full(m, -slope_h))]
    lines += _ends(t, angles, bands, mirror=False)
    if other is not None:
        other_b = np.atleast_2d(np.asarray(other, dtype=float))
        lines += _ends(t, other_angles or angles, other_b, mirror=True)
    knots = [np.zeros(m), np.full(m, t)]
    for (c1, k1), (c2, k2) in itertools.combinations(lines, 2):
        dk = k1 - k2
        with np.errstate(divide="ignore", invalid="ignore"):
            zc = np.where(np.abs(dk) > 1e-300, (c2 - c1) / dk, -1.0)
        knots.append(np.where((zc > 0.0) & (zc < t), zc, 0.0))
    return np.sort(np.stack(knots, axis=-1), axis=-1)


def volume_coverage(
    part: PartSpec,
    thickness: float,
    angles: tuple[float, float],
    bands: ArrayLike,
    other: ArrayLike | None = None,
    other_angles: tuple[float, float] | None = None,
) -> FloatArray:
    """Fraction of the ROI's area covered at each station (exact).

    Parameters
    ----------
    part : PartSpec
    thickness : float [m]
        Wall thickness ``t`` under the probe.
    angles : (b1, b2) [rad]
        Beam angles of the side.
    bands : array_like, shape (m, 2) [m]
        ``[v0, v1]`` of each station.
    other : array_like, shape (m, 2), optional
        The other side's band paired with each station; its covered set is mirrored
        (``s -> -s``) and joined to this side's (the combined coverage of a two-sided plan).
    other_angles : (b1, b2), optional
        The other side's beam angles (default: ``angles``).

    Returns
    -------
    ndarray, shape (m,)
        ``area(ROI ∩ covered) / area(ROI)``, in ``[0, 1]``.
    """
    bands = np.atleast_2d(np.asarray(bands, dtype=float))
    t = float(thickness)
    g, w, e = part.root_gap, part.cap_width, part.haz_width
    other_b = None if other is None else np.atleast_2d(np.asarray(other, dtype=float))
    z = crossing_depths(part, t, angles, bands, other_b, other_angles)  # (m, K)
    half = roi_half_width(part, t, z)
    iv = joined_intervals(t, angles, bands[:, None, :], z,
                          None if other_b is None else other_b[:, None, :],
                          other_angles)  # (m, K, 2 or 4, 2)  # fmt: skip
    covered = union_length(iv, -half, half)  # (m, K)
    area = 0.5 * np.sum((covered[:, 1:] + covered[:, :-1]) * np.diff(z, axis=-1), axis=-1)
    roi = t * (g + (w - g) / 2 + 2 * e)  # the trapezoid's area, full width
    return np.clip(area / roi, 0.0, 1.0)
