"""The index page of a batch: a row per weld, its status and causes, a link to its plan page."""

from __future__ import annotations

import html
from collections.abc import Mapping, Sequence
from urllib.parse import quote

__all__ = ["index_page"]

_CSS = """body { font: 14px/1.45 system-ui, sans-serif; margin: 20px; color: #1f2328; }
table { border-collapse: collapse; } th, td { border: 1px solid #d0d7de; padding: 3px 8px; }
th { background: #f6f8fa; text-align: left; } td.pass { color: #1a7f37; font-weight: 600; }
td.fail, td.error { color: #cf222e; font-weight: 600; }"""


def index_page(rows: Sequence[Mapping[str, str]], pages: Mapping[str, bool]) -> str:
    """The batch's ``index.html``: the summary rows as a table, each id linked to
    ``<id>/plan.html`` where ``pages[id]`` says that page exists."""
    counts = {s: sum(r.get("status") == s for r in rows) for s in ("pass", "fail", "error")}
    cols = ("id", "status", "exit", "causes", "duration_s", "samples", "coverage")
    head = "".join(f"<th>{c}</th>" for c in cols)
    body = []
    for r in rows:
        weld = html.escape(r.get("id", ""))
        link = (f'<a href="{quote(r.get("id", ""))}/plan.html">{weld}</a>'
                if pages.get(r.get("id", "")) else weld)  # fmt: skip
        cells = [link] + [html.escape(r.get(c, "")) for c in cols[1:]]
        status = html.escape(r.get("status", ""))
        body.append("<tr>" + "".join(
            f'<td class="{status}">{c}</td>' if k == 1 else f"<td>{c}</td>"
            for k, c in enumerate(cells)) + "</tr>")  # fmt: skip
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>pipescan batch</title>
<style>{_CSS}</style></head><body>
<h1>pipescan batch: {len(rows)} welds</h1>
<p>{counts["pass"]} pass, {counts["fail"]} fail, {counts["error"]} error</p>
<table><thead><tr>{head}</tr></thead><tbody>{"".join(body)}</tbody></table>
</body></html>
"""
