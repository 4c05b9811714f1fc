//! Dense candidates in the final transfer.

use super::*;
use crate::shape::Shape;
use crate::shape::ShapeParams;
use crate::synthetic;

#[test]
fn dense_candidates_change_where_landmarks_land() {
    let shapes: Vec<Shape> = synthetic::kidney_family(4, 5)
        .iter()
        .map(|p| Shape::from_points(p, &ShapeParams::default()).unwrap())
        .collect();
    let sparse = landmark(&shapes, &GroupwiseParams::default().with_density(1), None).unwrap();
    let dense = landmark(&shapes, &GroupwiseParams::default().with_density(8), None).unwrap();
    assert_eq!(sparse.reference, dense.reference);
    let moved = sparse
        .points
        .iter()
        .flatten()
        .zip(dense.points.iter().flatten())
        .filter(|(p, q)| crate::geometry::dist(**p, **q) > 1e-9)
        .count();
    eprintln!("moved {moved}");
    assert!(moved > 0);
}
