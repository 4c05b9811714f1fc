"""The progress display of :func:`medialmark.landmark` (``progress=True``)."""

from __future__ import annotations

from collections.abc import Callable


class _Bar:
    """A minimal progress bar on stderr.

    Written here rather than taken from tqdm: one more install for a single line of output.
    """

    def __init__(self, label: str) -> None:
        import sys
        import time

        self._stream = sys.stderr
        self._label = label
        self._t0 = time.monotonic()
        self._shown = False

    def __call__(self, done: int, total: int) -> None:
        import time

        if total <= 0:
            return
        elapsed = time.monotonic() - self._t0
        if not self._shown and elapsed < 0.5:
            return
        width = 30
        fill = int(width * done / total)
        rate = done / elapsed if elapsed > 0 else 0.0
        eta = (total - done) / rate if rate > 0 else 0.0
        self._stream.write(
            f"\r{self._label} [{'#' * fill}{'.' * (width - fill)}] {done}/{total}"
            f" {elapsed:5.1f}s eta {eta:5.1f}s"
        )
        self._stream.flush()
        self._shown = True

    def close(self) -> None:
        if self._shown:
            self._stream.write("\n")
            self._stream.flush()


def _progress_callback(
    progress: bool | Callable[[int, int], None] | None, n: int
) -> Callable[[int, int], None] | None:
    import sys

    if callable(progress):
        return progress
    tty = hasattr(sys.stderr, "isatty") and sys.stderr.isatty()
    if progress is True or (progress is None and tty):
        return _Bar(f"landmarking {n} shapes") if tty else None
    return None
