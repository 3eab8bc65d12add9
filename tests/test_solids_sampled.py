"""Bodies against solids without closed forms (the elbow's torus, the elbow, a point solid):
the refined bounds against dense sampling of point distances, and a real elbow plan.

A dense sample's minimum is an upper bound of the true minimum, at most the grid's half
diagonal above it (a signed distance is 1-Lipschitz). So a lower bound ``got`` within ``tol``
of the truth satisfies ``got <= dense`` and ``got >= dense - tol - gap``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from pipescan.geometry.solids import (
    DEFAULT_STEP,
    Cylinder,
    HalfSpace,
    Inflated,
    Intersection,
    PointSolid,
    Slab,
    SolidTorus,
)

STEP = DEFAULT_STEP
HALF = np.array([0.02, 0.015, 0.01])  # the default holder box's half sizes [m]
CENTRE = np.array([0.45, 0.0, -0.35])  # the elbow example's bend centre
E1, E2, E3 = np.array([-1.0, 0, 0]), np.array([0, 0, -1.0]), np.array([0, 1.0, 0])
R, r = 0.45, 0.3
TORUS = SolidTorus("elbow", CENTRE, E1, E2, E3, R, r)
ELBOW = Intersection("elbow", (TORUS, HalfSpace("elbow", CENTRE, -E2),
                               HalfSpace("elbow", CENTRE, -E1)))  # fmt: skip


def torus_distance(p):
    """Signed distance from the torus, from the nearest point of its centre circle (written
    apart from the solid's own formula)."""
    q = np.asarray(p) - CENTRE
    flat = q - (q @ E3)[..., None] * E3
    norm = np.linalg.norm(flat, axis=-1, keepdims=True)
    ring = CENTRE + R * flat / np.where(norm > 0, norm, 1.0)
    return np.linalg.norm(np.asarray(p) - ring, axis=-1) - r


def elbow_distance(p):
    """The elbow's point distance: the largest of the torus's and the two end planes'."""
    q = np.asarray(p) - CENTRE
    return np.maximum(torus_distance(p), np.maximum(-(q @ E2), -(q @ E1)))


def face_grid(half, spacing):
    """Points on a box's faces (local frame) no more than ``spacing`` apart, and the grid's
    largest distance from a face point to its nearest grid point."""
    counts = [int(math.ceil(2 * h / spacing)) + 1 for h in half]
    pts, gap = [], 0.0
    for a in range(3):
        i, j = [k for k in range(3) if k != a]
        u, v = np.meshgrid(np.linspace(-half[i], half[i], counts[i]),
                           np.linspace(-half[j], half[j], counts[j]), indexing="ij")  # fmt: skip
        gap = max(gap, 0.5 * math.hypot(2 * half[i] / (counts[i] - 1),
                                        2 * half[j] / (counts[j] - 1)))  # fmt: skip
        for s in (-1.0, 1.0):
            p = np.zeros(u.shape + (3,))
            p[..., a], p[..., i], p[..., j] = s * half[a], u, v
            pts.append(p.reshape(-1, 3))
    return np.concatenate(pts), gap


def dense_box(f, centre, axes, half, spacing=0.0005):
    local, gap = face_grid(half, spacing)
    return np.array([f(c + local @ ax).min() for c, ax in zip(centre, axes, strict=True)]), gap


def dense_segment(f, a, b, n=20001):
    t = np.linspace(0.0, 1.0, n)[:, None]
    ref = np.array([f(p + t * (q - p)).min() for p, q in zip(a, b, strict=True)])
    return ref, 0.5 * np.linalg.norm(b - a, axis=-1) / (n - 1)


def near_surface(rng, n, offset, theta=(-0.3, 1.9)):
    """Points ``offset`` (a range) off the torus's surface at random bend angles and azimuths,
    and random box axes."""
    t, a = rng.uniform(*theta, n), rng.uniform(0, 2 * np.pi, n)
    radial = np.cos(t)[:, None] * E1 + np.sin(t)[:, None] * E2
    normal = np.cos(a)[:, None] * radial + np.sin(a)[:, None] * E3
    p = CENTRE + R * radial + (r + rng.uniform(*offset, n))[:, None] * normal
    axes = Rotation.random(n, random_state=rng.integers(1 << 31)).as_matrix()
    return p, np.swapaxes(axes, 1, 2)


def test_the_reference_distances_are_the_solids_point_distances():
    p = np.random.default_rng(0).uniform(-1, 1, (1000, 3))
    np.testing.assert_allclose(torus_distance(p), TORUS.distance(p), atol=1e-12)
    np.testing.assert_allclose(elbow_distance(p), ELBOW.distance(p), atol=1e-12)


# --- boxes -----------------------------------------------------------------------------------
@pytest.mark.parametrize("offset", [(-0.01, 0.0), (0.0, 0.06)])
def test_box_against_the_torus_is_a_lower_bound_within_a_quarter_step(offset):
    """Holder boxes near the surface, inside and out: never above the dense minimum, at most
    ``step / 4`` below the truth (the torus is bounded to second order off its core)."""
    c, axes = near_surface(np.random.default_rng(1 + int(offset[1] > 0)), 150, offset)
    got = TORUS.box_distance(c, axes, HALF)
    ref, gap = dense_box(torus_distance, c, axes, HALF)
    assert np.all(got <= ref + 1e-12)
    assert np.all(got >= ref - STEP / 4 - gap), float((ref - got).max())


@pytest.mark.parametrize("theta", [(-0.2, 0.2), (1.37, 1.77), (0.2, 1.37)])
def test_box_against_the_elbow_is_a_lower_bound_within_the_face_bound(theta):
    """Boxes over the elbow's end planes and between them: never above the dense minimum of
    the elbow's point distance, at most ``step / sqrt 2`` below the truth (where two parts
    cross, a patch's bound is the larger of theirs)."""
    rng = np.random.default_rng(int(10 * theta[0]) + 7)
    c, axes = near_surface(rng, 150, (-0.005, 0.05), theta)
    got = ELBOW.box_distance(c, axes, HALF)
    ref, gap = dense_box(elbow_distance, c, axes, HALF)
    assert np.all(got <= ref + 1e-12)
    assert np.all(got >= ref - STEP / math.sqrt(2) - gap), float((ref - got).max())
    if theta == (0.2, 1.37):  # as close as the torus alone where the end planes are far
        assert np.all(got >= ref - STEP / 4 - gap)


def test_box_anywhere_about_the_torus_core_and_axis_is_a_lower_bound():
    """Boxes at random around the torus, through its core circle and its axis too."""
    rng = np.random.default_rng(4)
    c = CENTRE + rng.uniform(-0.8, 0.8, (200, 3))
    c[:40] = CENTRE + R * E1 + rng.uniform(-0.02, 0.02, (40, 3))  # about the core circle
    c[40:60] = CENTRE + rng.uniform(-0.02, 0.02, (20, 3))  # about the axis
    axes = np.swapaxes(Rotation.random(200, random_state=5).as_matrix(), 1, 2)
    for solid, f in ((TORUS, torus_distance), (ELBOW, elbow_distance)):
        got = solid.box_distance(c, axes, HALF)
        ref, gap = dense_box(f, c, axes, HALF, spacing=0.001)
        assert np.all(got <= ref + 1e-12)
        assert np.all(got >= ref - STEP / math.sqrt(2) - gap)


def test_far_boxes_may_return_a_bound_and_near_ones_stay_tight():
    c, axes = near_surface(np.random.default_rng(6), 200, (0.0, 0.08))
    ref, gap = dense_box(torus_distance, c, axes, HALF)
    far = np.full(200, 0.03)
    got = TORUS.box_distance(c, axes, HALF, far=far)
    assert np.all(got <= ref + 1e-12)
    near = ref < far
    assert near.sum() > 30 and (~near).sum() > 30
    assert np.all(got[near] >= ref[near] - STEP / 4 - gap)
    assert np.all(got[~near] >= np.minimum(far[~near], ref[~near] - STEP / 4 - gap))


def test_batches_give_what_single_boxes_give():
    c, axes = near_surface(np.random.default_rng(8), 20, (0.0, 0.03))
    batch = ELBOW.box_distance(c, axes, HALF)
    one = [float(ELBOW.box_distance(c[k : k + 1], axes[k : k + 1], HALF)[0]) for k in range(20)]
    np.testing.assert_allclose(batch, one, rtol=0.0, atol=1e-15)


# --- capsules --------------------------------------------------------------------------------
@pytest.mark.parametrize("solid,f,tol", [(TORUS, torus_distance, STEP / 4),
                                         (ELBOW, elbow_distance, STEP / 2)])  # fmt: skip
def test_capsule_against_the_torus_and_the_elbow_is_a_lower_bound(solid, f, tol):
    """Segments up to 0.8 m long through and past the surface: never above the dense
    minimum, at most ``tol`` below the truth."""
    rng = np.random.default_rng(9)
    p, axes = near_surface(rng, 300, (-0.01, 0.1))
    d = axes[:, 0] * rng.uniform(0.0, 0.4, 300)[:, None]
    a, b = p - d, p + d
    got = solid.capsule_distance(a, b, 0.012) + 0.012
    ref, gap = dense_segment(f, a, b)
    assert np.all(got <= ref + 1e-12)
    assert np.all(got >= ref - tol - gap), float((ref - got).max())


# --- a solid known by its point distance alone -------------------------------------------------
def test_point_solid_boxes_and_capsules_against_exact_sphere_distances():
    """A ball known only by its point distance (the 1-Lipschitz bound alone): within
    ``step / sqrt 2`` (boxes) and ``step / 2`` (capsules) of the exact distances."""
    rng = np.random.default_rng(10)
    ball_c, ball_r = np.array([0.1, -0.2, 0.05]), 0.1
    ball = PointSolid("ball", lambda p: np.linalg.norm(np.asarray(p) - ball_c, axis=-1) - ball_r)
    n = 300
    c = ball_c + rng.normal(size=(n, 3)) * 0.08
    axes = np.swapaxes(Rotation.random(n, random_state=11).as_matrix(), 1, 2)
    local = np.einsum("nij,nj->ni", axes, ball_c - c)  # the ball's centre in each box's frame
    outside = np.abs(local) > HALF
    gap = np.linalg.norm(np.where(outside, np.abs(local) - HALF, 0.0), axis=1)
    to_face = (HALF - np.abs(local)).min(axis=1)  # the centre inside: the nearest face
    exact = np.where(outside.any(axis=1), gap, -to_face)
    ref = np.where(outside.any(axis=1), exact, to_face) - ball_r
    got = ball.box_distance(c, axes, HALF)
    assert np.all(got <= ref + 1e-12)
    assert np.all(got >= ref - STEP / math.sqrt(2) - 1e-12)
    a, b = c, c + rng.normal(size=(n, 3)) * 0.2
    d = b - a
    t = np.clip(np.einsum("ij,ij->i", ball_c - a, d) / np.einsum("ij,ij->i", d, d), 0, 1)
    seg = np.linalg.norm(a + t[:, None] * d - ball_c, axis=1) - ball_r - 0.01
    got = ball.capsule_distance(a, b, 0.01)
    assert np.all(got <= seg + 1e-12)
    assert np.all(got >= seg - STEP / 2 - 1e-12)


# --- patches ---------------------------------------------------------------------------------
SOLIDS = {
    "torus": TORUS,
    "thin torus": SolidTorus("t", np.zeros(3), E1, E2, E3, 0.1, 0.09),
    "cylinder": Cylinder("c", 0.2, np.array([0.0, 0.1, 0.0]), np.array([0.3, 0.2, 1.0])),
    "half-space": HalfSpace("h", np.array([0.1, 0.0, 0.0]), np.array([0.3, -0.4, 0.87])),
    "slab": Slab("s", np.array([0.0, 0.0, 0.05]), np.array([0.3, -0.4, 0.87]), 0.02),
    "inflated": Inflated("i", TORUS, 0.01),
    "elbow": ELBOW,
}
vec = st.tuples(*[st.floats(-1.0, 1.0)] * 3).map(np.array)


@settings(max_examples=150, deadline=None)
@given(st.sampled_from(sorted(SOLIDS)), vec, vec, vec, st.floats(1e-4, 0.08),
       st.sampled_from([1.0, 0.0]))  # fmt: skip
def test_patch_bounds_are_below_every_point_of_the_patch(name, where, u, v, size, flat):
    """Any parallelogram (segments too), near or through the torus's core and axis: the bound
    is below the distance at every point of a dense grid on it, and the point is on the patch
    with the value the solid gives it."""
    solid = SOLIDS[name]
    c = (np.zeros(3) if name == "thin torus" else CENTRE) + 0.6 * where
    u, v = size * u, size * v * flat
    lower, point, value = solid.patch_distance(c[None], u[None], v[None])
    g = np.linspace(-1.0, 1.0, 61)
    aa, bb = np.meshgrid(g, g if flat else [0.0], indexing="ij")
    pts = c + aa.reshape(-1, 1) * u + bb.reshape(-1, 1) * v
    assert lower[0] <= solid.distance(pts).min() + 1e-12
    assert value[0] == pytest.approx(float(solid.distance(point)[0]), abs=1e-15)
    ab, *_ = np.linalg.lstsq(np.stack([u, v], axis=1), point[0] - c, rcond=None)
    assert np.allclose(c + np.stack([u, v], axis=1) @ ab, point[0], atol=1e-12)
    if np.linalg.matrix_rank(np.stack([u, v], axis=1)) == (2 if flat else 1):
        assert np.all(np.abs(ab) <= 1.0 + 1e-9)


def test_exact_patches_of_planes_reach_the_minimum():
    rng = np.random.default_rng(12)
    c, u, v = rng.normal(size=(3, 200, 3)) * np.array([0.3, 0.05, 0.05])[:, None, None]
    g = np.linspace(-1.0, 1.0, 201)
    aa, bb = [x.reshape(-1, 1, 1) for x in np.meshgrid(g, g, indexing="ij")]
    pts = c + aa * u + bb * v  # (m, 200, 3)
    for solid in (SOLIDS["half-space"], SOLIDS["slab"]):
        lower, _, value = solid.patch_distance(c, u, v)
        dense = solid.distance(pts).min(axis=0)
        assert np.all(lower <= dense + 1e-12)
        assert np.all(value == pytest.approx(lower, abs=1e-12))  # the point attains it
        assert np.all(lower >= dense - 0.01 * np.linalg.norm(u + v, axis=1))  # the grid's step


# --- a real elbow plan -----------------------------------------------------------------------
@pytest.fixture(scope="module")
def elbow_plan():
    """The elbow example planned, and every configuration the plan's arm measured (its
    checks' and its transits')."""
    from pipescan.io.config import config_from_text, example_config
    from pipescan.planning.arm_clearance import ArmClearance
    from pipescan.planning.planner import stream_plan

    seen = []
    original = ArmClearance.distances

    def recording(self, q, *, on_surface=None, side=None):  # type: ignore[no-untyped-def]
        d = original(self, q, on_surface=on_surface, side=side)
        n = d.shape[0]
        seen.append((self, np.asarray(q, float).reshape(-1, 4),
                     np.zeros(n, bool) if on_surface is None else np.asarray(on_surface, bool),
                     np.zeros(n, int) if side is None else np.asarray(side, int), d))  # fmt: skip
        return d

    mp = pytest.MonkeyPatch()
    mp.setattr(ArmClearance, "distances", recording)
    try:
        config = config_from_text(example_config("elbow"))
        plan = stream_plan(config)
    finally:
        mp.undo()
    arm = plan.arm  # the plan's own (the config's home check builds another)
    mine = [s for s in seen if s[0] is arm]
    assert len(mine) > 10
    cat = [np.concatenate([s[k] for s in mine]) for k in range(1, 5)]
    return config, plan, arm, *cat


def test_the_elbow_example_passes_with_its_bodies_clear(elbow_plan):
    config, plan, *_ = elbow_plan
    limit = config.checks.min_clearance
    assert plan.report.ok, [v.message for v in plan.report.violations]
    clear = plan.report.clearance_m
    assert clear is not None and all(v is not None and v >= limit for v in clear.values())


def test_the_elbow_plans_nearest_bodies_against_dense_sampling(elbow_plan):
    """On the measured samples nearest the elbow (and some at random), each body's refined
    distance from the elbow is below the dense minimum and within the bound of it, and on the
    same side of ``min_clearance`` wherever the dense value is clear of it by that bound; each
    measured distance is below the dense minimum over every solid."""
    from pipescan.kinematics.bodies import link_segments, transducer_frame

    config, _, arm, q, surf, side, measured = elbow_plan
    limit = config.checks.min_clearance
    elbow = next(s for s in arm.solids if s.name == "elbow")
    rng = np.random.default_rng(13)
    point = transducer_frame(arm.design, q)[0]
    gap0 = np.min([s.distance(point) for s in arm.solids], axis=0)
    exempt = surf | (gap0 <= arm.standoff * (1.0 + 1e-6))
    seg = link_segments(arm.design, q, r0=arm.link1_start)
    for body in range(4):
        if body < 3:
            a, b = seg[:, body, 0], seg[:, body, 1]
            mine = elbow.capsule_distance(a, b, arm.link_radius[body])
        else:
            boxes = [arm.holder_box(q[m], side[m], lift=lift)
                     for m, lift in ((exempt, arm.contact_height), (~exempt, 0.0))]  # fmt: skip
            mine = np.empty(q.shape[0])
            for m, (c, ax, h) in zip((exempt, ~exempt), boxes, strict=True):
                mine[m] = elbow.box_distance(c, ax, h)
        rows = np.unique(np.concatenate([np.argsort(mine)[:25],
                                         rng.choice(q.shape[0], 15, replace=False)]))  # fmt: skip
        solids = (*arm.solids, arm.ring) if body else arm.solids
        for k in rows:
            if body < 3:
                t = np.linspace(0.0, 1.0, 40001)[:, None]
                pts = seg[k, body, 0] + t * (seg[k, body, 1] - seg[k, body, 0])
                each = [s.distance(pts).min() - arm.link_radius[body] for s in solids]
                gap, tol = 0.5 * np.linalg.norm(seg[k, body, 1] - seg[k, body, 0]) / 40000, STEP / 2
            else:
                lift = arm.contact_height if exempt[k] else 0.0
                c, ax, h = arm.holder_box(q[k : k + 1], side[k : k + 1], lift=lift)
                grid, gap = face_grid(h, 0.0005)
                pts = c[0] + grid @ ax[0]
                each = [s.distance(pts).min() for s in solids]
                tol = STEP / math.sqrt(2)
            ref = each[[s.name for s in solids].index("elbow")]
            assert mine[k] <= ref + 1e-12
            assert mine[k] >= ref - tol - gap, (body, k, ref - mine[k])
            if abs(ref - limit) > tol + gap:
                assert (mine[k] >= limit) == (ref >= limit)
            assert measured[k, body] <= min(each) + 1e-12
