"""Path segments: what the scan layer hands to the trajectory layer.

A scan is an ordered tuple of :class:`PathSegment`, each a curve traversed once from rest to
rest over its whole parameter interval, in increasing parameter. Consecutive segments meet end
to start. The trajectory layer adds the approach and retract moves around them (and, between
the passes of a plan over several sides, a pause at home).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.geometry.curves import Curve

__all__ = ["SegmentKind", "Surface", "WeldCoordinates", "PathSegment"]


class SegmentKind(enum.Enum):
    """The kind of a trajectory segment, as written in the CSV's ``kind`` column."""

    APPROACH = "approach"
    SWEEP = "sweep"
    INDEX = "index"
    PATH = "path"
    RETRACT = "retract"
    #: At rest at ``home`` between two passes (the probe remounted for the next side); last,
    #: so that the codes of the other kinds stay what they were.
    PAUSE = "pause"


@runtime_checkable
class Surface(Protocol):
    """A part surface the probe rides on."""

    def inward_normal(self, points: ArrayLike) -> NDArray[np.float64]:
        """Unit inward normal (into the material) at surface points, shape (..., 3)."""
        ...

    def inward_normal_derivatives(
        self, points: ArrayLike, d1: ArrayLike, d2: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """The inward normal along a curve and its first two derivatives in the curve parameter.

        ``points, d1, d2`` are the curve's points and derivatives, shape (..., 3); returns
        ``(n, dn, ddn)``, each shape (..., 3). The trajectory differentiates the orientation
        rule with them analytically.
        """
        ...

    def distance(self, points: ArrayLike) -> NDArray[np.float64]:
        """Signed distance from the surface [m], positive outside the material, shape (...)."""
        ...


@runtime_checkable
class WeldCoordinates(Protocol):
    """Maps a segment curve's parameter to the weld coordinates ``(u, v)`` [m].

    ``u`` is the arc length along the weld centreline from the scan's first foot to the current
    foot; ``v`` the distance from the weld along the sweep curve.

    ``travelled``, when given, is the arc length along the segment's curve from the start of its
    interval to each ``param`` [m] (same shape); a map may use it instead of integrating
    (a sweep's ``v`` is its start offset plus or minus the distance travelled).
    """

    def __call__(
        self, param: ArrayLike, travelled: ArrayLike | None = None
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...


@dataclass(frozen=True)
class PathSegment:
    """One scan-path segment.

    Attributes
    ----------
    kind : SegmentKind
        ``SWEEP``, ``INDEX`` or ``PATH``.
    curve : Curve
        Traversed over ``curve.interval`` in increasing parameter.
    length : float
        Arc length of the curve over its interval [m].
    surface : Surface
        The surface the segment lies on (for the orientation rule and the checks).
    coordinates : WeldCoordinates
        Weld coordinates ``(u, v)`` of the curve's points, as functions of its parameter.
    index : int
        For sweeps, the number of the sweep (0 for the first); for index moves, the number of the
        sweep they lead to; 0 for a simple path.
    """

    kind: SegmentKind
    curve: Curve
    length: float
    surface: Surface
    coordinates: WeldCoordinates
    index: int = 0
