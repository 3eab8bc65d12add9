"""pipescan: scan planning for a 4-DoF RRPR pipe-weld inspection manipulator.

The pipeline runs one way: a config (:func:`load_config`) becomes a plan (:func:`plan_scan`)
whose trajectory and report are written by :mod:`pipescan.io.export`. The kinematic model is
:class:`Manipulator`; the weld geometry lives in :mod:`pipescan.geometry.welds` and the scan
patterns in :mod:`pipescan.planning.scan`. Pictures are in :mod:`pipescan.plotting`, imported
only when used.
See ``README.md`` and ``docs/`` for the conventions.

``import pipescan`` is cheap: the public names below are loaded from their modules on first
use (:pep:`562`), so a command that needs only the kinematics never imports the geometry, the
config layer or their dependencies. ``from pipescan import X``, ``pipescan.X`` and ``dir()``
work as for eagerly imported names.
"""

from __future__ import annotations

import importlib
import logging
from typing import TYPE_CHECKING

from pipescan.errors import (
    ConfigError,
    InputError,
    LimitError,
    ParameterError,
    PipescanError,
    SingularityError,
    UnreachableError,
)
from pipescan.version import __version__

if TYPE_CHECKING:  # the names as the type checker sees them; at run time they load lazily
    from pipescan.geometry import (
        ArcLengthMethod,
        BranchWeld,
        CircleArc,
        CircumferentialWeld,
        Curve,
        CylinderIntersection,
        ElbowWeld,
        Line,
        LongitudinalWeld,
        Reversed,
        RunPipeSection,
        Side,
        Spacing,
        SpacingMode,
        Torus,
        TorusCircle,
        arc_length,
        parameter_at_arc_length,
        spacing_parameters,
    )
    from pipescan.geometry.welds import Weld, register_weld
    from pipescan.io.config import PlanConfig, config_from_dict, config_from_text, load_config
    from pipescan.io.export import write_report_json, write_trajectory_csv
    from pipescan.kinematics import (
        BRANCHES,
        DEFAULT_HOME,
        Design,
        JointLimits,
        Manipulator,
        SingularityType,
        classify,
    )
    from pipescan.planning.checks import Report, Violation
    from pipescan.planning.checks_spec import ChecksSpec
    from pipescan.planning.motion_spec import MotionSpec
    from pipescan.planning.planner import Plan, StreamedPlan, plan_scan, stream_plan
    from pipescan.planning.samples import SampleBlock
    from pipescan.planning.scan import ScanPath, build_scan
    from pipescan.planning.scan_spec import Pattern, ScanSpec
    from pipescan.planning.segments import PathSegment, SegmentKind
    from pipescan.planning.trajectory import Trajectory

logging.getLogger(__name__).addHandler(logging.NullHandler())

__all__ = [
    "__version__",
    # errors
    "PipescanError",
    "InputError",
    "ParameterError",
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
    "Weld",
    "register_weld",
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
    "stream_plan",
    "StreamedPlan",
    "SampleBlock",
    "Trajectory",
    "Report",
    "Violation",
    "write_trajectory_csv",
    "write_report_json",
]

#: The module each lazily loaded public name comes from (the one table to update when a
#: name moves).
_LAZY: dict[str, str] = {
    **dict.fromkeys(
        ("Design", "JointLimits", "Manipulator", "BRANCHES", "DEFAULT_HOME", "SingularityType",
         "classify"),
        "pipescan.kinematics",
    ),
    **dict.fromkeys(
        ("Curve", "Line", "CircleArc", "Torus", "TorusCircle", "CylinderIntersection",
         "RunPipeSection", "Reversed", "ArcLengthMethod", "SpacingMode", "Spacing", "arc_length",
         "parameter_at_arc_length", "spacing_parameters", "Side", "CircumferentialWeld",
         "LongitudinalWeld", "ElbowWeld", "BranchWeld"),
        "pipescan.geometry",
    ),
    **dict.fromkeys(("Pattern", "ScanSpec"), "pipescan.planning.scan_spec"),
    **dict.fromkeys(("ScanPath", "build_scan"), "pipescan.planning.scan"),
    **dict.fromkeys(("PathSegment", "SegmentKind"), "pipescan.planning.segments"),
    "MotionSpec": "pipescan.planning.motion_spec",
    "ChecksSpec": "pipescan.planning.checks_spec",
    **dict.fromkeys(
        ("PlanConfig", "load_config", "config_from_dict", "config_from_text"), "pipescan.io.config"
    ),
    **dict.fromkeys(("Weld", "register_weld"), "pipescan.geometry.welds"),
    **dict.fromkeys(
        ("Plan", "plan_scan", "stream_plan", "StreamedPlan"), "pipescan.planning.planner"
    ),
    "SampleBlock": "pipescan.planning.samples",
    "Trajectory": "pipescan.planning.trajectory",
    **dict.fromkeys(("Report", "Violation"), "pipescan.planning.checks"),
    **dict.fromkeys(("write_trajectory_csv", "write_report_json"), "pipescan.io.export"),
}  # fmt: skip

#: Sub-packages reachable as attributes after a bare ``import pipescan``.
_SUBPACKAGES = frozenset(
    ("cli", "errors", "geometry", "io", "kinematics", "planning", "plotting", "validation",
     "version")
)  # fmt: skip


def __getattr__(name: str) -> object:
    """Load a public name (or a sub-package) on first use and keep it in the module."""
    module = _LAZY.get(name)
    if module is not None:
        value = getattr(importlib.import_module(module), name)
    elif name in _SUBPACKAGES:
        value = importlib.import_module(f"{__name__}.{name}")
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__) | _SUBPACKAGES)
