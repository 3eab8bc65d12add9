"""CSV and JSON writers: columns, digits, empty u/v, atomic writes."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from pipescan.io import trajectory_csv
from pipescan.io.config import config_from_dict
from pipescan.io.export import CSV_COLUMNS, write_report_json, write_trajectory_csv
from pipescan.planning.planner import plan_scan


@pytest.fixture(scope="module")
def plan():
    return plan_scan(
        config_from_dict(
            {"weld": {"type": "longitudinal"}, "scan": {"span": 0.06, "sweep_length": 0.03}}
        )
    )


def test_csv_values_round_trip_to_12_digits(plan, tmp_path):
    path = write_trajectory_csv(plan.trajectory, tmp_path / "t.csv")
    lines = path.read_text().splitlines()
    assert lines[0] == ",".join(CSV_COLUMNS)
    tr = plan.trajectory
    assert len(lines) == len(tr) + 1
    ref = {
        "t": tr.t, "s": tr.s, "u": tr.u, "v": tr.v,
        **{n: tr.x[:, i] for i, n in enumerate(["x", "y", "z", "phi"])},
        **{n: tr.ddq[:, i] for i, n in enumerate(["ddq1", "ddq2", "ddq3", "ddq4"])},
    }  # fmt: skip
    idx = {n: CSV_COLUMNS.index(n) for n in ref}
    for k, line in enumerate(lines[1:]):
        fields = line.split(",")
        assert len(fields) == len(CSV_COLUMNS)
        assert int(fields[1]) == tr.segment[k]
        assert fields[2] == tr.kinds[tr.segment[k]].value
        for name, col in ref.items():
            text = fields[idx[name]]
            if math.isnan(col[k]):
                assert text == ""
            else:
                assert float(text) == pytest.approx(col[k], rel=1e-11, abs=1e-300)


def test_csv_empty_uv_only_on_approach_and_retract(plan, tmp_path):
    path = write_trajectory_csv(plan.trajectory, tmp_path / "t.csv")
    for line in path.read_text().splitlines()[1:]:
        fields = line.split(",")
        empty = fields[-2] == "" and fields[-1] == ""
        assert empty == (fields[2] in ("approach", "retract"))


def test_csv_is_written_in_chunks_and_atomically(plan, tmp_path, monkeypatch):
    monkeypatch.setattr(trajectory_csv, "CSV_CHUNK_ROWS", 100)
    target = tmp_path / "t.csv"
    write_trajectory_csv(plan.trajectory, target)
    full = target.read_text()
    assert full.count("\n") == len(plan.trajectory) + 1
    calls = {"n": 0}
    real = trajectory_csv.write_csv_rows

    def failing(block, fh):
        assert len(block) <= 100  # written in chunks
        calls["n"] += 1
        if calls["n"] == 3:
            raise RuntimeError("disk full")
        return real(block, fh)

    monkeypatch.setattr(trajectory_csv, "write_csv_rows", failing)
    with pytest.raises(RuntimeError, match="disk full"):
        write_trajectory_csv(plan.trajectory, target)
    assert target.read_text() == full  # the old file untouched
    assert [p.name for p in tmp_path.iterdir()] == ["t.csv"]  # no temporary file left
    calls["n"] = 0
    with pytest.raises(RuntimeError):
        write_trajectory_csv(plan.trajectory, tmp_path / "new.csv")
    assert not (tmp_path / "new.csv").exists()


def test_report_json_has_no_nan(plan, tmp_path):
    path = write_report_json(plan.report, tmp_path / "r.json")
    data = json.loads(path.read_text())
    assert data["schema"] == "pipescan.report/1"
    path2 = write_report_json({"a": None, "b": [1.0]}, tmp_path / "d.json")
    assert json.loads(path2.read_text()) == {"a": None, "b": [1.0]}
    with pytest.raises(ValueError):
        write_report_json({"a": float("nan")}, tmp_path / "n.json")
    assert not (tmp_path / "n.json").exists()


def test_numbers_have_at_least_12_significant_digits(plan, tmp_path):
    path = write_trajectory_csv(plan.trajectory, tmp_path / "t.csv")
    col = CSV_COLUMNS.index("x")
    values = [ln.split(",")[col] for ln in path.read_text().splitlines()[1:]]
    x = plan.trajectory.x[:, 0]
    parsed = np.array([float(v) for v in values])
    np.testing.assert_allclose(parsed, x, rtol=5e-12, atol=0)
