"""Sweep cases on a Dask distributed cluster (the optional ``dask`` extra, imported lazily).

``--dask tcp://HOST:PORT`` uses a running scheduler; ``--dask local:N`` starts a
LocalCluster of N single-threaded worker processes on this machine for the sweep. Each
task is the same function as on the local pool (:func:`validation.sweep_run.run_sweep_case`),
which writes its case folder itself: the workers must see the sweep folder (a shared file
system on a real cluster). The results do not depend on where a case ran.
"""

from __future__ import annotations

import contextlib
import re
from collections.abc import Callable, Iterator, Sequence
from typing import Any

from analytic.errors import InputError

_ADDRESS = re.compile(r"^(local:[1-9][0-9]*|(tcp|tls|ucx|inproc|ws|wss)://\S+|\S+:[0-9]+)$")


def check_address(address: str) -> None:
    """Refuse a malformed ``--dask`` value, and a missing dask install, before running."""
    if not isinstance(address, str) or not _ADDRESS.match(address):
        raise InputError("dask", address, "a scheduler address tcp://HOST:PORT (or "
                         "HOST:PORT), or local:N for a LocalCluster of N workers")
    try:
        import dask.distributed  # noqa: F401
    except ImportError:
        raise InputError("dask", address, "an installed dask (pip install -e \".[dask]\")",
                         "dask.distributed is not importable") from None


@contextlib.contextmanager
def dask_executor(address: str) -> Iterator[Callable[..., Iterator[tuple[int, Any]]]]:
    """Context of one client (and, for ``local:N``, one LocalCluster) for the whole sweep;
    yields ``run(fn, tasks, cost=None)`` -> ``(i, fn(*tasks[i]))`` as each finishes."""
    check_address(address)
    from dask.distributed import Client, LocalCluster, as_completed

    cluster = None
    if address.startswith("local:"):
        cluster = LocalCluster(n_workers=int(address[6:]), threads_per_worker=1,
                               processes=True, dashboard_address=None)
    client = Client(cluster if cluster is not None else address)

    def run(fn: Callable[..., Any], tasks: Sequence[tuple[Any, ...]],
            cost: Sequence[float] | None = None) -> Iterator[tuple[int, Any]]:
        futures: dict[Any, int] = {}
        try:
            order = sorted(range(len(tasks)), key=lambda i: -cost[i]) if cost \
                else range(len(tasks))
            futures = {client.submit(fn, *tasks[i], pure=False, priority=-k): i
                       for k, i in enumerate(order)}
            for fut in as_completed(list(futures)):
                yield futures[fut], fut.result()
        finally:
            for fut in futures:     # stop what is left (an interrupt, an error)
                fut.cancel()

    try:
        yield run
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
