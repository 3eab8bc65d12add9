"""A block sink that keeps what pictures of a plan need: every k-th sample and the extremes.

A plan of up to ``max_samples`` samples is kept whole. Past that, the stride ``k`` doubles
whenever the kept samples pass ``2 max_samples`` (and what is kept is thinned to the new
stride), so memory stays bounded whatever the plan's length. The samples at the minimum and
maximum of every column of ``x``, ``q``, ``dq``, ``ddq`` and of ``tilt`` in each block are kept
whatever the stride, so a picture shows every peak.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from pipescan.planning.samples import SAMPLE_FIELDS, SampleBlock, SegmentTiming
from pipescan.planning.trajectory import Trajectory, collect_trajectory

__all__ = ["DecimatingSink"]

_EXTREME_FIELDS = ("x", "q", "dq", "ddq", "tilt")


def _extremes(block: SampleBlock) -> NDArray[np.bool_]:
    """Mask of the samples at the min or max of a column of the extreme fields."""
    keep = np.zeros(len(block), dtype=bool)
    for name in _EXTREME_FIELDS:
        arr = getattr(block, name)
        cols = arr.reshape(len(block), -1)
        finite = np.isfinite(cols)
        for j in range(cols.shape[1]):
            if np.any(finite[:, j]):
                col = np.where(finite[:, j], cols[:, j], np.nan)
                keep[int(np.nanargmin(col))] = keep[int(np.nanargmax(col))] = True
    return keep


class DecimatingSink:
    """Keeps a plan's samples for pictures; :meth:`trajectory` gives them as a Trajectory.

    Parameters
    ----------
    max_samples : int
        Plans with at most this many samples are kept whole; longer ones are thinned to between
        ``max_samples`` and ``2 max_samples`` samples, plus the extremes of each block.

    Attributes
    ----------
    stride : int
        The current ``k``: samples whose plan index is a multiple of ``k`` are kept.
    """

    def __init__(self, max_samples: int = 200_000) -> None:
        self.max_samples = max(1, int(max_samples))
        self.stride = 1
        self._parts: list[tuple[NDArray[np.int64], NDArray[np.bool_], SampleBlock]] = []
        self._kept = 0

    def write(self, block: SampleBlock) -> None:
        index = np.arange(block.start, block.start + len(block), dtype=np.int64)
        extreme = _extremes(block)
        self._add(index, extreme, block)
        while self._kept > 2 * self.max_samples:
            self.stride *= 2
            parts, self._parts, self._kept = self._parts, [], 0
            for idx, ext, blk in parts:
                self._add(idx, ext, blk)

    def _add(
        self, index: NDArray[np.int64], extreme: NDArray[np.bool_], block: SampleBlock
    ) -> None:
        keep = (index % self.stride == 0) | extreme
        if np.all(keep):
            part = block
        else:
            part = SampleBlock(int(index[0]), **{n: getattr(block, n)[keep] for n in SAMPLE_FIELDS})
            index, extreme = index[keep], extreme[keep]
        if len(part):
            self._parts.append((index, extreme, part))
            self._kept += len(part)

    def trajectory(self, timings: Sequence[SegmentTiming], sample_time: float) -> Trajectory:
        """The kept samples, in time order, with the plan's segment timings."""
        return collect_trajectory((p for _, _, p in self._parts), timings, sample_time)
