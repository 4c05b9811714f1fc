"""What every format shares: atomic writes, the package version, parsing and error helpers."""

from __future__ import annotations

import math
import os
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Union

import numpy as np
import numpy.typing as npt

__all__ = ["atomic_write", "package_version"]


FloatArray = npt.NDArray[np.float64]
PathLike = Union[str, "os.PathLike[str]"]


def package_version() -> str:
    """Return the installed medialmark version (``importlib.metadata``), or ``"unknown"``.

    Returns
    -------
    str
        The version string.

    """
    from importlib import metadata

    try:
        return metadata.version("medialmark")
    except metadata.PackageNotFoundError:
        return "unknown"


def _umask() -> int:
    """Return the process umask (read by setting and restoring it)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def atomic_write(path: PathLike, data: bytes | str) -> None:
    """Write a file atomically: temp file in the destination directory, fsync, ``os.replace``.

    Either the complete new content is at ``path`` or (on any failure) the previous state is
    untouched and no temporary file is left behind. ``str`` data is encoded as UTF-8 and written
    unchanged (no newline translation).

    Parameters
    ----------
    path : str or PathLike
        Destination file; its directory must exist.
    data : bytes or str
        The whole content.

    """
    dest = Path(path)
    payload = data.encode("utf-8") if isinstance(data, str) else bytes(data)
    fd, tmp = tempfile.mkstemp(dir=dest.parent, prefix=f".{dest.name}.", suffix=".tmp")
    try:
        # mkstemp creates the file 0600; give it the mode an ordinary open() would.
        if hasattr(os, "fchmod"):
            os.fchmod(fd, 0o666 & ~_umask())
        with os.fdopen(fd, "wb") as fh:
            fh.write(payload)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, dest)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _check_points(points: npt.ArrayLike, names: Sequence[str] | None) -> FloatArray:
    arr = np.asarray(points, dtype=np.float64)
    if arr.ndim != 3 or arr.shape[2] != 2:
        raise ValueError(f"points: expected an array of shape (S, L, 2), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError("points: coordinates must be finite (found NaN or inf)")
    if names is not None:
        if len(names) != arr.shape[0]:
            raise ValueError(f"names: expected {arr.shape[0]} names, got {len(names)}")
        for i, n in enumerate(names):
            if not isinstance(n, str):
                raise ValueError(f"names[{i}]: expected str, got {type(n).__name__}")
    return arr


def _num(v: float) -> str:
    return repr(float(v))


def _err(path: Path, line: int | None, msg: str) -> ValueError:
    where = f"{path}:{line}" if line is not None else str(path)
    return ValueError(f"{where}: {msg}")


def _parse_float(token: str, path: Path, line: int) -> float:
    try:
        v = float(token)
    except ValueError:
        raise _err(path, line, f"expected a number, got {token!r}") from None
    if not math.isfinite(v):
        raise _err(path, line, f"coordinate is not finite: {token!r}")
    return v


def _decode(path: Path) -> str:
    """Return the file as UTF-8 text, a BOM dropped; ValueError naming the line if it is not."""
    data = path.read_bytes()
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise _err(path, line, f"not UTF-8 text (byte {exc.start}: {exc.reason})") from None


def _read_text(path: Path) -> list[str]:
    """File lines without line terminators (LF, CRLF or CR) and without a UTF-8 BOM."""
    return _decode(path).splitlines()


#: The nesting depth reported when Python's JSON parser gives up (RecursionError, near 1000
#: levels); the landmark layout itself needs 4.
def _stack(shapes: list[list[tuple[float, float]]], path: Path) -> FloatArray:
    if not shapes:
        raise _err(path, None, "no shapes found")
    n = len(shapes[0])
    for i, s in enumerate(shapes):
        if len(s) != n:
            raise _err(path, None, f"shape {i} has {len(s)} landmarks, shape 0 has {n}")
    return np.asarray(shapes, dtype=np.float64).reshape(len(shapes), n, 2)
