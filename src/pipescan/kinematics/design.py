"""The manipulator's parameters and the facts every kinematics module shares.

Joint coordinates ``q = [theta1, theta2, d3, theta4]`` [rad, rad, m, rad] (:data:`JOINT_NAMES`);
task coordinates ``x = [X, Y, Z, phi]`` [m, m, m, rad] (:data:`TASK_NAMES`). :class:`Design`
holds the link lengths and the transducer mounting, :class:`JointLimits` the joint ranges and
rate limits. Both check their invariants when built and raise
:class:`~pipescan.errors.ParameterError` naming the class, the field and (for a vector) the
joint index, e.g. ``JointLimits.velocity[2] = -1: must be > 0``.

The defaults are the documented default design (``docs/default-design.md``); frames, branches
and tolerances are described in ``docs/conventions.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from pipescan.errors import ParameterError
from pipescan.validation import check_numbers, set_number

__all__ = [
    "BRANCHES",
    "DEFAULT_HOME",
    "DEFAULT_SINGULAR_TOL",
    "JOINT_NAMES",
    "TASK_NAMES",
    "Design",
    "JointLimits",
]

JOINT_NAMES: tuple[str, str, str, str] = ("theta1", "theta2", "d3", "theta4")
"""Joint order of every ``q`` array (and the joint names of the URDF)."""
TASK_NAMES: tuple[str, str, str, str] = ("X", "Y", "Z", "phi")
"""Component order of every ``x`` array."""
BRANCHES: tuple[tuple[int, int], ...] = ((1, 1), (1, -1), (-1, 1), (-1, -1))
"""The four inverse branches ``(sV, sd)``, in the order ``inverse_all`` returns them: ``sV`` the
sign of ``rho``, ``sd`` the sign of ``d3``. The real manipulator works on ``(1, 1)``."""
DEFAULT_HOME: tuple[float, float, float, float] = (0.0, math.pi - 0.2, 0.30, 0.2)
"""Default home configuration [rad, rad, m, rad]: arm at azimuth 0, slide straight down, the
probe about 6 cm off the pipe of the default weld."""
DEFAULT_SINGULAR_TOL = 1e-9
"""Default tolerance [m] on ``|d3|`` and ``|rho|`` below which a pose is exactly singular."""

_JOINT_VALUES = f"joint values ({', '.join(JOINT_NAMES)})"


@dataclass(frozen=True)
class Design:
    """Design parameters ``xi`` of the manipulator [m, m, m, m, m, rad].

    Parameters
    ----------
    a1 : float
        Radial distance from the pipe axis ``z0`` to the joint-2 axis [m].
    a4 : float
        Length of the last link, from the joint-4 axis to the mounting [m].
    xk, yk, zk : float
        Transducer mounting offsets in the last link's frame [m]; ``zk`` moves the transducer
        point out of the arm plane, along the joint-2 axis.
    phik : float
        Mounting rotation of the transducer about the joint-4 axis [rad].

    The defaults are the documented default design (``docs/default-design.md``).

    Raises
    ------
    ParameterError
        ``Design.<field> = value: must be a finite number`` if a field is not a finite real
        number (a bool or a string is refused).
    """

    a1: float = 0.45
    a4: float = 0.10
    xk: float = 0.05
    yk: float = 0.0
    zk: float = 0.02
    phik: float = 0.0

    def __post_init__(self) -> None:
        for f in fields(self):
            set_number(self, f.name)

    def as_dict(self) -> dict[str, float]:
        """The fields as a plain dict, keyed by field name."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


@dataclass(frozen=True)
class JointLimits:
    """Joint limits, four values each in joint order ``theta1, theta2, d3, theta4``.

    Parameters
    ----------
    position_min, position_max : sequence of 4 float [rad, rad, m, rad]
        Position range; ``position_min < position_max`` for every joint.
    velocity : sequence of 4 float [rad/s, rad/s, m/s, rad/s]
    acceleration : sequence of 4 float [rad/s^2, rad/s^2, m/s^2, rad/s^2]
    jerk : sequence of 4 float [rad/s^3, rad/s^3, m/s^3, rad/s^3]
        Magnitude limits, each > 0.

    Values are stored as tuples of floats. The defaults are the documented default limits
    (``docs/default-design.md``).

    Raises
    ------
    ParameterError
        Naming the field and the joint index, e.g. ``JointLimits.velocity[2] = -1: must be >
        0``; a range with ``position_min[j] >= position_max[j]`` is reported on
        ``position_min[j]``.
    """

    position_min: tuple[float, float, float, float] = (-7.0, 1.2, 0.05, -2.6)
    position_max: tuple[float, float, float, float] = (7.0, 5.1, 0.95, 2.6)
    velocity: tuple[float, float, float, float] = (0.6, 1.0, 0.25, 1.5)
    acceleration: tuple[float, float, float, float] = (1.5, 3.0, 0.6, 4.0)
    jerk: tuple[float, float, float, float] = (8.0, 15.0, 3.0, 20.0)

    def __post_init__(self) -> None:
        for f in fields(self):
            magnitude = f.name not in ("position_min", "position_max")
            values = check_numbers("JointLimits", f.name, getattr(self, f.name), 4,
                                   gt=0.0 if magnitude else None, what=_JOINT_VALUES)  # fmt: skip
            object.__setattr__(self, f.name, values)
        for j, (lo, hi) in enumerate(zip(self.position_min, self.position_max, strict=True)):
            if not lo < hi:
                raise ParameterError(
                    "JointLimits", "position_min", lo, f"must be < position_max[{j}] = {hi!r}", j
                )

    def as_dict(self) -> dict[str, list[float]]:
        """The fields as a plain dict of lists, keyed by field name."""
        return {f.name: list(getattr(self, f.name)) for f in fields(self)}
