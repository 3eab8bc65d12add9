"""Where a command's independent jobs run: here, a local process pool, or a Dask cluster.

:func:`run_jobs` maps a picklable top-level function over jobs and yields ``(index, result)``
as each finishes, with a progress bar on a terminal. ``workers = 1`` runs them one after the
other in this process; more use a process pool (``spawn``ed workers, which share nothing with
this process's threads); a scheduler address sends them to an existing Dask ``distributed``
cluster (the ``dask`` extra), whose workers must have pipescan installed. The function must
not raise: a job's failure is part of its result, so one bad job never stops the others.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Iterator, Sequence
from typing import TypeVar

__all__ = ["default_workers", "run_jobs"]

J = TypeVar("J")
R = TypeVar("R")


def default_workers() -> int:
    """The cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def _bar(total: int, desc: str) -> object:
    from tqdm import tqdm

    return tqdm(total=total, desc=desc, unit="weld", file=sys.stderr, leave=False,
                disable=None, delay=0.5)  # fmt: skip


def run_jobs(
    func: Callable[[J], R],
    jobs: Sequence[J],
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    desc: str = "planning",
) -> Iterator[tuple[int, R]]:
    """Run ``func`` on each job; yield ``(index in jobs, result)`` in the order they finish.

    Parameters
    ----------
    func : callable
        A module-level function (it is pickled to the workers).
    jobs : sequence
        Picklable arguments, one call each.
    workers : int, optional
        Local worker processes (default: :func:`default_workers`); 1 runs here.
    scheduler : str, optional
        A Dask scheduler's address (``tcp://host:8786``): the jobs run on that cluster and
        ``workers`` is ignored.

    Raises
    ------
    InputError
        If ``scheduler`` is given and the ``distributed`` package is missing, or the
        scheduler cannot be reached.
    """
    if not jobs:
        return
    bar = _bar(len(jobs), desc)
    try:
        if scheduler is not None:
            yield from _on_cluster(func, jobs, scheduler, bar)
        elif (workers or default_workers()) <= 1 or len(jobs) == 1:
            for i, job in enumerate(jobs):
                yield i, func(job)
                bar.update(1)  # type: ignore[attr-defined]
        else:
            yield from _on_pool(func, jobs, workers or default_workers(), bar)
    finally:
        bar.close()  # type: ignore[attr-defined]


def _on_pool(func: Callable[[J], R], jobs: Sequence[J], workers: int, bar: object
             ) -> Iterator[tuple[int, R]]:  # fmt: skip
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=min(workers, len(jobs)), mp_context=context) as pool:
        futures = {pool.submit(func, job): i for i, job in enumerate(jobs)}
        for future in as_completed(futures):
            yield futures[future], future.result()
            bar.update(1)  # type: ignore[attr-defined]


def _on_cluster(func: Callable[[J], R], jobs: Sequence[J], address: str, bar: object
                ) -> Iterator[tuple[int, R]]:  # fmt: skip
    from pipescan.errors import InputError

    try:
        from distributed import Client, as_completed
    except ImportError:
        raise InputError(
            "--scheduler needs Dask distributed: pip install 'pipescan[dask]'"
        ) from None
    try:
        client = Client(address, timeout="10s", set_as_default=False)
    except (OSError, TimeoutError) as exc:
        raise InputError(f"--scheduler {address}: cannot reach the scheduler: {exc}") from None
    with client:
        futures = client.map(func, list(jobs), pure=False)
        index = {f.key: i for i, f in enumerate(futures)}
        for future in as_completed(futures, loop=client.loop):
            yield index[future.key], future.result()
            bar.update(1)  # type: ignore[attr-defined]
