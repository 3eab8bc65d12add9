"""Knots of a sampled trajectory: the fewest samples whose Hermite interpolation reproduces all.

A motion controller that interpolates between the points it is given needs far fewer points
than the plan's samples. :func:`select_knots` keeps the first and the last sample and, greedily
from each knot, the farthest next sample such that the Hermite interpolant between the two
reproduces every skipped sample within the tolerance:

* ``order=3``: cubic Hermite from positions and velocities (what a PVT motion controller does);
* ``order=5``: quintic Hermite from positions, velocities and accelerations (what the ROS 2
  ``joint_trajectory_controller`` does with its spline interpolation).

The farthest sample is found by doubling the stride until the error passes the tolerance and
then bisecting between the last good and the first bad stride; every chosen interval is checked
on all its skipped samples, so the error bound holds whatever the shape of the error.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import InputError

__all__ = ["KnotSelection", "hermite", "select_knots"]

FloatArray = NDArray[np.float64]


def hermite(
    t0: ArrayLike,
    t1: ArrayLike,
    ends0: tuple[ArrayLike, ...],
    ends1: tuple[ArrayLike, ...],
    t: ArrayLike,
) -> FloatArray:
    """The cubic or quintic Hermite interpolant between two knots, at times ``t``.

    Parameters
    ----------
    t0, t1 : array_like, shape (m,) [s]
        The knots' times, ``t0 < t1``.
    ends0, ends1 : tuple of array_like, each shape (m, k)
        ``(p, v)`` (cubic) or ``(p, v, a)`` (quintic) at ``t0`` and at ``t1``.
    t : array_like, shape (m,) [s]
        Where to evaluate, each within its ``[t0, t1]``.

    Returns
    -------
    ndarray, shape (m, k)
    """
    t0, t1, t = (np.asarray(a, dtype=float) for a in (t0, t1, t))
    h = (t1 - t0)[:, None]
    s = ((t - t0) / (t1 - t0))[:, None]
    p0, v0, *a0 = (np.asarray(e, dtype=float) for e in ends0)
    p1, v1, *a1 = (np.asarray(e, dtype=float) for e in ends1)
    s2, s3 = s * s, s * s * s
    if not a0:
        return ((2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * h * v0
                + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * h * v1)  # fmt: skip
    s4, s5 = s3 * s, s3 * s2
    return ((1 - 10 * s3 + 15 * s4 - 6 * s5) * p0
            + (s - 6 * s3 + 8 * s4 - 3 * s5) * h * v0
            + 0.5 * (s2 - 3 * s3 + 3 * s4 - s5) * h * h * a0[0]
            + 0.5 * (s3 - 2 * s4 + s5) * h * h * a1[0]
            + (-4 * s3 + 7 * s4 - 3 * s5) * h * v1
            + (10 * s3 - 15 * s4 + 6 * s5) * p1)  # fmt: skip


@dataclass(frozen=True)
class KnotSelection:
    """Knots chosen from a trajectory's samples.

    Attributes
    ----------
    index : ndarray of int, shape (k,)
        The samples kept, increasing, first and last included.
    max_error : float
        Largest ``|interpolated - sampled|`` over every sample and coordinate (0 with every
        sample kept) [the coordinates' units].
    order : int
        3 (cubic) or 5 (quintic) Hermite interpolation.
    tolerance : float
        The bound asked for.
    """

    index: NDArray[np.int64]
    max_error: float
    order: int
    tolerance: float

    def __len__(self) -> int:
        return int(self.index.size)


class _Interval:
    """The error of interpolating samples ``i..j`` from the ends ``i`` and ``j``."""

    def __init__(self, t: FloatArray, rows: tuple[FloatArray, ...]) -> None:
        self.t, self.rows = t, rows

    def error(self, i: int, j: int) -> float:
        if j - i < 2:
            return 0.0
        inner = np.arange(i + 1, j)
        m = inner.size
        ends0 = tuple(np.broadcast_to(r[i], (m, r.shape[1])) for r in self.rows)
        ends1 = tuple(np.broadcast_to(r[j], (m, r.shape[1])) for r in self.rows)
        t0, t1 = np.full(m, self.t[i]), np.full(m, self.t[j])
        fit = hermite(t0, t1, ends0, ends1, self.t[inner])
        return float(np.max(np.abs(fit - self.rows[0][inner])))


def _farthest(span: _Interval, i: int, last: int, tolerance: float) -> tuple[int, float]:
    """The farthest ``j <= last`` whose interval from ``i`` keeps the error within tolerance."""
    good, good_err, stride = i + 1, 0.0, 2
    bad = None
    while good < last:
        j = min(i + stride, last)
        err = span.error(i, j)
        if err > tolerance:
            bad = j
            break
        good, good_err = j, err
        stride *= 2
    if bad is None:
        return good, good_err
    while bad - good > 1:
        mid = (good + bad) // 2
        err = span.error(i, mid)
        if err > tolerance:
            bad = mid
        else:
            good, good_err = mid, err
    return good, good_err


def select_knots(
    t: ArrayLike,
    p: ArrayLike,
    v: ArrayLike,
    a: ArrayLike | None = None,
    *,
    tolerance: float = 1e-5,
) -> KnotSelection:
    """The samples to keep so that Hermite interpolation between them reproduces every sample.

    Parameters
    ----------
    t : array_like, shape (n,) [s]
        Sample times, strictly increasing, ``n >= 2``.
    p, v : array_like, shape (n, k)
        Positions and velocities at the samples.
    a : array_like, shape (n, k), optional
        Accelerations: with them the interpolation is quintic, without cubic.
    tolerance : float, default 1e-5
        Largest allowed ``|interpolated - sampled|`` per coordinate [the positions' units];
        ``0`` keeps every sample.

    Returns
    -------
    KnotSelection

    Raises
    ------
    InputError
        A negative or non-finite tolerance, fewer than two samples, or shapes that differ.
    """
    tolerance = float(tolerance)
    if not (np.isfinite(tolerance) and tolerance >= 0.0):
        raise InputError(f"tolerance must be finite and >= 0, got {tolerance!r}")
    times = np.asarray(t, dtype=float)
    rows = tuple(np.asarray(x, dtype=float) for x in ((p, v) if a is None else (p, v, a)))
    n = times.shape[0]
    if times.ndim != 1 or n < 2 or any(r.ndim != 2 or r.shape[0] != n for r in rows):
        raise InputError("select_knots needs n >= 2 times and (n, k) positions and rates")
    order = 3 if a is None else 5
    if tolerance == 0.0:
        return KnotSelection(np.arange(n, dtype=np.int64), 0.0, order, tolerance)
    span = _Interval(times, rows)
    index, worst, i = [0], 0.0, 0
    while i < n - 1:
        i, err = _farthest(span, i, n - 1, tolerance)
        index.append(i)
        worst = max(worst, err)
    return KnotSelection(np.asarray(index, dtype=np.int64), worst, order, tolerance)
