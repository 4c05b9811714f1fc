"""The command line's ``--method xie_heng``, ``--pose`` and ``--reflection`` (in-process)."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

import medialmark as mm
from medialmark import cli
from medialmark.cli._match import _degrees


def _rotated(points: np.ndarray, degrees: float) -> np.ndarray:
    t = np.radians(degrees)
    r = np.array([[np.cos(t), -np.sin(t)], [np.sin(t), np.cos(t)]])
    return np.asarray(points @ r.T)


def _save(path: Path, points: np.ndarray) -> Path:
    np.savetxt(path, points, delimiter=",", header="x,y", comments="")
    return path


@pytest.fixture(autouse=True)
def _in_tmp(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)


@pytest.fixture(scope="module")
def hand() -> np.ndarray:
    return np.asarray(mm.synthetic.hands(1, seed=0)[0])


def _rotation_printed(out: str) -> float:
    found = re.search(r"rotation: (-?[0-9.]+) deg", out)
    assert found, out
    return float(found.group(1))


def _match(capsys: pytest.CaptureFixture[str], *args: str) -> str:
    assert cli.main(["match", *args]) == cli.EXIT_OK
    return capsys.readouterr().out


def test_match_prints_the_estimated_rotation(
    tmp_path: Path, hand: np.ndarray, capsys: pytest.CaptureFixture[str]
) -> None:
    a = _save(tmp_path / "a.csv", hand)
    b = _save(tmp_path / "b.csv", _rotated(hand, 120.0) + np.array([300.0, 50.0]))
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


def test_match_reflection_reports_a_mirror_image(
    tmp_path: Path, hand: np.ndarray, capsys: pytest.CaptureFixture[str]
) -> None:
    a = _save(tmp_path / "a.csv", hand)
    b = _save(tmp_path / "b.csv", _rotated(hand * [-1.0, 1.0], 40.0))
    assert "mirrored" in _match(capsys, str(a), str(b), "--reflection")
    assert "mirrored" not in _match(capsys, str(a), str(b))


def test_match_xie_heng_writes_pairs(
    tmp_path: Path, hand: np.ndarray, capsys: pytest.CaptureFixture[str]
) -> None:
    a = _save(tmp_path / "a.csv", hand)
    b = _save(tmp_path / "b.csv", np.asarray(mm.synthetic.hands(2, seed=3)[1]))
    out = _match(
        capsys, str(a), str(b), "--method", "xie_heng", "--pose", "fixed", "--out", "p.csv"
    )
    direct = mm.match(a, b, method="xie_heng", pose="fixed")
    assert f"pairs: {len(direct)} " in out
    assert _rotation_printed(out) == 0.0
    assert len(Path("p.csv").read_text().splitlines()) == len(direct) + 1


def test_landmark_records_pose_and_method(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    inputs = [
        str(_save(tmp_path / f"h{i}.csv", np.asarray(h)))
        for i, h in enumerate(mm.synthetic.hands(4, seed=2))
    ]
    out = tmp_path / "fixed"
    argv = ["landmark", *inputs, "--out", str(out), "--pose", "fixed", "--method", "xie_heng"]
    assert cli.main(argv) == cli.EXIT_OK
    params = json.loads((out / "summary.json").read_text())["parameters"]
    assert (params["method"], params["pose"], params["reflection"]) == ("xie_heng", "fixed", False)
    direct = mm.landmark(inputs, method="xie_heng", pose="fixed", progress=None)
    pts, _ = mm.read_landmarks(out / "landmarks.npz")
    np.testing.assert_allclose(pts, direct.points, atol=1e-9)

    out = tmp_path / "auto"
    assert cli.main(["landmark", *inputs, "--out", str(out), "--reflection"]) == cli.EXIT_OK
    params = json.loads((out / "summary.json").read_text())["parameters"]
    assert (params["method"], params["pose"], params["reflection"]) == ("medial", "auto", True)
    capsys.readouterr()


def test_landmark_count_sets_gamma_for_xie_heng(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    inputs = [
        str(_save(tmp_path / f"h{i}.csv", np.asarray(h)))
        for i, h in enumerate(mm.synthetic.hands(3, seed=4))
    ]
    out = tmp_path / "lm"
    argv = ["landmark", *inputs, "--out", str(out), "--method", "xie_heng", "--landmarks", "60"]
    assert cli.main(argv) == cli.EXIT_OK
    summary = json.loads((out / "summary.json").read_text())
    assert summary["parameters"]["samples"] is None  # a gamma, not a baseline sample count
    assert summary["parameters"]["gamma"] != pytest.approx(1 / 3)
    assert 50 <= summary["n_landmarks"] <= 75
    capsys.readouterr()


def test_evaluate_pose_fixed_has_the_paper_row(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    inputs = [
        str(_save(tmp_path / f"h{i}.csv", np.asarray(h)))
        for i, h in enumerate(mm.synthetic.hands(5, seed=5))
    ]
    out = tmp_path / "eval"
    argv = ["evaluate", *inputs, "--out", str(out), "--pose", "fixed", "--n-samples", "50"]
    assert cli.main([*argv, "--max-modes", "2", "--no-plot"]) == cli.EXIT_OK
    doc = json.loads((out / "table1.json").read_text())
    assert list(doc["models"]) == ["medial", "xie_heng", "arclength"]
    assert doc["parameters"]["pose"] == "fixed"
    assert doc["parameters"]["reflection"] is False
    assert "| Xie & Heng (paper) |" in capsys.readouterr().out


def test_degrees_in_half_open_interval() -> None:
    for rad, deg in ((0.0, 0.0), (np.pi, 180.0), (-np.pi, 180.0), (4 * np.pi / 3, -120.0)):
        assert _degrees(rad) == pytest.approx(deg)
    assert str(_degrees(-0.0)) == "0.0"


def test_help_names_the_new_options(capsys: pytest.CaptureFixture[str]) -> None:
    for cmd in ("landmark", "match", "evaluate"):
        with pytest.raises(SystemExit):
            cli.main([cmd, "--help"])
        text = capsys.readouterr().out
        assert "--pose {auto,fixed}" in text
        assert "--reflection" in text
    with pytest.raises(SystemExit):
        cli.main(["match", "--help"])
    assert "xie_heng" in capsys.readouterr().out
