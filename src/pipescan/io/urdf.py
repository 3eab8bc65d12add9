"""A URDF model of the RRPR manipulator, and the kinematic chain behind it and the pictures.

The chain that reproduces the direct geometric model of ``spec/KINEMATICS.md`` exactly is::

    Rz(theta1) Tx(a1) Ry(theta2) Tz(d3) Ry(theta4) Tx(a4 + xk) Ty(zk) Tz(-yk) Ry(phik)

Its final frame is the transducer frame ``R = Rz(theta1) Ry(phi)`` at the transducer point. The
URDF written here has one joint per joint coordinate (named ``theta1``, ``theta2``, ``d3``,
``theta4``, in that order) and a fixed joint to a frame named ``transducer``. The same chain,
evaluated by :func:`chain_transforms` and :func:`link_points`, draws the manipulator in the
pictures, so what is drawn and what is exported are one model.

URDF limits carry position and velocity only: URDF has no acceleration or jerk limits, so those
of :class:`~pipescan.kinematics.manipulator.JointLimits` are not written (MoveIt users put
them in their
``joint_limits.yaml``). pipescan does not model forces: the required ``effort`` attribute is
written as given by the caller (0 by default, meaning "not modelled"). Links have simple visual
geometry (boxes and cylinders) so the model shows in RViz; there are no inertials or collision
shapes.

References
----------
The direct geometric model of the paper (its eqs. 1-3), as restated in ``spec/KINEMATICS.md``.
"""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.errors import InputError
from pipescan.io.export import atomic_write_text

if TYPE_CHECKING:  # pragma: no cover - import only for the type checker
    from pipescan.kinematics.manipulator import Design, JointLimits, Manipulator

__all__ = [
    "JOINT_NAMES",
    "TRANSDUCER_FRAME",
    "chain_transforms",
    "link_points",
    "urdf_from_design",
    "write_urdf",
]

#: Joint names in the URDF, in joint-coordinate order ``(theta1, theta2, d3, theta4)``.
JOINT_NAMES: tuple[str, str, str, str] = ("theta1", "theta2", "d3", "theta4")
#: Name of the URDF frame at the transducer point, with axes ``Rz(theta1) Ry(phi)``.
TRANSDUCER_FRAME = "transducer"

# Indices into the cumulative frames of chain_transforms (after each elementary step):
# 0 Rz(theta1), 1 Tx(a1), 2 Ry(theta2), 3 Tz(d3), 4 Ry(theta4), 5 Tx(a4+xk), 6 Ty(zk),
# 7 Tz(-yk), 8 Ry(phik).
_POINT_STEPS = (0, 1, 3, 5, 6, 7)


def _check_q(q: ArrayLike) -> NDArray[np.float64]:
    arr = np.asarray(q, dtype=np.float64)
    if arr.ndim < 1 or arr.shape[-1] != 4:
        raise InputError(f"q: expected shape (..., 4), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        bad = np.argwhere(~np.isfinite(arr))[0]
        raise InputError(
            f"q: sample {tuple(int(i) for i in bad)} is {arr[tuple(bad)]}, must be finite"
        )
    return arr


def _rot(axis: str, angle: NDArray[np.float64]) -> NDArray[np.float64]:
    """Homogeneous rotations about ``axis`` ("y" or "z"), shape (..., 4, 4)."""
    c, s = np.cos(angle), np.sin(angle)
    out = np.zeros(angle.shape + (4, 4))
    out[..., 3, 3] = 1.0
    if axis == "z":
        out[..., 0, 0], out[..., 0, 1], out[..., 1, 0], out[..., 1, 1] = c, -s, s, c
        out[..., 2, 2] = 1.0
    else:  # "y"
        out[..., 0, 0], out[..., 0, 2], out[..., 2, 0], out[..., 2, 2] = c, s, -s, c
        out[..., 1, 1] = 1.0
    return out


def _trans(axis: int, dist: NDArray[np.float64]) -> NDArray[np.float64]:
    """Homogeneous translations along coordinate ``axis`` (0, 1, 2), shape (..., 4, 4)."""
    out = np.broadcast_to(np.eye(4), dist.shape + (4, 4)).copy()
    out[..., axis, 3] = dist
    return out


def chain_transforms(design: Design, q: ArrayLike) -> NDArray[np.float64]:
    """Cumulative frames of the manipulator's chain, base to transducer.

    Parameters
    ----------
    design : Design
        Design parameters ``a1, a4, xk, yk, zk, phik`` [m, rad].
    q : array_like, shape (..., 4)
        Joint coordinates ``(theta1, theta2, d3, theta4)`` [rad, rad, m, rad].

    Returns
    -------
    ndarray, shape (..., 9, 4, 4)
        Base-frame poses after each elementary step of ``Rz(theta1) Tx(a1) Ry(theta2) Tz(d3)
        Ry(theta4) Tx(a4 + xk) Ty(zk) Tz(-yk) Ry(phik)``; the last is the transducer frame.

    Raises
    ------
    InputError
        If ``q`` does not have shape (..., 4) or is not finite.

    References
    ----------
    Direct geometric model, paper eqs. 1-3 (``spec/KINEMATICS.md``).
    """
    qa = _check_q(q)
    shape = qa.shape[:-1]
    const = np.ones(shape)
    steps = (
        _rot("z", qa[..., 0]),
        _trans(0, design.a1 * const),
        _rot("y", qa[..., 1]),
        _trans(2, qa[..., 2]),
        _rot("y", qa[..., 3]),
        _trans(0, (design.a4 + design.xk) * const),
        _trans(1, design.zk * const),
        _trans(2, -design.yk * const),
        _rot("y", design.phik * const),
    )
    frames = np.empty(shape + (len(steps), 4, 4))
    acc = steps[0]
    frames[..., 0, :, :] = acc
    for i, step in enumerate(steps[1:], start=1):  # nine fixed steps, each batched
        acc = acc @ step
        frames[..., i, :, :] = acc
    return frames


def link_points(design: Design, q: ArrayLike) -> NDArray[np.float64]:
    """Points to draw the manipulator as a polyline, base axis to transducer point.

    Parameters
    ----------
    design : Design
        Design parameters [m, rad].
    q : array_like, shape (..., 4)
        Joint coordinates [rad, rad, m, rad].

    Returns
    -------
    ndarray, shape (..., 6, 3)
        Base-frame points [m]: the base origin on the pipe axis, joint 2 (at radius ``a1``),
        joint 4 (the wrist, ``d3`` along the slide), then the ends of the offsets ``a4 + xk``,
        ``zk`` and ``-yk``; the last point is the transducer point ``forward(q)[:3]``.

    Raises
    ------
    InputError
        If ``q`` does not have shape (..., 4) or is not finite.
    """
    frames = chain_transforms(design, q)
    return frames[..., :3, 3][..., list(_POINT_STEPS), :]


def _fmt(x: float) -> str:
    """Shortest text that reads back as the same float (kinematic values stay exact)."""
    return repr(float(x)) if x != 0 else "0"


def _fmt_size(x: float) -> str:
    """Visual sizes, to the micrometre (they carry no kinematics)."""
    return _fmt(round(float(x), 6))


def _vec(*xs: float) -> str:
    return " ".join(_fmt(x) for x in xs)


def _add_visual(
    link: ET.Element,
    geometry: str,
    size: Sequence[float],
    xyz: Sequence[float],
    rpy: Sequence[float],
    material: str,
) -> None:
    visual = ET.SubElement(link, "visual")
    ET.SubElement(visual, "origin", xyz=" ".join(map(_fmt_size, xyz)), rpy=_vec(*rpy))
    geom = ET.SubElement(visual, "geometry")
    if geometry == "box":
        ET.SubElement(geom, "box", size=" ".join(map(_fmt_size, size)))
    else:
        ET.SubElement(geom, "cylinder", radius=_fmt_size(size[0]), length=_fmt_size(size[1]))
    ET.SubElement(visual, "material", name=material)


def _check_finite(name: str, value: float) -> float:
    v = float(value)
    if not math.isfinite(v):
        raise InputError(f"{name}: {v} must be finite")
    return v


def urdf_from_design(
    design: Design,
    limits: JointLimits,
    *,
    name: str = "pipescan_rrpr",
    effort: float | Sequence[float] = 0.0,
) -> str:
    """The URDF text of the manipulator for a design and its joint limits.

    Parameters
    ----------
    design : Design
        Design parameters ``a1, a4, xk, yk, zk, phik`` [m, rad].
    limits : JointLimits
        Joint limits; ``position_min``, ``position_max`` and ``velocity`` are written
        ([rad, rad, m, rad] and [rad/s, rad/s, m/s, rad/s]). Acceleration and jerk limits have no
        place in URDF and are left out.
    name : str, optional
        The robot's name.
    effort : float or sequence of 4 floats, optional
        The URDF ``effort`` limit per joint [N m or N]; pipescan does not model forces, and the
        default 0 means "not modelled".

    Returns
    -------
    str
        URDF (XML) text. Links ``base_link, link1 .. link4, transducer``; joints ``theta1``
        (revolute about z), ``theta2`` (revolute about y, at ``x = a1``), ``d3`` (prismatic along
        the z axis turned by ``theta2``), ``theta4`` (revolute about y) and the fixed
        ``transducer_mount`` at ``(a4 + xk, zk, -yk)`` turned by ``phik`` about y.

    Raises
    ------
    InputError
        If ``name`` is empty or a design, limit or effort value is not finite (or effort < 0).

    References
    ----------
    Direct geometric model, paper eqs. 1-3 (``spec/KINEMATICS.md``).
    """
    if not name or not name.strip():
        raise InputError(f"name: {name!r} must be a non-empty robot name")
    d = {
        k: _check_finite(f"design.{k}", getattr(design, k))
        for k in ("a1", "a4", "xk", "yk", "zk", "phik")
    }
    lo = [_check_finite(f"limits.position_min[{i}]", v) for i, v in enumerate(limits.position_min)]
    hi = [_check_finite(f"limits.position_max[{i}]", v) for i, v in enumerate(limits.position_max)]
    vel = [_check_finite(f"limits.velocity[{i}]", v) for i, v in enumerate(limits.velocity)]
    if isinstance(effort, Sequence) or np.ndim(effort) > 0:
        eff_seq = [float(e) for e in np.ravel(np.asarray(effort, dtype=float))]
    else:
        eff_seq = [float(effort)] * 4
    if len(eff_seq) != 4:
        raise InputError(f"effort: expected 1 or 4 values, got {len(eff_seq)}")
    for i, e in enumerate(eff_seq):
        if not (math.isfinite(e) and e >= 0):
            raise InputError(f"effort[{i}]: {e} must be finite and >= 0")

    # Visual sizes scale with the arm so that the model looks right for any design.
    w = max(0.01, 0.08 * abs(d["a1"]))  # link thickness [m]
    wrist = d["a4"] + d["xk"]
    stroke = max(abs(hi[2]), abs(lo[2]), w)

    robot = ET.Element("robot", name=name)
    for mat, rgba in (
        ("clamp", (0.55, 0.55, 0.6, 0.6)),
        ("arm", (0.15, 0.35, 0.75, 1.0)),
        ("joint", (0.9, 0.55, 0.1, 1.0)),
        ("ram", (0.7, 0.7, 0.72, 1.0)),
        ("probe", (0.8, 0.1, 0.1, 1.0)),
    ):
        m = ET.SubElement(robot, "material", name=mat)
        ET.SubElement(m, "color", rgba=_vec(*rgba))

    half_pi = math.pi / 2
    links = {
        n: ET.SubElement(robot, "link", name=n)
        for n in ("base_link", "link1", "link2", "link3", "link4", TRANSDUCER_FRAME)
    }
    # base: the clamp ring (a flat disc about the pipe axis z0)
    _add_visual(
        links["base_link"], "cylinder", (abs(d["a1"]) + w, w / 2), (0, 0, 0), (0, 0, 0), "clamp"
    )
    # link1: the arm from the pipe axis out to joint 2 along x1
    _add_visual(links["link1"], "box", (abs(d["a1"]), w, w), (d["a1"] / 2, 0, 0), (0, 0, 0), "arm")
    # link2: joint 2 (axis y) and the slide housing
    _add_visual(links["link2"], "cylinder", (0.6 * w, 1.5 * w), (0, 0, 0), (half_pi, 0, 0), "joint")
    _add_visual(links["link2"], "box", (1.2 * w, 1.2 * w, 2.0 * w), (0, 0, 0), (0, 0, 0), "arm")
    # link3: the ram, ending at joint 4; it reaches back through the housing over the stroke
    _add_visual(
        links["link3"], "cylinder", (0.3 * w, stroke), (0, 0, -stroke / 2), (0, 0, 0), "ram"
    )
    # link4: joint 4 (axis y) and the probe holder out to the transducer offsets
    _add_visual(links["link4"], "cylinder", (0.5 * w, 1.2 * w), (0, 0, 0), (half_pi, 0, 0), "joint")
    if abs(wrist) > 0:
        _add_visual(
            links["link4"],
            "box",
            (abs(wrist), 0.6 * w, 0.6 * w),
            (wrist / 2, 0, 0),
            (0, 0, 0),
            "arm",
        )
    # transducer: the probe body behind the contact point, along the probe axis x_e
    _add_visual(
        links[TRANSDUCER_FRAME], "cylinder", (0.35 * w, w), (-w / 2, 0, 0), (0, half_pi, 0), "probe"
    )

    joints = (
        ("theta1", "revolute", "base_link", "link1", (0, 0, 0), "0 0 1"),
        ("theta2", "revolute", "link1", "link2", (d["a1"], 0, 0), "0 1 0"),
        ("d3", "prismatic", "link2", "link3", (0, 0, 0), "0 0 1"),
        ("theta4", "revolute", "link3", "link4", (0, 0, 0), "0 1 0"),
    )
    for i, (jname, jtype, parent, child, xyz, axis) in enumerate(joints):
        joint = ET.SubElement(robot, "joint", name=jname, type=jtype)
        ET.SubElement(joint, "parent", link=parent)
        ET.SubElement(joint, "child", link=child)
        ET.SubElement(joint, "origin", xyz=_vec(*xyz), rpy="0 0 0")
        ET.SubElement(joint, "axis", xyz=axis)
        ET.SubElement(
            joint,
            "limit",
            lower=_fmt(lo[i]),
            upper=_fmt(hi[i]),
            velocity=_fmt(vel[i]),
            effort=_fmt(eff_seq[i]),
        )
    mount = ET.SubElement(robot, "joint", name="transducer_mount", type="fixed")
    ET.SubElement(mount, "parent", link="link4")
    ET.SubElement(mount, "child", link=TRANSDUCER_FRAME)
    ET.SubElement(mount, "origin", xyz=_vec(wrist, d["zk"], -d["yk"]), rpy=_vec(0, d["phik"], 0))

    ET.indent(robot, space="  ")
    header = (
        '<?xml version="1.0" encoding="utf-8"?>\n'
        "<!-- Written by pipescan. Joint order theta1, theta2, d3, theta4 [rad, rad, m, rad].\n"
        "     Chain: Rz(theta1) Tx(a1) Ry(theta2) Tz(d3) Ry(theta4)\n"
        "            Tx(a4+xk) Ty(zk) Tz(-yk) Ry(phik).\n"
        "     Limits: position and velocity only (URDF has no acceleration or jerk limits);\n"
        "     effort is not modelled by pipescan. -->\n"
    )
    return header + ET.tostring(robot, encoding="unicode") + "\n"


def write_urdf(
    manipulator: Manipulator,
    path: str | os.PathLike[str],
    *,
    name: str = "pipescan_rrpr",
) -> None:
    """Write the URDF of ``manipulator`` (its design and limits) to ``path``, atomically.

    Parameters
    ----------
    manipulator : Manipulator
        Supplies ``design`` and ``limits``.
    path : path-like
        Output file; its directory must exist.
    name : str, optional
        The robot's name.
    """
    atomic_write_text(path, urdf_from_design(manipulator.design, manipulator.limits, name=name))
