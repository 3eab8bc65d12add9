"""Feet spaced a given arc length apart along a curve (paper section 3.1).

:func:`spacing_parameters` places the feet of the sweeps ``d`` apart along a weld centreline by
one :class:`~pipescan.geometry.arclength.inversion.ArcLengthMethod`, with a :class:`SpacingMode`
for the closing gap of a closed curve, and measures the true gaps by accurate quadrature: a
frozen :class:`Spacing` with the errors ``e_abs``, ``e_rel``.

References
----------
Paper section 3.1, eqs. 25-26; ``docs/arc-length.md``.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from pipescan.errors import InputError, ParameterError
from pipescan.geometry.arclength.checks import (
    check_finite_scalar,
    check_positive,
    start_in_range,
)
from pipescan.geometry.arclength.inversion import ArcLengthMethod
from pipescan.geometry.arclength.quadrature import arc_length
from pipescan.geometry.arclength.taylor import taylor_parameters
from pipescan.geometry.curves.base import Curve

__all__ = ["SpacingMode", "Spacing", "spacing_parameters"]

_MAX_FEET = 1_000_000


class SpacingMode(enum.Enum):
    """What :func:`spacing_parameters` does when the length is not a multiple of ``d``.

    ``FIXED`` keeps ``d`` and leaves a shorter closing gap; ``EVEN`` shrinks the spacing to
    ``d' = P / ceil(P / d)`` (``P`` the length of the span) so that the span divides evenly.
    """

    FIXED = "fixed"
    EVEN = "even"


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


def _check_arguments(
    d: float,
    u_start: float,
    mode: SpacingMode,
    method: ArcLengthMethod,
    resolution: float | None,
) -> tuple[float, float, float | None]:
    """``(d, u_start, resolution)`` checked; ``resolution`` is None unless ``TAYLOR``."""
    if not isinstance(method, ArcLengthMethod):
        raise InputError(f"method must be an ArcLengthMethod, got {method!r}")
    if not isinstance(mode, SpacingMode):
        raise InputError(f"mode must be a SpacingMode, got {mode!r}")
    d = check_positive("spacing d", d)
    u_start = check_finite_scalar("u_start", u_start)
    res: float | None = None
    if method is ArcLengthMethod.TAYLOR:
        if resolution is None:
            raise InputError("resolution (the Taylor step N) is required for method taylor")
        res = check_positive("resolution", resolution)
        if res > d:
            raise InputError(
                f"resolution N={res!r} m must not exceed the spacing d={d!r} m "
                "(resolution <= spacing)"
            )
    return d, u_start, res


def _span(curve: Curve, u_in: float, u_start: float, span: float | None) -> tuple[float, bool]:
    """The parameter span to cover from ``u_in``, and whether it is one whole closed turn."""
    if curve.closed:
        period = float(curve.period)  # type: ignore[arg-type]
        if span is None:
            return period, True
        span_v = check_positive("span", span)
        if span_v > period * (1 + 1e-12):
            raise InputError(
                f"span={span!r} must not exceed one period ({period!r}) of the closed curve"
            )
        span_v = min(span_v, period)
        return span_v, abs(span_v - period) <= 1e-12 * period
    b = curve.interval[1]
    room = b - u_in
    if span is None:
        span_v = room
    else:
        span_v = check_positive("span", span)
        if span_v > room * (1 + 1e-12) + 1e-15:
            raise InputError(
                f"span={span!r} runs past the end of the curve (u_start={u_start!r}, "
                f"interval end {b!r})"
            )
        span_v = min(span_v, room)
    if span_v <= 0.0:
        raise InputError(f"u_start={u_start!r} is at the end of the open curve: nothing to space")
    return span_v, False


def _gap_count(length: float, d: float) -> tuple[float, int | None]:
    """``q = length / d`` and its nearest integer if ``q`` is one (to 1e-9), else None."""
    q = length / d
    if q > _MAX_FEET:
        raise ParameterError(
            "spacing_parameters",
            "d",
            d,
            f"spacing d={d!r} m gives more than {_MAX_FEET} feet over {length!r} m",
        )
    near = round(q)
    return q, (near if abs(q - near) <= 1e-9 * max(q, 1.0) else None)


def _exact_feet(
    curve: Curve,
    u_in: float,
    u_end: float,
    length: float,
    d_used: float,
    n_feet: int,
    pin_end: bool,
) -> NDArray[np.float64]:
    """Foot ``k`` at arc length ``k d_used`` from ``u_in`` (the last one at ``u_end`` if
    ``pin_end``), by the curve's exact inversion."""
    s_feet = np.minimum(np.arange(max(n_feet, 1)) * d_used, length)
    params = u_in + curve.parameter_increment(u_in, s_feet)
    params[0] = u_in
    if pin_end:
        params[-1] = u_end
    return np.asarray(np.maximum.accumulate(params), dtype=float)


def _exact_count(q: float, q_int: int | None, mode: SpacingMode, full_turn: bool) -> int:
    """How many feet the exact method places (at least 1: a spacing longer than the span
    leaves the first foot alone)."""
    whole = q_int if q_int is not None else (math.ceil(q) if full_turn else math.floor(q))
    if mode is SpacingMode.EVEN:
        n_gaps = max(1, q_int if q_int is not None else math.ceil(q))
        return n_gaps if full_turn else n_gaps + 1
    return max(whole if full_turn else whole + 1, 1)


def _taylor_feet(
    curve: Curve, u_in: float, u_end: float, d_used: float, res: float
) -> NDArray[np.float64]:
    """Eq. 25 from each foot to the next, until the next foot leaves ``[u_in, u_end]``.

    On an open curve the march stops when the next foot cannot fit (true remaining length), so
    that eq. 25 is never marched past the curve's end (past the side of the run pipe there is no
    curve to evaluate).
    """
    tol_u = 1e-9 * (u_end - u_in)
    feet = [u_in]
    steps = np.asarray([d_used])
    table = None if curve.closed else curve.arc_table
    s_end = 0.0 if table is None else float(table.s_at(curve, np.asarray(u_end)))
    u = u_in
    while len(feet) < _MAX_FEET:
        if table is not None:
            left = s_end - float(table.s_at(curve, np.asarray(u)))
            if left < d_used * (1.0 - 1e-9):
                break
        u = float(taylor_parameters(curve, u, steps, res)[0])
        if not u <= u_end + tol_u:
            break
        feet.append(u)
    return np.asarray(feet)


def _approximate_feet(
    curve: Curve,
    u_in: float,
    span_v: float,
    d_used: float,
    method: ArcLengthMethod,
    res: float | None,
    full_turn: bool,
) -> NDArray[np.float64]:
    """The feet of ``EQUIDISTANT`` or ``TAYLOR``, each keeping those inside the span by its own
    reckoning."""
    u_end = u_in + span_v
    tol_u = 1e-9 * span_v
    if method is ArcLengthMethod.EQUIDISTANT:
        du = d_used / curve.nominal_speed
        count = int(math.floor(span_v / du + 1e-9)) + 1
        params = u_in + du * np.arange(count)
    else:
        assert res is not None  # checked by _check_arguments
        params = _taylor_feet(curve, u_in, u_end, d_used, res)
    if full_turn:
        return np.asarray(params[params < u_end - tol_u], dtype=float)
    return np.asarray(np.minimum(params[params <= u_end + tol_u], u_end), dtype=float)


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
    d, u_start, res = _check_arguments(d, u_start, mode, method, resolution)
    u_in, shift = start_in_range(curve, u_start)
    span_v, full_turn = _span(curve, u_in, u_start, span)
    u_end = u_in + span_v
    length = float(arc_length(curve, u_in, u_end, rtol=1e-13))
    q, q_int = _gap_count(length, d)
    if mode is SpacingMode.EVEN:
        d_used = length / max(1, q_int if q_int is not None else math.ceil(q))
    else:
        d_used = d
    if method is ArcLengthMethod.EXACT:
        n_feet = _exact_count(q, q_int, mode, full_turn)
        pin_end = not full_turn and mode is SpacingMode.EVEN
        params = _exact_feet(curve, u_in, u_end, length, d_used, n_feet, pin_end)
    else:
        params = _approximate_feet(curve, u_in, span_v, d_used, method, res, full_turn)
    return _measured(curve, params, shift, u_end, d_used, length, full_turn, method, mode, res)


def _measured(
    curve: Curve,
    params: NDArray[np.float64],
    shift: float,
    u_end: float,
    d_used: float,
    length: float,
    full_turn: bool,
    method: ArcLengthMethod,
    mode: SpacingMode,
    res: float | None,
) -> Spacing:
    """The :class:`Spacing` of the feet ``params``, their gaps measured by quadrature."""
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
