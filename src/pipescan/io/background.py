"""A block sink that hands its blocks to another sink on a background thread.

Formatting and writing a block (polars, h5py) mostly runs outside the GIL, so the next block
is computed meanwhile. The queue holds at most ``depth`` blocks, so memory stays bounded; an
error of the writer is raised again in the caller, at the next block or at :meth:`close`.
"""

from __future__ import annotations

import queue
import threading
from types import TracebackType

from pipescan.planning.samples import BlockSink, SampleBlock

__all__ = ["BackgroundSink"]

_STOP = None


class BackgroundSink:
    """Write blocks to ``sink`` on a background thread (a context manager).

    Parameters
    ----------
    sink : BlockSink
        The writer; it is called from the background thread only, in block order.
    depth : int
        Most blocks waiting.
    """

    def __init__(self, sink: BlockSink, depth: int = 2) -> None:
        self.sink = sink
        self._queue: queue.Queue[SampleBlock | None] = queue.Queue(maxsize=max(1, depth))
        self._error: BaseException | None = None
        self._failed = False  # once set, nothing more is written
        self._thread = threading.Thread(target=self._run, name="pipescan-writer", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while True:
            block = self._queue.get()
            if block is _STOP:
                return
            if not self._failed:
                try:
                    self.sink.write(block)
                except BaseException as exc:  # noqa: BLE001 - handed to the caller
                    self._error, self._failed = exc, True

    def _raise(self) -> None:
        if self._error is not None:
            error, self._error = self._error, None
            raise error

    def write(self, block: SampleBlock) -> None:
        self._raise()
        self._queue.put(block)

    def close(self) -> None:
        """Wait for every block to be written; raise the writer's error, if any."""
        self._stop()
        self._raise()

    def _stop(self) -> None:
        if self._thread.is_alive():
            self._queue.put(_STOP)
            self._thread.join()

    def __enter__(self) -> BackgroundSink:
        return self

    def __exit__(
        self, kind: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        if kind is None:
            self.close()
        else:  # the caller failed: stop the writer, keep the caller's error
            self._failed = True
            self._stop()
