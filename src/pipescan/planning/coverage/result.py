"""What a plan's coverage measurement holds: per side and combined, ready for the report and
the pictures.

Weld coordinates (``docs/coverage.md``): ``u`` is the arc length along the weld centreline from
the datum ``u = 0`` (the scan's first foot) in the travel direction, ``v`` the distance along a
sweep from its foot, ``v_perp`` the surface distance from the weld centreline. Every length is in
metres, every fraction in ``[0, 1]``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["SideCoverage", "CombinedCoverage", "Coverage"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class SideCoverage:
    """The coverage of one side of the weld.

    Attributes
    ----------
    side : str
        The side's config word (``"run"``, ``"above"``, ...).
    mount_deg : float [deg]
        The probe's skew mount on this side (0, 90, 180 or 270).
    footprint : float [m]
        Width ``f`` one pass examines.
    u : ndarray, shape (m,) [m]
        ``u`` of each station (a sweep's foot; every scan step of a simple plan).
    band : ndarray, shape (m, 2) [m]
        ``[v0, v1]`` of each station: the smallest and largest ``v_perp`` of the index point
        while the probe is on the surface (``v0 = v1`` on a simple plan).
    volume : ndarray, shape (m,)
        Beam coverage of the weld + HAZ cross-section at each station.
    v_levels : ndarray, shape (nv,) [m]
        The sweep distances ``v`` at which adjacent sweeps are compared (empty for a simple
        plan).
    track_x : ndarray, shape (m, nv) [m]
        Where each sweep lies at each ``v`` level, as a distance along that level: ``0`` for the
        first sweep, then the cumulative pitch ``sum_{i<k} pitch[i, j]`` (so at ``v = 0`` of
        sweeps that leave the weld line it is ``u``). The coverage map draws the tracks here.
    pitch : ndarray, shape (m - 1 + closing, nv) [m]
        Surface distance between sweeps ``k`` and ``k + 1`` at each ``v`` level; on a full turn
        of a closed weld a last row compares the last sweep with the first (the closing gap).
    skew_deg : ndarray, shape (m,) [deg]
        The largest skew error over each station's sweep samples.
    """

    side: str
    mount_deg: float
    footprint: float
    u: FloatArray
    band: FloatArray
    volume: FloatArray
    v_levels: FloatArray
    track_x: FloatArray
    pitch: FloatArray
    skew_deg: FloatArray

    @property
    def stations(self) -> int:
        """Number of stations."""
        return int(self.u.size)

    @property
    def max_pitch(self) -> tuple[float, float] | None:
        """``(max pitch [m], u [m] of the pair's first sweep)``; None without two sweeps."""
        if self.pitch.size == 0:
            return None
        k, _ = np.unravel_index(int(np.argmax(self.pitch)), self.pitch.shape)
        return float(self.pitch.max()), float(self.u[k])

    @property
    def min_overlap(self) -> float | None:
        """``1 - max_pitch / footprint``; None without two sweeps (negative: a bare strip)."""
        worst = self.max_pitch
        return None if worst is None else 1.0 - worst[0] / self.footprint

    @property
    def volume_min(self) -> tuple[float, float]:
        """``(smallest volume coverage, u [m] of its station)``."""
        k = int(np.argmin(self.volume))
        return float(self.volume[k]), float(self.u[k])

    @property
    def skew_max(self) -> tuple[float, float]:
        """``(largest skew error [deg], u [m] of its station)``."""
        k = int(np.argmax(self.skew_deg))
        return float(self.skew_deg[k]), float(self.u[k])


@dataclass(frozen=True)
class CombinedCoverage:
    """The volume coverage of both sides together (each station paired with the other side's
    station nearest in ``u``).

    Attributes
    ----------
    u : ndarray, shape (m,) [m]
        ``u`` of the first side's stations.
    volume : ndarray, shape (m,)
    """

    u: FloatArray
    volume: FloatArray

    @property
    def volume_min(self) -> tuple[float, float]:
        """``(smallest combined coverage, u [m])``."""
        k = int(np.argmin(self.volume))
        return float(self.volume[k]), float(self.u[k])


@dataclass(frozen=True)
class Coverage:
    """A plan's coverage.

    Attributes
    ----------
    sides : tuple of SideCoverage
        In scan order.
    combined : CombinedCoverage
        Both sides together; for a one-sided plan, that side's own volume coverage.
    """

    sides: tuple[SideCoverage, ...]
    combined: CombinedCoverage
