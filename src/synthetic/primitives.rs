//! Primitive outlines: circle, ellipse and rectangle, evenly spaced.

use crate::geometry::{dist, even_arc_stops, Point};

/// A circle of radius `r` (its absolute value) as `n` points (at least 3), evenly spaced,
/// positively oriented, the first at angle 0.
pub fn circle(center: Point, r: f64, n: usize) -> Vec<Point> {
    let n = n.max(3);
    let r = r.abs();
    (0..n)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / n as f64;
            [center[0] + r * t.cos(), center[1] + r * t.sin()]
        })
        .collect()
}

/// An ellipse with semi-axes `a` along the direction `angle` and `b` across it (absolute
/// values), as `n` points (at least 3) evenly spaced in arc length (not in the parameter),
/// positively oriented.
///
/// # Runtime
/// O(n) with a dense table of 64·n (at least 4096) parameter samples.
pub fn ellipse(center: Point, a: f64, b: f64, angle: f64, n: usize) -> Vec<Point> {
    let n = n.max(3);
    let (a, b) = (a.abs(), b.abs());
    let m = (64 * n).max(4096);
    let at = |t: f64| -> Point { [a * t.cos(), b * t.sin()] };
    let mut cum = Vec::with_capacity(m + 1);
    cum.push(0.0);
    let mut prev = at(0.0);
    let mut acc = 0.0;
    for i in 1..=m {
        let p = at(std::f64::consts::TAU * i as f64 / m as f64);
        acc += dist(prev, p);
        cum.push(acc);
        prev = p;
    }
    let (sn, cs) = angle.sin_cos();
    even_arc_stops(&cum[..m], acc, n)
        .map(|stop| {
            let t = std::f64::consts::TAU * (stop.seg as f64 + stop.frac) / m as f64;
            let p = at(t);
            [
                center[0] + cs * p[0] - sn * p[1],
                center[1] + sn * p[0] + cs * p[1],
            ]
        })
        .collect()
}

/// An axis-aligned `w` × `h` rectangle (absolute values) as `n` points (at least 4) along the
/// perimeter, positively oriented, starting at the corner with the smallest x and y. Each side
/// gets a number of points proportional to its length, so the four corners are vertices and the
/// spacing is uniform on each side and nearly uniform overall.
pub fn rectangle(center: Point, w: f64, h: f64, n: usize) -> Vec<Point> {
    let n = n.max(4);
    let (w, h) = (w.abs(), h.abs());
    let per = 2.0 * (w + h);
    // Points per side (each side's points include its first corner, not its last).
    let mut counts = [w, h, w, h].map(|l| {
        if per > 0.0 {
            ((n as f64 * l / per).round() as usize).max(1)
        } else {
            1
        }
    });
    // Fix rounding so the counts add up to n: adjust the longest (or shortest) sides.
    while counts.iter().sum::<usize>() > n {
        if let Some(i) = (0..4).filter(|&i| counts[i] > 1).max_by_key(|&i| counts[i]) {
            counts[i] -= 1;
        } else {
            break;
        }
    }
    while counts.iter().sum::<usize>() < n {
        let i = (0..4).min_by_key(|&i| counts[i]).unwrap_or(0);
        counts[i] += 1;
    }
    let (x0, y0) = (center[0] - 0.5 * w, center[1] - 0.5 * h);
    let (x1, y1) = (x0 + w, y0 + h);
    let corners = [[x0, y0], [x1, y0], [x1, y1], [x0, y1]];
    let mut out = Vec::with_capacity(n);
    for s in 0..4 {
        let (p, q) = (corners[s], corners[(s + 1) % 4]);
        for k in 0..counts[s] {
            let t = k as f64 / counts[s] as f64;
            out.push([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]);
        }
    }
    out
}
