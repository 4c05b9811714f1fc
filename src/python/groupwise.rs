//! `medialmark._core.landmark_shapes`: groupwise landmarking with the GIL released, configured
//! by a `GroupwiseConfig` and answered with a `GroupwiseResult`; the blocks of matches are
//! computed either here or by a Python runner (an executor, see `runner`), and `match_block` and
//! `transfer_block` are what such a runner computes on its workers. Also `DEFAULTS`, the core's
//! default of every keyword argument.

use std::sync::{Arc, Mutex};

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::python::convert::{bool_array, count, indices_to_array, points_array};
use crate::python::errors::{guarded, to_pyerr};
use crate::python::matching::{int, parse, sc_params};
use crate::python::runner::{pooled, supervise, PyRunner};
use crate::python::shape::PyShape;
use crate::runner::{self as core, Local};
use crate::MatchParams;
use crate::Shape;
use crate::{landmark_with, GroupwiseParams, Landmarks, Progress, Reference};
use crate::{Error, Point};

/// The keyword arguments a `GroupwiseConfig` was made with (for pickling and `repr`).
#[derive(Clone, Debug, IntoPyObject)]
struct ConfigArgs {
    gamma: f64,
    method: String,
    samples: Option<i64>,
    unmatched: String,
    dummy_cost: f64,
    radial_bins: i64,
    angular_bins: i64,
    r_inner: f64,
    r_outer: f64,
    rotation_invariant: bool,
    pose: String,
    reflection: bool,
    regularization: f64,
    refine: bool,
    pose_candidates: i64,
    consensus: bool,
    density: i64,
    reference: String,
    candidates: i64,
    rounds: i64,
    seed: u64,
    block_size: i64,
}

/// The core's groupwise defaults, for the binding signatures and `DEFAULTS`.
fn defaults() -> GroupwiseParams {
    GroupwiseParams::default()
}

/// `(candidates, rounds, seed)` of the core's default sampled search ([`Reference::SAMPLED`]).
fn sampled() -> (usize, usize, u64) {
    match Reference::SAMPLED {
        Reference::Sampled {
            candidates,
            rounds,
            seed,
        } => (candidates, rounds, seed),
        _ => (1, 1, 0),
    }
}

/// `medialmark._core.CONSENSUS`: the pose consensus's rule (`offset`, degrees: a shape turned
/// more than this from the group's mean rotation; `concentration`: when the rotations' mean
/// resultant length is at least this), which the quality flags' turned test shares, as a
/// read-only mapping.
pub(crate) fn consensus_mapping<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
    let d = PyDict::new(py);
    d.set_item("offset", crate::CONSENSUS_OFFSET_DEGREES)?;
    d.set_item("concentration", crate::CONSENSUS_CONCENTRATION)?;
    py.import("types")?.getattr("MappingProxyType")?.call1((d,))
}

/// `medialmark._core.DEFAULTS`: the default of every keyword argument of `match_shapes` and
/// `GroupwiseConfig` (and so of `medialmark.match` and `medialmark.landmark`), read from the
/// core's `Default` impls, as a read-only mapping.
pub(crate) fn defaults_mapping<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
    let g = defaults();
    let m = &g.matching;
    let sc = &m.shape_context;
    let (candidates, rounds, seed) = sampled();
    let d = PyDict::new(py);
    d.set_item("gamma", g.gamma)?;
    d.set_item("method", m.method.as_str())?;
    d.set_item("samples", g.samples)?;
    d.set_item("unmatched", g.unmatched.as_str())?;
    d.set_item("dummy_cost", m.dummy_cost)?;
    d.set_item("radial_bins", sc.radial_bins)?;
    d.set_item("angular_bins", sc.angular_bins)?;
    d.set_item("r_inner", sc.r_inner)?;
    d.set_item("r_outer", sc.r_outer)?;
    d.set_item("rotation_invariant", sc.rotation_invariant)?;
    d.set_item("pose", m.pose.as_str())?;
    d.set_item("reflection", m.reflection)?;
    d.set_item("density", g.density)?;
    d.set_item("regularization", m.regularization)?;
    d.set_item("refine", m.refine)?;
    d.set_item("pose_candidates", m.pose_candidates)?;
    d.set_item("mirror_check", m.mirror_check)?;
    d.set_item("consensus", g.consensus)?;
    d.set_item("reference", g.reference.as_str())?;
    d.set_item("candidates", candidates)?;
    d.set_item("rounds", rounds)?;
    d.set_item("seed", seed)?;
    d.set_item("block_size", g.block_size)?;
    py.import("types")?.getattr("MappingProxyType")?.call1((d,))
}

/// The parameters of a groupwise run, checked once (see `medialmark.landmark`).
#[pyclass(name = "GroupwiseConfig", module = "medialmark._core", frozen)]
pub struct PyConfig {
    params: GroupwiseParams,
    args: ConfigArgs,
}

#[pymethods]
impl PyConfig {
    #[new]
    #[pyo3(signature = (*, gamma = defaults().gamma, method = defaults().matching.method.as_str(),
        samples = None, unmatched = defaults().unmatched.as_str(),
        dummy_cost = defaults().matching.dummy_cost,
        radial_bins = int(defaults().matching.shape_context.radial_bins),
        angular_bins = int(defaults().matching.shape_context.angular_bins),
        r_inner = defaults().matching.shape_context.r_inner,
        r_outer = defaults().matching.shape_context.r_outer,
        rotation_invariant = defaults().matching.shape_context.rotation_invariant,
        pose = defaults().matching.pose.as_str(), reflection = defaults().matching.reflection,
        regularization = defaults().matching.regularization, refine = defaults().matching.refine,
        pose_candidates = int(defaults().matching.pose_candidates),
        consensus = defaults().consensus, density = int(defaults().density),
        reference = defaults().reference.as_str(), candidates = int(sampled().0),
        rounds = int(sampled().1), seed = sampled().2, block_size = int(defaults().block_size)))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        gamma: f64,
        method: &str,
        samples: Option<i64>,
        unmatched: &str,
        dummy_cost: f64,
        radial_bins: i64,
        angular_bins: i64,
        r_inner: f64,
        r_outer: f64,
        rotation_invariant: bool,
        pose: &str,
        reflection: bool,
        regularization: f64,
        refine: bool,
        pose_candidates: i64,
        consensus: bool,
        density: i64,
        reference: &str,
        candidates: i64,
        rounds: i64,
        seed: u64,
        block_size: i64,
    ) -> PyResult<PyConfig> {
        let args = ConfigArgs {
            gamma,
            method: method.to_owned(),
            samples,
            unmatched: unmatched.to_owned(),
            dummy_cost,
            radial_bins,
            angular_bins,
            r_inner,
            r_outer,
            rotation_invariant,
            pose: pose.to_owned(),
            reflection,
            regularization,
            refine,
            pose_candidates,
            consensus,
            density,
            reference: reference.to_owned(),
            candidates,
            rounds,
            seed,
            block_size,
        };
        let sc = sc_params(
            count("radial_bins", radial_bins)?,
            count("angular_bins", angular_bins)?,
            r_inner,
            r_outer,
            rotation_invariant,
        );
        // The flat keywords of the sampled search become the fields of its variant.
        let reference = match parse(reference)? {
            Reference::Sampled { .. } => Reference::Sampled {
                candidates: count("candidates", candidates)?,
                rounds: count("rounds", rounds)?,
                seed,
            },
            other => other,
        };
        let params = GroupwiseParams::default()
            .with_gamma(gamma)
            .with_samples(samples.map(|v| count("samples", v)).transpose()?)
            .with_matching(
                MatchParams::default()
                    .with_method(parse(method)?)
                    .with_shape_context(sc)
                    .with_dummy_cost(dummy_cost)
                    .with_pose(parse(pose)?)
                    .with_reflection(reflection)
                    .with_regularization(regularization)
                    .with_refine(refine)
                    .with_pose_candidates(count("pose_candidates", pose_candidates)?),
            )
            .with_unmatched(parse(unmatched)?)
            .with_density(count("density", density)?)
            .with_consensus(consensus)
            .with_reference(reference)
            .with_block_size(count("block_size", block_size)?);
        params.validate().map_err(to_pyerr)?;
        Ok(PyConfig { params, args })
    }

    /// Pickle support: rebuilt from its keyword arguments.
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, pyo3::types::PyTuple>)> {
        let cls = py.import("medialmark._core")?.getattr("GroupwiseConfig")?;
        let kwargs = self.args.clone().into_pyobject(py)?;
        let partial = py
            .import("functools")?
            .getattr("partial")?
            .call((cls,), Some(&kwargs))?;
        Ok((partial, pyo3::types::PyTuple::empty(py)))
    }

    fn __repr__(&self) -> String {
        format!("GroupwiseConfig({:?})", self.args)
    }
}

impl PyConfig {
    /// The parameters with the baselines' sample count fixed by the run.
    fn resolved(&self, samples: Option<i64>) -> PyResult<GroupwiseParams> {
        let mut p = self.params.clone();
        if let Some(n) = samples {
            p.samples = Some(count("samples", n)?);
        }
        Ok(p)
    }
}

/// `match_block`'s result: costs and pair counts, (rows, cols).
type BlockCosts<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<i64>>);
/// `transfer_block`'s result: landmarks (T, L, 2), whether each was matched (T, L), and per
/// target `(fallback, mean cost, rotation, reflected, elastic energy, pose margin, mirror
/// margin)` as floats (T, 7), NaN where there is none.
type BlockTransfers<'py> = (
    Bound<'py, PyArray3<f64>>,
    Bound<'py, PyArray2<bool>>,
    Bound<'py, PyArray2<f64>>,
);

/// The result of `landmark_shapes`, which `medialmark.landmark` wraps in its `Landmarks`: the
/// core's `Landmarks`, its fields as numpy arrays.
#[pyclass(name = "GroupwiseResult", module = "medialmark._core", frozen)]
pub struct PyGroupwiseResult {
    lm: Landmarks,
}

impl PyGroupwiseResult {
    /// `(S, L, C)`: shapes, landmarks per shape, cost rows.
    fn sizes(&self) -> (usize, usize, usize) {
        let lm = &self.lm;
        (
            lm.points.len(),
            lm.reference_samples.len(),
            lm.cost_rows.len(),
        )
    }
}

#[pymethods]
impl PyGroupwiseResult {
    /// Landmark positions, (S, L, 2).
    #[getter]
    fn points<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        points_array(py, &self.lm.points, self.sizes().1)
    }
    /// Whether each landmark came from a match (else interpolated), (S, L) bool.
    #[getter]
    fn matched<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<bool>> {
        bool_array(py, &self.lm.matched, self.sizes().1)
    }
    /// Index of the reference shape.
    #[getter]
    fn reference(&self) -> usize {
        self.lm.reference
    }
    /// The reference's contour indices that the landmarks are, (L,) int64.
    #[getter]
    fn reference_samples<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        indices_to_array(py, &self.lm.reference_samples)
    }
    /// The shapes whose cost rows were computed, increasing, (C,) int64.
    #[getter]
    fn cost_rows<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        indices_to_array(py, &self.lm.cost_rows)
    }
    /// Total match costs, (C, S): `costs[c, j]` of `match(cost_rows[c], j)`.
    #[getter]
    fn costs<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let (s, _, c) = self.sizes();
        Array2::from_shape_vec((c, s), self.lm.costs.clone())
            .unwrap_or_else(|_| Array2::zeros((0, 0)))
            .into_pyarray(py)
    }
    /// Corresponding pairs of each of those matches, (C, S) int64.
    #[getter]
    fn pair_counts<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i64>> {
        let (s, _, c) = self.sizes();
        let counts: Vec<i64> = self.lm.pair_counts.iter().map(|&c| c as i64).collect();
        Array2::from_shape_vec((c, s), counts)
            .unwrap_or_else(|_| Array2::zeros((0, 0)))
            .into_pyarray(py)
    }
    /// Per shape: whether its transfer match used the whole-contour fallback, (S,) bool.
    #[getter]
    fn fallback<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        self.lm.fallback.clone().into_pyarray(py)
    }
    /// Per shape: mean χ² per pair of the reference → shape match, (S,).
    #[getter]
    fn transfer_costs<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.lm.transfer_costs.clone().into_pyarray(py)
    }
    /// Per shape: the rotation (radians) that brought it into the reference's frame, (S,).
    #[getter]
    fn rotations<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.lm.rotations.clone().into_pyarray(py)
    }
    /// Per shape: whether its mirror image matched, (S,) bool.
    #[getter]
    fn reflected<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        self.lm.reflected.clone().into_pyarray(py)
    }
    /// Per shape: how sure the pose of its transfer match is (`Correspondence.pose_margin`),
    /// (S,); NaN on the reference, a shape re-matched at the group's pose, or without one.
    #[getter]
    fn pose_margins<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        nan_where_none(&self.lm.pose_margins).into_pyarray(py)
    }
    /// Per shape: the elastic energy of its transfer match (`Correspondence.energy`), (S,); NaN
    /// on the reference and where the match has none.
    #[getter]
    fn energies<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        nan_where_none(&self.lm.energies).into_pyarray(py)
    }
    /// Per shape: how its mirror image fits the reference (`Correspondence.mirror_margin` of
    /// its transfer match, the mirror check), (S,); NaN on the reference, with `reflection` or
    /// a fixed pose, and where there is none.
    #[getter]
    fn mirror_margins<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        nan_where_none(&self.lm.mirror_margins).into_pyarray(py)
    }
    /// Per shape the pose consensus re-matched near the group's rotation: that match's energy
    /// over its free match's, (S,); NaN for the shapes it did not try.
    #[getter]
    fn consensus_ratios<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        nan_where_none(&self.lm.consensus_ratios).into_pyarray(py)
    }
    fn __repr__(&self) -> String {
        let (s, l, c) = self.sizes();
        format!(
            "GroupwiseResult({s} shapes × {l} landmarks, reference {}, {c} cost rows)",
            self.lm.reference
        )
    }
}

/// Per-shape optional values as floats, NaN where a shape has none (numpy's missing value).
fn nan_where_none(values: &[Option<f64>]) -> Vec<f64> {
    values.iter().map(|x| x.unwrap_or(f64::NAN)).collect()
}

/// Groupwise landmarks of a list of shapes; see `medialmark.landmark`.
///
/// `progress(done, total)` is called from this thread about ten times a second while the
/// matches run without the GIL. A KeyboardInterrupt cancels the run. With `runner`, the blocks
/// of matches go to `runner(kind, blocks, samples, ctx)` instead of this process's threads.
#[pyfunction]
#[pyo3(signature = (shapes, config, *, runner = None, progress = None))]
pub fn landmark_shapes<'py>(
    py: Python<'py>,
    shapes: Vec<PyRef<'py, PyShape>>,
    config: &PyConfig,
    runner: Option<Bound<'py, PyAny>>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<PyGroupwiseResult> {
    let params = config.params.clone();
    // The core takes a slice of Shape; cloning one shares its geometry (an Arc), no copy.
    let owned: Arc<Vec<Shape>> = Arc::new(shapes.iter().map(|s| Shape::clone(&s.inner)).collect());
    drop(shapes);
    let counter = Arc::new(Progress::new());
    let py_runner = runner.map(|r| {
        Arc::new(PyRunner {
            callable: r.unbind(),
            progress: Arc::clone(&counter),
            error: Mutex::new(None),
        })
    });
    let result = {
        let (shared, handle, remote) =
            (Arc::clone(&owned), Arc::clone(&counter), py_runner.clone());
        supervise(py, &counter, progress.as_ref(), move || {
            pooled(|| match &remote {
                Some(r) => landmark_with(&shared, &params, Some(&handle), r.as_ref()),
                None => landmark_with(&shared, &params, Some(&handle), &Local),
            })
        })??
    };
    let kept = py_runner.and_then(|r| r.error.lock().ok().and_then(|mut e| e.take()));
    match result {
        Ok(lm) => Ok(PyGroupwiseResult { lm }),
        Err(Error::Runner(_)) if kept.is_some() => {
            Err(kept.unwrap_or_else(|| pyo3::exceptions::PyRuntimeError::new_err("runner failed")))
        }
        Err(e) => Err(to_pyerr(e)),
    }
}

fn indexed<'a>(
    shapes: &'a [PyRef<'_, PyShape>],
    ids: &[usize],
    what: &str,
) -> PyResult<Vec<(usize, &'a Shape)>> {
    if shapes.len() != ids.len() {
        return Err(PyValueError::new_err(format!(
            "{} {what} shapes but {} indices",
            shapes.len(),
            ids.len()
        )));
    }
    Ok(ids
        .iter()
        .zip(shapes)
        .map(|(&i, s)| (i, s.inner.as_ref()))
        .collect())
}

/// One block of matches, computed here on all threads with the GIL released: `costs[a, b]` and
/// `pairs[a, b]` of `match(rows[a], cols[b])` (0 where the indices are equal). `row_shapes` and
/// `col_shapes` are the shapes with those indices in the run.
#[pyfunction]
pub fn match_block<'py>(
    py: Python<'py>,
    config: &PyConfig,
    samples: Option<i64>,
    row_shapes: Vec<PyRef<'py, PyShape>>,
    rows: Vec<usize>,
    col_shapes: Vec<PyRef<'py, PyShape>>,
    cols: Vec<usize>,
) -> PyResult<BlockCosts<'py>> {
    let params = config.resolved(samples)?;
    let r = indexed(&row_shapes, &rows, "row")?;
    let c = indexed(&col_shapes, &cols, "column")?;
    let res =
        guarded(py, || pooled(|| core::cost_block(&r, &c, &params, None)))??.map_err(to_pyerr)?;
    let costs: Vec<f64> = res.iter().map(|x| x.0).collect();
    let counts: Vec<i64> = res.iter().map(|x| x.1 as i64).collect();
    let shape = (rows.len(), cols.len());
    let costs =
        Array2::from_shape_vec(shape, costs).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let counts =
        Array2::from_shape_vec(shape, counts).map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok((costs.into_pyarray(py), counts.into_pyarray(py)))
}

/// One block of final transfers, computed here on all threads with the GIL released: the
/// reference's landmarks on each target, `(points (T, L, 2), matched (T, L))`.
#[pyfunction]
pub fn transfer_block<'py>(
    py: Python<'py>,
    config: &PyConfig,
    samples: Option<i64>,
    reference_shape: PyRef<'py, PyShape>,
    reference: usize,
    target_shapes: Vec<PyRef<'py, PyShape>>,
    targets: Vec<usize>,
) -> PyResult<BlockTransfers<'py>> {
    let params = config.resolved(samples)?;
    let t = indexed(&target_shapes, &targets, "target")?;
    let r = (reference, reference_shape.inner.as_ref());
    let res = guarded(py, || pooled(|| core::transfer_block(r, &t, &params, None)))??
        .map_err(to_pyerr)?;
    let l = res.first().map_or(0, |x| x.points.len());
    let info: Vec<f64> = res
        .iter()
        .flat_map(|t| {
            [
                f64::from(u8::from(t.fallback)),
                t.cost,
                t.rotation,
                f64::from(u8::from(t.reflected)),
                t.energy.unwrap_or(f64::NAN),
                t.pose_margin.unwrap_or(f64::NAN),
                t.mirror_margin.unwrap_or(f64::NAN),
            ]
        })
        .collect();
    let info = Array2::from_shape_vec((res.len(), 7), info)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let (pts, matched): (Vec<Vec<Point>>, Vec<Vec<bool>>) =
        res.into_iter().map(|t| (t.points, t.matched)).unzip();
    Ok((
        points_array(py, &pts, l),
        bool_array(py, &matched, l),
        info.into_pyarray(py),
    ))
}
