"""Timing helpers the benchmark scripts share (they run as scripts: ``python benchmarks/x.py``
puts this folder on the path)."""

from __future__ import annotations

import statistics
import time
import timeit
from collections.abc import Callable
from typing import Any


def best_of(fn: Callable[[], Any], repeat: int = 3) -> tuple[Any, float]:
    """``(fn(), best wall time in s)`` over ``repeat`` calls."""
    out, best = None, float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return out, best


def per_call_us(fn: Callable[[], Any], number: int | None = None) -> float:
    """Microseconds per call of ``fn``: best of 5 repeats of ``number`` calls (chosen by
    ``timeit`` when not given)."""
    timer = timeit.Timer(fn)
    if number is None:
        number, _ = timer.autorange()
    return min(timer.repeat(repeat=5, number=number)) / number * 1e6


def median_time(fn: Callable[[], Any], repeat: int = 20, warmup: int = 1,
                clock: Callable[[], float] = time.perf_counter) -> tuple[float, float]:
    """``(median, best)`` time in s of ``repeat`` calls of ``fn`` after ``warmup`` untimed
    calls, by ``clock`` (wall time by default; ``time.process_time`` gives the process's CPU
    time, the steadier figure on a busy shared machine).  The median follows the typical
    call, the best the quietest."""
    for _ in range(warmup):
        fn()
    times = []
    for _ in range(repeat):
        t0 = clock()
        fn()
        times.append(clock() - t0)
    return float(statistics.median(times)), min(times)
