"""Groupwise blocks of matches on a :class:`concurrent.futures.Executor`.

The Rust core plans the work of :func:`medialmark.landmark` as blocks of matches (cost rows
against columns, then the final transfers) and hands every batch of blocks to a *runner*. This
module's :class:`ExecutorRunner` submits each block to any ``concurrent.futures.Executor``: a
``ProcessPoolExecutor`` on this machine, or a Dask cluster's ``Client(...).get_executor()``. A
block travels as the pickled shapes it needs (their dense contours; the medial axes are rebuilt
on the worker) and comes back as a few numpy arrays; on the worker it runs in Rust on all cores
with the GIL released.

Every block's result is a pure function of its shapes and the configuration, and the core places
the results by index, so the landmarks are identical with and without an executor, whatever the
block size and the number of workers. A failure is never silent: a block whose worker died is
retried by Dask (its own rule, ``distributed.scheduler.allowed-failures``); when the executor
gives up (a broken process pool, Dask's ``KilledWorker``), the run stops with a
:class:`~medialmark.MedialmarkError` naming the block, and no partial result is returned.
A block whose future fails is submitted once more before that: an executor can fail a block it
did compute (distributed 2026.11's ``ClientExecutor``, when a worker dies while a finished
block's result is being gathered, re-reads the task's state, finds it pending again and reports
the result itself as an error: ``ValueError: not enough values to unpack``, seen once in a
dozen runs of the killed-worker test). A block's own error (a bad shape) comes back the same
the second time and is raised as it is.

No home-made protocol: the executor is the transport. Written here rather than with
``dask.bag``/``dask.delayed`` so that any executor works and Dask stays an optional extra.
"""

from __future__ import annotations

import concurrent.futures as cf
from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from medialmark import _core
from medialmark._core import MedialmarkError, Shape

__all__ = ["ExecutorRunner"]


def _costs(
    config: _core.GroupwiseConfig,
    samples: int | None,
    row_shapes: list[Shape],
    rows: list[int],
    col_shapes: list[Shape],
    cols: list[int],
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.int64]]:
    """One cost block, on a worker."""
    return _core.match_block(config, samples, row_shapes, rows, col_shapes, cols)


def _transfers(
    config: _core.GroupwiseConfig,
    samples: int | None,
    reference_shape: Shape,
    reference: int,
    target_shapes: list[Shape],
    targets: list[int],
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.bool_], npt.NDArray[np.float64]]:
    """One transfer block, on a worker."""
    return _core.transfer_block(config, samples, reference_shape, reference, target_shapes, targets)


class ExecutorRunner:
    """The runner the core calls with each batch of blocks; see the module docs."""

    def __init__(
        self, executor: cf.Executor, shapes: Sequence[Shape], config: _core.GroupwiseConfig
    ) -> None:
        if not callable(getattr(executor, "submit", None)):
            raise TypeError(
                f"executor must be a concurrent.futures.Executor, got {type(executor).__name__}"
            )
        self._executor = executor
        self._shapes = list(shapes)
        self._config = config

    def __call__(
        self, kind: str, blocks: list[Any], samples: int | None, ctx: _core.BlockContext
    ) -> list[Any]:
        futures: list[cf.Future[Any]] = []
        sizes: list[int] = []
        for i, block in enumerate(blocks):
            try:
                f, size = self._submit(kind, block, samples)
            except Exception as exc:  # a broken pool refuses new work at submit
                for g in futures:
                    g.cancel()
                raise _failed(kind, i, len(blocks), exc) from exc
            futures.append(f)
            sizes.append(size)
        n = len(futures)
        index = {id(f): i for i, f in enumerate(futures)}
        retried = [False] * n
        results: list[Any] = [None] * n
        pending = set(futures)
        try:
            while pending:
                done, pending = cf.wait(pending, timeout=0.1, return_when=cf.FIRST_COMPLETED)
                for f in done:
                    i = index[id(f)]
                    if not retried[i] and not f.cancelled() and f.exception() is not None:
                        # Once more (see the module docs); a second failure is reported below.
                        retried[i] = True
                        try:
                            g, _ = self._submit(kind, blocks[i], samples)
                        except Exception as exc:
                            raise _failed(kind, i, n, exc) from exc
                        index[id(g)] = i
                        pending.add(g)
                        continue
                    results[i] = self._result(f, kind, i, n)
                    ctx.advance(sizes[i])
                if ctx.cancelled():
                    raise KeyboardInterrupt
        finally:
            for f in pending:
                f.cancel()
        return results

    def _submit(self, kind: str, block: Any, samples: int | None) -> tuple[cf.Future[Any], int]:
        """Submit one block; return its future and its number of matches."""
        shapes, config = self._shapes, self._config
        f: cf.Future[Any]
        if kind == "costs":
            rows, cols = block
            f = self._executor.submit(
                _costs,
                config,
                samples,
                [shapes[i] for i in rows],
                rows,
                [shapes[j] for j in cols],
                cols,
            )
            return f, sum(1 for i in rows for j in cols if i != j)
        ref, targets = block
        f = self._executor.submit(
            _transfers, config, samples, shapes[ref], ref, [shapes[k] for k in targets], targets
        )
        return f, len(targets)

    @staticmethod
    def _result(f: cf.Future[Any], kind: str, i: int, n: int) -> Any:
        try:
            return f.result()
        except (MedialmarkError, ValueError):
            raise  # the block's own error (it names the shape): not the executor's fault
        except Exception as exc:  # anything else is the executor failing
            raise _failed(kind, i, n, exc) from exc


def _failed(kind: str, i: int, n: int, exc: BaseException) -> MedialmarkError:
    """Build the error for block ``i`` of ``n``, which the executor failed to compute."""
    return MedialmarkError(
        f"{kind} block {i + 1} of {n} failed on the executor "
        f"({type(exc).__name__}: {exc}); no result was returned"
    )
