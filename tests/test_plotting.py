"""The plan pictures and the animation: real image files of the expected size and content."""

from __future__ import annotations

import math
import os
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from PIL import Image

from pipescan.errors import InputError
from pipescan.io.config import config_from_dict
from pipescan.kinematics.chain import link_points
from pipescan.planning.planner import plan_scan
from pipescan.plotting.animation import frame_samples, write_animation
from pipescan.plotting.plan import (
    SCENE_POSES,
    joints_figure,
    margins_figure,
    scene_figure,
    spacing_figure,
    write_plan_figures,
)

#: Explicit scan lengths (the scan keys default to "auto", which the path builder refuses).
LENGTHS = {"offset": 0.01, "sweep_length": 0.10, "spacing": 0.03}

# Figure sizes in inches at 110 dpi (plotting.plan._DPI)
_SIZES = {
    "scene.png": (1650, 880),
    "joints.png": (1650, 1100),
    "margins.png": (1650, 1100),
    "spacing.png": (1210, 550),
    "coverage-run.png": (1540, 660),
    "coverage-above.png": (1540, 660),
    "cross-section.png": (1540, 880),
}


def _small(weld: dict, scan: dict) -> dict:
    return {"weld": weld, "scan": {**LENGTHS, **scan}, "motion": {"sample_time": 0.05}}


@pytest.fixture(scope="module")
def meander_plan():
    """A short meander on the paper's branch weld (a few sweeps, coarse time grid)."""
    return plan_scan(config_from_dict(_small({"type": "branch"}, {"span": 0.45})))


@pytest.fixture(scope="module")
def simple_plan():
    """A simple path along part of a circumferential weld."""
    scan = {"pattern": "simple", "side": "above", "span": 0.5}
    return plan_scan(config_from_dict(_small({"type": "circumferential"}, scan)))


def _check_png(path, size):
    with Image.open(path) as im:
        assert im.format == "PNG"
        assert im.size == size
        assert im.mode in ("RGB", "RGBA")
        pixels = np.asarray(im.convert("L"), dtype=float)
    assert pixels.std() > 10.0  # not blank
    assert (pixels < 128).mean() > 0.002  # there is dark ink (text, lines)


def test_meander_figures_are_real_pngs(meander_plan, tmp_path):
    out = tmp_path / "pics"
    written = write_plan_figures(meander_plan, out)
    assert [p.name for p in written] == ["scene.png", "joints.png", "margins.png", "spacing.png",
                                         "coverage-run.png", "cross-section.png"]  # fmt: skip
    for p in written:
        _check_png(p, _SIZES[p.name])
    assert sorted(p.name for p in out.iterdir()) == sorted(p.name for p in written)  # no temp


def _figure_texts(fig):
    """Every text of the figure's axes: free texts and the axis labels."""
    return [t.get_text() for ax in fig.axes for t in ax.texts] + [
        label for ax in fig.axes for label in (ax.get_xlabel(), ax.get_ylabel())
    ]


def test_spacing_figure_names_the_closing_gap_of_a_partial_span(meander_plan):
    assert not meander_plan.path.spacing.full_turn
    texts = _figure_texts(spacing_figure(meander_plan))
    assert any("closing gap (last foot to the end of the span)" in t for t in texts), texts
    assert not any("back to the first" in t for t in texts)


def test_spacing_figure_names_the_closing_gap_of_a_full_turn():
    scan = {"side": "above", "spacing": 0.3}
    plan = plan_scan(config_from_dict(_small({"type": "circumferential"}, scan)))
    assert plan.path.spacing.full_turn
    texts = _figure_texts(spacing_figure(plan))
    assert any("closing gap (last foot back to the first)" in t for t in texts), texts


def test_pictures_into_a_file_path_is_bad_input(simple_plan, tmp_path):
    target = tmp_path / "not-a-dir"
    target.write_text("x", encoding="utf-8")
    with pytest.raises(InputError, match=r"pictures: '.*not-a-dir' exists and is not a directory"):
        write_plan_figures(simple_plan, target)


def test_simple_scan_has_no_spacing_figure(simple_plan, tmp_path):
    written = write_plan_figures(simple_plan, tmp_path)
    assert [p.name for p in written] == ["scene.png", "joints.png", "margins.png",
                                         "coverage-above.png", "cross-section.png"]  # fmt: skip
    for p in written:
        _check_png(p, _SIZES[p.name])


def test_drawn_manipulator_reaches_its_path_point(meander_plan):
    import matplotlib.pyplot as plt

    fig = scene_figure(meander_plan)
    traj = meander_plan.trajectory
    arms = [
        line
        for ax in fig.axes
        for line in ax.get_lines()
        if (line.get_gid() or "").startswith("manipulator-pose-")
    ]
    assert len(arms) == SCENE_POSES
    for line in arms:
        i = int(line.get_gid().rsplit("-", 1)[1])
        xs, ys, zs = line.get_data_3d()
        tip = np.array([xs[-1], ys[-1], zs[-1]])
        # the arm ends at the planned path point of its sample ...
        np.testing.assert_allclose(tip, traj.x[i, :3], rtol=0, atol=1e-9)
        # ... and joint 2 lies on the clamp ring of radius a1 in the base plane
        np.testing.assert_allclose(math.hypot(xs[0], ys[0]), meander_plan.manipulator.design.a1)
        assert abs(zs[0]) < 1e-12
    # the forward model and the drawn chain agree at every sample, not only the drawn poses
    tips = link_points(meander_plan.manipulator.design, traj.q)[:, -1]
    np.testing.assert_allclose(tips, meander_plan.manipulator.forward(traj.q)[:, :3], atol=1e-12)
    plt.close(fig)


def _has_limit(ax, value: float) -> bool:
    dashed = [
        line for line in ax.get_lines() if line.get_linestyle() == "--" and len(line.get_ydata())
    ]
    if any(np.allclose(line.get_ydata(), value) for line in dashed):
        return True
    return any(f"{abs(value):.3g}" in t.get_text() for t in ax.texts)


def test_joint_limits_are_drawn_or_named(meander_plan):
    import matplotlib.pyplot as plt

    fig = joints_figure(meander_plan)
    lim = meander_plan.manipulator.limits
    axes = np.asarray(fig.axes[:12]).reshape(4, 3)
    for j in range(4):
        scale = 1.0 if j == 2 else 180.0 / math.pi
        for c, (lo, hi) in enumerate(
            [
                (lim.position_min[j], lim.position_max[j]),
                (-lim.velocity[j], lim.velocity[j]),
                (-lim.acceleration[j], lim.acceleration[j]),
            ]
        ):
            ax = axes[j, c]
            assert "[" in ax.get_ylabel() and "]" in ax.get_ylabel()  # units
            for v in (lo, hi):
                assert _has_limit(ax, v * scale), (j, c, v)
    plt.close(fig)


def test_margin_thresholds_are_drawn(meander_plan):
    import matplotlib.pyplot as plt

    fig = margins_figure(meander_plan)
    checks = meander_plan.config.checks
    for ax, value in zip(fig.axes, (checks.min_d3, checks.min_rho), strict=False):
        assert _has_limit(ax, value)
    assert _has_limit(fig.axes[3], checks.tilt_limit_deg)
    plt.close(fig)


def test_the_gif_plays_at_the_rate_its_title_counts_with(meander_plan, tmp_path):
    """A GIF stores whole hundredths of a second: 15 frames a second is a 7/100 s delay, and the
    frames are taken (and the speed-up named) at the 100/7 per second the GIF plays at."""
    from pipescan.plotting.animation import gif_delay

    assert gif_delay(15) == (7, 100 / 7) and gif_delay(4) == (25, 4.0)
    assert gif_delay(1000)[0] == 2  # the shortest delay viewers honour
    path = write_animation(meander_plan, tmp_path / "scan.gif", fps=15, seconds=1.0)
    with Image.open(path) as im:
        assert im.info["duration"] == 70
        assert im.n_frames == round(1.0 * 100 / 7) + 1


def test_animation_frames_and_size(meander_plan, tmp_path):
    path = write_animation(meander_plan, tmp_path / "scan.gif", fps=4, seconds=1.0)
    assert path == tmp_path / "scan.gif"
    with Image.open(path) as im:
        assert im.format == "GIF"
        assert im.size == (640, 480)
        assert im.n_frames == 5  # 1 s at 4 frames per second, first and last included
        assert im.info["duration"] == 250
        first = np.asarray(im.convert("L"), dtype=float)
        im.seek(im.n_frames - 1)
        last = np.asarray(im.convert("L"), dtype=float)
    assert first.std() > 10.0
    assert np.abs(first - last).sum() > 0  # the arm moved
    assert [p.name for p in tmp_path.iterdir()] == ["scan.gif"]
    mask = os.umask(0)
    os.umask(mask)
    assert path.stat().st_mode & 0o777 == 0o666 & ~mask  # a normal file, not mkstemp's 0600


def test_frame_samples():
    t = np.arange(0, 100.0, 0.01)
    idx = frame_samples(t, fps=10, seconds=20)
    assert idx.size == 201 and idx[0] == 0 and idx[-1] == t.size - 1
    assert np.all(np.diff(idx) > 0)
    # spread evenly over the plan's time, each frame the nearest sample
    np.testing.assert_allclose(t[idx], np.linspace(0, t[-1], 201), atol=0.005 + 1e-12)
    short = frame_samples(t[:501], fps=10, seconds=20)  # a 5 s plan plays in real time
    assert short.size == 51
    coarse = np.array([0.0, 1.0, 2.0])
    assert frame_samples(coarse, fps=30, seconds=20).tolist() == [0, 1, 2]  # at most one per sample


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"fps": 0, "seconds": 1}, r"fps: 0 must be a finite number > 0"),
        ({"fps": 10, "seconds": -2.0}, r"seconds: -2.0 must be a finite number > 0"),
        ({"fps": math.nan, "seconds": 1}, r"fps: nan must be"),
    ],
)
def test_frame_samples_bad_input(kwargs, match):
    with pytest.raises(InputError, match=match):
        frame_samples(np.arange(10.0), **kwargs)


@settings(max_examples=60, deadline=None, derandomize=True)
@given(
    n=st.integers(2, 5000),
    dt=st.floats(1e-3, 0.5),
    fps=st.floats(1.0, 30.0),
    seconds=st.floats(0.5, 40.0),
)
def test_frame_samples_properties(n, dt, fps, seconds):
    t = np.arange(n) * dt
    idx = frame_samples(t, fps=fps, seconds=seconds)
    assert idx[0] == 0 and idx[-1] == n - 1
    assert np.all(np.diff(idx) > 0)  # increasing: no frame shown twice, none out of order
    playing = min(seconds, t[-1])
    assert 2 <= idx.size <= min(n, round(playing * fps) + 1) or idx.size == 2


def test_frame_samples_empty_times():
    with pytest.raises(InputError, match=r"t: expected a non-empty 1-D array"):
        frame_samples(np.array([]), fps=10, seconds=1)


def test_animation_bad_directory(meander_plan, tmp_path):
    with pytest.raises(InputError, match=r"animation: directory .* does not exist"):
        write_animation(meander_plan, tmp_path / "missing" / "a.gif")


def test_modules_import_without_matplotlib():
    code = (
        "import sys; import pipescan.plotting.plan, pipescan.plotting.animation, pipescan.io.urdf; "
        "sys.exit(1 if 'matplotlib' in sys.modules else 0)"
    )
    assert subprocess.run([sys.executable, "-c", code], check=False).returncode == 0


def test_pictures_leave_pyplot_and_the_backend_alone(tmp_path):
    """Figures live on their own Agg canvas: no pyplot import, no backend switch (notebooks)."""
    import subprocess
    import sys

    code = (
        "import sys, matplotlib\n"
        "matplotlib.use('svg')\n"
        "from pipescan import config_from_dict, plan_scan\n"
        "from pipescan.plotting.plan import write_plan_figures\n"
        "plan = plan_scan(config_from_dict({'weld': {'type': 'circumferential'},"
        f" 'scan': {{'span': 0.2, **{LENGTHS!r}}}, 'motion': {{'sample_time': 0.05}}}}))\n"
        f"paths = write_plan_figures(plan, {str(tmp_path)!r})\n"
        "assert paths, paths\n"
        "assert matplotlib.get_backend() == 'svg', matplotlib.get_backend()\n"
        "assert 'matplotlib.pyplot' not in sys.modules\n"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr


@pytest.fixture(scope="module")
def fine_plan():
    """A short meander sampled at 1 ms: more samples than the plots have pixel columns."""
    cfg = {
        "weld": {"type": "branch"},
        "scan": {"span": 0.2, **LENGTHS},
        "motion": {"sample_time": 0.001},
    }
    return plan_scan(config_from_dict(cfg))


def test_time_plots_are_decimated_and_keep_the_extremes(fine_plan):
    from pipescan.plotting.canvas import axes_columns

    traj = fine_plan.trajectory
    n = len(traj.t)
    fig = joints_figure(fine_plan)
    axes = np.asarray(fig.axes[:12]).reshape(4, 3)
    columns = axes_columns(axes[0, 0])
    assert n > 10 * columns
    for j in range(4):
        scale = 1.0 if j == 2 else 180.0 / math.pi
        for c, values in enumerate((traj.q, traj.dq, traj.ddq)):
            (line,) = [ln for ln in axes[j, c].get_lines() if ln.get_linestyle() == "-"]
            x, y = line.get_xdata(), line.get_ydata()
            assert len(y) <= 2 * columns + 2
            assert x[0] == traj.t[0] and x[-1] == traj.t[-1]
            np.testing.assert_allclose([y.min(), y.max()], scale * np.array(
                [values[:, j].min(), values[:, j].max()]), rtol=1e-12)  # fmt: skip
    fig = margins_figure(fine_plan)
    tilt = np.degrees(traj.tilt)
    (line,) = [ln for ln in fig.axes[3].get_lines() if ln.get_linestyle() == "-"]
    assert len(line.get_ydata()) <= 2 * axes_columns(fig.axes[3]) + 2 < n
    np.testing.assert_allclose(np.nanmax(line.get_ydata()), np.nanmax(tilt), rtol=1e-12)
    np.testing.assert_allclose(np.nanmin(line.get_ydata()), np.nanmin(tilt), rtol=1e-12)


def test_path_lines_take_the_style_asked_for(meander_plan):
    """draw_path honours alpha and clipping (the animation's faint path under the trail)."""
    from pipescan.plotting.canvas import new_figure
    from pipescan.plotting.scene3d import draw_path, path_samples

    fig = new_figure(figsize=(4, 3))
    ax = fig.add_subplot(projection="3d")
    traj = meander_plan.trajectory
    lines = draw_path(ax, traj, alpha=0.4, clip=True, samples=path_samples(traj, 1e-3))
    assert {line.get_label() for line in lines} == {k.value for k in traj.kinds}
    assert all(line.get_alpha() == 0.4 for line in lines)
    assert all(line._axlim_clip for line in lines)
    # every segment's ends are drawn: each sample's point lies on the line of its kind
    x = np.asarray(traj.x)[:, :3]
    for line in lines:
        pts = np.column_stack(line.get_data_3d())
        kind = next(k for k in traj.kinds if k.value == line.get_label())
        ends = [i for i in range(len(traj.t)) if traj.kinds[traj.segment[i]] is kind and (
            i == 0 or traj.segment[i - 1] != traj.segment[i])]  # fmt: skip
        for i in ends:
            assert np.any(np.all(pts == x[i], axis=1)), (kind, i)


def test_encode_png_round_trips_through_an_independent_decoder():
    import io

    from pipescan.plotting.canvas import encode_png

    rng = np.random.default_rng(4)
    rgb = rng.integers(0, 256, (37, 53, 3), dtype=np.uint8)
    rgb[:10] = 255  # flat rows, as in a picture
    data = encode_png(rgb, dpi=110, text={"Software": "pipescan test"})
    with Image.open(io.BytesIO(data)) as im:
        im.load()  # Pillow checks every chunk's CRC and the zlib stream
        assert im.format == "PNG" and im.mode == "RGB" and im.size == (53, 37)
        np.testing.assert_array_equal(np.asarray(im), rgb)
        assert im.info["Software"] == "pipescan test"
        np.testing.assert_allclose(im.info["dpi"], (110, 110), atol=0.01)


@pytest.mark.parametrize(
    "bad", [np.zeros((4, 4), np.uint8), np.zeros((4, 4, 4), np.uint8), np.zeros((4, 4, 3)),
            np.zeros((0, 4, 3), np.uint8)],  # fmt: skip
)
def test_encode_png_bad_input(bad):
    from pipescan.plotting.canvas import encode_png

    with pytest.raises(InputError, match=r"rgb: expected a non-empty \(height, width, 3\) array"):
        encode_png(bad)
