"""The writers of a plan's files, in one place (each lives in a module of its own).

* :mod:`pipescan.io.atomic`: atomic files and the staged plan directory;
* :mod:`pipescan.io.trajectory_csv`: ``trajectory.csv``, block by block;
* :mod:`pipescan.io.trajectory_h5`: ``trajectory.h5``, the binary trajectory;
* :mod:`pipescan.io.report_json`: ``report.json``.
"""

from __future__ import annotations

from pipescan.io.atomic import atomic_write_text, atomic_writer, staged_directory
from pipescan.io.columns import CSV_COLUMNS
from pipescan.io.report_json import write_report_json
from pipescan.io.trajectory_csv import CSV_CHUNK_ROWS, CsvWriter, write_trajectory_csv

__all__ = [
    "atomic_writer",
    "atomic_write_text",
    "staged_directory",
    "CSV_COLUMNS",
    "CSV_CHUNK_ROWS",
    "CsvWriter",
    "write_trajectory_csv",
    "write_report_json",
]
