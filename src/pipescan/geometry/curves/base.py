"""The curve base class: the narrow protocol, and what every curve shares, written once.

A curve ``Phi(u)`` evaluates its position and its first two derivatives with respect to its own
parameter ``u`` over an array of parameters (:meth:`Curve.point`, :meth:`Curve.d1`,
:meth:`Curve.d2`, shape ``u.shape + (3,)``, in metres in the base frame F0) and states the
parameter :attr:`Curve.interval` it is defined on. That is all a subclass must write. The base
derives the rest: closedness, the speed ``|Phi'(u)|``, the exact :attr:`Curve.length` and the
cumulative arc-length table (:attr:`Curve.arc_table`), built once, lazily, and kept on the
instance, so that a plan's tables live exactly as long as its curves.

A subclass that knows more overrides a member: ``period`` (a periodic parametrization),
``constant_speed`` (``|Phi'|`` the same everywhere: the inversion is then closed-form),
``length`` (a closed form), ``nominal_speed`` (what the ``equidistant`` method assumes).
"""

from __future__ import annotations

import abc
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import InputError
from pipescan.geometry.curves.arctable import ArcTable, build_table

__all__ = ["Curve", "Reversed", "TWO_PI", "Z0", "check_range"]

TWO_PI = 2.0 * np.pi
Z0 = np.array([0.0, 0.0, 1.0])


def _params(u: ArrayLike) -> NDArray[np.float64]:
    arr = np.asarray(u, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise InputError("curve parameters must be finite")
    return arr


def _stack(x: ArrayLike, y: ArrayLike, z: ArrayLike) -> NDArray[np.float64]:
    x, y, z = np.broadcast_arrays(x, y, z)
    return np.stack([x, y, z], axis=-1)


def _vec3(name: str, value: ArrayLike) -> NDArray[np.float64]:
    arr = np.asarray(value, dtype=float)
    if arr.shape != (3,) or not np.all(np.isfinite(arr)):
        raise InputError(f"{name} must be 3 finite numbers, got {value!r}")
    return arr


def _unit(name: str, value: ArrayLike) -> NDArray[np.float64]:
    arr = _vec3(name, value)
    norm = float(np.linalg.norm(arr))
    if norm < 1e-12:
        raise InputError(f"{name} must be a non-zero vector, got {value!r}")
    return arr / norm


def _positive(name: str, value: float) -> float:
    v = float(value)
    if not np.isfinite(v) or v <= 0.0:
        raise InputError(f"{name} must be a finite number > 0, got {value!r}")
    return v


def check_range(w0: float, w1: float, owner: str) -> tuple[float, float]:
    w0, w1 = float(w0), float(w1)
    if not (np.isfinite(w0) and np.isfinite(w1) and w0 < w1):
        raise InputError(f"{owner} needs finite weld parameters w0 < w1, got {w0!r}, {w1!r}")
    return w0, w1


class Curve(abc.ABC):
    """A parametrized curve ``Phi(u)`` in R^3 with analytic first and second derivatives.

    Subclasses (frozen dataclasses) write :attr:`interval`, :attr:`nominal_speed`,
    :meth:`point`, :meth:`d1` and :meth:`d2`; the rest has defaults here.
    """

    # -- the protocol ------------------------------------------------------------------------

    @property
    @abc.abstractmethod
    def interval(self) -> tuple[float, float]:
        """``(u_min, u_max)``, the parameter interval the curve is defined on."""

    @abc.abstractmethod
    def point(self, u: ArrayLike) -> NDArray[np.float64]:
        """Position ``Phi(u)``, shape ``u.shape + (3,)`` [m]."""

    @abc.abstractmethod
    def d1(self, u: ArrayLike) -> NDArray[np.float64]:
        """First derivative ``dPhi/du``, shape ``u.shape + (3,)`` [m per unit of u]."""

    @abc.abstractmethod
    def d2(self, u: ArrayLike) -> NDArray[np.float64]:
        """Second derivative ``d2Phi/du2``, shape ``u.shape + (3,)``."""

    def derivatives(
        self, u: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """``(point, d1, d2)`` at once, each shape ``u.shape + (3,)``; a curve whose three share
        their work computes them together."""
        return self.point(u), self.d1(u), self.d2(u)

    @property
    @abc.abstractmethod
    def nominal_speed(self) -> float:
        """The ``|Phi'(u)|`` the ``equidistant`` spacing method assumes [m per unit of u]: the
        radius for circles and the branch weld, 1 for curves parametrized by a length."""

    # -- what every curve shares -------------------------------------------------------------

    @property
    def period(self) -> float | None:
        """The parameter period if ``Phi`` is periodic in ``u``, else None (the default)."""
        return None

    @property
    def closed(self) -> bool:
        """True if the curve has a period and its interval is exactly one period long.

        A closed curve wraps: any start parameter, any number of turns. An open curve (even a
        circle arc, which has a period) has its start inside the interval and ends at its end.
        """
        period = self.period
        if period is None:
            return False
        a, b = self.interval
        return abs((b - a) - period) <= 1e-12 * max(1.0, abs(period))

    @property
    def constant_speed(self) -> float | None:
        """``|Phi'(u)|`` if it is the same at every ``u`` (lines, circles), else None."""
        return None

    def speed(self, u: ArrayLike) -> NDArray[np.float64]:
        """``|Phi'(u)|``, shape ``u.shape`` [m per unit of u]."""
        d = self.d1(u)
        return np.sqrt(np.einsum("...i,...i->...", d, d))

    @property
    def table_bounds(self) -> tuple[float, float]:
        """The parameter range the arc-length table covers: one period if closed, else the
        interval."""
        a, b = self.interval
        if self.closed:
            return a, a + float(self.period)  # type: ignore[arg-type]
        return a, b

    @cached_property
    def arc_table(self) -> ArcTable:
        """The curve's cumulative arc-length table (built at the first use, then kept)."""
        a, b = self.table_bounds
        return build_table(self, a, b)

    @property
    def length(self) -> float:
        """Exact arc length over the interval [m]: closed-form for constant-speed curves,
        otherwise the total of the arc-length table (about 1e-14 relative)."""
        speed = self.constant_speed
        a, b = self.interval
        if speed is not None:
            return float(speed * (b - a))
        return self.arc_table.length

    # -- arc-length inversion (used by pipescan.geometry.arclength) --------------------------

    def remaining_length(self, u: float) -> float:
        """Arc length from ``u`` (inside the interval) to the interval's end [m]."""
        speed = self.constant_speed
        b = self.interval[1]
        if speed is not None:
            return float(speed * (b - u))
        table = self.arc_table
        return table.length - float(table.s_at(self, np.asarray(u)))

    def parameter_increment(self, u: float, s: NDArray[np.float64]) -> NDArray[np.float64]:
        """Parameter increments ``du >= 0`` after arc lengths ``s >= 0`` from ``u`` (inside the
        interval), same shape as ``s``.

        On a closed curve ``s`` may wrap any number of turns; on an open one the caller has
        checked that ``s`` fits (the increment is clipped at the interval's end). Closed-form
        for constant-speed curves, else Newton on the arc-length table.
        """
        speed = self.constant_speed
        a, b = self.interval
        if speed is not None:
            du = s / speed
            return np.asarray(du if self.closed else np.minimum(du, b - u), dtype=float)
        table = self.arc_table
        length = table.length
        total = float(table.s_at(self, np.asarray(u))) + s
        if self.closed:
            turns = np.floor(total / length)
            period = float(self.period)  # type: ignore[arg-type]
            du = table.u_at(self, total - turns * length) + turns * period - u
        else:
            du = table.u_at(self, np.minimum(total, length)) - u
        return np.asarray(np.where(s == 0.0, 0.0, np.maximum(du, 0.0)), dtype=float)

    def reversed(self) -> Curve:
        """The same curve traversed backwards on the same interval."""
        return Reversed(self)


@dataclass(frozen=True)
class Reversed(Curve):
    """The same curve traversed backwards: ``Phi_r(u) = Phi(a + b - u)`` on the same ``[a, b]``.

    An open reversed curve shares the arc-length table of the curve it reverses.
    """

    curve: Curve

    @property
    def interval(self) -> tuple[float, float]:
        return self.curve.interval

    @property
    def period(self) -> float | None:
        return self.curve.period

    @property
    def nominal_speed(self) -> float:
        return self.curve.nominal_speed

    @property
    def constant_speed(self) -> float | None:
        return self.curve.constant_speed

    @property
    def length(self) -> float:
        return self.curve.length

    def _flip(self, u: ArrayLike) -> NDArray[np.float64]:
        a, b = self.curve.interval
        return a + b - _params(u)

    def point(self, u: ArrayLike) -> NDArray[np.float64]:
        return self.curve.point(self._flip(u))

    def d1(self, u: ArrayLike) -> NDArray[np.float64]:
        return -self.curve.d1(self._flip(u))

    def d2(self, u: ArrayLike) -> NDArray[np.float64]:
        return self.curve.d2(self._flip(u))

    def derivatives(
        self, u: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        p, d1, d2 = self.curve.derivatives(self._flip(u))
        return p, -d1, d2

    def remaining_length(self, u: float) -> float:
        if self.closed or self.constant_speed is not None:
            return super().remaining_length(u)
        a, b = self.interval
        inner = self.curve
        return float(inner.arc_table.s_at(inner, np.asarray(a + b - u)))

    def parameter_increment(self, u: float, s: NDArray[np.float64]) -> NDArray[np.float64]:
        if self.closed or self.constant_speed is not None:
            return super().parameter_increment(u, s)
        # Invert the forward curve from the far end, on its own table.
        a, b = self.interval
        inner = self.curve
        table = inner.arc_table
        s_end = float(table.s_at(inner, np.asarray(a + b - u)))
        u_fwd = table.u_at(inner, np.maximum(s_end - s, 0.0))
        return np.asarray(np.where(s == 0.0, 0.0, np.maximum((a + b - u_fwd) - u, 0.0)))
