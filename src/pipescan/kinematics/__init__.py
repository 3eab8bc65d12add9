"""The manipulator's kinematic model: design, joint limits, forward and inverse geometry, the
Jacobian and its derivative, and the singularities. Depends on nothing else in pipescan but the
errors and the shared parameter checks."""
