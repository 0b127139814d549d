//! The homography between a reference plane and the image (Sec. 5.3, Eq. 85–89), with its inverse.

use nalgebra::{Matrix3, Vector2};

use super::CameraError;

/// The relative size of det G below which a homography counts as singular: G is refused when
/// |det G| ≤ `SINGULARITY_TOLERANCE` · ‖g_1‖ ‖g_2‖ ‖g_3‖ (the product of its column norms, which
/// bounds |det G| by Hadamard's inequality). The ratio does not change with the scale of G nor of
/// any of its columns.
pub const SINGULARITY_TOLERANCE: f64 = 1e-12;

/// |det M| / (‖m_1‖ ‖m_2‖ ‖m_3‖), in [0, 1]; 0 when a column is zero or anything is not finite.
pub(crate) fn hadamard_ratio(m: &Matrix3<f64>) -> f64 {
    let norms = m.column(0).norm() * m.column(1).norm() * m.column(2).norm();
    let ratio = m.determinant().abs() / norms;
    if ratio.is_finite() { ratio } else { 0.0 }
}

/// A nonsingular homography G from points ρ of a reference plane to pixels μ (Eq. 85), kept with
/// its inverse for the mapping back (Eq. 89). Any nonzero multiple of G is the same homography
/// (Eq. 16); the stored matrix keeps the scale it was given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneHomography {
    g: Matrix3<f64>,
    g_inv: Matrix3<f64>,
}

impl PlaneHomography {
    /// The homography with matrix `g` (e.g. estimated by the DLT of App. A).
    ///
    /// Errors: [`CameraError::SingularHomography`] when an entry is not finite or `g` is singular
    /// relative to its scale (see [`SINGULARITY_TOLERANCE`]).
    ///
    /// ```
    /// use docam::camera::{CameraError, PlaneHomography};
    /// use nalgebra::Matrix3;
    /// assert!(PlaneHomography::new(Matrix3::new(2.0, 0.1, 3.0, 0.0, 1.5, -1.0, 0.01, 0.0, 1.0)).is_ok());
    /// let rank_two = Matrix3::new(1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 0.0, 1.0);
    /// assert_eq!(PlaneHomography::new(rank_two), Err(CameraError::SingularHomography));
    /// ```
    pub fn new(g: Matrix3<f64>) -> Result<Self, CameraError> {
        if hadamard_ratio(&g) <= SINGULARITY_TOLERANCE {
            return Err(CameraError::SingularHomography);
        }
        let g_inv = g.try_inverse().ok_or(CameraError::SingularHomography)?;
        if !g_inv.iter().all(|v| v.is_finite()) {
            return Err(CameraError::SingularHomography);
        }
        Ok(Self { g, g_inv })
    }

    /// The matrix G.
    #[must_use]
    pub fn matrix(&self) -> &Matrix3<f64> {
        &self.g
    }

    /// The matrix G^-1.
    #[must_use]
    pub fn inverse_matrix(&self) -> &Matrix3<f64> {
        &self.g_inv
    }

    /// μ = P_G\[ρ\] (Eq. 85): the pixel at which the plane point ρ (plane units) is imaged. `None`
    /// when ρ is on the line of the plane that G sends to infinity (for a camera homography, the
    /// points of the plane on the camera's principal plane z_c = 0).
    ///
    /// ```
    /// use docam::camera::PlaneHomography;
    /// use nalgebra::{Matrix3, Vector2};
    /// let g = PlaneHomography::new(Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 1.0))?;
    /// assert_eq!(g.project(&Vector2::new(1.0, 4.0)), Some(Vector2::new(0.5, 2.0)));
    /// assert_eq!(g.project(&Vector2::new(-1.0, 4.0)), None);
    /// # Ok::<(), docam::camera::CameraError>(())
    /// ```
    #[must_use]
    pub fn project(&self, rho: &Vector2<f64>) -> Option<Vector2<f64>> {
        hom::project(&self.g, rho)
    }

    /// ρ = P_{G^-1}\[μ\] (Eq. 89): the plane point (plane units) imaged at the pixel μ. `None` when μ
    /// is on the image of the plane's line at infinity (the horizon).
    ///
    /// ```
    /// use docam::camera::PlaneHomography;
    /// use nalgebra::{Matrix3, Vector2};
    /// let g = PlaneHomography::new(Matrix3::new(2.0, 0.1, 3.0, 0.0, 1.5, -1.0, 0.01, 0.0, 1.0))?;
    /// let rho = Vector2::new(4.0, -7.0);
    /// let mu = g.project(&rho).unwrap();
    /// assert!((g.project_inverse(&mu).unwrap() - rho).norm() < 1e-12);
    /// # Ok::<(), docam::camera::CameraError>(())
    /// ```
    #[must_use]
    pub fn project_inverse(&self, mu: &Vector2<f64>) -> Option<Vector2<f64>> {
        hom::project(&self.g_inv, mu)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn singularity_test_ignores_the_scale_of_g_and_of_its_columns() {
        let g = Matrix3::new(2.0, 0.1, 3.0, 0.0, 1.5, -1.0, 0.01, 0.0, 1.0);
        let r = hadamard_ratio(&g);
        assert!((hadamard_ratio(&(g * 1e-9)) - r).abs() < 1e-12);
        let column_scaled = g * Matrix3::from_diagonal(&nalgebra::Vector3::new(1e6, 1.0, 1e-6));
        assert!((hadamard_ratio(&column_scaled) - r).abs() < 1e-9);
        assert!(PlaneHomography::new(g * 1e-9).is_ok());
    }

    #[test]
    fn homography_with_a_zero_or_non_finite_column_is_refused() {
        let mut g = Matrix3::identity();
        g[(2, 2)] = 0.0;
        assert_eq!(
            PlaneHomography::new(g),
            Err(CameraError::SingularHomography)
        );
        g[(2, 2)] = f64::NAN;
        assert_eq!(
            PlaneHomography::new(g),
            Err(CameraError::SingularHomography)
        );
    }
}
