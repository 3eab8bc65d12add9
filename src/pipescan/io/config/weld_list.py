"""A plant's weld list: a CSV file with a row per weld, each a config for ``pipescan batch``.

The columns: ``id`` (required, a weld's name, also its folder's), an optional ``config``
(a base config file, relative to the CSV file), and any number named ``table.key``, each
setting that key of the config. A cell is read as a TOML value (``0.02``, ``[60.0]``,
``"auto"``, ``true``); a bare word that is not one (``meander``) is taken as a string. An
empty cell keeps the base file's value, or the built-in default's without a base file.

:func:`read_weld_list` reads the file (bad input for the whole list: :class:`InputError`);
:func:`row_tables` gives a row's config tables (a bad row: :class:`ConfigError`, which the
batch reports for that row alone).
"""

from __future__ import annotations

import csv
import re
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

from pipescan.errors import ConfigError, InputError

__all__ = ["WeldRow", "cell_value", "read_weld_list", "row_tables"]

#: A weld id: letters, digits and ``._-``, not starting with a dot (it names a folder).
ID_RULE = re.compile(r"[A-Za-z0-9_\-][A-Za-z0-9_.\-]*")
_COLUMN = re.compile(r"([a-z_][a-z0-9_]*)\.([a-z_][a-z0-9_]*)")
_BARE_WORD = re.compile(r"[A-Za-z_][A-Za-z0-9_\-]*")


@dataclass(frozen=True)
class WeldRow:
    """One weld of the list.

    Attributes
    ----------
    id : str
    line : int
        Its line in the CSV file (the header is line 1).
    config : Path or None
        The base config file (resolved against the CSV's folder), or None for the built-in
        default.
    cells : mapping of str to str
        ``table.key`` -> the cell's text, for the non-empty cells.
    """

    id: str
    line: int
    config: Path | None
    cells: Mapping[str, str] = field(default_factory=dict)


def cell_value(text: str) -> object:
    """A cell's value: TOML (``0.02``, ``[60.0]``, ``"auto"``), else a bare word as a string.

    Raises
    ------
    ValueError
        If the cell is neither a TOML value nor a bare word.
    """
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        if _BARE_WORD.fullmatch(text):
            return text
        raise ValueError(f"{text!r} is neither a TOML value nor a bare word") from None


def read_weld_list(path: str | Path) -> list[WeldRow]:
    """The rows of a weld list.

    Raises
    ------
    InputError
        If the file cannot be read, has no ``id`` column, a column that is neither ``id``,
        ``config`` nor ``table.key``, a row without an id, an id that cannot name a folder,
        or two rows with one id.
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        reason = getattr(exc, "strerror", None) or exc
        raise InputError(f"{p}: cannot read the weld list: {reason}") from None
    reader = csv.reader(text.splitlines())
    header = [h.strip() for h in next(reader, [])]
    if "id" not in header:
        raise InputError(f"{p}: the weld list has no 'id' column (header: {', '.join(header)})")
    for name in header:
        if name not in ("id", "config") and not _COLUMN.fullmatch(name):
            raise InputError(f"{p}: column {name!r} is neither id, config nor table.key")
    if len(set(header)) != len(header):
        raise InputError(f"{p}: a column is named twice")
    rows: list[WeldRow] = []
    seen: dict[str, int] = {}
    for line, raw in enumerate(reader, start=2):
        if not any(c.strip() for c in raw):
            continue  # a blank line
        cells = dict(zip(header, (c.strip() for c in raw), strict=False))
        weld_id = cells.get("id", "")
        if not ID_RULE.fullmatch(weld_id):
            raise InputError(f"{p}:{line}: id {weld_id!r} must be letters, digits and ._- "
                             "(it names the weld's folder)")  # fmt: skip
        if weld_id in seen:
            raise InputError(f"{p}:{line}: id {weld_id!r} is on line {seen[weld_id]} too")
        seen[weld_id] = line
        base = cells.get("config") or None
        keys = {k: v for k, v in cells.items() if k not in ("id", "config") and v}
        rows.append(WeldRow(weld_id, line, None if base is None else p.parent / base, keys))
    return rows


def _base_tables(config: Path | None) -> dict[str, dict[str, object]]:
    if config is None:
        text = resources.files("pipescan").joinpath("data", "default.toml").read_text("utf-8")
    else:
        try:
            text = config.read_text(encoding="utf-8-sig")
        except (OSError, UnicodeDecodeError) as exc:
            reason = getattr(exc, "strerror", None) or exc
            raise ConfigError("", f"config {config}: cannot read it: {reason}") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError("", f"config {config}: not valid TOML: {exc}") from None
    return {k: dict(v) if isinstance(v, dict) else v for k, v in data.items()}


def row_tables(row: WeldRow) -> dict[str, dict[str, object]]:
    """The config tables of ``row``: its base file's (or the built-in default's), each
    non-empty cell's key set to the cell's value.

    Raises
    ------
    ConfigError
        If the base file cannot be read or is not TOML, or a cell is not a value.
    """
    tables = _base_tables(row.config)
    for column, text in row.cells.items():
        table, key = column.split(".", 1)
        try:
            value = cell_value(text)
        except ValueError as exc:
            raise ConfigError(column, str(exc)) from None
        target = tables.setdefault(table, {})
        if not isinstance(target, dict):
            raise ConfigError(table, "is not a table in the base config")
        target[key] = value
    return tables
