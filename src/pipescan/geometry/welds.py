"""The four weld types: parameters, part surfaces, centrelines, sweep and offset curves.

Every weld is a frozen, validated dataclass with the same face:

- ``centreline``: the weld centreline as a :class:`~pipescan.geometry.curves.Curve` whose
  parameter is the *weld parameter* ``w`` of ``spec/WELDS.md`` (the base-frame azimuth for the
  circumferential,
  elbow and branch welds, the height ``Z`` for the longitudinal seam);
- ``sides``: the :class:`Side` values a scan may take;
- ``surface(side)``: the part surface on that side (signed distance, inward normal);
- ``sweep_curve(side, foot, v0, v1)``: the sweep curve leaving the weld at weld parameter
  ``foot``, from offset ``v0`` to offset ``v1`` (distances along the sweep curve, exact);
- ``offset_curve(side, v, w0, w1)``: the points at offset ``v`` for weld parameters in
  ``[w0, w1]``; its own parameter *is* the weld parameter;
- ``meshes(side=None, extent=...)``: grids of the pipes for plotting.

All positions are in the base frame F0 (``z0`` = axis of the clamped pipe), in metres; angles
in radians. See ``docs/welds.md`` for the frames of each weld.

References
----------
Paper eq. 19 (branch weld centreline), eq. 27 (run-pipe section); ``spec/WELDS.md``.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from typing import ClassVar, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import special
from scipy.interpolate import make_interp_spline

from pipescan.errors import ConfigError, InputError
from pipescan.geometry.curves import (
    CircleArc,
    Curve,
    CylinderIntersection,
    Line,
    Reversed,
    RunPipeSection,
    Torus,
    TorusCircle,
    _params,
    _stack,
)

__all__ = [
    "Side",
    "Weld",
    "CircumferentialWeld",
    "LongitudinalWeld",
    "ElbowWeld",
    "BranchWeld",
    "CylinderSurface",
    "TorusSurface",
    "AxialLine",
    "ShiftedCurve",
    "TorusOffsetCurve",
    "CylinderSplineCurve",
    "Sweep",
    "Mesh",
    "WELD_TYPES",
]

TWO_PI = 2.0 * np.pi
Z0 = np.array([0.0, 0.0, 1.0])

#: A plotting grid: ``(label, X, Y, Z)`` with ``X, Y, Z`` of one shape ``(n, m)`` [m].
Mesh = tuple[str, NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]


class Side(enum.Enum):
    """The side of a weld a scan runs on (the config's ``scan.side`` words)."""

    ABOVE = "above"
    BELOW = "below"
    CCW = "ccw"
    CW = "cw"
    PIPE = "pipe"
    ELBOW = "elbow"
    RUN = "run"
    BRANCH = "branch"


# --------------------------------------------------------------------------------------------
# Small validation helpers
# --------------------------------------------------------------------------------------------


def _check_finite(key: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float | np.floating | np.integer):
        raise ConfigError(key, f"must be a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ConfigError(key, f"must be finite, got {value!r}")
    return v


def _check_positive(key: str, value: object, unit: str = "m") -> float:
    v = _check_finite(key, value)
    if v <= 0.0:
        raise ConfigError(key, f"must be > 0 {unit}, got {v!r}")
    return v


def _check_range(w0: float, w1: float, owner: str) -> tuple[float, float]:
    w0, w1 = float(w0), float(w1)
    if not (math.isfinite(w0) and math.isfinite(w1) and w0 < w1):
        raise InputError(f"{owner} needs finite weld parameters w0 < w1, got {w0!r}, {w1!r}")
    return w0, w1


def _check_offsets(v0: float, v1: float, owner: str) -> tuple[float, float]:
    v0, v1 = float(v0), float(v1)
    if not (math.isfinite(v0) and math.isfinite(v1) and v0 >= 0.0 and v1 >= 0.0 and v0 != v1):
        raise InputError(
            f"{owner} needs finite offsets v0, v1 >= 0 with v0 != v1, got {v0!r}, {v1!r}"
        )
    return v0, v1


def _angle_interval_max_abs_cos(w0: float, w1: float) -> float:
    """``max |cos w|`` over ``[w0, w1]`` (1 if the interval holds a multiple of pi)."""
    k = math.ceil(w0 / math.pi)
    if k * math.pi <= w1:
        return 1.0
    return max(abs(math.cos(w0)), abs(math.cos(w1)))


def _angle_interval_min_cos(a0: float, a1: float) -> float:
    """``min cos a`` over ``[a0, a1]`` (-1 if the interval holds an odd multiple of pi)."""
    k = math.ceil((a0 - math.pi) / TWO_PI)
    if math.pi + k * TWO_PI <= a1:
        return -1.0
    return min(math.cos(a0), math.cos(a1))


def _unit_derivatives(
    m: NDArray[np.float64], m1: NDArray[np.float64], m2: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """``f = m / |m|`` and its first two derivatives along a curve, from those of ``m``.

    With ``r = |m|``: ``r' = f.m'``, ``r'' = (m'.m' + m.m'' - r'^2) / r``,
    ``f' = (m' - f r') / r``, ``f'' = (m'' - 2 f' r' - f r'') / r``. Shapes ``(..., 3)``.
    """
    with np.errstate(invalid="ignore", divide="ignore"):
        r = np.sqrt(np.einsum("...i,...i->...", m, m))[..., None]
        f = m / r
        r1 = np.einsum("...i,...i->...", f, m1)[..., None]
        r2 = (
            np.einsum("...i,...i->...", m1, m1)[..., None]
            + np.einsum("...i,...i->...", m, m2)[..., None]
            - r1 * r1
        ) / r
        f1 = (m1 - f * r1) / r
        f2 = (m2 - 2.0 * f1 * r1 - f * r2) / r
    return f, f1, f2


# --------------------------------------------------------------------------------------------
# Surfaces
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class CylinderSurface:
    """Outer surface of a pipe: the cylinder of ``radius`` about the line ``origin + t axis``.

    The whole infinite cylinder; the part of it that a pipe junction hides (inside the other
    pipe) is not excluded. On the axis itself the normal is undefined (NaN).

    Parameters
    ----------
    radius : float [m]
    origin : array_like, shape (3,) [m]
        A point of the axis.
    axis : array_like, shape (3,)
        Direction of the axis (normalized here).
    """

    radius: float
    origin: NDArray[np.float64] = field(default_factory=lambda: np.zeros(3))
    axis: NDArray[np.float64] = field(default_factory=lambda: Z0.copy())

    def __post_init__(self) -> None:
        if not (math.isfinite(self.radius) and self.radius > 0.0):
            raise InputError(f"CylinderSurface.radius must be > 0, got {self.radius!r}")
        origin = np.asarray(self.origin, dtype=float).reshape(3)
        axis = np.asarray(self.axis, dtype=float).reshape(3)
        norm = float(np.linalg.norm(axis))
        if not (np.all(np.isfinite(origin)) and math.isfinite(norm) and norm > 1e-12):
            raise InputError("CylinderSurface needs a finite origin and a non-zero axis")
        object.__setattr__(self, "radius", float(self.radius))
        object.__setattr__(self, "origin", origin)
        object.__setattr__(self, "axis", axis / norm)

    def _perp(self, points: ArrayLike) -> NDArray[np.float64]:
        p = np.asarray(points, dtype=float) - self.origin
        return p - (p @ self.axis)[..., None] * self.axis

    def distance(self, points: ArrayLike) -> NDArray[np.float64]:
        """Signed distance from the cylinder, positive outside [m].

        Parameters
        ----------
        points : array_like, shape (..., 3) [m]

        Returns
        -------
        ndarray, shape (...)
        """
        return np.linalg.norm(self._perp(points), axis=-1) - self.radius

    def inward_normal(self, points: ArrayLike) -> NDArray[np.float64]:
        """Unit normal pointing into the pipe wall (towards the axis), shape (..., 3)."""
        perp = self._perp(points)
        with np.errstate(invalid="ignore", divide="ignore"):
            return -perp / np.linalg.norm(perp, axis=-1, keepdims=True)

    def inward_normal_derivatives(
        self, points: ArrayLike, d1: ArrayLike, d2: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Inward normal ``n`` along a curve and its derivatives ``n'``, ``n''``.

        Parameters
        ----------
        points, d1, d2 : array_like, shape (..., 3)
            Curve points ``Phi(u)`` [m] and their derivatives ``Phi'(u)``, ``Phi''(u)``.

        Returns
        -------
        n, dn, ddn : ndarray, shape (..., 3)
            ``n(Phi(u))`` and its first and second derivatives in ``u`` (analytic).
        """
        a = self.axis
        m1 = np.asarray(d1, dtype=float)
        m2 = np.asarray(d2, dtype=float)
        m1 = m1 - (m1 @ a)[..., None] * a
        m2 = m2 - (m2 @ a)[..., None] * a
        f, f1, f2 = _unit_derivatives(self._perp(points), m1, m2)
        return -f, -f1, -f2


@dataclass(frozen=True)
class TorusSurface:
    """Outer surface of a pipe bend: the whole torus of :class:`~pipescan.geometry.curves.Torus`.

    Distances are measured to the full torus (every bend angle), not only to the elbow's
    ``[0, bend_angle]`` part.
    """

    torus: Torus

    def _local(self, points: ArrayLike) -> tuple[NDArray[np.float64], ...]:
        q = np.asarray(points, dtype=float) - self.torus.centre
        x1, x2, x3 = q @ self.torus.e1, q @ self.torus.e2, q @ self.torus.e3
        rho = np.hypot(x1, x2)
        return x1, x2, x3, rho

    def distance(self, points: ArrayLike) -> NDArray[np.float64]:
        """Signed distance from the torus, positive outside the tube [m], shape (...)."""
        _, _, x3, rho = self._local(points)
        return np.hypot(rho - self.torus.bend_radius, x3) - self.torus.tube_radius

    def inward_normal(self, points: ArrayLike) -> NDArray[np.float64]:
        """Unit normal pointing into the tube (towards its centreline circle), shape (..., 3)."""
        x1, x2, x3, rho = self._local(points)
        t = self.torus
        with np.errstate(invalid="ignore", divide="ignore"):
            radial = (rho - t.bend_radius) / rho
            g = (
                (radial * x1)[..., None] * t.e1
                + (radial * x2)[..., None] * t.e2
                + x3[..., None] * t.e3
            )
            return -g / np.linalg.norm(g, axis=-1, keepdims=True)

    def inward_normal_derivatives(
        self, points: ArrayLike, d1: ArrayLike, d2: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Inward normal ``n`` along a curve and its derivatives ``n'``, ``n''``.

        The outward normal is the direction of ``q - R_b w_hat`` (``q`` the point relative to
        the bend centre, ``w_hat`` the unit projection of ``q`` onto the bend plane).

        Parameters
        ----------
        points, d1, d2 : array_like, shape (..., 3)
            Curve points ``Phi(u)`` [m] and their derivatives ``Phi'(u)``, ``Phi''(u)``.

        Returns
        -------
        n, dn, ddn : ndarray, shape (..., 3)
            ``n(Phi(u))`` and its first and second derivatives in ``u`` (analytic).
        """
        t = self.torus
        e3 = t.e3
        q = np.asarray(points, dtype=float) - t.centre
        q1 = np.asarray(d1, dtype=float)
        q2 = np.asarray(d2, dtype=float)
        w, w1, w2 = (x - (x @ e3)[..., None] * e3 for x in (q, q1, q2))
        h, h1, h2 = _unit_derivatives(w, w1, w2)
        rb = t.bend_radius
        f, f1, f2 = _unit_derivatives(q - rb * h, q1 - rb * h1, q2 - rb * h2)
        return -f, -f1, -f2


# --------------------------------------------------------------------------------------------
# Curves of our own (their parameter is the weld parameter)
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class AxialLine:
    """The line ``(x, y, Z)`` parallel to ``z0``, parametrized by its height ``Z`` in ``[z0, z1]``.

    Parameters
    ----------
    x, y : float [m]
    z0, z1 : float [m]
        ``z0 < z1``.
    """

    x: float
    y: float
    z0: float
    z1: float

    def __post_init__(self) -> None:
        _check_range(self.z0, self.z1, "AxialLine")

    @property
    def interval(self) -> tuple[float, float]:
        return (float(self.z0), float(self.z1))

    @property
    def period(self) -> float | None:
        return None

    @property
    def nominal_speed(self) -> float:
        return 1.0

    @property
    def constant_speed(self) -> float:
        """``|Phi'(u)|``, the same at every ``u`` (1: the parameter is the height)."""
        return 1.0

    @property
    def length(self) -> float:
        """Length of the segment [m]."""
        return float(self.z1 - self.z0)

    def point(self, u: ArrayLike) -> NDArray[np.float64]:
        z = _params(u)
        return _stack(self.x, self.y, z)

    def d1(self, u: ArrayLike) -> NDArray[np.float64]:
        z = _params(u)
        return np.broadcast_to(Z0, z.shape + (3,)).copy()

    def d2(self, u: ArrayLike) -> NDArray[np.float64]:
        z = _params(u)
        return np.zeros(z.shape + (3,))


@dataclass(frozen=True)
class ShiftedCurve:
    """``base.point(w) + shift`` for ``w`` in ``[w0, w1]`` (a translated copy of a curve)."""

    base: Curve
    shift: NDArray[np.float64]
    w0: float
    w1: float

    def __post_init__(self) -> None:
        _check_range(self.w0, self.w1, "ShiftedCurve")
        object.__setattr__(self, "shift", np.asarray(self.shift, dtype=float).reshape(3))

    @property
    def interval(self) -> tuple[float, float]:
        return (float(self.w0), float(self.w1))

    @property
    def period(self) -> float | None:
        return None

    @property
    def nominal_speed(self) -> float:
        return self.base.nominal_speed

    def point(self, u: ArrayLike) -> NDArray[np.float64]:
        return self.base.point(u) + self.shift

    def d1(self, u: ArrayLike) -> NDArray[np.float64]:
        return self.base.d1(u)

    def d2(self, u: ArrayLike) -> NDArray[np.float64]:
        return self.base.d2(u)


@dataclass(frozen=True)
class TorusOffsetCurve:
    """Points of a torus at arc distance ``v`` from its circle ``theta = 0``, along torus circles.

    With tube azimuth ``alpha = w + alpha_shift`` (``w`` the weld parameter), the point is the
    torus point at bend angle ``theta(w) = v / (R_b + R cos alpha)``: a closed-form curve, not
    planar, with analytic derivatives by the chain rule.

    Parameters
    ----------
    torus : Torus
    v : float [m]
        Arc distance along the torus circles from ``theta = 0``, ``>= 0``.
    alpha_shift : float [rad]
        ``alpha - w``.
    w0, w1 : float [rad]
        Parameter interval.
    """

    torus: Torus
    v: float
    alpha_shift: float
    w0: float
    w1: float

    def __post_init__(self) -> None:
        _check_range(self.w0, self.w1, "TorusOffsetCurve")
        if not (math.isfinite(self.v) and self.v >= 0.0):
            raise InputError(f"TorusOffsetCurve.v must be >= 0, got {self.v!r}")

    @property
    def interval(self) -> tuple[float, float]:
        return (float(self.w0), float(self.w1))

    @property
    def period(self) -> float | None:
        return None

    @property
    def nominal_speed(self) -> float:
        return self.torus.tube_radius

    def _parts(self, u: ArrayLike) -> tuple[NDArray[np.float64], ...]:
        t = self.torus
        a = _params(u) + self.alpha_shift
        ca, sa = np.cos(a), np.sin(a)
        ring = t.bend_radius + t.tube_radius * ca
        theta = self.v / ring
        dtheta = self.v * t.tube_radius * sa / ring**2
        ddtheta = self.v * t.tube_radius * (ca / ring**2 + 2.0 * t.tube_radius * sa**2 / ring**3)
        return a, ca, sa, ring, theta, dtheta, ddtheta

    def point(self, u: ArrayLike) -> NDArray[np.float64]:
        a, *_, theta, _, _ = self._parts(u)
        return self.torus.point(theta, a)

    def d1(self, u: ArrayLike) -> NDArray[np.float64]:
        t = self.torus
        _, ca, sa, ring, theta, dth, _ = self._parts(u)
        e = np.cos(theta)[..., None] * t.e1 + np.sin(theta)[..., None] * t.e2
        f = -np.sin(theta)[..., None] * t.e1 + np.cos(theta)[..., None] * t.e2
        p_theta = ring[..., None] * f
        p_alpha = -t.tube_radius * sa[..., None] * e + t.tube_radius * ca[..., None] * t.e3
        return p_theta * dth[..., None] + p_alpha

    def d2(self, u: ArrayLike) -> NDArray[np.float64]:
        t = self.torus
        _, ca, sa, ring, theta, dth, ddth = self._parts(u)
        e = np.cos(theta)[..., None] * t.e1 + np.sin(theta)[..., None] * t.e2
        f = -np.sin(theta)[..., None] * t.e1 + np.cos(theta)[..., None] * t.e2
        rt = t.tube_radius
        p_theta = ring[..., None] * f
        p_tt = -ring[..., None] * e
        p_ta = -rt * sa[..., None] * f
        p_aa = -rt * ca[..., None] * e - rt * sa[..., None] * t.e3
        dth, ddth = dth[..., None], ddth[..., None]
        return p_tt * dth**2 + 2.0 * p_ta * dth + p_aa + p_theta * ddth


@dataclass(frozen=True, eq=False)
class CylinderSplineCurve:
    """A curve on a cylinder given by smooth splines of its cylinder coordinates.

    ``P(w) = origin + t(w) axis + radius (cos b(w) e1 + sin b(w) e2)`` where ``t`` (axial position
    [m]) and ``b`` (angle about the axis [rad]) are interpolating splines of degree 5 in the
    parameter ``w``. Every point lies on the cylinder exactly (to rounding); derivatives are
    analytic (chain rule on the spline derivatives).

    Parameters
    ----------
    radius : float [m]
    origin, axis, e1, e2 : ndarray, shape (3,)
        A point on the axis, the unit axis and two unit vectors completing an orthonormal frame.
    nodes : ndarray, shape (n,)
        Increasing parameter values (``n >= 6``); the interval is ``[nodes[0], nodes[-1]]``.
    t_nodes, b_nodes : ndarray, shape (n,)
        Axial positions [m] and angles [rad] at the nodes.
    """

    radius: float
    origin: NDArray[np.float64]
    axis: NDArray[np.float64]
    e1: NDArray[np.float64]
    e2: NDArray[np.float64]
    nodes: NDArray[np.float64]
    t_nodes: NDArray[np.float64]
    b_nodes: NDArray[np.float64]

    def __post_init__(self) -> None:
        nodes = np.asarray(self.nodes, dtype=float)
        if nodes.ndim != 1 or nodes.size < 6 or np.any(np.diff(nodes) <= 0.0):
            raise InputError("CylinderSplineCurve needs >= 6 strictly increasing nodes")
        spl = make_interp_spline(nodes, np.stack([self.t_nodes, self.b_nodes], axis=-1), k=5)
        object.__setattr__(self, "_spl", (spl, spl.derivative(1), spl.derivative(2)))

    @property
    def interval(self) -> tuple[float, float]:
        return (float(self.nodes[0]), float(self.nodes[-1]))

    @property
    def period(self) -> float | None:
        return None

    @property
    def nominal_speed(self) -> float:
        return self.radius

    def _eval(self, u: ArrayLike, order: int) -> NDArray[np.float64]:
        u = _params(u)
        return self._spl[order](u)  # type: ignore[attr-defined, no-any-return]

    def _radial(self, b: NDArray[np.float64]) -> tuple[NDArray[np.float64], ...]:
        c, s = np.cos(b)[..., None], np.sin(b)[..., None]
        return c * self.e1 + s * self.e2, -s * self.e1 + c * self.e2

    def point(self, u: ArrayLike) -> NDArray[np.float64]:
        tb = self._eval(u, 0)
        radial, _ = self._radial(tb[..., 1])
        return self.origin + tb[..., 0:1] * self.axis + self.radius * radial

    def d1(self, u: ArrayLike) -> NDArray[np.float64]:
        tb, d = self._eval(u, 0), self._eval(u, 1)
        _, tangent = self._radial(tb[..., 1])
        return d[..., 0:1] * self.axis + self.radius * d[..., 1:2] * tangent

    def d2(self, u: ArrayLike) -> NDArray[np.float64]:
        tb, d, dd = self._eval(u, 0), self._eval(u, 1), self._eval(u, 2)
        radial, tangent = self._radial(tb[..., 1])
        return (
            dd[..., 0:1] * self.axis
            + self.radius * dd[..., 1:2] * tangent
            - self.radius * d[..., 1:2] ** 2 * radial
        )


# --------------------------------------------------------------------------------------------
# Sweeps: a curve plus the map from its parameter to the offset v
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class _AffineOffset:
    """``v = v_start + scale (p - p_start)``."""

    v_start: float
    scale: float
    p_start: float

    def __call__(self, p: ArrayLike) -> NDArray[np.float64]:
        return self.v_start + self.scale * (np.asarray(p, dtype=float) - self.p_start)


@dataclass(frozen=True)
class _ArcOffset:
    """``v = v_start + arc length of the curve from its interval start to p``."""

    curve: Curve
    v_start: float

    def __call__(self, p: ArrayLike) -> NDArray[np.float64]:
        from pipescan.geometry.arclength import arc_length

        p = np.asarray(p, dtype=float)
        a = self.curve.interval[0]
        s = np.asarray(arc_length(self.curve, np.full_like(p, a), p), dtype=float)
        return self.v_start + s


@dataclass(frozen=True)
class _FlippedOffset:
    """The offset map of a reversed curve: ``v(p) = v_fwd(a + b - p)``."""

    forward: Callable[[ArrayLike], NDArray[np.float64]]
    a: float
    b: float

    def __call__(self, p: ArrayLike) -> NDArray[np.float64]:
        return self.forward(self.a + self.b - np.asarray(p, dtype=float))


@dataclass(frozen=True)
class Sweep:
    """A sweep curve with the map from its parameter to the offset ``v`` from the weld.

    Attributes
    ----------
    curve : Curve
        Runs from offset ``v0`` (at the start of its interval) to ``v1``.
    foot : float
        Weld parameter of the sweep's foot.
    v0, v1 : float [m]
    offset : callable
        ``offset(param) -> v`` [m], the distance along the sweep curve from the weld.
    length : float [m]
        ``|v1 - v0|``.
    """

    curve: Curve
    foot: float
    v0: float
    v1: float
    offset: Callable[[ArrayLike], NDArray[np.float64]]

    @property
    def length(self) -> float:
        return abs(self.v1 - self.v0)


def _oriented(
    curve: Curve,
    offset: Callable[[ArrayLike], NDArray[np.float64]],
    foot: float,
    v0: float,
    v1: float,
) -> Sweep:
    """``curve`` runs from ``min(v0, v1)`` to ``max``; reverse it if ``v0 > v1``."""
    if v0 < v1:
        return Sweep(curve, foot, v0, v1, offset)
    a, b = curve.interval
    return Sweep(Reversed(curve), foot, v0, v1, _FlippedOffset(offset, a, b))


# --------------------------------------------------------------------------------------------
# The welds
# --------------------------------------------------------------------------------------------


@runtime_checkable
class Weld(Protocol):
    """What every weld type offers (see the module docstring and ``docs/welds.md``).

    Attributes
    ----------
    weld_type : str
        The config's ``weld.type`` word.
    sides : tuple of Side
        The sides a scan may take; the first is the default.
    """

    weld_type: ClassVar[str]
    sides: ClassVar[tuple[Side, ...]]

    @property
    def centreline(self) -> Curve:
        """The weld centreline; its parameter is the weld parameter ``w``."""
        ...

    @property
    def closed(self) -> bool:
        """Whether the weld is a closed loop (weld parameter periodic with period ``2 pi``)."""
        ...

    @property
    def default_start(self) -> float:
        """Weld parameter of the first foot when ``scan.start_angle`` is not given."""
        ...

    def max_span(self, start: float) -> float:
        """Largest ``scan.span`` from ``start``: one turn [rad], or the rest of the seam [m]."""
        ...

    def check_side(self, side: Side | str) -> Side:
        """The :class:`Side` named by ``side``, else ``ConfigError('scan.side')``."""
        ...

    def check_start(self, start: float) -> None:
        """``ConfigError('scan.start_angle')`` if ``start`` is not a weld parameter on the weld."""
        ...

    def weld_arc_length(self, w0: float, w: ArrayLike) -> NDArray[np.float64]:
        """Arc length along the centreline from ``w0`` to each ``w``, shape ``w.shape`` [m]."""
        ...

    def surface(self, side: Side) -> CylinderSurface | TorusSurface:
        """The part surface on ``side`` (signed distance, inward normal)."""
        ...

    def sweep(self, side: Side, foot: float, v0: float, v1: float) -> Sweep:
        """Sweep curve at weld parameter ``foot`` from offset ``v0`` to ``v1`` [m], with its
        parameter-to-offset map; ``v0 > v1`` runs back towards the weld."""
        ...

    def sweep_curve(self, side: Side, foot: float, v0: float, v1: float) -> Curve:
        """``sweep(side, foot, v0, v1).curve``."""
        ...

    def offset_curve(self, side: Side, v: float, w0: float, w1: float) -> Curve:
        """Points at offset ``v`` [m] for weld parameters ``w0 <= w <= w1`` (parameter ``w``)."""
        ...

    def check_extent(self, side: Side, v: float, w0: float, w1: float, key: str) -> None:
        """``ConfigError(key)`` if offset ``v`` leaves the part somewhere in ``[w0, w1]``."""
        ...

    def meshes(self, side: Side | None = None, extent: float = 0.15) -> list[Mesh]:
        """Grids ``(label, X, Y, Z)`` of the pipes near the weld (``extent`` [m]) for plotting."""
        ...

    def clearance(self, points: ArrayLike) -> NDArray[np.float64]:
        """Signed distance of points from the part (the pipes as solids), positive outside [m]."""
        ...


class _WeldBase:
    """Shared behaviour of the four weld types."""

    weld_type: ClassVar[str]
    sides: ClassVar[tuple[Side, ...]]

    def check_side(self, side: Side | str) -> Side:
        try:
            s = Side(side)
        except ValueError:
            s = None
        if s is None or s not in self.sides:
            valid = ", ".join(repr(x.value) for x in self.sides)
            raise ConfigError(
                "scan.side",
                f"{getattr(side, 'value', side)!r} is not a side of a {self.weld_type} weld "
                f"(valid sides: {valid})",
            )
        return s

    @property
    def closed(self) -> bool:
        return True

    @property
    def default_start(self) -> float:
        return 0.0

    def max_span(self, start: float) -> float:
        """Largest span from ``start`` (one turn for closed welds) [rad or m]."""
        return TWO_PI

    def check_start(self, start: float) -> None:
        """Raise ``ConfigError('scan.start_angle')`` if ``start`` is not on the weld."""
        _check_finite("scan.start_angle", start)

    def sweep_curve(self, side: Side, foot: float, v0: float, v1: float) -> Curve:
        """The sweep curve at weld parameter ``foot`` from offset ``v0`` to ``v1`` [m].

        Offsets are distances along the sweep curve from the weld, exact; ``v0 > v1`` gives the
        curve traversed back towards the weld.
        """
        return self.sweep(side, foot, v0, v1).curve  # type: ignore[attr-defined, no-any-return]

    def check_extent(self, side: Side, v: float, w0: float, w1: float, key: str) -> None:
        """Raise ``ConfigError(key)`` if offset ``v`` leaves the part somewhere in ``[w0, w1]``."""
        return None


def _circle_z(radius: float, z: float, w0: float, w1: float) -> CircleArc:
    return CircleArc(
        centre=np.array([0.0, 0.0, z]),
        radius=radius,
        e1=np.array([1.0, 0.0, 0.0]),
        e2=np.array([0.0, 1.0, 0.0]),
        u0=w0,
        u1=w1,
    )


def _cylinder_mesh(
    label: str, radius: float, z_lo: float, z_hi: float, n: int = 73, m: int = 9
) -> Mesh:
    a, z = np.meshgrid(np.linspace(0.0, TWO_PI, n), np.linspace(z_lo, z_hi, m), indexing="ij")
    return (label, radius * np.cos(a), radius * np.sin(a), z)


@dataclass(frozen=True)
class CircumferentialWeld(_WeldBase):
    """A girth weld around the clamped pipe: the circle of ``radius`` at height ``z_weld``.

    Weld parameter: the base-frame azimuth ``w`` [rad]. Sides ``above`` (towards ``+z0``) and
    ``below``. Sweep: the line along ``z0`` at the foot's azimuth from ``z_weld +- v0`` to
    ``z_weld +- v1``. Offset curve: the circle at ``Z = z_weld +- v``.

    Parameters
    ----------
    radius : float [m]
        Outer radius of the pipe.
    z_weld : float [m]
        Height of the weld centreline.
    """

    radius: float = 0.30
    z_weld: float = -0.40

    weld_type: ClassVar[str] = "circumferential"
    sides: ClassVar[tuple[Side, ...]] = (Side.ABOVE, Side.BELOW)

    def __post_init__(self) -> None:
        object.__setattr__(self, "radius", _check_positive("weld.radius", self.radius))
        object.__setattr__(self, "z_weld", _check_finite("weld.z_weld", self.z_weld))

    @property
    def centreline(self) -> CircleArc:
        return _circle_z(self.radius, self.z_weld, 0.0, TWO_PI)

    def weld_arc_length(self, w0: float, w: ArrayLike) -> NDArray[np.float64]:
        """Arc length along the weld from ``w0`` to ``w`` [m], ``R (w - w0)``."""
        return self.radius * (np.asarray(w, dtype=float) - w0)

    def _sign(self, side: Side) -> float:
        return 1.0 if self.check_side(side) is Side.ABOVE else -1.0

    def surface(self, side: Side) -> CylinderSurface:
        self.check_side(side)
        return CylinderSurface(self.radius)

    def sweep(self, side: Side, foot: float, v0: float, v1: float) -> Sweep:
        sign = self._sign(side)
        v0, v1 = _check_offsets(v0, v1, "CircumferentialWeld.sweep")
        lo, hi = min(v0, v1), max(v0, v1)
        base = np.array([self.radius * np.cos(foot), self.radius * np.sin(foot), self.z_weld])
        line = Line(base + sign * lo * Z0, base + sign * hi * Z0)
        return _oriented(line, _AffineOffset(lo, 1.0, 0.0), foot, v0, v1)

    def offset_curve(self, side: Side, v: float, w0: float, w1: float) -> CircleArc:
        sign = self._sign(side)
        w0, w1 = _check_range(w0, w1, "CircumferentialWeld.offset_curve")
        return _circle_z(self.radius, self.z_weld + sign * float(v), w0, w1)

    def clearance(self, points: ArrayLike) -> NDArray[np.float64]:
        """Signed distance of points from the part, the pipe taken as a solid [m], shape (...).

        Positive outside the pipe, negative inside it (where the probe would collide).
        """
        return CylinderSurface(self.radius).distance(points)

    def meshes(self, side: Side | None = None, extent: float = 0.15) -> list[Mesh]:
        if side is not None:
            side = self.check_side(side)
        lo = self.z_weld - extent if side in (None, Side.BELOW) else self.z_weld
        hi = self.z_weld + extent if side in (None, Side.ABOVE) else self.z_weld
        return [_cylinder_mesh("pipe", self.radius, lo, hi)]


@dataclass(frozen=True)
class LongitudinalWeld(_WeldBase):
    """A straight seam along ``z0`` on the clamped pipe at ``azimuth``, ``z_start <= Z <= z_end``.

    Weld parameter: the height ``Z`` [m] (arc length along the seam = ``Z - z_start``). Sides
    ``ccw`` (towards increasing azimuth) and ``cw``. Sweep: the horizontal circle arc at the
    foot's height from azimuth ``azimuth +- v0 / R`` to ``azimuth +- v1 / R``. Offset curve: the
    line along ``z0`` at azimuth ``azimuth +- v / R``. An offset past half the circumference
    (``v > pi R``) is refused.

    Parameters
    ----------
    radius : float [m]
    azimuth : float [rad]
    z_start, z_end : float [m]
        ``z_start < z_end``.
    """

    radius: float = 0.30
    azimuth: float = 0.0
    z_start: float = -0.60
    z_end: float = -0.30

    weld_type: ClassVar[str] = "longitudinal"
    sides: ClassVar[tuple[Side, ...]] = (Side.CCW, Side.CW)

    def __post_init__(self) -> None:
        object.__setattr__(self, "radius", _check_positive("weld.radius", self.radius))
        object.__setattr__(self, "azimuth", _check_finite("weld.azimuth", self.azimuth))
        zs = _check_finite("weld.z_start", self.z_start)
        ze = _check_finite("weld.z_end", self.z_end)
        if not zs < ze:
            raise ConfigError("weld.z_end", f"must be > weld.z_start = {zs!r} m, got {ze!r} m")
        object.__setattr__(self, "z_start", zs)
        object.__setattr__(self, "z_end", ze)

    @property
    def closed(self) -> bool:
        return False

    @property
    def default_start(self) -> float:
        return float(self.z_start)

    @property
    def length(self) -> float:
        """Length of the seam [m]."""
        return float(self.z_end - self.z_start)

    def max_span(self, start: float) -> float:
        return float(self.z_end - start)

    def check_start(self, start: float) -> None:
        s = _check_finite("scan.start_angle", start)
        if not self.z_start <= s < self.z_end:
            raise ConfigError(
                "scan.start_angle",
                f"the longitudinal weld's start is a height Z [m] on the seam, "
                f"z_start <= Z < z_end = [{self.z_start!r}, {self.z_end!r}), got {s!r}",
            )

    @property
    def centreline(self) -> AxialLine:
        c, s = math.cos(self.azimuth), math.sin(self.azimuth)
        return AxialLine(self.radius * c, self.radius * s, self.z_start, self.z_end)

    def weld_arc_length(self, w0: float, w: ArrayLike) -> NDArray[np.float64]:
        """Arc length along the seam from ``w0`` to ``w`` [m], ``w - w0``."""
        return np.asarray(w, dtype=float) - w0

    def _sign(self, side: Side) -> float:
        return 1.0 if self.check_side(side) is Side.CCW else -1.0

    def surface(self, side: Side) -> CylinderSurface:
        self.check_side(side)
        return CylinderSurface(self.radius)

    def check_extent(self, side: Side, v: float, w0: float, w1: float, key: str) -> None:
        self.check_side(side)
        if v > math.pi * self.radius:
            raise ConfigError(
                key,
                f"offset {v!r} m from the seam wraps past half the circumference "
                f"(pi R = {math.pi * self.radius:.6g} m)",
            )

    def sweep(self, side: Side, foot: float, v0: float, v1: float) -> Sweep:
        sign = self._sign(side)
        v0, v1 = _check_offsets(v0, v1, "LongitudinalWeld.sweep")
        lo, hi = min(v0, v1), max(v0, v1)
        c, s = math.cos(self.azimuth), math.sin(self.azimuth)
        arc = CircleArc(
            centre=np.array([0.0, 0.0, float(foot)]),
            radius=self.radius,
            e1=np.array([c, s, 0.0]),
            e2=sign * np.array([-s, c, 0.0]),
            u0=lo / self.radius,
            u1=hi / self.radius,
        )
        return _oriented(arc, _AffineOffset(0.0, self.radius, 0.0), foot, v0, v1)

    def offset_curve(self, side: Side, v: float, w0: float, w1: float) -> AxialLine:
        sign = self._sign(side)
        w0, w1 = _check_range(w0, w1, "LongitudinalWeld.offset_curve")
        a = self.azimuth + sign * float(v) / self.radius
        return AxialLine(self.radius * math.cos(a), self.radius * math.sin(a), w0, w1)

    def clearance(self, points: ArrayLike) -> NDArray[np.float64]:
        """Signed distance of points from the part, the pipe taken as a solid [m], shape (...).

        Positive outside the pipe, negative inside it (where the probe would collide).
        """
        return CylinderSurface(self.radius).distance(points)

    def meshes(self, side: Side | None = None, extent: float = 0.15) -> list[Mesh]:
        if side is not None:
            side = self.check_side(side)
        return [_cylinder_mesh("pipe", self.radius, self.z_start - extent, self.z_end + extent)]


@dataclass(frozen=True)
class ElbowWeld(_WeldBase):
    """The girth weld joining the clamped straight pipe (``Z > z_weld``) to a pipe elbow below.

    Weld parameter: the base-frame azimuth ``w`` of the foot [rad]. The weld is the circle of
    ``radius`` at ``z_weld``. Sides ``pipe`` (the straight pipe: as a circumferential weld's
    ``above``) and ``elbow`` (the torus).

    The torus (:attr:`torus`) has its centre at the bend centre, ``z_weld z0 + bend_radius e_b``
    with ``e_b = (cos bend_azimuth, sin bend_azimuth, 0)``; ``e1 = -e_b`` (from the bend centre
    to the pipe axis), ``e2 = -z0`` (the elbow leaves the weld downwards) and
    ``e3 = (sin bend_azimuth, -cos bend_azimuth, 0)``, so that the tube azimuth measured from the
    extrados is ``alpha = w - bend_azimuth - pi``. Elbow-side sweeps are the torus circles of
    constant ``alpha``, bend angle ``theta`` from ``v0 / (R_b + R cos alpha)`` to
    ``v1 / (R_b + R cos alpha)``; offset curves are :class:`TorusOffsetCurve`.

    Parameters
    ----------
    radius : float [m]
        Outer radius of the straight pipe and the elbow.
    bend_radius : float [m]
        Radius of the elbow's centreline about the bend centre, ``> radius``.
    bend_azimuth : float [rad]
        Base-frame direction from the pipe axis to the bend centre.
    bend_angle : float [rad]
        Bend angle of the elbow, in ``(0, pi]``.
    z_weld : float [m]
    """

    radius: float = 0.30
    bend_radius: float = 0.45
    bend_azimuth: float = 0.0
    bend_angle: float = math.pi / 2
    z_weld: float = -0.35

    weld_type: ClassVar[str] = "elbow"
    sides: ClassVar[tuple[Side, ...]] = (Side.PIPE, Side.ELBOW)

    def __post_init__(self) -> None:
        r = _check_positive("weld.radius", self.radius)
        rb = _check_positive("weld.bend_radius", self.bend_radius)
        if rb <= r:
            raise ConfigError(
                "weld.bend_radius", f"must exceed weld.radius = {r!r} m, got {rb!r} m"
            )
        ba = _check_finite("weld.bend_angle", self.bend_angle)
        if not 0.0 < ba <= math.pi:
            raise ConfigError("weld.bend_angle", f"must be in (0, pi] rad, got {ba!r}")
        object.__setattr__(self, "radius", r)
        object.__setattr__(self, "bend_radius", rb)
        object.__setattr__(self, "bend_angle", ba)
        object.__setattr__(
            self, "bend_azimuth", _check_finite("weld.bend_azimuth", self.bend_azimuth)
        )
        object.__setattr__(self, "z_weld", _check_finite("weld.z_weld", self.z_weld))

    @property
    def torus(self) -> Torus:
        """The elbow's outer surface (see the class docstring for its frame)."""
        cb, sb = math.cos(self.bend_azimuth), math.sin(self.bend_azimuth)
        e_b = np.array([cb, sb, 0.0])
        return Torus(
            centre=self.z_weld * Z0 + self.bend_radius * e_b,
            e1=-e_b,
            e2=-Z0,
            e3=np.array([sb, -cb, 0.0]),
            bend_radius=self.bend_radius,
            tube_radius=self.radius,
        )

    @property
    def alpha_shift(self) -> float:
        """Tube azimuth minus weld parameter, ``alpha - w = -bend_azimuth - pi`` [rad]."""
        return -self.bend_azimuth - math.pi

    @property
    def centreline(self) -> CircleArc:
        return _circle_z(self.radius, self.z_weld, 0.0, TWO_PI)

    def weld_arc_length(self, w0: float, w: ArrayLike) -> NDArray[np.float64]:
        """Arc length along the weld from ``w0`` to ``w`` [m], ``R (w - w0)``."""
        return self.radius * (np.asarray(w, dtype=float) - w0)

    def surface(self, side: Side) -> CylinderSurface | TorusSurface:
        if self.check_side(side) is Side.PIPE:
            return CylinderSurface(self.radius)
        return TorusSurface(self.torus)

    def _ring(self, w: float) -> float:
        return self.bend_radius + self.radius * math.cos(w + self.alpha_shift)

    def check_extent(self, side: Side, v: float, w0: float, w1: float, key: str) -> None:
        if self.check_side(side) is Side.PIPE:
            return
        min_cos = _angle_interval_min_cos(w0 + self.alpha_shift, w1 + self.alpha_shift)
        ring = self.bend_radius + self.radius * min_cos
        if v / ring > self.bend_angle:
            raise ConfigError(
                key,
                f"offset {v!r} m along the elbow runs past its end: it needs a bend angle of "
                f"{v / ring:.6g} rad (on the torus circle of radius {ring:.6g} m) > "
                f"weld.bend_angle = {self.bend_angle!r} rad",
            )

    def sweep(self, side: Side, foot: float, v0: float, v1: float) -> Sweep:
        s = self.check_side(side)
        v0, v1 = _check_offsets(v0, v1, "ElbowWeld.sweep")
        lo, hi = min(v0, v1), max(v0, v1)
        foot = float(foot)
        if s is Side.PIPE:
            base = np.array([self.radius * np.cos(foot), self.radius * np.sin(foot), self.z_weld])
            line = Line(base + lo * Z0, base + hi * Z0)
            return _oriented(line, _AffineOffset(lo, 1.0, 0.0), foot, v0, v1)
        ring = self._ring(foot)
        if hi / ring > self.bend_angle * (1.0 + 1e-12):
            raise ConfigError(
                "scan.sweep_length",
                f"the sweep to offset {hi!r} m needs bend angle {hi / ring:.6g} rad > "
                f"weld.bend_angle = {self.bend_angle!r} rad",
            )
        circle = TorusCircle(self.torus, foot + self.alpha_shift, lo / ring, hi / ring)
        return _oriented(circle, _AffineOffset(0.0, ring, 0.0), foot, v0, v1)

    def offset_curve(self, side: Side, v: float, w0: float, w1: float) -> Curve:
        s = self.check_side(side)
        w0, w1 = _check_range(w0, w1, "ElbowWeld.offset_curve")
        if s is Side.PIPE:
            return _circle_z(self.radius, self.z_weld + float(v), w0, w1)
        return TorusOffsetCurve(self.torus, float(v), self.alpha_shift, w0, w1)

    def clearance(self, points: ArrayLike) -> NDArray[np.float64]:
        """Signed distance from the straight pipe (``Z >= z_weld``) and the elbow (bend angles
        ``[0, bend_angle]``), both as solids [m]; positive outside both. The pipe that goes on
        from the elbow's outlet is not modelled: beyond the outlet's plane only the straight
        pipe counts. Negative inside (a collision)."""
        p = np.asarray(points, dtype=float)
        pipe = np.where(p[..., 2] >= self.z_weld, CylinderSurface(self.radius).distance(p), np.inf)
        t = self.torus
        q = p - t.centre
        theta = np.arctan2(q @ t.e2, q @ t.e1)
        on_bend = (theta >= 0.0) & (theta <= self.bend_angle)
        bend = np.where(on_bend, TorusSurface(t).distance(p), np.inf)
        return np.minimum(pipe, bend)

    def meshes(self, side: Side | None = None, extent: float = 0.15) -> list[Mesh]:
        if side is not None:
            side = self.check_side(side)
        out: list[Mesh] = []
        if side in (None, Side.PIPE):
            out.append(_cylinder_mesh("pipe", self.radius, self.z_weld, self.z_weld + extent))
        if side in (None, Side.ELBOW):
            theta, alpha = np.meshgrid(
                np.linspace(0.0, self.bend_angle, 25), np.linspace(0.0, TWO_PI, 73), indexing="ij"
            )
            p = self.torus.point(theta, alpha)
            out.append(("elbow", p[..., 0], p[..., 1], p[..., 2]))
        return out


def _section_radius_at(
    r1: float, r2: float, u: NDArray[np.float64], s: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Radial distance ``r`` at section arc length ``s`` from the weld point ``r = r1``.

    Closed form of the run-pipe section's arc length (an ellipse with semi-axes
    ``a = r2 / |cos u|`` in ``r`` and ``r2`` in ``z``): with ``r = a sin(psi)``,
    ``s(psi) = a (E(psi | m) - E(psi1 | m))``, ``m = sin^2 u``, ``E`` the incomplete elliptic
    integral of the second kind; inverted by Newton's method from below (``s(psi)`` is concave,
    so the iterates increase monotonically to the root).
    At ``cos u = 0`` the section is the straight line ``r = r1 + s``. Vectorized over ``u, s``.
    """
    u, s = np.broadcast_arrays(np.asarray(u, dtype=float), np.asarray(s, dtype=float))
    cu = np.abs(np.cos(u))
    straight = cu < 1e-300
    cu_safe = np.where(straight, 1.0, cu)
    a = r2 / cu_safe
    m = np.minimum(np.sin(u) ** 2, 1.0)
    psi1 = np.arcsin(np.minimum(r1 / a, 1.0))
    e1 = special.ellipeinc(psi1, m)
    psi = psi1.copy()
    for _ in range(60):
        f = a * (special.ellipeinc(psi, m) - e1) - s
        df = a * np.sqrt(1.0 - m * np.sin(psi) ** 2)
        step = -f / df
        psi = np.minimum(psi + step, 0.5 * np.pi)
        if np.all(np.abs(step) <= 1e-14 * np.abs(psi)):  # quadratic: next step ~1e-28
            break
    return np.where(straight, r1 + s, a * np.sin(psi))


def _section_length_to_side(r1: float, r2: float, max_abs_cos: float) -> float:
    """Run-pipe section length from the weld to the side of V2 [m] (inf at ``cos u = 0``)."""
    if max_abs_cos <= 0.0:
        return math.inf
    a = r2 / max_abs_cos
    m = 1.0 - max_abs_cos**2
    psi1 = math.asin(min(r1 / a, 1.0))
    return float(a * (special.ellipe(m) - special.ellipeinc(psi1, m)))


@dataclass(frozen=True)
class BranchWeld(_WeldBase):
    """The branch weld of the paper: branch pipe V1 (radius ``r1``, axis ``z0``) on a run pipe V2.

    V2 (radius ``r2 > r1``) has its axis along ``Rz(gamma) y0`` through ``(0, 0, z0k)``. Weld
    parameter: ``u`` of eq. 19 (the base-frame azimuth is ``u + gamma``). Sides ``run`` (on V2;
    sweeps are the vertical sections of eq. 27, from section arc length ``v0`` to ``v1``) and
    ``branch`` (on V1; sweeps are vertical lines going up from the weld).

    The run side's surface is V2's whole cylinder (points inside V1 are not part of the real
    surface but are not excluded). Its offset curves have no closed form: they are
    :class:`CylinderSplineCurve` fits through exact offset points, on V2 to rounding and at the
    intended offset to better than ``1e-9`` m. A run-side sweep or offset past the side of V2
    (where the section turns vertical) is refused.

    Parameters
    ----------
    r1, r2 : float [m]
        Outer radii of the branch and run pipes, ``r1 < r2``.
    z0k : float [m]
        Height at which V2's axis crosses ``z0``.
    gamma : float [rad]
        Turn of V2's axis about ``z0``.

    References
    ----------
    Paper eq. 19 (centreline), eq. 27 (run-pipe sections).
    """

    r1: float = 0.30
    r2: float = 0.35
    z0k: float = -0.80
    gamma: float = 0.0

    weld_type: ClassVar[str] = "branch"
    sides: ClassVar[tuple[Side, ...]] = (Side.RUN, Side.BRANCH)

    #: Tolerance of the run-side offset-curve fits [m].
    spline_tol: ClassVar[float] = 1e-9

    def __post_init__(self) -> None:
        r1 = _check_positive("weld.r1", self.r1)
        r2 = _check_positive("weld.r2", self.r2)
        if r1 >= r2:
            what = "an equal tee (r1 = r2) has a kinked centreline" if r1 == r2 else "r1 > r2"
            raise ConfigError(
                "weld.r1",
                f"must be < weld.r2 (branch pipe thinner than the run pipe), got r1={r1!r} m, "
                f"r2={r2!r} m: {what} and is not supported",
            )
        object.__setattr__(self, "r1", r1)
        object.__setattr__(self, "r2", r2)
        object.__setattr__(self, "z0k", _check_finite("weld.z0k", self.z0k))
        object.__setattr__(self, "gamma", _check_finite("weld.gamma", self.gamma))

    @cached_property
    def centreline(self) -> CylinderIntersection:
        # One object per weld, so that the arc-length layer's table of it (cached per curve
        # object) is built once, not at every call of weld_arc_length.
        return CylinderIntersection(self.r1, self.r2, self.z0k, self.gamma)

    @property
    def run_axis(self) -> NDArray[np.float64]:
        """Unit axis of V2, ``Rz(gamma) y0``, shape (3,)."""
        return np.array([-math.sin(self.gamma), math.cos(self.gamma), 0.0])

    def weld_arc_length(self, w0: float, w: ArrayLike) -> NDArray[np.float64]:
        """Arc length along the centreline from ``w0`` to ``w`` [m] (numeric, exact).

        Integrates between consecutive sorted parameters and sums, so a long batch of
        parameters costs one short quadrature each.
        """
        from pipescan.geometry.arclength import arc_length

        w = np.asarray(w, dtype=float)
        flat = np.append(w.ravel(), float(w0))
        order = np.argsort(flat, kind="stable")
        knots = flat[order]
        pieces = np.asarray(arc_length(self.centreline, knots[:-1], knots[1:]), dtype=float)
        cum = np.empty(knots.size)
        cum[order] = np.concatenate([[0.0], np.cumsum(pieces)])
        return (cum[:-1] - cum[-1]).reshape(w.shape)

    def surface(self, side: Side) -> CylinderSurface:
        if self.check_side(side) is Side.BRANCH:
            return CylinderSurface(self.r1)
        return CylinderSurface(self.r2, np.array([0.0, 0.0, self.z0k]), self.run_axis)

    def clearance(self, points: ArrayLike) -> NDArray[np.float64]:
        """Signed distance from the branch pipe V1 (above the run pipe's axis) and the run pipe
        V2, both as solids [m]; positive outside both, negative inside (a collision)."""
        p = np.asarray(points, dtype=float)
        run = self.surface(Side.RUN).distance(p)
        branch = np.where(p[..., 2] > self.z0k, self.surface(Side.BRANCH).distance(p), np.inf)
        return np.minimum(run, branch)

    def length_to_side(self, w0: float, w1: float) -> float:
        """Shortest run-side section length from the weld to V2's side over ``[w0, w1]`` [m]."""
        return _section_length_to_side(self.r1, self.r2, _angle_interval_max_abs_cos(w0, w1))

    def check_extent(self, side: Side, v: float, w0: float, w1: float, key: str) -> None:
        if self.check_side(side) is Side.BRANCH:
            return
        limit = self.length_to_side(w0, w1)
        if not v < limit * (1.0 - 1e-9):
            raise ConfigError(
                key,
                f"offset {v!r} m along the run pipe's section runs past the side of the run pipe "
                f"(the section from the weld to the side is {limit:.6g} m long at its shortest "
                f"in the scanned range)",
            )

    def section_radius(self, foot: ArrayLike, v: ArrayLike) -> NDArray[np.float64]:
        """Radial distance of the run-side point at section distance ``v`` from the weld [m].

        Parameters
        ----------
        foot : array_like, shape (...) [rad]
            Weld parameters.
        v : array_like, shape (...) [m]
            Section arc lengths from the weld, ``>= 0``, short of the side of V2.
        """
        return _section_radius_at(self.r1, self.r2, np.asarray(foot, float), np.asarray(v, float))

    def _section(self, foot: float, r_start: float, r_end: float) -> RunPipeSection:
        return RunPipeSection(self.r2, self.z0k, self.gamma, foot, r_start, r_end)

    def sweep(self, side: Side, foot: float, v0: float, v1: float) -> Sweep:
        s = self.check_side(side)
        v0, v1 = _check_offsets(v0, v1, "BranchWeld.sweep")
        lo, hi = min(v0, v1), max(v0, v1)
        foot = float(foot)
        if s is Side.BRANCH:
            base = self.centreline.point(foot)
            line = Line(base + lo * Z0, base + hi * Z0)
            return _oriented(line, _AffineOffset(lo, 1.0, 0.0), foot, v0, v1)
        self.check_extent(s, hi, foot, foot, "scan.sweep_length")
        r_lo, r_hi = self._radii(foot, lo, hi)
        section = self._section(foot, r_lo, r_hi)
        return _oriented(section, _ArcOffset(section, lo), foot, v0, v1)

    def _radii(self, foot: float, lo: float, hi: float) -> tuple[float, float]:
        """Section radii at offsets ``lo < hi`` (closed form of the section's arc length)."""
        r = self.section_radius(foot, np.array([lo, hi]))
        return float(r[0]) if lo > 0.0 else self.r1, float(r[1])

    def _cylinder_coords(
        self, w: NDArray[np.float64], r: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Axial position along V2 and angle about V2's axis of the section point ``(w, r)``."""
        t = r * np.sin(w)
        height = np.sqrt(np.maximum(self.r2**2 - (r * np.cos(w)) ** 2, 0.0))
        return t, np.arctan2(height, r * np.cos(w))

    def offset_curve(self, side: Side, v: float, w0: float, w1: float) -> Curve:
        s = self.check_side(side)
        w0, w1 = _check_range(w0, w1, "BranchWeld.offset_curve")
        v = float(v)
        if s is Side.BRANCH:
            return ShiftedCurve(self.centreline, v * Z0, w0, w1)
        self.check_extent(s, v, w0, w1, "scan.offset")
        c, sn = math.cos(self.gamma), math.sin(self.gamma)
        origin, e1 = np.array([0.0, 0.0, self.z0k]), np.array([c, sn, 0.0])
        n = max(8, math.ceil((w1 - w0) / 0.05) + 1)
        while True:
            nodes = np.linspace(w0, w1, n)
            t, b = self._cylinder_coords(nodes, self.section_radius(nodes, np.full(n, v)))
            curve = CylinderSplineCurve(self.r2, origin, self.run_axis, e1, Z0.copy(), nodes, t, b)
            mid = 0.5 * (nodes[1:] + nodes[:-1])
            exact = self.section_point(mid, self.section_radius(mid, np.full(mid.shape, v)))
            err = float(np.max(np.linalg.norm(curve.point(mid) - exact, axis=-1)))
            if err <= self.spline_tol or n > 20000:
                return curve
            n = 2 * n - 1

    def section_point(self, foot: ArrayLike, r: ArrayLike) -> NDArray[np.float64]:
        """The run-side point at weld parameter ``foot`` and radial distance ``r``, (..., 3) [m]."""
        foot, r = np.broadcast_arrays(np.asarray(foot, float), np.asarray(r, float))
        a = foot + self.gamma
        z = self.z0k + np.sqrt(self.r2**2 - (r * np.cos(foot)) ** 2)
        return _stack(r * np.cos(a), r * np.sin(a), z)

    def meshes(self, side: Side | None = None, extent: float = 0.15) -> list[Mesh]:
        if side is not None:
            side = self.check_side(side)
        out: list[Mesh] = []
        if side in (None, Side.BRANCH):
            a = np.linspace(0.0, TWO_PI, 145)
            zw = self.centreline.point(a - self.gamma)[..., 2]
            top = float(np.max(zw)) + extent
            frac = np.linspace(0.0, 1.0, 9)
            aa, ff = np.meshgrid(a, frac, indexing="ij")
            zz = zw[:, None] + ff * (top - zw[:, None])
            out.append(("branch pipe", self.r1 * np.cos(aa), self.r1 * np.sin(aa), zz))
        if side in (None, Side.RUN):
            half = self.r1 + extent
            b, t = np.meshgrid(
                np.linspace(0.0, TWO_PI, 97), np.linspace(-half, half, 25), indexing="ij"
            )
            c, s = math.cos(self.gamma), math.sin(self.gamma)
            e1 = np.array([c, s, 0.0])
            p = (
                np.array([0.0, 0.0, self.z0k])
                + t[..., None] * self.run_axis
                + self.r2 * (np.cos(b)[..., None] * e1 + np.sin(b)[..., None] * Z0)
            )
            out.append(("run pipe", p[..., 0], p[..., 1], p[..., 2]))
        return out


#: The weld classes by their config name (``weld.type``).
WELD_TYPES: dict[str, type] = {
    cls.weld_type: cls for cls in (CircumferentialWeld, LongitudinalWeld, ElbowWeld, BranchWeld)
}
