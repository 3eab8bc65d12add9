"""How a scan is timed: the path limits, the sample time, home and the stand-off."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pipescan.errors import InputError
from pipescan.planning.profile import check_limit

__all__ = ["MotionSpec"]


@dataclass(frozen=True)
class MotionSpec:
    """How the scan is timed: path limits, sample time, home and stand-off.

    Parameters
    ----------
    speed : float
        Limit on the transducer speed along a path segment [m/s] (the cruise speed of a sweep).
    acceleration : float
        Limit on the path acceleration ``|d2s/dt2|`` [m/s^2].
    jerk : float
        Limit on the path jerk ``|d3s/dt3|`` [m/s^3].
    sample_time : float
        ``T_S``, the step of the global time grid [s].
    home : sequence of 4 float
        Joint configuration the scan starts from and returns to [rad, rad, m, rad].
    standoff : float
        Distance of the stand-off pose from the surface along the normal [m] (the config's
        ``scan.standoff``); the touch-down and lift-off lines have this length.

    Raises
    ------
    LimitError
        A path limit that is not finite and > 0.
    InputError
        A bad ``sample_time``, ``home`` or ``standoff``.
    """

    speed: float = 0.03
    acceleration: float = 0.2
    jerk: float = 1.5
    sample_time: float = 0.004
    home: tuple[float, float, float, float] = (0.0, float(np.pi) - 0.2, 0.30, 0.2)
    standoff: float = 0.02

    def __post_init__(self) -> None:
        object.__setattr__(self, "speed", float(check_limit("motion.speed", self.speed)))
        object.__setattr__(
            self, "acceleration", float(check_limit("motion.acceleration", self.acceleration))
        )
        object.__setattr__(self, "jerk", float(check_limit("motion.jerk", self.jerk)))
        ts = float(self.sample_time)
        if not (np.isfinite(ts) and ts > 0.0):
            raise InputError(f"motion.sample_time = {self.sample_time!r}: must be a number > 0")
        object.__setattr__(self, "sample_time", ts)
        home = np.asarray(self.home, dtype=float)
        if home.shape != (4,) or not np.all(np.isfinite(home)):
            raise InputError(f"motion.home = {self.home!r}: must be 4 finite joint values")
        object.__setattr__(self, "home", tuple(float(h) for h in home))
        so = float(self.standoff)
        if not (np.isfinite(so) and so > 0.0):
            raise InputError(f"scan.standoff = {self.standoff!r}: must be a number > 0")
        object.__setattr__(self, "standoff", so)
