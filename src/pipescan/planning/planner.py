"""The product's main job: a config becomes a scan path, a timed trajectory and a report.

``plan_scan(config)`` runs the pipeline of ``DESIGN.md`` one way: weld + scan spec -> path
segments (:func:`pipescan.planning.scan.build_scan`) -> timed task and joint trajectory
(:func:`pipescan.planning.trajectory.build_trajectory`) -> checks
(:func:`pipescan.planning.checks.check_trajectory`).
Nothing is written here; :mod:`pipescan.io.export` and the CLI write the files.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from pipescan.errors import ConfigError, SingularityError, UnreachableError
from pipescan.geometry.welds import Weld
from pipescan.kinematics.manipulator import Manipulator
from pipescan.planning.checks import Report, check_trajectory
from pipescan.planning.plan_config import PlanConfig
from pipescan.planning.scan import ScanPath, build_scan
from pipescan.planning.trajectory import Trajectory, build_trajectory

__all__ = ["Plan", "plan_scan", "spacing_summary"]


@dataclass(frozen=True)
class Plan:
    """A computed scan plan.

    Attributes
    ----------
    config : PlanConfig
        The configuration it was planned from.
    manipulator : Manipulator
    weld : Weld
    path : ScanPath
        The scan path (segments without approach and retract).
    trajectory : Trajectory
        The timed trajectory, approach and retract included.
    report : Report
        Measurements, violations and the inputs as used.
    """

    config: PlanConfig
    manipulator: Manipulator
    weld: Weld
    path: ScanPath
    trajectory: Trajectory
    report: Report

    @property
    def ok(self) -> bool:
        """True if the plan passes every check."""
        return self.report.ok


def spacing_summary(path: ScanPath, method: str) -> dict[str, Any]:
    """The report's ``spacing`` object: ``method, d_m, e_abs_m, e_rel_pct, closing_gap_m``.

    For a simple scan (no sweeps) the numbers are None.
    """
    sp = path.spacing
    if sp is None:
        return {"method": method, "d_m": None, "e_abs_m": None, "e_rel_pct": None,
                "closing_gap_m": None}  # fmt: skip
    closing = getattr(sp, "closing_gap", None)
    return {
        "method": method,
        "d_m": float(sp.d),
        "e_abs_m": float(sp.e_abs),
        "e_rel_pct": float(sp.e_rel_pct),
        "closing_gap_m": None if closing is None else float(closing),
    }


def _check_every_segment_sampled(trajectory: Trajectory) -> None:
    """Refuse a sample time so long that a segment falls between two grid points.

    Such a segment would be missing from the CSV and from every check, so the plan could pass
    checks that were never made.
    """
    missing = np.setdiff1d(np.arange(trajectory.segments), trajectory.segment)
    if missing.size:
        k = int(missing[0])
        err = ConfigError(
            "",
            f"motion.sample_time = {trajectory.sample_time!r}: must be short enough that every "
            f"segment gets a sample; {missing.size} of {trajectory.segments} get none, the "
            f"first segment {k} ({trajectory.kinds[k].value}, "
            f"{float(trajectory.segment_duration[k]):.6g} s long)",
        )
        err.key = "motion.sample_time"
        raise err


def plan_scan(config: PlanConfig, *, progress: Callable[[int, int], None] | None = None) -> Plan:
    """Plan a scan: path, trajectory and checks.

    Parameters
    ----------
    config : PlanConfig
        From :func:`pipescan.io.config.load_config`.
    progress : callable (done, total), optional
        Called as the trajectory's segments are sampled.

    Returns
    -------
    Plan

    Raises
    ------
    ConfigError
        A geometrically impossible scan (naming the key, e.g. ``scan.sweep_length``), or a
        ``motion.sample_time`` longer than a segment (which then gets no sample).
    UnreachableError, SingularityError
        A path the manipulator cannot follow at all (no regular inverse).
    """
    path = build_scan(config.weld, config.scan)
    try:
        trajectory = build_trajectory(
            config.manipulator, path.segments, config.motion, progress=progress
        )
    except UnreachableError as exc:
        zk = config.manipulator.design.zk
        raise UnreachableError(
            f"{exc}; the scan passes inside the type-1 cylinder X^2 + Y^2 = design.zk^2 "
            f"(|design.zk| = {abs(zk):g} m), which the transducer cannot reach: a smaller "
            "design.zk or a weld farther from the clamped pipe's axis"
        ) from exc
    except SingularityError as exc:
        raise SingularityError(
            f"{exc}; the scan (or its approach) meets a singular configuration: change the "
            "[design] or the weld's position ([weld], scan.standoff, motion.home)"
        ) from exc
    _check_every_segment_sampled(trajectory)
    report = check_trajectory(
        trajectory,
        config.manipulator,
        config.checks,
        path_length=path.length,
        spacing=spacing_summary(path, config.scan.method.value),
        inputs=config.tables,
        part=config.weld,
    )
    return Plan(
        config=config,
        manipulator=config.manipulator,
        weld=config.weld,
        path=path,
        trajectory=trajectory,
        report=report,
    )
