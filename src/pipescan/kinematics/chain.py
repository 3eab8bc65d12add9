"""The manipulator as a chain of elementary transforms: the frames behind the URDF and pictures.

The chain that reproduces the direct geometric model exactly is::

    Rz(theta1) Tx(a1) Ry(theta2) Tz(d3) Ry(theta4) Tx(a4 + xk) Ty(zk) Tz(-yk) Ry(phik)

Its final frame is the transducer frame ``R = Rz(theta1) Ry(phi)`` at the transducer point. The
URDF writer (:mod:`pipescan.io.urdf`) writes one joint per joint coordinate along this chain,
and the pictures draw the arm from :func:`link_points`, so what is drawn and what is exported
are one model. The model is described in ``docs/kinematics.md``.

References
----------
Paper section 2, direct geometric model.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from pipescan.kinematics._batch import FloatArray, as_batch
from pipescan.kinematics.design import JOINT_NAMES, Design

__all__ = ["CHAIN_STEPS", "chain_transforms", "link_points"]

CHAIN_STEPS: tuple[str, ...] = (
    "Rz(theta1)",
    "Tx(a1)",
    "Ry(theta2)",
    "Tz(d3)",
    "Ry(theta4)",
    "Tx(a4 + xk)",
    "Ty(zk)",
    "Tz(-yk)",
    "Ry(phik)",
)
"""The elementary steps of the chain, in order; :func:`chain_transforms` returns the frame
after each."""

# The frames whose origins link_points draws: after Rz(theta1) (the base origin), Tx(a1)
# (joint 2), Tz(d3) (joint 4), Tx(a4 + xk), Ty(zk) and Tz(-yk) (the transducer point).
_POINT_STEPS = (0, 1, 3, 5, 6, 7)


def _rot(axis: str, angle: FloatArray) -> FloatArray:
    """Homogeneous rotations about ``axis`` ("y" or "z"), shape (..., 4, 4)."""
    c, s = np.cos(angle), np.sin(angle)
    out = np.zeros(angle.shape + (4, 4))
    out[..., 3, 3] = 1.0
    if axis == "z":
        out[..., 0, 0], out[..., 0, 1], out[..., 1, 0], out[..., 1, 1] = c, -s, s, c
        out[..., 2, 2] = 1.0
    else:  # "y"
        out[..., 0, 0], out[..., 0, 2], out[..., 2, 0], out[..., 2, 2] = c, s, -s, c
        out[..., 1, 1] = 1.0
    return out


def _trans(axis: int, dist: FloatArray) -> FloatArray:
    """Homogeneous translations along coordinate ``axis`` (0, 1, 2), shape (..., 4, 4)."""
    out = np.broadcast_to(np.eye(4), dist.shape + (4, 4)).copy()
    out[..., axis, 3] = dist
    return out


def chain_transforms(design: Design, q: ArrayLike) -> FloatArray:
    """Cumulative frames of the manipulator's chain, base to transducer.

    Parameters
    ----------
    design : Design
        Design parameters ``a1, a4, xk, yk, zk, phik`` [m, rad].
    q : array_like, shape (..., 4)
        Joint coordinates ``(theta1, theta2, d3, theta4)`` [rad, rad, m, rad].

    Returns
    -------
    ndarray, shape (..., 9, 4, 4)
        Base-frame poses after each elementary step of :data:`CHAIN_STEPS`, ``Rz(theta1)
        Tx(a1) Ry(theta2) Tz(d3) Ry(theta4) Tx(a4 + xk) Ty(zk) Tz(-yk) Ry(phik)``; the last is
        the transducer frame.

    Raises
    ------
    InputError
        If ``q`` does not have shape (..., 4) or is not finite (naming the sample).

    References
    ----------
    Paper section 2, direct geometric model.
    """
    qa = as_batch("q", q, JOINT_NAMES)
    shape = qa.shape[:-1]
    const = np.ones(shape)
    steps = (
        _rot("z", qa[..., 0]),
        _trans(0, design.a1 * const),
        _rot("y", qa[..., 1]),
        _trans(2, qa[..., 2]),
        _rot("y", qa[..., 3]),
        _trans(0, (design.a4 + design.xk) * const),
        _trans(1, design.zk * const),
        _trans(2, -design.yk * const),
        _rot("y", design.phik * const),
    )
    frames = np.empty(shape + (len(steps), 4, 4))
    acc = steps[0]
    frames[..., 0, :, :] = acc
    for i, step in enumerate(steps[1:], start=1):  # nine fixed steps, each batched
        acc = acc @ step
        frames[..., i, :, :] = acc
    return frames


def link_points(design: Design, q: ArrayLike) -> FloatArray:
    """Points to draw the manipulator as a polyline, base axis to transducer point.

    Parameters
    ----------
    design : Design
        Design parameters [m, rad].
    q : array_like, shape (..., 4)
        Joint coordinates [rad, rad, m, rad].

    Returns
    -------
    ndarray, shape (..., 6, 3)
        Base-frame points [m]: the base origin on the pipe axis, joint 2 (at radius ``a1``),
        joint 4 (the wrist, ``d3`` along the slide), then the ends of the offsets ``a4 + xk``,
        ``zk`` and ``-yk``; the last point is the transducer point ``forward(q)[:3]``.

    Raises
    ------
    InputError
        If ``q`` does not have shape (..., 4) or is not finite (naming the sample).
    """
    frames = chain_transforms(design, q)
    return frames[..., :3, 3][..., list(_POINT_STEPS), :]
