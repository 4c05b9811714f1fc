//! Constrained Delaunay triangulation of the contour and the inside/outside labelling of its faces.

use crate::contour::Contour;
use crate::error::{Error, Result};
use crate::geometry::{bbox_diagonal, bounding_box, segments_cross, signed_area, Point};
use crate::rng::splitmix64;
use spade::handles::{FixedFaceHandle, FixedVertexHandle, PossiblyOuterTag};
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};

use super::Side;

type Cdt = ConstrainedDelaunayTriangulation<Point2<f64>>;

/// The constrained Delaunay triangulation of a contour with every face labelled inside or outside.
pub(super) struct Triangulated {
    pub(super) cdt: Cdt,
    /// spade vertex index -> contour index (first occurrence of that position).
    pub(super) rep: Vec<usize>,
    /// per face (spade's all-faces index): 0 unlabelled / outer, 1 interior, 2 exterior.
    pub(super) label: Vec<u8>,
    /// contraction tolerance for zero-length medial edges.
    pub(super) tol: f64,
    /// Exterior Voronoi vertices with a larger radius are treated as lying at infinity.
    pub(super) far: f64,
}

/// Exterior Voronoi vertices whose disc is larger than this many bounding-box diagonals are
/// treated as at infinity (open ends). Along a straight or convex stretch of boundary the
/// exterior axis runs off to infinity; the dense samples there are nearly collinear, their
/// exterior Delaunay triangles are slivers, and the circumcentres of slivers are numerically
/// meaningless (radii of 1e16 were seen on a sampled triangle, and an "edge" between two of them
/// can cross the shape, which gave LFS = 0 in the middle of its sides). Such a disc never
/// determines the local feature size: the interior axis is always within one diagonal.
pub(super) const EXTERIOR_FAR: f64 = 4.0;

/// Checks what the medial-axis stage needs beyond a valid [`Contour`] (at least 3 finite points,
/// checked when it was made): some enclosed area and positive orientation.
pub(crate) fn validate_contour(contour: &Contour) -> Result<()> {
    let a = signed_area(contour);
    let scale = bbox_diagonal(contour);
    if a.abs() <= 1e-12 * scale * scale || scale == 0.0 {
        return Err(Error::Degenerate("contour encloses no area".into()));
    }
    if a < 0.0 {
        return Err(Error::InvalidInput(
            "contour is negatively oriented (signed area < 0); reverse it".into(),
        ));
    }
    Ok(())
}

/// Insertion order for the triangulation: biased randomized insertion order (Amenta, Choi &
/// Rote 2003). Point `i` goes to round `r` with probability `2^-(r+1)` (a fixed hash of `i`, so
/// the order is deterministic), the last round holding half the points; within a round the
/// points follow a Hilbert curve, so each is located in O(1) walking from its predecessor.
fn brio_order(points: &[Point]) -> Vec<usize> {
    let ([x0, y0], [x1, y1]) = bounding_box(points);
    let span = (x1 - x0).max(y1 - y0);
    let sc = if span > 0.0 { 65535.0 / span } else { 0.0 };
    let mut keys: Vec<(u32, u64, usize)> = points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let hx = ((p[0] - x0) * sc).clamp(0.0, 65535.0) as u32;
            let hy = ((p[1] - y0) * sc).clamp(0.0, 65535.0) as u32;
            let round = 32 - splitmix64(i as u64).trailing_zeros().min(31);
            (round, hilbert_index(hx, hy), i)
        })
        .collect();
    keys.sort_unstable();
    keys.into_iter().map(|k| k.2).collect()
}

/// Position of cell `(x, y)` (16-bit coordinates) along the Hilbert curve of order 16.
fn hilbert_index(mut x: u32, mut y: u32) -> u64 {
    let mut d = 0u64;
    let mut s = 1u32 << 15;
    while s > 0 {
        let rx = u32::from(x & s > 0);
        let ry = u32::from(y & s > 0);
        d += u64::from(s) * u64::from(s) * u64::from((3 * rx) ^ ry);
        if ry == 0 {
            if rx == 1 {
                x = 0xFFFF - x;
                y = 0xFFFF - y;
            }
            std::mem::swap(&mut x, &mut y);
        }
        s >>= 1;
    }
    d
}

impl Triangulated {
    /// Triangulates `contour` (validated first) and labels its faces.
    pub(super) fn new(contour: &Contour) -> Result<Triangulated> {
        validate_contour(contour)?;
        let n = contour.len();
        // Incremental insertion in a biased randomized insertion order (BRIO: geometric rounds,
        // Hilbert order within a round), each point located from the previous one. spade's bulk
        // loader sorts by distance from the centre, which is quadratic on curve samples (its
        // advancing front over arcs of the curve keeps flipping long slivers); BRIO is the
        // textbook O(n log n) expected order and measured linear here. Exactly coincident points
        // get spade's existing vertex back, so spade's vertex `h` is one distinct position and
        // `rep[h]` its first contour index.
        let mut cdt = Cdt::with_capacity(n, 3 * n, 2 * n);
        let mut uid = vec![0usize; n];
        for i in brio_order(contour) {
            let p = contour[i];
            let h = cdt.insert(Point2::new(p[0], p[1])).map_err(|e| match e {
                spade::InsertionError::TooSmall => Error::InvalidInput(format!(
                    "point {i} has a coordinate too close to zero for the triangulation \
                     (|v| < {:e}); rescale the shape",
                    spade::MIN_ALLOWED_VALUE
                )),
                other => Error::Degenerate(format!("triangulation failed: {other:?}")),
            })?;
            uid[i] = h.index();
        }
        let mut rep = vec![usize::MAX; cdt.num_vertices()];
        for (i, &u) in uid.iter().enumerate() {
            if rep[u] == usize::MAX {
                rep[u] = i;
            }
        }
        if rep.len() < 3 || rep.contains(&usize::MAX) {
            return Err(Error::Degenerate(
                "contour has fewer than 3 distinct points".into(),
            ));
        }
        // Constraints: with dense samples almost every contour edge is already a Delaunay edge,
        // and marking it costs O(1); a missing one is forced in by edge flips.
        let mut conflict: Option<usize> = None;
        for i in 0..n {
            let (a, b) = (uid[i], uid[(i + 1) % n]);
            if a == b {
                continue;
            }
            let (ha, hb) = (
                FixedVertexHandle::from_index(a),
                FixedVertexHandle::from_index(b),
            );
            let before = cdt.num_constraints();
            let added = cdt.try_add_constraint(ha, hb);
            if added.is_empty() && cdt.num_constraints() == before && !cdt.exists_constraint(ha, hb)
            {
                conflict = Some(a);
                break;
            }
        }
        if let Some(a) = conflict {
            // Name the crossing pair: the conflicting edge starts at contour point rep[a].
            let first = rep.get(a).copied().unwrap_or(0);
            let (p1, p2) = (contour[first], contour[(first + 1) % n]);
            let second = (0..n)
                .find(|&j| j != first && segments_cross(p1, p2, contour[j], contour[(j + 1) % n]))
                .unwrap_or(first);
            return Err(Error::SelfIntersecting {
                first: first.min(second),
                second: first.max(second),
            });
        }

        // Label faces: left of a directed contour edge is inside, right is outside; flood fill
        // across non-constraint edges.
        let mut label = vec![0u8; cdt.num_all_faces()];
        let mut stack: Vec<FixedFaceHandle<PossiblyOuterTag>> = Vec::new();
        let mut conflicting = false;
        for i in 0..n {
            let (a, b) = (uid[i], uid[(i + 1) % n]);
            if a == b {
                continue;
            }
            let Some(e) = cdt.get_edge_from_neighbors(
                FixedVertexHandle::from_index(a),
                FixedVertexHandle::from_index(b),
            ) else {
                continue; // split by a collinear vertex; the flood fill reaches these faces
            };
            for (face, lab) in [(e.face(), Side::Interior), (e.rev().face(), Side::Exterior)] {
                if face.is_outer() {
                    continue;
                }
                let f = face.fix();
                let l = &mut label[f.index()];
                if *l == 0 {
                    *l = lab as u8;
                    stack.push(f);
                } else if *l != lab as u8 {
                    conflicting = true;
                }
            }
        }
        while let Some(f) = stack.pop() {
            let lab = label[f.index()];
            let Some(face) = cdt.face(f).as_inner() else {
                continue;
            };
            for e in face.adjacent_edges() {
                if e.as_undirected().is_constraint_edge() {
                    continue;
                }
                let g = e.rev().face();
                if g.is_outer() {
                    continue;
                }
                let gi = g.fix().index();
                if label[gi] == 0 {
                    label[gi] = lab;
                    stack.push(g.fix());
                } else if label[gi] != lab {
                    conflicting = true;
                }
            }
        }
        if conflicting {
            return Err(Error::Degenerate(
                "contour is not a simple closed curve (inside and outside meet)".into(),
            ));
        }
        let diag = bbox_diagonal(contour);
        Ok(Triangulated {
            cdt,
            rep,
            label,
            tol: 1e-9 * diag,
            far: EXTERIOR_FAR * diag,
        })
    }
}
