"""The coverage map and the weld cross-section: real PNG files, red exactly where nothing is
examined, and the drawn covered area equal to an independently rasterised one."""

from __future__ import annotations

import subprocess
import sys
import time

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from PIL import Image

from pipescan.errors import InputError
from pipescan.planning.coverage.part import PartSpec, ProbeSpec
from pipescan.planning.coverage.result import SideCoverage
from pipescan.planning.coverage.volume import volume_coverage
from pipescan.plotting.coverage_map import (
    coverage_map_figure,
    gap_polygons,
    track_polygons,
    write_coverage_map,
)
from pipescan.plotting.cross_section import (
    cross_section_figure,
    section_pieces,
    trapezoid_area,
    write_cross_section,
)

FOOTPRINT = 0.0127
BAND = (0.0235, 0.1235)


def _side(m=40, nv=16, pitch_max=0.014, *, closing=False, pitch_min=0.010):
    """A meander side: the pitch grows with v from ``pitch_min`` to about ``pitch_max``
    (a little less on some pairs), volume 1 except 0.93 at station 17."""
    v = np.linspace(*BAND, nv)
    frac = (v - v[0]) / (v[-1] - v[0])
    k = np.arange(m if closing else m - 1)[:, None]
    pitch = pitch_min + (pitch_max - pitch_min) * frac[None, :] * (0.85 + 0.15 * np.cos(k / 3.0))
    track = np.concatenate([np.zeros((1, nv)), np.cumsum(pitch[: m - 1], axis=0)])
    volume = np.ones(m)
    volume[17 % m] = 0.93
    return SideCoverage(
        side="run", mount_deg=0.0, footprint=FOOTPRINT, u=track[:, 0].copy(),
        band=np.tile(BAND, (m, 1)), volume=volume, v_levels=v, track_x=track, pitch=pitch,
        skew_deg=np.zeros(m),
    )  # fmt: skip


def _line_side(m=30):
    """A simple plan: a station every 10 mm at the offset 30 mm, no pitch."""
    return SideCoverage(
        side="above", mount_deg=180.0, footprint=FOOTPRINT, u=np.arange(m) * 0.01,
        band=np.full((m, 2), 0.03), volume=np.full(m, 0.8), v_levels=np.zeros(0),
        track_x=np.zeros((m, 0)), pitch=np.zeros((0, 0)), skew_deg=np.zeros(m),
    )  # fmt: skip


def _pixels(fig):
    fig.canvas.draw()
    return np.asarray(fig.canvas.buffer_rgba())[..., :3].astype(int)


def _red(rgb):
    """Pixels at least half covered by pure red (the colour of what is not examined, and of
    nothing else), over white or over the light track colour: counting them estimates a red
    area without bias at the antialiased edges."""
    return (rgb[..., 0] >= 200) & (rgb[..., 1] <= 106) & (rgb[..., 2] <= 115)


def _check_png(path, size):
    with Image.open(path) as im:
        assert im.format == "PNG" and im.size == size
        grey = np.asarray(im.convert("L"), dtype=float)
    assert grey.std() > 10.0 and (grey < 128).mean() > 0.002  # not blank, some ink


# ------------------------------------------------------------------------------------------
# the coverage map
# ------------------------------------------------------------------------------------------


def test_coverage_map_files(tmp_path):
    part = PartSpec()
    for name, side in (("map.png", _side()), ("line.png", _line_side())):
        path = write_coverage_map(side, tmp_path / name, part=part)
        _check_png(path, (1540, 660))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["line.png", "map.png"]


def test_track_polygons_are_a_footprint_wide():
    side = _side(m=5, nv=4)
    poly = track_polygons(side.track_x, side.v_levels, FOOTPRINT)
    assert poly.shape == (5, 8, 2)
    left, right = poly[:, :4], poly[:, 4:][:, ::-1]
    np.testing.assert_allclose(right[..., 0] - left[..., 0], FOOTPRINT, rtol=0, atol=1e-15)
    np.testing.assert_allclose(0.5 * (right[..., 0] + left[..., 0]), side.track_x, atol=1e-15)
    np.testing.assert_array_equal(left[..., 1], np.broadcast_to(side.v_levels, (5, 4)))


def test_gap_polygons_span_what_no_track_covers():
    side = _side(m=6, nv=5, pitch_max=0.016, closing=True)
    pairs, poly = gap_polygons(side.track_x, side.pitch, side.v_levels, FOOTPRINT)
    expected = [k for k in range(6) if np.max(side.pitch[k]) > FOOTPRINT]
    assert pairs.tolist() == expected and 5 in expected  # the closing pair too
    width = poly[:, 5:][:, ::-1, 0] - poly[:, :5, 0]
    np.testing.assert_allclose(width, np.maximum(side.pitch[pairs] - FOOTPRINT, 0.0), atol=1e-15)
    # the strip starts at a track's right edge: no track overlaps it (sampled at each level)
    tracks = track_polygons(side.track_x, side.v_levels, FOOTPRINT)
    lo, hi = tracks[:, :5, 0], tracks[:, 5:][:, ::-1, 0]
    for g, k in enumerate(pairs.tolist()):
        for j in range(5):
            if width[g, j] > 1e-12:
                mid = poly[g, j, 0] + 0.5 * width[g, j]
                inside = (lo[:, j] <= mid) & (mid <= hi[:, j])
                assert not inside.any(), (k, j)


def _gap_area_px(fig, side):
    """Red pixels within the map's v range of the tracks and in the whole figure, and the gap
    area an independent fine integration of ``max(pitch - footprint, 0)`` over v gives, in
    pixels."""
    ax = fig.axes[0]
    rgb = _pixels(fig)
    height = rgb.shape[0]
    (x0, y0), (x1, y1) = ax.transData.transform([(0, side.v_levels[0] * 1e3),
                                                 (1, side.v_levels[-1] * 1e3)])  # fmt: skip
    rows = slice(int(np.ceil(height - y1)), int(np.floor(height - y0)))
    box = ax.get_window_extent()
    cols = slice(int(np.ceil(box.x0)), int(np.floor(box.x1)))  # not the legend's swatch
    red = int(_red(rgb[rows, cols]).sum())
    whole = int(_red(rgb).sum())  # the gap marks above the map count too
    v = np.linspace(side.v_levels[0], side.v_levels[-1], 20001)
    fine = np.array([np.interp(v, side.v_levels, p) for p in side.pitch])
    area_mm2 = np.trapezoid(np.maximum(fine - FOOTPRINT, 0.0), v, axis=-1).sum() * 1e6
    px_per_mm2 = (x1 - x0) * (y1 - y0) / (side.v_levels[-1] - side.v_levels[0]) / 1e3
    return red, whole, area_mm2 * px_per_mm2


@pytest.mark.parametrize("pitch_max", [0.0125, 0.01275, 0.014, 0.018])
def test_map_is_red_exactly_where_the_pitch_exceeds_the_footprint(pitch_max):
    side = _side(pitch_max=pitch_max)
    fig = coverage_map_figure(side, part=PartSpec())
    red, whole, expected = _gap_area_px(fig, side)
    if np.max(side.pitch) > FOOTPRINT:
        assert whole > 0
        # red where the gaps are, as large as they are: for strips wide enough that their
        # tips under a pixel wide (not counted) are a small part of them (measured: 0.96 of
        # the area for strips up to 5.3 mm wide, 0.94 at 3.3 mm, 0.80 at 1.3 mm, at 2.3
        # pixels a mm along the weld)
        if expected > 5000:
            assert red == pytest.approx(expected, rel=0.08)
        else:
            assert red <= 1.05 * expected
    else:
        assert whole == 0


def test_a_closing_gap_is_drawn_after_the_last_sweep():
    side = _side(m=12, pitch_max=0.0126, closing=True)
    pitch = side.pitch.copy()
    pitch[-1] = 0.02  # only the closing pair leaves a strip
    side = SideCoverage(**{**vars(side), "pitch": pitch})
    fig = coverage_map_figure(side)
    assert _red(_pixels(fig)).sum() > 0
    texts = [t.get_text() for t in fig.axes[0].texts]
    assert "sweeps 11-0" in fig.axes[0].get_title()
    assert " 0" in texts and " 10" in texts


def test_a_long_map_is_numbered_readably_and_drawn_fast():
    side = _side(m=200, nv=64, pitch_max=0.0125, closing=True)
    t0 = time.process_time()
    fig = coverage_map_figure(side, part=PartSpec())
    fig.canvas.draw()
    cpu = time.process_time() - t0
    numbers = [int(t.get_text()) for t in fig.axes[0].texts if t.get_text().strip().isdigit()]
    assert 10 <= len(numbers) <= 45
    assert numbers[0] == 0 and len(set(np.diff(numbers))) == 1  # every n-th sweep
    assert cpu < 1.5  # measured about 0.15 s; generous for a busy machine


def test_title_names_side_mount_pitch_overlap_and_worst_volume():
    title = coverage_map_figure(_side(pitch_max=0.014)).axes[0].get_title()
    assert "run side" in title and "mount 0 deg" in title
    assert "max pitch 14.00 mm" in title
    assert f"min overlap {(1 - 0.014 / FOOTPRINT) * 100:.1f} %" in title
    assert "93.0 % (sweep 17" in title
    line = coverage_map_figure(_line_side()).axes[0].get_title()
    assert "no pitch" in line and "30 stations" in line


def test_a_line_scan_draws_its_line_at_the_offset():
    fig = coverage_map_figure(_line_side())
    lines = [ln for ln in fig.axes[0].lines if ln.get_label().startswith("probe line")]
    assert len(lines) == 1
    np.testing.assert_allclose(lines[0].get_ydata(), 30.0)
    assert _red(_pixels(fig)).sum() == 0


def test_coverage_map_bad_input():
    side = _side(m=5, nv=4)
    with pytest.raises(InputError, match=r"coverage map: track_x has shape \(5, 3\)"):
        coverage_map_figure(SideCoverage(**{**vars(side), "track_x": side.track_x[:, :3]}))
    with pytest.raises(
        InputError, match=r"coverage map: pitch has shape \(2, 4\), expected \(4 or 5"
    ):
        coverage_map_figure(SideCoverage(**{**vars(side), "pitch": side.pitch[:2]}))
    empty = {**vars(side), "u": np.zeros(0), "track_x": np.zeros((0, 4))}
    with pytest.raises(InputError, match="has no stations"):
        coverage_map_figure(SideCoverage(**empty))


# ------------------------------------------------------------------------------------------
# the cross-section
# ------------------------------------------------------------------------------------------


def _raster_covered(part, t, angles, band, other=None, n=500):
    """Covered fraction of the ROI on an n x n grid of cell centres, from the model written
    out here: leg 1 at s = v - z tan b, leg 2 at s = v - (2t - z) tan b, for v in the band
    and b in [b1, b2]; the other side mirrored. Returns (fraction, s, z, covered, inside)."""
    g, w, e = part.root_gap, part.cap_width, part.haz_width
    half0 = w / 2 + e
    s = (np.arange(n) + 0.5) / n * 2 * half0 - half0
    z = (np.arange(n) + 0.5) / n * t
    S, Z = np.meshgrid(s, z)
    inside = np.abs(S) <= g / 2 + (w - g) / 2 * (1 - Z / t) + e
    t1, t2 = np.tan(angles[0]), np.tan(angles[1])

    def legs(ss, v0, v1):
        hit = np.zeros_like(ss, dtype=bool)
        for depth in (Z, 2 * t - Z):
            hit |= (ss >= v0 - depth * t2) & (ss <= v1 - depth * t1)
        return hit

    covered = legs(S, *band)
    if other is not None:
        covered |= legs(-S, *other)
    return (covered & inside).sum() / inside.sum(), S, Z, covered, inside


def _in_trapezoids(pieces, S, Z):
    """Which grid points lie in the trapezoids (top and bottom edges horizontal)."""
    hit = np.zeros(S.shape, dtype=bool)
    for (l0, za), (r0, _), (r1, zb), (l1, _) in pieces:
        f = (Z - za) / (zb - za)
        hit |= (Z >= za) & (Z <= zb) & (S >= l0 + f * (l1 - l0)) & (S <= r0 + f * (r1 - r0))
    return hit


_bands = st.tuples(st.floats(0.0, 0.08), st.floats(0.0, 0.08)).map(sorted)


@settings(max_examples=25)
@given(
    band=_bands,
    other=st.none() | _bands,
    angles=st.tuples(st.floats(30.0, 75.0), st.floats(0.0, 15.0)),
    t=st.floats(0.008, 0.03),
)
def test_section_pieces_are_what_a_raster_covers(band, other, angles, t):
    part = PartSpec(wall_thickness=t)
    b = np.radians((angles[0], angles[0] + angles[1]))
    covered, uncovered = section_pieces(part, t, tuple(b), band, other)
    roi = t * (part.root_gap + (part.cap_width - part.root_gap) / 2 + 2 * part.haz_width)
    assert trapezoid_area(covered) + trapezoid_area(uncovered) == pytest.approx(roi, rel=1e-9)
    frac, S, Z, hit, inside = _raster_covered(part, t, tuple(b), band, other)
    assert trapezoid_area(covered) / roi == pytest.approx(frac, abs=4e-3)
    drawn_c, drawn_u = _in_trapezoids(covered, S, Z), _in_trapezoids(uncovered, S, Z)
    n = inside.sum()
    assert (inside & (drawn_c != hit)).sum() / n < 4e-3  # green where the beams reach
    assert (inside & (drawn_u != ~hit)).sum() / n < 4e-3  # red where they do not
    assert (drawn_c & drawn_u).sum() / n < 4e-3  # the pieces do not overlap


def test_cross_section_file(tmp_path):
    path = write_cross_section(PartSpec(), ProbeSpec(), 0.02, [0.0235, 0.05],
                               tmp_path / "xs.png", title="run side")  # fmt: skip
    _check_png(path, (1540, 880))


@pytest.mark.parametrize(
    ("band", "other", "angles"),
    [
        ((0.0235, 0.1235), None, (60.0,)),
        ((0.0235, 0.05), None, (60.0,)),
        ((0.0235, 0.0235), None, (45.0, 70.0)),
        ((0.0235, 0.06), (0.03, 0.05), (45.0, 70.0)),
        ((0.0235, 0.04), (0.0235, 0.04), (60.0,)),
    ],
)
def test_cross_section_is_red_exactly_where_coverage_is_short(band, other, angles):
    part, probe = PartSpec(), ProbeSpec(angles_deg=angles)
    frac = volume_coverage(part, 0.02, probe.angle_range, [band], None if other is None
                           else [other])[0]  # fmt: skip
    fig = cross_section_figure(part, probe, 0.02, band, other_band=other)
    red = int(_red(_pixels(fig)).sum())
    assert f"volume coverage {frac * 100:.1f} %" in fig.texts[0].get_text()
    if frac >= 1.0 - 1e-9:
        assert red == 0
    else:
        assert red > 0
        roi_mm2 = 0.02 * (0.002 + 0.012 + 0.012) * 1e6  # t (g + (w - g) / 2 + 2 e)
        px_per_mm2 = 0.0
        for ax in fig.axes:  # both views show the uncovered area
            (x0, y0), (x1, y1) = ax.transData.transform([(0, 0), (1, 1)])
            px_per_mm2 += abs((x1 - x0) * (y1 - y0))
        expected = (1 - frac) * roi_mm2 * px_per_mm2
        if expected > 5000:  # measured 0.97 of it for a coverage of 0.51
            assert red == pytest.approx(expected, rel=0.08)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"thickness": 0.0}, r"thickness = 0.0: must be > 0 m"),
        ({"band": [0.05, 0.03]}, r"band = \[0.05, 0.03\]: must be two finite numbers"),
        ({"band": [0.05]}, r"band = \[0.05\]"),
        ({"other_band": [0.03, np.nan]}, r"other_band = .*: must be two finite"),
    ],
)
def test_cross_section_bad_input(kwargs, match):
    args = {"thickness": 0.02, "band": [0.0235, 0.05], **kwargs}
    other = args.pop("other_band", None)
    with pytest.raises(InputError, match=match):
        cross_section_figure(PartSpec(), ProbeSpec(), other_band=other, **args)


def test_picture_modules_import_without_matplotlib():
    code = (
        "import sys; import pipescan.plotting.coverage_map, pipescan.plotting.cross_section; "
        "sys.exit(1 if 'matplotlib' in sys.modules else 0)"
    )
    assert subprocess.run([sys.executable, "-c", code], check=False).returncode == 0
