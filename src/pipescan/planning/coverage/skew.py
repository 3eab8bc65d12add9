"""Beam heading and skew: where on the surface a mounted probe sends its beam.

The transducer frame is ``R = Rz(theta1) Ry(phi)``, with columns ``x_e`` (the probe axis, into
the part), ``y_e = Rz(theta1) [0, 1, 0]`` (along the joint-2 axis) and ``z_e = Rz(theta1)
[sin phi, 0, cos phi]`` (in the arm plane). A probe mounted at skew ``s`` (degrees, measured
about the probe axis from ``z_e`` toward ``y_e``) sends its beam along the surface direction

    h = P (cos s z_e + sin s y_e), normalised,   P = I - n n^T,

with ``n`` the unit surface normal at the probe point. The **skew error** is the angle between
``h`` and the unit surface direction across the weld toward it. The four joints cannot turn the
probe about the surface normal, so where the arm plane is not across the weld (the tee) no
mount removes the error; :func:`best_mount` picks the mount that keeps the largest error least.

Example: with the probe axis along the inward normal of a cylinder (``phi = pi``, so ``z_e =
-z0``), a circumferential weld below the probe (the ``above`` side, toward ``-z0``) needs
mount 0 and one above it (the ``below`` side) 180; on a longitudinal seam ``y_e`` is the direction
of increasing azimuth, so the ``cw`` side (the weld toward increasing azimuth) needs 90 and the
``ccw`` side 270.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import InputError
from pipescan.planning.coverage.part import MOUNTS_DEG

__all__ = ["beam_heading", "skew_error_deg", "best_mount"]

FloatArray = NDArray[np.float64]


def _unit3(name: str, value: ArrayLike) -> FloatArray:
    v = np.asarray(value, dtype=float)
    if v.ndim < 1 or v.shape[-1] != 3:
        raise InputError(f"{name} must have shape (..., 3), got {v.shape}")
    norm = np.linalg.norm(v, axis=-1, keepdims=True)
    if not np.all(np.isfinite(v)) or np.any(norm == 0.0):
        raise InputError(f"{name} must be finite non-zero vectors")
    return v / norm


def beam_heading(
    theta1: ArrayLike, phi: ArrayLike, normals: ArrayLike, mount_deg: ArrayLike
) -> FloatArray:
    """The beam's unit heading on the surface.

    Parameters
    ----------
    theta1, phi : array_like, shape (...) [rad]
        Joint 1 and the transducer angle ``phi`` of each sample.
    normals : array_like, shape (..., 3)
        The surface normal at the probe point (either sense; normalised here).
    mount_deg : array_like, shape (...) [deg]
        The mount's skew from ``z_e`` toward ``y_e``.

    Returns
    -------
    ndarray, shape (..., 3)
        ``h``, a unit tangent of the surface; NaN where the mount's direction is along the
        normal (no heading on the surface).
    """
    n = _unit3("normals", normals)
    theta1 = np.asarray(theta1, dtype=float)
    phi = np.asarray(phi, dtype=float)
    s = np.radians(np.asarray(mount_deg, dtype=float))
    c1, s1 = np.cos(theta1), np.sin(theta1)
    sp, cp = np.sin(phi), np.cos(phi)
    z_e = np.stack(np.broadcast_arrays(c1 * sp, s1 * sp, cp), axis=-1)
    y_e = np.stack(np.broadcast_arrays(-s1, c1, 0.0 * c1), axis=-1)
    d = np.cos(s)[..., None] * z_e + np.sin(s)[..., None] * y_e
    h = d - np.sum(d * n, axis=-1, keepdims=True) * n
    norm = np.linalg.norm(h, axis=-1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(norm > 1e-12, h / norm, np.nan)


def skew_error_deg(
    theta1: ArrayLike,
    phi: ArrayLike,
    normals: ArrayLike,
    toward: ArrayLike,
    mount_deg: ArrayLike,
) -> FloatArray:
    """The angle [deg] in ``[0, 180]`` between the beam's heading and ``toward``.

    Parameters
    ----------
    theta1, phi : array_like, shape (...) [rad]
    normals : array_like, shape (..., 3)
    toward : array_like, shape (..., 3)
        The surface direction across the weld, toward it (normalised here).
    mount_deg : array_like, shape (...) [deg]

    Returns
    -------
    ndarray, shape (...) [deg]
        ``atan2(|h x t|, h . t)``; NaN where the heading is (see :func:`beam_heading`).
    """
    h = beam_heading(theta1, phi, normals, mount_deg)
    t = _unit3("toward", toward)
    cross = np.linalg.norm(np.cross(h, t), axis=-1)
    dot = np.sum(h * t, axis=-1)
    return np.degrees(np.arctan2(cross, dot))


def best_mount(
    theta1: ArrayLike, phi: ArrayLike, normals: ArrayLike, toward: ArrayLike
) -> tuple[float, float]:
    """The mount of :data:`~pipescan.planning.coverage.part.MOUNTS_DEG` whose largest skew error
    over the samples is least.

    Parameters
    ----------
    theta1, phi : array_like, shape (...) [rad]
    normals, toward : array_like, shape (..., 3)
        As for :func:`skew_error_deg`; every sample of one side.

    Returns
    -------
    (mount_deg, max_error_deg) : (float, float) [deg]
        On a tie the first of ``MOUNTS_DEG`` (0, 90, 180, 270); a mount whose heading is
        undefined at some sample counts as an error of 180 there.
    """
    worst = []
    for mount in MOUNTS_DEG:
        err = skew_error_deg(theta1, phi, normals, toward, mount)
        worst.append(float(np.max(np.nan_to_num(err, nan=180.0), initial=0.0)))
    k = int(np.argmin(worst))
    return MOUNTS_DEG[k], worst[k]
