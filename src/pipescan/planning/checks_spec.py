"""The thresholds a plan is held to."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from pipescan.errors import InputError

__all__ = ["ChecksSpec"]


@dataclass(frozen=True)
class ChecksSpec:
    """The thresholds a plan is held to (the config's ``[checks]`` table).

    Parameters
    ----------
    min_d3 : float
        Smallest allowed ``|d3|`` [m] (distance to the type-2 singularity in joint space).
    min_rho : float
        Smallest allowed ``|rho|`` [m] (distance to the type-1 singularity in joint space).
    tilt_limit_deg : float
        Largest allowed probe tilt [deg], in ``(0, 90)``: the range of the probe holder.
    max_spacing_error : float
        Largest allowed ``e_abs``, the worst deviation of a sweep gap from ``d`` [m].

    Raises
    ------
    InputError
        A threshold out of its range (naming ``checks.<key>``).
    """

    min_d3: float = 0.05
    min_rho: float = 0.05
    tilt_limit_deg: float = 40.0
    max_spacing_error: float = 0.001

    def __post_init__(self) -> None:
        for f in fields(self):
            raw = getattr(self, f.name)
            if isinstance(raw, bool) or not isinstance(raw, (int, float, np.floating)):
                raise InputError(f"checks.{f.name} = {raw!r}: must be a number")
            v = float(raw)
            if not (math.isfinite(v) and v > 0.0):
                raise InputError(f"checks.{f.name} = {getattr(self, f.name)!r}: must be > 0")
            object.__setattr__(self, f.name, v)
        if not self.tilt_limit_deg < 90.0:
            raise InputError(f"checks.tilt_limit_deg = {self.tilt_limit_deg!r}: must be < 90")
