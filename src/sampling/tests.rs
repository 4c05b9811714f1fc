//! Unit tests of the sampling stage.

use super::reference::gamma_sample_reference;
use super::*;
use crate::lfs::local_feature_size;
use crate::medial::{medial_axis, MedialParams};
use crate::rng::SplitMix64;
use crate::testutil::{circle, contour, ellipse, hand, star};

fn lfs_of(c: &Contour) -> Vec<f64> {
    let sk = medial_axis(c, &MedialParams::default()).unwrap();
    local_feature_size(c, &sk).unwrap()
}

#[test]
fn gamma_condition_holds_and_count_decreases() {
    for c in [
        ellipse(200.0, 100.0, 1500),
        star(100.0, 0.3, 1500),
        hand(1500),
    ] {
        let lfs = lfs_of(&c);
        let mut prev = usize::MAX;
        for g in [0.1, 0.2, 0.3, 0.5, 0.8] {
            let s = gamma_sample(&c, &lfs, g).unwrap();
            assert!(satisfies_gamma(&c, &lfs, &s, g));
            assert!(s.windows(2).all(|w| w[0] < w[1]));
            assert!(s.len() <= prev, "gamma {g}: {} > {prev}", s.len());
            prev = s.len();
        }
    }
}

#[test]
fn gamma_sample_is_start_invariant() {
    let c = hand(1200);
    let lfs = lfs_of(&c);
    let s0 = gamma_sample(&c, &lfs, 0.4).unwrap();
    for shift in [1usize, 137, 600] {
        let mut c2 = c.to_vec();
        c2.rotate_left(shift);
        let c2 = contour(c2);
        let mut l2 = lfs.clone();
        l2.rotate_left(shift);
        let s2 = gamma_sample(&c2, &l2, 0.4).unwrap();
        let mut back: Vec<usize> = s2.iter().map(|&q| (q + shift) % c.len()).collect();
        back.sort_unstable();
        assert_eq!(back, s0, "shift {shift}");
    }
}

/// Minimum number of arcs (each a bitmask) covering all n points, by brute force.
fn brute_min(masks: &[u32], n: usize) -> usize {
    let full = (1u32 << n) - 1;
    let mut best = n;
    for sub in 1u32..(1 << n) {
        if sub.count_ones() as usize >= best {
            continue;
        }
        let mut cov = 0;
        for (q, m) in masks.iter().enumerate() {
            if sub >> q & 1 == 1 {
                cov |= m;
            }
        }
        if cov == full {
            best = sub.count_ones() as usize;
        }
    }
    best
}

#[test]
fn gamma_sample_is_minimal_on_small_cases() {
    let mut st = SplitMix64::new(42);
    for trial in 0..40 {
        let n = 12 + trial % 5;
        let c = crate::testutil::noisy_circle(10.0, 0.1, n, trial as u64 + 1);
        let lfs: Vec<f64> = (0..n).map(|_| 3.0 + 25.0 * st.next_f64()).collect();
        let g = 0.2 + 0.6 * st.next_f64();
        let s = gamma_sample(&c, &lfs, g).unwrap();
        assert!(satisfies_gamma(&c, &lfs, &s, g));
        // Ball masks: the brute-force optimum of the actual condition.
        let ball: Vec<u32> = (0..n)
            .map(|q| {
                (0..n)
                    .filter(|&p| dist(c[p], c[q]) <= g * lfs[q])
                    .fold(0u32, |m, p| m | 1 << p)
            })
            .collect();
        let opt_ball = brute_min(&ball, n);
        // Arc masks (contiguous part around q): what the algorithm optimises.
        let arc: Vec<u32> = (0..n)
            .map(|q| {
                let mut m = 1u32 << q;
                for d in 1..n {
                    let p = (q + d) % n;
                    if dist(c[p], c[q]) > g * lfs[q] {
                        break;
                    }
                    m |= 1 << p;
                }
                for d in 1..n {
                    let p = (q + n - d) % n;
                    if dist(c[p], c[q]) > g * lfs[q] {
                        break;
                    }
                    m |= 1 << p;
                }
                m
            })
            .collect();
        let opt_arc = brute_min(&arc, n);
        assert_eq!(s.len(), opt_arc, "trial {trial}");
        assert!(opt_ball <= opt_arc);
        if ball == arc {
            assert_eq!(s.len(), opt_ball, "trial {trial}");
        }
    }
}

#[test]
fn gamma_sample_matches_reference() {
    let mut st = SplitMix64::new(7);
    let mut shapes: Vec<(Contour, Vec<f64>)> = Vec::new();
    for c in [
        ellipse(200.0, 100.0, 900),
        star(100.0, 0.3, 1100),
        hand(1300),
        circle(50.0, 700),
    ] {
        let l = lfs_of(&c);
        shapes.push((c, l));
    }
    for t in 0..60u64 {
        let n = 20 + (st.next_f64() * 400.0) as usize;
        let c = crate::testutil::noisy_circle(30.0, 0.15, n, t + 1);
        // rough, non-smooth LFS values make arcs of very different lengths
        let lfs: Vec<f64> = (0..n).map(|_| 1.0 + 40.0 * st.next_f64()).collect();
        shapes.push((c, lfs));
    }
    for (k, (c, lfs)) in shapes.iter().enumerate() {
        for _ in 0..4 {
            let g = 0.05 + 0.9 * st.next_f64();
            let new = gamma_sample(c, lfs, g);
            let old = gamma_sample_reference(c, lfs, g);
            match (new, old) {
                (Ok(a), Ok(b)) => assert_eq!(a, b, "shape {k}, gamma {g}"),
                (a, b) => assert_eq!(a.is_err(), b.is_err(), "shape {k}"),
            }
        }
    }
}

#[test]
fn circle_gamma_count_matches_geometry() {
    // On a circle of radius R with LFS = R, a sample covers an arc of half-angle
    // 2 asin(gamma / 2), so the minimum count is about pi / (2 asin(gamma / 2)).
    let c = circle(100.0, 2000);
    let lfs = vec![100.0; c.len()];
    for g in [0.2, 0.5] {
        let s = gamma_sample(&c, &lfs, g).unwrap();
        let ideal = std::f64::consts::PI / (2.0 * (g / 2.0f64).asin());
        assert!(
            (s.len() as f64 - ideal.ceil()).abs() <= 1.0,
            "{} vs {ideal}",
            s.len()
        );
    }
}

#[test]
fn even_and_curvature_samples() {
    let c = crate::testutil::rectangle(300.0, 150.0, 0.0, 1800);
    let e = even_sample(&c, 9).unwrap();
    assert_eq!(e.len(), 9);
    assert_eq!(e[0], 0);
    assert!(e.windows(2).all(|w| w[0] < w[1]));
    for w in e.windows(2) {
        assert!((w[1] - w[0]) as i64 - 200 <= 1);
    }
    assert_eq!(even_sample(&c, c.len()).unwrap().len(), c.len());
    let k = curvature_sample(&c, 4).unwrap();
    assert_eq!(k.len(), 4);
    for &q in &k {
        let p = c[q];
        let d = [[0.0, 0.0], [300.0, 0.0], [300.0, 150.0], [0.0, 150.0]]
            .iter()
            .map(|&x| dist(p, x))
            .fold(f64::INFINITY, f64::min);
        assert!(d < 3.0, "{p:?}");
    }
    let circ = circle(50.0, 500);
    let k = curvature_sample(&circ, 10).unwrap();
    assert_eq!(k.len(), 10);
    assert!(k.windows(2).all(|w| w[0] < w[1]));
}

#[test]
fn errors() {
    let c = circle(10.0, 40);
    let lfs = vec![10.0; 40];
    for g in [0.0, 1.0, -0.5, f64::NAN] {
        assert!(matches!(
            gamma_sample(&c, &lfs, g),
            Err(Error::InvalidParameter { name: "gamma", .. })
        ));
    }
    assert!(matches!(
        gamma_sample(&c, &lfs[..39], 0.5),
        Err(Error::InvalidInput(_))
    ));
    let mut bad = lfs.clone();
    bad[3] = 0.0;
    assert!(matches!(
        gamma_sample(&c, &bad, 0.5),
        Err(Error::InvalidInput(_))
    ));
    bad[3] = f64::INFINITY;
    assert!(matches!(
        gamma_sample(&c, &bad, 0.5),
        Err(Error::InvalidInput(_))
    ));
    assert!(even_sample(&c, 0).is_err());
    assert!(even_sample(&c, 41).is_err());
    assert!(curvature_sample(&c, 0).is_err());
    assert!(!satisfies_gamma(&c, &lfs, &[40], 0.5));
    assert!(!satisfies_gamma(&c, &lfs, &[], 0.5));
}

#[test]
fn timing_report() {
    let c = hand(2000);
    let lfs = lfs_of(&c);
    let t0 = std::time::Instant::now();
    let s = gamma_sample(&c, &lfs, 0.3).unwrap();
    let dt = t0.elapsed().as_secs_f64();
    let sk = medial_axis(&c, &MedialParams::default()).unwrap();
    let t1 = std::time::Instant::now();
    let _ = local_feature_size(&c, &sk).unwrap();
    let dl = t1.elapsed().as_secs_f64();
    eprintln!(
        "hand 2000 points: gamma_sample(0.3) {:.3} ms -> {} samples; local_feature_size {:.3} ms",
        dt * 1e3,
        s.len(),
        dl * 1e3
    );
}
