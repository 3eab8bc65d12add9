"""The plan configuration: TOML -> validated models -> frozen domain objects, with clear errors.

A config file has the tables ``[design]``, ``[limits]``, ``[weld]``, ``[scan]``, ``[motion]`` and
``[checks]`` of ``DESIGN.md``. Only ``weld.type`` is required; every other key has a default
(``docs/config.md``), and the defaults of the weld keys depend on the weld type. Unknown keys
are an error. Every error is one line naming the dotted key, the value and the rule, raised as
:class:`~pipescan.errors.ConfigError`, for example::

    scan.spacing = -0.01: must be > 0
    scan.spcing: unknown key (valid: pattern, side, offset, ...)

Without a file, :func:`load_config` returns the built-in default: the paper's branch weld with a
meandering scan on the run pipe (``pipescan/data/default.toml``).
"""

from __future__ import annotations

import math
import re
import tomllib
from collections.abc import Callable, Mapping
from dataclasses import fields
from importlib import resources
from pathlib import Path
from typing import Annotated, Any, Literal, TypeVar

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from pipescan.errors import ConfigError, ParameterError, PipescanError, short_repr
from pipescan.geometry.arclength import ArcLengthMethod, SpacingMode
from pipescan.geometry.welds import (
    WELD_TYPES,
    BranchWeld,
    CircumferentialWeld,
    ElbowWeld,
    LongitudinalWeld,
)
from pipescan.kinematics.manipulator import Design, JointLimits, Manipulator
from pipescan.planning.checks_spec import ChecksSpec
from pipescan.planning.motion_spec import MotionSpec
from pipescan.planning.plan_config import PlanConfig
from pipescan.planning.scan_spec import Pattern, ScanSpec

__all__ = [
    "PlanConfig",
    "load_config",
    "config_from_dict",
    "config_from_text",
    "example_config",
    "WELD_TYPE_NAMES",
    "TABLES",
    "as_config_error",
]

#: The weld types, as the config's ``weld.type`` words.
WELD_TYPE_NAMES: tuple[str, ...] = ("circumferential", "longitudinal", "elbow", "branch")
#: The tables of a config file, in order.
TABLES: tuple[str, ...] = ("design", "limits", "weld", "scan", "motion", "checks")

T = TypeVar("T")

# --------------------------------------------------------------------------------------------
# pydantic models of the tables (their defaults are the documented defaults)
# --------------------------------------------------------------------------------------------
_Positive = Annotated[float, Field(gt=0.0)]
_NonNegative = Annotated[float, Field(ge=0.0)]
_Four = Annotated[list[float], Field(min_length=4, max_length=4)]
_FourPositive = Annotated[list[_Positive], Field(min_length=4, max_length=4)]

_DESIGN = Design()
_LIMITS = JointLimits()
_MOTION = MotionSpec()
_CHECKS = ChecksSpec()


class _Table(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False, frozen=True)


class DesignTable(_Table):
    a1: float = _DESIGN.a1
    a4: float = _DESIGN.a4
    xk: float = _DESIGN.xk
    yk: float = _DESIGN.yk
    zk: float = _DESIGN.zk
    phik: float = _DESIGN.phik


class LimitsTable(_Table):
    position_min: _Four = Field(default_factory=lambda: list(_LIMITS.position_min))
    position_max: _Four = Field(default_factory=lambda: list(_LIMITS.position_max))
    velocity: _FourPositive = Field(default_factory=lambda: list(_LIMITS.velocity))
    acceleration: _FourPositive = Field(default_factory=lambda: list(_LIMITS.acceleration))
    jerk: _FourPositive = Field(default_factory=lambda: list(_LIMITS.jerk))


# The weld keys' defaults are the weld classes' own (the documented default geometry).
class CircumferentialTable(_Table):
    type: Literal["circumferential"] = "circumferential"
    radius: _Positive = CircumferentialWeld.radius
    z_weld: float = CircumferentialWeld.z_weld


class LongitudinalTable(_Table):
    type: Literal["longitudinal"] = "longitudinal"
    radius: _Positive = LongitudinalWeld.radius
    azimuth: float = LongitudinalWeld.azimuth
    z_start: float = LongitudinalWeld.z_start
    z_end: float = LongitudinalWeld.z_end


class ElbowTable(_Table):
    type: Literal["elbow"] = "elbow"
    radius: _Positive = ElbowWeld.radius
    bend_radius: _Positive = ElbowWeld.bend_radius
    bend_azimuth: float = ElbowWeld.bend_azimuth
    bend_angle: Annotated[float, Field(gt=0.0, le=math.pi)] = ElbowWeld.bend_angle
    z_weld: float = ElbowWeld.z_weld


class BranchTable(_Table):
    type: Literal["branch"] = "branch"
    r1: _Positive = BranchWeld.r1
    r2: _Positive = BranchWeld.r2
    z0k: float = BranchWeld.z0k
    gamma: float = BranchWeld.gamma


_WELD_TABLES: dict[str, type[_Table]] = {
    "circumferential": CircumferentialTable,
    "longitudinal": LongitudinalTable,
    "elbow": ElbowTable,
    "branch": BranchTable,
}


class ScanTable(_Table):
    pattern: Literal["simple", "meander"] = "meander"
    side: str | None = None
    offset: _NonNegative = 0.010
    sweep_length: _Positive = 0.10
    spacing: _Positive = 0.030
    resolution: _Positive = 0.006
    start_angle: float | None = None
    span: _Positive | None = None
    spacing_mode: Literal["fixed", "even"] = "fixed"
    standoff: _Positive = _MOTION.standoff
    arc_length_method: Literal["exact", "taylor", "equidistant"] = "exact"


class MotionTable(_Table):
    speed: _Positive = _MOTION.speed
    acceleration: _Positive = _MOTION.acceleration
    jerk: _Positive = _MOTION.jerk
    sample_time: _Positive = _MOTION.sample_time
    home: _Four = Field(default_factory=lambda: list(_MOTION.home))


class ChecksTable(_Table):
    min_d3: _Positive = _CHECKS.min_d3
    min_rho: _Positive = _CHECKS.min_rho
    tilt_limit_deg: Annotated[float, Field(gt=0.0, lt=90.0)] = _CHECKS.tilt_limit_deg
    max_spacing_error: _Positive = _CHECKS.max_spacing_error


_TABLE_MODELS: dict[str, type[_Table]] = {
    "design": DesignTable,
    "limits": LimitsTable,
    "scan": ScanTable,
    "motion": MotionTable,
    "checks": ChecksTable,
}


# --------------------------------------------------------------------------------------------
# errors
# --------------------------------------------------------------------------------------------
def _config_error(key: str, text: str) -> ConfigError:
    """A ConfigError whose message is exactly ``text`` (which already names ``key``)."""
    err = ConfigError("", text)
    err.key = key
    return err


def _dotted(prefix: str, loc: tuple[Any, ...]) -> str:
    key = prefix
    for part in loc:
        key += f"[{part}]" if isinstance(part, int) else (f".{part}" if key else str(part))
    return key


_RULES: dict[str, Callable[[Mapping[str, Any]], str]] = {
    "greater_than": lambda c: f"must be > {c['gt']:g}",
    "greater_than_equal": lambda c: f"must be >= {c['ge']:g}",
    "less_than": lambda c: f"must be < {c['lt']:g}",
    "less_than_equal": lambda c: f"must be <= {c['le']:g}",
    "finite_number": lambda c: "must be a finite number",
    "float_type": lambda c: "must be a number",
    "float_parsing": lambda c: "must be a number",
    "int_type": lambda c: "must be an integer",
    "string_type": lambda c: "must be a string",
    "list_type": lambda c: "must be a list of 4 numbers, one per joint",
    "too_short": lambda c: f"must have {c.get('min_length')} values, one per joint",
    "too_long": lambda c: f"must have {c.get('max_length')} values, one per joint",
    "literal_error": lambda c: f"must be one of {c.get('expected')}",
    "model_type": lambda c: "must be a table",
    "dict_type": lambda c: "must be a table",
}


def _from_validation(prefix: str, model: type[_Table], exc: ValidationError) -> ConfigError:
    """The first pydantic error as one line naming the dotted key, the value and the rule."""
    err = exc.errors(include_url=False)[0]
    loc = tuple(err.get("loc", ()))
    key = _dotted(prefix, loc)
    kind = err.get("type", "")
    if kind == "extra_forbidden":
        valid = ", ".join(model.model_fields)
        return _config_error(key, f"{key}: unknown key (valid: {valid})")
    if kind == "missing":
        return _config_error(key, f"{key}: missing (required)")
    rule_of = _RULES.get(kind)
    rule = rule_of(err.get("ctx") or {}) if rule_of else str(err.get("msg", "invalid"))
    return _config_error(key, f"{key} = {err.get('input')!r}: {rule}")


def _validate(prefix: str, model: type[_Table], data: object) -> _Table:
    if not isinstance(data, Mapping):
        raise _config_error(prefix, f"{prefix} = {data!r}: must be a table")
    try:
        return model.model_validate(dict(data))
    except ValidationError as exc:
        raise _from_validation(prefix, model, exc) from None


def _build(table: str, make: Callable[[], T]) -> T:
    """Build a domain object; re-raise its error as a ConfigError naming the key."""
    try:
        return make()
    except ConfigError:
        raise
    except PipescanError as exc:
        text = str(exc)
        first = text.split(" ", 1)[0].split("[", 1)[0].rstrip(":")
        if first.startswith(f"{table}."):
            raise _config_error(first, text) from None
        raise _config_error(table, f"{table}: {text}") from None


# --------------------------------------------------------------------------------------------
# the plan configuration
# --------------------------------------------------------------------------------------------
def config_from_dict(data: Mapping[str, Any], *, source: str = "<config>") -> PlanConfig:
    """Validate a config given as nested dicts (the parsed TOML).

    Raises
    ------
    ConfigError
        One line naming the first bad key, its value and the rule.
    """
    if not isinstance(data, Mapping):
        raise _config_error("", f"the config must be a table of tables, got {data!r}")
    for name in data:
        if name not in TABLES:
            raise _config_error(name, f"{name}: unknown key (valid: {', '.join(TABLES)})")
    tables: dict[str, _Table] = {}
    for name, model in _TABLE_MODELS.items():
        tables[name] = _validate(name, model, data.get(name, {}))

    weld_data = data.get("weld")
    if weld_data is None:
        valid = ", ".join(repr(t) for t in WELD_TYPE_NAMES)
        raise _config_error("weld.type", f"weld.type: missing (required; one of {valid})")
    if not isinstance(weld_data, Mapping):
        raise _config_error("weld", f"weld = {weld_data!r}: must be a table")
    if "type" not in weld_data:
        valid = ", ".join(repr(t) for t in WELD_TYPE_NAMES)
        raise _config_error("weld.type", f"weld.type: missing (required; one of {valid})")
    wtype = weld_data["type"]
    if not isinstance(wtype, str) or wtype not in _WELD_TABLES:
        valid = ", ".join(repr(t) for t in WELD_TYPE_NAMES)
        raise _config_error("weld.type", f"weld.type = {wtype!r}: must be one of {valid}")
    weld_table = _validate("weld", _WELD_TABLES[wtype], weld_data)

    design_t, limits_t = tables["design"], tables["limits"]
    scan_t, motion_t, checks_t = tables["scan"], tables["motion"], tables["checks"]
    design = _build("design", lambda: Design(**design_t.model_dump()))
    limits = _build("limits", lambda: JointLimits(**limits_t.model_dump()))
    manipulator = _build("design", lambda: Manipulator(design, limits))
    weld_kwargs = weld_table.model_dump(exclude={"type"})
    weld = _build("weld", lambda: WELD_TYPES[wtype](**weld_kwargs))

    sd = scan_t.model_dump()
    side = _build(
        "scan", lambda: weld.check_side(sd["side"] if sd["side"] is not None else weld.sides[0])
    )
    spec = _build(
        "scan",
        lambda: ScanSpec(
            pattern=Pattern(sd["pattern"]),
            side=side,
            offset=sd["offset"],
            sweep_length=sd["sweep_length"],
            spacing=sd["spacing"],
            resolution=sd["resolution"],
            start_angle=sd["start_angle"],
            span=sd["span"],
            spacing_mode=SpacingMode(sd["spacing_mode"]),
            method=ArcLengthMethod(sd["arc_length_method"]),
        ),
    )
    md = motion_t.model_dump()
    motion = _build("motion", lambda: MotionSpec(standoff=sd["standoff"], **md))
    for j, (lo, hi, h) in enumerate(
        zip(limits.position_min, limits.position_max, motion.home, strict=True)
    ):
        if not lo <= h <= hi:
            raise _config_error(
                "motion.home",
                f"motion.home[{j}] = {h!r}: must lie within the joint limits "
                f"[{lo!r}, {hi!r}] (limits.position_min/max[{j}])",
            )
    checks = _build("checks", lambda: ChecksSpec(**checks_t.model_dump()))

    start = spec.start_angle if spec.start_angle is not None else weld.default_start
    used_scan = dict(sd)
    used_scan["side"] = side.value
    used_scan["start_angle"] = float(start)
    if used_scan["span"] is None:
        used_scan["span"] = _build("scan", lambda: float(weld.max_span(start)))
    used_motion: dict[str, Any] = {
        f.name: getattr(motion, f.name) for f in fields(motion) if f.name != "standoff"
    }  # scan.standoff is reported with the scan table, where the config has it
    used_motion["home"] = list(motion.home)
    used: dict[str, Mapping[str, Any]] = {
        "design": design.as_dict(),
        "limits": limits.as_dict(),
        "weld": weld_table.model_dump(),
        "scan": used_scan,
        "motion": used_motion,
        "checks": {f.name: getattr(checks, f.name) for f in fields(checks)},
    }
    return PlanConfig(
        manipulator=manipulator,
        weld=weld,
        side=side,
        scan=spec,
        motion=motion,
        checks=checks,
        tables=used,
        source=source,
    )


def config_from_text(text: str, *, source: str = "<config>") -> PlanConfig:
    """Parse and validate TOML text.

    Raises
    ------
    ConfigError
        Not valid TOML (with the line), or a bad key.
    """
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise _config_error("", f"{source}: not valid TOML: {exc}") from None
    return config_from_dict(data, source=source)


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
        The file cannot be read, is not TOML, or has a bad key (one line naming it).
    """
    if path is None:
        return config_from_text(_data_text("default.toml"), source="<built-in default>")
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8-sig")  # a leading BOM (Windows editors) is no error
    except OSError as exc:
        raise _config_error("", f"{p}: cannot read the config: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise _config_error("", f"{p}: not a UTF-8 text file") from None
    return config_from_text(text, source=str(p))


def example_config(weld_type: str, pattern: str = "meander") -> str:
    """A commented, working example config for a weld type and scan pattern (TOML text).

    Parameters
    ----------
    weld_type : {"circumferential", "longitudinal", "elbow", "branch"}
    pattern : {"simple", "meander"}

    Raises
    ------
    ConfigError
        An unknown weld type or pattern.
    """
    if weld_type not in WELD_TYPE_NAMES:
        valid = ", ".join(repr(t) for t in WELD_TYPE_NAMES)
        raise _config_error("weld.type", f"weld.type = {weld_type!r}: must be one of {valid}")
    if pattern not in ("simple", "meander"):
        raise _config_error(
            "scan.pattern", f"scan.pattern = {pattern!r}: must be one of 'simple', 'meander'"
        )
    text = _data_text(f"{weld_type}.toml")
    marker = 'pattern = "meander"'
    if marker not in text:  # pragma: no cover - guards the shipped files
        raise _config_error("scan.pattern", f"example {weld_type}.toml has no '{marker}' line")
    # padded to the marker's width, so the line's comment stays in its column
    return text.replace(marker, f'pattern = "{pattern}"'.ljust(len(marker)), 1)


# --------------------------------------------------------------------------------------------
# parameter errors found while planning
# --------------------------------------------------------------------------------------------
_OWNER_TABLES: dict[str, str] = {
    "ScanSpec": "scan", "MotionSpec": "motion", "Design": "design", "JointLimits": "limits",
    "ChecksSpec": "checks", "CircumferentialWeld": "weld", "LongitudinalWeld": "weld",
    "ElbowWeld": "weld", "BranchWeld": "weld",
}  # fmt: skip
_PARAMETER_KEYS: dict[tuple[str, str], str] = {("MotionSpec", "standoff"): "scan.standoff"}


def _key_of(owner: str, parameter: str) -> str:
    key = _PARAMETER_KEYS.get((owner, parameter))
    return key if key is not None else f"{_OWNER_TABLES.get(owner, owner)}.{parameter}"


def _keys_in(text: str) -> str:
    """``text`` with every ``Owner.parameter`` name replaced by its file key."""
    return re.sub(
        r"\b([A-Z][A-Za-z]*)\.([a-z_][a-z0-9_]*)",
        lambda m: _key_of(m[1], m[2]) if m[1] in _OWNER_TABLES else m[0],
        text,
    )


def as_config_error(exc: PipescanError) -> ConfigError:
    """An error found while planning, as the one-line ConfigError naming the file keys.

    A :class:`ParameterError` ``MotionSpec.sample_time = 5.0: ...`` becomes
    ``motion.sample_time = 5.0: ...``; in any other error's message (an unreachable pose with
    its hint) every ``Owner.parameter`` name becomes its key. An owner that no table holds
    keeps its own name.
    """
    if not isinstance(exc, ParameterError):
        return _config_error("", _keys_in(str(exc)))
    key = _key_of(exc.owner, exc.parameter)
    where = key if exc.index is None else f"{key}[{exc.index}]"
    return _config_error(key, f"{where} = {short_repr(exc.value)}: {_keys_in(exc.rule)}")
