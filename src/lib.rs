//! # medialmark
//!
//! Automatic landmarking of 2D shapes from the medial axis, after Xie & Heng, *Shape Modeling Using
//! Automatic Landmarking* (MICCAI 2005).
//!
//! Every stage is a function at the crate root, in the order the data flows:
//!
//! 1. **Mask**: [`read_mask`] (an image file) or [`binarize`] (a pixel array, [`Pixels`]) with
//!    [`MaskParams`] to a [`Mask`]; [`largest_component`] keeps its largest [`Component`], holes
//!    filled.
//! 2. **Contour**: [`trace_boundary`] the mask's outline (or take a given polygon);
//!    [`resample`] validates it ([`validate_polygon`]), smooths it and resamples it at uniform
//!    arc length ([`ContourParams`], [`DEFAULT_MASK_SMOOTHING`]) into a [`Contour`].
//! 3. **Medial axis**: [`medial_axis`] from the constrained Delaunay triangulation (`spade`),
//!    pruned ([`MedialParams`]), with its endings and their two ending tangents ([`MedialAxis`],
//!    its [`Skeleton`]).
//! 4. **Local feature size** of every contour point: [`local_feature_size`].
//! 5. **Sampling**: [`gamma_sample`], every contour point within γ·LFS of a sample
//!    ([`satisfies_gamma`] checks it); the baselines [`even_sample`] and [`curvature_sample`].
//! 6. **Descriptors**: [`shape_contexts`] ([`ShapeContextParams`], [`ShapeContexts`]) and the χ²
//!    cost ([`chi2`], [`chi2_matrix`]).
//! 7. **Matching**: [`match_shapes`] (or [`match_inputs`] on [`MatchInput`]s) with
//!    [`MatchParams`] ([`Method`], [`Pose`]): the correspondence of two shapes in any pose
//!    (endings aligned in cyclic order, the consecutive assignment inside each segment pair,
//!    elastic refinement), a [`Correspondence`] of [`Anchor`]s and [`Segment`]s, built on
//!    [`lapjv`] (Jonker–Volgenant, an [`Assignment`]).
//! 8. **Groupwise**: [`landmark`] with [`GroupwiseParams`] ([`Reference`], [`Unmatched`],
//!    [`Progress`]): all pairs, the reference of least total cost, its landmarks carried to every
//!    shape ([`Landmarks`]).
//!
//! [`Shape`] ([`ShapeParams`]) runs stages 1–5 once and holds the results. Every fallible function
//! returns [`Result`] with the one [`Error`] enum. [`SplitMix64`] is the seeded stream behind
//! every random choice.
//!
//! Three public modules group what would crowd the root or does not belong to the pipeline:
//! - [`synthetic`]: the deterministic test shapes (hands, kidneys, primitives) and the polygon
//!   rasteriser, a family of generators named by what they draw (`synthetic::hand`,
//!   `synthetic::circle`);
//! - [`geometry`]: the small 2D helpers outlines need (distances, areas, orientation, segment
//!   tests), whose short names (`dist`, `orient`) would say little at the root; [`Point`] is also
//!   at the root;
//! - [`runner`]: what running [`landmark_with`]'s matches elsewhere takes (a
//!   [`Runner`](runner::Runner), the blocks of work and the functions that compute them), needed
//!   only to write a runner.
//!
//! ```
//! use medialmark::{landmark, match_shapes, synthetic, GroupwiseParams, MatchParams, Shape, ShapeParams};
//!
//! // Shapes: stages 1-5 (contour, medial axis, LFS) from outline polygons.
//! let shapes = synthetic::hand_family(4, 7)
//!     .iter()
//!     .map(|outline| Shape::from_points(outline, &ShapeParams::default()))
//!     .collect::<medialmark::Result<Vec<_>>>()?;
//! let samples = shapes[0].gamma_samples(1.0 / 3.0)?;
//!
//! // Two shapes: a's γ-samples matched to b (4 candidates per sample), in any pose.
//! let (a, _b, m) = match_shapes(&shapes[0], &shapes[1], 1.0 / 3.0, None, 4, &MatchParams::default())?;
//! assert_eq!(a.samples, samples);
//! assert_eq!(m.positions_b.len(), m.pairs.len());
//!
//! // A group: corresponding landmarks on every shape.
//! let lm = landmark(&shapes, &GroupwiseParams::default(), None)?;
//! assert_eq!(lm.points.len(), shapes.len());
//! assert!(lm.points.iter().all(|p| p.len() == lm.points[0].len()));
//! # Ok::<(), medialmark::Error>(())
//! ```
//!
//! # Matching, stage by stage
//!
//! [`Method::Medial`], medialmark's default, runs these stages; [`Method::XieHeng`] is the
//! paper's method (stages 1–5 with a linear assignment in 1 and no regularisation in 4):
//!
//! 0. **Pose** ([`MatchParams::pose`], [below](#pose)). With [`Pose::Auto`] (the default) `b` is
//!    rotated (and, with [`MatchParams::reflection`], mirrored) into `a`'s frame before any
//!    descriptor is compared: candidate rotations from a Procrustes scan over cyclic shifts are
//!    each matched (on a sparser `b`, the close ones again on all of it) and ranked by the
//!    elastic energy of the result. Measured on the
//!    ground-truth benchmark (`benches/correspondence_gt.py`, tuning split, mean error in % of
//!    √area): with a fixed frame the error is 190 % over the full circle of rotations, with
//!    tangent-relative descriptors (`rotation_invariant`) 1.35 % on held-out shapes but with
//!    whole-contour slips, with the estimated pose 1.49 % before and 0.29 % after the elastic
//!    refinement (stage 6). Ranking candidates by mean χ² instead of elastic energy picked a
//!    wrong 120° rotation on 12 of 80 pairs of the 3-fold Momocs hearts (p90 of the human
//!    landmark transfer 1.01 against 0.14 of √area).
//! 1. **Endings.** [`Method::Medial`]: the endings, ordered by their tips along the contour,
//!    are aligned as two cyclic sequences (the module `endings`): matched pairs never cross, an
//!    unmatched ending costs half the dummy cost, so a finger is never skipped while its
//!    neighbour gets two, and k-fold symmetric shapes get a rotation of their arms.
//!    [`Method::XieHeng`]: the χ² cost between the shape contexts of the medial-axis endings of
//!    the two shapes is solved by [`lapjv`] on the matrix
//!    `min(cost, dummy_cost)`; pairs whose real cost is `>= dummy_cost` are then dropped. This is
//!    exactly the dummy-padded assignment in which leaving
//!    a pair of endings unmatched costs `dummy_cost` (so endings may stay unmatched when the counts
//!    differ and also when their best real cost is too high), without building the padded matrix.
//! 2. **Tangent points.** Each matched ending pair maps its two boundary contact points
//!    `t0 → t0'` and `t1 → t1'`. The contact points are ordered as in
//!    [`MedialAxis::tangents`](crate::medial::MedialAxis::tangents) (walking the contour forward
//!    from `t0` to `t1` passes through the tip) and both contours are positively oriented, so this
//!    is the only orientation-preserving mapping; the paper's alternative, the crossed mapping
//!    `t0 → t1', t1 → t0'`, would reverse the direction of travel at the tip and make the two
//!    anchors of one ending pair enclose a short arc on one shape and nearly the whole contour on
//!    the other (measured on the Momocs hearts: choosing by χ² picked it for many sharp tips,
//!    whose two contact points have near-identical descriptors, and those pairs gave the largest
//!    landmark-transfer errors). Contact points are contour indices; each is
//!    **snapped to the nearest sample** along the contour (so the landmarks stay the γ-samples), the
//!    earlier sample on a tie. Each mapping is an *anchor* `(sample of a, sample of b)`; repeated
//!    anchors are merged.
//! 3. **Order consistency.** Anchors that would break the common cyclic order would make the
//!    segments cross. The kept anchors are the **largest subset whose order along a's contour is a
//!    cyclic rotation of their order along b's** (both strictly increasing), and among subsets of
//!    that size the one with the smallest summed anchor χ². Found exactly: for every rotation a
//!    maximum-size / minimum-cost increasing subsequence with a Fenwick tree, O(k² log k) for k
//!    anchors.
//! 4. **Segments.** Consecutive kept anchors cut both contours into corresponding segments. Inside
//!    each, the side with fewer interior samples (m) has every sample matched, in order, to m of the
//!    other side's n interior samples, minimising the summed χ² — a dynamic programme over the
//!    O(m·(n−m+1)) band of feasible cells; ties prefer the earlier sample of the longer side.
//!    [`Method::Medial`] adds to each pair's χ² an arc-length regularisation
//!    ([`MatchParams::regularization`]): on smooth stretches, where neighbouring shape contexts
//!    barely differ, the plain programme pushes the matches to the start of the segment.
//! 5. **Fallback.** With no kept anchor (e.g. a circle has no medial endings) the same order
//!    preserving programme runs over the whole contour for every cyclic start: sample 0 of the
//!    shape with fewer samples is matched to each sample of the other in turn and the cheapest
//!    result is kept ([`Correspondence::fallback`] is then `true`). Optimal paths of different
//!    starts do not cross, so a divide and conquer over the starts (Maes 1990) confines each
//!    start's programme to the strip between two solved ones: O(n·m·log n), not O(n·m·(n − m)).
//!    In a pose candidate's frame ([`Method::Medial`]) the pose's shift scan says where each
//!    sample goes: the starts and every match are kept within ±20 % of the perimeter of that
//!    (`FALLBACK_BAND`, the band of the elastic stages the match only seeds), and only those
//!    χ² costs are computed. On the 400 Momocs tuning pairs of `benches/landmark_transfer.py`
//!    this changed one pair's match; the paper's method keeps every start.
//!
//! 6. **Refinement** ([`Method::Medial`], [`MatchParams::refine`], [below](#elastic-refinement)): the
//!    partners on `b` are moved to where an elastic (square-root-velocity) registration of the
//!    two outlines within a band around the medial map puts them: continuous contour positions
//!    ([`Correspondence::positions_b`]), between `b`'s samples.
//!
//! [`match_shapes`] picks the samples: `a`'s γ-samples, and on `b` its γ-samples
//! ([`Method::XieHeng`]) or `density ×` as many evenly spaced candidates ([`Method::Medial`]).
//!
//! The pairs are returned in the curve order of `a` (increasing sample index of `a`); every pair's
//! cost is the χ² of the two samples' shape contexts and [`Correspondence::cost`] is their sum.
//! Every sample of the shape with fewer samples within each segment is matched, so there are at most
//! `min(a.samples.len(), b.samples.len())` pairs.
//!
//! **Symmetry.** With [`Pose::Fixed`] and each shape offering its own samples, when every stage
//! has a unique optimum — the generic case for real-valued
//! descriptors — `match_inputs(b, a)` gives the same pairs with the roles swapped and the same
//! cost: χ² is exactly symmetric, the assignment, the subset and the
//! segment programme (whose shorter/longer roles do not depend on the argument order) are all
//! symmetric problems. With ties (e.g. equal integer costs) the tie rules may pick different
//! optima in the two directions.
//!
//! Baselines: [`Method::ShapeContext`] (Belongie et al.) — one global
//! [`lapjv`] assignment on the sample χ² matrix, no order constraint;
//! [`Method::ArcLength`] — the samples of the shape with
//! fewer samples at their proportional arc-length position on the other (`j = ⌊i·n_long/n_short⌋`,
//! plus a cyclic shift), with the shift of minimum summed χ².
//!
//! ## Pose
//!
//! Pose: the rotation (and, if asked, reflection) that brings shape `b` into the frame of shape
//! `a` before their shape contexts are compared ([`Pose::Auto`]).
//!
//! Shape contexts with absolute angles discriminate well (the top of a shape is not its bottom)
//! but only between shapes in the same pose; tangent-relative angles are invariant but lose that
//! discrimination (measured: 5-armed stars skip an arm in 14 of 20 groupwise results with them).
//! So the pose is estimated first and the absolute-angle match runs in the aligned frame:
//!
//! 1. **Candidates.** Both contours are taken at [`REFERENCE_POINTS`]
//!    points of even arc length, centred, as complex numbers. For every cyclic shift `s` the best
//!    similarity fit of `b` (shifted by `s`) onto `a` has rotation `arg c_s` and quality
//!    `|c_s| / (‖a‖ ‖b‖)` with `c_s = Σ_k a_k · conj(b_{k+s})` (complex Procrustes). The local
//!    maxima of the quality over `s` are the candidate poses, best first, at least
//!    [`MIN_SEPARATION`] radians apart: the best `pose_candidates` (4), then every further peak
//!    whose misfit `1 − quality` is at most [`COPY_MISFIT_RATIO`] (5) times the best one's, up to
//!    [`MAX_CANDIDATES`] (12) in all. Those are the copies of a near-symmetric shape: a k-armed
//!    device has k near-equal peaks, and the right one may rank anywhere among them (a warp or
//!    the scan's sampling moves their order more than the copies differ). With four candidates
//!    the right copy of a six-armed device (MPEG-7 device1-2) and of a five-armed one (device7-1,
//!    with specks and notches) was not tried at all; with the copies, on the ground-truth
//!    benchmark's rotating devices of the tuning split (`benches/correspondence_gt.py --classes
//!    device0,device2,device4,device6,device8 --pairs 100`) the mean error fell from 16.2 to
//!    11.8 % of √area clean and 17.0 to 11.4 % noisy (pairs wrong 7 → 5, 8 → 6), the tuning
//!    split's noisy mean from 4.86 to 4.65 %, at 21.3 against 21.5 ms a device match; the Momocs
//!    tuning pairs were the same. A ratio of 3 gave 13.4 / 11.4 %, 10 the same as 5 at 24 ms.
//!    With `reflection`, the mirrored `b` is scanned the same way.
//! 2. **Match per candidate.** `b` is rotated (and mirrored) into `a`'s frame, its descriptors
//!    taken there, and the match run (on every k-th of `b`'s dense candidates when it offers
//!    several times as many as `a` has samples); the candidate of least elastic energy
//!    (`refine::energy` at 256 points, within ±[`REFINE_BAND`] of the perimeter around the
//!    pose's medial map) wins, the mean χ² per pair breaking ties and standing in where the
//!    energy is undefined. The band is wide (20 %) so that the energy says how well the outlines
//!    register in that pose, not how well its medial map ran: at ±4 % the right pose of a heart
//!    or fish often lost only because its medial map was poor (200 Momocs tuning pairs: hearts
//!    16 → 11 turned by more than 60°, with the refinement's coarse band widened alike). The shift scan alone is not trusted: it compares even
//!    arc-length parametrisations, which a non-uniform stretch of the outline (a longer finger)
//!    misaligns. The energy's band around the medial map is doubled until it holds a path: a
//!    map steeper or flatter than the programme's steps over a stretch (a part compressed onto a
//!    short arc, as matches between unlike outlines can give) left the band empty and the pose
//!    without an energy, so it ranked behind every pose that had one, however well it fitted.
//!    On the 100 Momocs tuning pairs of step 4 that had turned 7 fishes (8 had no pose margin);
//!    with the widening 3 (all have one), the hearts staying at 7 and the ground-truth tuning
//!    split unchanged bit for bit.
//!    The energy is the cost of the registration's second pass, closed half-way round at the
//!    first pass's partner there (as the refinement's coarse stage runs it, and reuses it), not
//!    of the first pass, which is closed where the medial map puts `a`'s point 0: where the map
//!    is off there (a speck beside a pencil's tip, a device's arm end matched a little aside),
//!    the first pass is a registration forced through a wrong point, and its cost said so
//!    rather than how well the outlines fit. On a held-out pencil with specks and notches the
//!    right pose's first-pass energy was 0.073 against 0.040 for the pose turned end to end,
//!    and the second pass's 0.014. On the ground-truth tuning split (`--split tune`, 120
//!    pairs) this fixed the two gross clean pairs (device2-16, device0-9: 254 and 134 → 0.5
//!    and 0.4 %) and one gross noisy pair (device0-6, 246 → 0.3 %), and moved no other pair
//!    by more than 0.05 % but one noisy jar (1.84 → 0.90 %): clean mean 3.51 → 0.29 % of
//!    √area, noisy 4.65 → 2.59 %. On the 200 Momocs tuning pairs of each set the hearts'
//!    transfer error went from 0.0970 / 0.0324 / 0.1215 to 0.0877 / 0.0324 / 0.1116 (mean /
//!    median / p90 of √area) and the fishes' from 0.2111 / 0.0532 / 0.6533 to 0.2001 / 0.0534
//!    / 0.6260, for one more pass per pose tried.
//!
//!    **Thickness.** A pose ranks by that energy times `1 + misfit /`[`THICKNESS_SCALE`] (0.1),
//!    the misfit being the mean absolute difference of the two outlines' thickness profiles
//!    along the energy's registration path: at each of the 256 grid points the logarithm of the
//!    radius of the largest disc inside the shape that touches the outline there, less the
//!    profile's mean (the `thickness` module). An elongated outline registers onto another
//!    about as well end to end as the right way round (a fish's back and belly are long, gently
//!    curved stretches either way, margins of 0.96–1.00 on the fish pairs turned); what differs
//!    is the body behind the outline, thick at the head and narrowing to the tail. On the 200
//!    Momocs tuning pairs the fishes turned by more than 60° fell from 7 to 3 (transfer error
//!    0.2001 / 0.0534 / 0.6260 → 0.1652 / 0.0531 / 0.5337 of √area, mean / median / p90) and
//!    the hearts stayed at 9 (0.0877 / 0.0324 / 0.1116 → 0.0872 / 0.0323 / 0.1116). On the
//!    ground-truth tuning split two noisy pairs moved (a jar 0.90 → 1.84 %, another pair 1.17 →
//!    0.94 %) and nothing else by more than 0.05 %; on its rotating devices (a stress set of
//!    symmetric copies) one more copy was right clean (mean 7.54 → 2.01 %) and noisy one right
//!    and two wrong (4.03 → 4.68 %). The margins ([`Correspondence::pose_margin`],
//!    [`Correspondence::mirror_margin`]) still compare the energies alone: they say whether
//!    another pose registers about as well, which is what a user needs to know about a pose the
//!    thickness decided.
//! 3. **Refinement.** The rotation that best superimposes the winning pairs (Procrustes on the
//!    matched sample positions) is tried once more when it differs by more than 1°; it is kept
//!    when it lowers the energy.
//! 4. **Contenders.** The screened poses whose energy is within [`CONTENDER_RATIO`] (2) of the
//!    best are matched again on all of `b`'s candidates and ranked by the same key; the winner's
//!    match is the result (with a single contender, the winner alone is matched on all). The
//!    sparse screen's match is coarser, and its energy picked a wrong pose where two are close:
//!    on 100 tuning pairs (seed 1) of the pre-aligned Momocs sets, screening alone turned 13
//!    hearts and 12 fishes by more than 60° (p90 of the human-landmark transfer 0.87 and 1.24 of
//!    √area); with the contenders ranked on all candidates 7 and 7 (p90 0.19 and 0.74), at about
//!    0.4 extra full matches a pair. Ranking every candidate on all of `b`'s candidates gave 6
//!    and 8 wrong. (Those figures were at a ratio of 1.5 and the ranking band's ±4 %; with the
//!    band at ±20 % the ratio became 2, which turned 8 instead of 10 of the 200 tuning fishes.)
//! 5. **Tie-break.** Contenders within [`TIE_RATIO`] (1.25) of the best contender's energy are
//!    ranked again by their energy at 1024 grid points (at most the dense contours' points; no
//!    tie-break when that is not more than 256). A near-symmetric shape's copies differ in small
//!    details, which the 256-point grid smooths over (smoothing the grid further made it worse):
//!    on a stress set of every shape of the tuning split's rotating devices (MPEG-7 device0, 2,
//!    4, 6, 8; 100 pairs of `benches/correspondence_gt.py --classes`) the pairs with a gross
//!    mean error fell from 11 to 8 clean and 13 to 8 noisy (mean error 26.6 → 18.5 % of √area
//!    clean, 29.3 → 17.0 % noisy). Taking every pose's energy at 1024 points instead gave
//!    16.2 / 20.1 %, at about three times the time of a match (`examples/match_time`: 40 ms
//!    against 14–17 ms). The ground-truth tuning split and the Momocs tuning pairs gave the
//!    same figures as without. Its band around each contender's medial map is ±4 % of the
//!    perimeter (`TIE_BAND`), narrower than the ranking's: the copies are compared near their
//!    own maps.
//! 6. **Margin.** [`Correspondence::pose_margin`]: the least energy of a tried pose at least
//!    [`MARGIN_SEPARATION`] (60°) away, or mirrored, over the winner's, each ratio at one
//!    resolution: the contenders' energies on all of `b`'s candidates against the winner's, the
//!    screened-only poses' against the best screened one (the tie-break's energies are not used,
//!    so a broken tie leaves a margin below [`TIE_RATIO`]). [`MARGIN_FLOOR`] is added to both
//!    energies of a ratio, so that registrations at the grid's resolution (exact symmetric
//!    copies of a polygon: 1e-5 against 1.5e-5) compare as equal. Below 1.25 the pose is
//!    uncertain. On the ground-truth benchmark's tuning split that marks its one gross failure
//!    (device2-16 noisy, a symmetric copy) and three right pairs clean (rotating devices), two
//!    noisy; held out over three seeds (`--seed 0,1,2`) 4 of 357 right pairs clean and 10 of
//!    357 noisy, and none of the 3 + 3 gross failures, which are not pose ambiguities (a disc
//!    whose slits close, springs whose coils touch); on the 100 Momocs tuning pairs of
//!    `test_pose.py` the one heart turned and 5 of 99 right ones (fishes: all 3 turned, and 11
//!    of 97 right ones; their outlines barely fix the rotation). (Measured with the pose
//!    ranked by the registration's second pass; with the first pass's energy and no floor,
//!    held out, 1 of 3 clean and 2 of 4 noisy gross failures and 4 / 9 right pairs.)
//! 7. **Mirror check.** Without `reflection`, a mirror image cannot be matched right (its
//!    parts run round it the other way), and nothing above says so: the best pose of a left
//!    hand against a right one is merely the least bad. With
//!    [`MatchParams::mirror_check`] (groupwise landmarking's final transfers) the best
//!    [`MIRROR_CANDIDATES`] mirrored poses are screened too, never chosen, and
//!    [`Correspondence::mirror_margin`] is their least energy over the best unmirrored one's.
//!
//! The descriptors of the turned `b` come from a table of `b` computed once per match: turning
//! the whole figure moves no point to another ring and every direction by the same angle, so
//! each pair's ring and direction are kept and a pose only bins the shifted directions
//! (`descriptor::TurnableContexts`; the same histograms as computing the turned copy's, but for
//! a point within about 1e-15 of a sector boundary). On the synthetic hands of
//! `examples/match_time` (callgrind, 12 matches) the descriptors of the sparse screen, the
//! turned copies and the canonical `a` took 310 M instructions against 490 M computed
//! directly, the same matches bit for bit. [`match_shapes`] and the groupwise final
//! transfers bin their inputs' own descriptors from those tables too (the pose search never
//! reads them), and the groupwise cost table builds each column shape's table once for all the
//! rows matched against it.
//!
//! Every step depends only on relative positions, so the result is the same for any rotation,
//! scale, translation or start point of either input (up to rounding).
//!
//! Runtime:
//! O(R²) for the scan (R = 128 points: ~16 000 complex products) and for the two thickness
//! profiles (R = 256), plus one descriptor
//! computation and one match per candidate and the refinement, one full match per contender, and
//! one 1024-point energy per tied contender.
//!
//! ## Elastic refinement
//!
//! Elastic refinement of a correspondence ([`Method::Medial`], the last stage):
//! the partners on `b` are moved off the sample grid to where the outline's geometry says they
//! belong.
//!
//! The medial stages fix the structure (which part goes where) but place a partner only as well
//! as a 60-bin shape context tells neighbouring contour points apart, which on smooth stretches
//! is poorly (measured on warped MPEG-7 / Kimia-99 shapes: 1.4 % of √area mean error, against
//! 0.8 % for elastic registration). This stage registers the two outlines elastically *inside a
//! band around the medial correspondence*:
//!
//! 1. Both contours are taken at [`REFINE_POINTS`] points of even arc length, lengths scaled to
//!    1, `b` in `a`'s frame (the match's pose, corrected by the rotation that superimposes the
//!    matched pairs).
//! 2. A path through the grid `(i on a, j on b)` with steps `(di, dj)` in 1..=3 costs, per step,
//!    the square-root-velocity distance of the two chords `A`, `B` it joins,
//!    `|A| + |B| − 2 A·B / √(|A| |B|)` — zero exactly when the chords are equal, so stretching and
//!    turning are both paid for (Srivastava et al.'s elastic metric on polygons); it is computed
//!    as `|A| + |B| − 2 q_A·q_B` from each chord's square-root velocity `q = v / √|v|`, taken
//!    once per grid, so a cell costs no square root or division. A dynamic programme finds the
//!    cheapest closed path at `COARSE_POINTS` (256) within `±`[`REFINE_BAND`] (20 %) of the
//!    perimeter around the medial map (where that band holds no path, within twice, four times
//!    … that width, up to the whole grid, where the diagonal always fits), then at
//!    [`REFINE_POINTS`] within ±`FINE_BAND` (12) grid points of the coarse path.
//! 3. The cycle is closed at the medial map's partner of `a`'s grid point 0; a second pass
//!    starts half-way round at the first pass's partner there, so no point keeps the error of
//!    the arbitrary first start. The pose ranking's energy is that second pass's cost, so the
//!    chosen pose's ranking has already run both coarse passes, and the refinement takes them
//!    from it.
//!
//! The partner of each pair is then `a`'s sample carried along the refined path (a continuous
//! contour parameter of `b`, [`Correspondence::positions_b`]). The whole-contour fallback's
//! matches are refined the same way (they used to be left on the sample grid; with the band
//! widened where it holds no path, the refinement runs on any map; 13–46 % of the Momocs and
//! IMM pairs take the fallback). Refining
//! them lowered the human-landmark transfer error on the Momocs hearts (tuning pairs, median /
//! p90 0.037 / 0.196 → 0.034 / 0.165 of √area; Table 1's hearts 1.24 → 1.17 % of the
//! perimeter, 1.17 → 1.06 % in the given pose) and the fishes' median (0.063 → 0.056), with the
//! fishes' p90 0.650 → 0.672 and, held out, the IMM contours in the given pose 0.050 → 0.056
//! (Table 1: 1.81 → 1.87 %, within one standard error); the ground-truth benchmark has no
//! fallback pair.
//!
//! Runtime:
//! O(R · w · 7) per pass for R grid points and a band w wide: two passes at
//! `COARSE_POINTS` in ±[`REFINE_BAND`] of the perimeter, two at [`REFINE_POINTS`] in
//! ±`FINE_BAND` grid points, plus O(R) resampling. The chords are computed once per pass
//! (`Chords`): 2.2× fewer instructions in the passes than chord by chord (callgrind on
//! `cargo run --release --example match_time 1`), with the same paths bit for bit; with their
//! square-root velocities stored, a cell has no square root or division and no branch, and
//! `examples/match_time` took 8.1–8.2 ms a match against 10.1–10.2 ms (alternating runs; the
//! paths differ from the direct formula's only by rounding between near-equal steps). The
//! programme keeps only each cell's least cost (vector minima over a row) and finds the path's
//! steps again when following it back — the same paths bit for bit as storing each cell's
//! choice (the test oracle still does), with `examples/match_time` at 7.6–8.0 ms against
//! 11.1–11.3 ms at the wide band (alternating runs, with another job on the second core).
//!
//! # Groupwise landmarking
//!
//! Groupwise landmarking (paper section 4): match the shapes pairwise, take the shape with the
//! least matching cost as the reference, and carry its samples to every other shape.
//!
//! - Reference: the shape `r` minimising `Σ_j cost(r, j) / pairs(r, j)`, the summed *mean* χ² per
//!   correspondence over its matches against all other shapes. The paper sums raw match costs; a
//!   raw sum favours the shape with the fewest samples (fewer terms), so it is normalised per
//!   correspondence here.
//! - Choosing it ([`Reference`]): [`Reference::Exact`] computes the criterion of every shape from
//!   all S² − S ordered matches, as the paper does. That is hopeless for large cohorts, so above
//!   [`AUTO_EXACT_LIMIT`] shapes the default is [`Reference::Sampled`], a medoid local search:
//!   the criterion (against all S shapes, so it is exact for every shape it is computed for) of a
//!   seeded sample of `candidates` shapes, then of the `candidates` shapes nearest to the best so
//!   far by mean cost, round after round until the best stops changing or `rounds` is reached.
//!   Shapes that match the current best cheaply are the likely better medoids; the search stops
//!   at a shape that is the best among its nearest neighbours. It costs at most
//!   `rounds · candidates · (S − 1)` matches instead of S² − S, and its cost table is
//!   `rows × S`, not S × S. `benches/reference_choice.py` measures how often it agrees with the
//!   exact choice.
//! - Landmarks: the reference's samples. On shape `k` a landmark is the sample of `k` matched to it
//!   by `match(r, k)`; where a reference sample has no partner on `k`, the default
//!   ([`Unmatched::Interpolate`]) places it by arc-length interpolation between the partners of
//!   its nearest matched neighbours along the reference curve, so every shape carries all L
//!   landmarks; [`Unmatched::Drop`] keeps only the samples matched in every shape, as the paper
//!   did.
//! - Candidates on the other shapes: for the final transfer `match(r, k)` the reference keeps its
//!   γ-samples, but shape `k` offers `density × L` evenly spaced candidate points
//!   ([`GroupwiseParams::density`], default 4) instead of its own γ-samples. The consecutive
//!   assignment then chooses, in order, which candidate each landmark lands on. With only `k`'s
//!   own (sparse) γ-samples to choose from, every landmark would be snapped to the nearest of them
//!   — a tangential jitter of up to half a sample spacing that the shape model would count as
//!   shape variation. The pairwise costs that choose the reference use the γ-samples on both sides.
//! - Poses: every match estimates the pose of its second shape
//!   ([`Pose::Auto`]). The S² (or sampled) cost-table matches take it
//!   from the Procrustes scan alone (one candidate): they
//!   only rank the shapes as references. The S − 1 final transfers run the full pose search
//!   and the elastic refinement ([pose](#pose) and
//!   [elastic refinement](#elastic-refinement)).
//! - Pose consensus
//!   ([`GroupwiseParams::consensus`], with [`Pose::Auto`]): a
//!   near-circular or 2-fold outline does not fix its own rotation, so a shape of a pre-aligned
//!   group can be
//!   matched turned. When the estimated rotations agree (mean resultant length ≥ 0.5, S ≥ 5),
//!   every shape turned more than 60° from the group's mean rotation is matched again near it
//!   ([`Pose::Near`]), and that match is kept when its elastic energy
//!   is at most 1.25 times the free match's. It depends on rotations relative to the reference
//!   only, so results stay
//!   invariant to the poses of the inputs wherever their outlines decide.
//! - Where the work runs ([`Runner`](runner::Runner)): the matches are cut into
//!   [`CostBlock`](runner::CostBlock)s and [`TransferBlock`](runner::TransferBlock)s of about [`GroupwiseParams::block_size`] matches. [`Local`](runner::Local) runs them here,
//!   one block at a time, each on all of rayon's threads; the Python layer has a runner that sends
//!   them to a `concurrent.futures.Executor` (a process pool, a Dask cluster). A block's result
//!   is a pure function of its shapes and the parameters ([`cost_block`](runner::cost_block), [`transfer_block`](runner::transfer_block)),
//!   and the results are placed by index before anything is summed, so the output is
//!   bit-identical whatever the runner, the block size or the thread count.
#![cfg_attr(not(test), warn(clippy::unwrap_used, clippy::expect_used))]

mod assign;
mod contour;
mod descriptor;
mod error;
pub mod geometry;
mod graph;
mod groupwise;
mod lfs;
mod mask;
mod matching;
mod medial;
#[cfg(feature = "python")]
mod python;
mod rng;
mod sampling;
mod shape;
pub mod synthetic;
#[cfg(test)]
pub(crate) mod testutil;

pub use assign::{lapjv, Assignment};
pub use contour::{
    resample, trace_boundary, validate_polygon, Contour, ContourParams, Resampled,
    DEFAULT_MASK_SMOOTHING, MAX_COORDINATE, MAX_SMOOTHING_FRACTION,
};
pub use descriptor::{
    chi2, chi2_matrix, mean_pairwise_distance, shape_contexts, shape_contexts_with_scale,
    ShapeContextParams, ShapeContexts, MAX_BINS, MAX_HISTOGRAM_BINS,
};
pub use error::{Error, Result};
pub use geometry::Point;
pub use groupwise::{
    landmark, landmark_with, GroupwiseParams, Landmarks, Progress, Reference, Unmatched,
    AUTO_EXACT_LIMIT, CONSENSUS_CONCENTRATION, CONSENSUS_OFFSET_DEGREES,
};
pub use lfs::local_feature_size;
pub use mask::{binarize, largest_component, read_mask, Component, Mask, MaskParams, Pixels};
pub use matching::{
    angle_between, match_inputs, match_shapes, point_at, Anchor, Correspondence, MatchInput,
    MatchParams, Method, Pose, Segment, CONTENDER_RATIO, COPY_MISFIT_RATIO, DEFAULT_DENSITY,
    DEFAULT_GAMMA, DEFAULT_REGULARIZATION, MARGIN_FLOOR, MARGIN_SEPARATION, MAX_CANDIDATES,
    MAX_DENSITY, MIN_SEPARATION, MIRROR_CANDIDATES, REFERENCE_POINTS, REFINE_BAND, REFINE_POINTS,
    THICKNESS_SCALE, TIE_RATIO,
};
pub use medial::{medial_axis, raw_medial_axis, MedialAxis, MedialParams, Skeleton};
pub use rng::{splitmix64, SplitMix64};
pub use sampling::{curvature_sample, even_sample, gamma_sample, satisfies_gamma};
pub use shape::{Shape, ShapeParams};

pub mod runner {
    //! Running the matches of [`landmark_with`](crate::landmark_with) elsewhere: a [`Runner`] is
    //! handed [`Job`]s of [`CostBlock`]s and [`TransferBlock`]s and returns what [`cost_block`]
    //! and [`transfer_block`] compute for them; [`Local`] runs them here (what
    //! [`landmark`](crate::landmark) uses). [`resolve`] fixes the parameters every block of one
    //! run must share.
    pub use crate::groupwise::{
        cost_block, resolve, transfer_block, CostBlock, Job, Local, PairCost, Runner,
        TransferBlock, Transferred,
    };
}

// The README's Rust quick start is compiled and run as a doctest (its other code blocks are
// marked as bash, python or text, which rustdoc does not run).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
