"""The probe's mount on each side of a plan, as the planner chooses it, without planning.

With ``ProbeSpec.skew_deg`` a number the mount is that number on every side. With ``"auto"``
the coverage model picks it per side (:func:`~pipescan.planning.coverage.skew.best_mount`, the
mount whose largest skew error over the side's sweeps is least): the scan is resolved
(:func:`~pipescan.planning.coverage.resolve.resolve_scan`, as the planner does), the side's
feet are placed (:func:`~pipescan.planning.scan.build_scan`, without the segments of a
meander) and the side's coverage (:func:`~pipescan.planning.coverage.evaluate.side_coverage`)
gives the mount, the same function and inputs as the plan's ``Coverage.sides[i].mount_deg``.
Nothing is timed, so this takes a fraction of a plan's time (about 0.5 s for both sides of the
built-in default config, against about 15 s for its plan).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

from pipescan.geometry.welds import Side
from pipescan.planning.coverage.evaluate import side_coverage
from pipescan.planning.coverage.part import AUTO
from pipescan.planning.coverage.resolve import resolve_scan
from pipescan.planning.plan_config import PlanConfig
from pipescan.planning.scan import build_scan, check_sides, scan_sides

__all__ = ["planned_mounts"]


def planned_mounts(
    config: PlanConfig, sides: Sequence[Side | str] | None = None
) -> dict[str, float]:
    """The probe's mount [deg] on each of ``sides`` in a plan of ``config``.

    Parameters
    ----------
    config : PlanConfig
    sides : sequence of Side or str, optional
        Sides of the weld (their words or :class:`~pipescan.geometry.welds.Side`); the sides
        the config scans by default.

    Returns
    -------
    dict of str to float
        Side word -> mount (0, 90, 180 or 270 deg), what
        :meth:`~pipescan.planning.arm_clearance.ArmClearance.build` takes as ``mounts_deg``.

    Raises
    ------
    ParameterError
        A side the weld does not have, or a scan the coverage model cannot resolve (as
        :func:`~pipescan.planning.coverage.resolve.resolve_scan`).
    """
    weld = config.weld
    chosen = scan_sides(weld, config.scan) if sides is None else check_sides(weld, sides)
    probe = config.probe
    if probe.skew_deg != AUTO:  # the config's mount, on every side
        return {side.value: float(probe.skew_deg) for side in chosen}
    scan = resolve_scan(weld, config.scan, config.part, probe, config.checks)
    out = {}
    for side in chosen:
        path = build_scan(weld, dataclasses.replace(scan, side=side, sides=None), segments=False)
        cover = side_coverage(config.manipulator, path, config.part, probe,
                              scan_step=config.acquisition.scan_step)  # fmt: skip
        out[side.value] = cover.mount_deg
    return out
