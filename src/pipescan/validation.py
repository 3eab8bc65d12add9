"""The shared checks of domain parameters: one helper per kind of rule, one message format.

Every frozen parameter object checks its invariants with these helpers when it is built. A
failure raises :class:`~pipescan.errors.ParameterError` naming the owner, the parameter (and the
element of a vector), the value and the rule, in the one format
``Owner.parameter[index] = value: rule``; the config layer alone turns ``(owner, parameter)``
into a file key.

Examples
--------
>>> check_number("MotionSpec", "speed", 0.03, gt=0.0, unit="m/s")
0.03
>>> check_number("MotionSpec", "speed", -1, gt=0.0, unit="m/s")
Traceback (most recent call last):
...
pipescan.errors.ParameterError: MotionSpec.speed = -1: must be > 0 m/s
"""

from __future__ import annotations

import enum
import math
import numbers
from collections.abc import Iterable
from typing import TypeVar

from pipescan.errors import ParameterError

__all__ = [
    "check_number",
    "check_numbers",
    "check_choice",
    "choice_rule",
    "set_number",
    "set_numbers",
    "set_choice",
]

E = TypeVar("E", bound=enum.Enum)


def _bound_rule(
    gt: float | None, ge: float | None, lt: float | None, le: float | None, unit: str
) -> str:
    parts = []
    for op, bound in ((">", gt), (">=", ge), ("<", lt), ("<=", le)):
        if bound is not None:
            parts.append(f"{op} {bound:.12g}")
    suffix = f" {unit}" if unit else ""
    return "must be " + " and ".join(parts) + suffix if parts else "must be a finite number"


def check_number(
    owner: str,
    name: str,
    value: object,
    *,
    gt: float | None = None,
    ge: float | None = None,
    lt: float | None = None,
    le: float | None = None,
    unit: str = "",
    index: int | None = None,
) -> float:
    """``value`` as a finite float within the given bounds.

    Parameters
    ----------
    owner, name : str
        The class and parameter the value belongs to (named in the error).
    value : object
        A real number (not a bool, not a string).
    gt, ge, lt, le : float, optional
        Strict and inclusive lower and upper bounds.
    unit : str
        The unit named in the rule (``"m"``, ``"rad"``...).
    index : int, optional
        The element of a vector parameter.

    Returns
    -------
    float

    Raises
    ------
    ParameterError
        Not a real number, not finite, or out of bounds.
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ParameterError(owner, name, value, "must be a number", index)
    try:
        out = float(value)
    except (OverflowError, ValueError):  # an int too large for a float
        raise ParameterError(owner, name, value, "must be a finite number", index) from None
    if not math.isfinite(out):
        raise ParameterError(owner, name, value, "must be a finite number", index)
    if (
        (gt is not None and not out > gt)
        or (ge is not None and not out >= ge)
        or (lt is not None and not out < lt)
        or (le is not None and not out <= le)
    ):
        raise ParameterError(owner, name, value, _bound_rule(gt, ge, lt, le, unit), index)
    return out


def check_numbers(
    owner: str,
    name: str,
    value: object,
    length: int,
    *,
    gt: float | None = None,
    ge: float | None = None,
    lt: float | None = None,
    le: float | None = None,
    unit: str = "",
    what: str = "values",
) -> tuple[float, ...]:
    """``value`` as a tuple of ``length`` finite floats, each within the bounds.

    ``what`` names the elements in the length rule (``"joint values"``); an element's error
    names its index.

    Raises
    ------
    ParameterError
        Not a sequence of ``length`` numbers, or an element that breaks the rule.
    """
    if isinstance(value, str | bytes) or not isinstance(value, Iterable):
        raise ParameterError(owner, name, value, f"must be a list of {length} {what}")
    items = list(value)
    if len(items) != length:
        raise ParameterError(
            owner, name, value, f"must be a list of {length} {what}, got {len(items)}"
        )
    return tuple(
        check_number(owner, name, v, gt=gt, ge=ge, lt=lt, le=le, unit=unit, index=i)
        for i, v in enumerate(items)
    )


def choice_rule(choices: Iterable[object]) -> str:
    """The rule of a choice: ``"must be one of 'a', 'b' or 'c'"``.

    >>> choice_rule(["simple", "meander"])
    "must be one of 'simple' or 'meander'"
    """
    words = [repr(c) for c in choices]
    if len(words) <= 1:
        return f"must be {''.join(words) or 'one of no choices'}"
    return f"must be one of {', '.join(words[:-1])} or {words[-1]}"


def check_choice(owner: str, name: str, value: object, choices: type[E]) -> E:
    """``value`` as a member of the enum ``choices`` (given as the member or its value)."""
    if isinstance(value, choices):
        return value
    try:
        return choices(value)
    except (ValueError, TypeError):
        rule = choice_rule(m.value for m in choices)
        raise ParameterError(owner, name, value, rule) from None


def set_number(obj: object, name: str, **rules: object) -> float:
    """Check the number field ``name`` of a frozen dataclass ``obj`` and store it as a float.

    A shorthand for ``__post_init__``: the owner named in the error is ``type(obj).__name__``;
    ``rules`` are those of :func:`check_number`.
    """
    value = check_number(type(obj).__name__, name, getattr(obj, name), **rules)  # type: ignore[arg-type]
    object.__setattr__(obj, name, value)
    return value


def set_numbers(obj: object, name: str, length: int, **rules: object) -> tuple[float, ...]:
    """Check the vector field ``name`` of a frozen dataclass ``obj``; store a tuple of floats.

    The counterpart of :func:`set_number` for :func:`check_numbers` (``rules`` are its own).
    """
    value = check_numbers(type(obj).__name__, name, getattr(obj, name), length, **rules)  # type: ignore[arg-type]
    object.__setattr__(obj, name, value)
    return value


def set_choice(obj: object, name: str, choices: type[E]) -> E:
    """Check the choice field ``name`` of a frozen dataclass ``obj``; store the enum member."""
    value = check_choice(type(obj).__name__, name, getattr(obj, name), choices)
    object.__setattr__(obj, name, value)
    return value
