"""pipescan: scan planning for a 4-DoF RRPR pipe-weld inspection manipulator.

The public names are re-exported here; see ``README.md`` and ``docs/`` for the conventions.
"""

from __future__ import annotations

import logging

from pipescan.curves import (
    CircleArc,
    Curve,
    CylinderIntersection,
    Line,
    Reversed,
    RunPipeSection,
    Torus,
    TorusCircle,
)
from pipescan.errors import (
    ConfigError,
    InputError,
    LimitError,
    PipescanError,
    SingularityError,
    UnreachableError,
)

__version__ = "0.1.0"

logging.getLogger(__name__).addHandler(logging.NullHandler())

__all__ = [
    "__version__",
    "CircleArc",
    "ConfigError",
    "Curve",
    "CylinderIntersection",
    "InputError",
    "LimitError",
    "Line",
    "PipescanError",
    "Reversed",
    "RunPipeSection",
    "SingularityError",
    "Torus",
    "TorusCircle",
    "UnreachableError",
]
