"""The plan configuration: TOML -> checked tables -> frozen domain objects, with clear errors.

A config file has the tables ``[design]``, ``[limits]``, ``[weld]``, ``[part]``, ``[probe]``,
``[scan]``, ``[motion]`` and ``[checks]`` (every key, its unit, default and rule:
``docs/config.md``). Only ``weld.type`` is required; every other key takes the default of the
domain object it sets, and the weld keys are the fields of the weld type's class. Unknown keys
are an error. Every error is one line naming the dotted key, the value and the rule, raised as
:class:`~pipescan.errors.ConfigError`, for example::

    scan.spacing = -0.01: must be > 0 m
    limits.jerk[1] = -3: must be > 0
    scan.spcing: unknown key (valid: pattern, side, offset, ...)

This package is the only place that knows the file's keys: one table
(:mod:`~pipescan.io.config.keys`) maps each key to its domain parameter and back, and
:func:`as_config_error` turns a domain object's :class:`~pipescan.errors.ParameterError` into
the error naming the key (the CLI calls it around planning as well).

Without a file, :func:`load_config` returns the built-in default: the paper's branch weld with a
meandering scan on the run pipe (``pipescan/data/default.toml``).
"""

from __future__ import annotations

from pipescan.planning.plan_config import PlanConfig

from .build import config_from_dict, tables_as_used
from .files import config_from_text, example_config, load_config
from .keys import KEYS, TABLES, Key, Shape, as_config_error, key_of, weld_keys, weld_type_names

__all__ = [
    "PlanConfig",
    "load_config",
    "config_from_dict",
    "config_from_text",
    "example_config",
    "as_config_error",
    "key_of",
    "tables_as_used",
    "weld_keys",
    "weld_type_names",
    "WELD_TYPE_NAMES",
    "TABLES",
    "KEYS",
    "Key",
    "Shape",
]


def __getattr__(name: str) -> tuple[str, ...]:
    # WELD_TYPE_NAMES is read from the weld registry when asked for, so that it lists a weld
    # type registered after this module was imported
    if name == "WELD_TYPE_NAMES":
        return weld_type_names()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
