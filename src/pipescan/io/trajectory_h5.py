"""``trajectory.h5``: the trajectory's columns as appendable HDF5 datasets (h5py).

The file holds one 1-D dataset per column of ``trajectory.csv``, same names, same order (the
root attribute ``columns``), each extended as the blocks arrive (chunked, so a plan of any
length streams in bounded memory). Every dataset carries its unit in the attribute ``unit``;
``segment`` is an integer, ``kind`` an HDF5 enumeration of the segment kinds (its integer code
is the index in ``kind_words``), ``side`` one of the weld sides (its code the index in
``side_words``), ``u`` and ``v`` are NaN on approach, retract and pause samples. The root
attributes also give ``schema`` (``pipescan.trajectory/1``), ``sample_time_s`` and ``samples``.

HDF5 is chosen over Parquet because appendable chunked datasets take a stream naturally (no
row groups held back, no footer to rewrite) and because the open NDE format that ultrasonic
instruments write is HDF5, so a plan and its acquisition can live side by side.
"""

from __future__ import annotations

import os
from pathlib import Path
from types import TracebackType
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from pipescan.io.atomic import atomic_temp
from pipescan.io.columns import COLUMN_UNITS, CSV_COLUMNS, block_columns
from pipescan.io.trajectory_csv import TrajectorySource, block_rows
from pipescan.planning.samples import KIND_CODES, SIDE_CODES, SampleBlock

if TYPE_CHECKING:
    import h5py

__all__ = ["H5_SCHEMA", "H5_CHUNK_ROWS", "COLUMN_UNITS", "H5Writer", "write_trajectory_h5",
           "read_trajectory_h5"]  # fmt: skip

H5_SCHEMA = "pipescan.trajectory/1"
#: Rows per HDF5 chunk.
H5_CHUNK_ROWS = 32768


class H5Writer:
    """A block sink appending a trajectory's columns to a new HDF5 file.

    Use as a context manager (or call :meth:`close`).

    Parameters
    ----------
    path : path-like
        The file to create (overwritten if it exists).
    sample_time : float
        ``T_S`` [s], stored as an attribute.
    """

    def __init__(self, path: str | os.PathLike[str], sample_time: float) -> None:
        import h5py

        self.file: h5py.File = h5py.File(path, "w")
        self.rows = 0
        f = self.file
        f.attrs["schema"] = H5_SCHEMA
        f.attrs["columns"] = list(CSV_COLUMNS)
        f.attrs["kind_words"] = [k.value for k in KIND_CODES]
        f.attrs["side_words"] = [side.value for side in SIDE_CODES]
        f.attrs["sample_time_s"] = float(sample_time)
        kind_type = h5py.enum_dtype({k.value: i for i, k in enumerate(KIND_CODES)}, basetype="i1")
        side_type = h5py.enum_dtype({s.value: i for i, s in enumerate(SIDE_CODES)}, basetype="i1")
        types = {"segment": np.dtype(np.int64), "kind": kind_type, "side": side_type}
        for name in CSV_COLUMNS:
            dtype = types.get(name, np.float64)
            ds = f.create_dataset(name, shape=(0,), maxshape=(None,), dtype=dtype,
                                  chunks=(H5_CHUNK_ROWS,))  # fmt: skip
            ds.attrs["unit"] = COLUMN_UNITS[name]

    def write(self, block: SampleBlock) -> None:
        n = len(block)
        if not n:
            return
        for name, values in block_columns(block).items():
            ds = self.file[name]
            ds.resize((self.rows + n,))
            ds[self.rows :] = values.astype(np.int8) if name in ("kind", "side") else values
        self.rows += n

    def close(self) -> None:
        """Record the sample count and close the file."""
        if self.file.id.valid:
            self.file.attrs["samples"] = self.rows
            self.file.close()

    def __enter__(self) -> H5Writer:
        return self

    def __exit__(
        self, kind: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()


def write_trajectory_h5(
    trajectory: TrajectorySource, path: str | os.PathLike[str], sample_time: float
) -> Path:
    """Write a trajectory as ``trajectory.h5``, atomically.

    Parameters
    ----------
    trajectory : Trajectory or iterable of SampleBlock
    path : path-like
        Target file; its directory must exist.
    sample_time : float
        ``T_S`` [s].

    Returns
    -------
    Path
    """
    target = Path(path)
    with atomic_temp(target) as (fd, name):
        os.close(fd)  # h5py opens the temporary by its name
        with H5Writer(name, sample_time) as writer:
            for block in block_rows(trajectory, H5_CHUNK_ROWS):
                writer.write(block)
    return target


def read_trajectory_h5(path: str | os.PathLike[str]) -> dict[str, NDArray[np.generic]]:
    """The columns of a ``trajectory.h5`` file, ``{name: array}`` in the file's column order.

    ``kind`` and ``side`` come back as their integer codes (the index in the file's
    ``kind_words`` and ``side_words``).
    """
    import h5py

    with h5py.File(path, "r") as f:
        return {str(name): np.asarray(f[str(name)][...]) for name in f.attrs["columns"]}
