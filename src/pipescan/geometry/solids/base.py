"""The solid protocol, box helpers and the sampled distances of bodies from any solid."""

from __future__ import annotations

import abc
import math
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import InputError

__all__ = ["DEFAULT_STEP", "FloatArray", "Solid", "box_vertices", "point_segment_2d", "unit_vector"]

FloatArray = NDArray[np.float64]

#: Spacing [m] of the samples of a body against a solid with no closed form.
DEFAULT_STEP = 0.002

#: Rows of a body sampled at once (bounds the memory of the sampled distances).
_CHUNK = 1024

#: Samples of the first, coarse pass along a segment.
_COARSE = 17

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

    def capsule_distance(
        self,
        a: ArrayLike,
        b: ArrayLike,
        radius: float,
        *,
        step: float = DEFAULT_STEP,
        far: float | FloatArray = math.inf,
    ) -> FloatArray:
        """Smallest signed distance of capsules (a lower bound within ``step / 2``) [m].

        Parameters
        ----------
        a, b : array_like, shape (n, 3) [m]
            Ends of the capsules' segments.
        radius : float [m]
        step : float [m]
            Spacing of the samples along a segment (solids without a closed form).
        far : float or ndarray, shape (n,) [m]
            A capsule whose bounding sphere is at least this far off is not sampled.

        Returns
        -------
        ndarray, shape (n,)
        """
        pa, pb = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        length = np.linalg.norm(pb - pa, axis=-1)
        bound = self.distance(0.5 * (pa + pb)) - 0.5 * length - radius
        near = np.flatnonzero(bound < far)
        if near.size == 0:
            return bound
        out = bound.copy()
        for lo in range(0, near.size, _CHUNK):
            rows = near[lo : lo + _CHUNK]
            out[rows] = _sampled_segment(self.distance, pa[rows], pb[rows], step) - radius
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
        """Smallest signed distance of boxes (a lower bound within ``step / sqrt 2``) [m].

        Parameters
        ----------
        centre : array_like, shape (n, 3) [m]
        axes : array_like, shape (n, 3, 3)
            Row ``i`` the unit direction of axis ``i`` of each box.
        half : array_like, shape (3,) [m]
            Half sizes (the same for every row).
        step : float [m]
            Spacing of the grid on the faces (solids without a closed form).
        far : float or ndarray, shape (n,) [m]
            A box whose bounding sphere is at least this far off is not sampled.

        Returns
        -------
        ndarray, shape (n,)
        """
        c = np.asarray(centre, dtype=float)
        ax = np.asarray(axes, dtype=float)
        h = np.asarray(half, dtype=float).reshape(3)
        bound = self.distance(c) - float(np.linalg.norm(h))
        near = np.flatnonzero(bound < far)
        if near.size == 0:
            return bound
        local, gap = _face_grid(h, step)
        out = bound.copy()
        for lo in range(0, near.size, _CHUNK):
            rows = near[lo : lo + _CHUNK]
            pts = c[rows, None, :] + np.einsum("ki,nij->nkj", local, ax[rows])
            out[rows] = self.distance(pts).min(axis=1) - gap
        return out


def _sampled_segment(
    f: Callable[[ArrayLike], FloatArray], a: FloatArray, b: FloatArray, step: float
) -> FloatArray:
    """Lower bound of the minimum of a 1-Lipschitz ``f`` on the segments ``a b``, shape (n,).

    ``f`` is sampled at :data:`_COARSE` points (each bounds the stretch within half a spacing
    by its value less that half spacing); the stretch of the lowest bound is sampled again at
    spacing ``step`` (its bound the finer one), until the lowest bound is a fine one.
    """
    n, d = a.shape[0], b - a
    length = np.linalg.norm(d, axis=-1)
    t = np.linspace(0.0, 1.0, _COARSE)
    coarse = f(a[:, None, :] + t[None, :, None] * d[:, None, :])  # (n, C)
    cell = length / (_COARSE - 1)
    bounds = coarse - 0.5 * cell[:, None]
    m = max(2, int(math.ceil(float(cell.max()) / step)) + 1)
    u = np.linspace(-0.5, 0.5, m) / (_COARSE - 1)  # the stretch around a sample
    refined = np.zeros(bounds.shape, dtype=bool)
    rows = np.arange(n)
    for _ in range(_COARSE):  # refine the stretch of the lowest bound until it is a refined one
        j = np.argmin(bounds, axis=1)
        todo = np.flatnonzero(~refined[rows, j])
        if todo.size == 0:
            break
        jt = j[todo]
        tt = np.clip(t[jt][:, None] + u[None, :], 0.0, 1.0)
        fine = f(a[todo, None, :] + tt[..., None] * d[todo, None, :]).min(axis=1)
        fine_bound = fine - 0.5 * length[todo] / ((_COARSE - 1) * (m - 1))
        bounds[todo, jt] = np.maximum(bounds[todo, jt], fine_bound)
        refined[todo, jt] = True
    return bounds.min(axis=1)


def _face_grid(half: FloatArray, step: float) -> tuple[FloatArray, float]:
    """Points on the faces of a box of half sizes ``half`` (local frame), and the largest
    distance from a face point to its nearest grid point."""
    counts = [max(2, int(math.ceil(2.0 * h / step)) + 1) for h in half]
    spacing = [2.0 * h / (n - 1) for h, n in zip(half, counts, strict=True)]
    pts = []
    for axis in range(3):
        i, j = [k for k in range(3) if k != axis]
        u, v = np.meshgrid(np.linspace(-half[i], half[i], counts[i]),
                           np.linspace(-half[j], half[j], counts[j]), indexing="ij")  # fmt: skip
        for sign in (-1.0, 1.0):
            p = np.zeros(u.shape + (3,))
            p[..., axis], p[..., i], p[..., j] = sign * half[axis], u, v
            pts.append(p.reshape(-1, 3))
    gap = max(math.hypot(spacing[i], spacing[j]) / 2.0 for i, j in ((0, 1), (0, 2), (1, 2)))
    return np.concatenate(pts), gap
