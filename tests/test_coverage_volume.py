"""Beam coverage of the weld + HAZ: the exact areas against a rasterised area, the union of
intervals against an exact brute force.

The raster decides for each cell centre ``(s, z)`` whether some ray reaches it, solving for the
index point instead of the point: leg 1 reaches it from ``v = s + z tan b`` and leg 2 from
``v = s + (2t - z) tan b``, each increasing in ``b``, so it is reached iff one of those ranges
over ``[b1, b2]`` meets the band ``[v0, v1]``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pipescan.planning.coverage import PartSpec, ProbeSpec, union_length, volume_coverage

NS, NZ = 700, 240


def _reached(s, z, t, angles, band):
    """Cells (s, z) a ray from the band reaches (either leg)."""
    (b1, b2), (v0, v1) = angles, band
    out = np.zeros(np.broadcast(s, z).shape, dtype=bool)
    for depth in (z, 2.0 * t - z):  # the beam's travel below the surface, legs 1 and 2
        lo, hi = s + depth * math.tan(b1), s + depth * math.tan(b2)
        out |= (hi >= v0) & (lo <= v1)
    return out


def raster_coverage(part, t, angles, band, other=None):
    """Fraction of ROI cells reached: a fine grid over the ROI's bounding box."""
    g, w, e = part.root_gap, part.cap_width, part.haz_width
    big = w / 2 + e
    s = -big + (np.arange(NS) + 0.5) * (2 * big / NS)
    z = (np.arange(NZ) + 0.5) * (t / NZ)
    S, Z = np.meshgrid(s, z)
    half = g / 2 + (w - g) / 2 * (1 - Z / t) + e
    roi = np.abs(S) <= half
    hit = _reached(S, Z, t, angles, band)
    if other is not None:
        hit |= _reached(-S, Z, t, angles, other)  # the other side, mirrored
    return np.count_nonzero(roi & hit) / np.count_nonzero(roi)


parts = st.builds(
    lambda t, w, gf, e: PartSpec(wall_thickness=t, cap_width=w, root_gap=gf * w, haz_width=e),
    st.floats(0.006, 0.04), st.floats(0.006, 0.04), st.floats(0.0, 0.6), st.floats(0.0, 0.01),
)  # fmt: skip
angle_sets = st.one_of(
    st.floats(0.0, 75.0).map(lambda b: (b,)),
    st.tuples(st.floats(0.0, 60.0), st.floats(2.0, 29.0)).map(lambda p: (p[0], p[0] + p[1])),
)
bands = st.tuples(st.floats(0.0, 0.05), st.one_of(st.just(0.0), st.floats(0.0, 0.1))).map(
    lambda p: (p[0], p[0] + p[1])
)


@settings(max_examples=25)
@given(part=parts, angles=angle_sets, band=bands)
def test_one_side_equals_the_rasterised_area(part, angles, band):
    probe = ProbeSpec(angles_deg=angles)
    t = part.wall_thickness
    exact = volume_coverage(part, t, probe.angle_range, [band])[0]
    assert 0.0 <= exact <= 1.0
    assert exact == pytest.approx(raster_coverage(part, t, probe.angle_range, band), abs=0.012)


@settings(max_examples=15)
@given(part=parts, angles=angle_sets, band=bands, other=bands)
def test_two_sides_equal_the_rasterised_union(part, angles, band, other):
    probe = ProbeSpec(angles_deg=angles)
    t = part.wall_thickness
    exact = volume_coverage(part, t, probe.angle_range, [band], other=[other])[0]
    ref = raster_coverage(part, t, probe.angle_range, band, other)
    assert exact == pytest.approx(ref, abs=0.012)
    # joining the other side never loses area
    assert exact >= volume_coverage(part, t, probe.angle_range, [band])[0] - 1e-12


def test_the_default_probe_covers_the_default_weld_from_a_long_enough_band():
    # 60 deg on 20 mm: the near-side cap corner (s = 19 mm, z = 0) is reached only by leg 2,
    # from v = 19 mm + 2 t tan 60 = 88.3 mm; the far-side root corner (s = -7 mm, z = t) by leg 1
    # from v = -7 mm + t tan 60 = 27.6 mm
    part, probe = PartSpec(), ProbeSpec()
    far = 0.019 + 0.040 * math.tan(math.radians(60))
    full, short = volume_coverage(
        part, 0.02, probe.angle_range, [[0.024, far], [0.024, far - 0.005]]
    )
    assert full == pytest.approx(1.0, abs=1e-12) and short < 1.0
    assert volume_coverage(part, 0.02, probe.angle_range, [[0.03, 0.2]])[0] < 1.0  # misses root


def test_a_single_angle_simple_scan_covers_no_area():
    part = PartSpec()
    b = math.radians(60.0)
    assert volume_coverage(part, 0.02, (b, b), [[0.03, 0.03]])[0] == pytest.approx(0.0, abs=1e-12)


def test_stations_are_independent_batch_rows():
    part, probe = PartSpec(), ProbeSpec(angles_deg=(40.0, 70.0))
    bands = np.array([[0.0, 0.0], [0.02, 0.05], [0.03, 0.03], [0.0, 0.1]])
    batch = volume_coverage(part, 0.02, probe.angle_range, bands)
    single = [volume_coverage(part, 0.02, probe.angle_range, [b])[0] for b in bands]
    np.testing.assert_allclose(batch, single, rtol=0, atol=1e-15)


def _brute_union(intervals, lo, hi):
    """Exact: sum the elementary pieces between all ends whose midpoint lies in an interval."""
    cuts = sorted({lo, hi, *(x for a, b in intervals for x in (a, b) if lo < x < hi)})
    total = 0.0
    for a, b in zip(cuts[:-1], cuts[1:], strict=True):
        mid = 0.5 * (a + b)
        if any(p <= mid <= q for p, q in intervals):
            total += b - a
    return total


@settings(max_examples=60)
@given(
    intervals=st.lists(st.tuples(st.floats(-1, 1), st.floats(-1, 1)), min_size=1, max_size=6),
    lo=st.floats(-1.2, 0.5),
    width=st.floats(0.0, 1.5),
)
def test_union_length_equals_a_brute_force(intervals, lo, width):
    hi = lo + width
    got = float(union_length(np.array(intervals), lo, hi))
    assert got == pytest.approx(_brute_union(intervals, lo, hi), abs=1e-12)


def test_union_length_batches():
    iv = np.array([[[0.0, 1.0], [0.5, 2.0]], [[3.0, 2.0], [0.0, 0.25]]])  # an empty interval
    np.testing.assert_allclose(union_length(iv, [0.0, 0.1], [1.5, 1.0]), [1.5, 0.15])
