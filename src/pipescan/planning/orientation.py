"""The probe's orientation rule and tilt, and the rates of the orientation along a curve.

The orientation rule sets the task angle ``phi`` of a transducer point from the inward surface
normal there: ``phi = atan2(-n_z, n_r)``, ``n_r`` the normal's component along the arm plane's
radial direction ``Rz(theta1) x0`` (``theta1`` the inverse model's azimuth of the point). See
``docs/conventions.md``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.kinematics.manipulator import Manipulator

__all__ = ["orientation_from_normal", "orientation_rates", "tilt_angle"]

FloatArray = NDArray[np.float64]


def orientation_from_normal(
    manipulator: Manipulator, points: ArrayLike, normals: ArrayLike
) -> FloatArray:
    """The orientation rule: ``phi = atan2(-n_z, n_r)`` in the arm plane of each point.

    Parameters
    ----------
    manipulator : Manipulator
    points : array_like, shape (..., 3) [m]
        Transducer points.
    normals : array_like, shape (..., 3)
        Inward unit surface normals at the points.

    Returns
    -------
    phi : ndarray, shape (...) [rad], in ``[-pi, pi]`` (wrapped).
    """
    n = np.asarray(normals, dtype=float)
    theta1 = manipulator.arm_azimuth(points)
    n_r = n[..., 0] * np.cos(theta1) + n[..., 1] * np.sin(theta1)
    return np.arctan2(-n[..., 2], n_r)


def tilt_angle(axis: ArrayLike, normals: ArrayLike) -> FloatArray:
    """Angle between the transducer axis ``x_e`` and the inward normal ``n`` [rad].

    Parameters
    ----------
    axis, normals : array_like, shape (..., 3)
        Unit vectors.

    Returns
    -------
    ndarray, shape (...) [rad], in ``[0, pi]`` (``atan2`` of the cross and dot products).
    """
    a = np.asarray(axis, dtype=float)
    n = np.asarray(normals, dtype=float)
    return np.arctan2(np.linalg.norm(np.cross(a, n), axis=-1), np.sum(a * n, axis=-1))


def orientation_rates(
    manipulator: Manipulator,
    pos: FloatArray,
    d1: FloatArray,
    d2: FloatArray,
    n: FloatArray,
    n1: FloatArray,
    n2: FloatArray,
) -> tuple[FloatArray, FloatArray]:
    """``dphi/du`` and ``d2phi/du2`` of the orientation rule along a curve, analytic.

    ``phi = atan2(B, A)`` with ``A = n . e_r(theta1)``, ``B = -n_z``; the arm azimuth is
    ``theta1 = atan2(Y, X) - atan2(zk, V)``, ``V = sqrt(X^2 + Y^2 - zk^2)`` (chain rule).

    Parameters
    ----------
    manipulator : Manipulator
    pos, d1, d2 : ndarray, shape (n, 3)
        The curve's points [m] and derivatives in its parameter ``u``.
    n, n1, n2 : ndarray, shape (n, 3)
        The inward normal at the points and its first two derivatives in ``u``.

    Returns
    -------
    phi_u, phi_uu : ndarray, shape (n,) [rad per unit of ``u``, and squared]
    """
    zk = manipulator.design.zk
    x, y, x1, y1, x2, y2 = pos[:, 0], pos[:, 1], d1[:, 0], d1[:, 1], d2[:, 0], d2[:, 1]
    rho2 = x * x + y * y
    cross, dot = x * y1 - y * x1, x * x1 + y * y1
    psi1 = cross / rho2
    psi2 = ((x * y2 - y * x2) * rho2 - 2.0 * cross * dot) / (rho2 * rho2)
    v = np.sqrt(rho2 - zk * zk)
    v1 = dot / v
    v2 = (x1 * x1 + y1 * y1 + x * x2 + y * y2 - v1 * v1) / v
    th1 = psi1 + zk * v1 / rho2
    th2 = psi2 + zk * (v2 * rho2 - 2.0 * v1 * dot) / (rho2 * rho2)
    theta1 = manipulator.arm_azimuth(pos)
    c1, s1 = np.cos(theta1), np.sin(theta1)
    a = n[:, 0] * c1 + n[:, 1] * s1
    n_t = -n[:, 0] * s1 + n[:, 1] * c1
    n1_t = -n1[:, 0] * s1 + n1[:, 1] * c1
    a1 = n1[:, 0] * c1 + n1[:, 1] * s1 + th1 * n_t
    a2 = n2[:, 0] * c1 + n2[:, 1] * s1 + 2.0 * th1 * n1_t + th2 * n_t - th1 * th1 * a
    b, b1, b2 = -n[:, 2], -n1[:, 2], -n2[:, 2]
    den = a * a + b * b
    num = a * b1 - b * a1
    phi1 = num / den
    phi2 = ((a * b2 - b * a2) * den - 2.0 * num * (a * a1 + b * b1)) / (den * den)
    return phi1, phi2
