"""The timed trajectory of a scan: task and joint samples on one global time grid.

A scan path (the ordered :class:`~pipescan.planning.segments.PathSegment` tuple of
:func:`pipescan.planning.scan.build_scan`) becomes a trajectory in five parts, each run from rest to
rest:

1. approach: a joint-space move from ``home`` to the stand-off configuration, the inverse of the
   pose ``standoff`` metres off the surface along the outward normal above the first path point,
   with ``phi`` from the orientation rule at that point;
2. touch-down: a straight line along the normal onto the first path point (``phi`` constant);
3. the scan's path segments, in order;
4. lift-off: the straight line back up the normal at the last path point;
5. retract: a joint-space move back to ``home``.

Path segments (including touch-down and lift-off) are timed by a 1-D jerk-limited profile of
their arc length ``s(t)``; ``u(s)`` comes from the exact arc-length inversion, and the task
trajectory from the path derivatives (paper eq. 22). The joint trajectory follows from the
inverse geometric and instantaneous models. Joint-space moves are timed by a 4-DoF
time-synchronized profile; their task samples come from the direct models.

All samples lie on the grid ``t = k T_S``; a sample belongs to the segment running at its time;
the last sample is at or just after the end, at rest at ``home``.

References
----------
Paper eq. 22 (``udot``, ``uddot`` from the path profile); ``spec/WELDS.md`` "From path to
trajectory" and the orientation rule.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import InputError
from pipescan.geometry.arclength import ArcLengthMethod, parameter_at_arc_length
from pipescan.geometry.curves import Curve, Line
from pipescan.kinematics.manipulator import Manipulator
from pipescan.planning.motion_spec import MotionSpec
from pipescan.planning.profile import MotionProfile, joint_move, path_profile
from pipescan.planning.samples import KIND_CODES, SAMPLE_FIELDS, SampleBlock
from pipescan.planning.segments import PathSegment, SegmentKind, Surface, WeldCoordinates

__all__ = [
    "KIND_CODES",
    "MAX_SAMPLES",
    "Trajectory",
    "build_trajectory",
    "orientation_from_normal",
    "tilt_angle",
]

MAX_SAMPLES = 5_000_000
"""Most samples a trajectory may have (about 1.2 GB of arrays and 2 GB of CSV): a plan that
would need more is refused before it is sampled, naming ``motion.sample_time``."""

FloatArray = NDArray[np.float64]


_TWO_PI = 2.0 * np.pi
# Step of the 5-point stencil for dphi/du and d2phi/du2, relative to the parameter range.
_STENCIL_REL_STEP = 1e-3


def orientation_from_normal(
    manipulator: Manipulator, points: ArrayLike, normals: ArrayLike
) -> FloatArray:
    """The orientation rule: ``phi = atan2(-n_z, n_r)`` in the arm plane of each point.

    Parameters
    ----------
    manipulator : Manipulator
    points : array_like, shape (..., 3) [m]
        Transducer points.
    normals : array_like, shape (..., 3)
        Inward unit surface normals at the points.

    Returns
    -------
    phi : ndarray, shape (...) [rad], in ``[-pi, pi]`` (wrapped).

    References
    ----------
    ``spec/WELDS.md``, probe orientation: ``n_r`` along ``Rz(theta1) x0``, ``theta1`` the inverse
    model's azimuth of the point.
    """
    n = np.asarray(normals, dtype=float)
    theta1 = manipulator.arm_azimuth(points)
    n_r = n[..., 0] * np.cos(theta1) + n[..., 1] * np.sin(theta1)
    return np.arctan2(-n[..., 2], n_r)


def tilt_angle(axis: ArrayLike, normals: ArrayLike) -> FloatArray:
    """Angle between the transducer axis ``x_e`` and the inward normal ``n`` [rad].

    Parameters
    ----------
    axis, normals : array_like, shape (..., 3)
        Unit vectors.

    Returns
    -------
    ndarray, shape (...) [rad], in ``[0, pi]`` (``atan2`` of the cross and dot products).
    """
    a = np.asarray(axis, dtype=float)
    n = np.asarray(normals, dtype=float)
    return np.arctan2(np.linalg.norm(np.cross(a, n), axis=-1), np.sum(a * n, axis=-1))


@dataclass(frozen=True)
class Trajectory:
    """A sampled scan trajectory (all arrays read-only).

    Attributes
    ----------
    t : ndarray, shape (n,) [s]
        ``k T_S``, strictly increasing.
    segment : ndarray of int, shape (n,)
        Segment index of each sample, from 0 in time order.
    kind : ndarray of int, shape (n,)
        Kind code of each sample: the index of its :class:`SegmentKind` in :data:`KIND_CODES`.
    kinds : tuple of SegmentKind
        Kind of each segment.
    s : ndarray, shape (n,) [m]
        Distance the transducer point has travelled within the segment.
    x, dx, ddx : ndarray, shape (n, 4) [m, m, m, rad] and rates
        Task trajectory ``X, Y, Z, phi`` (``phi`` unwrapped) and its derivatives.
    q, dq, ddq : ndarray, shape (n, 4) [rad, rad, m, rad] and rates
        Joint trajectory (revolute joints unwrapped).
    u, v : ndarray, shape (n,) [m]
        Weld coordinates of scan samples; NaN for approach and retract samples.
    tilt : ndarray, shape (n,) [rad]
        Angle between the transducer axis and the inward surface normal, for scan, touch-down
        and lift-off samples (NaN during the joint-space moves).
    segment_start, segment_duration : ndarray, shape (m,) [s]
        Start time and duration of each segment.
    segment_length : ndarray, shape (m,) [m]
        Path length of each segment (NaN for joint-space moves).
    sample_time : float
        ``T_S`` [s].
    """

    t: FloatArray
    segment: NDArray[np.int64]
    kind: NDArray[np.int64]
    kinds: tuple[SegmentKind, ...]
    s: FloatArray
    x: FloatArray
    dx: FloatArray
    ddx: FloatArray
    q: FloatArray
    dq: FloatArray
    ddq: FloatArray
    u: FloatArray
    v: FloatArray
    tilt: FloatArray
    segment_start: FloatArray
    segment_duration: FloatArray
    segment_length: FloatArray
    sample_time: float

    def __post_init__(self) -> None:
        for name in (
            "t", "segment", "kind", "s", "x", "dx", "ddx", "q", "dq", "ddq", "u", "v",
            "tilt", "segment_start", "segment_duration", "segment_length",
        ):  # fmt: skip
            arr = getattr(self, name)
            if arr.flags.writeable:
                arr = arr.view()
                arr.setflags(write=False)
                object.__setattr__(self, name, arr)

    def __len__(self) -> int:
        return int(self.t.shape[0])

    @property
    def duration(self) -> float:
        """Total duration of the motion, sum of the segment durations [s]."""
        return float(self.segment_start[-1] + self.segment_duration[-1])

    @property
    def segments(self) -> int:
        """Number of segments."""
        return len(self.kinds)

    def segment_kind(self, i: int) -> SegmentKind:
        """Kind of segment ``i``."""
        return self.kinds[i]

    def blocks(self, rows: int = 65536) -> Iterator[SampleBlock]:
        """The samples as consecutive blocks of at most ``rows`` samples (views, no copies)."""
        n = len(self)
        for a in range(0, n, rows):
            sl = slice(a, min(n, a + rows))
            yield SampleBlock(a, **{name: getattr(self, name)[sl] for name in SAMPLE_FIELDS})


# --------------------------------------------------------------------------------------------
# building
# --------------------------------------------------------------------------------------------
@dataclass
class _Samples:
    """Samples of one segment plus its exact end state (for continuity)."""

    s: FloatArray
    x: FloatArray
    dx: FloatArray
    ddx: FloatArray
    q: FloatArray
    dq: FloatArray
    ddq: FloatArray
    u: FloatArray
    v: FloatArray
    tilt: FloatArray
    q_end: FloatArray
    phi_end: float


@dataclass(frozen=True)
class _CartesianPiece:
    kind: SegmentKind
    curve: Curve
    length: float
    surface: Surface
    profile: MotionProfile
    coordinates: WeldCoordinates | None = None  # None for touch-down / lift-off
    # Touch-down and lift-off lines: the normal they run along (for the tilt); phi is held.
    fixed_normal: FloatArray | None = None


def _stencil_weights() -> FloatArray:
    """Weights of 5-point stencils for f' and f'' with offsets ``(j + k) h``, ``j = -2..2``.

    Shape ``(5 shifts k = -2..2, 2 derivatives, 5 points)``; ``k = 0`` is the central stencil,
    the others lean inwards at the ends of an interval. Solved from the Taylor conditions.
    """
    out = np.empty((5, 2, 5))
    for i, k in enumerate(range(-2, 3)):
        x = np.arange(-2, 3) + k
        vander = np.vander(x, 5, increasing=True).T  # rows: x^0 .. x^4
        for d, rhs in enumerate(([0, 1, 0, 0, 0], [0, 0, 2, 0, 0])):
            out[i, d] = np.linalg.solve(vander, np.asarray(rhs, dtype=float))
    return out


_STENCIL = _stencil_weights()


def _stencil_phi(
    manipulator: Manipulator, piece: _CartesianPiece, u: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``phi(u)`` (wrapped) and ``dphi/du``, ``d2phi/du2`` by 5-point stencils in ``u``.

    The step is ``1e-3`` of the parameter range; every stencil point lies inside the
    curve's interval (central stencils, leaning inwards within two steps of an end).
    """
    u0, u1 = piece.curve.interval
    h = _STENCIL_REL_STEP * (u1 - u0)
    k_lo = np.ceil((u0 - u) / h - 1e-9) + 2.0
    k_hi = np.floor((u1 - u) / h + 1e-9) - 2.0
    shift = np.clip(0.0, k_lo, k_hi).astype(int)
    shift = np.clip(shift, -2, 2)
    offsets = np.arange(-2, 3)[:, None] + shift[None, :]  # (5, n) in steps
    uu = np.clip(u[None, :] + offsets * h, u0, u1)
    pts = piece.curve.point(uu)
    phi = orientation_from_normal(manipulator, pts, piece.surface.inward_normal(pts))
    centre_row = -offsets[0]  # the row whose offset is 0 (one per sample)
    cols = np.arange(u.shape[0])
    centre = phi[centre_row, cols]
    d = np.angle(np.exp(1j * (phi - centre)))  # differences wrapped to (-pi, pi]
    w = _STENCIL[shift + 2]  # (n, 2, 5)
    phi_u = np.einsum("nj,jn->n", w[:, 0], d) / h
    phi_uu = np.einsum("nj,jn->n", w[:, 1], d) / (h * h)
    return centre, phi_u, phi_uu


def _phi_rates(
    manipulator: Manipulator,
    pos: FloatArray,
    d1: FloatArray,
    d2: FloatArray,
    n: FloatArray,
    n1: FloatArray,
    n2: FloatArray,
) -> tuple[FloatArray, FloatArray]:
    """``dphi/du`` and ``d2phi/du2`` of the orientation rule, analytic (chain rule).

    ``phi = atan2(B, A)`` with ``A = n . e_r(theta1)``, ``B = -n_z``; the arm azimuth is
    ``theta1 = atan2(Y, X) - atan2(zk, V)``, ``V = sqrt(X^2 + Y^2 - zk^2)``. ``pos, d1, d2`` are
    the curve's point and derivatives, ``n, n1, n2`` the inward normal and its derivatives along
    the curve, all shape ``(n, 3)``.
    """
    zk = manipulator.design.zk
    x, y, x1, y1, x2, y2 = pos[:, 0], pos[:, 1], d1[:, 0], d1[:, 1], d2[:, 0], d2[:, 1]
    rho2 = x * x + y * y
    cross, dot = x * y1 - y * x1, x * x1 + y * y1
    psi1 = cross / rho2
    psi2 = ((x * y2 - y * x2) * rho2 - 2.0 * cross * dot) / (rho2 * rho2)
    v = np.sqrt(rho2 - zk * zk)
    v1 = dot / v
    v2 = (x1 * x1 + y1 * y1 + x * x2 + y * y2 - v1 * v1) / v
    th1 = psi1 + zk * v1 / rho2
    th2 = psi2 + zk * (v2 * rho2 - 2.0 * v1 * dot) / (rho2 * rho2)
    theta1 = manipulator.arm_azimuth(pos)
    c1, s1 = np.cos(theta1), np.sin(theta1)
    a = n[:, 0] * c1 + n[:, 1] * s1
    n_t = -n[:, 0] * s1 + n[:, 1] * c1
    n1_t = -n1[:, 0] * s1 + n1[:, 1] * c1
    a1 = n1[:, 0] * c1 + n1[:, 1] * s1 + th1 * n_t
    a2 = n2[:, 0] * c1 + n2[:, 1] * s1 + 2.0 * th1 * n1_t + th2 * n_t - th1 * th1 * a
    b, b1, b2 = -n[:, 2], -n1[:, 2], -n2[:, 2]
    den = a * a + b * b
    num = a * b1 - b * a1
    phi1 = num / den
    phi2 = ((a * b2 - b * a2) * den - 2.0 * num * (a * a1 + b * b1)) / (den * den)
    return phi1, phi2


def _sample_cartesian(
    manipulator: Manipulator,
    piece: _CartesianPiece,
    tau: FloatArray,
    q_prev: FloatArray,
    phi_prev: float,
) -> _Samples:
    """Sample a path segment at local times ``tau`` (plus its end), continuing from ``q_prev``
    and ``phi_prev`` (held constant along touch-down and lift-off lines)."""
    taus = np.append(tau, piece.profile.duration)  # the last row is the exact end
    p, vel, acc, _ = piece.profile.evaluate(taus)
    s = np.clip(p[:, 0], 0.0, piece.length)
    sdot, sddot = vel[:, 0], acc[:, 0]
    u_start = piece.curve.interval[0]
    u = parameter_at_arc_length(piece.curve, u_start, s, method=ArcLengthMethod.EXACT)
    u = np.clip(u, *piece.curve.interval)
    pos = piece.curve.point(u)
    d1 = piece.curve.d1(u)
    d2 = piece.curve.d2(u)
    speed = np.linalg.norm(d1, axis=-1)
    udot = sdot / speed
    uddot = (sddot - np.sum(d1 * d2, axis=-1) * udot**2 / speed) / speed  # paper eq. 22
    n = len(taus)
    x = np.empty((n, 4))
    dx = np.empty((n, 4))
    ddx = np.empty((n, 4))
    x[:, :3] = pos
    dx[:, :3] = d1 * udot[:, None]
    ddx[:, :3] = d2 * (udot**2)[:, None] + d1 * uddot[:, None]
    if piece.fixed_normal is not None:
        x[:, 3] = phi_prev
        dx[:, 3] = 0.0
        ddx[:, 3] = 0.0
    else:
        normal_rates = getattr(piece.surface, "inward_normal_derivatives", None)
        if normal_rates is not None:
            normals, n1, n2 = normal_rates(pos, d1, d2)
            phi = orientation_from_normal(manipulator, pos, normals)
            phi_u, phi_uu = _phi_rates(manipulator, pos, d1, d2, normals, n1, n2)
        else:
            phi, phi_u, phi_uu = _stencil_phi(manipulator, piece, u)
        phi = np.unwrap(phi)
        phi += _TWO_PI * np.round((phi_prev - phi[0]) / _TWO_PI)
        x[:, 3] = phi
        dx[:, 3] = phi_u * udot
        ddx[:, 3] = phi_uu * udot**2 + phi_u * uddot
    q = manipulator.inverse_path(x, start=q_prev)
    dq = manipulator.joint_velocity(q, dx)
    ddq = manipulator.joint_acceleration(q, dq, dx, ddx)
    normals = (
        np.broadcast_to(piece.fixed_normal, pos.shape)
        if piece.fixed_normal is not None
        else piece.surface.inward_normal(pos)
    )
    tilt = tilt_angle(manipulator.transducer_axis(q), normals)
    if piece.coordinates is not None:
        wu, wv = piece.coordinates(u[:-1], travelled=s[:-1])
        wu = np.asarray(wu, dtype=float)
        wv = np.asarray(wv, dtype=float)
    else:
        wu = wv = np.full(n - 1, np.nan)
    return _Samples(
        s=s[:-1],
        x=x[:-1],
        dx=dx[:-1],
        ddx=ddx[:-1],
        q=q[:-1],
        dq=dq[:-1],
        ddq=ddq[:-1],
        u=wu,
        v=wv,
        tilt=tilt[:-1],
        q_end=q[-1],
        phi_end=float(x[-1, 3]),
    )


def _sample_joint_move(
    manipulator: Manipulator, profile: MotionProfile, tau: FloatArray
) -> _Samples:
    """Sample a joint-space move at local times ``tau``; task samples from the direct models."""
    q, dq, ddq, _ = profile.evaluate(tau)
    x = manipulator.forward(q)
    dx = manipulator.task_velocity(q, dq)
    ddx = manipulator.task_acceleration(q, dq, ddq)
    # distance travelled: trapezoidal integral of the point's speed from rest at tau = 0
    speed = np.linalg.norm(dx[:, :3], axis=-1)
    times = np.concatenate([[0.0], tau])
    speeds = np.concatenate([[0.0], speed])
    s = np.cumsum(0.5 * (speeds[1:] + speeds[:-1]) * np.diff(times))
    nan = np.full(len(tau), np.nan)
    return _Samples(
        s=s, x=x, dx=dx, ddx=ddx, q=q, dq=dq, ddq=ddq, u=nan, v=nan.copy(), tilt=nan.copy(),
        q_end=profile.target, phi_end=float(manipulator.forward(profile.target)[3]),
    )  # fmt: skip


def _limits(manipulator: Manipulator) -> tuple[FloatArray, FloatArray, FloatArray]:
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
    limits: tuple[FloatArray, FloatArray, FloatArray],
) -> list[MotionProfile]:
    """The joint-space moves between ``home`` and a stand-off configuration, clear of the pipes.

    ``theta1`` turns alone while the arm holds the home posture (``theta2, d3, theta4`` of
    ``home``, which parks the probe clear of the work), and the posture changes at a fixed
    azimuth: for the approach (``theta1_first``) turn first, then change the posture; for the
    retract the reverse. Moves of zero length are left out; when both are (the stand-off pose is
    ``home`` itself), the one direct move is kept so that the segment list stays the same shape.
    """
    if theta1_first:
        via = np.concatenate([[q_to[0]], home[1:]])
    else:
        via = np.concatenate([[q_from[0]], home[1:]])
    waypoints = [np.asarray(q_from, dtype=float), via, np.asarray(q_to, dtype=float)]
    moves = [
        joint_move(a, b, *limits)
        for a, b in zip(waypoints[:-1], waypoints[1:], strict=True)
        if np.max(np.abs(b - a)) > 1e-12
    ]
    return moves or [joint_move(waypoints[0], waypoints[-1], *limits)]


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


def build_trajectory(
    manipulator: Manipulator,
    segments: Sequence[PathSegment],
    motion: MotionSpec,
    *,
    progress: Callable[[int, int], None] | None = None,
) -> Trajectory:
    """Time a scan path and sample it, with approach and retract, on the global grid.

    Parameters
    ----------
    manipulator : Manipulator
        Kinematics and joint limits (the joint-space moves use the joint limits).
    segments : sequence of PathSegment
        The scan path in time order, consecutive segments meeting end to start.
    motion : MotionSpec
        Path limits, sample time, home configuration and stand-off distance.
    progress : callable (done, total), optional
        Called after each segment is sampled.

    Returns
    -------
    Trajectory

    Raises
    ------
    InputError
        No segments.
    UnreachableError, SingularityError
        A path or stand-off pose the manipulator cannot reach regularly.
    """
    if not segments:
        raise InputError("scan: the scan path has no segments")
    home = np.asarray(motion.home, dtype=float)
    vel, acc, jrk = _limits(manipulator)

    def timed(length: float) -> MotionProfile:
        return path_profile(length, motion.speed, motion.acceleration, motion.jerk)

    # -- the stand-off pose above the first point, and the touch-down / lift-off lines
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

    touch = Line(standoff_x[:3], p_first)
    lift = Line(p_last, p_last - motion.standoff * n_last)
    approach = _transit_moves(home, q_standoff, home, theta1_first=True, limits=(vel, acc, jrk))
    pieces: list[_CartesianPiece | MotionProfile] = list(approach)
    pieces.append(
        _CartesianPiece(
            SegmentKind.APPROACH, touch, touch.length, first.surface, timed(touch.length),
            fixed_normal=n_first,
        )
    )  # fmt: skip
    for seg in segments:
        pieces.append(
            _CartesianPiece(
                seg.kind, seg.curve, float(seg.length), seg.surface, timed(float(seg.length)),
                coordinates=seg.coordinates,
            )
        )  # fmt: skip
    pieces.append(
        _CartesianPiece(
            SegmentKind.RETRACT, lift, lift.length, last.surface, timed(lift.length),
            fixed_normal=n_last,
        )
    )  # fmt: skip
    kinds = [SegmentKind.APPROACH] * len(approach)
    kinds += [p.kind for p in pieces if isinstance(p, _CartesianPiece)]
    n_seg = len(pieces) + 2  # the retract joint moves are timed once the lift-off end is known

    # -- the global grid needs every duration; the retract's depends on the lift-off end pose,
    #    so the Cartesian pieces are sampled first on the grid of the known start times.
    ts = motion.sample_time
    durations = [p.duration if isinstance(p, MotionProfile) else p.profile.duration for p in pieces]
    starts = np.concatenate([[0.0], np.cumsum(durations)])  # start of each piece + retract
    expected = starts[-1] / ts  # samples before the retract move (bounded like the approach)
    if not expected <= MAX_SAMPLES:
        raise InputError(
            f"motion.sample_time = {ts!r} s: the plan lasts {starts[-1]:.6g} s, which would take "
            f"{expected:.3g} samples (more than {MAX_SAMPLES}); raise motion.sample_time or the "
            "path limits motion.speed, motion.acceleration, motion.jerk"
        )

    def grid_index(time: float) -> int:  # first grid index at or after ``time``
        return int(np.ceil(time / ts - 1e-9))

    def local_times(start: float, end: float, is_last: bool) -> FloatArray:
        # samples k T_S in [start, end); the last segment also takes the first one >= end
        k0 = grid_index(start)
        k1 = grid_index(end) + (1 if is_last else 0)
        return np.asarray(np.arange(k0, max(k0, k1)) * ts - start, dtype=np.float64)

    results: list[_Samples] = []
    q_prev = home
    phi_prev = phi_standoff
    for i, piece in enumerate(pieces):
        tau = local_times(float(starts[i]), float(starts[i + 1]), False)
        if isinstance(piece, MotionProfile):
            smp = _sample_joint_move(manipulator, piece, tau)
        else:
            smp = _sample_cartesian(manipulator, piece, tau, q_prev, phi_prev)
        results.append(smp)
        q_prev, phi_prev = smp.q_end, smp.phi_end
        if progress is not None:
            progress(i + 1, n_seg)
    retract = _transit_moves(q_prev, home, home, theta1_first=False, limits=(vel, acc, jrk))
    retract_starts = starts[-1] + np.concatenate([[0.0], np.cumsum([m.duration for m in retract])])
    for j, move in enumerate(retract):
        last_move = j == len(retract) - 1
        tau = local_times(float(retract_starts[j]), float(retract_starts[j + 1]), last_move)
        results.append(_sample_joint_move(manipulator, move, tau))
        durations.append(move.duration)
        kinds.append(SegmentKind.RETRACT)
    starts = np.concatenate([starts[:-1], retract_starts])
    n_seg = len(kinds)
    if progress is not None:
        progress(n_seg, n_seg)

    counts = [len(r.s) for r in results]
    seg_index = np.repeat(np.arange(n_seg), counts)
    codes = np.array([KIND_CODES.index(k) for k in kinds], dtype=np.int64)
    t = np.arange(int(sum(counts)), dtype=np.float64) * ts
    lengths = np.array(
        [p.length if isinstance(p, _CartesianPiece) else np.nan for p in pieces]
        + [np.nan] * len(retract)
    )

    def cat(name: str) -> FloatArray:
        return np.concatenate([getattr(r, name) for r in results])

    return Trajectory(
        t=t,
        segment=seg_index.astype(np.int64),
        kind=codes[seg_index],
        kinds=tuple(kinds),
        s=cat("s"),
        x=cat("x"),
        dx=cat("dx"),
        ddx=cat("ddx"),
        q=cat("q"),
        dq=cat("dq"),
        ddq=cat("ddq"),
        u=cat("u"),
        v=cat("v"),
        tilt=cat("tilt"),
        segment_start=starts[:n_seg].copy(),
        segment_duration=np.array(durations),
        segment_length=lengths,
        sample_time=ts,
    )
