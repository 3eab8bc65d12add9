"""What to scan: the pattern, side, offsets and spacing of a scan."""

from __future__ import annotations

import enum
import math
import numbers
from dataclasses import dataclass

from pipescan.errors import ConfigError
from pipescan.geometry.arclength import ArcLengthMethod, SpacingMode
from pipescan.geometry.welds import Side

__all__ = ["Pattern", "ScanSpec"]


class Pattern(enum.Enum):
    """Scan pattern (the config's ``scan.pattern`` words)."""

    SIMPLE = "simple"
    MEANDER = "meander"


def _check_finite(key: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ConfigError(key, f"must be a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ConfigError(key, f"must be finite, got {value!r}")
    return v


def _enum(key: str, cls: type[enum.Enum], value: object) -> enum.Enum:
    if isinstance(value, cls):
        return value
    try:
        return cls(value)
    except ValueError:
        valid = ", ".join(repr(m.value) for m in cls)
        raise ConfigError(key, f"must be one of {valid}, got {value!r}") from None


@dataclass(frozen=True)
class ScanSpec:
    """What to scan: pattern, side, offsets and spacing of a scan (the config's ``[scan]``).

    Parameters
    ----------
    pattern : Pattern
        ``SIMPLE`` or ``MEANDER`` (default).
    side : Side or None
        The side of the weld; ``None`` takes the weld's first side (``run``, ``above``, ``ccw``,
        ``pipe``). Checked against the weld by :func:`build_scan`.
    offset : float [m]
        Probe offset ``c >= 0``: distance along the sweep curve from the weld to the path.
    sweep_length : float [m]
        Sweep length ``L > 0`` (meander only).
    spacing : float [m]
        Sweep spacing ``d > 0`` along the weld centreline (meander only).
    resolution : float [m]
        Step ``N > 0`` of the paper's arc-length algorithm; with ``TAYLOR``, ``N <= d``.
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

    Raises
    ------
    ConfigError
        Naming the ``scan.*`` key, the value and the rule.
    """

    pattern: Pattern = Pattern.MEANDER
    side: Side | None = None
    offset: float = 0.01
    sweep_length: float = 0.05
    spacing: float = 0.03
    resolution: float = 0.006
    start_angle: float | None = None
    span: float | None = None
    spacing_mode: SpacingMode = SpacingMode.FIXED
    method: ArcLengthMethod = ArcLengthMethod.EXACT

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "pattern", _enum("scan.pattern", Pattern, self.pattern))
        if self.side is not None:
            set_(self, "side", _enum("scan.side", Side, self.side))
        set_(self, "spacing_mode", _enum("scan.spacing_mode", SpacingMode, self.spacing_mode))
        set_(self, "method", _enum("scan.arc_length_method", ArcLengthMethod, self.method))
        c = _check_finite("scan.offset", self.offset)
        if c < 0.0:
            raise ConfigError("scan.offset", f"must be >= 0 m, got {c!r}")
        length = _check_finite("scan.sweep_length", self.sweep_length)
        if length <= 0.0:
            raise ConfigError("scan.sweep_length", f"must be > 0 m, got {length!r}")
        d = _check_finite("scan.spacing", self.spacing)
        if d <= 0.0:
            raise ConfigError("scan.spacing", f"must be > 0 m, got {d!r}")
        n = _check_finite("scan.resolution", self.resolution)
        if n <= 0.0:
            raise ConfigError("scan.resolution", f"must be > 0 m, got {n!r}")
        if self.method is ArcLengthMethod.TAYLOR and n > d:
            raise ConfigError(
                "scan.resolution",
                f"N = {n!r} m must not exceed scan.spacing d = {d!r} m with the taylor method",
            )
        set_(self, "offset", c)
        set_(self, "sweep_length", length)
        set_(self, "spacing", d)
        set_(self, "resolution", n)
        if self.start_angle is not None:
            set_(self, "start_angle", _check_finite("scan.start_angle", self.start_angle))
        if self.span is not None:
            span = _check_finite("scan.span", self.span)
            if span <= 0.0:
                raise ConfigError("scan.span", f"must be > 0, got {span!r}")
            set_(self, "span", span)
