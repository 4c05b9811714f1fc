//! The medial axis of a closed contour, from the Voronoi diagram of its dense boundary samples
//! (paper section 2.1).
//!
//! The contour's points are triangulated with a *constrained* Delaunay triangulation (spade) whose
//! constraint edges are the contour's edges. The Voronoi vertices of the samples are the
//! circumcentres of the Delaunay triangles, and a Voronoi edge joins the circumcentres of two
//! triangles that share a Delaunay edge. Triangles inside the curve give the **interior** axis,
//! triangles outside it (inside the convex hull) the **exterior** axis; both converge to the
//! medial axis of the curve as the sampling gets denser (Brandt & Algazi 1992, Amenta et al.).
//!
//! # Why a constrained triangulation
//!
//! With dense sampling the contour's edges are Delaunay edges anyway, so the CDT equals the
//! plain Delaunay triangulation almost everywhere. Where it does not (a sharp corner, a
//! one-pixel neck, spacing that is not quite uniform), a plain triangulation would have triangles
//! that straddle the curve and could not be called inside or outside. With the contour edges
//! as constraints every triangle is entirely on one side, and the side is found exactly: the
//! triangle left of a directed contour edge is inside (the contour is positively oriented), the
//! one on its right outside, and a flood fill across non-constraint edges labels the rest. The
//! price is a few constrained-Delaunay (not Delaunay) triangles whose circumcentres can lie a
//! little off; they are small and at the boundary, where pruning removes them.
//!
//! The triangulation is built incrementally (points in a biased randomized insertion order,
//! Hilbert order within each round), then every contour edge is made a constraint; with dense
//! samples the edge is almost always already a Delaunay edge and marking it is O(1). The result
//! is the same CDT as spade's bulk loader (the CDT of a point set and constraints is unique up to
//! cocircular ties), but linear in practice where the bulk loader is quadratic on curve samples.
//!
//! # Pruning
//!
//! The raw Voronoi skeleton has a spurious branch for every wiggle of the sampled boundary.
//! An edge is kept when its **boundary-length residual** (Ogniewicz & Kübler 1995) is large: the
//! edge is dual to a Delaunay edge between two contour points `a`, `b` (its *generators*), and the
//! residual is the length of the shorter contour arc between `a` and `b` — the amount of boundary
//! that the part of the axis beyond this edge "explains". An edge survives when
//! `residual >= prune * perimeter`. The criterion is scale invariant (a ratio of lengths), does not
//! depend on where the contour starts, and is monotone along the axis: the residual grows from the
//! tip of a branch towards the centre of the shape, so the surviving interior edges form one
//! connected tree and every surviving branch is merely shortened at its tip. A threshold relative
//! to the local radius alone (arc / r) is not used: it is blind to the size of the shape, so a
//! tiny but sharp bump of pixel noise (arc several times its tiny radius) would keep its branch.
//!
//! The arc residual has one blind spot: near the centre of a round part (a palm, a noisy disc)
//! the generators of every edge are far apart along the contour, so short spurs survive there.
//! A second stage removes them, in the spirit of the scale axis transform (Giesen et al. 2009):
//! a leaf branch (from an ending to its base, a junction) is removed when all its discs lie
//! inside the base disc scaled by `1 + protrusion`, i.e. when
//! `max_v (|x_v - x_base| + r_v - r_base) < protrusion * r_base`; branches are removed least
//! protruding first and the test is repeated until every leaf branch passes. A finger protrudes
//! by its length (several palm radii), the corner of a rectangle by `sqrt 2 - 1 = 0.41` of the
//! end disc, a noise spur by the noise amplitude over the radius. A lone path whose discs all
//! lie in its largest end disc scaled likewise collapses to that disc (a near-circle).
//!
//! After pruning, edges shorter than `1e-9` times the contour's bounding-box diagonal are
//! contracted: cocircular samples (a sampled circle, the round cap of a finger) produce many
//! Delaunay triangles with one and the same circumcentre, which would otherwise make a bush of
//! zero-length branches. For the interior axis the largest connected component (by total edge
//! length) is kept (a safety net; by monotonicity there is only one). For the exterior axis every
//! component is kept: the exterior of a hand has one tree per concavity (one between each pair
//! of fingers), all of which matter for the local feature size.
//!
//! If no interior edge survives (a disc), the interior axis is the single vertex of the largest
//! inscribed circle: "no ending" is a legal outcome. If no exterior edge survives (a convex
//! shape), the exterior axis is empty.
//!
//! # Choosing `prune`
//!
//! Measured on the 11 Kimia-99 hands (`trainimage7_*.png`, 128x128, perimeter about 400-500 px;
//! boundary by marching squares through pixel-edge midpoints, resampled at 1 px, no smoothing;
//! test `kimia_hand_endings`, `cargo test --release --lib medial::tests::kimia -- --nocapture`).
//! Interior endings per hand (hands 1..11); a hand has 5 digits plus, at the cut wrist, one or
//! two corners:
//!
//! | prune | protrusion 0 (arc residual only) | protrusion 0.1 (default) |
//! |---|---|---|
//! | 0.010 | 15 15 10 22 19 16 16 16 27 25 17 | 7 10 6 9 9 7 7 7 6 7 7 |
//! | 0.020 | 8 11 7 8 9 9 9 8 6 8 8 | 7 7 6 6 7 7 7 6 5 7 7 |
//! | 0.025 | 8 11 7 7 8 7 7 7 6 7 7 | 6 6 6 6 7 6 6 6 5 6 7 |
//! | **0.030** | 7 9 7 7 7 6 6 6 6 6 7 | **6 6 6 6 6 6 6 6 5 5 6** |
//! | 0.040 | 6 8 7 7 7 6 6 6 5 6 6 | 5 5 6 6 5 6 6 6 5 5 6 |
//! | 0.050 | 6 7 6 6 7 6 6 6 5 6 6 | 5 5 5 5 5 6 6 6 5 5 6 |
//!
//! The arc residual alone leaves short spurs in the palm (knuckle bumps) until `prune` is so
//! large that it starts to cut the wrist corners; the protrusion stage removes the spurs without
//! that. With the defaults (`prune = 0.03`, `protrusion = 0.1`) 9 hands give 6 endings (five
//! digits and one wrist corner) and 2 give 5; the count is flat between 0.025 and 0.04. With a
//! light boundary smoothing (Gaussian, sigma = 1 sample) the counts are the same within one.
//! The exterior axis (arc residual only) has 5-8 endings per hand at `prune = 0.03`: the four
//! gaps between the digits plus shallow concavities of the palm and wrist.
//!
//! The protrusion stage is applied to the interior axis only: on the exterior side it would
//! also remove wide V-shaped gaps (a wedge of opening angle θ has relative protrusion
//! `(1 - sin θ/2) / sin θ/2`, 0.155 at 120°), such as the one between thumb and index finger.
//!
//! # Degree-1 vertices of the exterior axis
//!
//! The exterior axis of a concavity runs out through the convex hull (its Voronoi edge goes to
//! infinity and is dropped). Those open ends are degree-1 vertices but not endings of the
//! shape: they are listed in [`MedialAxis::open_ends`], not in [`MedialAxis::endings`].

use crate::error::{Error, Result};
use crate::geometry::{cumulative_arclength, dist, perimeter, signed_area, Point};
use spade::handles::{FixedFaceHandle, FixedVertexHandle, PossiblyOuterTag};
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};

/// Parameters of [`medial_axis`].
#[non_exhaustive]
#[derive(Clone, Debug)]
pub struct MedialParams {
    /// Pruning threshold as a fraction of the perimeter, in `[0, 0.5]`: a Voronoi edge survives
    /// when the shorter contour arc between its two generators is at least `prune * perimeter`.
    /// `0` keeps the raw skeleton (up to the contraction of zero-length edges).
    pub prune: f64,
    /// Second pruning stage, in `[0, 1]`: a leaf branch is removed (least significant first) when
    /// all its discs lie inside the disc at its base (junction or open end) scaled by
    /// `1 + protrusion`. `0` switches the stage off. See the module docs.
    pub protrusion: f64,
}

impl Default for MedialParams {
    /// `prune = 0.03`, chosen by measurement on real hand silhouettes (see the module docs).
    fn default() -> Self {
        MedialParams {
            prune: 0.03,
            protrusion: 0.1,
        }
    }
}

impl MedialParams {
    /// Sets [`MedialParams::prune`].
    pub fn with_prune(mut self, prune: f64) -> Self {
        self.prune = prune;
        self
    }

    /// Sets [`MedialParams::protrusion`].
    pub fn with_protrusion(mut self, protrusion: f64) -> Self {
        self.protrusion = protrusion;
        self
    }

    fn validate(&self) -> Result<()> {
        if !(self.protrusion.is_finite() && (0.0..=1.0).contains(&self.protrusion)) {
            return Err(Error::param(
                "protrusion",
                format!("must be in [0, 1], got {}", self.protrusion),
            ));
        }
        if !(self.prune.is_finite() && (0.0..=0.5).contains(&self.prune)) {
            return Err(Error::param(
                "prune",
                format!("must be in [0, 0.5], got {}", self.prune),
            ));
        }
        Ok(())
    }
}

/// One side (interior or exterior) of a medial axis: a graph whose vertices are Voronoi vertices
/// (centres of maximal discs) and whose edges are Voronoi edges.
#[derive(Clone, Debug, Default)]
pub struct MedialAxis {
    /// Voronoi vertices: circumcentres of Delaunay triangles of this side.
    pub vertices: Vec<Point>,
    /// Radius of each vertex's disc (the circumradius), same order as `vertices`.
    pub radii: Vec<f64>,
    /// Medial edges as pairs of vertex indices.
    pub edges: Vec<[usize; 2]>,
    /// Per edge: the two contour indices whose Delaunay edge the medial edge is dual to.
    pub generators: Vec<[usize; 2]>,
    /// Degree-1 vertices of the axis (tips of branches), in increasing vertex order. On the
    /// exterior side the open ends at the convex hull are excluded (see `open_ends`).
    pub endings: Vec<usize>,
    /// Per ending: the two contour indices where its maximal disc touches the boundary (the
    /// generators of its terminal edge), ordered so that walking the contour forward from
    /// `tangents[k][0]` to `tangents[k][1]` runs through the pruned-away tip.
    pub tangents: Vec<[usize; 2]>,
    /// Degree-1 vertices of the exterior axis where it leaves through the convex hull
    /// (always empty for the interior axis).
    pub open_ends: Vec<usize>,
    /// Vertices of degree three or more.
    pub junctions: Vec<usize>,
    /// Vertex paths between vertices of degree other than two (endings, open ends, junctions);
    /// a closed loop without such vertices is one path that starts and ends at the same vertex.
    pub branches: Vec<Vec<usize>>,
}

impl MedialAxis {
    /// `true` when the axis has no vertex at all.
    pub fn is_empty(&self) -> bool {
        self.vertices.is_empty()
    }

    /// Total length of the axis' edges.
    pub fn length(&self) -> f64 {
        self.edges
            .iter()
            .map(|&[a, b]| dist(self.vertices[a], self.vertices[b]))
            .sum()
    }
}

/// The medial axis of a closed curve: both sides.
#[derive(Clone, Debug, Default)]
pub struct Skeleton {
    /// The axis inside the curve.
    pub interior: MedialAxis,
    /// The axis outside the curve, within its convex hull.
    pub exterior: MedialAxis,
}

const _: () = {
    const fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<MedialAxis>();
    assert_send_sync::<Skeleton>();
    assert_send_sync::<MedialParams>();
};

/// The pruned medial axis (interior and exterior) of a dense closed contour.
///
/// `contour` is a closed polygon (first point not repeated), positively oriented (signed area
/// > 0 with x = column, y = row), densely and roughly uniformly sampled.
///
/// # Errors
///
/// [`Error::InvalidInput`] for fewer than 3 points, a non-finite coordinate or a negatively
/// oriented contour; [`Error::InvalidParameter`] for `prune` outside `[0, 0.5]`;
/// [`Error::Degenerate`] for a zero-area contour or when the triangulation fails;
/// [`Error::SelfIntersecting`] when two contour edges cross.
///
/// # Runtime
///
/// O(n log n) for n contour points (the constrained Delaunay triangulation); the rest is linear.
pub fn medial_axis(contour: &[Point], params: &MedialParams) -> Result<Skeleton> {
    params.validate()?;
    let tri = Triangulated::new(contour)?;
    let s = cumulative_arclength(contour);
    let total = perimeter(contour);
    let threshold = params.prune * total;
    let keep = |g: [usize; 2]| short_arc(&s, total, g[0], g[1]) >= threshold;
    let interior = tri
        .side(Side::Interior)
        .build(keep, true, tri.tol, params.protrusion);
    let exterior = tri
        .side(Side::Exterior)
        .build(keep, false, tri.tol, params.protrusion);
    Ok(Skeleton { interior, exterior })
}

/// The unpruned medial axis: every Voronoi edge between two triangles of the same side is kept
/// (only zero-length edges between cocircular triangles are contracted). For figures and tests.
///
/// # Errors
///
/// As [`medial_axis`].
///
/// # Runtime
///
/// O(n log n) for n contour points.
pub fn raw_medial_axis(contour: &[Point]) -> Result<Skeleton> {
    let tri = Triangulated::new(contour)?;
    let interior = tri
        .side(Side::Interior)
        .build(|_| true, false, tri.tol, 0.0);
    let exterior = tri
        .side(Side::Exterior)
        .build(|_| true, false, tri.tol, 0.0);
    Ok(Skeleton { interior, exterior })
}

/// Length of the shorter contour arc between contour indices `a` and `b`.
fn short_arc(s: &[f64], total: f64, a: usize, b: usize) -> f64 {
    let d = (s[b] - s[a]).abs();
    d.min(total - d)
}

type Cdt = ConstrainedDelaunayTriangulation<Point2<f64>>;

#[derive(Clone, Copy, PartialEq, Eq)]
enum Side {
    Interior = 1,
    Exterior = 2,
}

struct Triangulated {
    cdt: Cdt,
    /// spade vertex index -> contour index (first occurrence of that position).
    rep: Vec<usize>,
    /// per face (spade's all-faces index): 0 unlabelled / outer, 1 interior, 2 exterior.
    label: Vec<u8>,
    /// contraction tolerance for zero-length medial edges.
    tol: f64,
    /// Exterior Voronoi vertices with a larger radius are treated as lying at infinity.
    far: f64,
}

/// Exterior Voronoi vertices whose disc is larger than this many bounding-box diagonals are
/// treated as at infinity (open ends). Along a straight or convex stretch of boundary the
/// exterior axis runs off to infinity; the dense samples there are nearly collinear, their
/// exterior Delaunay triangles are slivers, and the circumcentres of slivers are numerically
/// meaningless (radii of 1e16 were seen on a sampled triangle, and an "edge" between two of them
/// can cross the shape, which gave LFS = 0 in the middle of its sides). Such a disc never
/// determines the local feature size: the interior axis is always within one diagonal.
const EXTERIOR_FAR: f64 = 4.0;

/// Validates the contract shared by all functions of the medial-axis stage.
pub(crate) fn validate_contour(contour: &[Point]) -> Result<()> {
    if contour.len() < 3 {
        return Err(Error::InvalidInput(format!(
            "contour needs at least 3 points, got {}",
            contour.len()
        )));
    }
    if let Some(i) = contour
        .iter()
        .position(|p| !(p[0].is_finite() && p[1].is_finite()))
    {
        return Err(Error::InvalidInput(format!(
            "contour point {i} is not finite"
        )));
    }
    let a = signed_area(contour);
    let scale = bbox_diag(contour);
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

fn bbox_diag(points: &[Point]) -> f64 {
    let (mut x0, mut y0, mut x1, mut y1) =
        (f64::INFINITY, f64::INFINITY, -f64::INFINITY, -f64::INFINITY);
    for p in points {
        x0 = x0.min(p[0]);
        y0 = y0.min(p[1]);
        x1 = x1.max(p[0]);
        y1 = y1.max(p[1]);
    }
    if points.is_empty() {
        0.0
    } else {
        (x1 - x0).hypot(y1 - y0)
    }
}

/// Insertion order for the triangulation: biased randomized insertion order (Amenta, Choi &
/// Rote 2003). Point `i` goes to round `r` with probability `2^-(r+1)` (a fixed hash of `i`, so
/// the order is deterministic), the last round holding half the points; within a round the
/// points follow a Hilbert curve, so each is located in O(1) walking from its predecessor.
fn brio_order(points: &[Point]) -> Vec<usize> {
    let (mut x0, mut y0, mut x1, mut y1) =
        (f64::INFINITY, f64::INFINITY, -f64::INFINITY, -f64::INFINITY);
    for p in points {
        x0 = x0.min(p[0]);
        y0 = y0.min(p[1]);
        x1 = x1.max(p[0]);
        y1 = y1.max(p[1]);
    }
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

fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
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

/// Does segment p1-p2 properly cross segment q1-q2 (sharing no endpoint)?
fn segments_cross(p1: Point, p2: Point, q1: Point, q2: Point) -> bool {
    let orient = |a: Point, b: Point, c: Point| {
        (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    };
    let d1 = orient(q1, q2, p1);
    let d2 = orient(q1, q2, p2);
    let d3 = orient(p1, p2, q1);
    let d4 = orient(p1, p2, q2);
    ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
}

impl Triangulated {
    fn new(contour: &[Point]) -> Result<Triangulated> {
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
        let diag = bbox_diag(contour);
        Ok(Triangulated {
            cdt,
            rep,
            label,
            tol: 1e-9 * diag,
            far: EXTERIOR_FAR * diag,
        })
    }

    /// The raw Voronoi graph of one side.
    fn side(&self, side: Side) -> RawSide {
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
struct RawSide {
    pos: Vec<Point>,
    radius: Vec<f64>,
    hull: Vec<bool>,
    edges: Vec<[usize; 2]>,
    gens: Vec<[usize; 2]>,
    side: Option<Side>,
}

fn find(parent: &mut [usize], mut x: usize) -> usize {
    while parent[x] != x {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    x
}

impl RawSide {
    /// Prune (keep edges for which `keep(generators)`), contract zero-length edges, select the
    /// largest component (`largest_only`), compact, classify.
    fn build(
        self,
        keep: impl Fn([usize; 2]) -> bool,
        largest_only: bool,
        tol: f64,
        protrusion: f64,
    ) -> MedialAxis {
        let nv = self.pos.len();
        let interior = self.side == Some(Side::Interior);
        let kept: Vec<usize> = (0..self.edges.len())
            .filter(|&k| keep(self.gens[k]))
            .collect();
        if kept.is_empty() {
            if !interior || nv == 0 {
                return MedialAxis::default();
            }
            // A disc: the axis is the centre of the largest inscribed circle.
            let mut best = 0;
            for v in 1..nv {
                if self.radius[v] > self.radius[best] {
                    best = v;
                }
            }
            return MedialAxis {
                vertices: vec![self.pos[best]],
                radii: vec![self.radius[best]],
                ..MedialAxis::default()
            };
        }
        // Contract zero-length edges.
        let mut parent: Vec<usize> = (0..nv).collect();
        for &k in &kept {
            let [a, b] = self.edges[k];
            if dist(self.pos[a], self.pos[b]) <= tol {
                let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
                if ra != rb {
                    parent[ra.max(rb)] = ra.min(rb);
                }
            }
        }
        // Components over all kept edges (on the contracted graph).
        let mut comp = parent.clone();
        for &k in &kept {
            let [a, b] = self.edges[k];
            let (ra, rb) = (find(&mut comp, a), find(&mut comp, b));
            if ra != rb {
                comp[ra.max(rb)] = ra.min(rb);
            }
        }
        let mut weight = vec![0.0f64; nv];
        let mut used = vec![false; nv];
        for &k in &kept {
            let [a, b] = self.edges[k];
            let r = find(&mut comp, a);
            weight[r] += dist(self.pos[a], self.pos[b]);
            used[a] = true;
            used[b] = true;
        }
        let chosen = if largest_only {
            let mut best = usize::MAX;
            for v in 0..nv {
                if used[v]
                    && find(&mut comp, v) == v
                    && (best == usize::MAX || weight[v] > weight[best])
                {
                    best = v;
                }
            }
            Some(best)
        } else {
            None
        };
        // Cluster representative: the member with the largest radius.
        let mut best_member = vec![usize::MAX; nv];
        for (v, &u) in used.iter().enumerate() {
            if !u {
                continue;
            }
            if let Some(c) = chosen {
                if find(&mut comp, v) != c {
                    continue;
                }
            }
            let r = find(&mut parent, v);
            let bm = best_member[r];
            if bm == usize::MAX || self.radius[v] > self.radius[bm] {
                best_member[r] = v;
            }
        }
        let mut new_id = vec![usize::MAX; nv];
        let mut axis = MedialAxis::default();
        let mut hull_flag = Vec::new();
        for r in 0..nv {
            let bm = best_member[r];
            if bm != usize::MAX {
                new_id[r] = axis.vertices.len();
                axis.vertices.push(self.pos[bm]);
                axis.radii.push(self.radius[bm]);
                hull_flag.push(false);
            }
        }
        for v in 0..nv {
            if self.hull[v] {
                let r = find(&mut parent, v);
                if new_id[r] != usize::MAX {
                    hull_flag[new_id[r]] = true;
                }
            }
        }
        // Edges between clusters; `left[k]` = new id of the vertex left of the generator edge.
        let mut left = Vec::new();
        let mut pairs: Vec<([usize; 2], usize)> = Vec::new();
        for &k in &kept {
            let [a, b] = self.edges[k];
            let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
            let (ia, ib) = (new_id[ra], new_id[rb]);
            if ia == usize::MAX || ib == usize::MAX || ia == ib {
                continue;
            }
            pairs.push(([ia.min(ib), ia.max(ib)], pairs.len()));
            axis.edges.push([ia, ib]);
            axis.generators.push(self.gens[k]);
            left.push(ia);
        }
        // Drop parallel edges (cannot happen on a tree; kept as a guard): first one wins.
        pairs.sort_unstable();
        let mut drop = vec![false; axis.edges.len()];
        for w in pairs.windows(2) {
            if w[0].0 == w[1].0 {
                drop[w[1].1] = true;
            }
        }
        if drop.iter().any(|&d| d) {
            let mut k = 0;
            axis.edges.retain(|_| {
                k += 1;
                !drop[k - 1]
            });
            let mut k = 0;
            axis.generators.retain(|_| {
                k += 1;
                !drop[k - 1]
            });
            let mut k = 0;
            left.retain(|_| {
                k += 1;
                !drop[k - 1]
            });
        }
        if protrusion > 0.0 && interior {
            simplify(&mut axis, &mut left, &mut hull_flag, interior, protrusion);
        }
        classify(&mut axis, &left, &hull_flag, interior);
        axis
    }
}

/// Scale-axis style removal of insignificant leaf branches, least significant first.
///
/// A leaf branch runs from an ending to its base node (a junction, the open end of an exterior
/// pocket, or the other end of a lone path — then the end with the larger disc). Its protrusion is
/// `max over its vertices v of (|x_v - x_base| + r_v - r_base) / r_base`: how far its discs reach
/// beyond the base disc, relative to that disc. A branch whose discs all lie inside the base disc
/// scaled by `1 + protrusion` adds nothing to the shape (Giesen et al.'s scale axis) and is removed.
fn simplify(
    axis: &mut MedialAxis,
    left: &mut Vec<usize>,
    hull: &mut Vec<bool>,
    interior: bool,
    tau: f64,
) {
    loop {
        let nv = axis.vertices.len();
        let mut start = vec![0usize; nv + 1];
        for &[a, b] in &axis.edges {
            start[a + 1] += 1;
            start[b + 1] += 1;
        }
        for v in 0..nv {
            start[v + 1] += start[v];
        }
        let mut fill = start.clone();
        let mut adj = vec![0usize; start[nv]];
        for &[a, b] in &axis.edges {
            adj[fill[a]] = b;
            fill[a] += 1;
            adj[fill[b]] = a;
            fill[b] += 1;
        }
        let deg = |v: usize| start[v + 1] - start[v];
        let open = |v: usize| !interior && hull[v] && deg(v) == 1;
        // (relative protrusion, path without its base, base or MAX when the path is collapsed)
        let mut best: Option<(f64, Vec<usize>, usize)> = None;
        let mut path = Vec::new();
        for v0 in 0..nv {
            if deg(v0) != 1 || open(v0) {
                continue;
            }
            path.clear();
            path.push(v0);
            let (mut prev, mut cur) = (v0, adj[start[v0]]);
            while deg(cur) == 2 && cur != v0 {
                path.push(cur);
                let (n0, n1) = (adj[start[cur]], adj[start[cur] + 1]);
                let nx = if n0 == prev { n1 } else { n0 };
                prev = cur;
                cur = nx;
            }
            let base;
            let mut collapse = usize::MAX;
            if deg(cur) == 1 && !open(cur) {
                // A lone path between two endings: measured from its larger end disc, collapsed to
                // its largest disc (interior) when insignificant. Visit it once.
                if cur < v0 {
                    continue;
                }
                path.push(cur);
                let (a, b) = (v0, cur);
                base = if axis.radii[a] >= axis.radii[b] { a } else { b };
                let mut big = path[0];
                for &v in path.iter() {
                    if axis.radii[v] > axis.radii[big] {
                        big = v;
                    }
                }
                collapse = big;
            } else {
                base = cur;
            }
            let (xb, rb) = (axis.vertices[base], axis.radii[base].max(f64::MIN_POSITIVE));
            let prot = path
                .iter()
                .filter(|&&v| v != base)
                .map(|&v| (dist(axis.vertices[v], xb) + axis.radii[v] - rb) / rb)
                .fold(f64::NEG_INFINITY, f64::max);
            if prot < tau && best.as_ref().is_none_or(|b| prot < b.0) {
                let mut p = path.clone();
                if collapse != usize::MAX {
                    p.retain(|&v| v != collapse || !interior);
                    if !interior {
                        p.push(base);
                        p.dedup();
                    }
                } else if !interior && open(cur) && deg(cur) == 1 {
                    // an exterior pocket that is a single path to the hull: remove it whole
                    p.push(cur);
                }
                best = Some((prot, p, base));
            }
        }
        let Some((_, remove, _)) = best else { return };
        let mut gone = vec![false; nv];
        for v in remove {
            gone[v] = true;
        }
        let mut new_id = vec![usize::MAX; nv];
        let mut verts = Vec::new();
        let mut radii = Vec::new();
        let mut hull2 = Vec::new();
        for v in 0..nv {
            if !gone[v] {
                new_id[v] = verts.len();
                verts.push(axis.vertices[v]);
                radii.push(axis.radii[v]);
                hull2.push(hull[v]);
            }
        }
        let mut edges = Vec::new();
        let mut gens = Vec::new();
        let mut left2 = Vec::new();
        for (k, &[a, b]) in axis.edges.iter().enumerate() {
            if !gone[a] && !gone[b] {
                edges.push([new_id[a], new_id[b]]);
                gens.push(axis.generators[k]);
                left2.push(new_id[left[k]]);
            }
        }
        axis.vertices = verts;
        axis.radii = radii;
        axis.edges = edges;
        axis.generators = gens;
        *left = left2;
        *hull = hull2;
    }
}

/// Fills endings, tangents, open ends, junctions and branches from vertices and edges.
fn classify(axis: &mut MedialAxis, left: &[usize], hull: &[bool], interior: bool) {
    let nv = axis.vertices.len();
    // CSR adjacency: (neighbour, edge index).
    let mut start = vec![0usize; nv + 1];
    for &[a, b] in &axis.edges {
        start[a + 1] += 1;
        start[b + 1] += 1;
    }
    for v in 0..nv {
        start[v + 1] += start[v];
    }
    let mut fill = start.clone();
    let mut adj = vec![(0usize, 0usize); start[nv]];
    for (k, &[a, b]) in axis.edges.iter().enumerate() {
        adj[fill[a]] = (b, k);
        fill[a] += 1;
        adj[fill[b]] = (a, k);
        fill[b] += 1;
    }
    let deg = |v: usize| start[v + 1] - start[v];
    for v in 0..nv {
        match deg(v) {
            1 => {
                if !interior && hull[v] {
                    axis.open_ends.push(v);
                    continue;
                }
                let k = adj[start[v]].1;
                let [a, b] = axis.generators[k];
                // Interior: the region left of a->b is bounded by the contour from b forward to
                // a; exterior: from a forward to b.
                let on_left = left[k] == v;
                let t = if on_left == interior { [b, a] } else { [a, b] };
                axis.endings.push(v);
                axis.tangents.push(t);
            }
            d if d >= 3 => axis.junctions.push(v),
            _ => {}
        }
    }
    // Branches.
    let mut edge_used = vec![false; axis.edges.len()];
    let walk = |from: usize, first: usize, edge_used: &mut Vec<bool>| -> Vec<usize> {
        let mut path = vec![from];
        let (mut prev_edge, mut cur) = (adj[first].1, adj[first].0);
        edge_used[prev_edge] = true;
        path.push(cur);
        while deg(cur) == 2 && cur != from {
            let (n0, e0) = adj[start[cur]];
            let (n1, e1) = adj[start[cur] + 1];
            let (nx, ex) = if e0 == prev_edge { (n1, e1) } else { (n0, e0) };
            if edge_used[ex] {
                break;
            }
            edge_used[ex] = true;
            prev_edge = ex;
            cur = nx;
            path.push(cur);
        }
        path
    };
    for v in 0..nv {
        if deg(v) == 2 {
            continue;
        }
        for slot in start[v]..start[v + 1] {
            if !edge_used[adj[slot].1] {
                let p = walk(v, slot, &mut edge_used);
                axis.branches.push(p);
            }
        }
    }
    for v in 0..nv {
        for slot in start[v]..start[v + 1] {
            if !edge_used[adj[slot].1] {
                let p = walk(v, slot, &mut edge_used);
                axis.branches.push(p);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::{
        circle, data_root, ellipse, hand, image_contour, noisy_circle, rectangle, star,
    };

    #[test]
    fn circle_has_no_endings() {
        let c = circle(100.0, 1000);
        let sk = medial_axis(&c, &MedialParams::default()).unwrap();
        let ax = &sk.interior;
        assert!(ax.endings.len() <= 1, "endings {:?}", ax.endings);
        assert!(ax.vertices.len() <= 3);
        for (v, r) in ax.vertices.iter().zip(&ax.radii) {
            assert!(v[0].hypot(v[1]) < 1.0);
            assert!((r - 100.0).abs() < 0.5);
        }
        assert!(sk.exterior.is_empty());
    }

    #[test]
    fn ellipse_two_endings_near_foci_of_evolute() {
        let (a, b) = (200.0, 100.0);
        let c = ellipse(a, b, 2000);
        let sk = medial_axis(&c, &MedialParams::default()).unwrap();
        let ax = &sk.interior;
        assert_eq!(ax.endings.len(), 2, "{:?}", ax.endings);
        assert!(ax.junctions.is_empty());
        assert_eq!(ax.branches.len(), 1);
        let xe = (a * a - b * b) / a;
        let mut xs: Vec<f64> = ax.endings.iter().map(|&v| ax.vertices[v][0]).collect();
        xs.sort_by(f64::total_cmp);
        // The pruned ending lies a little inside the true end of the axis.
        assert!(xs[0] < -0.8 * xe && xs[0] > -xe - 1.0, "{xs:?}");
        assert!(xs[1] > 0.8 * xe && xs[1] < xe + 1.0, "{xs:?}");
        for &v in &ax.endings {
            assert!(ax.vertices[v][1].abs() < 1.0);
        }
        // All axis vertices on the major axis segment.
        for v in &ax.vertices {
            assert!(v[1].abs() < 1.0 && v[0].abs() <= xe + 1.0);
        }
        // Tangent arcs: forward from t0 to t1 is the short arc through the tip.
        let s = cumulative_arclength(&c);
        let total = perimeter(&c);
        for (k, &v) in ax.endings.iter().enumerate() {
            let [t0, t1] = ax.tangents[k];
            let fwd = (s[t1] - s[t0]).rem_euclid(total);
            assert!(fwd < 0.5 * total);
            // the tip (x = ±a) lies on that arc
            let tip = if ax.vertices[v][0] > 0.0 { 0 } else { 1000 };
            let ft = (s[tip] - s[t0]).rem_euclid(total);
            assert!(ft <= fwd, "tip not on the tangent arc");
        }
    }

    #[test]
    fn rectangle_four_endings_at_corners() {
        for rc in [0.0, 10.0] {
            let c = rectangle(300.0, 150.0, rc, 1800);
            let sk = medial_axis(&c, &MedialParams::default()).unwrap();
            let ax = &sk.interior;
            assert_eq!(ax.endings.len(), 4, "rc {rc}: {:?}", ax.endings);
            assert_eq!(ax.junctions.len(), 2, "rc {rc}");
            for &v in &ax.endings {
                let p = ax.vertices[v];
                let corner_dist = [[0.0, 0.0], [300.0, 0.0], [300.0, 150.0], [0.0, 150.0]]
                    .iter()
                    .map(|&q| dist(p, q))
                    .fold(f64::INFINITY, f64::min);
                assert!(corner_dist < 40.0, "rc {rc}: ending {p:?}");
            }
            assert!(sk.exterior.is_empty() || sk.exterior.edges.is_empty());
        }
    }

    #[test]
    fn star_five_endings_and_exterior_concavities() {
        let c = star(100.0, 0.3, 2000);
        let sk = medial_axis(&c, &MedialParams::default()).unwrap();
        assert_eq!(sk.interior.endings.len(), 5);
        assert_eq!(sk.exterior.endings.len(), 5, "{:?}", sk.exterior);
        assert_eq!(sk.exterior.open_ends.len(), 5);
    }

    #[test]
    fn synthetic_hand_one_ending_per_finger() {
        let c = hand(2000);
        let sk = medial_axis(&c, &MedialParams::default()).unwrap();
        let ax = &sk.interior;
        let tips: Vec<Point> = ax.endings.iter().map(|&v| ax.vertices[v]).collect();
        let fingers = [150.0f64, 105.0, 85.0, 65.0, 40.0];
        for ang in fingers {
            let t = ang.to_radians();
            let hits = tips
                .iter()
                .filter(|p| {
                    let along = p[0] * t.cos() + p[1] * t.sin();
                    let across = (-p[0] * t.sin() + p[1] * t.cos()).abs();
                    along > 60.0 && across < 6.0
                })
                .count();
            assert_eq!(hits, 1, "finger at {ang}: {tips:?}");
        }
    }

    #[test]
    fn noisy_circle_few_endings() {
        let c = noisy_circle(100.0, 0.01, 1500, 7);
        let sk = medial_axis(&c, &MedialParams::default()).unwrap();
        assert!(sk.interior.endings.len() <= 3, "{:?}", sk.interior.endings);
        let raw = raw_medial_axis(&c).unwrap();
        assert!(raw.interior.endings.len() > 50);
    }

    #[test]
    fn raw_axis_is_a_tree_with_graph_invariants() {
        let c = star(100.0, 0.3, 600);
        let raw = raw_medial_axis(&c).unwrap();
        for ax in [&raw.interior, &raw.exterior] {
            assert_eq!(ax.vertices.len(), ax.radii.len());
            assert_eq!(ax.edges.len(), ax.generators.len());
            assert_eq!(ax.endings.len(), ax.tangents.len());
            for e in &ax.edges {
                assert!(e[0] < ax.vertices.len() && e[1] < ax.vertices.len() && e[0] != e[1]);
            }
            for v in &ax.vertices {
                assert!(v[0].is_finite() && v[1].is_finite());
            }
            let nb: usize = ax.branches.iter().map(|b| b.len() - 1).sum();
            assert_eq!(nb, ax.edges.len());
        }
        // interior of a simple polygon: a tree
        assert_eq!(raw.interior.edges.len() + 1, raw.interior.vertices.len());
        // Radii: each vertex's disc touches the generators of its edges.
        let ax = &raw.interior;
        for (k, &[a, _]) in ax.edges.iter().enumerate() {
            let [g0, g1] = ax.generators[k];
            assert!((dist(ax.vertices[a], c[g0]) - ax.radii[a]).abs() < 1e-6 * 100.0);
            assert!((dist(ax.vertices[a], c[g1]) - ax.radii[a]).abs() < 1e-6 * 100.0);
        }
    }

    #[test]
    fn invariance_of_ending_count() {
        let c = star(100.0, 0.3, 1500);
        let base = medial_axis(&c, &MedialParams::default()).unwrap();
        let (ni, ne) = (base.interior.endings.len(), base.exterior.endings.len());
        let th: f64 = 0.7;
        let moved: Vec<Point> = c
            .iter()
            .map(|p| {
                [
                    3.0 * (th.cos() * p[0] - th.sin() * p[1]) + 500.0,
                    3.0 * (th.sin() * p[0] + th.cos() * p[1]) - 20.0,
                ]
            })
            .collect();
        let mut shifted = moved.clone();
        shifted.rotate_left(377);
        let sk = medial_axis(&shifted, &MedialParams::default()).unwrap();
        assert_eq!(sk.interior.endings.len(), ni);
        assert_eq!(sk.exterior.endings.len(), ne);
    }

    #[test]
    fn errors() {
        let p = MedialParams::default();
        assert!(matches!(
            medial_axis(&[[0.0, 0.0], [1.0, 0.0]], &p),
            Err(Error::InvalidInput(_))
        ));
        let mut c = circle(10.0, 50);
        c[3][1] = f64::NAN;
        assert!(matches!(medial_axis(&c, &p), Err(Error::InvalidInput(_))));
        let mut c = circle(10.0, 50);
        c.reverse();
        assert!(matches!(medial_axis(&c, &p), Err(Error::InvalidInput(_))));
        let c = circle(10.0, 50);
        assert!(matches!(
            medial_axis(&c, &MedialParams::default().with_prune(0.7)),
            Err(Error::InvalidParameter { name: "prune", .. })
        ));
        let line = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]];
        assert!(matches!(medial_axis(&line, &p), Err(Error::Degenerate(_))));
        // A bow tie with positive net area: self-intersecting.
        let bow = [[0.0, 0.0], [4.0, 0.0], [4.0, 2.0], [1.0, -1.0], [0.0, 2.0]];
        let r = medial_axis(&bow, &p);
        assert!(
            matches!(
                r,
                Err(Error::SelfIntersecting { .. })
                    | Err(Error::Degenerate(_))
                    | Err(Error::InvalidInput(_))
            ),
            "{r:?}"
        );
    }

    #[test]
    fn duplicate_points_are_tolerated() {
        let mut c = circle(50.0, 400);
        c.insert(10, c[10]);
        let sk = medial_axis(&c, &MedialParams::default()).unwrap();
        assert!(sk.interior.endings.len() <= 1);
        for g in &sk.interior.generators {
            assert!(g[0] < c.len() && g[1] < c.len());
        }
    }

    /// Measurement behind the default `prune` (prints a table; asserts only sanity).
    #[test]
    fn kimia_hand_endings() {
        let Some(root) = data_root() else { return };
        let dir = root.join("kimia99_rotnorm/raw");
        let prunes = [0.01, 0.015, 0.02, 0.025, 0.03, 0.04, 0.05, 0.06];
        for smooth in [0.0, 1.0] {
            for prot in [0.0, 0.05, 0.1, 0.2] {
                eprintln!("smooth sigma = {smooth} samples (spacing 1 px), protrusion = {prot}");
                eprintln!("prune | interior endings, hands 1..11 | exterior endings | junctions");
                for &pr in &prunes {
                    let mut ie = Vec::new();
                    let mut ee = Vec::new();
                    let mut jn = Vec::new();
                    for k in 1..=11 {
                        let path = dir.join(format!("trainimage7_{k}.png"));
                        if !path.exists() {
                            eprintln!("skipping: {} missing", path.display());
                            return;
                        }
                        let c = image_contour(&path, smooth, 1.0);
                        let p = MedialParams::default().with_prune(pr).with_protrusion(prot);
                        let sk = medial_axis(&c, &p).unwrap();
                        ie.push(sk.interior.endings.len());
                        ee.push(sk.exterior.endings.len());
                        jn.push(sk.interior.junctions.len());
                    }
                    eprintln!("{pr:.3} | {ie:?} | {ee:?} | {jn:?}");
                }
            }
        }
    }

    /// Debug figure: MEDIALMARK_FIG=dir renders the Kimia hands with their axes (not a test of
    /// anything; skipped unless the variable is set).
    #[test]
    fn kimia_hand_figures() {
        let Some(out) = std::env::var_os("MEDIALMARK_FIG") else {
            return;
        };
        let Some(root) = data_root() else { return };
        let env = |k: &str, d: f64| {
            std::env::var(k)
                .ok()
                .and_then(|s| s.parse().ok())
                .unwrap_or(d)
        };
        let params = MedialParams::default()
            .with_prune(env("MEDIALMARK_PRUNE", 0.03))
            .with_protrusion(env("MEDIALMARK_PROTRUSION", 0.1));
        for k in 1..=11 {
            let path = root.join(format!("kimia99_rotnorm/raw/trainimage7_{k}.png"));
            let c = image_contour(&path, 0.0, 1.0);
            let sk = medial_axis(&c, &params).unwrap();
            let s = 4.0;
            let mut img =
                image::RgbImage::from_pixel(128 * 4, 128 * 4, image::Rgb([255, 255, 255]));
            let mut plot = |p: Point, col: [u8; 3], rad: i64| {
                for dx in -rad..=rad {
                    for dy in -rad..=rad {
                        let (x, y) = ((p[0] * s) as i64 + dx, (p[1] * s) as i64 + dy);
                        if x >= 0 && y >= 0 && x < 512 && y < 512 {
                            img.put_pixel(x as u32, y as u32, image::Rgb(col));
                        }
                    }
                }
            };
            for p in &c {
                plot(*p, [0, 0, 0], 0);
            }
            for (ax, col) in [(&sk.interior, [0, 0, 255]), (&sk.exterior, [0, 160, 0])] {
                for &[a, b] in &ax.edges {
                    for t in 0..20 {
                        let u = t as f64 / 20.0;
                        let (pa, pb) = (ax.vertices[a], ax.vertices[b]);
                        plot(
                            [pa[0] + u * (pb[0] - pa[0]), pa[1] + u * (pb[1] - pa[1])],
                            col,
                            0,
                        );
                    }
                }
                for (i, &e) in ax.endings.iter().enumerate() {
                    plot(ax.vertices[e], [255, 0, 0], 3);
                    for t in ax.tangents[i] {
                        plot(c[t], [255, 128, 0], 2);
                    }
                }
                for &e in &ax.junctions {
                    plot(ax.vertices[e], [200, 0, 200], 2);
                }
            }
            img.save(std::path::Path::new(&out).join(format!("hand{k}.png")))
                .unwrap();
        }
    }

    #[test]
    fn timing_report() {
        let c = star(100.0, 0.3, 2000);
        let p = MedialParams::default();
        let _ = medial_axis(&c, &p).unwrap();
        let reps = 20;
        let t0 = std::time::Instant::now();
        for _ in 0..reps {
            std::hint::black_box(medial_axis(std::hint::black_box(&c), &p).unwrap());
        }
        let dt = t0.elapsed().as_secs_f64() / reps as f64;
        eprintln!(
            "medial_axis: 2000 points star: {:.3} ms ({:.3} us/point)",
            dt * 1e3,
            dt * 1e6 / 2000.0
        );
    }
}

#[cfg(test)]
mod convex_polygon_tests {
    use super::*;
    use crate::contour::{resample, ContourParams};

    /// Sampled straight sides give sliver exterior triangles; their circumcentres must not make
    /// an exterior axis that reaches the shape (it gave LFS = 0 mid-side before EXTERIOR_FAR).
    #[test]
    fn convex_polygons_have_positive_lfs() {
        let polys: [&[Point]; 3] = [
            &[[0.0, 0.0], [100.0, 0.0], [50.0, 80.0]],
            &[[0.0, 0.0], [100.0, 0.0], [50.0, 86.602_540_378]],
            &[
                [0.0, 0.0],
                [60.0, -10.0],
                [110.0, 30.0],
                [80.0, 90.0],
                [10.0, 70.0],
            ],
        ];
        for poly in polys {
            let c = resample(poly, &ContourParams::default()).unwrap();
            let sk = medial_axis(&c.points, &MedialParams::default()).unwrap();
            let lfs = crate::lfs::local_feature_size(&c.points, &sk).unwrap();
            let min = lfs.iter().copied().fold(f64::INFINITY, f64::min);
            let spacing = c.perimeter / c.points.len() as f64;
            // Only at a corner does the LFS of a polygon go to zero; a sample next to a corner
            // is at least about a spacing from it.
            assert!(min > 0.05 * spacing, "min LFS {min} (spacing {spacing})");
            assert!(sk.exterior.radii.iter().all(|&r| r <= EXTERIOR_FAR * 200.0));
        }
    }
}
