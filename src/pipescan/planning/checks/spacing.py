"""The spacing check: the worst sweep-gap error ``e_abs`` at most ``max_spacing_error``.

A whole-plan check: it reads the scan's spacing (how far the feet's gaps along the weld are from
the spacing asked), not the samples, so it is made once, when the report is.
"""

from __future__ import annotations

import math

from pipescan.planning.checks.report import SpacingSummary, Violation

__all__ = ["spacing_violation"]


def spacing_violation(spacing: SpacingSummary | None, limit: float) -> Violation | None:
    """The whole-plan ``spacing`` check: the worst sweep-gap error ``e_abs`` at most ``limit``."""
    e_abs = None if spacing is None else spacing.e_abs_m
    if spacing is None or e_abs is None or not math.isfinite(e_abs) or e_abs <= limit:
        return None
    return Violation(
        check="spacing", segment=None, t=None, value=float(e_abs), limit=limit,
        message=(
            f"spacing: worst sweep-gap error e_abs = {e_abs:.6g} m breaks the limit "
            f"{limit:.6g} m (method {spacing.method})"
        ),
    )  # fmt: skip
