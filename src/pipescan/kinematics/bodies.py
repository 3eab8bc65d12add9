"""The arm's bodies along its chain: the three link segments and the transducer frame.

Along the chain ``Rz(theta1) Tx(a1) Ry(theta2) Tz(d3) Ry(theta4) Tx(a4 + xk) Ty(zk) Tz(-yk)
Ry(phik)`` (:mod:`pipescan.kinematics.chain`), with ``e_r = Rz(theta1) x0`` the arm plane's
radial direction, ``e_y = Rz(theta1) y0`` the joint-2 axis and ``g = theta2 + theta4``:

- link 1 runs radially in the plane ``Z = 0`` from radius ``r0`` (where it leaves the clamp
  ring) to the joint-2 axis at ``J2 = a1 e_r``;
- link 2, the slide, from ``J2`` to the joint-4 axis at ``J4 = J2 + d3 (sin theta2 e_r + cos
  theta2 z0)``;
- link 3 from ``J4`` to the end of ``a4``, ``J4 + a4 (cos g e_r - sin g z0)``.

The closed forms here give the same points as the chain's frames, without 4x4 products, so
that they can be taken on every sample of a plan.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from pipescan.kinematics._batch import FloatArray, as_batch
from pipescan.kinematics.design import JOINT_NAMES, Design

__all__ = ["LINK_NAMES", "link_segments", "transducer_frame"]

#: The links, in chain order.
LINK_NAMES: tuple[str, ...] = ("link1", "link2", "link3")


def _arm_axes(theta1: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``e_r``, ``e_y`` and ``z0``, shape (..., 3) each."""
    c, s = np.cos(theta1), np.sin(theta1)
    zero = np.zeros_like(c)
    e_r = np.stack([c, s, zero], axis=-1)
    e_y = np.stack([-s, c, zero], axis=-1)
    z0 = np.stack([zero, zero, np.ones_like(c)], axis=-1)
    return e_r, e_y, z0


def link_segments(design: Design, q: ArrayLike, *, r0: float = 0.0) -> FloatArray:
    """The segments of the three links.

    Parameters
    ----------
    design : Design
        ``a1`` and ``a4`` [m].
    q : array_like, shape (..., 4)
        Joint coordinates [rad, rad, m, rad].
    r0 : float [m]
        Radius where link 1 starts (the clamp ring's outside).

    Returns
    -------
    ndarray, shape (..., 3, 2, 3)
        For link 1, 2, 3 (in order) the start and end points [m] in the base frame.

    Raises
    ------
    InputError
        If ``q`` does not have shape (..., 4) or is not finite.
    """
    qa = as_batch("q", q, JOINT_NAMES)
    t1, t2, d3, t4 = (qa[..., i] for i in range(4))
    e_r, _, z0 = _arm_axes(t1)
    g = (t2 + t4)[..., None]
    j2 = design.a1 * e_r
    j4 = j2 + d3[..., None] * (np.sin(t2)[..., None] * e_r + np.cos(t2)[..., None] * z0)
    end = j4 + design.a4 * (np.cos(g) * e_r - np.sin(g) * z0)
    start = float(r0) * e_r
    return np.stack([np.stack([start, j2], axis=-2), np.stack([j2, j4], axis=-2),
                     np.stack([j4, end], axis=-2)], axis=-3)  # fmt: skip


def transducer_frame(design: Design, q: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """The transducer point and frame ``R = Rz(theta1) Ry(phi)``.

    Parameters
    ----------
    design : Design
    q : array_like, shape (..., 4)
        Joint coordinates [rad, rad, m, rad].

    Returns
    -------
    point : ndarray, shape (..., 3) [m]
        ``forward(q)[:3]``.
    axes : ndarray, shape (..., 3, 3)
        Rows ``x_e`` (the transducer axis), ``y_e`` (along the joint axes) and ``z_e``: the
        columns of ``R``.

    Raises
    ------
    InputError
        If ``q`` does not have shape (..., 4) or is not finite.
    """
    qa = as_batch("q", q, JOINT_NAMES)
    t1, t2, d3, t4 = (qa[..., i] for i in range(4))
    e_r, e_y, z0 = _arm_axes(t1)
    g = (t2 + t4)[..., None]
    x4 = np.cos(g) * e_r - np.sin(g) * z0
    z4 = np.sin(g) * e_r + np.cos(g) * z0
    j4 = design.a1 * e_r + d3[..., None] * (np.sin(t2)[..., None] * e_r
                                            + np.cos(t2)[..., None] * z0)  # fmt: skip
    point = j4 + (design.a4 + design.xk) * x4 + design.zk * e_y - design.yk * z4
    phi = g + design.phik
    x_e = np.cos(phi) * e_r - np.sin(phi) * z0
    z_e = np.sin(phi) * e_r + np.cos(phi) * z0
    return point, np.stack([x_e, e_y, z_e], axis=-2)
