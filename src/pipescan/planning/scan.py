"""Scan patterns: a weld and a :class:`ScanSpec` become an ordered tuple of path segments.

* ``SIMPLE`` (phased-array probe): one ``PATH`` segment, the offset curve at ``v = c`` over the
  span from ``start_angle``.
* ``MEANDER`` (single-element probe): feet spaced ``d`` along the weld centreline (by the chosen
  arc-length method and spacing mode), a ``SWEEP`` at each foot -- out from ``c`` to ``c + L`` for
  even sweeps, back from ``c + L`` to ``c`` for odd ones -- joined by ``INDEX`` moves along the
  offset curve at ``v = c + L`` (after an outward sweep) or ``v = c`` (after a return sweep), so
  the path is continuous: out, index, back, index, out, ...

On a full turn of a closed weld the scan goes on past its start by
``ScanSpec.overlap_past_start`` (arc length along the weld): after the last foot of the turn it
indexes across the closing gap (``FIXED``: the shorter last gap; ``EVEN``: ``d'``) to the first
foot again, one period on, sweeps the first feet again, and ends at the foot that lies that
arc length past the first (``u = P + overlap_past_start``, ``P`` the weld's length), so the
first stretch is scanned twice. With ``overlap_past_start = 0`` the feet do not repeat the
first one: the scan ends at the last foot, the closing gap not indexed across. The simple
pattern's line likewise runs on past its start by that arc length.

Each :class:`~pipescan.planning.segments.PathSegment` carries its exact ``length``, its
``surface`` and its weld ``coordinates``: for a sweep ``u`` is the arc length along the weld
from the first
foot to its foot and ``v`` the distance along the sweep curve from the weld; for index moves and
the simple path ``u`` follows the current weld parameter and ``v`` is constant.

:func:`build_passes` gives one path per side of ``ScanSpec.sides`` (a plan over both sides of a
weld): each is the path :func:`build_scan` gives for that side alone, so every side has the same
feet and the same datum ``u = 0`` at the first foot (the sides share the weld line).

When the weld cannot take the scan (a side it does not have, a start off the seam, a span
beyond one turn, an offset or sweep leaving the part, a spacing the arc-length layer refuses),
:func:`build_scan` raises :class:`~pipescan.errors.ParameterError` on the
:class:`~pipescan.planning.scan_spec.ScanSpec` field at fault.

References
----------
``docs/welds.md`` (scan vocabulary, patterns); paper section 3.1 (spacing of the feet).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import InputError, ParameterError
from pipescan.geometry.arclength import ArcLengthMethod, Spacing, spacing_parameters
from pipescan.geometry.curves import Curve
from pipescan.geometry.welds import Side, Weld
from pipescan.planning.coverage.part import AUTO
from pipescan.planning.scan_spec import Pattern, ScanSpec
from pipescan.planning.segments import PathSegment, SegmentKind

__all__ = [
    "Side",
    "ScanPath",
    "build_passes",
    "build_scan",
    "check_sides",
    "scan_sides",
    "segment_length",
]


@dataclass(frozen=True)
class ScanPath:
    """The scan path of a weld: ordered segments, meeting end to start.

    Attributes
    ----------
    segments : tuple of PathSegment
        In time order; consecutive ones meet end to start to 1e-9 m.
    spacing : Spacing or None
        How the feet were spaced (``None`` for a simple scan).
    weld : Weld
    spec : ScanSpec
    side : Side
        The side actually scanned.
    feet : ndarray, shape (m,)
        Weld parameters of the sweep feet (read-only; empty for a simple scan).
    """

    segments: tuple[PathSegment, ...]
    spacing: Spacing | None
    weld: Weld
    spec: ScanSpec
    side: Side
    feet: NDArray[np.float64]

    @property
    def length(self) -> float:
        """Total path length [m]."""
        return float(sum(seg.length for seg in self.segments))

    @property
    def start_point(self) -> NDArray[np.float64]:
        """First point of the path, shape (3,) [m]."""
        seg = self.segments[0]
        return seg.curve.point(seg.curve.interval[0])

    @property
    def end_point(self) -> NDArray[np.float64]:
        """Last point of the path, shape (3,) [m]."""
        seg = self.segments[-1]
        return seg.curve.point(seg.curve.interval[1])


# --------------------------------------------------------------------------------------------
# Weld coordinates of the segments
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class _SweepCoordinates:
    """``u`` fixed (the foot's weld arc length), ``v`` from the sweep's offset map.

    Given the distance travelled along the sweep, ``v = v0 + travelled`` (outward) or
    ``v0 - travelled`` (back towards the weld), with no quadrature.
    """

    u: float
    offset: Callable[[ArrayLike], NDArray[np.float64]]
    v0: float
    v1: float

    def __call__(
        self, param: ArrayLike, travelled: ArrayLike | None = None
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        p = np.asarray(param, dtype=float)
        if travelled is None:
            v = np.asarray(self.offset(p), dtype=float)
        else:
            sign = 1.0 if self.v1 >= self.v0 else -1.0
            v = self.v0 + sign * np.broadcast_to(np.asarray(travelled, dtype=float), p.shape)
        return np.full(p.shape, self.u), v


@dataclass(frozen=True)
class _AlongCoordinates:
    """``u`` = weld arc length from the first foot to the current weld parameter, ``v`` fixed.

    Measured as ``u_base`` (the arc length to the weld parameter ``base``, where the segment
    starts) plus the arc length from ``base``, so that only the segment's own stretch of the
    weld is integrated.
    """

    weld: Weld
    base: float
    u_base: float
    v: float

    def __call__(
        self, param: ArrayLike, travelled: ArrayLike | None = None
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        p = np.asarray(param, dtype=float)
        u = self.u_base + np.asarray(self.weld.weld_arc_length(self.base, p), dtype=float)
        return u, np.full(p.shape, self.v)


def segment_length(curve: Curve) -> float:
    """Exact arc length of a curve over its interval [m] (closed forms where there are some)."""
    return curve.length


# --------------------------------------------------------------------------------------------
# The patterns
# --------------------------------------------------------------------------------------------


def _check_numeric(spec: ScanSpec) -> None:
    """An InputError (a ParameterError on the field) if a length the pattern uses is still
    ``"auto"``."""
    used = ("offset",) if spec.pattern is Pattern.SIMPLE else ("offset", "sweep_length", "spacing")
    for name in used:
        if getattr(spec, name) == AUTO:
            rule = "resolve auto values first (the scan path is built from numbers)"
            raise ParameterError("ScanSpec", name, AUTO, rule)


def _resolve(weld: Weld, spec: ScanSpec) -> tuple[Side, float, float, bool]:
    """Side, start, span and whether the span is a full closed turn; ParameterError on the
    ScanSpec field at fault if the weld cannot take them."""
    _check_numeric(spec)
    side = scan_sides(weld, spec)[0]
    start = spec.start_angle if spec.start_angle is not None else weld.default_start
    weld.check_start(start)
    max_span = weld.max_span(start)
    unit = "rad" if weld.closed else "m"
    if spec.span is None:
        span = max_span
    else:
        span = spec.span
        if span > max_span * (1.0 + 1e-12):
            what = "one turn" if weld.closed else "the seam left after the start"
            raise ParameterError(
                "ScanSpec", "span", span, f"must be <= {what} ({max_span:.12g} {unit})"
            )
        span = min(span, max_span)
    full_turn = weld.closed and abs(span - max_span) <= 1e-12 * max_span
    return side, float(start), float(span), bool(full_turn)


#: A foot of the first turn this close [m] to the end of the overlap past the start is its end.
_SNAP = 1e-6


def _overlap_end(weld: Weld, start: float, overlap: float) -> float:
    """The weld parameter ``overlap`` m of arc past ``start``, one turn on; ParameterError on
    ``ScanSpec.overlap_past_start`` unless the overlap is shorter than one turn."""
    period = 2.0 * math.pi
    total = float(weld.weld_arc_length(start, np.array(start + period)))
    if overlap >= total:
        rule = f"must be shorter than one turn of the weld ({total:.6g} m)"
        raise ParameterError("ScanSpec", "overlap_past_start", overlap, rule)
    step = float(np.asarray(weld.centreline.parameter_increment(start, np.array(overlap))))
    return start + period + step


def _past_start(weld: Weld, feet: NDArray[np.float64], overlap: float) -> NDArray[np.float64]:
    """The feet of a full turn, then those less than ``overlap`` m of arc past the first again
    (one period on), then the foot ``overlap`` m past the first."""
    first = float(feet[0])
    end = _overlap_end(weld, first, overlap)
    u = np.asarray(weld.weld_arc_length(first, feet), dtype=float)
    again = feet[u < overlap - _SNAP] + 2.0 * math.pi
    return np.concatenate([feet, again, [end]])


def _simple(
    weld: Weld, spec: ScanSpec, side: Side, start: float, span: float, full_turn: bool
) -> ScanPath:
    c = float(spec.offset)
    g = spec.sweep_geometry
    weld.check_extent(side, c, start, start + span, "offset", geometry=g)
    end = start + span
    if full_turn and spec.overlap_past_start > 0.0:
        end = _overlap_end(weld, start, float(spec.overlap_past_start))
    curve = weld.offset_curve(side, c, start, end, geometry=g)
    segment = PathSegment(
        kind=SegmentKind.PATH,
        curve=curve,
        length=segment_length(curve),
        surface=weld.surface(side),
        coordinates=_AlongCoordinates(weld, start, 0.0, c),
        index=0,
    )
    feet = np.zeros(0)
    feet.setflags(write=False)
    return ScanPath((segment,), None, weld, spec, side, feet)


#: The ScanSpec field behind each argument of the arc-length layer that it may refuse.
_SPACING_FIELDS = {"d": "spacing", "resolution": "resolution", "span": "span"}


def _spacing(weld: Weld, spec: ScanSpec, start: float, span: float) -> Spacing:
    """The feet of the sweeps; a refusal of the arc-length layer becomes a ParameterError on
    the ScanSpec field at fault (``spacing`` unless the layer names another)."""
    try:
        return spacing_parameters(
            weld.centreline,
            float(spec.spacing),
            u_start=start,
            span=span,
            mode=spec.spacing_mode,
            method=spec.method,
            resolution=spec.resolution if spec.method is ArcLengthMethod.TAYLOR else None,
        )
    except ParameterError as exc:
        field = _SPACING_FIELDS.get(exc.parameter, "spacing")
        raise ParameterError("ScanSpec", field, exc.value, exc.rule) from None
    except InputError as exc:
        raise ParameterError("ScanSpec", "spacing", spec.spacing, str(exc)) from None


def _meander(
    weld: Weld, spec: ScanSpec, side: Side, start: float, span: float, full_turn: bool,
    segments_too: bool = True,
) -> ScanPath:
    c, length = float(spec.offset), float(spec.sweep_length)
    far = c + length
    g = spec.sweep_geometry
    weld.check_extent(side, c, start, start + span, "offset", geometry=g)
    try:
        weld.check_extent(side, far, start, start + span, "sweep_length", geometry=g)
    except ParameterError as exc:  # name the sweep length as given, beside the offset
        raise ParameterError(
            "ScanSpec", "sweep_length", length, f"with the offset {c!r} m, {exc.rule}"
        ) from None
    spacing = _spacing(weld, spec, start, span)
    feet = np.array(spacing.params, dtype=float)
    if weld.closed and full_turn and feet.size > 1:
        # Never sweep the first foot twice (a foot one period on, within rounding).
        period = 2.0 * math.pi
        keep = feet < feet[0] + period - 1e-9
        feet = feet[keep]
    if weld.closed and full_turn and spec.overlap_past_start > 0.0:
        feet = _past_start(weld, feet, float(spec.overlap_past_start))
    # Approximate methods may step a hair past an open weld's end; keep the feet on the weld.
    if not weld.closed:
        a, b = weld.centreline.interval
        feet = np.clip(feet, a, b)
    if not segments_too:  # the feet alone, for the search of an automatic spacing
        feet.setflags(write=False)
        return ScanPath((), spacing, weld, spec, side, feet)
    u_feet = np.asarray(weld.weld_arc_length(float(feet[0]), feet), dtype=float)
    surface = weld.surface(side)
    segments: list[PathSegment] = []
    for k, foot in enumerate(feet):
        if k > 0:
            v_idx = far if k % 2 == 1 else c
            curve = weld.offset_curve(side, v_idx, float(feet[k - 1]), float(foot), geometry=g)
            segments.append(
                PathSegment(
                    kind=SegmentKind.INDEX,
                    curve=curve,
                    length=segment_length(curve),
                    surface=surface,
                    coordinates=_AlongCoordinates(
                        weld, float(feet[k - 1]), float(u_feet[k - 1]), v_idx
                    ),
                    index=k,
                )
            )
        v0, v1 = (c, far) if k % 2 == 0 else (far, c)
        sweep = weld.sweep(side, float(foot), v0, v1, geometry=g)
        segments.append(
            PathSegment(
                kind=SegmentKind.SWEEP,
                curve=sweep.curve,
                length=length,
                surface=surface,
                coordinates=_SweepCoordinates(float(u_feet[k]), sweep.offset, v0, v1),
                index=k,
            )
        )
    feet.setflags(write=False)
    return ScanPath(tuple(segments), spacing, weld, spec, side, feet)


def build_scan(weld: Weld, spec: ScanSpec, *, segments: bool = True) -> ScanPath:
    """The scan path of ``spec`` on ``weld``.

    Parameters
    ----------
    weld : Weld
        Any registered weld type (:data:`~pipescan.geometry.welds.WELD_TYPES`).
    spec : ScanSpec
    segments : bool
        False: a meander's feet and spacing alone, with no segments (what the search of an
        automatic spacing measures; a simple scan is built whole).

    Returns
    -------
    ScanPath
        Segments in time order, meeting end to start.

    Raises
    ------
    InputError
        A length the pattern uses (``offset``; for a meander also ``sweep_length`` and
        ``spacing``) is still ``"auto"``: ``ScanSpec.spacing = 'auto': resolve auto values
        first ...`` (a :class:`~pipescan.errors.ParameterError` on that field).
    ParameterError
        With owner ``"ScanSpec"`` and the field at fault: a side the weld does not have
        (``side``), a start off the seam (``start_angle``), a span beyond one turn or the seam
        (``span``), an offset or sweep leaving the part -- past the side of the run pipe, past
        the elbow's end, past half the circumference of a longitudinal weld (``offset``,
        ``sweep_length``) --, a spacing the arc-length layer refuses (``spacing``,
        ``resolution``), or an overlap past the start of a full turn as long as the turn
        (``overlap_past_start``).

    References
    ----------
    ``docs/welds.md`` (patterns); paper section 3.1 (spacing).
    """
    side, start, span, full_turn = _resolve(weld, spec)
    if spec.pattern is Pattern.SIMPLE:
        return _simple(weld, spec, side, start, span, full_turn)
    return _meander(weld, spec, side, start, span, full_turn, segments)


def scan_sides(weld: Weld, spec: ScanSpec) -> tuple[Side, ...]:
    """The sides a spec scans, in order, each checked against the weld.

    ``spec.sides`` when given, else the one side ``spec.side``, else the weld's first side.

    Raises
    ------
    ParameterError
        A side the weld does not have: on ``ScanSpec.side``, or on ``ScanSpec.sides[i]``.
    """
    if spec.sides is None:
        return (weld.check_side(spec.side if spec.side is not None else weld.sides[0]),)
    return check_sides(weld, spec.sides)


def check_sides(weld: Weld, sides: Sequence[Side | str]) -> tuple[Side, ...]:
    """The :class:`Side` named by each of ``sides`` (sides or their words), in order.

    Raises
    ------
    ParameterError
        ``ScanSpec.sides[i]``: the first that is not a side of this weld.
    """
    out = []
    for i, side in enumerate(sides):
        try:
            out.append(weld.check_side(side))
        except ParameterError as exc:
            raise ParameterError("ScanSpec", "sides", exc.value, exc.rule, index=i) from None
    return tuple(out)


def build_passes(weld: Weld, spec: ScanSpec, *, segments: bool = True) -> tuple[ScanPath, ...]:
    """The scan path of every side of ``spec`` on ``weld``, one per side, in order.

    Each is what :func:`build_scan` gives for that side alone (its ``spec`` has ``side`` set
    and no ``sides``): the sides share the weld line, the feet and the datum ``u = 0`` at the
    first foot.

    Parameters
    ----------
    weld : Weld
    spec : ScanSpec
        ``sides`` for several passes; without it the one side of :func:`build_scan`.
    segments : bool
        As :func:`build_scan`.

    Returns
    -------
    tuple of ScanPath
        One per side, at least one.

    Raises
    ------
    ParameterError
        As :func:`build_scan`; a side the weld does not have is named as ``ScanSpec.sides[i]``.
    """
    sides = scan_sides(weld, spec)
    if spec.sides is None:
        return (build_scan(weld, spec, segments=segments),)
    return tuple(build_scan(weld, replace(spec, side=side, sides=None), segments=segments)
                 for side in sides)  # fmt: skip
