"""Parametrized space curves: the narrow curve protocol and its primitives.

Every curve evaluates its position and first two derivatives with respect to its own parameter
``u`` over an array of parameters, and states the parameter interval it is defined on. The
primitives here have analytic derivatives; none of them needs to be parametrized by arc length
(that is the job of :mod:`pipescan.geometry.arclength`).

All positions are in the base frame F0 of the manipulator (``z0`` is the axis of the pipe the
manipulator is clamped around), in metres.

References
----------
Paper eq. 19 (branch weld centreline), eq. 27 (run-pipe section); ``spec/WELDS.md``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import InputError

__all__ = [
    "Curve",
    "Line",
    "CircleArc",
    "Torus",
    "TorusCircle",
    "CylinderIntersection",
    "RunPipeSection",
    "Reversed",
]

TWO_PI = 2.0 * np.pi


@runtime_checkable
class Curve(Protocol):
    """A parametrized curve ``Phi(u)`` in R^3 with analytic first and second derivatives.

    Attributes
    ----------
    interval : tuple of float
        ``(u_min, u_max)``, the parameter interval the curve is defined on.
    period : float or None
        The parameter period if ``Phi`` is periodic in ``u`` (a closed curve), else ``None``.
    nominal_speed : float
        The value of ``|Phi'(u)|`` that the ``equidistant`` spacing method assumes [m per unit
        of ``u``]: the radius for circles and the branch weld, 1 for curves parametrized by a
        length.

    A curve whose speed ``|Phi'(u)|`` is the same at every ``u`` (lines, circle arcs, torus
    circles) may also have a ``constant_speed`` attribute, that speed as a float; the arc-length
    layer then inverts it in closed form, ``u = u_start + s / constant_speed``.
    """

    @property
    def interval(self) -> tuple[float, float]: ...

    @property
    def period(self) -> float | None: ...

    @property
    def nominal_speed(self) -> float: ...

    def point(self, u: ArrayLike) -> NDArray[np.float64]:
        """Position ``Phi(u)``, shape ``u.shape + (3,)`` [m]."""
        ...

    def d1(self, u: ArrayLike) -> NDArray[np.float64]:
        """First derivative ``dPhi/du``, shape ``u.shape + (3,)``."""
        ...

    def d2(self, u: ArrayLike) -> NDArray[np.float64]:
        """Second derivative ``d2Phi/du2``, shape ``u.shape + (3,)``."""
        ...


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


def _params(u: ArrayLike) -> NDArray[np.float64]:
    arr = np.asarray(u, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise InputError("curve parameters must be finite")
    return arr


def _stack(x: ArrayLike, y: ArrayLike, z: ArrayLike) -> NDArray[np.float64]:
    x, y, z = np.broadcast_arrays(x, y, z)
    return np.stack([x, y, z], axis=-1)


@dataclass(frozen=True)
class Line:
    """Straight segment from ``start`` to ``end``, parametrized by arc length ``u``.

    The parameter interval is ``[0, length]``.

    Parameters
    ----------
    start, end : array_like, shape (3,) [m]
    """

    start: NDArray[np.float64]
    end: NDArray[np.float64]

    def __post_init__(self) -> None:
        start = _vec3("Line.start", self.start)
        end = _vec3("Line.end", self.end)
        if np.linalg.norm(end - start) < 1e-12:
            raise InputError("Line.end must differ from Line.start (zero-length line)")
        object.__setattr__(self, "start", start)
        object.__setattr__(self, "end", end)

    @property
    def length(self) -> float:
        """Length of the segment [m]."""
        return float(np.linalg.norm(self.end - self.start))

    @property
    def direction(self) -> NDArray[np.float64]:
        """Unit direction from ``start`` to ``end``, shape (3,)."""
        return (self.end - self.start) / self.length

    @property
    def interval(self) -> tuple[float, float]:
        return (0.0, self.length)

    @property
    def period(self) -> float | None:
        return None

    @property
    def nominal_speed(self) -> float:
        return 1.0

    @property
    def constant_speed(self) -> float:
        """``|Phi'(u)|``, the same at every ``u`` (1: the parameter is the arc length)."""
        return 1.0

    def point(self, u: ArrayLike) -> NDArray[np.float64]:
        u = _params(u)
        return self.start + u[..., None] * self.direction

    def d1(self, u: ArrayLike) -> NDArray[np.float64]:
        u = _params(u)
        return np.broadcast_to(self.direction, u.shape + (3,)).copy()

    def d2(self, u: ArrayLike) -> NDArray[np.float64]:
        u = _params(u)
        return np.zeros(u.shape + (3,))


@dataclass(frozen=True)
class CircleArc:
    """Circle ``centre + radius (cos u e1 + sin u e2)`` for ``u`` in ``[u0, u1]`` [rad].

    Parameters
    ----------
    centre : array_like, shape (3,) [m]
    radius : float [m]
    e1, e2 : array_like, shape (3,)
        Orthonormal in-plane axes (normalized here; ``e2`` is orthogonalized against ``e1``).
    u0, u1 : float [rad]
        The parameter interval, ``u0 < u1``.
    """

    centre: NDArray[np.float64]
    radius: float
    e1: NDArray[np.float64]
    e2: NDArray[np.float64]
    u0: float = 0.0
    u1: float = TWO_PI

    def __post_init__(self) -> None:
        object.__setattr__(self, "centre", _vec3("CircleArc.centre", self.centre))
        object.__setattr__(self, "radius", _positive("CircleArc.radius", self.radius))
        e1 = _unit("CircleArc.e1", self.e1)
        e2 = _vec3("CircleArc.e2", self.e2)
        e2 = e2 - np.dot(e2, e1) * e1
        if np.linalg.norm(e2) < 1e-9:
            raise InputError("CircleArc.e2 must not be parallel to CircleArc.e1")
        object.__setattr__(self, "e1", e1)
        object.__setattr__(self, "e2", e2 / np.linalg.norm(e2))
        if not (np.isfinite(self.u0) and np.isfinite(self.u1) and self.u0 < self.u1):
            raise InputError(f"CircleArc needs u0 < u1, got u0={self.u0!r}, u1={self.u1!r}")

    @property
    def interval(self) -> tuple[float, float]:
        return (float(self.u0), float(self.u1))

    @property
    def period(self) -> float | None:
        return TWO_PI

    @property
    def nominal_speed(self) -> float:
        return self.radius

    @property
    def constant_speed(self) -> float:
        """``|Phi'(u)|``, the same at every ``u``: the radius [m/rad]."""
        return self.radius

    def point(self, u: ArrayLike) -> NDArray[np.float64]:
        u = _params(u)[..., None]
        return self.centre + self.radius * (np.cos(u) * self.e1 + np.sin(u) * self.e2)

    def d1(self, u: ArrayLike) -> NDArray[np.float64]:
        u = _params(u)[..., None]
        return self.radius * (-np.sin(u) * self.e1 + np.cos(u) * self.e2)

    def d2(self, u: ArrayLike) -> NDArray[np.float64]:
        u = _params(u)[..., None]
        return -self.radius * (np.cos(u) * self.e1 + np.sin(u) * self.e2)


@dataclass(frozen=True)
class Torus:
    """A torus: the surface of a pipe bend.

    A point at bend angle ``theta`` and tube azimuth ``alpha`` is
    ``centre + (bend_radius + tube_radius cos alpha) (cos theta e1 + sin theta e2)
    + tube_radius sin alpha e3``. ``alpha = 0`` is the extrados (away from the bend centre).

    Parameters
    ----------
    centre : array_like, shape (3,) [m]
        The bend centre.
    e1, e2 : array_like, shape (3,)
        Orthonormal axes of the bend plane; ``e1`` points from the bend centre to the tube
        centreline at ``theta = 0``, ``e2`` is the direction the bend turns towards.
    e3 : array_like, shape (3,)
        Unit normal of the bend plane (either sign; it fixes the sense of ``alpha``).
    bend_radius, tube_radius : float [m]
        Radius of the tube centreline about the bend centre, and of the tube;
        ``bend_radius > tube_radius``.
    """

    centre: NDArray[np.float64]
    e1: NDArray[np.float64]
    e2: NDArray[np.float64]
    e3: NDArray[np.float64]
    bend_radius: float
    tube_radius: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "centre", _vec3("Torus.centre", self.centre))
        e1 = _unit("Torus.e1", self.e1)
        e2 = _unit("Torus.e2", self.e2)
        e3 = _unit("Torus.e3", self.e3)
        basis = np.stack([e1, e2, e3])
        if np.max(np.abs(basis @ basis.T - np.eye(3))) > 1e-9:
            raise InputError("Torus.e1, e2, e3 must be mutually orthogonal")
        object.__setattr__(self, "e1", e1)
        object.__setattr__(self, "e2", e2)
        object.__setattr__(self, "e3", e3)
        rb = _positive("Torus.bend_radius", self.bend_radius)
        rt = _positive("Torus.tube_radius", self.tube_radius)
        if rb <= rt:
            raise InputError(f"Torus.bend_radius must exceed tube_radius, got {rb!r} <= {rt!r}")
        object.__setattr__(self, "bend_radius", rb)
        object.__setattr__(self, "tube_radius", rt)

    def point(self, theta: ArrayLike, alpha: ArrayLike) -> NDArray[np.float64]:
        """Surface point at bend angle ``theta``, tube azimuth ``alpha`` [rad], shape (..., 3)."""
        theta, alpha = np.broadcast_arrays(_params(theta), _params(alpha))
        theta, alpha = theta[..., None], alpha[..., None]
        ring = self.bend_radius + self.tube_radius * np.cos(alpha)
        return (
            self.centre
            + ring * (np.cos(theta) * self.e1 + np.sin(theta) * self.e2)
            + self.tube_radius * np.sin(alpha) * self.e3
        )

    def outward_normal(self, theta: ArrayLike, alpha: ArrayLike) -> NDArray[np.float64]:
        """Unit outward normal at ``(theta, alpha)``, shape (..., 3)."""
        theta, alpha = np.broadcast_arrays(_params(theta), _params(alpha))
        theta, alpha = theta[..., None], alpha[..., None]
        return (
            np.cos(alpha) * (np.cos(theta) * self.e1 + np.sin(theta) * self.e2)
            + np.sin(alpha) * self.e3
        )


@dataclass(frozen=True)
class TorusCircle:
    """Circle of constant tube azimuth ``alpha`` on a :class:`Torus`, parameter ``theta``.

    Its radius is ``bend_radius + tube_radius cos(alpha)``; ``theta`` runs over
    ``[theta0, theta1]``.
    """

    torus: Torus
    alpha: float
    theta0: float
    theta1: float

    def __post_init__(self) -> None:
        if not (np.isfinite(self.alpha) and np.isfinite(self.theta0) and np.isfinite(self.theta1)):
            raise InputError("TorusCircle.alpha, theta0 and theta1 must be finite")
        if not self.theta0 < self.theta1:
            raise InputError(
                f"TorusCircle needs theta0 < theta1, got {self.theta0!r}, {self.theta1!r}"
            )

    @property
    def radius(self) -> float:
        """Radius of the circle about the bend axis [m]."""
        return self.torus.bend_radius + self.torus.tube_radius * float(np.cos(self.alpha))

    @property
    def interval(self) -> tuple[float, float]:
        return (float(self.theta0), float(self.theta1))

    @property
    def period(self) -> float | None:
        return TWO_PI

    @property
    def nominal_speed(self) -> float:
        return self.radius

    @property
    def constant_speed(self) -> float:
        """``|Phi'(u)|``, the same at every ``u``: the circle's radius [m/rad]."""
        return self.radius

    def point(self, u: ArrayLike) -> NDArray[np.float64]:
        u = _params(u)
        return self.torus.point(u, np.full_like(u, self.alpha))

    def d1(self, u: ArrayLike) -> NDArray[np.float64]:
        u = _params(u)[..., None]
        t = self.torus
        return self.radius * (-np.sin(u) * t.e1 + np.cos(u) * t.e2)

    def d2(self, u: ArrayLike) -> NDArray[np.float64]:
        u = _params(u)[..., None]
        t = self.torus
        return -self.radius * (np.cos(u) * t.e1 + np.sin(u) * t.e2)


def _check_pipes(r1: float, r2: float, z0k: float, gamma: float, owner: str) -> None:
    _positive(f"{owner}.r1", r1)
    _positive(f"{owner}.r2", r2)
    if not (np.isfinite(z0k) and np.isfinite(gamma)):
        raise InputError(f"{owner}.z0k and {owner}.gamma must be finite")
    if r1 >= r2:
        kind = "an equal tee (r1 = r2) has a kinked centreline" if r1 == r2 else "r1 > r2"
        raise InputError(
            f"{owner} needs r1 < r2 (branch pipe thinner than the run pipe), got "
            f"r1={r1!r}, r2={r2!r}: {kind} and is not supported"
        )


@dataclass(frozen=True)
class CylinderIntersection:
    """Centreline of a branch weld: the intersection of two perpendicular cylinders (eq. 19).

    ``Phi(u) = [r1 cos(u + gamma), r1 sin(u + gamma), z0k + sqrt(r2^2 - r1^2 cos(u)^2)]``,
    ``u`` in ``[0, 2 pi]``, periodic. ``r1`` is the branch pipe (axis ``z0``), ``r2`` the run pipe
    (axis along ``Rz(gamma) y0``, crossing ``z0`` at ``Z = z0k``). Requires ``r1 < r2``.

    References
    ----------
    Paper eq. 19 (written there with ``sin``; the same curve).
    """

    r1: float
    r2: float
    z0k: float
    gamma: float = 0.0

    def __post_init__(self) -> None:
        _check_pipes(self.r1, self.r2, self.z0k, self.gamma, "CylinderIntersection")

    @property
    def interval(self) -> tuple[float, float]:
        return (0.0, TWO_PI)

    @property
    def period(self) -> float | None:
        return TWO_PI

    @property
    def nominal_speed(self) -> float:
        return float(self.r1)

    def _w(self, u: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.sqrt(self.r2**2 - (self.r1 * np.cos(u)) ** 2)

    def point(self, u: ArrayLike) -> NDArray[np.float64]:
        u = _params(u)
        a = u + self.gamma
        return _stack(self.r1 * np.cos(a), self.r1 * np.sin(a), self.z0k + self._w(u))

    def d1(self, u: ArrayLike) -> NDArray[np.float64]:
        u = _params(u)
        a = u + self.gamma
        dz = 0.5 * self.r1**2 * np.sin(2.0 * u) / self._w(u)
        return _stack(-self.r1 * np.sin(a), self.r1 * np.cos(a), dz)

    def d2(self, u: ArrayLike) -> NDArray[np.float64]:
        u = _params(u)
        a = u + self.gamma
        w = self._w(u)
        dz = 0.5 * self.r1**2 * np.sin(2.0 * u) / w
        ddz = (self.r1**2 * np.cos(2.0 * u) - dz**2) / w
        return _stack(-self.r1 * np.cos(a), -self.r1 * np.sin(a), ddz)


@dataclass(frozen=True)
class RunPipeSection:
    """Section of the run pipe in the vertical plane through ``z0`` at azimuth ``azimuth + gamma``.

    Parametrized by the radial distance ``r`` from ``z0`` (not the paper's ellipse angle, which
    degenerates at ``cos(azimuth) = 0``)::

        Phi(r) = [r cos(azimuth + gamma), r sin(azimuth + gamma),
                  z0k + sqrt(r2^2 - r^2 cos^2(azimuth))]

    At ``cos(azimuth) = 0`` this is exactly a horizontal straight line. The section turns
    vertical at the side of the run pipe, ``r = r2 / |cos(azimuth)|``; ``r_end`` must stay inside.

    Parameters
    ----------
    r2, z0k, gamma : float [m, m, rad]
        Run pipe radius, height of its axis on ``z0``, and its turn about ``z0``.
    azimuth : float [rad]
        The weld parameter ``u`` of the section's foot on the branch weld.
    r_start, r_end : float [m]
        Parameter interval, ``0 <= r_start < r_end < r2 / |cos(azimuth)|``.

    References
    ----------
    Paper eq. 27 (ellipse with semi-axes ``r2`` and ``r2 / |cos u|``).
    """

    r2: float
    z0k: float
    gamma: float
    azimuth: float
    r_start: float
    r_end: float

    def __post_init__(self) -> None:
        _positive("RunPipeSection.r2", self.r2)
        for name in ("z0k", "gamma", "azimuth", "r_start", "r_end"):
            if not np.isfinite(getattr(self, name)):
                raise InputError(f"RunPipeSection.{name} must be finite")
        if not 0.0 <= self.r_start < self.r_end:
            raise InputError(
                f"RunPipeSection needs 0 <= r_start < r_end, got {self.r_start!r}, {self.r_end!r}"
            )
        if self.r_end >= self.side_radius:
            raise InputError(
                f"RunPipeSection.r_end={self.r_end!r} m reaches the side of the run pipe "
                f"(r = r2/|cos u| = {self.side_radius:.6g} m at u={self.azimuth!r})"
            )

    @property
    def side_radius(self) -> float:
        """Where the section turns vertical, ``r = r2 / |cos(azimuth)|`` [m] (inf if 0)."""
        c = abs(float(np.cos(self.azimuth)))
        return float(self.r2 / c) if c > 0.0 else float("inf")

    @property
    def interval(self) -> tuple[float, float]:
        return (float(self.r_start), float(self.r_end))

    @property
    def period(self) -> float | None:
        return None

    @property
    def nominal_speed(self) -> float:
        return 1.0

    def _k(self) -> float:
        return float(np.cos(self.azimuth)) ** 2

    def point(self, u: ArrayLike) -> NDArray[np.float64]:
        r = _params(u)
        a = self.azimuth + self.gamma
        z = self.z0k + np.sqrt(self.r2**2 - r**2 * self._k())
        return _stack(r * np.cos(a), r * np.sin(a), z)

    def d1(self, u: ArrayLike) -> NDArray[np.float64]:
        r = _params(u)
        a = self.azimuth + self.gamma
        k = self._k()
        w = np.sqrt(self.r2**2 - r**2 * k)
        return _stack(np.full_like(r, np.cos(a)), np.full_like(r, np.sin(a)), -r * k / w)

    def d2(self, u: ArrayLike) -> NDArray[np.float64]:
        r = _params(u)
        k = self._k()
        w = np.sqrt(self.r2**2 - r**2 * k)
        zero = np.zeros_like(r)
        return _stack(zero, zero, -k * self.r2**2 / w**3)


@dataclass(frozen=True)
class Reversed:
    """The same curve traversed backwards: ``Phi_r(u) = Phi(a + b - u)`` on the same ``[a, b]``."""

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
        """The reversed curve's ``constant_speed`` (None if it has none)."""
        speed = getattr(self.curve, "constant_speed", None)
        return None if speed is None else float(speed)

    def _flip(self, u: ArrayLike) -> NDArray[np.float64]:
        a, b = self.curve.interval
        return a + b - _params(u)

    def point(self, u: ArrayLike) -> NDArray[np.float64]:
        return self.curve.point(self._flip(u))

    def d1(self, u: ArrayLike) -> NDArray[np.float64]:
        return -self.curve.d1(self._flip(u))

    def d2(self, u: ArrayLike) -> NDArray[np.float64]:
        return self.curve.d2(self._flip(u))
