"""Pickling, and blocks of matches on executors (threads, processes, Dask, dead workers).

The executor tests compare bit for bit with the serial run: every block is a pure function of
its shapes, so any difference would be a bug, not noise. The reference choice is in
test_reference_choice.py.
"""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
import os
import pickle
import signal
from typing import Any

import numpy as np
import pytest

import medialmark as mm

from ._groups import assert_same, hands_and_kidneys


@pytest.fixture(scope="module")
def shapes() -> list[mm.Shape]:
    return hands_and_kidneys()


@pytest.fixture(scope="module")
def serial(shapes: list[mm.Shape]) -> mm.Landmarks:
    return mm.landmark(shapes, progress=False)


# --- pickling ---------------------------------------------------------------------------------


def test_shape_pickles_exactly_and_cheaply(shapes: list[mm.Shape]) -> None:
    poly = mm.synthetic.hands(1, seed=9)[0]
    side = int(poly.max()) + 20
    s = mm.Shape.from_mask(mm.synthetic.rasterize(poly, side, side))
    blob = pickle.dumps(s)
    assert len(blob) < 20 * len(s.contour)  # the contour, not the skeleton
    t = pickle.loads(blob)
    assert t.contour.tobytes() == s.contour.tobytes()
    assert t.lfs.tobytes() == s.lfs.tobytes()
    np.testing.assert_array_equal(t.gamma_samples(), s.gamma_samples())
    assert t.medial_axis.vertices.tobytes() == s.medial_axis.vertices.tobytes()
    np.testing.assert_array_equal(t.medial_axis.tangent_indices, s.medial_axis.tangent_indices)
    assert t.exterior_axis.vertices.tobytes() == s.exterior_axis.vertices.tobytes()
    assert (t.perimeter, t.area, t.source) == (s.perimeter, s.area, s.source)
    ax = pickle.loads(pickle.dumps(s.exterior_axis))
    assert ax.vertices.tobytes() == s.exterior_axis.vertices.tobytes()


def test_pickled_shape_keeps_pruning_and_source(tmp_path: Any) -> None:
    poly = mm.synthetic.hands(1, seed=3)[0]
    s = mm.Shape.from_points(poly, prune=0.08)
    t = pickle.loads(pickle.dumps(s))
    assert len(t.medial_axis.endings) == len(s.medial_axis.endings)
    path = tmp_path / "hand.png"
    from PIL import Image

    side = int(poly.max()) + 20
    Image.fromarray(mm.synthetic.rasterize(poly, side, side).astype(np.uint8) * 255).save(path)
    m = mm.Shape.from_mask(path)
    assert pickle.loads(pickle.dumps(m)).source == str(path)


def test_corrupt_pickle_state_is_a_clear_error(shapes: list[mm.Shape]) -> None:
    c = shapes[0].contour.copy()
    c[3] = np.nan
    with pytest.raises(ValueError, match="contour point 3 is not finite"):
        mm._core._shape_from_state(c, 1.0, 1.0, 0.03, 0.1, [], 0, None)
    with pytest.raises(ValueError, match="positively oriented"):
        mm._core._shape_from_state(shapes[0].contour[::-1], 1.0, 1.0, 0.03, 0.1, [], 0, None)


def test_results_pickle(shapes: list[mm.Shape], serial: mm.Landmarks) -> None:
    c = mm.match(shapes[0], shapes[1], method="shape_context", samples=40)
    d = pickle.loads(pickle.dumps(c))
    assert (d.method, d.cost) == (c.method, c.cost)
    np.testing.assert_array_equal(d.pairs, c.pairs)
    lm = pickle.loads(pickle.dumps(serial))
    assert_same(lm, serial)
    model = mm.ShapeModel.fit(serial.points)
    m2 = pickle.loads(pickle.dumps(model))
    np.testing.assert_array_equal(m2.variances, model.variances)
    cfg = mm._core.GroupwiseConfig(reference="sampled", candidates=3, seed=5)
    assert repr(pickle.loads(pickle.dumps(cfg))) == repr(cfg)
    from medialmark import evaluate

    table = evaluate.compare_models(shapes[:6], n_samples=20)
    again = pickle.loads(pickle.dumps(table))
    assert type(again) is type(table)
    assert again.to_markdown() == table.to_markdown()


# --- blocks and executors ---------------------------------------------------------------------


@pytest.mark.parametrize("block_size", [1, 7, 50, 100000])
def test_block_size_does_not_change_the_result(
    shapes: list[mm.Shape], serial: mm.Landmarks, block_size: int
) -> None:
    assert_same(mm.landmark(shapes, progress=False, block_size=block_size), serial)


def test_thread_pool_executor(shapes: list[mm.Shape], serial: mm.Landmarks) -> None:
    with cf.ThreadPoolExecutor(3) as ex:
        assert_same(mm.landmark(shapes, progress=False, executor=ex, block_size=9), serial)


@pytest.mark.parametrize(("method", "workers"), [("fork", 1), ("fork", 3), ("spawn", 2)])
def test_process_pool_executor_is_bit_identical(
    shapes: list[mm.Shape], serial: mm.Landmarks, method: str, workers: int
) -> None:
    # "fork" is Linux's default before Python 3.14; rayon's pool does not survive a fork, so the
    # core builds a pool for the forked worker (a hang here would mean that guard is broken).
    ctx = multiprocessing.get_context(method)
    with cf.ProcessPoolExecutor(workers, mp_context=ctx) as ex:
        assert_same(mm.landmark(shapes, progress=False, executor=ex, block_size=20), serial)
        sampled = mm.landmark(
            shapes, progress=False, reference="sampled", candidates=3, executor=ex, block_size=5
        )
    assert_same(sampled, mm.landmark(shapes, progress=False, reference="sampled", candidates=3))


def _worker_threads() -> int:
    return len(os.listdir("/proc/self/task"))


def _one_rayon_thread() -> None:
    os.environ["RAYON_NUM_THREADS"] = "1"


@pytest.mark.skipif(not os.path.isdir("/proc/self/task"), reason="needs Linux /proc")
@pytest.mark.parametrize("method", ["fork", "spawn"])
def test_rayon_num_threads_in_the_worker_sets_its_pool(
    shapes: list[mm.Shape], serial: mm.Landmarks, method: str
) -> None:
    # The README's advice for several pool workers on one machine: RAYON_NUM_THREADS set in the
    # worker (here by the initializer) sizes the pool the worker builds on first use.
    ctx = multiprocessing.get_context(method)
    with cf.ProcessPoolExecutor(1, mp_context=ctx, initializer=_one_rayon_thread) as ex:
        before = ex.submit(_worker_threads).result()
        assert_same(mm.landmark(shapes, progress=False, executor=ex, block_size=20), serial)
        after = ex.submit(_worker_threads).result()
    assert after - before == 1


def test_baselines_on_an_executor(shapes: list[mm.Shape]) -> None:
    # The baselines' sample count is resolved once (the median) and sent with every block.
    local = mm.landmark(shapes, progress=False, method="arclength")
    with cf.ThreadPoolExecutor(2) as ex:
        assert_same(mm.landmark(shapes, progress=False, method="arclength", executor=ex), local)


def test_not_an_executor_is_a_type_error(shapes: list[mm.Shape]) -> None:
    with pytest.raises(TypeError, match=r"concurrent\.futures\.Executor"):
        mm.landmark(shapes[:3], progress=False, executor=object())  # type: ignore[arg-type]


class _KillAfter(cf.Executor):
    """Forwards to `inner`, and SIGKILLs `victim()` just before the `n`-th submission."""

    def __init__(self, inner: Any, n: int, victim: Any) -> None:
        self.inner, self.n, self.victim, self.count = inner, n, victim, 0

    def submit(self, fn: Any, /, *args: Any, **kwargs: Any) -> Any:
        self.count += 1
        if self.count == self.n:
            os.kill(self.victim(), signal.SIGKILL)
        return self.inner.submit(fn, *args, **kwargs)


def test_dead_process_pool_worker_is_a_clear_error(shapes: list[mm.Shape]) -> None:
    ctx = multiprocessing.get_context("spawn")
    with cf.ProcessPoolExecutor(2, mp_context=ctx) as ex:
        ex.submit(int).result()  # start the workers
        workers = [p.pid for p in multiprocessing.active_children()]
        assert workers
        killing = _KillAfter(ex, 3, lambda: workers[0])
        with pytest.raises(mm.MedialmarkError, match=r"block \d+ of \d+ failed on the executor"):
            mm.landmark(shapes, progress=False, executor=killing, block_size=10)


class _FailFirst(cf.ThreadPoolExecutor):
    """A thread pool whose first `n` futures fail as an executor's own error would."""

    def __init__(self, n: int) -> None:
        super().__init__(2)
        self.left = n

    def submit(self, fn: Any, /, *args: Any, **kwargs: Any) -> Any:
        if self.left > 0:
            self.left -= 1
            f: cf.Future[Any] = cf.Future()
            f.set_exception(ValueError("not enough values to unpack (expected 3, got 2)"))
            return f
        return super().submit(fn, *args, **kwargs)


def test_a_block_the_executor_failed_once_is_computed_again(
    shapes: list[mm.Shape], serial: mm.Landmarks
) -> None:
    # Each of the first three blocks' futures fails once (as distributed's ClientExecutor can
    # fail a block it did compute); each is submitted again and the result is the serial one.
    with _FailFirst(3) as ex:
        lm = mm.landmark(shapes, progress=False, executor=ex, block_size=10)
    assert_same(lm, serial)


def test_a_block_that_fails_twice_is_an_error(shapes: list[mm.Shape]) -> None:
    class _Broken(cf.ThreadPoolExecutor):
        def submit(self, fn: Any, /, *args: Any, **kwargs: Any) -> Any:
            f: cf.Future[Any] = cf.Future()
            f.set_exception(RuntimeError("the executor lost it"))
            return f

    with _Broken(1) as ex, pytest.raises(mm.MedialmarkError, match=r"failed on the executor"):
        mm.landmark(shapes, progress=False, executor=ex, block_size=10)


def test_a_bad_shape_in_a_block_keeps_its_own_error() -> None:
    # A baseline with more samples than a shape has contour points fails inside the block; the
    # executor passes the core's ValueError through unchanged.
    shapes = [mm.Shape.from_points(p, samples=64) for p in mm.synthetic.hands(3, seed=1)]
    with cf.ThreadPoolExecutor(2) as ex, pytest.raises(ValueError, match=r"`samples`.*at most 64"):
        mm.landmark(shapes, progress=False, method="arclength", samples=500, executor=ex)


# --- Dask --------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def dask_client() -> Any:
    distributed = pytest.importorskip("distributed", reason="Dask's distributed is not installed")
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    )
    client = distributed.Client(cluster)
    yield client
    client.close()
    cluster.close()


def test_dask_local_cluster_is_bit_identical(
    dask_client: Any, shapes: list[mm.Shape], serial: mm.Landmarks
) -> None:
    ex = dask_client.get_executor()
    for block_size in (10, 300):
        assert_same(mm.landmark(shapes, progress=False, executor=ex, block_size=block_size), serial)


def test_dask_worker_killed_mid_run_loses_nothing(
    dask_client: Any, shapes: list[mm.Shape], serial: mm.Landmarks
) -> None:
    pids = list(dask_client.run(os.getpid).values())
    assert len(pids) == 2
    killing = _KillAfter(dask_client.get_executor(), 4, lambda: pids[0])
    lm = mm.landmark(shapes, progress=False, executor=killing, block_size=10)
    assert killing.count > 4  # the kill happened with blocks still to submit
    assert_same(lm, serial)
    dask_client.wait_for_workers(2, timeout=60)  # the nanny restarts it


def test_cli_scheduler(dask_client: Any, tmp_path: Any) -> None:
    import subprocess
    import sys

    folder = tmp_path / "in"
    folder.mkdir()
    for i, p in enumerate(mm.synthetic.hands(5, seed=6)):
        np.savetxt(folder / f"h{i}.csv", p, delimiter=",")
    address = dask_client.scheduler.address
    out_a, out_b = tmp_path / "a", tmp_path / "b"
    base = [sys.executable, "-m", "medialmark", "landmark", str(folder)]
    r = subprocess.run([*base, "--out", str(out_a), "--scheduler", address], capture_output=True)
    assert r.returncode == 0, r.stderr.decode()
    r = subprocess.run([*base, "--out", str(out_b)], capture_output=True)
    assert r.returncode == 0, r.stderr.decode()
    a, b = np.load(out_a / "landmarks.npz"), np.load(out_b / "landmarks.npz")
    assert a["points"].tobytes() == b["points"].tobytes()
    summary = (out_a / "summary.json").read_text()
    assert address in summary
    bad = subprocess.run(
        [*base, "--out", str(tmp_path / "c"), "--scheduler", "tcp://127.0.0.1:9"],
        capture_output=True,
        timeout=120,
    )
    assert bad.returncode == 1
    assert b"cannot connect to the Dask scheduler" in bad.stderr
