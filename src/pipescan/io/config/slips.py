"""Unit slips: values that cannot be in the file's units for this arm and part, refused at once.

A config's lengths are metres and its angles radians; a value typed in millimetres or degrees
is a valid number that would plan nonsense (a 100 m sweep, a span of 360 rad). These checks run
while the config is read, before anything is planned, and refuse such a value with one line
naming the key, the value and the rule, and suggesting the unit meant::

    scan.sweep_length = 100: 100 m is longer than the arm reaches (3.14 m across); did you mean
    0.1 m (100 mm)?
    scan.span = 360: must be <= one turn (6.28319 rad); did you mean span_deg = 360?

What "cannot be" means is judged from the arm and the weld, never from a guess at what is
usual, so that no plan the arm could carry out is refused:

- an angle in radians of more than one turn (two turns for a joint position: a joint may turn
  further than one turn between its limits); joint rates are not judged;
- the clamped pipe's radius must be less than ``design.a1`` (the joint-2 axis lies outside the
  pipe);
- a weld length (a radius, a height) more than ten times the arm's reach ``S`` (the farthest
  the transducer point gets from the pipe axis) cannot be metres; a weld merely out of reach
  is planned and reported as such;
- a part or probe size (a wall, a cap, a wedge) larger than ``S`` cannot be metres;
- the offset, the far end of a sweep (offset plus sweep length) and the stand-off must be
  shorter than ``2 S``, the diameter of the ball the transducer point stays in;
- the sweep spacing must be shorter than the weld.

The reach ``S = a1 + max|d3| + hypot(xk + a4, yk) + |zk|`` bounds the transducer point's
distance from the pipe axis: it lies within ``max|d3| + hypot(xk + a4, yk)`` of the joint-2
axis (at ``a1`` from the pipe axis), ``zk`` out of the arm plane.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Mapping

from pipescan.errors import ConfigError
from pipescan.geometry.welds import Weld
from pipescan.kinematics import Manipulator
from pipescan.planning.scan_spec import Pattern

from .keys import Key

__all__ = ["arm_reach", "check_angles", "check_sizes", "check_spacing"]

#: Joint lists whose entries are positions (a joint may turn up to two turns between its
#: limits); the rate limits are not judged.
_POSITIONS = ("limits.position_min", "limits.position_max", "motion.home")
_RATES = ("limits.velocity", "limits.acceleration", "limits.jerk")
#: The part's and the probe's sizes [m] (the probe's angles are degrees already).
_PART_LENGTHS = (
    "wall_thickness", "branch_wall_thickness", "cap_width", "cap_height", "root_gap", "haz_width",
)  # fmt: skip
_PROBE_LENGTHS = ("footprint", "wedge_length", "wedge_width", "index_to_front")
#: How many times the arm's reach a weld length may be before it cannot be metres.
_FAR = 10.0


def _g(value: float) -> str:
    return f"{value:.6g}"


def _in_mm(value: float, bound: float = math.inf) -> str:
    """``"did you mean 0.1 m (100 mm)?"`` for a length ``value`` [m] typed in millimetres, if
    ``|value| / 1000`` is within ``bound`` [m]; else that lengths are metres."""
    if abs(value) / 1000.0 > bound:
        return "lengths are in metres"
    return f"did you mean {_g(value / 1000.0)} m ({_g(value)} mm)?"


def check_angles(
    values: Mapping[Key, object], in_degrees: Collection[Key], *, weld_closed: bool | None
) -> None:
    """Refuse an angle in radians so large that it must have been typed in degrees.

    Parameters
    ----------
    values : mapping of Key to value
        The checked values of the file's keys (twins already in radians).
    in_degrees : collection of Key
        The keys the file gave as their ``_deg`` twins (not judged).
    weld_closed : bool or None
        Whether the weld parameter is an angle (a closed weld); ``None`` leaves the weld
        parameter keys (``scan.start_angle``, ``scan.span``) unjudged, False skips them (they
        are lengths on an open weld).

    Raises
    ------
    ConfigError
        ``key = value: must be <= one turn ...; did you mean key_deg = value?``
    """
    for key, value in values.items():
        if not any(key.angles) or key in in_degrees or key.dotted in _RATES:
            continue
        if key.weld_parameter and not weld_closed:
            continue
        turns = 2 if key.dotted in _POSITIONS else 1
        _check_turns(key, value, turns)


def _check_turns(key: Key, value: object, turns: int) -> None:
    bound = turns * 2.0 * math.pi
    items = value if isinstance(value, list) else [value]
    for i, (v, angle) in enumerate(zip(items, key.angles, strict=False)):
        if not angle or not isinstance(v, int | float) or abs(v) <= bound:
            continue
        how = "one turn" if turns == 1 else f"{turns} turns"
        if key.name == "span":
            rule = f"must be <= {how} ({_g(bound)} rad)"
        else:
            rule = f"must be within {how} of 0, |value| <= {_g(bound)} rad"
        if abs(v) <= 360.0 * turns:  # it reads as degrees
            shown = value if isinstance(value, list) else v
            rule += f"; angles are radians: did you mean {key.twin} = {shown!r}?"
        index = i if isinstance(value, list) else None
        raise ConfigError(key.dotted, rule, value=v, index=index)


def arm_reach(manipulator: Manipulator) -> float:
    """The largest distance of the transducer point from the pipe axis, ``S`` [m]."""
    d = manipulator.design
    lim = manipulator.limits
    slide = max(abs(lim.position_min[2]), abs(lim.position_max[2]))
    return float(d.a1 + slide + math.hypot(d.xk + d.a4, d.yk) + abs(d.zk))


def _number(given: Mapping[str, object], key: str) -> float | None:
    """The file's value of ``key`` as a float, if it gives a number."""
    value = given.get(key)
    if isinstance(value, bool) or not isinstance(value, int | float):
        return None
    return float(value)


def check_sizes(
    manipulator: Manipulator, weld_class: type[Weld], given: Mapping[str, object]
) -> None:
    """Refuse a length of the weld, the part, the probe or the scan too large to be metres.

    Runs on the file's values before the weld, the part, the probe and the scan are built (so
    that a slip is named as such, not as the rule between two values it breaks).

    Parameters
    ----------
    manipulator : Manipulator
        The arm (its design and slide).
    weld_class : type of Weld
        The weld type (its ``field_units`` and ``clamped_radius_field``).
    given : mapping of str to value
        The file's value of each dotted key it gives (a default is never judged).

    Raises
    ------
    ConfigError
        ``key = value: <why it cannot be metres>; did you mean <value / 1000> m (<value> mm)?``
    """
    reach = arm_reach(manipulator)
    a1 = manipulator.design.a1
    field = weld_class.clamped_radius_field
    r = None if field is None else _number(given, f"weld.{field}")
    if r is not None and r >= a1:
        rule = (
            f"the clamped pipe must fit inside the arm: radius < design.a1 = {_g(a1)} m "
            "(the pipe axis to the joint-2 axis); "
        )
        if r > _FAR * a1:
            rule += _in_mm(r, a1)
        else:
            rule += "a pipe this size needs a larger arm (design.a1)"
        raise ConfigError(f"weld.{field}", rule, value=given[f"weld.{field}"])
    for name, unit in weld_class.field_units.items():
        v = _number(given, f"weld.{name}")
        if unit == "m" and v is not None and abs(v) > _FAR * reach:
            rule = (
                f"{_g(v)} m is more than {_FAR:g} times the arm's reach ({_g(reach)} m from the "
                f"pipe axis), too far to be metres; {_in_mm(v, _FAR * reach)}"
            )
            raise ConfigError(f"weld.{name}", rule, value=given[f"weld.{name}"])
    what = "larger than the arm's whole reach"
    for name in _PART_LENGTHS:
        _too_large(f"part.{name}", given, reach, what)
    for name in _PROBE_LENGTHS:
        _too_large(f"probe.{name}", given, reach, what)
    _check_scan(given, 2.0 * reach)


def _too_large(key: str, given: Mapping[str, object], bound: float, what: str) -> None:
    """Refuse the file's value of ``key`` (if it gives a number) above ``bound`` [m]."""
    v = _number(given, key)
    if v is not None and v > bound:
        rule = f"{_g(v)} m is {what} ({_g(bound)} m), too large to be metres; {_in_mm(v, bound)}"
        raise ConfigError(key, rule, value=given[key])


def _meander(given: Mapping[str, object]) -> bool:
    return given.get("scan.pattern", Pattern.MEANDER) is Pattern.MEANDER


def _check_scan(given: Mapping[str, object], across: float) -> None:
    """The scan's lengths: within the ball the arm reaches."""
    what = "longer than the arm reaches across"
    _too_large("scan.offset", given, across, what)
    _too_large("scan.standoff", given, across, what)
    offset = _number(given, "scan.offset")
    length = _number(given, "scan.sweep_length")
    if not _meander(given) or length is None:
        return
    far = (offset or 0.0) + length
    if far > across:
        start = f"with the offset {_g(offset)} m, " if offset else ""
        rule = (
            f"{start}a sweep reaching {_g(far)} m from the weld is {what} ({_g(across)} m), "
            f"too long to be metres; {_in_mm(length, across - (offset or 0.0))}"
        )
        raise ConfigError("scan.sweep_length", rule, value=given["scan.sweep_length"])


def check_spacing(weld: Weld, given: Mapping[str, object]) -> None:
    """Refuse a sweep spacing (of a meander) longer than the whole weld.

    Raises
    ------
    ConfigError
        ``scan.spacing = 30: 30 m is longer than the weld (1.88496 m); did you mean 0.03 m
        (30 mm)?``
    """
    spacing = _number(given, "scan.spacing")
    if not _meander(given) or spacing is None:
        return
    weld_length = float(weld.centreline.length)
    if spacing > weld_length:
        rule = f"{_g(spacing)} m is longer than the weld ({_g(weld_length)} m); "
        hint = _in_mm(spacing, weld_length)
        raise ConfigError("scan.spacing", rule + hint, value=given["scan.spacing"])
