"""Scan patterns: every weld, both sides, simple and meander, against independent references.

Offsets and weld arc lengths are measured with this suite's own formulas and scipy quadrature
(see ``test_welds.py``), never with :mod:`pipescan.geometry.arclength`.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from test_welds import (
    CASES,
    case_id,
    fd_length,
    ref_distance,
    ref_offset,
    weld_length,
    weld_point,
)

from pipescan.errors import ParameterError
from pipescan.geometry.arclength import ArcLengthMethod, SpacingMode
from pipescan.geometry.welds import (
    BranchWeld,
    CircumferentialWeld,
    ElbowWeld,
    LongitudinalWeld,
    Side,
    SweepGeometry,
)
from pipescan.planning.scan import ScanPath, build_scan
from pipescan.planning.scan_spec import Pattern, ScanSpec
from pipescan.planning.segments import SegmentKind


def _spec(**kwargs) -> ScanSpec:
    """A ScanSpec with numeric lengths (the fields default to "auto", which build_scan refuses):
    offset 0.01, sweep length 0.10 and spacing 0.03 m unless given, and the paper's sweep
    geometry, whose curves these tests check (the normal sweeps are tested below and in
    test_weld_geometry.py)."""
    return ScanSpec(**{"offset": 0.01, "sweep_length": 0.10, "spacing": 0.03,
                       "sweep_geometry": SweepGeometry.PAPER, **kwargs})  # fmt: skip


def spline_tol(weld, side) -> float:
    return 1e-6 if isinstance(weld, BranchWeld) and side is Side.RUN else 1e-9


def check_past_start(path: ScanPath) -> None:
    """On a full turn of a closed weld the feet go on past the first: the first feet again, one
    period on, then the end, ``overlap_past_start`` of arc (an independent quadrature) past
    the first foot; elsewhere no foot repeats."""
    weld, feet = path.weld, np.asarray(path.feet)
    n_turn = 0 if path.spacing is None else path.spacing.count
    full = path.spacing is not None and path.spacing.full_turn
    if not (full and path.spec.overlap_past_start > 0.0):
        assert feet.size == n_turn
        return
    again = feet[n_turn:-1] - 2 * np.pi
    assert again.size >= 1 and np.allclose(again, feet[: again.size], rtol=0, atol=1e-12)
    past = weld_length(weld, feet[0], feet[-1]) - weld_length(weld, feet[0], feet[0] + 2 * np.pi)
    assert past == pytest.approx(path.spec.overlap_past_start, abs=1e-9)
    assert weld_length(weld, feet[0], feet[-2]) - weld_length(
        weld, feet[0], feet[0] + 2 * np.pi
    ) < path.spec.overlap_past_start - 1e-9  # the one before the end is short of it


def check_path(path: ScanPath, n_checked: int = 12) -> None:
    """The properties every scan path must have, measured independently."""
    weld, spec, side = path.weld, path.spec, path.side
    c, far = spec.offset, spec.offset + spec.sweep_length
    segs = path.segments
    # Continuity.
    for a, b in zip(segs[:-1], segs[1:], strict=True):
        gap = np.linalg.norm(
            a.curve.point(a.curve.interval[1]) - b.curve.point(b.curve.interval[0])
        )
        assert gap <= 1e-9
    # Every point on the intended surface.
    for seg in segs:
        assert seg.surface is not None
        p = seg.curve.point(np.linspace(*seg.curve.interval, 201))
        assert np.max(np.abs(ref_distance(weld, side, p))) <= 1e-9
        assert np.max(np.abs(seg.surface.distance(p))) <= 1e-9
    first = float(path.feet[0]) if path.feet.size else None
    if spec.pattern is Pattern.SIMPLE:
        assert len(segs) == 1 and segs[0].kind is SegmentKind.PATH and path.spacing is None
        seg = segs[0]
        a, b = seg.curve.interval
        start = (
            spec.start_angle
            if spec.start_angle is not None
            else (weld.z_start if isinstance(weld, LongitudinalWeld) else 0.0)
        )
        assert a == pytest.approx(start, abs=1e-15)
        v, off = ref_offset(weld, side, np.array([a]), seg.curve.point(a)[None])
        assert abs(v[0] - c) <= spline_tol(weld, side) and off[0] <= spline_tol(weld, side)
        assert abs(seg.length - fd_length(seg.curve)) <= 1e-9
        u_coord, v_coord = seg.coordinates(np.array([a, b]))
        assert u_coord[0] == pytest.approx(0.0, abs=1e-12)
        assert u_coord[1] == pytest.approx(weld_length(weld, a, b), abs=1e-9)
        assert np.all(v_coord == c)
        return
    kinds = [s.kind for s in segs]
    assert kinds[0::2] == [SegmentKind.SWEEP] * len(path.feet)
    assert kinds[1::2] == [SegmentKind.INDEX] * (len(path.feet) - 1)
    sweeps, indexes = segs[0::2], segs[1::2]
    assert [s.index for s in sweeps] == list(range(len(sweeps)))
    assert [s.index for s in indexes] == list(range(1, len(sweeps)))
    # Feet d apart along the weld (exact method), first foot at the start.
    if spec.method is ArcLengthMethod.EXACT:
        d = path.spacing.d
        if spec.spacing_mode is SpacingMode.FIXED:
            assert d == spec.spacing
        for k in range(path.spacing.count - 1):  # the feet of the turn (or span)
            gap = weld_length(weld, path.feet[k], path.feet[k + 1])
            assert abs(gap - d) <= 1e-9
    check_past_start(path)
    picks = np.unique(np.linspace(0, len(sweeps) - 1, n_checked).astype(int))
    for k in picks:
        seg = sweeps[k]
        foot = float(path.feet[k])
        a, b = seg.curve.interval
        params = np.linspace(a, b, 5)
        v, off = ref_offset(weld, side, np.full(5, foot), seg.curve.point(params))
        assert np.max(off) <= 1e-9
        lo, hi = (c, far) if k % 2 == 0 else (far, c)
        assert abs(v[0] - lo) <= 1e-9 and abs(v[-1] - hi) <= 1e-9  # alternating direction
        assert np.all(np.diff(v) * (1 if k % 2 == 0 else -1) > 0)
        assert np.all((v >= c - 1e-9) & (v <= far + 1e-9))
        u_coord, v_coord = seg.coordinates(params)
        assert np.allclose(v_coord, v, rtol=0, atol=1e-9)
        assert np.allclose(u_coord, weld_length(weld, first, foot), rtol=0, atol=1e-9)
        assert abs(seg.length - spec.sweep_length) <= 1e-12
        assert abs(fd_length(seg.curve) - spec.sweep_length) <= 1e-9
    tol = spline_tol(weld, side)
    for k in picks[picks > 0]:
        seg = indexes[k - 1]
        a, b = seg.curve.interval
        assert a == pytest.approx(path.feet[k - 1], abs=1e-15)
        assert b == pytest.approx(path.feet[k], abs=1e-15)
        params = np.linspace(a, b, 5)
        v, off = ref_offset(weld, side, params, seg.curve.point(params))
        v_idx = far if k % 2 == 1 else c
        assert np.max(np.abs(v - v_idx)) <= tol and np.max(off) <= tol
        u_coord, v_coord = seg.coordinates(params)
        assert np.all(v_coord == v_idx)
        ref_u = [weld_length(weld, first, p) for p in params]
        assert np.allclose(u_coord, ref_u, rtol=0, atol=1e-9)
        assert abs(seg.length - fd_length(seg.curve)) <= 1e-9


@pytest.mark.parametrize("pattern", list(Pattern), ids=lambda p: p.value)
@pytest.mark.parametrize("case", CASES, ids=case_id)
def test_every_weld_side_and_pattern(case, pattern):
    weld, side = case
    spec = _spec(pattern=pattern, side=side, offset=0.008, sweep_length=0.04, spacing=0.05)
    path = build_scan(weld, spec)
    assert path.side is side
    check_path(path, n_checked=6)


def test_default_branch_meander_on_the_run_pipe():
    weld = BranchWeld()
    path = build_scan(weld, _spec(overlap_past_start=0.0))
    assert path.side is Side.RUN
    check_path(path, n_checked=10)
    # A full turn with FIXED spacing and no overlap past the start: the feet stop short of the
    # first one; the last gap
    # (not scanned) is the shorter closing gap.
    perimeter = weld_length(weld, 0.0, 2 * np.pi)
    n = math.ceil(perimeter / 0.03)
    assert path.feet.size == n
    closing = weld_length(weld, path.feet[-1], 2 * np.pi)
    assert 0.0 < closing <= 0.03
    assert path.spacing.closing_gap == pytest.approx(closing, abs=1e-9)
    assert not path.feet.flags.writeable


def test_even_spacing_divides_the_turn():
    weld = BranchWeld()
    path = build_scan(weld, _spec(spacing_mode=SpacingMode.EVEN, spacing=0.07, side=Side.BRANCH,
                                  overlap_past_start=0.0))
    perimeter = weld_length(weld, 0.0, 2 * np.pi)
    n = math.ceil(perimeter / 0.07)
    assert path.feet.size == n  # the closing foot (= the first) is not swept twice
    gaps = [weld_length(weld, a, b) for a, b in zip(path.feet[:-1], path.feet[1:], strict=True)]
    assert np.allclose(gaps, perimeter / n, atol=1e-9)
    assert weld_length(weld, path.feet[-1], 2 * np.pi) == pytest.approx(perimeter / n, abs=1e-9)
    check_path(path, n_checked=5)


@pytest.mark.parametrize(
    ("weld", "start", "span"),
    [
        (BranchWeld(), np.pi / 2, 0.8),  # starts on a straight section (cos u = 0)
        (BranchWeld(gamma=0.4), -1.0, 3.0),
        (ElbowWeld(), 2.5, 1.5),
        (CircumferentialWeld(), 1.0, 0.4),
        (LongitudinalWeld(), -0.55, 0.2),
    ],
)
@pytest.mark.parametrize("pattern", list(Pattern), ids=lambda p: p.value)
def test_partial_span_from_a_start_angle(weld, start, span, pattern):
    for side in weld.sides:
        spec = _spec(pattern=pattern, side=side, start_angle=start, span=span, spacing=0.04)
        path = build_scan(weld, spec)
        check_path(path, n_checked=4)
        if pattern is Pattern.SIMPLE:
            assert path.segments[0].curve.interval == pytest.approx((start, start + span))
        else:
            assert path.feet[0] == pytest.approx(start, abs=1e-15)
            assert path.feet[-1] <= start + span + 1e-12
            remaining = weld_length(weld, path.feet[-1], start + span)
            assert remaining < 0.04 + 1e-9


def test_simple_full_turn_is_exactly_one_turn():
    weld = BranchWeld()
    path = build_scan(weld, _spec(pattern=Pattern.SIMPLE, start_angle=0.3, offset=0.02,
                                  overlap_past_start=0.0))
    assert np.allclose(path.start_point, path.end_point, atol=1e-9)
    a, b = path.segments[0].curve.interval
    assert b - a == pytest.approx(2 * np.pi, abs=1e-15)
    v, _ = ref_offset(weld, Side.RUN, np.array([0.3]), path.start_point[None])
    assert v[0] == pytest.approx(0.02, abs=1e-9)


def test_start_point_is_the_foot_at_the_start_angle():
    weld = CircumferentialWeld()
    path = build_scan(weld, _spec(side=Side.BELOW, start_angle=0.7, offset=0.0))
    assert np.allclose(path.start_point, weld_point(weld, np.array(0.7)), atol=1e-15)


@pytest.mark.parametrize("method", [ArcLengthMethod.TAYLOR, ArcLengthMethod.EQUIDISTANT])
def test_approximate_methods(method):
    weld = BranchWeld()
    exact = build_scan(weld, _spec(side=Side.BRANCH, overlap_past_start=0.0))
    approx = build_scan(weld, _spec(side=Side.BRANCH, method=method, overlap_past_start=0.0))
    check_path(approx, n_checked=4)
    n = min(exact.feet.size, approx.feet.size)
    assert np.max(np.abs(exact.feet[:n] - approx.feet[:n])) > 1e-7
    gaps = [weld_length(weld, a, b) for a, b in zip(approx.feet[:-1], approx.feet[1:], strict=True)]
    assert approx.spacing.e_abs == pytest.approx(np.max(np.abs(np.array(gaps) - 0.03)), abs=1e-9)


def test_single_foot_meander():
    path = build_scan(LongitudinalWeld(), _spec(spacing=0.5))
    assert [s.kind for s in path.segments] == [SegmentKind.SWEEP]
    check_path(path)


# --------------------------------------------------------------------------------------------
# Bad input
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("weld", "kwargs", "key", "rule"),
    [
        (BranchWeld(), {"side": Side.ABOVE}, "ScanSpec.side", "valid sides: 'run', 'branch'"),
        (CircumferentialWeld(), {"side": Side.RUN}, "ScanSpec.side", "'above', 'below'"),
        (BranchWeld(), {"span": 7.0}, "ScanSpec.span", "one turn"),
        (LongitudinalWeld(), {"span": 0.31}, "ScanSpec.span", "seam"),
        (
            LongitudinalWeld(),
            {"start_angle": -0.1, "span": 0.01},
            "ScanSpec.start_angle",
            "z_start",
        ),
        (LongitudinalWeld(), {"start_angle": -0.3}, "ScanSpec.start_angle", "z_end"),
        (BranchWeld(), {"sweep_length": 0.2}, "ScanSpec.sweep_length", "side of the run pipe"),
        (BranchWeld(), {"offset": 0.19}, "ScanSpec.offset", "side of the run pipe"),
        (
            BranchWeld(),
            {"offset": 0.19, "pattern": Pattern.SIMPLE},
            "ScanSpec.offset",
            "side of the run pipe",
        ),
        (ElbowWeld(), {"side": Side.ELBOW, "sweep_length": 0.3}, "ScanSpec.sweep_length", "bend"),
        (
            ElbowWeld(),
            {"side": Side.ELBOW, "offset": 0.3, "pattern": Pattern.SIMPLE},
            "ScanSpec.offset",
            "bend",
        ),
        (
            LongitudinalWeld(),
            {"sweep_length": 1.0},
            "ScanSpec.sweep_length",
            "half the circumference",
        ),
        (LongitudinalWeld(), {"offset": 1.0, "pattern": "simple"}, "ScanSpec.offset", "half"),
    ],
)
def test_bad_scan_for_the_weld(weld, kwargs, key, rule):
    with pytest.raises(ParameterError, match=key.replace(".", r"\.") + ".*" + rule) as info:
        build_scan(weld, _spec(**kwargs))
    assert (info.value.owner, info.value.parameter) == tuple(key.split("."))


def test_run_side_sweep_near_the_side_only_where_the_section_is_long():
    """Near cos u = 0 the section is long: a long sweep is fine on a short span there."""
    weld = BranchWeld()
    spec = _spec(sweep_length=0.3, start_angle=np.pi / 2 - 0.05, span=0.1, spacing=0.01)
    path = build_scan(weld, spec)
    check_path(path, n_checked=3)
    with pytest.raises(ParameterError, match=r"ScanSpec\.sweep_length"):
        build_scan(weld, _spec(sweep_length=0.3))


PROPERTY_CASES = [
    (BranchWeld(), Side.RUN),
    (BranchWeld(gamma=-0.6), Side.BRANCH),
    (ElbowWeld(bend_azimuth=1.0), Side.ELBOW),
    (CircumferentialWeld(), Side.BELOW),
    (LongitudinalWeld(), Side.CW),
]


@settings(max_examples=30, deadline=None, derandomize=True)
@given(
    case=st.sampled_from(PROPERTY_CASES),
    pattern=st.sampled_from(list(Pattern)),
    mode=st.sampled_from(list(SpacingMode)),
    c=st.floats(0.0, 0.05),
    length=st.floats(0.005, 0.08),
    d=st.floats(0.01, 0.2),
    start=st.floats(0.0, 1.0),
    span=st.floats(0.05, 1.0),
)
def test_random_scans_keep_their_properties(case, pattern, mode, c, length, d, start, span):
    weld, side = case
    if isinstance(weld, LongitudinalWeld):
        start_v = weld.z_start + 0.9 * start * weld.length
        span_v = span * (weld.z_end - start_v)
    else:
        start_v, span_v = 8.0 * start - 4.0, span * 2 * np.pi
    spec = ScanSpec(
        pattern=pattern,
        side=side,
        offset=c,
        sweep_length=length,
        spacing=d,
        start_angle=start_v,
        span=span_v,
        spacing_mode=mode,
        sweep_geometry=SweepGeometry.PAPER,  # the curves check_path checks
    )
    try:
        path = build_scan(weld, spec)
    except ParameterError as exc:  # only a scan leaving the part may be refused here
        assert exc.owner == "ScanSpec" and exc.parameter in ("offset", "sweep_length")
        assert isinstance(weld, BranchWeld | ElbowWeld) and side in (Side.RUN, Side.ELBOW)
        return
    check_path(path, n_checked=3)


@pytest.mark.parametrize("side", [Side.RUN, Side.BRANCH])
def test_normal_meander_on_the_tee_leaves_the_weld_at_right_angles(side):
    """The planned sweeps of the normal geometry: each leaves the weld perpendicular to it, and
    its far end lies at the sweep length from the weld (brute force over a fine polyline of
    the weld's unrolled image on the side's cylinder)."""
    weld = BranchWeld()
    path = build_scan(weld, _spec(side=side, span=1.2, sweep_geometry=SweepGeometry.NORMAL))
    sweeps = [seg for seg in path.segments if seg.kind is SegmentKind.SWEEP]
    assert len(sweeps) == len(path.feet) >= 10
    w = np.linspace(0.0, 2 * np.pi, 400001)
    line = weld.centreline.point(w)
    if side is Side.RUN:  # unroll V2: axial position and arc around its axis
        def unroll(p):
            t = p[..., 0] * -np.sin(weld.gamma) + p[..., 1] * np.cos(weld.gamma)
            x = p[..., 0] * np.cos(weld.gamma) + p[..., 1] * np.sin(weld.gamma)
            return np.stack([t, weld.r2 * np.arctan2(p[..., 2] - weld.z0k, x)], axis=-1)
    else:  # unroll V1: arc around z0 and height
        def unroll(p):
            return np.stack([weld.r1 * np.arctan2(p[..., 1], p[..., 0]), p[..., 2]], axis=-1)
    flat = unroll(line)
    for seg, foot in zip(sweeps[::3], path.feet[::3], strict=False):
        a, b = seg.curve.interval
        ends = unroll(seg.curve.point(np.array([a, b])))
        near = np.linalg.norm(flat - ends[:, None, :], axis=-1).min(axis=1)
        np.testing.assert_allclose(sorted(near), [0.01, 0.11], atol=2e-6)
        k = int(np.argmin(np.abs(w - foot)))
        tangent = flat[k + 1] - flat[k - 1]
        direction = ends[1] - ends[0]
        cos = abs(tangent @ direction) / np.linalg.norm(tangent) / np.linalg.norm(direction)
        assert cos < 1e-4
