"""Singularity analysis of the RRPR manipulator.

``det J(q) = -d3 rho``, so the manipulator has two singular varieties, both independent of
``theta1``:

- type 1, ``rho = 0``: in task space the cylinder ``X^2 + Y^2 = zk^2`` (any ``Z``, ``phi``);
- type 2, ``d3 = 0``: in task space, for each orientation ``phi``, the horizontal circle
  ``X^2 + Y^2 = r(phi)`` at ``Z = -(xk + a4) sin(g) - yk cos(g)``, with the squared radius
  ``r(phi) = (a1 + (xk + a4) cos(g) - yk sin(g))^2 + zk^2`` and ``g = phi - phik``.

Joint-space margins are ``|d3|`` and ``|rho|`` [m]; task-space distances are Euclidean
distances [m] from the transducer point to the cylinder and to the circle of its own ``phi``.
A configuration is exactly singular when a margin is ``<= tol`` (default 1e-9 m).

The varieties and margins are described in ``docs/kinematics.md``.

References
----------
Paper eqs. 15-18.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from enum import IntEnum

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import InputError
from pipescan.kinematics._batch import FloatArray, as_batch, check_finite, check_tolerance
from pipescan.kinematics.design import DEFAULT_SINGULAR_TOL, JOINT_NAMES, TASK_NAMES, Design
from pipescan.kinematics.forward import mounting_offset, rho

__all__ = [
    "SingularityType",
    "classify",
    "det_jacobian",
    "distance_to_type1",
    "distance_to_type2",
    "joint_margins",
    "rho",
    "type1_cylinder",
    "type2_circle",
    "type2_circle_geometry",
]

class SingularityType(IntEnum):
    """Kind of singularity of a configuration (bit 1: type 1, bit 2: type 2)."""

    REGULAR = 0
    TYPE1 = 1
    """``rho = 0``: the transducer point is on the cylinder ``X^2 + Y^2 = zk^2``."""
    TYPE2 = 2
    """``d3 = 0``: the prismatic joint is fully retracted."""
    BOTH = 3


def det_jacobian(design: Design, q: ArrayLike) -> FloatArray:
    """Determinant of the Jacobian, ``det J = -d3 rho``.

    Parameters
    ----------
    design : Design
    q : array_like, shape (..., 4) [rad, rad, m, rad]

    Returns
    -------
    det : ndarray, shape (...) [m^2]

    References
    ----------
    Paper eq. 16.
    """
    qa = as_batch("q", q, JOINT_NAMES)
    return -qa[..., 2] * rho(design, qa)


def joint_margins(design: Design, q: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """Joint-space distances to the two singular varieties.

    Parameters
    ----------
    design : Design
    q : array_like, shape (..., 4) [rad, rad, m, rad]

    Returns
    -------
    d3_margin : ndarray, shape (...) [m]
        ``|d3|`` (type 2).
    rho_margin : ndarray, shape (...) [m]
        ``|rho|`` (type 1).
    """
    qa = as_batch("q", q, JOINT_NAMES)
    return np.abs(qa[..., 2]), np.abs(rho(design, qa))


def classify(
    design: Design, q: ArrayLike, tol: float = DEFAULT_SINGULAR_TOL
) -> SingularityType | NDArray[np.int_]:
    """Classify configurations as regular, type 1, type 2 or both.

    Parameters
    ----------
    design : Design
    q : array_like, shape (..., 4) [rad, rad, m, rad]
    tol : float
        A margin ``<= tol`` [m] counts as singular (default 1e-9 m).

    Returns
    -------
    SingularityType for a single configuration (shape ``(4,)``); otherwise an integer array of
    shape ``(...)`` whose values are :class:`SingularityType` codes (compare them with the
    members, e.g. ``classify(d, q) == SingularityType.TYPE1``).
    """
    tol_f = check_tolerance("tol", tol)
    d3m, rhom = joint_margins(design, q)
    code = (rhom <= tol_f).astype(np.int_) + 2 * (d3m <= tol_f).astype(np.int_)
    if code.ndim == 0:
        return SingularityType(int(code))
    return code


def _task(name: str, x: ArrayLike) -> FloatArray:
    try:
        shape = np.shape(x)
    except ValueError:
        shape = ()
    return as_batch(name, x, TASK_NAMES[:3] if shape[-1:] == (3,) else TASK_NAMES)


def distance_to_type1(design: Design, x: ArrayLike) -> FloatArray:
    """Distance from transducer points to the type-1 cylinder ``X^2 + Y^2 = zk^2``.

    Parameters
    ----------
    design : Design
    x : array_like, shape (..., 4) or (..., 3) [m, m, m(, rad)]
        Poses (``phi`` is not used) or points.

    Returns
    -------
    distance : ndarray, shape (...) [m]
        ``| hypot(X, Y) - |zk| |``; points inside the cylinder are unreachable.

    References
    ----------
    Paper eq. 17.
    """
    xa = _task("x", x)
    return np.abs(np.hypot(xa[..., 0], xa[..., 1]) - abs(design.zk))


def type2_circle_geometry(design: Design, phi: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """Radius and height of the type-2 circle for orientations ``phi``.

    Parameters
    ----------
    design : Design
    phi : array_like, shape (...) [rad]

    Returns
    -------
    radius : ndarray, shape (...) [m]
        ``sqrt(r(phi))``, ``r(phi) = (a1 + (xk + a4) cos(g) - yk sin(g))^2 + zk^2``.
    height : ndarray, shape (...) [m]
        ``Z = -(xk + a4) sin(g) - yk cos(g)``, ``g = phi - phik``.

    References
    ----------
    Paper eq. 18.
    """
    rg, zg = mounting_offset(design, np.asarray(phi, dtype=np.float64) - design.phik)
    return np.hypot(design.a1 + rg, design.zk), zg


def distance_to_type2(design: Design, x: ArrayLike) -> FloatArray:
    """Distance from transducer points to the type-2 circle of their own ``phi``.

    Parameters
    ----------
    design : Design
    x : array_like, shape (..., 4) [m, m, m, rad]

    Returns
    -------
    distance : ndarray, shape (...) [m]
        Euclidean distance to the horizontal circle of radius ``sqrt(r(phi))`` about ``z0``
        at the height of :func:`type2_circle_geometry`.

    References
    ----------
    Paper eq. 18.
    """
    xa = as_batch("x", x, TASK_NAMES)
    radius, height = type2_circle_geometry(design, xa[..., 3])
    return np.hypot(np.hypot(xa[..., 0], xa[..., 1]) - radius, xa[..., 2] - height)


def _check_n(n: object, minimum: int) -> int:
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < minimum:
        raise InputError(f"n = {n!r}: must be an integer >= {minimum}")
    return int(n)


def type1_cylinder(
    design: Design, z_range: tuple[float, float] = (-1.0, 0.5), n: int = 64
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The type-1 cylinder as a surface grid for plotting.

    Parameters
    ----------
    design : Design
    z_range : (float, float)
        Heights of the bottom and top rims [m].
    n : int
        Points around the cylinder (the first and last coincide).

    Returns
    -------
    X, Y, Z : ndarray, shape (2, n) [m]
        Grids for ``plot_surface``; radius ``|zk|``.
    """
    n = _check_n(n, 3)
    rule = "must be two finite numbers with z_range[0] < z_range[1]"
    rims = tuple(z_range) if isinstance(z_range, Iterable) else ()
    if len(rims) != 2:
        raise InputError(f"z_range = {z_range!r}: {rule}")
    z0, z1 = (check_finite(f"z_range[{i}]", v) for i, v in enumerate(rims))
    if not z0 < z1:
        raise InputError(f"z_range = {z_range!r}: {rule}")
    theta = np.linspace(0.0, 2.0 * math.pi, n)
    r = abs(design.zk)
    X = np.broadcast_to(r * np.cos(theta), (2, n)).copy()
    Y = np.broadcast_to(r * np.sin(theta), (2, n)).copy()
    Z = np.repeat(np.array([[z0], [z1]]), n, axis=1)
    return X, Y, Z


def type2_circle(design: Design, phi: float, n: int = 128) -> FloatArray:
    """The type-2 circle of orientation ``phi`` as points for plotting.

    Parameters
    ----------
    design : Design
    phi : float [rad]
    n : int
        Number of points (closed: the first and last coincide).

    Returns
    -------
    points : ndarray, shape (n, 3) [m]

    References
    ----------
    Paper eq. 18.
    """
    n = _check_n(n, 3)
    phi_f = check_finite("phi", phi)
    radius, height = type2_circle_geometry(design, phi_f)
    theta = np.linspace(0.0, 2.0 * math.pi, n)
    return np.column_stack(
        [radius * np.cos(theta), radius * np.sin(theta), np.full(n, float(height))]
    )
