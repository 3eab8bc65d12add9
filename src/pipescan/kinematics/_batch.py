"""Checks of the kinematics functions' arguments (private to the kinematics package).

Every failure raises :class:`~pipescan.errors.InputError` naming the argument, in one format:
``name = value: rule`` for a value (``q[1] = [...]: component d3 is nan; ...``, ``branch =
(1, 0): ...``) and ``name: rule, got shape S`` for an array of the wrong shape.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import InputError
from pipescan.kinematics.design import JOINT_NAMES

__all__ = [
    "FloatArray",
    "as_batch",
    "broadcast_pair",
    "check_branch",
    "check_finite",
    "check_tolerance",
    "first_index",
    "sample_label",
]

FloatArray = NDArray[np.float64]


def sample_label(name: str, index: tuple[int, ...]) -> str:
    """``name[i, j]`` for the sample at ``index`` of a batch (``name`` for a single one)."""
    if not index:
        return name
    return f"{name}[{', '.join(str(int(i)) for i in index)}]"


def first_index(mask: NDArray[np.bool_]) -> tuple[int, ...]:
    """Index of the first True entry of a mask known to have one (``()`` for a 0-d mask)."""
    return tuple(int(i) for i in np.argwhere(mask)[0]) if mask.ndim else ()


def as_batch(name: str, value: ArrayLike, components: tuple[str, ...]) -> FloatArray:
    """``value`` as a float array of shape ``(..., len(components))``, every entry finite.

    One cheap pass (a sum) decides whether every entry is finite; only if not is the first bad
    sample located and named.

    Raises
    ------
    InputError
        Not numbers, the wrong last-axis size, or a non-finite entry (naming the sample and
        the component).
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
            first = first_index(bad)
            sample, comp = first[:-1], first[-1]
            raise InputError(
                f"{sample_label(name, sample)} = {np.array2string(arr[sample], precision=6)}: "
                f"component {components[comp]} is {arr[first]}; every value must be finite"
            )
    return arr


def broadcast_pair(
    name_a: str, a: ArrayLike, name_b: str, b: ArrayLike, comps_b: tuple[str, ...] = JOINT_NAMES
) -> tuple[FloatArray, FloatArray]:
    """A configuration batch ``a`` and a second batch ``b``, checked and broadcast together."""
    aa = as_batch(name_a, a, JOINT_NAMES)
    bb = as_batch(name_b, b, comps_b)
    try:
        aa, bb = np.broadcast_arrays(aa, bb)
    except ValueError:
        raise InputError(
            f"{name_b}: must broadcast against {name_a} of shape {aa.shape}, got shape {bb.shape}"
        ) from None
    return aa, bb


def check_finite(name: str, value: object) -> float:
    """``value`` as a finite float (not a bool)."""
    if not isinstance(value, bool):
        try:
            out = float(value)  # type: ignore[arg-type]
        except (TypeError, ValueError):
            out = math.nan
        if math.isfinite(out):
            return out
    raise InputError(f"{name} = {value!r}: must be a finite number")


def check_tolerance(name: str, value: object) -> float:
    """A distance tolerance [m]: a finite float ``>= 0``."""
    rule = "must be a finite number >= 0 [m]"
    if isinstance(value, bool):
        raise InputError(f"{name} = {value!r}: {rule}")
    try:
        out = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        out = math.nan
    if not (math.isfinite(out) and out >= 0.0):
        raise InputError(f"{name} = {value!r}: {rule}")
    return out


def check_branch(branch: object) -> tuple[int, int]:
    """``branch`` as the sign pair ``(sV, sd)``, each +1 or -1."""
    items = tuple(branch) if isinstance(branch, Iterable) else ()
    if len(items) != 2:
        raise InputError(f"branch = {branch!r}: must be a pair (sV, sd) of +1 or -1")
    if any(s not in (1, -1) for s in items):
        raise InputError(f"branch = {branch!r}: sV and sd must each be +1 or -1")
    sv, sd = (1 if s == 1 else -1 for s in items)
    return sv, sd
