"""Shared pytest setup: the Agg backend, and the location of the shared third-party data."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from medialmark.datasets import data_root

os.environ.setdefault("MPLBACKEND", "Agg")


def require_data(*parts: str) -> Path:
    """The path under the data root (:func:`medialmark.datasets.data_root`), or skip the test."""
    p = data_root().joinpath(*parts)
    if not p.exists():
        pytest.skip(f"shared data not found at {p} (set MEDIALMARK_DATA)")
    return p
