"""``pipescan export ros``: the plan for ROS 2, as a ``trajectory_msgs/JointTrajectory``.

Into one output directory (replaced whole, as a plan directory is):

* ``joint_trajectory.yaml``: the message in its own field layout (``header``, ``joint_names``,
  ``points`` with ``positions``, ``velocities``, ``accelerations``, ``effort`` and
  ``time_from_start`` as ``sec``, ``nanosec``), as ``ros2 topic pub`` takes it;
* ``joint_trajectory_bag/``: a rosbag2 in MCAP storage holding the same message once on
  :data:`TOPIC` (written with the pure-Python ``rosbags`` library; the ``export`` extra);
* ``joint_limits.yaml``: MoveIt's joint limits, with acceleration and jerk limits;
* ``controllers.yaml``: ros2_control parameters of a ``joint_trajectory_controller`` for the
  four joints, at the plan's sample rate.

The points are knots chosen so that the controller's quintic spline interpolation (positions,
velocities and accelerations given) reproduces every sample of the plan within the tolerance
(:func:`~pipescan.io.knots.select_knots`, ``order=5``), or every sample with a tolerance of 0.
Each point's values are the plan's at that sample; its time is the sample's time rounded to the
nanosecond.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pipescan.io.atomic import atomic_write_text, staged_directory
from pipescan.io.knots import KnotSelection, select_knots
from pipescan.io.plan_dir import PlanDirectory
from pipescan.kinematics import JOINT_NAMES

__all__ = ["TOPIC", "BAG_DIR", "ROS_FILES", "RosExport", "write_ros", "trajectory_yaml"]

#: The topic of the bag's message: the command topic of a controller named
#: ``joint_trajectory_controller``.
TOPIC = "/joint_trajectory_controller/joint_trajectory"
#: The bag's directory inside the output directory.
BAG_DIR = "joint_trajectory_bag"
#: The files written besides the bag.
ROS_FILES = ("joint_trajectory.yaml", "joint_limits.yaml", "controllers.yaml")
_MSGTYPE = "trajectory_msgs/msg/JointTrajectory"


@dataclass(frozen=True)
class RosExport:
    """What :func:`write_ros` wrote: the directory, the knots and the sample count."""

    path: Path
    knots: KnotSelection
    samples: int


def _num(x: float) -> str:
    return repr(float(x))


def _flow(values: Iterable[float]) -> str:
    return "[" + ", ".join(_num(v) for v in values) + "]"


def _stamp(t: float) -> tuple[int, int]:
    """``(sec, nanosec)`` of a time [s], rounded to the nanosecond."""
    ns = int(round(float(t) * 1e9))
    return ns // 1_000_000_000, ns % 1_000_000_000


def trajectory_yaml(
    t: np.ndarray, q: np.ndarray, dq: np.ndarray, ddq: np.ndarray, names: Iterable[str]
) -> str:
    """The JointTrajectory message as YAML, in the message's field layout.

    Parameters
    ----------
    t : ndarray, shape (k,) [s]
        Times from the start.
    q, dq, ddq : ndarray, shape (k, 4)
        Positions, velocities and accelerations of the joints at ``t``.
    names : iterable of str
        The joint names.
    """
    lines = ["header:", "  stamp:", "    sec: 0", "    nanosec: 0", "  frame_id: ''",
             "joint_names:", *(f"- {name}" for name in names), "points:"]  # fmt: skip
    for k in range(t.size):
        sec, nsec = _stamp(t[k])
        lines += [
            f"- positions: {_flow(q[k])}",
            f"  velocities: {_flow(dq[k])}",
            f"  accelerations: {_flow(ddq[k])}",
            "  effort: []",
            "  time_from_start:",
            f"    sec: {sec}",
            f"    nanosec: {nsec}",
        ]
    return "\n".join(lines) + "\n"


def _limits_yaml(plan: PlanDirectory) -> str:
    lim = plan.config.manipulator.limits
    lines = ["# MoveIt joint limits of the pipescan manipulator (SI units: rad, m, s)",
             "default_velocity_scaling_factor: 1.0",
             "default_acceleration_scaling_factor: 1.0", "joint_limits:"]  # fmt: skip
    for j, name in enumerate(JOINT_NAMES):
        lines += [
            f"  {name}:",
            "    has_position_limits: true",
            f"    min_position: {_num(lim.position_min[j])}",
            f"    max_position: {_num(lim.position_max[j])}",
            "    has_velocity_limits: true",
            f"    max_velocity: {_num(lim.velocity[j])}",
            "    has_acceleration_limits: true",
            f"    max_acceleration: {_num(lim.acceleration[j])}",
            "    has_jerk_limits: true",
            f"    max_jerk: {_num(lim.jerk[j])}",
            "    has_effort_limits: false",
        ]
    return "\n".join(lines) + "\n"


def _controllers_yaml(plan: PlanDirectory, tolerance: float) -> str:
    rate = int(round(1.0 / plan.sample_time))
    joints = _flow_words(JOINT_NAMES)
    path_tol = max(10.0 * tolerance, 1e-4)
    lines = [
        "# ros2_control parameters: a joint_trajectory_controller for the pipescan manipulator",
        "controller_manager:",
        "  ros__parameters:",
        f"    update_rate: {rate}  # Hz, the plan's sample rate",
        "    joint_trajectory_controller:",
        "      type: joint_trajectory_controller/JointTrajectoryController",
        "    joint_state_broadcaster:",
        "      type: joint_state_broadcaster/JointStateBroadcaster",
        "joint_trajectory_controller:",
        "  ros__parameters:",
        f"    joints: {joints}",
        "    command_interfaces: [position]",
        "    state_interfaces: [position, velocity]",
        "    interpolation_method: splines",
        "    allow_partial_joints_goal: false",
        "    allow_nonzero_velocity_at_trajectory_end: false",
        "    constraints:",
        "      stopped_velocity_tolerance: 0.01",
        "      goal_time: 0.5",
    ]
    for name in JOINT_NAMES:
        lines += [f"      {name}:", f"        trajectory: {_num(path_tol)}",
                  f"        goal: {_num(path_tol)}"]  # fmt: skip
    return "\n".join(lines) + "\n"


def _flow_words(words: Iterable[str]) -> str:
    return "[" + ", ".join(words) + "]"


def _write_bag(path: Path, t: np.ndarray, q: np.ndarray, dq: np.ndarray, ddq: np.ndarray) -> None:
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS2_HUMBLE)
    types = store.types
    point_type, duration = types["trajectory_msgs/msg/JointTrajectoryPoint"], types[
        "builtin_interfaces/msg/Duration"]  # fmt: skip
    points = []
    for k in range(t.size):
        sec, nsec = _stamp(t[k])
        points.append(point_type(
            positions=np.array(q[k], dtype=np.float64),
            velocities=np.array(dq[k], dtype=np.float64),
            accelerations=np.array(ddq[k], dtype=np.float64),
            effort=np.zeros(0, dtype=np.float64),
            time_from_start=duration(sec=sec, nanosec=nsec),
        ))  # fmt: skip
    header = types["std_msgs/msg/Header"](stamp=types["builtin_interfaces/msg/Time"](
        sec=0, nanosec=0), frame_id="")  # fmt: skip
    msg = types[_MSGTYPE](header=header, joint_names=list(JOINT_NAMES), points=points)
    with Writer(path, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        conn = writer.add_connection(TOPIC, _MSGTYPE, typestore=store)
        writer.write(conn, 0, store.serialize_cdr(msg, _MSGTYPE))


def write_ros(
    plan: PlanDirectory, out: str | os.PathLike[str], *, tolerance: float = 1e-5
) -> RosExport:
    """Write the ROS 2 hand-off of a plan into the directory ``out`` (replaced whole).

    Parameters
    ----------
    plan : PlanDirectory
    out : path-like
        The output directory; created, or replaced as a whole.
    tolerance : float, default 1e-5
        Largest deviation of the quintic interpolation between points from any sample, per
        joint [rad or m]; ``0`` makes every sample a point.

    Returns
    -------
    RosExport
    """
    knots = select_knots(plan.t, plan.q, plan.dq, plan.ddq, tolerance=tolerance)
    k = knots.index
    t, q, dq, ddq = plan.t[k], plan.q[k], plan.dq[k], plan.ddq[k]
    target = Path(out)
    with staged_directory(target) as stage:
        atomic_write_text(stage / "joint_trajectory.yaml",
                          trajectory_yaml(t, q, dq, ddq, JOINT_NAMES))  # fmt: skip
        atomic_write_text(stage / "joint_limits.yaml", _limits_yaml(plan))
        atomic_write_text(stage / "controllers.yaml", _controllers_yaml(plan, tolerance))
        _write_bag(stage / BAG_DIR, t, q, dq, ddq)
    return RosExport(target, knots, len(plan))
