"""Decimation of time series to pixel columns, against a per-column loop over the samples."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pipescan.errors import InputError
from pipescan.plotting.decimate import column_extrema, decimate_series


def _brute_force(t, y, columns, span=None):
    """Per column, by a loop over the samples: first sample, then the earlier and the later of
    the first minimum and the first maximum of each column with samples, then the last."""
    lo, hi = (t[0], t[-1]) if span is None else span
    out = [0]
    for c in range(columns):
        edge0 = lo + (hi - lo) * c / columns
        edge1 = lo + (hi - lo) * (c + 1) / columns
        members = [
            i
            for i in range(t.size)
            if (c == 0 or t[i] >= edge0) and (c == columns - 1 or t[i] < edge1)
        ]
        if not members:
            continue
        finite = [i for i in members if not math.isnan(y[i])]
        if not finite:
            out += [members[0], members[0]]
            continue
        i_min = min(finite, key=lambda i: (y[i], i))
        i_max = min(finite, key=lambda i: (-y[i], i))
        out += sorted([i_min, i_max])
    return np.array(out + [t.size - 1])


@pytest.mark.parametrize("seed", range(8))
def test_column_extrema_equals_a_loop_over_the_samples(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 400))
    t = np.sort(rng.uniform(0.0, 10.0, n))
    if seed % 2:  # a regular grid, as a trajectory's
        t = np.arange(n) * 0.004
    y = rng.standard_normal(n)
    if seed % 3 == 0:
        y = np.round(y, 1)  # ties: the first of equal extremes is kept
        y[rng.integers(0, n, n // 10)] = np.nan
    columns = int(rng.integers(1, 60))
    expected = _brute_force(t, y, columns)
    np.testing.assert_array_equal(column_extrema(t, y, columns), expected)


def test_column_extrema_with_a_span_and_uneven_columns():
    rng = np.random.default_rng(11)
    # most samples in a burst, then a few far apart: some columns empty, one very full
    t = np.concatenate([np.sort(rng.uniform(0.0, 0.1, 300)), np.sort(rng.uniform(0.1, 10, 8))])
    y = rng.standard_normal(t.size)
    for span in (None, (-1.0, 12.0)):
        expected = _brute_force(t, y, 40, span)
        np.testing.assert_array_equal(column_extrema(t, y, 40, span=span), expected)


def test_batch_equals_a_loop_over_the_series():
    rng = np.random.default_rng(3)
    t = np.arange(5000) * 1e-3
    y = rng.standard_normal((2, 3, t.size))
    idx = column_extrema(t, y, 37)
    assert idx.shape == (2, 3, 2 * 37 + 2)
    for a in range(2):
        for b in range(3):
            np.testing.assert_array_equal(idx[a, b], _brute_force(t, y[a, b], 37))
    tt, yy = decimate_series(t, y, 37)
    assert tt.shape == yy.shape == idx.shape
    np.testing.assert_array_equal(yy, np.take_along_axis(y, idx, axis=-1))
    np.testing.assert_array_equal(tt, t[idx])


def test_extremes_and_crossings_survive():
    rng = np.random.default_rng(5)
    n = 1_000_000
    t = np.arange(n) * 5e-4
    y = np.cumsum(rng.standard_normal(n)) * 1e-3
    spikes = rng.choice(n, 20, replace=False)
    y[spikes] += rng.choice([-50.0, 50.0], 20)  # single-sample peaks
    columns = 800
    tt, yy = decimate_series(t, y, columns)
    assert yy.size <= 2 * columns + 2
    assert yy.max() == y.max() and yy.min() == y.min()
    np.testing.assert_array_equal(np.intersect1d(tt, t[spikes]), np.sort(t[spikes]))
    assert np.all(np.diff(tt) >= 0)  # time order
    assert tt[0] == t[0] and tt[-1] == t[-1] and yy[0] == y[0] and yy[-1] == y[-1]
    # each pixel column spans the same values as the full series
    width = t[-1] / columns
    col_full = np.minimum((t / width).astype(int), columns - 1)
    col_kept = np.minimum((tt / width).astype(int), columns - 1)
    for c in rng.choice(columns, 50, replace=False):
        full = y[col_full == c]
        kept = yy[col_kept == c]
        assert kept.min() == full.min() and kept.max() == full.max()
    # a limit crossed in the full series is crossed in the decimated one
    limit = np.quantile(y, 0.999)
    assert (yy > limit).any()


def test_gaps_stay_gaps():
    t = np.arange(10_000) * 0.01
    y = np.sin(t)
    y[3000:6000] = np.nan  # a stretch with no value (tilt during a joint-space move)
    tt, yy = decimate_series(t, y, 100)
    assert np.isnan(yy).any()
    inside = (tt > t[3100]) & (tt < t[5900])
    assert inside.any() and np.isnan(yy[inside]).all()
    assert np.nanmax(yy) == np.nanmax(y) and np.nanmin(yy) == np.nanmin(y)


def test_short_series_are_returned_whole():
    t = np.arange(10.0)
    y = np.stack([t, -t])
    tt, yy = decimate_series(t, y, 4)  # 10 samples <= 2 * 4 + 2
    np.testing.assert_array_equal(yy, y)
    np.testing.assert_array_equal(tt, np.stack([t, t]))
    tt, yy = decimate_series(t, y, 3)
    assert yy.shape == (2, 8)
    tt, yy = decimate_series(np.zeros(1), np.ones(1), 1)  # one sample
    assert tt.tolist() == [0.0] and yy.tolist() == [1.0]


@pytest.mark.parametrize(
    ("t", "y", "columns", "match"),
    [
        (np.zeros((2, 2)), np.zeros(4), 3, r"t: expected a non-empty 1-D array"),
        (np.array([]), np.array([]), 3, r"t: expected a non-empty 1-D array"),
        (np.arange(4.0), np.zeros(5), 3, r"y: expected 4 samples on axis -1, got shape \(5,\)"),
        (np.arange(4.0), np.float64(1.0), 3, r"y: expected 4 samples on axis -1, got shape \(\)"),
        (np.array([0.0, 2.0, 1.0]), np.zeros(3), 3, r"t: sample times must be finite and non"),
        (np.array([0.0, np.nan]), np.zeros(2), 3, r"t: sample times must be finite"),
        (np.arange(4.0), np.zeros(4), 0, r"columns: 0 must be an integer >= 1"),
        (np.arange(4.0), np.zeros(4), 2.5, r"columns: 2.5 must be an integer"),
        (np.arange(4.0), np.zeros(4), True, r"columns: True must be an integer"),
    ],
)
def test_bad_input(t, y, columns, match):
    with pytest.raises(InputError, match=match):
        column_extrema(t, y, columns)
    with pytest.raises(InputError, match=match):
        decimate_series(t, y, columns)


def test_time_on_the_first_axis_equals_time_on_the_last():
    rng = np.random.default_rng(9)
    t = np.arange(20_000) * 5e-4
    q = rng.standard_normal((t.size, 4))  # a trajectory's (n, 4) layout
    q[100:300, 1] = np.nan
    idx0 = column_extrema(t, q, 150, axis=0)
    idx1 = column_extrema(t, q.T, 150)
    assert idx0.shape == (2 * 150 + 2, 4)
    np.testing.assert_array_equal(idx0, idx1.T)
    for j in range(4):
        np.testing.assert_array_equal(idx0[:, j], _brute_force(t, q[:, j], 150))
    tt, yy = decimate_series(t, q, 150, axis=0)
    np.testing.assert_array_equal(yy, np.take_along_axis(q, idx0, axis=0))
    np.testing.assert_array_equal(tt, t[idx0])
    tt, yy = decimate_series(t[:10], q[:10], 150, axis=0)  # short: whole
    np.testing.assert_array_equal(yy, q[:10])
    assert tt.shape == (10, 4) and np.all(tt == t[:10, None])
    with pytest.raises(InputError, match=r"y: expected 10 samples on axis 2, got shape \(10, 4\)"):
        decimate_series(t[:10], q[:10], 3, axis=2)
