"""The package's error hierarchy.

Every error pipescan raises on purpose derives from :class:`PipescanError`, so a caller can
catch the lot with one ``except``. Messages name the field (or sample), the value and the rule.

::

    PipescanError
    +-- InputError        bad arguments: wrong shape, NaN, out-of-domain values (also ValueError)
    |   +-- ParameterError  a parameter of a domain object breaks its rule (names the parameter)
    |   +-- ConfigError     a bad configuration key: missing, unknown, wrong type or value
    +-- UnreachableError  a pose outside the workspace (no real inverse)
    +-- SingularityError  a pose or configuration exactly on a singular variety
    +-- LimitError        impossible or inconsistent motion limits
"""

from __future__ import annotations

__all__ = [
    "PipescanError",
    "InputError",
    "ParameterError",
    "ConfigError",
    "UnreachableError",
    "SingularityError",
    "LimitError",
]


class PipescanError(Exception):
    """Base class of every error pipescan raises on purpose."""


class InputError(PipescanError, ValueError):
    """An argument is malformed: wrong shape, not finite, or outside its domain."""


class ParameterError(InputError):
    """A parameter of a domain object breaks its rule.

    Raised by the shared checks of :mod:`pipescan.validation`; the message has one format,
    ``Owner.parameter[index] = value: rule``. The config layer maps ``(owner, parameter)`` to
    the file key and re-raises it as a :class:`ConfigError` naming the key.

    Parameters
    ----------
    owner : str
        The class (or function) whose parameter it is, for example ``"ScanSpec"``.
    parameter : str
        The parameter's name, for example ``"sweep_length"``.
    value : object
        The offending value (shown shortened in the message).
    rule : str
        What the value must satisfy, for example ``"must be > 0 m"``.
    index : int, optional
        The element of a vector parameter (a joint's index).
    """

    def __init__(
        self, owner: str, parameter: str, value: object, rule: str, index: int | None = None
    ) -> None:
        self.owner = owner
        self.parameter = parameter
        self.value = value
        self.rule = rule
        self.index = index
        super().__init__(f"{self.name(owner)} = {short_repr(value)}: {rule}")

    def name(self, prefix: str) -> str:
        """``prefix.parameter[index]``: the parameter's name under ``prefix``."""
        where = f"{prefix}.{self.parameter}" if prefix else self.parameter
        return where if self.index is None else f"{where}[{self.index}]"


def short_repr(value: object, limit: int = 60) -> str:
    """``repr(value)``, cut to ``limit`` characters (a huge value is never echoed whole)."""
    try:
        text = repr(value)
    except Exception:  # noqa: BLE001 - a repr that fails must not hide the real error
        text = f"<{type(value).__name__}>"
    if len(text) > limit:
        text = text[: limit - 5] + "[...]"
    return text


class ConfigError(InputError):
    """A configuration key is missing, unknown, of the wrong type or breaks a rule.

    Parameters
    ----------
    key : str
        Dotted name of the offending key, for example ``"scan.spacing"``.
    message : str
        What is wrong, including the value and the rule.
    """

    def __init__(self, key: str, message: str) -> None:
        self.key = key
        super().__init__(f"{key}: {message}" if key else message)


class UnreachableError(PipescanError):
    """A task-space pose has no real inverse (it lies inside the type-1 cylinder)."""


class SingularityError(PipescanError):
    """A pose or configuration lies on a singular variety (within the named tolerance)."""


class LimitError(PipescanError):
    """Motion limits are impossible or inconsistent (for example a zero jerk limit)."""
