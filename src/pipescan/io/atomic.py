"""Atomic writing: a file (or a whole directory) appears complete or not at all.

A file is first written to a temporary file in the same directory and then renamed over the
target, so a reader never sees a half-written file and a failure leaves the old file (or no
file) in place. A directory of files (a plan) is written into a staging directory beside its
target and swapped in whole by :func:`staged_directory`.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO

__all__ = ["atomic_temp", "atomic_writer", "atomic_write_text", "staged_directory"]


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_temp(target: Path, suffix: str = ".tmp") -> Iterator[tuple[int, str]]:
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
    with atomic_temp(Path(path)) as (fd, _):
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


def _swap_in(stage: Path, target: Path) -> None:
    """Put the directory ``stage`` at ``target``; an old ``target`` goes, whole."""
    if not target.exists():
        os.rename(stage, target)
        return
    old = Path(tempfile.mkdtemp(prefix=f".{target.name}.old-", dir=target.parent))
    old.rmdir()  # a free name beside the target
    os.rename(target, old)
    try:
        os.rename(stage, target)
    except BaseException:
        os.rename(old, target)  # the old plan back in place
        raise
    shutil.rmtree(old, ignore_errors=True)


@contextlib.contextmanager
def staged_directory(target: str | os.PathLike[str]) -> Iterator[Path]:
    """A staging directory beside ``target``, swapped in for it whole on success.

    Write every file of the set into the yielded directory. On success the old ``target``
    (if any) is replaced by it as a whole, never mixed with it; on an exception the staging
    directory is removed, ``target`` is untouched, and parent directories this call created
    are removed again.

    Parameters
    ----------
    target : path-like
        The directory to replace; its parents are created if missing.

    Yields
    ------
    Path
        The staging directory (``.<name>.staging-XXXX`` beside ``target``).
    """
    out = Path(target)
    created = [d for d in out.parents if not d.exists()]  # deepest first
    out.parent.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(prefix=f".{out.name}.staging-", dir=out.parent))
    try:
        os.chmod(stage, 0o777 & ~_umask())  # mkdtemp makes 0700; give the usual mode
        yield stage
        _swap_in(stage, out)
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        for d in created:
            with contextlib.suppress(OSError):
                d.rmdir()  # only if empty: never anything this call did not make
        raise
