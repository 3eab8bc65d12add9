"""The ultrasonic acquisition: how fast the instrument records, so how fast the probe may scan."""

from __future__ import annotations

from dataclasses import dataclass

from pipescan.errors import ParameterError
from pipescan.validation import set_number

__all__ = ["AcquisitionSpec"]


@dataclass(frozen=True)
class AcquisitionSpec:
    """The instrument's data rate, which caps the speed of the recording moves.

    Every ``scan_step`` of travel along a sweep (or a simple path) the instrument records a
    position: ``beams`` focal laws, each fired ``averaging`` times, at ``prf_hz`` pulses per
    second. The probe may then move at most ``prf_hz * scan_step / (beams * averaging)``
    (:attr:`speed_cap`).

    Parameters
    ----------
    prf_hz : float
        Pulse repetition frequency [Hz], > 0.
    scan_step : float
        The recording step along the scan [m], > 0 (also the station step of a simple scan's
        coverage).
    beams : float
        Focal laws fired per position, a whole number >= 1 (1 for a single element).
    averaging : float
        Pulses averaged per beam and position, a whole number >= 1.

    Raises
    ------
    ParameterError
        A field that breaks its rule (owner ``"AcquisitionSpec"``).
    """

    prf_hz: float = 1000.0
    scan_step: float = 0.001
    beams: float = 1.0
    averaging: float = 1.0

    def __post_init__(self) -> None:
        set_number(self, "prf_hz", gt=0.0, unit="Hz")
        set_number(self, "scan_step", gt=0.0, unit="m")
        for name in ("beams", "averaging"):
            value = set_number(self, name, ge=1.0)
            if value != int(value):
                raise ParameterError("AcquisitionSpec", name, value, "must be a whole number >= 1")

    @property
    def speed_cap(self) -> float:
        """The fastest the probe may record at, ``prf_hz * scan_step / (beams * averaging)``
        [m/s]."""
        return self.prf_hz * self.scan_step / (self.beams * self.averaging)
