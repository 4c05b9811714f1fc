//! Shape contexts and the χ² distance between them.
//!
//! What a user needs to know is on [`ShapeContextParams`] (the stage is used through the crate root).

use crate::error::{Error, Result};
use crate::geometry::Point;

/// Largest [`ShapeContextParams::radial_bins`] and [`ShapeContextParams::angular_bins`]
/// accepted: shape contexts use a handful to a few dozen bins each way (5 × 12 by default).
pub const MAX_BINS: usize = 1024;

/// Largest number of bins of one histogram (`radial_bins * angular_bins`) accepted: 16384
/// values (128 KiB) per sample, so that the histograms of a few thousand samples fit in memory.
pub const MAX_HISTOGRAM_BINS: usize = 16384;

/// Parameters of [`shape_contexts`].
///
/// Shape contexts (Belongie, Malik & Puzicha, *Shape Matching and Object Recognition Using Shape
/// Contexts*, PAMI 2002): for each query point, a log-polar histogram of where the other points of a
/// shape lie relative to it, and the χ² distance between two such histograms.
///
/// Conventions (those of Belongie's reference code unless noted):
///
/// - Distances are divided by the **mean pairwise distance** of `points`, so the histograms are
///   invariant to scale; they are differences of points, so they are invariant to translation.
/// - `radial_bins` bins are log-spaced: `radial_bins` bin edges run geometrically from `r_inner` to
///   `r_outer` (times the mean distance). The innermost bin also holds everything closer than
///   `r_inner`; points at `r_outer` or beyond are **not counted** (Belongie discards them). With one
///   radial bin, that bin is `[0, r_outer)`.
/// - `angular_bins` equal sectors, bin 0 starting at angle 0 (the +x axis) and going towards +y.
/// - A point coincident with the query (closer than `1e-9` times the mean distance) is skipped, so a
///   sample's own position does not count in its own histogram.
/// - Each histogram is normalised to sum 1. A query with no point in range keeps an all-zero
///   histogram; [`chi2`] of two empty histograms is 0, of an empty and a non-empty one 1.
/// - Absolute angles by default. With [`ShapeContextParams::rotation_invariant`] each query's angles
///   are measured from its own reference direction (normally the local contour tangent). The shapes
///   users landmark are usually in a consistent pose, and there absolute angles discriminate better
///   (a rotation invariant descriptor cannot tell the top of a shape from the bottom by direction).
#[non_exhaustive]
#[derive(Clone, Debug, PartialEq)]
pub struct ShapeContextParams {
    /// Number of log-spaced radial bins (default 5, as Belongie); at most [`MAX_BINS`].
    pub radial_bins: usize,
    /// Number of angular sectors (default 12, as Belongie); at most [`MAX_BINS`].
    pub angular_bins: usize,
    /// Inner radius in units of the mean pairwise distance (default 0.125).
    pub r_inner: f64,
    /// Outer radius in units of the mean pairwise distance (default 2.0); farther points are not
    /// counted.
    pub r_outer: f64,
    /// Measure angles relative to a per-query reference angle (default `false`, see the module
    /// docs).
    pub rotation_invariant: bool,
}

impl Default for ShapeContextParams {
    fn default() -> Self {
        ShapeContextParams {
            radial_bins: 5,
            angular_bins: 12,
            r_inner: 0.125,
            r_outer: 2.0,
            rotation_invariant: false,
        }
    }
}

impl ShapeContextParams {
    /// Sets [`radial_bins`](Self::radial_bins).
    pub fn with_radial_bins(mut self, v: usize) -> Self {
        self.radial_bins = v;
        self
    }
    /// Sets [`angular_bins`](Self::angular_bins).
    pub fn with_angular_bins(mut self, v: usize) -> Self {
        self.angular_bins = v;
        self
    }
    /// Sets [`r_inner`](Self::r_inner).
    pub fn with_r_inner(mut self, v: f64) -> Self {
        self.r_inner = v;
        self
    }
    /// Sets [`r_outer`](Self::r_outer).
    pub fn with_r_outer(mut self, v: f64) -> Self {
        self.r_outer = v;
        self
    }
    /// Sets [`rotation_invariant`](Self::rotation_invariant).
    pub fn with_rotation_invariant(mut self, v: bool) -> Self {
        self.rotation_invariant = v;
        self
    }

    /// Number of bins of one histogram, `radial_bins * angular_bins`.
    pub fn bins(&self) -> usize {
        self.radial_bins * self.angular_bins
    }

    /// Checks the ranges: 1 to [`MAX_BINS`] bins each way and at most [`MAX_HISTOGRAM_BINS`] in
    /// all, `0 < r_inner < r_outer`, both finite.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the first offending field.
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("radial_bins", self.radial_bins),
            ("angular_bins", self.angular_bins),
        ] {
            Error::check_count(name, v, MAX_BINS)?;
        }
        if self.radial_bins * self.angular_bins > MAX_HISTOGRAM_BINS {
            return Err(Error::param(
                "angular_bins",
                format!(
                    "radial_bins * angular_bins must be at most {MAX_HISTOGRAM_BINS}, got {} * {} = {}",
                    self.radial_bins,
                    self.angular_bins,
                    self.radial_bins * self.angular_bins
                ),
            ));
        }
        if !(self.r_inner.is_finite() && self.r_inner > 0.0) {
            return Err(Error::param(
                "r_inner",
                format!("must be finite and > 0, got {}", self.r_inner),
            ));
        }
        if !(self.r_outer.is_finite() && self.r_outer > self.r_inner) {
            return Err(Error::param(
                "r_outer",
                format!(
                    "must be finite and > r_inner ({}), got {}",
                    self.r_inner, self.r_outer
                ),
            ));
        }
        Ok(())
    }
}

/// Shape context histograms of `len()` query points, `bins()` values each, stored row-major.
/// Bin `r * angular_bins + a` holds radial bin `r` (0 innermost) and angular sector `a`.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ShapeContexts {
    data: Vec<f64>,
    rows: usize,
    bins: usize,
}

impl ShapeContexts {
    /// Number of histograms (query points).
    pub fn len(&self) -> usize {
        self.rows
    }
    /// `true` when there are no histograms.
    pub fn is_empty(&self) -> bool {
        self.rows == 0
    }
    /// Number of bins of each histogram.
    pub fn bins(&self) -> usize {
        self.bins
    }
    /// Histogram `i`.
    ///
    /// # Panics
    /// If `i >= len()`.
    pub fn row(&self, i: usize) -> &[f64] {
        &self.data[i * self.bins..(i + 1) * self.bins]
    }
    /// Histogram `i`, or `None` when out of range.
    pub fn get(&self, i: usize) -> Option<&[f64]> {
        if i < self.rows {
            self.data.get(i * self.bins..(i + 1) * self.bins)
        } else {
            None
        }
    }
    /// All histograms, row-major (`len() * bins()` values).
    pub fn as_slice(&self) -> &[f64] {
        &self.data
    }
    /// `rows` histograms of `bins` values each, row-major in `data`.
    pub(crate) fn from_rows(data: Vec<f64>, rows: usize, bins: usize) -> ShapeContexts {
        debug_assert_eq!(data.len(), rows * bins);
        ShapeContexts { data, rows, bins }
    }
}

/// Mean Euclidean distance over all unordered pairs of distinct indices of `points`.
///
/// # Errors
/// [`Error::InvalidInput`] with fewer than 2 points or a non-finite coordinate.
///
/// # Runtime
/// O(n²) for n points, one square root per pair (not `hypot`, which is several times slower;
/// shape coordinates are far from overflow).
pub fn mean_pairwise_distance(points: &[Point]) -> Result<f64> {
    check_finite(points, "point")?;
    let n = points.len();
    if n < 2 {
        return Err(Error::InvalidInput(format!(
            "shape contexts need at least 2 points, got {n}"
        )));
    }
    // Four partial sums in a fixed order: deterministic, and lets the square roots vectorise.
    let mut total = 0.0;
    for (i, p) in points.iter().enumerate() {
        let rest = &points[i + 1..];
        let mut acc = [0.0f64; 4];
        let mut chunks = rest.chunks_exact(4);
        for c in &mut chunks {
            for (a, q) in acc.iter_mut().zip(c) {
                let (dx, dy) = (p[0] - q[0], p[1] - q[1]);
                *a += (dx * dx + dy * dy).sqrt();
            }
        }
        for q in chunks.remainder() {
            let (dx, dy) = (p[0] - q[0], p[1] - q[1]);
            acc[0] += (dx * dx + dy * dy).sqrt();
        }
        total += (acc[0] + acc[1]) + (acc[2] + acc[3]);
    }
    Ok(total / ((n * (n - 1) / 2) as f64))
}

fn check_finite(points: &[Point], what: &str) -> Result<()> {
    if let Some(i) = points
        .iter()
        .position(|p| !(p[0].is_finite() && p[1].is_finite()))
    {
        return Err(Error::InvalidInput(format!("{what} {i} is not finite")));
    }
    Ok(())
}

/// The checks shared by [`shape_contexts_with_scale`] and [`TurnableContexts::new`]; returns the
/// query angles when `params.rotation_invariant`.
fn check_inputs<'q>(
    points: &[Point],
    queries: &[Point],
    query_angles: Option<&'q [f64]>,
    scale: f64,
    params: &ShapeContextParams,
) -> Result<Option<&'q [f64]>> {
    params.validate()?;
    check_finite(points, "point")?;
    check_finite(queries, "query point")?;
    if points.len() < 2 {
        return Err(Error::InvalidInput(format!(
            "shape contexts need at least 2 points, got {}",
            points.len()
        )));
    }
    if !scale.is_finite() || scale < 0.0 {
        return Err(Error::param(
            "scale",
            format!("must be finite and > 0, got {scale}"),
        ));
    }
    if scale <= f64::MIN_POSITIVE {
        return Err(Error::Degenerate(
            "all shape context points coincide".to_string(),
        ));
    }
    if !params.rotation_invariant {
        return Ok(None);
    }
    let a = query_angles.ok_or_else(|| {
        Error::InvalidInput("rotation invariant shape contexts need query angles".to_string())
    })?;
    if a.len() != queries.len() {
        return Err(Error::InvalidInput(format!(
            "{} query angles for {} query points",
            a.len(),
            queries.len()
        )));
    }
    if let Some(i) = a.iter().position(|t| !t.is_finite()) {
        return Err(Error::InvalidInput(format!(
            "query angle {i} is not finite"
        )));
    }
    Ok(Some(a))
}

/// The radial bins: a point's offset `(dx, dy)` from the query falls in ring `k` (0 innermost)
/// or is not counted (coincident with the query, or at `r_outer` or beyond).
struct Rings {
    /// Squared radial thresholds t_0 < ... < t_{nr-1}; the ring is the number of thresholds
    /// <= d², and reaching the last one (r_outer) means "not counted".
    thresholds: Vec<f64>,
    coincident2: f64,
}

impl Rings {
    fn new(params: &ShapeContextParams, scale: f64) -> Rings {
        let nr = params.radial_bins;
        let mut thresholds = Vec::with_capacity(nr);
        if nr >= 2 {
            let ratio = params.r_outer / params.r_inner;
            for k in 0..nr - 1 {
                let e = params.r_inner * ratio.powf(k as f64 / (nr - 1) as f64);
                thresholds.push((e * scale) * (e * scale));
            }
        }
        thresholds.push((params.r_outer * scale) * (params.r_outer * scale));
        Rings {
            thresholds,
            coincident2: (1e-9 * scale) * (1e-9 * scale),
        }
    }

    /// The ring of offset `(dx, dy)`, or the ring count when the point is not counted; no
    /// branch.
    #[inline(always)]
    fn index(&self, dx: f64, dy: f64) -> usize {
        let d2 = dx * dx + dy * dy;
        let rb: usize = self.thresholds.iter().map(|&t| usize::from(d2 >= t)).sum();
        if d2 <= self.coincident2 {
            self.thresholds.len()
        } else {
            rb
        }
    }

    /// The ring of offset `(dx, dy)`, if the point is counted.
    #[inline(always)]
    fn of(&self, dx: f64, dy: f64) -> Option<usize> {
        let rb = self.index(dx, dy);
        (rb < self.thresholds.len()).then_some(rb)
    }
}

/// Shape contexts of `queries` relative to `points` (see the module docs for the binning rules).
///
/// `query_angles[i]` is query `i`'s reference direction in radians; it is required when
/// `params.rotation_invariant` is set and ignored otherwise.
///
/// # Errors
/// [`Error::InvalidParameter`] from [`ShapeContextParams::validate`]; [`Error::InvalidInput`] with
/// fewer than 2 points, non-finite coordinates or angles, or missing / wrongly sized
/// `query_angles` when they are needed; [`Error::Degenerate`] when all points coincide.
///
/// # Runtime
/// O(n²) for the mean pairwise distance of n points plus O(n·q) for q queries, with a handful of
/// multiplications and comparisons per pair (no trigonometry or logarithm per pair: bins are found
/// by comparing squared distances with squared edges and cross products with sector boundaries).
/// Memory: the q × bins output only.
pub fn shape_contexts(
    points: &[Point],
    queries: &[Point],
    query_angles: Option<&[f64]>,
    params: &ShapeContextParams,
) -> Result<ShapeContexts> {
    params.validate()?;
    let mean = mean_pairwise_distance(points)?;
    shape_contexts_with_scale(points, queries, query_angles, mean, params)
}

/// [`shape_contexts`] with the distance unit given instead of computed from `points` (so several
/// query sets against the same points share one O(n²) pass, or several shapes one scale).
///
/// # Errors
/// As [`shape_contexts`], and [`Error::InvalidParameter`] (`scale`) when `scale` is not finite and
/// positive.
///
/// # Runtime
/// O(n·q) for n points and q queries.
pub fn shape_contexts_with_scale(
    points: &[Point],
    queries: &[Point],
    query_angles: Option<&[f64]>,
    scale: f64,
    params: &ShapeContextParams,
) -> Result<ShapeContexts> {
    let angles = check_inputs(points, queries, query_angles, scale, params)?;
    let nr = params.radial_bins;
    let na = params.angular_bins;
    let bins = nr * na;
    let rings = Rings::new(params, scale);

    // Sector boundaries u_k = (cos θ_k, sin θ_k), θ_k = 2πk/na, k = 1..na-1. For a direction v in the
    // upper half plane (θ ∈ [0, π)), sector = #{k : θ_k < π, cross(u_k, v) >= 0}; in the lower half
    // (θ ∈ [π, 2π)) all boundaries with θ_k <= π are passed and the others are tested the same way
    // (within one half plane the sign of sin(θ − θ_k) orders the angles).
    let upper_last = (na - 1) / 2; // boundaries 1..=upper_last have θ_k < π
    let lower_first = na / 2 + 1; // boundaries lower_first..na have θ_k > π
    let boundary: Vec<[f64; 2]> = (0..na)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / na as f64;
            [t.cos(), t.sin()]
        })
        .collect();

    let upper = &boundary[1..=upper_last];
    let lower = &boundary[lower_first.min(na)..];
    let side = |bs: &[[f64; 2]], dx: f64, dy: f64| -> usize {
        bs.iter()
            .map(|u| usize::from(u[0] * dy - u[1] * dx >= 0.0))
            .sum()
    };
    let mut data = vec![0.0; queries.len() * bins];
    for (qi, (q, hist)) in queries.iter().zip(data.chunks_exact_mut(bins)).enumerate() {
        let (c, s) = match angles {
            Some(a) => {
                let t = a.get(qi).copied().unwrap_or(0.0);
                (t.cos(), t.sin())
            }
            None => (1.0, 0.0),
        };
        let mut count = 0usize;
        for p in points {
            let dx0 = p[0] - q[0];
            let dy0 = p[1] - q[1];
            let Some(rb) = rings.of(dx0, dy0) else {
                continue;
            };
            // Rotate by −angle so that the reference direction becomes +x.
            let dx = c * dx0 + s * dy0;
            let dy = c * dy0 - s * dx0;
            // Consecutive points are neighbours on the contour, so this branch predicts well.
            let ab = if dy > 0.0 || (dy == 0.0 && dx >= 0.0) {
                side(upper, dx, dy)
            } else {
                lower_first - 1 + side(lower, dx, dy)
            };
            hist[rb * na + ab.min(na - 1)] += 1.0;
            count += 1;
        }
        if count > 0 {
            let inv = 1.0 / count as f64;
            hist.iter_mut().for_each(|h| *h *= inv);
        }
    }
    Ok(ShapeContexts {
        data,
        rows: queries.len(),
        bins,
    })
}

/// χ² distance `0.5 · Σ (a_k − b_k)² / (a_k + b_k)` between two histograms; terms with
/// `a_k + b_k = 0` are skipped, so two empty histograms are at distance 0. For histograms that sum
/// to 1 the value lies in `[0, 1]`. Symmetric; 0 exactly when `a == b`.
///
/// The slices should have equal length; extra entries of the longer one are ignored.
///
/// # Runtime
/// O(bins).
#[inline]
pub fn chi2(a: &[f64], b: &[f64]) -> f64 {
    // Four independent accumulators so that the loop vectorises (a single running sum is a
    // serial dependency chain that the compiler may not reorder); the `t > 0` test is a select,
    // not a branch. The summation order is fixed, so results are deterministic.
    #[inline(always)]
    fn term(x: f64, y: f64) -> f64 {
        let t = x + y;
        let d = x - y;
        let q = d * d / t;
        if t > 0.0 {
            q
        } else {
            0.0
        }
    }
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0f64; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for l in 0..4 {
            acc[l] += term(x[l], y[l]);
        }
    }
    let mut s = (acc[0] + acc[1]) + (acc[2] + acc[3]);
    for (&x, &y) in ra.iter().zip(rb) {
        s += term(x, y);
    }
    0.5 * s
}

/// All pairwise [`chi2`] distances, row-major `a.len() × b.len()`: entry `i * b.len() + j` is
/// `chi2(a.row(i), b.row(j))`.
///
/// # Runtime
/// O(a.len() · b.len() · bins).
pub fn chi2_matrix(a: &ShapeContexts, b: &ShapeContexts) -> Vec<f64> {
    let mut out = Vec::with_capacity(a.len() * b.len());
    if a.bins == 0 || b.bins == 0 {
        out.resize(a.len() * b.len(), 0.0);
        return out;
    }
    for ra in a.data.chunks_exact(a.bins) {
        for rb in b.data.chunks_exact(b.bins) {
            out.push(chi2(ra, rb));
        }
    }
    out
}

mod turnable;
pub(crate) use turnable::TurnableContexts;

#[cfg(test)]
mod tests;
