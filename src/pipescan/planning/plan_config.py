"""The bundle of domain objects a plan is made from (what the config layer hands the planner)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from pipescan.errors import ParameterError
from pipescan.geometry.welds import Side, Weld
from pipescan.kinematics import Manipulator
from pipescan.planning.acquisition_spec import AcquisitionSpec
from pipescan.planning.arm_clearance import BODY_NAMES, ArmClearance, solid_phrase
from pipescan.planning.bodies_spec import BodiesSpec
from pipescan.planning.checks_spec import ChecksSpec
from pipescan.planning.coverage.part import MOUNTS_DEG, PartSpec, ProbeSpec
from pipescan.planning.motion_spec import MotionSpec
from pipescan.planning.samples import SIDE_CODES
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
    bodies : BodiesSpec
        The sizes of the arm's bodies for the clearance check.

    Raises
    ------
    ParameterError
        ``MotionSpec.home[j]`` outside joint ``j``'s position limits; ``Design.a1`` that puts
        the joint-2 axis (less link 1's radius) inside the clamped pipe or its clamp ring;
        ``MotionSpec.home`` that puts a body of the arm inside the part.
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
    bodies: BodiesSpec = field(default_factory=BodiesSpec)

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
        self._check_arm_exists()

    def _check_arm_exists(self) -> None:
        """Refuse an arm that cannot be built around this pipe, or parks inside the part."""
        design = self.manipulator.design
        radius = self.weld.clamped_radius
        ring, link1 = self.bodies.clamp_ring[0], self.bodies.link_radius[0]
        if design.a1 - link1 <= radius + ring:
            raise ParameterError(
                "Design", "a1", design.a1,
                f"must exceed the clamped pipe's radius {radius:.6g} m + the clamp ring's "
                f"thickness {ring:.6g} m + link 1's radius {link1:.6g} m "
                f"(= {radius + ring + link1:.6g} m): link 1 would reach into the pipe or its "
                "clamp ring at the joint-2 axis",
            )  # fmt: skip
        # the home posture by the plan's own rule (the wedge exempt within the stand-off of the
        # part), the holder at each mount the probe may take
        home = np.tile(self.motion.home, (len(MOUNTS_DEG), 1))
        sides = np.arange(len(MOUNTS_DEG))
        arm = ArmClearance.build(design, self.weld, self.part, self.probe, self.bodies,
                                 mounts_deg={code.value: m for code, m in
                                             zip(SIDE_CODES, MOUNTS_DEG, strict=False)},
                                 standoff=self.motion.standoff)  # fmt: skip
        d = arm.distances(home, side=sides)
        row, worst = np.unravel_index(int(d.argmin()), d.shape)
        if d[row, worst] < 0.0:
            solid = arm.nearest_solids(home[row], side=[row])[0][worst]
            raise ParameterError(
                "MotionSpec", "home", list(self.motion.home),
                f"puts {BODY_NAMES[worst]} {-d[row, worst] * 1e3:.3g} mm inside "
                f"{solid_phrase(solid)}: a home posture clear of the part (the pipes, the weld "
                "cap and the clamp ring)",
            )  # fmt: skip
