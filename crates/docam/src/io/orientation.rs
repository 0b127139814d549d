//! The EXIF orientation (tag 0x0112): how the stored pixel rows relate to the displayed image
//! (the pixels are turned by `crate::imgproc`).

use crate::image::{Image, ImageError};
use crate::imgproc::Dihedral;

/// The eight values of the EXIF/TIFF Orientation tag 0x0112 (TIFF 6.0; Exif): how the stored
/// pixel rows relate to the displayed image.
///
/// A camera held upright or sideways stores its sensor rows as they are and records in this tag
/// how to turn them for display. docam works in the **displayed** image throughout:
/// [`super::read_image`] turns the pixels with [`Orientation::apply`], so corners, reports and
/// outputs are in the pixels a person sees. The TIFF definition names, for each value, where the
/// stored 0th row and 0th column appear in the displayed image; the variant documents give that
/// and the transform that turns the stored pixels into the displayed ones. The point maps are in
/// the pixel convention of CONVENTIONS.md (x right, y down, (0, 0) at the centre of the top-left
/// pixel), so a flip of a w-pixel-wide image is x ↦ w − 1 − x.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Orientation {
    /// 1: row 0 at the top, column 0 at the left: stored as displayed.
    #[default]
    Normal,
    /// 2: row 0 at the top, column 0 at the right: mirrored left–right.
    FlipHorizontal,
    /// 3: row 0 at the bottom, column 0 at the right: turned by 180°.
    Rotate180,
    /// 4: row 0 at the bottom, column 0 at the left: mirrored top–bottom.
    FlipVertical,
    /// 5: row 0 at the left, column 0 at the top: transposed (mirrored about the main diagonal).
    Transpose,
    /// 6: row 0 at the right, column 0 at the top: displayed after turning 90° clockwise.
    Rotate90,
    /// 7: row 0 at the right, column 0 at the bottom: transverse (mirrored about the
    /// anti-diagonal).
    Transverse,
    /// 8: row 0 at the left, column 0 at the bottom: displayed after turning 90°
    /// counter-clockwise (270° clockwise).
    Rotate270,
}

impl Orientation {
    /// The orientation of an EXIF Orientation value 1–8, or `None` for any other value.
    ///
    /// ```
    /// use docam::io::Orientation;
    /// assert_eq!(Orientation::from_exif(6), Some(Orientation::Rotate90));
    /// assert_eq!(Orientation::from_exif(9), None);
    /// ```
    #[must_use]
    pub const fn from_exif(value: u32) -> Option<Self> {
        Some(match value {
            1 => Orientation::Normal,
            2 => Orientation::FlipHorizontal,
            3 => Orientation::Rotate180,
            4 => Orientation::FlipVertical,
            5 => Orientation::Transpose,
            6 => Orientation::Rotate90,
            7 => Orientation::Transverse,
            8 => Orientation::Rotate270,
            _ => return None,
        })
    }

    /// The EXIF Orientation value, 1–8.
    ///
    /// ```
    /// use docam::io::Orientation;
    /// assert_eq!(Orientation::Rotate270.exif_value(), 8);
    /// ```
    #[must_use]
    pub const fn exif_value(self) -> u8 {
        match self {
            Orientation::Normal => 1,
            Orientation::FlipHorizontal => 2,
            Orientation::Rotate180 => 3,
            Orientation::FlipVertical => 4,
            Orientation::Transpose => 5,
            Orientation::Rotate90 => 6,
            Orientation::Transverse => 7,
            Orientation::Rotate270 => 8,
        }
    }

    /// Whether displayed width and height are the stored height and width (values 5–8).
    #[must_use]
    pub const fn swaps_axes(self) -> bool {
        self.transform().swaps_axes()
    }

    /// The orientation that undoes this one: `o.inverse().apply(o.apply(img)) == img`. A stored
    /// image for a wanted displayed image `d` and tag `o` is `o.inverse().apply(d)`.
    ///
    /// ```
    /// use docam::io::Orientation;
    /// assert_eq!(Orientation::Rotate90.inverse(), Orientation::Rotate270);
    /// assert_eq!(Orientation::Transpose.inverse(), Orientation::Transpose);
    /// ```
    #[must_use]
    pub const fn inverse(self) -> Self {
        match self {
            Orientation::Rotate90 => Orientation::Rotate270,
            Orientation::Rotate270 => Orientation::Rotate90,
            other => other,
        }
    }

    /// The displayed (width, height) of a stored `width × height` image (pixels).
    #[must_use]
    pub const fn displayed_size(self, width: u32, height: u32) -> (u32, u32) {
        self.transform().output_size(width, height)
    }

    /// The displayed position of the stored point (x, y) of a stored `width × height` image
    /// (pixels, CONVENTIONS.md; any real point, not only pixel centres).
    ///
    /// ```
    /// use docam::io::Orientation;
    /// // Turned 90° clockwise for display, the stored top-left pixel shows at the top right.
    /// assert_eq!(Orientation::Rotate90.stored_to_displayed(0.0, 0.0, 4, 3), (2.0, 0.0));
    /// ```
    #[must_use]
    pub fn stored_to_displayed(self, x: f64, y: f64, width: u32, height: u32) -> (f64, f64) {
        self.transform().forward(x, y, width, height)
    }

    /// The stored position of the displayed point (x, y), for a **stored** `width × height` image
    /// (pixels); the inverse of [`Orientation::stored_to_displayed`].
    ///
    /// ```
    /// use docam::io::Orientation;
    /// let (x, y) = Orientation::Transverse.stored_to_displayed(1.25, 0.5, 4, 3);
    /// assert_eq!(Orientation::Transverse.displayed_to_stored(x, y, 4, 3), (1.25, 0.5));
    /// ```
    #[must_use]
    pub fn displayed_to_stored(self, x: f64, y: f64, width: u32, height: u32) -> (f64, f64) {
        self.transform().backward(x, y, width, height)
    }

    /// The transform from the stored pixels to the displayed ones.
    const fn transform(self) -> Dihedral {
        match self {
            Orientation::Normal => Dihedral::Identity,
            Orientation::FlipHorizontal => Dihedral::FlipHorizontal,
            Orientation::Rotate180 => Dihedral::Rotate180,
            Orientation::FlipVertical => Dihedral::FlipVertical,
            Orientation::Transpose => Dihedral::Transpose,
            Orientation::Rotate90 => Dihedral::Rotate90,
            Orientation::Transverse => Dihedral::Transverse,
            Orientation::Rotate270 => Dihedral::Rotate270,
        }
    }

    /// The displayed image of the stored pixels `image`: turned and/or mirrored so that the
    /// stored 0th row and column land where this orientation says. [`Orientation::Normal`]
    /// returns `image` unchanged without copying.
    ///
    /// ```
    /// use docam::image::{Image, PixelFormat};
    /// use docam::io::Orientation;
    /// let stored = Image::from_vec(3, 1, PixelFormat::Gray, vec![1, 2, 3])?;
    /// let shown = Orientation::Rotate90.apply(stored)?;
    /// assert_eq!((shown.width(), shown.height()), (1, 3));
    /// assert_eq!(shown.data(), &[1, 2, 3]);
    /// # Ok::<(), docam::image::ImageError>(())
    /// ```
    ///
    /// # Errors
    /// Only [`ImageError`] from building the output, which has the input's byte count and so
    /// cannot fail for a valid input.
    pub fn apply(self, image: Image) -> Result<Image, ImageError> {
        self.transform().apply(image)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::image::PixelFormat;

    const ALL: [Orientation; 8] = [
        Orientation::Normal,
        Orientation::FlipHorizontal,
        Orientation::Rotate180,
        Orientation::FlipVertical,
        Orientation::Transpose,
        Orientation::Rotate90,
        Orientation::Transverse,
        Orientation::Rotate270,
    ];

    #[test]
    fn exif_values_round_trip_and_outside_values_are_refused() {
        for o in ALL {
            assert_eq!(Orientation::from_exif(u32::from(o.exif_value())), Some(o));
        }
        assert_eq!(Orientation::from_exif(0), None);
        assert_eq!(Orientation::from_exif(9), None);
    }

    #[test]
    fn applying_moves_each_pixel_to_its_displayed_position() {
        // Sizes below and across the copy's tile size; gray, RGB and RGBA.
        for (w, h, format) in [
            (5u32, 3u32, PixelFormat::Rgb),
            (150, 70, PixelFormat::Rgba),
            (129, 200, PixelFormat::Gray),
        ] {
            // Distinct-looking bytes per pixel (a multiplicative hash of x and y).
            let value = |x: u32, y: u32| {
                (x.wrapping_mul(2_654_435_761) ^ y.wrapping_mul(40_503)).to_le_bytes()
            };
            let c = format.channels();
            let stored = Image::from_fn(w, h, format, |x, y, p| {
                p.copy_from_slice(&value(x, y)[..c]);
            })
            .unwrap();
            for o in ALL {
                let shown = o.apply(stored.clone()).unwrap();
                assert_eq!((shown.width(), shown.height()), o.displayed_size(w, h));
                for y in 0..h {
                    for x in 0..w {
                        let (xd, yd) = o.stored_to_displayed(f64::from(x), f64::from(y), w, h);
                        assert_eq!(
                            shown.pixel(xd as u32, yd as u32),
                            Some(&value(x, y)[..c]),
                            "{o:?} {w}×{h} {format:?} at stored ({x}, {y})"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn inverse_undoes_apply_and_the_point_maps_are_inverse() {
        let img =
            Image::from_fn(4, 7, PixelFormat::Gray, |x, y, p| p[0] = (x * 10 + y) as u8).unwrap();
        for o in ALL {
            let shown = o.apply(img.clone()).unwrap();
            assert_eq!(o.inverse().apply(shown).unwrap(), img, "{o:?}");
            let (xd, yd) = o.stored_to_displayed(1.5, -0.25, 4, 7);
            assert_eq!(o.displayed_to_stored(xd, yd, 4, 7), (1.5, -0.25), "{o:?}");
        }
    }
}
