//! From pixels to a clean binary mask: decoding, the foreground rule, and the largest component.
//!
//! What a user needs to know is on [`MaskParams`] (the stage is used through the crate root).

use std::path::Path;

use crate::error::{Error, Result};

mod component;
#[cfg(test)]
mod reference;
#[cfg(test)]
mod tests;
mod threshold;

pub use component::{largest_component, Component};
use threshold::{foreground, with_alpha};

/// A binary image: `true` is foreground (the object), `false` background.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Mask {
    width: usize,
    height: usize,
    data: Vec<bool>,
}

impl Mask {
    /// A mask of `width` columns and `height` rows from row-major data (`data[y * width + x]`).
    ///
    /// # Errors
    /// [`Error::InvalidInput`] if `width` or `height` is zero or `data.len() != width * height`.
    pub fn new(width: usize, height: usize, data: Vec<bool>) -> Result<Mask> {
        check_size(width, height, data.len())?;
        Ok(Mask {
            width,
            height,
            data,
        })
    }

    /// Number of columns.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Number of rows.
    pub fn height(&self) -> usize {
        self.height
    }

    /// The pixel at column `x`, row `y`. Pixels outside the mask are background (`false`).
    pub fn get(&self, x: usize, y: usize) -> bool {
        x < self.width && y < self.height && self.data[y * self.width + x]
    }

    /// The row-major pixels, `data[y * width + x]`.
    pub fn data(&self) -> &[bool] {
        &self.data
    }

    /// Number of foreground pixels.
    pub fn count(&self) -> usize {
        count_true(&self.data)
    }
}

/// Borrowed row-major pixels of one of the supported types (what numpy arrays and decoded images
/// hold).
#[derive(Clone, Copy, Debug)]
pub enum Pixels<'a> {
    /// Boolean pixels: `true` is foreground.
    Bool(&'a [bool]),
    /// 8-bit unsigned pixels.
    U8(&'a [u8]),
    /// 16-bit unsigned pixels.
    U16(&'a [u16]),
    /// 32-bit unsigned pixels.
    U32(&'a [u32]),
    /// 32-bit signed pixels.
    I32(&'a [i32]),
    /// 64-bit signed pixels.
    I64(&'a [i64]),
    /// 64-bit unsigned pixels (numpy's `uint64`: values up to 2⁶⁴ − 1, compared exactly).
    U64(&'a [u64]),
    /// 32-bit float pixels.
    F32(&'a [f32]),
    /// 64-bit float pixels.
    F64(&'a [f64]),
}

impl Pixels<'_> {
    /// Number of pixels.
    pub fn len(&self) -> usize {
        match self {
            Pixels::Bool(v) => v.len(),
            Pixels::U8(v) => v.len(),
            Pixels::U16(v) => v.len(),
            Pixels::U32(v) => v.len(),
            Pixels::I32(v) => v.len(),
            Pixels::I64(v) => v.len(),
            Pixels::U64(v) => v.len(),
            Pixels::F32(v) => v.len(),
            Pixels::F64(v) => v.len(),
        }
    }

    /// `true` if there are no pixels.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// How [`binarize`] and [`read_mask`] pick the foreground (the rule is below).
///
/// From pixels to a clean binary mask: decoding, the foreground rule, and the largest component.
///
/// # The foreground rule
///
/// [`binarize`] (and [`read_mask`], which decodes a file and then applies the same rule) decides
/// which pixels are the object. Without options it does what users of mask files mean:
///
/// - **`label` given**: foreground = pixels equal to `label` (bool pixels count as 0/1).
/// - **`threshold` given**: foreground = pixels with value `> threshold`.
///   Giving both `label` and `threshold` is an [`Error::InvalidParameter`].
/// - **bool** pixels: `true` is foreground.
/// - **integer** pixels taking exactly two distinct values: the larger value is foreground
///   (so 0/1 and 0/255 masks both work). More than two values: the image is grey-scale and is
///   thresholded by Otsu's method (exact, on the distinct values; no binning), bright
///   (`value > t`) is foreground. A caller with a label image passes `label`.
/// - **float** pixels: all values in `[0, 1]` and exactly two distinct values: the larger is
///   foreground; otherwise Otsu as for integers. NaN pixels are an [`Error::InvalidInput`] naming
///   the first bad pixel `(x, y)` (always); infinite pixels are rejected the same way unless
///   `label` or `threshold` is given.
/// - **a single-valued image** (no contrast): the value `0` (or `false`) is all background, any
///   other value is all foreground; so it always ends in [`Error::EmptyMask`] or
///   [`Error::FullMask`].
/// - **`invert`** flips the decision above.
/// - Afterwards: no foreground pixel → [`Error::EmptyMask`]; no background pixel →
///   [`Error::FullMask`].
///
/// For image files, 16-bit images stay 16-bit and 32-bit float images stay float. With an alpha
/// channel, a **transparent pixel (alpha below half of its maximum) is background**, always (also
/// with `invert`); the rule above is then applied to the luminance of the opaque pixels only, and
/// if those all have the same luminance (a one-colour sprite on a transparent background) they
/// are the foreground. **Colour** (an RGB or palette image with a pixel whose channels differ) is
/// a photograph, not a mask: without a transparent pixel and without a `threshold` it is refused
/// ([`Error::ColourImage`]) — the automatic rule would otherwise threshold its luminance into an
/// arbitrary shape. With a `threshold` (or transparency) its luminance (Rec. 709 weights) is used.
/// An RGB file whose pixels are all grey (a mask saved as RGB) is a grey image.
///
/// Coordinates: `x` is the column, `y` the row; the data is row-major, `data[y * width + x]`.
#[non_exhaustive]
#[derive(Clone, Debug, Default)]
pub struct MaskParams {
    /// Foreground = pixels with value `> threshold`. `None` (default): automatic rule.
    pub threshold: Option<f64>,
    /// Foreground = pixels equal to `label` (for label images). `None` (default): automatic rule.
    pub label: Option<i64>,
    /// Flip foreground and background after the rule (default `false`).
    pub invert: bool,
}

impl MaskParams {
    /// Sets [`MaskParams::threshold`].
    pub fn with_threshold(mut self, threshold: f64) -> Self {
        self.threshold = Some(threshold);
        self
    }

    /// Sets [`MaskParams::label`].
    pub fn with_label(mut self, label: i64) -> Self {
        self.label = Some(label);
        self
    }

    /// Sets [`MaskParams::invert`].
    pub fn with_invert(mut self, invert: bool) -> Self {
        self.invert = invert;
        self
    }

    fn validate(&self) -> Result<()> {
        if self.label.is_some() && self.threshold.is_some() {
            return Err(Error::param(
                "label",
                "give either `label` or `threshold`, not both",
            ));
        }
        if let Some(t) = self.threshold {
            if !t.is_finite() {
                return Err(Error::param(
                    "threshold",
                    format!("must be finite, got {t}"),
                ));
            }
        }
        Ok(())
    }
}

/// Turns pixels into a [`Mask`] by the foreground rule of [`MaskParams`].
///
/// # Errors
/// [`Error::InvalidInput`] for a zero size, `width * height != pixels.len()`, or a NaN (or, for the
/// automatic rule, infinite) pixel; [`Error::InvalidParameter`] for both `label` and `threshold`
/// or a non-finite threshold; [`Error::EmptyMask`] / [`Error::FullMask`] when no pixel is
/// foreground / background.
///
/// # Runtime
/// O(n) for bool, u8, u16 and two-valued images; O(n log n) (a sort) for Otsu on wider types.
pub fn binarize(
    pixels: Pixels<'_>,
    width: usize,
    height: usize,
    params: &MaskParams,
) -> Result<Mask> {
    check_size(width, height, pixels.len())?;
    params.validate()?;
    let data = match pixels {
        Pixels::Bool(v) => foreground(v, width, None, params)?,
        Pixels::U8(v) => foreground(v, width, None, params)?,
        Pixels::U16(v) => foreground(v, width, None, params)?,
        Pixels::U32(v) => foreground(v, width, None, params)?,
        Pixels::I32(v) => foreground(v, width, None, params)?,
        Pixels::I64(v) => foreground(v, width, None, params)?,
        Pixels::U64(v) => foreground(v, width, None, params)?,
        Pixels::F32(v) => foreground(v, width, None, params)?,
        Pixels::F64(v) => foreground(v, width, None, params)?,
    };
    finish(width, height, data)
}

/// Reads an image file (PNG, GIF, BMP, TIFF, JPEG, PNM) and applies the foreground rule of the
/// [`MaskParams`] (16-bit kept, transparent pixels are background, colour only with a
/// threshold or transparency).
///
/// # Errors
/// [`Error::Io`] if the file cannot be read (missing, permissions); [`Error::Image`] if it is not
/// a decodable image (unknown format, truncated, corrupt); [`Error::ColourImage`] for a colour
/// image with no transparent pixel and no `threshold`; otherwise as [`binarize`].
///
/// # Runtime
/// Decoding plus O(n) (O(n log n) for Otsu on float images).
pub fn read_mask(path: &Path, params: &MaskParams) -> Result<Mask> {
    use image::DynamicImage as D;
    params.validate()?;
    let bytes = std::fs::read(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let img_err = |source| Error::Image {
        path: path.to_path_buf(),
        source,
    };
    if bytes.is_empty() {
        return Err(img_err(image::ImageError::IoError(std::io::Error::new(
            std::io::ErrorKind::UnexpectedEof,
            "the file is empty (0 bytes)",
        ))));
    }
    let mut reader = image::ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
    if reader.format().is_none() {
        if let Ok(f) = image::ImageFormat::from_path(path) {
            reader.set_format(f);
        }
    }
    let img = reader.decode().map_err(img_err)?;
    let (w, h) = (img.width() as usize, img.height() as usize);
    check_size(w, h, w.saturating_mul(h))?;
    // A colour photograph is refused unless asked for (a threshold) or a sprite (transparency).
    let refuse = |kind: &'static str, colour: bool, transparent: bool| -> Result<()> {
        if colour && !transparent && params.threshold.is_none() {
            return Err(Error::ColourImage { kind });
        }
        Ok(())
    };
    let grey3 = |c: &[u8]| c[0] == c[1] && c[1] == c[2];
    let data = match img {
        D::ImageLuma8(b) => foreground(b.as_raw(), w, None, params)?,
        D::ImageLuma16(b) => foreground(b.as_raw(), w, None, params)?,
        D::ImageLumaA8(b) => {
            let (l, a): (Vec<u8>, Vec<bool>) = b
                .as_raw()
                .chunks_exact(2)
                .map(|c| (c[0], c[1] < 128))
                .unzip();
            with_alpha(&l, w, a, params)?
        }
        D::ImageLumaA16(b) => {
            let (l, a): (Vec<u16>, Vec<bool>) = b
                .as_raw()
                .chunks_exact(2)
                .map(|c| (c[0], c[1] < 32768))
                .unzip();
            with_alpha(&l, w, a, params)?
        }
        D::ImageRgb8(b) => {
            let px = b.as_raw();
            refuse("RGB", !px.chunks_exact(3).all(grey3), false)?;
            let l: Vec<u8> = px.chunks_exact(3).map(luma8).collect();
            foreground(&l, w, None, params)?
        }
        D::ImageRgba8(b) => {
            let px = b.as_raw();
            let (l, a): (Vec<u8>, Vec<bool>) =
                px.chunks_exact(4).map(|c| (luma8(c), c[3] < 128)).unzip();
            let colour = !px.chunks_exact(4).all(|c| grey3(&c[..3]));
            refuse("RGBA, every pixel opaque", colour, a.contains(&true))?;
            with_alpha(&l, w, a, params)?
        }
        D::ImageRgb16(b) => {
            let px = b.as_raw();
            let colour = !px.chunks_exact(3).all(|c| c[0] == c[1] && c[1] == c[2]);
            refuse("16-bit RGB", colour, false)?;
            let l: Vec<u16> = px.chunks_exact(3).map(luma16).collect();
            foreground(&l, w, None, params)?
        }
        D::ImageRgba16(b) => {
            let px = b.as_raw();
            let (l, a): (Vec<u16>, Vec<bool>) = px
                .chunks_exact(4)
                .map(|c| (luma16(c), c[3] < 32768))
                .unzip();
            let colour = !px.chunks_exact(4).all(|c| c[0] == c[1] && c[1] == c[2]);
            refuse("16-bit RGBA, every pixel opaque", colour, a.contains(&true))?;
            with_alpha(&l, w, a, params)?
        }
        D::ImageRgb32F(b) => {
            let px = b.as_raw();
            let colour = !px.chunks_exact(3).all(|c| c[0] == c[1] && c[1] == c[2]);
            refuse("float RGB", colour, false)?;
            let l: Vec<f32> = px.chunks_exact(3).map(lumaf).collect();
            foreground(&l, w, None, params)?
        }
        other => {
            // Rgba32F and any future variant.
            let b = other.into_rgba32f();
            let px = b.as_raw();
            let (l, a): (Vec<f32>, Vec<bool>) = px
                .chunks_exact(4)
                .map(|c| (lumaf(c), c[3].is_nan() || c[3] < 0.5))
                .unzip();
            let colour = !px.chunks_exact(4).all(|c| c[0] == c[1] && c[1] == c[2]);
            refuse("float RGBA, every pixel opaque", colour, a.contains(&true))?;
            with_alpha(&l, w, a, params)?
        }
    };
    finish(w, h, data)
}

fn check_size(width: usize, height: usize, len: usize) -> Result<()> {
    if width == 0 || height == 0 {
        return Err(Error::InvalidInput(format!(
            "mask size {width}x{height} is empty"
        )));
    }
    match width.checked_mul(height) {
        Some(n) if n == len => Ok(()),
        _ => Err(Error::InvalidInput(format!(
            "mask of {width}x{height} pixels needs {} values, got {len}",
            width as u128 * height as u128
        ))),
    }
}

fn finish(width: usize, height: usize, data: Vec<bool>) -> Result<Mask> {
    let fg = count_true(&data);
    if fg == 0 {
        return Err(Error::EmptyMask);
    }
    if fg == data.len() {
        return Err(Error::FullMask);
    }
    Mask::new(width, height, data)
}

/// Number of `true` values, in blocks whose byte sums cannot overflow (vectorises).
fn count_true(data: &[bool]) -> usize {
    data.chunks(255)
        .map(|c| c.iter().fold(0u8, |acc, &b| acc + u8::from(b)) as usize)
        .sum()
}

fn luma8(c: &[u8]) -> u8 {
    ((2126 * c[0] as u32 + 7152 * c[1] as u32 + 722 * c[2] as u32 + 5000) / 10000) as u8
}

fn luma16(c: &[u16]) -> u16 {
    ((2126 * c[0] as u64 + 7152 * c[1] as u64 + 722 * c[2] as u64 + 5000) / 10000) as u16
}

fn lumaf(c: &[f32]) -> f32 {
    0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]
}
