"""Plans over several sides of a weld: one pass per side, a pause at home before a remount.

References are independent of the code under test: the joint configuration at each segment
join comes from the closed-form inverse of the pose there (from the curves and the surface
normal) or from the joint profile's end, never from the samples; the feet's ``u`` from scipy
quadrature of the weld centreline; the one-sided plan from the main line's code, run in a
subprocess.
"""

from __future__ import annotations

import csv
import functools
import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from pipescan.cli import main
from pipescan.errors import InputError, ParameterError
from pipescan.geometry.welds import BranchWeld, CircumferentialWeld, Side
from pipescan.io.config import config_from_dict
from pipescan.io.export import CSV_COLUMNS, write_trajectory_csv
from pipescan.planning.orientation import orientation_from_normal
from pipescan.planning.passes import PassSpec, plan_passes
from pipescan.planning.planner import plan_scan
from pipescan.planning.samples import KIND_CODES, SIDE_CODES
from pipescan.planning.sampling import TrajectoryStream
from pipescan.planning.scan import build_passes, build_scan
from pipescan.planning.scan_spec import ScanSpec
from pipescan.planning.segments import SegmentKind
from pipescan.planning.timeline import CartesianPiece, JointPiece

REMOUNT = 2.5  # s, not a multiple of the sample time below
TS = 0.01
#: Explicit scan lengths (the specs' own defaults are "auto", which the planner resolves).
NUMBERS = {"offset": 0.01, "sweep_length": 0.04, "spacing": 0.03}
CASES = {"circumferential": ("above", "below"), "branch": ("run", "branch")}


def _data(weld: str, sides, **motion) -> dict:
    return {
        "weld": {"type": weld},
        "scan": {"sides": list(sides), "span": 0.25, "sweep_length": 0.04, "offset": 0.01,
                 "spacing": 0.03},
        "motion": {"sample_time": TS, "remount_time": REMOUNT, **motion},
    }


@functools.cache
def _stream(weld: str, sides: tuple[str, ...] | None = None):
    """A two-sided plan's stream (iterated) and its trajectory, from the config layer."""
    from pipescan.planning.trajectory import collect_trajectory

    cfg = config_from_dict(_data(weld, sides or CASES[weld]))
    paths = build_passes(cfg.weld, cfg.scan)
    stream = TrajectoryStream(cfg.manipulator, plan_passes(paths, None, REMOUNT), cfg.motion)
    tr = collect_trajectory(stream, stream.timings, TS)
    return cfg, paths, stream, tr


def _phi_near(manipulator, point, normal, phi_ref):
    phi = float(orientation_from_normal(manipulator, point, normal))
    return phi + 2 * np.pi * round((phi_ref - phi) / (2 * np.pi))


def _join_configurations(cfg, stream, tr):
    """``(q at the start, q at the end)`` of every segment, from the pieces' geometry.

    A joint-space piece gives its profile's ends; a Cartesian piece the closed-form inverse of
    the pose at its curve's ends, ``phi`` from the surface normal there (held, as sampled, on
    the touch-down and lift-off lines), taking the ``2 pi`` turn of the nearest sample.
    """
    manip = cfg.manipulator
    out = []
    for i, piece in enumerate(stream.pieces):
        rows = np.flatnonzero(tr.segment == i)
        if isinstance(piece, JointPiece):
            p, *_ = piece.profile.evaluate(np.array([0.0, piece.duration]))
            out.append((p[0], p[1]))
            continue
        assert isinstance(piece, CartesianPiece)
        ends = []
        for param, row in zip(piece.curve.interval, (rows[0], rows[-1]), strict=True):
            point = piece.curve.point(param)
            if piece.fixed_normal is not None:
                phi = float(tr.x[row, 3])
            else:
                phi = _phi_near(manip, point, piece.surface.inward_normal(point), tr.x[row, 3])
            ends.append(manip.inverse(np.append(point, phi), near=tr.q[row]))
        out.append((ends[0], ends[1]))
    return out


@pytest.mark.parametrize("weld", sorted(CASES))
def test_q_is_continuous_at_every_segment_join(weld):
    cfg, _, stream, tr = _stream(weld)
    ends = _join_configurations(cfg, stream, tr)
    home = np.asarray(cfg.motion.home)
    np.testing.assert_allclose(ends[0][0], home, rtol=0, atol=1e-12)  # the plan starts at home
    np.testing.assert_allclose(ends[-1][1], home, rtol=0, atol=1e-12)  # and ends there
    for i in range(len(ends) - 1):
        gap = np.max(np.abs(ends[i][1] - ends[i + 1][0]))
        assert gap < 1e-9, (i, stream.timings[i].kind, stream.timings[i + 1].kind, gap)
    # the samples agree with the join configurations: each segment's first sample is within
    # the rest-to-rest bound of its start (at rest there: |q - q0| <= jerk t^3 / 6; 20 times
    # the joint jerk limit, as a Cartesian piece's joint jerk is not bound by it)
    jerk = np.asarray(cfg.manipulator.limits.jerk)
    for i, tm in enumerate(stream.timings):
        row = int(np.flatnonzero(tr.segment == i)[0])
        dt = tr.t[row] - tm.start
        assert 0 <= dt < TS + 1e-12
        assert np.all(np.abs(tr.q[row] - ends[i][0]) <= 20 * jerk * dt**3 / 6 + 1e-9), i


@pytest.mark.parametrize("weld", sorted(CASES))
def test_passes_run_home_to_home_with_a_pause_of_the_remount_time(weld):
    cfg, paths, stream, tr = _stream(weld)
    kinds = [tm.kind for tm in stream.timings]
    assert kinds.count(SegmentKind.PAUSE) == 1
    k = kinds.index(SegmentKind.PAUSE)
    pause = stream.timings[k]
    before, after = stream.timings[k - 1], stream.timings[k + 1]
    assert pause.duration == REMOUNT
    assert pause.start == pytest.approx(before.start + before.duration, abs=1e-12)  # on retract
    assert after.start == pytest.approx(pause.start + REMOUNT, abs=1e-12)
    assert after.kind is SegmentKind.APPROACH
    assert before.kind is SegmentKind.RETRACT and before.pass_index == 0
    assert pause.pass_index == 1 and after.pass_index == 1
    # pause rows: every grid time in [start, start + remount_time), at rest at home
    rows = np.flatnonzero(tr.segment == k)
    grid = np.arange(np.ceil(pause.start / TS - 1e-9), np.ceil((pause.start + REMOUNT) / TS - 1e-9))
    np.testing.assert_array_equal(tr.t[rows], grid * TS)
    assert np.all(tr.kind[rows] == KIND_CODES.index(SegmentKind.PAUSE))
    np.testing.assert_array_equal(tr.q[rows], np.broadcast_to(cfg.motion.home, (rows.size, 4)))
    for name in ("dq", "ddq", "dx", "ddx", "s"):
        assert np.all(getattr(tr, name)[rows] == 0.0), name
    for name in ("u", "v", "tilt"):
        assert np.all(np.isnan(getattr(tr, name)[rows])), name
    # segment indices run on over the plan; the trajectory knows each segment's pass
    assert tr.passes == tuple(tm.pass_index for tm in stream.timings)
    assert sorted(set(tr.passes)) == [0, 1] and list(tr.passes) == sorted(tr.passes)
    assert np.all(np.diff(tr.segment) >= 0) and np.all(np.diff(tr.t) > 0)


@pytest.mark.parametrize("weld", sorted(CASES))
def test_every_pass_has_all_its_sweeps_on_its_own_side(weld):
    cfg, paths, stream, tr = _stream(weld)
    sides = [Side(w) for w in CASES[weld]]
    assert [p.side for p in paths] == sides
    np.testing.assert_array_equal(paths[0].feet, paths[1].feet)  # one weld line, one datum
    centre = cfg.weld.centreline
    feet = paths[0].feet
    u_ref = [quad(lambda w: float(np.linalg.norm(centre.d1(w))), feet[0], f, epsabs=1e-13)[0]
             for f in feet]  # fmt: skip
    seg_pass = np.asarray(tr.passes)[tr.segment]
    sweep = tr.kind == KIND_CODES.index(SegmentKind.SWEEP)
    c, length = cfg.scan.offset, cfg.scan.sweep_length
    for p, side in enumerate(sides):
        mine = seg_pass == p
        assert np.all(tr.side[mine] == SIDE_CODES.index(side))  # approach, pause, retract too
        rows = mine & sweep
        sweep_segments = np.unique(tr.segment[rows])
        assert sweep_segments.size == feet.size
        u = [tr.u[tr.segment == s][0] for s in sweep_segments]
        np.testing.assert_allclose(u, u_ref, rtol=0, atol=1e-9)
        assert np.all((tr.v[rows] >= c - 1e-12) & (tr.v[rows] <= c + length + 1e-12))
        # the transducer point is on this side's surface
        surface = cfg.weld.surface(side)
        assert np.max(np.abs(surface.distance(tr.x[rows, :3]))) < 1e-9
    if weld == "circumferential":  # above and below the weld plane z = z_weld
        z0 = cfg.weld.z_weld
        above = sweep & (seg_pass == 0)
        below = sweep & (seg_pass == 1)
        assert np.all(tr.x[above, 2] > z0 + c - 1e-9) and np.all(tr.x[below, 2] < z0 - c + 1e-9)


def test_csv_has_the_side_word_after_the_first_30_columns(tmp_path):
    cfg, paths, stream, tr = _stream("branch")
    path = write_trajectory_csv(tr, tmp_path / "t.csv")
    with path.open() as fh:
        rows = list(csv.reader(fh))
    header = rows[0]
    assert header[:30] == (
        "t,segment,kind,s,x,y,z,phi,dx,dy,dz,dphi,ddx,ddy,ddz,ddphi,"
        "q1,q2,q3,q4,dq1,dq2,dq3,dq4,ddq1,ddq2,ddq3,ddq4,u,v"
    ).split(",")
    assert header[30] == "side" and header == list(CSV_COLUMNS)
    words = ["run", "branch"]
    passes = np.asarray(tr.passes)
    for row in rows[1:]:
        assert row[30] == words[passes[int(row[1])]]
    assert {row[2] for row in rows[1:]} >= {"approach", "sweep", "index", "retract", "pause"}
    pause = [row for row in rows[1:] if row[2] == "pause"]
    assert pause and all(row[30] == "branch" and row[28] == row[29] == "" for row in pause)


def test_binary_trajectory_names_the_side_of_each_sample(tmp_path):
    pytest.importorskip("h5py")
    from pipescan.io.trajectory_h5 import read_trajectory_h5, write_trajectory_h5

    _, _, _, tr = _stream("circumferential")
    data = read_trajectory_h5(write_trajectory_h5(tr, tmp_path / "t.h5", TS))
    words = np.array([side.value for side in SIDE_CODES])[data["side"]]
    expected = np.array(["above", "below"])[np.asarray(tr.passes)[tr.segment]]
    np.testing.assert_array_equal(words, expected)


def test_the_outputs_page_lists_the_side_and_kind_codes():
    page = (Path(__file__).resolve().parents[1] / "docs" / "outputs.md").read_text()
    text = " ".join(page.split())
    sides = ", ".join(f"{side.value} = {i}" for i, side in enumerate(SIDE_CODES))
    kinds = ", ".join(f"{kind.value} = {i}" for i, kind in enumerate(KIND_CODES))
    assert sides in text and kinds in text


def test_the_planner_reports_every_pass():
    cfg = config_from_dict(_data("circumferential", ("below", "above")))
    plan = plan_scan(cfg)
    assert [p.side for p in plan.paths] == [Side.BELOW, Side.ABOVE]
    assert plan.path is plan.paths[0]
    assert plan.report.segments == plan.trajectory.segments == len(plan.trajectory.kinds)
    one = plan_scan(config_from_dict({**_data("circumferential", ()), "scan": {
        "side": "below", "span": 0.25, **NUMBERS}}))  # fmt: skip
    assert plan.report.path_length_m == pytest.approx(2 * one.report.path_length_m, rel=1e-12)
    assert plan.report.spacing == one.report.spacing
    assert plan.report.samples == len(plan.trajectory)
    assert plan.report.inputs["scan"]["sides"] == ["below", "above"]
    assert plan.report.inputs["scan"]["side"] == "below"
    assert plan.report.inputs["motion"]["remount_time"] == REMOUNT
    # the caller decides the remounts: none, no pause
    same = plan_scan(cfg, remounts=[False, False])
    assert SegmentKind.PAUSE not in same.trajectory.kinds
    assert same.trajectory.duration == pytest.approx(plan.trajectory.duration - REMOUNT, abs=1e-9)
    assert one.report.inputs["scan"]["sides"] == ["below"]


@settings(max_examples=4)
@given(remount=st.floats(0.0, 3.0), order=st.booleans())
def test_pause_lasts_the_remount_time_in_either_order(remount, order):
    sides = ("above", "below") if order else ("below", "above")
    cfg = config_from_dict(
        {**_data("circumferential", sides, remount_time=remount),
         "scan": {"sides": list(sides), "span": 0.1, "sweep_length": 0.02, "spacing": 0.04}}
    )  # fmt: skip
    tr = plan_scan(cfg).trajectory
    kinds = list(tr.kinds)
    if remount == 0.0:
        assert SegmentKind.PAUSE not in kinds
    else:
        k = kinds.index(SegmentKind.PAUSE)
        assert tr.segment_duration[k] == remount
        assert tr.segment_start[k + 1] - tr.segment_start[k] == pytest.approx(remount, abs=1e-12)
        rows = tr.segment == k
        assert np.all(tr.q[rows] == np.asarray(cfg.motion.home)) and np.all(tr.dq[rows] == 0)
    assert [tr.side_words()[0], tr.side_words()[-1]] == list(sides)


def test_build_passes_of_one_side_is_build_scan():
    weld = BranchWeld()
    spec = ScanSpec(side=Side.BRANCH, span=0.2, **NUMBERS)
    (path,) = build_passes(weld, spec)
    ref = build_scan(weld, spec)
    assert path.side is Side.BRANCH and len(path.segments) == len(ref.segments)
    np.testing.assert_array_equal(path.feet, ref.feet)
    two = build_passes(weld, ScanSpec(sides=("branch", "run"), span=0.2, **NUMBERS))
    assert [p.side for p in two] == [Side.BRANCH, Side.RUN]
    assert all(p.spec.sides is None for p in two)
    spec = ScanSpec(sides=(Side.BRANCH, Side.RUN), span=0.2, **NUMBERS)
    assert build_scan(weld, spec).side is Side.BRANCH


# --------------------------------------------------------------------------------------------
# bad input
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"sides": ()}, r"^ScanSpec\.sides = \[\]: must name at least one side$"),
        ({"sides": ("run", "run")},
         r"^ScanSpec\.sides = \['run', 'run'\]: must not repeat a side \(repeated: run\)$"),
        ({"sides": ("run", "up")}, r"^ScanSpec\.sides\[1\] = 'up': must be one of 'above'"),
        ({"sides": "run"}, r"^ScanSpec\.sides = 'run': must be a sequence of sides$"),
        ({"sides": ("run",), "side": Side.RUN},
         r"^ScanSpec\.sides = \['run'\]: must not be given together with ScanSpec\.side"),
    ],
)  # fmt: skip
def test_scan_spec_refuses_bad_sides(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        ScanSpec(**kwargs)


def test_a_side_the_weld_lacks_is_named_by_its_index():
    with pytest.raises(ParameterError, match=r"^ScanSpec\.sides\[1\] = 'run': must be a side of "
                       r"a circumferential weld \(valid sides: 'above', 'below'\)$"):  # fmt: skip
        build_passes(CircumferentialWeld(), ScanSpec(sides=("above", "run"), **NUMBERS))


def test_passes_refuse_bad_remounts_and_pauses():
    path = build_scan(CircumferentialWeld(), ScanSpec(span=0.1, **NUMBERS))
    with pytest.raises(InputError, match="2 remount flags given for 1 passes"):
        plan_passes([path], [False, True], 1.0)
    with pytest.raises(InputError, match="the first pass cannot need a remount"):
        plan_passes([path, path], [True, False], 1.0)
    with pytest.raises(InputError, match="at least one scan path"):
        plan_passes([], None, 1.0)
    with pytest.raises(ParameterError, match=r"^PassSpec\.pause_before = -1\.0: must be >= 0 s$"):
        PassSpec(path, -1.0)
    assert [p.pause_before for p in plan_passes([path, path, path], None, 7.0)] == [0.0, 7.0, 7.0]
    flags = plan_passes([path, path, path], [False, False, True], 7.0)
    assert [p.pause_before for p in flags] == [0.0, 0.0, 7.0]


SMALL_BRANCH = """
[weld]
type = "branch"
[scan]
span = 0.1
sweep_length = 0.03
{scan}
[motion]
sample_time = 0.01
{motion}
"""

BAD = [
    ("repeated side", 'sides = ["run", "run"]', "",
     r"^pipescan: error: scan\.sides = \['run', 'run'\]: must not repeat a side "
     r"\(repeated: run\)$"),
    ("side of another weld", 'sides = ["run", "above"]', "",
     r"^pipescan: error: scan\.sides\[1\] = 'above': must be a side of a branch weld "
     r"\(valid sides: 'run', 'branch'\)$"),
    ("no side", "sides = []", "", r"^pipescan: error: scan\.sides = \[\]: must name at least one"),
    ("a word, not a list", 'sides = "run"', "",
     r"^pipescan: error: scan\.sides = 'run': must be a list of words$"),
    ("a number in the list", 'sides = ["run", 2]', "",
     r"^pipescan: error: scan\.sides\[1\] = 2: must be a string$"),
    ("side and sides", 'side = "run"\nsides = ["run", "branch"]', "",
     r"^pipescan: error: scan\.sides = \['run', 'branch'\]: must not be given together with "
     r"scan\.side = 'run'"),
    ("negative remount time", "", "remount_time = -1.0",
     r"^pipescan: error: motion\.remount_time = -1\.0: must be >= 0 s$"),
]  # fmt: skip


@pytest.mark.parametrize("label, scan, motion, match", BAD, ids=[b[0] for b in BAD])
def test_bad_sides_exit_2_with_one_line(tmp_path, capsys, label, scan, motion, match):
    cfg = tmp_path / "bad.toml"
    cfg.write_text(SMALL_BRANCH.format(scan=scan, motion=motion))
    out = tmp_path / "out"
    rc = main(["plan", str(cfg), "--no-plots", "-o", str(out)])
    captured = capsys.readouterr()
    assert rc == 2
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err
    assert __import__("re").search(match, lines[0]), lines[0]
    assert not out.exists() and captured.out == ""


def test_a_two_sided_plan_through_the_command(tmp_path, capsys):
    cfg = tmp_path / "two.toml"
    cfg.write_text(SMALL_BRANCH.format(scan='sides = ["run", "branch"]', motion="remount_time = 1"))
    rc = main(["plan", str(cfg), "--no-plots", "-o", str(tmp_path / "out")])
    captured = capsys.readouterr()
    assert rc in (0, 1), captured.err
    assert "run and branch sides" in captured.out
    report = json.loads((tmp_path / "out" / "report.json").read_text())
    assert report["scan"]["sides"] == ["run", "branch"]
