"""Parametrized space curves on one base class: the narrow curve protocol and its primitives.

Every curve evaluates its position and first two derivatives with respect to its own parameter
``u`` over an array of parameters, and states the parameter interval it is defined on; what
every curve shares (closedness, length, the arc-length table) is written once, on
:class:`Curve`. None of them needs to be parametrized by arc length (that is the job of
:mod:`pipescan.geometry.arclength`). Positions are in the base frame F0, in metres.
"""

from pipescan.geometry.curves.base import Curve, Reversed
from pipescan.geometry.curves.cylinders import (
    CylinderIntersection,
    CylinderSplineCurve,
    RunPipeSection,
)
from pipescan.geometry.curves.geodesics import (
    CylinderGeodesic,
    CylinderMap,
    UnrolledParallelCurve,
)
from pipescan.geometry.curves.nearest import nearest_on_curve
from pipescan.geometry.curves.primitives import AxialLine, CircleArc, Line, ShiftedCurve
from pipescan.geometry.curves.torus import Torus, TorusCircle, TorusOffsetCurve

__all__ = [
    "Curve",
    "Reversed",
    "Line",
    "AxialLine",
    "CircleArc",
    "ShiftedCurve",
    "Torus",
    "TorusCircle",
    "TorusOffsetCurve",
    "CylinderIntersection",
    "RunPipeSection",
    "CylinderSplineCurve",
    "CylinderMap",
    "CylinderGeodesic",
    "UnrolledParallelCurve",
    "nearest_on_curve",
]
