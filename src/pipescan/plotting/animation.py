"""An animated GIF of the manipulator following a plan's trajectory over the pipes.

The trajectory is subsampled to a length and frame rate a person watches (by default 20 s at
15 frames per second -- 100/7 per second, the nearest rate a GIF stores --, or the plan's real
duration when it is shorter); the title shows the elapsed plan time and the speed-up the GIF
plays at. The arm is drawn from :func:`pipescan.kinematics.chain.link_points`, the same chain
as the URDF and the 3D scene, with the scene's drawing functions. matplotlib (an Agg canvas,
outside pyplot) and Pillow are imported only inside the function; the GIF is written to a
temporary file and renamed into place.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import TYPE_CHECKING, cast

import numpy as np
from numpy.typing import NDArray

from pipescan.errors import InputError
from pipescan.io.export import atomic_writer
from pipescan.kinematics.chain import link_points
from pipescan.plotting.bodies3d import draw_bodies, draw_clamp_ring, light_from_view, update_bodies
from pipescan.plotting.canvas import new_figure
from pipescan.plotting.kinds import KIND_COLOURS
from pipescan.plotting.scene3d import (
    draw_centreline,
    draw_path,
    draw_pipes,
    joint2_circle,
    label_3d,
    path_samples,
    pipe_meshes,
    scan_region,
    set_equal_3d,
    view_azimuth,
)

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.artist import Artist
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from mpl_toolkits.mplot3d.axes3d import Axes3D
    from PIL import Image

    from pipescan.planning.planner import Plan

__all__ = ["frame_samples", "gif_delay", "write_animation"]

_MAX_FRAMES = 1200
#: The path and the trail are drawn through points this fraction of the view's size apart.
_PATH_STEP = 1.0 / 2000
_SWATCHES = (*KIND_COLOURS.values(), "#303030", "#ff9f1c", "#e41a1c", "#d62728", "#000000")
#: Camera elevation [deg].
_ELEV = 18.0
#: The capsules' facets round and rings over each end (coarser than the scene's: the frames
#: are small, and each frame moves and draws them again).
_AROUND, _CAP = 8, 2


def _check_positive(name: str, value: float) -> float:
    v = float(value)
    if not (math.isfinite(v) and v > 0):
        raise InputError(f"{name}: {value!r} must be a finite number > 0")
    return v


class _PaletteFrames:
    """GIF frames, each mapped onto one palette (the first frame's, plus swatches of the
    drawing colours) without dithering: consecutive frames differ only where the arm moves,
    so Pillow stores small changed regions and the GIF stays small."""

    def __init__(self) -> None:
        self.frames: list[Image.Image] = []
        self._palette: Image.Image | None = None

    def add_rgba(self, rgba: NDArray[np.uint8]) -> None:
        """Add a frame from an RGBA pixel array (h, w, 4)."""
        from PIL import Image

        frame = Image.fromarray(np.ascontiguousarray(rgba[..., :3]), "RGB")
        if self._palette is None:
            size = 24
            height = max(frame.height, size * len(_SWATCHES))
            src = Image.new("RGB", (frame.width + size, height), "white")
            src.paste(frame, (0, 0))
            for k, colour in enumerate(_SWATCHES):
                src.paste(colour, (frame.width, k * size, frame.width + size, (k + 1) * size))
            self._palette = src.quantize(colors=256, method=Image.Quantize.MEDIANCUT)
        self.frames.append(frame.quantize(palette=self._palette, dither=Image.Dither.NONE))

    def write(self, path: Path, delay_cs: int) -> None:
        """Write the frames as a looping GIF to ``path`` atomically, ``delay_cs`` hundredths
        of a second each (the unit a GIF stores)."""
        with atomic_writer(path, "wb") as fh:
            self.frames[0].save(
                fh, format="GIF", save_all=True, append_images=self.frames[1:],
                duration=10 * delay_cs, loop=0,
            )  # fmt: skip


def gif_delay(fps: float) -> tuple[int, float]:
    """The frame delay a GIF can store for ``fps`` [1/s]: whole hundredths of a second (at
    least 2, the shortest delay viewers honour), and the frame rate it plays at.

    >>> gif_delay(15)
    (7, 14.285714285714286)
    """
    delay = max(2, round(100.0 / fps))
    return delay, 100.0 / delay


def frame_samples(t: NDArray[np.float64], *, fps: float, seconds: float) -> NDArray[np.intp]:
    """Indices of the trajectory samples shown in the frames.

    The animation lasts ``min(seconds, duration)`` at ``fps`` frames per second (at least two
    frames, at most 1200); the frames are spread evenly over the plan's time and each shows
    the sample nearest its time, the first and last samples included.

    Parameters
    ----------
    t : array_like, shape (n,) [s]
        Sample times, increasing.
    fps : float
        Frames per second of the GIF, > 0.
    seconds : float
        Longest playing time [s], > 0.

    Returns
    -------
    ndarray of int, shape (frames,)

    Raises
    ------
    InputError
        If ``fps`` or ``seconds`` is not a finite number > 0, or ``t`` is empty.
    """
    fps = _check_positive("fps", fps)
    seconds = _check_positive("seconds", seconds)
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size == 0:
        raise InputError(f"t: expected a non-empty 1-D array of sample times, got shape {t.shape}")
    duration = float(t[-1] - t[0])
    frames = int(round(min(seconds, duration) * fps)) + 1
    frames = max(2, min(frames, _MAX_FRAMES, max(t.size, 2)))
    times = np.linspace(t[0], t[-1], frames)
    idx = np.clip(np.searchsorted(t, times), 0, t.size - 1)
    prev = np.clip(idx - 1, 0, t.size - 1)
    nearer_prev = np.abs(t[prev] - times) <= np.abs(t[idx] - times)
    return np.where(nearer_prev, prev, idx)


def _still_scene(
    fig: Figure, plan: Plan, arms: NDArray[np.float64]
) -> tuple[Axes3D, NDArray[np.intp]]:
    """The axes with what does not move: pipes, weld, the whole path, the clamp ring, clipped
    to the box the arm (frames, 5, 3) and the path sweep out. Returns the axes and the samples
    the path is drawn through (:func:`path_samples`)."""
    traj = plan.trajectory
    x = np.asarray(traj.x)
    ax = fig.add_subplot(1, 1, 1, projection="3d", computed_zorder=False)
    fig.subplots_adjust(left=0.0, right=1.0, bottom=0.0, top=0.93)
    # the box the arm and the path sweep out, widened to a watchable shape; pipes clipped to it
    box = np.concatenate([arms.reshape(-1, 3), x.min(axis=0)[None, :3], x.max(axis=0)[None, :3]])
    lo, hi = box.min(axis=0), box.max(axis=0)
    half = np.maximum(0.5 * (hi - lo), 0.42 * float(np.max(hi - lo)))
    step = 2 * float(half.max()) * _PATH_STEP
    meshes = pipe_meshes(plan.weld)
    draw_pipes(ax, plan.weld, alpha=0.14, counts=(72, 16), clip=True, meshes=meshes)
    draw_centreline(ax, plan.weld, clip=True)
    samples = path_samples(traj, step)
    draw_path(ax, traj, lw=0.8, alpha=0.4, clip=True, samples=samples)
    ax.plot(*joint2_circle(plan.manipulator.design).T, color="#303030", lw=0.8, ls="--",
            axlim_clip=True)  # fmt: skip
    if plan.arm is not None:
        draw_clamp_ring(ax, plan.arm, _light(plan), clip=True)
    mid = 0.5 * (lo + hi)
    set_equal_3d(ax, np.stack([mid - half, mid + half]), pad=0.05, zoom=0.88)
    ax.view_init(elev=_ELEV, azim=view_azimuth(*scan_region(traj)))
    label_3d(ax, ticks=4, labelpad=4, pad=3)
    return ax, samples


def _light(plan: Plan) -> NDArray[np.float64]:
    """The bodies' light, from the animation's camera."""
    return light_from_view(_ELEV, view_azimuth(*scan_region(plan.trajectory)))


def _blit_frames(
    fig: Figure,
    ax: Axes3D,
    plan: Plan,
    frames: NDArray[np.intp],
    arms: NDArray[np.float64],
    kept: NDArray[np.intp],
    speed_note: str,
) -> _PaletteFrames:
    """Render the frames: the still scene drawn once, then per frame restored and only the
    moving artists (trail, bodies, arm, joints, tip, title) drawn on top of it (blitting)."""
    traj = plan.trajectory
    t = np.asarray(traj.t)
    x = np.asarray(traj.x)[:, :3]
    q = np.asarray(traj.q)
    side = np.asarray(traj.side)
    segment = np.asarray(traj.segment)
    duration = float(t[-1] - t[0])
    (trail,) = ax.plot([], [], [], color="k", lw=1.2)
    body = plan.arm
    light = _light(plan)
    bodies = None if body is None else draw_bodies(ax, body, q[frames[0]], int(side[frames[0]]),
                                                   light, around=_AROUND, cap=_CAP)  # fmt: skip
    (arm,) = ax.plot([], [], [], color="#303030", lw=4.0 if body is None else 1.2,
                     solid_capstyle="round")  # fmt: skip
    (joints,) = ax.plot([], [], [], "o", color="#ff9f1c", mec="k", mew=0.6,
                        ms=6 if body is None else 4.5)  # fmt: skip
    (tip,) = ax.plot([], [], [], "v", color="#e41a1c", mec="k", mew=0.6,
                     ms=7 if body is None else 5)  # fmt: skip
    title = ax.set_title("", fontsize=11)
    moving: tuple[Artist, ...] = (trail, arm, joints, tip, title)
    if bodies is not None:  # drawn after the trail, under the arm's axis
        moving = (trail, bodies, arm, joints, tip, title)
    for artist in moving:
        artist.set_animated(True)
    canvas = cast("FigureCanvasAgg", fig.canvas)  # new_figure attaches an Agg canvas
    canvas.draw()
    background = canvas.copy_from_bbox(fig.bbox)
    gif = _PaletteFrames()
    for k, i in enumerate(frames.tolist()):
        pts = arms[k]
        way = np.concatenate([x[kept[: np.searchsorted(kept, i)]], x[i : i + 1]])
        trail.set_data_3d(way[:, 0], way[:, 1], way[:, 2])
        arm.set_data_3d(pts[:, 0], pts[:, 1], pts[:, 2])
        joints.set_data_3d(pts[:2, 0], pts[:2, 1], pts[:2, 2])
        tip.set_data_3d(pts[-1:, 0], pts[-1:, 1], pts[-1:, 2])
        if bodies is not None and body is not None:
            update_bodies(bodies, body, q[i], int(side[i]), light, around=_AROUND, cap=_CAP)
            bodies.do_3d_projection()  # draw_artist draws the last projection's facets
        kind = traj.kinds[int(segment[i])]
        title.set_text(
            f"t = {t[i] - t[0]:5.1f} s of {duration:.1f} s   ({kind.value}, {speed_note})"
        )
        canvas.restore_region(background)
        for artist in moving:
            ax.draw_artist(artist)
        gif.add_rgba(np.asarray(canvas.buffer_rgba()))
    return gif


def write_animation(
    plan: Plan,
    path: str | os.PathLike[str],
    *,
    fps: float = 15,
    seconds: float = 20,
    dpi: int = 80,
) -> Path:
    """Write an animated GIF of the manipulator following the plan.

    Parameters
    ----------
    plan : Plan
        A computed plan (``manipulator``, ``weld``, ``trajectory``).
    path : path-like
        Output ``.gif`` file; its directory must exist.
    fps : float, optional
        Frames per second, > 0.
    seconds : float, optional
        Longest playing time [s]; a longer plan is played faster (the title says how much).
    dpi : int, optional
        Resolution: the frames are ``8 x 6`` inches, 640 x 480 pixels at the default 80.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    InputError
        If ``fps`` or ``seconds`` is not a finite number > 0, or the directory of ``path``
        does not exist.
    """
    target = Path(path)
    if not target.parent.is_dir():
        raise InputError(f"animation: directory {str(target.parent)!r} does not exist")
    delay_cs, fps = gif_delay(_check_positive("fps", fps))  # the rate the GIF really plays at
    traj = plan.trajectory
    t = np.asarray(traj.t)
    frames = frame_samples(t, fps=fps, seconds=seconds)
    arms = link_points(plan.manipulator.design, np.asarray(traj.q)[frames])[:, 1:, :]
    duration = float(t[-1] - t[0])
    speedup = duration / max((len(frames) - 1) / fps, 1e-12)

    fig = new_figure(figsize=(8, 6), dpi=dpi)
    ax, kept = _still_scene(fig, plan, arms)  # the trail: through ``kept`` up to the sample
    speed_note = "real time" if speedup <= 1.0 + 1e-9 else f"{speedup:.1f}x real time"
    gif = _blit_frames(fig, ax, plan, frames, arms, kept, speed_note)
    gif.write(target, delay_cs)
    return target
