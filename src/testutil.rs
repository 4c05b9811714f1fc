//! Shared helpers of the crate's unit tests: synthetic contours ([`Contour`]s: circle, ellipse, rectangle, star,
//! noisy circle, hand), the test stream of uniform numbers, marching squares and the shared-data
//! loaders. Compiled only under `cfg(test)`.

use crate::contour::marching::Grid;
use crate::contour::Contour;
use crate::geometry::{dist, perimeter, resample_closed, signed_area, Point};
use crate::rng::SplitMix64;
use std::f64::consts::PI;

/// `points` as a [`Contour`] (panics when they are not a valid one).
pub(crate) fn contour(points: Vec<Point>) -> Contour {
    Contour::new(points).unwrap()
}

pub(crate) fn circle(r: f64, n: usize) -> Contour {
    contour(
        (0..n)
            .map(|i| {
                let t = 2.0 * PI * i as f64 / n as f64;
                [r * t.cos(), r * t.sin()]
            })
            .collect(),
    )
}

pub(crate) fn ellipse(a: f64, b: f64, n: usize) -> Contour {
    let dense: Vec<Point> = (0..20 * n)
        .map(|i| {
            let t = 2.0 * PI * i as f64 / (20 * n) as f64;
            [a * t.cos(), b * t.sin()]
        })
        .collect();
    contour(resample_closed(&dense, n))
}

/// Axis-aligned rectangle [0,w]x[0,h] with corner radius rc (0 = sharp), n points.
pub(crate) fn rectangle(w: f64, h: f64, rc: f64, n: usize) -> Contour {
    let mut dense = Vec::new();
    let corners = [[w - rc, rc], [w - rc, h - rc], [rc, h - rc], [rc, rc]];
    let m = 4000;
    for (k, c) in corners.iter().enumerate() {
        let a0 = -PI / 2.0 + k as f64 * PI / 2.0;
        if rc > 0.0 {
            for i in 0..=m / 8 {
                let t = a0 + (PI / 2.0) * i as f64 / (m / 8) as f64;
                dense.push([c[0] + rc * t.cos(), c[1] + rc * t.sin()]);
            }
        } else {
            dense.push(*c);
        }
        let nc = corners[(k + 1) % 4];
        let a1 = a0 + PI / 2.0;
        let from = [c[0] + rc * a1.cos(), c[1] + rc * a1.sin()];
        let to = [nc[0] + rc * a1.cos(), nc[1] + rc * a1.sin()];
        for i in 1..m / 4 {
            let u = i as f64 / (m / 4) as f64;
            dense.push([
                from[0] + u * (to[0] - from[0]),
                from[1] + u * (to[1] - from[1]),
            ]);
        }
    }
    dense.dedup_by(|a, b| dist(*a, *b) < 1e-12);
    contour(resample_closed(&dense, n))
}

/// Five-lobed star r(t) = r0 (1 + amp cos 5t), uniformly resampled.
pub(crate) fn star(r0: f64, amp: f64, n: usize) -> Contour {
    let dense: Vec<Point> = (0..20 * n)
        .map(|i| {
            let t = 2.0 * PI * i as f64 / (20 * n) as f64;
            let r = r0 * (1.0 + amp * (5.0 * t).cos());
            [r * t.cos(), r * t.sin()]
        })
        .collect();
    contour(resample_closed(&dense, n))
}

/// Circle with radial noise of relative amplitude `amp`.
pub(crate) fn noisy_circle(r: f64, amp: f64, n: usize, seed: u64) -> Contour {
    let mut st = SplitMix64::new(seed);
    contour(
        (0..n)
            .map(|i| {
                let t = 2.0 * PI * i as f64 / n as f64;
                let rr = r * (1.0 + amp * (2.0 * st.next_f64() - 1.0));
                [rr * t.cos(), rr * t.sin()]
            })
            .collect(),
    )
}

/// Boundary of a union of discs and capsules, traced on a fine grid by marching squares and
/// resampled uniformly: a synthetic hand with a palm disc and five capsule fingers.
pub(crate) fn hand(n: usize) -> Contour {
    // Palm centre (0,0) radius 40; fingers: (angle deg, length, radius).
    let fingers = [
        (150.0f64, 70.0, 7.0),
        (105.0, 95.0, 8.0),
        (85.0, 105.0, 8.0),
        (65.0, 95.0, 8.0),
        (40.0, 75.0, 7.0),
    ];
    let f = move |x: f64, y: f64| -> f64 {
        // signed distance-like: max over parts of (r - dist)
        let mut v = 40.0 - x.hypot(y);
        for &(ang, len, r) in &fingers {
            let t = ang.to_radians();
            let (dx, dy) = (t.cos(), t.sin());
            let (ax, ay) = (30.0 * dx, 30.0 * dy);
            let (bx, by) = ((30.0 + len) * dx, (30.0 + len) * dy);
            let u = (((x - ax) * (bx - ax) + (y - ay) * (by - ay))
                / ((bx - ax).powi(2) + (by - ay).powi(2)))
            .clamp(0.0, 1.0);
            let d = (x - ax - u * (bx - ax)).hypot(y - ay - u * (by - ay));
            v = v.max(r - d);
        }
        v
    };
    let poly = iso_contour(&f, [-160.0, -60.0], [160.0, 160.0], 0.25);
    contour(resample_closed(&poly, n))
}

/// Marching squares of the zero level set of `f` (positive inside) over a box, returning the
/// longest loop, positively oriented.
pub(crate) fn iso_contour(f: &dyn Fn(f64, f64) -> f64, lo: Point, hi: Point, h: f64) -> Vec<Point> {
    let nx = ((hi[0] - lo[0]) / h).ceil() as usize + 1;
    let ny = ((hi[1] - lo[1]) / h).ceil() as usize + 1;
    let val: Vec<f64> = (0..ny)
        .flat_map(|j| (0..nx).map(move |i| (i, j)))
        .map(|(i, j)| f(lo[0] + i as f64 * h, lo[1] + j as f64 * h))
        .collect();
    let g = |i: usize, j: usize| val[j * nx + i];
    let pos = |i: usize, j: usize| [lo[0] + i as f64 * h, lo[1] + j as f64 * h];
    let lerp = |p: Point, q: Point, a: f64, b: f64| {
        let t = a / (a - b);
        [p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]
    };
    marching(nx, ny, &|i, j| g(i, j) > 0.0, &|(i0, j0), (i1, j1)| {
        lerp(pos(i0, j0), pos(i1, j1), g(i0, j0), g(i1, j1))
    })
}

/// Marching squares on a grid of `inside` flags ([`Grid`], saddles resolved as "inside
/// connected"); `cut` gives the crossing point on the grid edge from an inside node to an outside
/// node. Returns the longest loop (the first of the longest by count), positively oriented.
pub(crate) fn marching(
    nx: usize,
    ny: usize,
    inside: &dyn Fn(usize, usize) -> bool,
    cut: &dyn Fn((usize, usize), (usize, usize)) -> Point,
) -> Vec<Point> {
    let grid = Grid::new(nx, ny, inside, |_, _| true);
    let mut best: Vec<Point> = Vec::new();
    for edges in grid.loops() {
        if edges.len() > best.len() {
            best = edges
                .into_iter()
                .map(|e| {
                    let (p, q) = grid.ends(e);
                    if inside(p.0, p.1) {
                        cut(p, q)
                    } else {
                        cut(q, p)
                    }
                })
                .collect();
        }
    }
    if signed_area(&best) < 0.0 {
        best.reverse();
    }
    best
}

/// FNV-1a over words: the count and the bits of every coordinate, polygon after polygon (the
/// pins of outputs that must stay bit-identical).
#[derive(Default)]
pub(crate) struct Checksum(pub(crate) u64);

impl Checksum {
    pub(crate) fn word(&mut self, w: u64) {
        if self.0 == 0 {
            self.0 = 0xcbf2_9ce4_8422_2325;
        }
        for b in w.to_le_bytes() {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }

    pub(crate) fn poly(&mut self, p: &[Point]) {
        self.word(p.len() as u64);
        for q in p {
            self.word(q[0].to_bits());
            self.word(q[1].to_bits());
        }
    }
}

pub(crate) fn data_root() -> Option<std::path::PathBuf> {
    let root = std::env::var_os("MEDIALMARK_DATA")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| {
            std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/data")
        });
    if root.is_dir() {
        Some(root)
    } else {
        eprintln!("skipping: no shared data at {}", root.display());
        None
    }
}

/// Crude boundary of a binary image: marching squares through pixel-edge midpoints (the
/// image padded with background), optional circular Gaussian smoothing (sigma in samples),
/// uniform resampling at `spacing` pixels.
pub(crate) fn image_contour(path: &std::path::Path, smooth: f64, spacing: f64) -> Contour {
    let img = image::open(path).unwrap().to_luma8();
    let (w, h) = (img.width() as usize, img.height() as usize);
    let inside = |i: usize, j: usize| {
        i >= 1
            && j >= 1
            && i <= w
            && j <= h
            && img.get_pixel((i - 1) as u32, (j - 1) as u32)[0] > 127
    };
    let cut = |(i0, j0): (usize, usize), (i1, j1): (usize, usize)| {
        [0.5 * (i0 + i1) as f64 - 1.0, 0.5 * (j0 + j1) as f64 - 1.0]
    };
    let mut poly = marching(w + 2, h + 2, &inside, &cut);
    if smooth > 0.0 {
        let m = poly.len();
        let k = (3.0 * smooth).ceil() as isize;
        let wts: Vec<f64> = (-k..=k)
            .map(|d| (-(d * d) as f64 / (2.0 * smooth * smooth)).exp())
            .collect();
        let sw: f64 = wts.iter().sum();
        poly = (0..m)
            .map(|i| {
                let mut acc = [0.0, 0.0];
                for (t, d) in (-k..=k).enumerate() {
                    let p = poly[(i as isize + d).rem_euclid(m as isize) as usize];
                    acc[0] += wts[t] * p[0];
                    acc[1] += wts[t] * p[1];
                }
                [acc[0] / sw, acc[1] / sw]
            })
            .collect();
    }
    let n = (perimeter(&poly) / spacing).round() as usize;
    contour(resample_closed(&poly, n))
}
