"""All the checks of a plan, fed block by block, and the :class:`Report` they make."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from pipescan.kinematics.manipulator import Manipulator
from pipescan.planning.arm_clearance import ArmClearance
from pipescan.planning.checks.causes import CauseContext, causes_of
from pipescan.planning.checks.clearance import ClearanceCheck, stride_for
from pipescan.planning.checks.coverage import coverage_violations
from pipescan.planning.checks.joints import JointPositionCheck, joint_rate_checks
from pipescan.planning.checks.margins import SingularityCheck
from pipescan.planning.checks.report import Jsonable, Report, SpacingSummary
from pipescan.planning.checks.spacing import spacing_violation
from pipescan.planning.checks.tilt import TiltCheck
from pipescan.planning.checks.worst import Check
from pipescan.planning.checks_spec import ChecksSpec
from pipescan.planning.coverage.result import Coverage
from pipescan.planning.coverage.summary import coverage_summary
from pipescan.planning.motion_spec import MotionSpec
from pipescan.planning.samples import MotionKind, SampleBlock
from pipescan.planning.trajectory import Trajectory

__all__ = ["PlanChecks", "check_trajectory"]


class PlanChecks:
    """Every check of a plan, fed its blocks in time order.

    Parameters
    ----------
    manipulator : Manipulator
        Its design (for the singularity margins) and joint limits.
    checks : ChecksSpec
        The thresholds.
    sample_time : float
        ``T_S`` [s] (for the jerk).
    clearance : ArmClearance, optional
        The arm's bodies and the part's solids: every body must stay ``ChecksSpec.min_clearance``
        off the part on every sample (check ``clearance``); without it that check is skipped.
    motion : MotionSpec, optional
        The path limits, for the numbers in the joint-rate causes' hints.
    """

    def __init__(
        self,
        manipulator: Manipulator,
        checks: ChecksSpec,
        sample_time: float,
        clearance: ArmClearance | None = None,
        motion: MotionSpec | None = None,
    ) -> None:
        self.spec = checks
        self.limits = manipulator.limits
        self.motion = motion
        self.motions: tuple[MotionKind, ...] = ()
        self.position = JointPositionCheck(manipulator.limits)
        self.velocity, self.acceleration, self.jerk = joint_rate_checks(manipulator.limits,
                                                                        sample_time)  # fmt: skip
        self.singularity = SingularityCheck(manipulator.design, checks.min_d3, checks.min_rho)
        self.tilt = TiltCheck(checks.tilt_limit_deg)
        self.clearance = (None if clearance is None
                          else ClearanceCheck(clearance, checks.min_clearance,
                                              stride=stride_for(sample_time)))  # fmt: skip
        self.samples = 0

    @property
    def all(self) -> tuple[Check, ...]:
        """The checks, in the order their violations are listed before sorting by time."""
        rest: tuple[Check, ...] = () if self.clearance is None else (self.clearance,)
        return (self.position, self.velocity, self.acceleration, self.jerk, self.singularity,
                self.tilt, *rest)  # fmt: skip

    def update(self, block: SampleBlock, motions: Sequence[MotionKind]) -> None:
        """Take the next block; ``motions[i]`` is how segment ``i`` moves."""
        for check in self.all:
            check.update(block, motions)
        self.samples += len(block)
        self.motions = tuple(motions)

    def report(
        self,
        *,
        duration: float,
        segments: int,
        path_length: float,
        spacing: SpacingSummary | None = None,
        inputs: Mapping[str, Jsonable] | None = None,
        coverage: Coverage | None = None,
    ) -> Report:
        """The report of everything fed so far, with the coverage checks when given one."""
        violations = [v for check in self.all for v in check.violations()]
        extra = spacing_violation(spacing, self.spec.max_spacing_error)
        if extra is not None:
            violations.append(extra)
        if coverage is not None:
            violations += coverage_violations(coverage, self.spec)
        violations.sort(key=lambda v: (v.t if v.t is not None else -1.0, v.check))
        context = CauseContext(
            self.limits, self.motions, self.motion, self.position.worst_scan_pose,
            None if spacing is None else spacing.d_m,
            None if self.clearance is None else self.clearance.arm.link_radius,
        )  # fmt: skip
        sing, tilt = self.singularity, self.tilt
        return Report(
            ok=not violations,
            violations=tuple(violations),
            duration_s=float(duration),
            path_length_m=float(path_length),
            samples=self.samples,
            segments=segments,
            min_d3_m=sing.min_d3_m,
            min_rho_m=sing.min_rho_m,
            min_distance_type1_m=sing.min_distance_type1_m,
            min_distance_type2_m=sing.min_distance_type2_m,
            max_tilt_deg=tilt.max_tilt_deg,
            max_tilt_t_s=tilt.max_tilt_t_s,
            max_tilt_segment=tilt.max_tilt_segment,
            max_abs_dq=tuple(float(v) for v in self.velocity.max_abs),
            max_abs_ddq=tuple(float(v) for v in self.acceleration.max_abs),
            max_abs_dddq=tuple(float(v) for v in self.jerk.max_abs),
            spacing={} if spacing is None else spacing.to_dict(),
            inputs=dict(inputs or {}),
            clearance_m=None if self.clearance is None else dict(self.clearance.min_clearance_m),
            clearance_at=None if self.clearance is None else self.clearance.nearest_places(),
            coverage=None if coverage is None else coverage_summary(coverage),
            causes=causes_of(violations, context),
        )  # fmt: skip


def check_trajectory(
    trajectory: Trajectory,
    manipulator: Manipulator,
    checks: ChecksSpec,
    *,
    path_length: float,
    spacing: SpacingSummary | None = None,
    inputs: Mapping[str, Jsonable] | None = None,
    clearance: ArmClearance | None = None,
    coverage: Coverage | None = None,
    motion: MotionSpec | None = None,
) -> Report:
    """Measure an in-memory trajectory against the joint limits and the checks' thresholds.

    Parameters
    ----------
    trajectory : Trajectory
    manipulator : Manipulator
        Its design (for the singularity margins) and joint limits.
    checks : ChecksSpec
    path_length : float
        Length of the scan path without approach and retract [m].
    spacing : SpacingSummary, optional
        The sweep spacing; its ``e_abs_m`` is held to ``ChecksSpec.max_spacing_error``.
    inputs : mapping, optional
        The inputs as used (``design, limits, weld, scan, motion, checks``), copied into the
        report.
    clearance : ArmClearance, optional
        The arm's bodies and the part's solids, for the ``clearance`` check (reported as
        ``clearance_m``); without it the check is skipped and the key is null.
    coverage : Coverage, optional
        The scan's coverage (:func:`pipescan.planning.coverage.evaluate.measure`), for the
        coverage checks and the report's ``coverage``; without it both are left out.
    motion : MotionSpec, optional
        The path limits, for the numbers in the joint-rate causes' hints.

    Returns
    -------
    Report
    """
    run = PlanChecks(manipulator, checks, trajectory.sample_time, clearance, motion)
    for block in trajectory.blocks():
        run.update(block, trajectory.motions)
    return run.report(duration=trajectory.duration, segments=trajectory.segments,
                      path_length=path_length, spacing=spacing, inputs=inputs,
                      coverage=coverage)  # fmt: skip
