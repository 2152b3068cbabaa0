"""The one timing helper of the benchmarks: the median wall time of several calls."""

import statistics
import time


def median_time(fn, repeats):
    """Median wall time of ``repeats`` calls of ``fn`` [s], and the last call's result [-]."""
    times, result = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), result
