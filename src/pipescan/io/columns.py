"""The columns of a written trajectory: their names, order and units, and a block's values.

``trajectory.csv`` and ``trajectory.h5`` carry the same columns, in the same order, from the
same table: ``t, segment, kind, s``, then the task and joint vectors and their rates, then the
weld coordinates ``u, v`` -- these 30 first, always in this order -- and then ``side``, the side
of the weld the sample serves.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from pipescan.planning.samples import SampleBlock

__all__ = ["CSV_COLUMNS", "COLUMN_UNITS", "VECTOR_COLUMNS", "block_columns"]

_TASK_UNITS = ("m", "m", "m", "rad")  # X, Y, Z, phi
_JOINT_UNITS = ("rad", "rad", "m", "rad")  # theta1, theta2, d3, theta4

#: The ``(n, 4)`` fields of a block and the columns they fill, with the units of the position.
VECTOR_COLUMNS: tuple[tuple[str, tuple[str, str, str, str], tuple[str, ...]], ...] = (
    ("x", ("x", "y", "z", "phi"), _TASK_UNITS),
    ("dx", ("dx", "dy", "dz", "dphi"), _TASK_UNITS),
    ("ddx", ("ddx", "ddy", "ddz", "ddphi"), _TASK_UNITS),
    ("q", ("q1", "q2", "q3", "q4"), _JOINT_UNITS),
    ("dq", ("dq1", "dq2", "dq3", "dq4"), _JOINT_UNITS),
    ("ddq", ("ddq1", "ddq2", "ddq3", "ddq4"), _JOINT_UNITS),
)
_RATE = {"x": "", "dx": "/s", "ddx": "/s^2", "q": "", "dq": "/s", "ddq": "/s^2"}

#: The columns of ``trajectory.csv`` (and the datasets of ``trajectory.h5``), in order.
CSV_COLUMNS: tuple[str, ...] = (
    "t", "segment", "kind", "s",
    *(name for _, names, _ in VECTOR_COLUMNS for name in names),
    "u", "v",
    "side",
)  # fmt: skip

#: The unit of every column (``1`` for the segment index and the kind and side codes).
COLUMN_UNITS: dict[str, str] = {
    "t": "s", "segment": "1", "kind": "1", "s": "m", "u": "m", "v": "m", "side": "1",
    **{name: unit + _RATE[field]
       for field, names, units in VECTOR_COLUMNS
       for name, unit in zip(names, units, strict=True)},
}  # fmt: skip


def block_columns(block: SampleBlock) -> dict[str, NDArray[np.generic]]:
    """A block's values by column, in :data:`CSV_COLUMNS` order (``kind`` and ``side`` as codes).

    The vector columns are views of the block's ``(n, 4)`` arrays; ``u`` and ``v`` are NaN on
    the approach, retract and pause samples.
    """
    out: dict[str, NDArray[np.generic]] = {
        "t": block.t, "segment": block.segment, "kind": block.kind, "s": block.s,
    }  # fmt: skip
    for field, names, _ in VECTOR_COLUMNS:
        arr = getattr(block, field)
        for j, name in enumerate(names):
            out[name] = arr[:, j]
    out["u"], out["v"] = block.u, block.v
    out["side"] = block.side
    return out
