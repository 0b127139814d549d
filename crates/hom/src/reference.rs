//! The reference line Π_1 of the 1-D projection (Sec. 3.2, Eq. 25–27) and the reference plane Π_2
//! of the 2-D projection (Sec. 4.4, Eq. 53–55), with the geometry their columns carry.

use nalgebra::{Matrix2, Matrix3, Rotation2, Rotation3, Vector1, Vector2, Vector3};

use crate::line::LINE_AT_INFINITY;
use crate::projection::project;

/// Π_1 = [q_1  s] (Eq. 26): the line y = 0 rotated by `q` and translated by `s`, so that the point
/// `x` of the line goes to `p = Π_1 H[x]` (Eq. 25).
///
/// ```
/// use nalgebra::{Matrix2, Rotation2, Vector2};
/// let pi1 = hom::reference_line(&Rotation2::identity(), &Vector2::new(0.0, 2.0));
/// assert_eq!(pi1, Matrix2::new(1.0, 0.0, 0.0, 2.0));
/// ```
#[must_use]
pub fn reference_line(q: &Rotation2<f64>, s: &Vector2<f64>) -> Matrix2<f64> {
    Matrix2::from_columns(&[q.matrix().column(0).into_owned(), *s])
}

/// The signed distance of the reference line from the origin, `det Π_1` (Sec. 3.2). Zero when the
/// origin lies on the line (Π_1 singular).
///
/// ```
/// use nalgebra::{Rotation2, Vector2};
/// let pi1 = hom::reference_line(&Rotation2::new(0.3), &Vector2::new(0.0, 2.0));
/// assert!((hom::reference_line_distance(&pi1) - 2.0 * 0.3f64.cos()).abs() < 1e-12);
/// ```
#[must_use]
pub fn reference_line_distance(pi1: &Matrix2<f64>) -> f64 {
    pi1.determinant()
}

/// The 1-D projection `α = P_{Π_1}[x] = H^-1[Π_1 H[x]]` (Eq. 27): the point of the real line y = 0 seen
/// from the origin, on the projective line y = 1. `None` when the ray through the image of x is
/// parallel to y = 1.
///
/// ```
/// use nalgebra::{Rotation2, Vector2};
/// let pi1 = hom::reference_line(&Rotation2::identity(), &Vector2::new(0.0, 2.0)); // the line y = 2
/// assert_eq!(hom::project_1d(&pi1, 4.0), Some(2.0)); // (4, 2) is seen through (2, 1)
/// ```
#[must_use]
pub fn project_1d(pi1: &Matrix2<f64>, x: f64) -> Option<f64> {
    project(pi1, &Vector1::new(x)).map(|a| a.x)
}

/// Π_2 = [q_1  q_2  s] (Eq. 54): the plane z = 0 rotated by `q` and translated by `s`, so that the
/// point `x` of the plane goes to `p = Q H_0[x] + s = Π_2 H[x]` (Eq. 53).
///
/// ```
/// use nalgebra::{Matrix3, Rotation3, Vector3};
/// let pi2 = hom::reference_plane(&Rotation3::identity(), &Vector3::new(0.0, 0.0, 2.0));
/// assert_eq!(pi2, Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 2.0));
/// ```
#[must_use]
pub fn reference_plane(q: &Rotation3<f64>, s: &Vector3<f64>) -> Matrix3<f64> {
    let q = q.matrix();
    Matrix3::from_columns(&[q.column(0).into_owned(), q.column(1).into_owned(), *s])
}

/// The normal of the reference plane, `q_3 = q_1 × q_2` (Eq. 66).
///
/// ```
/// use nalgebra::{Rotation3, Vector3};
/// let q = Rotation3::from_euler_angles(0.1, 0.2, 0.3);
/// let pi2 = hom::reference_plane(&q, &Vector3::new(0.0, 0.0, 2.0));
/// assert!((hom::reference_plane_normal(&pi2) - q.matrix().column(2)).norm() < 1e-12);
/// ```
#[must_use]
pub fn reference_plane_normal(pi2: &Matrix3<f64>) -> Vector3<f64> {
    pi2.column(0).cross(&pi2.column(1))
}

/// The signed distance of the reference plane from the origin, `det Π_2 = q_3^T s` (Sec. 4.4). Zero
/// when the origin lies on the plane (Π_2 singular).
///
/// ```
/// use nalgebra::{Rotation3, Vector3};
/// let pi2 = hom::reference_plane(&Rotation3::identity(), &Vector3::new(5.0, -1.0, 2.0));
/// assert!((hom::reference_plane_distance(&pi2) - 2.0).abs() < 1e-12);
/// ```
#[must_use]
pub fn reference_plane_distance(pi2: &Matrix3<f64>) -> f64 {
    pi2.determinant()
}

/// The image of the line at infinity under P_{Π_2}, `m_∞ = Π_2^-T l_∞` (Eq. 67): the horizon of the
/// reference plane, parallel to its normal q_3 (`m_∞ = q_3 / det Π_2`). `None` when Π_2 is singular.
///
/// ```
/// use nalgebra::{Rotation3, Vector3};
/// let q = Rotation3::from_euler_angles(0.4, -0.2, 1.0);
/// let pi2 = hom::reference_plane(&q, &Vector3::new(0.1, 0.2, 3.0));
/// let m_inf = hom::horizon(&pi2).unwrap();
/// assert!(m_inf.cross(&hom::reference_plane_normal(&pi2)).norm() < 1e-12);
/// ```
#[must_use]
pub fn horizon(pi2: &Matrix3<f64>) -> Option<Vector3<f64>> {
    crate::line::transform_line(pi2, &LINE_AT_INFINITY)
}
