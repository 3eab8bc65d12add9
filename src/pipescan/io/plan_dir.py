"""Read a plan directory back: its trajectory (``trajectory.h5`` or ``trajectory.csv``), its
``report.json`` and the config rebuilt from the report's input tables.

The exporters (``pipescan export``) start from here. The binary trajectory is read when the
directory has one (it is faster and holds the same values); otherwise the CSV. Anything that
does not look like a plan -- no directory, no pipescan ``report.json``, no trajectory, missing
columns -- is refused with one :class:`~pipescan.errors.InputError` line naming the path.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from pipescan.errors import InputError
from pipescan.io.columns import CSV_COLUMNS, VECTOR_COLUMNS
from pipescan.io.config.report_inputs import config_from_report, scan_step_from_report
from pipescan.io.trajectory_h5 import read_trajectory_h5
from pipescan.planning.plan_config import PlanConfig
from pipescan.planning.samples import KIND_CODES, SIDE_CODES
from pipescan.planning.segments import SegmentKind

__all__ = ["PlanDirectory", "read_plan_dir"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class PlanDirectory:
    """A plan read back from its directory.

    Attributes
    ----------
    path : Path
        The plan directory.
    columns : mapping of str to ndarray, each shape (n,)
        The trajectory's columns by name (:data:`~pipescan.io.columns.CSV_COLUMNS`); ``kind``
        and ``side`` as their codes (the index in ``KIND_CODES`` and ``SIDE_CODES``), ``u``
        and ``v`` NaN off the scan.
    report : mapping
        The parsed ``report.json``.
    config : PlanConfig
        The config rebuilt from the report's input tables.
    """

    path: Path
    columns: Mapping[str, NDArray[np.generic]]
    report: Mapping[str, object]
    config: PlanConfig

    def __len__(self) -> int:
        return int(self.columns["t"].shape[0])

    @property
    def t(self) -> FloatArray:
        """Sample times, shape (n,) [s]."""
        return np.asarray(self.columns["t"], dtype=float)

    def vector(self, field: str) -> FloatArray:
        """An ``(n, 4)`` field: ``x, dx, ddx`` (task) or ``q, dq, ddq`` (joints)."""
        for name, names, _ in VECTOR_COLUMNS:
            if name == field:
                return np.column_stack([np.asarray(self.columns[c], dtype=float) for c in names])
        raise KeyError(field)

    @property
    def q(self) -> FloatArray:
        """Joint positions, shape (n, 4) [rad, rad, m, rad]."""
        return self.vector("q")

    @property
    def dq(self) -> FloatArray:
        """Joint velocities, shape (n, 4) [rad/s, rad/s, m/s, rad/s]."""
        return self.vector("dq")

    @property
    def ddq(self) -> FloatArray:
        """Joint accelerations, shape (n, 4) [rad/s^2, rad/s^2, m/s^2, rad/s^2]."""
        return self.vector("ddq")

    def codes(self, name: str) -> NDArray[np.int64]:
        """The integer codes of ``segment``, ``kind`` or ``side``, shape (n,)."""
        return np.asarray(self.columns[name], dtype=np.int64)

    def is_kind(self, kind: SegmentKind) -> NDArray[np.bool_]:
        """Which samples belong to segments of ``kind``, shape (n,)."""
        return self.codes("kind") == KIND_CODES.index(kind)

    @property
    def sample_time(self) -> float:
        """``T_S`` [s], the motion spec's sample time."""
        return float(self.config.motion.sample_time)

    @property
    def scan_step(self) -> float | None:
        """``acquisition.scan_step`` [m] of the report, or None where it records none."""
        return scan_step_from_report(self.report)


def _read_report(path: Path) -> dict[str, object]:
    where = path / "report.json"
    if not where.is_file():
        raise InputError(f"{path}: not a plan directory (no report.json)")
    try:
        data = json.loads(where.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        raise InputError(f"{where}: cannot be read as JSON ({exc})") from None
    if not (isinstance(data, dict) and str(data.get("schema", "")).startswith("pipescan.report/")):
        raise InputError(f"{where}: not a pipescan plan report (no pipescan.report schema)")
    return data


def _read_csv(path: Path) -> dict[str, NDArray[np.generic]]:
    import polars as pl

    try:
        header = path.open(encoding="utf-8").readline().strip().split(",")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot be read ({exc})") from None
    missing = [c for c in CSV_COLUMNS if c not in header]
    if missing:
        raise InputError(f"{path}: not a plan trajectory (no column {missing[0]!r})")
    words = {"kind": pl.String, "side": pl.String, "segment": pl.Int64}
    schema = {c: words.get(c, pl.Float64) for c in header}
    try:
        frame = pl.read_csv(path, schema_overrides=schema, columns=list(CSV_COLUMNS))
    except (pl.exceptions.PolarsError, OSError) as exc:
        raise InputError(f"{path}: cannot be read as a plan trajectory ({exc})") from None
    out: dict[str, NDArray[np.generic]] = {}
    codes = {"kind": [k.value for k in KIND_CODES], "side": [s.value for s in SIDE_CODES]}
    for name in CSV_COLUMNS:
        column = frame[name]
        if name in codes:
            table = {word: i for i, word in enumerate(codes[name])}
            values = column.to_list()
            unknown = next((v for v in values if v not in table), None)
            if unknown is not None:
                raise InputError(f"{path}: unknown {name} {unknown!r}")
            out[name] = np.fromiter((table[v] for v in values), np.int64, len(values))
        else:
            out[name] = column.to_numpy().astype(np.int64 if name == "segment" else float)
    return out


def read_plan_dir(path: str | os.PathLike[str]) -> PlanDirectory:
    """Read the plan in directory ``path``.

    Parameters
    ----------
    path : path-like
        A directory ``pipescan plan`` wrote: ``report.json`` and ``trajectory.h5`` or
        ``trajectory.csv``.

    Returns
    -------
    PlanDirectory

    Raises
    ------
    InputError
        No such directory, not a plan (no pipescan ``report.json``, no trajectory, a column
        missing), fewer than two samples, or input tables that do not build a config.
    """
    where = Path(path)
    if not where.is_dir():
        raise InputError(f"{where}: no such plan directory")
    report = _read_report(where)
    h5, csv = where / "trajectory.h5", where / "trajectory.csv"
    if h5.is_file():
        try:
            columns = read_trajectory_h5(h5)
        except (OSError, KeyError) as exc:
            raise InputError(f"{h5}: cannot be read as a plan trajectory ({exc})") from None
    elif csv.is_file():
        columns = _read_csv(csv)
    else:
        raise InputError(f"{where}: not a plan directory (no trajectory.csv or trajectory.h5)")
    if len(columns["t"]) < 2:
        raise InputError(f"{where}: the trajectory has fewer than two samples")
    config = config_from_report(report, source=str(where / "report.json"))
    return PlanDirectory(where, columns, report, config)
