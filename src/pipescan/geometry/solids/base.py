"""The solid protocol, box helpers and the refined distances of bodies from any solid."""

from __future__ import annotations

import abc
import math
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import InputError
from pipescan.geometry.solids.refine import lowest_on_patches

__all__ = [
    "DEFAULT_STEP", "FloatArray", "Solid", "box_vertices", "patch_reach", "point_segment_2d",
    "taylor_patch", "unit_vector",
]  # fmt: skip

FloatArray = NDArray[np.float64]

#: The finest patch [m] a body is cut into against a solid with no closed form.
DEFAULT_STEP = 0.002

#: Rows of a body refined at once (bounds the memory of the refinement).
_CHUNK = 1024

#: Patches a segment is first cut into.
_SEGMENT_PIECES = 4

#: The first patches of a box's face are at most this many ``step`` long.
_FACE_PIECE = 10.0

#: A patch is refined while its bound is more than ``step`` times this below the best value.
_SLACK = 0.25

# The box's twelve edges as pairs of vertex indices; vertex k has signs (bit 0, 1, 2) of k.
_EDGES = np.array([(k, k | (1 << a)) for a in range(3) for k in range(8) if not k & (1 << a)])
_SIGNS = np.array([[1.0 if k & (1 << i) else -1.0 for i in range(3)] for k in range(8)])


def unit_vector(name: str, v: ArrayLike) -> FloatArray:
    a = np.asarray(v, dtype=float).reshape(3)
    n = float(np.linalg.norm(a))
    if not (math.isfinite(n) and n > 1e-12):
        raise InputError(f"{name} must be a finite non-zero vector, got {a.tolist()!r}")
    return a / n


def box_vertices(centre: ArrayLike, axes: ArrayLike, half: ArrayLike) -> FloatArray:
    """The eight vertices of boxes, shape (..., 8, 3) [m].

    Parameters
    ----------
    centre : array_like, shape (..., 3) [m]
    axes : array_like, shape (..., 3, 3)
        Row ``i`` is the unit direction of the box's ``i``-th axis.
    half : array_like, shape (3,) or (..., 3) [m]
        Half the box's size along each axis.
    """
    c = np.asarray(centre, dtype=float)
    ax = np.asarray(axes, dtype=float)
    h = np.asarray(half, dtype=float)
    scaled = ax * h[..., :, None]  # (..., 3, 3)
    return c[..., None, :] + np.matmul(_SIGNS, scaled)


def point_segment_2d(ax: FloatArray, ay: FloatArray, bx: FloatArray, by: FloatArray) -> FloatArray:
    """Distance from the origin to the 2-D segments ``a b``, shape of the inputs."""
    dx, dy = bx - ax, by - ay
    ll = dx * dx + dy * dy
    t = np.clip(-(ax * dx + ay * dy) / np.where(ll > 0.0, ll, 1.0), 0.0, 1.0)
    return np.hypot(ax + t * dx, ay + t * dy)


class Solid(abc.ABC):
    """A solid the arm must keep clear of; see the module's description.

    Attributes
    ----------
    name : str
        What the solid is (``"pipe"``, ``"run"``, ``"cap"``...), for messages.
    """

    name: str

    @property
    def convex(self) -> bool:
        """Whether the solid is convex (its signed distance then convex along any line)."""
        return False

    @abc.abstractmethod
    def distance(self, points: ArrayLike) -> FloatArray:
        """Signed distance of points, positive outside [m].

        Parameters
        ----------
        points : array_like, shape (..., 3) [m]

        Returns
        -------
        ndarray, shape (...)
        """

    def patch_distance(
        self, centre: FloatArray, u: FloatArray, v: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """A lower bound of the signed distance over parallelograms, and its value at a point of
        each (an upper bound of the smallest value).

        The patches are ``centre + a u + b v`` with ``|a|, |b| <= 1``. Here from the value at
        the centre less the farthest a patch point lies from it (a signed distance changes by
        at most the distance moved); solids that know more override it.

        Parameters
        ----------
        centre, u, v : ndarray, shape (m, 3) [m]
            Centres and half edges.

        Returns
        -------
        lower : ndarray, shape (m,) [m]
        point : ndarray, shape (m, 3) [m]
        value : ndarray, shape (m,) [m]
            The signed distance at ``point``.
        """
        value = self.distance(centre)
        return value - patch_reach(u, v), centre, value

    def capsule_distance(
        self,
        a: ArrayLike,
        b: ArrayLike,
        radius: float,
        *,
        step: float = DEFAULT_STEP,
        far: float | FloatArray = math.inf,
    ) -> FloatArray:
        """Smallest signed distance of capsules (a lower bound; see the module's text) [m].

        Parameters
        ----------
        a, b : array_like, shape (n, 3) [m]
            Ends of the capsules' segments.
        radius : float [m]
        step : float [m]
            The finest piece a segment is cut into (solids without a closed form): the bound
            is within ``step / 4`` of the truth, or ``step / 2`` where the solid bounds a
            piece from its value at the centre alone.
        far : float or ndarray, shape (n,) [m]
            A capsule bounded at least this far off (by its bounding sphere, or while refined)
            may return that bound.

        Returns
        -------
        ndarray, shape (n,)
        """
        pa, pb = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        length = np.linalg.norm(pb - pa, axis=-1)
        bound = self.distance(0.5 * (pa + pb)) - 0.5 * length - radius
        limit = np.broadcast_to(np.asarray(far, dtype=float), bound.shape)
        near = np.flatnonzero(bound < limit)
        if near.size == 0:
            return bound
        out = bound.copy()
        k = _SEGMENT_PIECES
        t = (np.arange(k) + 0.5) / k
        for lo in range(0, near.size, _CHUNK):
            rows = near[lo : lo + _CHUNK]
            a0, d = pa[rows], pb[rows] - pa[rows]
            centre = (a0[:, None, :] + t[None, :, None] * d[:, None, :]).reshape(-1, 3)
            u = np.repeat(d / (2 * k), k, axis=0)
            row = np.repeat(np.arange(rows.size), k)
            low = lowest_on_patches(self.patch_distance, row, centre, u, np.zeros_like(u),
                                    rows.size, far=limit[rows] + radius, slack=_SLACK * step,
                                    floor=step)  # fmt: skip
            out[rows] = low - radius
        return out

    def box_distance(
        self,
        centre: ArrayLike,
        axes: ArrayLike,
        half: ArrayLike,
        *,
        step: float = DEFAULT_STEP,
        far: float | FloatArray = math.inf,
    ) -> FloatArray:
        """Smallest signed distance of boxes' faces (a lower bound; see the module's text) [m].

        The faces' smallest distance is the box's wherever the box is outside the solid.

        Parameters
        ----------
        centre : array_like, shape (n, 3) [m]
        axes : array_like, shape (n, 3, 3)
            Row ``i`` the unit direction of axis ``i`` of each box.
        half : array_like, shape (3,) [m]
            Half sizes (the same for every row).
        step : float [m]
            The finest patch a face is cut into (solids without a closed form): the bound is
            within ``step / 4`` of the truth, or ``step / sqrt 2`` where the solid bounds a
            patch from its value at the centre alone.
        far : float or ndarray, shape (n,) [m]
            A box bounded at least this far off (by its bounding sphere, or while refined) may
            return that bound.

        Returns
        -------
        ndarray, shape (n,)
        """
        c = np.asarray(centre, dtype=float)
        ax = np.asarray(axes, dtype=float)
        h = np.asarray(half, dtype=float).reshape(3)
        bound = self.distance(c) - float(np.linalg.norm(h))
        limit = np.broadcast_to(np.asarray(far, dtype=float), bound.shape)
        near = np.flatnonzero(bound < limit)
        if near.size == 0:
            return bound
        local, lu, lv = _face_patches(h, _FACE_PIECE * step)
        k = local.shape[0]
        out = bound.copy()
        for lo in range(0, near.size, _CHUNK):
            rows = near[lo : lo + _CHUNK]
            frame = ax[rows]
            pts = (c[rows, None, :] + np.einsum("ki,nij->nkj", local, frame)).reshape(-1, 3)
            u = np.einsum("ki,nij->nkj", lu, frame).reshape(-1, 3)
            v = np.einsum("ki,nij->nkj", lv, frame).reshape(-1, 3)
            row = np.repeat(np.arange(rows.size), k)
            out[rows] = lowest_on_patches(self.patch_distance, row, pts, u, v, rows.size,
                                          far=limit[rows], slack=_SLACK * step,
                                          floor=step)  # fmt: skip
        return out


def patch_reach(u: FloatArray, v: FloatArray) -> FloatArray:
    """How far the farthest point of the patches ``c + a u + b v`` (``|a|, |b| <= 1``) lies
    from their centres, shape (m,) [m]: the longer half diagonal."""
    return np.sqrt(np.maximum(np.einsum("ij,ij->i", u + v, u + v),
                              np.einsum("ij,ij->i", u - v, u - v)))  # fmt: skip


def taylor_patch(
    distance: Callable[[ArrayLike], FloatArray],
    centre: FloatArray,
    u: FloatArray,
    v: FloatArray,
    value: FloatArray,
    gradient: FloatArray,
    bend: FloatArray,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """A patch bound (:meth:`Solid.patch_distance`) from the value and gradient at the centres
    and a bound on how fast the distance bends down across each patch.

    Where the distance is twice differentiable across a patch with every second derivative at
    least ``-bend`` (``bend >= 0``; ``inf`` where not known), Taylor's theorem with the
    remainder bounds it below by ``value - |g . u| - |g . v| - bend reach^2 / 2`` (``reach``
    from :func:`patch_reach`), and by ``value - reach`` everywhere (a signed distance is
    1-Lipschitz); the larger is returned. A convex distance (``bend = 0``) may take a
    subgradient, zero where it has a kink. The point is the patch's corner lowest along the
    gradient, or the centre if that is lower.

    Parameters
    ----------
    distance : callable
        The solid's signed distance of points.
    centre, u, v : ndarray, shape (m, 3) [m]
    value : ndarray, shape (m,) [m]
        The distance at the centres.
    gradient : ndarray, shape (m, 3)
        Its gradient there (any finite vector where ``bend`` is ``inf``).
    bend : ndarray, shape (m,) [1/m]

    Returns
    -------
    lower, point, value : as :meth:`Solid.patch_distance`
    """
    reach = patch_reach(u, v)
    gu, gv = np.einsum("ij,ij->i", gradient, u), np.einsum("ij,ij->i", gradient, v)
    known = np.isfinite(bend)
    second = value - np.abs(gu) - np.abs(gv) - 0.5 * np.where(known, bend, 0.0) * reach**2
    lower = np.where(known, np.maximum(second, value - reach), value - reach)
    corner = centre - np.sign(gu)[:, None] * u - np.sign(gv)[:, None] * v
    at_corner = distance(corner)
    lowest = at_corner < value
    return lower, np.where(lowest[:, None], corner, centre), np.minimum(at_corner, value)


def _face_patches(half: FloatArray, piece: float) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The first patches of the six faces of a box of half sizes ``half`` (local frame), each at
    most ``piece`` long: their centres, shape (k, 3), and half edges, shape (k, 3) each."""
    counts = [max(1, int(math.ceil(2.0 * h / piece - 1e-9))) for h in half]
    centres, us, vs = [], [], []
    for axis in range(3):
        i, j = [k for k in range(3) if k != axis]
        hi, hj = half[i] / counts[i], half[j] / counts[j]
        a = -half[i] + (2 * np.arange(counts[i]) + 1) * hi
        b = -half[j] + (2 * np.arange(counts[j]) + 1) * hj
        ua, vb = np.meshgrid(a, b, indexing="ij")
        for sign in (-1.0, 1.0):
            p = np.zeros(ua.shape + (3,))
            p[..., axis], p[..., i], p[..., j] = sign * half[axis], ua, vb
            centres.append(p.reshape(-1, 3))
            u, v = np.zeros((ua.size, 3)), np.zeros((ua.size, 3))
            u[:, i], v[:, j] = hi, hj
            us.append(u)
            vs.append(v)
    return np.concatenate(centres), np.concatenate(us), np.concatenate(vs)
