"""The base of the checks: an accumulator of the worst sample of each segment, block by block."""

from __future__ import annotations

import abc
from collections.abc import Callable, Sequence

import numpy as np
from numpy.typing import NDArray

from pipescan.planning.checks.report import Violation
from pipescan.planning.samples import KIND_CODES, MotionKind, SampleBlock

__all__ = ["LIMIT_RTOL", "Check", "WorstPerSegment", "worst_per_segment"]

#: Relative slack before a value counts as past its limit.
LIMIT_RTOL = 1e-9


def worst_per_segment(excess: NDArray[np.float64], segment: NDArray[np.int64]) -> list[int]:
    """Indices of the worst sample (largest positive ``excess``) of each segment that has one.

    Of equal excesses the first sample wins.
    """
    idx = np.flatnonzero(excess > 0.0)
    if idx.size == 0:
        return []
    order = np.lexsort((-excess[idx], segment[idx]))
    idx = idx[order]
    first = np.concatenate([[True], segment[idx][1:] != segment[idx][:-1]])
    return [int(i) for i in idx[first]]


def _fmt(x: float) -> str:
    return f"{x:.6g}"


class WorstPerSegment:
    """The worst sample of each segment where a check's ``excess`` is positive, over blocks.

    Parameters
    ----------
    check : str
        The check's name.
    limit : float
        The limit broken (for the violation).
    what : str
        What is measured, for the message (``"|dq| of theta1"``).
    joint : str, optional
        The joint of a joint check.
    """

    def __init__(self, check: str, limit: float, what: str, joint: str | None = None) -> None:
        self.check, self.limit, self.what, self.joint = check, float(limit), what, joint
        self._worst: dict[int, tuple[float, float, float, int]] = {}  # seg: excess, value, t, kind
        self._kept: dict[int, object] = {}  # seg: what ``keep`` gave for its worst sample

    def update(
        self,
        block: SampleBlock,
        excess: NDArray[np.float64],
        values: NDArray[np.float64],
        keep: Callable[[int], object] | None = None,
    ) -> None:
        """Take a block's ``excess`` over the limit and the ``values`` measured, shape (n,);
        ``keep(k)``, if given, is called for each new worst sample ``k`` and its result kept
        for :meth:`kept`."""
        for k in worst_per_segment(excess, block.segment):
            seg, e = int(block.segment[k]), float(excess[k])
            old = self._worst.get(seg)
            if old is None or e > old[0]:  # a later block wins only when strictly worse
                self._worst[seg] = (e, float(values[k]), float(block.t[k]), int(block.kind[k]))
                if keep is not None:
                    self._kept[seg] = keep(k)

    def kept(self, segment: int) -> object:
        """What ``keep`` gave for the worst sample of ``segment``."""
        return self._kept[segment]

    def violations(self) -> list[Violation]:
        """One violation per segment that broke the limit, in segment order."""
        out = []
        for seg in sorted(self._worst):
            _, value, t, code = self._worst[seg]
            out.append(
                Violation(
                    check=self.check, segment=seg, t=t, value=value, limit=self.limit,
                    joint=self.joint,
                    message=(
                        f"{self.check}: {self.what} = {_fmt(value)} breaks the limit "
                        f"{_fmt(self.limit)} in segment {seg} ({KIND_CODES[code].value}) at "
                        f"t = {t:.6g} s"
                    ),
                )
            )  # fmt: skip
        return out


class Check(abc.ABC):
    """One check, fed block by block in time order; its measurements are read at the end."""

    @abc.abstractmethod
    def update(self, block: SampleBlock, motions: Sequence[MotionKind]) -> None:
        """Take the next block; ``motions[i]`` is how segment ``i`` moves."""

    @abc.abstractmethod
    def violations(self) -> list[Violation]:
        """The violations found: the worst sample per segment (and joint)."""
