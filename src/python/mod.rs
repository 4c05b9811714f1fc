//! The Python extension `medialmark._core` (compiled only with the `python` feature).
//!
//! Conversions follow four steps: accept array-likes, validate at once, run the core with the GIL
//! released (`py.detach`), move results out with `into_pyarray`.

mod convert;
mod errors;
mod groupwise;
mod matching;
mod runner;
mod shape;
mod synthetic;

use pyo3::prelude::*;

/// The native core of medialmark. Import `medialmark`, not this module.
#[pymodule]
mod _core {
    use super::*;

    #[pymodule_export]
    use super::errors::{InfeasibleError, MedialmarkError};
    #[pymodule_export]
    use super::groupwise::{
        landmark_shapes, match_block, transfer_block, PyConfig, PyGroupwiseResult,
    };
    #[pymodule_export]
    use super::matching::{
        chi2_cost, linear_assignment, match_shapes, shape_context, PyCorrespondence,
    };
    #[pymodule_export]
    use super::runner::PyBlockContext;
    #[pymodule_export]
    use super::shape::{_shape_from_state, PyMedialAxis, PyShape};
    #[pymodule_export]
    use super::synthetic::{rasterize, synthetic_hands, synthetic_kidneys};

    #[pymodule_init]
    fn init(m: &Bound<'_, PyModule>) -> PyResult<()> {
        m.add("__version__", env!("CARGO_PKG_VERSION"))?;
        m.add("DEFAULTS", super::groupwise::defaults_mapping(m.py())?)?;
        m.add("CONSENSUS", super::groupwise::consensus_mapping(m.py())?)?;
        // InvalidInputError, DegenerateShapeError, ImageReadError: built at run time (two bases).
        super::errors::add_dynamic(m)?;
        super::runner::init_fork_guard();
        Ok(())
    }
}
