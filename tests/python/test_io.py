"""Tests of medialmark.io: landmark file formats and atomic writes."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import numpy.typing as npt
import pytest

import medialmark.io as mio

Array = npt.NDArray[np.float64]


def landmarks(n_shapes: int = 3, n_landmarks: int = 7, seed: int = 0) -> Array:
    rng = np.random.default_rng(seed)
    pts = rng.uniform(-1e3, 1e3, size=(n_shapes, n_landmarks, 2))
    pts[0, 0] = (0.1, 1.0 / 3.0)  # values that need all 17 significant digits
    pts[0, 1] = (1e-300, -2.5e17)
    return pts


NAMES = ["img_001.png", "second, with comma", 'quote"d']


@pytest.mark.parametrize("fmt", ["csv", "npz", "json", "tps"])
def test_round_trip_with_names(tmp_path: Path, fmt: str) -> None:
    pts = landmarks()
    path = tmp_path / f"set.{fmt}"
    mio.write_landmarks(path, pts, NAMES)
    back, names = mio.read_landmarks(path)
    np.testing.assert_array_equal(back, pts)  # exact: repr() round-trips every double
    assert back.dtype == np.float64
    assert names == NAMES
    assert sorted(p.name for p in tmp_path.iterdir()) == [path.name]  # no temp file left


@pytest.mark.parametrize("fmt", ["csv", "npz", "json"])
def test_round_trip_without_names(tmp_path: Path, fmt: str) -> None:
    pts = landmarks(4, 3, seed=1)
    path = tmp_path / f"set.{fmt}"
    mio.write_landmarks(path, pts)
    back, names = mio.read_landmarks(path)
    np.testing.assert_array_equal(back, pts)
    assert names is None


def test_tps_without_names_uses_ids(tmp_path: Path) -> None:
    pts = landmarks(2, 4)
    mio.write_tps(tmp_path / "a.tps", pts)
    back, names = mio.read_tps(tmp_path / "a.tps")
    np.testing.assert_array_equal(back, pts)
    assert names == ["0", "1"]
    text = (tmp_path / "a.tps").read_text()
    assert text.startswith("LM=4\n")
    assert "IMAGE=" not in text


def test_pts_directory_round_trip(tmp_path: Path) -> None:
    pts = landmarks(3, 5, seed=2)
    out = tmp_path / "pts"
    mio.write_landmarks(out, pts, ["b", "a.jpg", "c"], fmt="pts")
    assert sorted(p.name for p in out.iterdir()) == ["a.pts", "b.pts", "c.pts"]
    text = (out / "b.pts").read_text()
    assert text.splitlines()[:3] == ["version: 1", "n_points: 5", "{"]
    assert text.splitlines()[-1] == "}"
    back, names = mio.read_landmarks(out)  # a directory means pts
    assert names == ["a", "b", "c"]  # sorted by file name
    np.testing.assert_array_equal(back, pts[[1, 0, 2]])


def test_pts_single_file_and_tolerant_reader(tmp_path: Path) -> None:
    pts = landmarks(1, 3)
    mio.write_landmarks(tmp_path / "one.pts", pts)
    back, names = mio.read_landmarks(tmp_path / "one.pts")
    np.testing.assert_array_equal(back, pts)
    assert names == ["one"]
    messy = tmp_path / "messy.pts"
    messy.write_bytes(
        b"version:   1\r\nn_points:  3 \r\n\r\n{\r\n  1.5\t2.5 \r\n3 4\r\n\r\n 5e1   -6 \r\n}\r\n"
    )
    back, _ = mio.read_pts(messy)
    np.testing.assert_array_equal(back[0], [[1.5, 2.5], [3.0, 4.0], [50.0, -6.0]])
    with pytest.raises(ValueError, match="one shape"):
        mio.write_pts(tmp_path / "two.pts", landmarks(2, 3))


def test_tps_reader_accepts_tpsdig_variants(tmp_path: Path) -> None:
    content = (
        "# a comment\r\n"
        "lm=3\r\n"
        "1 2\r\n"
        "\r\n"
        "3.5 4e2\r\n"
        "-5 6\r\n"
        "CURVES=2\r\n"
        "POINTS=2\r\n"
        "10 10\r\n"
        "11 11\r\n"
        "POINTS=1\r\n"
        "12 12\r\n"
        "IMAGE=fish1.jpg\r\n"
        "ID=7\r\n"
        "SCALE=0.5\r\n"
        "COMMENT=anything = goes\r\n"
        "\r\n"
        "LM=3\r\n"
        "0 0\r\n"
        "1 0\r\n"
        "0 1\r\n"
        "IMAGE=fish2.jpg\r\n"
        "ID=8\r\n"
        "SCALE=2\r\n"
    )
    path = tmp_path / "dig.TPS"
    path.write_bytes(content.encode())
    pts, names = mio.read_landmarks(path)
    assert names == ["fish1.jpg", "fish2.jpg"]
    np.testing.assert_array_equal(pts[0], [[1, 2], [3.5, 400], [-5, 6]])
    scaled, _ = mio.read_tps(path, apply_scale=True)
    np.testing.assert_array_equal(scaled[1], 2.0 * pts[1])
    np.testing.assert_array_equal(scaled[0], 0.5 * pts[0])


@pytest.mark.parametrize(
    ("content", "line", "msg"),
    [
        ("LM=2\n1 2\n3\n", 3, "expected 'x y'"),
        ("LM=2\n1 2\n3 x\n", 3, "expected a number"),
        ("LM=3\n1 2\n3 4\n", 1, "file ends"),
        ("LM=-1\n", 1, "non-negative"),
        ("LM3=1\n1 2 3\n", 1, "3-D"),
        ("1 2\n", 1, "KEY=value"),
        ("LM=1\n1 2\nLM=2\n1 2\n3 4\n", 3, "first specimen has 1"),
        ("LM=1\n1 2\nCURVES=1\n5 5\n", 4, "POINTS="),
        ("IMAGE=a\nLM=1\n1 2\n", 1, "before any LM="),
    ],
)
def test_tps_malformed_names_file_and_line(
    tmp_path: Path, content: str, line: int, msg: str
) -> None:
    path = tmp_path / "bad.tps"
    path.write_text(content)
    with pytest.raises(ValueError, match=msg) as info:
        mio.read_tps(path)
    assert f"{path}:{line}:" in str(info.value)


@pytest.mark.parametrize(
    ("content", "line", "msg"),
    [
        ("x,y\n", 1, "header"),
        ("shape,landmark,x,y\na,0,1,2\na,1,1\n", 3, "4 fields"),
        ("shape,landmark,x,y\na,0,1,2\na,one,1,2\n", 3, "integer"),
        ("shape,landmark,x,y\na,0,1,2\na,0,3,4\n", 3, "duplicate"),
        ("shape,landmark,x,y\na,0,nan,2\n", 2, "not finite"),
    ],
)
def test_csv_malformed_names_file_and_line(
    tmp_path: Path, content: str, line: int, msg: str
) -> None:
    path = tmp_path / "bad.csv"
    path.write_text(content)
    with pytest.raises(ValueError, match=msg) as info:
        mio.read_csv(path)
    assert f"{path}:{line}:" in str(info.value)


def test_csv_inconsistent_shapes(tmp_path: Path) -> None:
    path = tmp_path / "bad.csv"
    path.write_text("shape,landmark,x,y\na,0,1,2\na,1,1,2\nb,0,1,2\n")
    with pytest.raises(ValueError, match="shape 1 has 1 landmarks"):
        mio.read_csv(path)
    path.write_text("shape,landmark,x,y\na,0,1,2\na,2,1,2\n")
    with pytest.raises(ValueError, match=r"not 0\.\.1"):
        mio.read_csv(path)


def test_pts_malformed_names_file_and_line(tmp_path: Path) -> None:
    path = tmp_path / "bad.pts"
    path.write_text("version: 1\nn_points: 2\n{\n1 2\n3 4 5\n}\n")
    with pytest.raises(ValueError, match="expected 'x y'") as info:
        mio.read_pts(path)
    assert f"{path}:5:" in str(info.value)
    path.write_text("version: 1\nn_points: 3\n{\n1 2\n3 4\n}\n")
    with pytest.raises(ValueError, match="n_points: 3 but 2"):
        mio.read_pts(path)
    path.write_text("version: 1\nn_points: 1\n{\n1 2\n")
    with pytest.raises(ValueError, match="no '}'"):
        mio.read_pts(path)


def test_json_malformed(tmp_path: Path) -> None:
    path = tmp_path / "bad.json"
    path.write_text('{"shapes": [\n{"name": "a", "landmarks": [[1, 2]]},\n')
    with pytest.raises(ValueError, match="invalid JSON") as info:
        mio.read_json(path)
    assert str(path) in str(info.value)
    path.write_text(json.dumps({"shapes": [{"name": "a", "landmarks": [[1, "2"]]}]}))
    with pytest.raises(ValueError, match=r"shapes\[0\].landmarks\[0\]"):
        mio.read_json(path)


def test_writers_validate_input(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="finite"):
        mio.write_csv(tmp_path / "a.csv", np.full((1, 2, 2), np.inf))
    with pytest.raises(ValueError, match=r"\(S, L, 2\)"):
        mio.write_json(tmp_path / "a.json", np.zeros((2, 2)))
    with pytest.raises(ValueError, match="names"):
        mio.write_npz(tmp_path / "a.npz", np.zeros((2, 2, 2)), ["only one"])
    with pytest.raises(ValueError, match="infer"):
        mio.write_landmarks(tmp_path / "a.txt", np.zeros((1, 2, 2)))
    with pytest.raises(ValueError, match="fmt"):
        mio.write_landmarks(tmp_path / "a.csv", np.zeros((1, 2, 2)), fmt="xls")
    with pytest.raises(ValueError, match="duplicate"):
        mio.write_pts(tmp_path / "d", np.zeros((2, 2, 2)), ["a.png", "a.jpg"])
    assert sorted(p.name for p in tmp_path.iterdir()) == []


def test_atomic_write_failure_leaves_nothing(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def boom(fd: int) -> None:
        raise OSError("disk full")

    monkeypatch.setattr(os, "fsync", boom)
    with pytest.raises(OSError, match="disk full"):
        mio.write_landmarks(tmp_path / "a.csv", landmarks())
    assert list(tmp_path.iterdir()) == []


def test_atomic_write_failure_keeps_previous_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    path = tmp_path / "a.json"
    mio.write_landmarks(path, landmarks(1, 2))
    before = path.read_bytes()

    def boom(src: str, dst: str) -> None:
        raise OSError("replace failed")

    monkeypatch.setattr(os, "replace", boom)
    with pytest.raises(OSError, match="replace failed"):
        mio.write_landmarks(path, landmarks(5, 5))
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["a.json"]


def test_atomic_write_text_and_bytes(tmp_path: Path) -> None:
    mio.atomic_write(tmp_path / "t.txt", "h\u00e9\n")
    mio.atomic_write(tmp_path / "b.bin", b"\x00\x01")
    assert (tmp_path / "t.txt").read_bytes() == "h\u00e9\n".encode()
    assert (tmp_path / "b.bin").read_bytes() == b"\x00\x01"
    assert sorted(os.listdir(tmp_path)) == ["b.bin", "t.txt"]


def test_version_string() -> None:
    assert isinstance(mio.package_version(), str)
    assert mio.package_version()
