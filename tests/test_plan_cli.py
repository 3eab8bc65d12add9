"""`pipescan plan`: files, exit codes 0 / 1, the summary, pictures on request."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from pipescan.cli import main
from pipescan.io.export import CSV_COLUMNS

REPORT_KEYS = ["schema", "ok", "violations", "duration_s", "path_length_m", "samples", "segments",
               "min_d3_m", "min_rho_m", "max_tilt_deg", "max_abs_dq", "max_abs_ddq", "limits",
               "design", "weld", "scan", "motion", "checks", "spacing"]  # fmt: skip

SMALL = """
[weld]
type = "branch"
[scan]
span = 0.15
{scan}
[checks]
{checks}
"""


def _write(tmp_path, scan="", checks=""):
    cfg = tmp_path / "plan.toml"
    cfg.write_text(SMALL.format(scan=scan, checks=checks))
    return cfg


def test_plan_passes_exit_0_and_writes_files(tmp_path, capsys):
    out = tmp_path / "deep" / "out"  # created with its parents
    rc = main(["plan", str(_write(tmp_path)), "--no-plots", "-o", str(out)])
    captured = capsys.readouterr()
    assert rc == 0, captured
    assert sorted(p.name for p in out.iterdir()) == ["report.json", "trajectory.csv"]
    header = (out / "trajectory.csv").read_text().splitlines()[0]
    assert header == ",".join(CSV_COLUMNS)
    assert header.startswith(  # the first 30 columns never change; new ones come after
        "t,segment,kind,s,x,y,z,phi,dx,dy,dz,dphi,ddx,ddy,ddz,ddphi,"
        "q1,q2,q3,q4,dq1,dq2,dq3,dq4,ddq1,ddq2,ddq3,ddq4,u,v,"
    )
    assert header.split(",")[30] == "side"
    report = json.loads((out / "report.json").read_text())
    for key in REPORT_KEYS:
        assert key in report, key
    assert report["schema"] == "pipescan.report/1" and report["ok"] is True
    assert report["violations"] == []
    rows = (out / "trajectory.csv").read_text().splitlines()[1:]
    assert len(rows) == report["samples"]
    assert "PASS" in captured.out and "segments" in captured.out and "duration" in captured.out
    assert "min |d3|" in captured.out and "tilt" in captured.out


def test_plan_that_breaks_a_limit_exits_1_with_violations_and_files(tmp_path, capsys):
    cfg = _write(tmp_path, scan="start_angle = 0.7", checks="tilt_limit_deg = 20.0")
    out = tmp_path / "out"
    rc = main(["plan", str(cfg), "--no-plots", "-o", str(out)])
    captured = capsys.readouterr()
    assert rc == 1
    report = json.loads((out / "report.json").read_text())
    assert report["ok"] is False and report["violations"]
    for v in report["violations"]:
        assert set(v) >= {"check", "segment", "t", "value", "limit", "message"}
        assert v["check"] == "tilt" and v["value"] > v["limit"] == 20.0
    assert (out / "trajectory.csv").exists()
    assert "FAIL" in captured.out
    (cause,) = report["causes"]  # every tilt violation has the one cause
    assert cause["kind"] == "tilt" and cause["count"] == len(report["violations"])
    assert cause["hint"] in captured.out and "checks.tilt_limit_deg" in cause["hint"]
    assert f"{len(report['violations'])} violations from 1 cause" in captured.out


def test_default_plan_help_lists_flags(capsys):
    with pytest.raises(SystemExit) as info:
        main(["plan", "--help"])
    assert info.value.code == 0
    text = capsys.readouterr().out
    for flag in ("--no-plots", "--animate", "-o"):
        assert flag in text


def test_plan_writes_pictures_and_animation_on_request(tmp_path, capsys, monkeypatch):
    pytest.importorskip("matplotlib")
    from pipescan.plotting import animation

    calls = []

    def fake_animation(plan, path, **kwargs):  # the GIF itself is tested with its writer
        calls.append((plan, path))
        path.write_bytes(b"GIF89a")
        return path

    monkeypatch.setattr(animation, "write_animation", fake_animation)
    cfg = tmp_path / "tiny.toml"
    cfg.write_text(
        '[weld]\ntype = "circumferential"\n[scan]\npattern = "simple"\nspan = 0.05\n'
        "[probe]\nangles_deg = [35, 70]\n[motion]\nsample_time = 0.05\n"
    )
    out = tmp_path / "out"
    gif = tmp_path / "scan.gif"
    rc = main(["plan", str(cfg), "-o", str(out), "--animate", str(gif)])
    text = capsys.readouterr().out
    assert rc == 0
    names = {p.name for p in out.iterdir()}
    assert {"trajectory.csv", "report.json"} <= names
    pngs = [n for n in names if n.endswith(".png")]
    assert pngs and all((out / n).stat().st_size > 0 for n in pngs)
    # written beside its target under a temporary name, put in place right after the plan
    assert len(calls) == 1 and calls[0][1].parent == gif.parent and calls[0][0].report.ok
    assert gif.is_file() and not calls[0][1].exists()
    assert str(gif) in text


def test_csv_rows_parse_and_kinds_are_words(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["plan", str(_write(tmp_path)), "--no-plots", "-o", str(out)]) == 0
    capsys.readouterr()
    lines = (out / "trajectory.csv").read_text().splitlines()
    kinds = {ln.split(",")[2] for ln in lines[1:]}
    assert kinds == {"approach", "sweep", "index", "retract"}
    t = np.array([float(ln.split(",", 1)[0]) for ln in lines[1:]])
    assert np.all(np.diff(t) > 0)


@pytest.mark.parametrize("below", ["", "sub/dir"])
def test_output_path_that_is_a_file_is_bad_input(tmp_path, capsys, monkeypatch, below):
    from pipescan.planning import planner

    def no_planning(*args, **kwargs):
        raise AssertionError("planned although the output directory cannot be made")

    monkeypatch.setattr(planner, "plan_scan", no_planning)
    monkeypatch.setattr(planner, "stream_plan", no_planning)
    blocker = tmp_path / "out"
    blocker.write_text("not a directory")
    target = blocker / below if below else blocker
    rc = main(["plan", str(_write(tmp_path)), "--no-plots", "-o", str(target)])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1
    assert f"cannot write the plan there: {str(blocker)!r} is not a directory" in err[0]
    assert blocker.read_text() == "not a directory"


def test_builtin_default_plan_passes_every_check(tmp_path, capsys):
    out = tmp_path / "out"
    rc = main(["plan", "--no-plots", "-o", str(out)])
    text, err = capsys.readouterr()
    assert rc == 0, text
    assert err == ""  # no progress bar when stderr is not a terminal
    report = json.loads((out / "report.json").read_text())
    assert report["ok"] is True and report["violations"] == []
    assert report["weld"] == {"type": "branch", "r1": 0.3, "r2": 0.35, "z0k": -0.8, "gamma": 0.0}
    assert report["scan"]["pattern"] == "meander" and report["scan"]["side"] == "run"
    assert report["max_tilt_deg"] <= report["checks"]["tilt_limit_deg"]
    assert "<built-in default>" in text


@pytest.mark.parametrize(
    ("gif", "match"),
    [
        (
            "missing-dir/scan.gif",
            r"--animate .*missing-dir/scan\.gif.*: directory .* does not exist",
        ),
        ("scan.mp4", r"--animate must name a \.gif file"),
    ],
)
def test_bad_animation_path_is_refused_before_any_file(tmp_path, capsys, gif, match):
    out = tmp_path / "out"
    rc = main(["plan", str(_write(tmp_path)), "--no-plots", "-o", str(out),
               "--animate", str(tmp_path / gif)])  # fmt: skip
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert rc == 2 and len(lines) == 1 and re.search(match, lines[0]), captured.err
    assert not out.exists() and captured.out == ""


def test_sample_time_longer_than_a_segment_is_bad_input(tmp_path, capsys):
    cfg = tmp_path / "plan.toml"
    cfg.write_text(SMALL.format(scan="", checks="") + "[motion]\nsample_time = 5.0\n")
    out = tmp_path / "out"
    rc = main(["plan", str(cfg), "--no-plots", "-o", str(out)])
    lines = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(lines) == 1
    assert re.search(
        r"^pipescan: error: motion\.sample_time = 5\.0: must be short enough that every "
        r"segment gets a sample; \d+ of \d+ get none, the first segment 1 \(approach, ",
        lines[0],
    ), lines[0]
    assert not out.exists()


def test_write_failure_leaves_no_files_and_no_new_directory(tmp_path, capsys, monkeypatch):
    from pipescan.io import export

    def disk_full(report, path):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(export, "write_report_json", disk_full)  # after the CSV is written
    out = tmp_path / "new" / "out"
    rc = main(["plan", str(_write(tmp_path)), "--no-plots", "-o", str(out)])
    lines = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(lines) == 1
    assert "cannot write the plan there: No space left on device" in lines[0]
    assert not (tmp_path / "new").exists()


def test_failed_animation_write_leaves_no_files(tmp_path, capsys, monkeypatch):
    pytest.importorskip("matplotlib")
    from pipescan.plotting import animation

    def disk_full(plan, path, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(animation, "write_animation", disk_full)
    out = tmp_path / "out"
    gif = tmp_path / "scan.gif"
    rc = main(["plan", str(_write(tmp_path)), "--no-plots", "-o", str(out), "--animate", str(gif)])
    lines = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(lines) == 1
    assert lines[0] == (
        f"pipescan: error: --animate {gif}: cannot write the plan there: No space left on device"
    )
    assert not out.exists() and not gif.exists()


def test_animation_into_the_new_output_directory_is_accepted(tmp_path, capsys, monkeypatch):
    """``-o OUT --animate OUT/scan.gif`` with OUT not there yet: OUT is created with the plan."""
    from pipescan.plotting import animation

    def fake_animation(plan, path, **kwargs):
        path.write_bytes(b"GIF89a")
        return path

    monkeypatch.setattr(animation, "write_animation", fake_animation)
    out = tmp_path / "new" / "out"
    rc = main(["plan", str(_write(tmp_path)), "--no-plots", "-o", str(out),
               "--animate", str(out / "scan.gif")])  # fmt: skip
    captured = capsys.readouterr()
    assert rc == 0, captured.err
    assert (out / "scan.gif").read_bytes() == b"GIF89a"
    assert (out / "trajectory.csv").exists()


def _snapshot(d):
    return {p.name: p.read_bytes() for p in sorted(d.iterdir())}


def test_plan_directory_is_replaced_whole(tmp_path, capsys):
    """A second run replaces the plan directory: nothing of an earlier run is left beside it
    (the earlier writer left an old run's pictures beside the new trajectory)."""
    out = tmp_path / "out"
    assert main(["plan", str(_write(tmp_path)), "--no-plots", "-o", str(out)]) == 0
    capsys.readouterr()
    (out / "01_overview.png").write_bytes(b"old picture")
    (out / "trajectory.csv").write_text("old")
    rc = main(["plan", str(_write(tmp_path)), "--no-plots", "-o", str(out)])
    text = capsys.readouterr().out
    assert rc == 0
    assert sorted(p.name for p in out.iterdir()) == ["report.json", "trajectory.csv"]
    assert (out / "trajectory.csv").read_text().startswith("t,segment,kind")
    assert str(out / "trajectory.csv") in text and ".staging" not in text
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out", "plan.toml"]  # no leftovers


def test_bad_input_found_while_planning_leaves_the_old_plan_untouched(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["plan", str(_write(tmp_path)), "--no-plots", "-o", str(out)]) == 0
    capsys.readouterr()
    before = _snapshot(out)
    bad = tmp_path / "bad.toml"
    bad.write_text(SMALL.format(scan="", checks="") + "[motion]\nsample_time = 5.0\n")
    rc = main(["plan", str(bad), "--no-plots", "--binary", "-o", str(out)])
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert rc == 2 and len(lines) == 1
    assert lines[0].startswith("pipescan: error: motion.sample_time = 5.0: must be short")
    assert captured.out == ""
    assert _snapshot(out) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.toml", "out", "plan.toml"]


def test_a_directory_of_other_files_is_not_replaced(tmp_path, capsys):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("keep me")
    rc = main(["plan", str(_write(tmp_path)), "--no-plots", "-o", str(out)])
    lines = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(lines) == 1
    assert re.search(r"-o .*mine: holds 'notes\.txt', which is not a file of a plan", lines[0])
    assert _snapshot(out) == {"notes.txt": b"keep me"}


def test_a_directory_of_pictures_that_holds_no_plan_is_not_replaced(tmp_path, capsys):
    """Pictures alone are no plan: a folder of them is refused, not replaced (and lost)."""
    out = tmp_path / "photos"
    out.mkdir()
    (out / "holiday.png").write_bytes(b"a picture of mine")
    (out / "report.json").write_text('{"schema": "someone-else/1"}')
    rc = main(["plan", str(_write(tmp_path)), "--no-plots", "-o", str(out)])
    lines = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(lines) == 1
    assert re.search(r"-o .*photos: is not empty and holds no plan", lines[0])
    assert _snapshot(out) == {"holiday.png": b"a picture of mine",
                              "report.json": b'{"schema": "someone-else/1"}'}  # fmt: skip


def test_binary_trajectory_on_request(tmp_path, capsys):
    pytest.importorskip("h5py")
    from pipescan.io.trajectory_h5 import read_trajectory_h5

    out = tmp_path / "out"
    rc = main(["plan", str(_write(tmp_path)), "--no-plots", "--binary", "-o", str(out)])
    text = capsys.readouterr().out
    assert rc == 0
    assert sorted(p.name for p in out.iterdir()) == ["report.json", "trajectory.csv",
                                                     "trajectory.h5"]  # fmt: skip
    assert str(out / "trajectory.h5") in text
    data = read_trajectory_h5(out / "trajectory.h5")
    report = json.loads((out / "report.json").read_text())
    assert len(data["t"]) == report["samples"]
    lines = (out / "trajectory.csv").read_text().splitlines()[1:]
    q1 = np.array([float(ln.split(",")[CSV_COLUMNS.index("q1")]) for ln in lines])
    np.testing.assert_array_equal(data["q1"], q1)


def test_sigterm_leaves_no_staging_directory_and_no_plan(tmp_path):
    """A terminated run (a CI job cancelled, ``timeout``) cleans up as Ctrl-C does: exit 143,
    no staging directory, no half plan."""
    import signal
    import subprocess
    import sys
    import time

    cfg = tmp_path / "long.toml"
    cfg.write_text(
        '[weld]\ntype = "branch"\n[scan]\noffset = 0.01\nsweep_length = 0.10\n'
        "spacing = 0.03\n[motion]\nsample_time = 0.001\n"
    )
    proc = subprocess.Popen(
        [sys.executable, "-m", "pipescan", "plan", str(cfg), "--no-plots", "-o",
         str(tmp_path / "out")],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    deadline = time.monotonic() + 60.0
    while not list(tmp_path.glob(".out.staging-*")) and time.monotonic() < deadline:
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.01)
    time.sleep(0.2)  # well inside the plan, which takes seconds
    proc.send_signal(signal.SIGTERM)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, (out, err)
    assert err.strip().splitlines() == ["pipescan: terminated"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["long.toml"]
