"""The ground truth of benches/correspondence_gt.py (benches/_ground_truth.py): Jacobian, inverse,
displacement, truth."""

from __future__ import annotations

import numpy as np
import pytest

from medialmark import datasets

pytest.importorskip("scipy")  # the bench's noise and component filters use scipy.ndimage

# benches/ is on the test path (pyproject.toml: pytest's pythonpath), as it is for the scripts.
import _ground_truth as gt
from _peers import fraction_of_points, point_at_fraction


def _ellipse(rx: float = 40.0, ry: float = 22.0, pad: int = 16) -> np.ndarray:
    # an ellipse with a knob on one end: no symmetry, so the best cyclic shift is unique
    h, w = int(2 * ry + 2 * pad), int(2 * rx + 2 * pad)
    yy, xx = np.mgrid[0:h, 0:w]
    cy, cx = (h - 1) / 2, (w - 1) / 2
    bump = ((xx - cx - 0.9 * rx) ** 2 + (yy - cy) ** 2) <= (0.5 * ry) ** 2
    return (((xx - cx) / rx) ** 2 + ((yy - cy) / ry) ** 2 <= 1.0) | bump


@pytest.fixture(scope="module")
def source():
    a = _ellipse()
    return a, gt.contour_of(a)


@pytest.mark.parametrize("seed", range(4))
def test_jacobian_positive_and_displacement_in_range(source, seed):
    _, ca = source
    rng = np.random.default_rng(seed)
    warp = gt.make_deformation(ca, rng)
    size = np.sqrt(abs(gt.polygon_area(ca)))
    grid = gt.jacobian_grid(ca, 0.5 * size, size / 60.0)
    assert gt.min_jacobian_det(warp, grid) > 0.0
    assert 3 <= len(warp.sigmas) <= 5
    assert np.all((warp.sigmas >= 0.2 * size) & (warp.sigmas <= 0.5 * size))
    peak = np.max(np.linalg.norm(warp.displacement(ca), axis=1)) / size
    assert 0.03 - 1e-9 <= peak <= 0.08 + 1e-9
    assert warp.max_disp == pytest.approx(100 * peak)


def test_jacobian_matches_finite_differences(source):
    _, ca = source
    warp = gt.make_deformation(ca, np.random.default_rng(7))
    x = ca[::97] + 3.0
    h = 1e-5
    ex, ey = np.array([h, 0.0]), np.array([0.0, h])
    num = np.stack(
        [
            (warp.displacement(x + ex) - warp.displacement(x - ex)) / (2 * h),
            (warp.displacement(x + ey) - warp.displacement(x - ey)) / (2 * h),
        ],
        axis=2,
    ) + np.eye(2)
    np.testing.assert_allclose(warp.jacobian_d(x), num, atol=1e-7)


@pytest.mark.parametrize("seed", range(3))
def test_inverse_map(source, seed):
    _, ca = source
    warp, canvas = gt.make_warp(ca, np.random.default_rng(seed), margin=8.0)
    rng = np.random.default_rng(100 + seed)
    y = rng.uniform([0, 0], [canvas[1], canvas[0]], size=(500, 2))
    np.testing.assert_allclose(warp.forward(warp.inverse(y)), y, atol=1e-7)
    x = rng.uniform(ca.min(axis=0), ca.max(axis=0), size=(200, 2))
    np.testing.assert_allclose(warp.inverse(warp.forward(x)), x, atol=1e-7)
    assert 0.0 <= np.degrees(warp.theta) < 360.0 and 0.5 <= warp.scale <= 2.0


def test_rendered_mask_follows_the_warp(source):
    a, ca = source
    warp, canvas = gt.make_warp(ca, np.random.default_rng(3), margin=8.0)
    b = gt.render(a, warp, canvas)
    cb = gt.contour_of(b)
    # the warped outline lies on B's outline to within about a pixel, and fits the canvas
    d = np.linalg.norm(
        point_at_fraction(cb, fraction_of_points(cb, warp.forward(ca))) - warp.forward(ca),
        axis=1,
    )
    assert np.max(d) < 1.5
    assert not b[0].any() and not b[-1].any() and not b[:, 0].any() and not b[:, -1].any()
    assert abs(b.sum() - a.sum() * warp.scale**2) < 0.1 * a.sum() * warp.scale**2


def test_identity_warp_gives_zero_error_for_even_arclength(source):
    a, _ = source
    ident = gt.Warp.identity()
    b = gt.render(a, ident, a.shape)
    np.testing.assert_array_equal(b, a)
    case = gt.make_case(a, b, ident)
    err = gt.case_errors(case, *gt.even_arclength(case))
    assert err.shape == (gt.N_QUERY,)
    assert np.max(err) < 1e-9


def test_even_arclength_recovers_a_rotation(source):
    a, ca = source
    warp = gt.Warp(theta=np.radians(137.0), scale=1.3)
    warp.shift = 10.0 - warp.forward(ca).min(axis=0)
    hi = warp.forward(ca).max(axis=0) + 10.0
    b = gt.render(a, warp, (int(hi[1]) + 1, int(hi[0]) + 1))
    case = gt.make_case(a, b, warp)
    assert np.mean(gt.case_errors(case, *gt.even_arclength(case))) < 2.0


def test_noise_keeps_one_shape_and_a_local_outline(source):
    a, ca = source
    warp, canvas = gt.make_warp(ca, np.random.default_rng(5), margin=8.0)
    b = gt.render(a, warp, canvas)
    noisy = gt.add_noise(b, np.random.default_rng(6))
    changed = int(np.sum(noisy ^ b))
    assert 0 < changed < 0.05 * b.sum()
    assert gt.n_components(noisy) >= 2  # detached specks
    main = gt.largest_component(noisy)
    assert np.any(main & ~b) and np.any(b & ~main)  # attached specks and notches
    # the outline changes only locally
    cb, cn = gt.contour_of(b), gt.contour_of(noisy)
    d = np.linalg.norm(point_at_fraction(cn, fraction_of_points(cn, cb)) - cb, axis=1)
    assert np.max(d) <= 4.0


def test_summary_and_rotation_bins():
    err = np.vstack([np.full(gt.N_QUERY, 1.0), np.full(gt.N_QUERY, 6.0)])
    s = gt.summarize(err, np.array([10.0, 350.0]))
    assert s["mean"] == pytest.approx(3.5)
    assert s["gross_pct"] == pytest.approx(50.0)
    assert s["bin_means"][0] == 1.0 and s["bin_means"][7] == 6.0
    assert s["bin_ratio"] == pytest.approx(6.0)


@pytest.mark.skipif(
    not datasets.available("kimia99_rotnorm"),
    reason=f"Kimia-99 data not found under {datasets.data_root()} (set MEDIALMARK_DATA)",
)
def test_real_pair_truth_is_consistent():
    pair = gt.make_pairs("kimia", "tune", 1, 0, 100.0)[0]
    assert pair.pid.startswith("kimia:tune:0:trainimage")
    assert 3.0 - 1e-9 <= pair.warp.max_disp <= 8.0 + 1e-9
    for b in (pair.b, pair.b_noisy):
        case = gt.make_case(pair.a, b, pair.warp)
        err = gt.case_errors(case, *gt.even_arclength(case))
        assert np.mean(err) < 5.0


@pytest.mark.skipif(
    not datasets.available("kimia99_rotnorm"),
    reason=f"Kimia-99 data not found under {datasets.data_root()} (set MEDIALMARK_DATA)",
)
def test_turns_differ_by_the_rotation_alone_and_fill_every_bin():
    one = gt.make_pairs("kimia", "tune", 2, 0, 100.0)
    turned = gt.make_pairs("kimia", "tune", 2, 0, 100.0, turns=8)
    assert [p.pid for p in turned[:8]] == [f"{one[0].pid}~{k}" for k in range(8)]
    for i, p in enumerate(one):
        turns = turned[8 * i : 8 * i + 8]
        # turn 0 is the pair drawn without turns
        assert np.array_equal(turns[0].a, p.a) and np.array_equal(turns[0].b, p.b)
        assert turns[0].warp.theta == p.warp.theta
        for k, t in enumerate(turns):
            assert np.array_equal(t.a, p.a)
            assert np.array_equal(t.warp.amps, p.warp.amps) and t.warp.scale == p.warp.scale
            step = np.degrees(t.warp.theta - p.warp.theta)
            assert step == pytest.approx(45.0 * k)
        # one turn in each 45-degree bin
        bins = np.mod(np.degrees([t.warp.theta for t in turns]), 360.0) // 45.0
        assert sorted(bins.astype(int).tolist()) == list(range(8))
        # the turned truth is still consistent: even arc length carries the points close
        case = gt.make_case(turns[3].a, turns[3].b, turns[3].warp)
        assert np.mean(gt.case_errors(case, *gt.even_arclength(case))) < 5.0


@pytest.mark.skipif(
    not datasets.available("mpeg7_ce1_partb"),
    reason=f"MPEG-7 data not found under {datasets.data_root()} (set MEDIALMARK_DATA)",
)
def test_class_stress_set_takes_every_shape_of_the_classes_in_turn():
    pairs = gt.make_pairs("mpeg7", "heldout", 3, 0, 100.0, classes=("device1",))
    assert [p.pid for p in pairs] == [f"mpeg7:classes:{i}:device1-{i + 1}" for i in range(3)]
    # seeded apart from the splits: the held-out pair 0 of the same seed has another warp
    split = gt.make_pairs("mpeg7", "heldout", 1, 0, 100.0)[0]
    assert pairs[0].warp.theta != split.warp.theta
    with pytest.raises(ValueError, match="no MPEG-7 shapes"):
        gt.make_pairs("mpeg7", "heldout", 1, 0, 100.0, classes=("nosuchclass",))
    with pytest.raises(ValueError, match="MPEG-7"):
        gt.make_pairs("kimia", "heldout", 1, 0, 100.0, classes=("device1",))


def test_flags_symmetric_sources_and_changed_outlines(source):
    a, ca = source
    warp, canvas = gt.make_warp(ca, np.random.default_rng(11), margin=8.0)
    case = gt.make_case(a, gt.render(a, warp, canvas), warp)
    assert case.gap < gt.GAP_MAX and case.symmetry > gt.SYMMETRY_MIN
    assert gt.flagged(case, case) == ""
    yy, xx = np.mgrid[0:90, 0:90]
    disc = (xx - 45) ** 2 + (yy - 45) ** 2 <= 30**2
    warp, canvas = gt.make_warp(gt.contour_of(disc), np.random.default_rng(12), margin=8.0)
    sym = gt.make_case(disc, gt.render(disc, warp, canvas), warp)
    assert sym.symmetry < gt.SYMMETRY_MIN
    assert gt.flagged(sym, sym).startswith("near-symmetric")
    # B with a part missing is not W(A): its outline is flagged as changed
    ident = gt.Warp.identity()
    b = gt.render(a, ident, a.shape)
    b[:, : a.shape[1] // 4] = False
    cut = gt.make_case(a, b, ident)
    assert cut.gap > gt.GAP_MAX and gt.flagged(cut, cut).startswith("outline changed")


def test_the_turns_report_counts_pairs_right_wrong_and_mixed(capsys):
    import correspondence_gt as bench

    # pooled seeds: the seed follows the turn, and the same pair of two seeds stays two pairs
    pids = [f"kimia:tune:{i}:x~{k}@{s}" for s in (0, 1) for i in range(3) for k in range(2)]
    # seed 0: pair 0 right at both turns, pair 1 wrong at both, pair 2 right at one turn only;
    # seed 1: all right
    means = [0.2, 0.4, 9.0, 12.0, 0.3, 40.0] + [0.1] * 6
    bench.print_turns(pids, {"m": {"clean": means}}, 2)
    out = capsys.readouterr().out
    assert "| m | clean | 6 | 4 | 1 | 1 | 0.10 / 39.70 |" in out
    assert "- m, clean: kimia:tune:2:x@0: 0.3 40.0" in out
