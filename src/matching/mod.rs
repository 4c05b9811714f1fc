//! Correspondence between the samples of two shapes (Xie & Heng 2005, section 3), the paper's
//! method as published, and the two baselines it is compared with.
//!
//! The stages are described in the crate root's documentation ("Matching, stage by stage").

mod baselines;
mod consecutive;
mod correspondence;
mod cyclic;
mod dispatch;
mod endings;
mod input;
mod medial;
mod params;
pub(crate) mod pose;
pub(crate) mod refine;
mod subset;
#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests;
mod thickness;

pub use correspondence::{Anchor, Correspondence, Segment};
pub use dispatch::{match_inputs, match_shapes};
pub(crate) use dispatch::{match_inputs_with, turnable_for};
pub(crate) use input::Turnable;
pub use input::{MatchInput, REFERENCE_POINTS};
pub(crate) use params::validate_density;
pub use params::{
    MatchParams, Method, Pose, DEFAULT_DENSITY, DEFAULT_GAMMA, DEFAULT_REGULARIZATION, MAX_DENSITY,
};
pub use pose::{
    angle_between, CONTENDER_RATIO, COPY_MISFIT_RATIO, MARGIN_FLOOR, MARGIN_SEPARATION,
    MAX_CANDIDATES, MIN_SEPARATION, MIRROR_CANDIDATES, THICKNESS_SCALE, TIE_RATIO,
};
pub use refine::{point_at, REFINE_BAND, REFINE_POINTS};

use input::reference_points_n;

const _: () = {
    const fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<MatchInput>();
    assert_send_sync::<Correspondence>();
};
