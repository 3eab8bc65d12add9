"""The placements of a reach study: where along the clamped pipe the manipulator may clamp.

``pipescan reach`` plans one config at many clamp positions. The clamp position is the weld's
position key, moved while the manipulator stays put:

==================  ==============================================  ======================
weld type           varied keys                                     range
==================  ==============================================  ======================
circumferential     ``weld.z_weld``                                 own +- 0.4 m, 9 steps
elbow               ``weld.z_weld``                                 own +- 0.4 m, 9 steps
longitudinal        ``weld.z_start`` and ``weld.z_end`` together    own +- 0.4 m, 9 steps
                    (``scan.start_angle``, a height, moves too)
branch (tee)        ``weld.z0k``; ``weld.gamma``                    own +- 0.4 m, 9 steps;
                                                                    [-pi/4, pi/4], 5 steps
==================  ==============================================  ======================

A ``--design KEY=LO:HI:N`` grid adds one more axis (a ``[design]`` key unless dotted). Each
placement is planned quickly, over the config's whole scan: ``motion.sample_time`` at least
:data:`STUDY_SAMPLE_TIME` and the sweeps of a meander :data:`STUDY_SPACING` apart at least, so
that the arm is checked at every stretch of the weld; the surface overlap of such sparse
sweeps is not judged (``pipescan reach`` leaves out the ``overlap`` check, which the clamp
place does not change).
"""

from __future__ import annotations

import copy
import itertools
import math
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from pipescan.errors import ConfigError, InputError

from .files import _data_text, _read_config_file
from .keys import KEYS, Shape, weld_keys

__all__ = [
    "axis_label",
    "map_cause",
    "POSITION_RANGE_M",
    "POSITION_STEPS",
    "GAMMA_STEPS",
    "STUDY_SAMPLE_TIME",
    "STUDY_SPACING",
    "StudyAxis",
    "ReachStudy",
    "parse_design_grid",
    "reach_study",
]

#: Half the range of the clamp position around the config's own [m], and its steps.
POSITION_RANGE_M = 0.4
POSITION_STEPS = 9
#: Steps of the tee's ``gamma`` over [-pi/4, pi/4].
GAMMA_STEPS = 5
#: The coarsest trajectory grid of a study [s] and the least spacing of its sweeps [m].
STUDY_SAMPLE_TIME = 0.02
STUDY_SPACING = 0.03

#: The keys that move the clamp position per weld type (moved together by one offset).
_POSITION = {
    "circumferential": ("z_weld",),
    "elbow": ("z_weld",),
    "longitudinal": ("z_start", "z_end"),
    "branch": ("z0k",),
}


@dataclass(frozen=True)
class StudyAxis:
    """One axis of the study's grid.

    Attributes
    ----------
    columns : tuple of str
        The ``table.key`` names it sets (several move together by one offset).
    values : tuple of tuple of float
        Per step, the value of each column.
    own : tuple of float
        The config's own value of each column.
    """

    columns: tuple[str, ...]
    values: tuple[tuple[float, ...], ...]
    own: tuple[float, ...]


@dataclass(frozen=True)
class ReachStudy:
    """A config's tables (with the study's fast settings) and the axes to vary.

    Attributes
    ----------
    tables : mapping
        The config tables as read, ``motion.sample_time`` and ``scan.spacing`` made coarse.
    axes : tuple of StudyAxis
        The clamp position first, then the tee's ``gamma``, then the design grid.
    source : str
        The config file's name, for error messages.
    """

    tables: Mapping[str, Mapping[str, object]]
    axes: tuple[StudyAxis, ...]
    source: str
    extra: Mapping[str, float] | None = None

    @property
    def columns(self) -> tuple[str, ...]:
        """Every varied ``table.key``, in axis order."""
        return tuple(c for axis in self.axes for c in axis.columns)

    def placements(self) -> list[tuple[float, ...]]:
        """Every grid point: one value per column, the first axis varying slowest."""
        grids = itertools.product(*(axis.values for axis in self.axes))
        return [tuple(v for values in point for v in values) for point in grids]

    def tables_at(self, values: Sequence[float]) -> dict[str, dict[str, object]]:
        """The tables of one placement (``values`` as from :meth:`placements`)."""
        tables = {k: dict(v) for k, v in copy.deepcopy(dict(self.tables)).items()}
        for column, value in zip(self.columns, values, strict=True):
            table, key = column.split(".", 1)
            tables.setdefault(table, {})[key] = value
        if self.extra:  # keys that follow a varied one (the seam's first foot)
            own = dict(zip(self.columns, self.own_values(), strict=True))
            for column, (follows, base) in _followers(self.extra).items():
                table, key = column.split(".", 1)
                shift = values[self.columns.index(follows)] - own[follows]
                tables.setdefault(table, {})[key] = base + shift
        return tables

    def own_values(self) -> tuple[float, ...]:
        """The config's own value of every column."""
        return tuple(v for axis in self.axes for v in axis.own)


def _followers(extra: Mapping[str, float]) -> dict[str, tuple[str, float]]:
    # extra maps "table.key" -> its own value; it follows the first position column
    return {column: ("weld.z_start", value) for column, value in extra.items()}


def parse_design_grid(text: str) -> tuple[str, float, float, int]:
    """``KEY=LO:HI:N`` -> (``table.key``, lo, hi, n); a bare key is a ``[design]`` key.

    Raises
    ------
    InputError
        If the text is not of that form, the key is unknown, or N < 1.
    """
    name, sep, grid = text.partition("=")
    parts = grid.split(":")
    if not sep or len(parts) != 3:
        raise InputError(f"--design {text!r}: expected KEY=LO:HI:N (e.g. a1=0.35:0.6:6)")
    column = name.strip() if "." in name else f"design.{name.strip()}"
    table, key = column.split(".", 1)
    numbers = {k.name for k in KEYS.get(table, ()) if k.shape is Shape.NUMBER}
    if table == "weld" or key not in numbers:
        raise InputError(f"--design {text!r}: {column} is not a number key of the config")
    try:
        lo, hi, n = float(parts[0]), float(parts[1]), int(parts[2])
    except ValueError:
        raise InputError(
            f"--design {text!r}: LO and HI must be numbers, N a whole number"
        ) from None
    if not (math.isfinite(lo) and math.isfinite(hi)) or n < 1 or n > 1000:
        raise InputError(f"--design {text!r}: LO, HI finite and 1 <= N <= 1000")
    return column, lo, hi, n


def _number(tables: Mapping[str, Mapping[str, object]], table: str, key: str,
            default: float) -> float:  # fmt: skip
    value = tables.get(table, {}).get(key, default)
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ConfigError(f"{table}.{key}", f"= {value!r}: a reach study needs a number")
    return float(value)


def _steps(lo: float, hi: float, n: int) -> tuple[float, ...]:
    if n == 1:
        return ((lo + hi) / 2,)
    return tuple(round(lo + (hi - lo) * i / (n - 1), 12) for i in range(n))


def _weld_default(weld_type: str, key: str) -> float:
    from pipescan.geometry.welds import WELD_TYPES

    for k in weld_keys(WELD_TYPES[weld_type]):
        if k.name == key and isinstance(k.default, int | float):
            return float(k.default)
    raise ConfigError(f"weld.{key}", "is required for a reach study")


def axis_label(column: str) -> str:
    """A map axis's label: the column with its unit where the study knows it (the clamp
    positions in metres, the tee's ``gamma`` in radians)."""
    if column == "weld.gamma":
        return f"{column} [rad]"
    positions = {f"weld.{k}" for keys in _POSITION.values() for k in keys}
    lengths = {f"design.{k}" for k in ("a1", "a4", "xk", "yk", "zk")}
    if column in positions or column in lengths:
        return f"{column} [m]"
    return f"{column} [rad]" if column == "design.phik" else column


def map_cause(cause: str) -> str:
    """How the map marks a placement's ``cause`` (``reach.csv``'s column): a cause kind as is,
    ``"home"`` for the one-line error of a home posture that the placement puts inside the
    part (the home is fixed to the manipulator, the part moves), else ``""``."""
    from pipescan.planning.checks.causes import CAUSE_KINDS

    if cause in CAUSE_KINDS:
        return cause
    return "home" if cause.startswith("motion.home = ") and " inside " in cause else ""


def reach_study(
    path: str | Path | None,
    design: str | None = None,
    *,
    half_range: float = POSITION_RANGE_M,
    steps: int = POSITION_STEPS,
) -> ReachStudy:
    """The study of the config file at ``path`` (None: the built-in default), with an optional
    ``KEY=LO:HI:N`` design grid.

    ``half_range`` [m] and ``steps`` set the clamp positions: the config's own +- half_range.

    Raises
    ------
    ConfigError
        The file cannot be read, is not TOML, or its weld type has no clamp position.
    InputError
        A malformed design grid.
    """
    source = "<built-in default>" if path is None else str(path)
    try:
        data = tomllib.loads(_data_text("default.toml") if path is None
                             else _read_config_file(Path(path)))  # fmt: skip
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError("", f"{source}: not valid TOML: {str(exc)[:200]}") from None
    tables = {k: dict(v) for k, v in data.items() if isinstance(v, dict)}
    weld_type = tables.get("weld", {}).get("type")
    if weld_type not in _POSITION:
        raise ConfigError("weld.type", f"= {weld_type!r}: reach knows {', '.join(_POSITION)}")
    keys = _POSITION[str(weld_type)]
    own = tuple(_number(tables, "weld", k, _weld_default(str(weld_type), k)) for k in keys)
    if not (math.isfinite(half_range) and half_range >= 0) or not 1 <= steps <= 1000:
        raise InputError(f"reach range {half_range!r} m in {steps!r} steps: need a range >= 0 "
                         "and 1 <= steps <= 1000")  # fmt: skip
    offsets = _steps(-half_range, half_range, steps)
    positions = tuple(tuple(round(o + d, 9) for o in own) for d in offsets)
    axes = [StudyAxis(tuple(f"weld.{k}" for k in keys), positions, own)]
    if weld_type == "branch":
        gamma = _number(tables, "weld", "gamma", _weld_default("branch", "gamma"))
        axes.append(StudyAxis(("weld.gamma",),
                              tuple((g,) for g in _steps(-math.pi / 4, math.pi / 4, GAMMA_STEPS)),
                              (gamma,)))  # fmt: skip
    if design is not None:
        column, lo, hi, n = parse_design_grid(design)
        table, key = column.split(".", 1)
        default = _number(tables, table, key, math.nan) if key in tables.get(table, {}) else lo
        axes.append(StudyAxis((column,), tuple((v,) for v in _steps(lo, hi, n)), (default,)))
    scan = tables.setdefault("scan", {})
    motion = tables.setdefault("motion", {})
    sample_time = _number(tables, "motion", "sample_time", STUDY_SAMPLE_TIME)
    motion["sample_time"] = max(sample_time, STUDY_SAMPLE_TIME)
    spacing = scan.get("spacing")
    given = float(spacing) if isinstance(spacing, int | float) and not isinstance(spacing, bool) \
        else 0.0  # fmt: skip
    scan["spacing"] = max(given, STUDY_SPACING)
    extra: dict[str, float] = {}
    if weld_type == "longitudinal":
        extra["scan.start_angle"] = _number(tables, "scan", "start_angle", own[0])
    return ReachStudy(tables, tuple(axes), source, extra or None)
