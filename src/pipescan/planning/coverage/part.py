"""The part and the probe: what the coverage model needs of the weld joint and the transducer."""

from __future__ import annotations

import math
from dataclasses import dataclass

from pipescan.errors import ParameterError
from pipescan.validation import check_number, set_number

__all__ = ["AUTO", "MOUNTS_DEG", "PartSpec", "ProbeSpec"]

#: The word that lets pipescan choose a value (``skew_deg``, ``scan.spacing``...).
AUTO = "auto"

#: The probe mounts a holder offers: the skew of the beam from ``z_e`` toward ``y_e`` [deg].
MOUNTS_DEG: tuple[float, ...] = (0.0, 90.0, 180.0, 270.0)


@dataclass(frozen=True)
class PartSpec:
    """The weld joint: wall, single-V weld and heat-affected zone (HAZ).

    Parameters
    ----------
    wall_thickness : float [m]
        ``t`` of the pipe the probe is on (the clamped pipe, the run pipe), > 0.
    branch_wall_thickness : float [m]
        ``t`` of the tee's branch pipe, > 0 (other welds ignore it).
    cap_width : float [m]
        Weld width ``w`` at the outer surface, > 0 and >= ``root_gap``.
    cap_height : float [m]
        Height of the weld cap above the surface, >= 0.
    root_gap : float [m]
        Weld width ``g`` at the inner surface, >= 0.
    haz_width : float [m]
        HAZ width ``e`` beyond each fusion face, along the surface, >= 0.

    Raises
    ------
    ParameterError
        Owner ``"PartSpec"``, for example ``PartSpec.root_gap = 0.03: must be <= cap_width``.
    """

    wall_thickness: float = 0.020
    branch_wall_thickness: float = 0.020
    cap_width: float = 0.026
    cap_height: float = 0.002
    root_gap: float = 0.002
    haz_width: float = 0.006

    def __post_init__(self) -> None:
        set_number(self, "wall_thickness", gt=0.0, unit="m")
        set_number(self, "branch_wall_thickness", gt=0.0, unit="m")
        w = set_number(self, "cap_width", gt=0.0, unit="m")
        set_number(self, "cap_height", ge=0.0, unit="m")
        set_number(self, "root_gap", ge=0.0, le=w, unit="m")
        set_number(self, "haz_width", ge=0.0, unit="m")

    def half_width(self, thickness: float, z: float) -> float:
        """ROI half-width ``h(z) + e`` at depth ``z`` in a wall of ``thickness`` [m]."""
        g, w = self.root_gap, self.cap_width
        return g / 2 + (w - g) / 2 * (1.0 - z / thickness) + self.haz_width


@dataclass(frozen=True)
class ProbeSpec:
    """The probe and its wedge.

    Parameters
    ----------
    footprint : float [m]
        Width ``f`` one pass examines (element width; a phased array's elevation aperture), > 0.
    angles_deg : tuple of float [deg]
        One refracted angle ``(b,)``, or a sectorial range ``(b1, b2)`` with ``b1 < b2``; each in
        ``[0, 90)``.
    skew_deg : float or "auto"
        The mount: the beam's skew from ``z_e`` toward ``y_e``, one of :data:`MOUNTS_DEG`, or
        ``"auto"`` (per side, the mount with the smallest skew error).
    wedge_length, wedge_width : float [m]
        Size of the wedge on the surface (along the beam, across it), > 0.
    index_to_front : float [m]
        Distance from the index point to the wedge's front face, ``>= 0`` and ``<=
        wedge_length``.

    Raises
    ------
    ParameterError
        Owner ``"ProbeSpec"``, for example ``ProbeSpec.angles_deg[1] = 40: must be > 60 deg``.
    """

    footprint: float = 0.0127
    angles_deg: tuple[float, ...] = (60.0,)
    skew_deg: float | str = AUTO
    wedge_length: float = 0.030
    wedge_width: float = 0.020
    index_to_front: float = 0.010

    def __post_init__(self) -> None:
        set_number(self, "footprint", gt=0.0, unit="m")
        angles = tuple(self.angles_deg) if isinstance(self.angles_deg, list | tuple) else None
        if angles is None or len(angles) not in (1, 2):
            raise ParameterError(
                "ProbeSpec", "angles_deg", self.angles_deg,
                "must be a list of one refracted angle or two (a sectorial range)",
            )  # fmt: skip
        angles = tuple(
            check_number("ProbeSpec", "angles_deg", a, ge=0.0, lt=90.0, unit="deg", index=i)
            for i, a in enumerate(angles)
        )
        if len(angles) == 2 and not angles[0] < angles[1]:
            rule = f"must be > angles_deg[0] = {angles[0]:.12g} deg (a range b1 < b2)"
            raise ParameterError("ProbeSpec", "angles_deg", angles[1], rule, index=1)
        object.__setattr__(self, "angles_deg", angles)
        if self.skew_deg != AUTO:
            skew = check_number("ProbeSpec", "skew_deg", self.skew_deg)
            if skew not in MOUNTS_DEG:
                raise ParameterError(
                    "ProbeSpec", "skew_deg", self.skew_deg, 'must be "auto", 0, 90, 180 or 270'
                )
            object.__setattr__(self, "skew_deg", skew)
        length = set_number(self, "wedge_length", gt=0.0, unit="m")
        set_number(self, "wedge_width", gt=0.0, unit="m")
        set_number(self, "index_to_front", ge=0.0, le=length, unit="m")

    @property
    def angle_range(self) -> tuple[float, float]:
        """``(b1, b2)`` [rad]; ``b1 = b2`` for a single angle."""
        a = self.angles_deg
        return math.radians(a[0]), math.radians(a[-1])
