"""Atomic writing: a file (or a whole directory) appears complete or not at all.

A file is first written to a temporary file in the same directory and then renamed over the
target, so a reader never sees a half-written file and a failure leaves the old file (or no
file) in place. A directory of files (a plan) is written into a staging directory beside its
target and swapped in whole by :func:`staged_directory`, under the directory's lock.

Every temporary name carries the id of the process that made it: ``.<name>.tmp-<pid>-XXXX.tmp``
for a file, ``.<name>.staging-<pid>-XXXX`` for a staging directory (``.<name>.old-<pid>-XXXX``
for an old directory on its way out where the system cannot exchange two directories). A
later write of the same target removes those whose process is gone: the leftovers of a run
killed with ``SIGKILL`` or by a power cut.
"""

from __future__ import annotations

import contextlib
import ctypes
import errno
import os
import shutil
import stat
import sys
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO

from pipescan.errors import InputError
from pipescan.io.dirlock import (
    directory_lock,
    owner_gone,
    remove_stale,
    signals_held,
    temp_name_pattern,
)

__all__ = [
    "atomic_temp",
    "atomic_writer",
    "atomic_write_text",
    "check_replaceable_file",
    "PendingFile",
    "staged_directory",
]


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def check_replaceable_file(target: Path) -> None:
    """Refuse a ``target`` that exists and is not a regular file (a directory, a device).

    Raises
    ------
    InputError
        Naming the target; a rename would otherwise replace a directory or a device node.
    """
    try:
        mode = os.stat(target).st_mode
    except FileNotFoundError:
        return
    except OSError as exc:
        raise InputError(f"{str(target)[:80]!r}: {exc.strerror or exc}") from None
    if stat.S_ISDIR(mode):
        raise InputError(f"{str(target)[:80]!r} is a directory, not a file")
    if not stat.S_ISREG(mode):
        raise InputError(f"{str(target)[:80]!r} exists and is not a regular file")


def _temp_file(target: Path) -> tuple[int, str]:
    """Make ``.<name>.tmp-<pid>-XXXX.tmp`` beside ``target`` (signals held by the caller)."""
    remove_stale(target.parent, temp_name_pattern(target.name, "tmp"))
    prefix = f".{target.name}.tmp-{os.getpid()}-"
    return tempfile.mkstemp(prefix=prefix, suffix=".tmp", dir=target.parent)


def _unlink_quietly(path: str | Path) -> None:
    with contextlib.suppress(FileNotFoundError):
        os.unlink(path)


@contextlib.contextmanager
def atomic_temp(target: Path, suffix: str = ".tmp") -> Iterator[tuple[int, str]]:
    """A temporary file beside ``target``: yields its open descriptor and its name.

    On success the file gets the usual mode and is renamed to ``target``; on an exception it
    is removed and ``target`` is untouched. The caller closes the descriptor. A ``target``
    that is a directory or not a regular file is refused (:class:`InputError`).
    ``suffix`` is kept for callers of earlier versions; the name always ends in ``.tmp``.
    """
    check_replaceable_file(target)
    with signals_held():  # the name is made and the clean-up armed as one step
        fd, tmp = _temp_file(target)
        stack = contextlib.ExitStack()
        stack.callback(_unlink_quietly, tmp)
    with stack:
        yield fd, tmp
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give the usual file mode
        with signals_held():
            os.replace(tmp, target)
            stack.pop_all()


class PendingFile:
    """A file written now and put in place later, with :meth:`commit` (a context manager).

    Write to :attr:`path`, a temporary name beside ``target``; :meth:`commit` renames it to
    ``target``. Leaving the ``with`` block without a commit removes it, ``target`` untouched.
    Used for a file outside a staged directory that belongs to it: committed right after the
    directory is swapped in.
    """

    def __init__(self, target: str | os.PathLike[str]) -> None:
        self.target = Path(target)
        check_replaceable_file(self.target)
        with signals_held():
            fd, name = _temp_file(self.target)
            os.close(fd)
            self.path = Path(name)
            self._done = False

    def commit(self) -> None:
        """Put the file in place (the usual file mode, renamed over ``target``)."""
        os.chmod(self.path, 0o666 & ~_umask())
        with signals_held():
            os.replace(self.path, self.target)
            self._done = True

    def __enter__(self) -> PendingFile:
        return self

    def __exit__(self, *exc: object) -> None:
        if not self._done:
            _unlink_quietly(self.path)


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


#: Linux's ``renameat2`` flag that swaps two names in one step.
_RENAME_EXCHANGE = 2
_AT_FDCWD = -100


def _exchange(a: Path, b: Path) -> bool:
    """Swap the directories ``a`` and ``b`` in one step; False where the system cannot."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        renameat2 = ctypes.CDLL(None, use_errno=True).renameat2
    except (AttributeError, OSError):  # a C library without it
        return False
    result = renameat2(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE)
    if result == 0:
        return True
    code = ctypes.get_errno()
    if code in (errno.ENOSYS, errno.EINVAL, errno.ENOTSUP, errno.EOPNOTSUPP):
        return False  # this file system cannot exchange: fall back to two renames
    raise OSError(code, os.strerror(code), str(b))


def _swap_in(stage: Path, target: Path) -> Path | None:
    """Put the directory ``stage`` at ``target`` (signals held by the caller).

    Returns the old ``target``'s new name, to be removed, or None. Where the system can
    exchange two directories, ``target`` names the old plan until the exchange and the new
    one from then on; elsewhere the old one is first renamed aside, so for the moment between
    the two renames ``target`` is missing (a run killed there is undone by the next one).
    """
    if not target.exists():
        os.rename(stage, target)
        return None
    if _exchange(stage, target):
        return stage  # now holds the old plan, under the staging name
    old = Path(tempfile.mkdtemp(prefix=f".{target.name}.old-{os.getpid()}-", dir=target.parent))
    old.rmdir()  # a free name beside the target
    os.rename(target, old)
    try:
        os.rename(stage, target)
    except BaseException:
        os.rename(old, target)  # the old plan back in place
        raise
    return old


def _recover(target: Path) -> None:
    """Undo what killed runs left beside ``target`` (called under its lock).

    An old plan renamed aside by a run killed before its new plan was in place goes back;
    every other staging or old directory of a finished process is removed.
    """
    parent = target.parent
    if not target.exists():
        olds = sorted(
            (p for p in parent.glob(f".{target.name}.old-*") if p.is_dir()),
            key=lambda p: p.stat().st_mtime,
        )
        pattern = temp_name_pattern(target.name, "old")
        for old in reversed(olds):
            m = pattern.fullmatch(old.name)
            if m is not None and owner_gone(int(m.group(1))):
                os.rename(old, target)
                break
    remove_stale(parent, temp_name_pattern(target.name, "staging|old"))


def _remove_tree(path: Path) -> None:
    shutil.rmtree(path, ignore_errors=True)


@contextlib.contextmanager
def staged_directory(target: str | os.PathLike[str]) -> Iterator[Path]:
    """A staging directory beside ``target``, swapped in for it whole on success.

    Write every file of the set into the yielded directory. On success the old ``target``
    (if any) is replaced by it as a whole, never mixed with it; on an exception (also
    ``KeyboardInterrupt``) the staging directory is removed, ``target`` is untouched, and
    parent directories this call created are removed again. While the block runs the
    directory's lock is held (:func:`pipescan.io.dirlock.directory_lock`): a second
    concurrent call for the same ``target`` raises
    :class:`~pipescan.io.dirlock.DirectoryBusyError` before making anything. Leftovers of
    killed runs for the same ``target`` are removed first.

    Parameters
    ----------
    target : path-like
        The directory to replace; its parents are created if missing. A symbolic link is
        followed: the directory it points to is replaced.

    Yields
    ------
    Path
        The staging directory (``.<name>.staging-<pid>-XXXX`` beside ``target``).
    """
    out = Path(target)
    if out.is_symlink():
        out = Path(os.path.realpath(out))
    created = [d for d in out.parents if not d.exists()]  # deepest first
    try:
        with signals_held():
            out.parent.mkdir(parents=True, exist_ok=True)
        with directory_lock(out):
            _recover(out)
            with signals_held():  # the staging directory is made and its removal armed at once
                stage = Path(tempfile.mkdtemp(prefix=f".{out.name}.staging-{os.getpid()}-",
                                              dir=out.parent))  # fmt: skip
                stack = contextlib.ExitStack()
                stack.callback(_remove_tree, stage)
            with stack:
                os.chmod(stage, 0o777 & ~_umask())  # mkdtemp makes 0700; give the usual mode
                yield stage
                with signals_held():
                    old = _swap_in(stage, out)
                    stack.pop_all()
                    if old is not None:
                        stack.callback(_remove_tree, old)
    except BaseException:
        with signals_held():
            for d in created:
                with contextlib.suppress(OSError):
                    d.rmdir()  # only if empty: never anything this call did not make
        raise
