"""Arc length along a curve, and the parameter at a given arc length, by three methods.

A weld centreline such as the branch weld (paper eq. 19) is not parametrized by arc length, and
its arc length has no closed form. This module computes

* :func:`arc_length` -- the arc length between two parameters (adaptive Gauss-Legendre
  quadrature of ``|Phi'(u)|``, relative accuracy ``rtol``, vectorized over many intervals);
* :func:`parameter_at_arc_length` -- the parameter ``u`` reached after travelling ``s`` forward
  from ``u_start``, by one of three :class:`ArcLengthMethod` values:

  - ``EQUIDISTANT``: the paper's simplified algorithm, ``Delta u = s / curve.nominal_speed``;
  - ``TAYLOR``: the paper's algorithm (eq. 25), ``n = floor(s / N)`` second-order Taylor steps of
    arc length ``N`` plus one last step of the remainder ``s - n N`` with the same formula;
  - ``EXACT``: the root of ``s(u) - s`` by safeguarded Newton iteration, with ``s(u)`` from a
    cumulative table of composite Gauss-Legendre quadrature on adaptively refined panels
    (about 1e-14 relative), error far below 1e-10 m;
* :func:`spacing_parameters` -- feet spaced ``d`` apart along a curve (paper section 3.1),
  with a :class:`SpacingMode` for the closing gap of a closed curve, returned as a frozen
  :class:`Spacing` with the true gaps and the errors ``e_abs``, ``e_rel``.

A curve is *closed* when it has a ``period`` and its interval is exactly one period long; closed
curves wrap (any start parameter, any number of turns). Other curves are *open*: the start must
lie in the interval and a target must not pass the interval's end.

References
----------
Paper section 3.1, eqs. 20 (arc length), 24-26 (Taylor algorithm); ``spec/WELDS.md``,
"Arc-length parametrization".
"""

from __future__ import annotations

import enum
import math
import weakref
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np
from numpy.polynomial.legendre import leggauss
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import InputError
from pipescan.geometry.curves import Curve, Reversed

__all__ = [
    "ArcLengthMethod",
    "SpacingMode",
    "Spacing",
    "arc_length",
    "parameter_at_arc_length",
    "spacing_parameters",
    "curve_length",
    "is_closed",
]

# Gauss-Legendre rules on [-1, 1]: 6 points for the inversion table, 12 for arc_length.
_X_TAB, _W_TAB = leggauss(6)
_X_AL, _W_AL = leggauss(12)

_TABLE_RTOL = 1e-14  # per-panel target of the inversion table, relative to the curve length
_TABLE_MAX_PANELS = 400_000
_TABLE_MIN_PANELS = 128  # before refinement; finer panels give better Newton starting points
_AL_TABLE_BATCH = 16  # batches at least this long (and rtol >= 1e-12) use the table
_AL_MAX_PANELS = 1024  # per interval in arc_length before the locally adaptive fallback
_MAX_TAYLOR_STEPS = 2_000_000
_END_SLACK = 1e-9  # relative overshoot of an open curve's end that is clipped, not refused
_MAX_FEET = 1_000_000


class ArcLengthMethod(enum.Enum):
    """How :func:`parameter_at_arc_length` finds the parameter at a given arc length.

    ``EQUIDISTANT`` the paper's simplified algorithm (the curve is taken as a circle of radius
    ``nominal_speed``); ``TAYLOR`` the paper's eq. 25 with a resolution ``N`` (plus the remainder
    step); ``EXACT`` Newton on the accurately integrated arc length (the default).
    """

    EQUIDISTANT = "equidistant"
    TAYLOR = "taylor"
    EXACT = "exact"


class SpacingMode(enum.Enum):
    """What :func:`spacing_parameters` does when the length is not a multiple of ``d``.

    ``FIXED`` keeps ``d`` and leaves a shorter closing gap; ``EVEN`` shrinks the spacing to
    ``d' = P / ceil(P / d)`` (``P`` the length of the span) so that the span divides evenly.
    """

    FIXED = "fixed"
    EVEN = "even"


# --------------------------------------------------------------------------------------------
# helpers


def _speed(curve: Curve, u: NDArray[np.float64]) -> NDArray[np.float64]:
    """``|Phi'(u)|``, shape ``u.shape``."""
    d = curve.d1(u)
    return np.sqrt(np.einsum("...i,...i->...", d, d))


def is_closed(curve: Curve) -> bool:
    """True if ``curve`` has a period and its interval is exactly one period long."""
    period = curve.period
    if period is None:
        return False
    a, b = curve.interval
    return abs((b - a) - period) <= 1e-12 * max(1.0, abs(period))


def _check_finite_scalar(name: str, value: float) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a finite number, got {value!r}") from None
    if not math.isfinite(v):
        raise InputError(f"{name} must be a finite number, got {value!r}")
    return v


def _check_positive(name: str, value: float) -> float:
    v = _check_finite_scalar(name, value)
    if v <= 0.0:
        raise InputError(f"{name} must be > 0, got {value!r}")
    return v


def _check_lengths(name: str, s: ArrayLike) -> NDArray[np.float64]:
    try:
        arr = np.asarray(s, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be an array of numbers, got {s!r}") from None

    def where(mask: NDArray[np.bool_]) -> tuple[str, float]:
        if arr.ndim == 0:
            return "", float(arr)
        i = np.unravel_index(int(np.flatnonzero(mask)[0]), arr.shape)
        return str([int(k) for k in i]), float(arr[i])

    bad = ~np.isfinite(arr)
    if np.any(bad):
        at, v = where(bad)
        raise InputError(f"{name}{at} = {v!r} must be finite")
    neg = arr < 0.0
    if np.any(neg):
        at, v = where(neg)
        raise InputError(
            f"{name}{at} = {v!r} m must be >= 0 (arc lengths are measured forward from u_start)"
        )
    return arr


def _start_in_range(curve: Curve, u_start: float) -> tuple[float, float]:
    """Return ``(u_in, shift)`` with ``u_in`` inside the interval and ``u_start = u_in + shift``.

    Curves with a period are shifted by whole periods; open curves must contain ``u_start``.
    """
    a, b = curve.interval
    tol = 1e-12 * max(1.0, abs(a), abs(b))
    u = u_start
    period = curve.period
    if period is not None and not (a - tol <= u <= b + tol):
        u = a + math.fmod(u - a, period)
        if u < a:
            u += period
    if not (a - tol <= u <= b + tol):
        raise InputError(
            f"u_start={u_start!r} lies outside the curve's parameter interval [{a!r}, {b!r}]"
        )
    u = min(max(u, a), b)
    return u, u_start - u


def _constant_speed(curve: Curve) -> float | None:
    """The curve's ``constant_speed`` (``|Phi'|`` at every ``u``) if it has one, else None."""
    speed = getattr(curve, "constant_speed", None)
    if speed is None:
        return None
    speed = float(speed)
    return speed if math.isfinite(speed) and speed > 0.0 else None


# --------------------------------------------------------------------------------------------
# the cumulative arc-length table used by the exact inversion


@dataclass(frozen=True)
class _ArcTable:
    """Cumulative arc length on adaptively refined panels of ``[a, a + width]``."""

    edges: NDArray[np.float64]  # (M + 1,)
    cum: NDArray[np.float64]  # (M + 1,), cum[0] = 0
    speed: NDArray[np.float64]  # (M + 1,), |Phi'| at the edges

    @property
    def length(self) -> float:
        return float(self.cum[-1])

    def _panel_integral(
        self, curve: Curve, lo: NDArray[np.float64], u: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        half = 0.5 * (u - lo)
        nodes = lo[..., None] + half[..., None] * (_X_TAB + 1.0)
        return half * (_speed(curve, nodes) @ _W_TAB)

    def s_at(self, curve: Curve, u: NDArray[np.float64]) -> NDArray[np.float64]:
        """Arc length from ``edges[0]`` to ``u`` (``u`` inside the table)."""
        j = np.clip(np.searchsorted(self.edges, u, side="right") - 1, 0, self.edges.size - 2)
        return self.cum[j] + self._panel_integral(curve, self.edges[j], u)

    def u_at(self, curve: Curve, s: NDArray[np.float64]) -> NDArray[np.float64]:
        """Parameter at arc length ``s`` from ``edges[0]`` (``0 <= s <= length``), same shape."""
        s = np.clip(s, 0.0, self.cum[-1])
        j = np.clip(np.searchsorted(self.cum, s, side="right") - 1, 0, self.edges.size - 2)
        lo, hi = self.edges[j], self.edges[j + 1]
        c0 = self.cum[j]
        dc = self.cum[j + 1] - c0
        target = s - c0
        # Starting guess: inverse cubic Hermite interpolation, du/ds = 1/|Phi'| at the edges.
        t = np.where(dc > 0.0, target / np.where(dc > 0.0, dc, 1.0), 0.0)
        t2, t3 = t * t, t * t * t
        u = (
            (2 * t3 - 3 * t2 + 1) * lo
            + (t3 - 2 * t2 + t) * dc / self.speed[j]
            + (-2 * t3 + 3 * t2) * hi
            + (t3 - t2) * dc / self.speed[j + 1]
        )
        u = np.clip(u, lo, hi)
        blo, bhi = lo.copy(), hi.copy()
        tol = 1e-14 * max(self.length, 1e-300)
        active = np.flatnonzero(np.ones(u.shape, dtype=bool).ravel())
        u_flat, lo_f, tg_f = u.reshape(-1), lo.reshape(-1), target.reshape(-1)
        blo_f, bhi_f = blo.reshape(-1), bhi.reshape(-1)
        dc_f = dc.reshape(-1)
        for _ in range(30):
            if active.size == 0:
                break
            ua, la = u_flat[active], lo_f[active]
            half = 0.5 * (ua - la)
            nodes = la[:, None] + half[:, None] * (_X_TAB + 1.0)
            f = half * (_speed(curve, nodes) @ _W_TAB) - tg_f[active]
            d1, d2 = curve.d1(ua), curve.d2(ua)
            g2 = np.einsum("...i,...i->...", d1, d1)
            g = np.sqrt(g2)
            curv = np.abs(np.einsum("...i,...i->...", d1, d2)) / g  # |s''(u)|
            done = np.abs(f) <= tol
            below = f < 0.0
            blo_f[active] = np.where(below, ua, blo_f[active])
            bhi_f[active] = np.where(below, bhi_f[active], ua)
            un = ua - f / g
            bl, bh = blo_f[active], bhi_f[active]
            inside = (un > bl) & (un < bh)
            # Newton's residual after this step is about s'' f^2 / (2 s'^2): when that is below
            # the tolerance (and the step is small, so the quadratic model holds) stop here.
            final = inside & (curv * f * f <= 0.5 * tol * g2) & (np.abs(f) <= 1e-4 * dc_f[active])
            un = np.where(inside, un, 0.5 * (bl + bh))
            u_flat[active] = np.where(done, ua, un)
            # Converged, or the bracket has shrunk to rounding level.
            tiny = (bh - bl) <= 4e-16 * np.maximum(np.abs(bh), 1.0)
            active = active[~(done | final | tiny)]
        return u_flat.reshape(u.shape)


_TABLES: OrderedDict[int, tuple[weakref.ref, _ArcTable]] = OrderedDict()
_TABLES_MAX = 1024  # a few kB each; a scan has a few hundred curves


def _build_table(curve: Curve, a: float, b: float) -> _ArcTable:
    lo = np.linspace(a, b, _TABLE_MIN_PANELS + 1)
    hi = lo[1:]
    lo = lo[:-1]
    width = b - a

    def gl(x0: NDArray[np.float64], x1: NDArray[np.float64]) -> NDArray[np.float64]:
        half = 0.5 * (x1 - x0)
        nodes = x0[:, None] + half[:, None] * (_X_TAB + 1.0)
        return half * (_speed(curve, nodes) @ _W_TAB)

    coarse = gl(lo, hi)
    total = float(np.sum(coarse))
    acc_lo: list[NDArray[np.float64]] = []
    acc_i: list[NDArray[np.float64]] = []
    n_panels = 0
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        left, right = gl(lo, mid), gl(mid, hi)
        fine = left + right
        # The floor is what an ulp of the panel's ends is worth (ulp times the mean speed): finer
        # panels would only chase the integrand's rounding noise (e.g. next to a singularity).
        h = hi - lo
        ulp_floor = 8.0 * np.finfo(float).eps * np.maximum(np.abs(hi), width) * np.abs(fine) / h
        tol = _TABLE_RTOL * total * h / width + 1e-15 * np.abs(fine) + ulp_floor
        ok = np.abs(coarse - fine) <= tol
        stop = n_panels + 2 * lo.size > _TABLE_MAX_PANELS or (hi - lo).max() <= 1e-14 * width
        if stop:
            ok[:] = True
        acc_lo += [lo[ok], mid[ok]]
        acc_i += [left[ok], right[ok]]
        n_panels += 2 * int(ok.sum())
        bad = ~ok
        if not bad.any():
            break
        lo, mid_b, hi = lo[bad], mid[bad], hi[bad]
        lo, hi = np.concatenate([lo, mid_b]), np.concatenate([mid_b, hi])
        coarse = np.concatenate([left[bad], right[bad]])
    starts = np.concatenate(acc_lo)
    vals = np.concatenate(acc_i)
    order = np.argsort(starts, kind="stable")
    edges = np.append(starts[order], b)
    cum = np.concatenate([[0.0], np.cumsum(vals[order])])
    return _ArcTable(edges=edges, cum=cum, speed=_speed(curve, edges))


def _table_bounds(curve: Curve) -> tuple[float, float]:
    a, b = curve.interval
    if is_closed(curve):
        return a, a + float(curve.period)  # type: ignore[arg-type]
    return a, b


def _table_for(curve: Curve) -> _ArcTable:
    key = id(curve)
    hit = _TABLES.get(key)
    if hit is not None and hit[0]() is curve:
        _TABLES.move_to_end(key)
        return hit[1]
    a, b = _table_bounds(curve)
    table = _build_table(curve, a, b)
    try:
        ref = weakref.ref(curve)
    except TypeError:  # objects without weak references are not cached
        return table
    _TABLES[key] = (ref, table)
    while len(_TABLES) > _TABLES_MAX:
        _TABLES.popitem(last=False)
    return table


# --------------------------------------------------------------------------------------------
# arc length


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
    vals = (0.5 * h) * (_speed(curve, nodes) @ _W_AL)
    return np.asarray(np.bincount(idx, weights=vals, minlength=n), dtype=float)


def arc_length(
    curve: Curve, u0: ArrayLike, u1: ArrayLike, *, rtol: float = 1e-10
) -> NDArray[np.float64]:
    """Arc length of ``curve`` from ``u0`` to ``u1``: ``integral |Phi'(u)| du`` (eq. 20).

    Adaptive composite Gauss-Legendre quadrature (12 points per panel, panels halved until two
    successive results agree to ``rtol``; the finer one is returned, so the actual error is
    usually far below ``rtol``). Intervals that do not settle (a near-singular integrand, as
    next to the side of the run pipe) fall back to locally adaptive bisection of the panels.
    Batches of at least 16 intervals with ``rtol >= 1e-12`` use the curve's cached cumulative
    table instead (the same locally adaptive quadrature, about 1e-14 relative, at the cost of
    one short quadrature per interval end).

    Parameters
    ----------
    curve : Curve
    u0, u1 : array_like, broadcastable
        Parameters; for open curves inside ``curve.interval``. ``u1 < u0`` gives a negative
        length.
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
    rtol = _check_positive("rtol", rtol)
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
    if curve.period is None:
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
    closed = is_closed(curve)
    if (
        lo.size >= _AL_TABLE_BATCH
        and rtol >= 1e-12
        and (closed or (lo.min() >= ia and hi.max() <= ib))
    ):
        return (sign * _table_lengths(curve, lo, hi, closed)).reshape(shape)
    m = np.maximum(1, np.ceil((hi - lo) / (scale / 16.0))).astype(np.int64)
    out = np.zeros(lo.size)
    active = np.flatnonzero(hi > lo)
    if active.size:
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
    return (sign * out).reshape(shape)


def _table_lengths(
    curve: Curve, lo: NDArray[np.float64], hi: NDArray[np.float64], closed: bool
) -> NDArray[np.float64]:
    """Lengths of many intervals ``lo <= hi`` from the curve's cumulative table.

    An interval inside one panel is integrated directly; otherwise it is the sum of three
    non-negative parts (head of the first panel, whole panels between, tail of the last), so
    short intervals keep their relative accuracy.
    """
    table = _table_for(curve)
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
        out[same] = table._panel_integral(curve, lo[same], hi[same])
    other = ~same
    if np.any(other):
        a0, a1, jj0, jj1 = w0[other], w1[other], j0[other], j1[other]
        head = table._panel_integral(curve, a0, e[jj0 + 1])
        tail = table._panel_integral(curve, e[jj1], a1)
        gn, gl = g0[other] + 1, g1[other]
        # cumulative length at the start of global panel g: (g // panels) turns + cum[g % panels]
        mid = (gl // panels - gn // panels) * table.length + (cum[gl % panels] - cum[gn % panels])
        out[other] = head + mid + tail
    return out


def _adaptive_fallback(curve: Curve, a: float, b: float) -> float:
    """Locally adaptive (bisection) Gauss-Legendre: for integrands with near-singular ends."""
    return _build_table(curve, a, b).length


def curve_length(curve: Curve, *, rtol: float = 1e-10) -> float:
    """Arc length over the whole ``curve.interval`` [m].

    For ``rtol >= 1e-13`` this is the total of the curve's cached cumulative table (about
    1e-14 relative), which the exact inversion of the same curve then reuses.
    """
    a, b = curve.interval
    rtol = _check_positive("rtol", rtol)
    if rtol >= 1e-13 and rtol <= 1e-3:
        return _table_for(curve).length
    return float(arc_length(curve, a, b, rtol=rtol))


# --------------------------------------------------------------------------------------------
# parameter at arc length


def _taylor_increment(curve: Curve, u: NDArray[np.float64], step: NDArray[np.float64]):
    """One step of eq. 25: ``Delta u = step/|Phi'| - (Phi'.Phi'') step^2 / (2 |Phi'|^4)``."""
    d1 = curve.d1(u)
    d2 = curve.d2(u)
    g2 = (d1 * d1).sum(axis=-1)
    g = np.sqrt(g2)
    dot = (d1 * d2).sum(axis=-1)
    return (step - dot / (2.0 * g2 * g) * step * step) / g


def _split_steps(s: NDArray[np.float64], resolution: float) -> tuple[NDArray, NDArray]:
    """Whole steps ``n = floor(s / N)`` and the remainder ``s - n N`` (0 if ``N`` divides ``s``)."""
    n = np.floor(s / resolution)
    rem = s - n * resolution
    # s / N may round onto a neighbouring integer: move the remainder back into [0, N).
    low = rem < 0.0
    n, rem = np.where(low, n - 1, n), np.where(low, rem + resolution, rem)
    high = rem >= resolution * (1.0 - 1e-12)
    n, rem = np.where(high, n + 1, n), np.where(high, rem - resolution, rem)
    rem = np.where(np.abs(rem) <= 1e-12 * resolution, 0.0, rem)
    return n.astype(np.int64), rem


def _backwards(u: NDArray[np.float64], du: NDArray[np.float64], step: float) -> InputError:
    i = int(np.flatnonzero(~(du > 0.0))[0]) if np.ndim(du) else 0
    at = float(np.ravel(u)[i])
    return InputError(
        f"the taylor method (eq. 25) does not advance from u={at!r} with a step of {step!r} m "
        "(the second-order term outweighs the first): the resolution is too coarse for this "
        "curve; choose a smaller resolution or the exact method"
    )


def _taylor(
    curve: Curve, u_start: float, s: NDArray[np.float64], resolution: float
) -> NDArray[np.float64]:
    """Eq. 25 from ``u_start`` for every target in ``s`` (1-d), sharing one march of steps ``N``."""
    n, rem = _split_steps(s, resolution)
    n_max = int(n.max()) if n.size else 0
    if n_max > _MAX_TAYLOR_STEPS:
        raise InputError(
            f"resolution={resolution!r} m needs {n_max} Taylor steps for s={float(s.max())!r} m "
            f"(more than {_MAX_TAYLOR_STEPS}); choose a larger resolution"
        )
    path = np.empty(n_max + 1)
    u = np.asarray(u_start, dtype=float)
    step = np.asarray(resolution)
    path[0] = u_start
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        for k in range(n_max):
            du = _taylor_increment(curve, u, step)
            if not du > 0.0:
                raise _backwards(u, du, resolution)
            u = u + du
            path[k + 1] = u
        base = path[n]
        has_rem = rem > 0.0
        out = base.copy()
        if np.any(has_rem):
            du = _taylor_increment(curve, base[has_rem], rem[has_rem])
            if not np.all(du > 0.0):
                raise _backwards(base[has_rem], du, float(rem[has_rem][~(du > 0.0)][0]))
            out[has_rem] = base[has_rem] + du
    return out


def _remaining_length(curve: Curve, u_start: float) -> float:
    _, b = curve.interval
    return float(arc_length(curve, u_start, b, rtol=1e-13))


def _check_targets_fit(name: str, s: NDArray[np.float64], remaining: float) -> None:
    # A little slack absorbs lengths computed by another (less accurate) quadrature.
    over = s > remaining * (1 + _END_SLACK) + 1e-15
    if np.any(over):
        i = np.flatnonzero(over.ravel())[0]
        raise InputError(
            f"{name} target {float(s.ravel()[i])!r} m runs past the end of the open curve "
            f"(only {remaining!r} m remain after u_start)"
        )


def parameter_at_arc_length(
    curve: Curve,
    u_start: float,
    s: ArrayLike,
    *,
    method: ArcLengthMethod = ArcLengthMethod.EXACT,
    resolution: float | None = None,
) -> NDArray[np.float64]:
    """Parameter ``u`` reached after an arc length ``s`` along ``curve`` from ``u_start``.

    Parameters
    ----------
    curve : Curve
    u_start : float
        Start parameter: inside ``curve.interval``, or any value on a curve with a period
        (wrapped; the result continues from ``u_start``, without a jump of a period).
    s : array_like, any shape [m]
        Arc lengths ``>= 0`` measured forward from ``u_start``. On an open curve, at most the
        length remaining to the end of the interval (an overshoot of up to 1e-9 of it is taken
        as the end); on a closed curve any number of turns.
    method : ArcLengthMethod, optional
        ``EXACT`` (default), ``TAYLOR`` (needs ``resolution``) or ``EQUIDISTANT``.
    resolution : float, optional
        The Taylor step ``N`` [m], ``> 0``; required for ``TAYLOR``, ignored otherwise.

    Returns
    -------
    ndarray, shape ``s.shape``
        Parameters ``u >= u_start``. ``EXACT`` is within 1e-10 m of the requested arc length
        (typically 1e-14 m); the approximate methods may end slightly beyond an open curve's
        interval.

    Raises
    ------
    InputError
        Non-finite or negative ``s``, ``u_start`` outside an open curve's interval, a target
        beyond the end of an open curve, a missing or bad ``resolution`` for ``TAYLOR``.

    References
    ----------
    Paper eq. 25 (``TAYLOR``) and section 3.1 (``EQUIDISTANT``, ``Delta u = d / R1``).
    """
    if not isinstance(method, ArcLengthMethod):
        raise InputError(f"method must be an ArcLengthMethod, got {method!r}")
    u_start = _check_finite_scalar("u_start", u_start)
    s_arr = _check_lengths("s", s)
    closed = is_closed(curve)
    if method is ArcLengthMethod.TAYLOR:
        if resolution is None:
            raise InputError("resolution (the Taylor step N) is required for method taylor")
        res = _check_positive("resolution", resolution)
    u_in, shift = _start_in_range(curve, u_start)
    if method is ArcLengthMethod.EXACT:
        speed = _constant_speed(curve)
        if speed is not None:  # lines, circle arcs, torus circles: closed form
            if not closed:
                _check_targets_fit("s", s_arr, speed * (curve.interval[1] - u_in))
                u_end = curve.interval[1] + shift
                return np.asarray(np.minimum(u_start + s_arr / speed, u_end), dtype=float)
            return np.asarray(u_start + s_arr / speed, dtype=float)
        if isinstance(curve, Reversed) and not closed:
            # Phi_r(u) = Phi(a + b - u): invert the forward curve from the far end, so that a
            # reversed curve shares the table of the curve it reverses.
            a, b = curve.interval
            inner = _table_for(curve.curve)
            s_end = float(inner.s_at(curve.curve, np.asarray(a + b - u_in)))
            _check_targets_fit("s", s_arr, s_end)
            u_fwd = inner.u_at(curve.curve, np.maximum(s_end - s_arr, 0.0))
            u_rel = np.where(s_arr == 0.0, 0.0, np.maximum((a + b - u_fwd) - u_in, 0.0))
            return np.asarray(u_start + u_rel, dtype=float)
        table = _table_for(curve)
        length = table.length
        s0 = float(table.s_at(curve, np.asarray(u_in)))
        if not closed:
            _check_targets_fit("s", s_arr, length - s0)
        total = s0 + s_arr
        if closed:
            turns = np.floor(total / length)
            rest = total - turns * length
            u_rel = table.u_at(curve, rest) + turns * float(curve.period) - u_in  # type: ignore[arg-type]
        else:
            u_rel = table.u_at(curve, np.minimum(total, length)) - u_in
        u_rel = np.where(s_arr == 0.0, 0.0, np.maximum(u_rel, 0.0))
        return np.asarray(u_start + u_rel, dtype=float)
    if not closed:
        _check_targets_fit("s", s_arr, _remaining_length(curve, u_in))
    if method is ArcLengthMethod.EQUIDISTANT:
        return np.asarray(u_start + s_arr / curve.nominal_speed, dtype=float)
    flat = _taylor(curve, u_in, s_arr.ravel(), res)
    return np.asarray(flat.reshape(s_arr.shape) + shift, dtype=float)


# --------------------------------------------------------------------------------------------
# spacing


@dataclass(frozen=True)
class Spacing:
    """Feet spaced along a curve, with their true gaps (paper section 3.1).

    Attributes
    ----------
    params : ndarray, shape (m,)
        Curve parameters of the feet, increasing, ``params[0] = u_start``.
    d : float
        The spacing aimed at [m]: the requested ``d`` (``FIXED``) or ``d' <= d`` (``EVEN``).
    gaps : ndarray, shape (m - 1,)
        True arc lengths between consecutive feet [m] (the full gaps).
    closing_gap : float
        True arc length from the last foot to the end of the span [m]; for a full turn of a
        closed curve, back to the first foot (``FIXED``: ``0 < closing_gap <= d``; ``EVEN``:
        ``closing_gap = d'`` to 1e-10 m for ``EXACT``). For a partial span ``EVEN`` puts the last
        foot at the span's end, so the closing gap is about 0.
    e_abs : float
        ``max |gaps - d|`` [m] over the full gaps (0 if there are none).
    e_rel_pct : float
        ``100 e_abs / d`` [%].
    length : float
        True arc length of the span [m].
    full_turn : bool
        Whether the span is one whole turn of a closed curve.
    method : ArcLengthMethod
    mode : SpacingMode
    resolution : float or None
        The Taylor step used, if any [m].
    """

    params: NDArray[np.float64]
    d: float
    gaps: NDArray[np.float64]
    closing_gap: float
    e_abs: float
    e_rel_pct: float
    length: float
    full_turn: bool
    method: ArcLengthMethod
    mode: SpacingMode
    resolution: float | None = None

    @property
    def count(self) -> int:
        """Number of feet."""
        return int(self.params.size)


def _readonly(a: NDArray[np.float64]) -> NDArray[np.float64]:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


def spacing_parameters(
    curve: Curve,
    d: float,
    *,
    u_start: float,
    span: float | None = None,
    mode: SpacingMode = SpacingMode.FIXED,
    method: ArcLengthMethod = ArcLengthMethod.EXACT,
    resolution: float | None = None,
) -> Spacing:
    """Feet ``d`` apart in arc length along ``curve`` from ``u_start`` over ``span``.

    ``EXACT`` places foot ``k`` at arc length ``k d`` from the start. ``TAYLOR`` steps from each
    foot to the next with eq. 25 (``S = d``, as the paper does, so its errors add up along the
    weld); ``EQUIDISTANT`` steps ``Delta u = d / nominal_speed``. Each method keeps the feet that
    fall inside the span by its own reckoning. The gaps are then measured by accurate quadrature.

    Parameters
    ----------
    curve : Curve
    d : float
        Spacing [m], ``> 0``.
    u_start : float
        Parameter of the first foot (wrapped on curves with a period).
    span : float, optional
        How much parameter to cover: ``0 < span <= period`` on a closed curve (default: one full
        turn), ``u_start + span <= interval end`` on an open curve (default: to the end).
    mode : SpacingMode, optional
        ``FIXED`` (default) keeps ``d``; ``EVEN`` uses ``d' = P / ceil(P / d)``, ``P`` the span's
        length (``d' <= d``), so that the span divides evenly.
    method : ArcLengthMethod, optional
        Default ``EXACT``.
    resolution : float, optional
        Taylor step ``N`` [m] (``TAYLOR`` only): ``0 < N <= d``.

    Returns
    -------
    Spacing

    Raises
    ------
    InputError
        ``d <= 0``, a missing resolution or ``N > d`` for ``TAYLOR``, a span out of range, or
        more than a million feet.

    References
    ----------
    Paper section 3.1, eqs. 25-26.
    """
    if not isinstance(method, ArcLengthMethod):
        raise InputError(f"method must be an ArcLengthMethod, got {method!r}")
    if not isinstance(mode, SpacingMode):
        raise InputError(f"mode must be a SpacingMode, got {mode!r}")
    d = _check_positive("spacing d", d)
    u_start = _check_finite_scalar("u_start", u_start)
    res: float | None = None
    if method is ArcLengthMethod.TAYLOR:
        if resolution is None:
            raise InputError("resolution (the Taylor step N) is required for method taylor")
        res = _check_positive("resolution", resolution)
        if res > d:
            raise InputError(
                f"resolution N={res!r} m must not exceed the spacing d={d!r} m "
                "(scan.resolution <= scan.spacing)"
            )
    closed = is_closed(curve)
    u_in, shift = _start_in_range(curve, u_start)
    a, b = curve.interval
    if closed:
        period = float(curve.period)  # type: ignore[arg-type]
        if span is None:
            span_v = period
        else:
            span_v = _check_positive("span", span)
            if span_v > period * (1 + 1e-12):
                raise InputError(
                    f"span={span!r} must not exceed one period ({period!r}) of the closed curve"
                )
            span_v = min(span_v, period)
        full_turn = abs(span_v - period) <= 1e-12 * period
    else:
        room = b - u_in
        if span is None:
            span_v = room
        else:
            span_v = _check_positive("span", span)
            if span_v > room * (1 + 1e-12) + 1e-15:
                raise InputError(
                    f"span={span!r} runs past the end of the curve (u_start={u_start!r}, "
                    f"interval end {b!r})"
                )
            span_v = min(span_v, room)
        if span_v <= 0.0:
            raise InputError(
                f"u_start={u_start!r} is at the end of the open curve: nothing to space"
            )
        full_turn = False
    u_end = u_in + span_v
    length = float(arc_length(curve, u_in, u_end, rtol=1e-13))
    q = length / d
    if q > _MAX_FEET:
        raise InputError(f"spacing d={d!r} m gives more than {_MAX_FEET} feet over {length!r} m")
    near = round(q)
    q_int = near if abs(q - near) <= 1e-9 * max(q, 1.0) else None

    if mode is SpacingMode.EVEN:
        n_gaps = max(1, q_int if q_int is not None else math.ceil(q))
        d_used = length / n_gaps
    else:
        d_used = d

    if method is ArcLengthMethod.EXACT:
        table = _table_for(curve)
        if full_turn:
            n_feet = (
                (q_int if q_int is not None else math.ceil(q))
                if mode is SpacingMode.FIXED
                else n_gaps
            )
        else:
            if mode is SpacingMode.FIXED:
                n_feet = (q_int if q_int is not None else math.floor(q)) + 1
            else:
                n_feet = n_gaps + 1
        n_feet = max(n_feet, 1)  # a spacing longer than the span leaves the first foot alone
        s_feet = np.minimum(np.arange(n_feet) * d_used, length)
        s0 = float(table.s_at(curve, np.asarray(u_in)))
        total = s0 + s_feet
        if closed:
            tl = table.length
            turns = np.floor(total / tl)
            params = table.u_at(curve, total - turns * tl) + turns * period
        else:
            params = table.u_at(curve, np.minimum(total, table.length))
        params[0] = u_in
        if not full_turn and mode is SpacingMode.EVEN:
            params[-1] = u_end
        params = np.maximum.accumulate(params)
    else:
        tol_u = 1e-9 * span_v
        feet = [u_in]
        if method is ArcLengthMethod.EQUIDISTANT:
            du = d_used / curve.nominal_speed
            count = int(math.floor(span_v / du + 1e-9)) + 1
            params = u_in + du * np.arange(count)
        else:
            assert res is not None
            steps = np.asarray([d_used])
            u = u_in
            # On an open curve, stop when the next foot cannot fit (true remaining length), so
            # that eq. 25 is never marched past the curve's end (past the side of the run pipe
            # there is no curve to evaluate).
            end_table = None if closed else _table_for(curve)
            s_end = 0.0 if end_table is None else float(end_table.s_at(curve, np.asarray(u_end)))
            while True:
                if end_table is not None:
                    left = s_end - float(end_table.s_at(curve, np.asarray(u)))
                    if left < d_used * (1.0 - 1e-9):
                        break
                u = float(_taylor(curve, u, steps, res)[0])
                if not u <= u_end + tol_u or len(feet) >= _MAX_FEET:
                    break
                feet.append(u)
            params = np.asarray(feet)
        if full_turn:
            params = params[params < u_end - tol_u]
        else:
            params = params[params <= u_end + tol_u]
            params = np.minimum(params, u_end)
    gaps = (
        arc_length(curve, params[:-1], params[1:], rtol=1e-13) if params.size > 1 else np.zeros(0)
    )
    closing = float(arc_length(curve, params[-1], u_end, rtol=1e-13))
    e_abs = float(np.max(np.abs(gaps - d_used))) if gaps.size else 0.0
    return Spacing(
        params=_readonly(params + shift),
        d=float(d_used),
        gaps=_readonly(gaps),
        closing_gap=closing,
        e_abs=e_abs,
        e_rel_pct=100.0 * e_abs / d_used,
        length=length,
        full_turn=full_turn,
        method=method,
        mode=mode,
        resolution=res,
    )
