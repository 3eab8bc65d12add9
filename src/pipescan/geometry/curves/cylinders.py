"""Curves on and between cylinders: the branch weld's centreline (the intersection of two
perpendicular cylinders), the vertical sections of the run pipe, and spline curves on a cylinder.

All positions are in the base frame F0, in metres; angles in radians.

References
----------
Paper eq. 19 (branch weld centreline), eq. 27 (run-pipe section).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import InputError
from pipescan.geometry.curves.base import TWO_PI, Curve, _params, _positive, _stack

__all__ = ["CylinderIntersection", "RunPipeSection", "CylinderSplineCurve"]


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
class CylinderIntersection(Curve):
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
class RunPipeSection(Curve):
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


@dataclass(frozen=True, eq=False)
class CylinderSplineCurve(Curve):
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
        from scipy.interpolate import make_interp_spline  # only the branch weld needs scipy

        spl = make_interp_spline(nodes, np.stack([self.t_nodes, self.b_nodes], axis=-1), k=5)
        object.__setattr__(self, "_spl", (spl, spl.derivative(1), spl.derivative(2)))

    @property
    def interval(self) -> tuple[float, float]:
        return (float(self.nodes[0]), float(self.nodes[-1]))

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
