"""Jerk-limited rest-to-rest motion profiles (ruckig), evaluated in batch with NumPy.

Two kinds of move are timed here:

* :func:`path_profile` -- one degree of freedom: the arc length ``s`` along a path segment of
  length ``S``, from rest at ``s = 0`` to rest at ``s = S`` under limits on speed, acceleration
  and jerk;
* :func:`joint_move` -- several degrees of freedom (the four joints), from rest to rest under
  per-joint limits, time-synchronized so that every joint starts and stops together.

ruckig computes the time-optimal profile; its per-phase data (phase durations, jerks and the
state at each phase boundary) are copied into a frozen :class:`MotionProfile`, whose
:meth:`MotionProfile.evaluate` evaluates the piecewise-cubic position at an array of times with
NumPy (no Python loop over samples).

References
----------
Berscheid and Kroeger, "Jerk-limited Real-time Trajectory Generation with Arbitrary Target
States", RSS 2021 (ruckig). Paper section 3 (the path profile ``s(t)`` feeding eq. 22).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import ruckig
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import InputError, LimitError
from pipescan.kinematics.manipulator import JOINT_NAMES

__all__ = ["MotionProfile", "path_profile", "joint_move", "check_limit"]

# When ruckig fails on a profile exactly at a boundary between its profile types (a rounding
# accident, e.g. a distance of exactly 2 a^3 / j^2), the move is retried with the limits scaled
# down by these factors; the result then still respects the requested limits.
_RETRY_SCALES = (1.0, 1.0 - 1e-9, 1.0 - 1e-7, 1.0 - 1e-5)


def check_limit(
    name: str, value: ArrayLike, size: int | None = None, labels: Sequence[str] | None = None
) -> NDArray[np.float64]:
    """Validate a motion limit: finite and > 0, of ``size`` values if given.

    Parameters
    ----------
    name : str
        Name of the limit for the message: the argument it came in, e.g.
        ``"path_profile.speed"``.
    value : float or array_like
    size : int, optional
        Number of values required (one per degree of freedom).
    labels : sequence of str, optional
        Names of the values for the message (e.g. the joint names); default their indices.

    Returns
    -------
    ndarray, shape () or (size,)

    Raises
    ------
    LimitError
        If a value is not finite or not > 0, or the size is wrong.
    """
    arr = np.asarray(value, dtype=float)
    if size is not None and arr.shape != (size,):
        raise LimitError(f"{name} must have {size} values, got {value!r}")
    bad = ~(np.isfinite(arr) & (arr > 0.0))
    if np.any(bad):
        if arr.ndim:
            i = int(np.flatnonzero(bad)[0])
            label = labels[i] if labels is not None else i
            raise LimitError(f"{name}[{label}] = {float(arr[i])!r}: must be a finite number > 0")
        raise LimitError(f"{name} = {float(arr)!r}: must be a finite number > 0")
    return arr


@dataclass(frozen=True)
class MotionProfile:
    """A timed rest-to-rest move of ``dof`` coordinates, piecewise cubic in time.

    Built by :func:`path_profile` or :func:`joint_move`; immutable.

    Attributes
    ----------
    duration : float
        Duration of the move [s]; every coordinate starts at ``t = 0`` and stops at ``duration``.
    start, target : ndarray, shape (dof,)
        Positions at rest at the start and at the end.
    phase_start : ndarray, shape (dof, m)
        Start times of the phases of each coordinate [s], non-decreasing, first 0.
    jerk : ndarray, shape (dof, m)
        Constant jerk within each phase.
    p0, v0, a0 : ndarray, shape (dof, m)
        Position, velocity and acceleration at the start of each phase.

    Notes
    -----
    Before ``t = 0`` the move is at rest at ``start``, after ``duration`` at rest at ``target``.
    """

    duration: float
    start: NDArray[np.float64]
    target: NDArray[np.float64]
    phase_start: NDArray[np.float64]
    jerk: NDArray[np.float64]
    p0: NDArray[np.float64]
    v0: NDArray[np.float64]
    a0: NDArray[np.float64]

    def __post_init__(self) -> None:
        for name in ("start", "target", "phase_start", "jerk", "p0", "v0", "a0"):
            arr = np.array(getattr(self, name), dtype=float)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @property
    def dof(self) -> int:
        """Number of coordinates."""
        return int(self.start.shape[0])

    def evaluate(
        self, t: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Position, velocity, acceleration and jerk at times ``t``.

        Parameters
        ----------
        t : array_like, shape (...) [s]
            Times from the start of the move; values outside ``[0, duration]`` give the state
            at rest at the nearer end.

        Returns
        -------
        p, v, a, j : ndarray, shape (..., dof)
            In the coordinate's unit per ``s^0 .. s^3``.
        """
        t = np.asarray(t, dtype=float)
        tc = np.clip(t, 0.0, self.duration)
        flat = tc.reshape(-1)
        n, dof = flat.shape[0], self.dof
        p = np.empty((n, dof))
        v = np.empty((n, dof))
        a = np.empty((n, dof))
        j = np.empty((n, dof))
        for k in range(dof):  # a handful of coordinates; the samples are vectorized
            starts = self.phase_start[k]
            idx = np.searchsorted(starts, flat, side="right") - 1
            np.clip(idx, 0, starts.shape[0] - 1, out=idx)
            dt = flat - starts[idx]
            jk, ak, vk, pk = self.jerk[k][idx], self.a0[k][idx], self.v0[k][idx], self.p0[k][idx]
            j[:, k] = jk
            a[:, k] = ak + jk * dt
            v[:, k] = vk + dt * (ak + 0.5 * jk * dt)
            p[:, k] = pk + dt * (vk + dt * (0.5 * ak + jk * dt / 6.0))
        at_end = flat >= self.duration
        if np.any(at_end):  # exactly at rest at the target
            p[at_end] = self.target
            v[at_end] = a[at_end] = j[at_end] = 0.0
        j[t.reshape(-1) < 0.0] = 0.0  # at rest before the start
        shape = t.shape + (dof,)
        return p.reshape(shape), v.reshape(shape), a.reshape(shape), j.reshape(shape)

    def extrema(self) -> dict[str, NDArray[np.float64]]:
        """Extreme values over the whole move, per coordinate.

        Returns
        -------
        dict
            ``position_min``, ``position_max``, ``max_abs_velocity``, ``max_abs_acceleration``,
            ``max_abs_jerk``: arrays of shape (dof,). Velocity and position extrema include the
            interior stationary points of each phase, not only its boundaries.
        """
        ends = np.append(self.phase_start[:, 1:], np.full((self.dof, 1), self.duration), axis=1)
        length = np.maximum(ends - self.phase_start, 0.0)
        j, a0, v0 = self.jerk, self.a0, self.v0
        cand_t = [np.zeros_like(length), length]
        with np.errstate(divide="ignore", invalid="ignore"):
            ta = np.where(j != 0.0, -a0 / j, 0.0)  # a = 0 inside the phase: velocity extremum
            cand_t.append(np.clip(ta, 0.0, length))
            # v = 0 inside the phase: position extremum (roots of v0 + a0 t + j t^2 / 2)
            disc = a0**2 - 2.0 * j * v0
            sq = np.sqrt(np.maximum(disc, 0.0))
            for sign in (1.0, -1.0):
                root = np.where(
                    j != 0.0,
                    (-a0 + sign * sq) / j,
                    np.where(a0 != 0.0, -v0 / np.where(a0 != 0.0, a0, 1.0), 0.0),
                )
                cand_t.append(np.clip(np.nan_to_num(root), 0.0, length))
        dt = np.stack(cand_t)  # (c, dof, m)
        pk, ak, vk, jk = self.p0, a0, v0, j
        p = pk + dt * (vk + dt * (0.5 * ak + jk * dt / 6.0))
        v = vk + dt * (ak + 0.5 * jk * dt)
        a = ak + jk * dt
        active = length > 0.0
        pm = np.where(active, p, np.nan)
        return {
            "position_min": np.fmin(
                np.nanmin(pm, axis=(0, 2)), np.minimum(self.start, self.target)
            ),
            "position_max": np.fmax(
                np.nanmax(pm, axis=(0, 2)), np.maximum(self.start, self.target)
            ),
            "max_abs_velocity": np.max(np.where(active, np.abs(v), 0.0), axis=(0, 2)),
            "max_abs_acceleration": np.max(np.where(active, np.abs(a), 0.0), axis=(0, 2)),
            "max_abs_jerk": np.max(np.where(active, np.abs(jk), 0.0), axis=1),
        }


def _at_rest(start: NDArray[np.float64]) -> MotionProfile:
    dof = start.shape[0]
    zeros = np.zeros((dof, 1))
    return MotionProfile(0.0, start, start, zeros, zeros, start[:, None], zeros, zeros)


def _from_ruckig(
    start: NDArray[np.float64],
    target: NDArray[np.float64],
    velocity: NDArray[np.float64],
    acceleration: NDArray[np.float64],
    jerk: NDArray[np.float64],
    what: str,
    limits: str = "JointLimits.velocity, JointLimits.acceleration and JointLimits.jerk",
) -> MotionProfile:
    dof = start.shape[0]
    if np.array_equal(start, target):
        return _at_rest(start)
    generator = ruckig.Ruckig(dof)
    traj = ruckig.Trajectory(dof)
    last_error = ""
    for scale in _RETRY_SCALES:
        inp = ruckig.InputParameter(dof)
        inp.current_position = start.tolist()
        inp.target_position = target.tolist()
        inp.current_velocity = [0.0] * dof
        inp.target_velocity = [0.0] * dof
        inp.current_acceleration = [0.0] * dof
        inp.target_acceleration = [0.0] * dof
        inp.max_velocity = (velocity * scale).tolist()
        inp.max_acceleration = (acceleration * scale).tolist()
        inp.max_jerk = (jerk * scale).tolist()
        inp.synchronization = ruckig.Synchronization.Time
        try:
            result = generator.calculate(inp, traj)
        except ruckig.RuckigError as exc:
            last_error = str(exc).strip().splitlines()[0] if str(exc).strip() else repr(exc)
            continue
        except ValueError as exc:  # a result code the binding has no name for (-101, ...)
            last_error = f"result code {str(exc).split(' ', 1)[0]}"
            continue
        if result in (ruckig.Result.Working, ruckig.Result.Finished):
            break
        last_error = str(result)
    else:
        raise LimitError(
            f"{what}: ruckig found no profile ({last_error[:120]}); "
            f"{limits} may be far too small or too large for the distance"
        )
    return _collect(traj, start, target)


def _collect(
    traj: ruckig.Trajectory, start: NDArray[np.float64], target: NDArray[np.float64]
) -> MotionProfile:
    dof = start.shape[0]
    rows: dict[str, list[list[float]]] = {k: [] for k in ("t0", "j", "p", "v", "a")}
    for k, prof in enumerate(traj.profiles[0]):
        phases: list[tuple[float, float, float, float, float]] = []  # (t0, j, p, v, a)
        clock = 0.0
        brake = prof.brake
        if brake.duration > 0.0:  # cannot happen from rest, kept for completeness
            for i in range(2):
                if brake.t[i] > 0.0:
                    phases.append((clock, brake.j[i], brake.p[i], brake.v[i], brake.a[i]))
                    clock += brake.t[i]
        for i in range(7):
            phases.append((clock, prof.j[i], prof.p[i], prof.v[i], prof.a[i]))
            clock += prof.t[i]
        # a final phase at rest at the target (covers rounding at the very end)
        phases.append((clock, 0.0, float(target[k]), 0.0, 0.0))
        for key, column in zip(rows, zip(*phases, strict=True), strict=True):
            rows[key].append(list(column))
    width = max(len(r) for r in rows["t0"])
    for key, table in rows.items():  # pad to a rectangle (a brake adds phases to one joint)
        for r in table:
            pad = width - len(r)
            if pad:
                if key == "t0":
                    r[:0] = [0.0] * pad
                else:
                    r[:0] = [r[0] if key == "p" else 0.0] * pad
    return MotionProfile(
        duration=float(traj.duration),
        start=start,
        target=target,
        phase_start=np.array(rows["t0"]).reshape(dof, width),
        jerk=np.array(rows["j"]).reshape(dof, width),
        p0=np.array(rows["p"]).reshape(dof, width),
        v0=np.array(rows["v"]).reshape(dof, width),
        a0=np.array(rows["a"]).reshape(dof, width),
    )


def path_profile(length: float, speed: float, acceleration: float, jerk: float) -> MotionProfile:
    """Time-optimal rest-to-rest profile of the arc length along a path of length ``length``.

    Parameters
    ----------
    length : float
        Path length ``S`` [m], ``>= 0`` (0 gives a move of zero duration).
    speed, acceleration, jerk : float
        Limits on ``|ds/dt|`` [m/s], ``|d2s/dt2|`` [m/s^2] and ``|d3s/dt3|`` [m/s^3], each > 0.

    Returns
    -------
    MotionProfile
        One coordinate (``dof == 1``) from ``s = 0`` to ``s = length``.

    Raises
    ------
    LimitError
        If a limit is not finite and > 0.
    InputError
        If ``length`` is negative or not finite.
    """
    vmax = check_limit("path_profile.speed", speed)
    amax = check_limit("path_profile.acceleration", acceleration)
    jmax = check_limit("path_profile.jerk", jerk)
    s = float(length)
    if not np.isfinite(s) or s < 0.0:
        raise InputError(f"path length = {length!r}: must be a finite number >= 0")
    return _from_ruckig(
        np.zeros(1),
        np.array([s]),
        vmax.reshape(1),
        amax.reshape(1),
        jmax.reshape(1),
        f"path of length {s:.6g} m",
        "MotionSpec.speed, MotionSpec.acceleration and MotionSpec.jerk",
    )


def joint_move(
    start: ArrayLike,
    target: ArrayLike,
    velocity: Sequence[float] | ArrayLike,
    acceleration: Sequence[float] | ArrayLike,
    jerk: Sequence[float] | ArrayLike,
) -> MotionProfile:
    """Time-synchronized rest-to-rest move between two joint configurations.

    Every joint starts and stops together; each respects its own limits.

    Parameters
    ----------
    start, target : array_like, shape (dof,)
        Joint positions [rad or m].
    velocity, acceleration, jerk : array_like, shape (dof,)
        Per-joint limits, each > 0 (the manipulator's ``JointLimits`` fields).

    Returns
    -------
    MotionProfile

    Raises
    ------
    LimitError
        If a limit is not finite and > 0 (the message names ``joint_move.<argument>[joint]``, with
        the joint names of :mod:`pipescan.kinematics.manipulator` when there are four).
    InputError
        If ``start`` or ``target`` is not finite or their shapes differ.
    """
    a = np.asarray(start, dtype=float)
    b = np.asarray(target, dtype=float)
    if a.ndim != 1 or a.shape != b.shape or not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        raise InputError(
            f"joint move needs two finite configurations of one shape, got {start!r}, {target!r}"
        )
    dof = a.shape[0]
    labels = JOINT_NAMES if dof == len(JOINT_NAMES) else None
    vel = check_limit("joint_move.velocity", velocity, dof, labels)
    acc = check_limit("joint_move.acceleration", acceleration, dof, labels)
    jrk = check_limit("joint_move.jerk", jerk, dof, labels)
    return _from_ruckig(a, b, vel, acc, jrk, "joint move")
