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
            {
                "weld": {"type": "longitudinal"},
                "scan": {"span": 0.06, "sweep_length": 0.03, "offset": 0.01, "spacing": 0.03},
            }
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
    idx_side = CSV_COLUMNS.index("side")
    for k, line in enumerate(lines[1:]):
        fields = line.split(",")
        assert len(fields) == len(CSV_COLUMNS)
        assert int(fields[1]) == tr.segment[k]
        assert fields[2] == tr.kinds[tr.segment[k]].value
        assert fields[idx_side] == plan.path.side.value
        for name, col in ref.items():
            text = fields[idx[name]]
            if math.isnan(col[k]):
                assert text == ""
            else:
                assert float(text) == pytest.approx(col[k], rel=1e-11, abs=1e-300)


def test_csv_empty_uv_only_on_approach_and_retract(plan, tmp_path):
    path = write_trajectory_csv(plan.trajectory, tmp_path / "t.csv")
    iu, iv = CSV_COLUMNS.index("u"), CSV_COLUMNS.index("v")
    for line in path.read_text().splitlines()[1:]:
        fields = line.split(",")
        empty = fields[iu] == "" and fields[iv] == ""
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


def _csv_table(path):
    """The CSV read back: {column: array} (kind and side as words, u/v empty -> NaN)."""
    lines = path.read_text().splitlines()
    rows = [ln.split(",") for ln in lines[1:]]
    out = {}
    for j, name in enumerate(lines[0].split(",")):
        col = [r[j] for r in rows]
        if name in ("kind", "side"):
            out[name] = col
        elif name == "segment":
            out[name] = np.array([int(c) for c in col])
        else:
            out[name] = np.array([float(c) if c else np.nan for c in col])
    return out


def test_binary_trajectory_reads_back_as_the_csv(plan, tmp_path):
    h5py = pytest.importorskip("h5py")
    from pipescan.io.trajectory_h5 import COLUMN_UNITS, read_trajectory_h5, write_trajectory_h5
    from pipescan.planning.samples import KIND_CODES, SIDE_CODES

    csv = _csv_table(write_trajectory_csv(plan.trajectory, tmp_path / "t.csv"))
    path = write_trajectory_h5(plan.trajectory.blocks(50), tmp_path / "t.h5", 0.004)
    data = read_trajectory_h5(path)
    assert list(data) == list(CSV_COLUMNS)
    words = [k.value for k in KIND_CODES]
    assert [words[c] for c in data["kind"]] == csv["kind"]
    side_words = [side.value for side in SIDE_CODES]
    assert [side_words[c] for c in data["side"]] == csv["side"]
    np.testing.assert_array_equal(data["segment"], csv["segment"])
    for name in CSV_COLUMNS:
        if name in ("kind", "segment", "side"):
            continue
        np.testing.assert_array_equal(np.isnan(data[name]), np.isnan(csv[name]), err_msg=name)
        np.testing.assert_array_equal(data[name], csv[name], err_msg=name)  # shortest repr
    with h5py.File(path) as f:
        assert f.attrs["schema"] == "pipescan.trajectory/1"
        assert f.attrs["samples"] == len(plan.trajectory)
        assert f.attrs["sample_time_s"] == 0.004
        assert f["q3"].attrs["unit"] == "m" and f["dq1"].attrs["unit"] == "rad/s"
        assert f["ddx"].attrs["unit"] == "m/s^2" and f["t"].attrs["unit"] == "s"
        assert h5py.check_enum_dtype(f["kind"].dtype) == {w: i for i, w in enumerate(words)}
        assert h5py.check_enum_dtype(f["side"].dtype) == {w: i for i, w in enumerate(side_words)}
        assert list(f.attrs["side_words"]) == side_words
    assert set(COLUMN_UNITS) == set(CSV_COLUMNS)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["t.csv", "t.h5"]  # no temporary left


def test_csv_from_blocks_equals_csv_from_the_trajectory(plan, tmp_path):
    a = write_trajectory_csv(plan.trajectory, tmp_path / "a.csv").read_bytes()
    b = write_trajectory_csv(plan.trajectory.blocks(33), tmp_path / "b.csv").read_bytes()
    assert a == b


def test_staged_directory_replaces_the_old_one_whole(tmp_path):
    from pipescan.io.atomic import staged_directory

    out = tmp_path / "deep" / "plan"
    with staged_directory(out) as stage:
        assert stage.parent == out.parent and not out.exists()
        (stage / "a.txt").write_text("one")
        (stage / "old.png").write_text("picture")
    assert sorted(p.name for p in out.iterdir()) == ["a.txt", "old.png"]
    with staged_directory(out) as stage:
        (stage / "a.txt").write_text("two")
    assert sorted(p.name for p in out.iterdir()) == ["a.txt"]  # nothing of the old run left
    assert (out / "a.txt").read_text() == "two"
    with pytest.raises(RuntimeError, match="boom"):
        with staged_directory(out) as stage:
            (stage / "a.txt").write_text("three")
            raise RuntimeError("boom")
    assert (out / "a.txt").read_text() == "two"  # the old plan untouched
    assert sorted(p.name for p in out.parent.iterdir()) == ["plan"]  # no staging left
    fresh = tmp_path / "new" / "er" / "plan"
    with pytest.raises(RuntimeError):
        with staged_directory(fresh):
            raise RuntimeError("boom")
    assert not (tmp_path / "new").exists()  # the parents it made are gone again


def test_background_sink_writes_in_order_and_raises_the_writers_error(plan):
    from pipescan.io.background import BackgroundSink

    class Keep:
        def __init__(self, fail_at=None):
            self.starts, self.fail_at = [], fail_at

        def write(self, block):
            if block.start == self.fail_at:
                raise OSError(28, "No space left on device")
            self.starts.append(block.start)

    blocks = list(plan.trajectory.blocks(50))
    keep = Keep()
    with BackgroundSink(keep, depth=1) as sink:
        for b in blocks:
            sink.write(b)
    assert keep.starts == [b.start for b in blocks]
    failing = Keep(fail_at=blocks[2].start)
    with pytest.raises(OSError, match="No space left"):
        with BackgroundSink(failing) as sink:
            for b in blocks:
                sink.write(b)
    assert failing.starts == [b.start for b in blocks[:2]]  # nothing written after the error
