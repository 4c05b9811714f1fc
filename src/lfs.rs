//! Local feature size of a contour (paper section 2.2).
//!
//! What a user needs to know is on [`local_feature_size`] (the stage is used through the crate root).

use crate::contour::Contour;
use crate::error::{Error, Result};
use crate::geometry::{bounding_box, point_segment_dist2, Point};
use crate::medial::{MedialAxis, Skeleton};

/// The local feature size at each contour point: the distance to the nearest point of the
/// (pruned) medial axis, interior and exterior sides together.
///
/// # Errors
///
/// [`Error::InvalidInput`] when an axis vertex is not finite or an axis edge refers to a vertex
/// that does not exist (the contour was checked when it became a [`Contour`]);
/// [`Error::Degenerate`] when the skeleton has no vertex at all (then every LFS would be
/// infinite).
///
/// # Runtime
///
/// A static bounding-volume hierarchy over the m axis segments, built once in O(m log m);
/// each of the n contour points is then queried nearest-first, starting from its distance to the
/// previous point's nearest segment (at most `LFS(p_(i-1)) + |p_i - p_(i-1)|`), so a query visits O(log m) nodes on
/// well-behaved shapes: O((n + m) log m) in all (worst case O(n m) for adversarial layouts).
///
/// Local feature size of a contour (paper section 2.2).
///
/// The local feature size `LFS(p)` of a point `p` of a curve is its distance to the curve's medial
/// axis (Amenta & Bern). The medial axis of a *curve* has two sides: the part inside the curve
/// and the part outside it. Both count — this is Amenta's definition, and it matters for shapes
/// such as hands: between two fingers the inside axis is a finger-width away, but the outside
/// axis of the narrow gap between the fingers runs much closer to the boundary at the bottom of
/// the concavity, and a sampling that ignored it would put too few points where two parts of the
/// boundary come close to each other.
///
/// The axis is taken as the union of its edges (segments), not only its vertices, and the
/// distance is exact for that union. A side whose pruned axis is empty contributes infinity.
/// [`medial_axis`](crate::medial_axis) never leaves the interior side empty: when no edge
/// survives pruning (a disc) it keeps the centre of the maximal inscribed circle, so the LFS of a
/// circle is its radius, the maximal inscribed radius.
pub fn local_feature_size(contour: &Contour, skeleton: &Skeleton) -> Result<Vec<f64>> {
    let mut segs = Vec::new();
    collect_segments(&skeleton.interior, "interior", &mut segs)?;
    collect_segments(&skeleton.exterior, "exterior", &mut segs)?;
    if segs.is_empty() {
        return Err(Error::Degenerate("skeleton has no vertex".into()));
    }
    let mut out = Vec::with_capacity(contour.len());
    let bvh = SegmentBvh::new(segs, bounding_box(contour));
    let mut prev: Option<usize> = None;
    for &p in contour.iter() {
        // Warm start: the previous point's nearest segment is usually (nearly) this one's, so
        // its exact distance is a tight initial bound for the nearest-first search.
        let (d, k) = bvh.nearest(p, prev);
        out.push(d);
        prev = Some(k);
    }
    Ok(out)
}

/// Clips segment `a`-`b` to the box `[lo, hi]` (Liang-Barsky); `None` when it misses the box.
fn clip(a: Point, b: Point, lo: Point, hi: Point) -> Option<[Point; 2]> {
    let d = [b[0] - a[0], b[1] - a[1]];
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for ax in 0..2 {
        for (p, q) in [(-d[ax], a[ax] - lo[ax]), (d[ax], hi[ax] - a[ax])] {
            if p == 0.0 {
                if q < 0.0 {
                    return None;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let at = |t: f64| [a[0] + t * d[0], a[1] + t * d[1]];
    Some([at(t0), at(t1)])
}

/// Prepares the segments for queries from points in the box `[qlo, qhi]` (diagonal `diag`):
/// when some segment meets that box, every query has an axis point within `diag`, so the parts
/// of segments outside the box grown by `diag` can never be nearest and are clipped away (the
/// far exterior Voronoi edges run to huge discs); clipped segments longer than `diag / 8` are
/// cut into pieces of at most that length, so no box of the hierarchy spans the whole shape.
fn prepare(segs: Vec<[Point; 2]>, (qlo, qhi): (Point, Point)) -> Vec<[Point; 2]> {
    let diag = (qhi[0] - qlo[0]).hypot(qhi[1] - qlo[1]);
    if !(diag.is_finite()
        && diag > 0.0
        && segs.iter().any(|s| clip(s[0], s[1], qlo, qhi).is_some()))
    {
        return segs;
    }
    let lo = [qlo[0] - diag, qlo[1] - diag];
    let hi = [qhi[0] + diag, qhi[1] + diag];
    let piece = diag / 8.0;
    let mut out = Vec::with_capacity(segs.len());
    for [a, b] in segs {
        let Some([a, b]) = clip(a, b, lo, hi) else {
            continue;
        };
        let np = (crate::geometry::dist(a, b) / piece).ceil();
        if np > 1.0 {
            let np = np as usize;
            let at = |t: usize| {
                let u = t as f64 / np as f64;
                [a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1])]
            };
            for t in 0..np {
                out.push([at(t), if t + 1 == np { b } else { at(t + 1) }]);
            }
        } else {
            out.push([a, b]);
        }
    }
    out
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
    /// O(m log m) for m segments (`segs` non-empty, finite), for queries from points in the
    /// box `query` (see [`prepare`]).
    fn new(segs: Vec<[Point; 2]>, query: (Point, Point)) -> SegmentBvh {
        let mut segs = prepare(segs, query);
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

    /// Exact distance from `p` to the union of the segments and the index (in `segs`) of a
    /// nearest segment; `hint` is a segment to start from (its distance is the initial bound).
    /// Nearest-first descent, pruning boxes farther than the best distance so far.
    fn nearest(&self, p: Point, hint: Option<usize>) -> (f64, usize) {
        // Squared distances throughout (sqrt is monotone and correctly rounded, so the final
        // root is exactly point_segment_dist of the winning segment).
        let (mut best2, mut arg) = match hint {
            Some(k) if k < self.segs.len() => {
                (point_segment_dist2(p, self.segs[k][0], self.segs[k][1]), k)
            }
            _ => (f64::INFINITY, 0),
        };
        // Boxes are pruned against best^2 with a little slack, so that a rounding of the box
        // distance can never drop a segment the exact point-segment distance would prefer.
        let slack = 1.0 + 1e-9;
        let mut stack = [0u32; 128];
        let mut top = 1usize;
        while top > 0 {
            top -= 1;
            let node = self.nodes[stack[top] as usize];
            if box_dist2(p, node.lo, node.hi) > best2 * slack {
                continue;
            }
            if node.count > 0 {
                let s = node.start as usize;
                for (i, seg) in self.segs[s..s + node.count as usize].iter().enumerate() {
                    let d2 = point_segment_dist2(p, seg[0], seg[1]);
                    if d2 < best2 {
                        best2 = d2;
                        arg = s + i;
                    }
                }
                continue;
            }
            let l = stack[top] + 1;
            let r = node.right;
            let (nl, nr) = (self.nodes[l as usize], self.nodes[r as usize]);
            let dl = box_dist2(p, nl.lo, nl.hi);
            let dr = box_dist2(p, nr.lo, nr.hi);
            let lim = best2 * slack;
            // Push the farther child first so the nearer one is searched first. The depth is
            // about log2(m / LEAF) + 1, far below the stack size.
            let (near, dn, far, df) = if dl <= dr {
                (l, dl, r, dr)
            } else {
                (r, dr, l, dl)
            };
            if df <= lim && top < stack.len() {
                stack[top] = far;
                top += 1;
            }
            if dn <= lim && top < stack.len() {
                stack[top] = near;
                top += 1;
            }
        }
        (best2.sqrt(), arg)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::point_segment_dist;
    use crate::medial::{medial_axis, MedialParams};
    use crate::rng::SplitMix64;
    use crate::testutil::{circle, ellipse, star};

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
            crate::testutil::noisy_circle(30.0, 0.05, 300, 3),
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
            let mut st = SplitMix64::new(11);
            for _ in 0..200 {
                let q = [600.0 * st.next_f64() - 300.0, 600.0 * st.next_f64() - 300.0];
                let grid_d = {
                    let mut segs = Vec::new();
                    collect_segments(&sk.interior, "i", &mut segs).unwrap();
                    collect_segments(&sk.exterior, "e", &mut segs).unwrap();
                    SegmentBvh::new(segs, ([-300.0, -300.0], [300.0, 300.0]))
                        .nearest(q, None)
                        .0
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
    fn squared_segment_distance_matches_geometry() {
        let mut st = SplitMix64::new(5);
        for _ in 0..1000 {
            let mut r = || 20.0 * st.next_f64() - 10.0;
            let (p, a, b) = ([r(), r()], [r(), r()], [r(), r()]);
            assert_eq!(
                point_segment_dist2(p, a, b).sqrt(),
                point_segment_dist(p, a, b)
            );
            assert_eq!(
                point_segment_dist2(p, a, a).sqrt(),
                point_segment_dist(p, a, a)
            );
        }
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
