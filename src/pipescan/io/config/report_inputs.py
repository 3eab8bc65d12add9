"""A plan's config rebuilt from its ``report.json``: the input tables the report records.

``report.json`` keeps every input table as used (every key, defaults filled in, ``"auto"``
values resolved), so a plan directory carries what is needed to rebuild the weld, the scan, the
part and the probe it was planned with. This is the only place outside the config builder that
reads those tables by their keys.
"""

from __future__ import annotations

from collections.abc import Mapping

from pipescan.errors import InputError
from pipescan.io.config.build import config_from_dict
from pipescan.io.config.keys import KEYS, TABLES
from pipescan.planning.plan_config import PlanConfig

__all__ = ["config_from_report", "scan_step_from_report"]


def config_from_report(report: Mapping[str, object], *, source: str = "report.json") -> PlanConfig:
    """The config a plan was made with, from the input tables of its report.

    Parameters
    ----------
    report : mapping
        The parsed ``report.json`` of a plan.
    source : str
        Where the report came from (kept on the config, named in errors).

    Raises
    ------
    InputError
        The report lacks the ``weld`` table, or a table no longer builds a config.
    """
    if not isinstance(report.get("weld"), Mapping):
        raise InputError(f"{source}: holds no weld table (not a plan's report)")
    data: dict[str, object] = {}
    for table in TABLES:
        value = report.get(table)
        if isinstance(value, Mapping):
            known = {key.name for key in KEYS.get(table, ())}
            # a table the report extends with what it measured (acquisition's speed cap) keeps
            # only its keys; the weld table's keys depend on its type and are all kept
            data[table] = {k: v for k, v in value.items() if not known or k in known}
    scan = data.get("scan")
    if isinstance(scan, dict) and scan.get("sides") is not None:
        scan.pop("side", None)  # the report names the first of the sides as the side too
    try:
        return config_from_dict(data, source=source)
    except InputError as exc:
        raise InputError(f"{source}: its input tables do not build a config: {exc}") from None


def scan_step_from_report(report: Mapping[str, object]) -> float | None:
    """``acquisition.scan_step`` [m] of a plan's report, or None where it records none."""
    table = report.get("acquisition")
    if not isinstance(table, Mapping):
        return None
    step = table.get("scan_step")
    return float(step) if isinstance(step, int | float) and step > 0 else None
