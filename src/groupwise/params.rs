//! The parameters of groupwise landmarking: [`GroupwiseParams`].

use super::{Reference, Unmatched};
use crate::error::{Error, Result};
use crate::matching::{MatchParams, DEFAULT_DENSITY, DEFAULT_GAMMA};

/// Parameters of [`landmark`](super::landmark).
#[non_exhaustive]
#[derive(Clone, Debug)]
pub struct GroupwiseParams {
    /// γ of the γ-samples ([`Method::Medial`](crate::matching::Method::Medial)); default 1/3.
    pub gamma: f64,
    /// Sample count of the baselines; `None`: the median γ-sample count of the shapes.
    pub samples: Option<usize>,
    /// Matching parameters (method, shape contexts, dummy cost).
    pub matching: MatchParams,
    /// Handling of reference samples without a partner.
    pub unmatched: Unmatched,
    /// Candidate points per landmark offered on the other shapes in the final transfer
    /// ([`Method::Medial`](crate::matching::Method::Medial) only; see the module docs). 1 uses
    /// their own γ-samples. Default 4, at most [`MAX_DENSITY`](crate::matching::MAX_DENSITY).
    pub density: usize,
    /// How the reference is chosen; default [`Reference::Auto`].
    pub reference: Reference,
    /// Matches per block handed to the [`Runner`](super::Runner)
    /// (a transfer counts as `density` matches). Blocks bound the memory of the descriptors in
    /// flight; the result does not depend on
    /// them. Default 4096.
    pub block_size: usize,
    /// Pose consensus (see the module docs): in a group whose estimated rotations agree, a
    /// shape turned far from the others is re-matched near the group's rotation and keeps that
    /// match when its outline fits about as well there. Default `true`; only with
    /// [`Pose::Auto`](crate::matching::Pose::Auto).
    pub consensus: bool,
}

impl Default for GroupwiseParams {
    fn default() -> Self {
        GroupwiseParams {
            gamma: DEFAULT_GAMMA,
            samples: None,
            matching: MatchParams::default(),
            unmatched: Unmatched::Interpolate,
            density: DEFAULT_DENSITY,
            reference: Reference::Auto,
            block_size: 4096,
            consensus: true,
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
    /// Sets [`GroupwiseParams::reference`].
    pub fn with_reference(mut self, reference: Reference) -> Self {
        self.reference = reference;
        self
    }
    /// Sets [`GroupwiseParams::consensus`].
    pub fn with_consensus(mut self, consensus: bool) -> Self {
        self.consensus = consensus;
        self
    }
    /// Sets [`GroupwiseParams::block_size`].
    pub fn with_block_size(mut self, block_size: usize) -> Self {
        self.block_size = block_size;
        self
    }

    /// Checks every parameter that does not depend on the shapes.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the first bad parameter.
    pub fn validate(&self) -> Result<()> {
        if !(self.gamma > 0.0 && self.gamma < 1.0) {
            return Err(Error::param(
                "gamma",
                format!("must be in (0, 1), got {}", self.gamma),
            ));
        }
        crate::matching::validate_density(self.density)?;
        if self.block_size == 0 {
            return Err(Error::param("block_size", "must be at least 1"));
        }
        if let Reference::Sampled {
            candidates, rounds, ..
        } = self.reference
        {
            if candidates == 0 {
                return Err(Error::param("candidates", "must be at least 1"));
            }
            if rounds == 0 {
                return Err(Error::param("rounds", "must be at least 1"));
            }
        }
        self.matching.validate()
    }
}
