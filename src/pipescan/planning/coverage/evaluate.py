"""The coverage a scan path gives, measured on the path's own geometry.

Per side (``docs/coverage.md``):

- **pitch**: adjacent sweeps compared at equal sweep distance ``v`` (``nv`` levels over the band
  the sweeps share), as surface chords; on a full turn of a closed weld that stops short of its
  start the last sweep is also compared with the first (a scan that goes on past its start
  crosses it between adjacent sweeps: the last foot of the turn and the first foot again);
- **band** of each station: the smallest and largest ``v_perp`` (surface distance from the weld
  centreline) of its sweep, from :meth:`~pipescan.geometry.welds.Weld.weld_coordinates`;
- **volume**: the 2-D beam coverage of the weld + HAZ cross-section with that band
  (:func:`~pipescan.planning.coverage.volume.volume_coverage`);
- **skew**: the beam heading of the mounted probe against the direction across the weld, with
  ``theta1`` and ``phi`` from the orientation rule the trajectory follows.

A simple (one-line) scan has a station every ``scan_step`` along the weld, with the band
``v0 = v1`` = its ``v_perp``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from pipescan.geometry.welds import Side, SweepGeometry, Weld
from pipescan.kinematics.manipulator import Manipulator
from pipescan.planning.coverage.part import AUTO, PartSpec, ProbeSpec
from pipescan.planning.coverage.pitch import pitch as pitch_between
from pipescan.planning.coverage.pitch import track_positions
from pipescan.planning.coverage.result import CombinedCoverage, Coverage, SideCoverage
from pipescan.planning.coverage.skew import best_mount, skew_error_deg
from pipescan.planning.coverage.volume import volume_coverage
from pipescan.planning.orientation import orientation_from_normal
from pipescan.planning.scan import ScanPath
from pipescan.planning.scan_spec import Pattern

__all__ = ["thickness_of", "sweep_points", "sweep_grid", "compares_last_with_first",
           "side_coverage", "combined_coverage", "measure", "DEFAULT_SCAN_STEP"]  # fmt: skip

FloatArray = NDArray[np.float64]

#: Station step of a simple scan when no acquisition step is set [m].
DEFAULT_SCAN_STEP = 0.010

#: Levels of ``v`` at which adjacent sweeps are compared.
V_LEVELS = 33


def thickness_of(part: PartSpec, side: Side) -> float:
    """The wall under the probe on ``side``: the branch pipe's on the tee's branch side [m]."""
    return part.branch_wall_thickness if side is Side.BRANCH else part.wall_thickness


def sweep_points(
    weld: Weld, side: Side, feet: FloatArray, v_levels: FloatArray, geometry: SweepGeometry
) -> FloatArray:
    """The sweeps' points at the sweep distances ``v_levels``, shape ``(m, nv, 3)`` [m]."""
    v0, v1 = float(v_levels[0]), float(v_levels[-1])
    rows = []
    for foot in feet:
        curve = weld.sweep(side, float(foot), v0, v1, geometry=geometry).curve
        a = curve.interval[0]
        params = a + curve.parameter_increment(a, v_levels - v0)
        rows.append(curve.point(params))
    return np.asarray(rows, dtype=float).reshape(len(feet), v_levels.size, 3)


def _heading(
    manipulator: Manipulator, weld: Weld, side: Side, points: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """``theta1, phi, normals, toward`` at surface points (the orientation rule's pose)."""
    normals = weld.surface(side).inward_normal(points)
    theta1 = manipulator.arm_azimuth(points)
    phi = orientation_from_normal(manipulator, points, normals)
    _, _, toward = weld.weld_coordinates(side, points)
    return theta1, phi, normals, toward


def _mount(probe: ProbeSpec, pose: tuple[FloatArray, ...]) -> float:
    if probe.skew_deg == AUTO:
        return float(best_mount(*pose)[0])
    return float(probe.skew_deg)


def compares_last_with_first(path: ScanPath) -> bool:
    """Whether the pitch of a meander also compares its last sweep with its first.

    All round a closed weld that stops short of its start (no overlap past it), the last sweep
    meets the first across the closing gap. A scan that goes on past its start already has the
    pair across it among its adjacent pairs (the last foot of the turn and the first foot again,
    one period on); its last sweeps lie beyond the first, so they are not compared with it.
    """
    feet = np.asarray(path.feet, dtype=float)
    full_turn = path.spacing is not None and path.spacing.full_turn
    past_start = feet.size > 1 and feet[-1] - feet[0] >= 2.0 * np.pi - 1e-9
    return bool(full_turn and feet.size > 2 and not past_start)


def sweep_grid(path: ScanPath) -> tuple[FloatArray, FloatArray, FloatArray, bool]:
    """A meander's sweeps sampled at the ``v`` levels they share, and the pitch between them.

    Returns
    -------
    v_levels : ndarray, shape (nv,) [m]
        ``V_LEVELS`` levels from the offset to the sweeps' far end.
    points : ndarray, shape (m, nv, 3) [m]
        Each sweep's points at those levels.
    pitch : ndarray, shape (m - 1 + closed, nv) [m]
        Adjacent sweeps' distances at equal ``v`` (empty rows for a single sweep).
    closed : bool
        Whether the last row compares the last sweep with the first
        (:func:`compares_last_with_first`).
    """
    spec, feet = path.spec, np.asarray(path.feet, dtype=float)
    c, length = float(spec.offset), float(spec.sweep_length)
    v_levels = np.linspace(c, c + length, V_LEVELS)
    pts = sweep_points(path.weld, path.side, feet, v_levels, spec.sweep_geometry)
    closed = compares_last_with_first(path)
    p = pitch_between(pts, closed) if feet.size > 1 else np.zeros((0, v_levels.size))
    return v_levels, pts, p, closed


def side_coverage(
    manipulator: Manipulator,
    path: ScanPath,
    part: PartSpec,
    probe: ProbeSpec,
    *,
    scan_step: float = DEFAULT_SCAN_STEP,
) -> SideCoverage:
    """The coverage of one side's scan path.

    Parameters
    ----------
    manipulator : Manipulator
        For the orientation rule (``theta1``, ``phi``) behind the skew.
    path : ScanPath
        One side's path (:func:`pipescan.planning.scan.build_scan`); its spec holds numbers.
    part, probe : PartSpec, ProbeSpec
    scan_step : float [m]
        Station step of a simple scan along the weld.

    Returns
    -------
    SideCoverage
    """
    weld, side, spec = path.weld, path.side, path.spec
    t = thickness_of(part, side)
    angles = probe.angle_range
    if spec.pattern is Pattern.SIMPLE:
        return _simple_coverage(manipulator, path, part, probe, scan_step)
    feet = np.asarray(path.feet, dtype=float)
    v_levels, pts, p, closed = sweep_grid(path)
    _, v_perp, _ = weld.weld_coordinates(side, pts)
    band = np.stack([v_perp.min(axis=1), v_perp.max(axis=1)], axis=-1)
    pose = _heading(manipulator, weld, side, pts)
    mount = _mount(probe, pose)
    skew = skew_error_deg(*pose, mount).max(axis=1)
    u = np.asarray(weld.weld_arc_length(float(feet[0]), feet), dtype=float)
    return SideCoverage(
        side=side.value, mount_deg=mount, footprint=probe.footprint, u=u, band=band,
        volume=volume_coverage(part, t, angles, band), v_levels=v_levels,
        track_x=track_positions(p, closed) if p.size else np.zeros((feet.size, v_levels.size)),
        pitch=p, skew_deg=skew,
    )  # fmt: skip


def _simple_coverage(
    manipulator: Manipulator, path: ScanPath, part: PartSpec, probe: ProbeSpec, step: float
) -> SideCoverage:
    weld, side = path.weld, path.side
    seg = path.segments[0]
    w0, w1 = seg.curve.interval
    total = float(weld.weld_arc_length(w0, np.array(w1)))
    u = np.arange(0.0, total + 1e-12, step)
    centre = weld.centreline
    w = w0 + centre.parameter_increment(w0, u)
    pts = seg.curve.point(w)
    _, v_perp, _ = weld.weld_coordinates(side, pts)
    band = np.stack([v_perp, v_perp], axis=-1)
    pose = _heading(manipulator, weld, side, pts)
    mount = _mount(probe, pose)
    t = thickness_of(part, side)
    return SideCoverage(
        side=side.value, mount_deg=mount, footprint=probe.footprint, u=u, band=band,
        volume=volume_coverage(part, t, probe.angle_range, band), v_levels=np.zeros(0),
        track_x=np.zeros((u.size, 0)), pitch=np.zeros((0, 0)),
        skew_deg=skew_error_deg(*pose, mount),
    )  # fmt: skip


def combined_coverage(
    sides: tuple[SideCoverage, ...], part: PartSpec, probe: ProbeSpec, thickness: float
) -> CombinedCoverage:
    """Both sides' covered sets joined, each station of the first side paired with the second
    side's station nearest in ``u`` (the first side's own coverage for a one-sided plan).

    The cross-section is the first side's wall ``thickness`` (on the tee, whose two sides have
    different walls, a first approximation).
    """
    first = sides[0]
    if len(sides) == 1:
        return CombinedCoverage(first.u, first.volume)
    other = sides[1]
    pair = np.abs(first.u[:, None] - other.u[None, :]).argmin(axis=1)
    angles = probe.angle_range
    volume = volume_coverage(part, thickness, angles, first.band, other=other.band[pair])
    return CombinedCoverage(first.u, volume)


def measure(
    manipulator: Manipulator,
    paths: tuple[ScanPath, ...],
    part: PartSpec,
    probe: ProbeSpec,
    *,
    scan_step: float = DEFAULT_SCAN_STEP,
) -> Coverage:
    """The coverage of a plan's passes, per side and combined."""
    sides = tuple(
        side_coverage(manipulator, p, part, probe, scan_step=scan_step)
        for p in paths
    )
    t = thickness_of(part, paths[0].side)
    return Coverage(sides, combined_coverage(sides, part, probe, t))
