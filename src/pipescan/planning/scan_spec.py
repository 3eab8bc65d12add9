"""What to scan: the pattern, side (or sides), offsets and spacing of a scan."""

from __future__ import annotations

import enum
from collections.abc import Iterable
from dataclasses import dataclass

from pipescan.errors import ParameterError
from pipescan.geometry.arclength import ArcLengthMethod, SpacingMode
from pipescan.geometry.welds import Side, SweepGeometry
from pipescan.planning.coverage.part import AUTO
from pipescan.validation import choice_rule, set_choice, set_number

__all__ = ["Pattern", "ScanSpec"]


class Pattern(enum.Enum):
    """Scan pattern."""

    SIMPLE = "simple"
    """One path along the weld at the offset ``c`` (a phased-array probe)."""
    MEANDER = "meander"
    """Sweeps away from the weld and back, joined by index moves (a single-element probe)."""


def _set_number_or_auto(obj: object, name: str, **rules: object) -> float | None:
    """Check a field that takes a number or ``"auto"``: the float stored, or None for auto."""
    value = getattr(obj, name)
    if isinstance(value, str):
        if value != AUTO:
            raise ParameterError(type(obj).__name__, name, value, f'must be a number or "{AUTO}"')
        return None
    return set_number(obj, name, **rules)


@dataclass(frozen=True)
class ScanSpec:
    """What to scan: pattern, side, offsets and spacing of a scan.

    Parameters
    ----------
    pattern : Pattern
        ``SIMPLE`` or ``MEANDER`` (default).
    side : Side or None
        The side of the weld; ``None`` takes the weld's first side (``run``, ``above``, ``ccw``,
        ``pipe``). Checked against the weld by :func:`build_scan`.
    sides : tuple of Side, or None
        The sides of a plan over several sides, one pass each, in this order (words are taken
        as their sides); at least one, none repeated, not given together with ``side``.
        ``None``: the one side ``side``. Checked against the weld by :func:`build_passes`.
    offset : float [m] or "auto"
        Probe offset ``c >= 0``: distance along the sweep curve from the weld to the path.
        ``"auto"`` (default): where the wedge's front clears the weld cap.
    sweep_length : float [m] or "auto"
        Sweep length ``L > 0`` (meander only). ``"auto"`` (default): the shortest sweep whose
        beam coverage of the weld and its heat-affected zone reaches the checks' minimum.
    spacing : float [m] or "auto"
        Sweep spacing ``d > 0`` along the weld centreline (meander only). ``"auto"``
        (default): the largest spacing whose adjacent tracks overlap by ``overlap``.
    overlap : float
        The overlap wanted of adjacent passes, a fraction of the probe's footprint in
        ``[0, 1)`` (what ``spacing = "auto"`` aims at).
    resolution : float [m]
        Step ``N > 0`` of the paper's arc-length algorithm; with ``TAYLOR`` and a numeric
        spacing, ``N <= d``.
    start_angle : float or None
        Weld parameter ``phi_start`` of the first foot: an azimuth [rad] for the closed welds, a
        height ``Z`` [m] on the seam for the longitudinal weld. ``None``: 0, or ``z_start``.
    span : float or None
        How much weld parameter to scan: ``0 < span <= 2 pi`` [rad] for the closed welds, ``<=``
        the seam left after the start [m] for the longitudinal weld. ``None``: a full turn, or
        the rest of the seam.
    spacing_mode : SpacingMode
        ``FIXED`` (default) or ``EVEN``.
    method : ArcLengthMethod
        ``EXACT`` (default), ``TAYLOR`` or ``EQUIDISTANT``.
    sweep_geometry : SweepGeometry
        ``NORMAL`` (default) or ``PAPER``: the curves the sweeps follow.
    overlap_past_start : float [m]
        On a full turn of a closed weld (girth, elbow, branch), how far past the first foot the
        scan goes on, as arc length along the weld, ``>= 0`` (default 0.025 m, two footprints
        of a 12.7 mm element): the first stretch is scanned twice so that the tracks at the end
        overlap those at the start. Ignored on a partial span and on an open weld.

    The ``"auto"`` values are resolved by the planner from the part and the probe;
    :func:`~pipescan.planning.scan.build_scan` takes numbers only.

    Raises
    ------
    ParameterError
        A field that breaks its rule (owner ``"ScanSpec"``, the field's name), for example
        ``ScanSpec.spacing = -0.01: must be > 0 m``.
    """

    pattern: Pattern = Pattern.MEANDER
    side: Side | None = None
    sides: tuple[Side, ...] | None = None
    offset: float | str = AUTO
    sweep_length: float | str = AUTO
    spacing: float | str = AUTO
    overlap: float = 0.10
    resolution: float = 0.006
    start_angle: float | None = None
    span: float | None = None
    spacing_mode: SpacingMode = SpacingMode.FIXED
    method: ArcLengthMethod = ArcLengthMethod.EXACT
    sweep_geometry: SweepGeometry = SweepGeometry.NORMAL
    overlap_past_start: float = 0.025

    def __post_init__(self) -> None:
        set_choice(self, "pattern", Pattern)
        if self.side is not None:
            set_choice(self, "side", Side)
        if self.sides is not None:
            self._check_sides()
        set_choice(self, "spacing_mode", SpacingMode)
        method = set_choice(self, "method", ArcLengthMethod)
        set_choice(self, "sweep_geometry", SweepGeometry)
        _set_number_or_auto(self, "offset", ge=0.0, unit="m")
        _set_number_or_auto(self, "sweep_length", gt=0.0, unit="m")
        d = _set_number_or_auto(self, "spacing", gt=0.0, unit="m")
        set_number(self, "overlap", ge=0.0, lt=1.0)
        set_number(self, "overlap_past_start", ge=0.0, unit="m")
        n = set_number(self, "resolution", gt=0.0, unit="m")
        if method is ArcLengthMethod.TAYLOR and d is not None and n > d:
            raise ParameterError(
                "ScanSpec",
                "resolution",
                self.resolution,
                f"must not exceed the spacing d = {d:.12g} m with the taylor method",
            )
        if self.start_angle is not None:
            set_number(self, "start_angle")
        if self.span is not None:
            set_number(self, "span", gt=0.0)

    def _check_sides(self) -> None:
        """Store ``sides`` as a tuple of :class:`Side`; ParameterError on a bad one."""
        given: object = self.sides
        if isinstance(given, str | Side) or not isinstance(given, Iterable):
            raise ParameterError("ScanSpec", "sides", given, "must be a sequence of sides")
        items = list(given)
        sides = []
        for i, item in enumerate(items):
            try:
                sides.append(Side(item))
            except (ValueError, TypeError):
                rule = choice_rule(side.value for side in Side)
                raise ParameterError("ScanSpec", "sides", item, rule, index=i) from None
        words = [side.value for side in sides]
        if not sides:
            raise ParameterError("ScanSpec", "sides", words, "must name at least one side")
        repeated = sorted({w for w in words if words.count(w) > 1}, key=words.index)
        if repeated:
            rule = f"must not repeat a side (repeated: {', '.join(repeated)})"
            raise ParameterError("ScanSpec", "sides", words, rule)
        if self.side is not None:
            rule = (
                f"must not be given together with ScanSpec.side = {self.side.value!r} "
                "(sides for several passes, side for one)"
            )
            raise ParameterError("ScanSpec", "sides", words, rule)
        object.__setattr__(self, "sides", tuple(sides))
