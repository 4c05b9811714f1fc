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
pub fn signed_area(points: &[Point]) -> f64 {
    let n = points.len();
    if n < 3 {
        return 0.0;
    }
    let mut s = 0.0;
    for i in 0..n {
        let p = points[i];
        let q = points[(i + 1) % n];
        s += p[0] * q[1] - q[0] * p[1];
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
/// area is zero.
pub fn area_centroid(points: &[Point]) -> Point {
    let n = points.len();
    let a = signed_area(points);
    if n < 3 || a.abs() < f64::EPSILON {
        let k = n.max(1) as f64;
        let sx: f64 = points.iter().map(|p| p[0]).sum();
        let sy: f64 = points.iter().map(|p| p[1]).sum();
        return [sx / k, sy / k];
    }
    let (mut cx, mut cy) = (0.0, 0.0);
    for i in 0..n {
        let p = points[i];
        let q = points[(i + 1) % n];
        let c = p[0] * q[1] - q[0] * p[1];
        cx += (p[0] + q[0]) * c;
        cy += (p[1] + q[1]) * c;
    }
    [cx / (6.0 * a), cy / (6.0 * a)]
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

/// Distance from point `p` to the segment `a`–`b`.
pub fn point_segment_dist(p: Point, a: Point, b: Point) -> f64 {
    let ab = [b[0] - a[0], b[1] - a[1]];
    let ap = [p[0] - a[0], p[1] - a[1]];
    let l2 = ab[0] * ab[0] + ab[1] * ab[1];
    let t = if l2 > 0.0 {
        ((ap[0] * ab[0] + ap[1] * ab[1]) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    dist(p, [a[0] + t * ab[0], a[1] + t * ab[1]])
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
    fn segment_distance() {
        assert!((point_segment_dist([0.5, 1.0], [0.0, 0.0], [1.0, 0.0]) - 1.0).abs() < 1e-12);
        assert!((point_segment_dist([2.0, 0.0], [0.0, 0.0], [1.0, 0.0]) - 1.0).abs() < 1e-12);
    }
}
