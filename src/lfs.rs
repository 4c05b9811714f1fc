//! Local feature size of a contour (paper section 2.2).
//!
//! The local feature size `LFS(p)` of a point `p` of a curve is its distance to the curve's medial
//! axis (Amenta & Bern). The medial axis of a *curve* has two sides: the part inside the curve
//! and the part outside it. Both count — this is Amenta's definition, and it matters for shapes
//! such as hands: between two fingers the inside axis is a finger-width away, but the outside
//! axis of the narrow gap between the fingers runs much closer to the boundary at the bottom of
//! the concavity, and a sampling that ignored it would put too few points where two parts of the
//! boundary come close to each other.
//!
//! The axis is taken as the union of its edges (segments), not only its vertices, and the
//! distance is exact for that union. A side whose pruned axis is empty contributes infinity.
//! [`medial_axis`](crate::medial::medial_axis) never leaves the interior side empty: when no edge
//! survives pruning (a disc) it keeps the centre of the maximal inscribed circle, so the LFS of a
//! circle is its radius, the maximal inscribed radius.

use crate::error::{Error, Result};
use crate::geometry::{point_segment_dist, Point};
use crate::medial::{MedialAxis, Skeleton};

/// The local feature size at each contour point: the distance to the nearest point of the
/// (pruned) medial axis, interior and exterior sides together.
///
/// # Errors
///
/// [`Error::InvalidInput`] when the contour is empty, a contour point or an axis vertex is not finite, or an axis
/// edge refers to a vertex that does not exist; [`Error::Degenerate`] when the skeleton has no
/// vertex at all (then every LFS would be infinite).
///
/// # Runtime
///
/// A static bounding-volume hierarchy over the m axis segments, built once in O(m log m);
/// each of the n contour points is then queried nearest-first, starting from the 1-Lipschitz
/// bound `LFS(p_i) <= LFS(p_(i-1)) + |p_i - p_(i-1)|`, so a query visits O(log m) nodes on
/// well-behaved shapes: O((n + m) log m) in all (worst case O(n m) for adversarial layouts).
pub fn local_feature_size(contour: &[Point], skeleton: &Skeleton) -> Result<Vec<f64>> {
    if contour.is_empty() {
        return Err(Error::InvalidInput("contour is empty".into()));
    }
    if let Some(i) = contour
        .iter()
        .position(|p| !(p[0].is_finite() && p[1].is_finite()))
    {
        return Err(Error::InvalidInput(format!(
            "contour point {i} is not finite"
        )));
    }
    let mut segs = Vec::new();
    collect_segments(&skeleton.interior, "interior", &mut segs)?;
    collect_segments(&skeleton.exterior, "exterior", &mut segs)?;
    if segs.is_empty() {
        return Err(Error::Degenerate("skeleton has no vertex".into()));
    }
    let mut out = Vec::with_capacity(contour.len());
    let bvh = SegmentBvh::new(segs);
    let mut prev: Option<(Point, f64)> = None;
    for &p in contour {
        // 1-Lipschitz warm start: LFS(p) <= LFS(p_prev) + |p - p_prev| (slightly inflated so
        // that rounding never hides the exact nearest segment).
        let bound = prev.map_or(f64::INFINITY, |(q, l)| {
            (l + crate::geometry::dist(p, q)) * (1.0 + 1e-9) + 1e-300
        });
        let d = bvh.nearest(p, bound);
        out.push(d);
        prev = Some((p, d));
    }
    Ok(out)
}

/// Edges as segments, isolated vertices as zero-length segments.
fn collect_segments(axis: &MedialAxis, side: &str, out: &mut Vec<[Point; 2]>) -> Result<()> {
    let nv = axis.vertices.len();
    if let Some(i) = axis
        .vertices
        .iter()
        .position(|p| !(p[0].is_finite() && p[1].is_finite()))
    {
        return Err(Error::InvalidInput(format!(
            "{side} axis vertex {i} is not finite"
        )));
    }
    let mut touched = vec![false; nv];
    for (k, &[a, b]) in axis.edges.iter().enumerate() {
        if a >= nv || b >= nv {
            return Err(Error::InvalidInput(format!(
                "{side} axis edge {k} refers to a missing vertex"
            )));
        }
        touched[a] = true;
        touched[b] = true;
        out.push([axis.vertices[a], axis.vertices[b]]);
    }
    for (v, &t) in touched.iter().enumerate() {
        if !t {
            out.push([axis.vertices[v], axis.vertices[v]]);
        }
    }
    Ok(())
}

/// Leaf size of the hierarchy.
const LEAF: usize = 4;

/// A node of [`SegmentBvh`]: the bounding box of its segments; a leaf holds `count > 0`
/// segments from `start`, an inner node has its left child right after it and its right child
/// at `right`.
#[derive(Clone, Copy)]
struct Node {
    lo: Point,
    hi: Point,
    start: u32,
    count: u32,
    right: u32,
}

/// A static bounding-volume hierarchy over segments (median split of the centroids along the
/// longer axis, depth-first layout) for exact nearest-segment distance queries.
struct SegmentBvh {
    segs: Vec<[Point; 2]>,
    nodes: Vec<Node>,
}

fn box_of(segs: &[[Point; 2]]) -> (Point, Point) {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for s in segs {
        for p in s {
            for a in 0..2 {
                lo[a] = lo[a].min(p[a]);
                hi[a] = hi[a].max(p[a]);
            }
        }
    }
    (lo, hi)
}

/// Squared distance from `p` to the box `[lo, hi]` (0 inside).
#[inline]
fn box_dist2(p: Point, lo: Point, hi: Point) -> f64 {
    let dx = (lo[0] - p[0]).max(p[0] - hi[0]).max(0.0);
    let dy = (lo[1] - p[1]).max(p[1] - hi[1]).max(0.0);
    dx * dx + dy * dy
}

impl SegmentBvh {
    /// O(m log m) for m segments (`segs` non-empty, finite).
    fn new(mut segs: Vec<[Point; 2]>) -> SegmentBvh {
        let mut nodes = Vec::with_capacity(2 * segs.len() / LEAF + 2);
        Self::build(&mut segs, 0, &mut nodes);
        SegmentBvh { segs, nodes }
    }

    fn build(segs: &mut [[Point; 2]], offset: usize, nodes: &mut Vec<Node>) {
        let (lo, hi) = box_of(segs);
        let me = nodes.len();
        nodes.push(Node {
            lo,
            hi,
            start: offset as u32,
            count: segs.len() as u32,
            right: 0,
        });
        if segs.len() <= LEAF {
            return;
        }
        let axis = usize::from(hi[1] - lo[1] > hi[0] - lo[0]);
        let mid = segs.len() / 2;
        // Centroid times 2 (the order is what matters); ties broken by the other axis so the
        // layout is deterministic.
        segs.select_nth_unstable_by(mid, |s, t| {
            let (a, b) = (s[0][axis] + s[1][axis], t[0][axis] + t[1][axis]);
            a.total_cmp(&b).then_with(|| {
                (s[0][1 - axis] + s[1][1 - axis]).total_cmp(&(t[0][1 - axis] + t[1][1 - axis]))
            })
        });
        nodes[me].count = 0;
        let (left, right) = segs.split_at_mut(mid);
        Self::build(left, offset, nodes);
        nodes[me].right = nodes.len() as u32;
        Self::build(right, offset + mid, nodes);
    }

    /// Exact distance from `p` to the union of the segments, given an upper bound `bound` that
    /// is strictly above it (or infinity): nearest-first descent, pruning boxes farther than the
    /// best distance so far.
    fn nearest(&self, p: Point, bound: f64) -> f64 {
        let d = self.search(p, bound);
        if d < bound {
            d
        } else {
            // The bound was not strictly above the answer (not expected): search everything.
            self.search(p, f64::INFINITY)
        }
    }

    fn search(&self, p: Point, bound: f64) -> f64 {
        let mut best = bound;
        // Boxes are pruned against best^2 with a little slack, so that a rounding of the box
        // distance can never drop a segment the exact point-segment distance would prefer.
        let slack = 1.0 + 1e-9;
        let mut stack = [0u32; 128];
        let mut top = 1usize;
        while top > 0 {
            top -= 1;
            let node = self.nodes[stack[top] as usize];
            if box_dist2(p, node.lo, node.hi) > best * best * slack {
                continue;
            }
            if node.count > 0 {
                let s = node.start as usize;
                for seg in &self.segs[s..s + node.count as usize] {
                    let d = point_segment_dist(p, seg[0], seg[1]);
                    if d < best {
                        best = d;
                    }
                }
                continue;
            }
            let l = stack[top] + 1;
            let r = node.right;
            let (nl, nr) = (self.nodes[l as usize], self.nodes[r as usize]);
            let dl = box_dist2(p, nl.lo, nl.hi);
            let dr = box_dist2(p, nr.lo, nr.hi);
            let lim = best * best * slack;
            // Push the farther child first so the nearer one is searched first.
            let (near, dn, far, df) = if dl <= dr { (l, dl, r, dr) } else { (r, dr, l, dl) };
            if df <= lim && top < stack.len() {
                stack[top] = far;
                top += 1;
            }
            if dn <= lim && top < stack.len() {
                stack[top] = near;
                top += 1;
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::medial::tests::{circle, ellipse, splitmix, star};
    use crate::medial::{medial_axis, MedialParams};

    fn brute(p: Point, sk: &Skeleton) -> f64 {
        let mut segs = Vec::new();
        collect_segments(&sk.interior, "i", &mut segs).unwrap();
        collect_segments(&sk.exterior, "e", &mut segs).unwrap();
        segs.iter()
            .map(|s| point_segment_dist(p, s[0], s[1]))
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn circle_lfs_is_radius() {
        let c = circle(100.0, 1000);
        let sk = medial_axis(&c, &MedialParams::default()).unwrap();
        let lfs = local_feature_size(&c, &sk).unwrap();
        for l in &lfs {
            assert!((l - 100.0).abs() < 1.0, "{l}");
        }
    }

    #[test]
    fn ellipse_lfs_against_exact_medial_segment() {
        let (a, b) = (200.0, 100.0);
        let c = ellipse(a, b, 2000);
        let sk = medial_axis(&c, &MedialParams::default()).unwrap();
        let lfs = local_feature_size(&c, &sk).unwrap();
        let xe = (a * a - b * b) / a;
        let mut rel: Vec<f64> = c
            .iter()
            .zip(&lfs)
            .map(|(p, l)| {
                let exact = point_segment_dist(*p, [-xe, 0.0], [xe, 0.0]);
                (l - exact).abs() / exact
            })
            .collect();
        rel.sort_by(f64::total_cmp);
        let p95 = rel[(0.95 * rel.len() as f64) as usize];
        let max = rel[rel.len() - 1];
        eprintln!(
            "ellipse 200x100, 2000 points: LFS relative error p95 = {p95:.4}, max = {max:.4}"
        );
        assert!(p95 <= 0.05, "p95 {p95}");
    }

    #[test]
    fn grid_matches_brute_force() {
        for (k, c) in [
            star(50.0, 0.35, 400),
            crate::medial::tests::noisy_circle(30.0, 0.05, 300, 3),
        ]
        .iter()
        .enumerate()
        {
            let sk = medial_axis(c, &MedialParams::default().with_prune(0.01)).unwrap();
            let lfs = local_feature_size(c, &sk).unwrap();
            for (p, l) in c.iter().zip(&lfs) {
                let b = brute(*p, &sk);
                assert!((l - b).abs() <= 1e-9 * b.max(1.0), "shape {k}: {l} vs {b}");
            }
            // Also query points far outside the axis' grid.
            let mut st = 11u64;
            for _ in 0..200 {
                let q = [
                    600.0 * splitmix(&mut st) - 300.0,
                    600.0 * splitmix(&mut st) - 300.0,
                ];
                let grid_d = {
                    let mut segs = Vec::new();
                    collect_segments(&sk.interior, "i", &mut segs).unwrap();
                    collect_segments(&sk.exterior, "e", &mut segs).unwrap();
                    SegmentBvh::new(segs).nearest(q, f64::INFINITY)
                };
                let b = brute(q, &sk);
                assert!((grid_d - b).abs() <= 1e-9 * b.max(1.0));
            }
        }
    }

    #[test]
    fn exterior_axis_lowers_lfs_in_concavities() {
        let c = star(100.0, 0.3, 1500);
        let sk = medial_axis(&c, &MedialParams::default()).unwrap();
        let both = local_feature_size(&c, &sk).unwrap();
        let inner_only = Skeleton {
            interior: sk.interior.clone(),
            exterior: MedialAxis::default(),
        };
        let inner = local_feature_size(&c, &inner_only).unwrap();
        assert!(both.iter().zip(&inner).all(|(b, i)| b <= i));
        assert!(both.iter().zip(&inner).any(|(b, i)| *b < 0.8 * i));
    }

    #[test]
    fn errors() {
        let c = circle(10.0, 50);
        assert!(matches!(
            local_feature_size(&c, &Skeleton::default()),
            Err(Error::Degenerate(_))
        ));
        let mut sk = medial_axis(&c, &MedialParams::default()).unwrap();
        sk.interior.edges.push([0, 99]);
        assert!(matches!(
            local_feature_size(&c, &sk),
            Err(Error::InvalidInput(_))
        ));
    }
}
