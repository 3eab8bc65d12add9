"""Arc length between parameters of a curve: adaptive Gauss-Legendre quadrature, vectorized.

:func:`arc_length` integrates ``|Phi'(u)|`` (paper eq. 20) between many pairs of parameters at
once; long batches use the curve's own cumulative table (:attr:`Curve.arc_table
<pipescan.geometry.curves.Curve.arc_table>`). :func:`curve_length` is the length of the whole
curve, :func:`is_closed` whether a curve wraps.

References
----------
Paper section 3.1, eq. 20; ``docs/arc-length.md``.
"""

from __future__ import annotations

import numpy as np
from numpy.polynomial.legendre import leggauss
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import InputError
from pipescan.geometry.arclength.checks import check_positive
from pipescan.geometry.curves.arctable import build_table
from pipescan.geometry.curves.base import Curve

__all__ = ["arc_length", "curve_length", "is_closed"]

_X_AL, _W_AL = leggauss(12)
_AL_TABLE_BATCH = 16  # batches at least this long (and rtol >= 1e-12) use the table
_AL_MAX_PANELS = 1024  # per interval before the locally adaptive fallback


def is_closed(curve: Curve) -> bool:
    """True if ``curve`` has a period and its interval is exactly one period long
    (:attr:`Curve.closed <pipescan.geometry.curves.Curve.closed>`)."""
    return curve.closed


def _gl_ragged(
    curve: Curve, a: NDArray[np.float64], b: NDArray[np.float64], m: NDArray[np.int64]
) -> NDArray[np.float64]:
    """Composite 12-point Gauss-Legendre over ``m[i]`` equal panels of ``[a[i], b[i]]``."""
    n = a.size
    idx = np.repeat(np.arange(n), m)
    first = np.repeat(np.cumsum(m) - m, m)
    k = np.arange(idx.size) - first
    h = ((b - a) / m)[idx]
    lo = a[idx] + k * h
    nodes = lo[:, None] + (0.5 * h)[:, None] * (_X_AL + 1.0)
    vals = (0.5 * h) * (curve.speed(nodes) @ _W_AL)
    return np.asarray(np.bincount(idx, weights=vals, minlength=n), dtype=float)


def arc_length(
    curve: Curve, u0: ArrayLike, u1: ArrayLike, *, rtol: float = 1e-10
) -> NDArray[np.float64]:
    """Arc length of ``curve`` from ``u0`` to ``u1``: ``integral |Phi'(u)| du`` (eq. 20).

    Adaptive composite Gauss-Legendre quadrature (12 points per panel, panels halved until two
    successive results agree to ``rtol``; the finer one is returned, so the actual error is
    usually far below ``rtol``). Intervals that do not settle (a near-singular integrand, as
    next to the side of the run pipe) fall back to locally adaptive bisection of the panels.
    Batches of at least 16 intervals with ``rtol >= 1e-12`` use the curve's own cumulative
    table instead (the same locally adaptive quadrature, about 1e-14 relative, at the cost of
    one short quadrature per interval end).

    Parameters
    ----------
    curve : Curve
    u0, u1 : array_like, broadcastable
        Parameters: for open curves inside ``curve.interval`` (a circle arc shorter than a
        turn is open, although it has a period); any values on a closed curve. ``u1 < u0``
        gives a negative length.
    rtol : float, optional
        Relative accuracy, ``0 < rtol <= 1e-3``. Default 1e-10.

    Returns
    -------
    ndarray, shape ``broadcast(u0, u1).shape`` [m]

    Raises
    ------
    InputError
        Non-finite parameters, parameters outside an open curve's interval, bad ``rtol``.

    References
    ----------
    Paper eq. 20.
    """
    rtol = check_positive("rtol", rtol)
    if rtol > 1e-3:
        raise InputError(f"rtol must be <= 1e-3, got {rtol!r}")
    try:
        a0, b0 = np.broadcast_arrays(np.asarray(u0, dtype=float), np.asarray(u1, dtype=float))
    except (TypeError, ValueError) as exc:
        raise InputError(f"u0 and u1 must be broadcastable arrays of numbers: {exc}") from None
    for name, arr in (("u0", a0), ("u1", b0)):
        if not np.all(np.isfinite(arr)):
            raise InputError(f"{name} must be finite, got {arr!r}")
    ia, ib = curve.interval
    closed = curve.closed
    if not closed:
        tol = 1e-12 * max(1.0, abs(ia), abs(ib))
        for name, arr in (("u0", a0), ("u1", b0)):
            out = (arr < ia - tol) | (arr > ib + tol)
            if np.any(out):
                v = float(arr[out].flat[0])
                raise InputError(
                    f"{name}={v!r} lies outside the curve's parameter interval [{ia!r}, {ib!r}]"
                )
        a0, b0 = np.clip(a0, ia, ib), np.clip(b0, ia, ib)
    shape = a0.shape
    lo = np.minimum(a0, b0).ravel()
    hi = np.maximum(a0, b0).ravel()
    sign = np.where(b0 >= a0, 1.0, -1.0).ravel()
    scale = float(curve.period) if curve.period is not None else (ib - ia)
    if (
        lo.size >= _AL_TABLE_BATCH
        and rtol >= 1e-12
        and (closed or (lo.min() >= ia and hi.max() <= ib))
    ):
        return (sign * _table_lengths(curve, lo, hi, closed)).reshape(shape)
    return (sign * _adaptive_lengths(curve, lo, hi, scale, rtol)).reshape(shape)


def _adaptive_lengths(
    curve: Curve, lo: NDArray[np.float64], hi: NDArray[np.float64], scale: float, rtol: float
) -> NDArray[np.float64]:
    """Lengths of the intervals ``lo <= hi``: panels halved until two results agree to ``rtol``
    (at most 1024 per interval, then the locally adaptive fallback)."""
    m = np.maximum(1, np.ceil((hi - lo) / (scale / 16.0))).astype(np.int64)
    out = np.zeros(lo.size)
    active = np.flatnonzero(hi > lo)
    if not active.size:
        return out
    prev = _gl_ragged(curve, lo[active], hi[active], m[active])
    while active.size:
        m[active] *= 2
        cur = _gl_ragged(curve, lo[active], hi[active], m[active])
        done = np.abs(cur - prev) <= rtol * np.abs(cur) + 1e-300
        out[active[done]] = cur[done]
        giveup = ~done & (m[active] >= _AL_MAX_PANELS)
        for i in active[giveup]:
            out[i] = _adaptive_fallback(curve, float(lo[i]), float(hi[i]))
        keep = ~(done | giveup)
        active, prev = active[keep], cur[keep]
    return out


def _table_lengths(
    curve: Curve, lo: NDArray[np.float64], hi: NDArray[np.float64], closed: bool
) -> NDArray[np.float64]:
    """Lengths of many intervals ``lo <= hi`` from the curve's cumulative table.

    An interval inside one panel is integrated directly; otherwise it is the sum of three
    non-negative parts (head of the first panel, whole panels between, tail of the last), so
    short intervals keep their relative accuracy.
    """
    table = curve.arc_table
    e, cum = table.edges, table.cum
    panels = e.size - 1
    if closed:
        width = e[-1] - e[0]
        k0, k1 = np.floor((lo - e[0]) / width), np.floor((hi - e[0]) / width)
        w0, w1 = lo - k0 * width, hi - k1 * width
    else:
        k0 = k1 = np.zeros_like(lo)
        w0, w1 = lo, hi
    j0 = np.clip(np.searchsorted(e, w0, side="right") - 1, 0, panels - 1)
    j1 = np.clip(np.searchsorted(e, w1, side="right") - 1, 0, panels - 1)
    g0 = k0.astype(np.int64) * panels + j0
    g1 = k1.astype(np.int64) * panels + j1
    same = g0 >= g1
    out = np.empty(lo.size)
    if np.any(same):
        out[same] = table.panel_integral(curve, lo[same], hi[same])
    other = ~same
    if np.any(other):
        a0, a1, jj0, jj1 = w0[other], w1[other], j0[other], j1[other]
        head = table.panel_integral(curve, a0, e[jj0 + 1])
        tail = table.panel_integral(curve, e[jj1], a1)
        gn, gl = g0[other] + 1, g1[other]
        # cumulative length at the start of global panel g: (g // panels) turns + cum[g % panels]
        mid = (gl // panels - gn // panels) * table.length + (cum[gl % panels] - cum[gn % panels])
        out[other] = head + mid + tail
    return out


def _adaptive_fallback(curve: Curve, a: float, b: float) -> float:
    """Locally adaptive (bisection) Gauss-Legendre: for integrands with near-singular ends."""
    return build_table(curve, a, b).length


def curve_length(curve: Curve, *, rtol: float = 1e-10) -> float:
    """Arc length over the whole ``curve.interval`` [m].

    For ``1e-13 <= rtol <= 1e-3`` this is :attr:`Curve.length <pipescan.geometry.curves.Curve.
    length>`: closed-form where the curve has one, else the total of the curve's own cumulative
    table (about 1e-14 relative), which the exact inversion of the same curve then reuses.
    """
    a, b = curve.interval
    rtol = check_positive("rtol", rtol)
    if 1e-13 <= rtol <= 1e-3:
        return curve.length
    return float(arc_length(curve, a, b, rtol=rtol))
