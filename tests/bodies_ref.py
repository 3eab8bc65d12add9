"""Reference geometry of the arm's bodies, from the chain's frames and the documented rules.

Independent of :mod:`pipescan.kinematics.bodies` and of ``ArmClearance``: the link segments
and the holder box are built here from :func:`pipescan.kinematics.chain.chain_transforms` (the
frames of ``Rz(theta1) Tx(a1) Ry(theta2) Tz(d3) Ry(theta4) Tx(a4 + xk) Ty(zk) Tz(-yk)
Ry(phik)``) and from the bodies' description in ``docs/config.md`` ([bodies]).
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from pipescan.kinematics.chain import chain_transforms


def segments_from_chain(design, q, r0: float) -> np.ndarray:
    """Link 1, 2, 3 as (3, 2, 3) ends: link 1 from radius ``r0`` in the arm plane to joint 2,
    the slide from joint 2 to joint 4, link 3 from joint 4 along ``a4``."""
    f = chain_transforms(design, np.asarray(q, dtype=float))
    e_r = f[0, :3, 0]  # Rz(theta1) x0
    j2 = f[1, :3, 3]  # after Tx(a1)
    j4 = f[3, :3, 3]  # after Tz(d3)
    end = j4 + design.a4 * f[4, :3, 0]  # along x of the frame after Ry(theta4)
    return np.array([[r0 * e_r, j2], [j2, j4], [j4, end]])


def holder_corners_from_chain(design, q, size, index_to_front: float, mount_deg: float):
    """The 8 corners (8, 3) of the probe holder's box: its contact face through the transducer
    point, ``height`` up from it (against the transducer axis ``x_e``, which points into the
    part), ``length`` along the beam from ``index_to_front`` ahead of the point back, ``width``
    across; the beam is ``z_e`` turned by the mount toward ``y_e``."""
    length, width, height = size
    t = chain_transforms(design, np.asarray(q, dtype=float))[-1]
    p, x_e, y_e, z_e = t[:3, 3], t[:3, 0], t[:3, 1], t[:3, 2]
    m = math.radians(mount_deg)
    beam = math.cos(m) * z_e + math.sin(m) * y_e
    across = np.cross(x_e, beam)
    ahead = min(index_to_front, length)
    return np.array([p - a * x_e + b * beam + c * across
                     for a, b, c in itertools.product((0.0, height), (ahead - length, ahead),
                                                      (-width / 2, width / 2))])  # fmt: skip


def same_points(a, b, atol: float = 1e-9) -> bool:
    """Whether two sets of points (n, 3) are the same, in any order."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape:
        return False
    d = np.linalg.norm(a[:, None, :] - b[None, :, :], axis=-1)
    return bool(np.all(d.min(axis=1) <= atol) and np.all(d.min(axis=0) <= atol))


def distance_to_segment(points, a, b) -> np.ndarray:
    """Distance of each point (..., 3) from the segment ``a``-``b`` (3,)."""
    p = np.asarray(points, dtype=float)
    ab = np.asarray(b, dtype=float) - np.asarray(a, dtype=float)
    denom = float(ab @ ab)
    s = np.zeros(p.shape[:-1]) if denom == 0 else np.clip((p - a) @ ab / denom, 0.0, 1.0)
    return np.linalg.norm(p - (a + s[..., None] * ab), axis=-1)
