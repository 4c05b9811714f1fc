//! Unit tests of the matching stages (the dynamic programmes against brute force) and of whole
//! matches on synthetic shapes built here.

use super::consecutive::{consecutive_assignment, DpBuffers};
use super::cyclic::{cyclic_assignment, cyclic_assignment_within};
use super::subset::cyclic_consistent_subset;
use super::*;
use crate::descriptor::ShapeContextParams;
use crate::error::Error;
use crate::geometry::Point;
use crate::rng::SplitMix64;
use crate::testutil::contour as closed;

/// The cyclic programme by brute force over the starts (the implementation before the
/// divide and conquer): the oracle of `cyclic_assignment`.
fn cyclic_by_every_start(m: &[f64], ns: usize, nl: usize) -> (usize, f64, Vec<usize>) {
    let mut dp = DpBuffers::default();
    let mut best: Option<(f64, usize, f64, Vec<usize>)> = None;
    for s in 0..nl {
        let (c, chosen) = consecutive_assignment(
            ns - 1,
            nl - 1,
            |i, j| m[(i + 1) * nl + (s + 1 + j) % nl],
            &mut dp,
        );
        let total = m[s] + c;
        if best.as_ref().is_none_or(|b| total < b.0) {
            best = Some((total, s, c, chosen));
        }
    }
    let (_, s, c, chosen) = best.unwrap();
    (s, c, chosen)
}

/// `n` costs uniform in [0, 1), or (`ties`) in {0, 1, 2, 3}, with many exact ties.
fn random_costs(rng: &mut SplitMix64, n: usize, ties: bool) -> Vec<f64> {
    (0..n)
        .map(|_| {
            if ties {
                rng.below(4) as f64
            } else {
                rng.next_f64()
            }
        })
        .collect()
}

#[test]
fn cyclic_divide_and_conquer_equals_every_start() {
    let mut rng = SplitMix64::new(11);
    let mut cases = 0;
    for nl in 1usize..=40 {
        for ns in [1, 2, 3, nl / 3, nl / 2, nl.saturating_sub(1), nl] {
            if ns == 0 || ns > nl {
                continue;
            }
            for trial in 0..6 {
                let m = random_costs(&mut rng, ns * nl, trial % 2 == 1);
                let want = cyclic_by_every_start(&m, ns, nl);
                let got = cyclic_assignment(&m, ns, nl).unwrap();
                assert_eq!(got.0, want.0, "start, ns {ns} nl {nl} trial {trial}");
                assert_eq!(got.2, want.2, "path, ns {ns} nl {nl} trial {trial}");
                assert_eq!(got.1.to_bits(), want.1.to_bits());
                cases += 1;
            }
        }
    }
    assert!(cases > 1000);
    // Larger, chi-squared-like costs with structure (a smooth valley plus noise).
    for (ns, nl) in [(87, 672), (200, 230), (150, 150)] {
        let m: Vec<f64> = (0..ns * nl)
            .map(|k| {
                let (i, j) = (k / nl, k % nl);
                let d = (i as f64 / ns as f64 - j as f64 / nl as f64 + 0.3).rem_euclid(1.0);
                (d - 0.5).abs() + 0.2 * rng.next_f64()
            })
            .collect();
        let want = cyclic_by_every_start(&m, ns, nl);
        let got = cyclic_assignment(&m, ns, nl).unwrap();
        assert_eq!((got.0, &got.2), (want.0, &want.2), "ns {ns} nl {nl}");
    }
}

/// The banded programme by brute force over the starts `lo..=hi` (unrolled; a span of `nl` or
/// more is every start once), each short `i >= 1` kept to `band[i - 1]`: the oracle of
/// `cyclic_assignment_within`.
fn banded_by_every_start(
    m: &[f64],
    ns: usize,
    nl: usize,
    lo: usize,
    hi: usize,
    band: &[(usize, usize)],
) -> Option<(usize, f64, Vec<usize>)> {
    let hi = if hi - lo >= nl { lo + nl - 1 } else { hi };
    let mut dp = DpBuffers::default();
    let mut best: Option<(f64, usize, f64, Vec<usize>)> = None;
    for s in lo..=hi {
        let cost = |i: usize, j: usize| {
            let p = s + 1 + j;
            let (bl, bh) = band[i];
            if (bl..=bh).contains(&p) {
                m[(i + 1) * nl + p % nl]
            } else {
                f64::INFINITY
            }
        };
        let (c, chosen) = consecutive_assignment(ns - 1, nl - 1, cost, &mut dp);
        let total = m[s % nl] + c;
        if best.as_ref().is_none_or(|b| total < b.0) {
            best = Some((total, s, c, chosen));
        }
    }
    let (total, s, c, chosen) = best?;
    total.is_finite().then_some((s % nl, c, chosen))
}

#[test]
fn the_banded_programme_equals_every_start_within_its_band() {
    let mut rng = SplitMix64::new(29);
    let mut cases = 0;
    for nl in 4usize..=36 {
        for ns in [2, 3, nl / 3, nl / 2, nl - 1, nl] {
            if ns < 2 || ns > nl {
                continue;
            }
            for trial in 0..8 {
                let m = random_costs(&mut rng, ns * nl, trial % 2 == 1);
                // A band of half-width h around a proportional map shifted by u0 (one turn on).
                let h = 1 + rng.below(nl as u64 / 2) as usize;
                let u0 = nl + rng.below(nl as u64) as usize;
                let band: Vec<(usize, usize)> = (1..ns)
                    .map(|i| {
                        let u = u0 + i * nl / ns;
                        (u - h, u + h)
                    })
                    .collect();
                let (lo, hi) = (u0 - h, u0 + h);
                let want = banded_by_every_start(&m, ns, nl, lo, hi, &band);
                let got = cyclic_assignment_within(&m, ns, nl, lo, hi, Some(&band));
                assert_eq!(
                    got.as_ref().map(|g| (g.0, &g.2)),
                    want.as_ref().map(|w| (w.0, &w.2)),
                    "ns {ns} nl {nl} h {h} trial {trial}"
                );
                if let (Some(g), Some(w)) = (&got, &want) {
                    assert_eq!(g.1.to_bits(), w.1.to_bits());
                    cases += 1;
                }
            }
        }
    }
    assert!(cases > 500, "{cases}");
}

#[test]
fn the_fallback_near_a_pose_shift_finds_the_whole_contour_match() {
    // A restarted circle with a bump: the shift scan's start (the true one, 30 of 240 points
    // on) bounds the programme, and the match is the one every start gives.
    let p = ShapeContextParams::default();
    let curve: Vec<Point> = (0..240)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / 240.0;
            let r = 10.0 + 2.0 * (-(t - 1.0).powi(2) * 8.0).exp();
            [r * t.cos(), r * t.sin()]
        })
        .collect();
    let a = without_endings(curve.clone(), 3, &p);
    let b = without_endings(restart(&curve, 30), 2, &p);
    let every = |x: &MatchInput, y: &MatchInput, start: Option<f64>| {
        let mut out =
            super::dispatch::match_in_frame(x, y, &MatchParams::default(), start).unwrap();
        out.pairs.sort_unstable();
        (out.fallback, out.pairs)
    };
    let whole = every(&a, &b, None);
    assert!(whole.0);
    // b's point 210 is a's point 0.
    assert_eq!(every(&a, &b, Some(210.0 / 240.0)), whole);
    let back = every(&b, &a, None);
    assert_eq!(every(&b, &a, Some(30.0 / 240.0)), back);
    // A start far from the truth keeps the programme near it: another match.
    assert_ne!(every(&a, &b, Some(0.5 + 210.0 / 240.0)).1, whole.1);
}

#[test]
fn dp_matches_exhaustive_enumeration() {
    fn combos(n: usize, m: usize, start: usize, cur: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
        if cur.len() == m {
            out.push(cur.clone());
            return;
        }
        for j in start..n {
            cur.push(j);
            combos(n, m, j + 1, cur, out);
            cur.pop();
        }
    }
    let mut rng = SplitMix64::new(3);
    let mut buf = DpBuffers::default();
    for n in 0..=8 {
        for m in 0..=n {
            for trial in 0..5 {
                let c: Vec<f64> = (0..m * n)
                    .map(|_| {
                        if trial % 2 == 0 {
                            rng.next_f64()
                        } else {
                            rng.below(3) as f64
                        }
                    })
                    .collect();
                let (total, chosen) = consecutive_assignment(m, n, |i, j| c[i * n + j], &mut buf);
                let mut all = Vec::new();
                combos(n, m, 0, &mut Vec::new(), &mut all);
                let best = all
                    .iter()
                    .map(|s| {
                        s.iter()
                            .enumerate()
                            .map(|(i, &j)| c[i * n + j])
                            .sum::<f64>()
                    })
                    .fold(f64::INFINITY, f64::min);
                let best = if m == 0 { 0.0 } else { best };
                assert!(
                    (total - best).abs() < 1e-12,
                    "m={m} n={n}: {total} vs {best}"
                );
                assert_eq!(chosen.len(), m);
                assert!(chosen.windows(2).all(|w| w[0] < w[1]));
                assert!(chosen.iter().all(|&j| j < n));
                let s: f64 = chosen.iter().enumerate().map(|(i, &j)| c[i * n + j]).sum();
                assert!((s - total).abs() < 1e-12);
            }
        }
    }
}

#[test]
fn cyclic_subset_matches_brute_force() {
    let mut rng = SplitMix64::new(17);
    for trial in 0..300 {
        let (na, nb) = (5 + (rng.below(6) as usize), 5 + (rng.below(6) as usize));
        let k = 1 + (rng.below(7) as usize);
        let mut anchors: Vec<(usize, usize, f64)> = Vec::new();
        while anchors.len() < k {
            let p = (
                (rng.below(na as u64) as usize),
                (rng.below(nb as u64) as usize),
                rng.next_f64(),
            );
            if !anchors.iter().any(|q| q.0 == p.0 && q.1 == p.1) {
                anchors.push(p);
            }
        }
        let consistent = |set: &[usize]| -> bool {
            let mut s: Vec<usize> = set.to_vec();
            s.sort_by_key(|&i| anchors[i].0);
            if s.windows(2).any(|w| anchors[w[0]].0 == anchors[w[1]].0) {
                return false;
            }
            if s.len() <= 1 {
                return true;
            }
            // b positions must be a rotation of a strictly increasing sequence: at most one
            // descent, cyclically.
            let descents = (0..s.len())
                .filter(|&t| anchors[s[(t + 1) % s.len()]].1 <= anchors[s[t]].1)
                .count();
            descents <= 1
        };
        let mut best = (0usize, f64::INFINITY);
        for mask in 1u32..(1 << k) {
            let set: Vec<usize> = (0..k).filter(|&i| mask >> i & 1 == 1).collect();
            if consistent(&set) {
                let c: f64 = set.iter().map(|&i| anchors[i].2).sum();
                if set.len() > best.0 || (set.len() == best.0 && c < best.1) {
                    best = (set.len(), c);
                }
            }
        }
        let got = cyclic_consistent_subset(&anchors, na, nb);
        assert!(
            consistent(&got),
            "trial {trial}: inconsistent {got:?} of {anchors:?}"
        );
        let c: f64 = got.iter().map(|&i| anchors[i].2).sum();
        assert_eq!(got.len(), best.0, "trial {trial}: {anchors:?}");
        assert!((c - best.1).abs() < 1e-12, "trial {trial}");
    }
}

// ---- synthetic shapes built here (no dependency on other modules) ----

/// A closed curve r(θ) = 1 + amps[0]·cos(lobes·θ) + amps[1]·cos(θ − 1) (the second term makes
/// the lobes distinguishable), resampled to `n` points at uniform arc length, counter-clockwise
/// in (x, y) (positive signed area), starting at θ = 0.
fn star(n: usize, lobes: f64, amps: [f64; 2], scale: f64, center: Point) -> Vec<Point> {
    let m = 8 * n;
    let dense: Vec<Point> = (0..m)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / m as f64;
            let r = 1.0 + amps[0] * (lobes * t).cos() + amps[1] * (t - 1.0).cos();
            [
                center[0] + scale * r * t.cos(),
                center[1] + scale * r * t.sin(),
            ]
        })
        .collect();
    resample(&dense, n)
}

fn resample(p: &[Point], n: usize) -> Vec<Point> {
    let m = p.len();
    let mut s = vec![0.0; m + 1];
    for i in 0..m {
        s[i + 1] = s[i] + crate::geometry::dist(p[i], p[(i + 1) % m]);
    }
    let total = s[m];
    let mut out = Vec::with_capacity(n);
    let mut seg = 0;
    for k in 0..n {
        let target = total * k as f64 / n as f64;
        while s[seg + 1] < target {
            seg += 1;
        }
        let f = (target - s[seg]) / (s[seg + 1] - s[seg]);
        let (a, b) = (p[seg], p[(seg + 1) % m]);
        out.push([a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]);
    }
    out
}

/// Endings at local maxima of the distance to the centroid (lobe tips), placed at the centre
/// of the osculating-ish disc: `depth` inward along the direction to the centroid; contact
/// points `spread` indices either side of the tip.
fn endings_of(contour: &[Point], spread: usize) -> (Vec<Point>, Vec<[usize; 2]>) {
    let n = contour.len();
    let c = crate::geometry::area_centroid(contour);
    let r: Vec<f64> = contour
        .iter()
        .map(|p| crate::geometry::dist(*p, c))
        .collect();
    let w = 5;
    let mut e = Vec::new();
    let mut t = Vec::new();
    for i in 0..n {
        if (1..=w).all(|d| r[i] > r[(i + n - d) % n] && r[i] >= r[(i + d) % n]) {
            let p = contour[i];
            let f = 0.3;
            e.push([p[0] + f * (c[0] - p[0]), p[1] + f * (c[1] - p[1])]);
            t.push([(i + n - spread) % n, (i + spread) % n]);
        }
    }
    (e, t)
}

fn input_from(
    contour: Vec<Point>,
    step: usize,
    offset: usize,
    p: &ShapeContextParams,
) -> MatchInput {
    let samples: Vec<usize> = (offset..contour.len()).step_by(step).collect();
    let (e, t) = endings_of(&contour, 6);
    MatchInput::new(closed(contour), samples, e, t, p).unwrap()
}

/// An input with every `step`-th contour point a sample and no medial endings (so its matches
/// take the whole-contour fallback).
fn without_endings(contour: Vec<Point>, step: usize, p: &ShapeContextParams) -> MatchInput {
    let samples = (0..contour.len()).step_by(step).collect();
    MatchInput::new(closed(contour), samples, vec![], vec![], p).unwrap()
}

fn restart(c: &[Point], r: usize) -> Vec<Point> {
    (0..c.len()).map(|k| c[(k + r) % c.len()]).collect()
}

fn shape_a() -> Vec<Point> {
    star(400, 5.0, [0.3, 0.15], 50.0, [100.0, 80.0])
}

#[test]
fn identity_match_is_diagonal_with_zero_cost() {
    let p = ShapeContextParams::default();
    let a = input_from(shape_a(), 4, 0, &p);
    assert!(a.endings.len() >= 4, "{} endings", a.endings.len());
    for method in [Method::Medial, Method::ShapeContext, Method::ArcLength] {
        let m = match_inputs(&a, &a, &MatchParams::default().with_method(method)).unwrap();
        assert_eq!(m.pairs.len(), a.samples.len(), "{method:?}");
        assert!(m.pairs.iter().all(|&[i, j]| i == j), "{method:?}");
        assert!(m.cost.abs() < 1e-12, "{method:?}: {}", m.cost);
        assert!(!m.fallback);
    }
    let m = match_inputs(&a, &a, &MatchParams::default()).unwrap();
    assert_eq!(m.ending_matches.len(), a.endings.len());
    assert!(m.ending_matches.iter().all(|&[i, j]| i == j));
    assert_eq!(m.segments.len(), m.anchors.len());
}

/// Restarting the contour (other start index) and shifting the samples: matched positions
/// must be the same points.
#[test]
fn invariant_to_start_point() {
    let p = ShapeContextParams::default();
    let ca = shape_a();
    let a = input_from(ca.clone(), 4, 0, &p);
    for r in [4usize, 100, 236] {
        let b = input_from(restart(&ca, r), 4, 0, &p);
        for method in [Method::Medial, Method::ArcLength, Method::ShapeContext] {
            let m = match_inputs(&a, &b, &MatchParams::default().with_method(method)).unwrap();
            assert_eq!(
                m.pairs.len(),
                100,
                "{method:?} r={r} {:?} {:?}",
                m.anchors,
                m.segments
            );
            for &[i, j] in &m.pairs {
                let pa = a.contour[a.samples[i]];
                let pb = b.contour[b.samples[j]];
                assert!(
                    crate::geometry::dist(pa, pb) < 1e-9,
                    "{method:?} r={r}: {i}->{j}"
                );
            }
            // The 128 evenly spaced reference points of a restarted 400-point contour are
            // a different (phase-shifted) subset, so the histograms differ slightly.
            assert!(m.cost / 100.0 < 0.02, "{method:?} r={r}: cost {}", m.cost);
        }
    }
}

/// A deformed, scaled, translated, restarted version with another sample count.
fn shape_b() -> Vec<Point> {
    restart(&star(360, 5.0, [0.25, 0.2], 80.0, [-40.0, 10.0]), 77)
}

fn cyclically_monotone(pairs: &[[usize; 2]], nb: usize) -> bool {
    let k = pairs.len();
    let descents = (0..k)
        .filter(|&t| {
            let (x, y) = (pairs[t][1], pairs[(t + 1) % k][1]);
            (y + nb - x) % nb == 0
        })
        .count();
    let wraps = (0..k)
        .filter(|&t| pairs[(t + 1) % k][1] < pairs[t][1])
        .count();
    descents == 0 && wraps <= 1
}

#[test]
fn deformed_shape_matches_in_order_and_symmetrically() {
    let p = ShapeContextParams::default();
    let a = input_from(shape_a(), 4, 0, &p);
    let b = input_from(shape_b(), 4, 1, &p);
    assert_eq!(b.samples.len(), 90);
    let ab = match_inputs(&a, &b, &MatchParams::default()).unwrap();
    assert!(!ab.fallback);
    assert_eq!(ab.pairs.len(), 90);
    assert!(cyclically_monotone(&ab.pairs, b.samples.len()));
    assert!(ab.anchors.len() >= 4, "{:?}", ab.anchors);
    // Matched points point the same way from the centroids (same lobe): the shapes differ by
    // scale and translation only up to the deformation.
    let (ca, cb) = (
        crate::geometry::area_centroid(&a.contour),
        crate::geometry::area_centroid(&b.contour),
    );
    let mut worst: f64 = 0.0;
    for &[i, j] in &ab.pairs {
        let pa = a.contour[a.samples[i]];
        let pb = b.contour[b.samples[j]];
        let ta = (pa[1] - ca[1]).atan2(pa[0] - ca[0]);
        let tb = (pb[1] - cb[1]).atan2(pb[0] - cb[0]);
        let d = (ta - tb).rem_euclid(std::f64::consts::TAU);
        worst = worst.max(d.min(std::f64::consts::TAU - d));
    }
    assert!(worst < 0.25, "worst angular offset {worst}");

    // Symmetric in a common pose (the estimated pose is a's frame, so not bit-symmetric).
    for method in [Method::Medial, Method::XieHeng] {
        let fixed = MatchParams::default()
            .with_pose(Pose::Fixed)
            .with_method(method);
        let ab = match_inputs(&a, &b, &fixed).unwrap();
        let ba = match_inputs(&b, &a, &fixed).unwrap();
        assert!(
            (ab.cost - ba.cost).abs() < 1e-9,
            "{method:?}: {} vs {}",
            ab.cost,
            ba.cost
        );
        let mut swapped: Vec<[usize; 2]> = ba.pairs.iter().map(|&[j, i]| [i, j]).collect();
        swapped.sort_unstable();
        assert_eq!(swapped, ab.pairs, "{method:?}");
    }
}

#[test]
fn rotation_invariant_option_handles_rotated_shapes() {
    let p = ShapeContextParams::default().with_rotation_invariant(true);
    let ca = shape_a();
    let phi = 0.9_f64;
    let (c, s) = (phi.cos(), phi.sin());
    let rot: Vec<Point> = restart(&ca, 52)
        .iter()
        .map(|q| [c * q[0] - s * q[1] + 7.0, s * q[0] + c * q[1] - 3.0])
        .collect();
    let a = input_from(ca.clone(), 4, 0, &p);
    let b = input_from(rot, 4, 0, &p);
    let params = MatchParams::default().with_shape_context(p.clone());
    let m = match_inputs(&a, &b, &params).unwrap();
    assert!(!m.fallback);
    for &[i, j] in &m.pairs {
        // sample j of b is contour point (4j + 52) of a
        let k = (b.samples[j] + 52) % ca.len();
        assert_eq!(a.samples[i], k, "{i} -> {j}");
    }
    // Absolute angles (the default) would be fooled; the inputs must agree with the params.
    assert!(matches!(
        match_inputs(&a, &b, &MatchParams::default()),
        Err(Error::InvalidParameter { .. })
    ));
}

#[test]
fn circle_falls_back_to_cyclic_dp() {
    let p = ShapeContextParams::default();
    let circle: Vec<Point> = (0..240)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / 240.0;
            [10.0 * t.cos(), 10.0 * t.sin()]
        })
        .collect();
    let a = without_endings(circle.clone(), 3, &p);
    let b = without_endings(restart(&circle, 30), 4, &p);
    let m = match_inputs(&a, &b, &MatchParams::default()).unwrap();
    assert!(m.fallback);
    assert_eq!(m.pairs.len(), 60);
    assert!(cyclically_monotone(&m.pairs, 60));
    assert_eq!(m.segments.len(), 1);
    let ba = match_inputs(&b, &a, &MatchParams::default()).unwrap();
    assert!(ba.fallback);
    assert_eq!(ba.pairs.len(), 60);
}

#[test]
fn unmatched_endings_and_dummy_cost() {
    let p = ShapeContextParams::default();
    let a = input_from(shape_a(), 4, 0, &p);
    let b = input_from(shape_b(), 4, 1, &p);
    // dummy_cost 0: nothing matched → fallback.
    let m = match_inputs(&a, &b, &MatchParams::default().with_dummy_cost(0.0)).unwrap();
    assert!(m.ending_assignment.is_empty() && m.fallback);
    assert_eq!(m.pairs.len(), 90);
    // A surplus ending in a stays unmatched.
    let mut a2 = a.clone();
    let extra = MatchInput::new(
        a.contour.clone(),
        a.samples.clone(),
        [a.endings.clone(), vec![[100.0, 80.0]]].concat(),
        [a.tangents.clone(), vec![[10, 20]]].concat(),
        &p,
    )
    .unwrap();
    a2.clone_from(&extra);
    let m = match_inputs(
        &a2,
        &b,
        &MatchParams::default().with_dummy_cost(f64::INFINITY),
    )
    .unwrap();
    assert_eq!(
        m.ending_assignment.len(),
        b.endings.len().min(a2.endings.len())
    );
    assert_eq!(m.ending_cost.len(), a2.endings.len() * b.endings.len());
}

#[test]
fn invalid_inputs_are_rejected() {
    let p = ShapeContextParams::default();
    let c = shape_a();
    assert!(MatchInput::new(closed(c.clone()), vec![0, 1], vec![], vec![], &p).is_err());
    assert!(MatchInput::new(closed(c.clone()), vec![0, 5, 5, 9], vec![], vec![], &p).is_err());
    assert!(MatchInput::new(closed(c.clone()), vec![0, 5, 400], vec![], vec![], &p).is_err());
    assert!(MatchInput::new(
        closed(c.clone()),
        vec![0, 5, 9],
        vec![[0.0, 0.0]],
        vec![],
        &p
    )
    .is_err());
    assert!(MatchInput::new(
        closed(c.clone()),
        vec![0, 5, 9],
        vec![[0.0, 0.0]],
        vec![[0, 400]],
        &p
    )
    .is_err());
    let rev: Vec<Point> = c.iter().rev().copied().collect();
    assert!(MatchInput::new(closed(rev), vec![0, 5, 9], vec![], vec![], &p).is_err());
    let a = input_from(c, 4, 0, &p);
    let mut bad = a.clone();
    bad.samples.pop();
    assert!(matches!(
        match_inputs(&a, &bad, &MatchParams::default()),
        Err(Error::InvalidInput(_))
    ));
    assert!(match_inputs(&a, &a, &MatchParams::default().with_dummy_cost(f64::NAN)).is_err());
}

/// A `b` table built once and given to every match of that `b` (the groupwise cost table)
/// gives the match built without it, field for field, in every pose setting that turns `b`.
#[test]
fn a_given_turnable_table_gives_the_same_match() {
    let p = ShapeContextParams::default();
    let a = input_from(shape_a(), 4, 0, &p);
    // b turned by 100° and offering more candidates than a has samples (the sparse screen).
    let turned: Vec<Point> = shape_b()
        .iter()
        .map(|q| {
            let (s, c) = 100f64.to_radians().sin_cos();
            [c * q[0] - s * q[1], s * q[0] + c * q[1]]
        })
        .collect();
    let b = input_from(turned, 2, 1, &p);
    for params in [
        MatchParams::default(),
        MatchParams::default().with_pose_candidates(1),
        MatchParams::default()
            .with_refine(false)
            .with_pose_candidates(1),
        MatchParams::default().with_reflection(true),
        MatchParams::default().with_pose(Pose::Near(1.7)),
        MatchParams::default()
            .with_pose(Pose::Fixed)
            .with_reflection(true),
        MatchParams::default().with_pose(Pose::Fixed),
    ] {
        let table = turnable_for(&b, &params).unwrap();
        assert_eq!(
            table.is_some(),
            params.pose != Pose::Fixed || params.reflection
        );
        let given = match_inputs_with(&a, &b, [None, table.as_ref()], &params).unwrap();
        let built = match_inputs(&a, &b, &params).unwrap();
        assert_eq!(given, built, "{params:?}");
    }
}

/// [`match_shapes`] bins its inputs' own descriptors from the tables the pose search turns
/// them with: they equal [`Shape::match_input`](crate::Shape::match_input)'s, and so does the
/// match, with and without a pose to estimate.
#[test]
fn match_shapes_takes_the_descriptors_from_the_tables_and_matches_alike() {
    use crate::{Shape, ShapeParams};
    let shapes: Vec<Shape> = crate::synthetic::hand_family(3, 5)
        .iter()
        .map(|h| Shape::from_points(h, &ShapeParams::default()).unwrap())
        .collect();
    for params in [
        MatchParams::default(),
        MatchParams::default().with_reflection(true),
        MatchParams::default().with_pose(Pose::Fixed),
        MatchParams::default().with_method(Method::ShapeContext),
    ] {
        for (i, j) in [(0, 1), (2, 0)] {
            let (ia, ib, m) =
                match_shapes(&shapes[i], &shapes[j], 1.0 / 3.0, None, 4, &params).unwrap();
            let sc = &params.shape_context;
            let a = shapes[i].match_input(ia.samples.clone(), sc).unwrap();
            let b = shapes[j].match_input(ib.samples.clone(), sc).unwrap();
            for (x, y) in [(&ia, &a), (&ib, &b)] {
                assert_eq!(x.descriptors.as_slice(), y.descriptors.as_slice());
                assert_eq!(
                    x.ending_descriptors.as_slice(),
                    y.ending_descriptors.as_slice()
                );
                assert_eq!(
                    x.tangent_descriptors.as_slice(),
                    y.tangent_descriptors.as_slice()
                );
                assert_eq!(x.scale.to_bits(), y.scale.to_bits());
            }
            assert_eq!(
                m,
                match_inputs(&a, &b, &params).unwrap(),
                "{params:?} {i}-{j}"
            );
        }
    }
}

/// The shift scan's candidates: past the best `count`, every peak that fits about as well as
/// the best (a near-symmetric shape's copies, any of which may be the right one); an
/// asymmetric shape's weaker peaks are not taken, nor anything past one candidate.
#[test]
fn every_copy_of_a_near_symmetric_shape_is_a_pose_candidate() {
    let p = ShapeContextParams::default();
    let turn = |c: Vec<Point>, deg: f64| -> Vec<Point> {
        let (s, co) = deg.to_radians().sin_cos();
        c.iter()
            .map(|q| [co * q[0] - s * q[1], s * q[0] + co * q[1]])
            .collect()
    };
    // Eight lobes (the scan's 128 points fall alike on every copy), a faint lopsidedness, and
    // b's lobes a little deeper: the copies' fits differ in the sixth digit, and the best fit's
    // misfit is larger than that.
    let a = input_from(star(480, 8.0, [0.3, 0.001], 50.0, [0.0, 0.0]), 4, 0, &p);
    let deeper = star(480, 8.0, [0.31, 0.001], 50.0, [0.0, 0.0]);
    let b = input_from(turn(deeper, 100.0), 4, 0, &p);
    let found = pose::candidates(&a, &b, false, 4);
    assert_eq!(found.len(), 8, "{found:?}");
    assert_eq!(pose::candidates(&a, &b, false, 1).len(), 1);
    // With the mirror image too, its copies fit as well as the unmirrored ones: as many as
    // are allowed.
    let both = pose::candidates(&a, &b, true, 4);
    assert_eq!(both.len(), pose::MAX_CANDIDATES);
    let mut hands = crate::synthetic::hand_family(2, 7);
    let b = input_from(turn(hands.pop().expect("two hands"), 100.0), 4, 0, &p);
    let a = input_from(hands.pop().expect("two hands"), 4, 0, &p);
    assert!(pose::candidates(&a, &b, false, 4).len() <= 4);
}

/// The refinement started from the ranking energy's path (what a pose-searching match hands
/// it) places every partner where the refinement run from scratch does.
#[test]
fn the_refinement_from_the_ranking_pass_equals_the_one_from_scratch() {
    let p = ShapeContextParams::default();
    let a = input_from(shape_a(), 4, 0, &p);
    // Unlike outlines (five lobes against a lopsided seven), so that the registration's path
    // strays from the medial map.
    let b = input_from(star(440, 7.0, [0.25, 0.3], 45.0, [10.0, -5.0]), 4, 2, &p);
    let fixed = MatchParams::default().with_pose(Pose::Fixed);
    let m = match_inputs(&a, &b, &fixed).unwrap();
    let pairs = m.pairs.clone();
    let (_, path) =
        refine::energy_and_path(&a, &b, &pairs, 256, refine::REFINE_BAND).expect("an energy");
    // The ranking's passes are the coarse stage's, node for node ...
    assert_eq!(Some(path.knots()), refine::coarse_knots(&a, &b, &pairs));
    // ... so the refinement started from them is the one from scratch.
    let scratch = refine::refine(&a, &b, &pairs, None).expect("refined");
    let reused = refine::refine(&a, &b, &pairs, Some(&path)).expect("refined");
    assert_eq!(scratch, reused);
    // and its cost is the ranking's energy, which a fixed-pose match reports
    let energy = refine::energy(&a, &b, &pairs, 256, refine::REFINE_BAND).expect("an energy");
    assert_eq!(scratch.1, energy);
    assert_eq!(m.energy, Some(energy));
    // A path from another grid is not those passes (and is not taken for them).
    let (_, other) =
        refine::energy_and_path(&a, &b, &pairs, 128, refine::REFINE_BAND).expect("an energy");
    assert_ne!(Some(other.knots()), refine::coarse_knots(&a, &b, &pairs));
    assert_eq!(refine::refine(&a, &b, &pairs, Some(&other)), Some(scratch));
}

/// The ranking energy is the registration's cost, not that of the point the first pass is
/// closed at: with the medial map off near `a`'s point 0 by 8 % of the perimeter (and right
/// elsewhere), the energy of a shape against itself stays near 0, where the first pass alone,
/// forced through the wrong partner, costs many times as much (0.148 against 0.00035 when
/// written).
#[test]
fn the_pose_energy_does_not_keep_the_error_of_the_map_at_the_first_point() {
    let p = ShapeContextParams::default();
    let contour = shape_a();
    let shift = (0.08 * contour.len() as f64).round() as usize;
    let a = input_from(contour, 4, 0, &p);
    let ns = a.samples.len();
    // The identity, but the samples before contour point `shift` all matched to the first
    // sample at or past it (the map stays non-decreasing).
    let past = a.samples.iter().position(|&q| q >= shift).unwrap();
    let pairs: Vec<[usize; 2]> = (0..ns).map(|i| [i, i.max(past)]).collect();
    let identity: Vec<[usize; 2]> = (0..ns).map(|i| [i, i]).collect();
    let band = refine::REFINE_BAND;
    let exact = refine::energy(&a, &a, &identity, 256, band).unwrap();
    assert!(exact.abs() < 1e-12, "{exact}");
    let off = refine::first_pass_cost(&a, &a, &pairs, 256, band).unwrap();
    let energy = refine::energy(&a, &a, &pairs, 256, band).unwrap();
    assert!(energy < 0.01 * off, "energy {energy}, first pass {off}");
}

/// The mirror check: a hand's mirror image fits a hand far better mirrored, a turned copy
/// does not, and the check changes nothing but the margin (it never chooses a mirrored pose).
#[test]
fn the_mirror_check_tells_a_mirror_image_and_changes_nothing_else() {
    use crate::{Shape, ShapeParams};
    let hands = crate::synthetic::hand_family(2, 5);
    let shape = |pts: &[Point]| Shape::from_points(pts, &ShapeParams::default()).unwrap();
    let a = shape(&hands[0]);
    let t = 0.9f64;
    let turned: Vec<Point> = hands[1]
        .iter()
        .map(|p| {
            [
                t.cos() * p[0] - t.sin() * p[1],
                t.sin() * p[0] + t.cos() * p[1],
            ]
        })
        .collect();
    let mirror: Vec<Point> = hands[1]
        .iter()
        .rev()
        .map(|p| [300.0 - p[0], p[1]])
        .collect();
    let checked = MatchParams::default().with_mirror_check(true);
    let margin = |b: &Shape, params: &MatchParams| {
        let (_, _, m) = match_shapes(&a, b, 1.0 / 3.0, None, 4, params).unwrap();
        m
    };
    for (b, mirrored) in [(shape(&turned), false), (shape(&mirror), true)] {
        let plain = margin(&b, &MatchParams::default());
        let with = margin(&b, &checked);
        assert_eq!(plain.mirror_margin, None);
        let mm = with.mirror_margin.unwrap();
        if mirrored {
            assert!(mm < 0.5, "mirror image: margin {mm}");
        } else {
            assert!(mm > 1.0, "turned copy: margin {mm}");
        }
        assert!(!with.reflected);
        assert_eq!(
            Correspondence {
                mirror_margin: None,
                ..with
            },
            plain
        );
    }
    // No check where it means nothing: with reflection, in a fixed pose, one candidate.
    let b = shape(&mirror);
    for params in [
        checked.clone().with_reflection(true),
        checked.clone().with_pose(Pose::Fixed),
        checked.clone().with_pose_candidates(1),
    ] {
        assert_eq!(margin(&b, &params).mirror_margin, None, "{params:?}");
    }
}
