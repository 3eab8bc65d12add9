"""The product's main job: a config becomes a scan path, a timed trajectory and a report.

The pipeline runs one way: weld + scan spec -> a scan path per side
(:func:`pipescan.planning.scan.build_passes`), each a pass with the pause before it
(:func:`pipescan.planning.passes.plan_passes`) -> the timed task and joint samples, block by
block (:class:`pipescan.planning.sampling.TrajectoryStream`) -> checks
(:class:`pipescan.planning.checks.PlanChecks`) and any block sinks (file writers).

:func:`plan_scan` collects the blocks into one in-memory :class:`Plan`; :func:`stream_plan`
hands them to sinks and holds no whole-plan array. Nothing is written here; :mod:`pipescan.io`
writes the files.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

from pipescan.errors import PipescanError, SingularityError, UnreachableError
from pipescan.geometry.welds import Weld
from pipescan.kinematics.manipulator import Manipulator
from pipescan.planning.acquisition_spec import AcquisitionSpec
from pipescan.planning.arm_clearance import ArmClearance
from pipescan.planning.checks import PlanChecks, Report, SpacingSummary
from pipescan.planning.checks.report import Jsonable
from pipescan.planning.coverage.evaluate import measure
from pipescan.planning.coverage.resolve import resolve_scan
from pipescan.planning.coverage.result import Coverage
from pipescan.planning.passes import plan_passes
from pipescan.planning.plan_config import PlanConfig
from pipescan.planning.samples import BlockSink, MotionKind, SampleBlock, SegmentTiming
from pipescan.planning.sampling import SampleBudget, TrajectoryStream
from pipescan.planning.scan import ScanPath, build_passes
from pipescan.planning.scan_spec import ScanSpec
from pipescan.planning.speed_limit import Quantity
from pipescan.planning.timeline import CartesianPiece, Piece
from pipescan.planning.trajectory import Trajectory, collect_trajectory
from pipescan.planning.transit import TransitGuard, tucked_posture

__all__ = ["Plan", "StreamedPlan", "SampleBudget", "memory_budget", "plan_scan", "stream_plan",
           "spacing_summary", "slowdown_entries", "acquisition_summary"]  # fmt: skip


@dataclass(frozen=True)
class Plan:
    """A computed scan plan.

    Attributes
    ----------
    config : PlanConfig
        The configuration it was planned from.
    manipulator : Manipulator
    weld : Weld
    paths : tuple of ScanPath
        The scan path of every pass, one per side, in time order (segments without approach
        and retract).
    trajectory : Trajectory
        The timed trajectory, approach and retract included (for a streamed plan's pictures,
        possibly thinned: see :class:`pipescan.planning.decimate.DecimatingSink`).
    report : Report
        Measurements, violations and the inputs as used.
    coverage : Coverage or None
        What the scan examines, per side and combined (``docs/coverage.md``).
    scan : ScanSpec or None
        The scan as planned: the config's, with every ``"auto"`` value resolved.
    arm : ArmClearance or None
        The arm's bodies the clearance check measured, with the probe's mount on each side
        (what the pictures draw).
    """

    config: PlanConfig
    manipulator: Manipulator
    weld: Weld
    paths: tuple[ScanPath, ...]
    trajectory: Trajectory
    report: Report
    coverage: Coverage | None = None
    scan: ScanSpec | None = None
    arm: ArmClearance | None = None

    @property
    def path(self) -> ScanPath:
        """The first pass's scan path (the only one of a one-sided plan)."""
        return self.paths[0]

    @property
    def ok(self) -> bool:
        """True if the plan passes every check."""
        return self.report.ok


@dataclass(frozen=True)
class StreamedPlan:
    """What :func:`stream_plan` returns: everything of a plan but its samples.

    Attributes
    ----------
    config : PlanConfig
    paths : tuple of ScanPath
        The scan path of every pass, in time order.
    timings : tuple of SegmentTiming
        Every segment, in time order.
    report : Report
    coverage : Coverage or None
    scan : ScanSpec or None
    arm : ArmClearance or None
        As in :class:`Plan`.
    """

    config: PlanConfig
    paths: tuple[ScanPath, ...]
    timings: tuple[SegmentTiming, ...]
    report: Report
    coverage: Coverage | None = None
    scan: ScanSpec | None = None
    arm: ArmClearance | None = None

    @property
    def path(self) -> ScanPath:
        """The first pass's scan path (the only one of a one-sided plan)."""
        return self.paths[0]

    @property
    def ok(self) -> bool:
        """True if the plan passes every check."""
        return self.report.ok

    def with_trajectory(self, trajectory: Trajectory) -> Plan:
        """The :class:`Plan` with ``trajectory`` (the samples kept by a sink)."""
        cfg = self.config
        return Plan(cfg, cfg.manipulator, cfg.weld, self.paths, trajectory, self.report,
                    self.coverage, self.scan, self.arm)  # fmt: skip


def spacing_summary(path: ScanPath, method: str) -> SpacingSummary:
    """The report's ``spacing``: ``method, d_m, e_abs_m, e_rel_pct, closing_gap_m``.

    For a simple scan (no sweeps) the numbers are None.
    """
    sp = path.spacing
    if sp is None:
        return SpacingSummary(method)
    return SpacingSummary(method, float(sp.d), float(sp.e_abs), float(sp.e_rel_pct),
                          float(sp.closing_gap))  # fmt: skip


def slowdown_entries(
    timings: Sequence[SegmentTiming], pieces: Sequence[Piece]
) -> tuple[dict[str, Jsonable], ...]:
    """The report's ``slowdowns``: ``{segment, t0_s, t1_s, joint, quantity, factor}`` each.

    One entry per slowdown of each Cartesian piece (a segment may have a ``data_rate`` entry and
    a joint's), in time order; ``t0_s, t1_s`` the segment's span [s], ``joint`` None for the
    data rate.
    """
    out: list[dict[str, Jsonable]] = []
    for i, (tm, piece) in enumerate(zip(timings, pieces, strict=True)):
        if not isinstance(piece, CartesianPiece):
            continue
        for slow in piece.slowdowns:
            out.append({"segment": i, "t0_s": tm.start, "t1_s": tm.start + tm.duration,
                        "joint": slow.joint, "quantity": slow.quantity.value,
                        "factor": slow.factor})  # fmt: skip
    return tuple(out)


def acquisition_summary(
    acquisition: AcquisitionSpec, slowdowns: Sequence[Mapping[str, Jsonable]]
) -> dict[str, Jsonable]:
    """``speed_cap_m_s`` [m/s] and ``binding``: whether the cap slowed any recording move."""
    binding = any(s["quantity"] == Quantity.DATA_RATE.value for s in slowdowns)
    return {"speed_cap_m_s": acquisition.speed_cap, "binding": binding}


def _explained(exc: UnreachableError | SingularityError, zk: float) -> PipescanError:
    """An unreachable or singular pose's error, with what to change."""
    if isinstance(exc, UnreachableError):
        return UnreachableError(
            f"{exc}; the scan passes inside the type-1 cylinder X^2 + Y^2 = zk^2 "
            f"(|Design.zk| = {abs(zk):g} m), which the transducer cannot reach: a smaller "
            "Design.zk or a weld farther from the clamped pipe's axis"
        )
    return SingularityError(
        f"{exc}; the scan (or its approach) meets a singular configuration: change the "
        "design or the weld's position (the weld, MotionSpec.standoff, MotionSpec.home)"
    )


#: Bytes of a sample in an in-memory Trajectory (32 float64 or int64 numbers).
SAMPLE_BYTES = 32 * 8


def memory_budget() -> SampleBudget:
    """The samples an in-memory plan may take: those that fit twice in the physical memory."""
    try:
        memory = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (AttributeError, ValueError, OSError):  # pragma: no cover - not a POSIX system
        memory = 8 * 2**30
    return SampleBudget(int(memory // (2 * SAMPLE_BYTES)), "that fit in memory")


def _run(
    config: PlanConfig,
    sinks: Sequence[BlockSink],
    progress: Callable[[int, int], None] | None,
    budget: SampleBudget | None,
    remounts: Sequence[bool] | None,
) -> StreamedPlan:
    manipulator = config.manipulator
    scan = resolve_scan(config.weld, config.scan, config.part, config.probe, config.checks)
    paths = build_passes(config.weld, scan)
    motions: list[MotionKind] = []
    try:
        coverage = measure(manipulator, paths, config.part, config.probe,
                           scan_step=config.acquisition.scan_step)  # fmt: skip
        arm = ArmClearance.build(manipulator.design, config.weld, config.part, config.probe,
                                 config.bodies, mounts_deg={s.side: s.mount_deg
                                                            for s in coverage.sides},
                                 min_clearance=config.checks.min_clearance,
                                 standoff=config.motion.standoff)  # fmt: skip
        checks = PlanChecks(manipulator, config.checks, config.motion.sample_time, arm,
                            config.motion)  # fmt: skip
        guard = TransitGuard(manipulator, arm, config.checks.min_clearance,
                             tuck=tucked_posture(manipulator.limits, config.checks.min_d3))
        if remounts is None:  # a remount where the probe's mount changes between sides
            mounts = [side.mount_deg for side in coverage.sides]
            remounts = [i > 0 and mounts[i] != mounts[i - 1] for i in range(len(mounts))]
        passes = plan_passes(paths, remounts, config.motion.remount_time)
        if budget is not None:  # at once, on a bound, before the pieces are timed point by point
            length = float(sum(path.length for path in paths))
            budget.check(length / config.motion.speed, config.motion.sample_time, length)
        stream = TrajectoryStream(manipulator, passes, config.motion, progress=progress,
                                  budget=budget, guard=guard,
                                  speed_cap=config.acquisition.speed_cap)  # fmt: skip
        for block in stream:
            motions.extend(tm.motion for tm in stream.timings[len(motions) :])
            checks.update(block, motions)
            for sink in sinks:
                sink.write(block)
    except (UnreachableError, SingularityError) as exc:
        raise _explained(exc, manipulator.design.zk) from exc
    slowdowns = slowdown_entries(stream.timings, stream.pieces)
    inputs: dict[str, Jsonable] = dict(config.tables)
    inputs["acquisition"] = {**config.tables.get("acquisition", {}),
                             **acquisition_summary(config.acquisition, slowdowns)}  # fmt: skip
    report = checks.report(
        duration=stream.duration,
        segments=len(stream.timings),
        path_length=float(sum(path.length for path in paths)),
        spacing=spacing_summary(paths[0], scan.method.value),  # every side: the same feet
        inputs=inputs,
        coverage=coverage,
    )
    report = dataclasses.replace(report, slowdowns=slowdowns)
    return StreamedPlan(config, paths, tuple(stream.timings), report, coverage, scan, arm)


def stream_plan(
    config: PlanConfig,
    sinks: Sequence[BlockSink] = (),
    *,
    progress: Callable[[int, int], None] | None = None,
    budget: SampleBudget | None = None,
    remounts: Sequence[bool] | None = None,
) -> StreamedPlan:
    """Plan a scan and hand its samples to ``sinks`` block by block, holding no whole-plan array.

    Parameters
    ----------
    config : PlanConfig
        From :func:`pipescan.io.config.load_config`.
    sinks : sequence of BlockSink
        Each gets every block, in time order (file writers, a picture's sample keeper).
    progress : callable (done, total), optional
        Called as the trajectory's segments are sampled.
    budget : SampleBudget, optional
        The most samples the plan may take (what its files must fit in); unbounded without.
    remounts : sequence of bool, optional
        Per pass (per side of ``ScanSpec.sides``, in order): whether the probe must be remounted
        before it, so that the plan pauses ``MotionSpec.remount_time`` at home first; the first
        is False. Without it, every pass after the first is preceded by a remount.

    Returns
    -------
    StreamedPlan
        The report, the paths and the segment timings.

    Raises
    ------
    ParameterError
        A geometrically impossible scan (naming the parameter, e.g. ``ScanSpec.sweep_length``),
        or a ``MotionSpec.sample_time`` longer than a segment (which then gets no sample); the
        config layer's :func:`pipescan.io.config.as_config_error` names the file key.
    UnreachableError, SingularityError
        A path the manipulator cannot follow at all (no regular inverse).
    """
    return _run(config, sinks, progress, budget, remounts)


class _Collector:
    def __init__(self) -> None:
        self.blocks: list[SampleBlock] = []

    def write(self, block: SampleBlock) -> None:
        self.blocks.append(block)


def plan_scan(
    config: PlanConfig,
    *,
    progress: Callable[[int, int], None] | None = None,
    remounts: Sequence[bool] | None = None,
) -> Plan:
    """Plan a scan: paths, trajectory and checks, the whole trajectory in memory.

    Parameters and errors as :func:`stream_plan`; the budget is the physical memory
    (:func:`memory_budget`).

    Returns
    -------
    Plan
    """
    keep = _Collector()
    streamed = _run(config, (keep,), progress, memory_budget(), remounts)
    trajectory = collect_trajectory(keep.blocks, streamed.timings, config.motion.sample_time)
    return streamed.with_trajectory(trajectory)
