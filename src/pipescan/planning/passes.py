"""The passes of a plan: one scan path per side, each with the pause at home before it.

A plan over several sides of a weld moves through its passes one after the other, each from
``home`` back to ``home``: approach, touch-down, the side's scan path, lift-off, retract. Before
a pass whose probe must be remounted (turned on its holder for the other side) the manipulator
waits at ``home`` for ``MotionSpec.remount_time``; the first pass starts the plan and has no
pause before it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from pipescan.errors import InputError
from pipescan.planning.scan import ScanPath
from pipescan.validation import set_number

__all__ = ["PassSpec", "plan_passes"]


@dataclass(frozen=True)
class PassSpec:
    """One pass of a plan: a scan path on one side and the pause at home before it.

    Parameters
    ----------
    path : ScanPath
        The pass's scan path (its ``side`` is the side every sample of the pass serves).
    pause_before : float
        Time at rest at ``home`` before the pass's approach [s], >= 0; 0 is no pause.

    Raises
    ------
    ParameterError
        ``PassSpec.pause_before`` negative or not a finite number.
    """

    path: ScanPath
    pause_before: float = 0.0

    def __post_init__(self) -> None:
        set_number(self, "pause_before", ge=0.0, unit="s")


def plan_passes(
    paths: Sequence[ScanPath], remounts: Sequence[bool] | None, remount_time: float
) -> tuple[PassSpec, ...]:
    """The passes over ``paths``, in order, with a pause of ``remount_time`` before a remount.

    Parameters
    ----------
    paths : sequence of ScanPath
        One scan path per side, in the order scanned (:func:`pipescan.planning.scan.build_passes`).
    remounts : sequence of bool, or None
        Whether pass ``i`` needs the probe remounted before it, one flag per path; the first is
        False (the probe is mounted before the plan starts). ``None``: every pass after the first
        does (a side change turns the beam round).
    remount_time : float
        The pause before a remount [s] (``MotionSpec.remount_time``).

    Returns
    -------
    tuple of PassSpec

    Raises
    ------
    InputError
        No paths, a flag count that differs from the path count, or a remount before the first
        pass.
    """
    if not paths:
        raise InputError("passes: a plan needs at least one scan path")
    flags = [i > 0 for i in range(len(paths))] if remounts is None else [bool(r) for r in remounts]
    if len(flags) != len(paths):
        raise InputError(f"passes: {len(flags)} remount flags given for {len(paths)} passes")
    if flags[0]:
        raise InputError("passes: the first pass cannot need a remount (nothing comes before it)")
    return tuple(
        PassSpec(path, remount_time if flag else 0.0)
        for path, flag in zip(paths, flags, strict=True)
    )
