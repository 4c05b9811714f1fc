//! `medialmark._core.landmark_shapes`: groupwise landmarking with the GIL released, a progress
//! callback called from the calling thread, and Ctrl-C honoured.

use std::sync::Arc;
use std::time::Duration;

use numpy::ndarray::{Array2, Array3};
use numpy::{IntoPyArray, PyArray2, PyArray3};
use pyo3::prelude::*;

use crate::groupwise::{landmark, GroupwiseParams, Landmarks, Progress, Unmatched};
use crate::matching::MatchParams;
use crate::python::errors::to_pyerr;
use crate::python::matching::{parse_method, sc_params};
use crate::python::shape::{count, PyShape};
use crate::shape::Shape;

/// The raw result handed to the Python `Landmarks` dataclass.
type Raw<'py> = (
    Bound<'py, PyArray3<f64>>,
    Bound<'py, PyArray2<bool>>,
    usize,
    Vec<usize>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<i64>>,
);

fn to_arrays<'py>(py: Python<'py>, lm: &Landmarks) -> Raw<'py> {
    let s = lm.points.len();
    let l = lm.reference_samples.len();
    let flat: Vec<f64> = lm
        .points
        .iter()
        .flatten()
        .flat_map(|p| [p[0], p[1]])
        .collect();
    let pts = Array3::from_shape_vec((s, l, 2), flat).unwrap_or_else(|_| Array3::zeros((0, 0, 2)));
    let matched: Vec<bool> = lm.matched.iter().flatten().copied().collect();
    let matched = Array2::from_shape_vec((s, l), matched)
        .unwrap_or_else(|_| Array2::from_elem((0, 0), false));
    let costs =
        Array2::from_shape_vec((s, s), lm.costs.clone()).unwrap_or_else(|_| Array2::zeros((0, 0)));
    let counts: Vec<i64> = lm.pair_counts.iter().map(|&c| c as i64).collect();
    let counts = Array2::from_shape_vec((s, s), counts).unwrap_or_else(|_| Array2::zeros((0, 0)));
    (
        pts.into_pyarray(py),
        matched.into_pyarray(py),
        lm.reference,
        lm.reference_samples.clone(),
        costs.into_pyarray(py),
        counts.into_pyarray(py),
    )
}

/// Groupwise landmarks of a list of shapes; see `medialmark.landmark`.
///
/// `progress(done, total)` is called from this thread about ten times a second while the
/// matches run on rayon's threads without the GIL. A KeyboardInterrupt cancels the run.
#[pyfunction]
#[pyo3(signature = (shapes, *, gamma = 1.0 / 3.0, method = "medial", samples = None, drop_unmatched = false,
    dummy_cost = 0.25, radial_bins = 5, angular_bins = 12, r_inner = 0.125, r_outer = 2.0,
    rotation_invariant = false, density = 4, progress = None))]
#[allow(clippy::too_many_arguments)]
pub fn landmark_shapes<'py>(
    py: Python<'py>,
    shapes: Vec<PyRef<'py, PyShape>>,
    gamma: f64,
    method: &str,
    samples: Option<i64>,
    drop_unmatched: bool,
    dummy_cost: f64,
    radial_bins: i64,
    angular_bins: i64,
    r_inner: f64,
    r_outer: f64,
    rotation_invariant: bool,
    density: i64,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Raw<'py>> {
    let method = parse_method(method)?;
    let samples = samples.map(|v| count("samples", v)).transpose()?;
    let density = count("density", density)?;
    let sc = sc_params(
        count("radial_bins", radial_bins)?,
        count("angular_bins", angular_bins)?,
        r_inner,
        r_outer,
        rotation_invariant,
    );
    let params = GroupwiseParams::default()
        .with_gamma(gamma)
        .with_samples(samples)
        .with_matching(
            MatchParams::default()
                .method(method)
                .shape_context(sc)
                .dummy_cost(dummy_cost),
        )
        .with_unmatched(if drop_unmatched {
            Unmatched::Drop
        } else {
            Unmatched::Interpolate
        })
        .with_density(density);
    // The core takes a slice of Shape: copy the geometry once (cheap next to the matching).
    let owned: Vec<Shape> = shapes.iter().map(|s| Shape::clone(&s.inner)).collect();
    drop(shapes);
    let owned = Arc::new(owned);
    let counter = Arc::new(Progress::new());
    let result = {
        let (shared, progress_handle) = (Arc::clone(&owned), Arc::clone(&counter));
        let worker = std::thread::spawn(move || landmark(&shared, &params, Some(&progress_handle)));
        loop {
            let finished = py.detach(|| {
                let t0 = std::time::Instant::now();
                while t0.elapsed() < Duration::from_millis(100) {
                    if worker.is_finished() {
                        return true;
                    }
                    std::thread::sleep(Duration::from_millis(5));
                }
                worker.is_finished()
            });
            if let Err(e) = py.check_signals() {
                counter.cancel();
                let _ = py.detach(|| worker.join());
                return Err(e);
            }
            if let Some(cb) = &progress {
                let (done, total) = counter.get();
                if let Err(e) = cb.call1((done, total)) {
                    counter.cancel();
                    let _ = py.detach(|| worker.join());
                    return Err(e);
                }
            }
            if finished {
                break;
            }
        }
        py.detach(|| worker.join()).map_err(|_| {
            pyo3::exceptions::PyRuntimeError::new_err("groupwise worker thread panicked")
        })?
    };
    let lm = result.map_err(to_pyerr)?;
    Ok(to_arrays(py, &lm))
}
