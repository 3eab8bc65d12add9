"""The weld types: one module each, on one base class, in one registry.

:class:`Weld` (in :mod:`~pipescan.geometry.welds.base`) is what every weld type offers;
:data:`WELD_TYPES` maps each weld's type word (``Weld.weld_type``) to the class, and
:func:`register_weld` adds a type to it. The part surfaces are
:class:`~pipescan.geometry.surfaces.CylinderSurface` and
:class:`~pipescan.geometry.surfaces.TorusSurface`. ``docs/extending.md`` shows how to add a weld
type.
"""

from pipescan.geometry.curves import (
    AxialLine,
    CylinderSplineCurve,
    ShiftedCurve,
    TorusOffsetCurve,
)
from pipescan.geometry.surfaces import CylinderSurface, Surface, TorusSurface
from pipescan.geometry.welds.base import Mesh, Side, Sweep, SweepGeometry, Weld
from pipescan.geometry.welds.registry import WELD_TYPES, register_weld

# Importing a weld module registers its type; this order is the order of WELD_TYPES.
# isort: off
from pipescan.geometry.welds.circumferential import CircumferentialWeld
from pipescan.geometry.welds.longitudinal import LongitudinalWeld
from pipescan.geometry.welds.elbow import ElbowWeld
from pipescan.geometry.welds.branch import BranchWeld
# isort: on

__all__ = [
    "Side",
    "SweepGeometry",
    "Weld",
    "CircumferentialWeld",
    "LongitudinalWeld",
    "ElbowWeld",
    "BranchWeld",
    "Surface",
    "CylinderSurface",
    "TorusSurface",
    "AxialLine",
    "ShiftedCurve",
    "TorusOffsetCurve",
    "CylinderSplineCurve",
    "Sweep",
    "SweepGeometry",
    "Mesh",
    "WELD_TYPES",
    "register_weld",
]
