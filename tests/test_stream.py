"""Streaming: the samples do not depend on how they are cut into blocks; stream_plan reports
what plan_scan reports; the decimating sink keeps every k-th sample and the extremes."""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
import pytest

from pipescan.io.config import config_from_dict
from pipescan.planning import trajectory as trajectory_module
from pipescan.planning.decimate import DecimatingSink
from pipescan.planning.passes import PassSpec
from pipescan.planning.planner import plan_scan, stream_plan
from pipescan.planning.samples import SAMPLE_FIELDS, MotionKind, SampleBlock
from pipescan.planning.sampling import TrajectoryStream
from pipescan.planning.scan import build_scan
from pipescan.planning.segments import SegmentKind
from pipescan.planning.trajectory import collect_trajectory


@functools.cache
def _config(weld="branch"):
    return config_from_dict({"weld": {"type": weld}, "scan": {"span": 0.15, "sweep_length": 0.03,
                                                             "offset": 0.01, "spacing": 0.03},
                             "motion": {"sample_time": 0.01}, "probe": {"footprint": 0.05},
                             "checks": {"min_volume_coverage": 0.0}})  # fmt: skip


def _stream(rows, weld="branch"):
    cfg = _config(weld)
    path = build_scan(cfg.weld, cfg.scan)
    stream = TrajectoryStream(cfg.manipulator, (PassSpec(path),), cfg.motion, rows=rows)
    blocks = list(stream)
    return blocks, stream


@pytest.mark.parametrize("weld", ["branch", "elbow"])
def test_samples_do_not_depend_on_the_block_size(weld):
    ref_blocks, ref_stream = _stream(10**7, weld)
    assert len(ref_blocks) == 1
    ref = collect_trajectory(ref_blocks, ref_stream.timings, 0.01)
    blocks, stream = _stream(37, weld)
    assert all(len(b) == 37 for b in blocks[:-1]) and 0 < len(blocks[-1]) <= 37
    assert [b.start for b in blocks] == list(range(0, len(ref), 37))
    got = collect_trajectory(blocks, stream.timings, 0.01)
    for name in SAMPLE_FIELDS:
        np.testing.assert_allclose(getattr(got, name), getattr(ref, name), rtol=0, atol=1e-12,
                                   err_msg=name)  # fmt: skip
    assert stream.timings == ref_stream.timings


def test_segments_record_their_kind_of_motion():
    blocks, stream = _stream(1000)
    motions = [tm.motion for tm in stream.timings]
    kinds = [tm.kind for tm in stream.timings]
    assert motions[0] is MotionKind.JOINT_SPACE and motions[-1] is MotionKind.JOINT_SPACE
    for tm in stream.timings:
        assert (tm.length is None) == (tm.motion is MotionKind.JOINT_SPACE)
        if tm.kind in (SegmentKind.SWEEP, SegmentKind.INDEX):
            assert tm.motion is MotionKind.CARTESIAN
    assert kinds.count(SegmentKind.APPROACH) == 3  # two transits and the touch-down


def test_no_sample_cap():
    assert not hasattr(trajectory_module, "MAX_SAMPLES")


def test_stream_plan_reports_what_plan_scan_reports():
    cfg = _config()
    plan = plan_scan(cfg)

    class Keep:
        def __init__(self):
            self.blocks: list[SampleBlock] = []

        def write(self, block):
            self.blocks.append(block)

    keep = Keep()
    streamed = stream_plan(cfg, [keep])
    assert streamed.report == plan.report
    assert sum(len(b) for b in keep.blocks) == len(plan.trajectory)
    np.testing.assert_array_equal(np.concatenate([b.q for b in keep.blocks]), plan.trajectory.q)
    assert streamed.timings == plan.trajectory.timings()


def test_decimating_sink_keeps_a_stride_and_the_extremes():
    cfg = _config()
    plan = plan_scan(cfg)
    tr = plan.trajectory
    whole = DecimatingSink(max_samples=len(tr))
    for b in tr.blocks(100):
        whole.write(b)
    assert whole.stride == 1
    np.testing.assert_array_equal(whole.trajectory(tr.timings(), 0.01).q, tr.q)

    sink = DecimatingSink(max_samples=200)
    for b in tr.blocks(500):
        sink.write(b)
    kept = sink.trajectory(tr.timings(), 0.01)
    assert sink.stride > 1 and len(kept) < 2 * 200 + 34 * (len(tr) // 500 + 1)
    index = np.rint(kept.t / 0.01).astype(int)
    assert np.all(np.diff(index) > 0)  # in time order, no sample twice
    np.testing.assert_array_equal(kept.q, tr.q[index])
    assert np.all(np.isin(np.arange(0, len(tr), sink.stride), index))
    for name in ("q", "dq", "ddq"):
        col = getattr(tr, name)
        np.testing.assert_array_equal(getattr(kept, name).max(axis=0), col.max(axis=0))
        np.testing.assert_array_equal(getattr(kept, name).min(axis=0), col.min(axis=0))
    assert np.nanmax(kept.tilt) == np.nanmax(tr.tilt)


def test_a_sample_budget_refuses_a_plan_before_sampling():
    from pipescan.errors import ParameterError
    from pipescan.planning.sampling import SampleBudget

    SampleBudget(100, "that fit").check(1.0, 0.01, 0.5)  # exactly 100: fits
    with pytest.raises(ParameterError, match=r"^MotionSpec\.sample_time = 0\.01: the plan lasts "
                       r"1\.5 s \(a scan path of 0\.5 m\), which would take 150 samples, more "
                       r"than the 100 samples that fit; check that the scan's lengths are in "
                       r"metres .*, else raise MotionSpec\.sample_time"):  # fmt: skip
        SampleBudget(100, "that fit").check(1.5, 0.01, 0.5)
    cfg = _config()
    path = build_scan(cfg.weld, cfg.scan)
    with pytest.raises(ParameterError, match="more than the 10 samples in the test"):
        TrajectoryStream(cfg.manipulator, (PassSpec(path),), cfg.motion,
                         budget=SampleBudget(10, "in the test"))  # fmt: skip


def test_planning_errors_name_the_file_keys():
    from pipescan.errors import ConfigError, ParameterError, UnreachableError
    from pipescan.io.config import as_config_error

    err = as_config_error(ParameterError("MotionSpec", "sample_time", 5.0, "too long"))
    assert isinstance(err, ConfigError) and str(err) == "motion.sample_time = 5.0: too long"
    assert err.key == "motion.sample_time"
    err = as_config_error(ParameterError("MotionSpec", "standoff", -1.0, "must be > 0"))
    assert str(err) == "scan.standoff = -1.0: must be > 0"
    err = as_config_error(ParameterError("JointLimits", "jerk", 0.0, "must be > 0", index=1))
    assert str(err) == "limits.jerk[1] = 0.0: must be > 0"
    err = as_config_error(UnreachableError("x unreachable; a smaller Design.zk (MotionSpec.home)"))
    assert str(err) == "x unreachable; a smaller design.zk (motion.home)"


def _arm(cfg, plan):
    from pipescan.planning.arm_clearance import ArmClearance

    mounts = {s.side: s.mount_deg for s in plan.coverage.sides}
    return ArmClearance.build(cfg.manipulator.design, cfg.weld, cfg.part, cfg.probe, cfg.bodies,
                              mounts_deg=mounts, min_clearance=cfg.checks.min_clearance,
                              standoff=cfg.motion.standoff)  # fmt: skip


def test_check_trajectory_on_an_in_memory_trajectory_gives_the_plans_report():
    """The in-memory entry point of the checks reports what the streamed checks reported."""
    from pipescan.planning.checks import check_trajectory
    from pipescan.planning.planner import spacing_summary

    cfg = _config()
    plan = plan_scan(cfg)
    report = check_trajectory(
        plan.trajectory, cfg.manipulator, cfg.checks, path_length=plan.path.length,
        spacing=spacing_summary(plan.path, cfg.scan.method.value), inputs=plan.report.inputs,
        clearance=_arm(cfg, plan), coverage=plan.coverage,
    )  # fmt: skip
    # the slowdowns come from the timing, not from the checks
    report = dataclasses.replace(report, slowdowns=plan.report.slowdowns)
    assert report.to_dict() == plan.report.to_dict()
