//! Choosing the reference: [`Reference`], the exact choice and the sampled medoid search.

use super::cost::CostTable;
use super::{Job, Runner};
use crate::error::{Error, Result};

/// How [`landmark`](super::landmark) chooses the reference shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reference {
    /// Match all S² − S ordered pairs and take the shape with the least summed mean cost (the
    /// paper's choice). Memory O(S²) for the cost table.
    Exact,
    /// A medoid local search over cost rows (see the module docs): `candidates` shapes drawn
    /// with `seed` are matched against all S shapes; then the `candidates` shapes nearest (by
    /// mean cost) to the best so far are tried, for at most `rounds` rounds in all, until the
    /// best no longer changes. At most `rounds · candidates · (S − 1)` matches, memory
    /// O(rounds · candidates · S).
    Sampled {
        /// Rows per round (at least 1).
        candidates: usize,
        /// Rounds at most (at least 1; 1 is the plain seeded sample).
        rounds: usize,
        /// Seed of the first round's sample.
        seed: u64,
    },
    /// [`Reference::Exact`] up to [`AUTO_EXACT_LIMIT`] shapes, [`Reference::SAMPLED`] above.
    Auto,
}

/// Above this many shapes [`Reference::Auto`] uses [`Reference::SAMPLED`]. At 500 shapes the
/// exact choice takes 249 500 matches and a 500 × 500 cost table — 30–40 s on two cores at the
/// 0.11–0.16 ms per match measured on 1000 and 100 synthetic hands, 2.3 min at the 0.55 ms of
/// 1000 mixed MPEG-7 shapes (BENCHMARKS.md, with the pose search); the sampled one at most
/// 31 936 matches. Below it the exact choice is
/// affordable, is the paper's, and gives the better model when the search would miss
/// (`benches/reference_choice.py`), so it is kept.
pub const AUTO_EXACT_LIMIT: usize = 500;

impl Reference {
    /// The sampled search [`Reference::Auto`] uses: 16 candidates, 4 rounds, seed 0.
    pub const SAMPLED: Reference = Reference::Sampled {
        candidates: 16,
        rounds: 4,
        seed: 0,
    };

    /// The choice for `s` shapes, with [`Reference::Auto`] resolved.
    pub fn resolve(self, s: usize) -> Reference {
        match self {
            Reference::Auto if s <= AUTO_EXACT_LIMIT => Reference::Exact,
            Reference::Auto => Reference::SAMPLED,
            other => other,
        }
    }

    /// The name used on the Python side and the command line: `"exact"`, `"sampled"` or
    /// `"auto"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Reference::Exact => "exact",
            Reference::Sampled { .. } => "sampled",
            Reference::Auto => "auto",
        }
    }
}

impl std::str::FromStr for Reference {
    type Err = Error;
    /// `"sampled"` gives [`Reference::SAMPLED`]; set its fields for another search.
    fn from_str(s: &str) -> Result<Reference> {
        match s {
            "auto" => Ok(Reference::Auto),
            "exact" => Ok(Reference::Exact),
            "sampled" => Ok(Reference::SAMPLED),
            other => Err(Error::param(
                "reference",
                format!("the reference must be 'auto', 'exact' or 'sampled', got {other:?}"),
            )),
        }
    }
}

/// `k` distinct indices of `0..s` drawn with `seed` (a partial Fisher–Yates shuffle driven by
/// splitmix64), increasing.
pub(super) fn seeded_sample(s: usize, k: usize, seed: u64) -> Vec<usize> {
    let mut rng = crate::rng::SplitMix64::new(seed);
    let mut idx: Vec<usize> = (0..s).collect();
    let k = k.min(s);
    for i in 0..k {
        // Multiply-shift maps the 64 random bits onto i..s without modulo bias worth noting.
        let span = (s - i) as u128;
        let j = i + ((u128::from(rng.next_u64()) * span) >> 64) as usize;
        idx.swap(i, j);
    }
    let mut out = idx[..k].to_vec();
    out.sort_unstable();
    out
}

/// The cost rows that choose the reference among `s` shapes (see the module docs): every row for
/// [`Reference::Exact`], the rows of the medoid search for [`Reference::Sampled`].
///
/// # Errors
/// The runner's errors.
pub(super) fn cost_rows(s: usize, job: &Job<'_>, runner: &dyn Runner) -> Result<CostTable> {
    let mut table = CostTable::new(s);
    match job.params.reference.resolve(s) {
        Reference::Sampled {
            candidates,
            rounds,
            seed,
        } => {
            table.add(&seeded_sample(s, candidates, seed), job, runner)?;
            let mut best = table.best();
            for _ in 1..rounds {
                let Some(slot) = best else { break };
                let next = table.nearest(slot, candidates);
                if next.is_empty() {
                    break;
                }
                table.add(&next, job, runner)?;
                let now = table.best();
                let same = now.map(|i| table.rows[i]) == Some(table.rows[slot]);
                best = now;
                if same {
                    break;
                }
            }
        }
        _ => table.add(&(0..s).collect::<Vec<_>>(), job, runner)?,
    }
    Ok(table)
}
