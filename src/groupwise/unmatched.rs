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
/// [`Error::Infeasible`] when fewer than 3 remain.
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
        return Err(Error::Infeasible(format!(
            "only {} reference samples are matched in every shape; use interpolation",
            reference_samples.len()
        )));
    }
    Ok(())
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn drop_keeps_the_columns_matched_everywhere_or_says_it_is_infeasible() {
        let row = |n: usize| (0..n).map(|i| [i as f64, 0.0]).collect::<Vec<Point>>();
        let mut points = vec![row(5), row(5)];
        let mut matched = vec![vec![true; 5], vec![true, false, true, true, false]];
        let mut samples = vec![10, 20, 30, 40, 50];
        keep_matched_everywhere(&mut points, &mut matched, &mut samples).unwrap();
        assert_eq!(samples, vec![10, 30, 40]);
        assert_eq!(points[1], vec![[0.0, 0.0], [2.0, 0.0], [3.0, 0.0]]);
        matched[0][1] = false;
        let err = keep_matched_everywhere(&mut points, &mut matched, &mut samples).unwrap_err();
        assert!(matches!(err, Error::Infeasible(_)), "{err:?}");
        assert!(err.to_string().contains("only 2 reference samples"));
    }
}
