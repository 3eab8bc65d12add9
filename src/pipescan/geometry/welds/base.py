"""The weld base class and what the weld types share: sides, sweeps, offset maps, helpers.

Every weld type is a frozen dataclass subclass of :class:`Weld` whose fields are its parameters
(with their defaults), registered under its type word (``weld_type``) by
:func:`~pipescan.geometry.welds.registry.register_weld`. A weld offers

- ``centreline``: the weld centreline as a :class:`~pipescan.geometry.curves.Curve` whose
  parameter is the *weld parameter* ``w`` (the base-frame azimuth for the circumferential, elbow
  and branch welds, the height ``Z`` for the longitudinal seam);
- ``sides``: the :class:`Side` values a scan may take;
- ``surface(side)``: the part surface on that side (a :class:`~pipescan.geometry.surfaces.Surface`);
- ``sweep(side, foot, v0, v1, geometry=...)``: the sweep curve leaving the weld at weld
  parameter ``foot``, from offset ``v0`` to offset ``v1`` (distances along the sweep curve,
  exact), with its parameter-to-offset map; ``geometry`` (a :class:`SweepGeometry`) chooses
  between the sweeps of the paper and the geodesics leaving the weld at right angles;
- ``offset_curve(side, v, w0, w1, geometry=...)``: the points at offset ``v`` for weld
  parameters in ``[w0, w1]``; its own parameter *is* the weld parameter;
- ``weld_coordinates(side, points)``: for points on the side's surface, the weld parameter of
  the nearest centreline point, the surface distance to the centreline and the direction
  towards it;
- ``meshes(side=None, extent=...)``: grids of the pipes for plotting; ``clearance(points)``.

When the geometry refuses a scan parameter (a side the weld does not have, a start off the
seam, an offset leaving the part), it raises :class:`~pipescan.errors.ParameterError` with the
owner ``"ScanSpec"`` and the field at fault. All positions are in the base frame F0 (``z0`` =
axis of the clamped pipe), in metres; angles in radians. ``docs/welds.md`` describes the frames
of each weld; ``docs/extending.md`` how to add a weld type.
"""

from __future__ import annotations

import abc
import enum
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import InputError, ParameterError
from pipescan.geometry.arclength.quadrature import arc_length
from pipescan.geometry.curves.base import TWO_PI, Z0, Curve, Reversed, check_range
from pipescan.geometry.curves.nearest import nearest_on_curve
from pipescan.geometry.curves.primitives import CircleArc
from pipescan.geometry.solids import PointSolid, Solid
from pipescan.geometry.surfaces import Surface
from pipescan.validation import check_number

__all__ = [
    "Side",
    "SweepGeometry",
    "check_geometry",
    "Weld",
    "Sweep",
    "Mesh",
    "AffineOffset",
    "ArcOffset",
    "oriented",
    "check_offsets",
    "check_range",
    "circle_z",
    "cylinder_mesh",
    "girth_coordinates",
    "SCAN",
]

#: The owner named when the geometry refuses a scan parameter.
SCAN = "ScanSpec"

#: A plotting grid: ``(label, X, Y, Z)`` with ``X, Y, Z`` of one shape ``(n, m)`` [m].
Mesh = tuple[str, NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]


class Side(enum.Enum):
    """The side of a weld a scan runs on (``ScanSpec.side``; the values are the config's words)."""

    ABOVE = "above"
    BELOW = "below"
    CCW = "ccw"
    CW = "cw"
    PIPE = "pipe"
    ELBOW = "elbow"
    RUN = "run"
    BRANCH = "branch"


class SweepGeometry(enum.Enum):
    """Which curves the sweeps follow (``ScanSpec.sweep_geometry``; the values are the config's
    words).

    ``NORMAL``: surface geodesics leaving the weld centreline at right angles, so that the
    offset ``v`` along a sweep is the surface distance from the weld. ``PAPER``: the sweeps of
    the reference paper, which on the branch weld are the vertical sections of the run pipe and
    the vertical lines of the branch pipe (they meet the weld at an angle). On the
    circumferential, longitudinal and elbow welds both give the same curves.
    """

    NORMAL = "normal"
    PAPER = "paper"


def check_geometry(geometry: SweepGeometry | str) -> SweepGeometry:
    """The :class:`SweepGeometry` named by ``geometry``; ParameterError on
    ``ScanSpec.sweep_geometry`` if it names none."""
    try:
        return SweepGeometry(geometry)
    except ValueError:
        valid = ", ".join(repr(g.value) for g in SweepGeometry)
        raise ParameterError(
            SCAN, "sweep_geometry", side_word(geometry), f"must be one of {valid}"
        ) from None


def check_offsets(v0: float, v1: float, owner: str) -> tuple[float, float]:
    """``(v0, v1)`` as floats, finite, ``>= 0`` and different, else InputError naming ``owner``."""
    v0, v1 = float(v0), float(v1)
    if not (math.isfinite(v0) and math.isfinite(v1) and v0 >= 0.0 and v1 >= 0.0 and v0 != v1):
        raise InputError(
            f"{owner} needs finite offsets v0, v1 >= 0 with v0 != v1, got {v0!r}, {v1!r}"
        )
    return v0, v1


@dataclass(frozen=True)
class AffineOffset:
    """``v = v_start + scale (p - p_start)``."""

    v_start: float
    scale: float
    p_start: float

    def __call__(self, p: ArrayLike) -> NDArray[np.float64]:
        return self.v_start + self.scale * (np.asarray(p, dtype=float) - self.p_start)


@dataclass(frozen=True)
class ArcOffset:
    """``v = v_start + arc length of the curve from its interval start to p``."""

    curve: Curve
    v_start: float

    def __call__(self, p: ArrayLike) -> NDArray[np.float64]:
        p = np.asarray(p, dtype=float)
        a = self.curve.interval[0]
        s = np.asarray(arc_length(self.curve, np.full_like(p, a), p), dtype=float)
        return self.v_start + s


@dataclass(frozen=True)
class FlippedOffset:
    """The offset map of a reversed curve: ``v(p) = v_fwd(a + b - p)``."""

    forward: Callable[[ArrayLike], NDArray[np.float64]]
    a: float
    b: float

    def __call__(self, p: ArrayLike) -> NDArray[np.float64]:
        return self.forward(self.a + self.b - np.asarray(p, dtype=float))


@dataclass(frozen=True)
class Sweep:
    """A sweep curve with the map from its parameter to the offset ``v`` from the weld.

    Attributes
    ----------
    curve : Curve
        Runs from offset ``v0`` (at the start of its interval) to ``v1``.
    foot : float
        Weld parameter of the sweep's foot.
    v0, v1 : float [m]
    offset : callable
        ``offset(param) -> v`` [m], the distance along the sweep curve from the weld.
    length : float [m]
        ``|v1 - v0|``.
    """

    curve: Curve
    foot: float
    v0: float
    v1: float
    offset: Callable[[ArrayLike], NDArray[np.float64]]

    @property
    def length(self) -> float:
        return abs(self.v1 - self.v0)


def oriented(
    curve: Curve,
    offset: Callable[[ArrayLike], NDArray[np.float64]],
    foot: float,
    v0: float,
    v1: float,
) -> Sweep:
    """``curve`` runs from ``min(v0, v1)`` to ``max``; reverse it if ``v0 > v1``."""
    if v0 < v1:
        return Sweep(curve, foot, v0, v1, offset)
    a, b = curve.interval
    return Sweep(Reversed(curve), foot, v0, v1, FlippedOffset(offset, a, b))


def circle_z(radius: float, z: float, w0: float, w1: float) -> CircleArc:
    """The horizontal circle of ``radius`` about ``z0`` at height ``z``, azimuths ``[w0, w1]``."""
    return CircleArc(
        centre=np.array([0.0, 0.0, z]),
        radius=radius,
        e1=np.array([1.0, 0.0, 0.0]),
        e2=np.array([0.0, 1.0, 0.0]),
        u0=w0,
        u1=w1,
    )


def cylinder_mesh(
    label: str, radius: float, z_lo: float, z_hi: float, n: int = 73, m: int = 9
) -> Mesh:
    """A plotting grid of the cylinder of ``radius`` about ``z0`` from ``z_lo`` to ``z_hi``."""
    a, z = np.meshgrid(np.linspace(0.0, TWO_PI, n), np.linspace(z_lo, z_hi, m), indexing="ij")
    return (label, radius * np.cos(a), radius * np.sin(a), z)


def girth_coordinates(
    p: NDArray[np.float64], z_weld: float, sign: float
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Weld coordinates beside a girth weld at ``z_weld`` on a cylinder about ``z0``; ``sign``
    is ``+1`` on the side ``Z > z_weld``, ``-1`` below (used where a point is on the weld)."""
    w = np.mod(np.arctan2(p[..., 1], p[..., 0]), TWO_PI)
    w = np.where(w >= TWO_PI, 0.0, w)
    dz = p[..., 2] - z_weld
    away = np.where(dz > 0.0, 1.0, np.where(dz < 0.0, -1.0, sign))
    return w, np.abs(dz), -away[..., None] * Z0


def side_word(side: object) -> object:
    """The config word of a side (its value), or the object itself, for an error message."""
    return side.value if isinstance(side, enum.Enum) else side


class Weld(abc.ABC):
    """What every weld type offers (see the module docstring and ``docs/welds.md``).

    Subclasses are frozen dataclasses whose fields are the weld's parameters; they check them
    in ``__post_init__`` with :mod:`pipescan.validation` (owner: the class name).

    Attributes
    ----------
    weld_type : str
        The weld's type word, as a config names it (the registry's key).
    sides : tuple of Side
        The sides a scan may take; the first is the default.
    """

    weld_type: ClassVar[str]
    sides: ClassVar[tuple[Side, ...]]
    #: The unit of each init field that is a length (``"m"``) or an angle (``"rad"``); a config
    #: takes an angle also in degrees (``<field>_deg``) and refuses a length too large to be
    #: metres. Fields not listed are taken as they are.
    field_units: ClassVar[Mapping[str, str]] = {}
    #: The init field that is the outer radius of the clamped pipe [m] (it must fit inside the
    #: arm), or None if the weld type does not say.
    clamped_radius_field: ClassVar[str | None] = None

    # -- what each weld type writes ----------------------------------------------------------

    @property
    @abc.abstractmethod
    def centreline(self) -> Curve:
        """The weld centreline; its parameter is the weld parameter ``w``."""

    @abc.abstractmethod
    def surface(self, side: Side) -> Surface:
        """The part surface on ``side`` (signed distance, inward normal and its rates)."""

    @abc.abstractmethod
    def sweep(
        self,
        side: Side,
        foot: float,
        v0: float,
        v1: float,
        *,
        geometry: SweepGeometry = SweepGeometry.PAPER,
    ) -> Sweep:
        """Sweep curve at weld parameter ``foot`` from offset ``v0`` to ``v1`` [m], with its
        parameter-to-offset map; ``v0 > v1`` runs back towards the weld. ``geometry`` chooses
        the sweep curves (:class:`SweepGeometry`)."""

    @abc.abstractmethod
    def offset_curve(
        self,
        side: Side,
        v: float,
        w0: float,
        w1: float,
        *,
        geometry: SweepGeometry = SweepGeometry.PAPER,
    ) -> Curve:
        """Points at offset ``v`` [m] for weld parameters ``w0 <= w <= w1`` (parameter ``w``):
        the ends of the sweeps of ``geometry`` at ``v``."""

    @abc.abstractmethod
    def meshes(self, side: Side | None = None, extent: float = 0.15) -> list[Mesh]:
        """Grids ``(label, X, Y, Z)`` of the pipes near the weld (``extent`` [m]) for plotting."""

    @abc.abstractmethod
    def clearance(self, points: ArrayLike) -> NDArray[np.float64]:
        """Signed distance of points from the part (the pipes as solids), positive outside [m],
        shape ``points.shape[:-1]``."""

    # -- shared behaviour, overridden where a weld type knows more ---------------------------

    @property
    def clamped_radius(self) -> float:
        """Outer radius of the pipe the manipulator is clamped around [m] (by default, how deep
        the base origin lies inside the part)."""
        return float(-self.clearance(np.zeros(3)))

    def solids(self, cap_width: float = 0.0, cap_height: float = 0.0) -> tuple[Solid, ...]:
        """The part as solids for the arm's clearance: its pipes and the weld cap.

        Parameters
        ----------
        cap_width, cap_height : float [m]
            The weld cap's width at the surface and its height above it (no cap when either
            is 0).

        Returns
        -------
        tuple of Solid
            By default one solid known by :meth:`clearance` alone.
        """
        return (PointSolid("part", self.clearance),)

    @property
    def closed(self) -> bool:
        """Whether the weld is a closed loop (weld parameter periodic with period ``2 pi``)."""
        return True

    @property
    def default_start(self) -> float:
        """Weld parameter of the first foot when the scan gives no ``start_angle``."""
        return 0.0

    def max_span(self, start: float) -> float:
        """Largest scan span from ``start``: one turn [rad], or the rest of the seam [m]."""
        return TWO_PI

    def check_side(self, side: Side | str) -> Side:
        """The :class:`Side` named by ``side``; ParameterError on ``ScanSpec.side`` if this
        weld has no such side."""
        try:
            s: Side | None = Side(side)
        except ValueError:
            s = None
        if s is None or s not in self.sides:
            valid = ", ".join(repr(x.value) for x in self.sides)
            raise ParameterError(
                SCAN,
                "side",
                side_word(side),
                f"must be a side of a {self.weld_type} weld (valid sides: {valid})",
            )
        return s

    def check_start(self, start: float) -> None:
        """ParameterError on ``ScanSpec.start_angle`` if ``start`` is not on the weld."""
        check_number(SCAN, "start_angle", start)

    def check_extent(
        self,
        side: Side,
        v: float,
        w0: float,
        w1: float,
        parameter: str,
        *,
        geometry: SweepGeometry = SweepGeometry.PAPER,
    ) -> None:
        """ParameterError on ``ScanSpec.<parameter>`` (``"offset"``, ``"sweep_length"``) if
        offset ``v`` [m] along the sweeps of ``geometry`` leaves the part somewhere in
        ``[w0, w1]``; no limit by default."""
        self.check_side(side)
        check_geometry(geometry)

    def sweep_curve(
        self,
        side: Side,
        foot: float,
        v0: float,
        v1: float,
        *,
        geometry: SweepGeometry = SweepGeometry.PAPER,
    ) -> Curve:
        """``sweep(side, foot, v0, v1, geometry=geometry).curve``."""
        if geometry is SweepGeometry.PAPER:  # plug-in weld types may not take the keyword
            return self.sweep(side, foot, v0, v1).curve
        return self.sweep(side, foot, v0, v1, geometry=geometry).curve

    def weld_coordinates(
        self, side: Side, points: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Weld coordinates of points on the surface of ``side``.

        The base class gives a generic numerical answer for weld types that know no better: the
        nearest centreline point in space (a coarse grid, then Newton's method), the straight
        distance to it (the chord, which is shorter than the surface distance by a relative
        ``~ (v kappa)^2 / 24`` for a surface curvature ``kappa``), and the direction to it
        projected onto the surface's tangent plane. The weld types of pipescan override it
        with exact surface distances.

        Parameters
        ----------
        side : Side
        points : array_like, shape (..., 3) [m]
            Points on the surface of ``side``.

        Returns
        -------
        w : ndarray, shape (...)
            Weld parameter of the foot of the shortest surface path to the centreline, inside
            the centreline's parameter interval.
        v_perp : ndarray, shape (...) [m]
            That path's length, ``>= 0``: the surface distance to the weld centreline.
        toward : ndarray, shape (..., 3)
            Unit tangent vector of the surface at the point, along that path towards the weld
            (zero for a point on the centreline, where it has no direction).
        """
        s = self.check_side(side)
        p = np.asarray(points, dtype=float)
        w, foot = nearest_on_curve(self.centreline, p)
        d = foot - p
        n = self.surface(s).inward_normal(p)
        t = d - np.sum(d * n, axis=-1, keepdims=True) * n
        norm = np.linalg.norm(t, axis=-1, keepdims=True)
        toward = np.where(norm > 1e-15, t / np.where(norm > 1e-15, norm, 1.0), 0.0)
        return w, np.linalg.norm(d, axis=-1), toward

    def weld_arc_length(self, w0: float, w: ArrayLike) -> NDArray[np.float64]:
        """Arc length along the centreline from ``w0`` to each ``w``, shape ``w.shape`` [m].

        Integrates between consecutive sorted parameters and sums, so a long batch of
        parameters costs one short quadrature each; weld types with a closed form override it.
        """
        w = np.asarray(w, dtype=float)
        flat = np.append(w.ravel(), float(w0))
        order = np.argsort(flat, kind="stable")
        knots = flat[order]
        pieces = np.asarray(arc_length(self.centreline, knots[:-1], knots[1:]), dtype=float)
        cum = np.empty(knots.size)
        cum[order] = np.concatenate([[0.0], np.cumsum(pieces)])
        return (cum[:-1] - cum[-1]).reshape(w.shape)
