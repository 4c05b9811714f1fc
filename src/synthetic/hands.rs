//! Synthetic hands: a palm, five capsule fingers and a wrist, as a smooth implicit shape.

use crate::error::Result;
use crate::geometry::{dist, resample_closed, Point};
use crate::mask::Mask;
use crate::rng::SplitMix64;

use super::implicit::*;
use super::raster::rasterize;

/// Parameters of a synthetic [`hand`]. All lengths are in pixels before [`HandParams::scale`].
///
/// The hand is upright: fingers point up (towards smaller `y`), the thumb points up and to the
/// left, and a short wrist stump hangs below the palm. The defaults fit a 512 × 512 image.
#[non_exhaustive]
#[derive(Clone, Debug)]
pub struct HandParams {
    /// Angle in radians between the axes of neighbouring fingers (index to little); about
    /// `0.25..0.45`. Default `0.34`.
    pub spread: f64,
    /// How far each finger reaches beyond the palm disc, in the order thumb, index, middle, ring,
    /// little. Default `[72, 112, 128, 114, 88]`.
    pub finger_lengths: [f64; 5],
    /// Width of the index and middle finger; the thumb is 25 % wider, the ring finger 5 % and the
    /// little finger 15 % narrower. Default `26`.
    pub finger_width: f64,
    /// Radius of the palm disc. Default `80`.
    pub palm_radius: f64,
    /// Angle in radians between the thumb's axis and the vertical. Default `1.05`.
    pub thumb_angle: f64,
    /// Width of the wrist stump. Default `100`.
    pub wrist_width: f64,
    /// How far the wrist stump reaches below the palm disc. Default `70`.
    pub wrist_length: f64,
    /// Centre of the palm disc. Default `[285, 284]`, which centres the hand's bounding box in
    /// a 512 × 512 image.
    pub center: Point,
    /// Scale factor applied about [`HandParams::center`]. Default `1`.
    pub scale: f64,
    /// Rotation in radians about [`HandParams::center`] (positive turns +x towards +y). Default `0`.
    pub rotation: f64,
    /// Number of outline points. Default `1200`.
    pub n_points: usize,
}

impl Default for HandParams {
    fn default() -> Self {
        HandParams {
            spread: 0.34,
            finger_lengths: [72.0, 112.0, 128.0, 114.0, 88.0],
            finger_width: 26.0,
            palm_radius: 80.0,
            thumb_angle: 1.05,
            wrist_width: 100.0,
            wrist_length: 70.0,
            center: [285.0, 284.0],
            scale: 1.0,
            rotation: 0.0,
            n_points: 1200,
        }
    }
}

impl HandParams {
    /// Sets [`HandParams::spread`].
    pub fn with_spread(mut self, spread: f64) -> Self {
        self.spread = spread;
        self
    }
    /// Sets [`HandParams::finger_lengths`].
    pub fn with_finger_lengths(mut self, finger_lengths: [f64; 5]) -> Self {
        self.finger_lengths = finger_lengths;
        self
    }
    /// Sets [`HandParams::finger_width`].
    pub fn with_finger_width(mut self, finger_width: f64) -> Self {
        self.finger_width = finger_width;
        self
    }
    /// Sets [`HandParams::palm_radius`].
    pub fn with_palm_radius(mut self, palm_radius: f64) -> Self {
        self.palm_radius = palm_radius;
        self
    }
    /// Sets [`HandParams::thumb_angle`].
    pub fn with_thumb_angle(mut self, thumb_angle: f64) -> Self {
        self.thumb_angle = thumb_angle;
        self
    }
    /// Sets [`HandParams::wrist_width`].
    pub fn with_wrist_width(mut self, wrist_width: f64) -> Self {
        self.wrist_width = wrist_width;
        self
    }
    /// Sets [`HandParams::wrist_length`].
    pub fn with_wrist_length(mut self, wrist_length: f64) -> Self {
        self.wrist_length = wrist_length;
        self
    }
    /// Sets [`HandParams::center`].
    pub fn with_center(mut self, center: Point) -> Self {
        self.center = center;
        self
    }
    /// Sets [`HandParams::scale`].
    pub fn with_scale(mut self, scale: f64) -> Self {
        self.scale = scale;
        self
    }
    /// Sets [`HandParams::rotation`].
    pub fn with_rotation(mut self, rotation: f64) -> Self {
        self.rotation = rotation;
        self
    }
    /// Sets [`HandParams::n_points`].
    pub fn with_n_points(mut self, n_points: usize) -> Self {
        self.n_points = n_points;
        self
    }
}

/// Width factors of thumb, index, middle, ring and little finger relative to `finger_width`.
const FINGER_WIDTH_FACTORS: [f64; 5] = [1.25, 1.0, 1.0, 0.95, 0.85];

/// A five-finger hand outline: palm disc, four fingers and a thumb (rounded capsules) and a wrist
/// stump, blended with a smooth minimum so the crotches between fingers are rounded while the
/// fingers stay clearly apart.
///
/// Values that are not finite or out of range fall back to the defaults (non-positive lengths,
/// widths, radius or scale) or are clamped (`spread` to `0.15..=0.8`, `thumb_angle` to
/// `0.6..=1.6`, `n_points` to `16..=100_000`), so this never fails.
///
/// # Runtime
/// O(G²) for marching squares on a G × G grid (G = 700 along the longer side), about 0.5 M
/// implicit-function evaluations, plus O(n) to resample.
///
/// ```
/// use medialmark::synthetic::{hand, HandParams};
/// let outline = hand(&HandParams::default().with_spread(0.4));
/// assert_eq!(outline.len(), 1200);
/// ```
pub fn hand(params: &HandParams) -> Vec<Point> {
    let d = HandParams::default();
    let spread = finite_or(params.spread, d.spread).clamp(0.15, 0.8);
    let thumb_angle = finite_or(params.thumb_angle, d.thumb_angle).clamp(0.6, 1.6);
    let palm_r = pos_or(params.palm_radius, d.palm_radius);
    let fw = pos_or(params.finger_width, d.finger_width);
    let wrist_w = pos_or(params.wrist_width, d.wrist_width);
    let wrist_l = pos_or(params.wrist_length, d.wrist_length);
    let mut lengths = d.finger_lengths;
    for (l, &given) in lengths.iter_mut().zip(params.finger_lengths.iter()) {
        *l = pos_or(given, *l);
    }
    let center = if params.center.iter().all(|v| v.is_finite()) {
        params.center
    } else {
        d.center
    };
    let scale = pos_or(params.scale, 1.0);
    let rotation = finite_or(params.rotation, 0.0);
    let n = params.n_points.clamp(16, 100_000);

    // Build in a local frame centred on the palm, then map by the similarity.
    let dir = |phi: f64| -> Point { [phi.sin(), -phi.cos()] };
    // (start, end, radius) of each capsule: thumb, four fingers, wrist.
    let mut capsules: Vec<(Point, Point, f64)> = Vec::with_capacity(6);
    let thumb_origin = [-0.30 * palm_r, 0.25 * palm_r];
    for (f, (&len, &wf)) in lengths.iter().zip(FINGER_WIDTH_FACTORS.iter()).enumerate() {
        let r = 0.5 * fw * wf;
        let (origin, phi) = if f == 0 {
            (thumb_origin, -thumb_angle)
        } else {
            ([0.0, 0.0], (f as f64 - 2.5) * spread)
        };
        let u = dir(phi);
        // The finger starts inside the palm and its rounded tip reaches `len` beyond the disc
        // (measured from the palm centre along the finger's axis).
        let reach = if f == 0 {
            // The thumb's origin is off-centre: reach the same distance from the palm centre.
            let o_dot_u = origin[0] * u[0] + origin[1] * u[1];
            let o2 = origin[0] * origin[0] + origin[1] * origin[1];
            let target = palm_r + len;
            (-o_dot_u + (o_dot_u * o_dot_u - o2 + target * target).max(0.0).sqrt()).max(r)
        } else {
            palm_r + len
        };
        let a = [
            origin[0] + 0.45 * palm_r * u[0],
            origin[1] + 0.45 * palm_r * u[1],
        ];
        let b = [
            origin[0] + (reach - r) * u[0],
            origin[1] + (reach - r) * u[1],
        ];
        capsules.push((a, b, r));
    }
    let wr = 0.5 * wrist_w;
    let wrist_end = palm_r + wrist_l;
    // A wide capsule whose lower cap is cut flat by `smax` below: a stump with square corners
    // rounded by the blend.
    capsules.push(([0.0, 0.0], [0.0, wrist_end], wr));

    let k_palm = 0.55 * fw;
    // Fingers blend with each other over a narrower band than with the palm, so the gaps
    // between them stay open close to the palm while their roots still flare smoothly.
    let k_finger = 0.3 * fw;
    let k_cut = 0.25 * fw;
    let field = |p: Point| -> f64 {
        let mut v = dist(p, [0.0, 0.0]) - palm_r;
        // Wrist: capsule cut flat at y = wrist_end, so the stump ends in a straight edge with
        // rounded corners.
        let (a, b, r) = capsules[5];
        let wrist = smax(capsule_sd(p, a, b, r), p[1] - wrist_end, k_cut);
        v = smin(v, wrist, k_palm);
        let mut fingers = f64::INFINITY;
        for &(a, b, r) in &capsules[..5] {
            fingers = smin(fingers, capsule_sd(p, a, b, r), k_finger);
        }
        smin(v, fingers, k_palm)
    };

    let mut bbox = EMPTY_BOX;
    grow_box(&mut bbox, [0.0, 0.0], palm_r);
    for &(a, b, r) in &capsules {
        grow_box(&mut bbox, a, r);
        grow_box(&mut bbox, b, r);
    }
    let pad = 0.05 * (bbox[2] - bbox[0]).max(bbox[3] - bbox[1]);
    let bbox = [bbox[0] - pad, bbox[1] - pad, bbox[2] + pad, bbox[3] + pad];
    let outline = trace_largest_loop(field, bbox, 700);
    resample_closed(&outline, n)
        .into_iter()
        .map(|p| {
            similarity(
                [center[0] + p[0], center[1] + p[1]],
                center,
                rotation,
                scale,
            )
        })
        .collect()
}

/// `count` hands from a fixed `seed`: each finger length varies by up to ±12 %, the spread in
/// `0.27..0.42`, the thumb angle in `0.9..1.2`, palm radius and finger width by ±6 %, plus a
/// small rotation (±0.06 rad) and scale (±5 %) about the default centre. The pose stays
/// consistent: upright, fingers up, thumb left. Same seed, same hands.
///
/// # Runtime
/// `count` times [`hand`].
///
/// ```
/// use medialmark::synthetic::hand_family;
/// let hands = hand_family(3, 7);
/// assert_eq!(hands.len(), 3);
/// ```
pub fn hand_family(count: usize, seed: u64) -> Vec<Vec<Point>> {
    let mut rng = SplitMix64::new(seed);
    let d = HandParams::default();
    (0..count)
        .map(|_| {
            let mut lengths = d.finger_lengths;
            for l in &mut lengths {
                *l = rng.jitter(*l, 0.12);
            }
            let p = HandParams {
                spread: rng.uniform(0.27, 0.42),
                finger_lengths: lengths,
                finger_width: rng.jitter(d.finger_width, 0.06),
                palm_radius: rng.jitter(d.palm_radius, 0.06),
                thumb_angle: rng.uniform(0.9, 1.2),
                wrist_width: rng.jitter(d.wrist_width, 0.06),
                wrist_length: rng.jitter(d.wrist_length, 0.10),
                center: d.center,
                scale: rng.jitter(1.0, 0.05),
                rotation: rng.uniform(-0.06, 0.06),
                n_points: d.n_points,
            };
            hand(&p)
        })
        .collect()
}

/// The default hand scaled and centred to fit a `size` × `size` image with a 5 % margin, then
/// rasterised with [`rasterize`]: the standard benchmark mask (sizes 256, 512, 1024, 2048).
///
/// # Errors
/// The errors of [`rasterize`] (for example `size == 0`).
///
/// # Runtime
/// One [`hand`] plus O(size²) to rasterise.
///
/// ```
/// let mask = medialmark::synthetic::hand_mask(256)?;
/// assert_eq!((mask.width(), mask.height()), (256, 256));
/// # Ok::<(), medialmark::Error>(())
/// ```
pub fn hand_mask(size: usize) -> Result<Mask> {
    rasterize(&hand_fitted(size), size, size)
}

/// The default hand's outline scaled and centred into a `size` × `size` image with a 5 % margin.
pub(super) fn hand_fitted(size: usize) -> Vec<Point> {
    let d = HandParams::default();
    let base = hand(&d);
    let mut bbox = EMPTY_BOX;
    for &p in &base {
        grow_box(&mut bbox, p, 0.0);
    }
    let extent = (bbox[2] - bbox[0]).max(bbox[3] - bbox[1]);
    let side = size as f64;
    let s = if extent > 0.0 {
        0.9 * side / extent
    } else {
        1.0
    };
    let mid = [0.5 * (bbox[0] + bbox[2]), 0.5 * (bbox[1] + bbox[3])];
    // Centre the bounding box on the image centre (pixel centres run 0..size-1).
    let c = 0.5 * (side - 1.0);
    let center = [
        c + s * (d.center[0] - mid[0]),
        c + s * (d.center[1] - mid[1]),
    ];
    hand(&d.with_scale(s).with_center(center))
}
