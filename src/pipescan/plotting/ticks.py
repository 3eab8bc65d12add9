"""Tick locators that make no tick objects an axis would not draw.

An axis makes a tick object (two tick lines, a grid line and two labels, each an artist) for
every location its locator gives, and then draws only those inside the view. matplotlib's
locators give one or two locations beyond each end of the view; the locator here gives the
same locations without those, so the pictures are the same with fewer artists to make.
matplotlib is imported inside the function, so importing this module costs nothing.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from typing import TYPE_CHECKING, Literal

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.ticker import Locator, MaxNLocator

__all__ = ["in_view_locator"]

#: The steps of matplotlib's default locator (``AutoLocator``).
_AUTO_STEPS = (1.0, 2.0, 2.5, 5.0, 10.0)


@functools.cache
def _in_view_class() -> type[MaxNLocator]:
    from matplotlib.ticker import MaxNLocator

    class InViewLocator(MaxNLocator):
        """``MaxNLocator`` without the locations beyond the axis' view interval."""

        def __call__(self) -> Sequence[float]:
            locs = np.asarray(super().__call__(), dtype=float)
            if self.axis is None:
                return locs.tolist()
            lo, hi = sorted(self.axis.get_view_interval())
            tol = 1e-9 * max(hi - lo, 1e-300)
            return locs[(locs >= lo - tol) & (locs <= hi + tol)].tolist()

    return InViewLocator


def in_view_locator(nbins: int | Literal["auto"] = "auto") -> Locator:
    """A locator giving matplotlib's tick locations inside the view only.

    With ``nbins="auto"`` the locations of the default locator (``AutoLocator``), else those
    of ``MaxNLocator(nbins)``, of which only the ones within the view interval.
    """
    if nbins == "auto":
        return _in_view_class()(nbins="auto", steps=list(_AUTO_STEPS))
    return _in_view_class()(nbins)
