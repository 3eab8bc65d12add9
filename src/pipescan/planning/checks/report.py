"""The report of a plan: measurements, violations and the inputs as used (``report.json``)."""

from __future__ import annotations

import enum
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, fields
from typing import TypeAlias, cast

import numpy as np
from numpy.typing import NDArray

__all__ = ["REPORT_SCHEMA", "JSONValue", "Jsonable", "SpacingSummary", "Violation", "Cause",
           "Report", "jsonable"]  # fmt: skip

REPORT_SCHEMA = "pipescan.report/1"

#: Plain JSON values.
JSONValue: TypeAlias = (
    None | bool | int | float | str | list["JSONValue"] | dict[str, "JSONValue"]
)
#: What :func:`jsonable` turns into plain JSON: JSON values, NumPy scalars and arrays, enums, and
#: sequences and mappings of them.
Jsonable: TypeAlias = (
    None | bool | int | float | str | enum.Enum | np.generic | NDArray[np.generic]
    | Sequence["Jsonable"] | Mapping[str, "Jsonable"]
)


def jsonable(obj: Jsonable | object) -> JSONValue:
    """Convert to plain JSON types: lists, floats, ints, strings, bools; NaN and inf -> None.

    Anything else becomes its ``str``.
    """
    if isinstance(obj, Mapping):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, enum.Enum):
        return jsonable(obj.value)
    if isinstance(obj, (str, bool)) or obj is None:
        return obj
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        v = float(obj)
        return v if math.isfinite(v) else None
    return str(obj)


@dataclass(frozen=True)
class SpacingSummary:
    """The report's ``spacing`` object: how the sweeps are spaced.

    Attributes
    ----------
    method : str
        The arc-length method's word (``exact``, ``taylor``, ``equidistant``).
    d_m, e_abs_m, e_rel_pct, closing_gap_m : float or None
        The spacing aimed at [m], the worst gap error [m] and [%], the closing gap [m]; None for
        a simple scan (no sweeps).
    """

    method: str
    d_m: float | None = None
    e_abs_m: float | None = None
    e_rel_pct: float | None = None
    closing_gap_m: float | None = None

    def to_dict(self) -> dict[str, float | str | None]:
        """``{method, d_m, e_abs_m, e_rel_pct, closing_gap_m}``."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


@dataclass(frozen=True)
class Violation:
    """One broken check, at the worst sample of one segment.

    Attributes
    ----------
    check : str
        Name of the check (see :mod:`pipescan.planning.checks`).
    segment : int or None
        Segment index (None for whole-plan checks such as ``spacing``).
    t : float or None
        Time of the worst sample [s].
    value, limit : float
        The measured value and the limit it breaks, in the check's unit (SI; degrees for tilt).
    message : str
        One line naming the check, joint, segment, time, value and limit.
    joint : str or None
        Joint name for the joint checks.
    side : str or None
        The side of the weld, for the coverage checks (``run + branch`` for a combined figure).
    station : int or None
        The station (sweep) of the coverage checks, from 0.
    u_m : float or None
        Its weld coordinate ``u`` [m].
    body : str or None
        The arm's body, for the clearance check (``link1``, ``link2``, ``link3``, ``holder``).
    solid : str or None
        The solid that body comes nearest to, for the clearance check (``run``, ``branch``,
        ``pipe``, ``elbow``, ``cap`` or ``clamp ring``).
    """

    check: str
    segment: int | None
    t: float | None
    value: float
    limit: float
    message: str
    joint: str | None = None
    side: str | None = None
    station: int | None = None
    u_m: float | None = None
    body: str | None = None
    solid: str | None = None

    def to_dict(self) -> JSONValue:
        """JSON-ready dict (``check, segment, t, value, limit, message, joint, side, station,
        u_m, body, solid``)."""
        return jsonable({f.name: getattr(self, f.name) for f in fields(self)})


@dataclass(frozen=True)
class Cause:
    """Violations that share one reason, with what to change (:mod:`.causes` groups them).

    Attributes
    ----------
    kind : str
        ``out_of_reach``, ``joint_limit``, ``joint_rate``, ``singularity``, ``tilt``,
        ``clearance``, ``coverage`` or ``skew``.
    count : int
        How many violations it groups.
    worst, limit : float
        The value of its worst violation and the limit that one breaks (the check's unit).
    first_t_s : float or None
        The earliest time of its violations [s] (None for whole-plan checks).
    hint : str
        One line: what is wrong, then what to change and by how much.
    check : str
        The violations' check (``joint_position``, ``overlap``, ...).
    joint : str or None
        Their joint, for the joint checks.
    unit : str
        The unit of ``worst`` and ``limit`` (``m``, ``rad``, ``rad/s``, ``deg``, ``1``).
    """

    kind: str
    count: int
    worst: float
    limit: float
    first_t_s: float | None
    hint: str
    check: str = ""
    joint: str | None = None
    unit: str = ""

    def to_dict(self) -> JSONValue:
        """JSON-ready dict (``kind, count, worst, limit, first_t_s, hint, check, joint,
        unit``)."""
        return jsonable({f.name: getattr(self, f.name) for f in fields(self)})


@dataclass(frozen=True)
class Report:
    """Everything measured on a plan, and the inputs as used.

    ``to_dict()`` gives the ``report.json`` object (``docs/outputs.md``). ``slowdowns`` lists
    the segments timed slower than the motion limits, each ``{segment, t0_s, t1_s, joint,
    quantity, factor}`` (:func:`pipescan.planning.planner.slowdown_entries`).
    """

    ok: bool
    violations: tuple[Violation, ...]
    duration_s: float
    path_length_m: float
    samples: int
    segments: int
    min_d3_m: float
    min_rho_m: float
    min_distance_type1_m: float
    min_distance_type2_m: float
    max_tilt_deg: float
    max_tilt_t_s: float | None
    max_tilt_segment: int | None
    max_abs_dq: tuple[float, ...]
    max_abs_ddq: tuple[float, ...]
    max_abs_dddq: tuple[float, ...]
    spacing: Mapping[str, float | str | None]
    inputs: Mapping[str, Jsonable] = field(default_factory=dict)
    clearance_m: Mapping[str, float | None] | None = None
    clearance_at: Mapping[str, Mapping[str, float | int | str]] | None = None
    coverage: Mapping[str, Jsonable] | None = None
    causes: tuple[Cause, ...] = ()
    slowdowns: tuple[Mapping[str, Jsonable], ...] = ()

    def to_dict(self) -> dict[str, JSONValue]:
        """JSON-ready dict: ``schema``, the measurements, ``violations``, ``causes`` and the
        inputs."""
        out: dict[str, Jsonable] = {"schema": REPORT_SCHEMA}
        for f in fields(self):
            if f.name == "inputs":
                continue
            value = getattr(self, f.name)
            if f.name in ("violations", "causes"):
                value = [v.to_dict() for v in value]
            out[f.name] = value
        out.update(self.inputs)
        return cast(dict[str, JSONValue], jsonable(out))  # a mapping stays a mapping
