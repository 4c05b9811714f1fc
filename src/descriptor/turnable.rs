//! Shape contexts of one figure in any rotation, from a table computed once.
//!
//! The pose search turns a shape into several candidate poses and needs its descriptors in each.
//! Turning the whole figure (points and queries together) moves no point from one ring to
//! another, and moves every direction by the same angle; so a pair's ring and direction are
//! computed once ([`TurnableContexts::new`], an arctangent per pair) and each pose only re-bins
//! the directions, shifted ([`TurnableContexts::at`]), instead of computing every offset, ring
//! and sector again for a turned copy.

use super::{check_inputs, Rings, ShapeContextParams, ShapeContexts};
use crate::error::{Error, Result};
use crate::geometry::Point;

/// The pose-independent part of the shape contexts of `queries` against `points` (see the module
/// docs): per query, the ring and the direction (in sectors, relative to the query's reference
/// angle when rotation invariant) of every counted point.
#[derive(Clone, Debug)]
pub(crate) struct TurnableContexts {
    /// Per counted pair, query by query: the first bin of its ring (`ring · angular_bins`).
    ring: Vec<u32>,
    /// Per counted pair: its direction in sectors, in `[0, angular_bins)`.
    sector: Vec<f64>,
    /// Query `i`'s pairs are `start[i]..start[i + 1]`.
    start: Vec<usize>,
    angular_bins: usize,
    bins: usize,
    rotation_invariant: bool,
}

impl TurnableContexts {
    /// The table of [`shape_contexts_with_scale`](super::shape_contexts_with_scale)`(points,
    /// queries, query_angles, scale, params)`.
    ///
    /// # Errors
    /// Those of [`shape_contexts_with_scale`](super::shape_contexts_with_scale), and
    /// [`Error::InvalidParameter`] (`radial_bins`) for more bins than a `u32` counts.
    ///
    /// # Runtime
    /// O(n·q) for n points and q queries, a polynomial arctangent ([`direction`]) per pair
    /// within `r_outer`.
    pub(crate) fn new(
        points: &[Point],
        queries: &[Point],
        query_angles: Option<&[f64]>,
        scale: f64,
        params: &ShapeContextParams,
    ) -> Result<TurnableContexts> {
        let angles = check_inputs(points, queries, query_angles, scale, params)?;
        let (nr, na) = (params.radial_bins, params.angular_bins);
        let bins = nr * na;
        if u32::try_from(bins).is_err() {
            return Err(Error::param("radial_bins", "too many bins"));
        }
        let rings = Rings::new(params, scale);
        let per_turn = na as f64 / std::f64::consts::TAU;
        let mut out = TurnableContexts {
            ring: Vec::with_capacity(points.len() * queries.len()),
            sector: Vec::with_capacity(points.len() * queries.len()),
            start: Vec::with_capacity(queries.len() + 1),
            angular_bins: na,
            bins,
            rotation_invariant: angles.is_some(),
        };
        out.start.push(0);
        // Per query, the directions of all points first, in a loop of arithmetic and selects
        // only (which the compiler runs two points at a time), then the binning.
        let (xs, ys): (Vec<f64>, Vec<f64>) = points.iter().map(|p| (p[0], p[1])).unzip();
        let mut dir = vec![0.0; points.len()];
        for (qi, q) in queries.iter().enumerate() {
            let reference = angles.and_then(|a| a.get(qi)).copied().unwrap_or(0.0);
            for ((d, &x), &y) in dir.iter_mut().zip(&xs).zip(&ys) {
                *d = direction(y - q[1], x - q[0]);
            }
            for ((&d, &x), &y) in dir.iter().zip(&xs).zip(&ys) {
                let Some(rb) = rings.of(x - q[0], y - q[1]) else {
                    continue;
                };
                out.sector
                    .push(in_turn((d - reference) * per_turn, na as f64));
                out.ring.push((rb * na) as u32);
            }
            out.start.push(out.ring.len());
        }
        Ok(out)
    }

    /// The table of the queries `rows` (in that order) only.
    pub(crate) fn select(&self, rows: &[usize]) -> TurnableContexts {
        let mut out = TurnableContexts {
            ring: Vec::new(),
            sector: Vec::new(),
            start: vec![0],
            ..*self
        };
        for &i in rows {
            let span = self.start[i]..self.start[i + 1];
            out.ring.extend_from_slice(&self.ring[span.clone()]);
            out.sector.extend_from_slice(&self.sector[span]);
            out.start.push(out.ring.len());
        }
        out
    }

    /// The shape contexts with the whole figure turned by `rotation` radians (counter-clockwise;
    /// the same for every rotation when rotation invariant). They equal those computed from the
    /// turned points and queries except, through rounding, for a point lying on a sector's
    /// boundary to within about 1e-15 of a turn.
    ///
    /// # Runtime
    /// O(pairs), a few operations each.
    pub(crate) fn at(&self, rotation: f64) -> ShapeContexts {
        let na = self.angular_bins as f64;
        let shift = if self.rotation_invariant || !rotation.is_finite() {
            0.0
        } else {
            in_turn(rotation * na / std::f64::consts::TAU, na)
        };
        let rows = self.start.len() - 1;
        let (bins, nb) = (self.bins, self.angular_bins);
        let mut data = vec![0.0; rows * bins];
        let mut counts = vec![0u32; bins];
        for (i, hist) in data.chunks_exact_mut(bins.max(1)).enumerate() {
            let span = self.start[i]..self.start[i + 1];
            if span.is_empty() {
                continue;
            }
            counts.fill(0);
            for (&ring, &u) in self.ring[span.clone()]
                .iter()
                .zip(&self.sector[span.clone()])
            {
                // `u + shift` lies in [0, 2 na]. Its floor is taken first and na subtracted
                // from the integer past na: the same sector as subtracting first, since the
                // difference is exact there (Sterbenz). Converted through i64, which x86-64
                // does in one instruction (usize takes several), the value being in range.
                let s = (u + shift) as i64 as usize;
                let s = if s >= nb { s - nb } else { s };
                counts[ring as usize + s.min(nb - 1)] += 1;
            }
            let inv = 1.0 / span.len() as f64;
            for (h, &c) in hist.iter_mut().zip(&counts) {
                *h = f64::from(c) * inv;
            }
        }
        ShapeContexts {
            data,
            rows,
            bins: self.bins,
        }
    }
}

/// Coefficients of `atan(t) / t` as a polynomial in `t²` for `|t| ≤ tan(π/8)`: the Chebyshev
/// least-squares fit of degree 9 (numpy, 200 001 points), whose largest error on that interval is
/// 2e-15 rad, near the rounding of `f64::atan2` itself.
const ATAN: [f64; 10] = [
    0.999_999_999_999_997_2,
    -0.333_333_333_331_097_27,
    0.199_999_999_666_607_95,
    -0.142_857_121_601_148_25,
    0.111_110_380_064_550_37,
    -0.090_894_013_971_377_71,
    0.076_726_985_030_560_87,
    -0.065_032_710_373_239_24,
    0.050_220_148_343_032_48,
    -0.025_345_837_532_011_414,
];

/// `dy.atan2(dx)` in `(−π, π]` to within a few 1e-15 rad, in several times fewer instructions
/// than the library's (about 290 a call through its wrapper, callgrind; it dominated
/// [`TurnableContexts::new`]): the octant's ratio in `[0, 1]`, reduced to `|t| ≤ tan(π/8)` by
/// `atan(x) = π/4 + atan((x − 1) / (x + 1))`, then [`ATAN`]. Exact at 0 and at the axes; 0 for
/// the zero vector, as `atan2`.
#[inline(always)]
fn direction(dy: f64, dx: f64) -> f64 {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
    let (ax, ay) = (dx.abs(), dy.abs());
    let steep = ay > ax;
    let (lo, hi) = (if steep { ax } else { ay }, if steep { ay } else { ax });
    // Both branches are computed and one is selected (here and below), so that the function
    // has no branch and a loop over it runs two points at a time. For the zero vector `x` is
    // NaN and the result is replaced by 0 at the end.
    let x = lo / hi;
    let wide = x > std::f64::consts::SQRT_2 - 1.0;
    let reduced = (x - 1.0) / (x + 1.0);
    let (base, t) = (
        if wide { FRAC_PI_4 } else { 0.0 },
        if wide { reduced } else { x },
    );
    // Estrin's scheme: the pairs of terms are independent, so the polynomial's latency is about
    // a third of Horner's (which bounded the table's loop).
    let s = t * t;
    let s2 = s * s;
    let s4 = s2 * s2;
    let c = &ATAN;
    let p01 = c[0] + c[1] * s;
    let p23 = c[2] + c[3] * s;
    let p45 = c[4] + c[5] * s;
    let p67 = c[6] + c[7] * s;
    let p89 = c[8] + c[9] * s;
    let poly = (p01 + p23 * s2) + (p45 + p67 * s2) * s4 + p89 * (s4 * s4);
    let a = base + t * poly;
    let a = if steep { FRAC_PI_2 - a } else { a };
    let a = if dx < 0.0 { PI - a } else { a };
    let a = if dy < 0.0 { -a } else { a };
    if hi == 0.0 {
        0.0
    } else {
        a
    }
}

/// `u` taken into `[0, na)` (one turn of `na` sectors); `u` within a few turns of 0 costs an
/// addition or two, not a floating-point remainder.
#[inline(always)]
fn in_turn(u: f64, na: f64) -> f64 {
    let u = if (-2.0 * na..0.0).contains(&u) {
        let v = u + na;
        if v < 0.0 {
            v + na
        } else {
            v
        }
    } else if u >= na {
        u.rem_euclid(na)
    } else {
        u
    };
    // A remainder or sum can round up to na itself.
    if u < na {
        u
    } else {
        0.0
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::super::shape_contexts_with_scale;
    use super::*;
    use crate::rng::SplitMix64;

    fn turned(points: &[Point], t: f64) -> Vec<Point> {
        let (c, s) = (t.cos(), t.sin());
        points
            .iter()
            .map(|p| [c * p[0] - s * p[1], s * p[0] + c * p[1]])
            .collect()
    }

    fn random(n: usize, rng: &mut SplitMix64) -> Vec<Point> {
        (0..n)
            .map(|_| [rng.next_f64() * 10.0 - 3.0, rng.next_f64() * 7.0 + 1.0])
            .collect()
    }

    #[test]
    fn the_table_turned_gives_the_contexts_of_the_turned_figure() {
        // Random points are on no sector boundary, so the two ways agree exactly.
        let mut rng = SplitMix64::new(3);
        for case in 0..20 {
            let points = random(60, &mut rng);
            let queries = random(25, &mut rng);
            let params = ShapeContextParams::default()
                .with_angular_bins(4 + case % 9)
                .with_radial_bins(1 + case % 5);
            let scale = 4.0;
            let table = TurnableContexts::new(&points, &queries, None, scale, &params).unwrap();
            for t in [0.3, -2.0, 3.1, 5.9, 17.0] {
                let want = shape_contexts_with_scale(
                    &turned(&points, t),
                    &turned(&queries, t),
                    None,
                    scale,
                    &params,
                )
                .unwrap();
                assert_eq!(table.at(t), want, "case {case}, rotation {t}");
            }
        }
    }

    #[test]
    fn direction_is_atan2_to_within_rounding() {
        let mut rng = SplitMix64::new(9);
        let mut worst = 0.0f64;
        for k in 0..200_000 {
            let scale = 10f64.powi((k % 13) - 6);
            let (x, y) = (
                scale * (2.0 * rng.next_f64() - 1.0),
                scale * (2.0 * rng.next_f64() - 1.0),
            );
            let d = (direction(y, x) - y.atan2(x)).abs();
            worst = worst.max(d);
        }
        assert!(worst < 5e-15, "{worst}");
        for (y, x) in [
            (0.0, 1.0),
            (1.0, 0.0),
            (0.0, -1.0),
            (-1.0, 0.0),
            (2.0, 2.0),
            (-3.0, -3.0),
        ] {
            assert_eq!(direction(y, x), f64::atan2(y, x), "{y}, {x}");
        }
        assert_eq!(direction(0.0, 0.0), 0.0);
    }

    #[test]
    fn rotation_invariant_tables_ignore_the_rotation_and_select_keeps_rows() {
        let mut rng = SplitMix64::new(5);
        let points = random(50, &mut rng);
        let queries = random(10, &mut rng);
        let angles: Vec<f64> = (0..10).map(|k| 0.7 * k as f64 - 2.0).collect();
        let params = ShapeContextParams::default().with_rotation_invariant(true);
        let table = TurnableContexts::new(&points, &queries, Some(&angles), 3.0, &params).unwrap();
        let want =
            shape_contexts_with_scale(&points, &queries, Some(&angles), 3.0, &params).unwrap();
        assert_eq!(table.at(1.234), want);
        let picked = table.select(&[7, 2]).at(0.0);
        assert_eq!(picked.len(), 2);
        assert_eq!(picked.row(0), want.row(7));
        assert_eq!(picked.row(1), want.row(2));
    }

    #[test]
    fn invalid_inputs_are_refused_as_the_direct_computation_refuses_them() {
        let params = ShapeContextParams::default();
        let p = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        assert!(TurnableContexts::new(&p[..1], &p, None, 1.0, &params).is_err());
        assert!(TurnableContexts::new(&p, &p, None, f64::NAN, &params).is_err());
        assert!(TurnableContexts::new(&p, &[[f64::NAN, 0.0]], None, 1.0, &params).is_err());
    }
}
