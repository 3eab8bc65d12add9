"""Causes: a plan's violations grouped by what broke them, each with what to change.

A plan that breaks a limit usually breaks it on many segments for one reason (a weld out of
reach breaks ``d3`` on every sweep). :func:`causes_of` groups the violations into
:class:`~pipescan.planning.checks.report.Cause` objects, one per (kind, check, joint, limit
side), each with its count, its worst value and limit, its first time and a one-line hint that
names the parameter to change and by how much. The kinds:

* ``out_of_reach``: ``d3`` or ``theta2`` past its range on a scan sample (a Cartesian segment:
  sweep, index, path, touch-down, lift-off), and the approach or retract moves that lead to such
  a pose: the weld lies where the arm cannot put the probe;
* ``joint_limit``: any other joint position past its range (``theta1`` winding past its stop,
  ``theta4``, a joint-space move leaving the range);
* ``joint_rate``: joint velocity, acceleration or jerk past its limit;
* ``singularity``: the ``|d3|`` or ``|rho|`` margin;
* ``tilt``, ``clearance``, ``skew``: those checks;
* ``coverage``: ``overlap``, ``volume_coverage`` and the sweep ``spacing`` error.

Causes are ordered worst first: ``out_of_reach`` before every other kind, then by how far the
worst value lies past its limit, relative to the limit (the absolute excess over 1 mm for a
limit of 0). The hints name parameters as ``Owner.parameter`` (``MotionSpec.speed``); the
config layer turns them into file keys.

How the amounts are found:

* out of reach: moving the clamp along the pipe axis by ``delta`` moves the weld by
  ``-delta`` in the base frame and leaves the probe's orientation and the slide's radial part
  ``p = d3 sin(theta2)`` as they are, so at the worst scan sample ``z = d3 cos(theta2)`` becomes
  ``z - delta``: ``delta`` is what brings that sample's ``d3 = hypot(p, z)`` or
  ``theta2 = atan2(p, z)`` back to its limit (rounded up to the centimetre);
* joint rates: timing a Cartesian segment ``c`` times faster scales ``dq`` by ``c``, ``ddq`` by
  ``c^2`` and ``dddq`` by ``c^3``, and a jerk-limited path profile whose speed, acceleration and
  jerk limits are scaled by ``c``, ``c^2``, ``c^3`` is the same profile timed ``c`` times
  faster; so a rate ``r`` times over its limit needs ``c = r^(-1/n)`` (``n`` = 1, 2, 3);
* overlap: the pitch of adjacent sweeps scales with their spacing, so the spacing that gives
  the overlap asked is ``d (1 - min_overlap) / (1 - overlap)``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from pipescan.kinematics.manipulator import JOINT_NAMES, JointLimits
from pipescan.planning.arm_clearance import body_phrase, solid_phrase
from pipescan.planning.checks.report import Cause, Violation
from pipescan.planning.motion_spec import MotionSpec
from pipescan.planning.samples import MotionKind

__all__ = ["CAUSE_KINDS", "CauseContext", "causes_of", "cause_kind"]

#: The kinds of cause, in the order of the docs.
CAUSE_KINDS = ("out_of_reach", "joint_limit", "joint_rate", "singularity", "tilt", "clearance",
               "coverage", "skew")  # fmt: skip

#: The checks whose limit is a minimum (a violation lies below it).
_LOWER = frozenset({"singularity_d3", "singularity_rho", "clearance", "overlap",
                    "volume_coverage"})  # fmt: skip

_KIND_OF_CHECK = {
    "joint_velocity": "joint_rate", "joint_acceleration": "joint_rate",
    "joint_jerk": "joint_rate", "singularity_d3": "singularity", "singularity_rho": "singularity",
    "tilt": "tilt", "clearance": "clearance", "overlap": "coverage",
    "volume_coverage": "coverage", "spacing": "coverage", "skew": "skew",
}  # fmt: skip

#: The order of the time derivative each joint-rate check measures.
_RATE_ORDER = {"joint_velocity": 1, "joint_acceleration": 2, "joint_jerk": 3}
_RATE_FIELD = {"joint_velocity": "velocity", "joint_acceleration": "acceleration",
               "joint_jerk": "jerk"}  # fmt: skip
_REACH_JOINTS = ("theta2", "d3")


@dataclass(frozen=True)
class CauseContext:
    """What the hints are worked out from, besides the violations.

    Attributes
    ----------
    limits : JointLimits
    motions : tuple of MotionKind
        How each segment moves (index = segment); a segment not listed counts as Cartesian.
    motion : MotionSpec or None
        The path limits (for the joint-rate hints' numbers); None: the hints give factors.
    scan_poses : mapping
        ``(joint index, over)`` -> the configuration, shape (4,) [rad, rad, m, rad], of the scan
        sample that passes that joint's max (``over``) or min the farthest
        (:attr:`~pipescan.planning.checks.joints.JointPositionCheck.worst_scan_pose`).
    spacing_d : float or None
        The sweep spacing of the plan [m] (for the overlap hint).
    link_radius : tuple of 3 float or None
        The link capsules' radii [m] (for the clearance hints).
    """

    limits: JointLimits
    motions: tuple[MotionKind, ...] = ()
    motion: MotionSpec | None = None
    scan_poses: Mapping[tuple[int, bool], NDArray[np.float64]] = field(default_factory=dict)
    spacing_d: float | None = None
    link_radius: tuple[float, float, float] | None = None

    def cartesian(self, segment: int | None) -> bool:
        """Whether ``segment`` moves along a curve (a whole-plan violation counts as one)."""
        if segment is None or not 0 <= segment < len(self.motions):
            return True
        return self.motions[segment] is MotionKind.CARTESIAN


def _over(v: Violation) -> bool:
    """Whether the violation lies above its limit."""
    return v.value > v.limit


def _excess(v: Violation) -> float:
    """How far the value lies past its limit, in the check's unit (>= 0)."""
    if v.check == "joint_position":
        return abs(v.value - v.limit)
    lower = v.check in _LOWER or v.check.startswith("clearance")
    return max(v.limit - v.value if lower else v.value - v.limit, 0.0)


def _severity(v: Violation) -> float:
    """The excess relative to the limit (over 1e-3 for a limit of 0)."""
    return _excess(v) / max(abs(v.limit), 1e-3)


def cause_kind(v: Violation, context: CauseContext) -> str:
    """The kind of cause of one violation (:data:`CAUSE_KINDS`; an unknown check's own name)."""
    if v.check == "joint_position":
        if v.joint in _REACH_JOINTS:
            j = JOINT_NAMES.index(v.joint)
            if context.cartesian(v.segment) or (j, _over(v)) in context.scan_poses:
                return "out_of_reach"
        return "joint_limit"
    kind = _KIND_OF_CHECK.get(v.check)
    if kind is not None:
        return kind
    for prefix, kind in (("clearance", "clearance"), ("singularity", "singularity"),
                         ("joint_", "joint_rate")):  # fmt: skip
        if v.check.startswith(prefix):
            return kind
    return v.check


# --------------------------------------------------------------------------------------------
# Numbers as the hints write them
# --------------------------------------------------------------------------------------------


def _g(x: float) -> str:
    return f"{x:.3g}"


def _up_cm(x: float) -> float:
    """``|x|`` rounded up to the centimetre (at least 1 cm) [m]."""
    return max(math.ceil(abs(x) * 100.0 - 1e-6), 1) / 100.0


def _down3(x: float) -> str:
    """``x > 0`` rounded down to 3 significant figures, so that it is enough."""
    if not x > 0 or not math.isfinite(x):
        return _g(x)
    e = math.floor(math.log10(x)) - 2
    return f"{math.floor(x / 10.0**e + 1e-9) * 10.0**e:.3g}"


def _joint_value(j: int, x: float) -> str:
    """A joint value with its unit: ``0.95 m``, ``5.3 rad (304 deg)``."""
    if JOINT_NAMES[j] == "d3":
        return f"{x:.3g} m"
    return f"{x:.3g} rad ({math.degrees(x):.0f} deg)"


def _unit(v: Violation) -> str:
    if v.check in ("tilt", "skew"):
        return "deg"
    if v.check in ("overlap", "volume_coverage"):
        return "1"
    if v.check == "joint_position" or v.check in _RATE_ORDER:
        base = "m" if v.joint == "d3" else "rad"
        n = _RATE_ORDER.get(v.check, 0)
        return base if n == 0 else f"{base}/s" if n == 1 else f"{base}/s^{n}"
    return "m"


# --------------------------------------------------------------------------------------------
# The hints
# --------------------------------------------------------------------------------------------


def _clamp_move(delta: float, z: float) -> str:
    """``move the clamp 1.05 m toward the weld (down the pipe axis)`` for a clamp shift
    ``delta`` along ``+z0`` [m], the weld at height ``z`` from the joint-2 axis."""
    toward = (delta < 0) == (z < 0)
    where = "toward" if toward else "away from"
    axis = "up the pipe axis, +z0" if delta > 0 else "down the pipe axis, -z0"
    return f"move the clamp {_up_cm(delta):.2f} m {where} the weld ({axis})"


def _reach_d3(v: Violation, q: NDArray[np.float64] | None, over: bool) -> str:
    need = f"d3 would need {v.value:.2f} m, the {'limit' if over else 'minimum'} is {v.limit:.2f} m"
    key = f"JointLimits.position_{'max' if over else 'min'}[2]"
    if q is None:
        q = np.array([0.0, math.pi, v.value, 0.0])
    p, z = q[2] * math.sin(q[1]), q[2] * math.cos(q[1])
    if over and abs(p) >= v.limit:
        return (f"{need}: the weld lies {abs(p):.2f} m across from the joint-2 axis, beyond the "
                f"slide: clamp the arm nearer the weld, or lengthen the slide ({key})")  # fmt: skip
    side = 1.0 if z >= 0 else -1.0
    z_new = side * math.sqrt(max(v.limit**2 - p**2, 0.0))
    move = _clamp_move(z - z_new, z)
    if over:
        return f"{need}: {move}, or lengthen the slide ({key})"
    return f"{need}: the weld is too close to the joint-2 axis: {move}"


def _reach_theta2(v: Violation, q: NDArray[np.float64] | None, over: bool, lim: JointLimits
                  ) -> str:  # fmt: skip
    lo, hi = float(lim.position_min[1]), float(lim.position_max[1])
    need = (f"theta2 would need {_joint_value(1, v.value)}, its range is [{lo:.3g}, {hi:.3g}] "
            "rad")  # fmt: skip
    key = f"JointLimits.position_{'max' if over else 'min'}[1]"
    if q is None:
        return f"{need}: the weld lies out of the arm's reach along the pipe: move the clamp " \
               f"along the pipe, or widen {key}"  # fmt: skip
    p, z = q[2] * math.sin(q[1]), q[2] * math.cos(q[1])
    s, c = math.sin(v.limit), math.cos(v.limit)
    if abs(s) < 1e-9 or (s > 0) != (p > 0):
        return f"{need}: the weld lies on the far side of the pipe axis from the arm: widen {key}"
    z_new = p * c / s
    move = _clamp_move(z - z_new, z)
    d3 = math.hypot(p, z_new)
    then = ""
    if not float(lim.position_min[2]) <= d3 <= float(lim.position_max[2]):
        then = f" (d3 would then be {d3:.2f} m, past its range: the weld is out of reach)"
    return f"{need}: {move}{then}, or widen {key}"


def _out_of_reach(v: Violation, ctx: CauseContext) -> str:
    j = JOINT_NAMES.index(str(v.joint))
    over = _over(v)
    q = ctx.scan_poses.get((j, over))
    if v.joint == "d3":
        return _reach_d3(v, q, over)
    return _reach_theta2(v, q, over, ctx.limits)


def _joint_limit(v: Violation, ctx: CauseContext) -> str:
    j = JOINT_NAMES.index(str(v.joint))
    lo, hi = float(ctx.limits.position_min[j]), float(ctx.limits.position_max[j])
    over = _over(v)
    key = f"JointLimits.position_{'max' if over else 'min'}[{j}]"
    need = f"{v.joint} would need {_joint_value(j, v.value)}, its range is [{lo:.3g}, {hi:.3g}]"
    excess = _excess(v)
    if not ctx.cartesian(v.segment):
        home = "" if ctx.motion is None else f" (now {ctx.motion.home[j]:.3g})"
        return (f"{need} during an approach or retract: a MotionSpec.home[{j}]{home} nearer the "
                f"scan's start, or widen {key} to {v.value:.3g}")  # fmt: skip
    if v.joint == "theta1":
        way = "earlier" if over else "later"
        return (f"{need}: the scan winds past the joint's stop: start it {excess:.3g} rad "
                f"{way} (ScanSpec.start_angle), or widen {key} to {v.value:.3g}")  # fmt: skip
    if v.joint == "theta4":
        way = "larger" if over else "smaller"
        return (f"{need}: a Design.phik {excess:.3g} rad {way} (the probe's mount on the last "
                f"link), or widen {key} to {v.value:.3g}")  # fmt: skip
    return f"{need}: widen {key} to {v.value:.3g}"


def _joint_rate(v: Violation, ctx: CauseContext) -> str:
    j = JOINT_NAMES.index(str(v.joint))
    n = _RATE_ORDER.get(v.check, 1)
    unit = _unit(v)
    what = {1: "velocity", 2: "acceleration", 3: "jerk"}[n]
    key = f"JointLimits.{_RATE_FIELD.get(v.check, 'velocity')}[{j}]"
    head = (f"the {v.joint} {what} reaches {_g(v.value)} {unit}, the limit is {_g(v.limit)} "
            f"{unit}")  # fmt: skip
    if not ctx.cartesian(v.segment):
        return f"{head} during a joint-space move: raise {key} to {_g(v.value)}"
    c = (v.limit / v.value) ** (1.0 / n) if v.value > 0 else 1.0
    names = ("speed", "acceleration", "jerk")[:n]
    units = ("m/s", "m/s^2", "m/s^3")
    if ctx.motion is None:
        amounts = ", ".join(f"MotionSpec.{nm} x {_down3(c ** (i + 1))}" for i, nm in
                            enumerate(names))  # fmt: skip
    else:
        amounts = ", ".join(
            f"MotionSpec.{nm} to {_down3(getattr(ctx.motion, nm) * c ** (i + 1))} {units[i]}"
            for i, nm in enumerate(names)
        )
    return f"{head}: lower {amounts}, or raise {key} to {_g(v.value)}"


def _singularity(v: Violation, ctx: CauseContext) -> str:
    if not ctx.cartesian(v.segment):
        name, j = ("d3", 2) if v.check == "singularity_d3" else ("rho", None)
        home = (
            f"a MotionSpec.home[{j}] farther from 0" if j is not None else "another MotionSpec.home"
        )
        return (f"|{name}| comes down to {v.value:.3g} m during an approach or retract, the "
                f"margin is {v.limit:.3g} m: {home}, or lower ChecksSpec.min_{name} to "
                f"{_down3(v.value)}")  # fmt: skip
    if v.check == "singularity_d3":
        move = _up_cm(v.limit - v.value)
        return (f"|d3| comes down to {v.value:.3g} m, the margin ChecksSpec.min_d3 is "
                f"{v.limit:.3g} m (d3 = 0 is singular): move the clamp {move:.2f} m away from "
                f"the weld, or lower ChecksSpec.min_d3 to {_down3(v.value)}")  # fmt: skip
    return (f"|rho| comes down to {v.value:.3g} m, the margin ChecksSpec.min_rho is {v.limit:.3g}"
            " m (rho = 0 is singular: the transducer over the clamped pipe's axis): a weld "
            f"{v.limit - v.value:.3g} m farther out from the axis, or lower ChecksSpec.min_rho "
            f"to {_down3(v.value)}")  # fmt: skip


def _tilt(v: Violation, ctx: CauseContext) -> str:
    return (f"the probe tilts {v.value:.1f} deg off the surface normal, the holder takes "
            f"ChecksSpec.tilt_limit_deg = {v.limit:.3g} deg (the arm cannot lean the probe out "
            f"of its plane): raise ChecksSpec.tilt_limit_deg to {math.ceil(v.value)} if the "
            "holder takes it, or scan nearer the weld (a shorter ScanSpec.sweep_length, a "
            "smaller ScanSpec.offset)")  # fmt: skip


def _clearance(v: Violation, ctx: CauseContext) -> str:
    body = v.body or "the arm"
    what = body_phrase(body)
    near = solid_phrase(v.solid) if v.solid else "the part"
    where = (f"{1e3 * -v.value:.1f} mm inside {near}" if v.value < 0.0 else
             f"within {1e3 * v.value:.1f} mm of {near}")  # fmt: skip
    short = v.limit - v.value
    limit = f"ChecksSpec.min_clearance = {1e3 * v.limit:.3g} mm"
    if not ctx.cartesian(v.segment):  # a joint-space move to or from the part
        return (f"{what} passes {where} during an approach or retract, and no lift along the "
                f"surface normal nor another turn posture clears it ({limit}): raise "
                f"MotionSpec.standoff by {_up_cm(short):.2f} m, or a MotionSpec.home from "
                "which the move to the part stays clear")  # fmt: skip
    fixes, design = [], ""
    if body.startswith("link"):
        i = int(body[-1]) - 1
        radius = None if ctx.link_radius is None else ctx.link_radius[i]
        if radius is None or short < radius:
            fixes.append(f"a thinner link (BodiesSpec.link_radius[{i}] less by at least "
                         f"{1e3 * short:.1f} mm)")  # fmt: skip
        else:  # thinning the link cannot clear it
            design = f", or another design (the link's radius is only {1e3 * radius:.3g} mm)"
    else:
        fixes.append("a smaller holder (BodiesSpec.holder_length, BodiesSpec.holder_width or "
                     "BodiesSpec.holder_height; which one depends on the face that comes "
                     "nearest) or a larger ScanSpec.offset")  # fmt: skip
    if v.solid == "clamp ring":
        fixes.append("a narrower or thinner clamp ring (BodiesSpec.clamp_ring)")
    fixes.append("another clamp place ('pipescan reach' maps where the plan passes)")
    return f"{what} comes {where} while scanning ({limit}): " + ", or ".join(fixes) + design


def _coverage(v: Violation, ctx: CauseContext) -> str:
    if v.check == "overlap":
        ratio = (1.0 - v.limit) / (1.0 - v.value) if v.value < 1.0 else 1.0
        amount = (f"ScanSpec.spacing of at most {_down3(ctx.spacing_d * ratio)} m (now "
                  f"{ctx.spacing_d:.4g} m)" if ctx.spacing_d else
                  f"ScanSpec.spacing {_down3(ratio)} times the present one")  # fmt: skip
        return (f"adjacent sweeps overlap by {v.value:.3g} of the footprint, at least "
                f"ChecksSpec.min_overlap = {v.limit:.3g}: a {amount}, or ScanSpec.spacing = "
                '"auto"')  # fmt: skip
    if v.check == "volume_coverage":
        return (f"the beam reaches {100 * v.value:.1f} % of the weld + HAZ cross-section, "
                f"ChecksSpec.min_volume_coverage = {100 * v.limit:.3g} % ({100 * _excess(v):.1f} "
                'points short): ScanSpec.sweep_length = "auto" (the shortest sweep that covers), '
                "or a longer ScanSpec.sweep_length, another ScanSpec.offset or "
                "ProbeSpec.angles_deg")  # fmt: skip
    if v.check == "spacing":
        return (f"sweep gaps stray {1e3 * v.value:.3g} mm from the spacing, "
                f"ChecksSpec.max_spacing_error = {1e3 * v.limit:.3g} mm: ScanSpec.method = "
                "exact, or raise ChecksSpec.max_spacing_error to "
                f"{math.ceil(1e6 * v.value) / 1e6:.3g}")  # fmt: skip
    return v.message


def _skew(v: Violation, ctx: CauseContext) -> str:
    return (
        f"the beam heads {v.value:.1f} deg off the way across the weld, "
        f'ChecksSpec.max_skew_error_deg = {v.limit:.3g} deg: ProbeSpec.skew_deg = "auto" '
        "(the best mount per side), or raise ChecksSpec.max_skew_error_deg to "
        f"{math.ceil(v.value)} (the arm cannot turn the probe about the surface normal)"
    )


_HINTS: dict[str, Callable[[Violation, CauseContext], str]] = {
    "out_of_reach": _out_of_reach, "joint_limit": _joint_limit, "joint_rate": _joint_rate,
    "singularity": _singularity, "tilt": _tilt, "clearance": _clearance,
    "coverage": _coverage, "skew": _skew,
}  # fmt: skip


def _rate_need(v: Violation) -> float:
    """How much slower a joint rate needs the scan timed: ``(value / limit)^(1/n)``."""
    n = _RATE_ORDER.get(v.check, 1)
    return (v.value / v.limit) ** (1.0 / n) if v.limit > 0 else math.inf


def causes_of(violations: Sequence[Violation], context: CauseContext) -> tuple[Cause, ...]:
    """Group violations into causes, worst first (``out_of_reach`` before any other kind).

    Parameters
    ----------
    violations : sequence of Violation
    context : CauseContext

    Returns
    -------
    tuple of Cause
        One per (kind, check, joint, side of the limit), so the ``d3`` over its max and under
        its min are two causes; the ``overlap`` of every side is one; the joint rates of the
        scan are one (its worst is the rate that needs the scan timed the slowest, so its hint
        serves them all), those of the joint-space moves another; the clearance of each body
        from each solid is one on the scan and one on the transits.
    """
    groups: dict[tuple[str, str, str | None, bool], list[Violation]] = {}
    for v in violations:
        kind = cause_kind(v, context)
        key = (kind, v.check, v.joint, _over(v) if v.check == "joint_position" else True)
        if kind == "joint_rate":  # one time scaling serves every joint and rate
            key = (kind, "", None, context.cartesian(v.segment))
        elif kind == "clearance":  # per body and solid hit, the scan apart from the transits
            key = (kind, f"{v.body} {v.solid}", None, context.cartesian(v.segment))
        groups.setdefault(key, []).append(v)
    out = []
    for (kind, _, _, _), group in groups.items():
        worst = max(group, key=_rate_need if kind == "joint_rate" else _severity)
        check, joint = worst.check, worst.joint
        times = [v.t for v in group if v.t is not None]
        hint = _HINTS.get(kind, lambda v, c: v.message)(worst, context)
        cause = Cause(kind=kind, count=len(group), worst=worst.value, limit=worst.limit,
                      first_t_s=min(times) if times else None, hint=hint, check=check,
                      joint=joint, unit=_unit(worst))  # fmt: skip
        out.append((kind != "out_of_reach", -_severity(worst), cause))
    out.sort(key=lambda item: (item[0], item[1]))
    return tuple(c for _, _, c in out)
