"""Figures on their own Agg canvas, and writing them as PNG files atomically.

matplotlib is imported inside the functions, so importing this module costs nothing. The
caller's backend and pyplot state are left alone (no ``matplotlib.use``, no figure registered
with pyplot), so the pictures can be made from a notebook or a GUI session.
"""

from __future__ import annotations

import io
import os
from pathlib import Path
from typing import TYPE_CHECKING, Literal

import numpy as np

from pipescan.errors import InputError
from pipescan.io.export import atomic_writer

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

__all__ = ["DPI", "PNG_COMPRESS_LEVEL", "axes_columns", "new_figure", "save_figure"]

#: Resolution of the plan pictures [dots per inch].
DPI = 110
#: zlib level of the PNG files: 1 encodes about twice as fast as Pillow's default 6, for files
#: about 10 % larger (the pictures are flat colours and lines, which compress well at any level).
PNG_COMPRESS_LEVEL = 1


def new_figure(
    *,
    figsize: tuple[float, float],
    dpi: float = DPI,
    layout: Literal["constrained", "compressed", "tight"] | None = None,
) -> Figure:
    """A matplotlib figure of ``figsize`` inches on its own Agg canvas, outside pyplot.

    ``layout`` is matplotlib's layout engine (``"constrained"``, ...); the plan pictures use
    none, but fixed margins.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, dpi=dpi, layout=layout)
    FigureCanvasAgg(fig)
    return fig


def axes_columns(ax: Axes) -> int:
    """Width of ``ax`` in pixel columns at the figure's resolution (at least 1)."""
    fig = ax.get_figure(root=True)
    if fig is None:
        raise InputError("axes_columns: the axes are not in a figure")
    width_in = ax.get_position().width * fig.get_figwidth()
    return max(int(np.ceil(width_in * fig.dpi)), 1)


def save_figure(fig: Figure, path: str | os.PathLike[str], *, dpi: float = DPI) -> Path:
    """Save ``fig`` as a PNG file to ``path`` atomically; returns the path.

    A figure of :func:`new_figure` (an Agg canvas at ``dpi``) is drawn once and its pixels are
    encoded by Pillow as opaque RGB at zlib level :data:`PNG_COMPRESS_LEVEL`, with the
    ``Software`` text matplotlib writes. Any other figure (a pyplot one, another resolution) is
    written by ``savefig`` at the same level.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    buf = io.BytesIO()
    canvas = fig.canvas
    if isinstance(canvas, FigureCanvasAgg) and fig.dpi == dpi:
        _encode_png(canvas, buf, dpi)
    else:
        fig.savefig(buf, format="png", dpi=dpi, pil_kwargs={"compress_level": PNG_COMPRESS_LEVEL})
    target = Path(path)
    with atomic_writer(target, "wb") as fh:
        fh.write(buf.getvalue())
    return target


def _encode_png(canvas: FigureCanvasAgg, buf: io.BytesIO, dpi: float) -> None:
    import matplotlib
    from PIL import Image, PngImagePlugin

    canvas.draw()
    image = Image.fromarray(np.asarray(canvas.buffer_rgba())[..., :3])
    info = PngImagePlugin.PngInfo()
    info.add_text("Software", f"Matplotlib version{matplotlib.__version__}, https://matplotlib.org/")
    image.save(buf, format="png", compress_level=PNG_COMPRESS_LEVEL, pnginfo=info, dpi=(dpi, dpi))
