"""Per-shape quality flags (``medialmark.quality``): crafted failures must be flagged, clean
groups must not; the figure of every shape and the command line's warnings and summary."""

from __future__ import annotations

import inspect
import json
from pathlib import Path

import numpy as np
import pytest

import medialmark as mm
from medialmark.quality import Quality, assess, contour_fractions

from .test_cli import run as run_cli

L = 60


def point_at(contour: np.ndarray, fractions: np.ndarray) -> np.ndarray:
    """Points at the given fractions of the perimeter along ``contour``."""
    closed = np.vstack([contour, contour[:1]])
    seg = np.linalg.norm(np.diff(closed, axis=0), axis=1)
    cum = np.concatenate([[0.0], np.cumsum(seg)]) / np.sum(seg)
    f = np.mod(fractions, 1.0)
    return np.c_[np.interp(f, cum, closed[:, 0]), np.interp(f, cum, closed[:, 1])]


def even(contour: np.ndarray, n: int = L, offset: float = 0.0) -> np.ndarray:
    return point_at(contour, offset + np.arange(n) / n)


@pytest.fixture(scope="module")
def hands() -> list[mm.Shape]:
    return [mm.Shape.from_points(h) for h in mm.synthetic.hands(10, seed=3)]


def transfer_costs(shapes: list[mm.Shape], reference: int, **options: str) -> np.ndarray:
    """Mean chi-squared per pair of the reference -> shape medial match (0 on the reference)."""
    out = np.zeros(len(shapes))
    for k, s in enumerate(shapes):
        if k != reference:
            out[k] = float(np.mean(mm.match(shapes[reference], s, **options).pair_costs))
    return out


def middle_finger(shape: mm.Shape) -> tuple[float, float, float]:
    """Contour fractions (valley before, valley after, next fingertip) of the highest finger."""
    c = shape.contour
    f = contour_fractions(c, c)
    tip = float(f[np.argmin(c[:, 1])])  # fingers point towards smaller y
    ends = []
    for tangents in shape.medial_axis.tangents:  # the middle of each ending's stretch
        a, b = contour_fractions(c, tangents)
        ends.append((a + (np.mod(b - a + 0.5, 1.0) - 0.5) / 2) % 1.0)
    ends = np.sort(ends)
    # fingertips are the endings near the top; the nearest ones on either side of the tip
    rel = np.mod(ends - tip + 0.5, 1.0) - 0.5
    before = tip + float(np.max(rel[rel < -0.02]))
    after = tip + float(np.min(rel[rel > 0.02]))

    def valley(a: float, b: float) -> float:
        idx = np.flatnonzero(np.mod(f - a, 1.0) < np.mod(b - a, 1.0))
        return float(f[idx[np.argmax(c[idx, 1])]])

    return valley(before, tip), valley(tip, after), after % 1.0


def clean_points(shapes: list[mm.Shape]) -> np.ndarray:
    return np.stack([even(s.contour) for s in shapes])


def test_contour_fractions_use_arc_length() -> None:
    # unevenly spaced vertices: the fraction is by arc length, not by vertex index
    square = np.array([[0, 0], [1, 0], [1, 0.5], [1, 1], [0, 1]], dtype=float)
    got = contour_fractions(square, [[0.5, 0.0], [1.0, 0.25], [0.0, 0.5]])
    np.testing.assert_allclose(got, [0.125, 0.3125, 0.875], atol=1e-12)


def test_clean_group_has_no_flags(hands: list[mm.Shape]) -> None:
    costs = transfer_costs(hands, 0)
    q = assess(
        [s.contour for s in hands],
        clean_points(hands),
        fallback=np.zeros(len(hands), dtype=bool),
        transfer_costs=costs,
        reference=0,
    )
    assert not q.flagged.any(), [q.reasons(k) for k in range(q.n_shapes)]
    np.testing.assert_allclose(q.max_gap, 100.0 / L, rtol=0.02)
    assert (q.order_breaks == 0).all()
    assert (q.winding == 1).all()
    assert np.isnan(q.cost_score[0])
    assert np.isfinite(q.cost_score[1:]).all()
    assert q.flagged_indices == []


def test_a_skipped_finger_is_a_gap(hands: list[mm.Shape]) -> None:
    pts = clean_points(hands)
    bad = 4
    c = hands[bad].contour
    va, vb, next_tip = middle_finger(hands[bad])
    f = contour_fractions(c, pts[bad])
    on_finger = np.flatnonzero(np.mod(f - va, 1.0) < np.mod(vb - va, 1.0))
    assert 4 <= len(on_finger) <= L // 4  # a finger, not the hand
    # the finger's landmarks and those of the neighbouring finger's near side, in order,
    # squeezed together onto that side: the finger itself has none left
    span = np.mod(next_tip - vb, 1.0)
    moved = np.flatnonzero(np.mod(f - va, 1.0) < np.mod(next_tip - va, 1.0))
    moved = moved[np.argsort(np.mod(f[moved] - va, 1.0))]  # along the contour from va
    pts[bad, moved] = point_at(c, vb + span * (np.arange(len(moved)) + 0.5) / len(moved))
    q = assess([s.contour for s in hands], pts, reference=0)
    assert q.flagged.tolist() == [k == bad for k in range(len(hands))]
    assert q.flag_gap[bad] and not q.flag_order[bad]
    assert q.max_gap[bad] > 2.5 * q.gap_baseline
    (reason,) = q.reasons(bad)
    assert reason.startswith("gap ") and reason.endswith(" % of perimeter")
    # the thresholds are the keyword arguments
    relaxed = assess([s.contour for s in hands], pts, reference=0, gap_ratio=50.0)
    assert not relaxed.flagged.any()


def test_b_reversed_and_folded_sequences_are_order_breaks(hands: list[mm.Shape]) -> None:
    pts = clean_points(hands)
    pts[2] = pts[2, ::-1]
    pts[5, 10:16] = pts[5, 10:16][::-1].copy()  # a fold-over of six landmarks
    pts[7, [30, 31]] = pts[7, [31, 30]]  # two neighbours swapped
    q = assess([s.contour for s in hands], pts, reference=0)
    assert np.flatnonzero(q.flagged).tolist() == [2, 5, 7]
    assert q.order_breaks[2] == L
    assert q.order_breaks[5] == 5
    assert q.order_breaks[7] == 1
    assert q.reasons(2) == [f"{L} order breaks"]
    assert q.reasons(7) == ["1 order break"]
    assert q.winding[0] == 1 and q.winding[2] != 1
    # a backward step counts by its backward length: a reversal is not a gap of 99 % ...
    assert not q.flag_gap[[2, 7]].any()
    # ... but the fold's jump over its six landmarks (9 -> 15) is a gap in landmark order
    assert q.reasons(5) == ["gap 10.0 % of perimeter", "5 order breaks"]


def test_piled_landmarks_are_not_order_breaks(hands: list[mm.Shape]) -> None:
    pts = clean_points(hands)
    pts[3, 20:30] = pts[3, 30]  # ten landmarks on one point: a gap, not a reversal
    q = assess([s.contour for s in hands], pts, reference=0)
    assert q.order_breaks[3] == 0
    assert q.flag_gap[3]
    assert q.max_gap[3] == pytest.approx(100.0 * 11 / L, rel=0.05)


def test_c_wrong_end_of_a_rotated_shape_is_a_cost_outlier(hands: list[mm.Shape]) -> None:
    shapes = list(hands)
    bad = 6
    c = hands[bad].contour
    centre = c.mean(axis=0)
    shapes[bad] = mm.Shape.from_points(2 * centre - c)  # rotated by 180 degrees
    pts = np.stack([even(s.contour) for s in shapes])
    # the reference's landmark 0 (the middle fingertip) lands at the other end: on the wrist
    pts[bad] = even(shapes[bad].contour, offset=0.5)
    # the cost of that correspondence: the match in the reference's pose, not the rotated one
    # that pose="auto" would find (and that would put the landmarks right)
    fixed = {"pose": "fixed"} if "pose" in inspect.signature(mm.match).parameters else {}
    costs = transfer_costs(shapes, 0, **fixed)
    q = assess([s.contour for s in shapes], pts, transfer_costs=costs, reference=0)
    assert q.flagged.tolist() == [k == bad for k in range(len(shapes))]
    assert q.flag_cost[bad] and not q.flag_gap[bad] and not q.flag_order[bad]
    assert q.cost_score[bad] > 3.5
    assert q.cost_ratio[bad] > 4.0
    (reason,) = q.reasons(bad)
    assert reason.startswith("cost outlier z=")
    assert float(reason.split("=")[1].split()[0]) == pytest.approx(q.cost_score[bad], abs=0.05)


def cut_middle_finger(shape: mm.Shape) -> np.ndarray:
    """The shape's outline with its middle finger cut off along the chord between its valleys."""
    c = shape.contour
    f = contour_fractions(c, c)
    v0, v1, _ = middle_finger(shape)
    return c[~(np.mod(f - v0, 1.0) < np.mod(v1 - v0, 1.0))]


def test_f_a_part_missing_on_one_outline_is_a_fit_outlier(hands: list[mm.Shape]) -> None:
    # A four-fingered hand among five-fingered ones: the reference's middle-finger landmarks
    # have no partner on it. They are squeezed onto the chord in order, so no gap or order
    # break shows it, and its cost can stay under 4 times the median (it does for hand 5; for
    # hands 3, 6, 7 and 8 the cost flags it too since the pose ranking weighs the thickness);
    # its outline does not register with the reference's, which the energy of its match
    # measures. Every one of the ten, cut in turn, is flagged by the fit, and nothing else is.
    for k in range(len(hands)):
        cut = list(hands)
        cut[k] = mm.Shape.from_points(cut_middle_finger(hands[k]))
        qk = mm.landmark(cut).quality
        assert qk.flagged_indices == [k]
        assert qk.flag_energy is not None and qk.flag_energy[k]
    shapes = list(hands)
    bad = 5
    shapes[bad] = mm.Shape.from_points(cut_middle_finger(hands[bad]))
    lm = mm.landmark(shapes)
    q = lm.quality
    assert np.isnan(lm.energies[lm.reference])
    assert np.isfinite(np.delete(lm.energies, lm.reference)).all()
    assert q.flagged.tolist() == [k == bad for k in range(len(shapes))]
    assert q.flag_energy is not None and q.flag_energy[bad]
    assert not q.flag_gap[bad] and not q.flag_order[bad] and not q.flag_cost[bad]
    assert q.energy_ratio is not None and q.energy_ratio[bad] > 4.0
    (reason,) = q.reasons(bad)
    assert reason == (
        f"fit outlier: energy z={q.energy_score[bad]:.1f} ({q.energy_ratio[bad]:.1f}x median)"
    )
    # the same shapes with the finger kept: nothing is flagged
    assert not mm.landmark(hands).quality.flagged.any()


def test_fit_outliers_need_a_group_and_four_times_the_median() -> None:
    t = np.linspace(0, 2 * np.pi, 100, endpoint=False)
    circle = np.c_[np.cos(t), np.sin(t)]
    pts = np.stack([even(circle, 8)] * 8)
    few = assess([circle] * 4, pts[:4], energies=[np.nan, 0.01, 0.01, 0.9], reference=0)
    assert few.energy_score is not None and np.isnan(few.energy_score).all()
    assert not few.flagged.any()
    energies = [np.nan, 0.010, 0.0101, 0.0102, 0.0103, 0.0104, 0.0105, 0.035]
    q = assess([circle] * 8, pts, energies=energies, reference=0)
    assert q.energy_score is not None and q.energy_score[-1] > 20
    assert not q.flagged.any()  # a high z alone: 3.4 times the median
    q = assess([circle] * 8, pts, energies=[*energies[:-1], 0.05], reference=0)
    assert q.flagged.tolist() == [False] * 7 + [True]
    assert q.flag_kinds["fit"].tolist() == [False] * 7 + [True]
    assert q.reasons(7) == [f"fit outlier: energy z={q.energy_score[7]:.1f} (4.9x median)"]
    doc = json.loads(json.dumps(q.to_dict(), allow_nan=False))
    assert doc["shapes"][7]["energy_ratio"] == pytest.approx(0.05 / 0.0103, abs=1e-4)
    assert doc["shapes"][0]["energy_score"] is None
    assert doc["thresholds"]["min_energy_ratio"] == 4.0
    # without energies there is no fit flag, and the JSON says so
    none = assess([circle] * 8, pts, reference=0)
    assert none.energy_score is None and not none.flag_kinds["fit"].any()
    assert json.loads(json.dumps(none.to_dict()))["shapes"][1]["energy_score"] is None


def test_d_fallback_is_flagged_but_not_on_the_reference(hands: list[mm.Shape]) -> None:
    fb = np.zeros(len(hands), dtype=bool)
    fb[[0, 8]] = True
    contours = [s.contour for s in hands]
    q = assess(contours, clean_points(hands), fallback=fb, reference=0)
    assert np.flatnonzero(q.flagged).tolist() == [8]
    assert q.reasons(8) == ["fallback: no medial ending matched, whole-contour match"]
    assert q.fallback[8] and q.fallback[0]
    quiet = assess(contours, clean_points(hands), fallback=fb, reference=0, flag_fallback=False)
    assert not quiet.flagged.any()


def test_cost_scores_need_a_group() -> None:
    t = np.linspace(0, 2 * np.pi, 100, endpoint=False)
    circle = np.c_[np.cos(t), np.sin(t)]
    pts = np.stack([even(circle, 8)] * 4)
    q = assess([circle] * 4, pts, transfer_costs=[0, 0.1, 0.1, 9.0], reference=0)
    assert np.isnan(q.cost_score).all() and not q.flagged.any()
    # a uniform group: the scale floor keeps 4 % differences from becoming outliers
    pts = np.stack([even(circle, 8)] * 8)
    costs = [0, 0.100, 0.100, 0.100, 0.100, 0.100, 0.100, 0.104]
    q = assess([circle] * 8, pts, transfer_costs=costs, reference=0)
    assert q.cost_score[-1] == pytest.approx(0.8)
    assert not q.flagged.any()
    # a high z alone is not an outlier: the cost must also be 4 times the median
    costs = [0, 0.100, 0.101, 0.102, 0.103, 0.104, 0.105, 0.350]
    q = assess([circle] * 8, pts, transfer_costs=costs, reference=0)
    assert q.cost_score[-1] > 20 and q.cost_ratio[-1] == pytest.approx(0.35 / 0.103)
    assert not q.flagged.any()
    q = assess([circle] * 8, pts, transfer_costs=[*costs[:-1], 0.5], reference=0)
    assert q.flagged.tolist() == [False] * 7 + [True]
    assert q.reasons(7) == [f"cost outlier z={q.cost_score[7]:.1f} (4.9x median)"]


def test_flagged_order_and_json(hands: list[mm.Shape]) -> None:
    pts = clean_points(hands)
    pts[2] = pts[2, ::-1]
    fb = np.zeros(len(hands), dtype=bool)
    fb[[2, 5]] = True
    q = assess([s.contour for s in hands], pts, fallback=fb, reference=0)
    assert q.flagged_indices == [2, 5]  # most flags first
    doc = json.loads(json.dumps(q.to_dict(), allow_nan=False))
    assert doc["n_flagged"] == 2 and doc["flagged"] == [2, 5]
    assert doc["shapes"][2]["reasons"] == [
        "fallback: no medial ending matched, whole-contour match",
        f"{L} order breaks",
    ]
    assert doc["shapes"][0]["cost_score"] is None
    assert doc["thresholds"]["gap_ratio"] == 2.5
    with pytest.raises(IndexError):
        q.reasons(len(hands))


def test_bad_arguments(hands: list[mm.Shape]) -> None:
    contours = [s.contour for s in hands]
    pts = clean_points(hands)
    with pytest.raises(ValueError, match="contours for"):
        assess(contours[:3], pts)
    with pytest.raises(ValueError, match="fallback"):
        assess(contours, pts, fallback=[True])
    with pytest.raises(ValueError, match="transfer_costs"):
        assess(contours, pts, transfer_costs=[0.0, 1.0])
    with pytest.raises(ValueError, match="energies"):
        assess(contours, pts, energies=[0.0, 1.0])
    with pytest.raises(ValueError, match="reference"):
        assess(contours, pts, reference=len(hands))
    with pytest.raises(ValueError, match="shape 1: contour"):
        assess([contours[0], contours[1][:2]], pts[:2])


def test_quality_of_a_real_result_is_clean() -> None:
    lm = mm.landmark(mm.synthetic.hands(8, seed=0), progress=False)
    q = assess([s.contour for s in lm.shapes], lm.points, reference=lm.reference)
    assert isinstance(q, Quality)
    assert not q.flagged.any(), [q.reasons(k) for k in range(q.n_shapes)]
    assert (q.order_breaks == 0).all()


# --------------------------------------------------------------------------------------------
# the figure
# --------------------------------------------------------------------------------------------


def test_plot_all_landmarks_pages_and_marks(hands: list[mm.Shape], tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    from matplotlib.image import imread

    from medialmark import plot

    shapes = [*hands, *hands, *hands][:20]
    pts = np.stack([even(s.contour) for s in shapes])
    pts[3] = pts[3, ::-1]
    contours = [s.contour for s in shapes]
    q = assess(contours, pts, reference=0)
    assert np.flatnonzero(q.flagged).tolist() == [3]
    written = plot.plot_all_landmarks((contours, pts, q), tmp_path / "landmarks.png", per_page=8)
    assert [p.name for p in written] == [f"landmarks_p{i}.png" for i in (1, 2, 3)]
    img = imread(written[0])[..., :3]
    # the flagged shape's red frame: tab:red (0.84, 0.15, 0.16) pixels on page 1 only
    red = (np.abs(img - [0.839, 0.153, 0.157]).max(axis=2) < 0.05).sum()
    assert red > 500
    img3 = imread(written[2])[..., :3]
    assert (np.abs(img3 - [0.839, 0.153, 0.157]).max(axis=2) < 0.05).sum() < 50
    # a pattern with {page}, and no quality at all
    got = plot.plot_all_landmarks((contours[:2], pts[:2], None), tmp_path / "p{page}.png")
    assert [p.name for p in got] == ["p1.png"]


def test_plot_all_landmarks_writes_the_group_advice_on_every_page(
    hands: list[mm.Shape], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    pytest.importorskip("matplotlib")
    import medialmark.plot.landmarks as plot_landmarks

    pts = clean_points(hands)
    s = len(hands)
    contours = [h.contour for h in hands]
    spread = np.linspace(0.0, 2.0 * np.pi, s, endpoint=False)
    margins = np.full(s, 1.05)
    margins[0] = np.nan
    texts: list[list[str]] = []
    save = plot_landmarks._save

    def capture(fig, path):  # the figure's texts but its title
        title = fig._suptitle
        texts.append([t.get_text() for t in fig.texts if t is not title])
        save(fig, path)

    monkeypatch.setattr(plot_landmarks, "_save", capture)
    q = assess(contours, pts, rotations=spread, pose_margins=margins, reference=0)
    (hint,) = q.advice
    pages = plot_landmarks.plot_all_landmarks((contours, pts, q), tmp_path / "lm.png", per_page=4)
    assert len(pages) == len(texts) == -(-s // 4) >= 2
    for page in texts:
        # wrapped to the page's width; the words are all there, in order
        assert " ".join(" ".join(page).split()) == hint
    texts.clear()
    margins[2:] = 3.0  # one unsure shape: no advice, no text
    q = assess(contours, pts, rotations=spread, pose_margins=margins, reference=0)
    assert q.advice == []
    plot_landmarks.plot_all_landmarks((contours, pts, q), tmp_path / "lm.png", per_page=4)
    assert texts and all(page == [] for page in texts)


def test_plot_label_step() -> None:
    from medialmark.plot import _label_step

    assert _label_step(10) == 1
    assert _label_step(60) == 5
    assert _label_step(331) == 50
    assert all(-(-n // _label_step(n)) <= 12 for n in range(1, 3000, 7))


# --------------------------------------------------------------------------------------------
# the command line
# --------------------------------------------------------------------------------------------


def test_cli_warns_about_flagged_shapes_and_writes_quality(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    folder = tmp_path / "in"
    folder.mkdir()
    outlines = mm.synthetic.hands(6, seed=1)
    for i, h in enumerate(outlines):
        np.savetxt(folder / f"hand{i:02d}.csv", np.asarray(h), delimiter=",")
    # a kidney among the hands: its landmarks bunch up and its match is expensive
    np.savetxt(folder / "kidney.csv", np.asarray(mm.synthetic.kidneys(1)[0]), delimiter=",")
    r = run_cli("landmark", str(folder), "--out", str(tmp_path / "out"), "--plot")
    assert r.returncode == 0, r.stderr
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    quality = summary["quality"]
    assert len(quality["shapes"]) == 7
    names = summary["sources"]
    assert Path(names[6]).name == "kidney.csv"
    assert quality["flagged"] == [6]
    assert quality["shapes"][6]["name"] == "kidney.csv"
    warned = [ln for ln in r.stderr.splitlines() if ln.startswith("medialmark: warning: shape")]
    assert len(warned) == quality["n_flagged"]
    for k in quality["flagged"]:
        rec = quality["shapes"][k]
        assert rec["reasons"]
        line = f"medialmark: warning: shape {k} ({names[k]}): " + "; ".join(rec["reasons"])
        assert line in warned
    assert (tmp_path / "out" / "landmarks_p1.png").exists()
    assert "landmarks_p1.png" in summary["outputs"]


def test_e_an_unsure_pose_is_flagged_unless_the_group_confirms_it(hands: list[mm.Shape]) -> None:
    pts = clean_points(hands)
    s = len(hands)
    margins = np.full(s, 3.0)
    margins[0] = np.nan  # the reference
    margins[2] = 1.05  # another pose fits about as well
    margins[3] = np.nan  # re-matched at the group's pose: no margin
    contours = [h.contour for h in hands]
    # Rotations that do not agree (shapes in arbitrary poses): the margin alone decides.
    spread = np.linspace(0.0, 2.0 * np.pi, s, endpoint=False)
    q = assess(contours, pts, rotations=spread, pose_margins=margins, reference=0)
    assert q.flagged_indices == [2]
    assert q.reasons(2) == ["pose unsure: margin 1.05, another pose fits about as well"]
    assert q.to_dict()["shapes"][2]["pose_margin"] == 1.05
    assert q.to_dict()["thresholds"]["pose_margin_min"] == 1.25
    # A pre-aligned group whose rotations agree, shape 2 among them: the group confirms its pose.
    q = assess(contours, pts, rotations=np.zeros(s), pose_margins=margins, reference=0)
    assert not q.flagged.any()
    # ... but a shape turned against the agreeing group is flagged for both reasons.
    turned = np.zeros(s)
    turned[2] = np.pi
    q = assess(contours, pts, rotations=turned, pose_margins=margins, reference=0)
    assert q.flagged_indices == [2] and len(q.reasons(2)) == 2
    with pytest.raises(ValueError, match="pose_margins"):
        assess(contours, pts, pose_margins=margins[:-1])


def test_most_shapes_unsure_advises_the_fixed_pose(hands: list[mm.Shape]) -> None:
    """The group-level hint fires when at least half of the shapes with a margin (and two or
    more) are pose-unsure, and is kept in the JSON; one unsure shape alone is only its flag."""
    pts = clean_points(hands)
    s = len(hands)
    contours = [h.contour for h in hands]
    spread = np.linspace(0.0, 2.0 * np.pi, s, endpoint=False)
    margins = np.full(s, 1.05)
    margins[0] = np.nan  # the reference
    q = assess(contours, pts, rotations=spread, pose_margins=margins, reference=0)
    assert q.flag_kinds["unsure"].sum() == s - 1
    (hint,) = q.advice
    assert hint.startswith(f"{s - 1} of {s - 1} shapes have an unsure pose")
    assert "pose='fixed'" in hint and "--pose fixed" in hint
    assert q.to_dict()["advice"] == [hint]
    margins[2:] = 3.0  # one unsure shape of s - 1
    q = assess(contours, pts, rotations=spread, pose_margins=margins, reference=0)
    assert q.flagged_indices == [1] and q.advice == [] and q.to_dict()["advice"] == []
    # A group whose rotations agree confirms the poses: nothing unsure, no advice.
    margins[:] = 1.05
    q = assess(contours, pts, rotations=np.zeros(s), pose_margins=margins, reference=0)
    assert not q.flagged.any() and q.advice == []
    assert assess(contours, pts).advice == []  # no margins given


def _star(phase: float, n: int = 720) -> np.ndarray:
    t = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    r = 100.0 * (1.0 + 0.35 * np.cos(4 * t) + 0.004 * np.cos(t + phase))
    return np.stack([r * np.cos(t), r * np.sin(t)], axis=1) + 300.0


def test_landmarks_carry_each_shapes_pose_margin() -> None:
    """Four-armed stars, each lopsided in its own direction by 0.4 %, in arbitrary poses: every
    match finds other arm rotations fitting about as well (margins below 1.25). Hands in
    arbitrary poses: their outlines fix the rotation (margins far above). The reference has
    none."""
    rng = np.random.default_rng(0)

    def turned(p: np.ndarray) -> np.ndarray:
        t = float(rng.uniform(0.0, 2.0 * np.pi))
        rot = np.array([[np.cos(t), -np.sin(t)], [np.sin(t), np.cos(t)]])
        return np.roll(p @ rot.T, int(rng.integers(0, len(p))), axis=0)

    stars = mm.landmark([turned(_star(float(rng.uniform(0.0, 6.28)))) for _ in range(6)])
    m = stars.pose_margins
    assert m.shape == (6,) and np.isnan(m[stars.reference])
    assert np.nanmax(m) < 1.25 and np.isfinite(m).sum() >= 3
    hands = mm.landmark([turned(p) for p in mm.synthetic.hands(6, seed=2)])
    m = hands.pose_margins
    assert np.isnan(m[hands.reference]) and np.nanmin(m) > 2.0
    assert not hands.quality.flag_pose_unsure.any()  # type: ignore[union-attr]
    assert hands.quality.advice == []


def test_near_circular_real_outlines_get_the_fixed_pose_advice() -> None:
    """IMM cardiac endocardium contours (near-circular, pre-aligned): the default's poses are
    mostly unsure, and the group-level hint says so; compared as given there is no margin."""
    from medialmark import datasets

    if not datasets.available("imm_cardiac_lv"):
        pytest.skip(
            f"IMM cardiac data not found under {datasets.data_root()} (set MEDIALMARK_DATA)"
        )
    outlines, _ = datasets.load_imm_cardiac("endo")
    shapes = [mm.Shape.from_points(np.asarray(o, np.float64)) for o in outlines]
    q = mm.landmark(shapes).quality
    assert q.flag_kinds["unsure"].sum() >= (len(shapes) - 1) / 2
    assert len(q.advice) == 1 and "pose='fixed'" in q.advice[0]
    assert mm.landmark(shapes, pose="fixed").quality.advice == []


def test_evaluate_flags_what_landmark_flags(hands: list[mm.Shape], tmp_path: Path) -> None:
    # `evaluate` models the same medial landmarks as `landmark`; its flags, its report and its
    # stderr must show the failure `landmark` shows. Here that is the fit flag, which needs the
    # energies of the matches: a report computed from the points alone misses it.
    from medialmark.evaluate import compare_models

    shapes = list(hands)
    bad = 5  # caught by the fit flag alone (test_f_a_part_missing_on_one_outline_...)
    shapes[bad] = mm.Shape.from_points(cut_middle_finger(hands[bad]))
    table = compare_models(shapes, max_modes=3, n_samples=50)
    medial = table.results["medial"]
    assert medial.quality is not None and medial.quality.flagged_indices == [bad]
    assert mm.landmark(shapes).quality.flagged_indices == [bad]
    assert medial.quality.flag_energy is not None and medial.quality.flag_energy[bad]
    assert table.to_dict()["models"]["medial"]["flagged"] == [
        {"index": bad, "reasons": medial.quality.reasons(bad)}
    ]
    assert isinstance(table.to_dict()["models"]["arclength"]["flagged"], list)
    # the command line, from outline files
    files = []
    for k, s in enumerate(shapes):
        f = tmp_path / f"hand{k}.csv"
        np.savetxt(f, s.contour, delimiter=",")
        files.append(str(f))
    out = tmp_path / "eval"
    res = run_cli("evaluate", *files, "--out", str(out), "--report", "--no-plot")
    assert res.returncode == 0, res.stderr
    flag_lines = [ln for ln in res.stderr.splitlines() if "medial landmarks:" in ln]
    assert len(flag_lines) == 1 and f"shape {bad} (" in flag_lines[0], res.stderr
    assert "fit outlier" in flag_lines[0]
    page = (out / "report.html").read_text()
    assert "<th>shapes flagged</th><td>1</td>" in page.replace("\n", "")
