"""From the parsed file to the domain objects: check each table's shape, build, report as used.

The file is checked against the key table of :mod:`~pipescan.io.config.keys` (known tables and
keys, values of the right shape); each key's value goes to its domain object's field, and a key
the file leaves out is not passed at all, so the dataclass's own default applies. The domain
objects check their rules; their :class:`~pipescan.errors.ParameterError` comes back as the
:class:`~pipescan.errors.ConfigError` naming the key.

A key in radians may be given as its twin in degrees (``scan.span_deg``), converted here; the
domain objects and the report's inputs hold radians. Unit slips (a length typed in millimetres,
an angle in degrees) are refused as the objects are built (:mod:`~pipescan.io.config.slips`).
"""

from __future__ import annotations

import contextlib
import dataclasses
import enum
from collections.abc import Iterator, Mapping, Sequence

from pipescan.errors import ConfigError, ParameterError, short_repr
from pipescan.geometry.welds import WELD_TYPES, Side, Weld
from pipescan.geometry.welds.registry import load_weld_plugins
from pipescan.kinematics import Design, JointLimits, Manipulator
from pipescan.planning.acquisition_spec import AcquisitionSpec
from pipescan.planning.bodies_spec import BodiesSpec
from pipescan.planning.checks_spec import ChecksSpec
from pipescan.planning.coverage.part import PartSpec, ProbeSpec
from pipescan.planning.motion_spec import MotionSpec
from pipescan.planning.plan_config import PlanConfig, TableValue
from pipescan.planning.scan import check_sides, scan_sides
from pipescan.planning.scan_spec import ScanSpec
from pipescan.validation import choice_rule

from .keys import KEYS, TABLES, Key, as_config_error, weld_keys
from .slips import check_angles, check_sizes, check_spacing

__all__ = ["config_from_dict", "tables_as_used"]

Arguments = dict[str, object]


@contextlib.contextmanager
def _named_by_key() -> Iterator[None]:
    """Re-raise a domain object's ParameterError as the ConfigError naming the file key."""
    try:
        yield
    except ParameterError as exc:
        raise as_config_error(exc) from None


def _short(name: object, limit: int = 40) -> str:
    """A key name as a message shows it: cut short if it is long."""
    text = str(name)
    return text if len(text) <= limit else text[: limit - 5] + "[...]"


def _read_table(
    table: str, keys: Sequence[Key], data: object, in_degrees: set[Key]
) -> dict[Key, object]:
    """The given keys of one table, each value checked for its key's shape; a key given as its
    twin in degrees is converted to radians and added to ``in_degrees``."""
    if not isinstance(data, Mapping):
        raise ConfigError(table, "must be a table", value=data)
    by_name = {k.name: k for k in keys}
    twins = {k.twin: k for k in keys if k.twin is not None}
    valid = [k.name for k in keys]
    if table == "weld":
        valid.insert(0, "type")
    out: dict[Key, object] = {}
    for name, value in data.items():
        if table == "weld" and name == "type":
            continue
        key = by_name.get(name)
        if key is None and name in twins:
            key = twins[name]
            if key.name in data:
                rule = f"given twice, also as {table}.{name} (in degrees): give one of them"
                raise ConfigError(key.dotted, rule)
            twin = dataclasses.replace(key, name=name)  # its errors name the twin
            out[key] = key.from_degrees(twin.check(value))
            in_degrees.add(key)
            continue
        if key is None:
            where = f"{table}.{_short(name)}"
            raise ConfigError(where, f"unknown key (valid: {', '.join(valid)})")
        out[key] = key.check(value)
    for key in keys:
        if key.required and key not in out:
            raise ConfigError(key.dotted, "missing (required)")
    return out


def _check_twins(weld: Weld, in_degrees: set[Key]) -> None:
    """Refuse the twin of a weld parameter key where the weld parameter is a length."""
    for key in in_degrees:
        if key.weld_parameter and not weld.closed:
            rule = (
                f"on a {weld.weld_type} weld {key.dotted} is a length [m] (the weld parameter "
                f"is a height along the weld), not an angle: give {key.dotted} in metres"
            )
            raise ConfigError(f"{key.table}.{key.twin}", rule)


def _weld_class(data: object) -> type:
    """The weld class that ``weld.type`` names (from the registry, plug-ins included)."""
    load_weld_plugins()
    names = tuple(WELD_TYPES)
    missing = f"missing (required; {choice_rule(names).removeprefix('must be ')})"
    if data is None:
        raise ConfigError("weld.type", missing)
    if not isinstance(data, Mapping):
        raise ConfigError("weld", "must be a table", value=data)
    if "type" not in data:
        raise ConfigError("weld.type", missing)
    word = data["type"]
    if not isinstance(word, str) or word not in WELD_TYPES:
        raise ConfigError("weld.type", choice_rule(names), value=word)
    return WELD_TYPES[word]


def _arguments(values: Mapping[Key, object]) -> dict[type, Arguments]:
    """The checked values as keyword arguments, by the domain class that takes them."""
    out: dict[type, Arguments] = {}
    for key, value in values.items():
        out.setdefault(key.owner, {})[key.parameter] = value
    return out


def config_from_dict(data: Mapping[str, object], *, source: str = "<config>") -> PlanConfig:
    """Validate a config given as nested dicts (the parsed TOML) and build its domain objects.

    Parameters
    ----------
    data : mapping
        Table name -> (key -> value), as :func:`tomllib.loads` returns it. Only
        ``weld.type`` is required; a key left out takes the domain object's default.
    source : str
        Where the config came from (kept on the result).

    Returns
    -------
    PlanConfig

    Raises
    ------
    ConfigError
        One line naming the first bad key, its value and the rule.
    """
    if not isinstance(data, Mapping):
        raise ConfigError("", f"the config must be a table of tables, got {short_repr(data)}")
    for name in data:
        if name not in TABLES:
            raise ConfigError(_short(name), f"unknown key (valid: {', '.join(TABLES)})")
    weld_class = _weld_class(data.get("weld"))
    values: dict[Key, object] = {}
    in_degrees: set[Key] = set()
    for table in TABLES:
        keys = weld_keys(weld_class) if table == "weld" else KEYS[table]
        values.update(_read_table(table, keys, data.get(table, {}), in_degrees))
    check_angles(values, in_degrees, weld_closed=None)
    given = {k.dotted: v for k, v in values.items()}
    args = _arguments(values)
    scan_args = args.get(ScanSpec, {})
    word = scan_args.pop("side", None)
    words = scan_args.pop("sides", None)
    with _named_by_key():
        design = Design(**args.get(Design, {}))  # type: ignore[arg-type]
        limits = JointLimits(**args.get(JointLimits, {}))  # type: ignore[arg-type]
        manipulator = Manipulator(design, limits)
        check_sizes(manipulator, weld_class, given)
        weld: Weld = weld_class(**args.get(weld_class, {}))
        _check_twins(weld, in_degrees)
        check_angles(values, in_degrees, weld_closed=weld.closed)
        check_spacing(weld, given)
        part = PartSpec(**args.get(PartSpec, {}))  # type: ignore[arg-type]
        probe = ProbeSpec(**args.get(ProbeSpec, {}))  # type: ignore[arg-type]
        scan = _scan_spec(weld, word, words, scan_args)
        side = scan_sides(weld, scan)[0]
        motion = MotionSpec(**args.get(MotionSpec, {}))  # type: ignore[arg-type]
        checks = ChecksSpec(**args.get(ChecksSpec, {}))  # type: ignore[arg-type]
        acquisition = AcquisitionSpec(**args.get(AcquisitionSpec, {}))  # type: ignore[arg-type]
        bodies = BodiesSpec(**args.get(BodiesSpec, {}))  # type: ignore[arg-type]
        tables = tables_as_used(weld, side, {Design: design, JointLimits: limits, PartSpec: part,
                                             ProbeSpec: probe, ScanSpec: scan, MotionSpec: motion,
                                             ChecksSpec: checks, AcquisitionSpec: acquisition,
                                             BodiesSpec: bodies})  # fmt: skip
        return PlanConfig(
            manipulator=manipulator,
            weld=weld,
            side=side,
            scan=scan,
            motion=motion,
            checks=checks,
            part=part,
            probe=probe,
            acquisition=acquisition,
            tables=tables,
            source=source,
            bodies=bodies,
        )


def _scan_spec(weld: Weld, word: object, words: object, args: Arguments) -> ScanSpec:
    """The scan spec of ``scan.side`` (a word or None) or ``scan.sides`` (words or None).

    Without ``scan.sides`` the side is resolved here (the weld's first by default); each word
    of ``scan.sides`` is checked against the weld, and the spec refuses repeats and both keys.
    """
    if words is None:
        side = weld.check_side(weld.sides[0] if word is None else word)  # type: ignore[arg-type]
        return ScanSpec(side=side, **args)  # type: ignore[arg-type]
    sides = check_sides(weld, words)  # type: ignore[arg-type]
    given = None if word is None else weld.check_side(word)  # type: ignore[arg-type]
    return ScanSpec(side=given, sides=sides, **args)  # type: ignore[arg-type]


def _as_used(value: object) -> TableValue:
    """A field's value as the report gives it: a word for a choice, a list for a vector."""
    if isinstance(value, enum.Enum):
        return str(value.value)
    if isinstance(value, tuple | list):
        if all(isinstance(v, enum.Enum) for v in value):
            return [str(v.value) for v in value]
        return [float(v) for v in value]
    if value is None or isinstance(value, str):
        return value
    return float(value)  # type: ignore[arg-type]


def tables_as_used(
    weld: Weld, side: Side, objects: Mapping[type, object]
) -> dict[str, dict[str, TableValue]]:
    """The inputs as used, keyed as in the file: every key of every table, defaults filled in.

    ``scan.side``, ``scan.sides``, ``scan.start_angle`` and ``scan.span`` are the values the
    scan takes (the weld's first side, that one side, its default start, the largest span)
    where the file leaves them out; with ``scan.sides``, ``scan.side`` is the first of them.

    Parameters
    ----------
    weld : Weld
    side : Side
    objects : mapping of type to object
        The domain object of each class of the key table (``Design: design, ...``).
    """
    out: dict[str, dict[str, TableValue]] = {}
    for table in TABLES:
        if table == "weld":
            out["weld"] = {"type": weld.weld_type}
            for key in weld_keys(type(weld)):
                out["weld"][key.name] = _as_used(getattr(weld, key.parameter))
            continue
        out[table] = {k.name: _as_used(getattr(objects[k.owner], k.parameter)) for k in KEYS[table]}
    scan = out["scan"]
    scan["side"] = side.value
    sides = getattr(objects.get(ScanSpec), "sides", None)
    scan["sides"] = [s.value for s in sides] if sides else [side.value]
    start = scan["start_angle"]
    if start is None:
        start = scan["start_angle"] = float(weld.default_start)
    if scan["span"] is None:
        scan["span"] = float(weld.max_span(float(start)))  # type: ignore[arg-type]
    return out
