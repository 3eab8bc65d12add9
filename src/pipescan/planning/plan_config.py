"""The bundle of domain objects a plan is made from (what the config layer hands the planner)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from pipescan.errors import ParameterError
from pipescan.geometry.welds import Side, Weld
from pipescan.kinematics import Manipulator
from pipescan.planning.acquisition_spec import AcquisitionSpec
from pipescan.planning.checks_spec import ChecksSpec
from pipescan.planning.coverage.part import PartSpec, ProbeSpec
from pipescan.planning.motion_spec import MotionSpec
from pipescan.planning.scan_spec import ScanSpec

__all__ = ["PlanConfig", "TableValue"]

TableValue = float | str | list[float] | list[str] | None
"""A value of the inputs-as-used tables: a number, a word, a joint list, a list of words, or
nothing."""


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
        The side of the weld scanned (the scan's side, or the weld's first side); with
        several sides, the first of them.
    scan : ScanSpec
    motion : MotionSpec
        Path limits, sample time, home and stand-off.
    checks : ChecksSpec
    part : PartSpec
        The wall, the weld joint and its heat-affected zone (what the coverage model needs).
    probe : ProbeSpec
        The probe and its wedge.
    acquisition : AcquisitionSpec
        The ultrasonic instrument's data rate (the speed cap of the recording moves).
    tables : mapping of str to mapping
        The inputs as used, for the report: every parameter by table and key, defaults filled
        in (``design, limits, weld, part, probe, scan, motion, checks, acquisition``).
    source : str
        Where the config came from (a path, or ``"<built-in default>"``).

    Raises
    ------
    ParameterError
        ``MotionSpec.home[j]`` outside joint ``j``'s position limits.
    """

    manipulator: Manipulator
    weld: Weld
    side: Side
    scan: ScanSpec
    motion: MotionSpec
    checks: ChecksSpec
    part: PartSpec = field(default_factory=PartSpec)
    probe: ProbeSpec = field(default_factory=ProbeSpec)
    acquisition: AcquisitionSpec = field(default_factory=AcquisitionSpec)
    tables: Mapping[str, Mapping[str, TableValue]] = field(default_factory=dict)
    source: str = "<config>"

    def __post_init__(self) -> None:
        limits = self.manipulator.limits
        bounds = zip(limits.position_min, limits.position_max, self.motion.home, strict=True)
        for j, (lo, hi, h) in enumerate(bounds):
            if not lo <= h <= hi:
                raise ParameterError(
                    "MotionSpec",
                    "home",
                    h,
                    f"must lie within the joint limits [{lo:.12g}, {hi:.12g}]",
                    index=j,
                )
