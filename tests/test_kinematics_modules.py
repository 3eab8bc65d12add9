"""The kinematics package by module: its shared facts are written once, its parameters raise
the shared ParameterError, and the functions of each module treat a batch as a loop."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

import pipescan
from pipescan.errors import InputError, ParameterError
from pipescan.io import urdf
from pipescan.kinematics import DEFAULT_HOME, JOINT_NAMES, Design, JointLimits, Manipulator
from pipescan.kinematics import manipulator as facade
from pipescan.kinematics.chain import CHAIN_STEPS, chain_transforms, link_points
from pipescan.kinematics.forward import forward, rho, transducer_axis
from pipescan.kinematics.inverse import inverse, inverse_all
from pipescan.kinematics.singularity import classify, type1_cylinder, type2_circle
from pipescan.kinematics.singularity import rho as singularity_rho

SRC = Path(pipescan.__file__).parent
KINEMATICS_FILES = sorted((SRC / "kinematics").glob("*.py")) + [SRC / "io" / "urdf.py"]


# ------------------------------------------------------------------------------------------
# one home for each fact
# ------------------------------------------------------------------------------------------
def test_the_shared_facts_are_one_object_wherever_they_are_imported():
    assert facade.DEFAULT_HOME is DEFAULT_HOME and pipescan.DEFAULT_HOME is DEFAULT_HOME
    assert facade.JOINT_NAMES is JOINT_NAMES and urdf.JOINT_NAMES is JOINT_NAMES
    assert singularity_rho is rho
    # the joint chain has one home, the kinematics layer; the URDF writer only uses it
    assert link_points.__module__ == chain_transforms.__module__ == "pipescan.kinematics.chain"
    assert not hasattr(urdf, "link_points") and not hasattr(urdf, "chain_transforms")


def test_the_joint_names_are_written_once_in_the_package():
    literal = re.compile(r"""["']theta1["'],\s*["']theta2["'],\s*["']d3["'],\s*["']theta4["']""")
    holders = [
        p.relative_to(SRC).as_posix()
        for p in sorted(SRC.rglob("*.py"))
        if literal.search(p.read_text(encoding="utf-8"))
    ]
    assert holders == ["kinematics/design.py"]


def test_the_kinematics_layer_knows_no_file_keys():
    keys = re.compile(r"""["'](design|limits|motion|scan|weld|checks)\.""")
    for path in KINEMATICS_FILES:
        text = path.read_text(encoding="utf-8")
        assert not keys.search(text), path
        assert "ConfigError" not in text, path


def test_no_file_cites_documents_outside_the_repository():
    cited = re.compile(r"spec/[A-Z]+\.md|DESIGN\.md|\.\./shared")
    own = KINEMATICS_FILES + [SRC / "__init__.py", SRC / "__main__.py"]
    own += [SRC / "cli" / n for n in ("__init__.py", "kinematics.py", "urdf.py")]
    for path in own:
        assert not cited.search(path.read_text(encoding="utf-8")), path


# ------------------------------------------------------------------------------------------
# parameters raise the shared ParameterError: owner, parameter, joint index
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("make", "owner", "parameter", "index"),
    [
        (lambda: Design(a1=math.nan), "Design", "a1", None),
        (lambda: Design(phik=True), "Design", "phik", None),
        (lambda: JointLimits(velocity=(1, 1, -1, 1)), "JointLimits", "velocity", 2),
        (lambda: JointLimits(jerk=(1, 1, 1, 0)), "JointLimits", "jerk", 3),
        (lambda: JointLimits(acceleration=(1, 1)), "JointLimits", "acceleration", None),
        (
            lambda: JointLimits(position_min=(0, 6, 0, 0), position_max=(1, 5, 1, 1)),
            "JointLimits",
            "position_min",
            1,
        ),
        (lambda: JointLimits(position_max=(1, 5, "x", 1)), "JointLimits", "position_max", 2),
    ],
)
def test_parameter_errors_name_owner_parameter_and_joint(make, owner, parameter, index):
    with pytest.raises(ParameterError) as info:
        make()
    err = info.value
    assert (err.owner, err.parameter, err.index) == (owner, parameter, index)
    where = f"{owner}.{parameter}" + ("" if index is None else f"[{index}]")
    assert str(err).startswith(f"{where} = ")


def test_parameters_store_floats():
    lim = JointLimits(velocity=[1, 2, 3, 4])
    assert lim.velocity == (1.0, 2.0, 3.0, 4.0)
    assert all(type(v) is float for v in lim.velocity)
    assert type(Design(a1=1).a1) is float


# ------------------------------------------------------------------------------------------
# the chain and rho against each other and the closed form; batches equal loops
# ------------------------------------------------------------------------------------------
def _random_q(rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
    lo = np.array([-7.0, 1.2, 0.05, -2.6])
    hi = np.array([7.0, 5.1, 0.95, 2.6])
    return rng.uniform(lo, hi, size=shape + (4,))


DESIGN = Design(a1=0.4, a4=0.12, xk=0.03, yk=-0.02, zk=0.015, phik=0.3)


@pytest.mark.parametrize("shape", [(), (5,), (2, 3, 4)])
def test_chain_and_rho_batch_equals_loop(shape):
    rng = np.random.default_rng(11)
    q = _random_q(rng, shape)
    frames = chain_transforms(DESIGN, q)
    r = rho(DESIGN, q)
    assert frames.shape == shape + (len(CHAIN_STEPS), 4, 4) and r.shape == shape
    for idx in np.ndindex(*shape):
        single = chain_transforms(DESIGN, q[idx])
        np.testing.assert_allclose(frames[idx], single, rtol=0, atol=1e-15)
        np.testing.assert_allclose(r[idx], rho(DESIGN, q[idx]), rtol=1e-15, atol=1e-15)


def test_chain_end_frame_is_the_closed_form_pose_and_axis():
    rng = np.random.default_rng(12)
    q = _random_q(rng, (50,))
    end = chain_transforms(DESIGN, q)[:, -1]
    np.testing.assert_allclose(end[:, :3, 3], forward(DESIGN, q)[:, :3], rtol=0, atol=1e-14)
    np.testing.assert_allclose(end[:, :3, 0], transducer_axis(DESIGN, q), rtol=0, atol=1e-14)
    # rho is the transducer point's radial coordinate in the arm plane: p . (c1, s1, 0)
    radial = np.stack([np.cos(q[:, 0]), np.sin(q[:, 0]), np.zeros(50)], axis=-1)
    np.testing.assert_allclose(
        rho(DESIGN, q), np.sum(end[:, :3, 3] * radial, axis=-1), rtol=0, atol=1e-14
    )


@pytest.mark.parametrize("shape", [(), (6,), (2, 2, 3)])
def test_masked_inverse_batch_equals_loop(shape):
    rng = np.random.default_rng(13)
    m = Manipulator(DESIGN, JointLimits())
    x = m.forward(_random_q(rng, shape))
    flat = x.reshape(-1, 4)
    if flat.shape[0] > 1:  # an unreachable pose (inside the type-1 cylinder) in the batch
        flat[1, :2] = 0.0
    x = flat.reshape(x.shape)
    q, ok = inverse(DESIGN, x, on_error="mask")
    q_all, ok_all = inverse_all(DESIGN, x, on_error="mask")
    assert ok.shape == shape and ok_all.shape == shape + (4,)
    for idx in np.ndindex(*shape):
        qi, oki = inverse(DESIGN, x[idx], on_error="mask")
        qai, okai = inverse_all(DESIGN, x[idx], on_error="mask")
        assert bool(ok[idx]) == bool(oki) and np.array_equal(ok_all[idx], okai)
        np.testing.assert_array_equal(q[idx], qi)
        np.testing.assert_array_equal(q_all[idx], qai)
    if len(flat) > 1:
        assert not ok.reshape(-1)[1] and np.isnan(q.reshape(-1, 4)[1]).all()


# ------------------------------------------------------------------------------------------
# behaviour that was wrong before the shared checks
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "make",
    [
        lambda: Design(a1="0.5"),  # a numeric string was read as a number
        lambda: JointLimits(velocity=("1", 1, 1, 1)),
        lambda: JointLimits(position_min=(-1, 1, b"0", -1)),
    ],
)
def test_strings_are_not_numbers(make):
    with pytest.raises(ParameterError, match=r"must be a number"):
        make()


def test_a_bool_is_not_a_tolerance():
    q = np.array([0.0, 3.0, 0.3, 0.0])
    with pytest.raises(InputError, match=r"tol = True: must be a finite number >= 0"):
        classify(DESIGN, q, tol=True)  # was read as a tolerance of 1 m
    with pytest.raises(InputError, match=r"phi = True: must be a finite number"):
        type2_circle(DESIGN, True)


@pytest.mark.parametrize(
    ("z_range", "match"),
    [
        (("a", 1.0), r"z_range\[0\] = 'a': must be a finite number"),
        ((0.0, 1.0, 2.0), r"z_range = \(0\.0, 1\.0, 2\.0\): must be two finite numbers"),
        (0.5, r"z_range = 0\.5: must be two finite numbers"),
        ((0.0, math.inf), r"z_range\[1\] = inf: must be a finite number"),
    ],
)
def test_cylinder_heights_are_checked(z_range, match):
    # these raised Python's own ValueError or TypeError ("too many values to unpack")
    with pytest.raises(InputError, match=match):
        type1_cylinder(DESIGN, z_range=z_range)
