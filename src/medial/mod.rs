//! The medial axis of a closed contour, from the Voronoi diagram of its dense boundary samples.
//!
//! What a user needs to know is on [`MedialAxis`] (the stage is used through the crate root).

mod prune;
#[cfg(test)]
mod tests;
mod topology;
mod triangulation;
mod voronoi;

use crate::contour::Contour;
use crate::error::{Error, Result};
use crate::geometry::{cumulative_arclength, dist, perimeter, Point};
use triangulation::Triangulated;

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
///
/// The medial axis of a closed contour, from the Voronoi diagram of its dense boundary samples
/// (paper section 2.1).
///
/// The contour's points are triangulated with a *constrained* Delaunay triangulation (spade) whose
/// constraint edges are the contour's edges. The Voronoi vertices of the samples are the
/// circumcentres of the Delaunay triangles, and a Voronoi edge joins the circumcentres of two
/// triangles that share a Delaunay edge. Triangles inside the curve give the **interior** axis,
/// triangles outside it (inside the convex hull) the **exterior** axis; both converge to the
/// medial axis of the curve as the sampling gets denser (Brandt & Algazi 1992, Amenta et al.).
///
/// # Why a constrained triangulation
///
/// With dense sampling the contour's edges are Delaunay edges anyway, so the CDT equals the
/// plain Delaunay triangulation almost everywhere. Where it does not (a sharp corner, a
/// one-pixel neck, spacing that is not quite uniform), a plain triangulation would have triangles
/// that straddle the curve and could not be called inside or outside. With the contour edges
/// as constraints every triangle is entirely on one side, and the side is found exactly: the
/// triangle left of a directed contour edge is inside (the contour is positively oriented), the
/// one on its right outside, and a flood fill across non-constraint edges labels the rest. The
/// price is a few constrained-Delaunay (not Delaunay) triangles whose circumcentres can lie a
/// little off; they are small and at the boundary, where pruning removes them.
///
/// The triangulation is built incrementally (points in a biased randomized insertion order,
/// Hilbert order within each round), then every contour edge is made a constraint; with dense
/// samples the edge is almost always already a Delaunay edge and marking it is O(1). The result
/// is the same CDT as spade's bulk loader (the CDT of a point set and constraints is unique up to
/// cocircular ties), but linear in practice where the bulk loader is quadratic on curve samples.
///
/// # Pruning
///
/// The raw Voronoi skeleton has a spurious branch for every wiggle of the sampled boundary.
/// An edge is kept when its **boundary-length residual** (Ogniewicz & Kübler 1995) is large: the
/// edge is dual to a Delaunay edge between two contour points `a`, `b` (its *generators*), and the
/// residual is the length of the shorter contour arc between `a` and `b` — the amount of boundary
/// that the part of the axis beyond this edge "explains". An edge survives when
/// `residual >= prune * perimeter`. The criterion is scale invariant (a ratio of lengths), does not
/// depend on where the contour starts, and is monotone along the axis: the residual grows from the
/// tip of a branch towards the centre of the shape, so the surviving interior edges form one
/// connected tree and every surviving branch is merely shortened at its tip. A threshold relative
/// to the local radius alone (arc / r) is not used: it is blind to the size of the shape, so a
/// tiny but sharp bump of pixel noise (arc several times its tiny radius) would keep its branch.
///
/// The arc residual has one blind spot: near the centre of a round part (a palm, a noisy disc)
/// the generators of every edge are far apart along the contour, so short spurs survive there.
/// A second stage removes them, in the spirit of the scale axis transform (Giesen et al. 2009):
/// a leaf branch (from an ending to its base, a junction) is removed when all its discs lie
/// inside the base disc scaled by `1 + protrusion`, i.e. when
/// `max_v (|x_v - x_base| + r_v - r_base) < protrusion * r_base`; branches are removed least
/// protruding first and the test is repeated until every leaf branch passes. A finger protrudes
/// by its length (several palm radii), the corner of a rectangle by `sqrt 2 - 1 = 0.41` of the
/// end disc, a noise spur by the noise amplitude over the radius. A lone path whose discs all
/// lie in its largest end disc scaled likewise collapses to that disc (a near-circle).
///
/// After pruning, edges shorter than `1e-9` times the contour's bounding-box diagonal are
/// contracted: cocircular samples (a sampled circle, the round cap of a finger) produce many
/// Delaunay triangles with one and the same circumcentre, which would otherwise make a bush of
/// zero-length branches. For the interior axis the largest connected component (by total edge
/// length) is kept (a safety net; by monotonicity there is only one). For the exterior axis every
/// component is kept: the exterior of a hand has one tree per concavity (one between each pair
/// of fingers), all of which matter for the local feature size.
///
/// If no interior edge survives (a disc), the interior axis is the single vertex of the largest
/// inscribed circle: "no ending" is a legal outcome. If no exterior edge survives (a convex
/// shape), the exterior axis is empty.
///
/// # Choosing `prune`
///
/// The defaults come from measurements on the 11 Kimia-99 hands: see `docs/medial-measurements.md`.
///
/// The protrusion stage is applied to the interior axis only: on the exterior side it would
/// also remove wide V-shaped gaps (a wedge of opening angle θ has relative protrusion
/// `(1 - sin θ/2) / sin θ/2`, 0.155 at 120°), such as the one between thumb and index finger.
///
/// # Degree-1 vertices of the exterior axis
///
/// The exterior axis of a concavity runs out through the convex hull (its Voronoi edge goes to
/// infinity and is dropped). Those open ends are degree-1 vertices but not endings of the
/// shape: they are listed in [`MedialAxis::open_ends`], not in [`MedialAxis::endings`].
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
/// [`Error::InvalidInput`] for a negatively oriented contour (the count and finiteness of its
/// points were checked when it became a [`Contour`]); [`Error::InvalidParameter`] for `prune`
/// outside `[0, 0.5]`;
/// [`Error::Degenerate`] for a zero-area contour or when the triangulation fails;
/// [`Error::SelfIntersecting`] when two contour edges cross.
///
/// # Runtime
///
/// O(n log n) for n contour points (the constrained Delaunay triangulation); the rest is linear.
pub fn medial_axis(contour: &Contour, params: &MedialParams) -> Result<Skeleton> {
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
pub fn raw_medial_axis(contour: &Contour) -> Result<Skeleton> {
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

/// Which side of the contour a Voronoi graph lies on.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Side {
    Interior = 1,
    Exterior = 2,
}
