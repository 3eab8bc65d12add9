"""What a plan must satisfy, gathered into a :class:`Report`.

The checks, each measured on every sample of the trajectory's global time grid:

* ``joint_position``: ``position_min <= q <= position_max`` per joint;
* ``joint_velocity``, ``joint_acceleration``: ``|dq|``, ``|ddq|`` within the joint limits;
* ``joint_jerk``: ``|dddq|`` within the joint jerk limits, ``dddq`` the forward difference
  ``(ddq[k+1] - ddq[k]) / T_S`` assigned to sample ``k + 1`` (for the joint-space moves it is
  the mean of the profile's piecewise-constant jerk over the step, hence never above its max);
* ``singularity_d3``, ``singularity_rho``: the joint-space margins ``|d3|`` (type 2) and
  ``|rho|`` (type 1) at least ``checks.min_d3`` and ``checks.min_rho``;
* ``tilt``: the angle between the transducer axis and the inward normal at most
  ``checks.tilt_limit_deg`` (scan, touch-down and lift-off samples);
* ``spacing``: the worst sweep-spacing error ``e_abs`` at most ``checks.max_spacing_error``
  (meandering scans).

A limit counts as broken when the value passes it by more than a relative ``1e-9`` (the
jerk-limited joint moves run exactly at their limits). One violation is reported per (check,
joint, segment), at the segment's worst sample.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np
from numpy.typing import NDArray

from pipescan.kinematics import singularity
from pipescan.kinematics.manipulator import JOINT_NAMES, Manipulator
from pipescan.planning.checks_spec import ChecksSpec
from pipescan.planning.trajectory import Trajectory

__all__ = [
    "REPORT_SCHEMA",
    "Violation",
    "Report",
    "check_trajectory",
    "jsonable",
]

REPORT_SCHEMA = "pipescan.report/1"
#: Relative slack before a value counts as past its limit.
LIMIT_RTOL = 1e-9
#: How far [m] the probe point may dip into a pipe during a joint-space move before the
#: ``clearance`` check reports it (rounding only).
CLEARANCE_TOL = 1e-9


@dataclass(frozen=True)
class Violation:
    """One broken check, at the worst sample of one segment.

    Attributes
    ----------
    check : str
        Name of the check (see the module docstring).
    segment : int or None
        Segment index (None for whole-plan checks such as ``spacing``).
    t : float or None
        Time of the worst sample [s].
    value, limit : float
        The measured value and the limit it breaks, in the check's unit (SI; degrees for tilt).
    message : str
        One line naming the check, joint, segment, time, value and limit.
    joint : str or None
        Joint name for the joint checks.
    """

    check: str
    segment: int | None
    t: float | None
    value: float
    limit: float
    message: str
    joint: str | None = None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict (``check, segment, t, value, limit, message, joint``)."""
        return jsonable({f.name: getattr(self, f.name) for f in fields(self)})


@dataclass(frozen=True)
class Report:
    """Everything measured on a plan, and the inputs as used.

    ``to_dict()`` gives the ``report.json`` object of ``DESIGN.md``.
    """

    ok: bool
    violations: tuple[Violation, ...]
    duration_s: float
    path_length_m: float
    samples: int
    segments: int
    min_d3_m: float
    min_rho_m: float
    min_distance_type1_m: float
    min_distance_type2_m: float
    max_tilt_deg: float
    max_tilt_t_s: float | None
    max_tilt_segment: int | None
    max_abs_dq: tuple[float, ...]
    max_abs_ddq: tuple[float, ...]
    max_abs_dddq: tuple[float, ...]
    spacing: Mapping[str, Any]
    inputs: Mapping[str, Any] = field(default_factory=dict)
    min_transit_clearance_m: float | None = None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict: ``schema``, the measurements, ``violations`` and the inputs."""
        out: dict[str, Any] = {"schema": REPORT_SCHEMA}
        for f in fields(self):
            if f.name == "inputs":
                continue
            value = getattr(self, f.name)
            if f.name == "violations":
                value = [v.to_dict() for v in value]
            out[f.name] = value
        out.update(self.inputs)
        return jsonable(out)


def jsonable(obj: Any) -> Any:
    """Convert to plain JSON types: lists, floats, ints, strings, bools; NaN and inf -> None."""
    if isinstance(obj, Mapping):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, enum.Enum):
        return jsonable(obj.value)
    if isinstance(obj, (str, bool)) or obj is None:
        return obj
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, (np.bool_,)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        v = float(obj)
        return v if math.isfinite(v) else None
    return str(obj)


def _worst_per_segment(excess: NDArray[np.float64], segment: NDArray[np.int64]) -> list[int]:
    """Indices of the worst sample (largest positive ``excess``) of each segment that has one."""
    idx = np.flatnonzero(excess > 0.0)
    if idx.size == 0:
        return []
    order = np.lexsort((-excess[idx], segment[idx]))
    idx = idx[order]
    first = np.concatenate([[True], segment[idx][1:] != segment[idx][:-1]])
    return [int(i) for i in idx[first]]


def _fmt(x: float) -> str:
    return f"{x:.6g}"


def check_trajectory(
    trajectory: Trajectory,
    manipulator: Manipulator,
    checks: ChecksSpec,
    *,
    path_length: float,
    spacing: Mapping[str, Any] | None = None,
    inputs: Mapping[str, Any] | None = None,
    part: Any = None,
) -> Report:
    """Measure a trajectory against the joint limits and the checks' thresholds.

    Parameters
    ----------
    trajectory : Trajectory
    manipulator : Manipulator
        Its design (for the singularity margins) and joint limits.
    checks : ChecksSpec
    path_length : float
        Length of the scan path without approach and retract [m].
    spacing : mapping, optional
        ``method, d_m, e_abs_m, e_rel_pct, closing_gap_m`` of the sweep spacing (None values for
        a simple scan); ``e_abs_m`` is held to ``checks.max_spacing_error``.
    inputs : mapping, optional
        The inputs as used (``design, limits, weld, scan, motion, checks``), copied into the
        report.
    part : object with ``clearance(points) -> (...)``, optional
        The weld (its pipes as solids): the probe point must stay outside them during the
        joint-space approach and retract moves (check ``clearance``, reported as
        ``min_transit_clearance_m``). Without it the check is skipped and the key is null.

    Returns
    -------
    Report
    """
    tr = trajectory
    lim = manipulator.limits
    seg = tr.segment
    t = tr.t
    violations: list[Violation] = []

    def add(
        check: str,
        excess: NDArray[np.float64],
        values: NDArray[np.float64],
        limit: float,
        what: str,
        joint: str | None = None,
    ) -> None:
        for k in _worst_per_segment(excess, seg):
            lk = float(limit)
            vk = float(values[k])
            violations.append(
                Violation(
                    check=check,
                    segment=int(seg[k]),
                    t=float(t[k]),
                    value=vk,
                    limit=lk,
                    joint=joint,
                    message=(
                        f"{check}: {what} = {_fmt(vk)} breaks the limit {_fmt(lk)} in segment "
                        f"{int(seg[k])} ({tr.kinds[int(seg[k])].value}) at t = {t[k]:.6g} s"
                    ),
                )
            )

    qmin = np.asarray(lim.position_min, dtype=float)
    qmax = np.asarray(lim.position_max, dtype=float)
    rates = {
        "joint_velocity": (np.abs(tr.dq), np.asarray(lim.velocity, dtype=float), "|dq|"),
        "joint_acceleration": (
            np.abs(tr.ddq),
            np.asarray(lim.acceleration, dtype=float),
            "|ddq|",
        ),
    }
    dddq = np.zeros_like(tr.ddq)
    if len(tr) > 1:
        dddq[1:] = np.diff(tr.ddq, axis=0) / tr.sample_time
    rates["joint_jerk"] = (np.abs(dddq), np.asarray(lim.jerk, dtype=float), "|dddq|")

    for j, joint in enumerate(JOINT_NAMES):
        q = tr.q[:, j]
        slack_hi = LIMIT_RTOL * max(abs(qmax[j]), 1.0)
        slack_lo = LIMIT_RTOL * max(abs(qmin[j]), 1.0)
        over = q - qmax[j] - slack_hi
        under = qmin[j] - q - slack_lo
        add("joint_position", over, q, float(qmax[j]), f"{joint}", joint)
        add("joint_position", under, q, float(qmin[j]), f"{joint}", joint)
        for check, (values, limits, label) in rates.items():
            col = values[:, j]
            add(check, col - limits[j] * (1.0 + LIMIT_RTOL), col, float(limits[j]),
                f"{label} of {joint}", joint)  # fmt: skip

    abs_d3, abs_rho = singularity.joint_margins(manipulator.design, tr.q)
    abs_d3 = np.asarray(abs_d3, dtype=float)
    abs_rho = np.asarray(abs_rho, dtype=float)
    add("singularity_d3", checks.min_d3 - abs_d3, abs_d3, checks.min_d3, "|d3| [m]")
    add("singularity_rho", checks.min_rho - abs_rho, abs_rho, checks.min_rho, "|rho| [m]")
    dist1 = np.asarray(singularity.distance_to_type1(manipulator.design, tr.x), dtype=float)
    dist2 = np.asarray(singularity.distance_to_type2(manipulator.design, tr.x), dtype=float)

    tilt_deg = np.degrees(tr.tilt)
    has_tilt = np.isfinite(tilt_deg)
    if np.any(has_tilt):
        k_tilt = int(np.nanargmax(np.where(has_tilt, tilt_deg, -np.inf)))
        max_tilt, tilt_t, tilt_seg = float(tilt_deg[k_tilt]), float(t[k_tilt]), int(seg[k_tilt])
        add(
            "tilt",
            np.where(has_tilt, tilt_deg - checks.tilt_limit_deg * (1.0 + LIMIT_RTOL), -1.0),
            tilt_deg,
            checks.tilt_limit_deg,
            "probe tilt [deg]",
        )
    else:
        max_tilt, tilt_t, tilt_seg = float("nan"), None, None

    # clearance: the probe point stays outside the pipes during the joint-space moves (the
    # touch-down and lift-off run along the surface normal, the scan on the surface)
    min_clearance: float | None = None
    transit = np.isnan(np.asarray(tr.segment_length, dtype=float))[seg]
    if part is not None and np.any(transit):
        clearance = np.full(len(tr), np.inf)
        clearance[transit] = np.asarray(part.clearance(tr.x[transit, :3]), dtype=float)
        min_clearance = float(np.min(clearance[transit]))
        add(
            "clearance",
            -clearance - CLEARANCE_TOL,
            clearance,
            0.0,
            "clearance of the probe from the pipes [m]",
        )

    spacing_out: dict[str, Any] = dict(spacing or {})
    e_abs = spacing_out.get("e_abs_m")
    if e_abs is not None and math.isfinite(e_abs) and e_abs > checks.max_spacing_error:
        violations.append(
            Violation(
                check="spacing",
                segment=None,
                t=None,
                value=float(e_abs),
                limit=checks.max_spacing_error,
                message=(
                    f"spacing: worst sweep-gap error e_abs = {_fmt(e_abs)} m breaks the limit "
                    f"{_fmt(checks.max_spacing_error)} m (method {spacing_out.get('method')})"
                ),
            )
        )
    violations.sort(key=lambda v: (v.t if v.t is not None else -1.0, v.check))

    return Report(
        ok=not violations,
        violations=tuple(violations),
        duration_s=tr.duration,
        path_length_m=float(path_length),
        samples=len(tr),
        segments=tr.segments,
        min_d3_m=float(np.min(abs_d3)),
        min_rho_m=float(np.min(abs_rho)),
        min_distance_type1_m=float(np.min(dist1)),
        min_distance_type2_m=float(np.min(dist2)),
        max_tilt_deg=max_tilt,
        max_tilt_t_s=tilt_t,
        max_tilt_segment=tilt_seg,
        max_abs_dq=tuple(float(v) for v in np.max(np.abs(tr.dq), axis=0)),
        max_abs_ddq=tuple(float(v) for v in np.max(np.abs(tr.ddq), axis=0)),
        max_abs_dddq=tuple(float(v) for v in np.max(np.abs(dddq), axis=0)),
        spacing=spacing_out,
        inputs=dict(inputs or {}),
        min_transit_clearance_m=min_clearance,
    )
