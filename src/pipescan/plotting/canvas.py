"""Figures on their own Agg canvas, and writing them as PNG files atomically.

matplotlib is imported inside the functions, so importing this module costs nothing. The
caller's backend and pyplot state are left alone (no ``matplotlib.use``, no figure registered
with pyplot), so the pictures can be made from a notebook or a GUI session.
"""

from __future__ import annotations

import gc
import io
import os
import struct
import zlib
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Literal

import numpy as np
from numpy.typing import NDArray

from pipescan.errors import InputError
from pipescan.io.export import atomic_writer

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

__all__ = [
    "DPI",
    "PNG_COMPRESS_LEVEL",
    "axes_columns",
    "encode_png",
    "new_figure",
    "paused_gc",
    "save_figure",
]

#: Resolution of the plan pictures [dots per inch].
DPI = 110
#: zlib level of the PNG files: 1 encodes several times faster than Pillow's default 6, for
#: files about 10 % larger (flat colours and lines compress well at any level).
PNG_COMPRESS_LEVEL = 1


@contextmanager
def paused_gc() -> Iterator[None]:
    """Hold Python's cyclic garbage collector while figures are built and drawn.

    A figure is tens of thousands of small objects in reference cycles (artists, transforms,
    callbacks); made one after another they trigger collections of every generation, and a
    full collection walks every object of the process (about 0.1 s in a plan's process).
    Held, the figures' garbage is collected at the end in one pass over the young objects
    only, which is cheaper. If the collector was already off, it is left off and nothing is
    collected. The collector is process-wide: other threads see it paused meanwhile.
    """
    if not gc.isenabled():
        yield
        return
    gc.disable()
    try:
        yield
    finally:
        gc.enable()
        gc.collect(0)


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
    written by :func:`encode_png` as opaque RGB, with the ``Software`` text matplotlib writes.
    Any other figure (a pyplot one, another resolution) is written by ``savefig`` at zlib
    level :data:`PNG_COMPRESS_LEVEL`.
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

    canvas.draw()
    rgb = np.asarray(canvas.buffer_rgba())[..., :3]
    software = f"Matplotlib version{matplotlib.__version__}, https://matplotlib.org/"
    buf.write(encode_png(rgb, dpi=dpi, text={"Software": software}))


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def encode_png(
    rgb: NDArray[np.uint8], *, dpi: float = DPI, text: Mapping[str, str] | None = None
) -> bytes:
    """An 8-bit RGB PNG file of the pixels ``rgb``, shape (height, width, 3).

    The rows are stored unfiltered and deflated at zlib level :data:`PNG_COMPRESS_LEVEL`:
    for flat-coloured pictures of lines and text that compresses as well as Pillow's
    per-row adaptive filters, at about a third of the time. ``dpi`` is written as the
    physical pixel size (``pHYs``), ``text`` as Latin-1 ``tEXt`` chunks.

    Raises
    ------
    InputError
        If ``rgb`` is not a non-empty ``(height, width, 3)`` array of ``uint8``.
    """
    pixels = np.asarray(rgb)
    if pixels.dtype != np.uint8 or pixels.ndim != 3 or pixels.shape[2] != 3 or 0 in pixels.shape:
        raise InputError(
            f"rgb: expected a non-empty (height, width, 3) array of uint8, got "
            f"{pixels.dtype} of shape {pixels.shape}"
        )
    height, width, _ = pixels.shape
    rows = np.empty((height, 3 * width + 1), dtype=np.uint8)
    rows[:, 0] = 0  # filter byte 0: none
    body = rows[:, 1:].reshape(height, width, 3)  # a view: the pixels are copied once
    if np.shares_memory(body, rows):
        body[...] = pixels
    else:  # pragma: no cover - numpy makes the reshape above a view
        rows[:, 1:] = pixels.reshape(height, -1)
    per_metre = round(dpi / 0.0254)
    parts = [
        b"\x89PNG\r\n\x1a\n",
        _chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)),
        _chunk(b"pHYs", struct.pack(">IIB", per_metre, per_metre, 1)),
    ]
    for key, value in (text or {}).items():
        parts.append(_chunk(b"tEXt", key.encode("latin-1") + b"\0" + value.encode("latin-1")))
    parts.append(_chunk(b"IDAT", zlib.compress(rows.data, PNG_COMPRESS_LEVEL)))
    parts.append(_chunk(b"IEND", b""))
    return b"".join(parts)
