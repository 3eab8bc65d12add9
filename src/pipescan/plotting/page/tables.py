"""HTML tables of a report and of a config, written generically from their JSON objects.

Any key of the report is shown, whatever its shape: a number or a word in a row of its own,
a list of numbers on one line, an object as a nested table, and a list of objects (the
violations, the causes) as a table with a column per key. So keys added to the report later
appear on the page without a change here.
"""

from __future__ import annotations

import html
import math
from collections.abc import Mapping, Sequence
from typing import TypeGuard

__all__ = ["INPUT_TABLES", "format_value", "key_value_table", "records_table", "report_tables"]

#: The config tables a report carries as its inputs (shown as the plan's inputs, not results).
INPUT_TABLES = ("design", "limits", "weld", "part", "probe", "scan", "acquisition", "bodies",
                "motion", "checks")  # fmt: skip
#: Report keys that have a section of their own on the page.
_OWN_SECTION = ("schema", "ok", "violations", "causes")


def format_value(value: object) -> str:
    """One value as escaped HTML text: floats to 6 significant digits, lists joined."""
    if value is None:
        return "\u2013"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return html.escape(f"{value:.6g}" if math.isfinite(value) else str(value))
    if isinstance(value, str):
        return html.escape(value)
    if isinstance(value, Sequence):
        return "[" + ", ".join(format_value(v) for v in value) + "]"
    return html.escape(str(value))


def _is_records(value: object) -> TypeGuard[Sequence[Mapping[str, object]]]:
    return (isinstance(value, Sequence) and not isinstance(value, str) and len(value) > 0
            and all(isinstance(v, Mapping) for v in value))  # fmt: skip


def _cell(value: object) -> str:
    if isinstance(value, Mapping):
        return key_value_table(value)
    if _is_records(value):
        return records_table(value)  # type: ignore[arg-type]
    return format_value(value)


def key_value_table(obj: Mapping[str, object], css: str = "kv") -> str:
    """A two-column table, a row per key; objects nest."""
    rows = "".join(f"<tr><th>{html.escape(str(k))}</th><td>{_cell(v)}</td></tr>"
                   for k, v in obj.items())  # fmt: skip
    return f'<table class="{css}">{rows}</table>'


def records_table(records: Sequence[Mapping[str, object]], css: str = "records") -> str:
    """A table with a column per key that any record has (in first-seen order)."""
    keys: list[str] = []
    for rec in records:
        keys.extend(k for k in rec if k not in keys)
    head = "".join(f"<th>{html.escape(k)}</th>" for k in keys)
    body = "".join("<tr>" + "".join(f"<td>{_cell(rec.get(k))}</td>" for k in keys) + "</tr>"
                   for rec in records)  # fmt: skip
    return f'<table class="{css}"><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>'


def report_tables(report: Mapping[str, object]) -> dict[str, str]:
    """The report's HTML pieces: ``result``, ``violations``, ``causes``, ``measurements``.

    ``measurements`` holds every key that is neither an input table nor one of the others,
    in the report's order.
    """
    ok = bool(report.get("ok"))
    violations = report.get("violations")
    count = len(violations) if _is_records(violations) else 0
    result = (f'<p class="result {"pass" if ok else "fail"}">'
              f'{"PASS: every check holds" if ok else f"FAIL: {count} violation(s)"}'
              "</p>")  # fmt: skip
    causes = report.get("causes")
    rest = {k: v for k, v in report.items() if k not in _OWN_SECTION and k not in INPUT_TABLES}
    return {
        "result": result,
        "violations": records_table(violations) if _is_records(violations) else
        "<p>No violation.</p>",
        "causes": records_table(causes) if _is_records(causes) else (
            "<p>No cause: nothing failed.</p>" if ok else "<p>The report names no causes.</p>"),
        "measurements": key_value_table(rest),
    }  # fmt: skip
