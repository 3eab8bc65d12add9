"""``trajectory.csv``: one row per sample, written block by block.

The header row and these 31 columns, in order: ``t, segment, kind, s, x, y, z, phi, dx, dy, dz,
dphi, ddx, ddy, ddz, ddphi, q1..q4, dq1..dq4, ddq1..ddq4, u, v, side`` (the first 30 never
change; new columns come after them). ``segment`` is an integer, ``kind`` and ``side`` words,
``u`` and ``v`` are empty on approach, retract and pause rows, and every number is
written in its shortest round-trip form (at least the 12 significant digits asked; the value
read back is the float written). Rows are formatted by polars, a block at a time.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import IO

import numpy as np

from pipescan.io.atomic import atomic_writer
from pipescan.io.columns import CSV_COLUMNS, block_columns
from pipescan.planning.samples import KIND_CODES, SIDE_CODES, SampleBlock
from pipescan.planning.trajectory import Trajectory

__all__ = ["CSV_COLUMNS", "CSV_CHUNK_ROWS", "CsvWriter", "TrajectorySource", "block_rows",
           "write_csv_rows", "write_trajectory_csv"]  # fmt: skip

#: Rows formatted at once (bounds the text held in memory).
CSV_CHUNK_ROWS = 65536

#: What a trajectory writer takes: an in-memory trajectory, or a plan's blocks in time order.
TrajectorySource = Trajectory | Iterable[SampleBlock]

_WORDS = [k.value for k in KIND_CODES]
_SIDE_WORDS = [side.value for side in SIDE_CODES]


def block_rows(source: TrajectorySource, rows: int) -> Iterator[SampleBlock]:
    """The source's samples as blocks of at most ``rows`` samples, in time order."""
    blocks = source.blocks(rows) if isinstance(source, Trajectory) else source
    for block in blocks:
        for a in range(0, len(block), rows):
            if a == 0 and len(block) <= rows:
                yield block
            else:
                yield block.rows(a, a + rows)


def write_csv_rows(block: SampleBlock, fh: IO[bytes]) -> None:
    """Write the CSV rows of a block (no header) to a binary file, UTF-8."""
    import polars as pl

    values = block_columns(block)
    columns = []
    for name, arr in values.items():
        if name == "kind":
            columns.append(pl.Series("kind", _WORDS).gather(block.kind))
        elif name == "side":
            columns.append(pl.Series("side", _SIDE_WORDS).gather(block.side))
        elif name in ("u", "v"):  # empty on the approach, retract and pause rows
            columns.append(pl.Series(name, arr, nan_to_null=True))
        else:
            columns.append(pl.Series(name, np.ascontiguousarray(arr)))
    pl.DataFrame(columns).write_csv(fh, include_header=False)


class CsvWriter:
    """A block sink writing ``trajectory.csv`` rows to an open binary file (header first).

    Parameters
    ----------
    fh : binary file object
    """

    def __init__(self, fh: IO[bytes]) -> None:
        self.fh = fh
        self.rows = 0
        fh.write((",".join(CSV_COLUMNS) + "\n").encode("ascii"))

    def write(self, block: SampleBlock) -> None:
        for chunk in block_rows((block,), CSV_CHUNK_ROWS):
            write_csv_rows(chunk, self.fh)
            self.rows += len(chunk)


def write_trajectory_csv(trajectory: TrajectorySource, path: str | os.PathLike[str]) -> Path:
    """Write a trajectory as ``trajectory.csv``, atomically.

    Parameters
    ----------
    trajectory : Trajectory or iterable of SampleBlock
        The samples, in time order.
    path : path-like
        Target file; its directory must exist.

    Returns
    -------
    Path
        The file written.
    """
    target = Path(path)
    with atomic_writer(target, "wb") as fh:
        writer = CsvWriter(fh)
        for block in block_rows(trajectory, CSV_CHUNK_ROWS):
            writer.write(block)
    return target
