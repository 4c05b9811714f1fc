"""Tests of the ``medialmark`` command line: subprocesses of ``python -m medialmark`` (:func:`run`)
and in-process calls of ``cli.main`` (:func:`run_main`), including ``--method xie_heng``,
``--pose`` and ``--reflection``."""

from __future__ import annotations

import csv
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import medialmark as mm
from medialmark import cli, datasets
from medialmark.cli._match import _degrees

FORMATS = ("landmarks.csv", "landmarks.npz", "landmarks.json", "landmarks.tps", "pts")


def run(
    *args: str, cwd: Path | None = None, timeout: float = 300
) -> subprocess.CompletedProcess[str]:
    """``python -m medialmark *args`` in a subprocess (Agg backend), its output captured."""
    env = {**os.environ, "MPLBACKEND": "Agg"}
    return subprocess.run(
        [sys.executable, "-m", "medialmark", *args],
        capture_output=True,
        text=True,
        env=env,
        cwd=cwd,
        timeout=timeout,
    )


def assert_one_line_error(stderr: str) -> None:
    assert "Traceback" not in stderr
    errors = [ln for ln in stderr.splitlines() if ln.startswith("medialmark: error:")]
    assert errors, stderr


def run_main(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    """``cli.main(argv)`` in-process: (exit status, stdout, stderr)."""
    code = cli.main(list(argv))
    got = capsys.readouterr()
    return code, got.out, got.err


def write_outline(path: Path, points: np.ndarray) -> Path:
    np.savetxt(path, np.asarray(points), delimiter=",", header="x,y", comments="")
    return path


def write_outlines(folder: Path, count: int, seed: int = 0) -> list[Path]:
    folder.mkdir(parents=True, exist_ok=True)
    return [
        write_outline(folder / f"hand{i:02d}.csv", h)
        for i, h in enumerate(mm.synthetic.hands(count, seed=seed))
    ]


def read_all_formats(out: Path) -> tuple[np.ndarray, list[str] | None]:
    ref, names = mm.read_landmarks(out / "landmarks.npz")
    assert names is not None
    for f in FORMATS:
        pts, got = mm.read_landmarks(out / f)
        if f == "pts":  # one file per shape, read in file-name order
            assert got is not None
            stems = [Path(n).stem for n in names]
            assert sorted(got) == sorted(stems)
            pts = pts[[got.index(s) for s in stems]]
        else:
            assert got == names, f
        np.testing.assert_array_equal(pts, ref, err_msg=f)
    return ref, names


def read_costs(path: Path) -> tuple[list[str], np.ndarray]:
    with path.open(newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    header = rows[0][1:]
    costs = np.array([[float(v) for v in r[1:]] for r in rows[1:]])
    assert [r[0] for r in rows[1:]] == header
    return header, costs


def no_temp_files(out: Path) -> bool:
    return not [p for p in out.rglob("*") if p.name.endswith(".tmp")]


# --------------------------------------------------------------------------------------------


def test_help_and_version() -> None:
    r = run("--version")
    assert r.returncode == 0
    assert r.stdout.strip() == f"medialmark {mm.__version__}"
    r = run("--help")
    assert r.returncode == 0
    for cmd in ("landmark", "match", "model", "evaluate", "demo"):
        assert cmd in r.stdout
    for cmd in ("landmark", "match", "model", "evaluate", "demo"):
        r = run(cmd, "--help")
        assert r.returncode == 0, (cmd, r.stderr)
        assert r.stdout.startswith(f"usage: medialmark {cmd}")
    assert "2 some inputs failed" in " ".join(run("landmark", "--help").stdout.split())


def test_usage_error_and_missing_file(tmp_path: Path) -> None:
    r = run("landmark")
    assert r.returncode == 1  # a usage error is an error (2 is "some inputs failed")
    assert "Traceback" not in r.stderr and "error: the following arguments" in r.stderr
    r = run("match", "only-a.png")
    assert r.returncode == 1 and r.stderr.startswith("usage: medialmark match"), r.stderr
    r = run("match", str(tmp_path / "nope.png"), str(tmp_path / "nope2.png"))
    assert r.returncode == 1
    assert_one_line_error(r.stderr)
    assert "nope.png" in r.stderr


def test_landmark_model_match_on_outline_files(tmp_path: Path) -> None:
    paths = write_outlines(tmp_path / "in", 5)
    out = tmp_path / "out"
    r = run("landmark", str(tmp_path / "in"), "--out", str(out))
    assert r.returncode == 0, r.stderr
    pts, names = read_all_formats(out)
    assert pts.shape[0] == 5
    assert names == [p.name for p in paths]
    _, costs = read_costs(out / "costs.csv")
    assert costs.shape == (5, 5)
    assert np.all(np.abs(np.diag(costs)) < 1e-12)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["n_landmarks"] == pts.shape[1]
    assert summary["sources"] == [str(p) for p in paths]
    assert summary["failed"] == []
    assert 0 <= summary["reference"]["index"] < 5
    assert summary["parameters"]["method"] == "medial"
    assert summary["medialmark_version"]
    assert no_temp_files(out)

    mout = tmp_path / "model"
    r = run("model", str(out / "landmarks.tps"), "--out", str(mout), "--n-samples", "100")
    assert r.returncode == 0, r.stderr
    model = mm.ShapeModel.load(mout / "model.npz")
    assert model.n_landmarks == pts.shape[1]
    meas = json.loads((mout / "measures.json").read_text())
    assert set(meas["measures"]) >= {"compactness", "generalization", "specificity"}
    assert (mout / "measures.csv").read_text().startswith("M,compactness")
    for fig in ("modes.png", "measures.png"):
        assert (mout / fig).stat().st_size > 0

    corr = tmp_path / "pairs.csv"
    fig = tmp_path / "match.png"
    r = run("match", str(paths[0]), str(paths[1]), "--out", str(corr), "--plot", str(fig))
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("pairs: ")
    n_pairs = int(r.stdout.split()[1])
    with corr.open(newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    assert rows[0][:3] == ["pair", "index_a", "index_b"]
    assert len(rows) == n_pairs + 1
    assert fig.stat().st_size > 0


def test_corrupt_file_among_good_ones(tmp_path: Path) -> None:
    folder = tmp_path / "in"
    write_outlines(folder, 3)
    good_png = tmp_path / "good.png"
    mask = mm.synthetic.rasterize(np.asarray(mm.synthetic.hands(1, seed=5)[0]), 400, 400)
    from PIL import Image

    Image.fromarray(mask.astype(np.uint8) * 255).save(good_png)
    bad = folder / "broken.png"
    bad.write_bytes(good_png.read_bytes()[:60])  # truncated PNG
    out = tmp_path / "out"
    r = run("landmark", str(folder), "--out", str(out), "--plot")
    assert r.returncode == 2, r.stderr
    assert_one_line_error(r.stderr)
    assert any("broken.png" in ln for ln in r.stderr.splitlines() if "error" in ln)
    pts, _ = read_all_formats(out)
    assert pts.shape[0] == 3
    summary = json.loads((out / "summary.json").read_text())
    assert [Path(f["source"]).name for f in summary["failed"]] == ["broken.png"]
    assert summary["failed"][0]["message"]
    for fig in ("landmarks.png", "shapes.png", "match.png"):
        assert (out / fig).stat().st_size > 0
    assert no_temp_files(out)


def test_fewer_than_two_usable_is_exit_1(tmp_path: Path) -> None:
    folder = tmp_path / "in"
    write_outlines(folder, 1)
    (folder / "junk.csv").write_text("x,y\n1,2\nfoo,bar\n")
    out = tmp_path / "out"
    r = run("landmark", str(folder), "--out", str(out))
    assert r.returncode == 1
    assert_one_line_error(r.stderr)
    assert "junk.csv" in r.stderr
    assert not out.exists() or not (out / "landmarks.csv").exists()


def test_interrupted_run_leaves_no_partial_files(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    folder = tmp_path / "in"
    write_outlines(folder, 3)
    out = tmp_path / "out"
    out.mkdir()
    (out / "keep.txt").write_text("old")

    def interrupted(*args: object, **kwargs: object) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(mm.io, "write_tps", interrupted)  # after csv/npz/json were written
    rc = cli.main(["landmark", str(folder), "--out", str(out)])
    assert rc == cli.EXIT_INTERRUPTED
    assert sorted(p.name for p in out.iterdir()) == ["keep.txt"]
    assert no_temp_files(out)


def test_strict_stops_at_first_bad_input(tmp_path: Path) -> None:
    folder = tmp_path / "in"
    write_outlines(folder, 3)
    # (a .csv that is not an outline would be skipped from a folder listing, not failed)
    (folder / "hand00x.png").write_bytes(b"\x89PNG\r\n\x1a\n truncated")
    r = run("landmark", str(folder), "--out", str(tmp_path / "out"), "--strict")
    assert r.returncode == 1
    assert_one_line_error(r.stderr)
    assert "hand00x.png" in r.stderr


def test_evaluate_with_human_landmarks(tmp_path: Path) -> None:
    paths = write_outlines(tmp_path / "in", 6, seed=2)
    human = np.stack(
        [np.loadtxt(p, delimiter=",", skiprows=1)[::100][:12] for p in reversed(paths)]
    )
    names = [p.name for p in reversed(paths)]  # other order: matched by name
    mm.write_landmarks(tmp_path / "human.csv", human, names)
    out = tmp_path / "eval"
    r = run(
        "evaluate",
        str(tmp_path / "in"),
        "--out",
        str(out),
        "--human",
        str(tmp_path / "human.csv"),
        "--n-samples",
        "100",
        "--max-modes",
        "3",
    )
    assert r.returncode == 0, r.stderr
    doc = json.loads((out / "table1.json").read_text())
    assert set(doc["models"]) == {"medial", "xie_heng", "arclength", "human"}
    assert doc["models"]["human"]["n_landmarks"] == 12
    assert doc["models"]["medial"]["n_landmarks"] == doc["models"]["arclength"]["n_landmarks"]
    assert "unit centroid size" in doc["units"]
    md = (out / "table1.md").read_text()
    assert "| human landmarks | 12 |" in md
    figures = ("measures.png", "modes_medial.png", "modes_xie_heng.png", "modes_arclength.png")
    for fig in (*figures, "modes_human.png"):
        assert (out / fig).stat().st_size > 0
    assert no_temp_files(out)


def test_demo(tmp_path: Path) -> None:
    out = tmp_path / "demo"
    r = run("demo", "--out", str(out), "--count", "6", "--n-samples", "100")
    assert r.returncode == 0, r.stderr
    summary = json.loads((out / "summary.json").read_text())
    for fam in ("hand", "kidney"):
        assert (out / f"{fam}_gamma_samples.csv").exists()
        assert (out / f"{fam}_medial_axes.png").stat().st_size > 0
        pts, _ = read_all_formats(out / fam)
        assert pts.shape[0] == 6
        assert mm.ShapeModel.load(out / fam / "model.npz").n_landmarks == pts.shape[1]
        doc = json.loads((out / fam / "table1.json").read_text())
        assert set(doc["models"]) == {"medial", "xie_heng", "arclength"}
        for fig in ("landmarks.png", "match.png", "measures.png", "modes_medial.png"):
            assert (out / fam / fig).stat().st_size > 0
        assert summary["families"][fam]["n_landmarks"] == pts.shape[1]
    assert no_temp_files(out)


# --------------------------------------------------------------------------------------------
# --pose, --reflection and the paper's method (in-process)
# --------------------------------------------------------------------------------------------


def _rotated(points: np.ndarray, degrees: float) -> np.ndarray:
    t = np.radians(degrees)
    r = np.array([[np.cos(t), -np.sin(t)], [np.sin(t), np.cos(t)]])
    return np.asarray(points @ r.T)


@pytest.fixture(scope="module")
def hand() -> np.ndarray:
    return np.asarray(mm.synthetic.hands(1, seed=0)[0])


def _rotation_printed(out: str) -> float:
    found = re.search(r"rotation: (-?[0-9.]+) deg", out)
    assert found, out
    return float(found.group(1))


def _match(capsys: pytest.CaptureFixture[str], *args: str) -> str:
    code, out, err = run_main(capsys, "match", *args)
    assert code == cli.EXIT_OK, err
    return out


def test_match_prints_the_estimated_rotation(
    tmp_path: Path, hand: np.ndarray, capsys: pytest.CaptureFixture[str]
) -> None:
    a = write_outline(tmp_path / "a.csv", hand)
    b = write_outline(tmp_path / "b.csv", _rotated(hand, 120.0) + np.array([300.0, 50.0]))
    out = _match(capsys, str(a), str(b))
    # b is a turned by +120 degrees: turning it back is -120 (= 240).
    assert _rotation_printed(out) == pytest.approx(-120.0, abs=3.0)
    assert "mirrored" not in out
    fixed = _match(capsys, str(a), str(b), "--pose", "fixed")
    assert _rotation_printed(fixed) == 0.0
    # In the given pose the shape contexts of a turned copy disagree: a much dearer match.
    cost = float(re.search(r"cost: ([0-9.e+-]+)", out).group(1))  # type: ignore[union-attr]
    fixed_cost = float(re.search(r"cost: ([0-9.e+-]+)", fixed).group(1))  # type: ignore[union-attr]
    assert fixed_cost > 10 * max(cost, 1e-3)


def test_match_prints_the_pose_margin_and_warns_when_the_pose_is_unsure(
    tmp_path: Path, hand: np.ndarray, capsys: pytest.CaptureFixture[str]
) -> None:
    a = write_outline(tmp_path / "a.csv", hand)
    b = write_outline(tmp_path / "b.csv", _rotated(hand, 70.0))
    code, out, err = run_main(capsys, "match", str(a), str(b))
    assert code == cli.EXIT_OK and "pose unsure" not in err
    direct = mm.match(a, b)
    assert direct.pose_margin is not None and direct.energy is not None
    assert f"pose margin: {direct.pose_margin:.2f}" in out
    assert f"energy: {direct.energy:.4g}" in out
    # a four-armed star against itself turned by 90 degrees: every arm's pose fits as well
    t = np.linspace(0.0, 2.0 * np.pi, 720, endpoint=False)
    r = 100.0 * (1.0 + 0.35 * np.cos(4 * t))
    star = np.stack([r * np.cos(t), r * np.sin(t)], axis=1) + 300.0
    sa = write_outline(tmp_path / "s.csv", star)
    sb = write_outline(tmp_path / "t.csv", _rotated(star - 300.0, 90.0) + 300.0)
    code, out, err = run_main(capsys, "match", str(sa), str(sb))
    assert code == cli.EXIT_OK
    margin = mm.match(sa, sb).pose_margin
    assert margin is not None and margin < 1.25
    assert "medialmark: warning: pose unsure: pose margin" in err
    assert "--pose fixed" in err
    # a fixed pose has no margin to print
    code, out, err = run_main(capsys, "match", str(sa), str(sb), "--pose", "fixed")
    assert "pose margin" not in out and "pose unsure" not in err


def test_match_reflection_reports_a_mirror_image(
    tmp_path: Path, hand: np.ndarray, capsys: pytest.CaptureFixture[str]
) -> None:
    a = write_outline(tmp_path / "a.csv", hand)
    b = write_outline(tmp_path / "b.csv", _rotated(hand * [-1.0, 1.0], 40.0))
    assert "mirrored" in _match(capsys, str(a), str(b), "--reflection")
    assert "mirrored" not in _match(capsys, str(a), str(b))


def test_match_warns_when_b_is_a_mirror_image(
    tmp_path: Path, hand: np.ndarray, capsys: pytest.CaptureFixture[str]
) -> None:
    a = write_outline(tmp_path / "a.csv", hand)
    b = write_outline(tmp_path / "b.csv", _rotated(hand * [-1.0, 1.0], 40.0))
    code, out, err = run_main(capsys, "match", str(a), str(b))
    assert code == cli.EXIT_OK
    direct = mm.match(a, b, mirror_check=True)
    assert direct.mirror_margin is not None and direct.mirror_margin < 0.5
    assert f"mirror margin: {direct.mirror_margin:.2f}" in out
    assert "medialmark: warning: mirror image?" in err and "--reflection" in err
    # The check chooses nothing: the match is the one without it.
    plain = mm.match(a, b)
    assert plain.mirror_margin is None
    np.testing.assert_array_equal(plain.positions_b, direct.positions_b)
    # The same hand turned: no warning; with --reflection nothing to check.
    c = write_outline(tmp_path / "c.csv", _rotated(hand, 40.0))
    code, out, err = run_main(capsys, "match", str(a), str(c))
    assert "mirror margin: " in out and "mirror image?" not in err
    code, out, err = run_main(capsys, "match", str(a), str(b), "--reflection")
    assert "mirror margin" not in out and "mirror image?" not in err


def test_match_xie_heng_writes_pairs(
    tmp_path: Path, hand: np.ndarray, capsys: pytest.CaptureFixture[str]
) -> None:
    a = write_outline(tmp_path / "a.csv", hand)
    b = write_outline(tmp_path / "b.csv", np.asarray(mm.synthetic.hands(2, seed=3)[1]))
    pairs = tmp_path / "p.csv"
    out = _match(
        capsys, str(a), str(b), "--method", "xie_heng", "--pose", "fixed", "--out", str(pairs)
    )
    direct = mm.match(a, b, method="xie_heng", pose="fixed")
    assert f"pairs: {len(direct)} " in out
    assert _rotation_printed(out) == 0.0
    assert len(pairs.read_text().splitlines()) == len(direct) + 1


def test_landmark_records_pose_and_method(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    inputs = [str(p) for p in write_outlines(tmp_path / "in", 4, seed=2)]
    out = tmp_path / "fixed"
    code, _, err = run_main(
        capsys, "landmark", *inputs, "--out", str(out), "--pose", "fixed", "--method", "xie_heng"
    )
    assert code == cli.EXIT_OK, err
    params = json.loads((out / "summary.json").read_text())["parameters"]
    assert (params["method"], params["pose"], params["reflection"]) == ("xie_heng", "fixed", False)
    direct = mm.landmark(inputs, method="xie_heng", pose="fixed", progress=None)
    pts, _ = mm.read_landmarks(out / "landmarks.npz")
    np.testing.assert_allclose(pts, direct.points, atol=1e-9)

    out = tmp_path / "auto"
    code, _, err = run_main(capsys, "landmark", *inputs, "--out", str(out), "--reflection")
    assert code == cli.EXIT_OK, err
    params = json.loads((out / "summary.json").read_text())["parameters"]
    assert (params["method"], params["pose"], params["reflection"]) == ("medial", "auto", True)


@pytest.mark.parametrize("method", ["medial", "xie_heng"])
def test_landmark_count_sets_gamma_and_gives_exactly_n(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], method: str
) -> None:
    inputs = [str(p) for p in write_outlines(tmp_path / "in", 3, seed=4)]
    out = tmp_path / "lm"
    code, _, err = run_main(
        capsys, "landmark", *inputs, "--out", str(out), "--method", method, "--landmarks", "61"
    )
    assert code == cli.EXIT_OK, err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["parameters"]["samples"] is None  # a gamma, not a baseline sample count
    assert summary["parameters"]["gamma"] != pytest.approx(1 / 3)
    assert summary["n_landmarks"] == 61
    points, _ = read_all_formats(out)
    assert points.shape == (3, 61, 2)


def test_evaluate_pose_fixed_has_the_paper_row(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    inputs = [str(p) for p in write_outlines(tmp_path / "in", 5, seed=5)]
    out = tmp_path / "eval"
    argv = ["evaluate", *inputs, "--out", str(out), "--pose", "fixed", "--n-samples", "50"]
    code, stdout, err = run_main(capsys, *argv, "--max-modes", "2", "--no-plot")
    assert code == cli.EXIT_OK, err
    doc = json.loads((out / "table1.json").read_text())
    assert list(doc["models"]) == ["medial", "xie_heng", "arclength"]
    assert doc["parameters"]["pose"] == "fixed"
    assert doc["parameters"]["reflection"] is False
    assert "| Xie & Heng (paper) |" in stdout


def test_degrees_in_half_open_interval() -> None:
    for rad, deg in ((0.0, 0.0), (np.pi, 180.0), (-np.pi, 180.0), (4 * np.pi / 3, -120.0)):
        assert _degrees(rad) == pytest.approx(deg)
    assert str(_degrees(-0.0)) == "0.0"


def test_help_names_the_pose_options(capsys: pytest.CaptureFixture[str]) -> None:
    for cmd in ("landmark", "match", "evaluate"):
        with pytest.raises(SystemExit):
            cli.main([cmd, "--help"])
        text = capsys.readouterr().out
        assert "--pose {auto,fixed}" in text
        assert "--reflection" in text
    with pytest.raises(SystemExit):
        cli.main(["match", "--help"])
    assert "xie_heng" in capsys.readouterr().out


# --------------------------------------------------------------------------------------------
# shared data (skipped when absent)
# --------------------------------------------------------------------------------------------


def test_kimia_hands_end_to_end(tmp_path: Path) -> None:
    if not datasets.available("kimia99_rotnorm"):
        pytest.skip("kimia99_rotnorm not available (set MEDIALMARK_DATA)")
    files = datasets.kimia_paths(7)
    raw = files[0].parent
    out = tmp_path / "out"
    r = run("landmark", str(raw / "trainimage7_*.png"), "--out", str(out), "--plot")
    assert r.returncode == 0, r.stderr
    pts, names = read_all_formats(out)
    assert pts.shape[0] == len(files)
    assert names == [f.name for f in files]
    _, costs = read_costs(out / "costs.csv")
    assert costs.shape == (len(files), len(files))
    for fig in ("landmarks.png", "shapes.png", "match.png"):
        assert (out / fig).stat().st_size > 0


def test_mpeg7_hundred_masks(tmp_path: Path) -> None:
    if not datasets.available("mpeg7_ce1_partb"):
        pytest.skip("mpeg7_ce1_partb not available (set MEDIALMARK_DATA)")
    files = [
        p for c in ("apple", "bell", "Heart", "bottle", "Glas") for p in datasets.mpeg7_paths(c)
    ]
    assert len(files) == 100
    out = tmp_path / "out"
    r = run("landmark", *map(str, files), "--out", str(out))
    assert r.returncode == 0, r.stderr
    pts, names = read_all_formats(out)
    assert pts.shape[0] == 100
    assert names == [f.name for f in files]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["n_shapes"] == 100
    assert summary["failed"] == []


def test_model_of_a_file_without_reflected_flags_warns_of_mirror_images(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # landmark --reflection: a mirrored hand's landmarks run round it backwards. The npz keeps
    # the flag and the model mirrors the set back; a CSV cannot, and its model is warned about.
    folder = tmp_path / "in"
    folder.mkdir()
    for i, h in enumerate(mm.synthetic.hands(6, seed=2)):
        h = np.asarray(h) * ([-1.0, 1.0] if i == 4 else [1.0, 1.0])
        write_outline(folder / f"hand{i:02d}.csv", h)
    out = tmp_path / "out"
    code, _, err = run_main(capsys, "landmark", str(folder), "--out", str(out), "--reflection")
    assert code == cli.EXIT_OK, err
    code, _, err = run_main(
        capsys, "model", str(out / "landmarks.csv"), "--out", str(tmp_path / "m"), "--no-plot"
    )
    assert code == cli.EXIT_OK
    assert "1 of 6 landmark sets run round their shape the other way (sets 4)" in err, err
    code, _, err = run_main(
        capsys, "model", str(out / "landmarks.npz"), "--out", str(tmp_path / "n"), "--no-plot"
    )
    assert code == cli.EXIT_OK and "other way" not in err, err


def test_an_option_wrong_for_every_input_is_one_usage_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # The core names its parameter ("samples"); the user gave --contour-samples, wrong for every
    # file alike: one error line naming the option, not one per file.
    write_outlines(tmp_path / "in", 3)
    for option, value, want in (
        ("--contour-samples", "2", "medialmark: error: --contour-samples: must be at least 16"),
        ("--gamma", "-1", "medialmark: error: --gamma: must be in (0, 1), got -1"),
    ):
        code, _, err = run_main(
            capsys, "landmark", str(tmp_path / "in"), "--out", str(tmp_path / "o"), option, value
        )
        assert code == cli.EXIT_ERROR
        assert err.startswith(want) and err.count("\n") == 1, err
