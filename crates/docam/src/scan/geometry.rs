//! The output's size in pixels.

use nalgebra::Vector2;

use crate::rectify::MM_PER_INCH;

/// The output's size in pixels (width, height) for a page of `aspect` (height / width):
/// - physical size known (`physical_mm` = (width, height) in mm): that size at `dpi`;
/// - otherwise the source's resolution is kept without needless upscaling: the longer of each
///   pair of opposite sides of the corners (TL, TR, BR, BL, pixels) gives a lower bound on the
///   width and the height, and the other dimension follows from the aspect.
///
/// Each side is at least one pixel.
///
/// ```
/// use docam::scan::output_size;
/// use nalgebra::Vector2;
/// let v = Vector2::new;
/// let corners = [v(0.0, 0.0), v(100.0, 0.0), v(100.0, 150.0), v(0.0, 150.0)];
/// assert_eq!(output_size(&corners, 1.5, None, 300.0), (100, 150));
/// assert_eq!(output_size(&corners, 2.0, None, 300.0), (100, 200)); // the aspect wins
/// assert_eq!(output_size(&corners, 297.0 / 210.0, Some((210.0, 297.0)), 300.0), (2480, 3508)); // A4
/// ```
#[must_use]
pub fn output_size(
    corners: &[Vector2<f64>; 4],
    aspect: f64,
    physical_mm: Option<(f64, f64)>,
    dpi: f64,
) -> (u32, u32) {
    let (w, h) = match physical_mm {
        Some((width_mm, height_mm)) => {
            (width_mm / MM_PER_INCH * dpi, height_mm / MM_PER_INCH * dpi)
        }
        None => {
            let [tl, tr, br, bl] = corners;
            let across = (tr - tl).norm().max((br - bl).norm());
            let down = (bl - tl).norm().max((br - tr).norm());
            if down >= across * aspect {
                (down / aspect, down)
            } else {
                (across, across * aspect)
            }
        }
    };
    (to_pixels(w), to_pixels(h))
}

/// A length rounded to a whole number of pixels, at least 1 (and saturating).
fn to_pixels(length: f64) -> u32 {
    // `as` saturates for large values and maps NaN to 0.
    (length.round() as u32).max(1)
}
