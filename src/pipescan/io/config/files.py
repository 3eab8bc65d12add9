"""Config text and files: TOML parsing, the built-in default and the example configs."""

from __future__ import annotations

import math
import os
import stat
import sys
import tomllib
from importlib import resources
from pathlib import Path

from pipescan.errors import ConfigError
from pipescan.geometry.welds import WELD_TYPES, Weld
from pipescan.geometry.welds.registry import load_weld_plugins
from pipescan.planning.plan_config import PlanConfig
from pipescan.planning.scan_spec import Pattern
from pipescan.validation import choice_rule

from .build import config_from_dict

__all__ = [
    "config_from_text",
    "load_config",
    "example_config",
    "MAX_CONFIG_BYTES",
    "MAX_DEPTH",
    "MAX_MAGNITUDE",
]

#: Largest config file read, in bytes (a config is a few kB).
MAX_CONFIG_BYTES = 1 << 20

#: Deepest nesting of tables and lists a config may have (a config needs 3).
MAX_DEPTH = 8

#: Largest magnitude of a number in a config: 1e9 m is beyond any pipe, 1e9 rad, s or m/s^3
#: beyond any scan or drive. A larger one is refused before it can overflow a computation.
MAX_MAGNITUDE = 1e9


def _deepest(text: str) -> int:
    """The deepest bracket nesting of TOML text (brackets in strings and comments count too,
    which only errs on the safe side)."""
    depth = deepest = 0
    for ch in text:
        if ch in "[{":
            depth += 1
            deepest = max(deepest, depth)
        elif ch in "]}":
            depth = max(depth - 1, 0)
    return deepest


def _dotted(path: tuple[object, ...]) -> tuple[str, int | None]:
    """The config key and list index of a place in the parsed data."""
    names = [str(p) for p in path if isinstance(p, str)]
    indices = [p for p in path if isinstance(p, int)]
    return ".".join(names), (indices[0] if indices else None)


def _check_values(data: object) -> None:
    """Refuse nesting deeper than :data:`MAX_DEPTH` and numbers beyond :data:`MAX_MAGNITUDE`."""
    stack: list[tuple[tuple[object, ...], object]] = [((), data)]
    while stack:
        path, value = stack.pop()
        if len(path) > MAX_DEPTH:
            key, _ = _dotted(path)
            raise ConfigError(key, f"nested more than {MAX_DEPTH} levels deep")
        if isinstance(value, dict):
            stack.extend(((*path, k), v) for k, v in value.items())
        elif isinstance(value, list):
            stack.extend(((*path, i), v) for i, v in enumerate(value))
        elif isinstance(value, bool):
            continue
        elif isinstance(value, int | float):
            if isinstance(value, float) and not math.isfinite(value):
                continue  # nan and inf are refused by each key's own rule
            if abs(value) > MAX_MAGNITUDE:
                key, index = _dotted(path)
                # an integer of 4000 digits is shown as a float, not echoed digit by digit
                shown = float(min(abs(value), 10**300)) * (1 if value > 0 else -1)
                raise ConfigError(key, f"must be at most {MAX_MAGNITUDE:g} in magnitude",
                                  value=shown, index=index)  # fmt: skip


def config_from_text(text: str, *, source: str = "<config>") -> PlanConfig:
    """Parse and validate TOML text.

    Raises
    ------
    ConfigError
        Not valid TOML (with the line), nested deeper than :data:`MAX_DEPTH`, a number beyond
        :data:`MAX_MAGNITUDE`, or a bad key.
    """
    if _deepest(text) > MAX_DEPTH:
        raise ConfigError("", f"{source}: nested more than {MAX_DEPTH} levels deep")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError("", f"{source}: not valid TOML: {str(exc)[:200]}") from None
    except (ValueError, RecursionError, MemoryError) as exc:  # an integer of 5000 digits
        raise ConfigError("", f"{source}: not a usable TOML file: {str(exc)[:120]}") from None
    _check_values(data)
    return config_from_dict(data, source=source)


def _read_config_file(p: Path) -> str:
    """The text of a config file: a regular file of at most :data:`MAX_CONFIG_BYTES`."""
    try:
        # not blocking: a named pipe opens at once, to be refused as not a regular file
        flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0)
        with os.fdopen(os.open(p, flags), "rb") as fh:
            info = os.fstat(fh.fileno())
            if not stat.S_ISREG(info.st_mode):
                raise ConfigError("", f"{p}: not a regular file (a config is a TOML file)")
            raw = fh.read(MAX_CONFIG_BYTES + 1)
    except OSError as exc:
        raise ConfigError("", f"{p}: cannot read the config: {exc.strerror or exc}") from None
    if len(raw) > MAX_CONFIG_BYTES:
        raise ConfigError("", f"{p}: larger than {MAX_CONFIG_BYTES} bytes (a config is a few kB)")
    try:
        return raw.decode("utf-8-sig")  # a leading BOM (Windows editors) is no error
    except UnicodeDecodeError:
        raise ConfigError("", f"{p}: not a UTF-8 text file") from None


def _data_text(name: str) -> str:
    return resources.files("pipescan").joinpath("data", name).read_text(encoding="utf-8")


def load_config(path: str | Path | None = None) -> PlanConfig:
    """Load a plan configuration from a TOML file, or the built-in default.

    Parameters
    ----------
    path : path-like or None
        The TOML file; None for the built-in default (the paper's branch weld, meandering
        scan on the run pipe).

    Returns
    -------
    PlanConfig

    Raises
    ------
    ConfigError
        The file cannot be read, is not a regular file, is larger than
        :data:`MAX_CONFIG_BYTES`, is not TOML, or has a bad key (one line naming it).
    """
    if path is None:
        return config_from_text(_data_text("default.toml"), source="<built-in default>")
    p = Path(path)
    return config_from_text(_read_config_file(p), source=str(p))


def _example_text(cls: type[Weld]) -> str:
    """The example config of a weld class: pipescan's own, else the one beside its module."""
    name = f"{cls.weld_type}.toml"
    if cls.__module__.startswith("pipescan."):
        return _data_text(name)
    module = sys.modules[cls.__module__]
    if module.__file__ is None:
        raise FileNotFoundError(name)
    return (Path(module.__file__).parent / name).read_text(encoding="utf-8")


def example_config(weld_type: str, pattern: str = "meander") -> str:
    """A commented, working example config for a weld type and scan pattern (TOML text).

    Parameters
    ----------
    weld_type : str
        A registered ``weld.type`` word (``"circumferential"``, ``"longitudinal"``,
        ``"elbow"``, ``"branch"``, ...); the example is the package's ``data/<word>.toml``, or
        for a weld type of another package the file ``<word>.toml`` beside its module.
    pattern : {"simple", "meander"}

    Raises
    ------
    ConfigError
        An unknown weld type or pattern, or a weld type without an example file.
    """
    load_weld_plugins()
    if weld_type not in WELD_TYPES:
        raise ConfigError("weld.type", choice_rule(WELD_TYPES), value=weld_type)
    patterns = [p.value for p in Pattern]
    if pattern not in patterns:
        raise ConfigError("scan.pattern", choice_rule(patterns), value=pattern)
    try:
        text = _example_text(WELD_TYPES[weld_type])
    except FileNotFoundError:
        raise ConfigError("weld.type", "has no example config", value=weld_type) from None
    marker = 'pattern = "meander"'
    if marker not in text:  # pragma: no cover - guards the shipped files
        raise ConfigError("scan.pattern", f"example {weld_type}.toml has no '{marker}' line")
    # padded to the marker's width, so the line's comment stays in its column
    text = text.replace(marker, f'pattern = "{pattern}"'.ljust(len(marker)), 1)
    if pattern == Pattern.SIMPLE.value:  # a phased array: the sector reaches the volume
        for line, new in _PHASED_ARRAY.items():
            text = text.replace(line, new, 1)
    return text


#: The probe lines of a meander example and their phased-array values for a simple scan: one
#: line along the weld examines the volume only through its sector, so the example takes a
#: 35-70 degree shear-wave sector with a 10 mm elevation aperture.
_PHASED_ARRAY = {
    "footprint = 0.0127              # m, width one pass examines (a 12.7 mm element)":
    "footprint = 0.010               # m, width one pass examines (10 mm elevation aperture)",
    "angles_deg = [60.0]             # deg, refracted angle [b], or a sectorial range [b1, b2]":
    "angles_deg = [35.0, 70.0]       # deg, the sector: one line covers the volume only through it",
}
