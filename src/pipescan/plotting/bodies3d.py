"""The arm's bodies in 3D: the link capsules, the probe holder's box and the clamp ring.

What is drawn is the clearance check's own bodies
(:class:`~pipescan.planning.arm_clearance.ArmClearance`): the capsules of
:func:`~pipescan.kinematics.bodies.link_segments` (link 1 from where it leaves the clamp ring)
at their radii ``link_radius``, the whole holder box of
:meth:`~pipescan.planning.arm_clearance.ArmClearance.holder_box` at the probe's mount on the
sample's side, and the clamp ring, the band ``ring_radii`` (inner, outer) by ``ring_width``
around the clamped pipe at ``Z = 0``.

Each body is a mesh of flat quadrilaterals whose vertices lie on the body's surface: a capsule
is ``around`` facets round and ``cap`` rings of facets over each end's half sphere (its
vertices are at exactly the radius from its segment), the box its six faces, the ring its
outer face and its two side faces. The facets are shaded by a light from the camera's side
(two-sided Lambert: ``0.4 + 0.6 |n . l|`` of the body's colour), so that a capsule reads as a
tube and not as a flat band; the box is translucent. matplotlib is imported only in the
drawing functions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.kinematics.bodies import link_segments

if TYPE_CHECKING:  # pragma: no cover
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection
    from mpl_toolkits.mplot3d.axes3d import Axes3D

    from pipescan.planning.arm_clearance import ArmClearance

__all__ = [
    "AROUND",
    "BODY_ZORDER",
    "CAP",
    "HOLDER_ALPHA",
    "HOLDER_RGB",
    "LINK_RGB",
    "RING_RGB",
    "BodyMesh",
    "body_mesh",
    "box_faces",
    "capsule_quads",
    "clip_to_box",
    "draw_bodies",
    "draw_clamp_ring",
    "light_from_view",
    "ring_quads",
    "shade",
    "update_bodies",
]

FloatArray = NDArray[np.float64]

#: Facets round a capsule.
AROUND = 12
#: Rings of facets over each end of a capsule (a quarter turn).
CAP = 3

#: Colours (RGB) of the links and of the holder, and the holder's opacity.
LINK_RGB = (0.27, 0.45, 0.72)
HOLDER_RGB = (0.85, 0.25, 0.2)
HOLDER_ALPHA = 0.38
RING_RGB = (0.66, 0.67, 0.71)
#: Drawing order of the bodies: over the lines of the path (2), under markers drawn above them.
BODY_ZORDER = 2.5


def _unit(v: FloatArray) -> FloatArray:
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.where(n > 0, n, 1.0)


def _frame(axis: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Two unit vectors (..., 3) at right angles to the unit ``axis`` (..., 3) and each other."""
    helper = np.where(np.abs(axis[..., 2:3]) < 0.9, [0.0, 0.0, 1.0], [1.0, 0.0, 0.0])
    u = _unit(np.cross(axis, helper))
    return u, np.cross(axis, u)


def capsule_quads(
    a: ArrayLike, b: ArrayLike, radius: ArrayLike, *, around: int = AROUND, cap: int = CAP,
    along: int = 1,
) -> FloatArray:  # fmt: skip
    """The facets of the capsules of radius ``radius`` round the segments ``a``-``b``.

    Parameters
    ----------
    a, b : array_like, shape (..., 3) [m]
        The segments' ends.
    radius : float or array_like, shape (...) [m]
    around : int
        Facets round the axis.
    cap : int
        Rings of facets over each end's half sphere (from the pole to the equator).
    along : int
        Rings of facets along the cylinder between the ends (shorter facets sort better by
        depth against other bodies near them).

    Returns
    -------
    ndarray, shape (..., (2 cap + along) around, 4, 3) [m]
        Quadrilaterals; a facet at a pole has two equal vertices. Every vertex is at
        ``radius`` from the segment. A segment of zero length gives a sphere.
    """
    pa, pb = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    r = np.asarray(radius, dtype=float)[..., None, None, None]
    axis = _unit(pb - pa)
    axis = np.where(np.linalg.norm(pb - pa, axis=-1, keepdims=True) > 0, axis, [0.0, 0.0, 1.0])
    u, v = _frame(axis)
    t = np.linspace(0.0, 2 * math.pi, around, endpoint=False)
    spoke = np.cos(t)[:, None] * u[..., None, :] + np.sin(t)[:, None] * v[..., None, :]
    polar = np.linspace(0.0, 0.5 * math.pi, cap + 1)  # from the pole to the equator
    # per ring: where between a and b, and the radius's parts along the axis and along a spoke
    cyl = np.arange(1, along) / along
    where = np.concatenate([np.zeros(cap + 1), cyl, np.ones(cap + 1)])
    lengthwise = np.concatenate([-np.cos(polar), np.zeros(along - 1), np.cos(polar[::-1])])
    outward = np.concatenate([np.sin(polar), np.ones(along - 1), np.sin(polar[::-1])])
    grid = (pa[..., None, None, :] + where[:, None, None] * (pb - pa)[..., None, None, :]
            + r * (lengthwise[:, None, None] * axis[..., None, None, :]
                   + outward[:, None, None] * spoke[..., None, :, :]))  # fmt: skip
    return _grid_quads(grid)  # grid: (..., rings, around, 3)


def _grid_quads(grid: FloatArray) -> FloatArray:
    """Quadrilaterals (..., (rings - 1) around, 4, 3) between rings of a closed grid
    (..., rings, around, 3)."""
    nxt = np.roll(grid, -1, axis=-2)
    quads = np.stack([grid[..., :-1, :, :], grid[..., 1:, :, :], nxt[..., 1:, :, :],
                      nxt[..., :-1, :, :]], axis=-2)  # fmt: skip
    return quads.reshape(grid.shape[:-3] + (-1, 4, 3))


#: Corner signs of the box's faces, one row of 4 corners per face.
_FACE_SIGNS = np.array([
    [[-1, -1, -1], [-1, 1, -1], [-1, 1, 1], [-1, -1, 1]],
    [[1, -1, -1], [1, 1, -1], [1, 1, 1], [1, -1, 1]],
    [[-1, -1, -1], [1, -1, -1], [1, -1, 1], [-1, -1, 1]],
    [[-1, 1, -1], [1, 1, -1], [1, 1, 1], [-1, 1, 1]],
    [[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1]],
    [[-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]],
], dtype=float)  # fmt: skip


def box_faces(centre: ArrayLike, axes: ArrayLike, half: ArrayLike) -> FloatArray:
    """The six faces of boxes.

    Parameters
    ----------
    centre : array_like, shape (..., 3) [m]
    axes : array_like, shape (..., 3, 3)
        Rows: the box's unit axes.
    half : array_like, shape (3,) or (..., 3) [m]
        Half sizes along them.

    Returns
    -------
    ndarray, shape (..., 6, 4, 3) [m]
        Each face's four corners, in order round it.
    """
    c = np.asarray(centre, dtype=float)
    ax = np.asarray(axes, dtype=float)
    h = np.asarray(half, dtype=float)
    offsets = np.einsum("fki,...i,...ij->...fkj", _FACE_SIGNS, np.broadcast_to(h, c.shape), ax)
    return c[..., None, None, :] + offsets


def ring_quads(inner: float, outer: float, width: float, *, around: int = 72) -> FloatArray:
    """The clamp ring's outer face and its two side faces about ``z0``, centred on ``Z = 0``.

    Returns
    -------
    ndarray, shape (3 around, 4, 3) [m]
    """
    t = np.linspace(0.0, 2 * math.pi, around, endpoint=False)
    c, s = np.cos(t), np.sin(t)
    h = 0.5 * width

    def circle(r: float, z: float) -> FloatArray:
        return np.stack([r * c, r * s, np.full_like(c, z)], axis=-1)

    faces = [np.stack([circle(outer, -h), circle(outer, h)]),
             np.stack([circle(inner, h), circle(outer, h)]),
             np.stack([circle(inner, -h), circle(outer, -h)])]  # fmt: skip
    return np.concatenate([_grid_quads(f) for f in faces])


def _clip_polygon(poly: FloatArray, axis: int, bound: float, keep_below: bool) -> FloatArray:
    """One polygon (m, 3) cut by the plane ``x[axis] = bound``, the side ``<=`` (or ``>=``)
    kept (Sutherland-Hodgman)."""
    d = poly[:, axis] - bound
    if not keep_below:
        d = -d
    out = []
    for k in range(len(poly)):
        p, q = poly[k], poly[(k + 1) % len(poly)]
        dp, dq = d[k], d[(k + 1) % len(poly)]
        if dp <= 0:
            out.append(p)
        if (dp < 0 < dq) or (dq < 0 < dp):
            out.append(p + (dp / (dp - dq)) * (q - p))
    return np.asarray(out, dtype=float).reshape(-1, 3)


def clip_to_box(
    quads: FloatArray, lo: ArrayLike, hi: ArrayLike
) -> tuple[list[FloatArray], NDArray[np.intp]]:
    """The parts of facets (k, m, 3) inside the box ``lo..hi`` (3,) [m].

    Returns the clipped polygons (each (m', 3), ``m' >= 3``) and the index of the facet each
    came from; facets wholly inside are kept as they are, those wholly outside dropped.
    """
    lo_a, hi_a = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    below, above = quads < lo_a, quads > hi_a
    outside: NDArray[np.bool_] = np.asarray((below.all(axis=1) | above.all(axis=1)).any(axis=-1))
    inside: NDArray[np.bool_] = np.asarray(~(below | above).any(axis=(1, 2)))
    polys: list[FloatArray] = []
    index: list[int] = []
    for k in range(quads.shape[0]):
        if outside[k]:
            continue
        poly = quads[k]
        if not inside[k]:
            for axis in range(3):
                poly = _clip_polygon(poly, axis, float(lo_a[axis]), keep_below=False)
                if len(poly):
                    poly = _clip_polygon(poly, axis, float(hi_a[axis]), keep_below=True)
                if len(poly) < 3:
                    break
        if len(poly) >= 3:
            polys.append(poly)
            index.append(k)
    return polys, np.asarray(index, dtype=np.intp)


def light_from_view(elev: float, azim: float) -> FloatArray:
    """A unit light direction (3,) from the camera of a 3D view ``elev``, ``azim`` [deg],
    raised 30 deg and turned 25 deg to the left."""
    e, a = math.radians(elev + 30.0), math.radians(azim - 25.0)
    return np.array([math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e)])


def shade(quads: FloatArray, rgb: ArrayLike, light: ArrayLike, alpha: float = 1.0) -> FloatArray:
    """RGBA (k, 4) of facets (k, 4, 3) of colour ``rgb`` lit from ``light`` (3,):
    ``0.4 + 0.6 |n . l|`` of the colour, ``n`` each facet's unit normal."""
    n = _unit(np.cross(quads[:, 2] - quads[:, 0], quads[:, 3] - quads[:, 1]))
    level = 0.4 + 0.6 * np.abs(n @ np.asarray(light, dtype=float))
    out = np.empty((quads.shape[0], 4))
    out[:, :3] = np.clip(level[:, None] * np.asarray(rgb, dtype=float), 0.0, 1.0)
    out[:, 3] = alpha
    return out


@dataclass(frozen=True)
class BodyMesh:
    """The facets of the arm's bodies at one configuration.

    Attributes
    ----------
    quads : ndarray, shape (k, 4, 3) [m]
        The three capsules' facets (in link order, ``(2 cap + along) around`` each), then the
        holder box's six faces.
    faces : ndarray, shape (k, 4)
        RGBA of each facet, shaded.
    edges : ndarray, shape (k, 4)
        RGBA of each facet's edge.
    """

    quads: FloatArray
    faces: FloatArray
    edges: FloatArray


def body_mesh(
    arm: ArmClearance,
    q: ArrayLike,
    side: int,
    light: ArrayLike,
    *,
    around: int = AROUND,
    cap: int = CAP,
    along: int = 1,
) -> BodyMesh:
    """The facets of ``arm``'s link capsules and holder box at ``q`` (4,) on side code ``side``.

    ``around``, ``cap`` and ``along`` as :func:`capsule_quads`; ``light`` (3,) as :func:`shade`.
    """
    qa = np.asarray(q, dtype=float).reshape(4)
    seg = link_segments(arm.design, qa, r0=arm.link1_start)
    link_quads = capsule_quads(seg[:, 0], seg[:, 1], arm.link_radius, around=around, cap=cap,
                               along=along).reshape(-1, 4, 3)  # fmt: skip
    centre, axes, half = arm.holder_box(qa[None, :], side)
    box = box_faces(centre[0], axes[0], half)
    faces = np.concatenate([shade(link_quads, LINK_RGB, light),
                            shade(box, HOLDER_RGB, light, HOLDER_ALPHA)])  # fmt: skip
    edges = faces.copy()  # the facets' own colour: no seams between them
    edges[len(link_quads) :] = (0.45, 0.08, 0.05, 0.9)
    return BodyMesh(np.concatenate([link_quads, box]), faces, edges)


def draw_bodies(
    ax: Axes3D,
    arm: ArmClearance,
    q: ArrayLike,
    side: int,
    light: ArrayLike,
    *,
    around: int = AROUND,
    cap: int = CAP,
    along: int = 1,
    box: tuple[ArrayLike, ArrayLike] | None = None,
    gid: str | None = None,
) -> Poly3DCollection:
    """Draw the link capsules and the holder box at ``q`` (4,) as one collection (its facets
    sorted by depth together); ``around``, ``cap``, ``along`` as :func:`capsule_quads`; ``box``
    ``(lo, hi)`` [m] cuts them to a box (a close-up's limits: :func:`clip_to_box`)."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    mesh = body_mesh(arm, q, side, light, around=around, cap=cap, along=along)
    if box is None:
        quads: FloatArray | list[FloatArray] = mesh.quads
        faces, edges = mesh.faces, mesh.edges
    else:
        quads, kept = clip_to_box(mesh.quads, *box)
        faces, edges = mesh.faces[kept], mesh.edges[kept]
    coll = Poly3DCollection(quads, facecolors=faces, edgecolors=edges, linewidths=0.3,
                            zorder=BODY_ZORDER)  # fmt: skip
    coll.set_gid(gid)
    ax.add_collection3d(coll, autolim=False)
    return coll


def update_bodies(
    coll: Poly3DCollection,
    arm: ArmClearance,
    q: ArrayLike,
    side: int,
    light: ArrayLike,
    *,
    around: int = AROUND,
    cap: int = CAP,
) -> None:
    """Move the bodies drawn by :func:`draw_bodies` (with the same ``around`` and ``cap``) to
    ``q`` (4,) on side code ``side``."""
    mesh = body_mesh(arm, q, side, light, around=around, cap=cap)
    coll.set_verts(mesh.quads)
    coll.set_facecolor(mesh.faces)
    coll.set_edgecolor(mesh.edges)


def draw_clamp_ring(
    ax: Axes3D, arm: ArmClearance, light: ArrayLike, *, clip: bool = False
) -> Poly3DCollection:
    """Draw the clamp ring (its outer and side faces), labelled for the legend."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    quads = ring_quads(*arm.ring_radii, arm.ring_width)
    faces = shade(quads, RING_RGB, light, 0.75)
    thickness = arm.ring_radii[1] - arm.ring_radii[0]
    label = f"clamp ring ({thickness * 1e3:.0f} x {arm.ring_width * 1e3:.0f} mm)"
    coll = Poly3DCollection(quads, facecolors=faces, edgecolors=faces, linewidths=0.2,
                            axlim_clip=clip, label=label, zorder=BODY_ZORDER)  # fmt: skip
    ax.add_collection3d(coll, autolim=False)
    return coll
