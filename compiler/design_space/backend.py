"""Where the batches of a study run.

- default: in this process, batch after batch (no cluster, no set-up; also what runs when
  dask and distributed are not installed);
- `workers=N`: a `distributed.LocalCluster` of N single-threaded worker processes on the
  loopback interface, started for the study and closed after it;
- `scheduler=ADDRESS` (or the environment's DASK_SCHEDULER_ADDRESS, read by the CLI): an
  existing Dask cluster; its workers need balance-compiler installed (the same version).

Each batch is one task; `on_done` is called in this process as each task finishes, in
completion order (results are written to disk there, so a killed study keeps what is
done). The results of a batch do not depend on where it ran.
"""

from __future__ import annotations

import contextlib
import logging
from collections.abc import Callable, Iterator, Sequence
from typing import Any

from compiler.errors import CompilerError, Diagnostic

Task = tuple[Any, ...]  # the arguments of `fn`


NEEDS_DASK = (
    "--workers/--scheduler need dask and distributed (pip install dask distributed; "
    "`make demo` installs them); without them run without these options"
)


class BackendError(CompilerError):
    def __init__(self, message: str = ""):
        super().__init__([Diagnostic("dask", 0, 0, "", message or NEEDS_DASK)])


def dask_available() -> bool:
    try:
        import dask  # noqa: F401
        import distributed  # noqa: F401
    except ImportError:
        return False
    return True


@contextlib.contextmanager
def _client(workers: int | None, scheduler: str | None) -> Iterator[Any]:
    if not dask_available():
        raise BackendError()
    from distributed import Client, LocalCluster

    if scheduler:
        try:
            client = Client(scheduler, timeout=10)
        except (OSError, TimeoutError) as e:
            raise BackendError(f"cannot reach the Dask scheduler {scheduler}: {e}") from None
        try:
            yield client
        finally:
            client.close()
        return
    cluster = LocalCluster(
        n_workers=workers,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
        silence_logs=logging.ERROR,
    )
    try:
        with Client(cluster) as client:
            yield client
    finally:
        cluster.close()


def run(
    fn: Callable[..., Any],
    tasks: Sequence[Task],
    on_done: Callable[[Any], None],
    workers: int | None = None,
    scheduler: str | None = None,
) -> str:
    """Run `fn(*task)` for every task; returns a description of where it ran."""
    if not tasks:
        return "nothing to run"
    if not workers and not scheduler:
        for t in tasks:
            on_done(fn(*t))
        return "in-process"
    with _client(workers, scheduler) as client:
        from distributed import as_completed

        futures = [client.submit(fn, *t, pure=False) for t in tasks]
        try:
            for fut in as_completed(futures):
                on_done(fut.result())
        finally:
            for f in futures:
                f.cancel()
        n = len(client.scheduler_info().get("workers", {}))
    return f"dask ({n} workers, {'scheduler ' + scheduler if scheduler else 'local cluster'})"
