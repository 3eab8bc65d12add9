"""The inverse geometric model ``q = f^-1(x)``: closed form, four branches, continuous paths.

On branch ``(sV, sd)`` (each +1 or -1), with ``g = phi - phik`` and ``A = xk + a4``::

    V      = sV sqrt(X^2 + Y^2 - zk^2)          (real only if X^2 + Y^2 >= zk^2)
    theta1 = atan2(Y V - X zk, X V + Y zk)
    p      = V - a1 - A cos(g) + yk sin(g)      (= d3 sin(theta2))
    c      = Z + A sin(g) + yk cos(g)           (= d3 cos(theta2))
    d3     = sd sqrt(p^2 + c^2),   theta2 = atan2(p / d3, c / d3),   theta4 = g - theta2

The real manipulator works on ``(1, 1)``. The model degenerates on the singular varieties
(``d3 = 0``; ``X^2 + Y^2 = zk^2``, i.e. ``rho = 0``); poses within ``singular_tol`` of one raise
or are masked, and a pose 1e-7 m from one is regular. Revolute angles come out in
``(-pi, pi]`` unless a reference configuration ``near`` picks their ``2 pi``-equivalents, and
:func:`inverse_path` unwraps a time sequence. Branches, wrapping and tolerances are described
in ``docs/conventions.md`` and ``docs/kinematics.md``.

References
----------
Paper section 2, inverse geometric model (four solutions).
"""

from __future__ import annotations

import math
from enum import StrEnum
from typing import Literal, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import InputError, SingularityError, UnreachableError
from pipescan.kinematics._batch import (
    FloatArray,
    as_batch,
    check_branch,
    check_tolerance,
    first_index,
    sample_label,
)
from pipescan.kinematics.design import (
    BRANCHES,
    DEFAULT_SINGULAR_TOL,
    JOINT_NAMES,
    TASK_NAMES,
    Design,
)
from pipescan.kinematics.forward import mounting_offset

__all__ = [
    "OnError",
    "arm_azimuth",
    "inverse",
    "inverse_all",
    "inverse_path",
    "wrap_angle",
]

TWO_PI = 2.0 * math.pi
Masked = tuple[FloatArray, NDArray[np.bool_]]
"""``(q, ok)``: configurations with NaN rows where the flag ``ok`` is False."""
_REVOLUTE = (0, 1, 3)


class OnError(StrEnum):
    """What :func:`inverse` does with unreachable or exactly singular samples."""

    RAISE = "raise"
    """Raise :class:`UnreachableError` or :class:`SingularityError` naming the first one."""
    MASK = "mask"
    """Return ``(q, ok)``: NaN rows in ``q`` where ``ok`` is False."""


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


def _check_on_error(on_error: object) -> OnError:
    try:
        return OnError(on_error)  # type: ignore[arg-type]
    except ValueError:
        raise InputError(f"on_error = {on_error!r}: must be 'raise' or 'mask'") from None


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
    first = first_index(bad)
    label = f"{sample_label('x', first)} = {np.array2string(x[first], precision=9)}"
    if unreachable[first]:
        raise UnreachableError(
            f"{label} is unreachable: X^2 + Y^2 = {float(rr[first]) + design.zk * design.zk:.6g} "
            f"m^2 < zk^2 = {design.zk * design.zk:.6g} m^2 (inside the type-1 cylinder of "
            "radius |zk|)"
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
    ref = as_batch("near", near, JOINT_NAMES)
    try:
        ref = np.broadcast_to(ref, q.shape)
    except ValueError:
        raise InputError(
            f"near: must broadcast to the pose shape {q.shape}, got shape {np.shape(ref)}"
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
    with np.errstate(over="ignore", invalid="ignore"):  # overflow is found below, by sample
        rr = X * X + Y * Y - zk * zk  # = rho^2 = V^2
        v = np.sqrt(np.maximum(rr, 0.0))
        if sv < 0:
            v = -v
        q = np.empty(x.shape)
        q[..., 0] = np.arctan2(Y * v - X * zk, X * v + Y * zk)
        g = phi - design.phik
        rg, zg = mounting_offset(design, g)
        p = v - design.a1 - rg  # = d3 sin(theta2)
        c = Z - zg  # = d3 cos(theta2)
        d2 = p * p + c * c
        d3 = np.sqrt(d2)
        if sd < 0:
            d3 = -d3
            p = -p
            c = -c
        q[..., 1] = np.arctan2(p, c)
        q[..., 2] = d3
        q[..., 3] = wrap_angle(g - q[..., 1])
    overflow = ~(np.isfinite(rr) & np.isfinite(d2))
    if overflow.any() and raise_errors:
        _raise_overflow(x, overflow, design)
    tol2 = tol * tol
    bad = (rr <= tol2) | (d2 <= tol2) | overflow
    if not bad.any():
        return q, None
    if raise_errors:
        _raise_first_bad(x, rr, d2, tol, design, (sv, sd))
    q[bad] = np.nan
    return q, ~bad


def _raise_overflow(x: FloatArray, overflow: NDArray[np.bool_], design: Design) -> None:
    """Raise for the first sample whose squares overflow, naming its largest component."""
    first = first_index(overflow)
    row = x[first]
    comp = int(np.argmax(np.abs(row[:3])))
    raise InputError(
        f"{sample_label('x', first)}[{comp}] ({TASK_NAMES[comp]}) = {float(row[comp]):.6g} m: "
        f"the inverse overflows (with zk = {design.zk:.6g} m, a1 = {design.a1:.6g} m; "
        "positions and lengths must stay below about 1e154 m)"
    )


# on_error="raise" returns q; on_error="mask" returns (q, ok).
@overload
def inverse(
    design: Design, x: ArrayLike, *, branch: tuple[int, int] = ..., near: ArrayLike | None = ...,
    singular_tol: float = ..., on_error: Literal["raise", OnError.RAISE] = ...,
) -> FloatArray: ...
@overload
def inverse(
    design: Design, x: ArrayLike, *, branch: tuple[int, int] = ..., near: ArrayLike | None = ...,
    singular_tol: float = ..., on_error: Literal["mask", OnError.MASK],
) -> Masked: ...
@overload
def inverse(
    design: Design, x: ArrayLike, *, branch: tuple[int, int] = ..., near: ArrayLike | None = ...,
    singular_tol: float = ..., on_error: str | OnError = ...,
) -> FloatArray | Masked: ...
def inverse(
    design: Design,
    x: ArrayLike,
    *,
    branch: tuple[int, int] = (1, 1),
    near: ArrayLike | None = None,
    singular_tol: float = DEFAULT_SINGULAR_TOL,
    on_error: str | OnError = OnError.RAISE,
) -> FloatArray | Masked:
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
    Paper section 2, inverse geometric model.
    """
    sv, sd = check_branch(branch)
    tol = check_tolerance("singular_tol", singular_tol)
    mode = _check_on_error(on_error)
    xa = as_batch("x", x, TASK_NAMES)
    q, ok_or_none = _inverse_core(design, xa, sv, sd, tol, mode is OnError.RAISE)
    _snap_near(q, near)
    if mode is OnError.MASK:
        return q, (np.ones(xa.shape[:-1], dtype=bool) if ok_or_none is None else ok_or_none)
    return q


@overload
def inverse_all(
    design: Design, x: ArrayLike, *, near: ArrayLike | None = ..., singular_tol: float = ...,
    on_error: Literal["raise", OnError.RAISE] = ...,
) -> FloatArray: ...
@overload
def inverse_all(
    design: Design, x: ArrayLike, *, near: ArrayLike | None = ..., singular_tol: float = ...,
    on_error: Literal["mask", OnError.MASK],
) -> Masked: ...
@overload
def inverse_all(
    design: Design, x: ArrayLike, *, near: ArrayLike | None = ..., singular_tol: float = ...,
    on_error: str | OnError = ...,
) -> FloatArray | Masked: ...
def inverse_all(
    design: Design,
    x: ArrayLike,
    *,
    near: ArrayLike | None = None,
    singular_tol: float = DEFAULT_SINGULAR_TOL,
    on_error: str | OnError = OnError.RAISE,
) -> FloatArray | Masked:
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
    tol = check_tolerance("singular_tol", singular_tol)
    mode = _check_on_error(on_error)
    xa = as_batch("x", x, TASK_NAMES)
    out = np.empty(xa.shape[:-1] + (4, 4))
    ok = np.ones(xa.shape[:-1] + (4,), dtype=bool)
    for k, (sv, sd) in enumerate(BRANCHES):
        out[..., k, :], ok_k = _inverse_core(design, xa, sv, sd, tol, mode is OnError.RAISE)
        if ok_k is not None:
            ok[..., k] = ok_k
    if near is not None:  # near broadcasts against the poses: add the branch axis
        _snap_near(out, as_batch("near", near, JOINT_NAMES)[..., None, :])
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
    sv, sd = check_branch(branch)
    tol = check_tolerance("singular_tol", singular_tol)
    xa = as_batch("x", x, TASK_NAMES)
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
    ref = as_batch("start", start, JOINT_NAMES)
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
    p = as_batch("xyz", xyz, ("X", "Y", "Z"))
    X, Y = p[..., 0], p[..., 1]
    zk = design.zk
    with np.errstate(over="ignore", invalid="ignore"):
        rr = X * X + Y * Y - zk * zk
    if not np.isfinite(rr).all():
        first = first_index(~np.isfinite(rr))
        comp = int(np.argmax(np.abs(p[first][:2])))
        raise InputError(
            f"{sample_label('xyz', first)}[{comp}] = {float(p[first][comp]):.6g} m: too large, "
            f"its square overflows (with zk = {zk:.6g} m)"
        )
    if (rr < 0.0).any():
        first = first_index(rr < 0.0)
        raise UnreachableError(
            f"{sample_label('xyz', first)} = {np.array2string(p[first], precision=9)} is "
            f"unreachable: X^2 + Y^2 < zk^2 = {zk * zk:.6g} m^2"
        )
    v = sv * np.sqrt(rr)
    return np.arctan2(Y * v - X * zk, X * v + Y * zk)
