"""pipescan: scan planning for a 4-DoF RRPR pipe-weld inspection manipulator.

The pipeline runs one way: a config (:func:`load_config`) becomes a plan (:func:`plan_scan`)
whose trajectory and report are written by :mod:`pipescan.io.export`. The kinematic model is
:class:`Manipulator`; the weld geometry lives in :mod:`pipescan.geometry.welds` and the scan
patterns in :mod:`pipescan.planning.scan`. Pictures are in :mod:`pipescan.plotting`, imported
only when used.
See ``README.md`` and ``docs/`` for the conventions.
"""

from __future__ import annotations

import logging

from pipescan.errors import (
    ConfigError,
    InputError,
    LimitError,
    PipescanError,
    SingularityError,
    UnreachableError,
)
from pipescan.geometry.arclength import (
    ArcLengthMethod,
    Spacing,
    SpacingMode,
    arc_length,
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
from pipescan.geometry.welds import (
    BranchWeld,
    CircumferentialWeld,
    ElbowWeld,
    LongitudinalWeld,
    Side,
)
from pipescan.io.config import PlanConfig, config_from_dict, config_from_text, load_config
from pipescan.io.export import write_report_json, write_trajectory_csv
from pipescan.kinematics.manipulator import BRANCHES, DEFAULT_HOME, Design, JointLimits, Manipulator
from pipescan.kinematics.singularity import SingularityType, classify
from pipescan.planning.checks import Report, Violation
from pipescan.planning.checks_spec import ChecksSpec
from pipescan.planning.motion_spec import MotionSpec
from pipescan.planning.planner import Plan, plan_scan
from pipescan.planning.scan import ScanPath, build_scan
from pipescan.planning.scan_spec import Pattern, ScanSpec
from pipescan.planning.segments import PathSegment, SegmentKind
from pipescan.planning.trajectory import Trajectory
from pipescan.version import __version__

logging.getLogger(__name__).addHandler(logging.NullHandler())

__all__ = [
    "__version__",
    # errors
    "PipescanError",
    "InputError",
    "ConfigError",
    "UnreachableError",
    "SingularityError",
    "LimitError",
    # kinematics
    "Design",
    "JointLimits",
    "Manipulator",
    "BRANCHES",
    "DEFAULT_HOME",
    "SingularityType",
    "classify",
    # curves and arc length
    "Curve",
    "Line",
    "CircleArc",
    "Torus",
    "TorusCircle",
    "CylinderIntersection",
    "RunPipeSection",
    "Reversed",
    "ArcLengthMethod",
    "SpacingMode",
    "Spacing",
    "arc_length",
    "parameter_at_arc_length",
    "spacing_parameters",
    # welds and scans
    "Side",
    "CircumferentialWeld",
    "LongitudinalWeld",
    "ElbowWeld",
    "BranchWeld",
    "Pattern",
    "ScanSpec",
    "ScanPath",
    "build_scan",
    "PathSegment",
    "SegmentKind",
    # planning
    "MotionSpec",
    "ChecksSpec",
    "PlanConfig",
    "load_config",
    "config_from_dict",
    "config_from_text",
    "Plan",
    "plan_scan",
    "Trajectory",
    "Report",
    "Violation",
    "write_trajectory_csv",
    "write_report_json",
]
