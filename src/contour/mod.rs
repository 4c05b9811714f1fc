//! From a mask or a polygon to a dense, canonical contour.
//!
//! What a user needs to know is on [`resample`] and [`Contour`] (the stage is used through the
//! crate root).

use crate::error::{Error, Result};
use crate::geometry::{
    area_centroid, bounding_box, dist, orient, perimeter, segments_intersect, signed_area, Point,
};
use crate::mask::Mask;

mod checked;
pub use checked::Contour;
pub(crate) mod marching;

/// Gaussian sigma, in pixels, recommended for contours traced from masks (see the
/// [`resample`] and `docs/contour-measurements.md` for the measurement). Use it as
/// `ContourParams::default().with_smoothing(DEFAULT_MASK_SMOOTHING)` or [`ContourParams::for_mask`].
pub const DEFAULT_MASK_SMOOTHING: f64 = 1.5;

/// Largest coordinate magnitude [`validate_polygon`] accepts; beyond it, products in the geometric
/// predicates lose too much precision (and 1e300 would overflow).
pub const MAX_COORDINATE: f64 = 1e12;

/// Sub-pixel outer boundary of a mask: marching squares at level 0.5 on the mask as 0/1, pixel
/// `(x, y)` centred at coordinates `(x, y)` (x = column, y = row). The mask is padded by one
/// background pixel, so masks touching the border work; coordinates stay in the mask's frame
/// (they range over `-0.5 ..= width - 0.5`).
///
/// Saddle cells (two diagonal foreground pixels) are resolved as connected, consistent with
/// 8-connectivity, so a one-pixel diagonal bridge gives one closed curve. Meant for a
/// single-component, hole-free mask (call [`crate::mask::largest_component`] first); otherwise
/// the outer boundary of the component holding the first foreground pixel in raster order is
/// returned, and holes are ignored.
///
/// Returns the closed polygon (first point not repeated) with positive [`signed_area`]. Its
/// vertices are midpoints between a foreground and a background pixel; collinear vertices along
/// straight runs are kept. A single pixel gives a diamond of area 0.5; callers check the area.
///
/// # Errors
/// [`Error::EmptyMask`] if the mask has no foreground pixel.
///
/// # Runtime
/// O(width × height) to find the first pixel, then O(boundary length).
pub fn trace_boundary(mask: &Mask) -> Result<Vec<Point>> {
    let (w, h) = (mask.width(), mask.height());
    let first = mask
        .data()
        .iter()
        .position(|&b| b)
        .ok_or(Error::EmptyMask)?;
    let (fx, fy) = (first % w, first / w);
    // Padded nodes: padded (i, j) is mask pixel (i - 1, j - 1); rows and columns 0 and w + 1 /
    // h + 1 are background, so the curve never reaches the grid's border. Saddles: the
    // foreground diagonal is joined.
    let grid = marching::Grid::new(
        w + 2,
        h + 2,
        |i, j| i >= 1 && j >= 1 && mask.get(i - 1, j - 1),
        |_, _| true,
    );
    // Start at the crossing just above the first foreground pixel (padded node (fx + 1, fy + 1)
    // inside, the node above it outside, as everything before it in raster order).
    let edges = grid
        .follow(grid.vertical(fx + 1, fy))
        .ok_or_else(|| Error::Degenerate("internal: boundary tracing did not close".into()))?;
    // Crossings at the midpoint of the edge, in the mask's frame.
    let mut out: Vec<Point> = edges
        .into_iter()
        .map(|e| {
            let ((i0, j0), (i1, j1)) = grid.ends(e);
            [0.5 * (i0 + i1) as f64 - 1.0, 0.5 * (j0 + j1) as f64 - 1.0]
        })
        .collect();
    if signed_area(&out) < 0.0 {
        out.reverse();
    }
    Ok(out)
}

/// Parameters of [`resample`].
#[non_exhaustive]
#[derive(Clone, Debug)]
pub struct ContourParams {
    /// Number of output points, at least 3 (default 1024).
    pub samples: usize,
    /// Gaussian sigma of the smoothing along arc length, in input units; 0 (default) for none.
    /// For traced masks use [`DEFAULT_MASK_SMOOTHING`].
    pub smoothing: f64,
}

impl Default for ContourParams {
    fn default() -> Self {
        ContourParams {
            samples: 1024,
            smoothing: 0.0,
        }
    }
}

impl ContourParams {
    /// The defaults with `smoothing` = [`DEFAULT_MASK_SMOOTHING`] (for contours traced from masks,
    /// in pixels).
    pub fn for_mask() -> Self {
        ContourParams::default().with_smoothing(DEFAULT_MASK_SMOOTHING)
    }

    /// Sets [`ContourParams::samples`].
    pub fn with_samples(mut self, samples: usize) -> Self {
        self.samples = samples;
        self
    }

    /// Sets [`ContourParams::smoothing`].
    pub fn with_smoothing(mut self, smoothing: f64) -> Self {
        self.smoothing = smoothing;
        self
    }

    fn validate(&self) -> Result<()> {
        if self.samples < 3 {
            return Err(Error::param(
                "samples",
                format!("must be at least 3, got {}", self.samples),
            ));
        }
        if !(self.smoothing.is_finite() && self.smoothing >= 0.0) {
            return Err(Error::param(
                "smoothing",
                format!("must be finite and >= 0, got {}", self.smoothing),
            ));
        }
        Ok(())
    }
}

/// A closed contour sampled at uniform arc length (what [`resample`] returns).
#[derive(Clone, Debug)]
pub struct Resampled {
    /// The samples, positive orientation, first point not repeated; `points[0]` is the canonical
    /// start (the point farthest from the area centroid).
    pub points: Contour,
    /// Length of the (smoothed) curve the points were sampled from; the arc-length step between
    /// consecutive points is `perimeter / points.len()`.
    pub perimeter: f64,
    /// Area enclosed by that curve (positive).
    pub area: f64,
}

/// Checks a closed polygon and returns it cleaned and in positive orientation.
///
/// Drops a repeated last point equal to the first and consecutive duplicates (points closer than
/// 1e-12 × the bounding-box diagonal count as equal).
///
/// # Errors
/// - [`Error::InvalidInput`]: fewer than 3 points, a NaN/infinite coordinate, or a coordinate of
///   magnitude above [`MAX_COORDINATE`] (the message names the point index);
/// - [`Error::Degenerate`]: fewer than 3 distinct points, or zero area (|area| < 1e-9 ×
///   perimeter²);
/// - [`Error::SelfIntersecting`]: two edges touch or cross (including a spike that doubles back
///   on itself); `first < second` are edge indices of the input (edge `i` starts at input point
///   `i`), the lexicographically smallest such pair.
///
/// # Runtime
/// O(n) expected for contours (a uniform grid of edges); O(n²) in the worst case for polygons
/// whose many long edges overlap in the same region.
pub fn validate_polygon(points: &[Point]) -> Result<Vec<Point>> {
    if points.len() < 3 {
        return Err(Error::InvalidInput(format!(
            "polygon has {} points, at least 3 are needed",
            points.len()
        )));
    }
    for (i, p) in points.iter().enumerate() {
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err(Error::InvalidInput(format!(
                "point {i} is not finite ({}, {})",
                p[0], p[1]
            )));
        }
        if p[0].abs() > MAX_COORDINATE || p[1].abs() > MAX_COORDINATE {
            return Err(Error::InvalidInput(format!(
                "point {i} ({:e}, {:e}) has a coordinate larger than {MAX_COORDINATE:e} in magnitude; rescale the polygon",
                p[0], p[1]
            )));
        }
    }
    let (lo, hi) = bounding_box(points);
    let tol = 1e-12 * dist(lo, hi);
    let mut pts: Vec<Point> = Vec::with_capacity(points.len());
    let mut idx: Vec<usize> = Vec::with_capacity(points.len());
    // Whether points that differ were merged by the tolerance (for the message below).
    let mut merged = false;
    for (i, &p) in points.iter().enumerate() {
        match (pts.last(), idx.last_mut()) {
            (Some(&q), Some(k)) if dist(p, q) <= tol => {
                merged |= p != q;
                *k = i;
            }
            _ => {
                pts.push(p);
                idx.push(i);
            }
        }
    }
    while pts.len() > 1
        && pts
            .first()
            .zip(pts.last())
            .is_some_and(|(a, b)| dist(*a, *b) <= tol)
    {
        merged |= pts.first() != pts.last();
        pts.pop();
        idx.pop();
    }
    if pts.len() < 3 {
        // Points closer than the tolerance count as one: say so when that is what happened (a
        // sliver 1e-6 wide and 1e9 long), rather than leave "2 distinct points" unexplained.
        let why = if merged {
            format!(
                " (points closer than {tol:e}, 1e-12 of the bounding-box diagonal, count as one: \
                 the polygon is a sliver of (nearly) zero area at this scale)"
            )
        } else {
            String::new()
        };
        return Err(Error::Degenerate(format!(
            "polygon has {} distinct points, at least 3 are needed{why}",
            pts.len()
        )));
    }
    let area = signed_area(&pts);
    let per = perimeter(&pts);
    if area.abs() < 1e-9 * per * per {
        return Err(Error::Degenerate(format!(
            "polygon has (nearly) zero area: {area:e} for perimeter {per:e}"
        )));
    }
    if let Some((a, b)) = find_self_intersection(&pts) {
        return Err(Error::SelfIntersecting {
            first: idx[a],
            second: idx[b],
        });
    }
    if area < 0.0 {
        pts.reverse();
    }
    Ok(pts)
}

/// Largest smoothing as a fraction of the perimeter: `sigma <= perimeter / 20`.
pub const MAX_SMOOTHING_FRACTION: f64 = 20.0;

/// Validates `polygon` ([`validate_polygon`]), smooths it with a circular Gaussian of sigma
/// `params.smoothing` along arc length (input units), and resamples `params.samples` points at
/// exactly uniform arc length, starting at a canonical point: the vertex of the (smoothed) curve
/// farthest from its area centroid (near-ties, within 1e-9 relative, go to the smallest angle
/// `atan2(dy, dx)` about the centroid). The result does not depend, beyond interpolation
/// tolerance, on the input's start point, orientation, rotation, translation or (with `smoothing`
/// scaled along) scale.
///
/// Smoothing resamples the curve densely first (spacing ≤ sigma / 4 and ≤ half the output
/// spacing, starting at the canonical vertex of the unsmoothed polygon) and convolves the
/// coordinates with the Gaussian truncated at 4 sigma.
///
/// # Errors
/// [`Error::InvalidParameter`] for `samples < 3`, a negative/non-finite `smoothing` or one larger
/// than perimeter / [`MAX_SMOOTHING_FRACTION`]; the errors of [`validate_polygon`];
/// [`Error::Degenerate`] if smoothing collapses the curve, or if the
/// resampled polygon crosses itself (parts thinner than the sample spacing: use more samples or
/// more smoothing).
///
/// # Runtime
/// O(n + samples) plus, with smoothing, O(m · sigma / ds) for the m = perimeter / ds dense points
/// (about 33 multiply-adds per dense point).
///
/// From a mask or a polygon to a dense, canonical contour.
///
/// - [`trace_boundary`]: the sub-pixel outer boundary of a mask (marching squares at level 0.5,
///   pixel `(x, y)` centred at coordinates `(x, y)`).
/// - [`validate_polygon`]: checks a user polygon (finite, at least three distinct points, non-zero
///   area, simple) and fixes its orientation.
/// - [`resample`]: validates, optionally smooths (circular Gaussian along arc length), picks a
///   canonical start point and resamples at exactly uniform arc length.
/// - [`Contour`]: a closed contour of at least 3 finite points, checked once by [`Contour::new`];
///   the one home of that rule, taken by every later stage.
///
/// Orientation: every polygon this module returns has **positive** [`signed_area`] on `(x, y)`
/// (the project's fixed orientation).
///
/// # The default smoothing for mask contours
///
/// A traced mask boundary is a staircase: its vertices are within half a pixel of the true curve,
/// but its direction jumps by 45° at every step, which the medial axis turns into spurious
/// branches. [`DEFAULT_MASK_SMOOTHING`] = 1.5 px was chosen by measurement: see
/// `docs/contour-measurements.md`.
pub fn resample(polygon: &[Point], params: &ContourParams) -> Result<Resampled> {
    params.validate()?;
    let poly = validate_polygon(polygon)?;
    let mut poly = start_at_canonical(poly);
    if params.smoothing > 0.0 {
        let per0 = perimeter(&poly);
        // A Gaussian wider than a twentieth of the perimeter leaves little but the lowest
        // Fourier modes of the outline (and would cost O(perimeter² / sigma²)): refuse it.
        if params.smoothing > per0 / MAX_SMOOTHING_FRACTION {
            return Err(Error::param(
                "smoothing",
                format!(
                    "sigma {:e} is too large for a contour of perimeter {:.6}: at most perimeter / {}",
                    params.smoothing, per0, MAX_SMOOTHING_FRACTION
                ),
            ));
        }
        poly = smooth(&poly, params.smoothing, params.samples);
        let a = signed_area(&poly);
        let p = perimeter(&poly);
        if a.is_nan() || a <= 1e-9 * p * p {
            return Err(Error::Degenerate(format!(
                "smoothing with sigma {} collapses the contour (perimeter {:e})",
                params.smoothing,
                perimeter(polygon)
            )));
        }
        poly = start_at_canonical(poly);
    }
    let per = perimeter(&poly);
    let area = signed_area(&poly);
    let points = uniform(&poly, params.samples, per);
    if let Some((a, b)) = find_self_intersection(&points) {
        return Err(Error::Degenerate(format!(
            "the resampled contour crosses itself (edges {a} and {b}): the shape has parts thinner \
             than the sample spacing {:.3}; use more samples or more smoothing",
            per / params.samples as f64
        )));
    }
    Ok(Resampled {
        points: Contour::new(points)?,
        perimeter: per,
        area,
    })
}

/// Rotates the polygon so that it starts at its canonical vertex.
fn start_at_canonical(mut poly: Vec<Point>) -> Vec<Point> {
    let c = area_centroid(&poly);
    let d2: Vec<f64> = poly
        .iter()
        .map(|p| (p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2))
        .collect();
    let max = d2.iter().copied().fold(0.0, f64::max);
    let cut = max * (1.0 - 2e-9);
    let mut best: Option<(f64, usize)> = None;
    for (i, &d) in d2.iter().enumerate() {
        if d >= cut {
            let ang = (poly[i][1] - c[1]).atan2(poly[i][0] - c[0]);
            if best.is_none_or(|(b, _)| ang < b) {
                best = Some((ang, i));
            }
        }
    }
    if let Some((_, i)) = best {
        poly.rotate_left(i);
    }
    poly
}

/// `m` points at uniform arc length `per / m` along the closed polyline, from its first vertex.
fn uniform(poly: &[Point], m: usize, per: f64) -> Vec<Point> {
    let n = poly.len();
    let step = per / m as f64;
    let mut out = Vec::with_capacity(m);
    let mut seg = 0;
    let mut s0 = 0.0;
    let mut len = dist(poly[0], poly[1 % n]);
    for k in 0..m {
        let t = k as f64 * step;
        while t > s0 + len && seg + 1 < n {
            s0 += len;
            seg += 1;
            len = dist(poly[seg], poly[(seg + 1) % n]);
        }
        let a = poly[seg];
        let b = poly[(seg + 1) % n];
        let u = if len > 0.0 {
            ((t - s0) / len).clamp(0.0, 1.0)
        } else {
            0.0
        };
        out.push([a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1])]);
    }
    out
}

/// Circular Gaussian smoothing along arc length.
fn smooth(poly: &[Point], sigma: f64, samples: usize) -> Vec<Point> {
    let per = perimeter(poly);
    let ds = (sigma / 4.0).min(per / (2.0 * samples as f64));
    let n = ((per / ds).ceil() as usize).clamp(16, 1 << 21);
    let dense = uniform(poly, n, per);
    let sd = sigma / (per / n as f64);
    let h = (4.0 * sd).ceil() as usize;
    if 2 * h + 1 >= n {
        // Kernel over offsets modulo n (wraps around for sigma comparable to the perimeter).
        let mut w = vec![0.0; n];
        for o in -(h as i64)..=(h as i64) {
            w[o.rem_euclid(n as i64) as usize] += (-(o as f64).powi(2) / (2.0 * sd * sd)).exp();
        }
        let total: f64 = w.iter().sum();
        return (0..n)
            .map(|i| {
                let (mut x, mut y) = (0.0, 0.0);
                for (o, &wgt) in w.iter().enumerate() {
                    let p = dense[(i + o) % n];
                    x += wgt * p[0];
                    y += wgt * p[1];
                }
                [x / total, y / total]
            })
            .collect();
    }
    let kern: Vec<f64> = (-(h as i64)..=(h as i64))
        .map(|o| (-(o as f64).powi(2) / (2.0 * sd * sd)).exp())
        .collect();
    let total: f64 = kern.iter().sum();
    // The dense coordinates padded by h points on both sides, so the window never wraps, and
    // summed tap by tap over all outputs (vectorises): for every output the same products are
    // added in the same order as indexing modulo n, so the result is the same to the bit.
    let pad = |k: usize| {
        dense[n - h..]
            .iter()
            .chain(&dense)
            .chain(&dense[..h])
            .map(move |p| p[k])
    };
    let (ex, ey): (Vec<f64>, Vec<f64>) = (pad(0).collect(), pad(1).collect());
    let (mut sx, mut sy) = (vec![0.0; n], vec![0.0; n]);
    for (o, &wgt) in kern.iter().enumerate() {
        for (a, &e) in sx.iter_mut().zip(&ex[o..o + n]) {
            *a += wgt * e;
        }
        for (a, &e) in sy.iter_mut().zip(&ey[o..o + n]) {
            *a += wgt * e;
        }
    }
    sx.iter()
        .zip(&sy)
        .map(|(&x, &y)| [x / total, y / total])
        .collect()
}

/// Edges `i` and `j` (`i < j`) of the closed polygon intersect other than at their shared vertex.
fn edges_conflict(pts: &[Point], i: usize, j: usize) -> bool {
    let n = pts.len();
    let (a, b) = (pts[i], pts[(i + 1) % n]);
    let (c, d) = (pts[j], pts[(j + 1) % n]);
    if j == i + 1 {
        // share b = c: overlap only if collinear and doubling back
        return orient(a, b, d) == 0.0
            && (b[0] - a[0]) * (d[0] - c[0]) + (b[1] - a[1]) * (d[1] - c[1]) < 0.0;
    }
    if i == 0 && j == n - 1 {
        // share a = d
        return orient(c, d, b) == 0.0
            && (d[0] - c[0]) * (b[0] - a[0]) + (d[1] - c[1]) * (b[1] - a[1]) < 0.0;
    }
    segments_intersect(a, b, c, d)
}

/// The lexicographically smallest pair of conflicting edges, if any. Edges are binned into a
/// uniform grid by bounding box; each pair is tested in one cell only.
pub(crate) fn find_self_intersection(pts: &[Point]) -> Option<(usize, usize)> {
    let n = pts.len();
    if n < 3 {
        return None;
    }
    let (lo, hi) = bounding_box(pts);
    let (wx, wy) = (hi[0] - lo[0], hi[1] - lo[1]);
    let cell = ((wx * wy / n as f64).sqrt()).max(wx.max(wy) / n as f64);
    if !(cell > 0.0 && cell.is_finite()) {
        return brute_force(pts);
    }
    let nx = ((wx / cell) as usize + 1).min(n + 1);
    let ny = ((wy / cell) as usize + 1).min(n + 1);
    // Any monotone binning gives the same answer (ranges and the test cell use the same one):
    // multiply by the reciprocal instead of dividing, and convert through i64 (cheaper than the
    // saturating f64 -> usize cast; the values are >= 0 and below n + 1).
    let inv = 1.0 / cell;
    let cx = |x: f64| (((x - lo[0]) * inv) as i64 as usize).min(nx - 1);
    let cy = |y: f64| (((y - lo[1]) * inv) as i64 as usize).min(ny - 1);
    let eb: Vec<(Point, Point)> = (0..n)
        .map(|i| {
            let (a, b) = (pts[i], pts[(i + 1) % n]);
            (
                [a[0].min(b[0]), a[1].min(b[1])],
                [a[0].max(b[0]), a[1].max(b[1])],
            )
        })
        .collect();
    let ranges: Vec<(usize, usize, usize, usize)> = eb
        .iter()
        .map(|(l, h)| (cx(l[0]), cx(h[0]), cy(l[1]), cy(h[1])))
        .collect();
    let total: usize = ranges
        .iter()
        .map(|r| (r.1 - r.0 + 1).saturating_mul(r.3 - r.2 + 1))
        .fold(0usize, |a, b| a.saturating_add(b));
    if total > 64 * n + (1 << 20) {
        return brute_force(pts);
    }
    // CSR lists of edges per cell, edges in increasing order.
    let mut start = vec![0usize; nx * ny + 1];
    for r in &ranges {
        for y in r.2..=r.3 {
            for x in r.0..=r.1 {
                start[y * nx + x + 1] += 1;
            }
        }
    }
    for k in 0..nx * ny {
        start[k + 1] += start[k];
    }
    let mut fill = start.clone();
    let mut items = vec![0usize; total];
    for (e, r) in ranges.iter().enumerate() {
        for y in r.2..=r.3 {
            for x in r.0..=r.1 {
                items[fill[y * nx + x]] = e;
                fill[y * nx + x] += 1;
            }
        }
    }
    let mut best: Option<(usize, usize)> = None;
    for y in 0..ny {
        for x in 0..nx {
            let list = &items[start[y * nx + x]..start[y * nx + x + 1]];
            for (k, &i) in list.iter().enumerate() {
                for &j in &list[k + 1..] {
                    if best.is_some_and(|b| (i, j) >= b) {
                        continue;
                    }
                    let (li, hi_) = eb[i];
                    let (lj, hj) = eb[j];
                    if li[0] > hj[0] || lj[0] > hi_[0] || li[1] > hj[1] || lj[1] > hi_[1] {
                        continue;
                    }
                    // test the pair only in the cell of the lower corner of the boxes' overlap
                    if cx(li[0].max(lj[0])) != x || cy(li[1].max(lj[1])) != y {
                        continue;
                    }
                    if edges_conflict(pts, i, j) {
                        best = Some((i, j));
                    }
                }
            }
        }
    }
    best
}

fn brute_force(pts: &[Point]) -> Option<(usize, usize)> {
    let n = pts.len();
    for i in 0..n {
        for j in i + 1..n {
            if edges_conflict(pts, i, j) {
                return Some((i, j));
            }
        }
    }
    None
}

#[cfg(test)]
mod marching_pins;
#[cfg(test)]
mod tests;
