"""Beam heading and skew error: the worked examples on the welds' own sweeps, and random poses
against the transducer frame built as a product of rotations (scipy)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from pipescan.errors import InputError
from pipescan.geometry.welds import CircumferentialWeld, LongitudinalWeld, Side
from pipescan.planning.coverage import MOUNTS_DEG, beam_heading, best_mount, skew_error_deg


def _samples_on_sweeps(weld, side, feet, v0=0.02, v1=0.08):
    """Probe points along the weld's sweeps: theta1, phi = pi (probe axis along the inward
    normal), the normal, and the direction back toward the weld (against the outward sweep)."""
    theta1, normals, toward = [], [], []
    for foot in feet:
        curve = weld.sweep(side, foot, v0, v1).curve
        params = np.linspace(*curve.interval, 5)
        points = curve.point(params)
        out = curve.d1(params)
        theta1.append(np.arctan2(points[:, 1], points[:, 0]))
        normals.append(weld.surface(side).inward_normal(points))
        toward.append(-out / np.linalg.norm(out, axis=-1, keepdims=True))
    theta1 = np.concatenate(theta1)
    return theta1, np.full_like(theta1, np.pi), np.concatenate(normals), np.concatenate(toward)


@pytest.mark.parametrize(
    "weld, side, mount",
    [
        (CircumferentialWeld(), Side.ABOVE, 0.0),  # the weld below the probe: toward -z0 = z_e
        (CircumferentialWeld(), Side.BELOW, 180.0),
        (LongitudinalWeld(), Side.CW, 90.0),  # the weld toward increasing azimuth: +y_e
        (LongitudinalWeld(), Side.CCW, 270.0),
    ],
)
def test_worked_examples_on_the_welds_sweeps(weld, side, mount):
    feet = [-0.55, -0.45, -0.35] if isinstance(weld, LongitudinalWeld) else [0.0, 1.0, 2.5, -2.0]
    theta1, phi, normals, toward = _samples_on_sweeps(weld, side, feet)
    chosen, worst = best_mount(theta1, phi, normals, toward)
    assert chosen == mount and worst == pytest.approx(0.0, abs=1e-9)
    errors = {m: skew_error_deg(theta1, phi, normals, toward, m) for m in MOUNTS_DEG}
    np.testing.assert_allclose(errors[(mount + 180.0) % 360.0], 180.0, atol=1e-9)
    np.testing.assert_allclose(errors[(mount + 90.0) % 360.0], 90.0, atol=1e-9)


def test_the_expected_directions_of_the_sides():
    # circumferential above: toward -z0; longitudinal cw: toward increasing azimuth
    _, _, _, toward = _samples_on_sweeps(CircumferentialWeld(), Side.ABOVE, [0.7])
    np.testing.assert_allclose(toward, np.tile([0.0, 0.0, -1.0], (5, 1)), atol=1e-12)
    weld = LongitudinalWeld()
    theta1, _, _, toward = _samples_on_sweeps(weld, Side.CW, [-0.5])
    increasing = np.stack([-np.sin(theta1), np.cos(theta1), 0 * theta1], axis=-1)
    assert np.all(np.sum(toward * increasing, axis=-1) > 0.99)


def _reference(theta1, phi, normal, toward, mount):
    """The transducer frame as scipy's intrinsic Rz(theta1) Ry(phi); the mount's direction
    (cos s) e_z + (sin s) e_y in it; the heading and the angle by arccos."""
    rot = Rotation.from_euler("ZY", [theta1, phi]).as_matrix()
    s = np.radians(mount)
    d = rot @ np.array([0.0, np.sin(s), np.cos(s)])
    n = normal / np.linalg.norm(normal)
    h = d - np.dot(d, n) * n
    h /= np.linalg.norm(h)
    t = toward / np.linalg.norm(toward)
    return h, np.degrees(np.arccos(np.clip(np.dot(h, t), -1.0, 1.0)))


def test_random_poses_match_the_rotation_product():
    rng = np.random.default_rng(7)
    n_samples = 200
    theta1 = rng.uniform(-np.pi, np.pi, n_samples)
    phi = rng.uniform(-np.pi, np.pi, n_samples)
    normals = rng.normal(size=(n_samples, 3))
    raw = rng.normal(size=(n_samples, 3))
    unit = normals / np.linalg.norm(normals, axis=-1, keepdims=True)
    toward = raw - np.sum(raw * unit, axis=-1, keepdims=True) * unit
    mounts = rng.choice(MOUNTS_DEG, n_samples)
    h = beam_heading(theta1, phi, normals, mounts)
    err = skew_error_deg(theta1, phi, normals, toward, mounts)
    for k in range(n_samples):
        ref_h, ref_err = _reference(theta1[k], phi[k], normals[k], toward[k], mounts[k])
        np.testing.assert_allclose(h[k], ref_h, atol=1e-9)
        assert err[k] == pytest.approx(ref_err, abs=1e-5)
    np.testing.assert_allclose(np.linalg.norm(h, axis=-1), 1.0, atol=1e-12)
    np.testing.assert_allclose(np.sum(h * unit, axis=-1), 0.0, atol=1e-12)  # on the surface
    # a batch equals a loop, for 0-d and 2-d shapes
    assert skew_error_deg(theta1[0], phi[0], normals[0], toward[0], mounts[0]).shape == ()
    grid = skew_error_deg(theta1.reshape(20, 10), phi.reshape(20, 10), normals.reshape(20, 10, 3),
                          toward.reshape(20, 10, 3), mounts.reshape(20, 10))  # fmt: skip
    np.testing.assert_allclose(grid.ravel(), err, atol=1e-12)


def test_best_mount_minimises_the_largest_error():
    rng = np.random.default_rng(11)
    theta1 = rng.uniform(-0.3, 0.3, 50)
    phi = np.pi + rng.uniform(-0.5, 0.5, 50)  # tilted: no mount is exact
    normals = np.stack([np.cos(theta1), np.sin(theta1), 0 * theta1], axis=-1)
    toward = np.tile([0.3, 0.2, -1.0], (50, 1))
    toward -= np.sum(toward * normals, axis=-1, keepdims=True) * normals
    worst = {
        m: max(_reference(theta1[k], phi[k], normals[k], toward[k], m)[1] for k in range(50))
        for m in MOUNTS_DEG
    }
    mount, error = best_mount(theta1, phi, normals, toward)
    assert mount == min(worst, key=worst.get) and error == pytest.approx(worst[mount], abs=1e-5)
    assert error > 1.0


def test_a_mount_along_the_normal_has_no_heading():
    # phi = pi / 2 with theta1 = 0: z_e = x0; a normal along x0 leaves mount 0 no heading
    h = beam_heading(0.0, np.pi / 2, [1.0, 0.0, 0.0], 0.0)
    assert np.all(np.isnan(h))
    assert best_mount(0.0, np.pi / 2, [1.0, 0.0, 0.0], [0.0, 1.0, 0.0])[0] == 90.0
    with pytest.raises(InputError, match="normals must be finite non-zero"):
        beam_heading(0.0, 0.0, [0.0, 0.0, 0.0], 0.0)
    with pytest.raises(InputError, match=r"toward must have shape \(\.\.\., 3\)"):
        skew_error_deg(0.0, 0.0, [1.0, 0.0, 0.0], [0.0, 1.0], 0.0)
