//! `medialmark._core.match_shapes`, `Correspondence`, and the assignment / descriptor primitives.

use std::sync::Arc;

use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::lapjv;
use crate::python::convert::{
    count, matrix, matrix_from_any, pairs_to_array, points_from_any, points_to_array,
    vector_from_any,
};
use crate::python::errors::{guarded, invalid_input, to_pyerr};
use crate::python::shape::PyShape;
use crate::Error;
use crate::{chi2, shape_contexts, ShapeContextParams, ShapeContexts};
use crate::{
    match_shapes as core_match, Correspondence, MatchInput, MatchParams, DEFAULT_DENSITY,
    DEFAULT_GAMMA,
};

/// One of the core's named choices (`Method`, `Pose`, `Reference`, `Unmatched`) from its name;
/// the core's error (an `InvalidInputError` naming the parameter) otherwise.
pub(crate) fn parse<T: std::str::FromStr<Err = Error>>(name: &str) -> PyResult<T> {
    name.parse().map_err(to_pyerr)
}

/// The core's matching defaults, for the binding signatures and `DEFAULTS`.
pub(crate) fn match_defaults() -> MatchParams {
    MatchParams::default()
}

/// A count default as the Python integer it is shown as.
pub(crate) fn int(v: usize) -> i64 {
    i64::try_from(v).unwrap_or(i64::MAX)
}

pub(crate) fn sc_params(
    radial_bins: usize,
    angular_bins: usize,
    r_inner: f64,
    r_outer: f64,
    rotation_invariant: bool,
) -> ShapeContextParams {
    ShapeContextParams::default()
        .with_radial_bins(radial_bins)
        .with_angular_bins(angular_bins)
        .with_r_inner(r_inner)
        .with_r_outer(r_outer)
        .with_rotation_invariant(rotation_invariant)
}

fn contexts<'py>(py: Python<'py>, sc: &ShapeContexts) -> Bound<'py, PyArray2<f64>> {
    matrix(py, sc.as_slice(), sc.len(), sc.bins())
}

/// A correspondence between the samples of two shapes.
#[pyclass(name = "Correspondence", module = "medialmark", frozen)]
pub struct PyCorrespondence {
    a: Arc<MatchInput>,
    b: Arc<MatchInput>,
    m: Correspondence,
    /// How it was made, for pickling: the two shapes and the keyword arguments of
    /// `match_shapes`. Unpickling recomputes the match (deterministic, so the copy is exact).
    recipe: (PyShape, PyShape, Recipe),
}

/// The keyword arguments of `match_shapes` a correspondence was made with.
#[derive(Clone, Debug, IntoPyObject)]
struct Recipe {
    gamma: f64,
    method: String,
    samples: Option<i64>,
    dummy_cost: f64,
    radial_bins: i64,
    angular_bins: i64,
    r_inner: f64,
    r_outer: f64,
    rotation_invariant: bool,
    pose: String,
    reflection: bool,
    density: i64,
    regularization: f64,
    refine: bool,
    pose_candidates: i64,
    mirror_check: bool,
}

impl PyCorrespondence {
    fn pos(input: &MatchInput, sample: usize) -> [f64; 2] {
        input.contour[input.samples[sample]]
    }
}

#[pymethods]
impl PyCorrespondence {
    /// Pickle support: the two shapes and the parameters; unpickling recomputes the match,
    /// which gives back this correspondence exactly.
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, (PyShape, PyShape))> {
        let (a, b, recipe) = &self.recipe;
        let f = py.import("medialmark._core")?.getattr("match_shapes")?;
        let kwargs = recipe.clone().into_pyobject(py)?;
        let partial = py
            .import("functools")?
            .getattr("partial")?
            .call((f,), Some(&kwargs))?;
        Ok((partial, (a.share(), b.share())))
    }

    /// The method: 'medial', 'xie_heng', 'shape_context' or 'arclength'.
    #[getter]
    fn method(&self) -> &'static str {
        self.m.method.as_str()
    }
    /// Rotation (radians, counter-clockwise in x, y) applied to `b` (after mirroring it when
    /// `reflected`) to bring it into `a`'s frame; 0.0 with `pose="fixed"`.
    #[getter]
    fn rotation(&self) -> f64 {
        self.m.rotation
    }
    /// True when the mirror image of `b` matched (only with `reflection=True`).
    #[getter]
    fn reflected(&self) -> bool {
        self.m.reflected
    }
    /// How sure the pose is: the least elastic energy of a pose candidate at least 60° from the
    /// chosen one (or mirrored) over the chosen one's; near 1 means a clearly different pose fits
    /// about as well (the pose may be wrong), below 1 that the finer tie-break between two close
    /// poses chose this one. None with `pose="fixed"`, `pose_candidates=1`, or no such
    /// candidate.
    #[getter]
    fn pose_margin(&self) -> Option<f64> {
        self.m.pose_margin
    }
    /// With `mirror_check=True`: the elastic energy of `b`'s best mirrored pose (screened, never
    /// chosen) over the chosen pose's; well below 1, `b`'s mirror image fits `a` far better
    /// than `b` does (a left shape matched to a right one: try `reflection=True`). None without
    /// the check, with `reflection=True`, `pose="fixed"` or `pose_candidates=1`.
    #[getter]
    fn mirror_margin(&self) -> Option<f64> {
        self.m.mirror_margin
    }
    /// The elastic energy of this correspondence (the square-root-velocity distance of the two
    /// outlines registered near it, perimeters scaled to 1; 0 for equal outlines), which ranked
    /// the pose candidates; with `pose="fixed"` the same energy, from the elastic refinement.
    /// Lower means the outlines agree better. None where it is undefined or not computed
    /// (`refine=False` with `pose="fixed"`, methods other than "medial").
    #[getter]
    fn energy(&self) -> Option<f64> {
        self.m.energy
    }
    /// Positions on `a` of the corresponding pairs, (k, 2), in curve order of `a`.
    #[getter]
    fn points_a<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let p: Vec<[f64; 2]> = self
            .m
            .pairs
            .iter()
            .map(|q| Self::pos(&self.a, q[0]))
            .collect();
        points_to_array(py, &p)
    }
    /// Positions on `b` of the corresponding pairs, (k, 2): at `positions_b` (between `b`'s
    /// samples where the refinement of `method="medial"` put them there).
    #[getter]
    fn points_b<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let p: Vec<[f64; 2]> = self
            .m
            .positions_b
            .iter()
            .map(|&t| crate::point_at(&self.b.contour, t))
            .collect();
        points_to_array(py, &p)
    }
    /// Continuous contour parameters on `b` of the pairs' partners, (k,) float64: `k + f` is `f`
    /// of the way from contour point `k` to `k + 1`.
    #[getter]
    fn positions_b<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.m.positions_b.clone().into_pyarray(py)
    }
    /// Contour indices on `a` of the pairs, (k,) int64.
    #[getter]
    fn indices_a<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let v: Vec<i64> = self
            .m
            .pairs
            .iter()
            .map(|q| self.a.samples[q[0]] as i64)
            .collect();
        v.into_pyarray(py)
    }
    /// Contour indices on `b` of the pairs, (k,) int64.
    #[getter]
    fn indices_b<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let v: Vec<i64> = self
            .m
            .pairs
            .iter()
            .map(|q| self.b.samples[q[1]] as i64)
            .collect();
        v.into_pyarray(py)
    }
    /// Sample index pairs (i into `samples_a`, j into `samples_b`), (k, 2) int64.
    #[getter]
    fn pairs<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i64>> {
        pairs_to_array(py, &self.m.pairs)
    }
    /// All samples of `a` (contour indices), matched or not.
    #[getter]
    fn samples_a<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        self.a
            .samples
            .iter()
            .map(|&i| i as i64)
            .collect::<Vec<_>>()
            .into_pyarray(py)
    }
    /// All samples of `b` (contour indices), matched or not.
    #[getter]
    fn samples_b<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        self.b
            .samples
            .iter()
            .map(|&i| i as i64)
            .collect::<Vec<_>>()
            .into_pyarray(py)
    }
    /// χ² cost of each pair, (k,).
    #[getter]
    fn pair_costs<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.m.pair_costs.clone().into_pyarray(py)
    }
    /// Total cost: the sum of `pair_costs`.
    #[getter]
    fn cost(&self) -> f64 {
        self.m.cost
    }
    /// Shape-context histograms of the samples of `a`, (n_a, bins).
    #[getter]
    fn histograms_a<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        contexts(py, &self.a.descriptors)
    }
    /// Shape-context histograms of the samples of `b`, (n_b, bins).
    #[getter]
    fn histograms_b<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        contexts(py, &self.b.descriptors)
    }
    /// Ending positions of `a`, (e_a, 2).
    #[getter]
    fn endings_a<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        points_to_array(py, &self.a.endings)
    }
    /// Ending positions of `b`, (e_b, 2).
    #[getter]
    fn endings_b<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        points_to_array(py, &self.b.endings)
    }
    /// χ² cost matrix of the ending descriptors, (e_a, e_b) (medial method only).
    #[getter]
    fn ending_cost<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let (ea, eb) = (self.a.endings.len(), self.b.endings.len());
        if self.m.ending_cost.len() == ea * eb {
            matrix(py, &self.m.ending_cost, ea, eb)
        } else {
            matrix(py, &[], 0, 0)
        }
    }
    /// Ending pairs chosen by the assignment (before the order check), (p, 2).
    #[getter]
    fn ending_assignment<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i64>> {
        pairs_to_array(py, &self.m.ending_assignment)
    }
    /// Ending pairs kept after the order check, (q, 2).
    #[getter]
    fn ending_matches<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i64>> {
        pairs_to_array(py, &self.m.ending_matches)
    }
    /// Kept anchors (tangent correspondences) as sample index pairs, (r, 2).
    #[getter]
    fn anchors<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i64>> {
        let p: Vec<[usize; 2]> = self.m.anchors.iter().map(|x| [x.a, x.b]).collect();
        pairs_to_array(py, &p)
    }
    /// Corresponding segments: (s, 2, 2) int64, `[[a_start, a_end], [b_start, b_end]]` in
    /// sample positions; each runs forward (cyclically) from start to end.
    #[getter]
    fn segments<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray3<i64>> {
        let flat: Vec<i64> = self
            .m
            .segments
            .iter()
            .flat_map(|s| [s.a[0] as i64, s.a[1] as i64, s.b[0] as i64, s.b[1] as i64])
            .collect();
        numpy::ndarray::Array3::from_shape_vec((self.m.segments.len(), 2, 2), flat)
            .unwrap_or_else(|_| numpy::ndarray::Array3::zeros((0, 2, 2)))
            .into_pyarray(py)
    }
    /// For each pair, the segment it belongs to (its DP path), (k,) int64; -1 for the baselines.
    #[getter]
    fn pair_segments<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        self.m
            .pair_segments()
            .into_iter()
            .map(|k| k.map_or(-1, |k| k as i64))
            .collect::<Vec<_>>()
            .into_pyarray(py)
    }
    /// True when the medial method found no usable ending match and matched the whole contour.
    #[getter]
    fn fallback(&self) -> bool {
        self.m.fallback
    }
    fn __len__(&self) -> usize {
        self.m.pairs.len()
    }
    fn __repr__(&self) -> String {
        format!(
            "Correspondence(method={:?}, pairs={}, cost={:.1}, ending_matches={}, segments={})",
            self.method(),
            self.m.pairs.len(),
            self.m.cost,
            self.m.ending_matches.len(),
            self.m.segments.len()
        )
    }
}

/// Matches two shapes (see `medialmark.match`).
#[pyfunction]
#[pyo3(signature = (a, b, *, gamma = DEFAULT_GAMMA, method = match_defaults().method.as_str(),
    samples = None, dummy_cost = match_defaults().dummy_cost,
    radial_bins = int(match_defaults().shape_context.radial_bins),
    angular_bins = int(match_defaults().shape_context.angular_bins),
    r_inner = match_defaults().shape_context.r_inner, r_outer = match_defaults().shape_context.r_outer,
    rotation_invariant = match_defaults().shape_context.rotation_invariant,
    pose = match_defaults().pose.as_str(), reflection = match_defaults().reflection,
    density = int(DEFAULT_DENSITY), regularization = match_defaults().regularization,
    refine = match_defaults().refine, pose_candidates = int(match_defaults().pose_candidates),
    mirror_check = match_defaults().mirror_check))]
#[allow(clippy::too_many_arguments)]
pub fn match_shapes(
    py: Python<'_>,
    a: &PyShape,
    b: &PyShape,
    gamma: f64,
    method: &str,
    samples: Option<i64>,
    dummy_cost: f64,
    radial_bins: i64,
    angular_bins: i64,
    r_inner: f64,
    r_outer: f64,
    rotation_invariant: bool,
    pose: &str,
    reflection: bool,
    density: i64,
    regularization: f64,
    refine: bool,
    pose_candidates: i64,
    mirror_check: bool,
) -> PyResult<PyCorrespondence> {
    let recipe = Recipe {
        gamma,
        method: method.to_owned(),
        samples,
        dummy_cost,
        radial_bins,
        angular_bins,
        r_inner,
        r_outer,
        rotation_invariant,
        pose: pose.to_owned(),
        reflection,
        density,
        regularization,
        refine,
        pose_candidates,
        mirror_check,
    };
    let method = parse(method)?;
    let samples = samples.map(|v| count("samples", v)).transpose()?;
    let density = count("density", density)?;
    let sc = sc_params(
        count("radial_bins", radial_bins)?,
        count("angular_bins", angular_bins)?,
        r_inner,
        r_outer,
        rotation_invariant,
    );
    let params = MatchParams::default()
        .with_method(method)
        .with_shape_context(sc)
        .with_dummy_cost(dummy_cost)
        .with_pose(parse(pose)?)
        .with_reflection(reflection)
        .with_regularization(regularization)
        .with_refine(refine)
        .with_pose_candidates(count("pose_candidates", pose_candidates)?)
        .with_mirror_check(mirror_check);
    let (sa, sb) = (Arc::clone(&a.inner), Arc::clone(&b.inner));
    let (ia, ib, m) = guarded(py, || {
        core_match(&sa, &sb, gamma, samples, density, &params)
    })?
    .map_err(to_pyerr)?;
    Ok(PyCorrespondence {
        a: Arc::new(ia),
        b: Arc::new(ib),
        m,
        recipe: (a.share(), b.share(), recipe),
    })
}

/// `(rows, cols, total)` of an assignment, as numpy arrays.
type AssignmentArrays<'py> = (Bound<'py, PyArray1<i64>>, Bound<'py, PyArray1<i64>>, f64);

/// Optimal linear assignment (Jonker–Volgenant) of a dense cost matrix: `(rows, cols, total)`.
#[pyfunction]
pub fn linear_assignment<'py>(
    py: Python<'py>,
    cost: &Bound<'py, PyAny>,
) -> PyResult<AssignmentArrays<'py>> {
    let (r, c, data) = matrix_from_any(py, cost, "cost")?;
    let a = guarded(py, || lapjv(&data, r, c))?.map_err(to_pyerr)?;
    let p = a.pairs();
    let rows: Vec<i64> = p.iter().map(|q| q[0] as i64).collect();
    let cols: Vec<i64> = p.iter().map(|q| q[1] as i64).collect();
    Ok((rows.into_pyarray(py), cols.into_pyarray(py), a.total))
}

/// Shape contexts of `queries` relative to `points`, (q, radial_bins * angular_bins).
#[pyfunction]
#[pyo3(signature = (points, queries = None, query_angles = None, *,
    radial_bins = int(match_defaults().shape_context.radial_bins),
    angular_bins = int(match_defaults().shape_context.angular_bins),
    r_inner = match_defaults().shape_context.r_inner, r_outer = match_defaults().shape_context.r_outer,
    rotation_invariant = match_defaults().shape_context.rotation_invariant))]
#[allow(clippy::too_many_arguments)]
pub fn shape_context<'py>(
    py: Python<'py>,
    points: &Bound<'py, PyAny>,
    queries: Option<&Bound<'py, PyAny>>,
    query_angles: Option<&Bound<'py, PyAny>>,
    radial_bins: i64,
    angular_bins: i64,
    r_inner: f64,
    r_outer: f64,
    rotation_invariant: bool,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let pts = points_from_any(py, points, "points")?;
    let q = match queries {
        Some(q) => points_from_any(py, q, "queries")?,
        None => pts.clone(),
    };
    let angles = query_angles
        .map(|a| vector_from_any(py, a, "query_angles"))
        .transpose()?;
    let params = sc_params(
        count("radial_bins", radial_bins)?,
        count("angular_bins", angular_bins)?,
        r_inner,
        r_outer,
        rotation_invariant,
    );
    let sc =
        guarded(py, || shape_contexts(&pts, &q, angles.as_deref(), &params))?.map_err(to_pyerr)?;
    Ok(contexts(py, &sc))
}

/// Refuses a histogram value that is not a finite non-negative number: χ² skips the bins whose
/// two values sum to 0 or less, so a negative or NaN bin would quietly give a cost of 0.
fn check_histograms(what: &str, data: &[f64], bins: usize) -> PyResult<()> {
    if let Some(k) = data.iter().position(|v| !(v.is_finite() && *v >= 0.0)) {
        let (row, bin) = (k / bins.max(1), k % bins.max(1));
        return Err(invalid_input(format!(
            "{what}: histogram {row}, bin {bin} is {}; histograms must hold finite, \
             non-negative values",
            data[k]
        )));
    }
    Ok(())
}

/// χ² cost matrix between two sets of histograms (rows), (n_a, n_b).
#[pyfunction]
pub fn chi2_cost<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (na, ka, da) = matrix_from_any(py, a, "a")?;
    let (nb, kb, db) = matrix_from_any(py, b, "b")?;
    if ka != kb {
        return Err(invalid_input(format!(
            "histograms must have the same number of bins, got {ka} and {kb}"
        )));
    }
    check_histograms("a", &da, ka)?;
    check_histograms("b", &db, kb)?;
    let m: Vec<f64> = if ka == 0 {
        vec![0.0; na * nb]
    } else {
        da.chunks_exact(ka)
            .flat_map(|x| db.chunks_exact(kb).map(move |y| chi2(x, y)))
            .collect()
    };
    Ok(matrix(py, &m, na, nb))
}
