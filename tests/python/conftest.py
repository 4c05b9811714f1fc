"""Shared pytest setup: the Agg backend, and the location of the shared third-party data."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")

REPO = Path(__file__).resolve().parents[2]


def data_root() -> Path:
    """``$MEDIALMARK_DATA`` or ``../shared/data`` beside the repository."""
    env = os.environ.get("MEDIALMARK_DATA")
    return Path(env) if env else REPO.parent / "shared" / "data"


def require_data(*parts: str) -> Path:
    """The path under the data root, or skip the test with the reason."""
    p = data_root().joinpath(*parts)
    if not p.exists():
        pytest.skip(f"shared data not found at {p} (set MEDIALMARK_DATA)")
    return p
