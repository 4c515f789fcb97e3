"""`agents.parallel`: work in spawned processes gives what it gives here, in order."""

from __future__ import annotations

import math

import pytest

from agents.parallel import map_in_processes, spawn_pool
from quadgait_env.errors import QuadGaitError


def test_work_in_processes_keeps_the_items_order_and_raises_their_errors() -> None:
    items = [7, 3, 5, 0, 4]
    assert list(map_in_processes(math.factorial, items, 2)) == [5040, 6, 120, 1, 24]
    assert list(map_in_processes(math.factorial, items, 1)) == [5040, 6, 120, 1, 24]
    assert list(map_in_processes(math.factorial, [5], 3)) == [120]  # one item: here
    with pytest.raises(ValueError, match="negative"):
        list(map_in_processes(math.factorial, [3, -1], 2))  # the worker's own error


def test_bad_process_counts_are_refused_before_any_work() -> None:
    with pytest.raises(QuadGaitError, match="processes must be >= 1, got 0"):
        map_in_processes(math.factorial, [1, 2], 0)
    with pytest.raises(QuadGaitError, match="needs >= 1 process, got -2"):
        spawn_pool(-2)
