"""The one table of the config file: every key, the parameter it sets, its shape and default.

Each key of a table is a :class:`Key`: the file's name for it (``scan.arc_length_method``), the
domain class and field it sets (``ScanSpec.method``), and the shape of value the file must give
(a number, a list of 4 numbers, a list of 1 or 2 numbers, a number or the word ``"auto"``, a
word from a set of choices, a word). The defaults are not
written here: :attr:`Key.default` reads them from the domain dataclass's field, so the model
holds the one set of defaults.

The same table maps back: :func:`key_of` turns the ``(owner, parameter)`` of a
:class:`~pipescan.errors.ParameterError` into the file key, and :func:`as_config_error` turns
the error into the one-line :class:`~pipescan.errors.ConfigError` naming the key, the value and
the rule, for example ``scan.sweep_length = 100: must be > 0 m``.

The weld's keys are not listed: they are the init fields of the weld class that
:data:`pipescan.geometry.welds.WELD_TYPES` registers under the ``weld.type`` word
(:func:`weld_keys`), so a registered weld type needs no edit here.

Every key in radians has a twin in degrees, its name with ``_deg`` appended
(:attr:`Key.twin`): ``scan.span_deg = 360`` is ``scan.span = 2 pi``. A joint list's twin takes
degrees for the revolute joints and metres for ``d3``, as the CLI prints them.
"""

from __future__ import annotations

import dataclasses
import enum
import math
import numbers
import re
from collections.abc import Mapping
from dataclasses import MISSING, dataclass

from pipescan.errors import ConfigError, ParameterError, PipescanError
from pipescan.geometry.arclength import ArcLengthMethod, SpacingMode
from pipescan.geometry.welds import WELD_TYPES, SweepGeometry
from pipescan.geometry.welds.registry import load_weld_plugins
from pipescan.kinematics import Design, JointLimits
from pipescan.planning.acquisition_spec import AcquisitionSpec
from pipescan.planning.bodies_spec import BodiesSpec
from pipescan.planning.checks_spec import ChecksSpec
from pipescan.planning.coverage.part import AUTO, PartSpec, ProbeSpec
from pipescan.planning.motion_spec import MotionSpec
from pipescan.planning.scan_spec import Pattern, ScanSpec
from pipescan.validation import choice_rule

__all__ = [
    "Shape",
    "Key",
    "REVOLUTE",
    "TABLES",
    "KEYS",
    "weld_keys",
    "weld_type_names",
    "key_of",
    "as_config_error",
    "keys_in",
]

#: The tables of a config file, in order.
TABLES: tuple[str, ...] = (
    "design", "limits", "weld", "part", "probe", "scan", "motion", "checks", "acquisition",
    "bodies",
)  # fmt: skip


#: Which joints of a joint list are angles: ``theta1, theta2, d3, theta4``.
REVOLUTE: tuple[bool, bool, bool, bool] = (True, True, False, True)


class Shape(enum.Enum):
    """The shape of value a key takes in the file."""

    NUMBER = "number"
    """A finite real number: an int or a float, not a bool."""
    NUMBERS = "numbers"
    """A list of :attr:`Key.length` numbers (one per joint)."""
    NUMBER_LIST = "number list"
    """A list of 1 to :attr:`Key.length` numbers (one beam angle, or a range)."""
    NUMBER_OR_AUTO = "number or auto"
    """A number, or the word ``"auto"`` (pipescan chooses the value)."""
    CHOICE = "choice"
    """A word from the values of the enum :attr:`Key.choices`; passed on as the member."""
    WORD = "word"
    """A string, checked by the domain object that takes it."""
    WORDS = "words"
    """A list of strings, checked by the domain object that takes it."""


@dataclass(frozen=True)
class Key:
    """One key of the config file and the parameter of the domain object it sets.

    Attributes
    ----------
    table, name : str
        The file's name, ``table.name`` (``"scan"``, ``"arc_length_method"``).
    owner : type
        The dataclass that takes the value (``ScanSpec``).
    parameter : str
        Its field (``"method"``); the default is this field's.
    shape : Shape
    length : int
        The number of values of a ``NUMBERS`` key, the most of a ``NUMBER_LIST`` key.
    choices : enum type or None
        The choices of a ``CHOICE`` key.
    optional : bool
        The key may be left out with ``None`` as its default (no value in the file).
    angles : tuple of bool
        Which of its values are angles [rad], one flag per value (empty: none). A key with an
        angle has a twin in degrees, :attr:`twin`.
    weld_parameter : bool
        The key is a weld parameter: an angle on a closed weld (an azimuth), a length [m] on an
        open one (a height on the seam), where its twin is refused.
    """

    table: str
    name: str
    owner: type
    parameter: str
    shape: Shape = Shape.NUMBER
    length: int = 0
    choices: type[enum.Enum] | None = None
    optional: bool = False
    angles: tuple[bool, ...] = ()
    weld_parameter: bool = False

    def __post_init__(self) -> None:
        if (self.shape is Shape.CHOICE) != (self.choices is not None):
            raise TypeError(f"{self.dotted}: a CHOICE key and only a CHOICE key has choices")
        listed = self.shape in (Shape.NUMBERS, Shape.NUMBER_LIST)
        if listed != (self.length > 0):
            raise TypeError(
                f"{self.dotted}: a NUMBERS or NUMBER_LIST key and only such a key has a length"
            )
        if self.angles and len(self.angles) != max(self.length, 1):
            raise TypeError(f"{self.dotted}: one angle flag per value")

    @property
    def twin(self) -> str | None:
        """The name of the key's twin in degrees (``span_deg``), None if it has no angle."""
        return f"{self.name}_deg" if any(self.angles) else None

    def from_degrees(self, value: object) -> object:
        """A checked value of the twin, in the key's units: each angle in radians (a joint
        list's ``d3`` stays in metres)."""
        if isinstance(value, list):
            return [
                math.radians(v) if a else v  # type: ignore[arg-type]
                for v, a in zip(value, self.angles, strict=True)
            ]
        if value is None or isinstance(value, str):
            return value
        return math.radians(value)  # type: ignore[arg-type]

    @property
    def dotted(self) -> str:
        """``table.name``, the key as the file spells it."""
        return f"{self.table}.{self.name}"

    @property
    def field(self) -> dataclasses.Field[object]:
        """The dataclass field of ``owner`` the key sets."""
        for f in dataclasses.fields(self.owner):
            if f.name == self.parameter:
                return f
        raise LookupError(f"{self.owner.__name__} has no field {self.parameter!r}")

    @property
    def required(self) -> bool:
        """True if the field has no default (the file must give the key)."""
        f = self.field
        return f.default is MISSING and f.default_factory is MISSING

    @property
    def default(self) -> object:
        """The field's default (``MISSING`` if it has none)."""
        f = self.field
        if f.default_factory is not MISSING:
            return f.default_factory()
        return f.default

    def check(self, value: object) -> object:
        """The file's ``value`` if it has the key's shape (a choice as its enum member).

        Raises
        ------
        ConfigError
            ``key = value: rule`` (``key[i] = ...`` for an element of a list).
        """
        if value is None and self.optional:
            return None
        if self.shape is Shape.NUMBER:
            return _number(self.dotted, value)
        if self.shape is Shape.NUMBERS:
            return _numbers(self.dotted, value, self.length)
        if self.shape is Shape.NUMBER_LIST:
            return _number_list(self.dotted, value, self.length)
        if self.shape is Shape.NUMBER_OR_AUTO:
            if isinstance(value, str):
                if value != AUTO:
                    raise ConfigError(self.dotted, f'must be a number or "{AUTO}"', value=value)
                return value
            if isinstance(value, bool) or not isinstance(value, numbers.Real):
                raise ConfigError(self.dotted, f'must be a number or "{AUTO}"', value=value)
            return _number(self.dotted, value)
        if self.choices is not None:  # Shape.CHOICE
            return _choice(self.dotted, value, self.choices)
        if self.shape is Shape.WORDS:
            return _words(self.dotted, value)
        if not isinstance(value, str):  # Shape.WORD
            raise ConfigError(self.dotted, "must be a string", value=value)
        return value


def _number(key: str, value: object, index: int | None = None) -> object:
    """``value`` unchanged if it is a finite real number (an int or a float, not a bool)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ConfigError(key, "must be a number", value=value, index=index)
    try:
        finite = math.isfinite(value)
    except OverflowError:  # an int too large for a float
        finite = False
    if not finite:
        raise ConfigError(key, "must be a finite number", value=value, index=index)
    return value


def _numbers(key: str, value: object, length: int) -> list[object]:
    if not isinstance(value, list | tuple):
        raise ConfigError(key, f"must be a list of {length} numbers, one per joint", value=value)
    if len(value) != length:
        rule = f"must have {length} values, one per joint (got {len(value)})"
        raise ConfigError(key, rule, value=value)
    return [_number(key, v, i) for i, v in enumerate(value)]


def _number_list(key: str, value: object, most: int) -> list[object]:
    rule = f"must be a list of 1 {'or' if most == 2 else 'to'} {most} numbers"
    if not isinstance(value, list | tuple):
        raise ConfigError(key, rule, value=value)
    if not 1 <= len(value) <= most:
        raise ConfigError(key, f"{rule} (got {len(value)})", value=value)
    return [_number(key, v, i) for i, v in enumerate(value)]


def _words(key: str, value: object) -> list[str]:
    if not isinstance(value, list | tuple):
        raise ConfigError(key, "must be a list of words", value=value)
    for i, word in enumerate(value):
        if not isinstance(word, str):
            raise ConfigError(key, "must be a string", value=word, index=i)
    return list(value)


def _choice(key: str, value: object, choices: type[enum.Enum]) -> enum.Enum:
    for member in choices:
        if isinstance(value, str) and value == member.value:
            return member
    raise ConfigError(key, choice_rule(m.value for m in choices), value=value)


def _keys(
    table: str,
    owner: type,
    shape: Shape = Shape.NUMBER,
    length: int = 0,
    angles: Mapping[str, tuple[bool, ...]] | None = None,
) -> list[Key]:
    """A key per init field of ``owner``, named as the field, all of one shape; ``angles``
    flags the angles of the fields that have some."""
    angles = angles or {}
    return [
        Key(table, f.name, owner, f.name, shape, length, angles=angles.get(f.name, ()))
        for f in dataclasses.fields(owner)
        if f.init
    ]


_JOINT_LISTS = ("position_min", "position_max", "velocity", "acceleration", "jerk")


#: The keys of every table but ``weld`` (whose keys depend on ``weld.type``), in file order.
KEYS: Mapping[str, tuple[Key, ...]] = {
    "design": tuple(_keys("design", Design, angles={"phik": (True,)})),
    "limits": tuple(
        _keys("limits", JointLimits, Shape.NUMBERS, 4, {n: REVOLUTE for n in _JOINT_LISTS})
    ),
    "part": tuple(_keys("part", PartSpec)),
    "probe": (
        Key("probe", "footprint", ProbeSpec, "footprint"),
        Key("probe", "angles_deg", ProbeSpec, "angles_deg", Shape.NUMBER_LIST, 2),
        Key("probe", "skew_deg", ProbeSpec, "skew_deg", Shape.NUMBER_OR_AUTO),
        Key("probe", "wedge_length", ProbeSpec, "wedge_length"),
        Key("probe", "wedge_width", ProbeSpec, "wedge_width"),
        Key("probe", "index_to_front", ProbeSpec, "index_to_front"),
    ),
    "scan": (
        Key("scan", "pattern", ScanSpec, "pattern", Shape.CHOICE, choices=Pattern),
        Key("scan", "side", ScanSpec, "side", Shape.WORD, optional=True),
        Key("scan", "sides", ScanSpec, "sides", Shape.WORDS, optional=True),
        Key("scan", "offset", ScanSpec, "offset", Shape.NUMBER_OR_AUTO),
        Key("scan", "sweep_length", ScanSpec, "sweep_length", Shape.NUMBER_OR_AUTO),
        Key("scan", "spacing", ScanSpec, "spacing", Shape.NUMBER_OR_AUTO),
        Key("scan", "overlap", ScanSpec, "overlap"),
        Key("scan", "resolution", ScanSpec, "resolution"),
        Key("scan", "start_angle", ScanSpec, "start_angle", optional=True, angles=(True,),
            weld_parameter=True),
        Key("scan", "span", ScanSpec, "span", optional=True, angles=(True,),
            weld_parameter=True),
        Key("scan", "spacing_mode", ScanSpec, "spacing_mode", Shape.CHOICE, choices=SpacingMode),
        Key("scan", "standoff", MotionSpec, "standoff"),
        Key("scan", "arc_length_method", ScanSpec, "method", Shape.CHOICE,
            choices=ArcLengthMethod),
        Key("scan", "sweep_geometry", ScanSpec, "sweep_geometry", Shape.CHOICE,
            choices=SweepGeometry),
        Key("scan", "overlap_past_start", ScanSpec, "overlap_past_start"),
    ),  # fmt: skip
    "motion": (  # MotionSpec.standoff is scan.standoff
        Key("motion", "speed", MotionSpec, "speed"),
        Key("motion", "acceleration", MotionSpec, "acceleration"),
        Key("motion", "jerk", MotionSpec, "jerk"),
        Key("motion", "sample_time", MotionSpec, "sample_time"),
        Key("motion", "home", MotionSpec, "home", Shape.NUMBERS, 4, angles=REVOLUTE),
        Key("motion", "remount_time", MotionSpec, "remount_time"),
    ),
    "checks": tuple(_keys("checks", ChecksSpec)),
    "acquisition": tuple(_keys("acquisition", AcquisitionSpec)),
    "bodies": (
        Key("bodies", "link_radius", BodiesSpec, "link_radius", Shape.NUMBERS, 3),
        Key("bodies", "holder_length", BodiesSpec, "holder_length", Shape.NUMBER_OR_AUTO),
        Key("bodies", "holder_width", BodiesSpec, "holder_width", Shape.NUMBER_OR_AUTO),
        Key("bodies", "holder_height", BodiesSpec, "holder_height"),
        Key("bodies", "contact_height", BodiesSpec, "contact_height"),
        Key("bodies", "clamp_ring", BodiesSpec, "clamp_ring", Shape.NUMBERS, 2),
    ),
}


def weld_type_names() -> tuple[str, ...]:
    """The registered ``weld.type`` words, in registration order (plug-ins included)."""
    load_weld_plugins()
    return tuple(WELD_TYPES)


def weld_keys(weld_class: type) -> tuple[Key, ...]:
    """The ``weld.*`` keys of a weld class: its init fields, each with its default.

    A field's shape follows its default: a list or tuple of numbers takes as many numbers, an
    enum member a word from the enum, a string a word; every other field (a number, or no
    default) takes a number. A field the class's ``field_units`` gives in ``"rad"`` has a twin
    in degrees.
    """
    out = []
    units: Mapping[str, str] = getattr(weld_class, "field_units", {})
    for f in dataclasses.fields(weld_class):
        if not f.init:
            continue
        angle = units.get(f.name) == "rad"
        key = Key("weld", f.name, weld_class, f.name, angles=(True,) if angle else ())
        default = key.default
        if isinstance(default, tuple | list):
            key = dataclasses.replace(
                key, shape=Shape.NUMBERS, length=len(default), angles=(angle,) * len(default)
            )
        elif isinstance(default, enum.Enum):
            key = dataclasses.replace(key, shape=Shape.CHOICE, choices=type(default))
        elif isinstance(default, str):
            key = dataclasses.replace(key, shape=Shape.WORD)
        elif default is None:
            key = dataclasses.replace(key, optional=True)
        out.append(key)
    return tuple(out)


def _owner_keys() -> dict[tuple[str, str], str]:
    out = {}
    for keys in KEYS.values():
        for k in keys:
            out[(k.owner.__name__, k.parameter)] = k.dotted
    return out


_BY_OWNER: dict[tuple[str, str], str] = _owner_keys()


def key_of(owner: str, parameter: str) -> str:
    """The file key of a domain parameter, ``Owner.parameter`` if the file has none.

    >>> key_of("ScanSpec", "method"), key_of("MotionSpec", "standoff")
    ('scan.arc_length_method', 'scan.standoff')
    >>> key_of("BranchWeld", "r1"), key_of("Spline", "knots")
    ('weld.r1', 'Spline.knots')
    """
    key = _BY_OWNER.get((owner, parameter))
    if key is not None:
        return key
    if any(cls.__name__ == owner for cls in WELD_TYPES.values()):
        return f"weld.{parameter}"
    return f"{owner}.{parameter}"


def _owner_known(owner: str) -> bool:
    return any(o == owner for o, _ in _BY_OWNER) or any(
        cls.__name__ == owner for cls in WELD_TYPES.values()
    )


def keys_in(text: str) -> str:
    """``text`` with every ``Owner.parameter`` name of a known owner replaced by its file key.

    >>> keys_in("a smaller Design.zk or MotionSpec.standoff; Spline.knots stays")
    'a smaller design.zk or scan.standoff; Spline.knots stays'
    """
    return re.sub(
        r"\b([A-Z][A-Za-z0-9]*)\.([a-z_][a-z0-9_]*)",
        lambda m: key_of(m[1], m[2]) if _owner_known(m[1]) else m[0],
        text,
    )


def as_config_error(exc: PipescanError) -> ConfigError:
    """The one-line :class:`ConfigError` naming the file keys of an error found from a config.

    Call it around anything that builds or plans from a config's domain objects (some relations
    are found only while planning: a sweep past the side of the run pipe, a sample time longer
    than a segment, an unreachable pose)::

        try:
            plan = plan_scan(config)
        except (ParameterError, UnreachableError, SingularityError) as exc:
            raise as_config_error(exc) from None

    Parameters
    ----------
    exc : PipescanError
        A :class:`ParameterError` names its key; any other error keeps its message, with every
        ``Owner.parameter`` name in it (a hint such as ``a smaller Design.zk``) turned into its
        key.

    Returns
    -------
    ConfigError
        ``key[index] = value: rule``, the value shortened, with ``key`` the file key
        (``Owner.parameter`` for a parameter the file does not set).

    Examples
    --------
    >>> str(as_config_error(ParameterError("JointLimits", "jerk", -3, "must be > 0", index=1)))
    'limits.jerk[1] = -3: must be > 0'
    """
    if not isinstance(exc, ParameterError):
        return ConfigError("", keys_in(str(exc)))
    return ConfigError(
        key_of(exc.owner, exc.parameter), keys_in(exc.rule), value=exc.value, index=exc.index
    )
