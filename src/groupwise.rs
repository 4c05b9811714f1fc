//! Groupwise landmarking (paper section 4): match every ordered pair of S shapes, take the shape
//! with the least matching cost as the reference, and carry its samples to every other shape.
//!
//! - All S² − S ordered matches run in parallel on rayon's pool. Every match is a pure function of
//!   its two inputs and the results are gathered in pair order before anything is summed, so the
//!   output is bit-identical whatever the thread count.
//! - Reference: the shape `r` minimising `Σ_j cost(r, j) / pairs(r, j)`, the summed *mean* χ² per
//!   correspondence over its matches. The paper sums raw match costs; a raw sum favours the shape
//!   with the fewest samples (fewer terms), so it is normalised per correspondence here.
//! - Landmarks: the reference's samples. On shape `k` a landmark is the sample of `k` matched to it
//!   by `match(r, k)`; where a reference sample has no partner on `k`, the default
//!   ([`Unmatched::Interpolate`]) places it by arc-length interpolation between the partners of
//!   its nearest matched neighbours along the reference curve, so every shape carries all L
//!   landmarks; [`Unmatched::Drop`] keeps only the samples matched in every shape, as the paper
//!   did.
//! - Candidates on the other shapes: for the final transfer `match(r, k)` the reference keeps its
//!   γ-samples, but shape `k` offers `density × L` evenly spaced candidate points
//!   ([`GroupwiseParams::density`], default 4) instead of its own γ-samples. The consecutive
//!   assignment then chooses, in order, which candidate each landmark lands on. With only `k`'s
//!   own (sparse) γ-samples to choose from, every landmark would be snapped to the nearest of them
//!   — a tangential jitter of up to half a sample spacing that the shape model would count as
//!   shape variation. The pairwise costs that choose the reference use the γ-samples on both sides.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use rayon::prelude::*;

use crate::descriptor::ShapeContextParams;
use crate::error::{Error, Result};
use crate::geometry::Point;
use crate::matching::{match_inputs, Correspondence, MatchInput, MatchParams, Method};
use crate::shape::Shape;

/// What to do with a reference sample that has no partner on some shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unmatched {
    /// Place it by arc-length interpolation between its matched neighbours (the default).
    Interpolate,
    /// Drop it from every shape: keep only the landmarks matched in all shapes (the paper).
    Drop,
}

/// Parameters of [`landmark`].
#[non_exhaustive]
#[derive(Clone, Debug)]
pub struct GroupwiseParams {
    /// γ of the γ-samples ([`Method::Medial`]); default 1/3.
    pub gamma: f64,
    /// Sample count of the baselines; `None`: the median γ-sample count of the shapes.
    pub samples: Option<usize>,
    /// Matching parameters (method, shape contexts, dummy cost).
    pub matching: MatchParams,
    /// Handling of reference samples without a partner.
    pub unmatched: Unmatched,
    /// Candidate points per landmark offered on the other shapes in the final transfer
    /// ([`Method::Medial`] only; see the module docs). 1 uses their own γ-samples. Default 4.
    pub density: usize,
}

impl Default for GroupwiseParams {
    fn default() -> Self {
        GroupwiseParams {
            gamma: 1.0 / 3.0,
            samples: None,
            matching: MatchParams::default(),
            unmatched: Unmatched::Interpolate,
            density: 4,
        }
    }
}

impl GroupwiseParams {
    /// Sets [`GroupwiseParams::gamma`].
    pub fn with_gamma(mut self, gamma: f64) -> Self {
        self.gamma = gamma;
        self
    }
    /// Sets [`GroupwiseParams::samples`].
    pub fn with_samples(mut self, samples: Option<usize>) -> Self {
        self.samples = samples;
        self
    }
    /// Sets [`GroupwiseParams::matching`].
    pub fn with_matching(mut self, matching: MatchParams) -> Self {
        self.matching = matching;
        self
    }
    /// Sets [`GroupwiseParams::density`].
    pub fn with_density(mut self, density: usize) -> Self {
        self.density = density;
        self
    }
    /// Sets [`GroupwiseParams::unmatched`].
    pub fn with_unmatched(mut self, unmatched: Unmatched) -> Self {
        self.unmatched = unmatched;
        self
    }
}

/// Progress of a running [`landmark`] call, shared with another thread: matches done, and a flag
/// that cancels the run.
#[derive(Debug, Default)]
pub struct Progress {
    done: AtomicUsize,
    total: AtomicUsize,
    cancel: AtomicBool,
}

impl Progress {
    /// A fresh counter.
    pub fn new() -> Progress {
        Progress::default()
    }
    /// `(matches done, matches in all)`; the total is 0 until the run has started.
    pub fn get(&self) -> (usize, usize) {
        (
            self.done.load(Ordering::Relaxed),
            self.total.load(Ordering::Relaxed),
        )
    }
    /// Asks the run to stop; [`landmark`] then returns [`Error::Cancelled`].
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }
    fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }
}

/// The result of [`landmark`].
#[derive(Clone, Debug)]
pub struct Landmarks {
    /// `points[s][l]`: landmark `l` on shape `s`; every shape has the same count L.
    pub points: Vec<Vec<Point>>,
    /// `matched[s][l]`: whether landmark `l` on shape `s` came from a match (else interpolated).
    pub matched: Vec<Vec<bool>>,
    /// Index of the reference shape.
    pub reference: usize,
    /// The reference's contour indices that the landmarks are.
    pub reference_samples: Vec<usize>,
    /// Row-major S × S total match costs, `costs[i * S + j]` = cost of `match(i, j)`; 0 on the
    /// diagonal.
    pub costs: Vec<f64>,
    /// Row-major S × S number of corresponding pairs of each match.
    pub pair_counts: Vec<usize>,
}

/// The samples `method` puts in correspondence on one shape.
fn samples_for(
    shape: &Shape,
    method: Method,
    gamma: f64,
    count: Option<usize>,
) -> Result<Vec<usize>> {
    match (method, count) {
        (Method::Medial, _) => shape.gamma_samples(gamma),
        (_, Some(n)) => shape.even_samples(n),
        (_, None) => Err(Error::param("samples", "a baseline needs a sample count")),
    }
}

/// Prepares the per-shape match inputs (samples and descriptors), in parallel.
///
/// # Errors
/// The first failing shape's error, wrapped in [`Error::InShape`].
pub fn prepare(shapes: &[Shape], params: &GroupwiseParams) -> Result<Vec<MatchInput>> {
    let method = params.matching.method;
    if !(params.gamma > 0.0 && params.gamma < 1.0) {
        return Err(Error::param(
            "gamma",
            format!("must be in (0, 1), got {}", params.gamma),
        ));
    }
    let count = match (method, params.samples) {
        (Method::Medial, _) => None,
        (_, Some(n)) => Some(n),
        (_, None) => {
            let mut counts: Vec<usize> = shapes
                .par_iter()
                .map(|s| s.gamma_samples(params.gamma).map(|v| v.len()))
                .collect::<Result<Vec<_>>>()?;
            counts.sort_unstable();
            counts.get(counts.len() / 2).copied()
        }
    };
    let sc: &ShapeContextParams = &params.matching.shape_context;
    shapes
        .par_iter()
        .enumerate()
        .map(|(i, s)| {
            samples_for(s, method, params.gamma, count)
                .and_then(|samples| s.match_input(samples, sc))
                .map_err(|e| e.in_shape(i, None))
        })
        .collect()
}

/// Groupwise landmarks of `shapes` (see the module docs).
///
/// # Errors
/// [`Error::InvalidInput`] for fewer than 2 shapes, [`Error::InvalidParameter`] for bad
/// parameters, [`Error::InShape`] naming the shape whose samples or descriptors fail,
/// [`Error::Cancelled`] when `progress` was cancelled.
///
/// # Runtime
/// S² − S matches (each O(n²) for n samples), spread over rayon's threads; memory O(S·n·bins)
/// for the descriptors plus O(S²) for the costs (correspondences are not kept).
pub fn landmark(
    shapes: &[Shape],
    params: &GroupwiseParams,
    progress: Option<&Progress>,
) -> Result<Landmarks> {
    let s = shapes.len();
    if s < 2 {
        return Err(Error::InvalidInput(format!(
            "groupwise landmarking needs at least 2 shapes, got {s}"
        )));
    }
    if params.density == 0 {
        return Err(Error::param("density", "must be at least 1"));
    }
    params.matching.validate()?;
    let inputs = prepare(shapes, params)?;
    let pairs: Vec<(usize, usize)> = (0..s)
        .flat_map(|i| (0..s).filter(move |&j| j != i).map(move |j| (i, j)))
        .collect();
    if let Some(p) = progress {
        p.total.store(pairs.len(), Ordering::Relaxed);
    }
    let results: Vec<(f64, usize)> = pairs
        .par_iter()
        .map(|&(i, j)| {
            if progress.is_some_and(|p| p.cancelled()) {
                return Err(Error::Cancelled);
            }
            let m = match_inputs(&inputs[i], &inputs[j], &params.matching)
                .map_err(|e| e.in_shape(j, None))?;
            if let Some(p) = progress {
                p.done.fetch_add(1, Ordering::Relaxed);
            }
            Ok((m.cost, m.pairs.len()))
        })
        .collect::<Result<Vec<_>>>()?;
    let mut costs = vec![0.0; s * s];
    let mut pair_counts = vec![0usize; s * s];
    for (&(i, j), &(c, k)) in pairs.iter().zip(&results) {
        costs[i * s + j] = c;
        pair_counts[i * s + j] = k;
    }
    let mean_cost = |i: usize| -> f64 {
        (0..s)
            .filter(|&j| j != i)
            .map(|j| costs[i * s + j] / pair_counts[i * s + j].max(1) as f64)
            .sum()
    };
    let mut reference = 0;
    let mut best = f64::INFINITY;
    for i in 0..s {
        let c = mean_cost(i);
        if c < best {
            best = c;
            reference = i;
        }
    }
    let r = reference;
    let ref_in = &inputs[r];
    let l = ref_in.samples.len();
    let dense = params.matching.method == Method::Medial && params.density > 1;
    let per_shape: Vec<(Vec<Point>, Vec<bool>)> = (0..s)
        .into_par_iter()
        .map(|k| {
            if k == r {
                let pts = ref_in.samples.iter().map(|&i| ref_in.contour[i]).collect();
                return Ok((pts, vec![true; l]));
            }
            let target = if dense {
                let n = (params.density * l).min(shapes[k].contour().len());
                let candidates = shapes[k]
                    .even_samples(n)
                    .and_then(|c| shapes[k].match_input(c, &params.matching.shape_context))
                    .map_err(|e| e.in_shape(k, None))?;
                std::borrow::Cow::Owned(candidates)
            } else {
                std::borrow::Cow::Borrowed(&inputs[k])
            };
            let m =
                match_inputs(ref_in, &target, &params.matching).map_err(|e| e.in_shape(k, None))?;
            Ok(transfer(ref_in, &target, &m))
        })
        .collect::<Result<Vec<_>>>()?;
    let (mut points, mut matched): (Vec<Vec<Point>>, Vec<Vec<bool>>) =
        per_shape.into_iter().unzip();
    let mut reference_samples = ref_in.samples.clone();
    if params.unmatched == Unmatched::Drop {
        let keep: Vec<bool> = (0..l).map(|i| matched.iter().all(|m| m[i])).collect();
        let filter = |v: &mut Vec<Point>| {
            let mut it = keep.iter();
            v.retain(|_| it.next().copied().unwrap_or(false));
        };
        points.iter_mut().for_each(filter);
        for m in matched.iter_mut() {
            let mut it = keep.iter();
            m.retain(|_| it.next().copied().unwrap_or(false));
        }
        let mut it = keep.iter();
        reference_samples.retain(|_| it.next().copied().unwrap_or(false));
        if reference_samples.len() < 3 {
            return Err(Error::Degenerate(format!(
                "only {} reference samples are matched in every shape; use interpolation",
                reference_samples.len()
            )));
        }
    }
    Ok(Landmarks {
        points,
        matched,
        reference,
        reference_samples,
        costs,
        pair_counts,
    })
}

/// Position on a dense, uniformly spaced closed contour at continuous index `t` (mod n).
fn at(contour: &[Point], t: f64) -> Point {
    let n = contour.len();
    let t = t.rem_euclid(n as f64);
    let i = (t.floor() as usize).min(n - 1);
    let f = t - i as f64;
    let p = contour[i];
    let q = contour[(i + 1) % n];
    [p[0] + f * (q[0] - p[0]), p[1] + f * (q[1] - p[1])]
}

/// Carries every sample of the reference `a` to `b` through `m`: matched samples to their
/// partners, the others by arc-length interpolation between the partners of the nearest matched
/// samples before and after them along `a`.
fn transfer(a: &MatchInput, b: &MatchInput, m: &Correspondence) -> (Vec<Point>, Vec<bool>) {
    let l = a.samples.len();
    let (na, nb) = (a.contour.len() as f64, b.contour.len() as f64);
    let mut partner: Vec<Option<usize>> = vec![None; l];
    for &[i, j] in &m.pairs {
        if i < l {
            partner[i] = Some(j);
        }
    }
    let matched: Vec<bool> = partner.iter().map(Option::is_some).collect();
    let anchors: Vec<usize> = (0..l).filter(|&i| partner[i].is_some()).collect();
    let mut points = Vec::with_capacity(l);
    for i in 0..l {
        if let Some(j) = partner[i] {
            points.push(b.contour[b.samples[j]]);
            continue;
        }
        if anchors.is_empty() {
            // Nothing matched: proportional arc length from the start points.
            let t = a.samples[i] as f64 / na * nb;
            points.push(at(&b.contour, t));
            continue;
        }
        // The matched samples before (i0) and after (i1) i, cyclically.
        let pos = anchors.partition_point(|&x| x < i);
        let i1 = anchors[pos % anchors.len()];
        let i0 = anchors[(pos + anchors.len() - 1) % anchors.len()];
        let ta = |k: usize| a.samples[k] as f64;
        let span_a = (ta(i1) - ta(i0)).rem_euclid(na);
        let off_a = (ta(i) - ta(i0)).rem_euclid(na);
        let f = if span_a > 0.0 { off_a / span_a } else { 0.0 };
        let (j0, j1) = (partner[i0].unwrap_or(0), partner[i1].unwrap_or(0));
        let tb0 = b.samples[j0] as f64;
        let mut span_b = (b.samples[j1] as f64 - tb0).rem_euclid(nb);
        if i0 == i1 {
            span_b = nb;
        }
        points.push(at(&b.contour, tb0 + f * span_b));
    }
    (points, matched)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shape::ShapeParams;
    use crate::synthetic;

    fn hands(n: usize) -> Vec<Shape> {
        synthetic::hand_family(n, 3)
            .iter()
            .map(|p| Shape::from_points(p, &ShapeParams::default()).unwrap())
            .collect()
    }

    #[test]
    fn every_shape_gets_all_landmarks_and_reference_is_itself() {
        let shapes = hands(4);
        let lm = landmark(&shapes, &GroupwiseParams::default(), None).unwrap();
        let l = lm.reference_samples.len();
        assert!(l > 10);
        assert!(lm.points.iter().all(|p| p.len() == l));
        let r = lm.reference;
        let c = shapes[r].contour();
        for (p, &i) in lm.points[r].iter().zip(&lm.reference_samples) {
            assert!(crate::geometry::dist(*p, c[i]) < 1e-12);
        }
        // Landmarks lie on their shapes' contours.
        for (k, s) in shapes.iter().enumerate() {
            let c = s.contour();
            for p in &lm.points[k] {
                let d = c
                    .iter()
                    .map(|q| crate::geometry::dist(*p, *q))
                    .fold(f64::INFINITY, f64::min);
                assert!(d < 2.0 * s.perimeter() / c.len() as f64);
            }
        }
        assert_eq!(lm.costs.len(), 16);
        assert!((0..4).all(|i| lm.costs[i * 4 + i] == 0.0));
    }

    #[test]
    fn same_result_on_one_thread_and_many() {
        let shapes = hands(5);
        let params = GroupwiseParams::default();
        let many = landmark(&shapes, &params, None).unwrap();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let one = pool.install(|| landmark(&shapes, &params, None).unwrap());
        assert_eq!(one.reference, many.reference);
        assert_eq!(one.costs, many.costs);
        assert_eq!(one.points, many.points);
    }

    #[test]
    fn drop_keeps_only_common_samples() {
        let shapes = hands(4);
        let params = GroupwiseParams::default().with_unmatched(Unmatched::Drop);
        let lm = landmark(&shapes, &params, None).unwrap();
        assert!(lm.matched.iter().all(|m| m.iter().all(|&x| x)));
        let all = landmark(&shapes, &GroupwiseParams::default(), None).unwrap();
        assert!(lm.reference_samples.len() <= all.reference_samples.len());
    }

    #[test]
    fn progress_counts_every_match_and_cancel_stops() {
        let shapes = hands(3);
        let p = Progress::new();
        landmark(&shapes, &GroupwiseParams::default(), Some(&p)).unwrap();
        assert_eq!(p.get(), (6, 6));
        let q = Progress::new();
        q.cancel();
        let e = landmark(&shapes, &GroupwiseParams::default(), Some(&q)).unwrap_err();
        assert!(matches!(e, Error::Cancelled));
    }

    #[test]
    fn baselines_use_one_count() {
        let shapes = hands(3);
        let params = GroupwiseParams::default()
            .with_matching(MatchParams::default().method(Method::ArcLength))
            .with_samples(Some(40));
        let lm = landmark(&shapes, &params, None).unwrap();
        assert_eq!(lm.reference_samples.len(), 40);
        assert!(lm.matched.iter().all(|m| m.iter().all(|&x| x)));
    }

    #[test]
    fn too_few_shapes_is_an_error() {
        let shapes = hands(1);
        assert!(landmark(&shapes, &GroupwiseParams::default(), None).is_err());
    }
}

#[cfg(test)]
mod density_tests {
    use super::*;
    use crate::shape::ShapeParams;
    use crate::synthetic;

    #[test]
    fn dense_candidates_change_where_landmarks_land() {
        let shapes: Vec<Shape> = synthetic::kidney_family(4, 5)
            .iter()
            .map(|p| Shape::from_points(p, &ShapeParams::default()).unwrap())
            .collect();
        let sparse = landmark(&shapes, &GroupwiseParams::default().with_density(1), None).unwrap();
        let dense = landmark(&shapes, &GroupwiseParams::default().with_density(8), None).unwrap();
        assert_eq!(sparse.reference, dense.reference);
        let moved = sparse
            .points
            .iter()
            .flatten()
            .zip(dense.points.iter().flatten())
            .filter(|(p, q)| crate::geometry::dist(**p, **q) > 1e-9)
            .count();
        eprintln!("moved {moved}");
        assert!(moved > 0);
    }
}
