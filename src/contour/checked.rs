//! [`Contour`]: a closed contour that is valid by construction.

use std::ops::Deref;

use crate::error::{Error, Result};
use crate::geometry::Point;

/// A closed contour (first point not repeated) of at least 3 points, every coordinate finite.
///
/// This type is the one home of the contour-validity rule: [`Contour::new`] checks it once, and
/// every stage that works on a contour — the medial axis ([`crate::medial_axis`]), the
/// local feature size ([`crate::local_feature_size`]), the samplings
/// ([`crate::gamma_sample`], [`crate::even_sample`], [`crate::curvature_sample`]), the match
/// inputs ([`crate::MatchInput`]) and
/// [`crate::Shape`] — takes a `Contour` and does not check it again. Points from outside (a
/// polygon, a pickled shape, a test) become a `Contour` through [`Contour::new`], which is the
/// check. The points cannot be changed afterwards; [`Contour::into_points`] gives them back.
///
/// What a stage needs beyond this rule stays in that stage: the medial axis needs a positively
/// oriented contour enclosing some area, matching a positive orientation, a [`crate::Shape`] at
/// least 16 points; a user polygon is checked further (magnitude, distinct points, area,
/// simplicity) by [`validate_polygon`](crate::validate_polygon).
///
/// The points are reached as a slice (`Contour` dereferences to `[Point]`).
#[derive(Clone, Debug, PartialEq)]
pub struct Contour {
    points: Vec<Point>,
}

impl Contour {
    /// Checks `points` and wraps them.
    ///
    /// # Errors
    /// [`Error::InvalidInput`]: "contour is empty" for no point, "contour needs at least 3
    /// points, got {n}" for one or two, "contour point {i} is not finite" for the first point
    /// with a NaN or infinite coordinate.
    ///
    /// # Runtime
    /// O(n).
    pub fn new(points: Vec<Point>) -> Result<Contour> {
        match points.len() {
            0 => return Err(Error::InvalidInput("contour is empty".into())),
            n @ 1..=2 => {
                return Err(Error::InvalidInput(format!(
                    "contour needs at least 3 points, got {n}"
                )))
            }
            _ => {}
        }
        if let Some(i) = points
            .iter()
            .position(|p| !(p[0].is_finite() && p[1].is_finite()))
        {
            return Err(Error::InvalidInput(format!(
                "contour point {i} is not finite"
            )));
        }
        Ok(Contour { points })
    }

    /// The points.
    pub fn as_slice(&self) -> &[Point] {
        &self.points
    }

    /// The points, giving up the contour.
    pub fn into_points(self) -> Vec<Point> {
        self.points
    }
}

impl Deref for Contour {
    type Target = [Point];

    fn deref(&self) -> &[Point] {
        &self.points
    }
}

impl AsRef<[Point]> for Contour {
    fn as_ref(&self) -> &[Point] {
        &self.points
    }
}

impl TryFrom<Vec<Point>> for Contour {
    type Error = Error;

    /// As [`Contour::new`].
    fn try_from(points: Vec<Point>) -> Result<Contour> {
        Contour::new(points)
    }
}

impl TryFrom<&[Point]> for Contour {
    type Error = Error;

    /// As [`Contour::new`] on a copy of the points.
    fn try_from(points: &[Point]) -> Result<Contour> {
        Contour::new(points.to_vec())
    }
}
