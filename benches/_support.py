"""What the benchmark scripts share: timing, peak memory, and the synthetic masks they time.

Never imported by the package. The scripts run as ``python benches/<script>.py``, which puts this
folder first on ``sys.path``, so they import it as ``_support`` (and the peers as ``_peers``).
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable

import numpy as np


def median_ms(f: Callable[[], object], reps: int = 7) -> float:
    """Median ms of ``reps`` calls after one warm-up call."""
    f()
    times = []
    for _ in range(reps):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return float(np.median(times)) * 1e3


def median_seconds(fn: Callable[[], object], repeat: int = 7, min_time: float = 0.2) -> float:
    """Median seconds per call, each of ``repeat`` rounds looping for ``min_time / repeat``."""
    fn()
    times = []
    for _ in range(repeat):
        n = 0
        t0 = time.perf_counter()
        while True:
            fn()
            n += 1
            dt = time.perf_counter() - t0
            if dt >= min_time / repeat or n >= 1000:
                break
        times.append(dt / n)
    return statistics.median(times)


def peak_rss_mib() -> float:
    """Peak resident memory of this process so far, MiB (``getrusage``; Linux reports KiB)."""
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def hand_masks(count: int, size: int = 256, seed: int = 7) -> list[np.ndarray]:
    """``count`` synthetic hands rasterised into ``size`` x ``size`` masks (90 % of the side)."""
    import medialmark as mm

    out = []
    for hand in mm.synthetic.hands(count, seed=seed):
        lo, hi = hand.min(axis=0), hand.max(axis=0)
        scale = 0.9 * size / float(np.max(hi - lo))
        pts = (hand - (lo + hi) / 2) * scale + size / 2
        out.append(mm.synthetic.rasterize(pts, size, size))
    return out
