"""Tests of medialmark.datasets against the shared third-party data (skipped when absent)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import medialmark.datasets as ds


def need(name: str) -> None:
    if not ds.available(name):
        pytest.skip(
            f"data set {name!r} not found under {ds.data_root()} (set {ds.DATA_ENV} to the shared "
            "data directory)"
        )


def test_data_root_env_override(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(ds.DATA_ENV, str(tmp_path))
    assert ds.data_root() == tmp_path
    assert not ds.available("momocs_outlines")
    (tmp_path / "momocs_outlines" / "raw").mkdir(parents=True)
    assert ds.available("momocs_outlines")
    with pytest.raises(FileNotFoundError, match=ds.DATA_ENV):
        ds.kimia_paths()


def test_data_root_without_env_is_a_path(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv(ds.DATA_ENV, raising=False)
    root = ds.data_root()
    assert root.parts[-2:] == ("shared", "data")


@pytest.mark.parametrize(
    ("name", "n_shapes", "n_points", "n_landmarks"),
    [("hearts", 240, 80, 4), ("nsfishes", 218, 120, 5), ("charring", 324, 120, 2)],
)
def test_momocs_with_landmarks(name: str, n_shapes: int, n_points: int, n_landmarks: int) -> None:
    need("momocs_outlines")
    data = ds.load_momocs(name)
    assert len(data.outlines) == len(data.names) == n_shapes
    assert all(o.shape == (n_points, 2) and o.dtype == np.float64 for o in data.outlines)
    assert all(np.all(np.isfinite(o)) for o in data.outlines)
    assert data.landmarks is not None
    assert len(data.landmarks) == n_shapes
    for outline, lms in zip(data.outlines, data.landmarks):
        assert lms.shape == (n_landmarks,)
        assert lms.dtype == np.int64
        assert np.all((lms >= 0) & (lms < len(outline)))
    # the stored first point is not repeated
    assert all(not np.allclose(o[0], o[-1]) for o in data.outlines)


def test_momocs_without_landmarks() -> None:
    need("momocs_outlines")
    molars = ds.load_momocs("molars")
    assert len(molars.outlines) == 360
    assert molars.landmarks is None
    bot = ds.load_momocs("bot")
    assert len(bot.outlines) == 40
    sizes = [len(o) for o in bot.outlines]
    assert (min(sizes), max(sizes)) == (123, 197)
    with pytest.raises(ValueError, match="hearts"):
        ds.load_momocs("oak")


def test_hearts_first_shape_values() -> None:
    need("momocs_outlines")
    data = ds.load_momocs("hearts")
    assert data.names[0] == "ced1"
    np.testing.assert_allclose(data.outlines[0][:2], [[-0.4753, -0.0022], [-0.4685, -0.0327]])
    assert data.landmarks is not None
    assert int(data.landmarks[0][0]) == 64


def shoelace(p: np.ndarray) -> float:
    x, y = p[:, 0], p[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def test_imm_cardiac() -> None:
    need("imm_cardiac_lv")
    endo = ds.load_imm_cardiac("endo")
    epi = ds.load_imm_cardiac("epi")
    assert len(endo.outlines) == len(epi.outlines) == 14
    assert endo.names == epi.names == sorted(endo.names)
    for a, b in zip(endo.outlines, epi.outlines):
        assert a.shape == b.shape == (33, 2)
        assert np.all((a >= 0) & (a < 256))
        assert np.all((b >= 0) & (b < 256))
        assert 0 < shoelace(a) < shoelace(b)  # endocardium inside, both positive (SOURCE.md)
    np.testing.assert_allclose(endo.outlines[0][0], [0.521322 * 256, 0.399549 * 256])
    with pytest.raises(ValueError, match="endo"):
        ds.load_imm_cardiac("myo")


def test_kimia_paths() -> None:
    need("kimia99_rotnorm")
    paths = ds.kimia_paths()
    assert len(paths) == 99
    assert all(p.suffix == ".png" and p.is_file() for p in paths)
    hands = ds.kimia_paths(7)
    assert [p.name for p in hands] == [f"trainimage7_{i}.png" for i in range(1, 12)]


def test_mpeg7_paths() -> None:
    need("mpeg7_ce1_partb")
    paths = ds.mpeg7_paths()
    assert len(paths) == 1400
    classes = {p.stem.rsplit("-", 1)[0] for p in paths}
    assert len(classes) == 70
    bone = ds.mpeg7_paths("Bone")
    assert [p.name for p in bone] == [f"Bone-{i}.gif" for i in range(1, 21)]
    assert ds.mpeg7_paths("no-such-class") == []


def test_load_dataset_by_its_evaluate_name() -> None:
    with pytest.raises(ValueError, match="unknown dataset 'nope'"):
        ds.load_dataset("nope")
    need("imm_cardiac_lv")
    d = ds.load_dataset("IMM-cardiac-LV")
    assert len(d.outlines) == len(d.names) == 14
    assert d.human_landmarks is not None
    np.testing.assert_array_equal(d.human_landmarks, np.stack(d.outlines))
    edge = np.mean([np.mean(np.linalg.norm(np.roll(o, -1, 0) - o, axis=1)) for o in d.outlines])
    assert d.shape_options == {"samples": 1024, "smoothing": float(edge)}
    epi = ds.load_dataset("imm_cardiac_lv:epi")
    assert not np.array_equal(epi.outlines[0], d.outlines[0])
    need("momocs_outlines")
    hearts = ds.load_dataset("momocs:hearts")
    assert hearts.human_landmarks is not None and hearts.human_landmarks.shape == (240, 4, 2)
    assert ds.load_dataset("momocs:molars").human_landmarks is None
