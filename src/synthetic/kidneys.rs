//! Synthetic kidneys: a bent bean with a hilum.

use crate::geometry::{dist, resample_closed, Point};
use crate::rng::SplitMix64;

use super::implicit::*;

/// Parameters of a synthetic [`kidney`]. Lengths are in pixels before [`KidneyParams::scale`].
///
/// The kidney stands with its long axis vertical (before [`KidneyParams::angle`]) and the hilum
/// on the left. The defaults fit a 256 × 256 image.
#[non_exhaustive]
#[derive(Clone, Debug)]
pub struct KidneyParams {
    /// Length along the long axis. Default `190`.
    pub length: f64,
    /// Width across the long axis. Default `100`.
    pub width: f64,
    /// Depth of the hilum notch as a fraction of `width` (`0..=0.6`). Default `0.22`.
    pub hilum_depth: f64,
    /// How far the poles curve towards the hilum side, as a fraction of half the width
    /// (`0..=1.5`). Default `0.45`.
    pub bend: f64,
    /// Centre of the shape. Default `[128, 128]`.
    pub center: Point,
    /// Scale factor about [`KidneyParams::center`]. Default `1`.
    pub scale: f64,
    /// Rotation in radians about [`KidneyParams::center`]. Default `0`.
    pub angle: f64,
    /// Number of outline points. Default `600`.
    pub n_points: usize,
}

impl Default for KidneyParams {
    fn default() -> Self {
        KidneyParams {
            length: 190.0,
            width: 100.0,
            hilum_depth: 0.22,
            bend: 0.45,
            center: [128.0, 128.0],
            scale: 1.0,
            angle: 0.0,
            n_points: 600,
        }
    }
}

impl KidneyParams {
    /// Sets [`KidneyParams::length`].
    pub fn with_length(mut self, length: f64) -> Self {
        self.length = length;
        self
    }
    /// Sets [`KidneyParams::width`].
    pub fn with_width(mut self, width: f64) -> Self {
        self.width = width;
        self
    }
    /// Sets [`KidneyParams::hilum_depth`].
    pub fn with_hilum_depth(mut self, hilum_depth: f64) -> Self {
        self.hilum_depth = hilum_depth;
        self
    }
    /// Sets [`KidneyParams::bend`].
    pub fn with_bend(mut self, bend: f64) -> Self {
        self.bend = bend;
        self
    }
    /// Sets [`KidneyParams::center`].
    pub fn with_center(mut self, center: Point) -> Self {
        self.center = center;
        self
    }
    /// Sets [`KidneyParams::scale`].
    pub fn with_scale(mut self, scale: f64) -> Self {
        self.scale = scale;
        self
    }
    /// Sets [`KidneyParams::angle`].
    pub fn with_angle(mut self, angle: f64) -> Self {
        self.angle = angle;
        self
    }
    /// Sets [`KidneyParams::n_points`].
    pub fn with_n_points(mut self, n_points: usize) -> Self {
        self.n_points = n_points;
        self
    }
}

/// A bean-shaped kidney outline: a bent ellipse with a smooth concave notch (the hilum) in the
/// middle of its concave side.
///
/// Non-finite or non-positive lengths fall back to the defaults; `width` is capped at `length`,
/// `hilum_depth` clamped to `0..=0.6`, `bend` to `0..=1.5`, `n_points` to `16..=100_000`.
///
/// # Runtime
/// O(G²) marching squares on a grid of G = 700 cells along the longer side, plus O(n).
///
/// ```
/// use medialmark::synthetic::{kidney, KidneyParams};
/// let outline = kidney(&KidneyParams::default());
/// assert_eq!(outline.len(), 600);
/// ```
pub fn kidney(params: &KidneyParams) -> Vec<Point> {
    let d = KidneyParams::default();
    let length = pos_or(params.length, d.length);
    let width = pos_or(params.width, d.width).min(length);
    let depth = finite_or(params.hilum_depth, d.hilum_depth).clamp(0.0, 0.6);
    let bend = finite_or(params.bend, d.bend).clamp(0.0, 1.5);
    let center = if params.center.iter().all(|v| v.is_finite()) {
        params.center
    } else {
        d.center
    };
    let scale = pos_or(params.scale, 1.0);
    let angle = finite_or(params.angle, 0.0);
    let n = params.n_points.clamp(16, 100_000);

    let a = 0.5 * length; // half length, along y
    let b = 0.5 * width; // half width, along x
                         // Hilum: a disc on the concave (left, -x) side eating into the middle.
    let r_h = 0.16 * length;
    let c_h = [-(b + r_h - depth * width), 0.0];
    let k = 0.35 * b;
    let field = |p: Point| -> f64 {
        let (x, y) = (p[0], p[1]);
        let t = y / a;
        // Midline bends towards -x at the poles.
        let xm = -bend * b * t * t;
        let u = (x - xm) / b;
        // Approximate distance to the bent ellipse (exact at the ends of the axes).
        let e = ((u * u + t * t).sqrt() - 1.0) * b;
        let hil = dist(p, c_h) - r_h;
        smax(e, -hil, k)
    };
    let bbox = [
        -(b + bend * b) - 0.1 * a,
        -1.1 * a,
        1.1 * b + 0.1 * a,
        1.1 * a,
    ];
    let outline = trace_largest_loop(field, bbox, 700);
    resample_closed(&outline, n)
        .into_iter()
        .map(|p| similarity([center[0] + p[0], center[1] + p[1]], center, angle, scale))
        .collect()
}

/// `count` kidneys from a fixed `seed`: length and width vary by ±10 %, hilum depth in
/// `0.14..0.30`, bend in `0.25..0.65`, plus a small rotation (±0.08 rad) and scale (±5 %) about
/// the default centre. Same seed, same kidneys.
///
/// # Runtime
/// `count` times [`kidney`].
pub fn kidney_family(count: usize, seed: u64) -> Vec<Vec<Point>> {
    let mut rng = SplitMix64::new(seed ^ 0x6B69_646E_6579);
    let d = KidneyParams::default();
    (0..count)
        .map(|_| {
            let p = KidneyParams {
                length: rng.jitter(d.length, 0.10),
                width: rng.jitter(d.width, 0.10),
                hilum_depth: rng.uniform(0.14, 0.30),
                bend: rng.uniform(0.25, 0.65),
                center: d.center,
                scale: rng.jitter(1.0, 0.05),
                angle: rng.uniform(-0.08, 0.08),
                n_points: d.n_points,
            };
            kidney(&p)
        })
        .collect()
}
