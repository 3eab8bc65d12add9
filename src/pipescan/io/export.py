"""Writers for the files a plan produces. Every file is written atomically.

A file is first written to a temporary file in the same directory and then renamed over the
target, so a reader never sees a half-written file and a failure leaves the old file (or no
file) in place.
"""

from __future__ import annotations

import contextlib
import json
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO, Any

import numpy as np

__all__ = [
    "atomic_writer",
    "atomic_write_text",
    "CSV_COLUMNS",
    "write_trajectory_csv",
    "write_report_json",
]


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def _atomic_temp(target: Path, suffix: str = ".tmp") -> Iterator[tuple[int, str]]:
    """A temporary file beside ``target``: yields its open descriptor and its name.

    On success the file gets the usual mode and is renamed to ``target``; on an exception it
    is removed and ``target`` is untouched. The caller closes the descriptor.
    """
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=suffix, dir=target.parent)
    try:
        yield fd, tmp
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give the usual file mode
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


@contextlib.contextmanager
def atomic_writer(path: str | os.PathLike[str], mode: str = "w") -> Iterator[IO]:
    """Open a temporary file beside ``path``; on success rename it to ``path``.

    Parameters
    ----------
    path : path-like
        The final file name. Its directory must exist.
    mode : {"w", "wb"}
        Text (UTF-8, ``\\n`` newlines) or binary.

    Yields
    ------
    file object
        Write to it; on an exception the temporary file is removed and ``path`` is untouched.
    """
    with _atomic_temp(Path(path)) as (fd, _):
        if "b" in mode:
            fh = os.fdopen(fd, mode)
        else:
            fh = os.fdopen(fd, mode, encoding="utf-8", newline="\n")
        with fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())


def atomic_write_text(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` to ``path`` atomically (UTF-8)."""
    with atomic_writer(path) as fh:
        fh.write(text)


# --------------------------------------------------------------------------------------------
# trajectory CSV and report JSON
# --------------------------------------------------------------------------------------------
#: The columns of ``trajectory.csv``, in order (``DESIGN.md``).
CSV_COLUMNS: tuple[str, ...] = (
    "t", "segment", "kind", "s",
    "x", "y", "z", "phi", "dx", "dy", "dz", "dphi", "ddx", "ddy", "ddz", "ddphi",
    "q1", "q2", "q3", "q4", "dq1", "dq2", "dq3", "dq4", "ddq1", "ddq2", "ddq3", "ddq4",
    "u", "v",
)  # fmt: skip

#: Rows formatted per chunk (bounds the memory of the text held at once).
CSV_CHUNK_ROWS = 4096
_NUMBER = "%.12g"  # 12 significant digits, as DESIGN.md asks


def _csv_rows(trajectory: Any, start: int, stop: int) -> str:
    tr = trajectory
    sl = slice(start, stop)
    block = np.concatenate(
        [tr.t[sl, None], tr.s[sl, None], tr.x[sl], tr.dx[sl], tr.ddx[sl], tr.q[sl], tr.dq[sl],
         tr.ddq[sl], tr.u[sl, None], tr.v[sl, None]],
        axis=1,
    )  # fmt: skip
    rows = block.tolist()
    segs = tr.segment[sl].tolist()
    words = [k.value for k in tr.kinds]
    seg_word = [words[i] for i in segs]
    has_uv = np.isfinite(tr.u[sl]).tolist()
    mid = ",".join([_NUMBER] * 24)
    with_uv = f"{_NUMBER},%d,%s,{_NUMBER},{mid},{_NUMBER},{_NUMBER}\n"
    without_uv = f"{_NUMBER},%d,%s,{_NUMBER},{mid},,\n"
    out = []
    for row, sg, word, uv in zip(rows, segs, seg_word, has_uv, strict=True):
        if uv:
            out.append(with_uv % (row[0], sg, word, *row[1:]))
        else:
            out.append(without_uv % (row[0], sg, word, *row[1:26]))
    return "".join(out)


def write_trajectory_csv(trajectory: Any, path: str | os.PathLike[str]) -> Path:
    """Write a trajectory as ``trajectory.csv`` (the ``DESIGN.md`` columns), atomically.

    Parameters
    ----------
    trajectory : pipescan.planning.trajectory.Trajectory
    path : path-like
        Target file; its directory must exist.

    Returns
    -------
    Path
        The file written.

    Notes
    -----
    Numbers are written with 12 significant digits (``%.12g``); ``kind`` as its word;
    ``u`` and ``v`` are empty on approach and retract rows. Rows are formatted in chunks of
    :data:`CSV_CHUNK_ROWS`, so the text never holds the whole file at once.
    """
    target = Path(path)
    n = len(trajectory.t)
    with atomic_writer(target) as fh:
        fh.write(",".join(CSV_COLUMNS) + "\n")
        for start in range(0, n, CSV_CHUNK_ROWS):
            fh.write(_csv_rows(trajectory, start, min(n, start + CSV_CHUNK_ROWS)))
    return target


def write_report_json(report: Any, path: str | os.PathLike[str]) -> Path:
    """Write a report (anything with ``to_dict()``, or a dict) as indented JSON, atomically.

    Returns
    -------
    Path
        The file written.
    """
    data = report.to_dict() if hasattr(report, "to_dict") else report
    target = Path(path)
    atomic_write_text(target, json.dumps(data, indent=2, allow_nan=False) + "\n")
    return target
