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
    "short_repr",
]


class _NoValue:
    """The type of the marker for "no value given" (``None`` is a value)."""

    def __repr__(self) -> str:
        return "<no value>"

    def __reduce__(self) -> str:
        return "_NO_VALUE"  # unpickles as the one marker


_NO_VALUE = _NoValue()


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

    def __reduce__(self) -> tuple[type, tuple[object, ...]]:
        # rebuilt from the fields (an exception pickles its args by default), so that the
        # error crosses a process boundary intact
        return (type(self), (self.owner, self.parameter, self.value, self.rule, self.index))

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

    The message is one line: ``key[index] = value: rule`` when a value is given, else
    ``key: message`` (or the message alone without a key).

    Parameters
    ----------
    key : str
        Dotted name of the offending key, ``table.key`` (``""`` for an error
        of the whole file, such as invalid TOML).
    message : str
        What is wrong: the rule the value breaks, or the whole reason.
    value : object, optional
        The offending value (shown shortened).
    index : int, optional
        The element of a list key (a joint's index).

    Examples
    --------
    >>> str(ConfigError("table.key", "must be > 0 m", value=-0.01))
    'table.key = -0.01: must be > 0 m'
    >>> str(ConfigError("table.vector", "must be > 0", value=-3, index=1))
    'table.vector[1] = -3: must be > 0'
    >>> str(ConfigError("table.flag", "must be a number", value=True))
    'table.flag = true: must be a number'
    >>> str(ConfigError("table.name", "unknown key (valid: key, vector)"))
    'table.name: unknown key (valid: key, vector)'
    """

    def __init__(
        self, key: str, message: str, *, value: object = _NO_VALUE, index: int | None = None
    ) -> None:
        self.key = key
        self.rule = message
        self.value = value
        self.index = index
        where = key if index is None else f"{key}[{index}]"
        if value is not _NO_VALUE:
            # a bool as the config file spells it (``true``), everything else as Python does
            shown = str(value).lower() if isinstance(value, bool) else short_repr(value)
            text = f"{where} = {shown}: {message}"
        else:
            text = f"{where}: {message}" if where else message
        super().__init__(text)

    def __reduce__(self) -> tuple[object, tuple[object, ...]]:
        return (_config_error, (type(self), self.key, self.rule, self.value, self.index))


def _config_error(
    cls: type[ConfigError], key: str, rule: str, value: object, index: int | None
) -> ConfigError:
    """Rebuild a pickled :class:`ConfigError` from its fields."""
    return cls(key, rule, value=value, index=index)


class UnreachableError(PipescanError):
    """A task-space pose has no real inverse (it lies inside the type-1 cylinder)."""


class SingularityError(PipescanError):
    """A pose or configuration lies on a singular variety (within the named tolerance)."""


class LimitError(PipescanError):
    """Motion limits are impossible or inconsistent (for example a zero jerk limit)."""
