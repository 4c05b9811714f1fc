//! The machinery of a groupwise run: rayon in forked children, the Python runner that sends
//! blocks of matches to an executor, and the supervision of the worker thread (progress
//! callback, Ctrl-C).

use std::sync::{Arc, Mutex, OnceLock};
use std::time::Duration;

use numpy::{PyReadonlyArray2, PyReadonlyArray3};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

use crate::runner::{CostBlock, Job, PairCost, Runner, TransferBlock, Transferred};
use crate::Error;
use crate::Progress;

/// The process that loaded this module (set by the module's init).
static HOME_PID: OnceLock<u32> = OnceLock::new();
/// The pool of a forked child process, with that process's id.
static CHILD_POOL: Mutex<Option<(u32, Arc<rayon::ThreadPool>)>> = Mutex::new(None);

/// Records the process that loaded the module; see [`pooled`].
pub(crate) fn init_fork_guard() {
    let _ = HOME_PID.set(std::process::id());
}

/// Runs `f`, which may use rayon, so that it also works in a forked child.
///
/// rayon's global pool does not survive `fork()`: in a forked child — a `ProcessPoolExecutor`
/// worker under the "fork" start method, Linux's default before Python 3.14 — its threads are
/// gone and the first parallel call would wait for them forever. In any process other than the
/// one that loaded the module, `f` therefore runs on a pool built for that process.
pub(crate) fn pooled<T: Send>(f: impl FnOnce() -> T + Send) -> PyResult<T> {
    let pid = std::process::id();
    if HOME_PID.get().is_none_or(|&home| home == pid) {
        return Ok(f());
    }
    let pool = {
        let mut slot = CHILD_POOL
            .lock()
            .map_err(|_| PyRuntimeError::new_err("thread pool lock poisoned"))?;
        match slot.as_ref() {
            Some((p, pool)) if *p == pid => Arc::clone(pool),
            _ => {
                let pool = Arc::new(
                    rayon::ThreadPoolBuilder::new()
                        .build()
                        .map_err(|e| PyRuntimeError::new_err(format!("thread pool: {e}")))?,
                );
                *slot = Some((pid, Arc::clone(&pool)));
                pool
            }
        }
    };
    Ok(pool.install(f))
}

/// What a Python runner gets besides its blocks: progress counting and the cancel flag.
#[pyclass(name = "BlockContext", module = "medialmark._core", frozen)]
pub struct PyBlockContext {
    pub(crate) progress: Arc<Progress>,
}

#[pymethods]
impl PyBlockContext {
    /// Counts `n` more matches as done (shown by the progress bar).
    fn advance(&self, n: usize) {
        self.progress.advance(n);
    }
    /// Whether the run was cancelled (Ctrl-C): the runner should stop and raise.
    fn cancelled(&self) -> bool {
        self.progress.cancelled()
    }
}

/// A [`Runner`] that hands each batch of blocks to a Python callable
/// `runner(kind, blocks, samples, ctx)` and reads back the arrays `match_block` /
/// `transfer_block` returned for them. A Python exception raised by the runner is kept and
/// re-raised as it is.
pub(crate) struct PyRunner {
    pub(crate) callable: Py<PyAny>,
    pub(crate) progress: Arc<Progress>,
    pub(crate) error: Mutex<Option<PyErr>>,
}

impl PyRunner {
    fn fail(&self, err: PyErr) -> Error {
        let msg = err.to_string();
        if let Ok(mut slot) = self.error.lock() {
            slot.get_or_insert(err);
        }
        Error::Runner(msg)
    }

    /// Calls `runner(kind, spec, samples, ctx)` with the GIL and parses each returned block.
    fn run<T, S>(
        &self,
        kind: &str,
        spec: S,
        samples: Option<usize>,
        parse: impl Fn(&Bound<'_, PyAny>) -> PyResult<T>,
    ) -> crate::Result<Vec<T>>
    where
        S: for<'py> IntoPyObject<'py>,
    {
        Python::attach(|py| -> PyResult<Vec<T>> {
            let ctx = PyBlockContext {
                progress: Arc::clone(&self.progress),
            };
            let out = self.callable.bind(py).call1((kind, spec, samples, ctx))?;
            let items: Vec<Bound<'_, PyAny>> = out.extract()?;
            items.iter().map(&parse).collect()
        })
        .map_err(|e| self.fail(e))
    }
}

impl Runner for PyRunner {
    fn costs(&self, job: &Job<'_>, blocks: &[CostBlock]) -> crate::Result<Vec<Vec<PairCost>>> {
        let spec: Vec<(Vec<usize>, Vec<usize>)> = blocks
            .iter()
            .map(|b| (b.rows.clone(), b.cols.clone()))
            .collect();
        self.run("costs", spec, job.params.samples, |item| {
            let (c, n): (PyReadonlyArray2<'_, f64>, PyReadonlyArray2<'_, i64>) = item.extract()?;
            let (c, n) = (c.as_array(), n.as_array());
            Ok(c.iter()
                .zip(n.iter())
                .map(|(&c, &n)| (c, usize::try_from(n).unwrap_or(0)))
                .collect())
        })
    }

    fn transfers(
        &self,
        job: &Job<'_>,
        blocks: &[TransferBlock],
    ) -> crate::Result<Vec<Vec<Transferred>>> {
        let spec: Vec<(usize, Vec<usize>)> = blocks
            .iter()
            .map(|b| (b.reference, b.targets.clone()))
            .collect();
        self.run("transfers", spec, job.params.samples, |item| {
            let (p, m, info): (
                PyReadonlyArray3<'_, f64>,
                PyReadonlyArray2<'_, bool>,
                PyReadonlyArray2<'_, f64>,
            ) = item.extract()?;
            let (p, m, info) = (p.as_array(), m.as_array(), info.as_array());
            if info.nrows() != p.shape()[0] || info.ncols() != 7 {
                return Err(PyValueError::new_err(format!(
                    "transfer info must be ({}, 7), got {:?}",
                    p.shape()[0],
                    info.shape()
                )));
            }
            Ok(p.outer_iter()
                .zip(m.outer_iter())
                .zip(info.outer_iter())
                .map(|((pts, mm), inf)| Transferred {
                    points: pts.outer_iter().map(|r| [r[0], r[1]]).collect(),
                    matched: mm.to_vec(),
                    fallback: inf[0] != 0.0,
                    cost: inf[1],
                    rotation: inf[2],
                    reflected: inf[3] != 0.0,
                    energy: inf[4].is_finite().then_some(inf[4]),
                    pose_margin: (!inf[5].is_nan()).then_some(inf[5]),
                    mirror_margin: (!inf[6].is_nan()).then_some(inf[6]),
                })
                .collect())
        })
    }
}

/// Runs `work` on a worker thread while this thread, holding the GIL only briefly, calls
/// `progress(done, total)` about ten times a second and turns Ctrl-C into a cancel.
pub(crate) fn supervise<T: Send + 'static>(
    py: Python<'_>,
    counter: &Arc<Progress>,
    progress: Option<&Bound<'_, PyAny>>,
    work: impl FnOnce() -> T + Send + 'static,
) -> PyResult<T> {
    let worker = std::thread::spawn(work);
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
        let interrupted = py.check_signals().err().or_else(|| {
            let (done, total) = counter.get();
            progress.and_then(|cb| cb.call1((done, total)).err())
        });
        if let Some(e) = interrupted {
            counter.cancel();
            let _ = py.detach(|| worker.join());
            return Err(e);
        }
        if finished {
            break;
        }
    }
    py.detach(|| worker.join())
        .map_err(|_| PyRuntimeError::new_err("groupwise worker thread panicked"))
}
