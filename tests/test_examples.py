"""The numbered examples run as scripts and write what they say they write."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from PIL import Image

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"

CASES = {
    "01_branch_weld_plan.py": [
        "trajectory.csv",
        "report.json",
        "scene.png",
        "joints.png",
        "margins.png",
        "spacing.png",
        "coverage-run.png",
        "coverage-branch.png",
        "cross-section.png",
        "robot.urdf",
    ],
    "02_design_check.py": ["design_check.png"],
    "03_spacing_methods.py": ["spacing_methods.png"],
}


def test_every_example_is_covered():
    assert sorted(p.name for p in EXAMPLES.glob("[0-9][0-9]_*.py")) == sorted(CASES)


@pytest.mark.parametrize("name", sorted(CASES))
def test_example_runs(name, tmp_path):
    out = tmp_path / "out"
    proc = subprocess.run(
        [sys.executable, str(EXAMPLES / name), str(out)],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip()  # it reports what it did
    assert sorted(p.name for p in out.iterdir()) == sorted(CASES[name])
    for f in CASES[name]:
        if f.endswith(".png"):
            with Image.open(out / f) as im:
                assert im.format == "PNG" and min(im.size) > 300
    if name.startswith("01_"):  # the printed summary is the report's
        report = json.loads((out / "report.json").read_text(encoding="utf-8"))
        assert report["schema"] == "pipescan.report/1" and report["ok"] is True
        assert f"{report['duration_s']:.1f} s" in proc.stdout
