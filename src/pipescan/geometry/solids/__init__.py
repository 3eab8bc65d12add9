"""Solids of a part, and the signed distance of points, capsules and boxes from them.

A :class:`Solid` gives, batched over rows:

- ``distance(points)``: the signed distance of points, positive outside, negative inside [m];
- ``capsule_distance(a, b, radius)``: the smallest signed distance of a capsule (the points
  within ``radius`` of the segment ``a b``);
- ``box_distance(centre, axes, half)``: the smallest signed distance of a box.

Where a closed form exists it is used, and it is exact: a capsule or a box against an infinite
cylinder (the distance from the axis of the segment, or of the box's twelve edges, projected
onto the plane across the axis), against a half-space and against a slab. A solid made as the
:class:`Intersection` of such pieces (a pipe that ends in a plane, a weld cap) takes the largest
of the pieces' distances: a lower bound of its distance, exact whenever one piece decides it,
never larger than the truth. Solids with no closed form for capsules and boxes (the elbow's
torus, a plug-in weld's part) and intersections with such a part refine the body by branch and
bound (:mod:`~pipescan.geometry.solids.refine`): a capsule's segment is cut into four pieces,
a box's faces into patches at most ``10 step`` long, and the solid bounds its distance below
over each (:meth:`Solid.patch_distance`): by the value at the centre less the farthest point's
distance, a signed distance changing by at most the distance moved; the torus better, to
second order, from its gradient and a bound on its curvature; the cylinder from its tangent
plane (its distance is convex); half-spaces and slabs exactly. The pieces whose bound is more
than ``step / 4`` below the smallest value found are halved, down to pieces ``step`` long. The
answer, the smallest bound left, is a lower bound within ``step / 4`` of the truth wherever the
finest pieces are bounded to second order (the torus off its core circle and axis), else within
``step / 2`` (capsules) and ``step / sqrt 2`` (boxes). A body bounded farther than ``far`` from
such a solid (by its bounding sphere first, or a piece while refined) may return that bound.
"""

from pipescan.geometry.solids.base import DEFAULT_STEP, Solid, box_vertices
from pipescan.geometry.solids.convex import Cylinder, HalfSpace, Inflated, Intersection, Slab
from pipescan.geometry.solids.other import PointSolid, SolidTorus, girth_cap

__all__ = [
    "DEFAULT_STEP",
    "Solid",
    "Cylinder",
    "HalfSpace",
    "Slab",
    "Inflated",
    "Intersection",
    "SolidTorus",
    "PointSolid",
    "box_vertices",
    "girth_cap",
]
