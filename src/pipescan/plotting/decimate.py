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
    t: ArrayLike, y: ArrayLike, columns: int, *, span: tuple[float, float] | None = None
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
    y : array_like, shape (..., n)
        One or more series sampled at ``t`` (a batch over the leading axes).
    columns : int
        Number of pixel columns, >= 1.
    span : (float, float), optional
        The time range the columns cover; default ``(t[0], t[-1])``. Samples outside it fall
        into the first or last column.

    Returns
    -------
    ndarray of int, shape (..., 2 k + 2)
        Increasing indices into the last axis of ``y``, ``k <= columns`` the number of
        columns that hold samples (the same for every series of the batch): the first sample,
        then per column the earlier and the later of its minimum and maximum, then the last
        sample. An index may repeat (a column of one sample).

    Raises
    ------
    InputError
        If ``t`` is not a non-empty 1-D array of non-decreasing finite times, ``y`` does not
        end in ``n`` samples, or ``columns`` is not an integer >= 1.
    """
    tt, yy = _checked(t, y, columns)
    return _extrema(tt, yy, int(columns), span)


def _extrema(
    tt: NDArray[np.float64],
    yy: NDArray[np.float64],
    columns: int,
    span: tuple[float, float] | None,
) -> NDArray[np.intp]:
    n = tt.size
    col = _columns_of(tt, columns, span if span is not None else (float(tt[0]), float(tt[-1])))
    starts = np.concatenate([[0], np.flatnonzero(np.diff(col)) + 1])
    counts = np.diff(np.append(starts, n))
    if starts.size * int(counts.max()) <= 2 * n:
        i_min, i_max = _padded_extrema(yy, starts, counts)
    else:  # very uneven columns (gaps in time): a pass per reduction instead of a padded grid
        i_min, i_max = _reduced_extrema(yy, starts, counts)
    pairs = np.stack([np.minimum(i_min, i_max), np.maximum(i_min, i_max)], axis=-1)
    inner = pairs.reshape(*pairs.shape[:-2], -1)
    first = np.zeros((*inner.shape[:-1], 1), dtype=np.intp)
    return np.concatenate([first, inner, first + (n - 1)], axis=-1)


def _padded_extrema(
    yy: NDArray[np.float64], starts: NDArray[np.intp], counts: NDArray[np.intp]
) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Per column the indices of the minimum and maximum, shape (..., k) each, from a grid
    (columns, longest column) of the samples; a shorter column repeats its last sample, which
    changes neither its extremes nor where they first occur."""
    offset = np.minimum(np.arange(int(counts.max())), (counts - 1)[:, None])
    grid = yy[..., starts[:, None] + offset]  # (..., k, width)
    if np.isnan(grid).any():
        nan = np.isnan(grid)
        low = np.argmin(np.where(nan, np.inf, grid), axis=-1)
        high = np.argmax(np.where(nan, -np.inf, grid), axis=-1)
    else:
        low, high = np.argmin(grid, axis=-1), np.argmax(grid, axis=-1)
    # a column of NaN samples gives offset 0 (its first sample) in both
    return starts + low, starts + high


def _reduced_extrema(
    yy: NDArray[np.float64], starts: NDArray[np.intp], counts: NDArray[np.intp]
) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Per column the indices of the minimum and maximum, shape (..., k) each, by reductions
    over the columns' runs of samples."""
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
    t: ArrayLike, y: ArrayLike, columns: int
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    tt = np.asarray(t, dtype=float)
    yy = np.asarray(y, dtype=float)
    if tt.ndim != 1 or tt.size == 0:
        raise InputError(f"t: expected a non-empty 1-D array of sample times, got shape {tt.shape}")
    if yy.ndim == 0 or yy.shape[-1] != tt.size:
        raise InputError(f"y: expected shape (..., {tt.size}) to match t, got shape {yy.shape}")
    if not np.all(np.isfinite(tt)) or np.any(np.diff(tt) < 0):
        raise InputError("t: sample times must be finite and non-decreasing")
    if isinstance(columns, bool) or not isinstance(columns, (int, np.integer)) or columns < 1:
        raise InputError(f"columns: {columns!r} must be an integer >= 1")
    return tt, yy


def decimate_series(
    t: ArrayLike, y: ArrayLike, columns: int, *, span: tuple[float, float] | None = None
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The samples of ``y(t)`` a line plot on ``columns`` pixel columns needs.

    A series of at most ``2 columns + 2`` samples is returned whole; a longer one is reduced to
    the samples :func:`column_extrema` picks (per column its minimum and maximum in time order,
    and both ends), so that a line through them fills the same pixels as the full series.

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times, non-decreasing.
    y : array_like, shape (..., n)
        One or more series sampled at ``t``.
    columns : int
        Number of pixel columns the series spans, >= 1.
    span : (float, float), optional
        The time range of the columns; default ``(t[0], t[-1])``.

    Returns
    -------
    t_out, y_out : ndarray, shape (..., m)
        Times and values of the kept samples, ``m <= 2 columns + 2`` (or ``m = n``).

    Raises
    ------
    InputError
        As :func:`column_extrema`.
    """
    tt, yy = _checked(t, y, columns)
    if tt.size <= 2 * int(columns) + 2:
        return np.broadcast_to(tt, yy.shape).copy(), yy.copy()
    idx = _extrema(tt, yy, int(columns), span)
    return tt[idx], np.take_along_axis(yy, idx, axis=-1)
