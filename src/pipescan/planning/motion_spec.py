"""How a scan is timed: the path limits, the sample time, home and the stand-off."""

from __future__ import annotations

from dataclasses import dataclass

from pipescan.kinematics import DEFAULT_HOME
from pipescan.validation import set_number, set_numbers

__all__ = ["MotionSpec"]


@dataclass(frozen=True)
class MotionSpec:
    """How the scan is timed: path limits, sample time, home and stand-off.

    Parameters
    ----------
    speed : float
        Limit on the transducer speed along a path segment [m/s] (the cruise speed of a sweep),
        > 0.
    acceleration : float
        Limit on the path acceleration ``|d2s/dt2|`` [m/s^2], > 0.
    jerk : float
        Limit on the path jerk ``|d3s/dt3|`` [m/s^3], > 0.
    sample_time : float
        ``T_S``, the step of the global time grid [s], > 0.
    home : sequence of 4 float
        Joint configuration the scan starts from and returns to [rad, rad, m, rad]; by default
        :data:`pipescan.kinematics.DEFAULT_HOME`. That it lies within the joint limits is
        checked where both are known (:class:`~pipescan.planning.plan_config.PlanConfig`).
    standoff : float
        Distance of the stand-off pose from the surface along the normal [m], > 0; the
        touch-down and lift-off lines have this length.
    remount_time : float
        How long the plan pauses at ``home`` before a pass that needs the probe remounted (a
        side whose probe mount differs from the previous pass's) [s], >= 0.

    Raises
    ------
    ParameterError
        A field that breaks its rule (owner ``"MotionSpec"``, the field's name), for example
        ``MotionSpec.speed = 0: must be > 0 m/s``.
    """

    speed: float = 0.03
    acceleration: float = 0.2
    jerk: float = 1.5
    sample_time: float = 0.004
    home: tuple[float, float, float, float] = DEFAULT_HOME
    standoff: float = 0.02
    remount_time: float = 60.0

    def __post_init__(self) -> None:
        set_number(self, "speed", gt=0.0, unit="m/s")
        set_number(self, "acceleration", gt=0.0, unit="m/s^2")
        set_number(self, "jerk", gt=0.0, unit="m/s^3")
        set_number(self, "sample_time", gt=0.0, unit="s")
        set_numbers(self, "home", 4, what="joint values")
        set_number(self, "standoff", gt=0.0, unit="m")
        set_number(self, "remount_time", ge=0.0, unit="s")
