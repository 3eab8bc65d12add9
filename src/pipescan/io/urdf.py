"""A URDF model of the RRPR manipulator, written from its design and joint limits.

The URDF has one joint per joint coordinate (named ``theta1``, ``theta2``, ``d3``, ``theta4``,
in that order) along the chain of :mod:`pipescan.kinematics.chain`::

    Rz(theta1) Tx(a1) Ry(theta2) Tz(d3) Ry(theta4) Tx(a4 + xk) Ty(zk) Tz(-yk) Ry(phik)

and a fixed joint to a frame named ``transducer``, the transducer frame ``Rz(theta1) Ry(phi)``
at the transducer point. The pictures draw the arm from the same chain, so what is drawn and
what is exported are one model.

URDF limits carry position and velocity only: URDF has no acceleration or jerk limits, so those
of :class:`~pipescan.kinematics.JointLimits` are not written (MoveIt users put them in their
``joint_limits.yaml``). pipescan does not model forces: the required ``effort`` attribute is
written as given by the caller (0 by default, meaning "not modelled"). Links have simple visual
geometry (boxes and cylinders) so the model shows in RViz; there are no inertials. Given the
arm's bodies (:class:`~pipescan.planning.arm_clearance.ArmClearance`), each link carries the
clearance check's collision geometry: link 1's and link 3's capsules as a cylinder with a sphere
at each end (in URDF ``link1`` and ``link4``), the probe holder's box (in ``transducer``, at the
mount of the side asked for, the whole box: the wedge is exempt only on the surface), the
slide's capsule on the ram (``link3``) over the whole stroke: a URDF shape cannot change length
with ``d3``, so it covers the slide at every ``d3`` and reaches past the joint-2 axis when
``d3`` is short of the stroke's end; and the clamp ring on ``base_link``.

The clamp ring is a band around the clamped pipe, a cylinder shell, which URDF has no primitive
for. It is written as a solid ``cylinder`` of the ring's outer radius and width about ``z0``,
centred on ``Z = 0``: the shell and the pipe inside it, which no body of the arm can enter
anyway. That is the solid the clearance check measures against (``ArmClearance.ring``, the disc
of the outer radius over the width), so the URDF and the check agree, and a primitive keeps the
file self-contained (a mesh would need a second file beside it) and cheap for collision
checkers. ``link1`` starts where it leaves the ring, touching it: the two are adjacent links,
whose pair a collision checker skips (MoveIt's SRDF disables adjacent pairs).

The joint chain itself (:func:`~pipescan.kinematics.chain.chain_transforms`, the frames, and
:func:`~pipescan.kinematics.chain.link_points`) is the kinematics layer's.

References
----------
Paper section 2, direct geometric model.
"""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from pipescan.errors import InputError, short_repr
from pipescan.io.export import atomic_write_text
from pipescan.kinematics.design import JOINT_NAMES, Design, JointLimits
from pipescan.kinematics.manipulator import Manipulator
from pipescan.planning.arm_clearance import ArmClearance
from pipescan.validation import check_number

__all__ = [
    "JOINT_NAMES",
    "TRANSDUCER_FRAME",
    "urdf_from_design",
    "write_urdf",
]

#: Name of the URDF frame at the transducer point, with axes ``Rz(theta1) Ry(phi)``.
TRANSDUCER_FRAME = "transducer"

_DESIGN_FIELDS = ("a1", "a4", "xk", "yk", "zk", "phik")
_MATERIALS = (
    ("clamp", (0.55, 0.55, 0.6, 0.6)),
    ("arm", (0.15, 0.35, 0.75, 1.0)),
    ("joint", (0.9, 0.55, 0.1, 1.0)),
    ("ram", (0.7, 0.7, 0.72, 1.0)),
    ("probe", (0.8, 0.1, 0.1, 1.0)),
)
_LINKS = ("base_link", "link1", "link2", "link3", "link4", TRANSDUCER_FRAME)
_HEADER = (
    '<?xml version="1.0" encoding="utf-8"?>\n'
    "<!-- Written by pipescan. Joint order theta1, theta2, d3, theta4 [rad, rad, m, rad].\n"
    "     Chain: Rz(theta1) Tx(a1) Ry(theta2) Tz(d3) Ry(theta4)\n"
    "            Tx(a4+xk) Ty(zk) Tz(-yk) Ry(phik).\n"
    "     Limits: position and velocity only (URDF has no acceleration or jerk limits);\n"
    "     effort is not modelled by pipescan. -->\n"
)


def _fmt(x: float) -> str:
    """Shortest text that reads back as the same float (kinematic values stay exact)."""
    return repr(float(x)) if x != 0 else "0"


def _fmt_size(x: float) -> str:
    """Visual sizes, to the micrometre (they carry no kinematics)."""
    return _fmt(round(float(x), 6))


def _vec(*xs: float) -> str:
    return " ".join(_fmt(x) for x in xs)


@dataclass(frozen=True)
class _Values:
    """The checked numbers the URDF is written from."""

    design: dict[str, float]
    lower: tuple[float, ...]
    upper: tuple[float, ...]
    velocity: tuple[float, ...]
    effort: tuple[float, ...]


def _effort(effort: float | Sequence[float]) -> tuple[float, ...]:
    """One effort limit per joint from a single value or four [N m or N]."""
    if isinstance(effort, Sequence) or np.ndim(effort) > 0:
        values = [float(e) for e in np.ravel(np.asarray(effort, dtype=float))]
    else:
        values = [float(effort)] * 4
    if len(values) != 4:
        raise InputError(f"effort: must be 1 or 4 values, got {len(values)}")
    for i, e in enumerate(values):
        if not (math.isfinite(e) and e >= 0):
            raise InputError(f"effort[{i}] = {e!r}: must be a finite number >= 0")
    return tuple(values)


#: Longest robot name written.
MAX_NAME = 200


def _xml_char(ch: str) -> bool:
    """Whether ``ch`` may stand in an XML attribute as itself (no control character)."""
    code = ord(ch)
    if code < 0x20 or 0x7F <= code < 0xA0 or 0xD800 <= code < 0xE000:
        return False
    return code not in (0xFFFE, 0xFFFF)


def _values(
    design: Design, limits: JointLimits, name: str, effort: float | Sequence[float]
) -> _Values:
    """Check what the URDF is written from: every number finite, the name not empty."""
    if not name or not name.strip():
        raise InputError(f"name = {name!r}: must be a non-empty robot name")
    if len(name) > MAX_NAME:
        raise InputError(f"name = {short_repr(name)}: must be at most {MAX_NAME} characters")
    bad = next((ch for ch in name if not _xml_char(ch)), None)
    if bad is not None:
        raise InputError(f"name = {short_repr(name)}: must hold no control character "
                         f"(found {bad!r})")  # fmt: skip
    d = {k: check_number("Design", k, getattr(design, k)) for k in _DESIGN_FIELDS}

    def joints(field: str, values: Sequence[float]) -> tuple[float, ...]:
        return tuple(check_number("JointLimits", field, v, index=i) for i, v in enumerate(values))

    return _Values(
        design=d,
        lower=joints("position_min", limits.position_min),
        upper=joints("position_max", limits.position_max),
        velocity=joints("velocity", limits.velocity),
        effort=_effort(effort),
    )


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


def _add_links(robot: ET.Element, v: _Values) -> None:
    """The links with their visual geometry, sized to the arm so that any design looks right."""
    a1 = v.design["a1"]
    w = max(0.01, 0.08 * abs(a1))  # link thickness [m]
    wrist = v.design["a4"] + v.design["xk"]
    stroke = max(abs(v.upper[2]), abs(v.lower[2]), w)
    half_pi = math.pi / 2
    links = {n: ET.SubElement(robot, "link", name=n) for n in _LINKS}
    # base: the clamp ring (a flat disc about the pipe axis z0)
    _add_visual(links["base_link"], "cylinder", (abs(a1) + w, w / 2), (0, 0, 0), (0, 0, 0), "clamp")
    # link1: the arm from the pipe axis out to joint 2 along x1
    _add_visual(links["link1"], "box", (abs(a1), w, w), (a1 / 2, 0, 0), (0, 0, 0), "arm")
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
            links["link4"], "box", (abs(wrist), 0.6 * w, 0.6 * w), (wrist / 2, 0, 0), (0, 0, 0),
            "arm",
        )  # fmt: skip
    # transducer: the probe body behind the contact point, along the probe axis x_e
    _add_visual(
        links[TRANSDUCER_FRAME], "cylinder", (0.35 * w, w), (-w / 2, 0, 0), (0, half_pi, 0), "probe"
    )


def _add_collision(
    link: ET.Element, geometry: str, size: Sequence[float], xyz: Sequence[float],
    rpy: Sequence[float] = (0.0, 0.0, 0.0),
) -> None:  # fmt: skip
    col = ET.SubElement(link, "collision")
    ET.SubElement(col, "origin", xyz=_vec(*xyz), rpy=_vec(*rpy))
    geom = ET.SubElement(col, "geometry")
    if geometry == "box":
        ET.SubElement(geom, "box", size=" ".join(map(_fmt_size, size)))
    elif geometry == "sphere":
        ET.SubElement(geom, "sphere", radius=_fmt_size(size[0]))
    else:
        ET.SubElement(geom, "cylinder", radius=_fmt_size(size[0]), length=_fmt_size(size[1]))


def _add_capsule_x(link: ET.Element, x0: float, x1: float, radius: float) -> None:
    """A capsule along the link frame's x axis from ``x0`` to ``x1``."""
    if abs(x1 - x0) > 0:
        _add_collision(link, "cylinder", (radius, abs(x1 - x0)), ((x0 + x1) / 2, 0, 0),
                       (0, math.pi / 2, 0))  # fmt: skip
    for x in (x0, x1):
        _add_collision(link, "sphere", (radius,), (x, 0, 0))


def _add_bodies(robot: ET.Element, v: _Values, arm: ArmClearance, side: int) -> None:
    """The collision geometry of the clearance check's bodies (the module describes it)."""
    links = {link.get("name"): link for link in robot.iter("link")}
    r1, r2, r3 = arm.link_radius
    _add_capsule_x(links["link1"], arm.link1_start, v.design["a1"], r1)
    _add_capsule_x(links["link4"], 0.0, v.design["a4"], r3)
    back, front = max(v.upper[2], 0.0), max(-v.lower[2], 0.0)  # J4 - d3 z over the stroke
    if back + front > 0:
        _add_collision(links["link3"], "cylinder", (r2, back + front), (0, 0, (front - back) / 2))
    for z in (-back, front):
        _add_collision(links["link3"], "sphere", (r2,), (0, 0, z))
    length, width, height = arm.holder
    m = math.radians(arm.mounts_deg[side])
    along = arm.index_to_front - 0.5 * length  # the box's centre ahead of the index point
    centre = (-0.5 * height, along * math.sin(m), along * math.cos(m))
    _add_collision(links[TRANSDUCER_FRAME], "box", (height, width, length), centre, (-m, 0, 0))
    _add_collision(links["base_link"], "cylinder", (arm.ring_radii[1], arm.ring_width), (0, 0, 0))


def _add_joints(robot: ET.Element, v: _Values) -> None:
    """The four joints of the chain with their limits, and the fixed transducer mount."""
    d = v.design
    joints = (
        ("revolute", "base_link", "link1", (0, 0, 0), "0 0 1"),
        ("revolute", "link1", "link2", (d["a1"], 0, 0), "0 1 0"),
        ("prismatic", "link2", "link3", (0, 0, 0), "0 0 1"),
        ("revolute", "link3", "link4", (0, 0, 0), "0 1 0"),
    )
    for i, (jname, (jtype, parent, child, xyz, axis)) in enumerate(
        zip(JOINT_NAMES, joints, strict=True)
    ):
        joint = ET.SubElement(robot, "joint", name=jname, type=jtype)
        ET.SubElement(joint, "parent", link=parent)
        ET.SubElement(joint, "child", link=child)
        ET.SubElement(joint, "origin", xyz=_vec(*xyz), rpy="0 0 0")
        ET.SubElement(joint, "axis", xyz=axis)
        ET.SubElement(
            joint,
            "limit",
            lower=_fmt(v.lower[i]),
            upper=_fmt(v.upper[i]),
            velocity=_fmt(v.velocity[i]),
            effort=_fmt(v.effort[i]),
        )
    mount = ET.SubElement(robot, "joint", name="transducer_mount", type="fixed")
    ET.SubElement(mount, "parent", link="link4")
    ET.SubElement(mount, "child", link=TRANSDUCER_FRAME)
    wrist = d["a4"] + d["xk"]
    ET.SubElement(mount, "origin", xyz=_vec(wrist, d["zk"], -d["yk"]), rpy=_vec(0, d["phik"], 0))


def urdf_from_design(
    design: Design,
    limits: JointLimits,
    *,
    name: str = "pipescan_rrpr",
    effort: float | Sequence[float] = 0.0,
    bodies: ArmClearance | None = None,
    side: int = 0,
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
    bodies : ArmClearance, optional
        The arm's bodies: each link gets their collision geometry, ``base_link`` the clamp
        ring's (none without).
    side : int, optional
        The side code (:data:`~pipescan.planning.samples.SIDE_CODES`) whose probe mount in
        ``bodies.mounts_deg`` places the holder box (default 0).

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
        If ``name`` is empty, or an effort value is not finite or < 0.
    ParameterError
        If a design or limit value is not finite (``Design.phik = inf: ...``).

    References
    ----------
    Paper section 2, direct geometric model.
    """
    values = _values(design, limits, name, effort)
    robot = ET.Element("robot", name=name)
    for mat, rgba in _MATERIALS:
        m = ET.SubElement(robot, "material", name=mat)
        ET.SubElement(m, "color", rgba=_vec(*rgba))
    _add_links(robot, values)
    if bodies is not None:
        _add_bodies(robot, values, bodies, side)
    _add_joints(robot, values)
    ET.indent(robot, space="  ")
    return _HEADER + ET.tostring(robot, encoding="unicode") + "\n"


def write_urdf(
    manipulator: Manipulator,
    path: str | os.PathLike[str],
    *,
    name: str = "pipescan_rrpr",
    bodies: ArmClearance | None = None,
    side: int = 0,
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
    bodies : ArmClearance, optional
    side : int, optional
        The collision geometry, as :func:`urdf_from_design`.
    """
    text = urdf_from_design(manipulator.design, manipulator.limits, name=name, bodies=bodies,
                            side=side)  # fmt: skip
    atomic_write_text(path, text)
