//! Implicit-function helpers: smooth minimum and maximum, capsule distances, boxes, and the marching-squares tracer of a level set.

use crate::contour::marching::Grid;
use crate::geometry::{dist, signed_area, Point};

/// Polynomial smooth minimum (C¹); blends within a band of width `k`.
pub(super) fn smin(a: f64, b: f64, k: f64) -> f64 {
    if k <= 0.0 {
        return a.min(b);
    }
    let h = (k - (a - b).abs()).max(0.0) / k;
    a.min(b) - h * h * k * 0.25
}

/// Polynomial smooth maximum (C¹).
pub(super) fn smax(a: f64, b: f64, k: f64) -> f64 {
    -smin(-a, -b, k)
}

/// Signed distance to a capsule: the segment `a`–`b` thickened by `r`.
pub(super) fn capsule_sd(p: Point, a: Point, b: Point, r: f64) -> f64 {
    crate::geometry::point_segment_dist(p, a, b) - r
}

/// An axis-aligned box `[xmin, ymin, xmax, ymax]` grown to contain a disc.
pub(super) fn grow_box(bbox: &mut [f64; 4], c: Point, r: f64) {
    bbox[0] = bbox[0].min(c[0] - r);
    bbox[1] = bbox[1].min(c[1] - r);
    bbox[2] = bbox[2].max(c[0] + r);
    bbox[3] = bbox[3].max(c[1] + r);
}

pub(super) const EMPTY_BOX: [f64; 4] = [
    f64::INFINITY,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::NEG_INFINITY,
];

/// Traces the zero level set of `f` (inside where `f < 0`) over `bbox` with marching squares on
/// a grid of about `cells` cells along the longer side, and returns the longest closed loop
/// (by enclosed area), positively oriented. Empty when `f` is nowhere negative.
///
/// The grid border is forced outside, so every loop closes.
pub(super) fn trace_largest_loop(
    f: impl Fn(Point) -> f64,
    bbox: [f64; 4],
    cells: usize,
) -> Vec<Point> {
    let (w, h) = (bbox[2] - bbox[0], bbox[3] - bbox[1]);
    if !(w > 0.0 && h > 0.0) || cells < 2 {
        return Vec::new();
    }
    let step = w.max(h) / cells as f64;
    let nx = ((w / step).ceil() as usize).max(2);
    let ny = ((h / step).ceil() as usize).max(2);
    let stride = nx + 1;
    let node =
        |i: usize, j: usize| -> Point { [bbox[0] + i as f64 * step, bbox[1] + j as f64 * step] };

    let mut val = vec![0.0f64; stride * (ny + 1)];
    for j in 0..=ny {
        for i in 0..=nx {
            let v = f(node(i, j));
            let border = i == 0 || j == 0 || i == nx || j == ny;
            // NaN counts as outside (`f64::max` drops NaN); the border is outside so loops close.
            val[j * stride + i] = if border || v.is_nan() {
                v.abs().max(1e-9)
            } else {
                v
            };
        }
    }
    let grid = Grid::new(
        stride,
        ny + 1,
        |i, j| val[j * stride + i] < 0.0,
        // Saddle: the cell centre decides whether the inside diagonal is joined.
        |i, j| {
            let k0 = j * stride + i;
            [k0, k0 + 1, k0 + 1 + stride, k0 + stride]
                .iter()
                .map(|&k| val[k])
                .sum::<f64>()
                < 0.0
        },
    );
    let point_on = |e: usize| -> Point {
        let ((ia, ja), (ib, jb)) = grid.ends(e);
        let (va, vb) = (val[ja * stride + ia], val[jb * stride + ib]);
        let t = if (va - vb).abs() > 0.0 {
            (va / (va - vb)).clamp(0.0, 1.0)
        } else {
            0.5
        };
        let (pa, pb) = (node(ia, ja), node(ib, jb));
        [pa[0] + t * (pb[0] - pa[0]), pa[1] + t * (pb[1] - pa[1])]
    };

    let mut best: Vec<Point> = Vec::new();
    let mut best_area = 0.0f64;
    for mut edges in grid.loops() {
        // Each loop from the same start, walked the other way round (inside on the right): the
        // order this tracer has always produced. Kept because the duplicate-dropping below keeps
        // the first point of a run in walking order, so the other direction would move points
        // and change every synthetic shape in the last bits.
        edges[1..].reverse();
        let lp: Vec<Point> = edges.into_iter().map(point_on).collect();
        let a = signed_area(&lp).abs();
        if lp.len() >= 3 && a > best_area {
            best_area = a;
            best = lp;
        }
    }
    // Drop (near-)duplicate points that marching squares makes where the level set passes through
    // a grid node, so that resampling sees no zero-length edges.
    best.dedup_by(|a, b| dist(*a, *b) < 1e-9 * step);
    if signed_area(&best) < 0.0 {
        best.reverse();
    }
    best
}

/// Rotates `p` by `angle` about `c` and scales it by `s` about `c`.
pub(super) fn similarity(p: Point, c: Point, angle: f64, s: f64) -> Point {
    let (sn, cs) = angle.sin_cos();
    let (dx, dy) = (p[0] - c[0], p[1] - c[1]);
    [
        c[0] + s * (cs * dx - sn * dy),
        c[1] + s * (sn * dx + cs * dy),
    ]
}

/// A finite, positive value or the fallback.
pub(super) fn pos_or(v: f64, fallback: f64) -> f64 {
    if v.is_finite() && v > 0.0 {
        v
    } else {
        fallback
    }
}

/// A finite value or the fallback.
pub(super) fn finite_or(v: f64, fallback: f64) -> f64 {
    if v.is_finite() {
        v
    } else {
        fallback
    }
}
