//! [`match_inputs`]: validation, the pose frame and dispatch to the methods; [`match_shapes`],
//! which chooses the samples of two shapes.

use super::baselines::{arc_length, shape_context};
use super::input::Turnable;
use super::medial::medial;
use super::{pose, refine, Correspondence, MatchInput, MatchParams, Method, Pose};
use crate::descriptor::chi2;
use crate::error::{Error, Result};

/// Puts the samples of `a` and `b` in correspondence with `params.method` (see the module docs).
///
/// ```
/// use medialmark::Contour;
/// use medialmark::ShapeContextParams;
/// use medialmark::{match_inputs, MatchInput, MatchParams};
///
/// // An ellipse, 200 contour points, counter-clockwise; the two ends of its major axis are the
/// // medial-axis endings, touching the contour at one point each.
/// let contour = Contour::new(
///     (0..200)
///         .map(|k| {
///             let t = std::f64::consts::TAU * k as f64 / 200.0;
///             [30.0 * t.cos(), 10.0 * t.sin()]
///         })
///         .collect(),
/// )?;
/// let samples: Vec<usize> = (0..200).step_by(4).collect();
/// let endings = vec![[30.0 - 10.0 / 3.0, 0.0], [-30.0 + 10.0 / 3.0, 0.0]];
/// let tangents = vec![[0, 0], [100, 100]];
/// let sc = ShapeContextParams::default();
/// let a = MatchInput::new(contour.clone(), samples.clone(), endings.clone(), tangents.clone(), &sc)?;
/// let m = match_inputs(&a, &a, &MatchParams::default())?;
/// assert_eq!(m.pairs.len(), 50);
/// assert!(m.pairs.iter().all(|&[i, j]| i == j));
/// # Ok::<(), medialmark::Error>(())
/// ```
///
/// # Errors
/// [`Error::InvalidParameter`] from [`MatchParams::validate`], or (`shape_context`) when the
/// inputs were not built with `params.shape_context`; [`Error::InvalidInput`] when an input is
/// inconsistent ([`MatchInput::validate`]); [`Error::Infeasible`] should the assignment fail (not
/// expected: χ² costs are finite).
///
/// # Runtime
/// Medial: O(e_a·e_b·bins) for the endings, O(k² log k) for k anchors and O(Σ m·(n−m+1)·bins) over
/// the segments — near-linear in the sample count when the anchors are well spread; the fallback
/// is O(n_a·n_b·(bins + log(max(n_a, n_b)))), on 40 % of that grid in a pose candidate's
/// frame. ShapeContext: O(n_a·n_b·bins + n³) (assignment).
/// ArcLength: O(n_a·n_b·bins).
pub fn match_inputs(
    a: &MatchInput,
    b: &MatchInput,
    params: &MatchParams,
) -> Result<Correspondence> {
    match_inputs_with(a, b, [None, None], params)
}

/// `b`'s descriptors for any rotation ([`Turnable`]) when `params` may turn it, for a caller that
/// matches one `b` against many `a` with [`match_inputs_with`]: building them is most of a
/// one-candidate match (the groupwise cost table's).
///
/// # Errors
/// Those of [`Turnable::new`] (not expected for a valid input).
pub(crate) fn turnable_for(b: &MatchInput, params: &MatchParams) -> Result<Option<Turnable>> {
    if params.turns_b() {
        Turnable::new(b).map(Some)
    } else {
        Ok(None)
    }
}

/// [`match_inputs`] with the inputs' tables given where the caller has them (`[a, b]`, each
/// that input's [`Turnable`]); a missing one is built where needed. The result is the same
/// either way.
pub(crate) fn match_inputs_with(
    a: &MatchInput,
    b: &MatchInput,
    [a_table, b_table]: [Option<&Turnable>; 2],
    params: &MatchParams,
) -> Result<Correspondence> {
    params.validate()?;
    a.validate()?;
    b.validate()?;
    if a.shape_context != params.shape_context || b.shape_context != params.shape_context {
        return Err(Error::param(
            "shape_context",
            "the inputs were built with other shape context parameters than the match parameters",
        ));
    }
    // With an estimated pose, `a`'s descriptors are taken in its own canonical frame (the
    // direction from its centroid to its first contour point, the canonical start, along +x),
    // so that rotating `a` does not move its histograms' bin boundaries either: the result is
    // then invariant to the rotation of both inputs, not only to their relative rotation.
    let (frame, af) = match params.pose {
        Pose::Auto | Pose::Near(_) => (pose::canonical_angle(&a.contour), a.canonical(a_table)?),
        Pose::Fixed => (0.0, a),
    };
    let trial = |rotation: f64, reflected: bool, start: Option<f64>| pose::Trial {
        rotation,
        reflected,
        start,
    };
    let poses: Vec<pose::Trial> = match params.pose {
        Pose::Fixed if params.reflection => vec![trial(0.0, false, None), trial(0.0, true, None)],
        Pose::Fixed => vec![trial(0.0, false, None)],
        // Near a known rotation: mirrored there too when a reflection may be taken.
        Pose::Near(r) if params.reflection => {
            vec![trial(r - frame, false, None), trial(r - frame, true, None)]
        }
        Pose::Near(r) => vec![trial(r - frame, false, None)],
        Pose::Auto => pose::candidates(a, b, params.reflection, params.pose_candidates)
            .into_iter()
            .map(|c| trial(c.rotation - frame, c.reflected, Some(c.start)))
            .collect(),
    };
    // The mirror check: the best mirrored poses screened beside the others, never chosen.
    let mirrors: Vec<pose::Trial> = if params.checks_mirror() {
        pose::mirror_candidates(a, b)
            .into_iter()
            .map(|c| trial(c.rotation - frame, true, Some(c.start)))
            .collect()
    } else {
        Vec::new()
    };
    let (mut m, turned) = if poses == [trial(0.0, false, None)] {
        (match_in_frame(a, b, params, None)?, None)
    } else {
        let (m, turned) = pose::best_pose(af, b, b_table, params, &poses, &mirrors)?;
        (m, Some(turned))
    };
    if params.method == Method::Medial && params.refine {
        let n = b.contour.len();
        let refined = match turned {
            None => refine::refine(af, b, &m.pairs, None),
            Some(t) => refine::refine(af, &t.input, &t.pairs, t.coarse.as_ref()).map(|(v, e)| {
                // Back from the mirrored b's contour parameters to b's own.
                let back = |t: f64| (n as f64 - t).rem_euclid(n as f64);
                let v = if m.reflected {
                    v.into_iter().map(back).collect()
                } else {
                    v
                };
                (v, e)
            }),
        };
        if let Some((v, e)) = refined {
            m.positions_b = v;
            // No pose was ranked (a fixed pose): the energy is that of the refinement's coarse
            // stage, the same registration the ranking's energy is.
            if m.energy.is_none() && e.is_finite() {
                m.energy = Some(e);
            }
        }
    }
    // Report the rotation between the inputs as given.
    m.rotation += frame;
    Ok(m)
}

/// Matches two [`Shape`](crate::Shape)s with `params`: the samples a method puts in
/// correspondence are chosen, the inputs built and [`match_inputs`] run. Returns the two inputs
/// (their samples index the pairs) and the correspondence.
///
/// - Medial methods: `a` offers its γ-samples (`gamma`). [`Method::XieHeng`] matches them with
///   `b`'s γ-samples, as the paper does; [`Method::Medial`] offers on `b` `density ×` as many
///   evenly spaced candidate points (at most the dense contour), so that a sample's partner may
///   lie between `b`'s γ-samples (`density = 1`: `b`'s γ-samples).
/// - Baselines: `samples` evenly spaced samples on both (default: as many as `a` has γ-samples).
///
/// When the pose is estimated (or a reflection tried) the inputs' descriptors are binned from
/// the tables the pose search turns them with, instead of computed a second time; they equal
/// [`Shape::match_input`](crate::Shape::match_input)'s but for a point within about 1e-15 of a
/// turn of a sector boundary, and the match is the same.
///
/// # Errors
/// [`Error::InvalidParameter`] (`samples`) for a sample count below 3 or above the dense contour,
/// (`density`) for 0 or more than [`MAX_DENSITY`](super::MAX_DENSITY); the errors of [`Shape::gamma_samples`](crate::Shape::gamma_samples),
/// [`MatchInput::new`] and [`match_inputs`].
pub fn match_shapes(
    a: &crate::Shape,
    b: &crate::Shape,
    gamma: f64,
    samples: Option<usize>,
    density: usize,
    params: &MatchParams,
) -> Result<(MatchInput, MatchInput, Correspondence)> {
    params.validate()?;
    super::params::validate_density(density)?;
    let most = a.contour().len().min(b.contour().len());
    if let Some(n) = samples {
        if !(3..=most).contains(&n) {
            return Err(Error::param(
                "samples",
                format!(
                    "need at least 3 samples and at most {most} (the dense contour points), got {n}"
                ),
            ));
        }
    }
    // A given sample count replaces the γ-samples of the medial methods too (evenly spaced).
    let own = |s: &crate::Shape| match samples {
        Some(n) => s.even_samples(n),
        None => s.gamma_samples(gamma),
    };
    let (sa, sb) = match params.method {
        Method::XieHeng => (own(a)?, own(b)?),
        Method::Medial => {
            let sa = own(a)?;
            let sb = if density > 1 {
                b.even_samples(density.saturating_mul(sa.len()).min(b.contour().len()))?
            } else {
                own(b)?
            };
            (sa, sb)
        }
        Method::ShapeContext | Method::ArcLength => {
            let n = match samples {
                Some(n) => n,
                None => a.gamma_samples(gamma)?.len().clamp(3, most),
            };
            (a.even_samples(n)?, b.even_samples(n)?)
        }
    };
    // The pose search takes `a` in its canonical frame and turns `b`, both from their tables:
    // the inputs' own descriptors are binned from those (see [`MatchInput::with_turnable`]).
    let sc = &params.shape_context;
    let (ia, ta) = a.match_input_with_table(sa, sc, params.estimates_pose())?;
    let (ib, tb) = b.match_input_with_table(sb, sc, params.turns_b())?;
    let m = match_inputs_with(&ia, &ib, [ta.as_ref(), tb.as_ref()], params)?;
    Ok((ia, ib, m))
}

/// [`match_inputs`] for two inputs already in a common frame; `start`, from a pose candidate,
/// bounds the whole-contour fallback (see [`medial::fallback`](super::medial::fallback)).
pub(super) fn match_in_frame(
    a: &MatchInput,
    b: &MatchInput,
    params: &MatchParams,
    start: Option<f64>,
) -> Result<Correspondence> {
    let mut out = Correspondence {
        method: params.method,
        pairs: Vec::new(),
        pair_costs: Vec::new(),
        cost: 0.0,
        ending_cost: Vec::new(),
        ending_assignment: Vec::new(),
        ending_matches: Vec::new(),
        anchors: Vec::new(),
        segments: Vec::new(),
        fallback: false,
        rotation: 0.0,
        energy: None,
        pose_margin: None,
        mirror_margin: None,
        positions_b: Vec::new(),
        reflected: false,
    };
    match params.method {
        Method::Medial | Method::XieHeng => medial(a, b, params, start, &mut out)?,
        Method::ShapeContext => shape_context(a, b, &mut out)?,
        Method::ArcLength => arc_length(a, b, &mut out),
    }
    out.pairs.sort_unstable();
    out.pair_costs = out
        .pairs
        .iter()
        .map(|&[i, j]| chi2(a.descriptors.row(i), b.descriptors.row(j)))
        .collect();
    out.cost = out.pair_costs.iter().sum();
    out.positions_b = out
        .pairs
        .iter()
        .map(|&[_, j]| b.samples[j] as f64)
        .collect();
    Ok(out)
}
