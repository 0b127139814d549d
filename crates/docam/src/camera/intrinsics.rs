//! Intrinsic parameters: the sampling of the image plane S (Eq. 73–76), the paper's
//! K = S Ξ_f^-1 (Eq. 78), the usual pixel-unit K (Eq. 146) with conversions both ways, and the
//! least-squares focal length and principal point of App. B (Eq. 148–150).

use nalgebra::{Matrix3, U2, Vector2};

use super::CameraError;

/// Relative size below which an entry of K counts as zero in [`Intrinsics::from_matrix`]: the
/// entries below the diagonal must be at most this times the largest entry.
const LOWER_TOLERANCE: f64 = 1e-9;
/// Relative size below which a diagonal entry of K makes it singular in
/// [`Intrinsics::from_matrix`].
const SINGULAR_TOLERANCE: f64 = 1e-12;

pub(crate) fn check_finite(name: &'static str, value: f64) -> Result<(), CameraError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(CameraError::NonFinite { name, value })
    }
}

fn check_pixel_size(sx: f64, sy: f64) -> Result<(), CameraError> {
    if sx.is_finite() && sy.is_finite() && sx > 0.0 && sy > 0.0 {
        Ok(())
    } else {
        Err(CameraError::InvalidPixelSize { sx, sy })
    }
}

/// The sampling of the image plane (Eq. 73–76): pixel width `s_x` and height `s_y` (length units),
/// skew σ (pixels per length unit: u gains σβ_y), and principal point τ = (τ_x, τ_y) (length units,
/// measured from the origin of the uv frame), so that a point β of the image plane (length units)
/// is seen at the pixel μ = P_S\[β\] (Eq. 75).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sampling {
    sx: f64,
    sy: f64,
    skew: f64,
    tau: Vector2<f64>,
}

impl Sampling {
    /// A sampling with pixel size `sx` × `sy` (finite, positive; length units), skew `skew` (σ of
    /// Eq. 73, pixels per length unit) and principal point `tau` (length units).
    ///
    /// ```
    /// use docam::camera::{CameraError, Sampling};
    /// use nalgebra::Vector2;
    /// assert!(Sampling::new(6e-3, 6e-3, 0.0, Vector2::new(2.256, 1.44)).is_ok());
    /// assert!(matches!(Sampling::new(0.0, 6e-3, 0.0, Vector2::zeros()),
    ///                  Err(CameraError::InvalidPixelSize { .. })));
    /// ```
    pub fn new(sx: f64, sy: f64, skew: f64, tau: Vector2<f64>) -> Result<Self, CameraError> {
        check_pixel_size(sx, sy)?;
        check_finite("skew σ", skew)?;
        check_finite("principal point τ_x", tau.x)?;
        check_finite("principal point τ_y", tau.y)?;
        Ok(Self { sx, sy, skew, tau })
    }

    /// The pixel width s_x (length units).
    #[must_use]
    pub fn sx(&self) -> f64 {
        self.sx
    }

    /// The pixel height s_y (length units).
    #[must_use]
    pub fn sy(&self) -> f64 {
        self.sy
    }

    /// The skew σ of Eq. 73 (pixels per length unit).
    #[must_use]
    pub fn skew(&self) -> f64 {
        self.skew
    }

    /// The principal point τ (length units, from the origin of the uv frame).
    #[must_use]
    pub fn principal_point(&self) -> Vector2<f64> {
        self.tau
    }

    /// The sampling matrix S (Eq. 76).
    ///
    /// ```
    /// use docam::camera::Sampling;
    /// use nalgebra::{Matrix3, Vector2};
    /// let s = Sampling::new(0.5, 0.25, 0.1, Vector2::new(1.0, 2.0))?;
    /// assert_eq!(s.matrix(), Matrix3::new(2.0, 0.1, 2.0,
    ///                                     0.0, 4.0, 8.0,
    ///                                     0.0, 0.0, 1.0));
    /// # Ok::<(), docam::camera::CameraError>(())
    /// ```
    #[must_use]
    pub fn matrix(&self) -> Matrix3<f64> {
        Matrix3::new(
            1.0 / self.sx,
            self.skew,
            self.tau.x / self.sx,
            0.0,
            1.0 / self.sy,
            self.tau.y / self.sy,
            0.0,
            0.0,
            1.0,
        )
    }

    /// S^-1 in closed form: `[[s_x, −σ s_x s_y, σ s_x τ_y − τ_x], [0, s_y, −τ_y], [0, 0, 1]]`.
    ///
    /// ```
    /// use docam::camera::Sampling;
    /// use nalgebra::{Matrix3, Vector2};
    /// let s = Sampling::new(0.5, 0.25, 0.1, Vector2::new(1.0, 2.0))?;
    /// assert!((s.matrix() * s.inverse_matrix() - Matrix3::identity()).norm() < 1e-15);
    /// # Ok::<(), docam::camera::CameraError>(())
    /// ```
    #[must_use]
    pub fn inverse_matrix(&self) -> Matrix3<f64> {
        let (sx, sy, k) = (self.sx, self.sy, self.skew);
        Matrix3::new(
            sx,
            -k * sx * sy,
            k * sx * self.tau.y - self.tau.x,
            0.0,
            sy,
            -self.tau.y,
            0.0,
            0.0,
            1.0,
        )
    }

    /// μ = P_S\[β\] (Eq. 73–75): the pixel (pixels) at which the image-plane point β (length units)
    /// is sampled. S is affine, so this never fails.
    ///
    /// ```
    /// use docam::camera::Sampling;
    /// use nalgebra::Vector2;
    /// let s = Sampling::new(0.5, 0.25, 0.0, Vector2::new(1.0, 2.0))?;
    /// assert_eq!(s.to_pixels(&Vector2::new(0.0, 0.0)), Vector2::new(2.0, 8.0)); // τ / s
    /// # Ok::<(), docam::camera::CameraError>(())
    /// ```
    #[must_use]
    pub fn to_pixels(&self, beta: &Vector2<f64>) -> Vector2<f64> {
        Vector2::new(
            (beta.x + self.tau.x) / self.sx + self.skew * beta.y,
            (beta.y + self.tau.y) / self.sy,
        )
    }

    /// β = P_{S^-1}\[μ\]: the image-plane point (length units) of the pixel μ (pixels); the inverse
    /// of [`Sampling::to_pixels`].
    ///
    /// ```
    /// use docam::camera::Sampling;
    /// use nalgebra::Vector2;
    /// let s = Sampling::new(0.5, 0.25, 0.3, Vector2::new(1.0, 2.0))?;
    /// let beta = Vector2::new(0.7, -1.1);
    /// assert!((s.to_physical(&s.to_pixels(&beta)) - beta).norm() < 1e-15);
    /// # Ok::<(), docam::camera::CameraError>(())
    /// ```
    #[must_use]
    pub fn to_physical(&self, mu: &Vector2<f64>) -> Vector2<f64> {
        let beta_y = self.sy * mu.y - self.tau.y;
        Vector2::new(self.sx * (mu.x - self.skew * beta_y) - self.tau.x, beta_y)
    }
}

/// The intrinsic parameters in physical units, as the paper writes them: a [`Sampling`] and the
/// focal length f (length units), with K = S Ξ_f^-1 (Eq. 77–78).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhysicalIntrinsics {
    sampling: Sampling,
    focal: f64,
}

impl PhysicalIntrinsics {
    /// The intrinsics of a sensor sampled by `sampling` behind a pinhole of focal length `focal`
    /// (finite, positive; the length unit of the sampling).
    ///
    /// ```
    /// use docam::camera::{CameraError, PhysicalIntrinsics, Sampling};
    /// use nalgebra::Vector2;
    /// let s = Sampling::new(6e-3, 6e-3, 0.0, Vector2::new(2.256, 1.44))?;
    /// assert!(PhysicalIntrinsics::new(s, 6.0).is_ok());
    /// assert_eq!(PhysicalIntrinsics::new(s, -6.0), Err(CameraError::InvalidFocalLength(-6.0)));
    /// # Ok::<(), CameraError>(())
    /// ```
    pub fn new(sampling: Sampling, focal: f64) -> Result<Self, CameraError> {
        if focal.is_finite() && focal > 0.0 {
            Ok(Self { sampling, focal })
        } else {
            Err(CameraError::InvalidFocalLength(focal))
        }
    }

    /// The sampling S.
    #[must_use]
    pub fn sampling(&self) -> &Sampling {
        &self.sampling
    }

    /// The focal length f (length units).
    #[must_use]
    pub fn focal(&self) -> f64 {
        self.focal
    }

    /// The paper's matrix of intrinsic parameters K = S Ξ_f^-1 (Eq. 78), with K_33 = 1/f and
    /// det K = 1/(s_x s_y f). It is f^-1 times the pixel-unit K of [`Intrinsics::matrix`]; both give
    /// the same projection (Eq. 16).
    ///
    /// ```
    /// use docam::camera::{PhysicalIntrinsics, Sampling};
    /// use nalgebra::Vector2;
    /// let k = PhysicalIntrinsics::new(Sampling::new(0.5, 0.25, 0.0, Vector2::new(1.0, 2.0))?, 4.0)?;
    /// let m = k.matrix();
    /// assert_eq!((m[(0, 2)], m[(1, 2)], m[(2, 2)]), (0.5, 2.0, 0.25)); // τ / (f s), 1 / f
    /// assert!((m.determinant() - 1.0 / (0.5 * 0.25 * 4.0)).abs() < 1e-12);
    /// # Ok::<(), docam::camera::CameraError>(())
    /// ```
    #[must_use]
    pub fn matrix(&self) -> Matrix3<f64> {
        self.sampling.matrix() * hom::xi::<U2>(1.0 / self.focal)
    }

    /// The same camera in pixel units: f_x = f/s_x, f_y = f/s_y, skew = fσ, c_x = τ_x/s_x,
    /// c_y = τ_y/s_y (pixels), i.e. the matrix f K normalized to K_33 = 1.
    ///
    /// ```
    /// use docam::camera::{Intrinsics, PhysicalIntrinsics, Sampling};
    /// use nalgebra::Vector2;
    /// let k = PhysicalIntrinsics::new(Sampling::new(0.5, 0.25, 0.1, Vector2::new(1.0, 2.0))?, 4.0)?;
    /// assert_eq!(k.to_intrinsics(), Intrinsics { fx: 8.0, fy: 16.0, skew: 0.4, cx: 2.0, cy: 8.0 });
    /// # Ok::<(), docam::camera::CameraError>(())
    /// ```
    #[must_use]
    pub fn to_intrinsics(&self) -> Intrinsics {
        let (s, f) = (&self.sampling, self.focal);
        Intrinsics {
            fx: f / s.sx,
            fy: f / s.sy,
            skew: f * s.skew,
            cx: s.tau.x / s.sx,
            cy: s.tau.y / s.sy,
        }
    }
}

/// The usual intrinsic parameters in pixel units (or in any pixel-like unit, e.g. the normalized
/// units of [`super::NormalizedFrame`]): the matrix
/// `K = [[fx, skew, cx], [0, fy, cy], [0, 0, 1]]` (Eq. 146), which maps a point p_c of the camera
/// frame to the pixel μ = H^-1\[K p_c\] (Eq. 77).
///
/// Fields are public; a K with `fx` or `fy` zero is singular and is refused by the functions that
/// need its inverse.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Intrinsics {
    /// Focal length in pixel widths, f / s_x.
    pub fx: f64,
    /// Focal length in pixel heights, f / s_y.
    pub fy: f64,
    /// Skew, f σ (pixels).
    pub skew: f64,
    /// Principal point, x (pixels), τ_x / s_x.
    pub cx: f64,
    /// Principal point, y (pixels), τ_y / s_y.
    pub cy: f64,
}

impl Intrinsics {
    /// The matrix `K = [[fx, skew, cx], [0, fy, cy], [0, 0, 1]]` (Eq. 146).
    ///
    /// ```
    /// use docam::camera::Intrinsics;
    /// use nalgebra::Matrix3;
    /// let k = Intrinsics { fx: 800.0, fy: 810.0, skew: 1.0, cx: 320.0, cy: 240.0 };
    /// assert_eq!(k.matrix(), Matrix3::new(800.0, 1.0, 320.0, 0.0, 810.0, 240.0, 0.0, 0.0, 1.0));
    /// ```
    #[must_use]
    pub fn matrix(&self) -> Matrix3<f64> {
        Matrix3::new(
            self.fx, self.skew, self.cx, 0.0, self.fy, self.cy, 0.0, 0.0, 1.0,
        )
    }

    /// The intrinsics of any nonzero multiple λK of an upper-triangular K (e.g. the paper's K of
    /// Eq. 78, which is f^-1 times the pixel K), normalized to K_33 = 1.
    ///
    /// Errors: [`CameraError::NonFinite`] for a NaN or infinite entry;
    /// [`CameraError::NotUpperTriangular`] when an entry below the diagonal exceeds 1e-9 times the
    /// largest entry (smaller ones are treated as rounding and ignored);
    /// [`CameraError::SingularIntrinsics`] when a diagonal entry is at most 1e-12 times the largest
    /// entry.
    ///
    /// ```
    /// use docam::camera::{CameraError, Intrinsics};
    /// use nalgebra::Matrix3;
    /// let k = Intrinsics { fx: 800.0, fy: 810.0, skew: 1.0, cx: 320.0, cy: 240.0 };
    /// assert_eq!(Intrinsics::from_matrix(&(-2.0 * k.matrix()))?, k);
    /// let bad = Matrix3::new(800.0, 0.0, 320.0, 0.0, 800.0, 240.0, 1.0, 0.0, 1.0);
    /// assert!(matches!(Intrinsics::from_matrix(&bad), Err(CameraError::NotUpperTriangular { .. })));
    /// # Ok::<(), CameraError>(())
    /// ```
    pub fn from_matrix(k: &Matrix3<f64>) -> Result<Self, CameraError> {
        if let Some(bad) = k.iter().find(|v| !v.is_finite()) {
            return Err(CameraError::NonFinite {
                name: "an entry of K",
                value: *bad,
            });
        }
        let scale = k.amax();
        if scale == 0.0 {
            return Err(CameraError::SingularIntrinsics);
        }
        let lower = k[(1, 0)].abs().max(k[(2, 0)].abs()).max(k[(2, 1)].abs());
        if lower > LOWER_TOLERANCE * scale {
            return Err(CameraError::NotUpperTriangular {
                relative: lower / scale,
            });
        }
        let diagonal_min = k[(0, 0)].abs().min(k[(1, 1)].abs()).min(k[(2, 2)].abs());
        if diagonal_min <= SINGULAR_TOLERANCE * scale {
            return Err(CameraError::SingularIntrinsics);
        }
        Ok(Self::from_upper_triangle(k))
    }

    /// The parameters read from the upper triangle of `k`, scaled so that k_33 = 1; the caller has
    /// checked that `k` is a valid K.
    pub(crate) fn from_upper_triangle(k: &Matrix3<f64>) -> Self {
        let k33 = k[(2, 2)];
        Self {
            fx: k[(0, 0)] / k33,
            fy: k[(1, 1)] / k33,
            skew: k[(0, 1)] / k33,
            cx: k[(0, 2)] / k33,
            cy: k[(1, 2)] / k33,
        }
    }

    /// K^-1 in closed form, or `None` when `fx` or `fy` is zero or the result is not finite.
    ///
    /// ```
    /// use docam::camera::Intrinsics;
    /// use nalgebra::Matrix3;
    /// let k = Intrinsics { fx: 800.0, fy: 810.0, skew: 1.0, cx: 320.0, cy: 240.0 };
    /// assert!((k.matrix() * k.inverse_matrix().unwrap() - Matrix3::identity()).norm() < 1e-15);
    /// ```
    #[must_use]
    pub fn inverse_matrix(&self) -> Option<Matrix3<f64>> {
        let (a, b) = (1.0 / self.fx, 1.0 / self.fy);
        let m = Matrix3::new(
            a,
            -self.skew * a * b,
            (self.skew * self.cy * b - self.cx) * a,
            0.0,
            b,
            -self.cy * b,
            0.0,
            0.0,
            1.0,
        );
        m.iter().all(|v| v.is_finite()).then_some(m)
    }

    /// The physical intrinsics with focal length `focal` (length units) that give this pixel K:
    /// s_x = f/f_x, s_y = f/f_y, σ = skew/f, τ_x = c_x s_x, τ_y = c_y s_y, so that the paper's K
    /// (Eq. 78) is f^-1 times this one. The inverse of [`PhysicalIntrinsics::to_intrinsics`].
    ///
    /// Errors: [`CameraError::InvalidFocalLength`] unless `focal` is finite and positive;
    /// [`CameraError::InvalidPixelSize`] unless `fx` and `fy` are positive (and the pixel sizes
    /// finite); [`CameraError::NonFinite`] for a non-finite skew or principal point.
    ///
    /// ```
    /// use docam::camera::Intrinsics;
    /// let k = Intrinsics { fx: 1000.0, fy: 1000.0, skew: 0.0, cx: 376.0, cy: 240.0 };
    /// let p = k.to_physical(6.0)?;
    /// assert!((p.sampling().sx() - 6e-3).abs() < 1e-15);
    /// assert!((p.to_intrinsics().cx - 376.0).abs() < 1e-12);
    /// # Ok::<(), docam::camera::CameraError>(())
    /// ```
    pub fn to_physical(&self, focal: f64) -> Result<PhysicalIntrinsics, CameraError> {
        if !(focal.is_finite() && focal > 0.0) {
            return Err(CameraError::InvalidFocalLength(focal));
        }
        let (sx, sy) = (focal / self.fx, focal / self.fy);
        let tau = Vector2::new(self.cx * sx, self.cy * sy);
        PhysicalIntrinsics::new(Sampling::new(sx, sy, self.skew / focal, tau)?, focal)
    }
}

/// The least-squares focal length of Eq. 148 (length units), from a pixel-unit K (Eq. 146) and the
/// known pixel size `sx`, `sy` (length units per unit of K) and skew `sigma` (σ of Eq. 73): the f
/// minimizing (k_11 − f/s_x)² + (k_22 − f/s_y)² + (k_12 − fσ)²,
///
/// f = s_x s_y (s_x k_22 + s_y k_11 + s_x s_y σ k_12) / (s_x² + s_y² + s_x² s_y² σ²).
///
/// With K in the paper's normalized units (App. B) the pixel size is that of one normalized unit,
/// e.g. s_x = s_y = 752/2 · 6e-3 mm for Eq. 156 (Eq. 157; see [`super::NormalizedFrame::unit_length`]).
///
/// Errors: [`CameraError::InvalidPixelSize`], [`CameraError::NonFinite`] for a non-finite σ or a
/// non-finite result (a non-finite entry of K).
///
/// ```
/// use docam::camera::{focal_from_k, Intrinsics};
/// // Eq. 156 with s_x = s_y = 752/2 · 6e-3 mm (Eq. 157) and σ = 0.
/// let k = Intrinsics { fx: 2.6563, fy: 2.6674, skew: -0.0103, cx: -0.0419, cy: -0.0059 };
/// let s = 752.0 / 2.0 * 6e-3;
/// let f = focal_from_k(&k, s, s, 0.0)?;
/// assert!((f - 6.0).abs() < 0.01); // mm
/// # Ok::<(), docam::camera::CameraError>(())
/// ```
pub fn focal_from_k(k: &Intrinsics, sx: f64, sy: f64, sigma: f64) -> Result<f64, CameraError> {
    check_pixel_size(sx, sy)?;
    check_finite("skew σ", sigma)?;
    let numerator = sx * sy * (sx * k.fy + sy * k.fx + sx * sy * sigma * k.skew);
    let denominator = sx * sx + sy * sy + sx * sx * sy * sy * sigma * sigma;
    let f = numerator / denominator;
    check_finite("focal length f", f)?;
    Ok(f)
}

/// The physical intrinsics of App. B (Eq. 148–150) from a pixel-unit K and the known pixel size
/// `sx`, `sy` and skew `sigma`: the least-squares f of [`focal_from_k`] and the principal point
/// τ_x = s_x k_13, τ_y = s_y k_23 (length units).
///
/// Errors: those of [`focal_from_k`]; [`CameraError::InvalidFocalLength`] when the least-squares f
/// is not positive; [`CameraError::NonFinite`] for a non-finite principal point.
///
/// ```
/// use docam::camera::{physical_from_k, Intrinsics, PhysicalIntrinsics, Sampling};
/// use nalgebra::Vector2;
/// let truth = PhysicalIntrinsics::new(Sampling::new(4e-3, 5e-3, 0.0, Vector2::new(2.0, 1.5))?, 8.0)?;
/// let fit = physical_from_k(&truth.to_intrinsics(), 4e-3, 5e-3, 0.0)?;
/// assert!((fit.focal() - 8.0).abs() < 1e-12);
/// assert!((fit.sampling().principal_point() - Vector2::new(2.0, 1.5)).norm() < 1e-12);
/// # Ok::<(), docam::camera::CameraError>(())
/// ```
pub fn physical_from_k(
    k: &Intrinsics,
    sx: f64,
    sy: f64,
    sigma: f64,
) -> Result<PhysicalIntrinsics, CameraError> {
    let f = focal_from_k(k, sx, sy, sigma)?;
    let tau = Vector2::new(sx * k.cx, sy * k.cy);
    PhysicalIntrinsics::new(Sampling::new(sx, sy, sigma, tau)?, f)
}

/// The diagonal of the 36 × 24 mm full frame, √(36² + 24²) ≈ 43.27 mm, that 35 mm-equivalent
/// focal lengths (EXIF FocalLengthIn35mmFilm) refer to.
pub const FULL_FRAME_DIAGONAL_MM: f64 = 43.266_615_305_567_87;

/// A 35 mm-equivalent focal length (mm) in pixels of a `width × height` image: the equivalent
/// focal length gives the same angle of view along the diagonal as on the full frame, so
/// f_px = f_35 · √(W² + H²) / 43.27 mm. The same in either orientation and for any aspect ratio
/// (the rule "f_35 / 36 mm × long side" agrees only for 3:2 images).
///
/// ```
/// let f = docam::camera::equivalent_focal_to_pixels(26.0, 4000, 3000);
/// assert!((f - 26.0 * 5000.0 / 43.2666).abs() < 0.01);
/// ```
#[must_use]
pub fn equivalent_focal_to_pixels(f35_mm: f64, width: u32, height: u32) -> f64 {
    f35_mm * f64::from(width).hypot(f64::from(height)) / FULL_FRAME_DIAGONAL_MM
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_physical() -> PhysicalIntrinsics {
        let s = Sampling::new(4.8e-3, 5.1e-3, 0.02, Vector2::new(1.9, 1.3));
        PhysicalIntrinsics::new(s.unwrap(), 6.5).unwrap()
    }

    #[test]
    fn paper_k_is_sampling_times_inverse_xi_f_entrywise() {
        let p = sample_physical();
        let (s, f) = (p.sampling(), p.focal());
        let expected = Matrix3::new(
            1.0 / s.sx(),
            s.skew(),
            s.principal_point().x / (f * s.sx()),
            0.0,
            1.0 / s.sy(),
            s.principal_point().y / (f * s.sy()),
            0.0,
            0.0,
            1.0 / f,
        );
        assert!((p.matrix() - expected).norm() < 1e-12);
    }

    #[test]
    fn paper_k_is_inverse_focal_times_pixel_k() {
        let p = sample_physical();
        let pixel = p.to_intrinsics().matrix();
        assert!((p.matrix() - pixel / p.focal()).norm() < 1e-12);
    }

    #[test]
    fn from_matrix_of_paper_k_gives_the_pixel_intrinsics() {
        let p = sample_physical();
        let k = Intrinsics::from_matrix(&p.matrix()).unwrap();
        let expected = p.to_intrinsics();
        assert!((k.matrix() - expected.matrix()).norm() < 1e-9);
    }

    #[test]
    fn from_matrix_refuses_a_singular_k() {
        let mut m = Intrinsics {
            fx: 800.0,
            fy: 800.0,
            skew: 0.0,
            cx: 320.0,
            cy: 240.0,
        }
        .matrix();
        m[(1, 1)] = 0.0;
        assert_eq!(
            Intrinsics::from_matrix(&m),
            Err(CameraError::SingularIntrinsics)
        );
        m[(1, 1)] = 800.0;
        m[(2, 2)] = 0.0;
        assert_eq!(
            Intrinsics::from_matrix(&m),
            Err(CameraError::SingularIntrinsics)
        );
        assert_eq!(
            Intrinsics::from_matrix(&Matrix3::zeros()),
            Err(CameraError::SingularIntrinsics)
        );
    }

    #[test]
    fn from_matrix_ignores_rounding_below_the_diagonal_but_not_real_entries() {
        let mut m = Intrinsics {
            fx: 800.0,
            fy: 800.0,
            skew: 0.0,
            cx: 320.0,
            cy: 240.0,
        }
        .matrix();
        m[(2, 1)] = 1e-13;
        assert!(Intrinsics::from_matrix(&m).is_ok());
        m[(2, 1)] = 1e-3;
        assert!(matches!(
            Intrinsics::from_matrix(&m),
            Err(CameraError::NotUpperTriangular { .. })
        ));
    }

    #[test]
    fn from_matrix_refuses_non_finite_entries() {
        let mut m = Matrix3::identity();
        m[(0, 2)] = f64::NAN;
        assert!(matches!(
            Intrinsics::from_matrix(&m),
            Err(CameraError::NonFinite { .. })
        ));
    }

    #[test]
    fn pixel_to_physical_and_back_round_trips() {
        let k = Intrinsics {
            fx: 1210.0,
            fy: 1190.0,
            skew: 2.5,
            cx: 640.2,
            cy: 355.7,
        };
        let back = k.to_physical(4.2).unwrap().to_intrinsics();
        assert!((back.matrix() - k.matrix()).norm() < 1e-9);
    }

    #[test]
    fn to_physical_refuses_a_mirrored_k() {
        let k = Intrinsics {
            fx: -1000.0,
            fy: 1000.0,
            skew: 0.0,
            cx: 0.0,
            cy: 0.0,
        };
        assert!(matches!(
            k.to_physical(5.0),
            Err(CameraError::InvalidPixelSize { .. })
        ));
        let k = Intrinsics { fx: 1000.0, ..k };
        assert_eq!(
            k.to_physical(0.0),
            Err(CameraError::InvalidFocalLength(0.0))
        );
    }

    #[test]
    fn inverse_matrix_is_none_for_zero_focal() {
        let k = Intrinsics {
            fx: 0.0,
            fy: 1000.0,
            skew: 0.0,
            cx: 0.0,
            cy: 0.0,
        };
        assert_eq!(k.inverse_matrix(), None);
    }

    #[test]
    fn focal_fit_recovers_f_with_skew() {
        let p = sample_physical();
        let s = p.sampling();
        let f = focal_from_k(&p.to_intrinsics(), s.sx(), s.sy(), s.skew()).unwrap();
        assert!((f - p.focal()).abs() < 1e-12);
    }

    #[test]
    fn focal_fit_is_the_least_squares_solution() {
        // Perturbed K: the residual's derivative with respect to f vanishes at the fit.
        let k = Intrinsics {
            fx: 1001.0,
            fy: 995.0,
            skew: 3.0,
            cx: 0.0,
            cy: 0.0,
        };
        let (sx, sy, sigma) = (5e-3, 5.2e-3, 0.4);
        let f = focal_from_k(&k, sx, sy, sigma).unwrap();
        let gradient = -(k.fx - f / sx) / sx - (k.fy - f / sy) / sy - (k.skew - f * sigma) * sigma;
        assert!(gradient.abs() < 1e-9, "{gradient}");
    }

    #[test]
    fn sampling_inverse_matches_matrix_inverse() {
        let s = Sampling::new(0.3, 0.7, -0.2, Vector2::new(5.0, -3.0)).unwrap();
        let inv = s.matrix().try_inverse().unwrap();
        assert!((s.inverse_matrix() - inv).norm() < 1e-12);
        let mu = Vector2::new(12.0, -4.0);
        let via_matrix = hom::project(&inv, &mu).unwrap();
        assert!((s.to_physical(&mu) - via_matrix).norm() < 1e-12);
    }

    #[test]
    fn sampling_refuses_non_finite_parameters() {
        assert!(matches!(
            Sampling::new(1.0, 1.0, f64::INFINITY, Vector2::zeros()),
            Err(CameraError::NonFinite { .. })
        ));
        assert!(matches!(
            Sampling::new(1.0, f64::NAN, 0.0, Vector2::zeros()),
            Err(CameraError::InvalidPixelSize { .. })
        ));
    }
}
