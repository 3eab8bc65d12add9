"""The direct geometric model ``x = f(q)``, the radial coordinate ``rho`` and the transducer axis.

With ``g = theta2 + theta4`` and ``A = xk + a4`` the model is::

    rho = a1 + d3 sin(theta2) + A cos(g) - yk sin(g)     radial coordinate in the arm plane
    Z   = d3 cos(theta2) - A sin(g) - yk cos(g)
    X   = rho cos(theta1) - zk sin(theta1)
    Y   = rho sin(theta1) + zk cos(theta1)
    phi = g + phik                                       (never wrapped)

so the transducer point is ``Rz(theta1) [rho, zk, Z]`` and the transducer frame's rotation is
``Rz(theta1) Ry(phi)``. The arm-plane terms are computed in one place,
:func:`arm_plane_terms`, which :func:`forward`, :func:`rho` and the Jacobian share; the
mounting offset turned by ``g`` (:func:`mounting_offset`) is shared with the inverse model and
the type-2 circle too. The model is
described in ``docs/kinematics.md``; frames and shapes in ``docs/conventions.md``.

References
----------
Paper section 2, direct geometric model.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from pipescan.kinematics._batch import FloatArray, as_batch
from pipescan.kinematics.design import JOINT_NAMES, Design

__all__ = [
    "ArmPlaneTerms",
    "arm_plane_terms",
    "forward",
    "mounting_offset",
    "rho",
    "transducer_axis",
]


class ArmPlaneTerms(NamedTuple):
    """The transducer point's coordinates in the arm plane and their parts, shape ``(...)``.

    ``rg = A cos(g) - yk sin(g)`` and ``zg = -A sin(g) - yk cos(g)`` are the in-plane radial
    and axial components of the mounting offset turned by ``g`` (``d rg/dg = zg``,
    ``d zg/dg = -rg``); ``rho = a1 + d3 sin(theta2) + rg`` and ``z = d3 cos(theta2) + zg``.
    """

    g: FloatArray
    """``g = theta2 + theta4`` [rad]."""
    c2: FloatArray
    """``cos(theta2)``."""
    s2: FloatArray
    """``sin(theta2)``."""
    rg: FloatArray
    """Radial component of the turned mounting offset [m]."""
    zg: FloatArray
    """Axial component of the turned mounting offset [m]."""
    rho: FloatArray
    """Radial coordinate of the transducer point in the arm plane [m]."""
    z: FloatArray
    """Height ``Z`` of the transducer point [m]."""


def mounting_offset(design: Design, g: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The mounting offset turned by ``g``, in the arm plane: ``(rg, zg)`` [m].

    ``rg = A cos(g) - yk sin(g)`` (radial) and ``zg = -A sin(g) - yk cos(g)`` (axial), with
    ``A = xk + a4``: the transducer point sits at ``(a1 + d3 sin(theta2) + rg, d3 cos(theta2)
    + zg)`` in the arm plane. Shared by the direct and inverse models and the type-2 circle.
    """
    a = design.xk + design.a4
    b = design.yk
    cg, sg = np.cos(g), np.sin(g)
    return a * cg - b * sg, -a * sg - b * cg


def arm_plane_terms(design: Design, q: FloatArray) -> ArmPlaneTerms:
    """The arm-plane terms of checked configurations ``q`` (shape ``(..., 4)``, finite)."""
    t2, d3 = q[..., 1], q[..., 2]
    g = t2 + q[..., 3]
    c2, s2 = np.cos(t2), np.sin(t2)
    rg, zg = mounting_offset(design, g)
    return ArmPlaneTerms(g, c2, s2, rg, zg, design.a1 + d3 * s2 + rg, d3 * c2 + zg)


def rho(design: Design, q: ArrayLike) -> FloatArray:
    """Radial coordinate ``rho`` of the transducer point's projection in the arm plane.

    ``rho = 0`` is the type-1 singularity.

    Parameters
    ----------
    design : Design
    q : array_like, shape (..., 4) [rad, rad, m, rad]

    Returns
    -------
    rho : ndarray, shape (...) [m]
        ``a1 + d3 sin(theta2) + (xk + a4) cos(g) - yk sin(g)``, ``g = theta2 + theta4``.

    Raises
    ------
    InputError
        Wrong last-axis size or a non-finite value (naming the sample).

    References
    ----------
    Paper eq. 15.
    """
    return arm_plane_terms(design, as_batch("q", q, JOINT_NAMES)).rho


def forward(design: Design, q: ArrayLike) -> FloatArray:
    """Direct geometric model ``x = f(q)``.

    Parameters
    ----------
    design : Design
    q : array_like, shape (..., 4) [rad, rad, m, rad]
        ``theta1, theta2, d3, theta4``.

    Returns
    -------
    x : ndarray, shape (..., 4) [m, m, m, rad]
        ``X, Y, Z, phi``; ``phi = theta2 + theta4 + phik`` is not wrapped.

    Raises
    ------
    InputError
        Wrong last-axis size or a non-finite value (naming the sample).

    References
    ----------
    Paper section 2, direct geometric model.
    """
    q = as_batch("q", q, JOINT_NAMES)
    t1 = q[..., 0]
    plane = arm_plane_terms(design, q)
    c1, s1 = np.cos(t1), np.sin(t1)
    out = np.empty(q.shape)
    out[..., 0] = plane.rho * c1 - design.zk * s1
    out[..., 1] = plane.rho * s1 + design.zk * c1
    out[..., 2] = plane.z
    out[..., 3] = plane.g + design.phik
    return out


def transducer_axis(design: Design, q: ArrayLike) -> FloatArray:
    """Transducer axis ``x_e = Rz(theta1) [cos phi, 0, -sin phi]`` in F0 (unit vectors).

    Parameters
    ----------
    design : Design
    q : array_like, shape (..., 4) [rad, rad, m, rad]

    Returns
    -------
    ndarray, shape (..., 3) [-]

    Raises
    ------
    InputError
        Wrong last-axis size or a non-finite value (naming the sample).
    """
    q = as_batch("q", q, JOINT_NAMES)
    t1 = q[..., 0]
    phi = q[..., 1] + q[..., 3] + design.phik
    cp = np.cos(phi)
    out = np.empty(q.shape[:-1] + (3,))
    out[..., 0] = np.cos(t1) * cp
    out[..., 1] = np.sin(t1) * cp
    out[..., 2] = -np.sin(phi)
    return out
