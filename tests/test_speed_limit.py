"""Joint-limited path timing and the ultrasonic data-rate cap.

Reference values come from elsewhere than the code under test: finite differences of the joint
path (for its arc-length derivatives), the bounds written out by hand (for the factor), the
CSV's own columns (for the limits and the speed), and a grid ten times finer (for the density
of the points the derivatives are taken at).
"""

from __future__ import annotations

import csv
import json
import re

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pipescan.cli import main
from pipescan.errors import ParameterError
from pipescan.io.config import config_from_dict, config_from_text, example_config
from pipescan.kinematics import JOINT_NAMES
from pipescan.planning.acquisition_spec import AcquisitionSpec
from pipescan.planning.coverage.resolve import resolve_scan
from pipescan.planning.passes import plan_passes
from pipescan.planning.planner import plan_scan
from pipescan.planning.sampling import TrajectoryStream
from pipescan.planning.scan import build_passes
from pipescan.planning.segments import SegmentKind
from pipescan.planning.speed_limit import (
    LIMIT_MARGIN,
    PathDerivatives,
    Quantity,
    joint_path_derivatives,
    speed_factor,
)
from pipescan.planning.timeline import CartesianPiece

#: The three pipes a user planned with the example configs, changing only the weld (and, to keep
#: the tests short, the span).
PIPES = {
    "girth 6in": ("circumferential", {"radius": "0.08415"}, "span = 1.2"),
    "elbow 12in": ("elbow", {"radius": "0.16195", "bend_radius": "0.4572"}, "span = 1.0"),
    "seam 12in": ("longitudinal", {"radius": "0.16195"}, "span = 0.12"),
}


def _example(weld: str, keys: dict[str, str], span: str, extra: str = "") -> str:
    text = example_config(weld)
    for key, value in keys.items():
        text, n = re.subn(rf"(?m)^{key} = \S+", f"{key} = {value}", text)
        assert n == 1, key
    text, n = re.subn(r"(?m)^span = \S+", span, text)
    assert n == 1
    return text + extra


def _read_csv(path):
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    head, body = rows[0], rows[1:]
    cols = {name: i for i, name in enumerate(head)}
    kind = np.array([r[cols["kind"]] for r in body])

    def num(name):
        return np.array([float(r[cols[name]]) for r in body])

    out = {name: num(name) for name in ("t", "segment", "dx", "dy", "dz")}
    for j in range(1, 5):
        for prefix in ("q", "dq", "ddq"):
            out[f"{prefix}{j}"] = num(f"{prefix}{j}")
    out["kind"] = kind
    return out


def _check_csv(data, config):
    """Finite differences of q against dq and of dq against ddq; every joint within its limits."""
    lim = config.manipulator.limits
    ts = config.motion.sample_time
    seg = data["segment"]
    inner = np.flatnonzero((seg[2:] == seg[1:-1]) & (seg[:-2] == seg[1:-1])) + 1
    for j in range(4):
        q, dq, ddq = (data[f"{p}{j + 1}"] for p in ("q", "dq", "ddq"))
        jerk = lim.jerk[j]
        fd_q = (q[inner + 1] - q[inner - 1]) / (2 * ts)
        assert np.max(np.abs(fd_q - dq[inner])) <= ts**2 * jerk, JOINT_NAMES[j]
        fd_dq = (dq[inner + 1] - dq[inner - 1]) / (2 * ts)
        assert np.max(np.abs(fd_dq - ddq[inner])) <= ts * jerk, JOINT_NAMES[j]
        assert np.max(np.abs(dq)) <= lim.velocity[j] * (1 + 1e-9), JOINT_NAMES[j]
        assert np.max(np.abs(ddq)) <= lim.acceleration[j] * (1 + 1e-9), JOINT_NAMES[j]
        dddq = np.diff(ddq) / ts
        assert np.max(np.abs(dddq)) <= jerk * (1 + 1e-9), JOINT_NAMES[j]


@pytest.mark.parametrize("name", list(PIPES))
def test_the_three_pipes_plan_within_the_joint_limits_at_the_cruise_speed(name, tmp_path, capsys):
    weld, keys, span = PIPES[name]
    text = _example(weld, keys, span)
    path = tmp_path / "plan.toml"
    path.write_text(text)
    out = tmp_path / "out"
    rc = main(["plan", str(path), "--no-plots", "-o", str(out)])
    printed = capsys.readouterr().out
    assert rc == 0, printed
    config = config_from_text(text)
    data = _read_csv(out / "trajectory.csv")
    _check_csv(data, config)
    # the sweeps run at motion.speed for most of their time
    sweep = data["kind"] == "sweep"
    speed = np.linalg.norm(np.column_stack([data[k] for k in ("dx", "dy", "dz")]), axis=1)
    at_cruise = np.abs(speed[sweep] - config.motion.speed) <= 1e-9 * config.motion.speed
    assert np.mean(at_cruise) > 0.6
    report = json.loads((out / "report.json").read_text())
    assert report["ok"] and report["acquisition"]["binding"] is False
    assert report["acquisition"]["speed_cap_m_s"] == pytest.approx(1.0)
    for slow in report["slowdowns"]:
        assert set(slow) == {"segment", "t0_s", "t1_s", "joint", "quantity", "factor"}
        assert slow["joint"] in JOINT_NAMES and 0.0 < slow["factor"] < 1.0
        assert slow["quantity"] in ("velocity", "acceleration", "jerk")
        rows = data["segment"] == slow["segment"]
        assert data["t"][rows].min() >= slow["t0_s"] - 1e-9
        assert data["t"][rows].max() <= slow["t1_s"] + 1e-9
    assert report["slowdowns"], "the default motion limits are too fast for these pipes"
    assert re.search(r"speed     0\.03 m/s; \d+ segment slowdown", printed)


def _pieces(config):
    scan = resolve_scan(config.weld, config.scan, config.part, config.probe, config.checks)
    paths = build_passes(config.weld, scan)
    passes = plan_passes(paths, [False] * len(paths), config.motion.remount_time)
    stream = TrajectoryStream(config.manipulator, passes, config.motion)
    return [p for tl in stream.timelines for p in tl.pieces if isinstance(p, CartesianPiece)]


@pytest.fixture(scope="module")
def elbow_pieces():
    weld, keys, span = PIPES["elbow 12in"]
    config = config_from_text(_example(weld, keys, span))
    return config, _pieces(config)


def test_joint_path_derivatives_match_finite_differences(elbow_pieces):
    config, pieces = elbow_pieces
    sweep = next(p for p in pieces if p.kind is SegmentKind.SWEEP)
    man = config.manipulator
    fine = joint_path_derivatives(man, sweep.curve, sweep.surface, points=4001)
    coarse = joint_path_derivatives(man, sweep.curve, sweep.surface, points=401)
    # arc length of the points from the curve's own arc-length table
    s = np.array([sweep.length - sweep.curve.remaining_length(u)
                  for u in np.linspace(*sweep.curve.interval, 401)])  # fmt: skip
    assert coarse.s == pytest.approx(s, abs=1e-9)
    q1 = np.gradient(coarse.q, s, axis=0, edge_order=2)
    q2 = np.gradient(q1, s, axis=0, edge_order=2)
    q3 = np.gradient(q2, s, axis=0, edge_order=2)
    inner = slice(5, -5)
    for ref, got, rtol in ((q1, coarse.q1, 1e-5), (q2, coarse.q2, 1e-3), (q3, coarse.q3, 2e-2)):
        scale = np.max(np.abs(got))  # the largest joint's
        assert np.all(np.abs(ref[inner] - got[inner]) <= rtol * scale)
    # the fine grid's q''' (its own central differences) agrees with the coarse grid's
    assert fine.q3[::10][inner] == pytest.approx(coarse.q3[inner], rel=1e-2, abs=1e-2)


def test_speed_factor_is_the_hand_derived_bound():
    n = 5
    q1 = np.tile([10.0, 0.0, 0.0, 0.0], (n, 1))
    zero = np.zeros((n, 4))
    deriv = PathDerivatives(np.linspace(0, 0.1, n), zero, q1, zero, zero)
    vel, acc, jerk = np.array([0.6, 1, 1, 1]), np.array([1.5, 3, 3, 3]), np.array([8.0, 9, 9, 9])
    v, a, j = 0.03, 0.2, 1.5
    k_v = LIMIT_MARGIN * 0.6 / (10 * v)
    k_a = (LIMIT_MARGIN * 1.5 / (10 * a)) ** 0.5
    k_j = (LIMIT_MARGIN * 8.0 / (10 * j)) ** (1 / 3)
    slow = speed_factor(deriv, (vel, acc, jerk), v, a, j)
    assert slow is not None and slow.joint == "theta1" and slow.quantity is Quantity.JERK
    assert slow.factor == pytest.approx(min(k_v, k_a, k_j), rel=1e-14)
    # the acceleration through q'': |q''| v^2 with q' = 0
    q2 = np.tile([0.0, 0.0, 1000.0, 0.0], (n, 1))
    deriv = PathDerivatives(deriv.s, zero, zero, q2, zero)
    slow = speed_factor(deriv, (vel, acc, np.full(4, 1e9)), 0.06, a, j)
    assert slow is not None and slow.joint == "d3" and slow.quantity is Quantity.ACCELERATION
    assert slow.factor == pytest.approx((LIMIT_MARGIN * 3 / (1000 * 0.06**2)) ** 0.5, rel=1e-14)
    # within every limit: no slowdown
    assert speed_factor(PathDerivatives(deriv.s, zero, zero, zero, zero),
                        (vel, acc, jerk), v, a, j) is None  # fmt: skip


def test_the_points_are_dense_enough_for_the_margin(elbow_pieces):
    """Timed from its default points, every piece keeps the joints within their limits on a grid
    ten times finer, and the bounds move by far less than the margin between the two."""
    config, pieces = elbow_pieces
    man = config.manipulator
    lim = config.manipulator.limits
    limits = tuple(np.asarray(x, dtype=float) for x in (lim.velocity, lim.acceleration, lim.jerk))
    m = config.motion
    checked = 0
    for piece in pieces[:40]:
        fixed = None if piece.fixed_normal is None else 0.0
        if fixed is not None:
            continue  # lines at a held phi: covered by the plans
        base = joint_path_derivatives(man, piece.curve, piece.surface)
        n = len(base.s)
        fine = joint_path_derivatives(man, piece.curve, piece.surface, points=10 * (n - 1) + 1)
        k = speed_factor(base, limits, m.speed, m.acceleration, m.jerk)
        factor = 1.0 if k is None else k.factor
        v, a, j = factor * m.speed, factor**2 * m.acceleration, factor**3 * m.jerk
        assert speed_factor(fine, limits, v, a, j, margin=1.0) is None
        k_fine = speed_factor(fine, limits, m.speed, m.acceleration, m.jerk)
        if k is not None:
            assert k_fine is not None and k_fine.factor == pytest.approx(k.factor, rel=2e-3)
        checked += 1
    assert checked > 20


def test_lower_joint_limits_slow_the_plan_instead_of_breaking_it():
    data = {
        "weld": {"type": "circumferential", "radius": 0.2},
        "scan": {"span": 0.4, "sweep_length": 0.04, "offset": 0.015, "spacing": 0.01},
        "probe": {"footprint": 0.05},
        "checks": {"min_volume_coverage": 0.0},
        "limits": {
            "velocity": [0.05, 0.1, 0.02, 0.2],
            "acceleration": [0.1, 0.3, 0.05, 0.5],
            "jerk": [0.5, 2.0, 0.3, 3.0],
        },  # fmt: skip
    }
    plan = plan_scan(config_from_dict(data))
    assert not [v for v in plan.report.violations if v.check.startswith("joint_")]
    quantities = {s["quantity"] for s in plan.report.slowdowns}
    assert quantities and quantities <= {"velocity", "acceleration", "jerk"}
    tr = plan.trajectory
    lim = plan.manipulator.limits
    assert np.all(np.abs(tr.dq) <= np.asarray(lim.velocity) * (1 + 1e-9))
    assert np.all(np.abs(tr.ddq) <= np.asarray(lim.acceleration) * (1 + 1e-9))


# --------------------------------------------------------------------------------------------
# the acquisition's data-rate cap
# --------------------------------------------------------------------------------------------


def test_acquisition_spec_cap_and_rules():
    assert AcquisitionSpec().speed_cap == pytest.approx(1.0)
    assert AcquisitionSpec(500, 0.002, 16, 2).speed_cap == pytest.approx(500 * 0.002 / 32)
    with pytest.raises(ParameterError, match=r"AcquisitionSpec\.beams = 1\.5: must be a whole"):
        AcquisitionSpec(beams=1.5)
    with pytest.raises(ParameterError, match=r"AcquisitionSpec\.averaging = 0: must be >= 1"):
        AcquisitionSpec(averaging=0)
    with pytest.raises(ParameterError, match=r"AcquisitionSpec\.prf_hz = 0: must be > 0 Hz"):
        AcquisitionSpec(prf_hz=0)


@pytest.mark.parametrize(
    "line, message",
    [
        ("beams = 2.5", r"acquisition\.beams = 2\.5: must be a whole number >= 1"),
        ("scan_step = -0.001", r"acquisition\.scan_step = -0\.001: must be > 0 m"),
        (
            "prf = 100",
            r"acquisition\.prf: unknown key \(valid: prf_hz, scan_step, beams, averaging",
        ),
    ],
)
def test_bad_acquisition_keys_exit_2(line, message, tmp_path, capsys):
    path = tmp_path / "bad.toml"
    path.write_text(f'[weld]\ntype = "circumferential"\n[acquisition]\n{line}\n')
    rc = main(["plan", str(path), "--no-plots", "-o", str(tmp_path / "out")])
    assert rc == 2
    assert re.search(message, capsys.readouterr().err)


@pytest.mark.parametrize("pattern", ["meander", "simple"])
def test_a_data_rate_cap_below_the_speed_binds(pattern):
    # 200 Hz, 1 mm, 4 beams, 2 averages: 0.025 m/s, below motion.speed = 0.03 m/s
    data = {
        "weld": {"type": "circumferential", "radius": 0.3},
        "scan": {
            "pattern": pattern,
            "span": 0.3,
            "sweep_length": 0.06,
            "offset": 0.015,
            "spacing": 0.01,
            "sides": ["above"],
        },  # fmt: skip
        "probe": {"footprint": 0.05, "angles_deg": [40, 70]},
        "checks": {"min_volume_coverage": 0.0},
        "acquisition": {"prf_hz": 200, "scan_step": 0.001, "beams": 4, "averaging": 2},
    }
    plan = plan_scan(config_from_dict(data))
    rep = plan.report.to_dict()
    assert rep["acquisition"] == {"prf_hz": 200.0, "scan_step": 0.001, "beams": 4.0,
                                  "averaging": 2.0, "speed_cap_m_s": pytest.approx(0.025),
                                  "binding": True}  # fmt: skip
    tr = plan.trajectory
    kind = SegmentKind.SWEEP if pattern == "meander" else SegmentKind.PATH
    recording = np.isin(tr.segment, [i for i, k in enumerate(tr.kinds) if k is kind])
    speed = np.linalg.norm(tr.dx[:, :3], axis=1)
    assert np.max(speed[recording]) == pytest.approx(0.025, rel=1e-9)
    assert np.max(speed[recording]) <= 0.025 * (1 + 1e-9)
    capped = [s for s in rep["slowdowns"] if s["quantity"] == "data_rate"]
    assert capped and all(s["joint"] is None for s in capped)
    assert all(0.025 / 0.03 - 1e-9 <= s["factor"] < 1.0 for s in capped)
    assert {tr.kinds[s["segment"]] for s in capped} == {kind}
    # the index moves are not recordings: they may still cruise at motion.speed
    if pattern == "meander":
        index = np.isin(tr.segment, [i for i, k in enumerate(tr.kinds) if k is SegmentKind.INDEX])
        assert np.max(speed[index]) <= 0.03 * (1 + 1e-9)


def test_a_simple_scans_coverage_stations_follow_the_scan_step():
    base = {
        "weld": {"type": "circumferential", "radius": 0.3},
        "scan": {"pattern": "simple", "span": 0.2, "offset": 0.015, "sides": ["above"]},
        "probe": {"footprint": 0.05, "angles_deg": [40, 70]},
        "checks": {"min_volume_coverage": 0.0},
    }
    counts = {}
    for step in (0.002, 0.004):
        data = {**base, "acquisition": {"scan_step": step}}
        cov = plan_scan(config_from_dict(data)).report.coverage
        counts[step] = cov["sides"]["above"]["stations"]
    weld_length = 0.2 * 0.3  # the span along the weld, rad times radius
    assert counts[0.002] == pytest.approx(weld_length / 0.002, abs=2)
    assert counts[0.004] == pytest.approx(weld_length / 0.004, abs=2)


# --------------------------------------------------------------------------------------------
# random pipes
# --------------------------------------------------------------------------------------------


@settings(max_examples=6, suppress_health_check=[HealthCheck.too_slow])
@given(
    radius=st.floats(0.06, 0.5),
    height=st.floats(-0.5, -0.3),
    start=st.floats(0.0, 6.0),
)
def test_random_pipes_never_break_a_joint_limit(radius, height, start):
    data = {
        "design": {"a1": radius + 0.15},
        "weld": {"type": "circumferential", "radius": radius, "z_weld": height},
        "scan": {"span": 0.05 / radius, "start_angle": start, "sides": ["above"],
                 "offset": 0.015, "sweep_length": 0.04, "spacing": 0.01},  # fmt: skip
        "probe": {"footprint": 0.05},
        "checks": {"min_volume_coverage": 0.0, "min_overlap": 0.0},
    }
    plan = plan_scan(config_from_dict(data))
    broken = [v.message for v in plan.report.violations if v.check.startswith("joint_")]
    assert not broken
    tr = plan.trajectory
    lim = plan.manipulator.limits
    assert np.all(np.abs(tr.dq) <= np.asarray(lim.velocity) * (1 + 1e-9))
    assert np.all(np.abs(tr.ddq) <= np.asarray(lim.acceleration) * (1 + 1e-9))
    jerk = np.abs(np.diff(tr.ddq, axis=0)) / tr.sample_time
    assert np.all(jerk <= np.asarray(lim.jerk) * (1 + 1e-9))
