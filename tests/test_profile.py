"""Jerk-limited profiles: ends at rest, limits, closed-form durations, batch evaluation."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pipescan.errors import InputError, LimitError
from pipescan.planning.profile import joint_move, path_profile

VEL = np.array([0.6, 1.0, 0.25, 1.5])
ACC = np.array([1.5, 3.0, 0.6, 4.0])
JRK = np.array([8.0, 15.0, 3.0, 20.0])


def _sampled(profile, n=4001):
    t = np.linspace(0.0, profile.duration, n)
    return t, *profile.evaluate(t)


def test_path_profile_duration_matches_closed_form_with_cruise():
    # Both v and a limits reached (v >= a^2/j) and a cruise: T = S/v + v/a + a/j.
    length, v, a, j = 0.1, 0.03, 0.1, 3.0
    assert v >= a * a / j
    prof = path_profile(length, v, a, j)
    assert prof.duration == pytest.approx(length / v + v / a + a / j, rel=1e-12)


def test_path_profile_duration_without_acceleration_limit_reached():
    # v < a^2/j: the acceleration ramps up and down, 2 sqrt(v/j) to reach v; T = S/v + 2 sqrt(v/j).
    length, v, a, j = 0.1, 0.02, 0.2, 1.5
    assert v < a * a / j
    prof = path_profile(length, v, a, j)
    assert prof.duration == pytest.approx(length / v + 2.0 * np.sqrt(v / j), rel=1e-12)


def test_path_profile_starts_and_ends_at_rest_and_cruises_at_speed():
    prof = path_profile(0.1, 0.03, 0.2, 1.5)
    t, p, v, a, j = _sampled(prof)
    assert p[0, 0] == 0.0 and p[-1, 0] == pytest.approx(0.1, abs=1e-15)
    assert v[0, 0] == 0.0 and v[-1, 0] == 0.0 and a[-1, 0] == 0.0
    cruise = np.abs(v[:, 0] - 0.03) < 1e-12
    # v >= a^2/j: each ramp lasts v/a + a/j, the cruise the rest
    ramp = 0.03 / 0.2 + 0.2 / 1.5
    assert cruise.mean() == pytest.approx((prof.duration - 2 * ramp) / prof.duration, abs=2e-3)
    assert np.all(np.abs(v) <= 0.03 * (1 + 1e-12))
    assert np.all(np.abs(a) <= 0.2 * (1 + 1e-12))
    assert np.all(np.abs(j) <= 1.5 * (1 + 1e-12))


def test_evaluate_derivatives_match_finite_differences():
    prof = joint_move([0.0, 3.14, 0.3, 0.0], [0.5, 2.6, 0.55, -0.4], VEL, ACC, JRK)
    t, p, v, a, j = _sampled(prof, 4001)
    h = t[1] - t[0]
    fd_v = (p[2:] - p[:-2]) / (2 * h)
    fd_a = (v[2:] - v[:-2]) / (2 * h)
    # central differences: error <= jerk h^2 / 6 for v, <= jerk h / 2 for a (jerk jumps),
    # plus rounding (eps |p| / h ~ 1e-12)
    assert np.max(np.abs(fd_v - v[1:-1]) - JRK * h * h / 6) <= 1e-10
    assert np.max(np.abs(fd_a - a[1:-1]) - JRK * h / 2) <= 1e-10


def test_joint_move_synchronized_and_within_limits():
    start = np.array([0.0, np.pi, 0.3, 0.0])
    target = np.array([2.0, 2.8, 0.6, 0.9])
    prof = joint_move(start, target, VEL, ACC, JRK)
    t, p, v, a, j = _sampled(prof)
    np.testing.assert_array_equal(p[0], start)
    np.testing.assert_array_equal(p[-1], target)
    assert np.all(np.abs(v) <= VEL * (1 + 1e-9))
    assert np.all(np.abs(a) <= ACC * (1 + 1e-9))
    assert np.all(np.abs(j) <= JRK * (1 + 1e-9))
    # every joint still moving until near the end: none finishes early (time synchronization)
    late = t > 0.9 * prof.duration
    assert np.all(np.any(np.abs(v[late]) > 0, axis=0))
    # monotone between the ends (rest to rest, no overshoot)
    assert np.all(p.min(axis=0) >= np.minimum(start, target) - 1e-12)
    assert np.all(p.max(axis=0) <= np.maximum(start, target) + 1e-12)
    ext = prof.extrema()
    np.testing.assert_allclose(ext["max_abs_velocity"], np.abs(v).max(axis=0), rtol=1e-6)
    np.testing.assert_allclose(ext["position_min"], p.min(axis=0), atol=1e-12)


def test_profile_type_boundary_is_retried():
    # distance 3.14 -> 2.9 is 2 a^3 / j^2 = 0.24 within rounding: a ruckig boundary case
    prof = joint_move([0.0, 3.14, 0.3, 0.0], [0.3, 2.9, 0.5, 0.4], VEL, ACC, JRK)
    assert prof.duration > 0
    p = prof.evaluate(prof.duration)[0]
    np.testing.assert_allclose(p, [0.3, 2.9, 0.5, 0.4], atol=1e-12)


def test_zero_length_is_at_rest():
    prof = path_profile(0.0, 0.03, 0.2, 1.5)
    assert prof.duration == 0.0
    p, v, a, j = prof.evaluate([0.0, 1.0])
    np.testing.assert_array_equal(p, 0.0)
    np.testing.assert_array_equal(v, 0.0)


def test_outside_the_move_is_at_rest():
    prof = path_profile(0.05, 0.03, 0.2, 1.5)
    p, v, a, j = prof.evaluate([-1.0, prof.duration + 1.0])
    np.testing.assert_array_equal(p[:, 0], [0.0, 0.05])
    np.testing.assert_array_equal(np.concatenate([v, a, j]), 0.0)


@pytest.mark.parametrize("shape", [(), (7,), (2, 3, 4)])
def test_evaluate_batch_equals_loop(shape):
    prof = joint_move([0.0, 3.0, 0.3, 0.0], [0.4, 2.5, 0.5, 0.3], VEL, ACC, JRK)
    rng = np.random.default_rng(3)
    t = rng.uniform(-0.1, prof.duration + 0.1, size=shape)
    batch = prof.evaluate(t)
    for out in batch:
        assert out.shape == shape + (4,)
    for idx in np.ndindex(*shape):
        single = prof.evaluate(t[idx])
        for b, s in zip(batch, single, strict=True):
            np.testing.assert_array_equal(b[idx], s)


@settings(max_examples=40, deadline=None, derandomize=True)
@given(
    length=st.floats(1e-4, 2.0),
    v=st.floats(0.005, 0.2),
    a=st.floats(0.02, 2.0),
    j=st.floats(0.1, 20.0),
)
def test_path_profile_reaches_end_within_limits(length, v, a, j):
    prof = path_profile(length, v, a, j)
    t, p, vel, acc, jerk = _sampled(prof, 801)
    assert p[-1, 0] == pytest.approx(length, abs=1e-12 * max(1.0, length))
    assert np.all(np.diff(p[:, 0]) >= -1e-15)  # never backwards
    assert np.all(np.abs(vel) <= v * (1 + 1e-9))
    assert np.all(np.abs(acc) <= a * (1 + 1e-9))
    ext = prof.extrema()
    assert ext["max_abs_jerk"][0] <= j * (1 + 1e-9)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(speed=0.0), r"path_profile\.speed = 0\.0: must be a finite number > 0"),
        (dict(speed=-1.0), r"path_profile\.speed"),
        (dict(acceleration=float("nan")), r"path_profile\.acceleration"),
        (dict(jerk=float("inf")), r"path_profile\.jerk"),
    ],
)
def test_path_profile_bad_limits(kwargs, match):
    args = dict(length=0.1, speed=0.03, acceleration=0.2, jerk=1.5) | kwargs
    with pytest.raises(LimitError, match=match):
        path_profile(**args)


def test_path_profile_bad_length():
    with pytest.raises(InputError, match=r"path length = -0\.1: must be a finite number >= 0"):
        path_profile(-0.1, 0.03, 0.2, 1.5)


def test_joint_move_bad_limits_name_joint():
    bad = VEL.copy()
    bad[2] = 0.0
    with pytest.raises(
        LimitError, match=r"joint_move\.velocity\[d3\] = 0\.0: must be a finite number > 0"
    ):
        joint_move(np.zeros(4), np.ones(4), bad, ACC, JRK)
    with pytest.raises(LimitError, match=r"joint_move\.jerk must have 4 values"):
        joint_move(np.zeros(4), np.ones(4), VEL, ACC, JRK[:3])
    with pytest.raises(InputError, match="joint move needs two finite configurations"):
        joint_move(np.zeros(4), [0, 0, np.nan, 0], VEL, ACC, JRK)
