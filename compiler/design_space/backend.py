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


# schemes a study's scheduler address may take: distributed's network transports (inproc
# is in-process only, ucx needs a library the install does not carry)
SCHEMES = ("tcp", "tls", "ws", "wss")
# how long a study waits for a worker when its scheduler has none (s); env BALANCE_DASK_WAIT
NO_WORKER_WAIT = 60.0
POLL = 2.0  # s between checks of the scheduler while no batch finishes
RERUN = "rerun the same command to resume (the finished batches are kept)"


def check_address(address: str) -> str:
    """A Dask scheduler address `[tcp|tls|ws|wss]://HOST:PORT` (BackendError, naming it,
    for anything else: `garbage`, `http://...`, `ucx://...`, `inproc://x`)."""
    import re

    m = re.fullmatch(r"(?:([a-z]+)://)?(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9_.-]+):([0-9]{1,5})", address)
    scheme = (m.group(1) or "tcp") if m else ""
    if m is None or scheme not in SCHEMES or not 0 < int(m.group(3)) < 65536:
        raise BackendError(
            f"--scheduler {address!r}: not a Dask scheduler address (expected "
            f"tcp://HOST:PORT; schemes: {', '.join(SCHEMES)})"
        )
    return address


@contextlib.contextmanager
def _connected(client_type: Any, scheduler: str) -> Iterator[Any]:
    try:
        client = client_type(scheduler, timeout=10)
    except (OSError, TimeoutError, ValueError, TypeError) as e:
        raise BackendError(f"cannot reach the Dask scheduler {scheduler}: {e}") from None
    try:
        yield client
    finally:
        with contextlib.suppress(Exception):  # a scheduler that died: nothing to close
            client.close(timeout=5)


@contextlib.contextmanager
def _client(workers: int | None, scheduler: str | None) -> Iterator[Any]:
    if not dask_available():
        raise BackendError()
    from distributed import Client, LocalCluster

    if scheduler:
        check_address(scheduler)
        # distributed logs a lost scheduler as tracebacks on stderr: the study says it once
        names = ["distributed"] + [
            n for n in logging.root.manager.loggerDict if n.startswith("distributed.")
        ]
        levels = {n: logging.getLogger(n).level for n in names}
        for n in names:
            logging.getLogger(n).setLevel(logging.CRITICAL + 1)
        try:
            with _connected(Client, scheduler) as client:
                yield client
        finally:
            for n, level in levels.items():
                logging.getLogger(n).setLevel(level)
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


def _wait_limit() -> float:
    import os

    try:
        return max(0.0, float(os.environ.get("BALANCE_DASK_WAIT", NO_WORKER_WAIT)))
    except ValueError:
        return NO_WORKER_WAIT


def _lost(where: str, e: BaseException) -> BackendError:
    return BackendError(f"lost the Dask scheduler {where} ({type(e).__name__}); {RERUN}")


def _drain(client: Any, futures: list[Any], on_done: Callable[[Any], None], where: str) -> None:
    """on_done(result) of every future as it finishes; BackendError (exit 2, "rerun to
    resume") when the scheduler is lost, or when it has had no worker for the wait limit
    (said once on stderr when the last worker goes)."""
    from concurrent.futures import CancelledError

    from distributed import wait

    from compiler.errors import warn

    pending, idle, warned = set(futures), 0.0, False
    order = {f.key: i for i, f in enumerate(futures)}
    while pending:
        try:
            done, pending = wait(pending, timeout=POLL, return_when="FIRST_COMPLETED")
        except TimeoutError:
            done = set()
        except (OSError, CancelledError) as e:
            raise _lost(where, e) from None
        for fut in sorted(done, key=lambda f: order[f.key]):
            try:
                result = fut.result()
            except (OSError, CancelledError) as e:
                raise _lost(where, e) from None
            on_done(result)
        if done:
            idle = 0.0
            continue
        try:
            n = len(client.nthreads())
        except (OSError, TimeoutError, CancelledError) as e:
            raise _lost(where, e) from None
        if n:
            idle, warned = 0.0, False
            continue
        idle += POLL
        limit = _wait_limit()
        if not warned:
            message = f"no worker left on the scheduler {where}; waiting {limit:g} s for one"
            warn(Diagnostic("dask", 0, 0, "", message))
            warned = True
        if idle >= limit:
            raise BackendError(f"no worker on the Dask scheduler {where} for {limit:g} s; {RERUN}")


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
        futures = [client.submit(fn, *t, pure=False) for t in tasks]
        try:
            _drain(client, futures, on_done, scheduler or "(local cluster)")
            n = len(client.nthreads())
        finally:
            with contextlib.suppress(Exception):
                client.cancel(futures)
    return f"dask ({n} workers, {'scheduler ' + scheduler if scheduler else 'local cluster'})"
