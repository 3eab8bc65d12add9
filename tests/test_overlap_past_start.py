"""Full turns go on past their start: the meander's end overlaps its start, and the coverage's
pair across the start is the last sweep of the turn and the first one again.

References are closed forms on the girth weld (a circle of radius R: arc = R * angle; the
normal sweeps are straight lines along the pipe, so the pitch of two sweeps is the chord
``2 R sin(gap / 2R)`` at every ``v``).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pipescan.errors import ConfigError, ParameterError
from pipescan.geometry.welds import CircumferentialWeld, Side
from pipescan.io.config import config_from_dict
from pipescan.kinematics import Manipulator
from pipescan.planning.coverage.evaluate import side_coverage
from pipescan.planning.coverage.part import PartSpec, ProbeSpec
from pipescan.planning.scan import build_scan
from pipescan.planning.scan_spec import Pattern, ScanSpec

R = 0.30


def _spec(**kw):
    return ScanSpec(**{"side": Side.ABOVE, "offset": 0.01, "sweep_length": 0.05, **kw})


@settings(max_examples=15, deadline=None)
@given(d=st.floats(0.02, 0.2), overlap=st.floats(0.001, 0.3), start=st.floats(-3.0, 3.0))
def test_the_meander_ends_the_stated_arc_past_its_first_foot(d, overlap, start):
    path = build_scan(CircumferentialWeld(radius=R), _spec(spacing=d, overlap_past_start=overlap,
                                                           start_angle=start))  # fmt: skip
    feet = np.asarray(path.feet)
    n = path.spacing.count
    assert feet[-1] - start == pytest.approx(2 * np.pi + overlap / R, abs=1e-12)
    again = feet[n:-1] - 2 * np.pi  # the first feet again, up to the end
    np.testing.assert_allclose(again, feet[: again.size], atol=1e-12)
    assert R * (feet[-2] - start - 2 * np.pi) < overlap  # the end is the first past it
    # The scan path's last point is the last sweep's, at the end's azimuth.
    end = path.end_point
    assert math.atan2(end[1], end[0]) == pytest.approx(
        math.remainder(start + overlap / R, 2 * np.pi), abs=1e-9
    )


def _pitches(overlap, spacing=0.0117):
    weld = CircumferentialWeld(radius=R)
    path = build_scan(weld, _spec(spacing=spacing, overlap_past_start=overlap))
    cov = side_coverage(Manipulator(), path, PartSpec(), ProbeSpec())
    return path, cov


@pytest.mark.parametrize("overlap", [0.0, 0.025])
def test_the_pitch_across_the_start_is_the_closing_gap(overlap):
    path, cov = _pitches(overlap)
    feet = np.asarray(path.feet)
    gaps = np.diff(feet)
    if overlap == 0.0:  # stops short: the last sweep is compared with the first
        gaps = np.append(gaps, feet[0] + 2 * np.pi - feet[-1])
    chords = 2 * R * np.sin(gaps / 2)
    assert cov.pitch.shape == (chords.size, cov.v_levels.size)
    np.testing.assert_allclose(cov.pitch, chords[:, None] * np.ones_like(cov.pitch), atol=1e-9)
    # The closing gap (last foot of the turn to the first, one turn on) is one of the pairs.
    closing = path.spacing.closing_gap
    assert 0 < closing < 0.0117
    n = path.spacing.count
    assert cov.pitch[n - 1].max() == pytest.approx(2 * R * math.sin(closing / (2 * R)), abs=1e-9)
    assert cov.u.size == feet.size


def test_the_simple_line_runs_on_past_its_start():
    weld = CircumferentialWeld(radius=R)
    spec = _spec(pattern=Pattern.SIMPLE, overlap_past_start=0.04, start_angle=0.5)
    path = build_scan(weld, spec)
    assert path.length == pytest.approx(2 * np.pi * R + 0.04, rel=1e-9)
    a, b = path.segments[0].curve.interval
    assert b - a == pytest.approx(2 * np.pi + 0.04 / R, abs=1e-12)
    partial = build_scan(weld, _spec(pattern=Pattern.SIMPLE, span=1.0, overlap_past_start=0.04))
    assert partial.length == pytest.approx(R * 1.0, rel=1e-9)  # a partial span: no overlap


def test_an_overlap_as_long_as_the_turn_is_refused():
    with pytest.raises(ParameterError, match=r"ScanSpec.overlap_past_start = 2.*shorter than one"):
        build_scan(CircumferentialWeld(radius=R), _spec(spacing=0.05, overlap_past_start=2.0))
    with pytest.raises(ConfigError, match=r"^scan.overlap_past_start = -0.01: must be >= 0"):
        config_from_dict({"weld": {"type": "circumferential"},
                          "scan": {"overlap_past_start": -0.01}})  # fmt: skip
