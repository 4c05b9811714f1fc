"""Tests of the ``medialmark`` command line (subprocesses of ``python -m medialmark``)."""

from __future__ import annotations

import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import medialmark as mm
from medialmark import cli, datasets

FORMATS = ("landmarks.csv", "landmarks.npz", "landmarks.json", "landmarks.tps", "pts")


def run(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "MPLBACKEND": "Agg"}
    return subprocess.run(
        [sys.executable, "-m", "medialmark", *args],
        capture_output=True,
        text=True,
        env=env,
        cwd=cwd,
        timeout=300,
    )


def assert_one_line_error(stderr: str) -> None:
    assert "Traceback" not in stderr
    errors = [ln for ln in stderr.splitlines() if ln.startswith("medialmark: error:")]
    assert errors, stderr


def write_outlines(folder: Path, count: int, seed: int = 0) -> list[Path]:
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for i, h in enumerate(mm.synthetic.hands(count, seed=seed)):
        p = folder / f"hand{i:02d}.csv"
        np.savetxt(p, np.asarray(h), delimiter=",", header="x,y", comments="")
        paths.append(p)
    return paths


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
    assert r.returncode == 2  # argparse usage error
    assert "Traceback" not in r.stderr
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
