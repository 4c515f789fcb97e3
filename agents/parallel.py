"""Work spread over spawned worker processes: the same results as in this process, sooner.

Every piece of work given to these pools is seeded on its own (an episode's ``reset(seed)``, a
policy rebuilt from its run directory), so where it runs changes its wall time only. Workers
are *spawned*, never forked: nothing of this process (a GL context, torch's threads, an open
env or study) is copied into them.
"""

from __future__ import annotations

import multiprocessing
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import ProcessPoolExecutor
from typing import TypeVar

from quadgait_env.errors import QuadGaitError

__all__ = ["map_in_processes", "spawn_pool"]

T = TypeVar("T")
R = TypeVar("R")


def spawn_pool(processes: int) -> ProcessPoolExecutor:
    """A pool of ``processes`` spawned worker processes.

    Raises:
        QuadGaitError: ``processes`` < 1.
    """
    if processes < 1:
        raise QuadGaitError(f"a process pool needs >= 1 process, got {processes}")
    return ProcessPoolExecutor(processes, mp_context=multiprocessing.get_context("spawn"))


def map_in_processes(fn: Callable[[T], R], items: Iterable[T], processes: int) -> Iterator[R]:
    """``fn`` over ``items``, the results in the items' order as each is ready: here with
    ``processes`` 1 (or a single item), else in ``min(processes, len(items))`` spawned workers
    (``fn`` and the items must pickle: a module-level function, plain data).

    Raises:
        QuadGaitError: ``processes`` < 1 (before any work).
    """
    if processes < 1:
        raise QuadGaitError(f"processes must be >= 1, got {processes}")
    work = list(items)
    return _mapped(fn, work, processes)


def _mapped(fn: Callable[[T], R], work: list[T], processes: int) -> Iterator[R]:
    if processes == 1 or len(work) < 2:
        yield from map(fn, work)
        return
    with spawn_pool(min(processes, len(work))) as pool:
        yield from pool.map(fn, work)
