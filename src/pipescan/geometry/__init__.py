"""Curves, surfaces, arc length and the weld types: the geometry of the part and of the scan
curves on it, in the base frame F0. Independent of the manipulator."""

from pipescan.geometry.arclength import (
    ArcLengthMethod,
    Spacing,
    SpacingMode,
    arc_length,
    curve_length,
    parameter_at_arc_length,
    spacing_parameters,
)
from pipescan.geometry.curves import (
    CircleArc,
    Curve,
    CylinderIntersection,
    Line,
    Reversed,
    RunPipeSection,
    Torus,
    TorusCircle,
)
from pipescan.geometry.surfaces import CylinderSurface, Surface, TorusSurface
from pipescan.geometry.welds import (
    WELD_TYPES,
    BranchWeld,
    CircumferentialWeld,
    ElbowWeld,
    LongitudinalWeld,
    Side,
    SweepGeometry,
    Weld,
    register_weld,
)

__all__ = [
    "ArcLengthMethod",
    "Spacing",
    "SpacingMode",
    "arc_length",
    "curve_length",
    "parameter_at_arc_length",
    "spacing_parameters",
    "CircleArc",
    "Curve",
    "CylinderIntersection",
    "Line",
    "Reversed",
    "RunPipeSection",
    "Torus",
    "TorusCircle",
    "Surface",
    "CylinderSurface",
    "TorusSurface",
    "WELD_TYPES",
    "BranchWeld",
    "CircumferentialWeld",
    "ElbowWeld",
    "LongitudinalWeld",
    "Side",
    "SweepGeometry",
    "Weld",
    "register_weld",
]
