//! Integration tests of the matching stage through the public API only: descriptors, assignment
//! and two-shape correspondence on shapes built here.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use medialmark::lapjv;
use medialmark::Contour;
use medialmark::Point;
use medialmark::{chi2, shape_contexts, ShapeContextParams};
use medialmark::{match_inputs, MatchInput, MatchParams, Method, Pose};

/// A rounded "plus" shape r(θ) = 1 + 0.35 cos 4θ + 0.1 cos(θ − 0.5), `n` points, counter-clockwise.
fn plus(n: usize, scale: f64, start: usize) -> Vec<Point> {
    let pts: Vec<Point> = (0..n)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / n as f64;
            let r = 1.0 + 0.35 * (4.0 * t).cos() + 0.1 * (t - 0.5).cos();
            [scale * r * t.cos(), scale * r * t.sin()]
        })
        .collect();
    (0..n).map(|k| pts[(k + start) % n]).collect()
}

/// Endings inside the four arm tips (local maxima of the radius), contact points 4 indices away.
fn with_endings(contour: Vec<Point>, step: usize, params: &ShapeContextParams) -> MatchInput {
    let n = contour.len();
    let r: Vec<f64> = contour.iter().map(|p| p[0].hypot(p[1])).collect();
    let mut endings = Vec::new();
    let mut tangents = Vec::new();
    for i in 0..n {
        if (1..=4).all(|d| r[i] > r[(i + n - d) % n] && r[i] >= r[(i + d) % n]) {
            endings.push([0.75 * contour[i][0], 0.75 * contour[i][1]]);
            tangents.push([(i + n - 4) % n, (i + 4) % n]);
        }
    }
    let samples = (0..n).step_by(step).collect();
    let contour = Contour::new(contour).unwrap();
    MatchInput::new(contour, samples, endings, tangents, params).unwrap()
}

#[test]
fn restarted_and_rescaled_shape_matches_the_same_points() {
    let p = ShapeContextParams::default();
    let a = with_endings(plus(320, 10.0, 0), 4, &p);
    assert_eq!(a.endings.len(), 4);
    // Same shape, twice as large, contour starting 60 points later: sample j of b is contour
    // point 4j + 60 of a.
    let b = with_endings(plus(320, 20.0, 60), 4, &p);
    for method in [Method::Medial, Method::ShapeContext, Method::ArcLength] {
        let m = match_inputs(&a, &b, &MatchParams::default().with_method(method)).unwrap();
        assert_eq!(m.pairs.len(), 80, "{method:?}");
        for &[i, j] in &m.pairs {
            assert_eq!(
                a.samples[i],
                (b.samples[j] + 60) % 320,
                "{method:?}: {i} -> {j}"
            );
        }
        assert!(m.cost < 1e-9, "{method:?}: {}", m.cost);
        assert_eq!(m.pairs.len(), m.pair_costs.len());
    }
}

#[test]
fn matching_is_symmetric_for_generic_shapes() {
    let p = ShapeContextParams::default();
    let a = with_endings(plus(320, 10.0, 0), 4, &p);
    let stretched: Vec<Point> = plus(300, 10.0, 17)
        .iter()
        .map(|q| [1.3 * q[0], q[1]])
        .collect();
    let b = with_endings(stretched, 4, &p);
    // Symmetric in a common pose (the estimated pose is taken in a's frame).
    let fixed = MatchParams::default().with_pose(Pose::Fixed);
    let ab = match_inputs(&a, &b, &fixed).unwrap();
    let ba = match_inputs(&b, &a, &fixed).unwrap();
    assert!(!ab.fallback && !ba.fallback);
    assert!((ab.cost - ba.cost).abs() < 1e-9);
    let mut swapped: Vec<[usize; 2]> = ba.pairs.iter().map(|&[j, i]| [i, j]).collect();
    swapped.sort_unstable();
    assert_eq!(swapped, ab.pairs);
    // Pairs are in a's curve order and strictly increasing in a.
    assert!(ab.pairs.windows(2).all(|w| w[0][0] < w[1][0]));
}

#[test]
fn building_blocks_are_usable_directly() {
    let pts = plus(64, 1.0, 0);
    let sc = shape_contexts(&pts, &pts, None, &ShapeContextParams::default()).unwrap();
    assert_eq!((sc.len(), sc.bins()), (64, 60));
    assert!(chi2(sc.row(0), sc.row(0)).abs() < 1e-15);
    let cost = [3.0, 1.0, 2.0, f64::INFINITY, 0.5, 4.0];
    let asg = lapjv(&cost, 2, 3).unwrap();
    // 0->2 and 1->1 (2 + 0.5) beat 0->1, 1->2 (1 + 4) and 0->0, 1->1 (3 + 0.5); 1->0 is forbidden.
    assert_eq!(asg.row_to_col, vec![Some(2), Some(1)]);
    assert_eq!(asg.col_to_row, vec![None, Some(1), Some(0)]);
    assert!((asg.total - 2.5).abs() < 1e-12);
}
