//! Polygon rasterisation to a mask.

use crate::error::{Error, Result};
use crate::geometry::Point;
use crate::mask::Mask;

/// Largest image [`rasterize`] and [`rasterize_raw`] make: 2³¹ pixels (2 GiB of `bool`s).
pub const MAX_PIXELS: usize = 1 << 31;

/// Largest `width` or `height` [`rasterize`] and [`rasterize_raw`] accept: 2²⁰ pixels.
pub const MAX_SIDE: usize = 1 << 20;

/// Rasterises a polygon into a [`Mask`]: pixel `(x, y)` is foreground when the point `(x, y)`
/// (its centre) is inside the polygon by the even-odd rule, so either orientation works.
///
/// # Errors
/// As [`rasterize_raw`].
///
/// # Runtime
/// As [`rasterize_raw`]: O(pixels + edges·rows) at worst.
///
/// ```
/// use medialmark::synthetic::{circle, rasterize};
/// let mask = rasterize(&circle([32.0, 32.0], 20.0, 200), 64, 64)?;
/// let area = mask.data().iter().filter(|&&b| b).count() as f64;
/// assert!((area / (std::f64::consts::PI * 400.0) - 1.0).abs() < 0.02);
/// # Ok::<(), medialmark::Error>(())
/// ```
pub fn rasterize(polygon: &[Point], width: usize, height: usize) -> Result<Mask> {
    let (w, h, data) = rasterize_raw(polygon, width, height)?;
    Mask::new(w, h, data)
}

/// Rasterises a polygon: pixel `(x, y)` is foreground when the point `(x, y)` (its centre) is
/// inside the polygon by the even-odd rule. Returns `(width, height, data)` with `data` row-major,
/// `data[y * width + x]`.
///
/// # Errors
/// [`Error::InvalidInput`] when the polygon has fewer than 3 points or a non-finite coordinate,
/// [`Error::InvalidParameter`] when `width` or `height` is 0 or more than [`MAX_SIDE`], or the
/// image would have more than [`MAX_PIXELS`] pixels.
///
/// # Runtime
/// O(pixels + edges + crossings·log) with crossings ≤ edges·rows: each edge is bucketed into the
/// rows it spans, then every row's crossings are sorted and filled.
pub fn rasterize_raw(
    polygon: &[Point],
    width: usize,
    height: usize,
) -> Result<(usize, usize, Vec<bool>)> {
    for (name, side) in [("width", width), ("height", height)] {
        Error::check_count(name, side, MAX_SIDE)?;
    }
    let total = width
        .checked_mul(height)
        .filter(|&t| t <= MAX_PIXELS)
        .ok_or_else(|| {
            Error::param(
                "width",
                format!(
                    "a {width} x {height} image is too large: width * height must be at most \
                     {MAX_PIXELS} pixels"
                ),
            )
        })?;
    if polygon.len() < 3 {
        return Err(Error::InvalidInput(format!(
            "polygon has {} points, at least 3 are needed",
            polygon.len()
        )));
    }
    if let Some(i) = polygon
        .iter()
        .position(|p| !(p[0].is_finite() && p[1].is_finite()))
    {
        return Err(Error::InvalidInput(format!("point {i} is not finite")));
    }
    let mut rows: Vec<Vec<f64>> = vec![Vec::new(); height];
    let n = polygon.len();
    let hmax = (height - 1) as f64;
    for i in 0..n {
        let (p, q) = (polygon[i], polygon[(i + 1) % n]);
        if p[1] == q[1] {
            continue; // horizontal edges never cross a scanline under the half-open rule
        }
        let (lo, hi) = if p[1] < q[1] { (p, q) } else { (q, p) };
        // Rows y with lo.y <= y < hi.y.
        let first = lo[1].ceil().max(0.0);
        let last = (hi[1].ceil() - 1.0).min(hmax);
        if first > last {
            continue;
        }
        let slope = (hi[0] - lo[0]) / (hi[1] - lo[1]);
        let mut y = first;
        while y <= last {
            rows[y as usize].push(lo[0] + (y - lo[1]) * slope);
            y += 1.0;
        }
    }
    let mut data = vec![false; total];
    let wmax = width as f64;
    for (y, xs) in rows.iter_mut().enumerate() {
        xs.sort_by(f64::total_cmp);
        for pair in xs.chunks_exact(2) {
            // Pixels with x0 <= x < x1.
            let x0 = pair[0].ceil().clamp(0.0, wmax) as usize;
            let x1 = pair[1].ceil().clamp(0.0, wmax) as usize;
            if x0 < x1 {
                data[y * width + x0..y * width + x1].fill(true);
            }
        }
    }
    Ok((width, height, data))
}
