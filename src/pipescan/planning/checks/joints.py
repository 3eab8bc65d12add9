"""The joint checks: position, velocity, acceleration and jerk within the joint limits.

``joint_jerk`` measures ``dddq``, the backward difference ``(ddq[k] - ddq[k-1]) / T_S``
assigned to sample ``k`` (0 at the plan's first sample); for the joint-space moves it is the
mean of the profile's piecewise-constant jerk over the step, hence never above its max. The
check keeps the last ``ddq`` of the previous block.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from pipescan.kinematics.manipulator import JOINT_NAMES, JointLimits
from pipescan.planning.checks.report import Violation
from pipescan.planning.checks.worst import LIMIT_RTOL, Check, WorstPerSegment
from pipescan.planning.samples import MotionKind, SampleBlock

__all__ = ["JointPositionCheck", "JointRateCheck", "JointJerkCheck", "joint_rate_checks"]


class JointPositionCheck(Check):
    """``position_min <= q <= position_max`` per joint (check ``joint_position``).

    Attributes
    ----------
    worst_scan_pose : dict
        ``(joint index, over)`` -> the configuration ``q``, shape (4,), of the scan sample (a
        Cartesian segment's) that passes that joint's max (``over``) or min the farthest: what
        the causes of an out-of-reach weld are worked out from.
    """

    def __init__(self, limits: JointLimits) -> None:
        self.worst_scan_pose: dict[tuple[int, bool], NDArray[np.float64]] = {}
        self._scan_excess: dict[tuple[int, bool], float] = {}
        self.qmin = np.asarray(limits.position_min, dtype=float)
        self.qmax = np.asarray(limits.position_max, dtype=float)
        self._over = [WorstPerSegment("joint_position", float(self.qmax[j]), j_name, j_name)
                      for j, j_name in enumerate(JOINT_NAMES)]  # fmt: skip
        self._under = [WorstPerSegment("joint_position", float(self.qmin[j]), j_name, j_name)
                       for j, j_name in enumerate(JOINT_NAMES)]  # fmt: skip

    def update(self, block: SampleBlock, motions: Sequence[MotionKind]) -> None:
        cartesian = np.array([m is MotionKind.CARTESIAN for m in motions], dtype=bool)
        scan = cartesian[block.segment] if len(block) else np.zeros(0, dtype=bool)
        for j in range(len(JOINT_NAMES)):
            q = block.q[:, j]
            slack_hi = LIMIT_RTOL * max(abs(self.qmax[j]), 1.0)
            slack_lo = LIMIT_RTOL * max(abs(self.qmin[j]), 1.0)
            over, under = q - self.qmax[j] - slack_hi, self.qmin[j] - q - slack_lo
            self._over[j].update(block, over, q)
            self._under[j].update(block, under, q)
            for key, excess in (((j, True), over), ((j, False), under)):
                self._keep_scan_pose(key, np.where(scan, excess, -np.inf), block.q)

    def _keep_scan_pose(
        self, key: tuple[int, bool], excess: NDArray[np.float64], q: NDArray[np.float64]
    ) -> None:
        if not excess.size:
            return
        k = int(np.argmax(excess))
        if excess[k] > max(0.0, self._scan_excess.get(key, 0.0)):
            self._scan_excess[key] = float(excess[k])
            self.worst_scan_pose[key] = np.array(q[k], dtype=float)

    def violations(self) -> list[Violation]:
        out: list[Violation] = []
        for over, under in zip(self._over, self._under, strict=True):
            out += over.violations() + under.violations()
        return out


class JointRateCheck(Check):
    """``|rate| <= limit`` per joint, for one rate of the block (``dq`` or ``ddq``).

    Parameters
    ----------
    check : str
        ``joint_velocity`` or ``joint_acceleration``.
    field : str
        The block's field: ``dq`` or ``ddq``.
    limits : array_like, shape (4,)
        The per-joint limits.
    label : str
        The rate in the message (``|dq|``).

    Attributes
    ----------
    max_abs : ndarray, shape (4,)
        The largest ``|rate|`` seen per joint.
    """

    def __init__(self, check: str, field: str, limits: NDArray[np.float64], label: str) -> None:
        self.field = field
        self.limits = np.asarray(limits, dtype=float)
        self.max_abs = np.zeros(len(JOINT_NAMES))
        self._worst = [WorstPerSegment(check, float(self.limits[j]), f"{label} of {name}", name)
                       for j, name in enumerate(JOINT_NAMES)]  # fmt: skip

    def rates(self, block: SampleBlock) -> NDArray[np.float64]:
        """The block's rate, shape (n, 4)."""
        rate: NDArray[np.float64] = getattr(block, self.field)
        return rate

    def update(self, block: SampleBlock, motions: Sequence[MotionKind]) -> None:
        values = np.abs(self.rates(block))
        if len(values):
            self.max_abs = np.maximum(self.max_abs, values.max(axis=0))
        for j, worst in enumerate(self._worst):
            col = values[:, j]
            worst.update(block, col - self.limits[j] * (1.0 + LIMIT_RTOL), col)

    def violations(self) -> list[Violation]:
        return [v for worst in self._worst for v in worst.violations()]


class JointJerkCheck(JointRateCheck):
    """``|dddq| <= jerk`` per joint, ``dddq`` the backward difference of ``ddq`` on the grid."""

    def __init__(self, limits: NDArray[np.float64], sample_time: float) -> None:
        super().__init__("joint_jerk", "ddq", limits, "|dddq|")
        self.sample_time = float(sample_time)
        self._last: NDArray[np.float64] | None = None  # ddq of the previous block's last sample

    def rates(self, block: SampleBlock) -> NDArray[np.float64]:
        ddq = block.ddq
        if not len(ddq):
            return np.zeros((0, len(JOINT_NAMES)))
        prev = ddq[:1] if self._last is None else self._last[None, :]  # 0 at the first sample
        out = np.diff(np.concatenate([prev, ddq]), axis=0) / self.sample_time
        self._last = ddq[-1].copy()
        return out


def joint_rate_checks(limits: JointLimits, sample_time: float) -> tuple[JointRateCheck, ...]:
    """The velocity, acceleration and jerk checks of the joint limits, in that order."""
    return (
        JointRateCheck("joint_velocity", "dq", np.asarray(limits.velocity, dtype=float), "|dq|"),
        JointRateCheck("joint_acceleration", "ddq", np.asarray(limits.acceleration, dtype=float),
                       "|ddq|"),  # fmt: skip
        JointJerkCheck(np.asarray(limits.jerk, dtype=float), sample_time),
    )
