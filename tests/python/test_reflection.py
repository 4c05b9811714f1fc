"""Mirror images in a group (``reflection=True``): their landmarks run round them backwards,
which the quality flags must expect, and a model must mirror their sets back (the flags are kept
by the ``npz`` and ``json`` files, and ``medialmark model`` reads them)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import medialmark as mm
from medialmark.io import read_reflected, write_json, write_npz
from medialmark.model import unreflect
from medialmark.quality import assess

from .test_cli import run_main

MIRRORED = (1, 4)  # the members of the group below that are mirror images of hands 1 and 4


def mirror(poly: np.ndarray) -> np.ndarray:
    """The outline mirrored (x -> -x) and moved, traversed so that it stays counter-clockwise."""
    return (poly * np.array([-1.0, 1.0]) + np.array([500.0, 30.0]))[::-1]


@pytest.fixture(scope="module")
def group() -> tuple[list[np.ndarray], mm.Landmarks]:
    """Eight hands, then mirror images of two of them, landmarked with reflection=True."""
    hands = mm.synthetic.hands(8, seed=5)
    polys = [*hands, *(mirror(hands[k]) for k in MIRRORED)]
    return polys, mm.landmark(polys, reflection=True, progress=None)


def test_mirror_images_are_found_and_get_the_mirrored_landmarks(group):
    polys, lm = group
    n = len(polys)
    assert lm.reference < 8  # one of the hands as given: the two copies are its mirrors' only
    want = np.zeros(n, dtype=bool)
    want[8:] = True
    np.testing.assert_array_equal(lm.reflected, want)
    size = np.sqrt(np.mean([s.area for s in lm.shapes]))
    for copy, k in enumerate(MIRRORED, start=8):
        # The copy's landmarks are the original's, mirrored: the same places on the hand.
        expected = lm.points[k] * np.array([-1.0, 1.0]) + np.array([500.0, 30.0])
        err = np.linalg.norm(lm.points[copy] - expected, axis=1)
        assert np.median(err) / size < 0.01, (copy, np.median(err) / size)


def test_quality_expects_a_mirror_image_to_run_backwards(group):
    _, lm = group
    q = lm.quality
    assert not q.flag_order.any(), q.order_breaks
    np.testing.assert_array_equal(q.reflected, lm.reflected)
    assert set(q.winding[lm.reflected].tolist()) == {-1}
    assert set(q.winding[~lm.reflected].tolist()) == {1}
    # Without the flags, the same landmarks read as reversed: every landmark out of order.
    plain = assess([s.contour for s in lm.shapes], lm.points, reference=lm.reference)
    assert plain.flag_order[8:].all() and not plain.flag_order[:8].any()
    assert {r["reflected"] for r in q.to_dict()["shapes"][8:]} == {True}


def test_assess_reflected_on_a_circle():
    t = np.linspace(0, 2 * np.pi, 200, endpoint=False)
    circle = np.c_[np.cos(t), np.sin(t)]
    u = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    good = np.c_[np.cos(u), np.sin(u)]
    q = assess([circle] * 3, np.stack([good, good[::-1], good]), reflected=[False, True, True])
    assert q.flagged.tolist() == [False, False, True]
    assert q.winding.tolist() == [1, -1, -11]
    assert q.reasons(2) == ["12 order breaks"]
    with pytest.raises(ValueError, match="reflected"):
        assess([circle] * 3, np.stack([good] * 3), reflected=[True, False])


def test_a_model_mirrors_the_mirror_images_back(group):
    _, lm = group
    raw = mm.ShapeModel.fit(lm.points)
    back = mm.ShapeModel.fit(unreflect(lm.points, lm.reflected))
    hands_only = mm.ShapeModel.fit(lm.points[:8])
    # Raw, the mirror is the first mode; mirrored back, the copies add no new variation.
    assert raw.explained_variance_ratio[0] > 0.5
    assert back.total_variance < 0.3 * raw.total_variance
    assert back.total_variance < 1.5 * hands_only.total_variance
    np.testing.assert_array_equal(unreflect(lm.points, None), lm.points)
    with pytest.raises(ValueError, match="reflected"):
        unreflect(lm.points, [True])


def test_npz_and_json_keep_the_flags(tmp_path: Path, group):
    _, lm = group
    for name in ("lm.npz", "lm.json"):
        mm.write_landmarks(tmp_path / name, lm)
        np.testing.assert_array_equal(read_reflected(tmp_path / name), lm.reflected)
        pts, _ = mm.read_landmarks(tmp_path / name)
        np.testing.assert_array_equal(pts, lm.points)
    mm.write_landmarks(tmp_path / "lm.csv", lm)
    assert read_reflected(tmp_path / "lm.csv") is None
    # No flag set: nothing is written, nothing read.
    write_npz(tmp_path / "plain.npz", lm.points, reflected=np.zeros(lm.n_shapes, dtype=bool))
    write_json(tmp_path / "plain.json", lm.points)
    assert read_reflected(tmp_path / "plain.npz") is None
    assert read_reflected(tmp_path / "plain.json") is None
    assert "reflected" not in (tmp_path / "plain.json").read_text()
    with pytest.raises(ValueError, match="reflected"):
        write_npz(tmp_path / "bad.npz", lm.points, reflected=[True])
    doc = json.loads((tmp_path / "lm.json").read_text())
    doc["shapes"][0]["reflected"] = "yes"
    (tmp_path / "bad.json").write_text(json.dumps(doc))
    with pytest.raises(ValueError, match=r"shapes\[0\]\.reflected"):
        read_reflected(tmp_path / "bad.json")


def test_the_commands_keep_and_use_the_flags(tmp_path: Path, capsys, group):
    polys, lm = group
    files = []
    for k, p in enumerate(polys):
        f = tmp_path / "in" / f"hand{k:02d}.csv"
        f.parent.mkdir(exist_ok=True)
        np.savetxt(f, p, delimiter=",", header="x,y", comments="")
        files.append(str(f))
    out = tmp_path / "lm"
    code, _, err = run_main(capsys, "landmark", *files, "--out", str(out), "--reflection")
    assert code == 0, err
    assert "order break" not in err
    summary = json.loads((out / "summary.json").read_text())
    assert [r["reflected"] for r in summary["quality"]["shapes"]] == lm.reflected.tolist()
    np.testing.assert_array_equal(read_reflected(out / "landmarks.npz"), lm.reflected)
    model_out = tmp_path / "m"
    code, text, err = run_main(
        capsys, "model", str(out / "landmarks.npz"), "--out", str(model_out), "--no-plot"
    )
    assert code == 0, err
    assert "2 mirror images mirrored back" in text
    measures = json.loads((model_out / "measures.json").read_text())
    assert measures["mirrored_back"] == [8, 9]
    assert measures["total_variance"] == pytest.approx(
        mm.ShapeModel.fit(unreflect(lm.points, lm.reflected)).total_variance, rel=1e-9
    )


def test_table1_models_mirror_the_mirror_images_back(group):
    from medialmark.evaluate import compare_models

    polys, lm = group
    table = compare_models(polys, reflection=True, n_samples=50, max_modes=3)
    med = table.results["medial"]
    np.testing.assert_array_equal(med.reflected, lm.reflected)
    np.testing.assert_array_equal(med.points, lm.points)  # in each shape's own coordinates
    want = mm.ShapeModel.fit(unreflect(lm.points, lm.reflected)).total_variance
    assert med.total_variance == pytest.approx(want, rel=1e-9)
    # The paper's method runs in the fixed pose without reflection: nothing mirrored back.
    assert (
        table.results["xie_heng"].reflected is None or not table.results["xie_heng"].reflected.any()
    )


def test_without_reflection_a_mirror_image_is_flagged(group):
    polys, _ = group
    lm = mm.landmark(polys, progress=None)
    q = lm.quality
    want = np.zeros(len(polys), dtype=bool)
    want[8:] = True
    np.testing.assert_array_equal(q.flag_mirror, want)
    inv = 1.0 / lm.mirror_margins
    assert np.all(inv[8:] > 2.0) and np.nanmax(inv[:8]) < 1.0, inv
    assert np.isnan(lm.mirror_margins[lm.reference])
    assert all("mirror image?" in " ".join(q.reasons(k)) for k in (8, 9))
    assert any("reflection=True" in a for a in q.advice)
    assert q.to_dict()["shapes"][8]["mirror_margin"] == pytest.approx(
        lm.mirror_margins[8], abs=1e-4
    )
    # With reflection the copies are matched as mirror images: nothing to check, nothing flagged.
    assert np.all(np.isnan(group[1].mirror_margins)) and not group[1].quality.flag_mirror.any()
    fixed = mm.landmark(polys, pose="fixed", progress=None)
    assert np.all(np.isnan(fixed.mirror_margins))


def test_assess_mirror_margins():
    t = np.linspace(0, 2 * np.pi, 200, endpoint=False)
    circle = np.c_[np.cos(t), np.sin(t)]
    u = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    pts = np.stack([np.c_[np.cos(u), np.sin(u)]] * 4)
    margins = [0.1, 0.49, 0.51, np.nan]
    q = assess([circle] * 4, pts, mirror_margins=margins)
    assert q.flag_mirror.tolist() == [True, True, False, False]
    assert q.advice == [
        "2 shapes look like mirror images of the reference: if the group mixes left and "
        "right, landmark it with reflection=True (--reflection)"
    ]
    with_reference = assess([circle] * 4, pts, mirror_margins=margins, reference=0)
    assert with_reference.flag_mirror.tolist() == [False, True, False, False]
    assert not assess(
        [circle] * 4, pts, mirror_margins=margins, mirror_margin_min=0.05
    ).flagged.any()
    with pytest.raises(ValueError, match="mirror_margins"):
        assess([circle] * 4, pts, mirror_margins=[0.1])
    # A shape that registers with the reference far better than the group (an exact mirror
    # copy of a mirror-symmetric reference) is matched right either way: not flagged.
    pts8 = np.concatenate([pts, pts])
    energies = [0.02, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.5]
    low = [0.1] + [np.nan] * 6 + [0.1]
    q = assess([circle] * 8, pts8, mirror_margins=low, energies=energies)
    assert q.flag_mirror.tolist() == [False] * 7 + [True]
    q = assess([circle] * 8, pts8, mirror_margins=low, energies=energies, mirror_min_energy_ratio=0)
    assert q.flag_mirror.tolist() == [True] + [False] * 6 + [True]


def test_a_turned_mirror_image_is_confirmed_by_the_pose_consensus(group):
    """A mirror image also turned by 90 degrees in a pre-aligned group: the consensus re-matches
    it near the group's rotation (mirrored again), finds it fits far worse there, and leaves it
    as matched, unflagged; its landmarks are the original's mirrored and turned."""
    polys, lm = group
    t = np.radians(90.0)
    turn = np.array([[np.cos(t), -np.sin(t)], [np.sin(t), np.cos(t)]])
    turned = polys[9] @ turn.T
    with_turned = mm.landmark([*polys[:9], turned], reflection=True, progress=None)
    assert with_turned.reflected[9]
    assert with_turned.consensus_ratios[9] > 3.0, with_turned.consensus_ratios
    q = with_turned.quality
    assert not q.flagged[9], q.reasons(9)
    expected = lm.points[9] @ turn.T
    size = np.sqrt(with_turned.shapes[9].area)
    err = np.linalg.norm(with_turned.points[9] - expected, axis=1)
    assert np.median(err) / size < 0.01
