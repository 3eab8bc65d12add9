"""The bundle of domain objects a plan is made from (what the config layer hands the planner)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from pipescan.geometry.welds import Side, Weld
from pipescan.kinematics.manipulator import Manipulator
from pipescan.planning.checks_spec import ChecksSpec
from pipescan.planning.motion_spec import MotionSpec
from pipescan.planning.scan_spec import ScanSpec

__all__ = ["PlanConfig"]


@dataclass(frozen=True)
class PlanConfig:
    """A validated plan configuration.

    Attributes
    ----------
    manipulator : Manipulator
        Design and joint limits.
    weld : Weld
        The weld to scan.
    side : Side
        The side of the weld scanned (``scan.side``, or the weld's first side).
    scan : ScanSpec
    motion : MotionSpec
        Path limits, sample time, home and ``scan.standoff``.
    checks : ChecksSpec
    tables : dict
        Every key of every table as used (defaults filled in), for the report.
    source : str
        Where the config came from (a path, or ``"<built-in default>"``).
    """

    manipulator: Manipulator
    weld: Weld
    side: Side
    scan: ScanSpec
    motion: MotionSpec
    checks: ChecksSpec
    tables: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)
    source: str = "<config>"
