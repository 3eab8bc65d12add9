"""Sampling the timeline on the plan's global grid ``t = k T_S``, in bounded blocks.

The passes of a plan (one per side) are sampled one after the other on the one grid, each with
its pause at home before it; every sample carries its segment's kind and its pass's side.

Path segments: ``s(t)`` from the jerk-limited profile, ``u(s)`` from the exact arc-length
inversion, the task trajectory from the path derivatives (paper eq. 22: ``udot = sdot / |Phi'|``,
``uddot = (sddot - (Phi' . Phi'') udot^2 / |Phi'|) / |Phi'|``), ``phi`` and its rates from the
orientation rule, the joint trajectory from the inverse geometric and instantaneous models.
Joint-space moves: the joint profile, the task samples from the direct models.

A long piece is cut into chunks; each chunk continues from the previous one's last sample
(the unwrapped ``phi`` and the joint angles), so the samples do not depend on the cut.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from pipescan.errors import InputError, ParameterError
from pipescan.geometry.arclength import ArcLengthMethod, parameter_at_arc_length
from pipescan.kinematics.manipulator import Manipulator
from pipescan.planning.motion_spec import MotionSpec
from pipescan.planning.orientation import orientation_from_normal, orientation_rates, tilt_angle
from pipescan.planning.passes import PassSpec
from pipescan.planning.samples import KIND_CODES, SIDE_CODES, SampleBlock, SegmentTiming
from pipescan.planning.timeline import (
    CartesianPiece,
    JointPiece,
    Piece,
    Timeline,
    check_every_segment_sampled,
    grid_range,
    pause_piece,
    plan_timeline,
    retract_pieces,
)
from pipescan.planning.transit import TransitGuard

__all__ = ["BLOCK_ROWS", "SampleBudget", "TrajectoryStream"]

FloatArray = NDArray[np.float64]
_TWO_PI = 2.0 * np.pi

#: Samples per block (the last block of a plan may be shorter).
BLOCK_ROWS = 16384


@dataclass(frozen=True)
class SampleBudget:
    """The most samples a plan may take, and why (a resource it must fit in).

    Attributes
    ----------
    samples : int
    reason : str
        What bounds it, completing "more than the N samples ..." (``"that fit in memory"``).
    """

    samples: int
    reason: str

    def check(self, duration: float, sample_time: float, path_length: float) -> None:
        """Refuse a plan of ``duration`` [s] whose samples would not fit.

        ``path_length`` [m], the scan path's, is named in the message: a path far longer than
        the weld is the sign of a length given in the wrong unit.

        Raises
        ------
        ParameterError
            ``MotionSpec.sample_time``, naming the duration, the count and the budget.
        """
        expected = duration / sample_time
        if expected <= self.samples:
            return
        raise ParameterError(
            "MotionSpec", "sample_time", sample_time,
            f"the plan lasts {duration:.6g} s (a scan path of {path_length:.6g} m), which would "
            f"take {expected:.3g} samples, more than the {self.samples:.3g} samples "
            f"{self.reason}; check that the scan's lengths are in metres (ScanSpec.sweep_length, "
            "ScanSpec.spacing, ScanSpec.offset), else raise MotionSpec.sample_time or the path "
            "limits MotionSpec.speed, MotionSpec.acceleration, MotionSpec.jerk",
        )  # fmt: skip


@dataclass
class _Samples:
    """Samples of one chunk of a piece (``s, x, ... tilt``), per-sample arrays."""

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


@dataclass
class _State:
    """Where the previous chunk left the manipulator (for continuity across chunks)."""

    q: FloatArray
    phi: float
    s: float = 0.0  # distance travelled within the current joint-space move
    tau: float = 0.0  # local time of the last sample of the current joint-space move
    speed: float = 0.0  # point speed there


def _task_phi(
    manipulator: Manipulator, piece: CartesianPiece, pos: FloatArray, d1: FloatArray,
    d2: FloatArray, phi_prev: float,
) -> tuple[FloatArray, FloatArray, FloatArray]:  # fmt: skip
    """``phi`` (unwrapped, continuing from ``phi_prev``), ``dphi/du`` and ``d2phi/du2``."""
    n = pos.shape[0]
    if piece.fixed_normal is not None:  # touch-down and lift-off hold phi
        return np.full(n, phi_prev), np.zeros(n), np.zeros(n)
    normals, n1, n2 = piece.surface.inward_normal_derivatives(pos, d1, d2)
    phi = np.unwrap(orientation_from_normal(manipulator, pos, normals))
    phi += _TWO_PI * np.round((phi_prev - phi[0]) / _TWO_PI)
    phi_u, phi_uu = orientation_rates(manipulator, pos, d1, d2, normals, n1, n2)
    return phi, phi_u, phi_uu


def sample_cartesian(
    manipulator: Manipulator, piece: CartesianPiece, tau: FloatArray, state: _State, *, end: bool
) -> _Samples:
    """Sample a path piece at local times ``tau``, continuing from ``state``.

    With ``end`` the exact end of the piece is sampled too, and ``state`` is left there (the
    next piece starts from it); otherwise ``state`` is left at the last sample.
    """
    taus = np.append(tau, piece.profile.duration) if end else tau
    p, vel, acc, _ = piece.profile.evaluate(taus)
    s = np.clip(p[:, 0], 0.0, piece.length)
    sdot, sddot = vel[:, 0], acc[:, 0]
    u = parameter_at_arc_length(piece.curve, piece.curve.interval[0], s,
                                method=ArcLengthMethod.EXACT)  # fmt: skip
    u = np.clip(u, *piece.curve.interval)
    pos, d1, d2 = piece.curve.derivatives(u)
    speed = np.linalg.norm(d1, axis=-1)
    udot = sdot / speed
    uddot = (sddot - np.sum(d1 * d2, axis=-1) * udot**2 / speed) / speed  # paper eq. 22
    n = len(taus)
    x, dx, ddx = np.empty((n, 4)), np.empty((n, 4)), np.empty((n, 4))
    x[:, :3] = pos
    dx[:, :3] = d1 * udot[:, None]
    ddx[:, :3] = d2 * (udot**2)[:, None] + d1 * uddot[:, None]
    phi, phi_u, phi_uu = _task_phi(manipulator, piece, pos, d1, d2, state.phi)
    x[:, 3] = phi
    dx[:, 3] = phi_u * udot
    ddx[:, 3] = phi_uu * udot**2 + phi_u * uddot
    q = manipulator.inverse_path(x, start=state.q)
    dq = manipulator.joint_velocity(q, dx)
    ddq = manipulator.joint_acceleration(q, dq, dx, ddx)
    normals = (
        np.broadcast_to(piece.fixed_normal, pos.shape)
        if piece.fixed_normal is not None
        else piece.surface.inward_normal(pos)
    )
    tilt = tilt_angle(manipulator.transducer_axis(q), normals)
    m = len(tau)
    if piece.coordinates is not None:
        wu, wv = piece.coordinates(u[:m], travelled=s[:m])
        wu, wv = np.asarray(wu, dtype=float), np.asarray(wv, dtype=float)
    else:
        wu, wv = np.full(m, np.nan), np.full(m, np.nan)
    if n:
        state.q, state.phi = q[-1], float(x[-1, 3])
    return _Samples(s[:m], x[:m], dx[:m], ddx[:m], q[:m], dq[:m], ddq[:m], wu, wv, tilt[:m])


def sample_joint_move(
    manipulator: Manipulator, piece: JointPiece, tau: FloatArray, state: _State, *, end: bool
) -> _Samples:
    """Sample a joint-space move at local times ``tau``; task samples from the direct models.

    ``s`` is the trapezoidal integral of the point's speed from rest at ``tau = 0``, carried
    across chunks in ``state``.
    """
    q, dq, ddq, _ = piece.profile.evaluate(tau)
    x = manipulator.forward(q)
    dx = manipulator.task_velocity(q, dq)
    ddx = manipulator.task_acceleration(q, dq, ddq)
    speed = np.linalg.norm(dx[:, :3], axis=-1)
    times = np.concatenate([[state.tau], tau])
    speeds = np.concatenate([[state.speed], speed])
    steps = np.concatenate([[state.s], 0.5 * (speeds[1:] + speeds[:-1]) * np.diff(times)])
    s = np.cumsum(steps)[1:]
    if len(tau):
        state.s, state.tau, state.speed = float(s[-1]), float(tau[-1]), float(speed[-1])
    if end:
        target = piece.profile.target
        state.q, state.phi = target, float(manipulator.forward(target)[3])
        state.s = state.tau = state.speed = 0.0
    nan = np.full(len(tau), np.nan)
    return _Samples(s, x, dx, ddx, q, dq, ddq, nan, nan.copy(), nan.copy())


class TrajectoryStream:
    """A plan's samples as consecutive :class:`SampleBlock` of at most ``rows`` samples.

    The passes are moved through in order, each from ``home`` back to ``home``, with its pause
    at ``home`` before it; segment indices run on over the whole plan. Iterate once. The
    timings of the segments (and their timed pieces, :attr:`pieces`) grow in :attr:`timings`
    as the iteration reaches them; after it, :attr:`timings` holds every segment and
    :attr:`samples` the count.

    Parameters
    ----------
    manipulator : Manipulator
    passes : sequence of PassSpec
        The passes in time order (:func:`pipescan.planning.passes.plan_passes`), at least one;
        the first has no pause before it.
    motion : MotionSpec
        Path limits, sample time, home and stand-off distance.
    rows : int
        Largest block.
    progress : callable (done, total), optional
        Called after each segment is sampled (``total`` is complete once the last retract is
        timed).
    budget : SampleBudget, optional
        The most samples the plan may take (checked on the timelines, before any sample).
    speed_cap : float, optional
        The acquisition's speed cap [m/s] on the sweeps and simple paths
        (:func:`pipescan.planning.timeline.plan_timeline`).
    guard : TransitGuard, optional
        What the approach and retract moves keep clear of (lifted along the normal if needed).

    Raises
    ------
    InputError
        No passes, or a pause before the first (when built).
    UnreachableError, SingularityError
        A path or stand-off pose the manipulator cannot reach regularly.
    ParameterError
        ``MotionSpec.sample_time`` so long that a segment gets no sample (once a pass's retract
        is timed, before it is sampled), or so short that the plan would break the budget.
    """

    def __init__(
        self,
        manipulator: Manipulator,
        passes: Sequence[PassSpec],
        motion: MotionSpec,
        *,
        rows: int = BLOCK_ROWS,
        progress: Callable[[int, int], None] | None = None,
        budget: SampleBudget | None = None,
        speed_cap: float | None = None,
        guard: TransitGuard | None = None,
    ) -> None:
        if not passes:
            raise InputError("scan: the plan has no passes")
        if passes[0].pause_before != 0.0:
            raise InputError(
                f"scan: the first pass starts the plan, so it has no pause before it "
                f"(pause_before = {passes[0].pause_before:g} s)"
            )
        self.manipulator = manipulator
        self.passes = tuple(passes)
        self.guard = guard
        self.timelines = tuple(plan_timeline(manipulator, p.path.segments, motion, guard,
                                             speed_cap=speed_cap)
                               for p in self.passes)  # fmt: skip
        if budget is not None:  # the retracts, timed later, are short joint moves
            duration = sum(p.pause_before + float(tl.starts[-1])
                           for p, tl in zip(self.passes, self.timelines, strict=True))  # fmt: skip
            length = float(sum(p.path.length for p in self.passes))
            budget.check(duration, motion.sample_time, length)
        self.sample_time = motion.sample_time
        self.rows = max(1, int(rows))
        self.progress = progress
        self.timings: list[SegmentTiming] = []
        self.pieces: list[Piece] = []
        self.samples = 0
        self._sides: list[int] = []  # side code of each segment
        self._pending: list[tuple[int, _Samples]] = []
        self._pending_rows = 0

    @property
    def timeline(self) -> Timeline:
        """The first pass's timeline."""
        return self.timelines[0]

    @property
    def duration(self) -> float:
        """Total duration [s] (complete after the iteration)."""
        last = self.timings[-1]
        return last.start + last.duration

    def _add(self, piece: Piece, start: float, pass_index: int, side: int) -> int:
        """Append the timing of ``piece`` starting at ``start`` [s]; its segment index."""
        length = piece.length if isinstance(piece, CartesianPiece) else None
        self.timings.append(SegmentTiming(piece.kind, piece.motion, float(start), piece.duration,
                                          length, pass_index))  # fmt: skip
        self.pieces.append(piece)
        self._sides.append(side)
        return len(self.timings) - 1

    def __iter__(self) -> Iterator[SampleBlock]:
        first = self.timelines[0]
        state = _State(q=first.home, phi=first.phi_standoff)
        n_passes = len(self.passes)
        # the retract moves are timed once the lift-off end is known: two each until then
        n_total = sum(len(tl.pieces) + 2 + (p.pause_before > 0.0)
                      for p, tl in zip(self.passes, self.timelines, strict=True))  # fmt: skip
        done = 0
        clock = 0.0
        for p, (spec, tl) in enumerate(zip(self.passes, self.timelines, strict=True)):
            side = SIDE_CODES.index(spec.path.side)
            pieces: list[Piece] = []
            if spec.pause_before > 0.0:
                pieces.append(pause_piece(tl.home, spec.pause_before))
                self._add(pieces[0], clock, p, side)
                clock += spec.pause_before
            for i, piece in enumerate(tl.pieces):
                pieces.append(piece)
                self._add(piece, clock + float(tl.starts[i]), p, side)
            clock += float(tl.starts[-1])
            first_index = len(self.timings) - len(pieces)
            for j, piece in enumerate(pieces):
                yield from self._sample_piece(first_index + j, piece, state, last=False)
                done += 1
                if self.progress is not None:
                    self.progress(done, n_total)
            retract = retract_pieces(tl, state.q, self.guard)
            n_total += len(retract) - 2
            starts = clock + np.concatenate([[0.0], np.cumsum([m.duration for m in retract])])
            indices = [self._add(move, float(start), p, side)
                       for move, start in zip(retract, starts[:-1], strict=True)]  # fmt: skip
            clock = float(starts[-1])
            last_pass = p == n_passes - 1
            check_every_segment_sampled(self.timings, self.sample_time, complete=last_pass)
            for j, (index, move) in enumerate(zip(indices, retract, strict=True)):
                last = last_pass and j == len(retract) - 1
                yield from self._sample_piece(index, move, state, last=last)
                done += 1
                if self.progress is not None and not last:
                    self.progress(done, n_total)
        if self.progress is not None:
            self.progress(n_total, n_total)
        if self._pending_rows:
            yield self._flush()

    def _sample_piece(
        self, index: int, piece: Piece, state: _State, *, last: bool
    ) -> Iterator[SampleBlock]:
        tm = self.timings[index]
        ts = self.sample_time
        k0, k1 = grid_range(tm.start, tm.start + tm.duration, ts, last=last)
        k = k0
        while True:
            room = self.rows - self._pending_rows
            stop = min(k1, k + room)
            tau = np.asarray(np.arange(k, stop) * ts - tm.start, dtype=np.float64)
            end = stop == k1
            if isinstance(piece, CartesianPiece):
                smp = sample_cartesian(self.manipulator, piece, tau, state, end=end)
            else:
                smp = sample_joint_move(self.manipulator, piece, tau, state, end=end)
            if len(tau):
                self._pending.append((index, smp))
                self._pending_rows += len(tau)
            if self._pending_rows >= self.rows:
                yield self._flush()
            if end:
                return
            k = stop

    def _flush(self) -> SampleBlock:
        parts = self._pending
        counts = [len(p.s) for _, p in parts]
        seg = np.repeat(np.array([i for i, _ in parts], dtype=np.int64), counts)
        codes = np.array([KIND_CODES.index(tm.kind) for tm in self.timings], dtype=np.int64)
        sides = np.array(self._sides, dtype=np.int64)
        n = self._pending_rows
        block = SampleBlock(
            self.samples,
            t=np.arange(self.samples, self.samples + n, dtype=np.float64) * self.sample_time,
            segment=seg,
            kind=codes[seg],
            side=sides[seg],
            **{name: np.concatenate([getattr(p, name) for _, p in parts])
               for name in ("s", "x", "dx", "ddx", "q", "dq", "ddq", "u", "v", "tilt")},
        )  # fmt: skip
        self.samples += n
        self._pending, self._pending_rows = [], 0
        return block
