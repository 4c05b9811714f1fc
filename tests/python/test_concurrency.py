"""Concurrency: threads, processes, the GIL, rayon thread counts, and the progress callback."""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
import os
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import medialmark as mm


@pytest.fixture(scope="module")
def outlines() -> list[np.ndarray]:
    return [np.asarray(p) for p in mm.synthetic.hands(4, seed=7) + mm.synthetic.kidneys(4, seed=7)]


@pytest.fixture(scope="module")
def masks(outlines: list[np.ndarray]) -> list[np.ndarray]:
    return [mm.synthetic.rasterize(p, 460, 460) for p in outlines]


def _mask_arrays(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    s = mm.Shape.from_mask(mask)
    return s.contour, s.lfs, s.gamma_samples()


def _match_arrays(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    m = mm.match(a, b)
    return m.pairs, m.points_b, m.cost


def _landmark_arrays(group: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray, int]:
    lm = mm.landmark(group)
    return lm.points, lm.costs, lm.reference


def _assert_same(x: object, y: object) -> None:
    if isinstance(x, tuple):
        assert isinstance(y, tuple) and len(x) == len(y)
        for u, v in zip(x, y):
            _assert_same(u, v)
    else:
        np.testing.assert_array_equal(np.asarray(x), np.asarray(y))


def test_threads_give_the_serial_results(
    outlines: list[np.ndarray], masks: list[np.ndarray]
) -> None:
    pairs = [(outlines[i], outlines[j]) for i in range(4) for j in range(4, 8)]
    groups = [outlines[:4], outlines[4:], outlines[::2], outlines[1::2]]
    serial_masks = [_mask_arrays(m) for m in masks]
    serial_pairs = [_match_arrays(a, b) for a, b in pairs]
    serial_groups = [_landmark_arrays(g) for g in groups]
    with cf.ThreadPoolExecutor(4) as pool:
        f_masks = [pool.submit(_mask_arrays, m) for m in masks]
        f_pairs = [pool.submit(_match_arrays, a, b) for a, b in pairs]
        f_groups = [pool.submit(_landmark_arrays, g) for g in groups]
        for f, want in zip(
            f_masks + f_pairs + f_groups, serial_masks + serial_pairs + serial_groups
        ):
            _assert_same(f.result(timeout=120), want)


def test_one_shape_shared_by_threads(outlines: list[np.ndarray]) -> None:
    # A Shape is immutable (its default gamma-samples are computed once, on first use).
    shape = mm.Shape.from_points(outlines[0])
    others = [mm.Shape.from_points(p) for p in outlines[1:]]
    want = [mm.match(shape, o).pairs for o in others]
    shape2 = mm.Shape.from_points(outlines[0])  # fresh: gamma-samples not computed yet
    with cf.ThreadPoolExecutor(4) as pool:
        got = list(pool.map(lambda o: mm.match(shape2, o).pairs, others * 3))
    for i, g in enumerate(got):
        np.testing.assert_array_equal(g, want[i % len(others)])


_WORKER = """
import numpy as np
import medialmark as mm


def shape_arrays(mask):
    s = mm.Shape.from_mask(mask)
    return s.contour, s.lfs, s.gamma_samples()


def match_arrays(a, b):
    m = mm.match(a, b)
    return m.pairs, m.points_b, m.cost


def landmark_arrays(group):
    lm = mm.landmark(group)
    return lm.points, lm.costs, lm.reference
"""


def test_spawn_process_pool_gives_the_same_results(
    tmp_path: Path,
    outlines: list[np.ndarray],
    masks: list[np.ndarray],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # The worker functions live in a real module so that spawned processes can import them.
    (tmp_path / "mm_pool_worker.py").write_text(_WORKER)
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([str(tmp_path), *sys.path]))
    import mm_pool_worker as w  # type: ignore[import-not-found]

    ctx = multiprocessing.get_context("spawn")
    with cf.ProcessPoolExecutor(2, mp_context=ctx) as pool:
        f1 = [pool.submit(w.shape_arrays, m) for m in masks[:3]]
        f2 = [pool.submit(w.match_arrays, outlines[0], outlines[i]) for i in (1, 5)]
        f3 = pool.submit(w.landmark_arrays, outlines[:4])
        for f, m in zip(f1, masks[:3]):
            _assert_same(f.result(timeout=120), _mask_arrays(m))
        for f, i in zip(f2, (1, 5)):
            _assert_same(f.result(timeout=120), _match_arrays(outlines[0], outlines[i]))
        _assert_same(f3.result(timeout=120), _landmark_arrays(outlines[:4]))


def test_gil_is_released_during_landmark() -> None:
    shapes = [mm.Shape.from_points(p) for p in mm.synthetic.hands(10, seed=2)]
    shapes += [mm.Shape.from_points(p) for p in mm.synthetic.kidneys(10, seed=2)]
    ticks = 0
    started = threading.Event()
    stop = threading.Event()

    def count() -> None:
        nonlocal ticks
        started.set()
        while not stop.is_set():
            ticks += 1

    t = threading.Thread(target=count)
    t.start()
    started.wait()
    before = ticks
    t0 = time.perf_counter()
    lm = mm.landmark(shapes)
    elapsed = time.perf_counter() - t0
    during = ticks - before
    stop.set()
    t.join()
    assert lm.n_shapes == 20
    # A held GIL would leave the counter at a handful of switch-interval slices at most.
    assert during > 1000, (during, elapsed)


_THREADS_SCRIPT = textwrap.dedent(
    """
    import sys
    import numpy as np
    import medialmark as mm
    outlines = mm.synthetic.kidneys(5, seed=9)
    masks = [mm.synthetic.rasterize(p, 260, 260) for p in outlines]
    shapes = [mm.Shape.from_mask(m) for m in masks]
    m = mm.match(shapes[0], shapes[1], method="shape_context")
    lm = mm.landmark(shapes, method="medial", density=2)
    sc = mm.landmark(shapes, method="shape_context")
    np.savez(sys.argv[1], contour=shapes[2].contour, lfs=shapes[2].lfs, pairs=m.pairs,
             points=lm.points, costs=lm.costs, sc=sc.points)
    """
)


def test_rayon_thread_count_does_not_change_results(tmp_path: Path) -> None:
    # test_landmark.py checks landmark(hands) on 1 and 2 threads; this covers masks, the
    # shape-context method and another density.
    got = {}
    for threads in ("1", "2"):
        path = tmp_path / f"r{threads}.npz"
        subprocess.run(
            [sys.executable, "-c", _THREADS_SCRIPT, str(path)],
            env={**os.environ, "RAYON_NUM_THREADS": threads},
            check=True,
            capture_output=True,
            timeout=120,
        )
        with np.load(path) as d:
            got[threads] = {k: d[k].copy() for k in d.files}
    for key in got["1"]:
        np.testing.assert_array_equal(got["1"][key], got["2"][key], err_msg=key)


def test_progress_callback_is_monotone_and_ends_at_total() -> None:
    shapes = [mm.Shape.from_points(p) for p in mm.synthetic.hands(12, seed=4)]
    calls: list[tuple[int, int]] = []
    mm.landmark(shapes, progress=lambda done, total: calls.append((done, total)))
    assert calls
    totals = {t for _, t in calls}
    assert len(totals) == 1
    total = totals.pop()
    assert total >= 12 * 11
    done = [d for d, _ in calls]
    assert all(x <= y for x, y in zip(done, done[1:]))
    assert all(0 <= d <= total for d in done)
    assert done[-1] == total


class _Stop(Exception):
    pass


def test_exception_in_progress_callback_stops_and_propagates() -> None:
    shapes = [mm.Shape.from_points(p) for p in mm.synthetic.hands(12, seed=4)]
    calls = []

    def cb(done: int, total: int) -> None:
        calls.append(done)
        raise _Stop(f"stop at {done}/{total}")

    with pytest.raises(_Stop, match="stop at"):
        mm.landmark(shapes, progress=cb)
    assert len(calls) == 1  # not called again after it raised
    # The library is still usable afterwards (the worker was joined, nothing is left running).
    assert mm.landmark(shapes[:3]).n_shapes == 3
