"""The manipulator's kinematic model: design, joint limits, forward and inverse geometry, the
Jacobian and its derivative, the singularities and the transform chain.

One module per concept: :mod:`~pipescan.kinematics.design` (parameters and the shared facts),
:mod:`~pipescan.kinematics.forward`, :mod:`~pipescan.kinematics.inverse`,
:mod:`~pipescan.kinematics.rates` (J, Jdot and the rate maps),
:mod:`~pipescan.kinematics.singularity`, :mod:`~pipescan.kinematics.chain` (the elementary
transforms behind the URDF and the pictures) and :mod:`~pipescan.kinematics.manipulator` (the
:class:`Manipulator` facade). Depends on nothing else in pipescan but the errors and the shared
parameter checks; imports only numpy.
"""

from pipescan.kinematics.design import (
    BRANCHES,
    DEFAULT_HOME,
    DEFAULT_SINGULAR_TOL,
    JOINT_NAMES,
    TASK_NAMES,
    Design,
    JointLimits,
)
from pipescan.kinematics.manipulator import Manipulator
from pipescan.kinematics.singularity import SingularityType, classify

__all__ = [
    "BRANCHES",
    "DEFAULT_HOME",
    "DEFAULT_SINGULAR_TOL",
    "JOINT_NAMES",
    "TASK_NAMES",
    "Design",
    "JointLimits",
    "Manipulator",
    "SingularityType",
    "classify",
]
