"""A plan's report in the file's words: messages naming file keys, ``"auto"`` values resolved.

The planner names parameters as ``Owner.parameter`` (``ScanSpec.spacing``) in the hints of its
violations and causes, and knows the scan's ``"auto"`` values only as the numbers it chose.
Before a report is printed or written, :func:`report_for_file` turns every such name into its
file key (``scan.spacing``) and puts the chosen numbers into the report's copy of the
``scan`` table.
"""

from __future__ import annotations

import dataclasses

from pipescan.io.config.keys import KEYS, keys_in
from pipescan.planning.checks import Report
from pipescan.planning.coverage.part import AUTO
from pipescan.planning.scan_spec import ScanSpec

__all__ = ["report_for_file"]


def report_for_file(report: Report, scan: ScanSpec) -> Report:
    """``report`` with file keys in its messages and hints and the resolved ``scan`` values in
    its inputs.

    Parameters
    ----------
    report : Report
        As the planner made it.
    scan : ScanSpec
        The scan as planned (every ``"auto"`` value resolved).
    """
    violations = tuple(dataclasses.replace(v, message=keys_in(v.message))
                       for v in report.violations)  # fmt: skip
    causes = tuple(dataclasses.replace(c, hint=keys_in(c.hint)) for c in report.causes)
    inputs = dict(report.inputs)
    table = inputs.get("scan")
    if isinstance(table, dict):
        table = dict(table)
        for key in KEYS["scan"]:
            if key.owner is ScanSpec and table.get(key.name) == AUTO:
                table[key.name] = getattr(scan, key.parameter)
        inputs["scan"] = table
    return dataclasses.replace(report, violations=violations, causes=causes, inputs=inputs)
