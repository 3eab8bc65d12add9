"""docs/config.md states the defaults of the domain dataclasses, key for key.

The page's tables are parsed (``| key | unit | default | rule |``, the weld table with a leading
``type`` column) and every default compared with the field default the config layer reads from
the dataclass, so that the two cannot drift. A default the page describes in words (``the weld's
first side``) is allowed only for a key whose field has no fixed default (``None``).
"""

from __future__ import annotations

import ast
import math
import re
from pathlib import Path

import pytest

from pipescan.geometry.welds import WELD_TYPES
from pipescan.io.config import KEYS, Key, weld_keys

PAGE = Path(__file__).resolve().parents[1] / "docs" / "config.md"


def _sections(text: str) -> dict[str, list[list[str]]]:
    """``table -> rows`` (cells stripped) of the first table under each ``## `[table]` ``."""
    out: dict[str, list[list[str]]] = {}
    current = None
    for line in text.splitlines():
        head = re.match(r"^## `\[(\w+)\]`", line)
        if head:
            current = head.group(1)
            out[current] = []
        elif line.startswith("## "):
            current = None
        elif current and line.startswith("|"):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if set("".join(cells)) <= set("-: "):  # the header's rule
                continue
            out[current].append(cells)
    return {name: rows[1:] for name, rows in out.items()}  # without the header row


def _value(text: str) -> object:
    """A default as the page writes it: ``0.45``, ``[-7.0, 1.2]``, ``pi/2``, ``"meander"``.

    Words in parentheses are a comment. Returns ``None`` for a default in words.
    """
    text = re.sub(r"\s*\([^)]*\)", "", text).strip()
    quoted = re.fullmatch(r'`"([^"]*)"`', text)
    if quoted:
        return quoted.group(1)
    try:
        tree = ast.parse(text.replace("pi", "PI"), mode="eval")
    except SyntaxError:
        return None
    allowed = (ast.Expression, ast.Constant, ast.List, ast.BinOp, ast.UnaryOp, ast.Name,
               ast.Load, ast.Add, ast.Sub, ast.Mult, ast.Div, ast.USub)  # fmt: skip
    if not all(isinstance(n, allowed) for n in ast.walk(tree)):
        return None
    if any(isinstance(n, ast.Name) and n.id != "PI" for n in ast.walk(tree)):
        return None
    return eval(compile(tree, "<docs>", "eval"), {"__builtins__": {}}, {"PI": math.pi})


def _stated(rows: list[list[str]], key_col: int, default_col: int) -> dict[str, object]:
    """``key -> stated default`` for rows whose key cell may name several keys."""
    out: dict[str, object] = {}
    for row in rows:
        names = re.findall(r"`([a-z_0-9]+)`", row[key_col])
        default = row[default_col]
        if len(names) > 1:
            parts = [p.strip() for p in default.split(",")]
            assert len(parts) == len(names), row
            values = [_value(p) for p in parts]
        else:
            values = [_value(default)]
        out.update(zip(names, values, strict=True))
    return out


def _expected(key: Key) -> object:
    default = key.default
    if hasattr(default, "value"):  # an enum member: the file's word
        return default.value
    if isinstance(default, tuple):
        return list(default)
    return default


def _assert_same(stated: dict[str, object], keys: tuple[Key, ...], where: str) -> None:
    assert set(stated) == {k.name for k in keys}, where
    for key in keys:
        want, got = _expected(key), stated[key.name]
        if got is None:
            assert want is None, f"{where}.{key.name}: the page gives no value, the field {want!r}"
        elif isinstance(want, float | int):
            assert got == pytest.approx(want, rel=0, abs=1e-15), f"{where}.{key.name}"
        elif isinstance(want, list):
            assert got == pytest.approx(want, rel=0, abs=1e-15), f"{where}.{key.name}"
        else:
            assert got == want, f"{where}.{key.name}"


SECTIONS = _sections(PAGE.read_text(encoding="utf-8"))


@pytest.mark.parametrize("table", ["design", "limits", "part", "probe", "scan", "motion", "checks"])
def test_the_page_states_the_dataclass_defaults(table):
    _assert_same(_stated(SECTIONS[table], 0, 2), KEYS[table], table)


@pytest.mark.parametrize("weld_type", list(WELD_TYPES))
def test_the_page_states_the_weld_defaults(weld_type):
    rows, current = [], None
    for row in SECTIONS["weld"]:
        current = row[0] or current
        if current == weld_type:
            rows.append(row[1:])
    assert rows, f"docs/config.md has no rows for weld type {weld_type!r}"
    _assert_same(_stated(rows, 0, 2), weld_keys(WELD_TYPES[weld_type]), f"weld ({weld_type})")


def test_the_parser_reads_what_the_page_writes():
    # a check of the checker: the forms the page uses
    assert _value("[0.0, pi - 0.2, 0.30, 0.2] (probe parked 6 cm off the pipe)") == [
        0.0, math.pi - 0.2, 0.30, 0.2]  # fmt: skip
    assert _value("pi/2") == math.pi / 2 and _value("0.45 (1.5 D)") == 0.45
    assert _value('`"meander"`') == "meander" and _value("the weld's first side") is None
    assert _value("a full turn (2 pi), or the rest of the seam") is None
    with pytest.raises(AssertionError):
        _assert_same({"a1": 0.5}, KEYS["design"][:1], "design")
