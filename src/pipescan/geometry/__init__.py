"""Curves, surfaces, arc length and the weld types: the geometry of the part and of the scan
curves on it, in the base frame F0. Independent of the manipulator."""
