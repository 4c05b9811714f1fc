//! Property-based tests (proptest) of the whole pipeline on random star-shaped and smooth
//! polygons: no panics, the γ-sample condition, invariance under similarity transforms and
//! re-parametrisation, optimality of the assignment solver, and determinism of groupwise
//! landmarking.
//!
//! Run: `cargo test --test properties` (debug, ~32-64 cases per property). More cases:
//! `PROPTEST_CASES=1000 cargo test --release --test properties` (the env var overrides the case
//! counts set below). Failures print the generated input (proptest shrinks it first); nothing is
//! written to disk (`failure_persistence: None`).

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use std::f64::consts::TAU;

use medialmark::geometry::{bounding_box, dist, Point};
use medialmark::lapjv;
use medialmark::synthetic::{ellipse, hand_family, kidney_family};
use medialmark::MedialParams;
use medialmark::ShapeContextParams;
use medialmark::{landmark, GroupwiseParams, Landmarks};
use medialmark::{match_inputs, MatchParams, Method};
use medialmark::{Error, Shape, ShapeParams};
use proptest::prelude::*;
use proptest::test_runner::Config as ProptestConfig;

/// Case count `default`, unless `PROPTEST_CASES` is set; the cases drawn from a fixed seed
/// (see [`common::proptest_seed`]).
fn config(default: u32) -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default);
    ProptestConfig {
        cases,
        failure_persistence: None,
        rng_seed: common::proptest_seed(),
        ..ProptestConfig::default()
    }
}

// ---------------------------------------------------------------------------------------------
// Generators
// ---------------------------------------------------------------------------------------------

/// A star-shaped polygon `r(θ) = r0 · (1 + Σ a_k cos(f_k θ + φ_k))`, `n` vertices at equal angles.
/// `Σ a_k < 0.5`, so `r > 0` and the polygon is simple (angles strictly increase).
#[derive(Clone, Debug)]
struct Star {
    n: usize,
    r0: f64,
    terms: Vec<(u32, f64, f64)>,
}

impl Star {
    fn points(&self) -> Vec<Point> {
        (0..self.n)
            .map(|k| {
                let t = TAU * k as f64 / self.n as f64;
                let r = self.r0
                    * (1.0
                        + self
                            .terms
                            .iter()
                            .map(|&(f, a, ph)| a * (f as f64 * t + ph).cos())
                            .sum::<f64>());
                [r * t.cos(), r * t.sin()]
            })
            .collect()
    }
}

fn star() -> impl Strategy<Value = Star> {
    (
        8usize..400,
        0.5f64..100.0,
        prop::collection::vec((1u32..9, 0.0f64..0.12, 0.0f64..TAU), 0..5),
    )
        .prop_map(|(n, r0, terms)| Star { n, r0, terms })
}

/// A star with two low-frequency terms that break every symmetry (a regular polygon or a
/// `k`-fold symmetric star has several vertices farthest from the centroid, and the canonical
/// start point is then chosen by a tie rule that a rotation or translation may flip).
fn asymmetric_star() -> impl Strategy<Value = Star> {
    (
        star(),
        8usize..400,
        0.03f64..0.1,
        0.02f64..0.08,
        0.0f64..TAU,
        0.0f64..TAU,
    )
        .prop_map(|(mut s, n, a1, a2, p1, p2)| {
            s.n = n;
            s.terms.push((1, a1, p1));
            s.terms.push((2, a2, p2));
            s
        })
}

/// A similarity transform `p -> s R(θ) p + t`.
#[derive(Clone, Copy, Debug)]
struct Similarity {
    angle: f64,
    scale: f64,
    shift: Point,
}

impl Similarity {
    fn apply(&self, p: Point) -> Point {
        let (s, c) = self.angle.sin_cos();
        [
            self.scale * (c * p[0] - s * p[1]) + self.shift[0],
            self.scale * (s * p[0] + c * p[1]) + self.shift[1],
        ]
    }
    fn invert(&self, p: Point) -> Point {
        let (s, c) = self.angle.sin_cos();
        let q = [
            (p[0] - self.shift[0]) / self.scale,
            (p[1] - self.shift[1]) / self.scale,
        ];
        [c * q[0] + s * q[1], -s * q[0] + c * q[1]]
    }
}

fn similarity() -> impl Strategy<Value = Similarity> {
    (0.0f64..TAU, -2.0f64..2.0, -1e3f64..1e3, -1e3f64..1e3).prop_map(|(angle, e, x, y)| {
        Similarity {
            angle,
            scale: 10f64.powf(e),
            shift: [x, y],
        }
    })
}

/// Awkward but geometry-preserving edits: `(position, duplicate?)` — a duplicated vertex or the
/// midpoint of an edge (a collinear point) inserted after vertex `position % n`.
fn edits() -> impl Strategy<Value = Vec<(usize, bool)>> {
    prop::collection::vec((0usize..10_000, any::<bool>()), 0..6)
}

fn apply_edits(points: &[Point], edits: &[(usize, bool)]) -> Vec<Point> {
    let mut out = points.to_vec();
    for &(pos, dup) in edits {
        let n = out.len();
        let i = pos % n;
        let p = out[i];
        let q = out[(i + 1) % n];
        let extra = if dup {
            p
        } else {
            [0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1])]
        };
        out.insert(i + 1, extra);
    }
    out
}

/// A random smooth polygon: a synthetic hand, a kidney or an ellipse.
fn smooth_polygon() -> impl Strategy<Value = (u8, u64, f64, f64)> {
    (0u8..3, any::<u64>(), 1.0f64..200.0, 0.1f64..1.0)
}

fn smooth_points(&(kind, seed, a, ratio): &(u8, u64, f64, f64)) -> Vec<Point> {
    match kind {
        0 => hand_family(1, seed).remove(0),
        1 => kidney_family(1, seed).remove(0),
        _ => ellipse([0.0, 0.0], a, a * ratio, 0.3, 300),
    }
}

fn bbox_diag(points: &[Point]) -> f64 {
    let (lo, hi) = bounding_box(points);
    dist(lo, hi)
}

/// Runs every stage that takes a shape, with the given (possibly invalid) knobs; any `Err` is
/// fine, a panic fails the property.
fn exercise(shape: &Shape, other: &Shape, gamma: f64, n: usize) {
    let sc = ShapeContextParams::default();
    let mut inputs = Vec::new();
    for s in [shape, other] {
        let _ = s.gamma_samples(gamma);
        let _ = s.even_samples(n);
        let _ = s.curvature_samples(n);
        if let Ok(g) = s.gamma_samples(1.0 / 3.0) {
            if let Ok(m) = s.match_input(g, &sc) {
                inputs.push(m);
            }
        }
        if let Ok(e) = s.curvature_samples(n) {
            let _ = s.match_input(e, &sc);
        }
    }
    if inputs.len() == 2 {
        for method in [Method::Medial, Method::ShapeContext, Method::ArcLength] {
            let p = MatchParams::default().with_method(method);
            let _ = match_inputs(&inputs[0], &inputs[1], &p);
            let _ = match_inputs(&inputs[1], &inputs[0], &p);
            let _ = match_inputs(&inputs[0], &inputs[0], &p);
        }
    }
}

/// Brute-force γ-sample condition with an absolute slack.
fn gamma_condition(shape: &Shape, samples: &[usize], gamma: f64) -> Option<usize> {
    let c = shape.contour();
    let lfs = shape.lfs();
    (0..c.len()).find(|&i| {
        !samples
            .iter()
            .any(|&q| dist(c[i], c[q]) <= gamma * lfs[q] + 1e-9)
    })
}

// ---------------------------------------------------------------------------------------------
// (a) No panics
// ---------------------------------------------------------------------------------------------

proptest! {
    #![proptest_config(config(48))]

    /// Every stage returns `Ok` or `Err` on star polygons with duplicated/collinear vertices,
    /// under random similarities, and with out-of-range knobs.
    #[test]
    fn no_panic_on_star_polygons(
        a in star(), b in star(), t in similarity(), e in edits(),
        gamma in -0.5f64..1.5, n in 0usize..1500, samples in 0usize..1200,
    ) {
        let pa: Vec<Point> = apply_edits(&a.points(), &e).into_iter().map(|p| t.apply(p)).collect();
        let params = ShapeParams::default().with_samples(samples.max(16));
        let sa = Shape::from_points(&pa, &params);
        let sb = Shape::from_points(&b.points(), &ShapeParams::default());
        let _ = Shape::from_points(&pa, &ShapeParams::default().with_samples(samples));
        if let (Ok(sa), Ok(sb)) = (&sa, &sb) {
            exercise(sa, sb, gamma, n);
        }
    }

}

proptest! {
    #![proptest_config(config(24))]

    /// The same on smooth shapes (hands, kidneys, ellipses).
    #[test]
    fn no_panic_on_smooth_polygons(
        a in smooth_polygon(), b in smooth_polygon(), gamma in 0.05f64..0.95, n in 3usize..400,
    ) {
        let sa = Shape::from_points(&smooth_points(&a), &ShapeParams::default());
        let sb = Shape::from_points(&smooth_points(&b), &ShapeParams::default());
        if let (Ok(sa), Ok(sb)) = (&sa, &sb) {
            exercise(sa, sb, gamma, n);
        }
    }
}

proptest! {
    #![proptest_config(config(24))]

    /// Groupwise landmarking of 2-4 random shapes, all three methods: `Ok` or `Err`, and when
    /// `Ok`, every shape carries the same number of landmarks.
    #[test]
    fn no_panic_groupwise(
        stars in prop::collection::vec(star(), 2..5), method in 0u8..3, density in 0usize..6,
    ) {
        let shapes: Vec<Shape> = stars
            .iter()
            .filter_map(|s| Shape::from_points(&s.points(), &ShapeParams::default().with_samples(512)).ok())
            .collect();
        let method = [Method::Medial, Method::ShapeContext, Method::ArcLength][method as usize];
        let params = GroupwiseParams::default()
            .with_matching(MatchParams::default().with_method(method))
            .with_density(density);
        match landmark(&shapes, &params, None) {
            Ok(l) => {
                prop_assert_eq!(l.points.len(), shapes.len());
                let len = l.points[0].len();
                prop_assert!(l.points.iter().all(|p| p.len() == len));
                prop_assert!(l.points.iter().flatten().all(|p| p[0].is_finite() && p[1].is_finite()));
            }
            Err(e) => prop_assert!(shapes.len() < 2 || density == 0, "unexpected error {e}"),
        }
    }
}

// ---------------------------------------------------------------------------------------------
// (b) The γ-sample condition
// ---------------------------------------------------------------------------------------------

proptest! {
    #![proptest_config(config(48))]

    #[test]
    fn gamma_condition_holds_on_stars(s in star(), t in similarity(), gamma in 0.1f64..0.9) {
        let pts: Vec<Point> = s.points().into_iter().map(|p| t.apply(p)).collect();
        let shape = Shape::from_points(&pts, &ShapeParams::default()).unwrap();
        let samples = shape.gamma_samples(gamma).unwrap();
        prop_assert!(samples.len() >= 3 && samples.windows(2).all(|w| w[0] < w[1]));
        let bad = gamma_condition(&shape, &samples, gamma);
        prop_assert!(bad.is_none(), "contour point {:?} uncovered", bad);
    }

    #[test]
    fn gamma_condition_holds_on_smooth(p in smooth_polygon(), gamma in 0.1f64..0.9) {
        let shape = Shape::from_points(&smooth_points(&p), &ShapeParams::default()).unwrap();
        let samples = shape.gamma_samples(gamma).unwrap();
        let bad = gamma_condition(&shape, &samples, gamma);
        prop_assert!(bad.is_none(), "contour point {:?} uncovered", bad);
    }
}

// ---------------------------------------------------------------------------------------------
// (c) Invariance
// ---------------------------------------------------------------------------------------------

/// Number of interior endings with `medial` parameters.
fn endings_with(points: &[Point], medial: MedialParams) -> usize {
    Shape::from_points(points, &ShapeParams::default().with_medial(medial))
        .unwrap()
        .medial_axis()
        .endings
        .len()
}

/// `true` when the ending count does not change when both pruning thresholds move by
/// `±rel` (relative): the shape has no branch whose significance is within `rel` of a threshold.
fn pruning_is_stable(points: &[Point], rel: f64) -> bool {
    let d = MedialParams::default();
    let base = endings_with(points, d.clone());
    [1.0 - rel, 1.0 + rel].iter().all(|&f| {
        endings_with(points, d.clone().with_prune(d.prune * f)) == base
            && endings_with(points, d.clone().with_protrusion(d.protrusion * f)) == base
    })
}

/// Symmetric Hausdorff distance between two point sets.
fn hausdorff(a: &[Point], b: &[Point]) -> f64 {
    let one = |a: &[Point], b: &[Point]| {
        a.iter()
            .map(|&p| b.iter().map(|&q| dist(p, q)).fold(f64::INFINITY, f64::min))
            .fold(0.0, f64::max)
    };
    one(a, b).max(one(b, a))
}

#[derive(Clone, Copy, Debug)]
enum Variant {
    Transform,
    Restart(usize),
    Reverse,
}

fn variant() -> impl Strategy<Value = Variant> {
    prop_oneof![
        Just(Variant::Transform),
        (1usize..10_000).prop_map(Variant::Restart),
        Just(Variant::Reverse),
    ]
}

/// `(ending count, γ-sample positions mapped back, ending positions mapped back)` of a variant of
/// `points`.
fn observe(points: &[Point], v: Variant, t: &Similarity) -> (usize, Vec<Point>, Vec<Point>) {
    let mut pts: Vec<Point> = points.to_vec();
    match v {
        Variant::Transform => pts.iter_mut().for_each(|p| *p = t.apply(*p)),
        Variant::Restart(k) => {
            let k = k % pts.len();
            pts.rotate_left(k);
        }
        Variant::Reverse => pts.reverse(),
    }
    let shape = Shape::from_points(&pts, &ShapeParams::default()).unwrap();
    let back = |p: Point| match v {
        Variant::Transform => t.invert(p),
        _ => p,
    };
    let c = shape.contour();
    let g: Vec<Point> = shape
        .gamma_samples(1.0 / 3.0)
        .unwrap()
        .iter()
        .map(|&i| back(c[i]))
        .collect();
    let ax = shape.medial_axis();
    let e: Vec<Point> = ax.endings.iter().map(|&i| back(ax.vertices[i])).collect();
    (ax.endings.len(), g, e)
}

/// Relative tolerance on positions (fraction of the bounding-box diagonal). The dense contour is
/// the same up to rounding (it starts at the canonical vertex and is resampled at uniform arc
/// length), so positions agree to ~1e-9; the γ-samples are compared as point sets because an
/// equal-size cover may be chosen at a tie.
const POSITION_TOL: f64 = 1e-6;

proptest! {
    #![proptest_config(config(48))]

    /// Law: for shapes whose ending count is stable under ±5 % changes of both pruning
    /// thresholds, rotating/scaling/translating, restarting or reversing the outline gives the
    /// same ending count, the same ending positions and the same γ-samples (mapped back), within
    /// `POSITION_TOL` of the shape's size.
    #[test]
    fn invariance_on_stars(s in asymmetric_star(), t in similarity(), v in variant(), e in edits()) {
        let pts = apply_edits(&s.points(), &e);
        prop_assume!(pruning_is_stable(&pts, 0.05));
        let diag = bbox_diag(&pts);
        let (n0, g0, e0) = observe(&pts, Variant::Restart(0), &t);
        let (n1, g1, e1) = observe(&pts, v, &t);
        prop_assert_eq!(n0, n1, "ending count");
        prop_assert_eq!(g0.len(), g1.len(), "γ-sample count");
        let hg = hausdorff(&g0, &g1);
        prop_assert!(hg <= POSITION_TOL * diag, "γ-samples moved by {} (diag {})", hg, diag);
        let he = hausdorff(&e0, &e1);
        prop_assert!(he <= POSITION_TOL * diag, "endings moved by {} (diag {})", he, diag);
    }

    /// Hands and kidneys (not the ellipse: it is symmetric, see `asymmetric_star`).
    #[test]
    fn invariance_on_smooth(p in (0u8..2, any::<u64>(), Just(1.0), Just(1.0)), t in similarity(), v in variant()) {
        let pts = smooth_points(&p);
        prop_assume!(pruning_is_stable(&pts, 0.05));
        let diag = bbox_diag(&pts);
        let (n0, g0, e0) = observe(&pts, Variant::Restart(0), &t);
        let (n1, g1, e1) = observe(&pts, v, &t);
        prop_assert_eq!(n0, n1, "ending count");
        prop_assert_eq!(g0.len(), g1.len(), "γ-sample count");
        let hg = hausdorff(&g0, &g1);
        prop_assert!(hg <= POSITION_TOL * diag, "γ-samples moved by {} (diag {})", hg, diag);
        let he = hausdorff(&e0, &e1);
        prop_assert!(he <= POSITION_TOL * diag, "endings moved by {} (diag {})", he, diag);
    }
}

// ---------------------------------------------------------------------------------------------
// (d) LAPJV against brute force
// ---------------------------------------------------------------------------------------------

/// Minimum over all injections of the smaller side into the larger, `None` when every
/// injection hits a `+inf`.
fn brute_force(cost: &[f64], rows: usize, cols: usize) -> Option<f64> {
    fn rec(
        cost: &[f64],
        rows: usize,
        cols: usize,
        k: usize,
        used: &mut Vec<bool>,
        acc: f64,
        best: &mut Option<f64>,
    ) {
        let (small, large) = (rows.min(cols), rows.max(cols));
        if k == small {
            if acc.is_finite() && best.is_none_or(|b| acc < b) {
                *best = Some(acc);
            }
            return;
        }
        for j in 0..large {
            if used[j] {
                continue;
            }
            let c = if rows <= cols {
                cost[k * cols + j]
            } else {
                cost[j * cols + k]
            };
            if c.is_infinite() {
                continue;
            }
            used[j] = true;
            rec(cost, rows, cols, k + 1, used, acc + c, best);
            used[j] = false;
        }
    }
    let mut best = None;
    rec(
        cost,
        rows,
        cols,
        0,
        &mut vec![false; rows.max(cols)],
        0.0,
        &mut best,
    );
    best
}

fn cost_matrix() -> impl Strategy<Value = (usize, usize, Vec<f64>)> {
    (0usize..=6, 0usize..=6).prop_flat_map(|(r, c)| {
        let entry = prop_oneof![
            4 => -10.0f64..10.0,
            2 => (-3i32..4).prop_map(f64::from),
            1 => Just(f64::INFINITY),
        ];
        (Just(r), Just(c), prop::collection::vec(entry, r * c))
    })
}

proptest! {
    #![proptest_config(config(256))]

    #[test]
    fn lapjv_is_optimal((rows, cols, cost) in cost_matrix()) {
        let best = if rows == 0 || cols == 0 { Some(0.0) } else { brute_force(&cost, rows, cols) };
        match (lapjv(&cost, rows, cols), best) {
            (Ok(a), Some(b)) => {
                prop_assert!((a.total - b).abs() <= 1e-9 * (1.0 + b.abs()), "total {} vs optimum {}", a.total, b);
                let pairs = a.pairs();
                prop_assert_eq!(pairs.len(), rows.min(cols));
                let mut cs: Vec<usize> = pairs.iter().map(|p| p[1]).collect();
                cs.sort_unstable();
                cs.dedup();
                prop_assert_eq!(cs.len(), pairs.len(), "columns not distinct");
                let sum: f64 = pairs.iter().map(|&[i, j]| cost[i * cols + j]).sum();
                prop_assert!((sum - a.total).abs() <= 1e-9 * (1.0 + sum.abs()));
                for &[i, j] in &pairs {
                    prop_assert_eq!(a.row_to_col[i], Some(j));
                    prop_assert_eq!(a.col_to_row[j], Some(i));
                }
            }
            (Err(Error::Infeasible(_)), None) => {}
            (r, b) => prop_assert!(false, "lapjv {:?}, brute force {:?}", r, b),
        }
    }
}

// ---------------------------------------------------------------------------------------------
// (e) Determinism
// ---------------------------------------------------------------------------------------------

fn bits(l: &Landmarks) -> (Vec<u64>, Vec<u64>, usize, Vec<usize>, Vec<bool>) {
    (
        l.points
            .iter()
            .flatten()
            .flat_map(|p| [p[0].to_bits(), p[1].to_bits()])
            .collect(),
        l.costs.iter().map(|c| c.to_bits()).collect(),
        l.reference,
        l.reference_samples.clone(),
        l.matched.iter().flatten().copied().collect(),
    )
}

proptest! {
    #![proptest_config(config(8))]

    /// Groupwise landmarks are bit-identical across runs and across 1 vs 2 rayon threads.
    #[test]
    fn groupwise_is_deterministic(stars in prop::collection::vec(star(), 3..4), method in 0u8..3) {
        let shapes: Vec<Shape> = stars
            .iter()
            .map(|s| Shape::from_points(&s.points(), &ShapeParams::default().with_samples(512)).unwrap())
            .collect();
        let method = [Method::Medial, Method::ShapeContext, Method::ArcLength][method as usize];
        let params = GroupwiseParams::default().with_matching(MatchParams::default().with_method(method));
        let run = || landmark(&shapes, &params, None).map(|l| bits(&l)).map_err(|e| e.to_string());
        let pool = |n| rayon::ThreadPoolBuilder::new().num_threads(n).build().unwrap();
        let r0 = run();
        let r1 = run();
        let r2 = pool(1).install(run);
        let r3 = pool(2).install(run);
        prop_assert_eq!(&r0, &r1);
        prop_assert_eq!(&r0, &r2);
        prop_assert_eq!(&r0, &r3);
    }
}

// ---------------------------------------------------------------------------------------------
// Regressions found by the properties above
// ---------------------------------------------------------------------------------------------

/// A convex polygon has no exterior medial axis, so every LFS value is positive and the
/// γ-samples exist. Found by `invariance_on_stars` (coarse 8-vertex stars) while `src/medial.rs` was being reworked, gone a few minutes later: on a polygon with
/// few vertices and non-axis-aligned edges, the resampled contour has runs of nearly collinear
/// points (rounding), whose sliver exterior triangles survive pruning; their circumcentres lie
/// anywhere, an exterior edge crosses the contour and LFS = 0 there, so `gamma_samples` fails
/// with `InvalidInput("lfs[69] = 0 is not finite and positive")` on a shape that
/// `Shape::from_points` accepted (and, where LFS is tiny but positive, 65 γ-samples instead of
/// ~19, changing under translation).
#[test]
fn convex_polygons_have_no_exterior_axis() {
    let triangle = vec![[0.0, 0.0], [1.0, 0.0], [0.3, 0.8]];
    let octagon: Vec<Point> = (0..8)
        .map(|k| {
            let t = TAU * k as f64 / 8.0;
            [t.cos(), t.sin()]
        })
        .collect();
    let mut failures = Vec::new();
    for (name, pts) in [("triangle", triangle), ("regular octagon", octagon)] {
        let s = Shape::from_points(&pts, &ShapeParams::default()).unwrap();
        let ext = s.exterior_axis().vertices.len();
        let min_lfs = s.lfs().iter().copied().fold(f64::INFINITY, f64::min);
        let g = s.gamma_samples(1.0 / 3.0);
        if ext > 0 || min_lfs <= 0.0 || g.is_err() {
            failures.push(format!(
                "{name}: {ext} exterior vertices, min LFS {min_lfs:e}, γ-samples {:?}",
                g.map(|v| v.len())
            ));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// Regression (found by `invariance_on_stars`): a star 0.02 across at (700, 680). Its area
/// centroid was computed about the origin, where the shoelace terms are ~10⁹ times the area, and
/// came out far enough off to pick a vertex on the other side as the canonical start; the
/// start-dependent γ-sample cover then differed from the untransformed shape's (by 7 % of the
/// diagonal).
#[test]
fn a_small_shape_far_from_the_origin_keeps_its_start_and_samples() {
    let s = Star {
        n: 83,
        r0: 0.683_160_876_125_371_4,
        terms: vec![
            (2, 0.0, 0.0),
            (1, 0.087_875_199_514_552_12, 0.0),
            (1, 0.083_142_666_361_979_41, 3.699_261_831_437_104),
            (2, 0.045_997_376_552_690_94, 0.0),
        ],
    };
    let t = Similarity {
        angle: 1.643_354_504_334_539_2,
        scale: 0.018_223_091_520_787_445,
        shift: [702.517_091_504_413_7, 683.856_338_214_421_3],
    };
    let pts = s.points();
    let diag = bbox_diag(&pts);
    let (n0, g0, e0) = observe(&pts, Variant::Restart(0), &t);
    let (n1, g1, e1) = observe(&pts, Variant::Transform, &t);
    assert_eq!(n0, n1);
    assert_eq!(g0.len(), g1.len());
    assert!(hausdorff(&g0, &g1) <= POSITION_TOL * diag);
    assert!(hausdorff(&e0, &e1) <= POSITION_TOL * diag);
}
