"""The groupwise ground truth of benches/group_gt.py: members, their truth and the flag counts."""

from __future__ import annotations

import numpy as np
import pytest

from medialmark import datasets

pytest.importorskip("scipy")  # the bench's noise and component filters use scipy.ndimage

# benches/ is on the test path (pyproject.toml: pytest's pythonpath), as it is for the scripts.
import _ground_truth as gt
import group_gt as bench
from _peers import _cum, fraction_of_points, point_at_fraction

pytestmark = pytest.mark.skipif(
    not datasets.available("kimia99_rotnorm"),
    reason=f"Kimia-99 data not found under {datasets.data_root()} (set MEDIALMARK_DATA)",
)


@pytest.fixture(scope="module")
def members() -> list[bench.Member]:
    path = gt.shape_paths("kimia", "tune")[0]
    return bench.make_group(path, "kimia", "tune", bench.group_seed(0, 0), 6, noisy=False)


def test_members_are_warps_of_one_source_in_every_pose(members: list[bench.Member]) -> None:
    thetas = np.mod(np.degrees([m.warp.theta for m in members]), 360.0)
    # one member in each sixth of the circle
    assert sorted((thetas // 60).astype(int).tolist()) == list(range(6))
    assert all(3.0 - 1e-9 <= m.warp.max_disp <= 8.0 + 1e-9 for m in members)
    assert all(m.gap < gt.GAP_MAX for m in members)  # a plain outline: nothing closes


def test_member_errors_measure_a_known_slip(members: list[bench.Member]) -> None:
    ref = 2
    c_ref = np.asarray(members[ref].shape.contour)
    base = members[ref].warp.inverse(point_at_fraction(c_ref, np.arange(30) / 30))
    pts = []
    for k, m in enumerate(members):
        c = np.asarray(m.shape.contour)
        f = fraction_of_points(c, m.warp.forward(base)) if k != ref else np.arange(30) / 30
        pts.append(point_at_fraction(c, f + (0.95 if k == 4 else 0.0)))  # member 4: 5 % back
    err = bench.member_errors(members, np.stack(pts), ref)
    c4 = np.asarray(members[4].shape.contour)
    _, cum = _cum(c4)
    unit = 100.0 * cum[-1] / np.sqrt(abs(gt.polygon_area(c4)))
    assert err[4] == pytest.approx(np.full(30, 0.05 * unit), abs=0.05)
    assert np.abs(np.delete(err, 4, axis=0)).max() < 0.05  # the others at their truth


def test_a_group_of_warps_is_landmarked_and_counted(members: list[bench.Member]) -> None:
    res = bench.run_group("kimia:tune:test", members, {})
    assert res.error[res.reference] == 0.0
    assert res.error.max() < gt.GROSS and np.mean(res.error) < 1.5
    assert set(res.flags) >= {"fallback", "gap", "order", "cost", "fit", "unsure"}
    assert np.isnan(res.energies[res.reference]) and np.isfinite(res.costs).all()
    # a member made wrong by hand is counted as wrong, and as flagged when its flag says so
    res.error[(res.reference + 1) % 6] = 40.0
    res.flags["fit"][(res.reference + 1) % 6] = True
    (row, _) = bench.summary_rows([res])
    assert row["subset"] == "all" and row["members"] == 5
    assert (row["wrong"], row["wrong_flagged"], row["right_flagged"]) == (1, 1, 0)
    assert row["by_flag"]["fit"] == [1, 0]


def test_a_small_span_makes_a_pre_aligned_group() -> None:
    path = gt.shape_paths("kimia", "tune")[0]
    seed = bench.group_seed(0, 0)
    aligned = bench.make_group(path, "kimia", "tune", seed, 4, noisy=False, span=20.0)
    thetas = np.degrees([m.warp.theta for m in aligned])
    assert sorted((thetas // 5).astype(int).tolist()) == [0, 1, 2, 3]  # 5 degrees apart
    # the same draws otherwise: the default span turns the same warps over the circle
    anywhere = bench.make_group(path, "kimia", "tune", seed, 4, noisy=False)
    assert np.allclose(np.degrees([m.warp.theta for m in anywhere]), 18.0 * thetas)
    assert [m.warp.scale for m in anywhere] == [m.warp.scale for m in aligned]


@pytest.mark.skipif(
    not datasets.available("mpeg7_ce1_partb"),
    reason=f"MPEG-7 data not found under {datasets.data_root()} (set MEDIALMARK_DATA)",
)
@pytest.mark.parametrize(
    ("stem", "seed", "noisy"),
    [("pocket-6", 11002, False), ("device5-6", 10005, True)],
    ids=["a watch whose landmarks slide", "a device taking turned copies"],
)
def test_every_wrong_member_of_a_held_out_group_is_flagged(stem: str, seed: int, noisy: bool):
    """Two held-out groups of ``benches/group_gt.py`` whose default landmarks had wrong members
    (mean error above 5 % of sqrt(area)): every wrong member is flagged, and a right member is
    flagged only as pose-unsure (a near-symmetric shape)."""
    path = next(p for p in gt.shape_paths("mpeg7", "heldout") if p.stem == stem)
    res = bench.run_group(stem, bench.make_group(path, "mpeg7", "heldout", seed, 12, noisy), {})
    flagged = np.any(list(res.flags.values()), axis=0)
    wrong = res.error > gt.GROSS
    assert not np.any(wrong & ~flagged), res.error[wrong & ~flagged]
    others = np.any([v for k, v in res.flags.items() if k != "unsure"], axis=0)
    assert not np.any(~wrong & others)


def test_mirrored_members_are_flagged_as_mirror_images() -> None:
    """``--mirror``: every second member flipped; the mirror flag marks the members that are
    mirror images of the reference (a Kimia tool: asymmetric), and no other."""
    path = gt.shape_paths("kimia", "heldout")[0]
    members = bench.make_group(path, "kimia", "heldout", bench.group_seed(0, 0), 6, noisy=False,
                               mirror=True)  # fmt: skip
    plain = bench.make_group(path, "kimia", "heldout", bench.group_seed(0, 0), 6, noisy=False)
    for k in (1, 3, 5):  # the odd members are the others flipped left to right
        c, p = np.asarray(members[k].shape.contour), np.asarray(plain[k].shape.contour)
        assert np.ptp(c[:, 0]) == pytest.approx(np.ptp(p[:, 0]), abs=1.0)
        assert members[k].shape.area == pytest.approx(plain[k].shape.area, rel=1e-6)
    counts = bench.mirror_counts("kimia:heldout:test", members, {})
    assert counts["mirrors"] + counts["others"] == 5
    assert counts["mirrors_flagged"] == counts["mirrors"] > 0
    assert counts["others_flagged"] == 0
    assert min(counts["mirrors_inverse_margin"]) > 2.0 > max(counts["others_inverse_margin"])
