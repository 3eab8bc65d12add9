"""Instantaneous kinematics: J, Jdot and the velocity and acceleration maps.

References are central finite differences of the direct model (and of J along a motion),
and the determinant formula ``det J = -d3 rho`` of the model, written out here.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pipescan.errors import InputError, SingularityError
from pipescan.kinematics.design import Design
from pipescan.kinematics.forward import forward
from pipescan.kinematics.manipulator import Manipulator
from pipescan.kinematics.rates import (
    jacobian,
    jacobian_dot,
    joint_acceleration,
    joint_velocity,
    task_acceleration,
    task_velocity,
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


def rho_spec(d: Design, q: np.ndarray) -> np.ndarray:
    """``rho`` in the model's (u, w) form."""
    t2, d3, t4 = q[..., 1], q[..., 2], q[..., 3]
    u = (d.xk + d.a4) * np.cos(t4) - d.yk * np.sin(t4)
    w = d3 - d.yk * np.cos(t4) - (d.xk + d.a4) * np.sin(t4)
    return d.a1 + w * np.sin(t2) + u * np.cos(t2)


def samples(rng, n, margin=0.02):
    """(design, q, dq, ddq) with q away from the singular varieties."""
    d = random_design(rng)
    q = rng.uniform(-7.0, 7.0, size=(3 * n, 4))
    q[:, 2] = rng.uniform(-1.0, 1.0, size=3 * n)
    keep = (np.abs(q[:, 2]) > margin) & (np.abs(rho_spec(d, q)) > margin)
    q = q[keep][:n]
    return d, q, rng.normal(size=q.shape), rng.normal(size=q.shape)


def central_jacobian(d: Design, q: np.ndarray, h: float = 1e-6) -> np.ndarray:
    cols = [(forward(d, q + h * e) - forward(d, q - h * e)) / (2 * h) for e in np.eye(4)]
    return np.stack(cols, axis=-1)


def test_jacobian_against_central_differences():
    rng = np.random.default_rng(11)
    for _ in range(20):
        d, q, _, _ = samples(rng, 500)
        jac = jacobian(d, q)
        np.testing.assert_allclose(jac, central_jacobian(d, q), rtol=0, atol=2e-9)
        np.testing.assert_array_equal(jac[:, 3], np.broadcast_to([0.0, 1.0, 0.0, 1.0], (len(q), 4)))


def test_jacobian_dot_against_differences_of_j_along_a_motion():
    rng = np.random.default_rng(12)
    h = 1e-5
    for _ in range(20):
        d, q, dq, _ = samples(rng, 500)
        ref = (jacobian(d, q + h * dq) - jacobian(d, q - h * dq)) / (2 * h)
        np.testing.assert_allclose(jacobian_dot(d, q, dq), ref, rtol=0, atol=1e-8)


def test_determinant_is_minus_d3_rho():
    rng = np.random.default_rng(13)
    for _ in range(20):
        d, q, _, _ = samples(rng, 500, margin=0.0)
        np.testing.assert_allclose(
            np.linalg.det(jacobian(d, q)), -q[:, 2] * rho_spec(d, q), rtol=1e-10, atol=1e-14
        )


def test_forward_velocity_and_acceleration_against_differences_of_the_motion():
    """x(t) = f(q + t dq + t^2/2 ddq): xdot(0) = J dq, xddot(0) = Jdot dq + J ddq."""
    rng = np.random.default_rng(14)
    h = 1e-4
    for _ in range(20):
        d, q, dq, ddq = samples(rng, 500)

        def x_of(t, d=d, q=q, dq=dq, ddq=ddq):
            return forward(d, q + t * dq + 0.5 * t * t * ddq)

        hv = 1e-5
        vel = (x_of(hv) - x_of(-hv)) / (2 * hv)
        acc = (x_of(h) - 2 * x_of(0.0) + x_of(-h)) / h**2
        np.testing.assert_allclose(task_velocity(d, q, dq), vel, rtol=0, atol=1e-8)
        np.testing.assert_allclose(task_acceleration(d, q, dq, ddq), acc, rtol=0, atol=1e-5)
        np.testing.assert_allclose(
            task_velocity(d, q, dq), np.einsum("nij,nj->ni", jacobian(d, q), dq), atol=1e-14
        )


def test_inverse_maps_undo_the_forward_maps():
    rng = np.random.default_rng(15)
    total = 0
    for _ in range(20):
        d, q, dq, ddq = samples(rng, 500)
        dx = task_velocity(d, q, dq)
        ddx = task_acceleration(d, q, dq, ddq)
        # tolerances scale with the condition number; margins >= 0.02 m keep it modest
        np.testing.assert_allclose(joint_velocity(d, q, dx), dq, rtol=0, atol=1e-9)
        np.testing.assert_allclose(joint_acceleration(d, q, dq, dx, ddx), ddq, rtol=0, atol=1e-8)
        np.testing.assert_allclose(joint_acceleration(d, q, None, dx, ddx), ddq, rtol=0, atol=1e-8)
        total += len(q)
    assert total >= 10_000


def test_joint_velocity_solves_the_linear_system():
    rng = np.random.default_rng(16)
    d, q, _, _ = samples(rng, 300)
    dx = rng.normal(size=q.shape)
    ref = np.linalg.solve(jacobian(d, q), dx[..., None])[..., 0]
    np.testing.assert_allclose(joint_velocity(d, q, dx), ref, rtol=1e-9, atol=1e-9)


@settings(max_examples=100, deadline=None, derandomize=True)
@given(
    q=st.tuples(st.floats(-20, 20), st.floats(-20, 20), st.floats(0.05, 1.0), st.floats(-20, 20)),
    dq=st.tuples(*[st.floats(-3, 3)] * 4),
    ddq=st.tuples(*[st.floats(-3, 3)] * 4),
)
def test_property_maps_round_trip_on_default_design(q, dq, ddq):
    m = Manipulator.default()
    q, dq, ddq = np.array(q), np.array(dq), np.array(ddq)
    if abs(rho_spec(m.design, q)) < 0.02:
        return
    dx = m.task_velocity(q, dq)
    ddx = m.task_acceleration(q, dq, ddq)
    np.testing.assert_allclose(m.joint_velocity(q, dx), dq, rtol=0, atol=1e-9)
    np.testing.assert_allclose(m.joint_acceleration(q, dq, dx, ddx), ddq, rtol=0, atol=1e-8)
    np.testing.assert_allclose(m.jacobian_dot(q, dq), jacobian_dot(m.design, q, dq))
    np.testing.assert_allclose(m.jacobian(q), jacobian(m.design, q))


@pytest.mark.parametrize("shape", [(), (6,), (2, 3, 4)])
def test_batch_equals_loop(shape):
    rng = np.random.default_rng(17)
    n = int(np.prod(shape, dtype=int))
    d, q, dq, ddq = samples(rng, n + 10)
    q, dq, ddq = (a[:n].reshape(shape + (4,)) for a in (q, dq, ddq))
    dx = task_velocity(d, q, dq)
    out = {
        "J": jacobian(d, q),
        "Jd": jacobian_dot(d, q, dq),
        "dx": dx,
        "ddx": task_acceleration(d, q, dq, ddq),
        "dq": joint_velocity(d, q, dx),
        "ddq": joint_acceleration(d, q, dq, dx, ddq),
    }
    assert out["J"].shape == shape + (4, 4) and out["dx"].shape == shape + (4,)
    for idx in np.ndindex(*shape):
        single = {
            "J": jacobian(d, q[idx]),
            "Jd": jacobian_dot(d, q[idx], dq[idx]),
            "dx": task_velocity(d, q[idx], dq[idx]),
            "ddx": task_acceleration(d, q[idx], dq[idx], ddq[idx]),
            "dq": joint_velocity(d, q[idx], dx[idx]),
            "ddq": joint_acceleration(d, q[idx], dq[idx], dx[idx], ddq[idx]),
        }
        for key, value in single.items():
            np.testing.assert_allclose(out[key][idx], value, rtol=1e-14, atol=1e-14, err_msg=key)


def test_rates_broadcast_a_single_configuration_against_many_velocities():
    rng = np.random.default_rng(18)
    d, q, dq, _ = samples(rng, 5)
    dx = task_velocity(d, q[0], dq)
    assert dx.shape == (len(dq), 4)
    np.testing.assert_allclose(dx, task_velocity(d, np.broadcast_to(q[0], dq.shape), dq))


def test_singular_configurations_refuse_the_inverse_maps():
    d = Design()
    q = np.array([[0.0, math.pi, 0.3, 0.0], [0.0, math.pi, 0.0, 0.0]])
    with pytest.raises(
        SingularityError, match=r"q\[1\] = .* type 2 \(\|d3\| = 0 m\).*not invertible"
    ):
        joint_velocity(d, q, np.ones((2, 4)))
    g = math.pi / 2.0  # rho = a1 + d3 sin(t2) + 0.15 cos(g) = 0 at t2 = pi/2 with d3 = -a1
    q1 = np.array([0.0, math.pi / 2.0, -0.45, g - math.pi / 2.0])
    with pytest.raises(SingularityError, match=r"q = .* type 1 \(\|rho\| = "):
        joint_acceleration(d, q1, np.zeros(4), None, np.zeros(4))
    with pytest.raises(InputError, match=r"give dq or dx \(both are None\)"):
        joint_acceleration(d, q[0], None, None, np.zeros(4))


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda d: jacobian(d, [0, 0, 0]), r"q: must have shape \(\.\.\., 4\)"),
        (lambda d: jacobian_dot(d, [0, 1, 0.3, 0], [0, 0, np.nan, 0]), r"dq = .*d3 is nan"),
        (
            lambda d: task_velocity(d, np.zeros((3, 4)), np.zeros((2, 4))),
            r"dq: must broadcast against q of shape \(3, 4\), got shape \(2, 4\)",
        ),
        (lambda d: task_acceleration(d, [0, 1, 0.3, 0], [0] * 4, [0] * 5), r"ddq: must have shape"),
        (lambda d: joint_velocity(d, [0, 1, 0.3, 0], [0, 0, 0, np.inf]), r"dx = .*phi is inf"),
        (
            lambda d: joint_velocity(d, [0, 1, 0.3, 0], [0] * 4, singular_tol=float("nan")),
            r"singular_tol = nan: must be a finite number",
        ),
        (lambda d: joint_acceleration(d, [0, 1, 0.3, 0], [0] * 4, None, [1]), r"ddx: must have"),
    ],
)
def test_bad_input_messages(call, match):
    with pytest.raises(InputError, match=match):
        call(Design())
