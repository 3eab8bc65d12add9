"""Numbers for the page's scripts: arrays as short JSON lists, safe inside a ``<script>``.

Coordinates are written to 0.01 mm and other values to 6 significant digits: the drawings
cannot show more, and the page of a long plan stays a few megabytes. NaN (a break in a line)
becomes ``null``, which the plots draw as a gap.
"""

from __future__ import annotations

import json
import math

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["coords", "script_json", "values"]


def _clean(x: object) -> object:
    """``x`` with every non-finite float as None (JSON ``null``), recursively."""
    if isinstance(x, float):
        return x if math.isfinite(x) else None
    if isinstance(x, list):
        return [_clean(v) for v in x]
    return x


def coords(a: ArrayLike) -> object:
    """Lengths [m] rounded to 1e-5 m, as nested lists (NaN as None)."""
    arr = np.round(np.asarray(a, dtype=float), 5)
    return _clean(arr.tolist())


def values(a: ArrayLike, digits: int = 6) -> object:
    """Values rounded to ``digits`` significant digits, as nested lists (NaN as None)."""
    arr = np.asarray(a, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        mag = np.where(np.isfinite(arr) & (arr != 0), np.floor(np.log10(np.abs(arr))), 0.0)
    scale = 10.0 ** (digits - 1 - mag)
    out = np.where(np.isfinite(arr), np.round(arr * scale) / scale, np.nan)
    return _clean(out.tolist())


def script_json(obj: object) -> str:
    """``obj`` as JSON that can stand inside an HTML ``<script>`` element (no ``</``)."""
    text = json.dumps(obj, separators=(",", ":"), allow_nan=False)
    return text.replace("</", "<\\/").replace("<!--", "<\\!--")
