"""Independent tasks side by side in worker processes, interruptible.

Used where a driver has a handful of independent, seconds-long solves (the meshes of a
convergence study, the operating points of a report). Each task runs exactly as it would
alone, so results do not depend on the number of workers. Workers ignore SIGINT: a Ctrl-C
reaches the parent only, which stops the workers at once and re-raises, so the caller's
cleanup (staged files, swapped folders) runs as for a serial run.
"""

from __future__ import annotations

import os
import signal
from collections.abc import Callable, Iterator, Sequence
from typing import Any


def default_workers(cap: int = 4) -> int:
    """The machine's cores, at most ``cap``."""
    return max(1, min(cap, os.cpu_count() or 1))


def _ignore_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def run_tasks(fn: Callable[..., Any], tasks: Sequence[tuple[Any, ...]], *,
              workers: int | None = None,
              cost: Sequence[float] | None = None) -> list[Any]:
    """``[fn(*t) for t in tasks]``, in order, on ``workers`` processes (1: in this one).

    ``cost`` (one number per task) submits the most expensive first, so the cheap ones fill
    in beside it. ``fn`` must be a module-level function; its arguments and result are
    pickled.
    """
    out: list[Any] = [None] * len(tasks)
    for i, result in iter_tasks(fn, tasks, workers=workers, cost=cost):
        out[i] = result
    return out


def iter_tasks(fn: Callable[..., Any], tasks: Sequence[tuple[Any, ...]], *,
               workers: int | None = None,
               cost: Sequence[float] | None = None) -> Iterator[tuple[int, Any]]:
    """``(i, fn(*tasks[i]))`` for every task, as each finishes (1 worker: in order, here).

    The same pool as :func:`run_tasks` (fork, workers ignore SIGINT), for a driver that
    keeps each result as it comes (a sweep): when the consumer stops early (Ctrl-C, an
    error, ``close()``), the running workers are stopped at once and the rest cancelled.
    """
    n = default_workers() if workers is None else int(workers)
    n = min(n, len(tasks))
    if n <= 1:
        for i, t in enumerate(tasks):
            yield i, fn(*t)
        return
    import concurrent.futures
    import multiprocessing

    ctx = multiprocessing.get_context("fork" if os.name == "posix" else "spawn")
    order = sorted(range(len(tasks)), key=lambda i: -cost[i]) if cost else range(len(tasks))
    pool = concurrent.futures.ProcessPoolExecutor(max_workers=n, mp_context=ctx,
                                                  initializer=_ignore_sigint)
    try:
        futures = {pool.submit(fn, *tasks[i]): i for i in order}
        for fut in concurrent.futures.as_completed(futures):
            yield futures[fut], fut.result()
    except BaseException:
        for proc in list(getattr(pool, "_processes", {}).values()):
            proc.terminate()     # do not wait for the running solves
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown()
