"""The package's layers: imports point down only, and no two modules import each other in a loop.

The layers, top to bottom (a package may import its own modules and any lower layer):

    cli -> plotting -> io -> planning -> geometry | kinematics -> base (errors, validation)

``geometry`` and ``kinematics`` are side by side and import neither each other. The package's
``__init__`` (which re-exports the public names) and ``__main__`` stand above all of them. Every
import counts, at module level or inside a function, under ``TYPE_CHECKING`` or not.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import pipescan

ROOT = Path(pipescan.__file__).parent
RANK = {"base": 0, "kinematics": 1, "geometry": 1, "planning": 2, "io": 3, "plotting": 4, "cli": 5}


def _module_name(path: Path, root: Path = ROOT) -> str:
    rel = path.relative_to(root.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _layer(module: str) -> str | None:
    """The layer of a pipescan module; None for the top package and ``__main__``."""
    parts = module.split(".")
    if parts[0] != "pipescan":
        raise ValueError(module)
    if len(parts) == 1 or parts[1] == "__main__":
        return None
    return parts[1] if parts[1] in RANK else "base"


def _imports(path: Path, root: Path = ROOT) -> list[tuple[str, int, bool]]:
    """``(imported pipescan module, line, at module level)`` for every import in a file."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    own = _module_name(path, root)
    package = own if path.name == "__init__.py" else own.rsplit(".", 1)[0]
    top_level = {id(node) for node in tree.body}
    out: list[tuple[str, int, bool]] = []
    for node in ast.walk(tree):
        names: list[str] = []
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")
                anchor = anchor[: len(anchor) - (node.level - 1)]
                base = ".".join(anchor + ([base] if base else []))
            # ``from pipescan.geometry import welds`` imports the submodule
            names = [base]
            names += [
                f"{base}.{a.name}" for a in node.names if _is_module(f"{base}.{a.name}", root)
            ]
        for name in names:
            if name == "pipescan" or name.startswith("pipescan."):
                out.append((name, node.lineno, id(node) in top_level))
    return out


def _is_module(name: str, root: Path = ROOT) -> bool:
    rel = Path(*name.split("."))
    return (root.parent / rel).with_suffix(".py").exists() or (root.parent / rel).is_dir()


SOURCES = sorted(ROOT.rglob("*.py"))


def test_the_package_has_the_layers():
    found = {_layer(_module_name(p)) for p in SOURCES} - {None}
    assert found == set(RANK)


def upward_imports(path: Path, root: Path = ROOT) -> list[str]:
    """The imports of one file that do not point down the layers."""
    me = _layer(_module_name(path, root))
    if me is None:
        return []  # the package's __init__ and __main__ may import anything
    bad = []
    for name, line, _ in _imports(path, root):
        them = _layer(name)
        if them is None:
            bad.append(f"line {line}: {name} (the top package)")
        elif them != me and RANK[them] >= RANK[me]:
            bad.append(f"line {line}: {name} ({them} is not below {me})")
    return bad


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: str(p.relative_to(ROOT)))
def test_imports_point_down_only(path):
    bad = upward_imports(path)
    assert not bad, f"{path.relative_to(ROOT)} imports upwards or sideways: " + "; ".join(bad)


def import_cycles(sources: list[Path], root: Path = ROOT) -> list[list[str]]:
    """The groups of modules that import one another in a loop (module-level imports)."""
    graph: dict[str, set[str]] = {}
    for path in sources:
        me = _module_name(path, root)
        deps = graph.setdefault(me, set())
        for name, _, top in _imports(path, root):
            if top and name != me:
                deps.add(name)
    # Tarjan's strongly connected components; any component of more than one module is a cycle
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    cycles: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph.get(v, ()):
            if w not in graph:
                continue
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                cycles.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return cycles


def test_no_import_cycles():
    cycles = import_cycles(SOURCES)
    assert not cycles, f"import cycles: {cycles}"


def test_the_cycle_check_finds_a_loop(tmp_path):
    root = tmp_path / "pipescan"
    (root / "planning").mkdir(parents=True)
    for name in ("__init__.py", "planning/__init__.py"):
        (root / name).write_text("")
    (root / "planning" / "a.py").write_text("from pipescan.planning import b\n")
    (root / "planning" / "b.py").write_text("import pipescan.planning.a\n")
    (root / "planning" / "c.py").write_text("def f():\n    from pipescan.planning import a\n")
    sources = sorted(root.rglob("*.py"))
    assert import_cycles(sources, root) == [["pipescan.planning.a", "pipescan.planning.b"]]


def test_the_check_catches_an_upward_and_a_sideways_import(tmp_path):
    """The rule itself, on a small package tree written here."""
    root = tmp_path / "pipescan"
    for pkg in ("planning", "io", "geometry", "kinematics"):
        (root / pkg).mkdir(parents=True)
        (root / pkg / "__init__.py").write_text("")
    (root / "__init__.py").write_text("")
    (root / "io" / "config.py").write_text("from pipescan.planning import planner\n")
    (root / "planning" / "planner.py").write_text(
        "def f():\n    from pipescan.io import config\n    return config\n"
    )
    (root / "geometry" / "welds.py").write_text("import pipescan.kinematics\n")
    assert upward_imports(root / "io" / "config.py", root) == []
    assert upward_imports(root / "planning" / "planner.py", root) == [
        "line 2: pipescan.io (io is not below planning)",
        "line 2: pipescan.io.config (io is not below planning)",
    ]
    assert upward_imports(root / "geometry" / "welds.py", root) == [
        "line 1: pipescan.kinematics (kinematics is not below geometry)"
    ]
