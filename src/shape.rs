//! [`Shape`]: one closed shape with everything the later stages need — the dense canonical
//! contour, the pruned interior and exterior medial axis, and the local feature size.
//!
//! A shape is built from an outline polygon ([`Shape::from_points`]), a binary mask
//! ([`Shape::from_mask`]), raw pixels ([`Shape::from_pixels`]) or an image file ([`Shape::open`]).
//! All four end in the same steps: resample the outline densely at uniform arc length from a
//! canonical start point ([`crate::contour::resample`]), triangulate it and prune the Voronoi
//! skeleton ([`crate::medial::medial_axis`]), and measure the local feature size
//! ([`crate::lfs::local_feature_size`]).

use std::path::Path;
use std::sync::{Arc, Mutex};

use crate::contour::{self, Contour, ContourParams, Resampled};
use crate::descriptor::ShapeContextParams;
use crate::error::{Error, Result};
use crate::geometry::Point;
use crate::lfs;
use crate::mask::{self, Mask, MaskParams, Pixels};
use crate::matching::MatchInput;
use crate::medial::{self, MedialAxis, MedialParams, Skeleton};
use crate::sampling;

/// Parameters of [`Shape`] construction.
#[non_exhaustive]
#[derive(Clone, Debug)]
pub struct ShapeParams {
    /// Number of dense contour samples the medial axis and LFS are computed on. Fixed in count,
    /// not in pixels, so that a shape and its scaled copy are sampled alike. Default 1024.
    pub samples: usize,
    /// Gaussian smoothing of the outline before resampling, as a standard deviation in input
    /// units (pixels for masks). `None` means [`contour::DEFAULT_MASK_SMOOTHING`] for masks (less
    /// for outlines shorter than 2 · 20 · 1.5 px, see [`contour::MAX_SMOOTHING_FRACTION`]) and no
    /// smoothing for polygons.
    pub smoothing: Option<f64>,
    /// Which pixels of a raster are foreground.
    pub mask: MaskParams,
    /// Pruning of the medial axis.
    pub medial: MedialParams,
}

impl Default for ShapeParams {
    fn default() -> Self {
        ShapeParams {
            samples: 1024,
            smoothing: None,
            mask: MaskParams::default(),
            medial: MedialParams::default(),
        }
    }
}

impl ShapeParams {
    /// Sets [`ShapeParams::samples`].
    pub fn with_samples(mut self, samples: usize) -> Self {
        self.samples = samples;
        self
    }
    /// Sets [`ShapeParams::smoothing`].
    pub fn with_smoothing(mut self, smoothing: Option<f64>) -> Self {
        self.smoothing = smoothing;
        self
    }
    /// Sets [`ShapeParams::mask`].
    pub fn with_mask(mut self, mask: MaskParams) -> Self {
        self.mask = mask;
        self
    }
    /// Sets [`ShapeParams::medial`].
    pub fn with_medial(mut self, medial: MedialParams) -> Self {
        self.medial = medial;
        self
    }

    fn validate(&self) -> Result<()> {
        if self.samples < 16 {
            return Err(Error::param(
                "samples",
                format!("must be at least 16, got {}", self.samples),
            ));
        }
        if self.samples > 1 << 22 {
            return Err(Error::param(
                "samples",
                format!("must be at most {}, got {}", 1 << 22, self.samples),
            ));
        }
        if let Some(s) = self.smoothing {
            if !s.is_finite() || s < 0.0 {
                return Err(Error::param(
                    "smoothing",
                    format!("must be finite and >= 0, got {s}"),
                ));
            }
        }
        Ok(())
    }
}

/// One closed shape: dense canonical contour, pruned medial axis (both sides), local feature size.
///
/// `Shape` is immutable, `Send` and `Sync`, and cheap to clone: clones share one copy of the
/// geometry (a shape of 1024 contour points holds about 100 kB), so a batch can be handed to
/// another thread or API without doubling its memory.
#[derive(Debug, Clone)]
pub struct Shape(Arc<ShapeData>);

#[derive(Debug)]
struct ShapeData {
    contour: Resampled,
    skeleton: Skeleton,
    lfs: Vec<f64>,
    dropped: Vec<usize>,
    holes_filled: usize,
    /// The pruning the medial axis was computed with (kept so the shape can be rebuilt from its
    /// contour, see [`Shape::from_contour`]).
    medial: MedialParams,
    /// γ-samples already computed, by the bits of γ (a few entries): matching asks for them once
    /// per pair, and for a given γ the answer never changes.
    sample_cache: Mutex<Vec<(u64, Vec<usize>)>>,
}

/// How many γ values [`Shape::gamma_samples`] remembers.
const SAMPLE_CACHE: usize = 4;

const _: () = {
    const fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<Shape>();
};

impl Shape {
    /// Builds a shape from a closed outline polygon (x = column, y = row), in either
    /// orientation, first point not repeated (a repeated last point is dropped).
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for fewer than 3 points or non-finite coordinates,
    /// [`Error::Degenerate`] for zero area, [`Error::SelfIntersecting`] for a crossing outline,
    /// [`Error::InvalidParameter`] for bad parameters.
    ///
    /// # Runtime
    /// O(n log n) in the number of dense samples, plus O(N log N) in the input size for the
    /// self-intersection check.
    pub fn from_points(points: &[Point], params: &ShapeParams) -> Result<Shape> {
        params.validate()?;
        let smoothing = params.smoothing.unwrap_or(0.0);
        Shape::build(points, smoothing, params, Vec::new(), 0)
    }

    /// Builds a shape from a binary mask: the largest 8-connected foreground component with its
    /// holes filled, traced at sub-pixel precision.
    ///
    /// # Errors
    /// [`Error::EmptyMask`], [`Error::FullMask`], [`Error::Degenerate`] for a component too small
    /// to have an interior, and the errors of [`Shape::from_points`].
    pub fn from_mask(mask: &Mask, params: &ShapeParams) -> Result<Shape> {
        params.validate()?;
        let component = mask::largest_component(mask)?;
        let outline = contour::trace_boundary(&component.mask)?;
        // The default smoothing is "up to" DEFAULT_MASK_SMOOTHING: a tiny outline (a few pixels)
        // gets less, within the limit `resample` enforces, instead of an error.
        let smoothing = params.smoothing.unwrap_or_else(|| {
            let limit =
                crate::geometry::perimeter(&outline) / (2.0 * contour::MAX_SMOOTHING_FRACTION);
            contour::DEFAULT_MASK_SMOOTHING.min(limit)
        });
        Shape::build(
            &outline,
            smoothing,
            params,
            component.dropped,
            component.holes_filled,
        )
        .map_err(|e| match e {
            Error::Degenerate(m) => Error::Degenerate(format!(
                "mask component of {} pixels: {m}",
                component.mask.count()
            )),
            other => other,
        })
    }

    /// Builds a shape from raw pixels (row-major, `width * height` values), with the foreground
    /// rule of [`MaskParams`](crate::MaskParams) and [`ShapeParams::mask`].
    ///
    /// # Errors
    /// As [`mask::binarize`] and [`Shape::from_mask`].
    pub fn from_pixels(
        pixels: Pixels<'_>,
        width: usize,
        height: usize,
        params: &ShapeParams,
    ) -> Result<Shape> {
        let m = mask::binarize(pixels, width, height, &params.mask)?;
        Shape::from_mask(&m, params)
    }

    /// Reads an image file (PNG, GIF, BMP, TIFF, JPEG, PNM) and builds the shape of its mask.
    ///
    /// # Errors
    /// [`Error::Io`] when the file cannot be opened, [`Error::Image`] when it is not a readable
    /// image, and the errors of [`Shape::from_mask`] wrapped in [`Error::InFile`] with the path.
    pub fn open(path: impl AsRef<Path>, params: &ShapeParams) -> Result<Shape> {
        let path = path.as_ref();
        // read_mask's own errors (Io, Image) already name the file.
        let m = mask::read_mask(path, &params.mask).map_err(|e| match e {
            e @ (Error::Io { .. } | Error::Image { .. }) => e,
            other => Error::InFile {
                path: path.to_path_buf(),
                source: Box::new(other),
            },
        })?;
        Shape::from_mask(&m, params).map_err(|e| Error::InFile {
            path: path.to_path_buf(),
            source: Box::new(e),
        })
    }

    fn build(
        outline: &[Point],
        smoothing: f64,
        params: &ShapeParams,
        dropped: Vec<usize>,
        holes_filled: usize,
    ) -> Result<Shape> {
        let cp = ContourParams::default()
            .with_samples(params.samples)
            .with_smoothing(smoothing);
        let contour = contour::resample(outline, &cp)?;
        Shape::finish(contour, &params.medial, dropped, holes_filled)
    }

    fn finish(
        contour: Resampled,
        medial: &MedialParams,
        dropped: Vec<usize>,
        holes_filled: usize,
    ) -> Result<Shape> {
        let skeleton = medial::medial_axis(&contour.points, medial)?;
        let lfs = lfs::local_feature_size(&contour.points, &skeleton)?;
        Ok(Shape(Arc::new(ShapeData {
            contour,
            skeleton,
            lfs,
            dropped,
            holes_filled,
            medial: medial.clone(),
            sample_cache: Mutex::new(Vec::new()),
        })))
    }

    /// Rebuilds a shape from the parts that determine it: the dense contour of an earlier shape
    /// ([`Shape::contour`], [`Shape::perimeter`], [`Shape::area`]) taken as it is — no smoothing,
    /// resampling or change of start — and the pruning ([`Shape::medial_params`]); the medial axis
    /// and the local feature size are recomputed. From the parts of a shape this gives back that
    /// shape exactly (every computation is deterministic), which is how shapes are serialised
    /// (Python's pickle): about 16 bytes per contour point instead of the whole skeleton.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for fewer than 16 points, non-finite coordinates, or a perimeter or
    /// area that is not finite and positive; the errors of the medial axis for a contour that is
    /// not a simple positively oriented polygon.
    ///
    /// # Runtime
    /// O(n log n), as the medial axis and LFS stages of [`Shape::from_points`].
    pub fn from_contour(
        points: Vec<Point>,
        perimeter: f64,
        area: f64,
        medial: &MedialParams,
        dropped: Vec<usize>,
        holes_filled: usize,
    ) -> Result<Shape> {
        if points.len() < 16 {
            return Err(Error::InvalidInput(format!(
                "a dense contour needs at least 16 points, got {}",
                points.len()
            )));
        }
        let points = Contour::new(points)?;
        for (name, v) in [("perimeter", perimeter), ("area", area)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::InvalidInput(format!(
                    "contour {name} must be finite and positive, got {v}"
                )));
            }
        }
        if crate::geometry::signed_area(&points) <= 0.0 {
            return Err(Error::InvalidInput(
                "a dense contour must be positively oriented".into(),
            ));
        }
        let contour = Resampled {
            points,
            perimeter,
            area,
        };
        Shape::finish(contour, medial, dropped, holes_filled)
    }

    /// The medial-axis pruning this shape was built with.
    pub fn medial_params(&self) -> &MedialParams {
        &self.0.medial
    }

    /// The dense contour: closed, uniform arc-length spacing, positive shoelace area, starting at
    /// the canonical point (farthest from the area centroid).
    pub fn contour(&self) -> &Contour {
        &self.0.contour.points
    }

    /// Local feature size at every contour point: the distance to the pruned medial axis,
    /// interior and exterior (Amenta's definition).
    pub fn lfs(&self) -> &[f64] {
        &self.0.lfs
    }

    /// The pruned interior medial axis.
    pub fn medial_axis(&self) -> &MedialAxis {
        &self.0.skeleton.interior
    }

    /// The pruned exterior medial axis (inside the convex hull, outside the shape).
    pub fn exterior_axis(&self) -> &MedialAxis {
        &self.0.skeleton.exterior
    }

    /// Both sides of the medial axis.
    pub fn skeleton(&self) -> &Skeleton {
        &self.0.skeleton
    }

    /// Length of the dense contour.
    pub fn perimeter(&self) -> f64 {
        self.0.contour.perimeter
    }

    /// Area enclosed by the dense contour.
    pub fn area(&self) -> f64 {
        self.0.contour.area
    }

    /// Pixel counts of the mask components that were dropped (largest first); empty for
    /// polygons and single-component masks.
    pub fn dropped_components(&self) -> &[usize] {
        &self.0.dropped
    }

    /// Number of hole pixels that were filled in the mask.
    pub fn holes_filled(&self) -> usize {
        self.0.holes_filled
    }

    /// γ-samples: the smallest set of contour points such that every contour point `p` has a
    /// sample `q` with `|p − q| <= gamma · LFS(q)`. Indices into [`Shape::contour`], increasing.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless `0 < gamma < 1`.
    pub fn gamma_samples(&self, gamma: f64) -> Result<Vec<usize>> {
        let key = gamma.to_bits();
        // A poisoned lock only means another thread panicked mid-insert: recompute.
        if let Ok(cache) = self.0.sample_cache.lock() {
            if let Some((_, s)) = cache.iter().find(|(k, _)| *k == key) {
                return Ok(s.clone());
            }
        }
        let s = sampling::gamma_sample(&self.0.contour.points, &self.0.lfs, gamma)?;
        if let Ok(mut cache) = self.0.sample_cache.lock() {
            if cache.len() >= SAMPLE_CACHE {
                cache.remove(0);
            }
            cache.push((key, s.clone()));
        }
        Ok(s)
    }

    /// `n` samples evenly spaced in arc length, starting at the canonical start point.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless `1 <= n <=` the number of contour points.
    pub fn even_samples(&self, n: usize) -> Result<Vec<usize>> {
        sampling::even_sample(&self.0.contour.points, n)
    }

    /// `n` samples at curvature maxima (the paper's Fig. 1 comparison).
    ///
    /// # Errors
    /// As [`Shape::even_samples`].
    pub fn curvature_samples(&self, n: usize) -> Result<Vec<usize>> {
        sampling::curvature_sample(&self.0.contour.points, n)
    }

    /// What matching needs from this shape: the given samples, the endings and their tangents,
    /// and the shape contexts of all of them.
    ///
    /// # Errors
    /// As [`MatchInput::new`].
    pub fn match_input(
        &self,
        samples: Vec<usize>,
        params: &ShapeContextParams,
    ) -> Result<MatchInput> {
        let axis = &self.0.skeleton.interior;
        MatchInput::new(
            self.0.contour.points.clone(),
            samples,
            self.endings(),
            axis.tangents.clone(),
            params,
        )
    }

    /// [`Shape::match_input`], and with `table` its table of descriptors for any rotation, the
    /// input's own descriptors binned from it ([`MatchInput::with_turnable`]): for a match that
    /// turns the input.
    ///
    /// # Errors
    /// As [`MatchInput::new`].
    pub(crate) fn match_input_with_table(
        &self,
        samples: Vec<usize>,
        params: &ShapeContextParams,
        table: bool,
    ) -> Result<(MatchInput, Option<crate::matching::Turnable>)> {
        if !table {
            return self.match_input(samples, params).map(|input| (input, None));
        }
        let (input, table) = MatchInput::with_turnable(
            self.0.contour.points.clone(),
            samples,
            self.endings(),
            self.0.skeleton.interior.tangents.clone(),
            params,
        )?;
        Ok((input, Some(table)))
    }

    /// The positions of the medial axis's endings.
    fn endings(&self) -> Vec<Point> {
        let axis = &self.0.skeleton.interior;
        axis.endings.iter().map(|&v| axis.vertices[v]).collect()
    }
}
