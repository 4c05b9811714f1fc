//! Groupwise landmarking (paper section 4): match the shapes pairwise, take the shape with the
//! least matching cost as the reference, and carry its samples to every other shape.
//!
//! Described in the crate root's documentation ("Groupwise landmarking").

mod consensus;
mod cost;
mod landmark;
mod params;
mod progress;
mod reference;
mod runner;
mod transfer;
mod unmatched;

#[cfg(test)]
mod density_tests;
#[cfg(test)]
mod runner_tests;
#[cfg(test)]
mod tests;

pub use consensus::{CONSENSUS_CONCENTRATION, CONSENSUS_OFFSET_DEGREES};
pub use cost::{cost_block, resolve};
pub use landmark::{landmark, landmark_with, Landmarks};
pub use params::GroupwiseParams;
pub use progress::Progress;
pub use reference::{Reference, AUTO_EXACT_LIMIT};
pub use runner::{CostBlock, Job, Local, PairCost, Runner, TransferBlock, Transferred};
pub use transfer::transfer_block;
pub use unmatched::Unmatched;
