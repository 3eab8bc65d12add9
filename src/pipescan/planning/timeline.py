"""The timeline of a scan: the pieces of motion in time order, each with its profile.

A plan is one or more passes (:class:`~pipescan.planning.passes.PassSpec`, one per side of the
weld), one after the other. The scan path of a pass (the ordered
:class:`~pipescan.planning.segments.PathSegment` tuple of :func:`pipescan.planning.scan.build_scan`)
is moved through in five parts, each from rest to rest:

1. approach: joint-space moves from ``home`` to the stand-off configuration, the inverse of the
   pose ``standoff`` metres off the surface along the outward normal above the first path point,
   with ``phi`` from the orientation rule at that point;
2. touch-down: a straight line along the normal onto the first path point (``phi`` held);
3. the scan's path segments, in order;
4. lift-off: the straight line back up the normal at the last path point;
5. retract: joint-space moves back to ``home``.

Before a pass that needs the probe remounted, a pause: at rest at ``home`` for the pass's
``pause_before`` (:func:`pause_piece`).

Cartesian pieces are timed by a 1-D jerk-limited profile of their arc length at the motion limits,
scaled in time where the joints need it (:mod:`pipescan.planning.speed_limit`) and, for the
recording moves (sweeps and simple paths), capped at the acquisition's speed; joint-space moves by
a 4-DoF time-synchronized profile under the joint limits. The retract starts from the
lift-off's end configuration, so it is timed once the lift-off has been sampled
(:func:`retract_pieces`); every other piece of a pass is known before any sample is taken.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from pipescan.errors import InputError, ParameterError
from pipescan.geometry.curves import Curve, Line
from pipescan.kinematics.manipulator import Manipulator
from pipescan.planning.motion_spec import MotionSpec
from pipescan.planning.orientation import orientation_from_normal
from pipescan.planning.profile import MotionProfile, joint_move, path_profile
from pipescan.planning.samples import MotionKind, SegmentTiming
from pipescan.planning.segments import PathSegment, SegmentKind, Surface, WeldCoordinates
from pipescan.planning.speed_limit import (
    Quantity,
    Slowdown,
    joint_path_derivatives,
    path_limits,
)
from pipescan.planning.transit import TransitGuard, clear_transit

__all__ = [
    "CartesianPiece",
    "RECORDING_KINDS",
    "JointPiece",
    "Piece",
    "Timeline",
    "plan_timeline",
    "time_path",
    "retract_pieces",
    "pause_piece",
    "grid_range",
    "check_every_segment_sampled",
]

FloatArray = NDArray[np.float64]
Limits = tuple[FloatArray, FloatArray, FloatArray]

#: The kinds of segment the instrument records along (held to the acquisition's speed cap).
RECORDING_KINDS = (SegmentKind.SWEEP, SegmentKind.PATH)


@dataclass(frozen=True)
class CartesianPiece:
    """A move along a curve, timed by the jerk-limited profile of its arc length.

    ``coordinates`` is None for touch-down and lift-off; those lines hold ``phi`` and take the
    tilt against ``fixed_normal``, the normal they run along. ``slowdowns`` says why the profile
    is slower than the motion limits (empty when it is not).
    """

    kind: SegmentKind
    curve: Curve
    length: float
    surface: Surface
    profile: MotionProfile
    coordinates: WeldCoordinates | None = None
    fixed_normal: FloatArray | None = None
    slowdowns: tuple[Slowdown, ...] = ()

    @property
    def duration(self) -> float:
        return self.profile.duration

    @property
    def motion(self) -> MotionKind:
        return MotionKind.CARTESIAN


@dataclass(frozen=True)
class JointPiece:
    """A joint-space move (an approach or retract transit)."""

    kind: SegmentKind
    profile: MotionProfile

    @property
    def duration(self) -> float:
        return self.profile.duration

    @property
    def motion(self) -> MotionKind:
        return MotionKind.JOINT_SPACE


Piece = CartesianPiece | JointPiece


@dataclass(frozen=True)
class Timeline:
    """The pieces before the retract, with what the retract and the sampling need.

    Attributes
    ----------
    pieces : tuple of Piece
        Approach moves, touch-down, the scan segments and lift-off, in time order.
    starts : ndarray, shape (len(pieces) + 1,) [s]
        Start time of each piece, and the end of the lift-off last.
    home : ndarray, shape (4,)
        The configuration the plan starts from and returns to.
    phi_standoff : float [rad]
        ``phi`` at the stand-off pose (continuous with ``home``).
    limits : (velocity, acceleration, jerk)
        The joint limits, shape (4,) each.
    sample_time : float [s]
    """

    pieces: tuple[Piece, ...]
    starts: FloatArray
    home: FloatArray
    phi_standoff: float
    limits: Limits
    sample_time: float

    def timing(self, i: int, *, offset: float = 0.0, pass_index: int = 0) -> SegmentTiming:
        """The :class:`SegmentTiming` of piece ``i``, its pass starting at ``offset`` [s]."""
        p = self.pieces[i]
        length = p.length if isinstance(p, CartesianPiece) else None
        start = float(offset + self.starts[i])
        return SegmentTiming(p.kind, p.motion, start, p.duration, length, pass_index)


def _limits(manipulator: Manipulator) -> Limits:
    lim = manipulator.limits
    return (
        np.asarray(lim.velocity, dtype=float),
        np.asarray(lim.acceleration, dtype=float),
        np.asarray(lim.jerk, dtype=float),
    )


def _transit_moves(
    q_from: FloatArray,
    q_to: FloatArray,
    home: FloatArray,
    *,
    theta1_first: bool,
    limits: Limits,
    guard: TransitGuard | None = None,
    normal: FloatArray | None = None,
) -> list[MotionProfile]:
    """The joint-space moves between ``home`` and a stand-off configuration, clear of the pipes.

    ``theta1`` turns alone while the arm holds the home posture (``theta2, d3, theta4`` of
    ``home``, which parks the probe clear of the work), and the posture changes at a fixed
    azimuth: for the approach (``theta1_first``) turn first, then change the posture; for the
    retract the reverse (the same waypoints either way, the turn made in the turn posture).
    Moves of zero length are left out; when all are (the stand-off pose is ``home`` itself),
    the one direct move is kept so that the segment list stays the same shape.
    With a ``guard`` (and the inward ``normal`` at the stand-off's foot), a transit that would
    come too near the part is lifted along the normal first
    (:func:`pipescan.planning.transit.clear_transit`).
    """

    def plain(
        a: FloatArray, b: FloatArray, posture: FloatArray | None = None
    ) -> list[MotionProfile]:
        # a -> the turn posture at a's azimuth -> turned to b's azimuth -> b; with the home
        # posture, one of the first two moves is of zero length and left out
        held = home[1:] if posture is None else np.asarray(posture, dtype=float)
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        waypoints = [a, np.concatenate([[a[0]], held]), np.concatenate([[b[0]], held]), b]
        moves = [
            joint_move(p, r, *limits)
            for p, r in zip(waypoints[:-1], waypoints[1:], strict=True)
            if np.max(np.abs(r - p)) > 1e-12
        ]
        return moves or [joint_move(waypoints[0], waypoints[-1], *limits)]

    return clear_transit(plain, np.asarray(q_from, dtype=float), np.asarray(q_to, dtype=float),
                         approach=theta1_first, guard=guard, normal=normal,
                         limits=limits)  # fmt: skip


def _theta1_turn_offset(
    manipulator: Manipulator, segments: Sequence[PathSegment], theta1_start: float
) -> float:
    """The multiple of ``2 pi`` to add to the scan's starting ``theta1`` so that it fits the limits.

    The scan's ``theta1`` trace is estimated from a few points per segment (unwrapped in time
    order). Of the shifts ``2 pi k`` that keep the whole trace inside the ``theta1`` position
    limits, the one nearest ``k = 0`` is taken; when none fits, ``0`` (the checks then report
    the violation).
    """
    pts = np.concatenate([seg.curve.point(np.linspace(*seg.curve.interval, 9)) for seg in segments])
    trace = np.unwrap(manipulator.arm_azimuth(pts))
    trace += theta1_start - trace[0]
    lo, hi = float(trace.min()), float(trace.max())
    t_min = float(manipulator.limits.position_min[0])
    t_max = float(manipulator.limits.position_max[0])
    for k in sorted(range(-3, 4), key=abs):
        shift = 2.0 * np.pi * k
        if t_min <= lo + shift and hi + shift <= t_max:
            return shift
    return 0.0


def time_path(
    manipulator: Manipulator,
    curve: Curve,
    length: float,
    surface: Surface,
    motion: MotionSpec,
    *,
    fixed_phi: float | None = None,
    speed_cap: float | None = None,
) -> tuple[MotionProfile, tuple[Slowdown, ...]]:
    """The profile of a Cartesian piece: the motion limits, capped and scaled where needed.

    With ``speed_cap`` [m/s] below ``MotionSpec.speed``, the speed limit is the cap (a
    ``data_rate`` slowdown, if the profile at the motion limits would have gone faster). Then
    the limits are lowered to what the joints allow along ``curve``: of the time-scaled limits
    (:func:`~pipescan.planning.speed_limit.speed_factor`) and the speed-first limits
    (:func:`~pipescan.planning.speed_limit.path_limits`), those of the shorter profile (a
    slowdown naming the joint and the quantity that bind first). A slowdown's factor is the
    duration before it over the duration after it.

    Parameters
    ----------
    manipulator : Manipulator
    curve : Curve
    length : float
        Its arc length [m].
    surface : Surface
        For the orientation rule along the curve.
    motion : MotionSpec
        The path limits.
    fixed_phi : float, optional
        ``phi`` [rad] held along the curve (touch-down, lift-off).
    speed_cap : float, optional
        The acquisition's speed cap [m/s] (sweeps and simple paths only).

    Returns
    -------
    profile : MotionProfile
    slowdowns : tuple of Slowdown
        In the order applied: the data rate, then the joints.
    """
    v, a, j = motion.speed, motion.acceleration, motion.jerk
    out: list[Slowdown] = []
    profile = path_profile(length, v, a, j)
    if speed_cap is not None and speed_cap < v:
        if float(profile.extrema()["max_abs_velocity"][0]) > speed_cap:
            capped = path_profile(length, speed_cap, a, j)
            out.append(Slowdown(Quantity.DATA_RATE, profile.duration / capped.duration))
            v, profile = speed_cap, capped
    if length > 0.0:
        derivatives = joint_path_derivatives(manipulator, curve, surface, fixed_phi=fixed_phi)
        allowed = path_limits(derivatives, _limits(manipulator), v, a, j)
        if allowed is not None:  # the shorter of the time-scaled profile and the speed-first
            k = allowed.limiting.factor
            slowed = min((path_profile(length, k * v, k * k * a, k**3 * j),
                          path_profile(length, allowed.speed, allowed.acceleration, allowed.jerk)),
                         key=lambda p: p.duration)  # fmt: skip
            out.append(dataclasses.replace(allowed.limiting,
                                           factor=profile.duration / slowed.duration))  # fmt: skip
            profile = slowed
    return profile, tuple(out)


def plan_timeline(
    manipulator: Manipulator,
    segments: Sequence[PathSegment],
    motion: MotionSpec,
    guard: TransitGuard | None = None,
    *,
    speed_cap: float | None = None,
) -> Timeline:
    """Time every piece of a scan but the retract (the approach lifted clear of the part when
    a ``guard`` says it must be).

    Every Cartesian piece is timed by :func:`time_path`; ``speed_cap`` [m/s], the
    acquisition's, holds the sweeps and simple paths.

    Raises
    ------
    InputError
        No segments.
    UnreachableError, SingularityError
        A stand-off pose the manipulator cannot reach regularly.
    """
    if not segments:
        raise InputError("scan: the scan path has no segments")
    home = np.asarray(motion.home, dtype=float)
    limits = _limits(manipulator)

    first, last = segments[0], segments[-1]
    p_first = first.curve.point(first.curve.interval[0])
    n_first = first.surface.inward_normal(p_first)
    p_last = last.curve.point(last.curve.interval[1])
    n_last = last.surface.inward_normal(p_last)
    phi_first = float(orientation_from_normal(manipulator, p_first, n_first))
    standoff_x = np.append(p_first - motion.standoff * n_first, phi_first)
    q_standoff = np.asarray(manipulator.inverse(standoff_x, near=home), dtype=float)
    q_standoff[0] += _theta1_turn_offset(manipulator, segments, float(q_standoff[0]))
    phi_standoff = float(manipulator.forward(q_standoff)[3])  # phi_first + 2 pi k, near home

    phi_last = float(orientation_from_normal(manipulator, p_last, n_last))
    touch = Line(standoff_x[:3], p_first)
    lift = Line(p_last, p_last - motion.standoff * n_last)
    approach = _transit_moves(home, q_standoff, home, theta1_first=True, limits=limits,
                              guard=guard, normal=n_first)  # fmt: skip
    pieces: list[Piece] = [JointPiece(SegmentKind.APPROACH, m) for m in approach]
    profile, slow = time_path(manipulator, touch, touch.length, first.surface, motion,
                              fixed_phi=phi_first)  # fmt: skip
    pieces.append(CartesianPiece(SegmentKind.APPROACH, touch, touch.length, first.surface,
                                 profile, fixed_normal=n_first, slowdowns=slow))  # fmt: skip
    for seg in segments:
        length = float(seg.length)
        cap = speed_cap if seg.kind in RECORDING_KINDS else None
        profile, slow = time_path(manipulator, seg.curve, length, seg.surface, motion,
                                  speed_cap=cap)  # fmt: skip
        pieces.append(CartesianPiece(seg.kind, seg.curve, length, seg.surface, profile,
                                     coordinates=seg.coordinates, slowdowns=slow))  # fmt: skip
    profile, slow = time_path(manipulator, lift, lift.length, last.surface, motion,
                              fixed_phi=phi_last)  # fmt: skip
    pieces.append(CartesianPiece(SegmentKind.RETRACT, lift, lift.length, last.surface,
                                 profile, fixed_normal=n_last, slowdowns=slow))  # fmt: skip
    starts = np.concatenate([[0.0], np.cumsum([p.duration for p in pieces])])
    return Timeline(tuple(pieces), starts, home, phi_standoff, limits, motion.sample_time)


def retract_pieces(
    timeline: Timeline, q_end: FloatArray, guard: TransitGuard | None = None
) -> tuple[JointPiece, ...]:
    """The retract moves from the lift-off's end configuration ``q_end`` back to ``home``
    (lifted clear of the part first when a ``guard`` says it must be)."""
    lift = timeline.pieces[-1]
    normal = lift.fixed_normal if isinstance(lift, CartesianPiece) else None
    moves = _transit_moves(q_end, timeline.home, timeline.home, theta1_first=False,
                           limits=timeline.limits, guard=guard, normal=normal)  # fmt: skip
    return tuple(JointPiece(SegmentKind.RETRACT, m) for m in moves)


def pause_piece(home: FloatArray, duration: float) -> JointPiece:
    """A pause of ``duration`` [s] at rest at ``home``: a joint-space piece that does not move.

    Its profile holds every joint at ``home`` (zero rates) over ``[0, duration]``.
    """
    q = np.asarray(home, dtype=float)
    zeros = np.zeros((q.shape[0], 1))
    hold = MotionProfile(float(duration), q, q, zeros, zeros, q[:, None], zeros, zeros)
    return JointPiece(SegmentKind.PAUSE, hold)


def grid_range(start: float, end: float, sample_time: float, *, last: bool) -> tuple[int, int]:
    """Grid indices ``k0 <= k < k1`` of the samples ``k T_S`` in ``[start, end)``.

    The plan's last segment (``last``) also takes the first sample at or after ``end``.
    """
    k0 = int(np.ceil(start / sample_time - 1e-9))
    k1 = int(np.ceil(end / sample_time - 1e-9)) + (1 if last else 0)
    return k0, max(k0, k1)


def check_every_segment_sampled(
    timings: Sequence[SegmentTiming], sample_time: float, *, complete: bool = True
) -> None:
    """Refuse a sample time so long that a segment falls between two grid points.

    Such a segment would be missing from the files and from every check, so the plan could pass
    checks that were never made. ``complete``: ``timings`` ends with the plan's last segment
    (which also takes the first sample at or after its end); else more segments follow.

    Raises
    ------
    ParameterError
        ``MotionSpec.sample_time``, naming how many segments get no sample and the first.
    """
    n = len(timings)
    missing = [
        i
        for i, tm in enumerate(timings)
        if np.subtract(
            *grid_range(
                tm.start, tm.start + tm.duration, sample_time, last=complete and i == n - 1
            )[::-1]
        )
        == 0  # fmt: skip
    ]
    if missing:
        k = missing[0]
        length = timings[k].length
        along = "" if length is None else f", {length:.6g} m"
        raise ParameterError(
            "MotionSpec", "sample_time", sample_time,
            f"must be short enough that every segment gets a sample; {len(missing)} of {n} get "
            f"none, the first segment {k} ({timings[k].kind.value}, "
            f"{timings[k].duration:.6g} s{along} long): a shorter sample time, or a scan "
            "without so short a segment (ScanSpec.span, ScanSpec.spacing)",
        )  # fmt: skip
