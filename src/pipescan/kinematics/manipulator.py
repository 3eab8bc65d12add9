"""The RRPR manipulator: design, joint limits and the complete kinematic model.

Joint coordinates ``q = [theta1, theta2, d3, theta4]`` [rad, rad, m, rad]; task coordinates
``x = [X, Y, Z, phi]`` [m, m, m, rad], the transducer point in the base frame F0 and the pitch
of the transducer axis in the arm plane. Every function takes arrays of shape ``(..., 4)``;
a single configuration is the batch ``(4,)``.

The model (``spec/KINEMATICS.md``), with ``g = theta2 + theta4`` and ``A = xk + a4``::

    rho = a1 + d3 sin(theta2) + A cos(g) - yk sin(g)
    Z   = d3 cos(theta2) - A sin(g) - yk cos(g)
    X   = rho cos(theta1) - zk sin(theta1)
    Y   = rho sin(theta1) + zk cos(theta1)
    phi = g + phik

Conventions for branches, angle wrapping and tolerances are in ``docs/conventions.md``.

References
----------
Paper section 2 (direct and inverse geometric models, instantaneous kinematics, eqs. 15-18 for
the singularities); ``spec/KINEMATICS.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from enum import StrEnum
from typing import Any, Literal, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import InputError, SingularityError, UnreachableError

__all__ = [
    "BRANCHES",
    "DEFAULT_HOME",
    "JOINT_NAMES",
    "TASK_NAMES",
    "Design",
    "JointLimits",
    "Manipulator",
    "OnError",
    "arm_azimuth",
    "forward",
    "inverse",
    "inverse_all",
    "inverse_path",
    "jacobian",
    "jacobian_dot",
    "joint_acceleration",
    "joint_velocity",
    "task_acceleration",
    "task_velocity",
    "transducer_axis",
    "wrap_angle",
]

JOINT_NAMES: tuple[str, str, str, str] = ("theta1", "theta2", "d3", "theta4")
"""Joint order of every ``q`` array."""
TASK_NAMES: tuple[str, str, str, str] = ("X", "Y", "Z", "phi")
"""Component order of every ``x`` array."""
BRANCHES: tuple[tuple[int, int], ...] = ((1, 1), (1, -1), (-1, 1), (-1, -1))
"""The four inverse branches ``(sV, sd)`` in the order :func:`inverse_all` returns them."""
DEFAULT_HOME: tuple[float, float, float, float] = (0.0, math.pi - 0.2, 0.30, 0.2)
"""Default home configuration [rad, rad, m, rad]: arm at azimuth 0, slide straight down."""
DEFAULT_SINGULAR_TOL = 1e-9
"""Default tolerance [m] on ``|d3|`` and ``|rho|`` below which a pose is exactly singular."""

TWO_PI = 2.0 * math.pi
_REVOLUTE = (0, 1, 3)

FloatArray = NDArray[np.float64]


class OnError(StrEnum):
    """What :func:`inverse` does with unreachable or exactly singular samples."""

    RAISE = "raise"
    """Raise :class:`UnreachableError` or :class:`SingularityError` naming the first one."""
    MASK = "mask"
    """Return ``(q, ok)``: NaN rows in ``q`` where ``ok`` is False."""


# --------------------------------------------------------------------------------------------
# validation helpers
# --------------------------------------------------------------------------------------------
def _check_finite_float(name: str, value: object) -> float:
    if isinstance(value, bool):
        raise InputError(f"{name} = {value!r}: must be a finite number, not a bool")
    try:
        out = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise InputError(f"{name} = {value!r}: must be a finite number") from None
    if not math.isfinite(out):
        raise InputError(f"{name} = {value!r}: must be finite")
    return out


def _sample_label(name: str, index: tuple[int, ...]) -> str:
    if not index:
        return name
    return f"{name}[{', '.join(str(int(i)) for i in index)}]"


def _as_batch(name: str, value: ArrayLike, components: tuple[str, ...]) -> FloatArray:
    """``value`` as a float array of shape ``(..., len(components))``, every entry finite.

    One cheap pass (a sum) decides whether every entry is finite; only if not is the first bad
    sample located and named.
    """
    size = len(components)
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InputError(
            f"{name}: must be an array of numbers of shape (..., {size}): {exc}"
        ) from None
    if arr.ndim == 0 or arr.shape[-1] != size:
        raise InputError(
            f"{name}: must have shape (..., {size}) ({', '.join(components)}), "
            f"got shape {arr.shape}"
        )
    with np.errstate(over="ignore", invalid="ignore"):
        total = float(np.add.reduce(arr, axis=None))
    if not math.isfinite(total):
        bad = ~np.isfinite(arr)
        if bad.any():
            first = tuple(int(i) for i in np.argwhere(bad)[0])
            sample, comp = first[:-1], first[-1]
            raise InputError(
                f"{_sample_label(name, sample)} = {np.array2string(arr[sample], precision=6)}: "
                f"component {components[comp]} is {arr[first]}; every value must be finite"
            )
    return arr


def _check_branch(branch: Any) -> tuple[int, int]:
    try:
        sv, sd = tuple(branch)
    except (TypeError, ValueError):
        raise InputError(f"branch = {branch!r}: must be a pair (sV, sd) of +1 or -1") from None
    if sv not in (1, -1) or sd not in (1, -1):
        raise InputError(f"branch = {branch!r}: sV and sd must each be +1 or -1")
    return int(sv), int(sd)


def _check_tol(singular_tol: object) -> float:
    tol = _check_finite_float("singular_tol", singular_tol)
    if tol < 0.0:
        raise InputError(f"singular_tol = {tol!r}: must be >= 0 [m]")
    return tol


def wrap_angle(angle: ArrayLike) -> FloatArray:
    """Fold angles into ``(-pi, pi]``.

    Parameters
    ----------
    angle : array_like [rad]

    Returns
    -------
    ndarray, same shape [rad]
    """
    a = np.asarray(angle, dtype=np.float64)
    return a - TWO_PI * np.ceil((a - math.pi) / TWO_PI)


# --------------------------------------------------------------------------------------------
# parameters
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Design:
    """Design parameters ``xi`` of the manipulator [m, m, m, m, m, rad].

    Parameters
    ----------
    a1 : float
        Radial distance from the pipe axis ``z0`` to the joint-2 axis [m].
    a4 : float
        Length of the last link, from the joint-4 axis to the mounting [m].
    xk, yk, zk : float
        Transducer mounting offsets in the last link's frame [m]; ``zk`` moves the transducer
        point out of the arm plane, along the joint-2 axis.
    phik : float
        Mounting rotation of the transducer about the joint-4 axis [rad].

    The defaults are the documented default design (``docs/default-design.md``).

    Raises
    ------
    InputError
        If a field is not a finite number.
    """

    a1: float = 0.45
    a4: float = 0.10
    xk: float = 0.05
    yk: float = 0.0
    zk: float = 0.02
    phik: float = 0.0

    def __post_init__(self) -> None:
        for f in fields(self):
            object.__setattr__(
                self, f.name, _check_finite_float(f"design.{f.name}", getattr(self, f.name))
            )

    def as_dict(self) -> dict[str, float]:
        """The fields as a plain dict (the config's ``[design]`` keys)."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


def _four(name: str, value: object) -> tuple[float, float, float, float]:
    try:
        items = list(value)  # type: ignore[call-overload]
    except TypeError:
        raise InputError(f"{name} = {value!r}: must be 4 numbers, one per joint") from None
    if len(items) != 4:
        raise InputError(
            f"{name} = {value!r}: must be 4 numbers ({', '.join(JOINT_NAMES)}), got {len(items)}"
        )
    out = tuple(
        _check_finite_float(f"{name}[{joint}]", v)
        for joint, v in zip(JOINT_NAMES, items, strict=True)
    )
    return out  # type: ignore[return-value]


@dataclass(frozen=True)
class JointLimits:
    """Joint limits, four values each in joint order ``theta1, theta2, d3, theta4``.

    Parameters
    ----------
    position_min, position_max : sequence of 4 float [rad, rad, m, rad]
        Position range; ``position_min < position_max`` for every joint.
    velocity : sequence of 4 float [rad/s, rad/s, m/s, rad/s]
    acceleration : sequence of 4 float [rad/s^2, rad/s^2, m/s^2, rad/s^2]
    jerk : sequence of 4 float [rad/s^3, rad/s^3, m/s^3, rad/s^3]
        Magnitude limits, each > 0.

    Values are stored as tuples of floats. The defaults are the documented default limits
    (``docs/default-design.md``).

    Raises
    ------
    InputError
        Naming the field and joint, e.g. ``limits.velocity[d3] = -1.0: must be > 0``.
    """

    position_min: tuple[float, float, float, float] = (-7.0, 1.2, 0.05, -2.6)
    position_max: tuple[float, float, float, float] = (7.0, 5.1, 0.95, 2.6)
    velocity: tuple[float, float, float, float] = (0.6, 1.0, 0.25, 1.5)
    acceleration: tuple[float, float, float, float] = (1.5, 3.0, 0.6, 4.0)
    jerk: tuple[float, float, float, float] = (8.0, 15.0, 3.0, 20.0)

    def __post_init__(self) -> None:
        for f in fields(self):
            object.__setattr__(self, f.name, _four(f"limits.{f.name}", getattr(self, f.name)))
        for j, joint in enumerate(JOINT_NAMES):
            lo, hi = self.position_min[j], self.position_max[j]
            if not lo < hi:
                raise InputError(
                    f"limits.position_min[{joint}] = {lo!r}, limits.position_max[{joint}] = "
                    f"{hi!r}: position_min must be < position_max"
                )
        for name in ("velocity", "acceleration", "jerk"):
            for joint, v in zip(JOINT_NAMES, getattr(self, name), strict=True):
                if not v > 0.0:
                    raise InputError(f"limits.{name}[{joint}] = {v!r}: must be > 0")

    def as_dict(self) -> dict[str, list[float]]:
        """The fields as a plain dict of lists (the config's ``[limits]`` keys)."""
        return {f.name: list(getattr(self, f.name)) for f in fields(self)}


# --------------------------------------------------------------------------------------------
# direct geometric model
# --------------------------------------------------------------------------------------------
def forward(design: Design, q: ArrayLike) -> FloatArray:
    """Direct geometric model ``x = f(q)``.

    Parameters
    ----------
    design : Design
    q : array_like, shape (..., 4) [rad, rad, m, rad]
        ``theta1, theta2, d3, theta4``.

    Returns
    -------
    x : ndarray, shape (..., 4) [m, m, m, rad]
        ``X, Y, Z, phi``; ``phi = theta2 + theta4 + phik`` is not wrapped.

    Raises
    ------
    InputError
        Wrong last-axis size or a non-finite value (naming the sample).

    References
    ----------
    Paper section 2, direct geometric model; ``spec/KINEMATICS.md``.
    """
    q = _as_batch("q", q, JOINT_NAMES)
    t1, t2, d3, t4 = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    g = t2 + t4
    c1, s1 = np.cos(t1), np.sin(t1)
    cg, sg = np.cos(g), np.sin(g)
    a = design.xk + design.a4
    b = design.yk
    rho = design.a1 + d3 * np.sin(t2) + a * cg - b * sg
    out = np.empty(q.shape)
    out[..., 0] = rho * c1 - design.zk * s1
    out[..., 1] = rho * s1 + design.zk * c1
    out[..., 2] = d3 * np.cos(t2) - a * sg - b * cg
    out[..., 3] = g + design.phik
    return out


def transducer_axis(design: Design, q: ArrayLike) -> FloatArray:
    """Transducer axis ``x_e = Rz(theta1) [cos phi, 0, -sin phi]`` in F0 (unit vectors).

    Parameters
    ----------
    design : Design
    q : array_like, shape (..., 4) [rad, rad, m, rad]

    Returns
    -------
    ndarray, shape (..., 3) [-]
    """
    q = _as_batch("q", q, JOINT_NAMES)
    t1 = q[..., 0]
    phi = q[..., 1] + q[..., 3] + design.phik
    cp = np.cos(phi)
    out = np.empty(q.shape[:-1] + (3,))
    out[..., 0] = np.cos(t1) * cp
    out[..., 1] = np.sin(t1) * cp
    out[..., 2] = -np.sin(phi)
    return out


# --------------------------------------------------------------------------------------------
# inverse geometric model
# --------------------------------------------------------------------------------------------
def _raise_first_bad(
    x: FloatArray,
    rr: FloatArray,
    d2: FloatArray,
    tol: float,
    design: Design,
    branch: tuple[int, int],
) -> None:
    """Raise the error of the first unreachable or singular sample (called only if one exists)."""
    tol2 = tol * tol
    unreachable = rr < -tol2
    type1 = np.abs(rr) <= tol2
    type2 = ~unreachable & (d2 <= tol2)
    bad = unreachable | type1 | type2
    first = tuple(int(i) for i in np.argwhere(bad)[0]) if bad.ndim else ()
    label = f"{_sample_label('x', first)} = {np.array2string(x[first], precision=9)}"
    if unreachable[first]:
        raise UnreachableError(
            f"{label} is unreachable: X^2 + Y^2 = {float(rr[first]) + design.zk**2:.6g} m^2 "
            f"< zk^2 = {design.zk**2:.6g} m^2 (inside the type-1 cylinder of radius |zk|)"
        )
    rho = math.sqrt(abs(float(rr[first])))
    d3 = math.sqrt(float(d2[first])) if np.isfinite(d2[first]) else float("nan")
    if type1[first] and type2[first]:
        kind = (
            f"both types on branch (sV, sd) = {branch} (|rho| = {rho:.3g} m and |d3| = {d3:.3g} m)"
        )
    elif type1[first]:
        kind = f"type 1 (|rho| = {rho:.3g} m, on the cylinder X^2 + Y^2 = zk^2)"
    else:
        kind = (
            f"type 2 on branch (sV, sd) = {branch} (|d3| = {d3:.3g} m, prismatic joint "
            "fully retracted)"
        )
    raise SingularityError(f"{label} is singular, {kind} <= singular_tol = {tol:g} m")


def _snap_near(q: FloatArray, near: ArrayLike | None) -> FloatArray:
    """Shift the revolute joints of ``q`` by the 2 pi multiple nearest ``near`` (in place)."""
    if near is None:
        return q
    ref = _as_batch("near", near, JOINT_NAMES)
    try:
        ref = np.broadcast_to(ref, q.shape)
    except ValueError:
        raise InputError(
            f"near: shape {np.shape(ref)} does not broadcast to the pose shape {q.shape}"
        ) from None
    for j in _REVOLUTE:
        q[..., j] += TWO_PI * np.round((ref[..., j] - q[..., j]) / TWO_PI)
    return q


def _inverse_core(
    design: Design, x: FloatArray, sv: int, sd: int, tol: float, raise_errors: bool
) -> tuple[FloatArray, NDArray[np.bool_] | None]:
    """Branch ``(sv, sd)`` of the inverse; returns ``(q, ok)`` (``ok`` None when all are ok)."""
    X, Y, Z, phi = x[..., 0], x[..., 1], x[..., 2], x[..., 3]
    zk = design.zk
    a = design.xk + design.a4
    b = design.yk
    rr = X * X + Y * Y - zk * zk  # = rho^2 = V^2
    v = np.sqrt(np.maximum(rr, 0.0))
    if sv < 0:
        v = -v
    q = np.empty(x.shape)
    q[..., 0] = np.arctan2(Y * v - X * zk, X * v + Y * zk)
    g = phi - design.phik
    cg, sg = np.cos(g), np.sin(g)
    p = v - design.a1 - a * cg + b * sg  # = d3 sin(theta2)
    c = Z + a * sg + b * cg  # = d3 cos(theta2)
    d2 = p * p + c * c
    d3 = np.sqrt(d2)
    if sd < 0:
        d3 = -d3
        p = -p
        c = -c
    q[..., 1] = np.arctan2(p, c)
    q[..., 2] = d3
    q[..., 3] = wrap_angle(g - q[..., 1])
    tol2 = tol * tol
    bad = (rr <= tol2) | (d2 <= tol2)
    if not bad.any():
        return q, None
    if raise_errors:
        _raise_first_bad(x, rr, d2, tol, design, (sv, sd))
    q[bad] = np.nan
    return q, ~bad


@overload
def inverse(
    design: Design,
    x: ArrayLike,
    *,
    branch: tuple[int, int] = ...,
    near: ArrayLike | None = ...,
    singular_tol: float = ...,
    on_error: Literal["raise", OnError.RAISE] = ...,
) -> FloatArray: ...
@overload
def inverse(
    design: Design,
    x: ArrayLike,
    *,
    branch: tuple[int, int] = ...,
    near: ArrayLike | None = ...,
    singular_tol: float = ...,
    on_error: Literal["mask", OnError.MASK],
) -> tuple[FloatArray, NDArray[np.bool_]]: ...
@overload
def inverse(
    design: Design,
    x: ArrayLike,
    *,
    branch: tuple[int, int] = ...,
    near: ArrayLike | None = ...,
    singular_tol: float = ...,
    on_error: str | OnError = ...,
) -> FloatArray | tuple[FloatArray, NDArray[np.bool_]]: ...
def inverse(
    design: Design,
    x: ArrayLike,
    *,
    branch: tuple[int, int] = (1, 1),
    near: ArrayLike | None = None,
    singular_tol: float = DEFAULT_SINGULAR_TOL,
    on_error: str | OnError = OnError.RAISE,
) -> FloatArray | tuple[FloatArray, NDArray[np.bool_]]:
    """Inverse geometric model ``q = f^-1(x)`` on one branch, in closed form.

    Parameters
    ----------
    design : Design
    x : array_like, shape (..., 4) [m, m, m, rad]
        ``X, Y, Z, phi``; ``phi`` may be given over several turns.
    branch : (int, int)
        The signs ``(sV, sd)``: ``sV`` the sign of ``rho`` (``V``), ``sd`` the sign of ``d3``.
        The real manipulator is ``(1, 1)``.
    near : array_like, shape broadcastable to (..., 4), optional
        Reference configuration: ``theta1, theta2, theta4`` are returned as the ``2 pi``
        equivalents nearest to it (its ``d3`` is ignored). Without it, ``theta1`` and
        ``theta2`` come from ``atan2`` and ``theta4`` is folded, all into ``(-pi, pi]``.
    singular_tol : float
        A sample with ``|rho| <= singular_tol`` or ``|d3| <= singular_tol`` [m] is exactly
        singular; one with ``X^2 + Y^2 - zk^2 < -singular_tol^2`` is unreachable.
    on_error : {"raise", "mask"} or OnError
        ``"raise"``: raise for the first bad sample. ``"mask"``: return ``(q, ok)``.

    Returns
    -------
    q : ndarray, shape (..., 4) [rad, rad, m, rad]
        With ``on_error="mask"``, ``(q, ok)`` where ``ok`` has shape ``(...)`` and the rows of
        ``q`` where ``ok`` is False are NaN.

    Raises
    ------
    InputError
        Bad array shape or non-finite values; bad ``branch``, ``near`` or tolerance.
    UnreachableError
        ``X^2 + Y^2 < zk^2`` (naming the sample), with ``on_error="raise"``.
    SingularityError
        ``|rho|`` or ``|d3|`` within ``singular_tol`` (naming the sample and the type).

    References
    ----------
    Paper section 2, inverse geometric model; ``spec/KINEMATICS.md``.
    """
    sv, sd = _check_branch(branch)
    tol = _check_tol(singular_tol)
    mode = _check_on_error(on_error)
    xa = _as_batch("x", x, TASK_NAMES)
    q, ok_or_none = _inverse_core(design, xa, sv, sd, tol, mode is OnError.RAISE)
    _snap_near(q, near)
    if mode is OnError.MASK:
        return q, (np.ones(xa.shape[:-1], dtype=bool) if ok_or_none is None else ok_or_none)
    return q


def _check_on_error(on_error: Any) -> OnError:
    try:
        return OnError(on_error)
    except ValueError:
        raise InputError(f"on_error = {on_error!r}: must be 'raise' or 'mask'") from None


def inverse_all(
    design: Design,
    x: ArrayLike,
    *,
    near: ArrayLike | None = None,
    singular_tol: float = DEFAULT_SINGULAR_TOL,
    on_error: str | OnError = OnError.RAISE,
) -> FloatArray | tuple[FloatArray, NDArray[np.bool_]]:
    """All four inverse branches.

    Parameters
    ----------
    design, x, near, singular_tol, on_error
        As for :func:`inverse`; ``near`` broadcasts against the poses ``(..., 4)`` and applies
        to every branch.

    Returns
    -------
    q : ndarray, shape (..., 4, 4) [rad, rad, m, rad]
        ``q[..., k, :]`` is branch ``BRANCHES[k]``, i.e. ``(1, 1), (1, -1), (-1, 1), (-1, -1)``.
        With ``on_error="mask"``, ``(q, ok)`` with ``ok`` of shape ``(..., 4)``, one flag per
        branch: unreachable and type-1 poses fail on every branch, but a type-2 pose
        (``d3 = 0``) only on the two branches of its ``sV`` (the other ``sV`` puts the
        transducer on the other side, with ``d3 != 0``). With ``on_error="raise"`` any
        failing branch raises.

    References
    ----------
    Paper section 2, inverse geometric model (four solutions).
    """
    tol = _check_tol(singular_tol)
    mode = _check_on_error(on_error)
    xa = _as_batch("x", x, TASK_NAMES)
    out = np.empty(xa.shape[:-1] + (4, 4))
    ok = np.ones(xa.shape[:-1] + (4,), dtype=bool)
    for k, (sv, sd) in enumerate(BRANCHES):
        out[..., k, :], ok_k = _inverse_core(design, xa, sv, sd, tol, mode is OnError.RAISE)
        if ok_k is not None:
            ok[..., k] = ok_k
    if near is not None:  # near broadcasts against the poses: add the branch axis
        _snap_near(out, _as_batch("near", near, JOINT_NAMES)[..., None, :])
    if mode is OnError.MASK:
        return out, ok
    return out


def inverse_path(
    design: Design,
    x: ArrayLike,
    *,
    branch: tuple[int, int] = (1, 1),
    start: ArrayLike | None = None,
    singular_tol: float = DEFAULT_SINGULAR_TOL,
) -> FloatArray:
    """Invert a time sequence of poses with continuous (unwrapped) revolute angles.

    Each sample is inverted on ``branch``; then ``theta1``, ``theta2`` and ``theta4`` are
    unwrapped along the sequence (no step larger than ``pi``) and each is shifted as a whole by
    the ``2 pi`` multiple that puts its first sample nearest ``start``.

    Parameters
    ----------
    design : Design
    x : array_like, shape (n, 4) [m, m, m, rad]
        Poses in time order, close enough that no revolute joint moves by ``pi`` or more
        between consecutive samples. ``phi`` may be wrapped or unwrapped.
    branch : (int, int)
        As for :func:`inverse`.
    start : array_like, shape (4,), optional
        Reference for the first sample (its ``d3`` is ignored). Without it, ``theta1`` and
        ``theta2`` start in ``(-pi, pi]`` and ``theta4`` starts at ``phi[0] - phik - theta2[0]``.
    singular_tol : float
        As for :func:`inverse` (the path must not touch a singular variety).

    Returns
    -------
    q : ndarray, shape (n, 4) [rad, rad, m, rad]
        ``forward(q)`` reproduces ``x`` (``phi`` modulo ``2 pi``). If ``x``'s ``phi`` is
        continuous (steps below ``pi``), then ``theta2 + theta4 + phik - phi`` is one constant
        multiple of ``2 pi`` along the whole path: zero when ``start`` is None, and zero with
        ``start`` whenever ``start``'s ``theta4`` is within ``pi`` of ``phi[0] - phik -
        theta2[0]`` (a ``start`` consistent with the first pose).

    Raises
    ------
    InputError
        ``x`` not of shape ``(n, 4)``, non-finite values, bad ``start``.
    UnreachableError, SingularityError
        As for :func:`inverse`, naming the sample.
    """
    sv, sd = _check_branch(branch)
    tol = _check_tol(singular_tol)
    xa = _as_batch("x", x, TASK_NAMES)
    if xa.ndim != 2:
        raise InputError(f"x: must have shape (n, 4) for a path, got shape {xa.shape}")
    q, _ = _inverse_core(design, xa, sv, sd, tol, True)
    if xa.shape[0] == 0:
        return q
    q[:, 0] = np.unwrap(q[:, 0])
    q[:, 1] = np.unwrap(q[:, 1])
    # theta4 follows phi: continuous wherever phi is, and exactly phi - phik - theta2 then.
    q[:, 3] = np.unwrap(np.unwrap(xa[:, 3]) - design.phik - q[:, 1])
    if start is None:
        return q
    ref = _as_batch("start", start, JOINT_NAMES)
    if ref.shape != (4,):
        raise InputError(f"start: must have shape (4,), got shape {ref.shape}")
    for j in _REVOLUTE:
        q[:, j] += TWO_PI * np.round((ref[j] - q[0, j]) / TWO_PI)
    return q


def arm_azimuth(design: Design, xyz: ArrayLike, *, sv: int = 1) -> FloatArray:
    """Azimuth ``theta1`` of the arm plane for transducer points, as the inverse model sets it.

    Parameters
    ----------
    design : Design
    xyz : array_like, shape (..., 3) [m]
        Points in F0.
    sv : {1, -1}
        Sign of ``V`` (branch ``sV``); the real manipulator is ``+1``.

    Returns
    -------
    theta1 : ndarray, shape (...) [rad], in ``(-pi, pi]``.

    Raises
    ------
    InputError
        Bad shape, non-finite values or ``sv``.
    UnreachableError
        A point inside the cylinder ``X^2 + Y^2 < zk^2`` (naming the first one).
    """
    if sv not in (1, -1):
        raise InputError(f"sv = {sv!r}: must be +1 or -1")
    p = _as_batch("xyz", xyz, ("X", "Y", "Z"))
    X, Y = p[..., 0], p[..., 1]
    zk = design.zk
    rr = X * X + Y * Y - zk * zk
    if (rr < 0.0).any():
        first = tuple(int(i) for i in np.argwhere(rr < 0.0)[0]) if rr.ndim else ()
        raise UnreachableError(
            f"{_sample_label('xyz', first)} = {np.array2string(p[first], precision=9)} is "
            f"unreachable: X^2 + Y^2 < zk^2 = {zk**2:.6g} m^2"
        )
    v = sv * np.sqrt(rr)
    return np.arctan2(Y * v - X * zk, X * v + Y * zk)


# --------------------------------------------------------------------------------------------
# instantaneous kinematics
# --------------------------------------------------------------------------------------------
def _terms(design: Design, q: FloatArray) -> dict[str, FloatArray]:
    t1, t2, d3, t4 = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    g = t2 + t4
    a = design.xk + design.a4
    b = design.yk
    c1, s1 = np.cos(t1), np.sin(t1)
    c2, s2 = np.cos(t2), np.sin(t2)
    cg, sg = np.cos(g), np.sin(g)
    rg = a * cg - b * sg  # d(zg)/dg = -rg
    zg = -a * sg - b * cg  # d(rg)/dg = zg
    rho = design.a1 + d3 * s2 + rg
    z = d3 * c2 + zg
    return {
        "c1": c1,
        "s1": s1,
        "c2": c2,
        "s2": s2,
        "rg": rg,
        "zg": zg,
        "rho": rho,
        "z": z,
        "d3": d3,
        "X": rho * c1 - design.zk * s1,
        "Y": rho * s1 + design.zk * c1,
    }


def jacobian(design: Design, q: ArrayLike) -> FloatArray:
    """Analytic Jacobian ``J = dx/dq``.

    With ``drho/dq = [0, Z, sin(theta2), -A sin(g) - yk cos(g)]`` the rows are::

        dX   = [-Y, Z c1, s2 c1, zg c1]       zg = -A sin(g) - yk cos(g)
        dY   = [ X, Z s1, s2 s1, zg s1]       rg =  A cos(g) - yk sin(g)
        dZ   = [ 0, a1 - rho, c2, -rg]
        dphi = [ 0, 1, 0, 1]

    Parameters
    ----------
    design : Design
    q : array_like, shape (..., 4) [rad, rad, m, rad]

    Returns
    -------
    J : ndarray, shape (..., 4, 4)
        ``J[..., i, j] = dx_i / dq_j`` (mixed units: m/rad, m/m, rad/rad).

    References
    ----------
    Paper section 2, instantaneous kinematics; ``det J = -d3 rho`` (eqs. 15-16).
    """
    q = _as_batch("q", q, JOINT_NAMES)
    t = _terms(design, q)
    c1, s1, z, zg = t["c1"], t["s1"], t["z"], t["zg"]
    s2 = t["s2"]
    jac = np.zeros(q.shape + (4,))
    jac[..., 0, 0] = -t["Y"]
    jac[..., 0, 1] = z * c1
    jac[..., 0, 2] = s2 * c1
    jac[..., 0, 3] = zg * c1
    jac[..., 1, 0] = t["X"]
    jac[..., 1, 1] = z * s1
    jac[..., 1, 2] = s2 * s1
    jac[..., 1, 3] = zg * s1
    jac[..., 2, 1] = design.a1 - t["rho"]
    jac[..., 2, 2] = t["c2"]
    jac[..., 2, 3] = -t["rg"]
    jac[..., 3, 1] = 1.0
    jac[..., 3, 3] = 1.0
    return jac


def _rates(t: dict[str, FloatArray], dq: FloatArray) -> dict[str, FloatArray]:
    """Time derivatives of the intermediate terms along ``dq``."""
    w1, w2, v3 = dq[..., 0], dq[..., 1], dq[..., 2]
    gd = w2 + dq[..., 3]
    d3, c2, s2, rg, zg = t["d3"], t["c2"], t["s2"], t["rg"], t["zg"]
    rho_dot = d3 * c2 * w2 + s2 * v3 + zg * gd
    z_dot = -d3 * s2 * w2 + c2 * v3 - rg * gd
    return {
        "w1": w1,
        "w2": w2,
        "gd": gd,
        "rho_dot": rho_dot,
        "z_dot": z_dot,
        "X_dot": rho_dot * t["c1"] - t["Y"] * w1,
        "Y_dot": rho_dot * t["s1"] + t["X"] * w1,
    }


def jacobian_dot(design: Design, q: ArrayLike, dq: ArrayLike) -> FloatArray:
    """Time derivative of the Jacobian, ``Jdot = d/dt J(q(t))`` at ``q`` moving with ``dq``.

    Parameters
    ----------
    design : Design
    q : array_like, shape (..., 4) [rad, rad, m, rad]
    dq : array_like, shape (..., 4) [rad/s, rad/s, m/s, rad/s]
        Broadcast against ``q``.

    Returns
    -------
    Jdot : ndarray, shape (..., 4, 4) [units of J per s]

    References
    ----------
    Paper section 2, acceleration model ``Xddot = Jdot Qdot + J Qddot``.
    """
    q, dq = _pair("q", q, "dq", dq)
    t = _terms(design, q)
    r = _rates(t, dq)
    c1, s1, w1, w2, gd = t["c1"], t["s1"], r["w1"], r["w2"], r["gd"]
    # columns 2..4 of the X, Y rows are a_j (c1, s1) with a = (Z, s2, zg)
    a_cols = (t["z"], t["s2"], t["zg"])
    a_dots = (r["z_dot"], t["c2"] * w2, -t["rg"] * gd)
    jd = np.zeros(q.shape + (4,))
    jd[..., 0, 0] = -r["Y_dot"]
    jd[..., 1, 0] = r["X_dot"]
    for j, (aj, ajd) in enumerate(zip(a_cols, a_dots, strict=True), start=1):
        jd[..., 0, j] = ajd * c1 - aj * s1 * w1
        jd[..., 1, j] = ajd * s1 + aj * c1 * w1
    jd[..., 2, 1] = -r["rho_dot"]
    jd[..., 2, 2] = -t["s2"] * w2
    jd[..., 2, 3] = -t["zg"] * gd
    return jd


def _pair(
    name_a: str, a: ArrayLike, name_b: str, b: ArrayLike, comps_b: tuple[str, ...] = JOINT_NAMES
) -> tuple[FloatArray, FloatArray]:
    aa = _as_batch(name_a, a, JOINT_NAMES)
    bb = _as_batch(name_b, b, comps_b)
    try:
        aa, bb = np.broadcast_arrays(aa, bb)
    except ValueError:
        raise InputError(
            f"{name_a} of shape {aa.shape} and {name_b} of shape {bb.shape} do not broadcast"
        ) from None
    return aa, bb


def task_velocity(design: Design, q: ArrayLike, dq: ArrayLike) -> FloatArray:
    """Forward velocity map ``xdot = J(q) qdot``.

    Parameters
    ----------
    design : Design
    q : array_like, shape (..., 4) [rad, rad, m, rad]
    dq : array_like, shape (..., 4) [rad/s, rad/s, m/s, rad/s]

    Returns
    -------
    dx : ndarray, shape (..., 4) [m/s, m/s, m/s, rad/s]
    """
    q, dq = _pair("q", q, "dq", dq)
    t = _terms(design, q)
    r = _rates(t, dq)
    out = np.empty(q.shape)
    out[..., 0] = r["X_dot"]
    out[..., 1] = r["Y_dot"]
    out[..., 2] = r["z_dot"]
    out[..., 3] = r["gd"]
    return out


def task_acceleration(design: Design, q: ArrayLike, dq: ArrayLike, ddq: ArrayLike) -> FloatArray:
    """Forward acceleration map ``xddot = Jdot(q, qdot) qdot + J(q) qddot``.

    Parameters
    ----------
    design : Design
    q, dq, ddq : array_like, shape (..., 4)
        Joint positions, velocities [/s] and accelerations [/s^2].

    Returns
    -------
    ddx : ndarray, shape (..., 4) [m/s^2, m/s^2, m/s^2, rad/s^2]
    """
    q, dq = _pair("q", q, "dq", dq)
    q, ddq = _pair("q", q, "ddq", ddq)
    dq = np.broadcast_to(dq, q.shape)
    jac = jacobian(design, q)
    jd = jacobian_dot(design, q, dq)
    return np.einsum("...ij,...j->...i", jd, dq) + np.einsum("...ij,...j->...i", jac, ddq)


def _check_regular(t: dict[str, FloatArray], q: FloatArray, tol: float) -> None:
    bad = (np.abs(t["rho"]) <= tol) | (np.abs(t["d3"]) <= tol)
    if not bad.any():
        return
    first = tuple(int(i) for i in np.argwhere(bad)[0]) if bad.ndim else ()
    rho, d3 = abs(float(t["rho"][first])), abs(float(t["d3"][first]))
    kinds = []
    if rho <= tol:
        kinds.append(f"type 1 (|rho| = {rho:.3g} m)")
    if d3 <= tol:
        kinds.append(f"type 2 (|d3| = {d3:.3g} m)")
    raise SingularityError(
        f"{_sample_label('q', first)} = {np.array2string(q[first], precision=9)} is singular, "
        f"{' and '.join(kinds)} <= singular_tol = {tol:g} m: J is not invertible"
    )


def _solve(t: dict[str, FloatArray], b: FloatArray, zk: float) -> FloatArray:
    """``J^-1 b`` in closed form (``J`` regular).

    The tangential part of ``(bx, by)`` gives ``w1 = dtheta1`` (over ``rho``), the radial
    part ``rho_dot = c1 bx + s1 by + zk w1``; the arm-plane rows then form a rotation by
    ``theta2`` of ``(d3 w2, v3)``.
    """
    c1, s1 = t["c1"], t["s1"]
    bx, by, bz, bphi = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    w1 = (c1 * by - s1 * bx) / t["rho"]
    rho_dot = c1 * bx + s1 * by + zk * w1
    e = rho_dot - t["zg"] * bphi  # = d3 c2 w2 + s2 v3
    f = bz + t["rg"] * bphi  # = -d3 s2 w2 + c2 v3
    c2, s2 = t["c2"], t["s2"]
    out = np.empty(b.shape)
    out[..., 0] = w1
    out[..., 1] = (c2 * e - s2 * f) / t["d3"]
    out[..., 2] = s2 * e + c2 * f
    out[..., 3] = bphi - out[..., 1]
    return out


def joint_velocity(
    design: Design, q: ArrayLike, dx: ArrayLike, *, singular_tol: float = DEFAULT_SINGULAR_TOL
) -> FloatArray:
    """Inverse velocity map ``qdot = J(q)^-1 xdot`` (closed form).

    Parameters
    ----------
    design : Design
    q : array_like, shape (..., 4) [rad, rad, m, rad]
    dx : array_like, shape (..., 4) [m/s, m/s, m/s, rad/s]
    singular_tol : float
        Configurations with ``|rho|`` or ``|d3|`` within it [m] raise.

    Returns
    -------
    dq : ndarray, shape (..., 4) [rad/s, rad/s, m/s, rad/s]

    Raises
    ------
    SingularityError
        Naming the first singular configuration.
    """
    tol = _check_tol(singular_tol)
    q, dx = _pair("q", q, "dx", dx, TASK_NAMES)
    t = _terms(design, q)
    _check_regular(t, q, tol)
    return _solve(t, dx, design.zk)


def joint_acceleration(
    design: Design,
    q: ArrayLike,
    dq: ArrayLike | None,
    dx: ArrayLike | None,
    ddx: ArrayLike,
    *,
    singular_tol: float = DEFAULT_SINGULAR_TOL,
) -> FloatArray:
    """Inverse acceleration map ``qddot = J^-1 (xddot - Jdot(q, qdot) qdot)``.

    Parameters
    ----------
    design : Design
    q : array_like, shape (..., 4) [rad, rad, m, rad]
    dq : array_like, shape (..., 4), or None
        Joint velocities; if None they are computed from ``dx``.
    dx : array_like, shape (..., 4), or None
        Task velocities; used only when ``dq`` is None.
    ddx : array_like, shape (..., 4) [m/s^2, m/s^2, m/s^2, rad/s^2]
    singular_tol : float
        As for :func:`joint_velocity`.

    Returns
    -------
    ddq : ndarray, shape (..., 4) [rad/s^2, rad/s^2, m/s^2, rad/s^2]
    """
    if dq is None:
        if dx is None:
            raise InputError("joint_acceleration: give dq or dx (both are None)")
        dq = joint_velocity(design, q, dx, singular_tol=singular_tol)
    tol = _check_tol(singular_tol)
    q, dq = _pair("q", q, "dq", dq)
    q, ddx = _pair("q", q, "ddx", ddx, TASK_NAMES)
    dq = np.broadcast_to(dq, q.shape)
    t = _terms(design, q)
    _check_regular(t, q, tol)
    jd = jacobian_dot(design, q, dq)
    return _solve(t, ddx - np.einsum("...ij,...j->...i", jd, dq), design.zk)


# --------------------------------------------------------------------------------------------
# the manipulator
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Manipulator:
    """A manipulator: its design and joint limits, with the kinematic model as methods.

    Parameters
    ----------
    design : Design
    limits : JointLimits

    The methods are the stable face of the module-level functions of the same names (which
    take the design as first argument); see those for the details.
    """

    design: Design = field(default_factory=Design)
    limits: JointLimits = field(default_factory=JointLimits)

    def __post_init__(self) -> None:
        if not isinstance(self.design, Design):
            raise InputError(f"design = {self.design!r}: must be a Design")
        if not isinstance(self.limits, JointLimits):
            raise InputError(f"limits = {self.limits!r}: must be a JointLimits")

    @classmethod
    def default(cls) -> Manipulator:
        """The documented default design and limits (``docs/default-design.md``)."""
        return cls(Design(), JointLimits())

    def forward(self, q: ArrayLike) -> FloatArray:
        """Direct geometric model; see :func:`forward`."""
        return forward(self.design, q)

    def inverse(
        self,
        x: ArrayLike,
        *,
        branch: tuple[int, int] = (1, 1),
        near: ArrayLike | None = None,
        singular_tol: float = DEFAULT_SINGULAR_TOL,
        on_error: str | OnError = OnError.RAISE,
    ) -> FloatArray | tuple[FloatArray, NDArray[np.bool_]]:
        """Inverse geometric model on one branch; see :func:`inverse`."""
        return inverse(
            self.design, x, branch=branch, near=near, singular_tol=singular_tol, on_error=on_error
        )

    def inverse_all(
        self,
        x: ArrayLike,
        *,
        near: ArrayLike | None = None,
        singular_tol: float = DEFAULT_SINGULAR_TOL,
        on_error: str | OnError = OnError.RAISE,
    ) -> FloatArray | tuple[FloatArray, NDArray[np.bool_]]:
        """All four branches, shape ``(..., 4, 4)``; see :func:`inverse_all`."""
        return inverse_all(self.design, x, near=near, singular_tol=singular_tol, on_error=on_error)

    def inverse_path(
        self,
        x: ArrayLike,
        *,
        branch: tuple[int, int] = (1, 1),
        start: ArrayLike | None = None,
        singular_tol: float = DEFAULT_SINGULAR_TOL,
    ) -> FloatArray:
        """Continuous inverse of an ``(n, 4)`` time sequence; see :func:`inverse_path`."""
        return inverse_path(self.design, x, branch=branch, start=start, singular_tol=singular_tol)

    def jacobian(self, q: ArrayLike) -> FloatArray:
        """``J(q)``, shape ``(..., 4, 4)``; see :func:`jacobian`."""
        return jacobian(self.design, q)

    def jacobian_dot(self, q: ArrayLike, dq: ArrayLike) -> FloatArray:
        """``Jdot(q, dq)``, shape ``(..., 4, 4)``; see :func:`jacobian_dot`."""
        return jacobian_dot(self.design, q, dq)

    def task_velocity(self, q: ArrayLike, dq: ArrayLike) -> FloatArray:
        """``xdot = J qdot``; see :func:`task_velocity`."""
        return task_velocity(self.design, q, dq)

    def task_acceleration(self, q: ArrayLike, dq: ArrayLike, ddq: ArrayLike) -> FloatArray:
        """``xddot = Jdot qdot + J qddot``; see :func:`task_acceleration`."""
        return task_acceleration(self.design, q, dq, ddq)

    def joint_velocity(
        self, q: ArrayLike, dx: ArrayLike, *, singular_tol: float = DEFAULT_SINGULAR_TOL
    ) -> FloatArray:
        """``qdot = J^-1 xdot``; see :func:`joint_velocity`."""
        return joint_velocity(self.design, q, dx, singular_tol=singular_tol)

    def joint_acceleration(
        self,
        q: ArrayLike,
        dq: ArrayLike | None,
        dx: ArrayLike | None,
        ddx: ArrayLike,
        *,
        singular_tol: float = DEFAULT_SINGULAR_TOL,
    ) -> FloatArray:
        """``qddot = J^-1 (xddot - Jdot qdot)``; see :func:`joint_acceleration`."""
        return joint_acceleration(self.design, q, dq, dx, ddx, singular_tol=singular_tol)

    def arm_azimuth(self, xyz: ArrayLike, *, sv: int = 1) -> FloatArray:
        """``theta1`` of the inverse model for points ``(..., 3)``; see :func:`arm_azimuth`."""
        return arm_azimuth(self.design, xyz, sv=sv)

    def transducer_axis(self, q: ArrayLike) -> FloatArray:
        """Transducer axis ``x_e``, shape ``(..., 3)``; see :func:`transducer_axis`."""
        return transducer_axis(self.design, q)
