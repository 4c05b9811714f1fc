//! Unit tests of groupwise landmarking.

use super::consensus::consensus_outliers;
use super::*;
use crate::error::Error;
use crate::matching::{MatchParams, Method};
use crate::shape::Shape;

#[test]
fn consensus_needs_agreeing_rotations_and_picks_the_turned_ones() {
    let pi = std::f64::consts::PI;
    // Pre-aligned, one flipped: the flipped one (not the reference) is the outlier.
    let rot = [0.0, 0.05, -0.04, pi, 0.02, 0.01];
    let (mean, out) = consensus_outliers(&rot, 0).unwrap();
    assert!(mean.abs() < 0.1);
    assert_eq!(out, vec![3]);
    // The reference is never an outlier, however it is turned: nothing to re-match.
    assert!(consensus_outliers(&[pi, 0.0, 0.05, -0.04, 0.02, 0.01], 0).is_none());
    // Arbitrary poses do not agree.
    let spread: Vec<f64> = (0..8).map(|k| k as f64 * pi / 4.0).collect();
    assert!(consensus_outliers(&spread, 0).is_none());
}
use crate::shape::ShapeParams;
use crate::synthetic;

fn hands(n: usize) -> Vec<Shape> {
    synthetic::hand_family(n, 3)
        .iter()
        .map(|p| Shape::from_points(p, &ShapeParams::default()).unwrap())
        .collect()
}

#[test]
fn every_shape_gets_all_landmarks_and_reference_is_itself() {
    let shapes = hands(4);
    let lm = landmark(&shapes, &GroupwiseParams::default(), None).unwrap();
    let l = lm.reference_samples.len();
    assert!(l > 10);
    assert!(lm.points.iter().all(|p| p.len() == l));
    let r = lm.reference;
    let c = shapes[r].contour();
    for (p, &i) in lm.points[r].iter().zip(&lm.reference_samples) {
        assert!(crate::geometry::dist(*p, c[i]) < 1e-12);
    }
    // Landmarks lie on their shapes' contours.
    for (k, s) in shapes.iter().enumerate() {
        let c = s.contour();
        for p in &lm.points[k] {
            let d = c
                .iter()
                .map(|q| crate::geometry::dist(*p, *q))
                .fold(f64::INFINITY, f64::min);
            assert!(d < 2.0 * s.perimeter() / c.len() as f64);
        }
    }
    assert_eq!(lm.costs.len(), 16);
    assert_eq!(lm.cost_rows, vec![0, 1, 2, 3]);
    assert!((0..4).all(|i| lm.costs[i * 4 + i] == 0.0));
}

#[test]
fn same_result_on_one_thread_and_many() {
    let shapes = hands(5);
    let params = GroupwiseParams::default();
    let many = landmark(&shapes, &params, None).unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let one = pool.install(|| landmark(&shapes, &params, None).unwrap());
    assert_eq!(one.reference, many.reference);
    assert_eq!(one.costs, many.costs);
    assert_eq!(one.points, many.points);
}

#[test]
fn drop_keeps_only_common_samples() {
    let shapes = hands(4);
    let params = GroupwiseParams::default().with_unmatched(Unmatched::Drop);
    let lm = landmark(&shapes, &params, None).unwrap();
    assert!(lm.matched.iter().all(|m| m.iter().all(|&x| x)));
    let all = landmark(&shapes, &GroupwiseParams::default(), None).unwrap();
    assert!(lm.reference_samples.len() <= all.reference_samples.len());
}

#[test]
fn progress_counts_every_match_and_cancel_stops() {
    let shapes = hands(3);
    let p = Progress::new();
    landmark(&shapes, &GroupwiseParams::default(), Some(&p)).unwrap();
    // 6 matches choose the reference, 2 transfers follow.
    assert_eq!(p.get(), (8, 8));
    let q = Progress::new();
    q.cancel();
    let e = landmark(&shapes, &GroupwiseParams::default(), Some(&q)).unwrap_err();
    assert!(matches!(e, Error::Cancelled));
}

#[test]
fn baselines_use_one_count() {
    let shapes = hands(3);
    let params = GroupwiseParams::default()
        .with_matching(MatchParams::default().with_method(Method::ArcLength))
        .with_samples(Some(40));
    let lm = landmark(&shapes, &params, None).unwrap();
    assert_eq!(lm.reference_samples.len(), 40);
    assert!(lm.matched.iter().all(|m| m.iter().all(|&x| x)));
}

#[test]
fn too_few_shapes_is_an_error() {
    let shapes = hands(1);
    assert!(landmark(&shapes, &GroupwiseParams::default(), None).is_err());
}
