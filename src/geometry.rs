//! Small planar geometry helpers shared by the pipeline stages.
//!
//! Points are `[x, y]` with x = column and y = row (image convention), in `f64`.

/// A point in the plane, `[x, y]`; x is the column, y the row of an image.
pub type Point = [f64; 2];

/// Euclidean distance between two points.
///
/// `sqrt(dx² + dy²)` rather than `hypot`: several times faster, and exact enough for the
/// coordinate range inputs are limited to (|v| <= 1e12, see `contour::MAX_COORDINATE`).
#[inline]
pub fn dist(a: Point, b: Point) -> f64 {
    dist2(a, b).sqrt()
}

/// Squared Euclidean distance between two points.
#[inline]
pub fn dist2(a: Point, b: Point) -> f64 {
    let dx = a[0] - b[0];
    let dy = a[1] - b[1];
    dx * dx + dy * dy
}

/// Signed area of a closed polygon by the shoelace formula on `(x, y)`; the closing edge is
/// implied. Positive for the orientation medialmark uses throughout.
///
/// Computed about the first vertex rather than the origin, so that its rounding is relative to
/// the polygon's size, not to its distance from the origin: about the origin, the shoelace terms
/// of a shape 0.02 across at (700, 700) are ~10⁹ times its area, and their sum keeps about six
/// of its digits.
pub fn signed_area(points: &[Point]) -> f64 {
    let n = points.len();
    if n < 3 {
        return 0.0;
    }
    let o = points[0];
    let mut s = 0.0;
    for i in 0..n {
        let (p, q) = (points[i], points[(i + 1) % n]);
        s += (p[0] - o[0]) * (q[1] - o[1]) - (q[0] - o[0]) * (p[1] - o[1]);
    }
    0.5 * s
}

/// Length of a closed polygon, closing edge included.
pub fn perimeter(points: &[Point]) -> f64 {
    let n = points.len();
    if n < 2 {
        return 0.0;
    }
    (0..n).map(|i| dist(points[i], points[(i + 1) % n])).sum()
}

/// Centroid of the polygon's area (not of its vertices). Falls back to the vertex mean when the
/// area is zero, or too small against the bounding box (1e-12 of its squared diagonal) to divide
/// by: a degenerate polygon, its points nearly collinear.
///
/// The same to the bit whichever vertex the polygon starts at: the sums run about the bounding
/// box's centre (as precise far from the origin as near it: about the origin, the terms of a
/// shape 0.02 across at (700, 700) are ~10⁹ times its area) and from the lexicographically
/// least vertex. A regular polygon's vertices all tie for the canonical start, which the
/// angle about this centroid then decides; a start-dependent rounding of it moved that start.
pub fn area_centroid(points: &[Point]) -> Point {
    let n = points.len();
    if n == 0 {
        return [0.0, 0.0]; // (no bounding box to centre on)
    }
    let (lo, hi) = bounding_box(points);
    let o = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])];
    let first = (0..n)
        .min_by(|&i, &j| {
            let (p, q) = (points[i], points[j]);
            p[0].total_cmp(&q[0]).then(p[1].total_cmp(&q[1]))
        })
        .unwrap_or(0);
    let at = |k: usize| {
        let p = points[(first + k) % n];
        [p[0] - o[0], p[1] - o[1]]
    };
    let (mut a2, mut cx, mut cy) = (0.0, 0.0, 0.0);
    for k in 0..n {
        let (p, q) = (at(k), at(k + 1));
        let c = p[0] * q[1] - q[0] * p[1];
        a2 += c;
        cx += (p[0] + q[0]) * c;
        cy += (p[1] + q[1]) * c;
    }
    // (`a2` NaN, from non-finite points, also takes the mean.)
    let tiny = a2.is_nan() || 0.5 * a2.abs() <= 1e-12 * dist2(lo, hi);
    if n < 3 || tiny {
        let k = n.max(1) as f64;
        let (sx, sy) = (0..n).fold((0.0, 0.0), |(x, y), i| (x + at(i)[0], y + at(i)[1]));
        return [o[0] + sx / k, o[1] + sy / k];
    }
    [o[0] + cx / (3.0 * a2), o[1] + cy / (3.0 * a2)]
}

/// Cumulative arc length at each vertex of a closed polygon: `s[0] = 0`, `s[i]` the length of the
/// path `0 → 1 → … → i`. The total (perimeter) is `s[n-1] + |p[n-1] − p[0]|`.
pub fn cumulative_arclength(points: &[Point]) -> Vec<f64> {
    let mut s = Vec::with_capacity(points.len());
    let mut acc = 0.0;
    for (i, p) in points.iter().enumerate() {
        if i > 0 {
            acc += dist(points[i - 1], *p);
        }
        s.push(acc);
    }
    s
}

/// Squared distance from point `p` to the segment `a`–`b`: the foot of the perpendicular
/// (clamped to the segment; `a` itself for a zero-length segment), then [`dist2`] to it.
#[inline]
pub fn point_segment_dist2(p: Point, a: Point, b: Point) -> f64 {
    let ab = [b[0] - a[0], b[1] - a[1]];
    let ap = [p[0] - a[0], p[1] - a[1]];
    let l2 = ab[0] * ab[0] + ab[1] * ab[1];
    let t = if l2 > 0.0 {
        ((ap[0] * ab[0] + ap[1] * ab[1]) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    dist2(p, [a[0] + t * ab[0], a[1] + t * ab[1]])
}

/// Distance from point `p` to the segment `a`–`b`: the square root of [`point_segment_dist2`]
/// (so `point_segment_dist(p, a, b) == point_segment_dist2(p, a, b).sqrt()` to the bit).
#[inline]
pub fn point_segment_dist(p: Point, a: Point, b: Point) -> f64 {
    point_segment_dist2(p, a, b).sqrt()
}

/// Axis-aligned bounding box `(lo, hi)` of the points; `([inf, inf], [-inf, -inf])` when empty.
pub fn bounding_box(points: &[Point]) -> (Point, Point) {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for p in points {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (lo, hi)
}

/// Length of the diagonal of the bounding box (`hypot` of its sides); 0 for no points.
pub fn bbox_diagonal(points: &[Point]) -> f64 {
    if points.is_empty() {
        return 0.0;
    }
    let (lo, hi) = bounding_box(points);
    (hi[0] - lo[0]).hypot(hi[1] - lo[1])
}

/// Twice the signed area of the triangle `a, b, c`: positive when `c` is left of `a → b`.
#[inline]
pub fn orient(a: Point, b: Point, c: Point) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// `c` (collinear with `a`–`b`) lies within the segment's bounding box.
#[inline]
fn on_segment(a: Point, b: Point, c: Point) -> bool {
    c[0] >= a[0].min(b[0])
        && c[0] <= a[0].max(b[0])
        && c[1] >= a[1].min(b[1])
        && c[1] <= a[1].max(b[1])
}

/// The four orientations `[q1 q2 p1, q1 q2 p2, p1 p2 q1, p1 p2 q2]` of two segments.
#[inline]
fn orientations(p1: Point, p2: Point, q1: Point, q2: Point) -> [f64; 4] {
    [
        orient(q1, q2, p1),
        orient(q1, q2, p2),
        orient(p1, p2, q1),
        orient(p1, p2, q2),
    ]
}

/// Each segment has its ends strictly on both sides of the other's line.
#[inline]
fn straddle([d1, d2, d3, d4]: [f64; 4]) -> bool {
    ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
}

/// Does segment `p1`–`p2` properly cross segment `q1`–`q2` (each strictly straddles the other;
/// touching and collinear overlap do not count)?
#[inline]
pub fn segments_cross(p1: Point, p2: Point, q1: Point, q2: Point) -> bool {
    straddle(orientations(p1, p2, q1, q2))
}

/// Do the closed segments `p1`–`p2` and `q1`–`q2` share a point (a proper crossing, an end
/// touching the other segment, or a collinear overlap)?
#[inline]
pub fn segments_intersect(p1: Point, p2: Point, q1: Point, q2: Point) -> bool {
    let d = orientations(p1, p2, q1, q2);
    if straddle(d) {
        return true;
    }
    let [d1, d2, d3, d4] = d;
    (d1 == 0.0 && on_segment(q1, q2, p1))
        || (d2 == 0.0 && on_segment(q1, q2, p2))
        || (d3 == 0.0 && on_segment(p1, p2, q1))
        || (d4 == 0.0 && on_segment(p1, p2, q2))
}

/// Resamples a closed polygon to `n` points evenly spaced in arc length, starting at `poly[0]`:
/// point `k` at arc length `total * k / n`, linearly interpolated on its edge. The polygon is
/// returned unchanged when it has fewer than 2 points, `n` is 0 or its length is 0.
///
/// The stops are [`even_arc_stops`]. (`contour`'s resampling uses its own arithmetic,
/// `k * (total / n)` with a clamped edge parameter, and stays there: the two differ in the last
/// bits.)
pub(crate) fn resample_closed(poly: &[Point], n: usize) -> Vec<Point> {
    let m = poly.len();
    if m < 2 || n == 0 {
        return poly.to_vec();
    }
    let mut cum = Vec::with_capacity(m + 1);
    let mut acc = 0.0;
    cum.push(0.0);
    for i in 0..m {
        acc += dist(poly[i], poly[(i + 1) % m]);
        cum.push(acc);
    }
    let total = acc;
    if total <= 0.0 {
        return poly.to_vec();
    }
    even_arc_stops(&cum[..m], total, n)
        .map(|stop| {
            let (a, b) = (poly[stop.seg], poly[(stop.seg + 1) % m]);
            let t = stop.frac;
            [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]
        })
        .collect()
}

/// One of [`even_arc_stops`]: arc length `s` lies on segment `seg`, which runs from arc length
/// `cum[seg]` to `end`, at the fraction `frac` of its length.
pub(crate) struct ArcStop {
    pub(crate) seg: usize,
    pub(crate) s: f64,
    pub(crate) end: f64,
    pub(crate) frac: f64,
}

/// The rule of evenly spaced stops on a closed curve, shared by every resampler: stop `k` of `n`
/// is at arc length `total * k / n`, on the last segment `seg` with `cum[seg] <= s` (a forward
/// cursor: zero-length segments are stepped over), where `cum[i]` is the arc length at vertex `i`
/// (`cum[0] = 0`, non-decreasing, not empty) and the last segment, from the last vertex, ends at
/// `total`. `frac` is `(s - cum[seg]) / (end - cum[seg])`, 0 on a zero-length segment.
pub(crate) fn even_arc_stops(
    cum: &[f64],
    total: f64,
    n: usize,
) -> impl Iterator<Item = ArcStop> + '_ {
    let m = cum.len();
    let mut seg = 0;
    (0..n).map(move |k| {
        let s = total * k as f64 / n as f64;
        while seg + 1 < m && cum[seg + 1] <= s {
            seg += 1;
        }
        let end = if seg + 1 < m { cum[seg + 1] } else { total };
        let len = end - cum[seg];
        let frac = if len > 0.0 { (s - cum[seg]) / len } else { 0.0 };
        ArcStop { seg, s, end, frac }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_square_area_perimeter_centroid() {
        let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert!((signed_area(&sq) - 1.0).abs() < 1e-12);
        let rev: Vec<Point> = sq.iter().rev().copied().collect();
        assert!((signed_area(&rev) + 1.0).abs() < 1e-12);
        assert!((perimeter(&sq) - 4.0).abs() < 1e-12);
        let c = area_centroid(&sq);
        assert!((c[0] - 0.5).abs() < 1e-12 && (c[1] - 0.5).abs() < 1e-12);
    }

    #[test]
    fn area_and_centroid_are_as_precise_far_from_the_origin() {
        // A triangle 0.02 across at (700, 700): about the origin its shoelace terms are ~10⁹
        // times its area, and the centroid came out off by several times the triangle's size.
        let small = [[0.0, 0.0], [0.02, 0.0], [0.0, 0.01]];
        let far: Vec<Point> = small.iter().map(|p| [p[0] + 700.3, p[1] + 699.7]).collect();
        let (a0, a1) = (signed_area(&small), signed_area(&far));
        assert!((a1 / a0 - 1.0).abs() < 1e-9, "{a0} {a1}");
        let (c0, c1) = (area_centroid(&small), area_centroid(&far));
        assert!((c1[0] - 700.3 - c0[0]).abs() < 1e-9 * 0.02, "{c0:?} {c1:?}");
        assert!((c1[1] - 699.7 - c0[1]).abs() < 1e-9 * 0.02, "{c0:?} {c1:?}");
        // Collinear points have no area: the vertex mean.
        let line = [[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]];
        assert_eq!(area_centroid(&line), [1.0, 1.0]);
        assert_eq!(area_centroid(&[]), [0.0, 0.0]);
    }

    #[test]
    fn the_centroid_does_not_depend_on_the_start_vertex() {
        // A regular 40-gon (every vertex ties for the canonical start) and a lopsided polygon,
        // far from the origin and near it: bit for bit the same centroid from every start.
        let gon: Vec<Point> = (0..40)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / 40.0;
                [t.cos(), t.sin()]
            })
            .collect();
        let odd: Vec<Point> = (0..23)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / 23.0;
                let r = 1.0 + 0.3 * (2.0 * t).cos() + 0.1 * (3.0 * t + 0.4).sin();
                [5e3 + 0.01 * r * t.cos(), -7e2 + 0.01 * r * t.sin()]
            })
            .collect();
        for poly in [gon, odd] {
            let want = area_centroid(&poly);
            for shift in 1..poly.len() {
                let mut p = poly.clone();
                p.rotate_left(shift);
                assert_eq!(area_centroid(&p), want, "start {shift}");
            }
        }
    }

    #[test]
    fn segment_distance() {
        assert!((point_segment_dist([0.5, 1.0], [0.0, 0.0], [1.0, 0.0]) - 1.0).abs() < 1e-12);
        assert!((point_segment_dist([2.0, 0.0], [0.0, 0.0], [1.0, 0.0]) - 1.0).abs() < 1e-12);
    }
}
