//! Implicit-function helpers: smooth minimum and maximum, capsule distances, boxes, and the marching-squares tracer of a level set.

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
    let inside = |k: usize| val[k] < 0.0;

    // Edge ids: 2*node for the horizontal edge node→node+1, 2*node+1 for the vertical edge
    // node→node+stride. next[entry edge of a cell] = exit edge of that cell; walking every cell's
    // corners in the same rotational order makes an edge an entry for exactly one of its cells.
    const NONE: u32 = u32::MAX;
    let mut next = vec![NONE; 2 * stride * (ny + 1)];
    for j in 0..ny {
        for i in 0..nx {
            let k0 = j * stride + i;
            let corners = [k0, k0 + 1, k0 + 1 + stride, k0 + stride];
            let edges = [2 * k0, 2 * (k0 + 1) + 1, 2 * (k0 + stride), 2 * k0 + 1];
            let s = corners.map(inside);
            let transitions = (0..4).filter(|&m| s[m] != s[(m + 1) % 4]).count();
            if transitions == 0 {
                continue;
            }
            // Pairs (entry, exit) of cell-cycle edge indices.
            let mut link = |a: usize, b: usize| {
                // Edge m runs from corner m to corner m+1: entry when it goes outside → inside.
                let (entry, exit) = if s[(a + 1) % 4] { (a, b) } else { (b, a) };
                next[edges[entry]] = edges[exit] as u32;
            };
            if transitions == 2 {
                let entry = (0..4).find(|&m| !s[m] && s[(m + 1) % 4]);
                let exit = (0..4).find(|&m| s[m] && !s[(m + 1) % 4]);
                if let (Some(a), Some(b)) = (entry, exit) {
                    link(a, b);
                }
            } else {
                // Saddle: decide by the cell centre which diagonal pair is connected, then cut
                // off each corner of the other kind by the two edges next to it.
                let centre_inside = corners.iter().map(|&k| val[k]).sum::<f64>() < 0.0;
                for (m, &sm) in s.iter().enumerate() {
                    if sm != centre_inside {
                        link((m + 3) % 4, m);
                    }
                }
            }
        }
    }

    let point_on = |e: usize| -> Point {
        let k = e / 2;
        let (a, b) = if e % 2 == 0 {
            (k, k + 1)
        } else {
            (k, k + stride)
        };
        let (va, vb) = (val[a], val[b]);
        let t = if (va - vb).abs() > 0.0 {
            (va / (va - vb)).clamp(0.0, 1.0)
        } else {
            0.5
        };
        let pa = node(a % stride, a / stride);
        let pb = node(b % stride, b / stride);
        [pa[0] + t * (pb[0] - pa[0]), pa[1] + t * (pb[1] - pa[1])]
    };

    let mut visited = vec![false; next.len()];
    let mut best: Vec<Point> = Vec::new();
    let mut best_area = 0.0f64;
    for start in 0..next.len() {
        if next[start] == NONE || visited[start] {
            continue;
        }
        let mut lp = Vec::new();
        let mut e = start;
        while !visited[e] && next[e] != NONE {
            visited[e] = true;
            lp.push(point_on(e));
            e = next[e] as usize;
        }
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
