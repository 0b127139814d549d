//! Lens distortion: Brown–Conrady radial and tangential terms in normalized image coordinates,
//! in OpenCV's five-coefficient order (k1, k2, p1, p2, k3). Zhang's model (TPAMI 2000, Eq. 11–12)
//! is the special case p1 = p2 = k3 = 0.
//!
//! A point x = (x, y) of the normalized image plane (x = X/Z, y = Y/Z in camera coordinates,
//! i.e. K^-1 applied to an ideal pixel) is distorted to
//! x_d = x (1 + k1 r² + k2 r⁴ + k3 r⁶) + 2 p1 x y + p2 (r² + 2x²),
//! y_d = y (1 + k1 r² + k2 r⁴ + k3 r⁶) + p1 (r² + 2y²) + 2 p2 x y, with r² = x² + y²,
//! and the observed pixel is K applied to x_d.

use nalgebra::{Matrix2, Vector2};

/// Distortion coefficients (dimensionless, for normalized coordinates), OpenCV's order.
/// `Distortion::default()` is no distortion.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Distortion {
    /// Radial coefficient of r².
    pub k1: f64,
    /// Radial coefficient of r⁴.
    pub k2: f64,
    /// First tangential coefficient.
    pub p1: f64,
    /// Second tangential coefficient.
    pub p2: f64,
    /// Radial coefficient of r⁶.
    pub k3: f64,
}

/// Largest number of Newton steps [`Distortion::undistort`] takes.
const UNDISTORT_MAX_STEPS: usize = 20;

impl Distortion {
    /// Zhang's radial model: x_d = x (1 + k1 r² + k2 r⁴).
    #[must_use]
    pub fn radial(k1: f64, k2: f64) -> Self {
        Self {
            k1,
            k2,
            ..Self::default()
        }
    }

    /// The coefficients in OpenCV's order [k1, k2, p1, p2, k3].
    #[must_use]
    pub fn to_array(&self) -> [f64; 5] {
        [self.k1, self.k2, self.p1, self.p2, self.k3]
    }

    /// From coefficients in OpenCV's order; a shorter slice leaves the rest zero (4 → no k3,
    /// 2 → Zhang's model). `None` for more than 5 coefficients (OpenCV's rational and thin-prism
    /// terms are not modelled) or a non-finite one.
    ///
    /// ```
    /// use docam::camera::Distortion;
    /// let d = Distortion::from_slice(&[-0.2, 0.1]).unwrap();
    /// assert_eq!(d, Distortion::radial(-0.2, 0.1));
    /// assert!(Distortion::from_slice(&[0.0; 8]).is_none());
    /// ```
    #[must_use]
    pub fn from_slice(coefficients: &[f64]) -> Option<Self> {
        if coefficients.len() > 5 || coefficients.iter().any(|c| !c.is_finite()) {
            return None;
        }
        let mut all = [0.0; 5];
        all[..coefficients.len()].copy_from_slice(coefficients);
        let [k1, k2, p1, p2, k3] = all;
        Some(Self { k1, k2, p1, p2, k3 })
    }

    /// True when every coefficient is zero (the pinhole model).
    #[must_use]
    pub fn is_zero(&self) -> bool {
        self.to_array().iter().all(|&c| c == 0.0)
    }

    /// The distorted position of a normalized point (module docs).
    ///
    /// ```
    /// use docam::camera::Distortion;
    /// use nalgebra::Vector2;
    /// let d = Distortion::radial(-0.25, 0.0);
    /// let x = Vector2::new(0.4, 0.3); // r² = 0.25
    /// assert!((d.distort(&x) - x * (1.0 - 0.25 * 0.25)).norm() < 1e-15);
    /// ```
    #[must_use]
    pub fn distort(&self, x: &Vector2<f64>) -> Vector2<f64> {
        let (u, v) = (x.x, x.y);
        let r2 = u * u + v * v;
        let radial = 1.0 + r2 * (self.k1 + r2 * (self.k2 + r2 * self.k3));
        Vector2::new(
            u * radial + 2.0 * self.p1 * u * v + self.p2 * (r2 + 2.0 * u * u),
            v * radial + self.p1 * (r2 + 2.0 * v * v) + 2.0 * self.p2 * u * v,
        )
    }

    /// The distorted position and its Jacobian ∂x_d/∂x (2×2).
    #[must_use]
    pub fn distort_with_jacobian(&self, x: &Vector2<f64>) -> (Vector2<f64>, Matrix2<f64>) {
        let (u, v) = (x.x, x.y);
        let r2 = u * u + v * v;
        let radial = 1.0 + r2 * (self.k1 + r2 * (self.k2 + r2 * self.k3));
        // d(radial)/d(r²)
        let radial_r2 = self.k1 + r2 * (2.0 * self.k2 + 3.0 * r2 * self.k3);
        let jacobian = Matrix2::new(
            radial + 2.0 * u * u * radial_r2 + 2.0 * self.p1 * v + 6.0 * self.p2 * u,
            2.0 * u * v * radial_r2 + 2.0 * self.p1 * u + 2.0 * self.p2 * v,
            2.0 * u * v * radial_r2 + 2.0 * self.p1 * u + 2.0 * self.p2 * v,
            radial + 2.0 * v * v * radial_r2 + 6.0 * self.p1 * v + 2.0 * self.p2 * u,
        );
        (self.distort(x), jacobian)
    }

    /// The normalized point whose distorted position is `xd`: Newton's method from x = x_d,
    /// to a residual below 1e-14 (relative to 1 + |x_d|). `None` when it does not converge or
    /// the Jacobian is singular there — far outside the field where the polynomial is monotonic.
    ///
    /// ```
    /// use docam::camera::Distortion;
    /// use nalgebra::Vector2;
    /// let d = Distortion { k1: -0.28, k2: 0.07, p1: 1e-3, p2: -5e-4, k3: 0.0 };
    /// let x = Vector2::new(0.35, -0.22);
    /// assert!((d.undistort(&d.distort(&x)).unwrap() - x).norm() < 1e-13);
    /// ```
    #[must_use]
    pub fn undistort(&self, xd: &Vector2<f64>) -> Option<Vector2<f64>> {
        if !xd.x.is_finite() || !xd.y.is_finite() {
            return None;
        }
        let tolerance = 1e-14 * (1.0 + xd.norm());
        let mut x = *xd;
        for _ in 0..UNDISTORT_MAX_STEPS {
            let (value, jacobian) = self.distort_with_jacobian(&x);
            let residual = value - xd;
            if residual.norm() <= tolerance {
                return Some(x);
            }
            x -= jacobian.try_inverse()? * residual;
            if !x.x.is_finite() || !x.y.is_finite() {
                return None;
            }
        }
        (self.distort(&x) - xd)
            .norm()
            .le(&(1e3 * tolerance))
            .then_some(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Distortion {
        Distortion {
            k1: -0.31,
            k2: 0.12,
            p1: 8e-4,
            p2: -1.1e-3,
            k3: -0.02,
        }
    }

    #[test]
    fn jacobian_matches_central_differences() {
        let d = sample();
        let h = 1e-6;
        for &(u, v) in &[(0.0, 0.0), (0.3, -0.2), (-0.6, 0.45), (0.05, 0.7)] {
            let x = Vector2::new(u, v);
            let (_, jacobian) = d.distort_with_jacobian(&x);
            for axis in 0..2 {
                let mut step = Vector2::zeros();
                step[axis] = h;
                let numeric = (d.distort(&(x + step)) - d.distort(&(x - step))) / (2.0 * h);
                assert!(
                    (jacobian.column(axis) - numeric).norm() < 1e-8,
                    "at ({u}, {v}) axis {axis}"
                );
            }
        }
    }

    #[test]
    fn undistort_inverts_distort_across_the_field() {
        let d = sample();
        for i in -8..=8 {
            for j in -6..=6 {
                let x = Vector2::new(f64::from(i) * 0.08, f64::from(j) * 0.08);
                let back = d
                    .undistort(&d.distort(&x))
                    .expect("converges inside the field");
                assert!((back - x).norm() < 1e-12, "at {x:?}: {back:?}");
            }
        }
    }

    #[test]
    fn zero_distortion_is_the_identity() {
        let x = Vector2::new(0.7, -1.3);
        assert_eq!(Distortion::default().distort(&x), x);
        assert_eq!(Distortion::default().undistort(&x), Some(x));
        assert!(Distortion::default().is_zero());
        assert!(!sample().is_zero());
    }

    #[test]
    fn tangential_terms_follow_the_published_formula() {
        // Only p1: x_d = x + 2 p1 x y, y_d = y + p1 (r² + 2 y²).
        let d = Distortion {
            p1: 0.01,
            ..Distortion::default()
        };
        let x = Vector2::new(0.5, 0.2);
        let expected = Vector2::new(
            0.5 + 2.0 * 0.01 * 0.5 * 0.2,
            0.2 + 0.01 * (0.29 + 2.0 * 0.04),
        );
        assert!((d.distort(&x) - expected).norm() < 1e-15);
    }

    #[test]
    fn undistort_rejects_non_finite_input() {
        assert_eq!(sample().undistort(&Vector2::new(f64::NAN, 0.0)), None);
    }
}
