"""Tests of issue 12: input handling, file formats, warnings and messages, reprs."""

from __future__ import annotations

import csv
import warnings
from pathlib import Path

import numpy as np
import pytest

import medialmark as mm
from medialmark import cli

from .test_cli import write_outlines


def _cli(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = cli.main(list(argv))
    got = capsys.readouterr()
    return code, got.out, got.err


def _numeric_cells(path: Path) -> int:
    """Read a CSV with the csv module; every cell that is not a name must be a plain float."""
    with path.open(newline="") as fh:
        rows = list(csv.reader(fh))
    assert len(rows) >= 2, path
    count = 0
    for row in rows[1:]:
        for cell in row:
            assert "np." not in cell and "(" not in cell, (path, cell)
            try:
                float(cell)
            except ValueError:
                continue  # a shape name
            count += 1
    return count


@pytest.fixture(scope="module")
def hands() -> list[np.ndarray]:
    return [np.asarray(h) for h in mm.synthetic.hands(4, seed=1)]


# ------------------------------------------------------------------------------------------
# 1. CSV writers write plain numbers
# ------------------------------------------------------------------------------------------


def test_every_csv_writer_writes_plain_numbers(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert np.__version__.split(".")[0] >= "2", "the bug shows only under numpy 2"
    assert _cli(capsys, "demo", "--count", "3", "--no-plot", "--n-samples", "20",
                "--out", str(tmp_path / "demo"))[0] == 0  # fmt: skip
    demo = tmp_path / "demo"
    for f in ("hand_gamma_samples.csv", "kidney_gamma_samples.csv"):
        with (demo / f).open(newline="") as fh:
            rows = list(csv.reader(fh))
        assert rows[0] == ["shape", "sample", "contour_index", "x", "y", "lfs"]
        for row in rows[1:]:
            int(row[1]), int(row[2])
            assert all(np.isfinite(float(v)) for v in row[3:]), row
    for f in ("hand/costs.csv", "hand/landmarks.csv"):
        assert _numeric_cells(demo / f) > 0
    src = tmp_path / "in"
    paths = write_outlines(src, 3)
    assert _cli(capsys, "landmark", str(src), "--out", str(tmp_path / "lm"))[0] == 0
    assert _numeric_cells(tmp_path / "lm" / "costs.csv") == 9
    assert _numeric_cells(tmp_path / "lm" / "landmarks.csv") > 0
    pairs = tmp_path / "pairs.csv"
    assert _cli(capsys, "match", str(paths[0]), str(paths[1]), "--out", str(pairs))[0] == 0
    assert _numeric_cells(pairs) > 0
    out = tmp_path / "model"
    code = _cli(capsys, "model", str(tmp_path / "lm" / "landmarks.csv"), "--no-plot",
                "--n-samples", "20", "--out", str(out))[0]  # fmt: skip
    assert code == 0
    assert _numeric_cells(out / "measures.csv") > 0
    # the library writer, fed numpy scalars' arrays
    mm.write_landmarks(tmp_path / "x.csv", np.arange(12, dtype=np.float32).reshape(2, 3, 2))
    assert _numeric_cells(tmp_path / "x.csv") == 6 * 4  # shape index, landmark, x, y


# ------------------------------------------------------------------------------------------
# 2. a missing file is named once
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["missing.png", "missing.csv", "missing"])
def test_match_missing_file_is_one_plain_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], name: str
) -> None:
    other = write_outlines(tmp_path, 1)[0]
    missing = tmp_path / name
    code, _, err = _cli(capsys, "match", str(missing), str(other))
    assert code == cli.EXIT_ERROR
    assert err == f"medialmark: error: {missing}: no such file\n"


def test_as_shape_missing_image_is_file_not_found(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError) as info:
        mm.as_shape(tmp_path / "none.png")
    assert info.value.filename == str(tmp_path / "none.png")


# ------------------------------------------------------------------------------------------
# 8. malformed files: ValueError with the file and the position
# ------------------------------------------------------------------------------------------


def test_json_nested_200000_levels_is_a_value_error(tmp_path: Path) -> None:
    p = tmp_path / "deep.json"
    p.write_text('{"shapes": ' + "[" * 200_000 + "]" * 200_000 + "}")
    with pytest.raises(ValueError, match=rf"^{p}:1: column \d+: JSON nested deeper"):
        mm.read_landmarks(p)


@pytest.mark.parametrize(
    ("name", "content", "where"),
    [
        ("bad.json", b'{"shapes": [\n  {"name": "a", }\n]}', r":2: column \d+: invalid JSON"),
        ("latin1.json", b'{"shapes": [\n{"name": "\xe9"}]}', r":2: not UTF-8"),
        ("bad.tps", b"LM=2\n1 2\n3 x\n", r":3: expected a number"),
        ("binary.tps", b"LM=1\n1 2\nIMAGE=\xff\xfe\n", r":3: not UTF-8"),
        ("bad.csv", b"shape,landmark,x,y\na,0,1,2\na,1,1\n", r":3: expected 4 fields"),
        ("binary.csv", b"shape,landmark,x,y\n\x89PNG\x00\xff\n", r":2: not UTF-8"),
        ("huge.csv", b'shape,landmark,x,y\n"' + b"a" * 200_000 + b'",0,1,2\n', r":2: malformed"),
    ],
)
def test_malformed_text_files_name_file_and_line(
    tmp_path: Path, name: str, content: bytes, where: str
) -> None:
    p = tmp_path / name
    p.write_bytes(content)
    with pytest.raises(ValueError, match="^" + str(p) + where):
        mm.read_landmarks(p)


def test_malformed_pts_names_file_and_line(tmp_path: Path) -> None:
    p = tmp_path / "a.pts"
    p.write_text("version: 1\nn_points: 2\n{\n1 2\n3 4 5\n}\n")
    with pytest.raises(ValueError, match=rf"^{p}:5: expected 'x y'"):
        mm.read_landmarks(p)
    p.write_bytes(b"version: 1\nn_points: 1\n{\n1 \xff\n}\n")
    with pytest.raises(ValueError, match=rf"^{p}:4: not UTF-8"):
        mm.read_landmarks(p)


def test_malformed_npz_names_file_and_member(tmp_path: Path) -> None:
    good = tmp_path / "good.npz"
    mm.write_landmarks(good, np.zeros((2, 3, 2)))
    truncated = tmp_path / "truncated.npz"
    truncated.write_bytes(good.read_bytes()[:40])
    text = tmp_path / "text.npz"
    text.write_text("not an archive\n")
    single = tmp_path / "single.npz"
    with single.open("wb") as fh:
        np.save(fh, np.zeros((2, 3, 2)))
    wrong_shape = tmp_path / "wrong_shape.npz"
    np.savez(wrong_shape, points=np.zeros((2, 3)))
    objects = tmp_path / "objects.npz"
    np.savez(objects, points=np.array([None, 1], dtype=object))
    for p, where in [
        (truncated, ""),
        (text, ""),
        (single, ": a single .npy"),
        (wrong_shape, r": .*\(S, L, 2\)"),
        (objects, r"\['points'\]: "),
    ]:
        with pytest.raises(ValueError, match="^" + str(p) + where):
            mm.read_landmarks(p)


# ------------------------------------------------------------------------------------------
# 9. write_landmarks takes a Landmarks; short reprs
# ------------------------------------------------------------------------------------------


def test_write_landmarks_accepts_landmarks(tmp_path: Path, hands: list[np.ndarray]) -> None:
    paths = write_outlines(tmp_path / "in", 3)
    lm = mm.landmark(paths)
    for f in ("a.csv", "a.json", "a.tps", "a.npz"):
        mm.write_landmarks(tmp_path / f, lm)
        pts, names = mm.read_landmarks(tmp_path / f)
        np.testing.assert_array_equal(pts, lm.points)
        assert names == [str(p) for p in paths]
    mm.write_landmarks(tmp_path / "pts", lm, fmt="pts")
    assert sorted(f.name for f in (tmp_path / "pts").iterdir()) == [
        "hand00.pts",
        "hand01.pts",
        "hand02.pts",
    ]
    mm.write_landmarks(tmp_path / "b.csv", lm, names=["x", "y", "z"])
    assert mm.read_landmarks(tmp_path / "b.csv")[1] == ["x", "y", "z"]


def test_short_reprs(hands: list[np.ndarray]) -> None:
    lm = mm.landmark([*hands, np.zeros((3, 2))])
    assert len(lm.failed) == 1
    text = repr(lm)
    assert "\n" not in text and len(text) < 200
    assert text == (
        f"Landmarks(4 shapes × {lm.n_landmarks} landmarks, reference {lm.reference}, "
        "method='medial', 1 failed)"
    )
    model = mm.ShapeModel.fit(lm.points)
    assert repr(model).startswith(f"ShapeModel(4 shapes × {lm.n_landmarks} landmarks, 3 modes")
    assert "\n" not in repr(model)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        slid = mm.slide_semilandmarks(lm, max_iter=2)
    assert repr(slid).startswith(
        f"Sliding(4 shapes × {lm.n_landmarks} landmarks, criterion='procrustes', 2 iterations"
    )
    assert "\n" not in repr(slid)


# ------------------------------------------------------------------------------------------
# 10. one warning format; command-line words; the unconverged sliding warns
# ------------------------------------------------------------------------------------------


def test_match_warning_uses_the_cli_format(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    png = pytest.importorskip("PIL.Image")
    mask = np.zeros((60, 60), np.uint8)
    mask[10:30, 10:30] = 255
    mask[40:50, 40:50] = 255
    png.fromarray(mask).save(tmp_path / "two.png")
    png.fromarray(mask[:, ::-1].copy()).save(tmp_path / "owt.png")
    code, _, err = _cli(capsys, "match", str(tmp_path / "two.png"), str(tmp_path / "owt.png"))
    assert code == 0
    lines = err.splitlines()
    assert lines, err
    assert all(ln.startswith("medialmark: warning: ") for ln in lines), err
    assert any(str(tmp_path / "two.png") in ln and "dropped" in ln for ln in lines)
    assert "UserWarning" not in err


def test_model_unknown_suffix_says_format_option(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    p = tmp_path / "landmarks.dat"
    mm.write_landmarks(p, np.random.default_rng(0).normal(size=(4, 5, 2)), fmt="csv")
    code, _, err = _cli(capsys, "model", str(p), "--out", str(tmp_path / "m"), "--no-plot")
    assert code == cli.EXIT_ERROR
    assert "--format" in err and "fmt=" not in err
    code, _, err = _cli(capsys, "model", str(p), "--format", "csv", "--no-plot",
                        "--n-samples", "10", "--out", str(tmp_path / "m"))  # fmt: skip
    assert code == 0, err


def test_slide_warns_when_it_stops_unconverged(hands: list[np.ndarray]) -> None:
    lm = mm.landmark(hands)
    with pytest.warns(UserWarning, match=r"^slide_semilandmarks: stopped unconverged.*max_iter=2"):
        slid = mm.slide_semilandmarks(lm, max_iter=2)
    assert not slid.converged
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        same = mm.slide_semilandmarks(lm, max_iter=0)  # no sliding asked: nothing to warn about
        done = mm.slide_semilandmarks(lm, max_iter=500, tol=0.5)
    assert same.iterations == 0 and done.converged


def test_good_npz_still_reads(tmp_path: Path) -> None:
    p = tmp_path / "ok.npz"
    mm.write_landmarks(p, np.ones((2, 3, 2)), names=["a", "b"])
    pts, names = mm.read_landmarks(p)
    assert names == ["a", "b"] and pts.shape == (2, 3, 2)
