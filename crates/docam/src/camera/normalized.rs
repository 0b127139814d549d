//! The paper's normalized image units (App. B, Eq. 157): origin at the image centre, unit = half the
//! image width, the axes of the pixel frame.

use nalgebra::{Matrix3, Vector2};

use super::{CameraError, Intrinsics};

/// The normalized frame of a `width` × `height` image (pixels): μ_n = (μ − c) / (W/2), where
/// c = ((W − 1)/2, (H − 1)/2) is the image centre in the pixel convention of CONVENTIONS.md (pixel
/// centres at integers, (0, 0) the top-left pixel). This is the unit of the paper's Eq. 155–156
/// (App. B.3, Eq. 157). As a matrix, μ_n = P_N\[μ\] with
/// `N = [[2/W, 0, −(W−1)/W], [0, 2/W, −(H−1)/W], [0, 0, 1]]`, and K_n = N K.
///
/// ```
/// use docam::camera::NormalizedFrame;
/// use nalgebra::Vector2;
/// let frame = NormalizedFrame::new(752, 480)?;
/// assert_eq!(frame.to_normalized(&Vector2::new(375.5, 239.5)), Vector2::zeros());
/// assert_eq!(frame.to_normalized(&Vector2::new(751.5, 239.5)), Vector2::new(1.0, 0.0));
/// # Ok::<(), docam::camera::CameraError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NormalizedFrame {
    width: u32,
    height: u32,
}

impl NormalizedFrame {
    /// The frame of a `width` × `height` image (pixels, both at least 1).
    ///
    /// ```
    /// use docam::camera::{CameraError, NormalizedFrame};
    /// assert!(NormalizedFrame::new(752, 480).is_ok());
    /// assert_eq!(NormalizedFrame::new(0, 480),
    ///            Err(CameraError::InvalidImageSize { width: 0, height: 480 }));
    /// ```
    pub fn new(width: u32, height: u32) -> Result<Self, CameraError> {
        if width == 0 || height == 0 {
            return Err(CameraError::InvalidImageSize { width, height });
        }
        Ok(Self { width, height })
    }

    /// The image width W (pixels).
    #[must_use]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// The image height H (pixels).
    #[must_use]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The image centre ((W − 1)/2, (H − 1)/2) (pixels).
    #[must_use]
    pub fn centre(&self) -> Vector2<f64> {
        Vector2::new(
            (f64::from(self.width) - 1.0) / 2.0,
            (f64::from(self.height) - 1.0) / 2.0,
        )
    }

    /// The normalized unit, W/2 (pixels).
    #[must_use]
    pub fn unit(&self) -> f64 {
        f64::from(self.width) / 2.0
    }

    /// The length on the sensor of one normalized unit along an axis whose pixel pitch is `pitch`
    /// (length units): (W/2) · pitch. This is the s_x, s_y of Eq. 157 for [`super::focal_from_k`]
    /// with a K in normalized units, e.g. 752/2 · 6e-3 mm.
    ///
    /// ```
    /// use docam::camera::NormalizedFrame;
    /// let frame = NormalizedFrame::new(752, 480)?;
    /// assert!((frame.unit_length(6e-3) - 2.256).abs() < 1e-15);
    /// # Ok::<(), docam::camera::CameraError>(())
    /// ```
    #[must_use]
    pub fn unit_length(&self, pitch: f64) -> f64 {
        self.unit() * pitch
    }

    /// N, mapping pixels to normalized units: μ_n = P_N\[μ\].
    ///
    /// ```
    /// use docam::camera::NormalizedFrame;
    /// use nalgebra::Vector2;
    /// let frame = NormalizedFrame::new(640, 480)?;
    /// let mu = Vector2::new(100.0, 400.0);
    /// assert!((hom::project(&frame.matrix(), &mu).unwrap() - frame.to_normalized(&mu)).norm() < 1e-15);
    /// # Ok::<(), docam::camera::CameraError>(())
    /// ```
    #[must_use]
    pub fn matrix(&self) -> Matrix3<f64> {
        let (a, c) = (1.0 / self.unit(), self.centre());
        Matrix3::new(a, 0.0, -c.x * a, 0.0, a, -c.y * a, 0.0, 0.0, 1.0)
    }

    /// N^-1, mapping normalized units to pixels: μ = P_{N^-1}\[μ_n\].
    ///
    /// ```
    /// use docam::camera::NormalizedFrame;
    /// use nalgebra::Matrix3;
    /// let frame = NormalizedFrame::new(640, 480)?;
    /// assert!((frame.matrix() * frame.inverse_matrix() - Matrix3::identity()).norm() < 1e-15);
    /// # Ok::<(), docam::camera::CameraError>(())
    /// ```
    #[must_use]
    pub fn inverse_matrix(&self) -> Matrix3<f64> {
        let (u, c) = (self.unit(), self.centre());
        Matrix3::new(u, 0.0, c.x, 0.0, u, c.y, 0.0, 0.0, 1.0)
    }

    /// The pixel μ (pixels) in normalized units.
    #[must_use]
    pub fn to_normalized(&self, mu: &Vector2<f64>) -> Vector2<f64> {
        (mu - self.centre()) / self.unit()
    }

    /// The normalized point μ_n in pixels; the inverse of [`NormalizedFrame::to_normalized`].
    ///
    /// ```
    /// use docam::camera::NormalizedFrame;
    /// use nalgebra::Vector2;
    /// let frame = NormalizedFrame::new(752, 480)?;
    /// assert_eq!(frame.to_pixels(&Vector2::new(-1.0, 0.0)), Vector2::new(-0.5, 239.5));
    /// # Ok::<(), docam::camera::CameraError>(())
    /// ```
    #[must_use]
    pub fn to_pixels(&self, mu_n: &Vector2<f64>) -> Vector2<f64> {
        mu_n * self.unit() + self.centre()
    }

    /// Pixel-unit intrinsics in normalized units, K_n = N K: every entry is divided by W/2 and the
    /// principal point is moved to the image centre.
    ///
    /// ```
    /// use docam::camera::{Intrinsics, NormalizedFrame};
    /// let frame = NormalizedFrame::new(752, 480)?;
    /// let k = Intrinsics { fx: 1000.0, fy: 1000.0, skew: 0.0, cx: 375.5, cy: 239.5 };
    /// let kn = frame.normalize_intrinsics(&k);
    /// assert_eq!((kn.fx, kn.cx, kn.cy), (1000.0 / 376.0, 0.0, 0.0));
    /// # Ok::<(), docam::camera::CameraError>(())
    /// ```
    #[must_use]
    pub fn normalize_intrinsics(&self, k: &Intrinsics) -> Intrinsics {
        let (u, c) = (self.unit(), self.centre());
        Intrinsics {
            fx: k.fx / u,
            fy: k.fy / u,
            skew: k.skew / u,
            cx: (k.cx - c.x) / u,
            cy: (k.cy - c.y) / u,
        }
    }

    /// Normalized intrinsics (e.g. the paper's Eq. 156) in pixels, K = N^-1 K_n; the inverse of
    /// [`NormalizedFrame::normalize_intrinsics`].
    ///
    /// ```
    /// use docam::camera::{Intrinsics, NormalizedFrame};
    /// let frame = NormalizedFrame::new(752, 480)?;
    /// let k156 = Intrinsics { fx: 2.6563, fy: 2.6674, skew: -0.0103, cx: -0.0419, cy: -0.0059 };
    /// let k = frame.denormalize_intrinsics(&k156);
    /// assert!((k.fx - 2.6563 * 376.0).abs() < 1e-9);
    /// assert!((k.cx - (375.5 - 0.0419 * 376.0)).abs() < 1e-9);
    /// # Ok::<(), docam::camera::CameraError>(())
    /// ```
    #[must_use]
    pub fn denormalize_intrinsics(&self, k_n: &Intrinsics) -> Intrinsics {
        let (u, c) = (self.unit(), self.centre());
        Intrinsics {
            fx: k_n.fx * u,
            fy: k_n.fy * u,
            skew: k_n.skew * u,
            cx: k_n.cx * u + c.x,
            cy: k_n.cy * u + c.y,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalized_intrinsics_equal_n_times_k() {
        let frame = NormalizedFrame::new(1280, 721).unwrap();
        let k = Intrinsics {
            fx: 1100.0,
            fy: 1080.0,
            skew: 1.5,
            cx: 650.0,
            cy: 370.0,
        };
        let expected = frame.matrix() * k.matrix();
        assert!((frame.normalize_intrinsics(&k).matrix() - expected).norm() < 1e-12);
        let back = frame.denormalize_intrinsics(&frame.normalize_intrinsics(&k));
        assert!((back.matrix() - k.matrix()).norm() < 1e-9);
    }

    #[test]
    fn projection_commutes_with_normalization() {
        // P_N[P_K[p]] = P_{K_n}[p]: normalizing the pixel equals projecting with K_n.
        let frame = NormalizedFrame::new(752, 480).unwrap();
        let k = Intrinsics {
            fx: 900.0,
            fy: 905.0,
            skew: -2.0,
            cx: 360.0,
            cy: 250.0,
        };
        let p = nalgebra::Vector3::new(0.3, -0.2, 2.5);
        let mu = hom::from_homogeneous(&(k.matrix() * p)).unwrap();
        let kn = frame.normalize_intrinsics(&k);
        let mu_n = hom::from_homogeneous(&(kn.matrix() * p)).unwrap();
        assert!((frame.to_normalized(&mu) - mu_n).norm() < 1e-12);
        assert!((frame.to_pixels(&mu_n) - mu).norm() < 1e-9);
    }

    #[test]
    fn corners_of_the_image_sit_at_plus_minus_one_horizontally() {
        let frame = NormalizedFrame::new(752, 480).unwrap();
        // The outer edges of the first and last pixel columns, x = −0.5 and x = W − 0.5.
        assert_eq!(
            frame.to_normalized(&Vector2::new(-0.5, 239.5)),
            Vector2::new(-1.0, 0.0)
        );
        assert_eq!(
            frame.to_normalized(&Vector2::new(751.5, -0.5)),
            Vector2::new(1.0, -240.0 / 376.0)
        );
    }
}
