"""Instantaneous kinematics: the Jacobian, its time derivative and the rate maps.

``xdot = J(q) qdot`` and ``xddot = Jdot(q, qdot) qdot + J(q) qddot``, with the inverses
``qdot = J^-1 xdot`` and ``qddot = J^-1 (xddot - Jdot qdot)`` solved in closed form.
``J = dx/dq`` is the analytic 4x4 Jacobian of the direct model (its last row is
``[0, 1, 0, 1]``) and ``det J = -d3 rho``: the inverse maps refuse configurations within
``singular_tol`` of ``d3 = 0`` or ``rho = 0``. The formulas are written out in
``docs/kinematics.md``.

References
----------
Paper section 2, instantaneous kinematics; ``det J = -d3 rho`` (eqs. 15-16).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from pipescan.errors import InputError, SingularityError
from pipescan.kinematics._batch import (
    FloatArray,
    as_batch,
    broadcast_pair,
    check_tolerance,
    first_index,
    sample_label,
)
from pipescan.kinematics.design import DEFAULT_SINGULAR_TOL, JOINT_NAMES, TASK_NAMES, Design
from pipescan.kinematics.forward import arm_plane_terms

__all__ = [
    "jacobian",
    "jacobian_dot",
    "joint_acceleration",
    "joint_velocity",
    "task_acceleration",
    "task_velocity",
]


class _Terms(NamedTuple):
    """The intermediate terms of J at checked configurations, shape ``(...)``."""

    c1: FloatArray
    s1: FloatArray
    c2: FloatArray
    s2: FloatArray
    rg: FloatArray  # d(zg)/dg = -rg
    zg: FloatArray  # d(rg)/dg = zg
    rho: FloatArray
    z: FloatArray
    d3: FloatArray
    X: FloatArray
    Y: FloatArray


def _terms(design: Design, q: FloatArray) -> _Terms:
    t1 = q[..., 0]
    plane = arm_plane_terms(design, q)
    c1, s1 = np.cos(t1), np.sin(t1)
    rho = plane.rho
    return _Terms(
        c1,
        s1,
        plane.c2,
        plane.s2,
        plane.rg,
        plane.zg,
        rho,
        plane.z,
        q[..., 2],
        rho * c1 - design.zk * s1,
        rho * s1 + design.zk * c1,
    )


def jacobian(design: Design, q: ArrayLike) -> FloatArray:
    """Analytic Jacobian ``J = dx/dq``.

    With ``drho/dq = [0, Z, sin(theta2), -A sin(g) - yk cos(g)]`` the rows are::

        dX   = [-Y, Z c1, s2 c1, zg c1]       zg = -A sin(g) - yk cos(g)
        dY   = [ X, Z s1, s2 s1, zg s1]       rg =  A cos(g) - yk sin(g)
        dZ   = [ 0, a1 - rho, c2, -rg]
        dphi = [ 0, 1, 0, 1]

    Parameters
    ----------
    design : Design
    q : array_like, shape (..., 4) [rad, rad, m, rad]

    Returns
    -------
    J : ndarray, shape (..., 4, 4)
        ``J[..., i, j] = dx_i / dq_j`` (mixed units: m/rad, m/m, rad/rad).

    Raises
    ------
    InputError
        Wrong last-axis size or a non-finite value (naming the sample).

    References
    ----------
    Paper section 2, instantaneous kinematics; ``det J = -d3 rho`` (eqs. 15-16).
    """
    q = as_batch("q", q, JOINT_NAMES)
    t = _terms(design, q)
    c1, s1, z, zg = t.c1, t.s1, t.z, t.zg
    s2 = t.s2
    jac = np.zeros(q.shape + (4,))
    jac[..., 0, 0] = -t.Y
    jac[..., 0, 1] = z * c1
    jac[..., 0, 2] = s2 * c1
    jac[..., 0, 3] = zg * c1
    jac[..., 1, 0] = t.X
    jac[..., 1, 1] = z * s1
    jac[..., 1, 2] = s2 * s1
    jac[..., 1, 3] = zg * s1
    jac[..., 2, 1] = design.a1 - t.rho
    jac[..., 2, 2] = t.c2
    jac[..., 2, 3] = -t.rg
    jac[..., 3, 1] = 1.0
    jac[..., 3, 3] = 1.0
    return jac


class _Rates(NamedTuple):
    """Time derivatives of the intermediate terms along ``dq``, shape ``(...)``."""

    w1: FloatArray
    w2: FloatArray
    gd: FloatArray
    rho_dot: FloatArray
    z_dot: FloatArray
    X_dot: FloatArray
    Y_dot: FloatArray


def _rates(t: _Terms, dq: FloatArray) -> _Rates:
    w1, w2, v3 = dq[..., 0], dq[..., 1], dq[..., 2]
    gd = w2 + dq[..., 3]
    rho_dot = t.d3 * t.c2 * w2 + t.s2 * v3 + t.zg * gd
    z_dot = -t.d3 * t.s2 * w2 + t.c2 * v3 - t.rg * gd
    return _Rates(
        w1, w2, gd, rho_dot, z_dot, rho_dot * t.c1 - t.Y * w1, rho_dot * t.s1 + t.X * w1
    )


def jacobian_dot(design: Design, q: ArrayLike, dq: ArrayLike) -> FloatArray:
    """Time derivative of the Jacobian, ``Jdot = d/dt J(q(t))`` at ``q`` moving with ``dq``.

    Parameters
    ----------
    design : Design
    q : array_like, shape (..., 4) [rad, rad, m, rad]
    dq : array_like, shape (..., 4) [rad/s, rad/s, m/s, rad/s]
        Broadcast against ``q``.

    Returns
    -------
    Jdot : ndarray, shape (..., 4, 4) [units of J per s]

    Raises
    ------
    InputError
        Bad shapes, shapes that do not broadcast, or non-finite values.

    References
    ----------
    Paper section 2, acceleration model ``Xddot = Jdot Qdot + J Qddot``.
    """
    q, dq = broadcast_pair("q", q, "dq", dq)
    t = _terms(design, q)
    r = _rates(t, dq)
    c1, s1, w1, w2, gd = t.c1, t.s1, r.w1, r.w2, r.gd
    # columns 2..4 of the X, Y rows are a_j (c1, s1) with a = (Z, s2, zg)
    a_cols = (t.z, t.s2, t.zg)
    a_dots = (r.z_dot, t.c2 * w2, -t.rg * gd)
    jd = np.zeros(q.shape + (4,))
    jd[..., 0, 0] = -r.Y_dot
    jd[..., 1, 0] = r.X_dot
    for j, (aj, ajd) in enumerate(zip(a_cols, a_dots, strict=True), start=1):
        jd[..., 0, j] = ajd * c1 - aj * s1 * w1
        jd[..., 1, j] = ajd * s1 + aj * c1 * w1
    jd[..., 2, 1] = -r.rho_dot
    jd[..., 2, 2] = -t.s2 * w2
    jd[..., 2, 3] = -t.zg * gd
    return jd


def task_velocity(design: Design, q: ArrayLike, dq: ArrayLike) -> FloatArray:
    """Forward velocity map ``xdot = J(q) qdot``.

    Parameters
    ----------
    design : Design
    q : array_like, shape (..., 4) [rad, rad, m, rad]
    dq : array_like, shape (..., 4) [rad/s, rad/s, m/s, rad/s]
        Broadcast against ``q``.

    Returns
    -------
    dx : ndarray, shape (..., 4) [m/s, m/s, m/s, rad/s]
    """
    q, dq = broadcast_pair("q", q, "dq", dq)
    r = _rates(_terms(design, q), dq)
    out = np.empty(q.shape)
    out[..., 0] = r.X_dot
    out[..., 1] = r.Y_dot
    out[..., 2] = r.z_dot
    out[..., 3] = r.gd
    return out


def task_acceleration(design: Design, q: ArrayLike, dq: ArrayLike, ddq: ArrayLike) -> FloatArray:
    """Forward acceleration map ``xddot = Jdot(q, qdot) qdot + J(q) qddot``.

    Parameters
    ----------
    design : Design
    q, dq, ddq : array_like, shape (..., 4)
        Joint positions, velocities [/s] and accelerations [/s^2], broadcast together.

    Returns
    -------
    ddx : ndarray, shape (..., 4) [m/s^2, m/s^2, m/s^2, rad/s^2]
    """
    q, dq = broadcast_pair("q", q, "dq", dq)
    q, ddq = broadcast_pair("q", q, "ddq", ddq)
    dq = np.broadcast_to(dq, q.shape)
    jac = jacobian(design, q)
    jd = jacobian_dot(design, q, dq)
    return np.einsum("...ij,...j->...i", jd, dq) + np.einsum("...ij,...j->...i", jac, ddq)


def _check_regular(t: _Terms, q: FloatArray, tol: float) -> None:
    bad = (np.abs(t.rho) <= tol) | (np.abs(t.d3) <= tol)
    if not bad.any():
        return
    first = first_index(bad)
    rho, d3 = abs(float(t.rho[first])), abs(float(t.d3[first]))
    kinds = []
    if rho <= tol:
        kinds.append(f"type 1 (|rho| = {rho:.3g} m)")
    if d3 <= tol:
        kinds.append(f"type 2 (|d3| = {d3:.3g} m)")
    raise SingularityError(
        f"{sample_label('q', first)} = {np.array2string(q[first], precision=9)} is singular, "
        f"{' and '.join(kinds)} <= singular_tol = {tol:g} m: J is not invertible"
    )


def _solve(t: _Terms, b: FloatArray, zk: float) -> FloatArray:
    """``J^-1 b`` in closed form (``J`` regular).

    The tangential part of ``(bx, by)`` gives ``w1 = dtheta1`` (over ``rho``), the radial
    part ``rho_dot = c1 bx + s1 by + zk w1``; the arm-plane rows then form a rotation by
    ``theta2`` of ``(d3 w2, v3)``.
    """
    c1, s1 = t.c1, t.s1
    bx, by, bz, bphi = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    w1 = (c1 * by - s1 * bx) / t.rho
    rho_dot = c1 * bx + s1 * by + zk * w1
    e = rho_dot - t.zg * bphi  # = d3 c2 w2 + s2 v3
    f = bz + t.rg * bphi  # = -d3 s2 w2 + c2 v3
    c2, s2 = t.c2, t.s2
    out = np.empty(b.shape)
    out[..., 0] = w1
    out[..., 1] = (c2 * e - s2 * f) / t.d3
    out[..., 2] = s2 * e + c2 * f
    out[..., 3] = bphi - out[..., 1]
    return out


def joint_velocity(
    design: Design, q: ArrayLike, dx: ArrayLike, *, singular_tol: float = DEFAULT_SINGULAR_TOL
) -> FloatArray:
    """Inverse velocity map ``qdot = J(q)^-1 xdot`` (closed form).

    Parameters
    ----------
    design : Design
    q : array_like, shape (..., 4) [rad, rad, m, rad]
    dx : array_like, shape (..., 4) [m/s, m/s, m/s, rad/s]
    singular_tol : float
        Configurations with ``|rho|`` or ``|d3|`` within it [m] raise.

    Returns
    -------
    dq : ndarray, shape (..., 4) [rad/s, rad/s, m/s, rad/s]

    Raises
    ------
    SingularityError
        Naming the first singular configuration.
    """
    tol = check_tolerance("singular_tol", singular_tol)
    q, dx = broadcast_pair("q", q, "dx", dx, TASK_NAMES)
    t = _terms(design, q)
    _check_regular(t, q, tol)
    return _solve(t, dx, design.zk)


def joint_acceleration(
    design: Design,
    q: ArrayLike,
    dq: ArrayLike | None,
    dx: ArrayLike | None,
    ddx: ArrayLike,
    *,
    singular_tol: float = DEFAULT_SINGULAR_TOL,
) -> FloatArray:
    """Inverse acceleration map ``qddot = J^-1 (xddot - Jdot(q, qdot) qdot)``.

    Parameters
    ----------
    design : Design
    q : array_like, shape (..., 4) [rad, rad, m, rad]
    dq : array_like, shape (..., 4), or None
        Joint velocities; if None they are computed from ``dx``.
    dx : array_like, shape (..., 4), or None
        Task velocities; used only when ``dq`` is None.
    ddx : array_like, shape (..., 4) [m/s^2, m/s^2, m/s^2, rad/s^2]
    singular_tol : float
        As for :func:`joint_velocity`.

    Returns
    -------
    ddq : ndarray, shape (..., 4) [rad/s^2, rad/s^2, m/s^2, rad/s^2]
    """
    if dq is None:
        if dx is None:
            raise InputError("dq = None: give dq or dx (both are None)")
        dq = joint_velocity(design, q, dx, singular_tol=singular_tol)
    tol = check_tolerance("singular_tol", singular_tol)
    q, dq = broadcast_pair("q", q, "dq", dq)
    q, ddx = broadcast_pair("q", q, "ddx", ddx, TASK_NAMES)
    dq = np.broadcast_to(dq, q.shape)
    t = _terms(design, q)
    _check_regular(t, q, tol)
    jd = jacobian_dot(design, q, dq)
    return _solve(t, ddx - np.einsum("...ij,...j->...i", jd, dq), design.zk)
