"""What a plan must satisfy, gathered into a :class:`Report`.

The checks, each measured on every sample of the trajectory's global time grid, one module each
(each is an accumulator fed block by block, testable alone on a small block):

* ``joint_position``: ``position_min <= q <= position_max`` per joint;
* ``joint_velocity``, ``joint_acceleration``: ``|dq|``, ``|ddq|`` within the joint limits;
* ``joint_jerk``: ``|dddq|`` within the joint jerk limits, ``dddq`` the backward difference
  ``(ddq[k] - ddq[k-1]) / T_S`` assigned to sample ``k`` (for the joint-space moves it is the
  mean of the profile's piecewise-constant jerk over the step, hence never above its max);
* ``singularity_d3``, ``singularity_rho``: the joint-space margins ``|d3|`` (type 2) and
  ``|rho|`` (type 1) at least ``min_d3`` and ``min_rho``;
* ``tilt``: the angle between the transducer axis and the inward normal at most
  ``tilt_limit_deg`` (scan, touch-down and lift-off samples);
* ``clearance``: every body of the arm (links, probe holder) ``min_clearance`` off the pipes,
  the weld cap and the clamp ring, on every sample;
* ``spacing``: the worst sweep-spacing error ``e_abs`` at most ``max_spacing_error``
  (meandering scans).

The violations are grouped into causes (:mod:`pipescan.planning.checks.causes`), each with a
hint that names what to change and by how much.

A limit counts as broken when the value passes it by more than a relative ``1e-9`` (the
jerk-limited joint moves run exactly at their limits). One violation is reported per (check,
joint, segment), at the segment's worst sample.
"""

from __future__ import annotations

from pipescan.planning.checks.causes import CAUSE_KINDS, CauseContext, cause_kind, causes_of
from pipescan.planning.checks.clearance import CLEARANCE_TOL, ClearanceCheck
from pipescan.planning.checks.joints import JointJerkCheck, JointPositionCheck, JointRateCheck
from pipescan.planning.checks.margins import SingularityCheck
from pipescan.planning.checks.report import (
    REPORT_SCHEMA,
    Cause,
    Jsonable,
    JSONValue,
    Report,
    SpacingSummary,
    Violation,
    jsonable,
)
from pipescan.planning.checks.run import PlanChecks, check_trajectory
from pipescan.planning.checks.spacing import spacing_violation
from pipescan.planning.checks.tilt import TiltCheck
from pipescan.planning.checks.worst import LIMIT_RTOL, Check, WorstPerSegment

__all__ = [
    "REPORT_SCHEMA",
    "CAUSE_KINDS",
    "LIMIT_RTOL",
    "CLEARANCE_TOL",
    "Cause",
    "CauseContext",
    "Check",
    "ClearanceCheck",
    "JointJerkCheck",
    "JointPositionCheck",
    "JointRateCheck",
    "Jsonable",
    "JSONValue",
    "PlanChecks",
    "Report",
    "SingularityCheck",
    "SpacingSummary",
    "TiltCheck",
    "Violation",
    "WorstPerSegment",
    "cause_kind",
    "causes_of",
    "check_trajectory",
    "jsonable",
    "spacing_violation",
]
