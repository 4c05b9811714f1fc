//! The raw Voronoi graph of one side: circumcentres of the labelled triangles, joined across
//! the non-constraint Delaunay edges.

use crate::geometry::{dist, Point};
use spade::Triangulation;

use super::triangulation::Triangulated;
use super::Side;

impl Triangulated {
    /// The raw Voronoi graph of one side.
    pub(super) fn side(&self, side: Side) -> RawSide {
        let want = side as u8;
        let nf = self.label.len();
        let mut vid = vec![usize::MAX; nf];
        // Exterior faces whose circumcentre is "at infinity" (see EXTERIOR_FAR).
        let mut far = vec![false; nf];
        let mut raw = RawSide::default();
        for face in self.cdt.inner_faces() {
            let fi = face.fix().index();
            if self.label[fi] != want {
                continue;
            }
            let p = face.positions();
            let tri = [[p[0].x, p[0].y], [p[1].x, p[1].y], [p[2].x, p[2].y]];
            let (c, r) = if side == Side::Exterior {
                // A collinear exterior triangle's circumcentre is at infinity.
                match circumcircle(tri) {
                    Some((c, r)) if r <= self.far => (c, r),
                    _ => {
                        far[fi] = true;
                        continue;
                    }
                }
            } else {
                circumcircle_or_centroid(tri)
            };
            vid[fi] = raw.pos.len();
            raw.pos.push(c);
            raw.radius.push(r);
            raw.hull.push(false);
        }
        for ue in self.cdt.undirected_edges() {
            if ue.is_constraint_edge() {
                continue;
            }
            let d = ue.as_directed();
            let (f1, f2) = (d.face(), d.rev().face());
            let (i1, i2) = (f1.fix().index(), f2.fix().index());
            let (v1, v2) = (vid[i1], vid[i2]);
            match (v1 != usize::MAX, v2 != usize::MAX) {
                (true, true) => {
                    raw.edges.push([v1, v2]);
                    raw.gens.push([
                        self.rep[d.from().fix().index()],
                        self.rep[d.to().fix().index()],
                    ]);
                }
                (true, false) if f2.is_outer() || far[i2] => raw.hull[v1] = true,
                (false, true) if f1.is_outer() || far[i1] => raw.hull[v2] = true,
                _ => {}
            }
        }
        raw.side = Some(side);
        raw
    }
}

/// Circumcentre and circumradius; for a (numerically) degenerate triangle the centroid and the
/// largest centroid-vertex distance, so that no NaN or infinity leaves this function.
fn circumcircle(p: [Point; 3]) -> Option<(Point, f64)> {
    let b = [p[1][0] - p[0][0], p[1][1] - p[0][1]];
    let c = [p[2][0] - p[0][0], p[2][1] - p[0][1]];
    let d = 2.0 * (b[0] * c[1] - c[0] * b[1]);
    let lb = b[0] * b[0] + b[1] * b[1];
    let lc = c[0] * c[0] + c[1] * c[1];
    let x = (lb * c[1] - lc * b[1]) / d;
    let y = (lc * b[0] - lb * c[0]) / d;
    let centre = [p[0][0] + x, p[0][1] + y];
    if d != 0.0 && centre[0].is_finite() && centre[1].is_finite() {
        let r = (dist(centre, p[0]) + dist(centre, p[1]) + dist(centre, p[2])) / 3.0;
        Some((centre, r))
    } else {
        None
    }
}

/// The circumcircle, or for a numerically collinear triangle (no finite circumcentre) its
/// centroid with the largest vertex distance: a finite stand-in, used on the interior side.
fn circumcircle_or_centroid(p: [Point; 3]) -> (Point, f64) {
    circumcircle(p).unwrap_or_else(|| {
        let g = [
            (p[0][0] + p[1][0] + p[2][0]) / 3.0,
            (p[0][1] + p[1][1] + p[2][1]) / 3.0,
        ];
        let r = dist(g, p[0]).max(dist(g, p[1])).max(dist(g, p[2]));
        (g, r)
    })
}

/// Raw Voronoi graph of one side. `edges[k] = [left, right]`: the vertex of the triangle left of
/// the directed Delaunay edge `gens[k][0] -> gens[k][1]`, then the one on its right.
#[derive(Default)]
pub(super) struct RawSide {
    pub(super) pos: Vec<Point>,
    pub(super) radius: Vec<f64>,
    pub(super) hull: Vec<bool>,
    pub(super) edges: Vec<[usize; 2]>,
    pub(super) gens: Vec<[usize; 2]>,
    pub(super) side: Option<Side>,
}
