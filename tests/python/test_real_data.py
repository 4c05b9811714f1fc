"""Every shared real silhouette goes through the whole shape core (the "real data" check)."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

import medialmark as mm

from .conftest import require_data


def run_all(paths: list[Path], specks: list[str] | None = None) -> dict[str, str]:
    """Shape + gamma-samples for every file; the errors by file name. Files whose smaller
    components were dropped go to ``specks``, after checking that the warning names the file."""
    errors: dict[str, str] = {}
    for p in paths:
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                s = mm.Shape.from_mask(p)
            if s.dropped_components:
                assert any(p.name in str(w.message) for w in caught), p.name
                if specks is not None:
                    specks.append(p.name)
            g = s.gamma_samples()
            assert len(g) >= 3
            assert np.all(np.isfinite(s.lfs)) and np.all(s.lfs > 0)
            assert np.all(np.diff(g) > 0)
        except mm.MedialmarkError as e:  # pragma: no cover - reported below
            errors[p.name] = str(e)
    return errors


def test_all_mpeg7_masks_go_through() -> None:
    root = require_data("mpeg7_ce1_partb", "raw")
    paths = sorted(root.glob("*.gif"))
    assert len(paths) == 1400
    specks: list[str] = []
    assert run_all(paths, specks) == {}
    # SOURCE.md: 28 of the 1400 images have more than one foreground component.
    assert len(specks) == 28


def test_all_kimia_masks_go_through() -> None:
    root = require_data("kimia99_rotnorm", "raw")
    paths = sorted(root.glob("*.png"))
    assert len(paths) == 99
    assert run_all(paths) == {}


def test_kimia_hands_have_a_fingertip_ending_per_finger() -> None:
    root = require_data("kimia99_rotnorm", "raw")
    for p in sorted(root.glob("trainimage7_*.png")):
        s = mm.Shape.from_mask(p)
        n = len(s.medial_axis.endings)
        # Five fingertips, plus at most two wrist-side endings (judged on the gallery figure).
        assert 5 <= n <= 7, (p.name, n)
