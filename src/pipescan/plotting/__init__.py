"""Figures and animations (matplotlib, imported only when a function here is called).

Nothing in the rest of the package imports this subpackage at module level; the CLI imports it
only when pictures are asked for.
"""
