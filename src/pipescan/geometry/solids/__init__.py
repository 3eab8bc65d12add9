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
torus, a plug-in weld's part) sample the body: points ``step`` apart along a capsule's segment,
or a grid ``step`` apart on a box's faces, and subtract the largest distance from any body point
to the nearest sample (``step / 2``, ``step / sqrt 2``), which is again a lower bound because a
signed distance changes by at most the distance moved. A body whose bounding sphere is farther
than ``far`` from such a solid is not sampled; its bound from the sphere is returned.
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
