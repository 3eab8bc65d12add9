"""The ``"auto"`` offset and sweep length: where the probe starts, and how far it must sweep.

* :func:`auto_offset`: the index-point offset at which the wedge's front face clears the weld cap
  by :data:`CAP_CLEARANCE`.
* :func:`auto_sweep_length`: the shortest sweep, from that offset, whose beam coverage of the
  weld and its heat-affected zone (:func:`~pipescan.planning.coverage.volume.volume_coverage`)
  reaches a target. The coverage grows with the sweep length (a longer band covers a superset),
  so the shortest length is found by bisection on a bracket whose upper end is the longest useful
  sweep: once the far end of the band puts the reflected leg's upper end past the region of
  interest at every depth, a longer sweep covers nothing more.
"""

from __future__ import annotations

import math

from pipescan.errors import ParameterError
from pipescan.planning.coverage.part import AUTO, PartSpec, ProbeSpec
from pipescan.planning.coverage.volume import volume_coverage
from pipescan.validation import check_number

__all__ = ["CAP_CLEARANCE", "auto_offset", "longest_useful_sweep", "auto_sweep_length"]

#: How far the wedge's front face stays from the cap's toe at the automatic offset [m].
CAP_CLEARANCE = 0.001


def auto_offset(part: PartSpec, probe: ProbeSpec, *, clearance: float = CAP_CLEARANCE) -> float:
    """The index-point offset [m] at which the wedge's front face clears the weld cap.

    ``cap_width / 2 + index_to_front + clearance``: the cap's toe is ``cap_width / 2`` from the
    weld centreline, and the wedge's front face is ``index_to_front`` ahead of the index point.

    Parameters
    ----------
    part : PartSpec
    probe : ProbeSpec
    clearance : float [m]
        The gap left between the wedge's front and the cap's toe, >= 0 (default 1 mm).

    Returns
    -------
    float [m]

    Examples
    --------
    >>> round(auto_offset(PartSpec(), ProbeSpec()), 12)  # 13 mm + 10 mm + 1 mm
    0.024
    """
    clearance = check_number("auto_offset", "clearance", clearance, ge=0.0, unit="m")
    return part.cap_width / 2 + probe.index_to_front + clearance


def longest_useful_sweep(part: PartSpec, probe: ProbeSpec, thickness: float, offset: float
                         ) -> float:  # fmt: skip
    """The sweep length [m] beyond which the coverage no longer grows (0 if it never does).

    The covered intervals' upper ends are ``v1 - z tan b1`` (leg 1) and ``v1 - (2t - z) tan b1``
    (leg 2), smallest for leg 2 at ``z = 0``; once ``v1 - 2 t tan b1`` passes the region's widest
    half-width ``cap_width / 2 + haz_width``, every upper end lies beyond the region.
    """
    b1, _ = probe.angle_range
    reach = part.cap_width / 2 + part.haz_width + 2.0 * thickness * math.tan(b1)
    return max(0.0, reach - offset)


def auto_sweep_length(
    part: PartSpec,
    probe: ProbeSpec,
    thickness: float,
    offset: float,
    target: float,
    *,
    tol: float = 1e-6,
) -> float:
    """The shortest sweep length ``L`` [m] whose coverage, band ``[offset, offset + L]``,
    reaches ``target``.

    Parameters
    ----------
    part : PartSpec
    probe : ProbeSpec
        Its beam angles set the covered set.
    thickness : float [m]
        Wall thickness under the probe, > 0.
    offset : float [m]
        The index point's offset at the start of the sweep (``v0``), >= 0.
    target : float
        The coverage wanted, in ``[0, 1]``; met at ``target - 1e-6``.
    tol : float [m]
        Width of the final bisection bracket, > 0 (default 1 µm); the result is its upper end,
        so the coverage at the result meets the target and at ``result - tol`` may not.

    Returns
    -------
    float [m]
        ``L >= 0``; ``0`` when the band ``v0 = v1 = offset`` already reaches the target (a
        sectorial range may cover the region from one index position).

    Raises
    ------
    ParameterError
        Owner ``"ScanSpec"``, parameter ``"sweep_length"``, value ``"auto"``: no sweep reaches
        the target; the rule names the largest coverage reachable (both legs, the longest useful
        sweep) and the sweep length that gives it.
    """
    t = check_number("auto_sweep_length", "thickness", thickness, gt=0.0, unit="m")
    v0 = check_number("auto_sweep_length", "offset", offset, ge=0.0, unit="m")
    goal = check_number("auto_sweep_length", "target", target, ge=0.0, le=1.0) - 1e-6
    tol = check_number("auto_sweep_length", "tol", tol, gt=0.0, unit="m")
    angles = probe.angle_range

    def coverage(length: float) -> float:
        return float(volume_coverage(part, t, angles, [[v0, v0 + length]])[0])

    if coverage(0.0) >= goal:
        return 0.0
    hi = longest_useful_sweep(part, probe, t, v0) + tol
    best = coverage(hi)
    if best < goal:
        rule = (
            f"no sweep from the offset {v0:.6g} m reaches a volume coverage of {target:.6g}: at "
            f"most {best:.6g} with legs 1 and 2 (a sweep of {hi:.6g} m or more); lower "
            "ChecksSpec.min_volume_coverage, or use a probe angle or range that reaches the "
            "rest of the weld"
        )
        raise ParameterError("ScanSpec", "sweep_length", AUTO, rule)
    lo = 0.0
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        if coverage(mid) >= goal:
            hi = mid
        else:
            lo = mid
    return hi
