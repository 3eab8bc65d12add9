"""An animated GIF of the manipulator following a plan's trajectory over the pipes.

The trajectory is subsampled to a length and frame rate a person watches (by default 20 s at
15 frames per second, or the plan's real duration when it is shorter); the title shows the
elapsed plan time. The arm is drawn from :func:`pipescan.io.urdf.link_points`, the same chain as
the URDF and the 3D scene. matplotlib (an Agg canvas, outside pyplot) and its Pillow writer
are imported only here, inside the function; the GIF is written to a temporary file and
renamed into place.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import TYPE_CHECKING, cast

import numpy as np
from numpy.typing import NDArray

from pipescan.errors import InputError
from pipescan.io.export import _atomic_temp
from pipescan.io.urdf import link_points
from pipescan.plotting.plan import (
    KIND_COLOURS,
    _set_equal_3d,
    clamp_ring,
    draw_centreline,
    draw_path,
    draw_pipes,
    new_figure,
    sample_kinds,
    scan_region,
    view_azimuth,
)

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    from pipescan.planning.planner import Plan

__all__ = ["frame_samples", "write_animation"]

_MAX_FRAMES = 1200


def _check_positive(name: str, value: float) -> float:
    v = float(value)
    if not (math.isfinite(v) and v > 0):
        raise InputError(f"{name}: {value!r} must be a finite number > 0")
    return v


def _palette_writer() -> type:
    """matplotlib's PillowWriter, with every frame mapped onto the first frame's palette.

    Without dithering and with one palette, consecutive frames differ only where the arm
    moves, so Pillow stores small changed regions and the GIF stays small. ``add_rgba`` takes
    a frame rendered by the caller (here: blitted), ``grab_frame`` renders the figure as usual.
    """
    from matplotlib.animation import PillowWriter
    from PIL import Image

    swatches = [*KIND_COLOURS.values(), "#303030", "#ff9f1c", "#e41a1c", "#d62728", "#000000"]

    class PaletteWriter(PillowWriter):
        _palette: Image.Image | None = None
        _frames: list[Image.Image]  # PillowWriter's frame list, filled between setup and finish

        def _quantize(self, frame: Image.Image) -> Image.Image:
            if self._palette is None:
                # the first frame, plus swatches of the colours that must stay exact
                size = 24
                height = max(frame.height, size * len(swatches))
                src = Image.new("RGB", (frame.width + size, height), "white")
                src.paste(frame, (0, 0))
                for k, colour in enumerate(swatches):
                    src.paste(colour, (frame.width, k * size, frame.width + size, (k + 1) * size))
                self._palette = src.quantize(colors=256, method=Image.Quantize.MEDIANCUT)
            return frame.quantize(palette=self._palette, dither=Image.Dither.NONE)

        def add_rgba(self, rgba: NDArray[np.uint8]) -> None:
            self._frames.append(self._quantize(Image.fromarray(rgba[..., :3].copy(), "RGB")))

        def grab_frame(self, **savefig_kwargs: object) -> None:
            super().grab_frame(**savefig_kwargs)
            self._frames[-1] = self._quantize(self._frames[-1].convert("RGB"))

    return PaletteWriter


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
    from matplotlib.ticker import MaxNLocator

    writer = _palette_writer()(fps=fps)

    traj = plan.trajectory
    design = plan.manipulator.design
    t = np.asarray(traj.t)
    x = np.asarray(traj.x)
    frames = frame_samples(t, fps=fps, seconds=seconds)
    arms = link_points(design, np.asarray(traj.q)[frames])[:, 1:, :]  # from joint 2 on
    kinds = sample_kinds(traj)
    duration = float(t[-1] - t[0])
    speedup = duration / max((len(frames) - 1) / float(fps), 1e-12)

    fig = new_figure(figsize=(8, 6), dpi=dpi)
    ax = fig.add_subplot(1, 1, 1, projection="3d", computed_zorder=False)
    fig.subplots_adjust(left=0.0, right=1.0, bottom=0.0, top=0.93)
    draw_pipes(ax, plan.weld, alpha=0.14, counts=(72, 16), clip=True)
    draw_centreline(ax, plan.weld, clip=True)
    draw_path(ax, traj, lw=0.8, alpha=0.4, clip=True)
    ax.plot(*clamp_ring(design).T, color="#303030", lw=0.8, ls="--", axlim_clip=True)
    # the box the arm and the path sweep out, widened to a watchable shape; pipes clipped to it
    box = np.concatenate([arms.reshape(-1, 3), x[:, :3]])
    lo, hi = box.min(axis=0), box.max(axis=0)
    half = np.maximum(0.5 * (hi - lo), 0.42 * float(np.max(hi - lo)))
    mid = 0.5 * (lo + hi)
    _set_equal_3d(ax, np.stack([mid - half, mid + half]), pad=0.05, zoom=0.88)
    ax.view_init(elev=18, azim=view_azimuth(*scan_region(traj)))
    ax.set_xlabel("X [m]")
    ax.set_ylabel("Y [m]")
    ax.set_zlabel("Z [m]")
    ax.tick_params(labelsize=7, pad=3)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(4))
    (trail,) = ax.plot([], [], [], color="k", lw=1.2)
    (arm,) = ax.plot([], [], [], color="#303030", lw=4.0, solid_capstyle="round")
    (joints,) = ax.plot([], [], [], "o", color="#ff9f1c", mec="k", mew=0.6, ms=6)
    (tip,) = ax.plot([], [], [], "v", color="#e41a1c", mec="k", mew=0.6, ms=7)
    title = ax.set_title("", fontsize=11)
    speed_note = "real time" if speedup <= 1.0 + 1e-9 else f"{speedup:.1f}x real time"

    def update(k: int) -> None:
        i = int(frames[k])
        pts = arms[k]
        trail.set_data_3d(x[: i + 1, 0], x[: i + 1, 1], x[: i + 1, 2])
        arm.set_data_3d(pts[:, 0], pts[:, 1], pts[:, 2])
        joints.set_data_3d(pts[:2, 0], pts[:2, 1], pts[:2, 2])
        tip.set_data_3d(pts[-1:, 0], pts[-1:, 1], pts[-1:, 2])
        kind = kinds[i]
        title.set_text(
            f"t = {t[i] - t[0]:5.1f} s of {duration:.1f} s   ({kind.value}, {speed_note})"
        )

    moving = (trail, arm, joints, tip, title)
    with _atomic_temp(target, suffix=".tmp.gif") as (fd, tmp):
        os.close(fd)
        # The camera does not move: draw the still scene once, then per frame restore it and
        # draw only the moving artists on top (blitting).
        for artist in moving:
            artist.set_animated(True)
        canvas = cast("FigureCanvasAgg", fig.canvas)  # new_figure attaches an Agg canvas
        canvas.draw()
        background = canvas.copy_from_bbox(fig.bbox)
        with writer.saving(fig, tmp, dpi):
            for k in range(len(frames)):
                update(k)
                canvas.restore_region(background)
                for artist in moving:
                    ax.draw_artist(artist)
                writer.add_rgba(np.asarray(canvas.buffer_rgba()))
    return target
