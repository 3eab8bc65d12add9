"""Hostile inputs, interrupted runs and concurrent runs: nothing lost, nothing mixed, one line.

Every bad input must exit 2 with exactly one line on stderr (naming the key or option, the
value shortened, the rule), no traceback and no file. A plan directory must hold the old plan
whole or the new one whole whatever happens to the run: a signal at any moment, a failing
late writer, a second run into the same directory.
"""

from __future__ import annotations

import contextlib
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pipescan.cli import main, one_line

SRC = Path(__file__).resolve().parents[1] / "src"

#: A plan that takes well under a second of computing.
TINY = (
    '[weld]\ntype = "circumferential"\n[scan]\npattern = "simple"\nspan = 0.05\n'
    "[probe]\nangles_deg = [35, 70]\n[motion]\nsample_time = 0.05\n"
)
#: A plan that takes about half a second (a 5 MB CSV): long enough to be interrupted.
LONGER = TINY.replace("span = 0.05", "span = 0.5").replace("0.05\n", "0.001\n")


def _tree(root: Path) -> dict[str, bytes]:
    """Every file under ``root`` (hidden ones too) with its bytes."""
    files = (p for p in sorted(root.rglob("*")) if p.is_file())
    return {str(p.relative_to(root)): p.read_bytes() for p in files}


def _one_error_line(err: str) -> str:
    lines = err.splitlines()
    assert len(lines) == 1, err[:2000]
    assert "Traceback" not in err
    return lines[0]


def _plan_is_whole(out: Path) -> dict:
    """The report of the plan in ``out``, after checking its CSV is the one it reports."""
    report = json.loads((out / "report.json").read_text())
    with open(out / "trajectory.csv", "rb") as fh:
        rows = sum(1 for _ in fh) - 1
    assert rows == report["samples"]
    assert report["run_id"]
    return report


@pytest.fixture
def tiny(tmp_path):
    cfg = tmp_path / "tiny.toml"
    cfg.write_text(TINY)
    return cfg


# ---------------------------------------------------------------------------------------------
# one line for every bad input


def test_one_line_escapes_control_characters_and_cuts_long_text():
    assert one_line("a\nb\x1bc\x7f") == "a\\nb\\x1bc\\x7f"
    long = "k" * 1000 + ": rule"
    cut = one_line(long, limit=100)
    assert len(cut) == 100 and cut.endswith(": rule") and "[...]" in cut


BAD_CONFIGS = {
    "deep nesting": "[weld]\ntype = 'branch'\n[scan]\nx = " + "[" * 100_000 + "]" * 100_000,
    "5000 digits": "[weld]\ntype = 'branch'\n[design]\na1 = " + "9" * 5000,
    "4000 digits": "[weld]\ntype = 'branch'\n[design]\na1 = " + "9" * 4000,
    "start angle 1e300": "[weld]\ntype = 'branch'\n[scan]\nstart_angle = 1e300",
    "zk 1e200": "[weld]\ntype = 'branch'\n[design]\nzk = 1e200",
    "radius 1e308": "[weld]\ntype = 'circumferential'\nradius = 1e308",
    "z_weld -1e308": "[weld]\ntype = 'circumferential'\nz_weld = -1e308",
    "newline in a key": '[weld]\ntype = "branch"\n[scan]\n"a\\nb" = 1',
    "escape in a value": '[weld]\ntype = "branch\\u001b[31m"',
    "huge value": "[weld]\ntype = 'branch'\n[scan]\npattern = '" + "x" * 200_000 + "'",
    "jerk list 1e300": "[weld]\ntype = 'branch'\n[limits]\njerk = [1, 1e300, 1, 1]",
}


@pytest.mark.parametrize("name", sorted(BAD_CONFIGS))
def test_a_bad_config_is_one_line_and_leaves_nothing(name, tmp_path, capsys):
    cfg = tmp_path / "bad.toml"
    cfg.write_text(BAD_CONFIGS[name])
    before = _tree(tmp_path)
    assert main(["plan", str(cfg), "-o", str(tmp_path / "out")]) == 2
    line = _one_error_line(capsys.readouterr().err)
    assert len(line) <= 400 and "\x1b" not in line and "\n" not in line
    assert _tree(tmp_path) == before and sorted(os.listdir(tmp_path)) == ["bad.toml"]


@pytest.mark.parametrize(
    ("text", "key"),
    [
        ("[design]\nzk = 1e200", "design.zk"),
        ("[scan]\nstart_angle = 1e300", "scan.start_angle"),
        ("[limits]\njerk = [1, 1e300, 1, 1]", "limits.jerk[1]"),
        ("[design]\na1 = " + "9" * 4000, "design.a1"),
    ],
)
def test_an_absurd_number_names_its_key_and_the_rule(text, key, tmp_path, capsys):
    cfg = tmp_path / "bad.toml"
    cfg.write_text("[weld]\ntype = 'branch'\n" + text)
    assert main(["plan", str(cfg), "-o", str(tmp_path / "out")]) == 2
    line = _one_error_line(capsys.readouterr().err)
    assert f"{key} = " in line and "must be at most 1e+09 in magnitude" in line
    assert len(line) < 200  # the 4000 digits are not echoed


def test_files_that_are_not_configs_are_refused(tmp_path, capsys):
    fifo = tmp_path / "fifo.toml"
    os.mkfifo(fifo)
    big = tmp_path / "big.toml"
    big.write_text("[weld]\ntype = 'branch'\n" + "# padding\n" * 200_000)
    for path, words in [
        ("/dev/zero", "not a regular file"),
        (str(fifo), "not a regular file"),  # would block a plain open()
        (str(big), "larger than"),
        (str(tmp_path), "cannot read"),
    ]:
        assert main(["plan", path, "-o", str(tmp_path / "out")]) == 2
        assert words in _one_error_line(capsys.readouterr().err)
    assert not (tmp_path / "out").exists()


def test_no_command_and_empty_options_are_one_line(tmp_path, capsys, monkeypatch):
    assert main([]) == 2
    line = _one_error_line(capsys.readouterr().err)
    assert "a command is required" in line and "plan" in line
    monkeypatch.chdir(tmp_path)
    assert main(["plan", "-o", ""]) == 2
    assert "-o ''" in _one_error_line(capsys.readouterr().err)
    assert main(["plan", "-o", "x/" * 2500]) == 2
    assert len(_one_error_line(capsys.readouterr().err)) < 300
    assert os.listdir(tmp_path) == []


def test_limits_ruckig_cannot_meet_name_their_keys(tmp_path, capsys):
    cfg = tmp_path / "a.toml"
    cfg.write_text(TINY + "[design]\na1 = 1e4\n")  # ruckig's result code -101
    assert main(["plan", str(cfg), "-o", str(tmp_path / "out"), "--no-plots"]) == 2
    line = _one_error_line(capsys.readouterr().err)
    assert "limits.velocity" in line and "-101" in line
    assert sorted(os.listdir(tmp_path)) == ["a.toml"]


def test_urdf_and_paper_refuse_bad_targets_in_one_line(tmp_path, capsys):
    fifo = tmp_path / "pipe.urdf"
    os.mkfifo(fifo)
    (tmp_path / "d.png").mkdir()
    cases = [
        (["urdf", "-o", str(tmp_path)], "is a directory"),
        (["urdf", "-o", str(fifo)], "not a regular file"),  # a device is never replaced
        (["urdf", "-o", str(tmp_path / ("x" * 300 + ".urdf"))], "too long"),
        (["urdf", "-o", str(tmp_path / "r.urdf"), "--name", "a\x01b"], "--name"),
        (["urdf", "-o", str(tmp_path / "r.urdf"), "--name", "a" * 1000], "at most"),
        (["paper", "--plot", str(tmp_path / "d.png")], "is a directory"),
    ]
    for argv, words in cases:
        assert main(argv) == 2, argv
        line = _one_error_line(capsys.readouterr().err)
        assert words in line and "\x01" not in line and len(line) < 300
    assert sorted(os.listdir(tmp_path)) == ["d.png", "pipe.urdf"]


def test_a_full_disk_is_one_line_and_leaves_no_file(tmp_path, capsys, monkeypatch):
    from pipescan.io import atomic

    real = os.replace

    def full(src, dst):  # the disk fills at the last step of writing the file
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(atomic.os, "replace", full)
    assert main(["urdf", "-o", str(tmp_path / "r.urdf")]) == 2
    assert "No space left" in _one_error_line(capsys.readouterr().err)
    monkeypatch.setattr(atomic.os, "replace", real)
    assert os.listdir(tmp_path) == []


def test_startup_interrupt_exits_130_in_one_line(capsys, monkeypatch):
    import pipescan.cli as cli

    def interrupted():
        raise KeyboardInterrupt

    monkeypatch.setattr(cli, "build_parser", interrupted)
    assert main(["plan"]) == 130
    assert _one_error_line(capsys.readouterr().err) == "pipescan: interrupted"


def test_numpy_warnings_never_reach_stderr():
    code = (
        "import sys, numpy as np\n"
        "import pipescan.cli as cli\n"
        "def noisy(args):\n"
        "    np.float64(1e308) * 10\n"
        "    raise cli.PipescanError('x = 1: the rule')\n"
        "p = cli.build_parser\n"
        "def build():\n"
        "    parser = p()\n"
        "    parser.set_defaults(func=noisy)\n"
        "    return parser\n"
        "cli.build_parser = build\n"
        "sys.exit(cli.main([]))\n"
    )
    env = {**os.environ, "PYTHONPATH": str(SRC)}
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert run.returncode == 2
    assert run.stderr == "pipescan: error: x = 1: the rule\n"


# ---------------------------------------------------------------------------------------------
# random mutations of a valid config hold the exit-2 contract

_HOSTILE = [
    "1e300", "-1e300", "5e-324", "-5e-324", "nan", "inf", "-inf", "0", "-1", "true", "[]",
    "[1e300, 1, 1, 1]", "{}", "'\\u001b[31m'", "'" + "y" * 500 + "'", "9" * 30, "-" + "9" * 30,
    "[[[[1]]]]", "1979-05-27", "'auto'",
]  # fmt: skip
_KEYS = [
    ("design", "a1"), ("design", "zk"), ("limits", "velocity"), ("limits", "jerk"),
    ("weld", "radius"), ("scan", "spacing"), ("scan", "start_angle"), ("scan", "span"),
    ("scan", "standoff"), ("motion", "sample_time"), ("motion", "speed"), ("motion", "jerk"),
    ("probe", "angles_deg"), ("part", "wall_thickness"), ("checks", "min_d3"), ("scan", "nokey"),
]  # fmt: skip


def _mutated(table: str, key: str, value: str) -> str:
    tables: dict[str, list[str]] = {}
    current = None
    for line in TINY.splitlines():
        if line.startswith("["):
            current = line.strip("[]")
            tables.setdefault(current, [])
        elif current is not None:
            tables[current].append(line)
    rows = [r for r in tables.setdefault(table, []) if not r.startswith(f"{key} ")]
    tables[table] = [*rows, f"{key} = {value}"]
    return "\n".join(f"[{t}]\n" + "\n".join(rows) for t, rows in tables.items()) + "\n"


@settings(
    max_examples=25,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
    derandomize=True,
)
@given(st.sampled_from(_KEYS), st.sampled_from(_HOSTILE))
def test_hostile_values_hold_the_exit_contract(tmp_path, capsys, key, value):
    work = tmp_path / f"m{abs(hash((key, value)))}"
    work.mkdir()
    cfg = work / "c.toml"
    cfg.write_text(_mutated(*key, value))
    out = work / "out"
    rc = main(["plan", str(cfg), "-o", str(out), "--no-plots"])
    captured = capsys.readouterr()
    assert rc in (0, 1, 2)
    if rc == 2:
        line = _one_error_line(captured.err)
        assert len(line) <= 400 and "\x1b" not in line
        assert sorted(os.listdir(work)) == ["c.toml"]  # no directory, lock or staging
    else:
        assert captured.err == ""
        _plan_is_whole(out)
        assert sorted(os.listdir(work)) == ["c.toml", "out"]


# ---------------------------------------------------------------------------------------------
# the plan directory is a transaction


def _plan_into(cfg: Path, out: Path, *extra: str) -> int:
    return main(["plan", str(cfg), "-o", str(out), "--no-plots", *extra])


def test_a_late_failure_leaves_the_old_plan_whole(tiny, tmp_path, capsys, monkeypatch):
    out = tmp_path / "out"
    assert _plan_into(tiny, out) == 0
    old = _tree(out)
    capsys.readouterr()
    from pipescan.plotting import animation

    def failing(plan, path, **kwargs):
        Path(path).write_bytes(b"GIF89a half")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(animation, "write_animation", failing)
    gif = tmp_path / "a.gif"
    for target in (gif, out / "a.gif"):
        assert _plan_into(tiny, out, "--animate", str(target)) == 2
        line = _one_error_line(capsys.readouterr().err)
        assert "--animate" in line and "No space left" in line
        assert _tree(out) == old  # the old plan untouched
        assert sorted(os.listdir(tmp_path)) == ["out", "tiny.toml"]  # no gif, no staging


def test_a_directory_where_a_file_goes_is_refused_before_planning(tiny, tmp_path, capsys):
    out = tmp_path / "out"
    assert _plan_into(tiny, out) == 0
    capsys.readouterr()
    (out / "report.json").unlink()
    (out / "report.json").mkdir()
    before = _tree(tmp_path)
    assert _plan_into(tiny, out) == 2
    assert "report.json" in _one_error_line(capsys.readouterr().err)
    assert _tree(tmp_path) == before and (out / "report.json").is_dir()


def test_runs_replace_the_plan_whole_and_name_themselves(tiny, tmp_path, capsys):
    out = tmp_path / "out"
    assert _plan_into(tiny, out, "--binary") == 0
    first = _plan_is_whole(out)
    h5py = pytest.importorskip("h5py")
    with h5py.File(out / "trajectory.h5") as f:
        assert f.attrs["run_id"] == first["run_id"]
    assert _plan_into(tiny, out) == 0
    second = _plan_is_whole(out)
    assert second["run_id"] != first["run_id"]
    assert sorted(os.listdir(out)) == ["report.json", "trajectory.csv"]  # no old h5 left
    assert sorted(os.listdir(tmp_path)) == ["out", "tiny.toml"]


def test_without_an_exchange_rename_the_swap_still_replaces_whole(tiny, tmp_path, monkeypatch):
    from pipescan.io import atomic

    monkeypatch.setattr(atomic, "_exchange", lambda a, b: False)
    out = tmp_path / "out"
    assert _plan_into(tiny, out, "--binary") == 0
    assert _plan_into(tiny, out) == 0
    assert sorted(os.listdir(out)) == ["report.json", "trajectory.csv"]
    # a run killed between its two renames left the old plan aside and no directory
    os.rename(out, tmp_path / f".out.old-{_dead_pid()}-abc123")
    assert _plan_into(tiny, out) == 0
    _plan_is_whole(out)
    assert sorted(os.listdir(tmp_path)) == ["out", "tiny.toml"]


def _dead_pid() -> int:
    """The id of a process that has finished."""
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


def test_leftovers_of_killed_runs_are_removed_only_when_their_owner_is_gone(tiny, tmp_path):
    out = tmp_path / "out"
    dead, alive = _dead_pid(), os.getppid()
    stale = tmp_path / f".out.staging-{dead}-k1ll3d"
    stale.mkdir()
    (stale / "trajectory.csv").write_bytes(b"0" * 100_000)
    (tmp_path / f".out.old-{dead}-x_y").mkdir()
    (tmp_path / ".out.lock").write_text(f"{dead}\n")  # a killed run's lock file, not locked
    live = tmp_path / f".out.staging-{alive}-running"
    live.mkdir()
    mine = [tmp_path / "notes.txt", tmp_path / ".out.staging-mine", tmp_path / ".other.lock"]
    for p in mine:
        p.write_text("a user's file")
    assert _plan_into(tiny, out) == 0
    names = sorted(os.listdir(tmp_path))
    expected = sorted(["out", "tiny.toml", live.name, *(p.name for p in mine)])
    assert names == expected
    # a file written beside its target: a killed run's temporary file goes with the next write
    from pipescan.io.atomic import atomic_write_text

    tmp = tmp_path / f".notes.txt.tmp-{dead}-abcdefgh.tmp"
    tmp.write_bytes(b"half")
    atomic_write_text(tmp_path / "notes.txt", "new")
    assert not tmp.exists() and (tmp_path / "notes.txt").read_text() == "new"


def test_a_second_run_into_a_locked_directory_is_refused_in_one_line(tiny, tmp_path, capsys):
    from pipescan.io.dirlock import directory_lock

    out = tmp_path / "out"
    assert _plan_into(tiny, out) == 0
    old = _tree(out)
    capsys.readouterr()
    with directory_lock(out):
        assert _plan_into(tiny, out) == 2
        line = _one_error_line(capsys.readouterr().err)
        assert "another pipescan run" in line and str(os.getpid()) in line
        assert sorted(os.listdir(tmp_path)) == [".out.lock", "out", "tiny.toml"]
    assert _tree(out) == old
    assert sorted(os.listdir(tmp_path)) == ["out", "tiny.toml"]  # the lock file goes with it


def _spawn(cfg: Path, out: Path, *extra: str) -> subprocess.Popen[str]:
    env = {**os.environ, "PYTHONPATH": str(SRC)}
    argv = [sys.executable, "-m", "pipescan", "plan", str(cfg), "-o", str(out), *extra]
    return subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                            env=env)  # fmt: skip


def test_two_concurrent_runs_never_mix_one_directory(tmp_path):
    cfg = tmp_path / "longer.toml"
    cfg.write_text(LONGER)
    out = tmp_path / "out"
    procs = [_spawn(cfg, out, "--no-plots"), _spawn(cfg, out, "--no-plots", "--binary")]
    results = [(p.wait(timeout=120), p.stderr.read()) for p in procs]  # type: ignore[union-attr]
    codes = sorted(rc for rc, _ in results)
    assert codes[0] in (0, 1) and codes[1] in (0, 1, 2)
    for rc, err in results:
        if rc == 2:
            assert "another pipescan run" in _one_error_line(err)
    report = _plan_is_whole(out)
    h5 = (out / "trajectory.h5").exists()
    if codes[1] == 2:  # one refused: the directory is the other's alone
        winner = 0 if results[0][0] != 2 else 1
        assert h5 == (winner == 1)
    if h5:
        h5py = pytest.importorskip("h5py")
        with h5py.File(out / "trajectory.h5") as f:
            assert f.attrs["run_id"] == report["run_id"]  # CSV, report and h5 of one run
    assert sorted(os.listdir(tmp_path)) == ["longer.toml", "out"]


@pytest.mark.parametrize("seed", [1])
def test_a_signal_at_any_moment_leaves_the_old_plan_or_the_new_one_whole(tmp_path, seed):
    rng = random.Random(seed)
    tiny = tmp_path / "tiny.toml"
    tiny.write_text(TINY)
    longer = tmp_path / "longer.toml"
    longer.write_text(LONGER)
    # (signal, when): a random time after the run took its lock, or the moment its report is
    # being written into the staging directory (just before the swap)
    kinds = [
        (signal.SIGINT, rng.uniform(0.0, 0.8)),
        (signal.SIGTERM, rng.uniform(0.0, 0.8)),
        (signal.SIGKILL, rng.uniform(0.0, 0.8)),
        (signal.SIGKILL, "staged"),
        (signal.SIGINT, "swapped"),  # the new plan is in place, the old one being removed
    ]
    first = tmp_path / "first"
    assert _plan_into(tiny, first) == 0
    old = _tree(first)
    trials = []
    for k, (sig, delay) in enumerate(kinds):
        out = tmp_path / f"t{k}" / "out"
        shutil.copytree(first, out)
        trials.append((sig, out, old, delay))
    # all at once, so the test lasts as long as the longest run; each is signalled a random
    # time after it took its directory's lock (planning, writing, swapping, cleaning up)
    procs = [_spawn(longer, out, "--no-plots") for _, out, _, _ in trials]
    locked: dict[int, float] = {}
    waiting = set(range(len(trials)))
    deadline = time.monotonic() + 120
    while waiting and time.monotonic() < deadline:
        now = time.monotonic()
        for i in sorted(waiting):
            sig, out, _, delay = trials[i]
            if procs[i].poll() is not None:
                waiting.discard(i)
            elif isinstance(delay, str):
                if delay == "staged":
                    ready = any(out.parent.glob(".out.staging-*/*report.json*"))
                else:
                    ready = False
                    with contextlib.suppress(OSError):
                        ready = (out / "report.json").read_bytes() != old["report.json"]
                if ready:
                    procs[i].send_signal(sig)
                    waiting.discard(i)
            elif i not in locked:
                if (out.parent / ".out.lock").exists():
                    locked[i] = now
            elif now >= locked[i] + delay:
                procs[i].send_signal(sig)
                waiting.discard(i)
        time.sleep(0.005)
    for (sig, out, old, _), proc in zip(trials, procs, strict=True):
        rc = proc.wait(timeout=120)
        err = proc.stderr.read()  # type: ignore[union-attr]
        expected = {signal.SIGINT: 130, signal.SIGTERM: 143, signal.SIGKILL: -9}[sig]
        assert rc in (expected, 0), (sig, rc, err[-3000:])
        if rc == 130:
            assert _one_error_line(err) == "pipescan: interrupted"
        elif rc == 143:
            assert _one_error_line(err) == "pipescan: terminated"
        now = _tree(out)
        if now != old:
            report = _plan_is_whole(out)
            assert report["samples"] > json.loads(old["report.json"])["samples"]
        if rc != -9:  # only a killed run may leave a staging directory or a lock file
            assert sorted(os.listdir(out.parent)) == ["out"]
    # the next run removes what the killed one left and puts its own plan in place
    for sig, killed, _, _ in trials:
        if sig == signal.SIGKILL:
            assert _plan_into(tiny, killed) == 0
            assert sorted(os.listdir(killed.parent)) == ["out"]


# ---------------------------------------------------------------------------------------------
# the API raises on overflow; a mask marks it


def test_inverse_refuses_overflow_and_the_mask_marks_it():
    from pipescan.errors import InputError
    from pipescan.kinematics import Design
    from pipescan.kinematics.inverse import arm_azimuth, inverse, inverse_all

    d = Design()
    x = np.array([[0.5, 0.1, 0.0, 0.0], [1e200, 0.0, 0.0, 0.0], [0.4, -1e170, 0.0, 0.0]])
    with pytest.raises(InputError, match=r"x\[1\]\[0\] \(X\) = 1e\+200 m"):
        inverse(d, x)
    q, ok = inverse(d, x, on_error="mask")
    assert ok.tolist() == [True, False, False] and np.isnan(q[1:]).all()
    assert np.isfinite(q[0]).all()
    _, ok_all = inverse_all(d, x, on_error="mask")
    assert not ok_all[1:].any()
    with pytest.raises(InputError, match=r"xyz\[1\]\[1\]"):
        arm_azimuth(d, x[[0, 2], :3])
    with pytest.raises(InputError, match="overflows"):
        inverse(Design(zk=1e200), x[0])
