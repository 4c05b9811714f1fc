"""Input handling, file formats, warnings and messages, reprs: the conventions of the surface."""

from __future__ import annotations

import csv
import warnings
from pathlib import Path

import numpy as np
import pytest

import medialmark as mm
from medialmark import cli
from medialmark._api import fit_landmark_count
from medialmark._inputs import skipped_note

from .test_cli import run_main, write_outlines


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
    assert run_main(capsys, "demo", "--count", "3", "--no-plot", "--n-samples", "20",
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
    assert run_main(capsys, "landmark", str(src), "--out", str(tmp_path / "lm"))[0] == 0
    assert _numeric_cells(tmp_path / "lm" / "costs.csv") == 9
    assert _numeric_cells(tmp_path / "lm" / "landmarks.csv") > 0
    pairs = tmp_path / "pairs.csv"
    assert run_main(capsys, "match", str(paths[0]), str(paths[1]), "--out", str(pairs))[0] == 0
    assert _numeric_cells(pairs) > 0
    out = tmp_path / "model"
    code = run_main(capsys, "model", str(tmp_path / "lm" / "landmarks.csv"), "--no-plot",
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
    code, _, err = run_main(capsys, "match", str(missing), str(other))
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
    with pytest.warns(UserWarning, match="left out 1"):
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
    code, _, err = run_main(capsys, "match", str(tmp_path / "two.png"), str(tmp_path / "owt.png"))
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
    code, _, err = run_main(capsys, "model", str(p), "--out", str(tmp_path / "m"), "--no-plot")
    assert code == cli.EXIT_ERROR
    assert "--format" in err and "fmt=" not in err
    code, _, err = run_main(capsys, "model", str(p), "--format", "csv", "--no-plot",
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


# ------------------------------------------------------------------------------------------
# 3. a colour image file is refused like the same image as an array
# ------------------------------------------------------------------------------------------


def _colour_photo() -> np.ndarray:
    rgb = np.zeros((60, 80, 3), np.uint8)
    rgb[10:50, 20:60] = (200, 30, 30)
    rgb[:, :5] = (0, 0, 255)
    return rgb


@pytest.mark.parametrize(
    ("suffix", "mode"),
    [(".png", "RGB"), (".png", "P"), (".jpg", "RGB"), (".bmp", "RGB"), (".gif", "P"),
     (".tif", "RGB"), (".ppm", "RGB")],
)  # fmt: skip
def test_colour_image_file_is_refused_like_the_array(
    tmp_path: Path, suffix: str, mode: str
) -> None:
    image = pytest.importorskip("PIL.Image")
    rgb = _colour_photo()
    p = tmp_path / f"photo{suffix}"
    image.fromarray(rgb).convert(mode).save(p)
    with pytest.raises(ValueError, match="colour image"):
        mm.as_shape(rgb)
    with pytest.raises(ValueError, match=rf"^{p}: a colour image .*give a threshold"):
        mm.as_shape(p)
    with pytest.raises(mm.ImageReadError, match="colour image"):
        mm.Shape.from_mask(p)  # the rule is the core's, not only the high-level API's
    # an explicit threshold keeps the old reading: grey levels, thresholded
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # a palette's quantised stripe may be a second component
        shape = mm.as_shape(p, threshold=50)
    assert shape.area == pytest.approx(40 * 40, rel=0.1)


@pytest.mark.parametrize(("suffix", "mode"), [(".png", "RGBA"), (".tif", "RGBA")])
def test_opaque_rgba_photo_is_refused(tmp_path: Path, suffix: str, mode: str) -> None:
    """An alpha channel with every pixel opaque is no sprite: the colour photo is refused."""
    image = pytest.importorskip("PIL.Image")
    p = tmp_path / f"photo{suffix}"
    image.fromarray(_colour_photo()).convert(mode).save(p)
    with pytest.raises(
        mm.ImageReadError, match=rf"^{p}: a colour image \(RGBA, every pixel opaque"
    ):
        mm.as_shape(p)
    assert mm.as_shape(p, threshold=50).area == pytest.approx(40 * 40, rel=0.1)


@pytest.mark.parametrize(("suffix", "mode"), [(".png", "RGB"), (".png", "RGBA"), (".bmp", "RGB"),
                                              (".tif", "RGB"), (".ppm", "RGB")])  # fmt: skip
def test_mask_saved_as_rgb_is_a_mask(tmp_path: Path, suffix: str, mode: str) -> None:
    """Grey pixels in an RGB file (a mask saved by a tool that writes colour) are grey levels."""
    image = pytest.importorskip("PIL.Image")
    mask = np.zeros((60, 80), np.uint8)
    mask[10:50, 20:60] = 255
    p = tmp_path / f"mask{suffix}"
    image.fromarray(mask).convert(mode).save(p)
    assert mm.as_shape(p).area == pytest.approx(40 * 40, rel=0.1)


@pytest.mark.parametrize(
    ("suffix", "mode"),
    [(".png", "L"), (".png", "1"), (".png", "LA"), (".gif", "L"), (".bmp", "1"), (".bmp", "L"),
     (".tif", "L"), (".jpg", "L"), (".pgm", "L")],
)  # fmt: skip
def test_grey_and_grey_palette_images_are_masks(tmp_path: Path, suffix: str, mode: str) -> None:
    image = pytest.importorskip("PIL.Image")
    mask = np.zeros((60, 80), np.uint8)
    mask[10:50, 20:60] = 255
    p = tmp_path / f"mask{suffix}"
    image.fromarray(mask).convert(mode).save(p)
    assert mm.as_shape(p).area == pytest.approx(40 * 40, rel=0.1)


@pytest.mark.parametrize(("suffix", "mode"), [(".png", "RGBA"), (".png", "P"), (".gif", "P"),
                                              (".tif", "RGBA")])  # fmt: skip
def test_colour_sprite_with_transparency_is_a_mask(tmp_path: Path, suffix: str, mode: str) -> None:
    """Transparent pixels are the background (the core's rule), whatever the colours."""
    image = pytest.importorskip("PIL.Image")
    rgba = np.zeros((60, 80, 4), np.uint8)
    rgba[10:50, 20:60] = (200, 30, 30, 255)  # one colour: all of it is the object
    im = image.fromarray(rgba)
    p = tmp_path / f"sprite{suffix}"
    if mode == "P":
        pal = im.convert("RGB").quantize(2)
        pal.save(p, transparency=int(np.asarray(pal)[0, 0]))
    else:
        im.save(p)
    from medialmark import _image

    info = _image.image_info(p)
    assert info is not None and info.colour and info.alpha, info
    assert mm.as_shape(p).area == pytest.approx(40 * 40, rel=0.1)


def test_colour_image_cli_error_is_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    image = pytest.importorskip("PIL.Image")
    p = tmp_path / "photo.png"
    image.fromarray(_colour_photo()).save(p)
    code, _, err = run_main(capsys, "match", str(p), str(p))
    assert code == cli.EXIT_ERROR
    assert err.startswith(f"medialmark: error: {p}: a colour image") and err.count("\n") == 1
    assert "give --threshold" in err  # command-line words
    assert run_main(capsys, "match", str(p), str(p), "--threshold", "50")[0] == 0


def test_image_info_of_the_shared_data_is_grey() -> None:
    from medialmark import _image, datasets

    for name in ("mpeg7_ce1_partb", "kimia99_rotnorm"):
        if not datasets.available(name):
            pytest.skip(f"shared data set {name} not found (set MEDIALMARK_DATA)")
    files = [*datasets.mpeg7_paths()[::50], *datasets.kimia_paths()[::10]]
    infos = [_image.image_info(f) for f in files]
    assert all(i is not None and not i.colour for i in infos), infos


# ------------------------------------------------------------------------------------------
# 4. warnings: the kept component touches the border; a large share was dropped
# ------------------------------------------------------------------------------------------


def test_border_touching_component_warns(tmp_path: Path) -> None:
    image = pytest.importorskip("PIL.Image")
    mask = np.zeros((40, 50), np.uint8)
    mask[5:40, 10:50] = 255
    p = tmp_path / "edge.png"
    image.fromarray(mask).save(p)
    with pytest.warns(UserWarning, match=rf"^{p}: the shape touches the image border \(right, bot"):
        mm.as_shape(p)
    with pytest.warns(UserWarning, match=r"^mask: the shape touches the image border \(right"):
        mm.as_shape(mask > 0)
    inside = np.zeros((40, 50), bool)
    inside[1:39, 1:49] = True  # one pixel from every side: no warning
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        mm.as_shape(inside)


def test_large_dropped_share_warns(tmp_path: Path) -> None:
    image = pytest.importorskip("PIL.Image")
    mask = np.zeros((60, 60), np.uint8)
    mask[5:30, 5:30] = 255
    mask[40:55, 40:55] = 255  # 225 of 850 pixels: 26 %
    p = tmp_path / "two.png"
    image.fromarray(mask).save(p)
    with pytest.warns(UserWarning, match="dropped") as record:
        mm.as_shape(p)
    messages = [str(w.message) for w in record]
    assert any(m.startswith(f"{p}: the dropped components held 2") for m in messages), messages
    small = mask.copy()
    small[40:55, 40:55] = 0
    small[45:50, 45:50] = 255  # 25 of 650 pixels: only the ComponentWarning
    with pytest.warns(UserWarning, match="dropped") as record:
        mm.as_shape(small > 0)
    assert [str(w.message) for w in record] == [
        "mask: kept the largest foreground component and dropped 1 smaller one of 25 pixels"
    ]


# ------------------------------------------------------------------------------------------
# 5. folders, globs and single paths; skipped non-outline files; dropped inputs warn
# ------------------------------------------------------------------------------------------


def _folder_with_notes(folder: Path) -> list[Path]:
    paths = write_outlines(folder, 3)
    (folder / "notes.txt").write_text("hands drawn by the synthetic generator\nseed 0\n")
    (folder / "measurements.csv").write_text("name,length,width\nhand00,3.5,2\n")
    (folder / "README.md").write_text("not an input suffix: not read, but named\n")
    return paths


def test_folder_skips_files_that_are_not_outlines(tmp_path: Path) -> None:
    paths = _folder_with_notes(tmp_path / "in")
    found, bad, skipped = mm.expand_inputs(tmp_path / "in")
    assert found == paths and bad == []
    assert [p.name for p in skipped] == ["README.md", "measurements.csv", "notes.txt"]
    note = skipped_note(skipped)
    assert "2 files of the input folders that are not outlines" in note, note
    assert "1 file that is neither an image (" in note and note.endswith("README.md"), note
    # named explicitly, a bad outline file is an input that fails, not a skipped one
    found, bad, skipped = mm.expand_inputs([str(tmp_path / "in" / "notes.txt")])
    assert found == [tmp_path / "in" / "notes.txt"] and skipped == []
    found, bad, _ = mm.expand_inputs(str(tmp_path / "in" / "hand0[12].csv"))
    assert found == paths[1:]
    assert mm.expand_inputs(str(tmp_path / "none*"))[1] == [
        (str(tmp_path / "none*"), "no files match this pattern")
    ]


def test_landmark_accepts_a_folder_a_glob_and_warns_once_on_skipped(tmp_path: Path) -> None:
    paths = _folder_with_notes(tmp_path / "in")
    with pytest.warns(
        UserWarning,
        match=r"^skipped 2 files .*measurements\.csv, .*notes\.txt; and 1 file .*README",
    ):
        lm = mm.landmark(str(tmp_path / "in"))
    assert lm.sources == [str(p) for p in paths] and lm.failed == []
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        by_glob = mm.landmark(str(tmp_path / "in" / "hand*.csv"))
        by_path = mm.landmark(tmp_path / "in" / "hand*.csv")
    np.testing.assert_array_equal(by_glob.points, lm.points)
    np.testing.assert_array_equal(by_path.points, lm.points)
    with pytest.raises(mm.MedialmarkError, match="at least 2 usable shapes, got 1"):
        mm.landmark(str(paths[0]))


def test_cli_folder_notes_skipped_files_once(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    _folder_with_notes(tmp_path / "in")
    code, out, err = run_main(
        capsys, "landmark", str(tmp_path / "in"), "--out", str(tmp_path / "o")
    )
    assert code == cli.EXIT_OK, err
    assert err.count("\n") == 1 and err.startswith("medialmark: warning: skipped 2 files"), err
    assert "notes.txt" in err and "measurements.csv" in err and "README.md" in err
    assert "3 shapes" in out


def test_landmark_warns_when_it_leaves_inputs_out(hands: list[np.ndarray]) -> None:
    with pytest.warns(UserWarning, match=r"^landmark: left out 1 of 5 inputs: 4 \(") as record:
        lm = mm.landmark([*hands, np.zeros((3, 2))])
    assert len(record) == 1
    assert [n for n, _ in lm.failed] == ["4"]


# ------------------------------------------------------------------------------------------
# 6. n_landmarks / --landmarks instead of gamma
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("n", [60, 120])
def test_n_landmarks_gives_exactly_n(hands: list[np.ndarray], n: int) -> None:
    lm = mm.landmark(hands, n_landmarks=n)
    assert lm.n_landmarks == n, (lm.n_landmarks, lm.gamma)
    again = mm.landmark(hands, gamma=lm.gamma)
    assert abs(again.n_landmarks - n) <= 0.1 * n  # the gamma is the one closest to n
    np.testing.assert_array_equal(fit_landmark_count(again, n).points, lm.points)
    arc = mm.landmark(hands, n_landmarks=n, method="arclength")
    assert arc.n_landmarks == n


def test_n_landmarks_is_checked(hands: list[np.ndarray]) -> None:
    with pytest.raises(ValueError, match="not both"):
        mm.landmark(hands, gamma=0.3, n_landmarks=40)
    with pytest.raises(ValueError, match=">= 3"):
        mm.landmark(hands, n_landmarks=2)
    with pytest.raises(ValueError, match=r"n_landmarks 100000 is out of reach"):
        mm.landmark(hands, n_landmarks=100000)
    assert mm.landmark(hands, n_landmarks=5).n_landmarks == 5  # below gamma's reach: removal


def test_cli_landmarks_option(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    write_outlines(tmp_path / "in", 4)
    out = tmp_path / "o"
    code, _, err = run_main(capsys, "landmark", str(tmp_path / "in"), "--landmarks", "70",
                            "--out", str(out))  # fmt: skip
    assert code == 0, err
    pts, _ = mm.read_landmarks(out / "landmarks.npz")
    assert pts.shape[1] == 70
    with pytest.raises(SystemExit) as info:  # argparse's usage error
        cli.main(["landmark", str(tmp_path / "in"), "--landmarks", "70", "--gamma", "0.3",
                  "--out", str(out)])  # fmt: skip
    assert info.value.code == cli.EXIT_ERROR  # a usage error
    assert "not allowed with argument" in capsys.readouterr().err
    code, _, err = run_main(capsys, "landmark", str(tmp_path / "in"), "--landmarks", "100000",
                            "--out", str(out))  # fmt: skip
    assert code == 1 and err.startswith("medialmark: error: --landmarks 100000 is out of reach")


def _write_pgm(path: Path, mask: np.ndarray) -> Path:
    """A binary PGM of a uint8 image, written by hand (no imaging library needed)."""
    h, w = mask.shape
    path.write_bytes(f"P5 {w} {h} 255\n".encode() + mask.astype(np.uint8).tobytes())
    return path


def test_a_file_of_no_supported_kind_says_which_kinds_are_read(tmp_path: Path) -> None:
    doc = tmp_path / "notes.docx"
    doc.write_bytes(b"PK\x03\x04 a word document, not an image")
    with pytest.raises(
        mm.ImageReadError, match=r"notes\.docx: not a supported file: masks .*\.png"
    ):
        mm.as_shape(doc)
    # an image under another suffix is still read (the decoder knows it by its bytes)
    m = np.zeros((30, 30), dtype=np.uint8)
    m[8:22, 8:22] = 255
    pgm = _write_pgm(tmp_path / "square.pgm", m)
    renamed = tmp_path / "square.img"
    renamed.write_bytes(pgm.read_bytes())
    assert mm.as_shape(renamed).area == pytest.approx(mm.as_shape(pgm).area)


def test_an_empty_or_corrupt_image_file_is_named_first(tmp_path: Path) -> None:
    empty = tmp_path / "empty.png"
    empty.write_bytes(b"")
    with pytest.raises(
        mm.ImageReadError, match=r"empty\.png: not a readable image: the file is empty"
    ):
        mm.as_shape(empty)
    text = tmp_path / "text.png"
    text.write_text("hello")
    with pytest.raises(mm.ImageReadError, match=r"^.*text\.png: not a readable image: "):
        mm.as_shape(text)


def test_a_speck_warns(tmp_path: Path) -> None:
    from medialmark._inputs import SmallShapeWarning

    speck = np.zeros((40, 40), dtype=bool)
    speck[20, 20] = True
    with pytest.warns(SmallShapeWarning, match=r"^mask: the shape is a speck of 0\.\d+ px²"):
        mm.as_shape(speck)
    blob = np.zeros((40, 40), dtype=bool)
    blob[15:25, 15:25] = True
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        mm.as_shape(blob)


def test_folder_skips_notes_too_short_to_be_outlines(tmp_path: Path) -> None:
    # A word, a comment, a header and one row: they parse as numbers (or as nothing), but hold
    # fewer than 3 points, so they are notes of the folder, not inputs that fail.
    paths = write_outlines(tmp_path / "in", 3)
    (tmp_path / "in" / "word.txt").write_text("hands\n")
    (tmp_path / "in" / "comment.txt").write_text("# drawn by the generator\n")
    (tmp_path / "in" / "one_row.csv").write_text("x,y\n1.5,2\n")
    found, bad, skipped = mm.expand_inputs(tmp_path / "in")
    assert found == paths and bad == []
    assert sorted(p.name for p in skipped) == ["comment.txt", "one_row.csv", "word.txt"]
    # named explicitly, such a file is an input, and it fails as one
    with pytest.warns(UserWarning, match=r"^landmark: left out 1 of 4 inputs: .*polygon has 1"):
        lm = mm.landmark([*paths, tmp_path / "in" / "one_row.csv"])
    assert [n for n, _ in lm.failed] == [str(tmp_path / "in" / "one_row.csv")]


def test_mask_warnings_point_at_the_callers_line(tmp_path: Path) -> None:
    m = np.zeros((30, 30), dtype=np.uint8)
    m[0:20, 5:25] = 255  # touches the top border
    pgm = _write_pgm(tmp_path / "top.pgm", m)
    for x in (pgm, m):
        with pytest.warns(UserWarning, match="touches the image border") as record:
            mm.as_shape(x)
        assert record[0].filename == __file__, (x if isinstance(x, Path) else "array", record[0])


def test_folder_leaves_hidden_files_out_and_says_when_nothing_is_left(tmp_path: Path) -> None:
    paths = write_outlines(tmp_path / "in", 3)
    (tmp_path / "in" / "._hand00.csv").write_bytes(b"\x00\x05\x16\x07 a macOS resource fork")
    (tmp_path / "in" / ".DS_Store").write_bytes(b"\x00\x00\x00\x01Bud1")
    found, bad, skipped = mm.expand_inputs(tmp_path / "in")
    assert found == paths and bad == [] and skipped == []
    notes = tmp_path / "notes"
    notes.mkdir()
    (notes / "a.txt").write_text("hands\n")
    found, bad, skipped = mm.expand_inputs(notes)
    assert found == [] and [p.name for p in skipped] == ["a.txt"]
    assert bad == [(str(notes), "no usable image or outline file in this folder (all skipped)")]
    assert "at least 3 rows" in skipped_note(skipped)


def test_an_image_kind_the_build_cannot_decode_says_which_kinds_are_read(tmp_path: Path) -> None:
    # A WebP file (its magic bytes): the decoder knows the format but was built without it.
    webp = tmp_path / "leaf.webp"
    webp.write_bytes(b"RIFF\x1a\x00\x00\x00WEBPVP8 \x0e\x00\x00\x00" + bytes(14))
    with pytest.raises(mm.ImageReadError, match=r"leaf\.webp: not a supported file: masks"):
        mm.as_shape(webp)
