"""The automatic offset and sweep length; the pitch between adjacent sweeps."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pipescan.errors import InputError, ParameterError
from pipescan.planning.coverage import (
    AUTO,
    PartSpec,
    ProbeSpec,
    auto_offset,
    auto_sweep_length,
    pitch,
    track_positions,
    volume_coverage,
)


def test_auto_offset_clears_the_cap_by_a_millimetre():
    # cap toe 13 mm from the centreline, wedge front 10 mm ahead of the index point, 1 mm gap
    assert auto_offset(PartSpec(), ProbeSpec()) == pytest.approx(0.024, abs=1e-15)
    part, probe = PartSpec(cap_width=0.012, root_gap=0.0), ProbeSpec(index_to_front=0.004)
    assert auto_offset(part, probe, clearance=0.0) == pytest.approx(0.010, abs=1e-15)
    with pytest.raises(ParameterError, match=r"auto_offset\.clearance = -1: must be >= 0 m"):
        auto_offset(part, probe, clearance=-1)


def _coverage(part, probe, t, v0, length):
    return volume_coverage(part, t, probe.angle_range, [[v0, v0 + length]])[0]


@settings(max_examples=20)
@given(
    angles=st.sampled_from([(45.0,), (55.0,), (60.0,), (70.0,), (40.0, 70.0), (35.0, 75.0)]),
    t=st.floats(0.008, 0.03),
    target=st.floats(0.3, 1.0),
    v0=st.floats(0.0, 0.03),
)
def test_auto_sweep_length_is_the_shortest_that_reaches_the_target(angles, t, target, v0):
    part, probe = PartSpec(wall_thickness=t), ProbeSpec(angles_deg=angles)
    try:
        length = auto_sweep_length(part, probe, t, v0, target)
    except ParameterError as exc:
        assert (exc.owner, exc.parameter, exc.value) == ("ScanSpec", "sweep_length", AUTO)
        best = float(re.search(r"at most ([0-9.e-]+)", exc.rule)[1])
        # no sweep does better: a very long one reaches the same
        assert _coverage(part, probe, t, v0, 1.0) == pytest.approx(best, abs=1e-5)
        assert best < target - 1e-6
        return
    assert _coverage(part, probe, t, v0, length) >= target - 1e-6
    if length > 1e-4:
        assert _coverage(part, probe, t, v0, length - 1e-4) < target - 1e-6


def test_auto_sweep_length_of_the_default_probe_reaches_the_near_cap_corner():
    # full coverage of the default weld with 60 deg from the auto offset 24 mm needs the band's
    # far end at 19 mm + 2 t tan 60 deg (leg 2 reaching the near cap corner at the surface). A
    # far end d short of it leaves the triangle between the ROI edge s = 19 mm - 0.6 z and leg
    # 2's end s = 19 mm - d + z tan 60: area d^2 / (2 (tan 60 + 0.6)); the target 1 is met at
    # 1 - 1e-6, so d is where that triangle is 1e-6 of the ROI (t (g + (w - g) / 2 + 2 e)).
    part, probe = PartSpec(), ProbeSpec()
    tan_b = math.tan(math.radians(60))
    roi = 0.02 * (0.002 + 0.012 + 0.012)
    d = math.sqrt(2e-6 * roi * (tan_b + 0.6))
    length = auto_sweep_length(part, probe, 0.02, 0.024, 1.0)
    assert length == pytest.approx(0.019 + 0.04 * tan_b - d - 0.024, abs=2e-6)
    assert _coverage(part, probe, 0.02, 0.024, 0.019 + 0.04 * tan_b - 0.024) == pytest.approx(1.0)


def test_auto_sweep_length_names_the_largest_coverage_reachable():
    # 45 deg from 24 mm: leg 1 cannot reach the far root corner (s = -7 mm at z = t needs v <=
    # 13 mm), whatever the sweep
    with pytest.raises(ParameterError, match=r"^ScanSpec\.sweep_length = 'auto': no sweep from the "
                       r"offset 0\.024 m reaches a volume coverage of 1: at most 0\.7\d+ with legs "
                       r"1 and 2") as info:  # fmt: skip
        auto_sweep_length(PartSpec(), ProbeSpec(angles_deg=(45.0,)), 0.02, 0.024, 1.0)
    assert "ChecksSpec.min_volume_coverage" in info.value.rule


def test_auto_sweep_length_is_zero_when_one_position_covers():
    probe = ProbeSpec(angles_deg=(0.0, 80.0))
    part = PartSpec(haz_width=0.0, cap_width=0.01, root_gap=0.0, wall_thickness=0.01)
    assert _coverage(part, probe, 0.01, 0.006, 0.0) == pytest.approx(1.0)
    assert auto_sweep_length(part, probe, 0.01, 0.006, 1.0) == 0.0


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(thickness=0.0), r"auto_sweep_length\.thickness = 0\.0: must be > 0 m"),
        (dict(offset=-0.01), r"auto_sweep_length\.offset = -0\.01: must be >= 0 m"),
        (dict(target=1.5), r"auto_sweep_length\.target = 1\.5: must be >= 0 and <= 1"),
    ],
)
def test_auto_sweep_length_bad_input(kwargs, match):
    args = dict(thickness=0.02, offset=0.02, target=1.0) | kwargs
    with pytest.raises(ParameterError, match=match):
        auto_sweep_length(PartSpec(), ProbeSpec(), **args)


# --------------------------------------------------------------------------------------------
# pitch
# --------------------------------------------------------------------------------------------
def _cylinder_sweeps(radius, azimuths, z_levels):
    a, z = np.meshgrid(azimuths, z_levels, indexing="ij")
    return np.stack([radius * np.cos(a), radius * np.sin(a), z], axis=-1)


def test_pitch_is_the_chord_and_close_to_the_arc_for_practical_gaps():
    # axial sweeps round a 6-inch pipe (R = 84.15 mm), 11 mm of arc apart
    radius, gap = 0.16828 / 2, 0.011
    az = np.arange(5) * gap / radius
    pts = _cylinder_sweeps(radius, az, np.linspace(-0.05, 0.0, 7))
    p = pitch(pts)
    assert p.shape == (4, 7)
    np.testing.assert_allclose(p, 2 * radius * np.sin(gap / (2 * radius)), rtol=1e-13)
    rel = 1.0 - p / gap  # the arc on the surface is the geodesic between the sweeps
    assert np.all((rel > 6.5e-4) & (rel < 7.5e-4))


def test_closed_pitch_has_the_closing_gap_and_tracks_are_the_cumulative_pitch():
    radius = 0.3
    az = np.array([0.0, 1.0, 2.5, 4.0])  # the closing gap is 2 pi - 4
    pts = _cylinder_sweeps(radius, az, [0.0, 0.1])
    p = pitch(pts, closed=True)
    chords = 2 * radius * np.sin(np.diff([*az, 2 * np.pi]) / 2)
    np.testing.assert_allclose(p, np.repeat(chords[:, None], 2, axis=1), rtol=1e-13)
    x = track_positions(p, closed=True)
    assert x.shape == (4, 2) and np.all(x[0] == 0.0)
    np.testing.assert_allclose(x[:, 0], np.concatenate([[0.0], np.cumsum(chords[:3])]))
    np.testing.assert_array_equal(track_positions(pitch(pts)), x)


def test_pitch_batches_and_degenerate_shapes():
    rng = np.random.default_rng(3)
    pts = rng.normal(size=(2, 3, 4, 5, 3))
    batch = pitch(pts, closed=True)
    assert batch.shape == (2, 3, 4, 5)
    np.testing.assert_allclose(batch[1, 2], pitch(pts[1, 2], closed=True), rtol=0, atol=0)
    assert pitch(pts[0, 0, :1], closed=True).shape == (0, 5)  # one sweep: no gap
    assert track_positions(np.zeros((0, 5))).shape == (1, 5)
    with pytest.raises(InputError, match=r"shape \(\.\.\., m, nv, 3\)"):
        pitch(np.zeros((3, 4, 2)))
    with pytest.raises(InputError, match="finite"):
        pitch(np.full((2, 1, 3), np.nan))
