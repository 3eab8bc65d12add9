"""The parameter at a given arc length along a curve, by three methods.

:func:`parameter_at_arc_length` returns the parameter ``u`` reached after travelling ``s``
forward from ``u_start``, by one of three :class:`ArcLengthMethod` values:

- ``EQUIDISTANT``: the paper's simplified algorithm, ``Delta u = s / curve.nominal_speed``;
- ``TAYLOR``: the paper's algorithm (eq. 25), ``n = floor(s / N)`` second-order Taylor steps of
  arc length ``N`` plus one last step of the remainder ``s - n N`` with the same formula;
- ``EXACT``: closed-form on constant-speed curves, else the root of ``s(u) - s`` by safeguarded
  Newton iteration on the curve's own cumulative arc-length table (about 1e-14 relative).

References
----------
Paper section 3.1, eqs. 24-26; ``docs/arc-length.md``.
"""

from __future__ import annotations

import enum

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import InputError
from pipescan.geometry.arclength.checks import (
    check_finite_scalar,
    check_lengths,
    check_positive,
    start_in_range,
)
from pipescan.geometry.arclength.quadrature import arc_length
from pipescan.geometry.arclength.taylor import taylor_parameters
from pipescan.geometry.curves.base import Curve

__all__ = ["ArcLengthMethod", "parameter_at_arc_length", "check_targets_fit"]

_END_SLACK = 1e-9  # relative overshoot of an open curve's end that is clipped, not refused


class ArcLengthMethod(enum.Enum):
    """How :func:`parameter_at_arc_length` finds the parameter at a given arc length.

    ``EQUIDISTANT`` the paper's simplified algorithm (the curve is taken as a circle of radius
    ``nominal_speed``); ``TAYLOR`` the paper's eq. 25 with a resolution ``N`` (plus the remainder
    step); ``EXACT`` Newton on the accurately integrated arc length (the default).
    """

    EQUIDISTANT = "equidistant"
    TAYLOR = "taylor"
    EXACT = "exact"


def check_targets_fit(name: str, s: NDArray[np.float64], remaining: float) -> None:
    """InputError if an arc length in ``s`` runs past the ``remaining`` length of an open curve.

    A little slack absorbs lengths computed by another (less accurate) quadrature.
    """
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
    u_start = check_finite_scalar("u_start", u_start)
    s_arr = check_lengths("s", s)
    closed = curve.closed
    res = 0.0
    if method is ArcLengthMethod.TAYLOR:
        if resolution is None:
            raise InputError("resolution (the Taylor step N) is required for method taylor")
        res = check_positive("resolution", resolution)
    u_in, shift = start_in_range(curve, u_start)
    if method is ArcLengthMethod.EXACT:
        if not closed:
            check_targets_fit("s", s_arr, curve.remaining_length(u_in))
        return np.asarray(u_start + curve.parameter_increment(u_in, s_arr), dtype=float)
    if not closed:
        _, b = curve.interval
        check_targets_fit("s", s_arr, float(arc_length(curve, u_in, b, rtol=1e-13)))
    if method is ArcLengthMethod.EQUIDISTANT:
        return np.asarray(u_start + s_arr / curve.nominal_speed, dtype=float)
    flat = taylor_parameters(curve, u_in, s_arr.ravel(), res)
    return np.asarray(flat.reshape(s_arr.shape) + shift, dtype=float)
