"""``pipescan batch``: a weld list with good, failing and bad rows, the rerun cache, and the
same list on a Dask cluster (a ``LocalCluster`` started in this process)."""

from __future__ import annotations

import csv
import json
import time

import pytest
from conftest import small_config_text

from pipescan.cli import main
from pipescan.io.config.weld_list import cell_value, read_weld_list

SPAN = 0.3  # rad of the girth weld: a plan of a few seconds

LIST = """id,config,scan.pattern,checks.tilt_limit_deg,motion.speed,scan.span
good,circ.toml,,,,
failing,circ.toml,,0.001,,
bad-value,circ.toml,,,-3,
bad-file,missing.toml,,,,
bad-cell,circ.toml,,,,"1 2"
"""


def _summary(path):
    with open(path, encoding="utf-8", newline="") as fh:
        return list(csv.DictReader(fh))


@pytest.fixture(scope="module")
def weld_list(tmp_path_factory):
    root = tmp_path_factory.mktemp("batch")
    (root / "circ.toml").write_text(small_config_text(SPAN, "simple"), encoding="utf-8")
    (root / "welds.csv").write_text(LIST, encoding="utf-8")
    return root


@pytest.fixture(scope="module")
def first_run(weld_list):
    out = weld_list / "out"
    start = time.perf_counter()
    code = main(["batch", str(weld_list / "welds.csv"), "-o", str(out), "--workers", "2"])
    return code, out, time.perf_counter() - start, _summary(out / "summary.csv")


def test_statuses_and_exit_codes(first_run):
    code, _, _, rows = first_run
    assert code == 1  # not every row passes
    by_id = {r["id"]: r for r in rows}
    assert [r["id"] for r in rows] == ["good", "failing", "bad-value", "bad-file", "bad-cell"]
    assert (by_id["good"]["status"], by_id["good"]["exit"]) == ("pass", "0")
    assert (by_id["failing"]["status"], by_id["failing"]["exit"]) == ("fail", "1")
    assert "tilt" in by_id["failing"]["causes"]
    for bad in ("bad-value", "bad-file", "bad-cell"):
        assert by_id[bad]["status"] == "error" and by_id[bad]["exit"] == "2"
    assert "motion.speed" in by_id["bad-value"]["causes"]
    assert "missing.toml" in by_id["bad-file"]["causes"]
    assert "1 2" in by_id["bad-cell"]["causes"]
    good = by_id["good"]
    assert int(good["samples"]) > 0 and float(good["duration_s"]) > 0
    assert float(good["coverage"]) == pytest.approx(1.0, abs=1e-3)


def test_each_planned_row_has_its_plan_folder(first_run):
    _, out, _, rows = first_run
    for row in rows:
        folder = out / row["id"]
        if row["status"] == "error":
            assert not folder.exists()
            continue
        names = {p.name for p in folder.iterdir()}
        assert {"trajectory.csv", "report.json", "plan.html"} <= names
        report = json.loads((folder / "report.json").read_text(encoding="utf-8"))
        assert report["ok"] is (row["status"] == "pass")
        assert str(report["samples"]) == row["samples"]


def test_the_index_links_every_plan_page(first_run):
    _, out, _, rows = first_run
    index = (out / "index.html").read_text(encoding="utf-8")
    for row in rows:
        assert row["id"] in index
        assert (f'href="{row["id"]}/plan.html"' in index) is (row["status"] != "error")


def test_a_rerun_of_an_unchanged_list_skips_every_planned_row(first_run, weld_list):
    code, out, first_time, rows = first_run
    start = time.perf_counter()
    again = main(["batch", str(weld_list / "welds.csv"), "-o", str(out), "--workers", "2"])
    assert time.perf_counter() - start <= 0.5 * first_time
    assert again == code
    assert _summary(out / "summary.csv") == rows


def test_only_a_changed_row_is_planned_again(first_run, weld_list):
    import argparse

    from pipescan.cli.batch import _jobs

    _, out, _, rows = first_run
    changed = weld_list / "changed.csv"
    changed.write_text(LIST.replace("good,circ.toml,,,,", "good,circ.toml,,,0.02,"),
                       encoding="utf-8")  # fmt: skip
    known, jobs, reused = _jobs(argparse.Namespace(welds=str(changed)), out)
    assert [job.id for _, job in jobs] == ["good"]  # its speed changed: planned again
    assert jobs[0][1].hash != rows[0]["hash"]
    assert reused == 1 and known[1] == rows[1]  # the failing row is as it was
    assert [r["status"] for r in known[2:]] == ["error"] * 3  # bad rows are never cached


def test_dask_cluster_gives_the_same_results_and_files(first_run, weld_list, tmp_path):
    distributed = pytest.importorskip("distributed", reason="the dask extra is not installed")
    _, local_out, _, local_rows = first_run
    out = tmp_path / "out"
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster:  # fmt: skip
        code = main(["batch", str(weld_list / "welds.csv"), "-o", str(out),
                     "--scheduler", cluster.scheduler_address])  # fmt: skip
    assert code == 1
    assert _summary(out / "summary.csv") == local_rows
    for row in local_rows:
        if row["status"] == "error":
            continue
        assert ({p.name for p in (out / row["id"]).iterdir()}
                == {p.name for p in (local_out / row["id"]).iterdir()})  # fmt: skip
        a = json.loads((out / row["id"] / "report.json").read_text(encoding="utf-8")
                       .replace(str(out), ""))  # fmt: skip
        b = json.loads((local_out / row["id"] / "report.json").read_text(encoding="utf-8")
                       .replace(str(local_out), ""))  # fmt: skip
        assert a.pop("run_id") != b.pop("run_id")  # each run has its own id, and only that differs
        assert a == b
        assert (out / row["id"] / "trajectory.csv").read_bytes() == (
            local_out / row["id"] / "trajectory.csv").read_bytes()  # fmt: skip


@pytest.mark.parametrize(
    ("text", "why"),
    [
        ("config,scan.span\na.toml,1\n", "no 'id' column"),
        ("id,span\nw1,1\n", "neither id, config nor table.key"),
        ("id\nw1\nw1\n", "is on line 2 too"),
        ("id\n../up\n", "must be letters, digits"),
    ],
)
def test_an_unreadable_list_exits_2(tmp_path, capsys, text, why):
    welds = tmp_path / "welds.csv"
    welds.write_text(text, encoding="utf-8")
    assert main(["batch", str(welds), "-o", str(tmp_path / "out")]) == 2
    assert why in capsys.readouterr().err
    assert main(["batch", str(tmp_path / "none.csv"), "-o", str(tmp_path / "out")]) == 2


def test_cells_are_toml_values_or_bare_words(tmp_path):
    assert cell_value("0.02") == 0.02
    assert cell_value("[35.0, 70.0]") == [35.0, 70.0]
    assert cell_value('"auto"') == "auto"
    assert cell_value("meander") == "meander"
    assert cell_value("true") is True
    with pytest.raises(ValueError, match="neither a TOML value nor a bare word"):
        cell_value("1 2")
    welds = tmp_path / "w.csv"
    welds.write_text("id,config,scan.pattern\nw1,,meander\n\nw2,base.toml,\n", encoding="utf-8")
    rows = read_weld_list(welds)
    assert [r.id for r in rows] == ["w1", "w2"]
    assert rows[0].config is None and rows[0].cells == {"scan.pattern": "meander"}
    assert rows[1].config == tmp_path / "base.toml" and rows[1].cells == {}
    assert rows[1].line == 4
