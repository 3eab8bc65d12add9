"""The package's error hierarchy.

Every error pipescan raises on purpose derives from :class:`PipescanError`, so a caller can
catch the lot with one ``except``. Messages name the field (or sample), the value and the rule.

::

    PipescanError
    +-- InputError        bad arguments: wrong shape, NaN, out-of-domain values (also ValueError)
    |   +-- ConfigError   a bad configuration key: missing, unknown, wrong type or value
    +-- UnreachableError  a pose outside the workspace (no real inverse)
    +-- SingularityError  a pose or configuration exactly on a singular variety
    +-- LimitError        impossible or inconsistent motion limits
"""

from __future__ import annotations

__all__ = [
    "PipescanError",
    "InputError",
    "ConfigError",
    "UnreachableError",
    "SingularityError",
    "LimitError",
]


class PipescanError(Exception):
    """Base class of every error pipescan raises on purpose."""


class InputError(PipescanError, ValueError):
    """An argument is malformed: wrong shape, not finite, or outside its domain."""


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
