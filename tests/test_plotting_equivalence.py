"""The pictures' cheaper drawing paths draw the same pixels as matplotlib's own ones.

Each shortcut (one time range per column without ``sharex``, bars as one collection, in-view
tick locators) is rendered beside the matplotlib construction it replaces, and the two
images must be equal pixel for pixel.
"""

from __future__ import annotations

import gc
import weakref

import numpy as np
import pytest

from pipescan.plotting.canvas import new_figure, paused_gc
from pipescan.plotting.series import in_view_ticks, time_axis
from pipescan.plotting.spacing import _bars
from pipescan.plotting.ticks import in_view_locator


def _pixels(fig) -> np.ndarray:
    fig.canvas.draw()
    return np.asarray(fig.canvas.buffer_rgba()).copy()


def _series(rows: int) -> tuple[np.ndarray, list[np.ndarray]]:
    t = np.linspace(0.0, 361.3, 700)
    return t, [np.sin(t / (7.0 + 5 * r)) * 10.0 ** (r - 1) for r in range(rows)]


@pytest.mark.parametrize(("rows", "single"), [(2, False), (4, False), (2, True)])
def test_time_axis_draws_what_sharex_draws(rows, single):
    t, ys = _series(rows)
    if single:  # one instant: autoscaling widens the empty range
        t, ys = t[:1], [y[:1] for y in ys]
    shared = new_figure(figsize=(6, 5))
    axes_a = shared.subplots(rows, 1, sharex=True)
    own = new_figure(figsize=(6, 5))
    axes_b = own.subplots(rows, 1)
    for axes in (axes_a, axes_b):
        for ax, y in zip(axes, ys, strict=True):
            ax.plot(t, y, lw=1.0)
            ax.grid(alpha=0.3)
            in_view_ticks(ax)
        axes[-1].set_xlabel("time t [s]")
    time_axis(axes_b, float(t[0]), float(t[-1]))
    np.testing.assert_array_equal(_pixels(own), _pixels(shared))
    for a, b in zip(axes_a, axes_b, strict=True):
        assert a.get_xlim() == b.get_xlim()
    # the upper plots make no tick objects for their time ticks
    assert all(len(ax.xaxis.get_majorticklocs()) == 0 for ax in axes_b[:-1])
    assert len(axes_b[-1].xaxis.get_majorticklocs()) >= 3


@pytest.mark.parametrize("heights", [[0.3, -1.2, 2.5, 0.01, -0.4], [1.0, 2.0, 0.5, 3.0]])
def test_bars_draw_what_axes_bar_draws(heights):
    h = np.asarray(heights, dtype=float)
    figs = []
    for one_artist in (False, True):
        fig = new_figure(figsize=(4, 3))
        ax = fig.subplots()
        if one_artist:
            _bars(ax, h, "error")
        else:
            ax.bar(np.arange(1, h.size + 1), h, color="#1f77b4", width=0.8, label="error")
        ax.legend()
        figs.append(fig)
    assert figs[0].axes[0].get_ylim() == figs[1].axes[0].get_ylim()  # 0 sticks when all > 0
    np.testing.assert_array_equal(_pixels(figs[1]), _pixels(figs[0]))


@pytest.mark.parametrize("nbins", ["auto", 6])
def test_in_view_locator_keeps_the_default_ticks_inside_the_view(nbins):
    from matplotlib.ticker import AutoLocator, MaxNLocator

    fig = new_figure(figsize=(5, 3))
    ax = fig.subplots()
    ax.set_xlim(-0.37, 7.3)
    reference = AutoLocator() if nbins == "auto" else MaxNLocator(nbins)
    ax.xaxis.set_major_locator(reference)
    full = np.asarray(ax.xaxis.get_majorticklocs())
    ax.xaxis.set_major_locator(in_view_locator(nbins))
    inside = np.asarray(ax.xaxis.get_majorticklocs())
    assert full.size > inside.size  # the default gives ticks beyond the view ...
    np.testing.assert_array_equal(inside, full[(full >= -0.37) & (full <= 7.3)])  # ... cut off


def test_paused_gc_restores_the_collector_and_collects_the_cycles():
    class Node:
        pass

    assert gc.isenabled()
    with paused_gc():
        assert not gc.isenabled()
        node = Node()
        node.self = node  # a reference cycle, freed only by the collector
        ref = weakref.ref(node)
        del node
        assert ref() is not None
    assert gc.isenabled()
    assert ref() is None  # collected on the way out
    gc.disable()
    try:
        with paused_gc():
            assert not gc.isenabled()
        assert not gc.isenabled()  # a collector the caller turned off stays off
    finally:
        gc.enable()
