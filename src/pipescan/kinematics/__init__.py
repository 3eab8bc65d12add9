"""The manipulator's kinematic model: design, joint limits, forward and inverse geometry, the
Jacobian and its derivative, and the singularities. Depends on nothing else in pipescan but the
errors and the shared parameter checks."""

from pipescan.kinematics.manipulator import (
    BRANCHES,
    DEFAULT_HOME,
    JOINT_NAMES,
    TASK_NAMES,
    Design,
    JointLimits,
    Manipulator,
)
from pipescan.kinematics.singularity import SingularityType, classify

__all__ = [
    "BRANCHES",
    "DEFAULT_HOME",
    "JOINT_NAMES",
    "TASK_NAMES",
    "Design",
    "JointLimits",
    "Manipulator",
    "SingularityType",
    "classify",
]
