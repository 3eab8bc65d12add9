"""Argument checks shared by the arc-length functions (InputError naming the argument)."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import InputError
from pipescan.geometry.curves.base import Curve

__all__ = ["check_finite_scalar", "check_positive", "check_lengths", "start_in_range"]


def check_finite_scalar(name: str, value: float) -> float:
    """``value`` as a finite float, else InputError naming ``name``."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a finite number, got {value!r}") from None
    if not math.isfinite(v):
        raise InputError(f"{name} must be a finite number, got {value!r}")
    return v


def check_positive(name: str, value: float) -> float:
    """``value`` as a finite float ``> 0``, else InputError naming ``name``."""
    v = check_finite_scalar(name, value)
    if v <= 0.0:
        raise InputError(f"{name} must be > 0, got {value!r}")
    return v


def check_lengths(name: str, s: ArrayLike) -> NDArray[np.float64]:
    """``s`` as an array of finite arc lengths ``>= 0`` [m]; the error names the element."""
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


def start_in_range(curve: Curve, u_start: float) -> tuple[float, float]:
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
