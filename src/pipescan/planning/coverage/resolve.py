"""The scan parameters a plan may leave to pipescan (``"auto"``), chosen from the coverage model.

- ``offset``: on a meander, where the wedge front clears the weld cap
  (:func:`~pipescan.planning.coverage.auto.auto_offset`); on a simple (one-line) scan, of the
  offsets from there out to one skip distance, the one whose sector covers the most of the weld
  volume (the nearest such).
- ``sweep_length``: the shortest sweep whose beam reaches ``ChecksSpec.min_volume_coverage`` on
  every side scanned (:func:`~pipescan.planning.coverage.auto.auto_sweep_length`).
- ``spacing``: the largest foot spacing whose **max pitch anywhere across the band** is at most
  ``footprint (1 - ScanSpec.overlap)``, found by rescaling a trial spacing by the ratio of the
  pitch allowed to the pitch measured (the pitch grows in proportion to the spacing, so a few
  rounds settle it).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from pipescan.geometry.welds import Side, Weld
from pipescan.planning.checks_spec import ChecksSpec
from pipescan.planning.coverage.auto import auto_offset, auto_sweep_length
from pipescan.planning.coverage.evaluate import sweep_grid, thickness_of
from pipescan.planning.coverage.part import AUTO, PartSpec, ProbeSpec
from pipescan.planning.coverage.volume import volume_coverage
from pipescan.planning.scan import ScanPath, build_passes
from pipescan.planning.scan_spec import Pattern, ScanSpec

__all__ = ["resolve_scan", "max_pitch"]

#: Offsets tried for a simple scan's sector, per metre of skip distance.
_OFFSET_STEPS = 2000

#: Rounds of the spacing rescale (each builds the feet and sweeps once).
_SPACING_ROUNDS = 8


def _sides(weld: Weld, spec: ScanSpec) -> tuple[Side, ...]:
    if spec.sides:
        return tuple(spec.sides)
    return (spec.side if spec.side is not None else weld.sides[0],)


def _simple_offset(part: PartSpec, probe: ProbeSpec, thickness: float) -> float:
    """The offset from the wedge's clearance out to one skip whose sector covers the most."""
    c_min = auto_offset(part, probe)
    skip = 2.0 * thickness * math.tan(probe.angle_range[1])
    c = c_min + np.linspace(0.0, skip, max(2, int(skip * _OFFSET_STEPS) + 1))
    cov = volume_coverage(part, thickness, probe.angle_range, np.stack([c, c], axis=-1))
    return float(c[int(np.argmax(cov >= cov.max() - 1e-9))])


def max_pitch(path: ScanPath) -> float:
    """The largest pitch of a meander's sweeps over the band they share [m] (0 for one sweep)."""
    pitch = sweep_grid(path)[2]
    return float(pitch.max()) if pitch.size else 0.0


def _spacing(weld: Weld, spec: ScanSpec, target: float) -> float:
    d = target
    for _ in range(_SPACING_ROUNDS):
        trial = dataclasses.replace(spec, spacing=d)
        worst = max(max_pitch(p) for p in build_passes(weld, trial, segments=False))
        if worst <= 0.0:
            return d  # one sweep: nothing to compare
        if target * (1.0 - 2e-3) <= worst <= target:
            return d
        d *= (target / worst) * (1.0 - 1e-4)
    return d


def resolve_scan(
    weld: Weld, spec: ScanSpec, part: PartSpec, probe: ProbeSpec, checks: ChecksSpec
) -> ScanSpec:
    """``spec`` with every ``"auto"`` value replaced by the value the coverage model asks for.

    Parameters
    ----------
    weld : Weld
    spec : ScanSpec
        May hold ``AUTO`` in ``offset``, ``sweep_length`` and ``spacing``.
    part, probe : PartSpec, ProbeSpec
    checks : ChecksSpec
        ``min_volume_coverage`` is what the auto sweep length aims at.

    Returns
    -------
    ScanSpec
        With numbers only.

    Raises
    ------
    ParameterError
        A coverage target the sweep cannot reach (``ScanSpec.sweep_length``), or a scan the weld
        refuses (as :func:`~pipescan.planning.scan.build_scan`).
    """
    sides = _sides(weld, spec)
    walls = [thickness_of(part, s) for s in sides]
    simple = spec.pattern is Pattern.SIMPLE
    out = spec
    if out.offset == AUTO:
        c = (min(_simple_offset(part, probe, t) for t in walls) if simple
             else auto_offset(part, probe))  # fmt: skip
        out = dataclasses.replace(out, offset=c)
    if out.sweep_length == AUTO:
        length = 0.10 if simple else max(
            auto_sweep_length(part, probe, t, float(out.offset), checks.min_volume_coverage)
            for t in walls
        )  # fmt: skip
        out = dataclasses.replace(out, sweep_length=length)
    if out.spacing == AUTO:
        target = probe.footprint * (1.0 - out.overlap)
        d = target if simple else _spacing(weld, dataclasses.replace(out, spacing=target), target)
        out = dataclasses.replace(out, spacing=d)
    return out
