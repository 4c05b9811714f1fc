//! Unit tests of `descriptor`.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use super::*;

fn random_points(n: usize, seed: u64) -> Vec<Point> {
    let mut s = crate::rng::SplitMix64::new(seed);
    (0..n)
        .map(|_| [s.next_f64() * 10.0 - 3.0, s.next_f64() * 7.0 + 1.0])
        .collect()
}

/// Reference implementation with atan2 and ln, as Belongie's code bins.
fn reference(points: &[Point], q: Point, angle: f64, p: &ShapeContextParams) -> Vec<f64> {
    let mean = mean_pairwise_distance(points).unwrap();
    let mut h = vec![0.0; p.bins()];
    let mut n = 0.0;
    for pt in points {
        let d = ((pt[0] - q[0]).powi(2) + (pt[1] - q[1]).powi(2)).sqrt() / mean;
        if d < 1e-9 || d >= p.r_outer {
            continue;
        }
        let rb = if p.radial_bins == 1 || d < p.r_inner {
            0
        } else {
            let f = (d / p.r_inner).ln() / (p.r_outer / p.r_inner).ln();
            1 + (f * (p.radial_bins - 1) as f64).floor() as usize
        };
        let t = ((pt[1] - q[1]).atan2(pt[0] - q[0]) - angle).rem_euclid(std::f64::consts::TAU);
        let ab = ((t / std::f64::consts::TAU * p.angular_bins as f64).floor() as usize)
            .min(p.angular_bins - 1);
        h[rb * p.angular_bins + ab] += 1.0;
        n += 1.0;
    }
    if n > 0.0 {
        h.iter_mut().for_each(|x| *x /= n);
    }
    h
}

#[test]
fn hand_computed_square() {
    // Unit square corners: pairwise distances 1,1,1,1,√2,√2 → mean (4 + 2√2)/6 ≈ 1.138.
    // From corner (0,0): (1,0) at r ≈ 0.879, angle 0; (0,1) at r ≈ 0.879, angle 90°;
    // (1,1) at r ≈ 1.243, angle 45°. Edges (×mean): 0.125, 0.25, 0.5, 1, 2 → radial bins
    // [0,.125) [.125,.25) [.25,.5) [.5,1) [1,2): r .879 → bin 3, r 1.243 → bin 4.
    // 12 sectors of 30°: 0° → 0, 90° → 3, 45° → 1.
    let sq = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]];
    let p = ShapeContextParams::default();
    let sc = shape_contexts(&sq, &sq[..1], None, &p).unwrap();
    assert_eq!(sc.len(), 1);
    assert_eq!(sc.bins(), 60);
    let h = sc.row(0);
    let third = 1.0 / 3.0;
    for (k, &v) in h.iter().enumerate() {
        let want = if k == 3 * 12 || k == 3 * 12 + 3 || k == 4 * 12 + 1 {
            third
        } else {
            0.0
        };
        assert!((v - want).abs() < 1e-12, "bin {k}: {v} vs {want}");
    }
}

#[test]
fn matches_atan2_reference_and_sums_to_one() {
    let pts = random_points(60, 7);
    for params in [
        ShapeContextParams::default(),
        ShapeContextParams::default()
            .with_radial_bins(3)
            .with_angular_bins(7)
            .with_r_outer(1.0),
        ShapeContextParams::default()
            .with_radial_bins(1)
            .with_angular_bins(1),
        ShapeContextParams::default().with_angular_bins(2),
    ] {
        let sc = shape_contexts(&pts, &pts, None, &params).unwrap();
        for (i, q) in pts.iter().enumerate() {
            let r = reference(&pts, *q, 0.0, &params);
            let row = sc.row(i);
            let diff: f64 = row.iter().zip(&r).map(|(a, b)| (a - b).abs()).sum();
            assert!(diff < 1e-12, "query {i}: {diff}");
            if r.iter().sum::<f64>() > 0.0 {
                assert!((row.iter().sum::<f64>() - 1.0).abs() < 1e-12);
            }
        }
    }
}

#[test]
fn far_queries_are_empty() {
    let pts = random_points(20, 3);
    let sc = shape_contexts(&pts, &[[1e6, 1e6]], None, &ShapeContextParams::default()).unwrap();
    assert!(sc.row(0).iter().all(|&v| v == 0.0));
    assert!(chi2(sc.row(0), sc.row(0)).abs() < 1e-15);
}

#[test]
fn translation_and_scale_invariance() {
    let pts = random_points(40, 11);
    let moved: Vec<Point> = pts
        .iter()
        .map(|p| [3.7 * p[0] - 120.0, 3.7 * p[1] + 55.5])
        .collect();
    let p = ShapeContextParams::default();
    let a = shape_contexts(&pts, &pts, None, &p).unwrap();
    let b = shape_contexts(&moved, &moved, None, &p).unwrap();
    let d: f64 = a
        .as_slice()
        .iter()
        .zip(b.as_slice())
        .map(|(x, y)| (x - y).abs())
        .sum();
    assert!(d < 1e-9, "{d}");
}

#[test]
fn rotation_invariance_with_option() {
    let pts = random_points(40, 5);
    let phi = 0.7_f64;
    let (c, s) = (phi.cos(), phi.sin());
    let rot: Vec<Point> = pts
        .iter()
        .map(|p| [c * p[0] - s * p[1], s * p[0] + c * p[1]])
        .collect();
    // Reference angle of each query: the direction to its successor, turned by 0.1 rad so
    // that the successor does not sit exactly on a sector boundary.
    let angles = |v: &[Point]| -> Vec<f64> {
        (0..v.len())
            .map(|i| {
                let q = v[(i + 1) % v.len()];
                (q[1] - v[i][1]).atan2(q[0] - v[i][0]) + 0.1
            })
            .collect()
    };
    let p = ShapeContextParams::default().with_rotation_invariant(true);
    let a = shape_contexts(&pts, &pts, Some(&angles(&pts)), &p).unwrap();
    let b = shape_contexts(&rot, &rot, Some(&angles(&rot)), &p).unwrap();
    for i in 0..pts.len() {
        // Points exactly on a sector boundary may flip by rounding; random data has none.
        assert!(chi2(a.row(i), b.row(i)) < 1e-12, "query {i}");
    }
    // Absolute angles are not rotation invariant.
    let p0 = ShapeContextParams::default();
    let a0 = shape_contexts(&pts, &pts, None, &p0).unwrap();
    let b0 = shape_contexts(&rot, &rot, None, &p0).unwrap();
    let total: f64 = (0..pts.len()).map(|i| chi2(a0.row(i), b0.row(i))).sum();
    assert!(total > 1.0, "{total}");
    // Missing angles are an error.
    assert!(shape_contexts(&pts, &pts, None, &p).is_err());
    assert!(shape_contexts(&pts, &pts, Some(&[0.0]), &p).is_err());
}

#[test]
fn chi2_properties() {
    let pts = random_points(30, 9);
    let sc = shape_contexts(&pts, &pts, None, &ShapeContextParams::default()).unwrap();
    let m = chi2_matrix(&sc, &sc);
    assert_eq!(m.len(), 900);
    for i in 0..30 {
        assert!(m[i * 30 + i].abs() < 1e-15);
        for j in 0..30 {
            let v = m[i * 30 + j];
            assert!((v - m[j * 30 + i]).abs() < 1e-15);
            assert!((-1e-15..=1.0 + 1e-12).contains(&v));
            assert!((v - chi2(sc.row(i), sc.row(j))).abs() < 1e-15);
        }
    }
    // Disjoint supports are at distance 1; a hand case.
    assert!((chi2(&[1.0, 0.0], &[0.0, 1.0]) - 1.0).abs() < 1e-15);
    // 0.5 * ((0.5-0.25)²/0.75 + (0.5-0.75)²/1.25) = 0.5 * (0.0833.. + 0.05)
    let v = chi2(&[0.5, 0.5], &[0.25, 0.75]);
    assert!((v - 0.5 * (0.0625 / 0.75 + 0.0625 / 1.25)).abs() < 1e-15);
    assert!((chi2(&[0.0, 0.0], &[0.0, 0.0])).abs() < 1e-15);
}

#[test]
fn invalid_inputs() {
    let p = ShapeContextParams::default();
    assert!(shape_contexts(&[[0.0, 0.0]], &[[0.0, 0.0]], None, &p).is_err());
    assert!(matches!(
        shape_contexts(&[[1.0, 1.0], [1.0, 1.0]], &[[0.0, 0.0]], None, &p),
        Err(Error::Degenerate(_))
    ));
    assert!(shape_contexts(&[[0.0, f64::NAN], [1.0, 1.0]], &[], None, &p).is_err());
    for bad in [
        p.clone().with_radial_bins(0),
        p.clone().with_angular_bins(0),
        p.clone().with_r_inner(0.0),
        p.clone().with_r_outer(0.1),
        p.clone().with_r_outer(f64::INFINITY),
    ] {
        assert!(matches!(
            bad.validate(),
            Err(Error::InvalidParameter { .. })
        ));
    }
}

#[test]
fn bin_counts_are_bounded() {
    // Huge bin counts used to abort the process (a failed allocation of the histograms) or
    // panic ("capacity overflow") before they reached the allocation.
    let p = ShapeContextParams::default();
    let pts = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
    for (bad, name) in [
        (p.clone().with_radial_bins(1_000_000), "radial_bins"),
        (p.clone().with_angular_bins(MAX_BINS + 1), "angular_bins"),
        (
            p.clone().with_radial_bins(1 << 62).with_angular_bins(1),
            "radial_bins",
        ),
        (p.clone().with_radial_bins(usize::MAX), "radial_bins"),
        (
            p.clone().with_radial_bins(256).with_angular_bins(256),
            "angular_bins",
        ),
    ] {
        match shape_contexts(&pts, &pts, None, &bad) {
            Err(Error::InvalidParameter { name: n, reason }) => assert_eq!(n, name, "{reason}"),
            other => panic!("{bad:?}: {other:?}"),
        }
    }
    let msg = p
        .clone()
        .with_radial_bins(1_000_000)
        .validate()
        .unwrap_err();
    assert_eq!(
        msg.to_string(),
        "invalid parameter `radial_bins`: must be at most 1024, got 1000000"
    );
    // The limits themselves are accepted.
    for ok in [
        p.clone().with_radial_bins(1).with_angular_bins(MAX_BINS),
        p.clone().with_radial_bins(16).with_angular_bins(MAX_BINS),
    ] {
        assert!(ok.validate().is_ok(), "{ok:?}");
        assert!(ok.bins() <= MAX_HISTOGRAM_BINS);
    }
}
