//! Reference samples without a partner: [`Unmatched`], and dropping them from every shape.

use crate::error::{Error, Result};
use crate::geometry::Point;

/// What to do with a reference sample that has no partner on some shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unmatched {
    /// Place it by arc-length interpolation between its matched neighbours (the default).
    Interpolate,
    /// Drop it from every shape: keep only the landmarks matched in all shapes (the paper).
    Drop,
}

impl Unmatched {
    /// The name used on the Python side (`unmatched=`): `"interpolate"` or `"drop"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Unmatched::Interpolate => "interpolate",
            Unmatched::Drop => "drop",
        }
    }
}

impl std::str::FromStr for Unmatched {
    type Err = Error;
    fn from_str(s: &str) -> Result<Unmatched> {
        match s {
            "interpolate" => Ok(Unmatched::Interpolate),
            "drop" => Ok(Unmatched::Drop),
            other => Err(Error::param(
                "unmatched",
                format!("must be 'interpolate' or 'drop', got {other:?}"),
            )),
        }
    }
}

/// [`Unmatched::Drop`]: keeps only the landmarks matched in every shape, in `points`, `matched`
/// and `reference_samples` alike.
///
/// # Errors
/// [`Error::Degenerate`] when fewer than 3 remain.
pub(super) fn keep_matched_everywhere(
    points: &mut [Vec<Point>],
    matched: &mut [Vec<bool>],
    reference_samples: &mut Vec<usize>,
) -> Result<()> {
    let l = reference_samples.len();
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
    Ok(())
}
