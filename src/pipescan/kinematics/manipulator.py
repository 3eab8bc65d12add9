"""The manipulator: its design and joint limits, with the kinematic model as methods.

:class:`Manipulator` is the stable face of the kinematics package: each method calls the
module-level function of the same name (which takes the design as first argument) in
:mod:`~pipescan.kinematics.forward`, :mod:`~pipescan.kinematics.inverse` or
:mod:`~pipescan.kinematics.rates`. Those functions, the parameters of
:mod:`~pipescan.kinematics.design` and their shared constants are re-exported here too.

Joint coordinates ``q = [theta1, theta2, d3, theta4]`` [rad, rad, m, rad]; task coordinates
``x = [X, Y, Z, phi]`` [m, m, m, rad]. Every method takes arrays of shape ``(..., 4)``; a single
configuration is the batch ``(4,)``. The model is described in ``docs/kinematics.md``, the
frames, branches, angle wrapping and tolerances in ``docs/conventions.md``.

References
----------
Paper section 2 (direct and inverse geometric models, instantaneous kinematics).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal, overload

from numpy.typing import ArrayLike

from pipescan.errors import ParameterError
from pipescan.kinematics._batch import FloatArray
from pipescan.kinematics.design import (
    BRANCHES,
    DEFAULT_HOME,
    DEFAULT_SINGULAR_TOL,
    JOINT_NAMES,
    TASK_NAMES,
    Design,
    JointLimits,
)
from pipescan.kinematics.forward import forward, transducer_axis
from pipescan.kinematics.inverse import (
    Masked,
    OnError,
    arm_azimuth,
    inverse,
    inverse_all,
    inverse_path,
    wrap_angle,
)
from pipescan.kinematics.rates import (
    jacobian,
    jacobian_dot,
    joint_acceleration,
    joint_velocity,
    task_acceleration,
    task_velocity,
)

__all__ = [
    "BRANCHES",
    "DEFAULT_HOME",
    "DEFAULT_SINGULAR_TOL",
    "JOINT_NAMES",
    "TASK_NAMES",
    "Design",
    "JointLimits",
    "Manipulator",
    "OnError",
    "arm_azimuth",
    "forward",
    "inverse",
    "inverse_all",
    "inverse_path",
    "jacobian",
    "jacobian_dot",
    "joint_acceleration",
    "joint_velocity",
    "task_acceleration",
    "task_velocity",
    "transducer_axis",
    "wrap_angle",
]


@dataclass(frozen=True)
class Manipulator:
    """A manipulator: its design and joint limits, with the kinematic model as methods.

    Parameters
    ----------
    design : Design
    limits : JointLimits

    The methods are the stable face of the module-level functions of the same names (which
    take the design as first argument); see those for the details.

    Raises
    ------
    ParameterError
        ``Manipulator.design`` not a :class:`Design`, or ``Manipulator.limits`` not a
        :class:`JointLimits`.
    """

    design: Design = field(default_factory=Design)
    limits: JointLimits = field(default_factory=JointLimits)

    def __post_init__(self) -> None:
        if not isinstance(self.design, Design):
            raise ParameterError("Manipulator", "design", self.design, "must be a Design")
        if not isinstance(self.limits, JointLimits):
            raise ParameterError("Manipulator", "limits", self.limits, "must be a JointLimits")

    @classmethod
    def default(cls) -> Manipulator:
        """The documented default design and limits (``docs/default-design.md``)."""
        return cls(Design(), JointLimits())

    def forward(self, q: ArrayLike) -> FloatArray:
        """Direct geometric model; see :func:`forward`."""
        return forward(self.design, q)

    @overload
    def inverse(
        self, x: ArrayLike, *, branch: tuple[int, int] = ..., near: ArrayLike | None = ...,
        singular_tol: float = ..., on_error: Literal["raise", OnError.RAISE] = ...,
    ) -> FloatArray: ...
    @overload
    def inverse(
        self, x: ArrayLike, *, branch: tuple[int, int] = ..., near: ArrayLike | None = ...,
        singular_tol: float = ..., on_error: Literal["mask", OnError.MASK],
    ) -> Masked: ...
    @overload
    def inverse(
        self, x: ArrayLike, *, branch: tuple[int, int] = ..., near: ArrayLike | None = ...,
        singular_tol: float = ..., on_error: str | OnError = ...,
    ) -> FloatArray | Masked: ...
    def inverse(
        self,
        x: ArrayLike,
        *,
        branch: tuple[int, int] = (1, 1),
        near: ArrayLike | None = None,
        singular_tol: float = DEFAULT_SINGULAR_TOL,
        on_error: str | OnError = OnError.RAISE,
    ) -> FloatArray | Masked:
        """Inverse geometric model on one branch; see :func:`inverse`."""
        return inverse(
            self.design, x, branch=branch, near=near, singular_tol=singular_tol, on_error=on_error
        )

    @overload
    def inverse_all(
        self, x: ArrayLike, *, near: ArrayLike | None = ..., singular_tol: float = ...,
        on_error: Literal["raise", OnError.RAISE] = ...,
    ) -> FloatArray: ...
    @overload
    def inverse_all(
        self, x: ArrayLike, *, near: ArrayLike | None = ..., singular_tol: float = ...,
        on_error: Literal["mask", OnError.MASK],
    ) -> Masked: ...
    @overload
    def inverse_all(
        self, x: ArrayLike, *, near: ArrayLike | None = ..., singular_tol: float = ...,
        on_error: str | OnError = ...,
    ) -> FloatArray | Masked: ...
    def inverse_all(
        self,
        x: ArrayLike,
        *,
        near: ArrayLike | None = None,
        singular_tol: float = DEFAULT_SINGULAR_TOL,
        on_error: str | OnError = OnError.RAISE,
    ) -> FloatArray | Masked:
        """All four branches, shape ``(..., 4, 4)``; see :func:`inverse_all`."""
        return inverse_all(self.design, x, near=near, singular_tol=singular_tol, on_error=on_error)

    def inverse_path(
        self,
        x: ArrayLike,
        *,
        branch: tuple[int, int] = (1, 1),
        start: ArrayLike | None = None,
        singular_tol: float = DEFAULT_SINGULAR_TOL,
    ) -> FloatArray:
        """Continuous inverse of an ``(n, 4)`` time sequence; see :func:`inverse_path`."""
        return inverse_path(self.design, x, branch=branch, start=start, singular_tol=singular_tol)

    def jacobian(self, q: ArrayLike) -> FloatArray:
        """``J(q)``, shape ``(..., 4, 4)``; see :func:`jacobian`."""
        return jacobian(self.design, q)

    def jacobian_dot(self, q: ArrayLike, dq: ArrayLike) -> FloatArray:
        """``Jdot(q, dq)``, shape ``(..., 4, 4)``; see :func:`jacobian_dot`."""
        return jacobian_dot(self.design, q, dq)

    def task_velocity(self, q: ArrayLike, dq: ArrayLike) -> FloatArray:
        """``xdot = J qdot``; see :func:`task_velocity`."""
        return task_velocity(self.design, q, dq)

    def task_acceleration(self, q: ArrayLike, dq: ArrayLike, ddq: ArrayLike) -> FloatArray:
        """``xddot = Jdot qdot + J qddot``; see :func:`task_acceleration`."""
        return task_acceleration(self.design, q, dq, ddq)

    def joint_velocity(
        self, q: ArrayLike, dx: ArrayLike, *, singular_tol: float = DEFAULT_SINGULAR_TOL
    ) -> FloatArray:
        """``qdot = J^-1 xdot``; see :func:`joint_velocity`."""
        return joint_velocity(self.design, q, dx, singular_tol=singular_tol)

    def joint_acceleration(
        self,
        q: ArrayLike,
        dq: ArrayLike | None,
        dx: ArrayLike | None,
        ddx: ArrayLike,
        *,
        singular_tol: float = DEFAULT_SINGULAR_TOL,
    ) -> FloatArray:
        """``qddot = J^-1 (xddot - Jdot qdot)``; see :func:`joint_acceleration`."""
        return joint_acceleration(self.design, q, dq, dx, ddx, singular_tol=singular_tol)

    def arm_azimuth(self, xyz: ArrayLike, *, sv: int = 1) -> FloatArray:
        """``theta1`` of the inverse model for points ``(..., 3)``; see :func:`arm_azimuth`."""
        return arm_azimuth(self.design, xyz, sv=sv)

    def transducer_axis(self, q: ArrayLike) -> FloatArray:
        """Transducer axis ``x_e``, shape ``(..., 3)``; see :func:`transducer_axis`."""
        return transducer_axis(self.design, q)
