"""The plan page's pieces without a browser: its data, tables, document, identity and size."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from pipescan.io.identity import config_hash, plan_identity
from pipescan.plotting.page.data import script_json, values
from pipescan.plotting.page.tables import records_table, report_tables


def _page_data(path):
    """The page's ``window.PIPESCAN`` object, parsed from its script."""
    text = path.read_text(encoding="utf-8")
    m = re.search(r"<script>window\.PIPESCAN = (.*?);</script>", text, re.S)
    assert m is not None
    return text, json.loads(m.group(1).replace("<\\/", "</"))


def test_page_is_self_contained(small_plan_page):
    _, path = small_plan_page
    text = path.read_text(encoding="utf-8")
    assert "<script src" not in text and "<link" not in text  # every script and style inline
    markup = re.sub(r"<script>.*?</script>", "", text, flags=re.S)  # plotly.js names its site
    assert re.search(r"""(src|href)=["']https?:""", markup) is None
    for section in ("scene", "charts", "coverage", "checks", "inputs", "scan-plan"):
        assert f'id="{section}"' in text
    assert markup.count("data:image/png;base64,") == 3  # two coverage maps, one cross-section


def test_page_data_is_bounded_by_what_is_drawn(small_plan_page):
    plan, path = small_plan_page
    text, data = _page_data(path)
    n = len(plan.trajectory.t)
    # the joints are decimated to the plot's pixel columns, whatever the plan's length
    for trace in data["joints"]["data"]:
        assert len(trace["x"]) <= 2 * 1500 + 2
    assert len(data["poses"]["t"]) == min(600, n)
    assert len(text.encode()) < 12e6  # plotly.js (4.8 MB) and a few MB of a small plan


def test_arm_poses_end_at_the_transducer_point(small_plan_page):
    plan, path = small_plan_page
    from pipescan.kinematics.forward import forward

    _, data = _page_data(path)
    poses = data["poses"]
    t = np.asarray(plan.trajectory.t)
    q = np.asarray(plan.trajectory.q)
    for k in (0, len(poses["t"]) // 3, len(poses["t"]) - 1):
        i = int(np.argmin(np.abs(t - poses["t"][k])))
        tip = np.asarray(forward(plan.manipulator.design, q[i]))[:3]
        got = [poses["x"][k][-1], poses["y"][k][-1], poses["z"][k][-1]]
        assert np.allclose(got, tip, atol=1e-4)


def test_coverage_tracks_are_a_footprint_wide_on_the_surface(small_plan_page):
    plan, _ = small_plan_page
    from pipescan.planning.samples import SIDE_CODES
    from pipescan.plotting.page.scene import track_ribbon

    for side in plan.coverage.sides:
        grid = track_ribbon(plan, side)
        left, right = grid[0::3], grid[1::3]
        assert np.all(np.isnan(grid[2::3]))
        width = np.linalg.norm(right - left, axis=-1)
        assert np.allclose(width, side.footprint, rtol=1e-9)
        surface = plan.weld.surface(next(s for s in SIDE_CODES if s.value == side.side))
        # a chord of a 0.3 m pipe, half a footprint off the point: within 0.1 mm of the surface
        depth = np.abs(surface.distance(left.reshape(-1, 3)))
        assert np.nanmax(depth) < 1e-3


def test_scan_plan_document_lists_each_pass(small_plan_page):
    plan, path = small_plan_page
    text = path.read_text(encoding="utf-8")
    doc = text[text.index('<section id="scan-plan"') :]
    doc = doc[: doc.index("</section>")]
    for head in ("Part", "Probe and wedge", "Passes", "Coverage", "Limits and margins", "Causes"):
        assert f"<h3>{head}</h3>" in doc
    for p in plan.paths:
        assert f"<td>{p.side.value}</td>" in doc
    ident = plan_identity(plan.report.to_dict(), plan.report.inputs)
    assert ident["config_hash"] in doc and ident["run_id"] in doc and ident["version"] in doc
    assert "Approved (Level III)" in doc
    assert "&amp;" not in doc  # nothing escaped twice
    assert "auto" not in doc.split("<h3>Passes</h3>")[1].split("<h3>")[0]  # values as planned
    limits = doc.split("<h3>Limits and margins</h3>")[1].split("<h3>")[0]
    for body, value in plan.report.clearance_m.items():  # every body, in mm, as the report
        assert f"min clearance of {body} off the part" in limits
        assert f"{1e3 * value:.1f} mm" in limits


def test_every_report_key_is_shown_even_new_ones():
    report = {
        "schema": "pipescan.report/1", "ok": False,
        "violations": [{"check": "tilt", "value": 41.0, "limit": 40.0}],
        "causes": [{"kind": "tilt", "count": 3, "worst": 41.0, "hint": "a smaller offset"}],
        "slowdowns": [{"segment": 4, "factor": 0.5}],
        "clearance_m": {"link1": 0.1, "holder": 0.02},
        "duration_s": 12.5, "scan": {"offset": 0.02},
    }  # fmt: skip
    out = report_tables(report)
    assert "FAIL: 1 violation(s)" in out["result"]
    assert "<th>kind</th>" in out["causes"] and "a smaller offset" in out["causes"]
    assert "<th>check</th>" in out["violations"]
    m = out["measurements"]
    assert "slowdowns" in m and "<th>factor</th>" in m and "holder" in m and "12.5" in m
    assert "offset" not in m  # an input table, shown with the inputs


def test_tables_escape_html():
    assert "&lt;b&gt;" in records_table([{"a": "<b>"}])


@given(st.dictionaries(st.sampled_from(["a", "b", "c"]), st.integers(), min_size=1))
def test_config_hash_ignores_key_order_and_sees_values(table):
    reordered = dict(reversed(list(table.items())))
    assert config_hash({"t": table}) == config_hash({"t": reordered})
    changed = {k: v + 1 for k, v in table.items()}
    assert config_hash({"t": table}) != config_hash({"t": changed})


def test_script_json_cannot_close_the_script():
    text = script_json({"s": "</script><!--"})
    assert "</" not in text and "<!--" not in text
    assert json.loads(text.replace("<\\/", "</").replace("<\\!--", "<!--")) == {
        "s": "</script><!--"
    }


@pytest.mark.parametrize("x", [123456.789, -0.000123456789, 0.0, float("nan")])
def test_values_keep_six_significant_digits(x):
    (got,) = values([x])
    if np.isnan(x):
        assert got is None
    else:
        assert got == pytest.approx(x, rel=5e-6, abs=0)


def test_joint_plots_reach_the_trajectory_extremes(small_plan_page):
    plan, path = small_plan_page
    _, data = _page_data(path)
    traces = {t["name"]: t for t in data["joints"]["data"] if t["name"] != "joint limit"}
    traj = plan.trajectory
    scale = np.array([180 / np.pi, 180 / np.pi, 1.0, 180 / np.pi])
    names = ("\u03b8\u2081", "\u03b8\u2082", "d\u2083", "\u03b8\u2084")
    for quantity, arr in (("position", traj.q), ("speed", traj.dq), ("acceleration", traj.ddq)):
        full = np.asarray(arr) * scale
        for j, name in enumerate(names):
            trace = traces[f"{name} {quantity}"]
            x, y = np.asarray(trace["x"], float), np.asarray(trace["y"], float)
            assert x.shape == y.shape and np.all(np.diff(x) >= 0)
            assert y.max() == pytest.approx(full[:, j].max(), rel=1e-5, abs=1e-9)
            assert y.min() == pytest.approx(full[:, j].min(), rel=1e-5, abs=1e-9)


def test_plan_writes_no_page_without_pictures(tmp_path):
    """(With pictures, the page is written: see the batch tests, whose rows plan as the plan
    command does.)"""
    from conftest import small_config_text

    from pipescan.cli import main

    config = tmp_path / "c.toml"
    config.write_text(small_config_text(0.2, "simple"), encoding="utf-8")
    assert main(["plan", str(config), "-o", str(tmp_path / "b"), "--no-plots"]) == 0
    assert sorted(p.name for p in (tmp_path / "b").iterdir()) == ["report.json", "trajectory.csv"]
