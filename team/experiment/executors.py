"""Where matches run: a local process pool (default), threads, in-process, or a Dask cluster.

Every executor has ``run(fn, specs)`` yielding ``(spec, result, exception)`` as matches finish (in
completion order) with at most ``jobs`` matches in flight, and is a context manager. A whole match
is the unit of work: on Dask each worker plays complete matches on its own host (rcssserver and
the project must be installed there). dask/distributed are the optional ``dask`` extra, imported
only by the Dask executor.
"""

from __future__ import annotations

import concurrent.futures as cf
import logging
from collections.abc import Callable, Iterator, Sequence
from typing import Any

log = logging.getLogger(__name__)

DASK_HINT = "the dask executor needs the dask extra: pip install 'delaunay-fc[dask]' (dask + distributed)"
Outcome = tuple[Any, Any, BaseException | None]


class ExecutorError(RuntimeError):
    """An executor that cannot be used (bad name, dask missing, scheduler unreachable); one line."""


class Executor:
    """Base class: bounded submission over a concurrent.futures-like pool."""

    jobs: int = 1

    def submit(self, fn: Callable[[Any], Any], spec: Any) -> Any:
        """Start ``fn(spec)``; returns a future."""
        raise NotImplementedError

    def as_completed(self, futures: set[Any]) -> Any:
        """Block until at least one future is done; the done ones."""
        done, _ = cf.wait(futures, return_when=cf.FIRST_COMPLETED)
        return done

    def result(self, future: Any) -> Any:
        """The value of a finished future (raises its exception)."""
        return future.result()

    def run(self, fn: Callable[[Any], Any], specs: Sequence[Any]) -> Iterator[Outcome]:
        """``(spec, result, None)`` or ``(spec, None, exception)`` per spec, as each one finishes."""
        pending = list(specs)[::-1]
        running: dict[Any, Any] = {}
        limit = self.jobs if self.jobs > 0 else len(pending)
        try:
            while pending or running:
                while pending and len(running) < limit:
                    spec = pending.pop()
                    running[self.submit(fn, spec)] = spec
                for fut in self.as_completed(set(running)):
                    spec = running.pop(fut)
                    try:
                        outcome: Outcome = (spec, self.result(fut), None)
                    except Exception as exc:
                        outcome = (spec, None, exc)
                    yield outcome
        finally:
            for fut in running:
                fut.cancel()

    def close(self) -> None:
        """Release the pool / the connection."""

    def __enter__(self) -> Executor:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class InlineExecutor(Executor):
    """Runs each match in this process, one after another (debugging, tests)."""

    def __init__(self) -> None:
        self.jobs = 1

    def run(self, fn: Callable[[Any], Any], specs: Sequence[Any]) -> Iterator[Outcome]:
        """Call ``fn`` on each spec in order."""
        for spec in specs:
            try:
                res = fn(spec)
            except Exception as exc:
                yield spec, None, exc
                continue
            yield spec, res, None


class PoolExecutor(Executor):
    """A concurrent.futures pool of ``jobs`` processes (``local``) or threads (``threads``)."""

    def __init__(self, jobs: int, processes: bool = True) -> None:
        if jobs < 1:
            raise ExecutorError(f"--jobs must be at least 1 for a local pool, got {jobs}")
        self.jobs = jobs
        self.pool: cf.Executor = cf.ProcessPoolExecutor(jobs) if processes else cf.ThreadPoolExecutor(jobs)

    def submit(self, fn: Callable[[Any], Any], spec: Any) -> Any:
        """Queue ``fn(spec)`` in the pool."""
        return self.pool.submit(fn, spec)

    def close(self) -> None:
        """Shut the pool down, dropping queued work."""
        self.pool.shutdown(wait=True, cancel_futures=True)


def _dask() -> tuple[Any, Any]:
    try:
        import distributed
    except ImportError:
        raise ExecutorError(DASK_HINT) from None
    return distributed.Client, distributed.as_completed


class DaskExecutor(Executor):
    """Whole matches as tasks on a Dask distributed scheduler at ``address`` (tcp://HOST:PORT).

    ``jobs`` > 0 caps the matches in flight; 0 submits them all and lets the scheduler spread them
    (give each worker ``--nthreads 1`` per match its host can play at once).
    """

    def __init__(self, address: str, jobs: int = 0, timeout: float = 20.0) -> None:
        client_cls, self._as_completed = _dask()
        self.jobs = max(0, jobs)
        self.address = address
        try:
            self.client = client_cls(address, timeout=timeout, set_as_default=False)
        except (OSError, TimeoutError) as exc:
            raise ExecutorError(f"cannot reach the Dask scheduler at {address}: {exc}") from None
        self._counter = 0

    def submit(self, fn: Callable[[Any], Any], spec: Any) -> Any:
        """Submit one match as a task (never cached: pure=False; retried by nobody)."""
        self._counter += 1
        key = f"match-{getattr(spec, 'id', self._counter)}-{self._counter}"
        return self.client.submit(fn, spec, key=key, pure=False)

    def as_completed(self, futures: set[Any]) -> Any:
        """The first future to finish (Dask futures are not concurrent.futures)."""
        return [next(iter(self._as_completed(futures, loop=self.client.loop)))]

    def close(self) -> None:
        """Close the client (the scheduler and workers keep running)."""
        self.client.close()


def parse_executor(name: str) -> tuple[str, str | None]:
    """("local"|"threads"|"inline"|"dask", address or None) from a CLI value such as dask://host:8786."""
    if name in ("local", "threads", "inline"):
        return name, None
    if name.startswith("dask://"):
        rest = name[len("dask://") :]
        host, _, port = rest.rpartition(":")
        if not host or not port.isdigit():
            raise ExecutorError(f"--executor {name!r}: expected dask://HOST:PORT")
        return "dask", f"tcp://{rest}"
    raise ExecutorError(f"--executor {name!r}: expected local, threads, inline or dask://HOST:PORT")


def make_executor(name: str, jobs: int = 1) -> Executor:
    """The executor for a CLI value (see ``parse_executor``)."""
    kind, address = parse_executor(name)
    if kind == "inline":
        return InlineExecutor()
    if kind == "threads":
        return PoolExecutor(jobs, processes=False)
    if kind == "local":
        return PoolExecutor(jobs, processes=True)
    assert address is not None
    return DaskExecutor(address, jobs)
