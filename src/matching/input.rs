//! What matching needs from one shape: [`MatchInput`], its validation and its descriptors.

use crate::contour::Contour;
use crate::descriptor::{
    mean_pairwise_distance, shape_contexts_with_scale, ShapeContextParams, ShapeContexts,
    TurnableContexts,
};
use crate::error::{Error, Result};
use crate::geometry::Point;

/// Everything matching needs from one shape, computed once per shape (groupwise matching reuses
/// it for all pairs). Build it with [`MatchInput::new`]; [`match_inputs`](super::match_inputs)
/// re-checks consistency.
#[derive(Clone, Debug)]
pub struct MatchInput {
    /// Dense closed contour, positive orientation, uniform spacing.
    pub contour: Contour,
    /// Strictly increasing indices into `contour`: the samples to put in correspondence.
    pub samples: Vec<usize>,
    /// Medial-axis ending positions.
    pub endings: Vec<Point>,
    /// Per ending, the contour indices of the two boundary contact points of its maximal disc,
    /// ordered so that walking the contour forward from the first to the second passes through
    /// the tip (as [`MedialAxis::tangents`](crate::medial::MedialAxis::tangents)).
    pub tangents: Vec<[usize; 2]>,
    /// Shape contexts of the samples (row `i` = sample `i`) relative to the
    /// [`REFERENCE_POINTS`] reference points.
    pub descriptors: ShapeContexts,
    /// Shape contexts of the endings relative to the reference points.
    pub ending_descriptors: ShapeContexts,
    /// Shape contexts of the tangent points (rows `2e` and `2e + 1` for ending `e`) relative to
    /// the reference points.
    pub tangent_descriptors: ShapeContexts,
    /// The parameters the descriptors were computed with.
    pub shape_context: ShapeContextParams,
    /// The distance unit of the descriptors: the mean pairwise distance of the reference points.
    pub scale: f64,
    /// This input in its canonical frame ([`Pose::Auto`]), computed on first use: groupwise
    /// matching reuses one input for a whole row of matches.
    pub(super) canonical: std::sync::OnceLock<Box<MatchInput>>,
}

impl MatchInput {
    /// Validates the parts and computes the three descriptor sets (samples, endings, tangent
    /// points), all relative to the same [`REFERENCE_POINTS`] evenly spaced contour points and
    /// with their mean pairwise distance as the unit.
    ///
    /// The reference set is independent of the samples: γ-samples are dense where the local
    /// feature size is small, so histograms counted over them would describe the sampling as
    /// much as the shape, and two shapes sampled differently would get dissimilar descriptors at
    /// corresponding points. (Measured on the Momocs hearts and fishes with the γ-samples as
    /// reference, correct ending pairs mostly cost 0.3–0.5 and fell above the dummy cost, so
    /// 40–50 % of the pairs had no anchor at all; against the even reference that fell to
    /// 15–25 % and the mean landmark-transfer error dropped by ~10 % on the fishes.)
    ///
    /// With `params.rotation_invariant` the reference angle of a sample or tangent point is the
    /// contour's tangent direction there (central difference), and that of an ending the direction
    /// from the ending to the contour point midway along the shorter arc between its two contact
    /// points (the tip of the protrusion the ending belongs to).
    ///
    /// # Errors
    /// [`Error::InvalidInput`] when the contour is not positively oriented (see
    /// [`signed_area`](crate::geometry::signed_area); its count and finiteness were checked when
    /// it became a [`Contour`]), there are fewer than 3 samples, the samples are not strictly increasing or out of range, the
    /// ending and tangent counts differ, or a tangent index is out of range; errors of
    /// [`shape_contexts_with_scale`].
    ///
    /// # Runtime
    /// O(r² + r·(n + 3e)) for r = [`REFERENCE_POINTS`] reference points, n samples and e endings.
    pub fn new(
        contour: Contour,
        samples: Vec<usize>,
        endings: Vec<Point>,
        tangents: Vec<[usize; 2]>,
        params: &ShapeContextParams,
    ) -> Result<MatchInput> {
        MatchInput::build(contour, samples, endings, tangents, params, None)
    }

    /// [`MatchInput::new`] with the distance unit given (a rotated or mirrored copy of an input
    /// has its input's unit), skipping its O(r²) computation.
    pub(crate) fn build(
        contour: Contour,
        samples: Vec<usize>,
        endings: Vec<Point>,
        tangents: Vec<[usize; 2]>,
        params: &ShapeContextParams,
        scale: Option<f64>,
    ) -> Result<MatchInput> {
        let direct = |q: &Queries, scale: f64| {
            let contexts = |k: usize| {
                shape_contexts_with_scale(
                    &q.reference,
                    &q.points[k],
                    q.angles[k].as_deref(),
                    scale,
                    params,
                )
            };
            Ok(([contexts(0)?, contexts(1)?, contexts(2)?], ()))
        };
        let parts = (contour, samples, endings, tangents);
        MatchInput::described(parts, params, scale, direct).map(|(input, ())| input)
    }

    /// [`MatchInput::new`] with this input's [`Turnable`] table, its descriptors taken from the
    /// table unturned rather than computed directly: a match that estimates the pose needs the
    /// table, and the direct descriptors would cost about as much again. They equal
    /// [`MatchInput::new`]'s but for a point within about 1e-15 of a turn of a sector boundary
    /// ([`TurnableContexts::at`]).
    ///
    /// # Errors
    /// As [`MatchInput::new`].
    pub(crate) fn with_turnable(
        contour: Contour,
        samples: Vec<usize>,
        endings: Vec<Point>,
        tangents: Vec<[usize; 2]>,
        params: &ShapeContextParams,
    ) -> Result<(MatchInput, Turnable)> {
        let binned = |q: &Queries, scale: f64| {
            let t = Turnable::from_queries(q, scale, params)?;
            Ok((
                [t.samples.at(0.0), t.endings.at(0.0), t.tangents.at(0.0)],
                t,
            ))
        };
        let parts = (contour, samples, endings, tangents);
        MatchInput::described(parts, params, None, binned)
    }

    /// An input from its parts (checked here) and the descriptors `describe` gives for its
    /// queries in the unit `scale` (the reference points' mean pairwise distance when `None`),
    /// with whatever else `describe` returns.
    fn described<T>(
        (contour, samples, endings, tangents): Parts,
        params: &ShapeContextParams,
        scale: Option<f64>,
        describe: impl FnOnce(&Queries, f64) -> Result<([ShapeContexts; 3], T)>,
    ) -> Result<(MatchInput, T)> {
        params.validate()?;
        validate_parts(&contour, &samples, &endings, &tangents)?;
        let q = Queries::new(&contour, &samples, &endings, &tangents, params);
        let scale = match scale {
            Some(v) => v,
            None => mean_pairwise_distance(&q.reference)?,
        };
        let (descriptors, extra) = describe(&q, scale)?;
        let input = MatchInput::assemble(
            contour,
            samples,
            endings,
            tangents,
            params,
            scale,
            descriptors,
        );
        Ok((input, extra))
    }

    /// This input in its canonical frame (turned by −[`canonical_angle`](super::pose::canonical_angle)),
    /// computed on first use from `table` (this input's) or, without one, from a table built here.
    ///
    /// # Errors
    /// Those of [`MatchInput::turned`] and [`Turnable::new`] (not expected for a valid input).
    pub(super) fn canonical(&self, table: Option<&Turnable>) -> Result<&MatchInput> {
        if let Some(c) = self.canonical.get() {
            return Ok(c);
        }
        let phi = super::pose::canonical_angle(&self.contour);
        let c = Box::new(match table {
            Some(t) => self.turned(-phi, t)?,
            None => self.turned(-phi, &Turnable::new(self)?)?,
        });
        Ok(self.canonical.get_or_init(|| c))
    }

    /// An input from parts already checked ([`validate_parts`]) and their descriptors (samples,
    /// endings, tangent points), in the unit `scale`.
    fn assemble(
        contour: Contour,
        samples: Vec<usize>,
        endings: Vec<Point>,
        tangents: Vec<[usize; 2]>,
        params: &ShapeContextParams,
        scale: f64,
        descriptors: [ShapeContexts; 3],
    ) -> MatchInput {
        let [descriptors, ending_descriptors, tangent_descriptors] = descriptors;
        MatchInput {
            contour,
            samples,
            endings,
            tangents,
            scale,
            canonical: std::sync::OnceLock::new(),
            descriptors,
            ending_descriptors,
            tangent_descriptors,
            shape_context: params.clone(),
        }
    }

    /// This input with only the samples `rows` (increasing positions into `samples`), their
    /// descriptors copied rather than computed again.
    pub(crate) fn with_samples(&self, rows: &[usize]) -> Result<MatchInput> {
        let samples: Vec<usize> = rows.iter().map(|&k| self.samples[k]).collect();
        validate_parts(&self.contour, &samples, &self.endings, &self.tangents)?;
        let bins = self.descriptors.bins();
        let picked: Vec<f64> = rows
            .iter()
            .flat_map(|&k| self.descriptors.row(k).iter().copied())
            .collect();
        Ok(MatchInput::assemble(
            self.contour.clone(),
            samples,
            self.endings.clone(),
            self.tangents.clone(),
            &self.shape_context,
            self.scale,
            [
                ShapeContexts::from_rows(picked, rows.len(), bins),
                self.ending_descriptors.clone(),
                self.tangent_descriptors.clone(),
            ],
        ))
    }

    /// This input turned by `rotation` radians about the origin (counter-clockwise), its
    /// descriptors taken from `table` (this input's, [`Turnable::new`]).
    pub(crate) fn turned(&self, rotation: f64, table: &Turnable) -> Result<MatchInput> {
        let (c, s) = (rotation.cos(), rotation.sin());
        let rot = |p: &Point| [c * p[0] - s * p[1], s * p[0] + c * p[1]];
        // A rotation can overflow a huge coordinate: the turned points are checked again.
        let contour = Contour::new(self.contour.iter().map(rot).collect())?;
        let endings: Vec<Point> = self.endings.iter().map(rot).collect();
        validate_parts(&contour, &self.samples, &endings, &self.tangents)?;
        Ok(MatchInput::assemble(
            contour,
            self.samples.clone(),
            endings,
            self.tangents.clone(),
            &self.shape_context,
            self.scale,
            [
                table.samples.at(rotation),
                table.endings.at(rotation),
                table.tangents.at(rotation),
            ],
        ))
    }

    /// Checks that the fields are mutually consistent (as [`MatchInput::new`] leaves them).
    ///
    /// # Errors
    /// [`Error::InvalidInput`] describing the first inconsistency.
    pub fn validate(&self) -> Result<()> {
        validate_parts(&self.contour, &self.samples, &self.endings, &self.tangents)?;
        let bins = self.shape_context.bins();
        for (what, d, rows) in [
            ("sample", &self.descriptors, self.samples.len()),
            ("ending", &self.ending_descriptors, self.endings.len()),
            ("tangent", &self.tangent_descriptors, 2 * self.endings.len()),
        ] {
            if d.len() != rows
                || (rows > 0 && d.bins() != bins)
                || d.as_slice().len() != rows * d.bins()
            {
                return Err(Error::InvalidInput(format!(
                    "{what} descriptors: {} rows of {} bins, expected {rows} rows of {bins}",
                    d.len(),
                    d.bins()
                )));
            }
        }
        Ok(())
    }
}

/// An input's parts: the dense contour, the samples, the endings and their tangent points.
type Parts = (Contour, Vec<usize>, Vec<Point>, Vec<[usize; 2]>);

/// What an input's descriptors are computed from: the reference points, and the three query
/// sets (samples, endings, tangent points) with their reference angles when rotation invariant.
struct Queries {
    reference: Vec<Point>,
    points: [Vec<Point>; 3],
    angles: [Option<Vec<f64>>; 3],
}

impl Queries {
    /// The reference angles are those [`MatchInput::new`] describes.
    fn new(
        contour: &[Point],
        samples: &[usize],
        endings: &[Point],
        tangents: &[[usize; 2]],
        params: &ShapeContextParams,
    ) -> Queries {
        let n = contour.len();
        let pts: Vec<Point> = samples.iter().map(|&i| contour[i]).collect();
        let tangent_pts: Vec<Point> = tangents
            .iter()
            .flat_map(|t| [contour[t[0]], contour[t[1]]])
            .collect();
        let angles = if params.rotation_invariant {
            let tangent_angle = |k: usize| {
                let p = contour[(k + n - 1) % n];
                let q = contour[(k + 1) % n];
                (q[1] - p[1]).atan2(q[0] - p[0])
            };
            let sa: Vec<f64> = samples.iter().map(|&k| tangent_angle(k)).collect();
            let ta: Vec<f64> = tangents
                .iter()
                .flat_map(|t| [tangent_angle(t[0]), tangent_angle(t[1])])
                .collect();
            let ea: Vec<f64> = endings
                .iter()
                .zip(tangents)
                .map(|(e, t)| {
                    let g = (t[1] + n - t[0]) % n;
                    let mid = if g <= n - g {
                        (t[0] + g / 2) % n
                    } else {
                        (t[1] + (n - g) / 2) % n
                    };
                    let tip = contour[mid];
                    (tip[1] - e[1]).atan2(tip[0] - e[0])
                })
                .collect();
            [Some(sa), Some(ea), Some(ta)]
        } else {
            [None, None, None]
        };
        Queries {
            reference: reference_points(contour),
            points: [pts, endings.to_vec(), tangent_pts],
            angles,
        }
    }
}

/// An input's descriptors for any rotation of it ([`TurnableContexts`]): the pose search turns
/// one input into several candidate poses.
pub(crate) struct Turnable {
    samples: TurnableContexts,
    endings: TurnableContexts,
    tangents: TurnableContexts,
}

impl Turnable {
    /// # Errors
    /// Those of [`TurnableContexts::new`] (not expected for a valid input).
    pub(crate) fn new(input: &MatchInput) -> Result<Turnable> {
        let q = Queries::new(
            &input.contour,
            &input.samples,
            &input.endings,
            &input.tangents,
            &input.shape_context,
        );
        Turnable::from_queries(&q, input.scale, &input.shape_context)
    }

    /// The tables of the three query sets of `q`, in the unit `scale`.
    fn from_queries(q: &Queries, scale: f64, params: &ShapeContextParams) -> Result<Turnable> {
        let table = |k: usize| {
            TurnableContexts::new(
                &q.reference,
                &q.points[k],
                q.angles[k].as_deref(),
                scale,
                params,
            )
        };
        Ok(Turnable {
            samples: table(0)?,
            endings: table(1)?,
            tangents: table(2)?,
        })
    }

    /// The table of [`MatchInput::with_samples`]`(rows)`.
    pub(crate) fn with_samples(&self, rows: &[usize]) -> Turnable {
        Turnable {
            samples: self.samples.select(rows),
            endings: self.endings.clone(),
            tangents: self.tangents.clone(),
        }
    }
}

/// Number of evenly spaced contour points every shape context is computed against
/// ([`MatchInput::new`]); the whole contour when it has fewer points.
pub const REFERENCE_POINTS: usize = 128;

/// [`REFERENCE_POINTS`] evenly spaced points of the (uniformly spaced) dense contour.
fn reference_points(contour: &[Point]) -> Vec<Point> {
    reference_points_n(contour, REFERENCE_POINTS)
}

/// `count` (at most the contour's length) evenly spaced points of the dense contour.
pub(super) fn reference_points_n(contour: &[Point], count: usize) -> Vec<Point> {
    let n = contour.len();
    let count = count.min(n);
    (0..count).map(|k| contour[k * n / count]).collect()
}

fn validate_parts(
    contour: &Contour,
    samples: &[usize],
    endings: &[Point],
    tangents: &[[usize; 2]],
) -> Result<()> {
    let n = contour.len();
    if crate::geometry::signed_area(contour) <= 0.0 {
        return Err(Error::InvalidInput(
            "contour must have positive orientation (signed area > 0)".to_string(),
        ));
    }
    if samples.len() < 3 {
        return Err(Error::InvalidInput(format!(
            "matching needs at least 3 samples, got {}",
            samples.len()
        )));
    }
    if let Some(k) = (1..samples.len()).find(|&k| samples[k] <= samples[k - 1]) {
        return Err(Error::InvalidInput(format!(
            "sample indices must be strictly increasing: sample {k} is {} after {}",
            samples[k],
            samples[k - 1]
        )));
    }
    if let Some(&last) = samples.last() {
        if last >= n {
            return Err(Error::InvalidInput(format!(
                "sample index {last} out of range for a contour of {n} points"
            )));
        }
    }
    if tangents.len() != endings.len() {
        return Err(Error::InvalidInput(format!(
            "{} tangent pairs for {} endings",
            tangents.len(),
            endings.len()
        )));
    }
    if let Some(i) = endings
        .iter()
        .position(|p| !(p[0].is_finite() && p[1].is_finite()))
    {
        return Err(Error::InvalidInput(format!("ending {i} is not finite")));
    }
    if let Some(i) = tangents.iter().position(|t| t[0] >= n || t[1] >= n) {
        return Err(Error::InvalidInput(format!(
            "tangent indices {:?} of ending {i} out of range for a contour of {n} points",
            tangents[i]
        )));
    }
    Ok(())
}
