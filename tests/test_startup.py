"""A cheap start: ``import pipescan`` and the kinematics commands load no heavy library.

The package's public names load lazily (PEP 562); each still resolves through ``pipescan.X``,
``from pipescan import X`` and ``dir()``. What a fresh interpreter has imported is read from its
``sys.modules``, in a subprocess, so that this test process's own imports do not count. Start-up
time itself is measured in ``benchmarks/bench_startup.py``.
"""

from __future__ import annotations

import importlib
import json
import subprocess
import sys

import pytest

import pipescan

HEAVY = ("scipy", "matplotlib", "ruckig", "pydantic", "tqdm")


def _modules_after(code: str) -> set[str]:
    """The top-level and pipescan modules a fresh interpreter holds after running ``code``."""
    probe = (
        f"{code}\nimport json, sys\n"
        "sys.__stdout__.write('\\n' + json.dumps(sorted(sys.modules)) + '\\n')"
    )
    done = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=True, timeout=120
    )
    return set(json.loads(done.stdout.strip().splitlines()[-1]))


def _heavy(modules: set[str]) -> list[str]:
    return sorted(m for m in modules if m.split(".")[0] in HEAVY)


def test_import_pipescan_loads_no_heavy_library():
    modules = _modules_after("import pipescan")
    assert _heavy(modules) == []
    assert "numpy" not in modules
    assert not any(m.startswith(("pipescan.geometry", "pipescan.io", "pipescan.planning"))
                   for m in modules)  # fmt: skip


@pytest.mark.parametrize("name", pipescan.__all__)
def test_every_public_name_resolves(name):
    value = getattr(pipescan, name)
    assert value is not None
    assert name in dir(pipescan)
    namespace: dict[str, object] = {}
    exec(f"from pipescan import {name}", namespace)  # noqa: S102 - the import statement itself
    assert namespace[name] is value


def test_lazy_names_are_the_objects_of_their_modules():
    kinematics = importlib.import_module("pipescan.kinematics")
    assert pipescan.Design is kinematics.Design
    assert pipescan.DEFAULT_HOME is kinematics.DEFAULT_HOME
    assert pipescan.kinematics is kinematics  # a sub-package is an attribute too
    with pytest.raises(AttributeError, match=r"module 'pipescan' has no attribute 'nope'"):
        _ = pipescan.nope  # type: ignore[attr-defined]
    assert sorted(dir(pipescan)) == dir(pipescan)


@pytest.mark.parametrize(
    "argv",
    [
        ["--help"],
        ["fk", "0", "3", "0.3", "0"],
        ["fk", "0", "3", "0.3", "0", "--json"],
        ["ik", "0.5", "0", "-0.2", "3", "--all"],
    ],
)
def test_cli_help_and_kinematics_load_neither_the_config_layer_nor_heavy_libraries(argv):
    code = (
        "import contextlib, io\n"
        "from pipescan.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    try:\n"
        f"        main({argv!r})\n"
        "    except SystemExit:\n"
        "        pass\n"
    )
    modules = _modules_after(code)
    assert _heavy(modules) == []
    loaded = sorted(m for m in modules if m.startswith("pipescan."))
    assert not [m for m in loaded if m.startswith(("pipescan.io", "pipescan.geometry"))], loaded
    assert not [m for m in loaded if m.startswith(("pipescan.planning", "pipescan.plotting"))]
    if argv == ["--help"]:
        assert "numpy" not in modules  # building the parser needs the standard library only
