"""The thresholds a plan is held to."""

from __future__ import annotations

from dataclasses import dataclass

from pipescan.validation import set_number

__all__ = ["ChecksSpec"]


@dataclass(frozen=True)
class ChecksSpec:
    """The thresholds a plan is held to.

    Parameters
    ----------
    min_d3 : float
        Smallest allowed ``|d3|`` [m] (distance to the type-2 singularity in joint space), > 0.
    min_rho : float
        Smallest allowed ``|rho|`` [m] (distance to the type-1 singularity in joint space), > 0.
    tilt_limit_deg : float
        Largest allowed probe tilt [deg], in ``(0, 90)``: the range of the probe holder.
    max_spacing_error : float
        Largest allowed ``e_abs``, the worst deviation of a sweep gap from ``d`` [m], > 0.
    min_overlap : float
        Smallest allowed overlap of adjacent passes, ``1 - max_pitch / footprint``, a fraction
        in ``[0, 1]``.
    min_volume_coverage : float
        Smallest allowed beam coverage of the weld and its heat-affected zone at any station,
        a fraction in ``[0, 1]``.
    max_skew_error_deg : float
        Largest allowed angle between the beam's heading and the direction across the weld
        toward it [deg], in ``[0, 180]``.
    min_clearance : float
        Smallest allowed distance of each of the arm's bodies from the part [m], ``>= 0``.

    Raises
    ------
    ParameterError
        A threshold out of its range (owner ``"ChecksSpec"``, the field's name), for example
        ``ChecksSpec.tilt_limit_deg = 120: must be > 0 and < 90 deg``.
    """

    min_d3: float = 0.05
    min_rho: float = 0.05
    tilt_limit_deg: float = 40.0
    max_spacing_error: float = 0.001
    min_overlap: float = 0.10
    min_volume_coverage: float = 1.0
    max_skew_error_deg: float = 35.0
    min_clearance: float = 0.005

    def __post_init__(self) -> None:
        set_number(self, "min_d3", gt=0.0, unit="m")
        set_number(self, "min_rho", gt=0.0, unit="m")
        set_number(self, "tilt_limit_deg", gt=0.0, lt=90.0, unit="deg")
        set_number(self, "max_spacing_error", gt=0.0, unit="m")
        set_number(self, "min_overlap", ge=0.0, le=1.0)
        set_number(self, "min_volume_coverage", ge=0.0, le=1.0)
        set_number(self, "max_skew_error_deg", ge=0.0, le=180.0, unit="deg")
        set_number(self, "min_clearance", ge=0.0, unit="m")
