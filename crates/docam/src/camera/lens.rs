//! A calibrated camera: intrinsics K, lens distortion and the image size they were estimated for.

use nalgebra::Vector2;

use super::{CameraError, Distortion, Intrinsics};

/// What a calibration produces and a camera file holds: K (pixels), the distortion of the
/// normalized coordinates (see [`Distortion`]) and the image size (pixels) K refers to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LensCamera {
    /// K in pixels (CONVENTIONS.md's pixel convention).
    pub intrinsics: Intrinsics,
    /// Distortion of normalized image coordinates.
    pub distortion: Distortion,
    /// Image width (pixels) the parameters refer to.
    pub width: u32,
    /// Image height (pixels) the parameters refer to.
    pub height: u32,
}

impl LensCamera {
    /// The camera for an image of `width × height` pixels: this one for its calibrated size,
    /// with K scaled for the calibrated image resized (same aspect within a pixel; pixel edges
    /// scale, CONVENTIONS.md). The distortion, a function of normalized coordinates, is the same.
    ///
    /// ```
    /// use docam::camera::{Distortion, Intrinsics, LensCamera};
    /// let camera = LensCamera {
    ///     intrinsics: Intrinsics { fx: 800.0, fy: 800.0, skew: 0.0, cx: 319.5, cy: 239.5 },
    ///     distortion: Distortion::radial(-0.3, 0.1),
    ///     width: 640,
    ///     height: 480,
    /// };
    /// let half = camera.for_image(320, 240)?;
    /// assert_eq!((half.intrinsics.fx, half.intrinsics.cx, half.intrinsics.cy), (400.0, 159.5, 119.5));
    /// assert!(camera.for_image(640, 360).is_err());
    /// # Ok::<(), docam::camera::CameraError>(())
    /// ```
    ///
    /// # Errors
    /// [`CameraError::ImageSizeMismatch`] for any other size.
    pub fn for_image(&self, width: u32, height: u32) -> Result<Self, CameraError> {
        if (width, height) == (self.width, self.height) {
            return Ok(*self);
        }
        let scale = f64::from(width) / f64::from(self.width);
        if (f64::from(self.height) * scale - f64::from(height)).abs() > 1.0 {
            return Err(CameraError::ImageSizeMismatch {
                camera_width: self.width,
                camera_height: self.height,
                width,
                height,
            });
        }
        let edge_scaled = |p: f64| scale * (p + 0.5) - 0.5;
        let k = self.intrinsics;
        Ok(Self {
            intrinsics: Intrinsics {
                fx: k.fx * scale,
                fy: k.fy * scale,
                skew: k.skew * scale,
                cx: edge_scaled(k.cx),
                cy: edge_scaled(k.cy),
            },
            distortion: self.distortion,
            width,
            height,
        })
    }

    /// The observed (distorted) pixel of a point of the normalized image plane: K x_d.
    #[must_use]
    pub fn normalized_to_pixel(&self, x: &Vector2<f64>) -> Vector2<f64> {
        let xd = self.distortion.distort(x);
        let k = &self.intrinsics;
        Vector2::new(k.fx * xd.x + k.skew * xd.y + k.cx, k.fy * xd.y + k.cy)
    }

    /// The point of the normalized image plane seen at an observed pixel: K^-1, then the
    /// inverse of the distortion. `None` for a singular K or where the distortion cannot be
    /// inverted (see [`Distortion::undistort`]).
    #[must_use]
    pub fn pixel_to_normalized(&self, pixel: &Vector2<f64>) -> Option<Vector2<f64>> {
        let k = &self.intrinsics;
        let y = (pixel.y - k.cy) / k.fy;
        let x = (pixel.x - k.cx - k.skew * y) / k.fx;
        if !x.is_finite() || !y.is_finite() {
            return None;
        }
        self.distortion.undistort(&Vector2::new(x, y))
    }

    /// Where an observed pixel would be seen by the distortion-free camera with the same K
    /// (the undistorted pixel).
    ///
    /// ```
    /// use docam::camera::{Distortion, Intrinsics, LensCamera};
    /// use nalgebra::Vector2;
    /// let camera = LensCamera {
    ///     intrinsics: Intrinsics { fx: 800.0, fy: 800.0, skew: 0.0, cx: 320.0, cy: 240.0 },
    ///     distortion: Distortion::radial(-0.3, 0.1),
    ///     width: 640,
    ///     height: 480,
    /// };
    /// let ideal = Vector2::new(600.0, 40.0);
    /// let seen = camera.distort_pixel(&ideal).unwrap();
    /// assert!((camera.undistort_pixel(&seen).unwrap() - ideal).norm() < 1e-9);
    /// ```
    #[must_use]
    pub fn undistort_pixel(&self, pixel: &Vector2<f64>) -> Option<Vector2<f64>> {
        let x = self.pixel_to_normalized(pixel)?;
        let k = &self.intrinsics;
        Some(Vector2::new(
            k.fx * x.x + k.skew * x.y + k.cx,
            k.fy * x.y + k.cy,
        ))
    }

    /// Where the distortion-free camera's pixel is seen through the lens (the inverse of
    /// [`LensCamera::undistort_pixel`]). `None` for a singular K.
    #[must_use]
    pub fn distort_pixel(&self, ideal: &Vector2<f64>) -> Option<Vector2<f64>> {
        let k = &self.intrinsics;
        let y = (ideal.y - k.cy) / k.fy;
        let x = (ideal.x - k.cx - k.skew * y) / k.fx;
        (x.is_finite() && y.is_finite()).then(|| self.normalized_to_pixel(&Vector2::new(x, y)))
    }
}
