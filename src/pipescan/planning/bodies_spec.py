"""The arm's bodies for the clearance check: link capsules, the probe holder box, the clamp ring."""

from __future__ import annotations

from dataclasses import dataclass

from pipescan.planning.coverage.part import AUTO, ProbeSpec
from pipescan.validation import check_number, set_number, set_numbers

__all__ = ["BodiesSpec"]


@dataclass(frozen=True)
class BodiesSpec:
    """The sizes of the bodies the clearance check keeps off the part.

    Parameters
    ----------
    link_radius : tuple of 3 float [m]
        Radii of the capsules of link 1 (from the clamp ring to the joint-2 axis), link 2 (the
        slide, from the joint-2 axis to the joint-4 axis, ``d3`` long) and link 3 (from the
        joint-4 axis to the end of ``a4``), each > 0.
    holder_length, holder_width : float or "auto" [m]
        The probe holder and wedge box's size along the beam and across it, > 0; ``"auto"``:
        the wedge's (``ProbeSpec.wedge_length``, ``ProbeSpec.wedge_width``).
    holder_height : float [m]
        The box's height along the transducer axis, from the contact face up, > 0.
    contact_height : float [m]
        How much of the box above the contact face is exempt while the probe is on the surface
        (the wedge, which the gimbal sets flat on the part), ``>= 0`` and ``< holder_height``.
    clamp_ring : tuple of 2 float [m]
        The clamp ring around the clamped pipe: its radial thickness and its width along the
        pipe (centred on ``Z = 0``), each > 0.

    Raises
    ------
    ParameterError
        Owner ``"BodiesSpec"``, for example ``BodiesSpec.link_radius[1] = 0: must be > 0 m``.
    """

    link_radius: tuple[float, float, float] = (0.025, 0.015, 0.012)
    holder_length: float | str = AUTO
    holder_width: float | str = AUTO
    holder_height: float = 0.04
    contact_height: float = 0.015
    clamp_ring: tuple[float, float] = (0.03, 0.08)

    def __post_init__(self) -> None:
        set_numbers(self, "link_radius", 3, gt=0.0, unit="m")
        for name in ("holder_length", "holder_width"):
            if getattr(self, name) != AUTO:
                set_number(self, name, gt=0.0, unit="m")
        height = set_number(self, "holder_height", gt=0.0, unit="m")
        set_number(self, "contact_height", ge=0.0, lt=height, unit="m")
        set_numbers(self, "clamp_ring", 2, gt=0.0, unit="m")

    def holder_size(self, probe: ProbeSpec) -> tuple[float, float, float]:
        """``(length, width, height)`` of the holder box [m], ``"auto"`` sizes from ``probe``."""
        length = probe.wedge_length if self.holder_length == AUTO else self.holder_length
        width = probe.wedge_width if self.holder_width == AUTO else self.holder_width
        return (check_number("BodiesSpec", "holder_length", length),
                check_number("BodiesSpec", "holder_width", width), self.holder_height)  # fmt: skip
