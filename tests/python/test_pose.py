"""Correspondence in any pose: the default is invariant to rotation over the full
circle, scale, translation and start point; ``pose="fixed"`` keeps the old frame-bound match;
``reflection=True`` matches mirror images; the paper's method stays as ``method="xie_heng"``;
groupwise results do not depend on the shapes' poses; the quality flags catch the failures of a
pose-bound match.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

import medialmark as mm  # noqa: E402
from medialmark.datasets import data_root  # noqa: E402


def _similarity(poly: np.ndarray, deg: float, scale: float, shift: tuple[float, float], roll: int):
    t = np.radians(deg)
    rot = np.array([[np.cos(t), -np.sin(t)], [np.sin(t), np.cos(t)]])
    off = np.asarray(shift)
    out = np.roll((poly @ rot.T) * scale + off, roll, axis=0)
    return out, (lambda p: (np.asarray(p) @ rot.T) * scale + off)


def _mask_outline(path: Path) -> np.ndarray:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return np.asarray(mm.Shape.from_mask(path).contour)


def _shapes_used_by_the_tests() -> list[np.ndarray]:
    """A synthetic hand, and where the shared data exist a Kimia-99 hand and two MPEG-7 shapes."""
    out = [mm.synthetic.hands(1, seed=3)[0]]
    root = data_root()
    kimia = root / "kimia99_rotnorm" / "raw" / "trainimage7_1.png"
    mpeg = [root / "mpeg7_ce1_partb" / "raw" / f for f in ("deer-1.gif", "bell-1.gif")]
    out += [_mask_outline(p) for p in [kimia, *mpeg] if p.exists()]
    return out


SHAPES = _shapes_used_by_the_tests()


@settings(max_examples=24, deadline=None, derandomize=True)
@given(
    k=st.integers(0, len(SHAPES) - 1),
    deg=st.floats(0.0, 360.0),
    scale=st.floats(0.5, 2.0),
    dx=st.floats(-500.0, 500.0),
    roll=st.integers(0, 1023),
)
def test_identity_under_any_similarity(k: int, deg: float, scale: float, dx: float, roll: int):
    poly = SHAPES[k]
    a = mm.Shape.from_points(poly)
    moved, f = _similarity(poly, deg, scale, (dx, -0.5 * dx), roll)
    b = mm.Shape.from_points(moved)
    m = mm.match(a, b)
    err = np.linalg.norm(np.asarray(m.points_b) - f(m.points_a), axis=1) / (np.sqrt(a.area) * scale)
    assert err.mean() <= 0.005, f"mean {100 * err.mean():.2f} % of sqrt(area) at {deg:.0f} deg"
    # The estimated rotation is the one applied (b is rotated back by -deg).
    d = (m.rotation + np.radians(deg) + np.pi) % (2 * np.pi) - np.pi
    assert abs(d) < np.radians(3.0)


def test_eight_angles_and_scales_on_every_test_shape():
    for poly in SHAPES:
        a = mm.Shape.from_points(poly)
        for deg in range(0, 360, 45):
            for scale in (0.5, 2.0):
                moved, f = _similarity(poly, deg + 7.0, scale, (40.0, 25.0), 311)
                m = mm.match(a, mm.Shape.from_points(moved))
                err = np.linalg.norm(np.asarray(m.points_b) - f(m.points_a), axis=1)
                assert err.mean() / (np.sqrt(a.area) * scale) <= 0.005, (deg, scale)


def test_fixed_pose_is_frame_bound_and_auto_is_not():
    poly = SHAPES[0]
    a = mm.Shape.from_points(poly)
    moved, f = _similarity(poly, 150.0, 1.0, (0.0, 0.0), 0)
    b = mm.Shape.from_points(moved)
    fixed = mm.match(a, b, pose="fixed")
    auto = mm.match(a, b)
    assert fixed.rotation == 0.0
    sq = np.sqrt(a.area)
    e_fixed = np.linalg.norm(np.asarray(fixed.points_b) - f(fixed.points_a), axis=1).mean() / sq
    e_auto = np.linalg.norm(np.asarray(auto.points_b) - f(auto.points_a), axis=1).mean() / sq
    assert e_fixed > 0.1 > 0.005 > e_auto
    # Upright, the fixed pose is as good as the estimated one.
    up = mm.match(a, mm.Shape.from_points(np.roll(poly, 100, axis=0)), pose="fixed")
    e_up = np.linalg.norm(np.asarray(up.points_b) - np.asarray(up.points_a), axis=1).mean() / sq
    assert e_up <= 0.005
    with pytest.raises(ValueError, match="pose"):
        mm.match(a, b, pose="upright")


def test_reflection_is_opt_in_and_matches_the_mirror_image():
    poly = SHAPES[-1]  # asymmetric where the shared data exist (a bell is near-symmetric)
    if len(SHAPES) > 1:
        poly = SHAPES[1]  # a Kimia hand: left vs right
    a = mm.Shape.from_points(poly)
    mirrored = poly * np.array([-1.0, 1.0]) + np.array([400.0, 0.0])
    b = mm.Shape.from_points(mirrored[::-1])
    plain = mm.match(a, b)
    refl = mm.match(a, b, reflection=True)
    assert not plain.reflected and refl.reflected
    assert refl.cost / len(refl) < plain.cost / len(plain)
    want = np.asarray(refl.points_a) * np.array([-1.0, 1.0]) + np.array([400.0, 0.0])
    err = np.linalg.norm(np.asarray(refl.points_b) - want, axis=1).mean() / np.sqrt(a.area)
    assert err <= 0.005
    # The pairs run backwards along b.
    ib = np.asarray(refl.indices_b)
    steps = np.mod(np.diff(ib), len(b.contour))
    assert np.mean(steps > len(b.contour) / 2) > 0.9


def test_paper_method_keeps_its_name_and_its_sample_grid():
    a = mm.Shape.from_points(SHAPES[0])
    b = mm.Shape.from_points(mm.synthetic.hands(2, seed=3)[1])
    paper = mm.match(a, b, method="xie_heng", pose="fixed")
    assert paper.method == "xie_heng"
    # As published: partners are b's gamma-samples, no refinement.
    assert set(np.asarray(paper.indices_b)) <= set(np.asarray(b.gamma_samples()))
    assert np.array_equal(np.asarray(paper.positions_b), np.asarray(paper.indices_b))
    default = mm.match(a, b)
    assert default.method == "medial"
    assert not np.array_equal(np.asarray(default.positions_b), np.round(default.positions_b))


def _rotated_group(polys: list[np.ndarray], n_rot: int, seed: int = 0):
    rng = np.random.default_rng(seed)
    out = []
    for k, p in enumerate(polys):
        deg = (180.0 if k < n_rot else 0.0) + rng.uniform(-20.0, 20.0)
        c = p.mean(axis=0)
        t = np.radians(deg)
        rot = np.array([[np.cos(t), -np.sin(t)], [np.sin(t), np.cos(t)]])
        out.append(((p - c) @ rot.T + c, rot, c))
    return out


def test_groupwise_landmarks_do_not_depend_on_the_poses():
    polys = mm.synthetic.hands(10, seed=5)
    moved = _rotated_group(polys, 4)
    up = mm.landmark([mm.Shape.from_points(p) for p in polys])
    rot = mm.landmark([mm.Shape.from_points(q) for q, _, _ in moved])
    assert up.reference == rot.reference
    assert up.points.shape == rot.points.shape
    for k, (_, r, c) in enumerate(moved):
        back = (rot.points[k] - c) @ r + c
        sq = np.sqrt(mm.Shape.from_points(polys[k]).area)
        assert np.linalg.norm(back - up.points[k], axis=1).mean() / sq < 5e-3, k
    assert not rot.quality.flagged.any(), rot.quality.to_dict()


def test_quality_flags_catch_a_pose_bound_group():
    """The failure of issue 11: part of a class upside down, matched in a fixed frame."""
    polys = mm.synthetic.hands(12, seed=5)
    moved = _rotated_group(polys, 5)
    lm = mm.landmark([mm.Shape.from_points(q) for q, _, _ in moved], pose="fixed")
    flagged = set(np.flatnonzero(lm.quality.flagged))
    rotated = set(range(5)) - {lm.reference}
    upright = set(range(5, 12)) - {lm.reference}
    if lm.reference < 5:  # the reference is upside down: the upright ones are the failures
        rotated, upright = upright, rotated
    assert rotated <= flagged, (sorted(flagged), lm.quality.to_dict())
    assert len(flagged & upright) <= 1


def test_pose_consensus_keeps_genuinely_rotated_shapes():
    """2 of 10 turned: the rotations agree (concentration 0.6), so the consensus runs; the two
    asymmetric hands fit far better turned, keep their own pose, and nothing moves."""
    polys = mm.synthetic.hands(10, seed=7)
    moved = _rotated_group(polys, 2, seed=1)
    up = mm.landmark([mm.Shape.from_points(p) for p in polys])
    rot = mm.landmark([mm.Shape.from_points(q) for q, _, _ in moved])
    assert up.reference == rot.reference
    for k, (_, r, c) in enumerate(moved):
        back = (rot.points[k] - c) @ r + c
        sq = np.sqrt(mm.Shape.from_points(polys[k]).area)
        assert np.linalg.norm(back - up.points[k], axis=1).mean() / sq < 5e-3, k
    off = rot.quality.pose_offset
    assert off is not None and np.all(off[2:] < 60.0) and np.all(off[:2] > 120.0)
    # Their re-match in the group's pose registers far worse: the outline confirms their own
    # pose, so they are not flagged as turned; without that confirmation they would be.
    ratios = rot.consensus_ratios
    assert np.all(ratios[:2] > 3.0) and np.all(np.isnan(ratios[2:])), ratios
    assert not rot.quality.flag_pose.any()
    from medialmark.quality import assess_landmarks

    unconfirmed = assess_landmarks(rot, pose_confirm_ratio=np.inf)
    assert unconfirmed.flag_pose.tolist() == [True, True] + [False] * 8


def test_quality_flags_a_shape_turned_against_an_agreeing_group():
    from medialmark.quality import assess

    t = np.linspace(0, 2 * np.pi, 200, endpoint=False)
    ellipse = np.c_[2 * np.cos(t), np.sin(t)]
    u = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    pts = np.stack([np.c_[2 * np.cos(u), np.sin(u)]] * 6)
    rotations = np.radians([0.0, 3.0, -4.0, 178.0, 2.0, 1.0])
    q = assess([ellipse] * 6, pts, rotations=rotations, reference=0)
    assert q.flagged.tolist() == [False, False, False, True, False, False]
    assert "pose='fixed'" in q.reasons(3)[0]
    # Arbitrary poses: no pose flags.
    q = assess([ellipse] * 6, pts, rotations=np.radians([0, 60, 120, 180, 240, 300]), reference=0)
    assert not q.flagged.any()
    # The consensus's re-match in the group's pose: far worse confirms the shape's own pose.
    ratios = [np.nan, np.nan, np.nan, 3.5, np.nan, np.nan]
    q = assess([ellipse] * 6, pts, rotations=rotations, reference=0, consensus_ratios=ratios)
    assert not q.flagged.any() and q.thresholds["pose_confirm_ratio"] == 3.0
    q = assess([ellipse] * 6, pts, rotations=rotations, reference=0, consensus_ratios=[1.6] * 6)
    assert q.flagged.tolist() == [False, False, False, True, False, False]
    with pytest.raises(ValueError, match="consensus_ratios"):
        assess([ellipse] * 6, pts, rotations=rotations, consensus_ratios=[1.0])
    # The reference is the odd one out (the others all turned 180 degrees against it): its
    # landmarks are its own samples, so it is not flagged, while without a reference it is.
    rotations = np.radians([178.0, 0.0, 182.0, 178.0, 179.0, 181.0])
    q = assess([ellipse] * 6, pts, rotations=rotations, reference=1)
    assert q.pose_offset is not None and q.pose_offset[1] > 170.0
    assert not q.flagged.any()
    q = assess([ellipse] * 6, pts, rotations=rotations)
    assert q.flagged.tolist() == [False, True, False, False, False, False]


@pytest.mark.parametrize(("name", "most"), [("hearts", 4), ("nsfishes", 5)])
def test_pose_is_right_on_most_pairs_of_a_prealigned_class(name: str, most: int):
    """The Momocs hearts and fishes are pre-aligned, so the true relative rotation of every pair
    is near 0: the default's estimated pose must be within 60° of it on nearly every pair. On
    these 100 pairs (seed 1, the tuning pairs of benches/landmark_transfer.py) the sparse pose
    screen alone turned 13 hearts and 12 fishes; with the close poses ranked again on all of
    b's candidates, 7 and 7; with the energy's band widened where the medial map leaves it no
    path (before, such a pose had no energy and ranked last), 7 and 3. Every pair then has a
    pose margin (8 fishes had none). With the ranking energy's band around the medial map
    widened from 4 to 20 % of the perimeter (refine::REFINE_BAND), 4 and 3; with the contender
    ratio then raised from 1.5 to 2, 5 and 3 (on the bench's 200 tuning pairs the fishes 10 -> 8,
    the hearts 11 -> 11); with the poses ranked by the registration's second pass (closed
    half-way round, not where the medial map puts a's first point), 1 and 3; with the poses
    ranked by the energy times the thickness weight, 3 and 4 (on the bench's 200 tuning pairs
    the hearts 9 -> 9 and the fishes 7 -> 3; on 400 fresh pairs, seed 2, 8 -> 7 and 20 -> 20;
    held out, seed 0, 1 -> 1 and 4 -> 1). The bounds leave one pair to spare."""
    from medialmark.datasets import load_momocs
    from medialmark.evaluate_transfer import sample_pairs

    from .conftest import require_data

    require_data("momocs_outlines")
    outlines, _, _ = load_momocs(name)
    shapes: dict[int, mm.Shape] = {}
    turned = 0
    no_margin = []
    for i, j in sample_pairs(len(outlines), 100, seed=1):
        for k in (i, j):
            if k not in shapes:
                shapes[k] = mm.Shape.from_points(np.asarray(outlines[k], np.float64))
        m = mm.match(shapes[i], shapes[j])
        turned += abs((np.degrees(m.rotation) + 180.0) % 360.0 - 180.0) > 60.0
        if m.pose_margin is None:
            no_margin.append((i, j))
    assert turned <= most
    assert no_margin == []


@pytest.mark.parametrize("pair", [(203, 146), (85, 187), (120, 165)])
@pytest.mark.parametrize("deg", [0.0, 143.0])
def test_the_thickness_tells_a_fish_head_from_its_tail(pair: tuple[int, int], deg: float):
    """Three held-out Momocs fish pairs (seed 0 of benches/landmark_transfer.py: an eelpout
    against a scaldfish, a sand smelt against a goby, a rockling against a sand eel) whose
    outlines register about as well end to end as the right way round: ranked by the
    registration energy alone they were turned by about 180 degrees (pose margins 0.96-1.00).
    The thickness weight of the pose ranking (the head end thick, the tail end narrowing to the
    peduncle) matches them the right way round, given as stored and with b turned."""
    from medialmark.datasets import load_momocs

    from .conftest import require_data

    require_data("momocs_outlines")
    outlines, _, _ = load_momocs("nsfishes")
    i, j = pair
    a = mm.Shape.from_points(np.asarray(outlines[i], np.float64))
    turned, _ = _similarity(np.asarray(outlines[j], np.float64), deg, 1.0, (0.0, 0.0), 0)
    m = mm.match(a, mm.Shape.from_points(turned))
    # The true relative rotation is near 0 as stored (the set is pre-aligned), so b is turned
    # back by about -deg.
    d = (np.degrees(m.rotation) + deg + 180.0) % 360.0 - 180.0
    assert abs(d) < 60.0, f"pair {pair} at {deg} deg: turned by {d:.0f} deg"


def test_near_symmetric_devices_rarely_take_a_symmetric_copy():
    """Rotating devices of MPEG-7's tuning split (device0 and device2, every shape once, under
    the ground-truth bench's warps at any rotation, clean and noisy): near-symmetric outlines
    whose copies differ in small details. Ranking tied poses by the elastic energy at 1024
    points brought the pairs with a gross mean error (a symmetric copy) here from 22 to 16 of
    80 (10 → 8 clean, 12 → 8 noisy; see "Pose" in the crate docs, step 5); taking every copy
    that the shift scan fits about as well as its best as a candidate (step 1), to 12 (7 clean,
    5 noisy)."""
    pytest.importorskip("scipy")  # the ground truth's noise filters
    import _ground_truth as gt

    from .conftest import require_data

    require_data("mpeg7_ce1_partb")
    wrong = 0
    for p in gt.make_pairs("mpeg7", "tune", 40, 0, 100.0, classes=("device0", "device2")):
        for b in (p.b, p.b_noisy):
            case = gt.make_case(p.a, b, p.warp)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # specks: "kept the largest component"
                m = mm.match(mm.Shape.from_mask(case.a), mm.Shape.from_mask(case.b))
            ka = gt.fraction_of_points(case.ca, np.asarray(m.points_a))
            kb = gt.fraction_of_points(case.cb, np.asarray(m.points_b))
            wrong += float(np.mean(gt.case_errors(case, ka, kb))) > gt.GROSS
    assert wrong <= 13


def _star(arms: int, n: int = 720, wobble: float = 0.0) -> np.ndarray:
    t = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    r = 100.0 * (1.0 + 0.35 * np.cos(arms * t) + wobble * np.cos(t + 0.3))
    return np.stack([r * np.cos(t), r * np.sin(t)], axis=1) + 300.0


@pytest.mark.parametrize("arms", [4, 5])
def test_pose_margin_says_when_another_pose_fits_about_as_well(arms: int):
    """A slightly lopsided k-armed star fits a regular one about as well turned by 360°/k as in
    any other arm's pose: its pose margin is near 1. Two hands' outlines fix their relative
    rotation: their margin is large. With ``pose="fixed"`` or one candidate there is no pose
    to be unsure of."""
    regular = mm.Shape.from_points(_star(arms))
    lopsided, _ = _similarity(_star(arms, wobble=0.02), 37.0, 1.3, (20.0, -15.0), 100)
    m = mm.match(regular, mm.Shape.from_points(lopsided))
    # below 1 when the finer tie-break chose a pose that fits a little worse at 256 points
    assert m.pose_margin is not None and 0.9 <= m.pose_margin < 1.1
    hands = [mm.Shape.from_points(p) for p in mm.synthetic.hands(2, seed=3)]
    m = mm.match(hands[0], hands[1])
    assert m.pose_margin is not None and m.pose_margin > 2.0
    assert mm.match(hands[0], hands[1], pose="fixed").pose_margin is None
    assert mm.match(hands[0], hands[1], pose_candidates=1).pose_margin is None


def test_the_energy_measures_how_far_the_outlines_stay_apart_once_registered():
    """``Correspondence.energy`` (the energy that ranked the poses) is 0 for an outline against
    its own turned, scaled and shifted copy, small for two hands, and larger for a hand
    against a kidney. ``pose="fixed"`` ranks no poses: its energy is that of its refinement,
    the same registration (upright hands: the same pose); without the refinement there is
    none."""
    hands = [mm.Shape.from_points(p) for p in mm.synthetic.hands(2, seed=3)]
    kidney = mm.Shape.from_points(mm.synthetic.kidneys(1, seed=0)[0])
    moved, _ = _similarity(hands[0].contour, 123.0, 0.6, (40.0, 5.0), 300)
    same = mm.match(hands[0], mm.Shape.from_points(moved)).energy
    pair = mm.match(hands[0], hands[1]).energy
    other = mm.match(hands[0], kidney).energy
    assert same is not None and pair is not None and other is not None
    assert 0.0 <= same < 1e-3 and same < pair < other
    fixed = mm.match(hands[0], hands[1], pose="fixed").energy
    assert fixed is not None and fixed == pytest.approx(pair, rel=0.2)
    assert mm.match(hands[0], hands[1], pose="fixed", refine=False).energy is None
    assert mm.match(hands[0], hands[1], method="xie_heng").energy is not None  # its poses
    assert mm.match(hands[0], hands[1], method="xie_heng", pose="fixed").energy is None


def test_the_turned_flag_and_the_pose_consensus_share_one_rule():
    import inspect

    from medialmark import _core
    from medialmark.quality import assess

    p = inspect.signature(assess).parameters
    assert dict(_core.CONSENSUS) == {"offset": 60.0, "concentration": 0.5}
    assert p["pose_offset"].default == _core.CONSENSUS["offset"]
    assert p["pose_concentration"].default == _core.CONSENSUS["concentration"]
    with pytest.raises(TypeError):
        _core.CONSENSUS["offset"] = 10.0  # type: ignore[index]
