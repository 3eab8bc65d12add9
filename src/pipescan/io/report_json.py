"""``report.json``: a plan's report as indented JSON, written atomically."""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from pathlib import Path

from pipescan.io.atomic import atomic_write_text
from pipescan.planning.checks import JSONValue, Report

__all__ = ["write_report_json"]


def write_report_json(
    report: Report | Mapping[str, JSONValue], path: str | os.PathLike[str]
) -> Path:
    """Write a report (or a plain JSON mapping) as indented JSON, atomically.

    Raises
    ------
    ValueError
        A NaN or infinite number in a plain mapping (a :class:`Report` has none: its
        ``to_dict`` writes them as null).

    Returns
    -------
    Path
        The file written.
    """
    data = report.to_dict() if isinstance(report, Report) else report
    target = Path(path)
    atomic_write_text(target, json.dumps(data, indent=2, allow_nan=False) + "\n")
    return target
