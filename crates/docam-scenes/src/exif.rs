//! The EXIF a scene's photo would carry: an orientation tag and a 35 mm-equivalent focal length on
//! some scenes. Scenes are rendered in displayed pixels (what a viewer shows after applying the
//! orientation); [`stored_image`] gives the pixel layout a camera would have written under the tag.
//!
//! Writing the tags into files is for `docam::io`: until its EXIF writer exists, the tags live in
//! the ground truth only, and the files hold the displayed pixels without EXIF.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use docam::image::Image;

use crate::SceneError;

/// The EXIF Orientation tag (0x0112) values a phone writes: how the stored pixels are turned for
/// display.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(try_from = "u16", into = "u16")]
pub enum Orientation {
    /// 1: stored as displayed.
    Normal,
    /// 3: stored upside down; displayed after a 180° turn.
    Rotate180,
    /// 6: the stored rows are the displayed columns from the right (the stored top is the
    /// displayed right side); displayed after turning the stored image 90° clockwise.
    Rotate90Cw,
    /// 8: the stored top is the displayed left side; displayed after turning the stored image
    /// 90° counter-clockwise.
    Rotate90Ccw,
}

impl From<Orientation> for u16 {
    fn from(o: Orientation) -> u16 {
        match o {
            Orientation::Normal => 1,
            Orientation::Rotate180 => 3,
            Orientation::Rotate90Cw => 6,
            Orientation::Rotate90Ccw => 8,
        }
    }
}

impl TryFrom<u16> for Orientation {
    type Error = SceneError;

    fn try_from(v: u16) -> Result<Self, SceneError> {
        match v {
            1 => Ok(Orientation::Normal),
            3 => Ok(Orientation::Rotate180),
            6 => Ok(Orientation::Rotate90Cw),
            8 => Ok(Orientation::Rotate90Ccw),
            _ => Err(SceneError::UnsupportedOrientation(v)),
        }
    }
}

impl Orientation {
    /// Whether stored width and height are the displayed height and width.
    #[must_use]
    pub fn swaps_axes(self) -> bool {
        matches!(self, Orientation::Rotate90Cw | Orientation::Rotate90Ccw)
    }

    /// The stored-pixel position of the displayed point `p` (pixels, (0, 0) at the centre of the
    /// top-left pixel) in a displayed image of `width × height` pixels. Exact for any real point,
    /// so it maps corners as well as pixel centres.
    ///
    /// ```
    /// use docam_scenes::Orientation;
    /// use nalgebra::Vector2;
    /// // Orientation 6: the displayed top-right pixel is the stored top-left one.
    /// let p = Orientation::Rotate90Cw.stored_point(&Vector2::new(599.0, 0.0), 600, 800);
    /// assert_eq!(p, Vector2::new(0.0, 0.0));
    /// ```
    #[must_use]
    pub fn stored_point(self, p: &Vector2<f64>, width: u32, height: u32) -> Vector2<f64> {
        let (w1, h1) = (f64::from(width) - 1.0, f64::from(height) - 1.0);
        match self {
            Orientation::Normal => *p,
            Orientation::Rotate180 => Vector2::new(w1 - p.x, h1 - p.y),
            // Stored row y_s is displayed column w1 − y_s; stored column x_s is displayed row x_s.
            Orientation::Rotate90Cw => Vector2::new(p.y, w1 - p.x),
            // Stored row y_s is displayed column y_s; stored column x_s is displayed row h1 − x_s.
            Orientation::Rotate90Ccw => Vector2::new(h1 - p.y, p.x),
        }
    }
}

/// The rule turning a focal length in pixels into the 35 mm-equivalent focal length of EXIF tag
/// FocalLengthIn35mmFilm (0xA405): by the diagonal, f₃₅ = f_px · 43.2666 / √(w² + h²), 43.2666 mm
/// being the diagonal of the 36 × 24 mm frame. The tag holds f₃₅ rounded to whole millimetres.
pub const FOCAL_35MM_RULE: &str = "diagonal: f35 = f_px * 43.2666 / hypot(width, height)";

/// The diagonal of the 36 × 24 mm film frame (mm).
pub const FILM_DIAGONAL_MM: f64 = 43.266_615_305_567_87;

/// The EXIF tags a scene's photo would carry.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Exif {
    /// The Orientation tag, when the photo has one.
    pub orientation: Option<Orientation>,
    /// FocalLengthIn35mmFilm (mm, whole), when the photo has it; from the true focal length by
    /// [`FOCAL_35MM_RULE`].
    pub focal_length_35mm: Option<u16>,
}

/// The 35 mm-equivalent focal length (mm, unrounded) of a focal length of `focal_px` pixels in an
/// image of `width × height` pixels, by [`FOCAL_35MM_RULE`].
///
/// ```
/// use docam_scenes::exif::focal_35mm;
/// // A 4000 × 3000 photo with f = 3000 px: 3000 · 43.27 / 5000 ≈ 26 mm.
/// assert!((focal_35mm(3000.0, 4000, 3000) - 25.96).abs() < 0.01);
/// ```
#[must_use]
pub fn focal_35mm(focal_px: f64, width: u32, height: u32) -> f64 {
    focal_px * FILM_DIAGONAL_MM / f64::from(width).hypot(f64::from(height))
}

/// The pixels a camera would store for the `displayed` image under orientation `o`: viewing the
/// result with the tag applied gives `displayed` back. Pixel (x, y) of `displayed` lands at
/// [`Orientation::stored_point`] of (x, y).
///
/// ```
/// use docam::image::{Image, PixelFormat};
/// use docam_scenes::{Orientation, exif::stored_image};
/// let shown = Image::from_fn(3, 2, PixelFormat::Gray, |x, y, p| p[0] = (10 * y + x) as u8)?;
/// let stored = stored_image(&shown, Orientation::Rotate90Cw)?;
/// assert_eq!((stored.width(), stored.height()), (2, 3));
/// assert_eq!(stored.pixel(0, 0), shown.pixel(2, 0));
/// # Ok::<(), docam_scenes::SceneError>(())
/// ```
///
/// Errors: none for a valid image ([`SceneError::Image`] cannot occur for a size that already
/// exists, but is passed on rather than hidden).
pub fn stored_image(displayed: &Image, o: Orientation) -> Result<Image, SceneError> {
    let (w, h) = (displayed.width(), displayed.height());
    let (sw, sh) = if o.swaps_axes() { (h, w) } else { (w, h) };
    let c = displayed.channels();
    let src = displayed.data();
    let (wu, hu) = (w as usize, h as usize);
    let image = Image::from_fn(sw, sh, displayed.format(), |xs, ys, px| {
        let (xs, ys) = (xs as usize, ys as usize);
        // The displayed pixel shown at stored (xs, ys): the inverse of `stored_point`.
        let (xd, yd) = match o {
            Orientation::Normal => (xs, ys),
            Orientation::Rotate180 => (wu - 1 - xs, hu - 1 - ys),
            Orientation::Rotate90Cw => (wu - 1 - ys, xs),
            Orientation::Rotate90Ccw => (ys, hu - 1 - xs),
        };
        let at = (yd * wu + xd) * c;
        if let Some(s) = src.get(at..at + c) {
            px.copy_from_slice(s);
        }
    })?;
    Ok(image)
}

#[cfg(test)]
mod tests {
    use super::*;
    use docam::image::PixelFormat;

    #[test]
    fn every_displayed_pixel_lands_where_stored_point_says() {
        let shown = Image::from_fn(5, 3, PixelFormat::Rgb, |x, y, p| {
            p.copy_from_slice(&[x as u8, y as u8, 7])
        })
        .unwrap();
        for o in [
            Orientation::Normal,
            Orientation::Rotate180,
            Orientation::Rotate90Cw,
            Orientation::Rotate90Ccw,
        ] {
            let stored = stored_image(&shown, o).unwrap();
            for y in 0..3 {
                for x in 0..5 {
                    let s = o.stored_point(&Vector2::new(f64::from(x), f64::from(y)), 5, 3);
                    assert_eq!(
                        stored.pixel(s.x as u32, s.y as u32),
                        shown.pixel(x, y),
                        "{o:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn orientation_tags_round_trip_and_others_are_refused() {
        for v in [1u16, 3, 6, 8] {
            assert_eq!(u16::from(Orientation::try_from(v).unwrap()), v);
        }
        assert_eq!(
            Orientation::try_from(2),
            Err(SceneError::UnsupportedOrientation(2))
        );
    }
}
