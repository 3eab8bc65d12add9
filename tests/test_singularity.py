"""Singularity analysis: configurations made singular by hand lie on the task-space varieties.

Type 1 configurations solve eq. 15 for ``d3``; type 2 set ``d3 = 0``. The varieties (eqs. 17,
18) and the distances are checked against formulas written out here and against brute-force
minimisation over sampled points of the varieties.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from pipescan.errors import InputError
from pipescan.kinematics.design import Design
from pipescan.kinematics.forward import forward
from pipescan.kinematics.rates import jacobian
from pipescan.kinematics.singularity import (
    SingularityType,
    classify,
    det_jacobian,
    distance_to_type1,
    distance_to_type2,
    joint_margins,
    rho,
    type1_cylinder,
    type2_circle,
    type2_circle_geometry,
)


def random_design(rng: np.random.Generator) -> Design:
    return Design(
        a1=rng.uniform(0.2, 0.8),
        a4=rng.uniform(0.02, 0.3),
        xk=rng.uniform(-0.1, 0.1),
        yk=rng.uniform(-0.1, 0.1),
        zk=rng.uniform(-0.1, 0.1),
        phik=rng.uniform(-math.pi, math.pi),
    )


def type1_configs(d: Design, rng, n):
    t1 = rng.uniform(-7, 7, n)
    t2 = rng.uniform(0.3, math.pi - 0.3, n) * rng.choice([-1.0, 1.0], n)
    t4 = rng.uniform(-7, 7, n)
    g = t2 + t4
    d3 = -(d.a1 + (d.xk + d.a4) * np.cos(g) - d.yk * np.sin(g)) / np.sin(t2)  # eq. 15
    return np.column_stack([t1, t2, d3, t4])


def type2_configs(rng, n):
    q = rng.uniform(-7, 7, (n, 4))
    q[:, 2] = 0.0
    return q


def r_phi(d: Design, phi):
    """The squared radius r(phi) of paper eq. 18."""
    g = phi - d.phik
    return (d.a1 + (d.xk + d.a4) * np.cos(g) - d.yk * np.sin(g)) ** 2 + d.zk**2


def z_phi(d: Design, phi):
    g = phi - d.phik
    return -(d.xk + d.a4) * np.sin(g) - d.yk * np.cos(g)


def test_type1_configurations_lie_on_the_cylinder():
    rng = np.random.default_rng(21)
    for _ in range(20):
        d = random_design(rng)
        q = type1_configs(d, rng, 200)
        x = forward(d, q)
        np.testing.assert_allclose(x[:, 0] ** 2 + x[:, 1] ** 2, d.zk**2, rtol=0, atol=1e-14)
        np.testing.assert_allclose(distance_to_type1(d, x), 0.0, atol=1e-13)
        np.testing.assert_allclose(distance_to_type1(d, x[:, :3]), 0.0, atol=1e-13)
        np.testing.assert_allclose(rho(d, q), 0.0, atol=1e-14)
        assert np.all(classify(d, q) == SingularityType.TYPE1)
        np.testing.assert_allclose(np.linalg.det(jacobian(d, q)), 0.0, atol=1e-13)


def test_type2_configurations_lie_on_the_circle_of_their_phi():
    rng = np.random.default_rng(22)
    for _ in range(20):
        d = random_design(rng)
        q = type2_configs(rng, 200)
        x = forward(d, q)
        np.testing.assert_allclose(x[:, 0] ** 2 + x[:, 1] ** 2, r_phi(d, x[:, 3]), atol=1e-14)
        np.testing.assert_allclose(x[:, 2], z_phi(d, x[:, 3]), atol=1e-14)
        np.testing.assert_allclose(distance_to_type2(d, x), 0.0, atol=1e-13)
        codes = classify(d, q)
        assert np.all((codes == SingularityType.TYPE2) | (codes == SingularityType.BOTH))
        np.testing.assert_array_equal(det_jacobian(d, q), 0.0)


def test_both_types():
    d = Design(a1=0.1, a4=0.15, xk=0.05, yk=0.0, zk=0.02)
    q = np.array([0.3, 1.0, 0.0, math.acos(-0.5) - 1.0])
    assert classify(d, q) is SingularityType.BOTH
    x = forward(d, q)
    assert distance_to_type1(d, x) < 1e-15 and distance_to_type2(d, x) < 1e-15


def test_det_and_margins_against_the_spec_formula():
    rng = np.random.default_rng(23)
    d = random_design(rng)
    q = rng.uniform(-5, 5, (1000, 4))
    t2, d3, t4 = q[:, 1], q[:, 2], q[:, 3]
    u = (d.xk + d.a4) * np.cos(t4) - d.yk * np.sin(t4)
    w = d3 - d.yk * np.cos(t4) - (d.xk + d.a4) * np.sin(t4)
    rho_ref = d.a1 + w * np.sin(t2) + u * np.cos(t2)
    np.testing.assert_allclose(rho(d, q), rho_ref, atol=1e-14)
    np.testing.assert_allclose(det_jacobian(d, q), -d3 * rho_ref, atol=1e-14)
    np.testing.assert_allclose(det_jacobian(d, q), np.linalg.det(jacobian(d, q)), atol=1e-12)
    d3m, rhom = joint_margins(d, q)
    np.testing.assert_allclose(d3m, np.abs(d3))
    np.testing.assert_allclose(rhom, np.abs(rho_ref), atol=1e-14)


def test_classification_tolerance():
    d = Design()
    q = np.array([[0.0, math.pi, 1e-7, 0.0], [0.0, math.pi, 1e-10, 0.0], [0.0, math.pi, 0.3, 0.0]])
    np.testing.assert_array_equal(classify(d, q), [0, 2, 0])
    np.testing.assert_array_equal(classify(d, q, tol=1e-6), [2, 2, 0])
    assert classify(d, q[2]) is SingularityType.REGULAR
    with pytest.raises(InputError, match=r"tol = -1: must be a finite number >= 0"):
        classify(d, q, tol=-1)
    with pytest.raises(InputError, match=r"tol = 'a': must be a finite number >= 0"):
        classify(d, q, tol="a")  # type: ignore[arg-type]


def _brute_distance(points: np.ndarray, x: np.ndarray) -> float:
    """Distance from x to a closed curve given by dense points, refined by minimisation."""
    k = int(np.argmin(np.linalg.norm(points - x, axis=1)))
    return float(np.linalg.norm(points[k] - x))


def test_task_space_distances_against_brute_force():
    rng = np.random.default_rng(24)
    for _ in range(10):
        d = random_design(rng)
        x = np.column_stack(
            [
                rng.uniform(-1, 1, 5),
                rng.uniform(-1, 1, 5),
                rng.uniform(-1, 1, 5),
                rng.uniform(-4, 4, 5),
            ]
        )
        for xi in x:
            radius, height = type2_circle_geometry(d, xi[3])

            def dist2(theta, radius=radius, height=height, xi=xi):
                p = np.array([radius * math.cos(theta), radius * math.sin(theta), height])
                return float(np.linalg.norm(p - xi[:3]))

            coarse = type2_circle(d, xi[3], n=2001)
            theta0 = math.atan2(*coarse[np.argmin(np.linalg.norm(coarse - xi[:3], axis=1))][1::-1])
            res = minimize_scalar(dist2, bracket=(theta0 - 0.01, theta0, theta0 + 0.01), tol=1e-12)
            assert distance_to_type2(d, xi) == pytest.approx(res.fun, abs=1e-9)
            assert _brute_distance(coarse, xi[:3]) == pytest.approx(res.fun, abs=2e-3)

            # the cylinder: minimise over (angle, height) by going to the nearest generator
            theta = math.atan2(xi[1], xi[0])
            nearest = np.array([abs(d.zk) * math.cos(theta), abs(d.zk) * math.sin(theta), xi[2]])
            assert distance_to_type1(d, xi) == pytest.approx(
                np.linalg.norm(nearest - xi[:3]), abs=1e-14
            )


def test_plot_geometry():
    d = Design(zk=-0.03)
    X, Y, Z = type1_cylinder(d, z_range=(-0.5, 0.2), n=33)
    assert X.shape == Y.shape == Z.shape == (2, 33)
    np.testing.assert_allclose(np.hypot(X, Y), 0.03)
    np.testing.assert_array_equal(Z[:, 0], [-0.5, 0.2])
    pts = type2_circle(d, 2.0, n=50)
    assert pts.shape == (50, 3)
    np.testing.assert_allclose(pts[0], pts[-1], atol=1e-15)
    np.testing.assert_allclose(pts[:, 0] ** 2 + pts[:, 1] ** 2, r_phi(d, 2.0), atol=1e-15)
    np.testing.assert_allclose(pts[:, 2], z_phi(d, 2.0), atol=1e-15)
    # every d3 = 0 configuration with that phi lands on it
    q = np.column_stack([np.linspace(-3, 3, 7), np.full(7, 0.7), np.zeros(7), np.full(7, 1.3)])
    np.testing.assert_allclose(distance_to_type2(d, forward(d, q)), 0.0, atol=1e-14)


@pytest.mark.parametrize("shape", [(), (5,), (2, 3, 2)])
def test_batch_equals_loop(shape):
    rng = np.random.default_rng(25)
    d = random_design(rng)
    q = rng.uniform(-3, 3, shape + (4,))
    x = forward(d, q)
    funcs = {
        "rho": lambda a: rho(d, a),
        "det": lambda a: det_jacobian(d, a),
        "d3m": lambda a: joint_margins(d, a)[0],
        "rhom": lambda a: joint_margins(d, a)[1],
        "cls": lambda a: np.asarray(classify(d, a, tol=0.5)),
    }
    for name, f in funcs.items():
        batch = f(q)
        assert batch.shape == shape
        for idx in np.ndindex(*shape):
            np.testing.assert_allclose(batch[idx], f(q[idx]), rtol=1e-15, err_msg=name)
    for f in (lambda a: distance_to_type1(d, a), lambda a: distance_to_type2(d, a)):
        batch = f(x)
        assert batch.shape == shape
        for idx in np.ndindex(*shape):
            np.testing.assert_allclose(batch[idx], f(x[idx]), rtol=1e-15)


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda d: rho(d, [0, 0, 0]), r"q: must have shape \(\.\.\., 4\)"),
        (lambda d: joint_margins(d, [[0, 0, np.nan, 0]]), r"q\[0\] = .*d3 is nan"),
        (lambda d: distance_to_type1(d, [0, 0]), r"x: must have shape \(\.\.\., 4\)"),
        (lambda d: distance_to_type2(d, [0, 0, 0]), r"x: must have shape \(\.\.\., 4\)"),
        (lambda d: type2_circle(d, 0.0, n=2), r"n = 2: must be an integer >= 3"),
        (lambda d: type2_circle(d, float("nan")), r"phi = nan: must be a finite number"),
        (lambda d: type1_cylinder(d, z_range=(1.0, 0.0)), r"z_range = \(1\.0, 0\.0\): must be"),
        (lambda d: type1_cylinder(d, n=10.5), r"n = 10\.5: must be an integer"),
    ],
)
def test_bad_input_messages(call, match):
    with pytest.raises(InputError, match=match):
        call(Design())
