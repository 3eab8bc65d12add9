"""Only the config layer knows the file's keys and raises ConfigError.

Every module of the package outside ``pipescan/io/config*`` is read with :mod:`ast`: it must not
name ``ConfigError`` (import, raise or catch it) and no string literal in it -- messages,
f-strings and docstrings alike -- may hold a file key (``scan.spacing``, ``motion.home``,
``weld.r1``, ...). Domain objects raise :class:`~pipescan.errors.ParameterError` naming the owner
and the parameter; the config layer turns that into the key.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

import pipescan

ROOT = Path(pipescan.__file__).parent
#: A file key: a table name, a dot and a key, not part of a longer dotted name.
#: (``default-design.md``, a page name, is none.)
FILE_KEY = re.compile(r"(?<![\w.\-/])(scan|motion|weld|design|limits|checks)\.(?!md\b)[a-z_]")
#: Where ConfigError may be named: the config layer, and the module that defines it.
ALLOWED = ("io/config",)
DEFINES = ("errors.py", "__init__.py")


def _outside_config() -> list[Path]:
    return sorted(
        p for p in ROOT.rglob("*.py") if not p.relative_to(ROOT).as_posix().startswith(ALLOWED)
    )


def _strings(tree: ast.AST) -> list[tuple[int, str]]:
    """``(line, text)`` of every string constant, the literal parts of f-strings included."""
    return [
        (node.lineno, node.value)
        for node in ast.walk(tree)
        if isinstance(node, ast.Constant) and isinstance(node.value, str)
    ]


def _config_error_uses(tree: ast.AST) -> list[int]:
    lines = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Name) and node.id == "ConfigError":
            lines.append(node.lineno)
        elif isinstance(node, ast.Attribute) and node.attr == "ConfigError":
            lines.append(node.lineno)
        elif isinstance(node, ast.ImportFrom) and any(a.name == "ConfigError" for a in node.names):
            lines.append(node.lineno)
    return lines


def key_strings(path: Path) -> list[str]:
    """``line: text`` of every string literal in the module that holds a file key."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    return [f"{line}: {text[:80]!r}" for line, text in _strings(tree) if FILE_KEY.search(text)]


def config_errors(path: Path) -> list[int]:
    """The lines that name ConfigError (the module defining it and the package's re-export
    aside)."""
    rel = path.relative_to(ROOT).as_posix()
    if rel in DEFINES:
        return []
    return _config_error_uses(ast.parse(path.read_text(encoding="utf-8")))


SOURCES = _outside_config()
IDS = [p.relative_to(ROOT).as_posix() for p in SOURCES]


@pytest.mark.parametrize("path", SOURCES, ids=IDS)
def test_no_file_keys_outside_the_config_layer(path):
    assert key_strings(path) == []


@pytest.mark.parametrize("path", SOURCES, ids=IDS)
def test_no_config_error_outside_the_config_layer(path):
    assert config_errors(path) == []


def test_the_checks_can_fail(tmp_path):
    bad = tmp_path / "pipescan" / "geometry" / "bad.py"
    bad.parent.mkdir(parents=True)
    bad.write_text(
        "from pipescan.errors import ConfigError\n"
        "def f(x):\n"
        "    raise ConfigError('scan.offset', f'weld.r1 = {x}: must be > 0')\n"
        "MODULE = 'pipescan.planning.scan'  # a module path is not a key\n"
        "TEXT = 'limits. are'  # nor a sentence\n"
    )
    global ROOT
    saved, ROOT = ROOT, tmp_path / "pipescan"
    try:
        assert config_errors(bad) == [1, 3]
        assert [s.split(":")[0] for s in key_strings(bad)] == ["3", "3"]
    finally:
        ROOT = saved
