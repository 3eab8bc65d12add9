"""One writer per output directory, leftovers of killed runs, and signals held off briefly.

* :func:`directory_lock`: an advisory lock (``flock``) on a file ``.<name>.lock`` beside a
  directory, so two runs never write the same directory at once; the second is refused with
  :class:`DirectoryBusyError` naming the process that holds it. The lock is released by the
  system when its process dies, even by ``SIGKILL``; the lock file is removed on release.
* :func:`owner_gone` and :func:`remove_stale`: the tool's own temporary names carry the id of
  the process that made them (``.<name>.staging-<pid>-XXXX``); one whose process is gone is a
  leftover of a killed run and may be removed.
* :func:`signals_held`: ``SIGINT`` and ``SIGTERM`` are held off for a few system calls that
  must happen together (make a temporary name and remember it; swap two directories), then
  delivered.
"""

from __future__ import annotations

import contextlib
import os
import re
import shutil
import signal
import threading
from collections.abc import Iterator
from pathlib import Path
from types import FrameType

from pipescan.errors import InputError

try:
    import fcntl
except ImportError:  # pragma: no cover - not a POSIX system: the lock file alone
    fcntl = None  # type: ignore[assignment]

__all__ = [
    "DirectoryBusyError",
    "directory_lock",
    "owner_gone",
    "remove_stale",
    "signals_held",
    "temp_name_pattern",
]

_HELD = (signal.SIGINT, signal.SIGTERM)


@contextlib.contextmanager
def signals_held() -> Iterator[None]:
    """Hold ``SIGINT`` and ``SIGTERM`` off while the block runs; deliver them after it.

    Only the main thread can own signal handlers; elsewhere the block runs unprotected.
    Keep the block to a few system calls: the signals wait for it.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught: list[int] = []

    def hold(signum: int, frame: FrameType | None) -> None:
        caught.append(signum)

    previous = {s: signal.signal(s, hold) for s in _HELD}
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
        for signum in dict.fromkeys(caught):  # each once, in the order they came
            signal.raise_signal(signum)


class DirectoryBusyError(InputError):
    """Another run holds the lock of an output directory.

    Parameters
    ----------
    path : Path
        The directory.
    pid : int or None
        The process holding the lock, when known.
    """

    def __init__(self, path: Path, pid: int | None) -> None:
        self.path, self.pid = path, pid
        who = "another pipescan run" if pid is None else f"another pipescan run (process {pid})"
        super().__init__(f"{who} is writing this directory; wait for it or choose another")


def _lock_path(target: Path) -> Path:
    return target.parent / f".{target.name}.lock"


def _read_pid(fd: int) -> int | None:
    try:
        text = os.pread(fd, 32, 0).decode("ascii", "replace").strip()
    except OSError:
        return None
    return int(text) if text.isdigit() else None


@contextlib.contextmanager
def directory_lock(target: Path) -> Iterator[Path]:
    """Hold the advisory lock of the directory ``target`` (its parent must exist).

    Yields the lock file's path (``.<name>.lock`` beside ``target``). Raises
    :class:`DirectoryBusyError` at once if another process holds it.
    """
    path = _lock_path(target)
    while True:
        fd = os.open(path, os.O_RDWR | os.O_CREAT | getattr(os, "O_CLOEXEC", 0), 0o644)
        try:
            if fcntl is not None:
                try:
                    fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                except BlockingIOError:
                    raise DirectoryBusyError(target, _read_pid(fd)) from None
            # the holder before us may have removed the file after we opened it: then our lock
            # is on a file nobody else sees; take the lock again on the file that is there
            try:
                same = os.path.samestat(os.fstat(fd), os.stat(path))
            except FileNotFoundError:
                same = False
        except BaseException:
            os.close(fd)
            raise
        if same:
            break
        os.close(fd)
    try:
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode("ascii"), 0)
        yield path
    finally:
        with contextlib.suppress(OSError):
            os.unlink(path)  # still holding the lock: no one else has it open and locked
        os.close(fd)


def temp_name_pattern(name: str, kinds: str) -> re.Pattern[str]:
    """The names of the tool's temporary entries beside ``name``: ``.<name>.<kind>-<pid>-X``.

    ``kinds`` is a regular-expression alternative of the kinds, such as ``"staging|old"``.
    """
    return re.compile(rf"\.{re.escape(name)}\.(?:{kinds})-(\d+)-[A-Za-z0-9_]+(?:\.tmp)?")


def owner_gone(pid: int) -> bool:
    """Whether no process ``pid`` exists (our own process is never gone)."""
    if pid <= 0:  # no process's id (and 0 would name our process group)
        return True
    if pid == os.getpid():
        return False
    try:
        os.kill(pid, 0)
    except (ProcessLookupError, OverflowError):
        return True
    except PermissionError:  # another user's process
        return False
    return False


def remove_stale(directory: Path, pattern: re.Pattern[str]) -> list[Path]:
    """Remove the entries of ``directory`` named by ``pattern`` whose owner process is gone.

    ``pattern``'s first group is the owner's process id. Returns the entries removed; an
    entry that cannot be removed is left (and tried again by the next run).
    """
    removed: list[Path] = []
    try:
        names = os.listdir(directory)
    except OSError:
        return removed
    for name in names:
        m = pattern.fullmatch(name)
        if m is None or not owner_gone(int(m.group(1))):
            continue
        entry = directory / name
        try:
            if entry.is_dir() and not entry.is_symlink():
                shutil.rmtree(entry)
            else:
                entry.unlink()
        except OSError:
            continue
        removed.append(entry)
    return removed
