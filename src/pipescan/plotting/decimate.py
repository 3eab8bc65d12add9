"""Decimation of time series to the pixel columns they fill (pure NumPy, no matplotlib).

A line plot of a million samples on an axes 500 pixels wide draws, in each pixel column, a
vertical stroke from the smallest to the largest value of the samples in that column. Keeping
only those two samples per column, in their time order, draws the same strokes: every peak,
every dip and every crossing of a limit line stays where it was, to within a pixel, and the
drawing costs what a plot of about 1,000 points costs.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import InputError

__all__ = ["column_extrema", "decimate_series"]


def _columns_of(
    t: NDArray[np.float64], columns: int, span: tuple[float, float]
) -> NDArray[np.intp]:
    """Column index of each sample time: ``floor((t - lo) / (hi - lo) * columns)``, clipped."""
    lo, hi = span
    width = hi - lo
    if not width > 0:
        return np.zeros(t.shape, dtype=np.intp)
    col = np.floor((t - lo) * (columns / width))
    return np.clip(col, 0, columns - 1).astype(np.intp)


def column_extrema(
    t: ArrayLike,
    y: ArrayLike,
    columns: int,
    *,
    span: tuple[float, float] | None = None,
    axis: int = -1,
) -> NDArray[np.intp]:
    """Indices of the samples that draw ``y`` against ``t`` on ``columns`` pixel columns.

    The time range ``span`` is cut into ``columns`` columns of equal width; in each column that
    holds samples the indices of its smallest and its largest value are kept, in time order,
    and the first and the last sample of the series are kept too. NaN samples are ignored by
    the minimum and the maximum; a column of NaN samples only keeps its first one, so a gap in
    the series stays a gap in the line.

    Parameters
    ----------
    t : array_like, shape (n,) [any unit]
        Sample times, non-decreasing.
    y : array_like, shape (..., n) (time on ``axis``)
        One or more series sampled at ``t`` (a batch over the other axes).
    columns : int
        Number of pixel columns, >= 1.
    span : (float, float), optional
        The time range the columns cover; default ``(t[0], t[-1])``. Samples outside it fall
        into the first or last column.
    axis : int, optional
        The time axis of ``y`` (default the last). ``axis=0`` takes a trajectory's
        ``(n, 4)`` arrays as they are, and is the faster for them.

    Returns
    -------
    ndarray of int, shape of ``y`` with ``2 k + 2`` in place of ``n``
        Increasing indices along ``axis`` of ``y``, ``k <= columns`` the number of columns
        that hold samples (the same for every series of the batch): the first sample, then
        per column the earlier and the later of its minimum and maximum, then the last sample.
        An index may repeat (a column of one sample).

    Raises
    ------
    InputError
        If ``t`` is not a non-empty 1-D array of non-decreasing finite times, ``y`` does not
        have ``n`` samples on ``axis``, or ``columns`` is not an integer >= 1.
    """
    tt, yy, ax = _checked(t, y, columns, axis)
    return _extrema(tt, yy, int(columns), span, ax)


def _extrema(
    tt: NDArray[np.float64],
    yy: NDArray[np.float64],
    columns: int,
    span: tuple[float, float] | None,
    axis: int,
) -> NDArray[np.intp]:
    n = tt.size
    col = _columns_of(tt, columns, span if span is not None else (float(tt[0]), float(tt[-1])))
    starts = np.concatenate([[0], np.flatnonzero(np.diff(col)) + 1]).astype(np.intp)
    counts = np.diff(np.append(starts, n))
    if starts.size * int(counts.max()) <= 2 * n:
        i_min, i_max = _padded_extrema(yy, starts, counts, axis)
    else:  # very uneven columns (gaps in time): a pass per reduction instead of a padded grid
        last = np.moveaxis(yy, axis, -1)
        i_min, i_max = (np.moveaxis(i, -1, axis) for i in _reduced_extrema(last, starts, counts))
    pairs = np.stack([np.minimum(i_min, i_max), np.maximum(i_min, i_max)], axis=axis + 1)
    shape = list(i_min.shape)
    shape[axis] = 2 * starts.size
    inner = pairs.reshape(shape)
    end_shape = list(shape)
    end_shape[axis] = 1
    first = np.zeros(end_shape, dtype=np.intp)
    return np.concatenate([first, inner, first + (n - 1)], axis=axis)


def _padded_extrema(
    yy: NDArray[np.float64], starts: NDArray[np.intp], counts: NDArray[np.intp], axis: int
) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Per column the indices of the minimum and maximum (``k`` in place of ``n`` on
    ``axis``), from a grid (columns, longest column) of the samples; a shorter column repeats
    its last sample, which changes neither its extremes nor where they first occur."""
    offset = np.minimum(np.arange(int(counts.max())), (counts - 1)[:, None])
    grid = np.take(yy, starts[:, None] + offset, axis=axis)  # (k, width) in place of n
    if np.isnan(grid).any():
        nan = np.isnan(grid)
        low = np.argmin(np.where(nan, np.inf, grid), axis=axis + 1)
        high = np.argmax(np.where(nan, -np.inf, grid), axis=axis + 1)
    else:
        low, high = np.argmin(grid, axis=axis + 1), np.argmax(grid, axis=axis + 1)
    # a column of NaN samples gives offset 0 (its first sample) in both
    first = starts.reshape((-1,) + (1,) * (yy.ndim - axis - 1))
    return first + low, first + high


def _reduced_extrema(
    yy: NDArray[np.float64], starts: NDArray[np.intp], counts: NDArray[np.intp]
) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Per column the indices of the minimum and maximum, shape (..., k) each, by reductions
    over the columns' runs of samples (time on the last axis)."""
    nan = np.isnan(yy)
    low = np.where(nan, np.inf, yy)
    high = np.where(nan, -np.inf, yy)
    i_min = _first_index_of(low, np.minimum.reduceat(low, starts, axis=-1), starts, counts)
    i_max = _first_index_of(high, np.maximum.reduceat(high, starts, axis=-1), starts, counts)
    return i_min, i_max


def _first_index_of(
    values: NDArray[np.float64],
    extreme: NDArray[np.float64],
    starts: NDArray[np.intp],
    counts: NDArray[np.intp],
) -> NDArray[np.intp]:
    """Per column, the first index whose value equals the column's ``extreme``, shape (..., k)."""
    n = values.shape[-1]
    hit = values == np.repeat(extreme, counts, axis=-1)
    index = np.where(hit, np.arange(n), n)
    return np.minimum.reduceat(index, starts, axis=-1).astype(np.intp)


def _checked(
    t: ArrayLike, y: ArrayLike, columns: int, axis: int
) -> tuple[NDArray[np.float64], NDArray[np.float64], int]:
    tt = np.asarray(t, dtype=float)
    yy = np.asarray(y, dtype=float)
    if tt.ndim != 1 or tt.size == 0:
        raise InputError(f"t: expected a non-empty 1-D array of sample times, got shape {tt.shape}")
    if yy.ndim == 0 or not -yy.ndim <= axis < yy.ndim:
        raise InputError(f"y: expected {tt.size} samples on axis {axis}, got shape {yy.shape}")
    ax = axis % yy.ndim
    if yy.shape[ax] != tt.size:
        raise InputError(f"y: expected {tt.size} samples on axis {axis}, got shape {yy.shape}")
    if not np.all(np.isfinite(tt)) or np.any(np.diff(tt) < 0):
        raise InputError("t: sample times must be finite and non-decreasing")
    if isinstance(columns, bool) or not isinstance(columns, (int, np.integer)) or columns < 1:
        raise InputError(f"columns: {columns!r} must be an integer >= 1")
    return tt, yy, ax


def decimate_series(
    t: ArrayLike,
    y: ArrayLike,
    columns: int,
    *,
    span: tuple[float, float] | None = None,
    axis: int = -1,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The samples of ``y(t)`` a line plot on ``columns`` pixel columns needs.

    A series of at most ``2 columns + 2`` samples is returned whole; a longer one is reduced to
    the samples :func:`column_extrema` picks (per column its minimum and maximum in time order,
    and both ends), so that a line through them fills the same pixels as the full series.

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times, non-decreasing.
    y : array_like, shape (..., n) (time on ``axis``)
        One or more series sampled at ``t``.
    columns : int
        Number of pixel columns the series spans, >= 1.
    span : (float, float), optional
        The time range of the columns; default ``(t[0], t[-1])``.
    axis : int, optional
        The time axis of ``y`` (default the last).

    Returns
    -------
    t_out, y_out : ndarray, shape of ``y`` with ``m`` in place of ``n``
        Times and values of the kept samples, ``m <= 2 columns + 2`` (or ``m = n``).

    Raises
    ------
    InputError
        As :func:`column_extrema`.
    """
    tt, yy, ax = _checked(t, y, columns, axis)
    if tt.size <= 2 * int(columns) + 2:
        shape = [1] * yy.ndim
        shape[ax] = tt.size
        return np.broadcast_to(tt.reshape(shape), yy.shape).copy(), yy.copy()
    idx = _extrema(tt, yy, int(columns), span, ax)
    return tt[idx], np.take_along_axis(yy, idx, axis=ax)
