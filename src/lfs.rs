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
/// A uniform grid over the axis segments (clipped to the contour's surroundings): O(n + m) expected for n contour points and m axis
/// edges on well-behaved shapes (each query visits the cells within its answer distance);
/// worst case O(n m).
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
    let (lo, hi) = bbox(contour);
    let grid = SegmentGrid::new(segs, lo, hi);
    Ok(contour.iter().map(|&p| grid.nearest(p)).collect())
}

fn bbox(points: &[Point]) -> (Point, Point) {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for p in points {
        for a in 0..2 {
            lo[a] = lo[a].min(p[a]);
            hi[a] = hi[a].max(p[a]);
        }
    }
    (lo, hi)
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

/// Segments bucketed in a uniform grid (CSR layout) for exact nearest-segment queries from
/// points inside a given box.
struct SegmentGrid {
    origin: Point,
    cell: f64,
    gx: usize,
    gy: usize,
    start: Vec<usize>,
    items: Vec<u32>,
    segs: Vec<[Point; 2]>,
}

impl SegmentGrid {
    /// `segs` are clipped to the query box `[qlo, qhi]` grown by its diagonal: from a query
    /// point, a point of the axis farther away than that is never nearer than the axis vertex
    /// inside the box (the interior axis lies inside the contour), so clipping keeps every
    /// nearest point while the far exterior vertices (huge discs) no longer stretch the grid.
    fn new(segs: Vec<[Point; 2]>, qlo: Point, qhi: Point) -> SegmentGrid {
        let diag = (qhi[0] - qlo[0]).hypot(qhi[1] - qlo[1]);
        let lo = [qlo[0] - diag, qlo[1] - diag];
        let hi = [qhi[0] + diag, qhi[1] + diag];
        let mut segs: Vec<[Point; 2]> = segs
            .into_iter()
            .filter_map(|[a, b]| clip(a, b, lo, hi))
            .collect();
        if segs.is_empty() {
            // Only when the axis lies entirely far from the queries (not from medial_axis).
            segs.push([lo, lo]);
        }
        let (mut x0, mut y0, mut x1, mut y1) = (qlo[0], qlo[1], qhi[0], qhi[1]);
        for s in &segs {
            for p in s {
                x0 = x0.min(p[0]);
                y0 = y0.min(p[1]);
                x1 = x1.max(p[0]);
                y1 = y1.max(p[1]);
            }
        }
        let m = segs.len() as f64;
        let (qw, qh) = (qhi[0] - qlo[0], qhi[1] - qlo[1]);
        // About one segment per cell over the query box; a thin box gets a row of cells.
        let mut cell = (qw * qh / m).sqrt().max(qw.max(qh) / m);
        if !(cell.is_finite() && cell > 0.0) {
            cell = ((x1 - x0).max(y1 - y0) / m).max(1e-300);
            if !(cell.is_finite() && cell > 0.0) {
                cell = 1.0;
            }
        }
        let max_cells = 16.0 * m + 64.0;
        while ((x1 - x0) / cell + 1.0) * ((y1 - y0) / cell + 1.0) > max_cells {
            cell *= 1.5;
        }
        let gx = ((x1 - x0) / cell).floor() as usize + 1;
        let gy = ((y1 - y0) / cell).floor() as usize + 1;
        let cell_of =
            |v: f64, o: f64, g: usize| (((v - o) / cell).floor().max(0.0) as usize).min(g - 1);
        // Each segment is cut into pieces no longer than a cell; a piece's box covers <= 2x2 cells.
        let pieces = |s: &[Point; 2], f: &mut dyn FnMut(usize)| {
            let np = ((crate::geometry::dist(s[0], s[1]) / cell).ceil() as usize).max(1);
            let mut last = usize::MAX;
            for t in 0..np {
                let u0 = t as f64 / np as f64;
                let u1 = (t + 1) as f64 / np as f64;
                let a = [
                    s[0][0] + u0 * (s[1][0] - s[0][0]),
                    s[0][1] + u0 * (s[1][1] - s[0][1]),
                ];
                let b = [
                    s[0][0] + u1 * (s[1][0] - s[0][0]),
                    s[0][1] + u1 * (s[1][1] - s[0][1]),
                ];
                let (i0, i1) = (
                    cell_of(a[0].min(b[0]), x0, gx),
                    cell_of(a[0].max(b[0]), x0, gx),
                );
                let (j0, j1) = (
                    cell_of(a[1].min(b[1]), y0, gy),
                    cell_of(a[1].max(b[1]), y0, gy),
                );
                for j in j0..=j1 {
                    for i in i0..=i1 {
                        let c = j * gx + i;
                        if c != last {
                            f(c);
                            last = c;
                        }
                    }
                }
            }
        };
        let mut cells_of: Vec<(usize, u32)> = Vec::new();
        for (k, s) in segs.iter().enumerate() {
            pieces(s, &mut |c| cells_of.push((c, k as u32)));
        }
        cells_of.sort_unstable();
        cells_of.dedup();
        let mut start = vec![0usize; gx * gy + 1];
        for &(c, _) in &cells_of {
            start[c + 1] += 1;
        }
        for c in 0..gx * gy {
            start[c + 1] += start[c];
        }
        let items = cells_of.into_iter().map(|(_, k)| k).collect();
        SegmentGrid {
            origin: [x0, y0],
            cell,
            gx,
            gy,
            start,
            items,
            segs,
        }
    }

    /// Exact distance from `p` to the union of the segments.
    fn nearest(&self, p: Point) -> f64 {
        let clamp = |v: f64, o: f64, g: usize| {
            let c = ((v - o) / self.cell).floor();
            if c <= 0.0 {
                0
            } else {
                (c as usize).min(g - 1)
            }
        };
        let ci = clamp(p[0], self.origin[0], self.gx) as isize;
        let cj = clamp(p[1], self.origin[1], self.gy) as isize;
        let (gx, gy) = (self.gx as isize, self.gy as isize);
        let mut best = f64::INFINITY;
        let visit = |i: isize, j: isize, best: &mut f64| {
            if i < 0 || j < 0 || i >= gx || j >= gy {
                return;
            }
            let c = (j * gx + i) as usize;
            for &k in &self.items[self.start[c]..self.start[c + 1]] {
                let [a, b] = self.segs[k as usize];
                let d = point_segment_dist(p, a, b);
                if d < *best {
                    *best = d;
                }
            }
        };
        let kmax = gx.max(gy);
        for k in 0..=kmax {
            for j in (cj - k)..=(cj + k) {
                if j < 0 || j >= gy {
                    continue;
                }
                if j == cj - k || j == cj + k {
                    for i in (ci - k).max(0)..=(ci + k).min(gx - 1) {
                        visit(i, j, &mut best);
                    }
                } else {
                    visit(ci - k, j, &mut best);
                    visit(ci + k, j, &mut best);
                }
            }
            // Cells of ring k + 1 are at least k cells away from the projection of p onto the
            // grid, hence from p (projection onto a convex set does not increase distances).
            if best <= k as f64 * self.cell {
                break;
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
                    SegmentGrid::new(segs, [-300.0, -300.0], [300.0, 300.0]).nearest(q)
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
