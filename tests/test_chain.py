"""The manipulator's transform chain: the frames and points behind the URDF and the pictures.

References are the closed-form direct model (the end of the chain is the transducer point) and
the design's link lengths (the distances between consecutive points).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pipescan.errors import InputError
from pipescan.kinematics import Manipulator
from pipescan.kinematics.chain import chain_transforms, link_points
from pipescan.kinematics.design import Design


def _random_q(rng: np.random.Generator, limits, n: int) -> np.ndarray:
    lo, hi = np.asarray(limits.position_min), np.asarray(limits.position_max)
    return rng.uniform(lo, hi, size=(n, 4))


def test_link_points_end_at_forward_and_batch_equals_loop():
    m = Manipulator.default()
    rng = np.random.default_rng(7)
    qs = _random_q(rng, m.limits, 24).reshape(2, 3, 4, 4)
    pts = link_points(m.design, qs)
    assert pts.shape == (2, 3, 4, 6, 3)
    np.testing.assert_allclose(pts[..., -1, :], m.forward(qs)[..., :3], rtol=0, atol=1e-12)
    # joint 2 sits at radius a1 in the base plane, the wrist d3 further along the slide
    np.testing.assert_allclose(np.linalg.norm(pts[..., 1, :], axis=-1), m.design.a1, atol=1e-12)
    np.testing.assert_allclose(
        np.linalg.norm(pts[..., 2, :] - pts[..., 1, :], axis=-1), qs[..., 2], atol=1e-12
    )
    flat = qs.reshape(-1, 4)
    loop = np.stack([link_points(m.design, q) for q in flat])
    np.testing.assert_array_equal(loop.reshape(pts.shape), pts)
    assert link_points(m.design, flat[0]).shape == (6, 3)
    assert link_points(m.design, flat[:1]).shape == (1, 6, 3)
    frames = chain_transforms(m.design, flat[0])
    np.testing.assert_allclose(frames[-1, :3, :3].T @ frames[-1, :3, :3], np.eye(3), atol=1e-14)


@pytest.mark.parametrize(
    ("q", "match"),
    [
        (np.zeros(3), r"q: must have shape \(\.\.\., 4\)"),
        (np.zeros((2, 5)), r"q: must have shape"),
        (5.0, r"q: must have shape"),
        (
            np.array([0.0, np.nan, 0.3, 0.0]),
            r"q = .*: component theta2 is nan; every value must be finite",
        ),
    ],
)
def test_bad_q(q, match):
    with pytest.raises(InputError, match=match):
        link_points(Manipulator.default().design, q)



@settings(max_examples=80, deadline=None, derandomize=True)
@given(
    q=st.lists(st.floats(-7.0, 7.0), min_size=4, max_size=4),
    offsets=st.lists(st.floats(-0.3, 0.3), min_size=4, max_size=4),
    phik=st.floats(-3.0, 3.0),
)
def test_link_points_follow_the_chain_geometry(q, offsets, phik):
    xk, yk, zk, a4 = offsets
    design = Design(a1=0.45, a4=abs(a4) + 0.01, xk=xk, yk=yk, zk=zk, phik=phik)
    qa = np.array(q)
    p = link_points(design, qa)
    seg = np.linalg.norm(np.diff(p, axis=0), axis=1)
    # the links have the design's lengths: a1, |d3|, |a4 + xk|, |zk|, |yk|
    expected = [design.a1, abs(qa[2]), abs(design.a4 + xk), abs(zk), abs(yk)]
    np.testing.assert_allclose(seg, expected, rtol=0, atol=1e-12)
    assert p[0].tolist() == [0.0, 0.0, 0.0] and abs(p[1, 2]) < 1e-15  # joint 2 in the base plane
    # the zk offset runs along the joint-2 axis Rz(theta1) y0, out of the arm plane
    y_axis = np.array([-np.sin(qa[0]), np.cos(qa[0]), 0.0])
    np.testing.assert_allclose(p[4] - p[3], zk * y_axis, atol=1e-12)
    forward = Manipulator(design, Manipulator.default().limits).forward(qa)
    np.testing.assert_allclose(p[-1], forward[:3], atol=1e-12)
