"""Geometric model: parameters, direct and inverse models, branches, angle wrapping, batches.

Reference values come from an independent derivation: the homogeneous-transform chain
``Rz(theta1) Tx(a1) Ry(theta2) Tz(d3) Ry(theta4) Tx(a4 + xk) Ty(zk) Tz(-yk) Ry(phik)`` of the
model (``docs/kinematics.md``), evaluated with 4x4 matrices.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pipescan.errors import InputError, SingularityError, UnreachableError
from pipescan.kinematics.design import BRANCHES, DEFAULT_HOME, Design, JointLimits
from pipescan.kinematics.forward import forward, transducer_axis
from pipescan.kinematics.inverse import (
    OnError,
    arm_azimuth,
    inverse,
    inverse_all,
    inverse_path,
    wrap_angle,
)
from pipescan.kinematics.manipulator import Manipulator

TWO_PI = 2.0 * math.pi


# ------------------------------------------------------------------------------------------
# independent reference: the transform chain
# ------------------------------------------------------------------------------------------
def _rz(a: np.ndarray) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    m = np.zeros(np.shape(a) + (4, 4))
    m[..., 0, 0], m[..., 0, 1], m[..., 1, 0], m[..., 1, 1] = c, -s, s, c
    m[..., 2, 2] = m[..., 3, 3] = 1.0
    return m


def _ry(a: np.ndarray) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    m = np.zeros(np.shape(a) + (4, 4))
    m[..., 0, 0], m[..., 0, 2], m[..., 2, 0], m[..., 2, 2] = c, s, -s, c
    m[..., 1, 1] = m[..., 3, 3] = 1.0
    return m


def _t(x: float = 0.0, y: float = 0.0, z: np.ndarray | float = 0.0) -> np.ndarray:
    z = np.asarray(z, dtype=float)
    m = np.broadcast_to(np.eye(4), z.shape + (4, 4)).copy()
    m[..., 0, 3], m[..., 1, 3], m[..., 2, 3] = x, y, z
    return m


def chain_pose(d: Design, q: np.ndarray) -> np.ndarray:
    """Transducer frame ``(..., 4, 4)`` from the transform chain."""
    q = np.asarray(q, dtype=float)
    t1, t2, d3, t4 = np.moveaxis(q, -1, 0)
    return (
        _rz(t1)
        @ _t(x=d.a1)
        @ _ry(t2)
        @ _t(z=d3)
        @ _ry(t4)
        @ _t(x=d.a4 + d.xk)
        @ _t(y=d.zk)
        @ _t(z=-d.yk)
        @ _ry(np.full(t1.shape, d.phik))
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


def rho_of(d: Design, q: np.ndarray) -> np.ndarray:
    """``rho`` from the model's (u, w) form, independent of the package."""
    t2, d3, t4 = q[..., 1], q[..., 2], q[..., 3]
    u = (d.xk + d.a4) * np.cos(t4) - d.yk * np.sin(t4)
    w = d3 - d.yk * np.cos(t4) - (d.xk + d.a4) * np.sin(t4)
    return d.a1 + w * np.sin(t2) + u * np.cos(t2)


def random_q(rng: np.random.Generator, n: int, turns: float = 3.0) -> np.ndarray:
    q = rng.uniform(-turns * math.pi, turns * math.pi, size=(n, 4))
    q[:, 2] = rng.uniform(-1.0, 1.0, size=n)
    return q


def random_poses(rng: np.random.Generator, d: Design, n: int) -> np.ndarray:
    """Reachable poses: radius outside the type-1 cylinder, random height and pitch."""
    r = abs(d.zk) + rng.uniform(1e-3, 1.2, size=n)
    az = rng.uniform(-math.pi, math.pi, size=n)
    return np.column_stack(
        [
            r * np.cos(az),
            r * np.sin(az),
            rng.uniform(-1.2, 1.2, size=n),
            rng.uniform(-3 * math.pi, 3 * math.pi, size=n),
        ]
    )


def assert_same_pose(x: np.ndarray, ref: np.ndarray, atol: float = 1e-12) -> None:
    np.testing.assert_allclose(x[..., :3], ref[..., :3], rtol=0, atol=atol)
    np.testing.assert_allclose(wrap_angle(x[..., 3] - ref[..., 3]), 0.0, rtol=0, atol=atol)


# ------------------------------------------------------------------------------------------
# parameters
# ------------------------------------------------------------------------------------------
def test_default_manipulator_matches_documented_values():
    m = Manipulator.default()
    assert m.design == Design(0.45, 0.10, 0.05, 0.0, 0.02, 0.0)
    assert m.limits.position_min == (-7.0, 1.2, 0.05, -2.6)
    assert m.limits.position_max == (7.0, 5.1, 0.95, 2.6)
    assert m.limits.velocity == (0.6, 1.0, 0.25, 1.5)
    assert m.limits.acceleration == (1.5, 3.0, 0.6, 4.0)
    assert m.limits.jerk == (8.0, 15.0, 3.0, 20.0)
    assert all(isinstance(v, float) for v in m.design.as_dict().values())
    assert m.limits.as_dict()["velocity"] == [0.6, 1.0, 0.25, 1.5]
    lo, hi = np.array(m.limits.position_min), np.array(m.limits.position_max)
    assert np.all((lo <= DEFAULT_HOME) & (np.array(DEFAULT_HOME) <= hi))


def test_parameters_are_frozen():
    m = Manipulator.default()
    with pytest.raises(AttributeError):
        m.design.a1 = 1.0  # type: ignore[misc]
    with pytest.raises(AttributeError):
        m.limits = JointLimits()  # type: ignore[misc]


def test_limits_accept_arrays_and_store_tuples():
    lim = JointLimits(velocity=np.array([1, 2, 3, 4]))
    assert lim.velocity == (1.0, 2.0, 3.0, 4.0)
    assert hash(lim) == hash(JointLimits(velocity=(1.0, 2.0, 3.0, 4.0)))


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"a1": float("nan")}, r"Design\.a1 = nan: must be a finite number"),
        ({"zk": float("inf")}, r"Design\.zk = inf: must be a finite number"),
        ({"a4": "long"}, r"Design\.a4 = 'long': must be a number"),
        ({"phik": True}, r"Design\.phik = True: must be a number"),
    ],
)
def test_design_rejects_bad_fields(kwargs, match):
    with pytest.raises(InputError, match=match):
        Design(**kwargs)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"velocity": (0.6, 1.0, -1, 1.5)}, r"JointLimits\.velocity\[2\] = -1: must be > 0"),
        ({"jerk": (0.0, 1, 1, 1)}, r"JointLimits\.jerk\[0\] = 0\.0: must be > 0"),
        ({"acceleration": (1, 1, 1, float("inf"))}, r"JointLimits\.acceleration\[3\] = inf"),
        (
            {"velocity": (1, 1, 1)},
            r"JointLimits\.velocity = .*must be a list of 4 joint values.*got 3",
        ),
        ({"velocity": 3.0}, r"JointLimits\.velocity = 3\.0: must be a list of 4 joint values"),
        ({"position_min": (0, 0, "a", 0)}, r"JointLimits\.position_min\[2\] = 'a'"),
        (
            {"position_min": (-1, 5.1, 0, -1)},
            r"JointLimits\.position_min\[1\] = 5\.1: must be < position_max\[1\] = 5\.1",
        ),
    ],
)
def test_limits_reject_bad_values(kwargs, match):
    with pytest.raises(InputError, match=match):
        JointLimits(**kwargs)


def test_manipulator_rejects_wrong_types():
    with pytest.raises(InputError, match=r"design = 'x': must be a Design"):
        Manipulator("x", JointLimits())  # type: ignore[arg-type]
    with pytest.raises(InputError, match=r"limits = 1: must be a JointLimits"):
        Manipulator(Design(), 1)  # type: ignore[arg-type]


# ------------------------------------------------------------------------------------------
# direct model against the transform chain
# ------------------------------------------------------------------------------------------
def test_forward_matches_transform_chain_on_random_designs():
    rng = np.random.default_rng(20261213)
    for _ in range(40):
        d = random_design(rng)
        q = random_q(rng, 300)
        x = forward(d, q)
        frame = chain_pose(d, q)
        np.testing.assert_allclose(x[:, :3], frame[:, :3, 3], rtol=0, atol=1e-13)
        # the frame's rotation is Rz(theta1) Ry(phi)
        rot = _rz(q[:, 0]) @ _ry(x[:, 3])
        np.testing.assert_allclose(rot[:, :3, :3], frame[:, :3, :3], rtol=0, atol=1e-13)
        np.testing.assert_allclose(transducer_axis(d, q), frame[:, :3, 0], rtol=0, atol=1e-13)
        np.testing.assert_allclose(x[:, 3], q[:, 1] + q[:, 3] + d.phik, rtol=0, atol=1e-15)


def test_forward_by_hand():
    # theta2 = pi: d3 straight down; rho = a1 - (xk + a4); phi = pi (axis radially inward)
    x = Manipulator.default().forward([0.0, math.pi, 0.30, 0.0])
    np.testing.assert_allclose(x, [0.45 - 0.15, 0.02, -0.30, math.pi], atol=1e-15)


def test_forward_home_by_hand():
    # home (0, pi - 0.2, 0.30, 0.2): the slide leans out by 0.2 rad, the end link stays
    # horizontal (g = pi), so rho = a1 + d3 sin(0.2) - (xk + a4) and Z = -d3 cos(0.2)
    assert DEFAULT_HOME == (0.0, math.pi - 0.2, 0.30, 0.2)
    x = Manipulator.default().forward(DEFAULT_HOME)
    rho = 0.45 + 0.30 * math.sin(0.2) - 0.15
    np.testing.assert_allclose(x, [rho, 0.02, -0.30 * math.cos(0.2), math.pi], atol=1e-15)
    assert math.hypot(x[0], x[1]) - 0.30 > 0.05  # parked clear of the default pipe


# ------------------------------------------------------------------------------------------
# inverse model: round trips over random designs (>= 1e4 samples each)
# ------------------------------------------------------------------------------------------
def test_fk_of_ik_is_identity_for_every_branch():
    rng = np.random.default_rng(1)
    total = 0
    for _ in range(50):
        d = random_design(rng)
        x = random_poses(rng, d, 250)
        for branch in BRANCHES:
            q = inverse(d, x, branch=branch)
            assert_same_pose(forward(d, q), x)
            assert np.all(np.sign(q[:, 2]) == branch[1])
            assert np.all(np.sign(rho_of(d, q)) == branch[0])
            assert np.all(np.abs(q[:, [0, 1, 3]]) <= math.pi + 1e-15)
        total += len(x)
    assert total >= 10_000


def test_inverse_all_lists_the_four_branches_in_order():
    rng = np.random.default_rng(2)
    d = random_design(rng)
    x = random_poses(rng, d, 4)  # 4 poses: near (4, 4) must not align with the branch axis
    qa = inverse_all(d, x)
    assert qa.shape == (4, 4, 4)
    ref = rng.uniform(-20, 20, size=(4, 4))
    qn = inverse_all(d, x, near=ref)
    for k, branch in enumerate(BRANCHES):
        np.testing.assert_array_equal(qa[:, k], inverse(d, x, branch=branch))
        np.testing.assert_allclose(qn[:, k], inverse(d, x, branch=branch, near=ref), atol=1e-15)


def _matching_branch_samples(rng, d, n, margin=1e-3):
    q = random_q(rng, n)
    keep = (np.abs(q[:, 2]) > margin) & (np.abs(rho_of(d, q)) > margin)
    return q[keep]


def test_ik_of_fk_recovers_q_on_matching_branch():
    rng = np.random.default_rng(3)
    total = 0
    for _ in range(50):
        d = random_design(rng)
        q = _matching_branch_samples(rng, d, 250)
        x = forward(d, q)
        sv, sd = np.sign(rho_of(d, q)), np.sign(q[:, 2])
        for branch in BRANCHES:
            sel = (sv == branch[0]) & (sd == branch[1])
            qi = inverse(d, x[sel], branch=branch)
            dq = qi - q[sel]
            np.testing.assert_allclose(dq[:, 2], 0.0, atol=1e-10)
            np.testing.assert_allclose(wrap_angle(dq[:, [0, 1, 3]]), 0.0, atol=1e-9)
            # with near = q the angles come back exactly, not only modulo 2 pi
            qn = inverse(d, x[sel], branch=branch, near=q[sel])
            np.testing.assert_allclose(qn, q[sel], rtol=0, atol=1e-9)
        total += len(q)
    assert total >= 10_000


def test_near_picks_the_nearest_two_pi_equivalent_and_broadcasts():
    rng = np.random.default_rng(4)
    d = random_design(rng)
    x = random_poses(rng, d, 500)
    q = inverse(d, x)
    k = rng.integers(-3, 4, size=(500, 4)).astype(float)
    k[:, 2] = 0.0
    offset = rng.uniform(-3.0, 3.0, size=(500, 4))  # less than pi away
    qn = inverse(d, x, near=q + TWO_PI * k + offset)
    np.testing.assert_allclose(qn, q + TWO_PI * k, rtol=0, atol=1e-12)
    # one reference for the whole batch
    ref = np.array([10.0, -20.0, 5.0, 30.0])
    qb = inverse(d, x, near=ref)
    assert np.all(np.abs(qb[:, [0, 1, 3]] - ref[[0, 1, 3]]) <= math.pi + 1e-12)
    np.testing.assert_allclose(qb[:, 2], q[:, 2])
    assert_same_pose(forward(d, qb), x)


def test_inverse_without_near_folds_angles_and_keeps_phi_modulo_two_pi():
    d = Design()
    x = np.array([0.5, 0.1, -0.4, 7.0 * math.pi + 0.3])  # phi over several turns
    q = inverse(d, x)
    assert np.all(np.abs(q[[0, 1, 3]]) <= math.pi)
    assert_same_pose(forward(d, q), x)


# ------------------------------------------------------------------------------------------
# inverse_path: continuous angles over many turns
# ------------------------------------------------------------------------------------------
def _turning_path(n: int = 4000) -> np.ndarray:
    t = np.linspace(0.0, 1.0, n)
    return np.column_stack(
        [
            -1.0 + 5.0 * TWO_PI * t,  # five turns of theta1
            math.pi + 0.4 * np.sin(9.0 * t),  # theta2 oscillates across +-pi
            0.3 + 0.2 * np.sin(5.0 * t),
            0.5 * np.sin(7.0 * t) - 3.0 * TWO_PI * t,  # theta4 turns too
        ]
    )


def test_inverse_path_is_continuous_over_several_turns():
    d = Design(a1=0.45, a4=0.1, xk=0.05, yk=0.01, zk=0.02, phik=0.2)
    q = _turning_path()
    x = forward(d, q)  # phi continuous (unwrapped over three turns)
    for start in (q[0], q[0] + np.array([0.5, -0.5, 9.0, 0.5])):
        qp = inverse_path(d, x, start=start)
        np.testing.assert_allclose(qp, q, rtol=0, atol=1e-11)
        np.testing.assert_allclose(qp[:, 1] + qp[:, 3] + d.phik, x[:, 3], rtol=0, atol=1e-12)
    # start whole turns away: the whole path shifts by those turns
    shift = TWO_PI * np.array([2.0, -1.0, 0.0, 1.0])
    np.testing.assert_allclose(inverse_path(d, x, start=q[0] + shift), q + shift, atol=1e-10)


def test_inverse_path_with_wrapped_phi_and_no_start():
    d = Design(zk=-0.03, yk=0.02)
    q = _turning_path()
    x = forward(d, q)
    xw = x.copy()
    xw[:, 3] = wrap_angle(x[:, 3])  # phi given folded: jumps of 2 pi
    qp = inverse_path(d, xw)
    assert np.all(np.abs(np.diff(qp[:, [0, 1, 3]], axis=0)) < 0.1)  # no 2 pi jumps
    assert np.all(np.abs(qp[0, [0, 1]]) <= math.pi)
    assert_same_pose(forward(d, qp), x)
    # each angle differs from the truth by one constant multiple of 2 pi
    diff = qp - q
    np.testing.assert_allclose(diff[:, 2], 0.0, atol=1e-11)
    for j in (0, 1, 3):
        k = np.round(diff[0, j] / TWO_PI)
        np.testing.assert_allclose(diff[:, j], TWO_PI * k, atol=1e-10)
    # without start, theta2 + theta4 + phik is the unwrapped phi
    qu = inverse_path(d, x)
    np.testing.assert_allclose(qu[:, 1] + qu[:, 3] + d.phik, x[:, 3], atol=1e-12)


def test_inverse_path_bad_input():
    d = Design()
    x = forward(d, _turning_path(10))
    with pytest.raises(
        InputError, match=r"x: must have shape \(n, 4\) for a path, got shape \(4,\)"
    ):
        inverse_path(d, x[0])
    with pytest.raises(InputError, match=r"start: must have shape \(4,\), got shape \(2, 4\)"):
        inverse_path(d, x, start=np.zeros((2, 4)))
    bad = x.copy()
    bad[6, :2] = 0.0
    with pytest.raises(UnreachableError, match=r"x\[6\] = .* is unreachable"):
        inverse_path(d, bad)
    assert inverse_path(d, np.zeros((0, 4))).shape == (0, 4)


# ------------------------------------------------------------------------------------------
# hypothesis properties
# ------------------------------------------------------------------------------------------
_len = st.floats(0.05, 1.0)
_off = st.floats(-0.2, 0.2)
designs = st.builds(
    Design,
    a1=_len,
    a4=_len,
    xk=_off,
    yk=_off,
    zk=_off,
    phik=st.floats(-math.pi, math.pi),
)


@settings(max_examples=150, deadline=None, derandomize=True)
@given(
    d=designs,
    r_extra=st.floats(1e-3, 1.5),
    az=st.floats(-10.0, 10.0),
    z=st.floats(-1.5, 1.5),
    phi=st.floats(-20.0, 20.0),
    branch=st.sampled_from(BRANCHES),
)
def test_property_fk_of_ik(d, r_extra, az, z, phi, branch):
    r = abs(d.zk) + r_extra
    x = np.array([r * math.cos(az), r * math.sin(az), z, phi])
    q, ok = inverse(d, x, branch=branch, on_error="mask")
    if ok:  # (d3 may land exactly on 0 by chance: then it is masked)
        assert_same_pose(forward(d, q), x, atol=1e-11)


@settings(max_examples=150, deadline=None, derandomize=True)
@given(
    d=designs,
    q=st.tuples(
        st.floats(-30.0, 30.0),
        st.floats(-30.0, 30.0),
        st.floats(-1.0, 1.0).filter(lambda v: abs(v) > 1e-2),
        st.floats(-30.0, 30.0),
    ),
)
def test_property_ik_of_fk_with_near(d, q):
    q = np.array(q)
    rho = float(rho_of(d, q))
    if abs(rho) < 1e-2:
        return
    branch = (1 if rho > 0 else -1, 1 if q[2] > 0 else -1)
    qi = inverse(d, forward(d, q), branch=branch, near=q)
    np.testing.assert_allclose(qi, q, rtol=0, atol=1e-9)


# ------------------------------------------------------------------------------------------
# batches: one call == a loop over single inputs
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("shape", [(), (7,), (2, 3, 5)])
def test_batch_equals_loop(shape):
    rng = np.random.default_rng(5)
    d = random_design(rng)
    n = int(np.prod(shape, dtype=int))
    q = _matching_branch_samples(rng, d, 10 * n + 40)[:n].reshape(shape + (4,))
    x = forward(d, q)
    q_inv = inverse(d, x, branch=(1, -1))
    q_all = inverse_all(d, x)
    axis = transducer_axis(d, q)
    az = arm_azimuth(d, x[..., :3])
    assert x.shape == q.shape and q_inv.shape == q.shape and q_all.shape == shape + (4, 4)
    assert axis.shape == shape + (3,) and az.shape == shape
    for idx in np.ndindex(*shape):
        np.testing.assert_allclose(x[idx], forward(d, q[idx]), rtol=1e-15, atol=1e-15)
        np.testing.assert_allclose(q_inv[idx], inverse(d, x[idx], branch=(1, -1)), atol=1e-15)
        np.testing.assert_allclose(q_all[idx], inverse_all(d, x[idx]), atol=1e-15)
        np.testing.assert_allclose(axis[idx], transducer_axis(d, q[idx]), atol=1e-15)
        np.testing.assert_allclose(az[idx], arm_azimuth(d, x[idx][:3]), atol=1e-15)


def test_methods_delegate_to_functions():
    m = Manipulator(Design(zk=-0.01), JointLimits())
    x = m.forward(DEFAULT_HOME)
    np.testing.assert_array_equal(x, forward(m.design, DEFAULT_HOME))
    np.testing.assert_array_equal(m.inverse(x), inverse(m.design, x))
    np.testing.assert_array_equal(m.inverse_all(x), inverse_all(m.design, x))
    np.testing.assert_allclose(m.transducer_axis(DEFAULT_HOME), [-1.0, 0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(m.inverse(x, near=DEFAULT_HOME), DEFAULT_HOME, atol=1e-14)
    xs = np.stack([x, x])
    np.testing.assert_array_equal(m.inverse_path(xs), inverse_path(m.design, xs))


def test_arm_azimuth_is_the_inverse_models_theta1():
    rng = np.random.default_rng(6)
    d = random_design(rng)
    x = random_poses(rng, d, 300)
    for sv in (1, -1):
        np.testing.assert_array_equal(
            arm_azimuth(d, x[:, :3], sv=sv), inverse(d, x, branch=(sv, 1))[:, 0]
        )
    # the transducer point lies at offset zk from the arm plane at that azimuth
    t1 = arm_azimuth(d, x[:, :3])
    off = -np.sin(t1) * x[:, 0] + np.cos(t1) * x[:, 1]
    np.testing.assert_allclose(off, d.zk, atol=1e-13)


# ------------------------------------------------------------------------------------------
# errors: unreachable, singular, malformed
# ------------------------------------------------------------------------------------------
def _singular_configs(d: Design) -> dict[str, np.ndarray]:
    """A type-1 and a type-2 configuration, constructed by hand."""
    t2, t4 = 2.5, 0.4
    g = t2 + t4
    d3 = -(d.a1 + (d.xk + d.a4) * math.cos(g) - d.yk * math.sin(g)) / math.sin(t2)  # eq. 15
    return {"type 1": np.array([0.3, t2, d3, t4]), "type 2": np.array([0.3, t2, 0.0, t4])}


def test_unreachable_and_singular_poses_raise_naming_the_sample():
    d = Design(a1=0.45, a4=0.1, xk=0.05, yk=0.01, zk=0.02)
    x = forward(d, np.tile(DEFAULT_HOME, (5, 1)))
    sing = _singular_configs(d)
    bad = x.copy()
    bad[3, :2] = [0.01, 0.0]  # inside the cylinder of radius 0.02
    with pytest.raises(
        UnreachableError, match=r"x\[3\] = .* is unreachable: X\^2 \+ Y\^2 = 0\.0001"
    ):
        inverse(d, bad)
    bad = x.copy()
    bad[2] = forward(d, sing["type 1"])
    with pytest.raises(SingularityError, match=r"x\[2\] = .* is singular, type 1 \(\|rho\|"):
        inverse(d, bad)
    bad = x.copy()
    bad[4] = forward(d, sing["type 2"])
    with pytest.raises(
        SingularityError, match=r"x\[4\] = .* singular, type 2 on branch .*\(\|d3\| = "
    ):
        inverse(d, bad)
    with pytest.raises(SingularityError, match=r"x\[0, 1\] = .*type 2"):
        inverse_all(d, bad[3:].reshape(1, 2, 4))


def test_both_types_at_once():
    d = Design(a1=0.1, a4=0.15, xk=0.05, yk=0.0, zk=0.02)  # a4 + xk > a1: rho = 0 at d3 = 0
    g = math.acos(-0.1 / 0.2)
    q = np.array([0.0, 1.0, 0.0, g - 1.0])
    with pytest.raises(SingularityError, match=r"x = .* is singular, both types"):
        inverse(d, forward(d, q))


def test_mask_mode_reports_instead_of_raising():
    d = Design()
    sing = _singular_configs(d)
    x = forward(d, np.stack([np.array(DEFAULT_HOME), sing["type 1"], sing["type 2"]]))
    x = np.vstack([x, [0.0, 0.0, 0.0, 0.0]])  # unreachable
    q, ok = inverse(d, x, on_error="mask")
    np.testing.assert_array_equal(ok, [True, False, False, False])
    assert np.all(np.isnan(q[1:])) and np.all(np.isfinite(q[0]))
    q2, ok2 = inverse(d, x[:1], on_error=OnError.MASK)
    assert ok2.tolist() == [True] and np.all(np.isfinite(q2))
    qa, oka = inverse_all(d, x, on_error="mask")
    assert oka.shape == (4, 4)
    np.testing.assert_array_equal(oka[:, 0], ok)
    np.testing.assert_array_equal(oka[0], True)  # home: regular on every branch
    np.testing.assert_array_equal(oka[2], [False, False, True, True])  # type 2 of sV = +1 only
    np.testing.assert_array_equal(oka[[1, 3]], False)  # type 1 and unreachable: every branch
    assert np.all(np.isnan(qa[oka == False]))  # noqa: E712
    assert np.all(np.isfinite(qa[oka]))
    assert_same_pose(forward(d, qa[2, 2:]), np.stack([x[2], x[2]]))


@pytest.mark.parametrize("which", ["type 1", "type 2"])
@pytest.mark.parametrize("eps", [1e-7, -1e-7])
def test_pose_near_a_variety_is_regular_and_accurate(which, eps):
    d = Design(a1=0.45, a4=0.1, xk=0.05, yk=0.01, zk=0.02, phik=0.1)
    q = _singular_configs(d)[which].copy()
    if which == "type 1":
        q[2] += eps / math.sin(q[1])  # rho = eps
        assert abs(rho_of(d, q) - eps) < 1e-15
    else:
        q[2] = eps
    x = forward(d, q)
    branch = (int(np.sign(rho_of(d, q))), int(np.sign(q[2])))
    qi, ok = inverse(d, x, branch=branch, on_error="mask")
    assert bool(ok)
    assert_same_pose(forward(d, qi), x, atol=1e-12)
    np.testing.assert_allclose(inverse(d, x, branch=branch, near=q), q, rtol=0, atol=1e-8)


def test_task_space_distance_of_1e7_is_regular():
    d = Design(zk=0.02)
    r = 0.02 + 1e-7  # 1e-7 m outside the type-1 cylinder
    x = np.array([r, 0.0, -0.3, 2.0])
    for branch in BRANCHES:
        q = inverse(d, x, branch=branch)
        assert_same_pose(forward(d, q), x, atol=1e-12)


def test_tolerance_is_named_and_adjustable():
    d = Design()
    q = np.array([0.0, math.pi, 1e-6, 0.0])
    x = forward(d, q)
    inverse(d, x)  # regular at the default 1e-9 m
    with pytest.raises(SingularityError, match=r"type 2 .* <= singular_tol = 1e-05 m"):
        inverse(d, x, singular_tol=1e-5)


@pytest.mark.parametrize(
    ("call", "error", "match"),
    [
        (lambda d: forward(d, [1.0, 2.0, 3.0]), InputError, r"q: must have shape \(\.\.\., 4\) "),
        (lambda d: forward(d, 1.0), InputError, r"got shape \(\)"),
        (
            lambda d: forward(d, [[0, 0, 0, 0], [0, 0, np.nan, 0]]),
            InputError,
            r"q\[1\] = .*component d3 is nan; every value must be finite",
        ),
        (
            lambda d: forward(d, np.full((2, 3, 4), np.inf)),
            InputError,
            r"q\[0, 0\] = .*component theta1 is inf",
        ),
        (lambda d: forward(d, [["a", 0, 0, 0]]), InputError, r"q: must be an array of numbers"),
        (lambda d: inverse(d, [0.5, 0, 0, np.nan]), InputError, r"x = .*component phi is nan"),
        (
            lambda d: inverse(d, [0.5, 0, 0, 0], branch=(1, 0)),
            InputError,
            r"branch = \(1, 0\): sV and sd must each be \+1 or -1",
        ),
        (lambda d: inverse(d, [0.5, 0, 0, 0], branch=1), InputError, r"branch = 1: must be a pair"),
        (
            lambda d: inverse(d, [0.5, 0, 0, 0], on_error="ignore"),
            InputError,
            r"on_error = 'ignore': must be 'raise' or 'mask'",
        ),
        (
            lambda d: inverse(d, [0.5, 0, 0, 0], singular_tol=-1.0),
            InputError,
            r"singular_tol = -1\.0: must be a finite number >= 0",
        ),
        (
            lambda d: inverse(d, [[0.5, 0, 0, 0]] * 3, near=np.zeros((2, 4))),
            InputError,
            r"near: must broadcast to the pose shape \(3, 4\), got shape \(2, 4\)",
        ),
        (
            lambda d: inverse(d, [0.5, 0, 0, 0], near=[0, 0]),
            InputError,
            r"near: must have shape \(\.\.\., 4\)",
        ),
        (
            lambda d: arm_azimuth(d, [[0.5, 0, 0], [0.0, 0.001, 0.0]]),
            UnreachableError,
            r"xyz\[1\] = .* is unreachable",
        ),
        (lambda d: arm_azimuth(d, [0.5, 0, 0], sv=0), InputError, r"sv = 0: must be \+1 or -1"),
        (
            lambda d: arm_azimuth(d, [0.5, 0, 0, 0]),
            InputError,
            r"xyz: must have shape \(\.\.\., 3\)",
        ),
    ],
)
def test_bad_input_messages(call, error, match):
    with pytest.raises(error, match=match):
        call(Design())


def test_large_but_finite_values_pass_the_finite_check():
    # the cheap finiteness test sums the array; an overflowing sum must not be mistaken for NaN
    q = np.array([[1e308, 1e308, 0.3, 0.0]])
    assert forward(Design(), q).shape == (1, 4)


@settings(max_examples=40, deadline=None, derandomize=True)
@given(
    d=designs,
    rates=st.tuples(*[st.floats(-6.0, 6.0)] * 3),
    q0=st.tuples(st.floats(-20, 20), st.floats(-20, 20), st.floats(0.2, 0.8), st.floats(-20, 20)),
)
def test_property_inverse_path_recovers_a_smooth_path(d, rates, q0):
    t = np.linspace(0.0, 1.0, 600)
    q = np.column_stack(
        [
            q0[0] + rates[0] * t,
            q0[1] + rates[1] * t,
            q0[2] + 0.1 * np.sin(3.0 * t),
            q0[3] + rates[2] * t,
        ]
    )
    rho = rho_of(d, q)
    if np.min(np.abs(rho)) < 0.05 or np.ptp(np.sign(rho)) > 0:
        return  # the path must stay on one branch, away from type 1
    qp = inverse_path(d, forward(d, q), branch=(int(np.sign(rho[0])), 1), start=q[0])
    np.testing.assert_allclose(qp, q, rtol=0, atol=1e-9)
