//! Rotations: the elementary Q_z, Q_y and the Euler sequence Q = Q_z(φ) Q_y(θ) Q_z(γ) of Sec. 6.2.3
//! (Eq. 105–110), and the axis-angle (Rodrigues vector) parameterization. Angles in radians.

use std::f64::consts::PI;

use nalgebra::{Matrix2, Matrix3, Rotation3, Vector3};

/// The value of sin θ = ‖(q_13, q_23)‖ at or below which [`EulerZyz::from_rotation`] treats a
/// rotation as the gimbal case θ = 0 or θ = π (rounding level: 8 ε).
pub const GIMBAL_TOLERANCE: f64 = 8.0 * f64::EPSILON;

/// Below this angle (radians) the Rodrigues coefficients use their Taylor series.
const SMALL_ANGLE: f64 = 1e-4;

/// Q_z(α): the rotation by `angle` (radians) about the z-axis,
/// `[[cos α, −sin α, 0], [sin α, cos α, 0], [0, 0, 1]]` (Eq. 107).
///
/// ```
/// use docam::camera::rotation_z;
/// use nalgebra::Vector3;
/// let v = rotation_z(std::f64::consts::FRAC_PI_2) * Vector3::x();
/// assert!((v - Vector3::y()).norm() < 1e-15);
/// ```
#[must_use]
pub fn rotation_z(angle: f64) -> Rotation3<f64> {
    let (s, c) = angle.sin_cos();
    Rotation3::from_matrix_unchecked(Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0))
}

/// Q_y(α): the rotation by `angle` (radians) about the y-axis,
/// `[[cos α, 0, sin α], [0, 1, 0], [−sin α, 0, cos α]]` (Eq. 107).
///
/// ```
/// use docam::camera::rotation_y;
/// use nalgebra::Vector3;
/// let v = rotation_y(std::f64::consts::FRAC_PI_2) * Vector3::z();
/// assert!((v - Vector3::x()).norm() < 1e-15);
/// ```
#[must_use]
pub fn rotation_y(angle: f64) -> Rotation3<f64> {
    let (s, c) = angle.sin_cos();
    Rotation3::from_matrix_unchecked(Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c))
}

/// Q̄_z^T(γ) = `[[cos γ, sin γ], [−sin γ, cos γ]]` (Eq. 110): the in-plane rotation by −γ that takes
/// the perspective-corrected corners δ_k to ρ_k (Eq. 109).
///
/// ```
/// use docam::camera::{qz_bar_transpose, rotation_z};
/// let g = 0.8;
/// let q = rotation_z(g);
/// assert!((qz_bar_transpose(g) - q.matrix().fixed_view::<2, 2>(0, 0).transpose()).norm() < 1e-15);
/// ```
#[must_use]
pub fn qz_bar_transpose(gamma: f64) -> Matrix2<f64> {
    let (s, c) = gamma.sin_cos();
    Matrix2::new(c, s, -s, c)
}

/// An angle in (−π, π]: atan2 gives [−π, π]; −π becomes π.
fn half_open(angle: f64) -> f64 {
    if angle <= -PI {
        angle + 2.0 * PI
    } else {
        angle
    }
}

/// The Euler angles of Q = Q_z(φ) Q_y(θ) Q_z(γ) (Eq. 107), radians: φ the azimuth and θ the polar
/// angle of the third column q_3 (the normal of the reference plane, Eq. 105), γ the rotation about
/// q_3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerZyz {
    /// φ, the azimuth of q_3: tan φ = q_23 / q_13 (Eq. 105).
    pub phi: f64,
    /// θ, the polar angle of q_3: cos θ = q_33 (Eq. 105).
    pub theta: f64,
    /// γ, the angle about q_3.
    pub gamma: f64,
}

impl EulerZyz {
    /// Q = Q_z(φ) Q_y(θ) Q_z(γ) (Eq. 107). Any angles are accepted.
    ///
    /// ```
    /// use docam::camera::EulerZyz;
    /// let (phi, theta) = (0.6776, 0.9879); // Eq. 117
    /// let q = EulerZyz { phi, theta, gamma: 2.3041 }.rotation();
    /// // The third column is the normal with azimuth φ and polar angle θ (Eq. 105).
    /// let q3 = q.matrix().column(2);
    /// assert!((q3[1].atan2(q3[0]) - phi).abs() < 1e-12 && (q3[2].acos() - theta).abs() < 1e-12);
    /// ```
    #[must_use]
    pub fn rotation(&self) -> Rotation3<f64> {
        rotation_z(self.phi) * rotation_y(self.theta) * rotation_z(self.gamma)
    }

    /// The angles of a rotation, with θ ∈ [0, π] and φ, γ ∈ (−π, π]; then
    /// `EulerZyz::from_rotation(q).rotation() == q` to rounding for every rotation q.
    ///
    /// φ and θ follow Eq. 105 (θ from atan2, accurate at every angle); γ is taken from the remainder
    /// Q_y(θ)^T Q_z(φ)^T Q, which is Q_z(γ), so that rounding in φ near the gimbal cases is absorbed
    /// by γ. For θ ∈ (0, π) with φ, γ in their ranges the angles are unique.
    ///
    /// Gimbal cases: when sin θ ≤ [`GIMBAL_TOLERANCE`] the normal q_3 is ±z and its azimuth is
    /// undefined; then θ = 0 (q_33 > 0, Q = Q_z(φ + γ)) or θ = π (Q = Q_z(φ − γ) Q_y(π)), and the
    /// convention is φ = 0, so the whole rotation about z is in γ.
    ///
    /// ```
    /// use docam::camera::{rotation_z, EulerZyz};
    /// let e = EulerZyz { phi: 0.6776, theta: 0.9879, gamma: 2.3041 };
    /// let back = EulerZyz::from_rotation(&e.rotation());
    /// assert!((back.phi - e.phi).abs() < 1e-12 && (back.theta - e.theta).abs() < 1e-12
    ///         && (back.gamma - e.gamma).abs() < 1e-12);
    /// // Gimbal case θ = 0: φ = 0 and γ carries the rotation.
    /// let g = EulerZyz::from_rotation(&rotation_z(1.25));
    /// assert_eq!((g.phi, g.theta), (0.0, 0.0));
    /// assert!((g.gamma - 1.25).abs() < 1e-15);
    /// ```
    #[must_use]
    pub fn from_rotation(q: &Rotation3<f64>) -> Self {
        let m = q.matrix();
        let (q13, q23, q33) = (m[(0, 2)], m[(1, 2)], m[(2, 2)]);
        let sin_theta = q13.hypot(q23);
        let (phi, theta) = if sin_theta <= GIMBAL_TOLERANCE {
            (0.0, if q33 > 0.0 { 0.0 } else { PI })
        } else {
            (half_open(q23.atan2(q13)), sin_theta.atan2(q33))
        };
        let remainder = (rotation_z(phi) * rotation_y(theta)).inverse() * q;
        let r = remainder.matrix();
        let gamma = half_open(r[(1, 0)].atan2(r[(0, 0)]));
        Self { phi, theta, gamma }
    }
}

/// The cross-product matrix `[v]_×`, with `[v]_× w = v × w`.
fn cross_matrix(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// The rotation of the Rodrigues vector `v` = angle · axis (radians; the angle is ‖v‖, about the
/// unit axis v/‖v‖, counter-clockwise looking down the axis):
/// `R = I + (sin θ/θ) [v]_× + ((1 − cos θ)/θ²) [v]_×²`, with the coefficients from their Taylor
/// series for small θ and (1 − cos θ) computed as 2 sin²(θ/2), so it is accurate for every v,
/// including v = 0.
///
/// ```
/// use docam::camera::{rotation_from_rodrigues, rotation_z};
/// use nalgebra::Vector3;
/// let r = rotation_from_rodrigues(&Vector3::new(0.0, 0.0, 0.3));
/// assert!((r.matrix() - rotation_z(0.3).matrix()).norm() < 1e-15);
/// ```
#[must_use]
pub fn rotation_from_rodrigues(v: &Vector3<f64>) -> Rotation3<f64> {
    let theta2 = v.norm_squared();
    let theta = theta2.sqrt();
    let (a, b) = if theta < SMALL_ANGLE {
        // sin θ/θ = 1 − θ²/6 + θ⁴/120 − …, (1 − cos θ)/θ² = 1/2 − θ²/24 + θ⁴/720 − …
        (1.0 - theta2 / 6.0, 0.5 - theta2 / 24.0)
    } else {
        let half_sin = (theta / 2.0).sin();
        (theta.sin() / theta, 2.0 * half_sin * half_sin / theta2)
    };
    let w = cross_matrix(v);
    Rotation3::from_matrix_unchecked(Matrix3::identity() + w * a + w * w * b)
}

/// The Rodrigues vector angle · axis of a rotation (radians), with the angle in [0, π].
///
/// The angle is atan2(‖w‖, (tr R − 1)/2) with w the axial vector of (R − R^T)/2 (‖w‖ = sin θ), so
/// it is accurate at every angle. For θ ≤ π/2 the axis is w/‖w‖ (the zero vector for the
/// identity); for θ > π/2 it is read from the symmetric part (R + R^T)/2 − cos θ I = (1 − cos θ)
/// a a^T, well conditioned near π, with its sign taken from w. At θ = π both v and −v are the same
/// rotation; either may be returned.
///
/// ```
/// use docam::camera::{rodrigues_from_rotation, rotation_from_rodrigues};
/// use nalgebra::Vector3;
/// let v = Vector3::new(0.3, -1.2, 2.0);
/// assert!((rodrigues_from_rotation(&rotation_from_rodrigues(&v)) - v).norm() < 1e-12);
/// assert_eq!(rodrigues_from_rotation(&nalgebra::Rotation3::identity()), Vector3::zeros());
/// ```
#[must_use]
pub fn rodrigues_from_rotation(r: &Rotation3<f64>) -> Vector3<f64> {
    let m = r.matrix();
    let w = Vector3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    ) / 2.0;
    // hypot rather than a sum of squares, which underflows for angles below ~1e-154.
    let sin_theta = w.x.hypot(w.y).hypot(w.z);
    let cos_theta = ((m.trace() - 1.0) / 2.0).clamp(-1.0, 1.0);
    let theta = sin_theta.atan2(cos_theta);
    if cos_theta >= 0.0 {
        if sin_theta == 0.0 {
            return Vector3::zeros();
        }
        return w * (theta / sin_theta);
    }
    let b = (m + m.transpose()) / 2.0 - Matrix3::identity() * cos_theta;
    let j = (0..3).fold(
        0,
        |best, i| if b[(i, i)] > b[(best, best)] { i } else { best },
    );
    let column = b.column(j).into_owned();
    let norm = column.norm();
    if norm == 0.0 {
        // Only for a matrix that is not a rotation (for one, b has trace 1 − cos θ ≥ 1 here).
        return Vector3::zeros();
    }
    let axis = column / norm;
    let axis = if axis.dot(&w) < 0.0 { -axis } else { axis };
    axis * theta
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elementary_rotations_are_rotations() {
        for a in [-3.0, -0.5, 0.0, 1.0, 2.9] {
            for q in [rotation_z(a), rotation_y(a)] {
                let m = q.matrix();
                assert!((m.transpose() * m - Matrix3::identity()).norm() < 1e-15);
                assert!((m.determinant() - 1.0).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn euler_gimbal_pi_puts_the_rotation_in_gamma() {
        // θ = π: Q = Q_z(φ − γ) Q_y(π).
        let q = rotation_z(0.7) * rotation_y(PI);
        let e = EulerZyz::from_rotation(&q);
        assert_eq!((e.phi, e.theta), (0.0, PI));
        assert!((e.rotation().matrix() - q.matrix()).norm() < 1e-14);
        assert!((e.gamma - (-0.7)).abs() < 1e-14);
    }

    #[test]
    fn euler_angles_stay_in_their_ranges_at_minus_pi() {
        // γ = π exactly and φ = −π: returned as π, not −π.
        let q = EulerZyz {
            phi: -PI,
            theta: 1.0,
            gamma: PI,
        }
        .rotation();
        let e = EulerZyz::from_rotation(&q);
        assert!(e.phi > -PI && e.phi <= PI && e.gamma > -PI && e.gamma <= PI);
        assert!((e.rotation().matrix() - q.matrix()).norm() < 1e-14);
    }

    #[test]
    fn rodrigues_small_angle_series_matches_the_closed_form_at_the_switch() {
        // Just below the switch the series is used; the closed form is still accurate there.
        let theta = SMALL_ANGLE * 0.999_999;
        let v = Vector3::new(1.0, -2.0, 0.5).normalize() * theta;
        let w = cross_matrix(&v);
        let closed = Matrix3::identity()
            + w * (theta.sin() / theta)
            + w * w * (2.0 * (theta / 2.0).sin().powi(2) / (theta * theta));
        assert!((rotation_from_rodrigues(&v).matrix() - closed).norm() < 1e-15);
    }

    #[test]
    fn rodrigues_of_a_half_turn_recovers_the_axis_up_to_sign() {
        for axis in [
            Vector3::x(),
            Vector3::new(1.0, 1.0, 0.0).normalize(),
            Vector3::new(-0.2, 0.5, 0.9).normalize(),
        ] {
            let v = rodrigues_from_rotation(&rotation_from_rodrigues(&(axis * PI)));
            assert!((v.norm() - PI).abs() < 1e-12);
            assert!(v.normalize().cross(&axis).norm() < 1e-12);
        }
    }

    #[test]
    fn qz_bar_transpose_undoes_the_in_plane_rotation() {
        let g = 2.3041;
        let q = rotation_z(g);
        let r = qz_bar_transpose(g) * q.matrix().fixed_view::<2, 2>(0, 0);
        assert!((r - Matrix2::identity()).norm() < 1e-15);
    }
}
