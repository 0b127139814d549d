//! Lines of the plane (Sec. 4.1–4.3) and their transformation by a 2-D projection (Sec. 4.5).
//!
//! A line `l = [l1, l2, l3]` is the set of points `x` with `l^T H[x] = 0` (Eq. 32); `l` and `λ l`
//! (λ ≠ 0) are the same line. Homogeneous points of the plane are `Vector3<f64>` and may be ideal.

use nalgebra::{Matrix3, Vector2, Vector3};

use crate::operators::{from_homogeneous, to_homogeneous, truncate};

/// A line of the plane in homogeneous form, `l^T H[x] = 0` (Eq. 32).
pub type Line = Vector3<f64>;

/// `l_∞ = H[0_2] = [0, 0, 1]` (Eq. 46), the line at infinity: every ideal point lies on it.
pub const LINE_AT_INFINITY: Line = Vector3::new(0.0, 0.0, 1.0);

/// The line through two points (Eq. 33): `l = H[x1] × H[x2]`. The zero vector if `x1 = x2`.
///
/// ```
/// use nalgebra::{Vector2, Vector3};
/// // the line y = 1 is 0·x + 1·y − 1 = 0
/// let l = hom::line_through(&Vector2::new(0.0, 1.0), &Vector2::new(1.0, 1.0));
/// assert_eq!(l, Vector3::new(0.0, 1.0, -1.0));
/// ```
#[must_use]
pub fn line_through(x1: &Vector2<f64>, x2: &Vector2<f64>) -> Line {
    join(&to_homogeneous(x1), &to_homogeneous(x2))
}

/// The line through two homogeneous points `y1 × y2` (Eq. 33 for points that may be ideal; the
/// join of two ideal points is the line at infinity, Eq. 46).
///
/// ```
/// use nalgebra::Vector3;
/// let l = hom::join(&Vector3::new(1.0, 0.0, 0.0), &Vector3::new(0.0, 1.0, 0.0));
/// assert_eq!(l, hom::LINE_AT_INFINITY);
/// ```
#[must_use]
pub fn join(y1: &Vector3<f64>, y2: &Vector3<f64>) -> Line {
    y1.cross(y2)
}

/// The meet of two lines as a homogeneous point, `λ H[x] = l1 × l2` (Eq. 34). Ideal (scale 0)
/// when the lines are parallel (Eq. 43); the zero vector when they are the same line.
///
/// ```
/// use nalgebra::Vector3;
/// let y = hom::meet(&Vector3::new(1.0, 0.0, -1.0), &Vector3::new(1.0, 0.0, -2.0)); // x = 1, x = 2
/// assert_eq!(hom::scale_of(&y), 0.0);
/// ```
#[must_use]
pub fn meet(l1: &Line, l2: &Line) -> Vector3<f64> {
    l1.cross(l2)
}

/// The intersection point of two lines, `x = H^-1[l1 × l2]` (Eq. 35); `None` when their meet is
/// exactly ideal (or zero: the same line). Lines that are parallel only up to rounding meet at a
/// huge finite point: where that matters, test [`meet`] with [`is_ideal`](crate::is_ideal) and a
/// tolerance.
///
/// ```
/// use nalgebra::{Vector2, Vector3};
/// let x = hom::intersection(&Vector3::new(1.0, 0.0, -1.0), &Vector3::new(0.0, 1.0, -2.0));
/// assert_eq!(x, Some(Vector2::new(1.0, 2.0)));
/// ```
#[must_use]
pub fn intersection(l1: &Line, l2: &Line) -> Option<Vector2<f64>> {
    from_homogeneous(&meet(l1, l2))
}

/// The line parallel to `l` of Eq. 36: `l + δ H[0_2]`, i.e. `[l1, l2, l3 + δ]`. For a line with
/// unit normal `[l1, l2]` it lies at signed distance `-δ` from `l` along that normal.
///
/// ```
/// use nalgebra::Vector3;
/// assert_eq!(hom::parallel_line(&Vector3::new(0.0, 1.0, -1.0), 2.0), Vector3::new(0.0, 1.0, 1.0));
/// ```
#[must_use]
pub fn parallel_line(l: &Line, delta: f64) -> Line {
    l + delta * LINE_AT_INFINITY
}

/// Whether two lines are parallel (Eq. 36) up to a relative tolerance: their meet is an ideal
/// point. Identical lines count as parallel.
///
/// ```
/// use nalgebra::Vector3;
/// let l = Vector3::new(1.0, 2.0, 3.0);
/// assert!(hom::are_parallel(&l, &hom::parallel_line(&l, 5.0), 1e-12));
/// assert!(!hom::are_parallel(&l, &Vector3::new(2.0, 1.0, 3.0), 1e-12));
/// ```
#[must_use]
pub fn are_parallel(l1: &Line, l2: &Line, tol: f64) -> bool {
    let n1 = truncate(l1);
    let n2 = truncate(l2);
    let cross = n1.x * n2.y - n1.y * n2.x;
    cross.abs() <= tol * n1.norm() * n2.norm()
}

/// The ideal point of a line, `ψ = [-l2, l1, 0]` (Eq. 44): where the line and all lines parallel
/// to it meet. Eq. 47 writes it as `l × l_∞`, which is `-ψ`, the same point (Eq. 11).
///
/// ```
/// use nalgebra::Vector3;
/// let l = Vector3::new(1.0, 2.0, 3.0);
/// assert_eq!(hom::ideal_point(&l), Vector3::new(-2.0, 1.0, 0.0));
/// assert_eq!(-hom::ideal_point(&l), l.cross(&hom::LINE_AT_INFINITY));
/// ```
#[must_use]
pub fn ideal_point(l: &Line) -> Vector3<f64> {
    Vector3::new(-l.y, l.x, 0.0)
}

/// A direction vector `λ d = H_0^-1[ψ]` of the line (Eq. 45, 48), not normalized: `[-l2, l1]`.
///
/// ```
/// use nalgebra::Vector2;
/// // the line y = x
/// let l = hom::line_through(&Vector2::new(0.0, 0.0), &Vector2::new(1.0, 1.0));
/// let d = hom::line_direction(&l);
/// assert_eq!(d.x, d.y);
/// ```
#[must_use]
pub fn line_direction(l: &Line) -> Vector2<f64> {
    truncate(&ideal_point(l))
}

/// The cofactor matrix `cof M = det(M) M^-T`, defined for every 3×3 matrix (singular included):
/// the matrix of the cross-product identity `(M u) × (M v) = cof(M) (u × v)` (Eq. 64).
///
/// ```
/// use nalgebra::{Matrix3, Vector3};
/// let m = Matrix3::new(2.0, 1.0, 0.0, 0.0, 1.0, 3.0, 1.0, 0.0, 1.0);
/// let (u, v) = (Vector3::new(1.0, 2.0, 3.0), Vector3::new(-1.0, 0.0, 2.0));
/// assert!(((m * u).cross(&(m * v)) - hom::cofactor(&m) * u.cross(&v)).norm() < 1e-12);
/// ```
#[must_use]
pub fn cofactor(m: &Matrix3<f64>) -> Matrix3<f64> {
    let (c0, c1, c2) = (m.column(0), m.column(1), m.column(2));
    Matrix3::from_columns(&[c1.cross(&c2), c2.cross(&c0), c0.cross(&c1)])
}

/// The image `m = Π^-T l` (Eq. 59) of the line `l` under the projection P_Π: the points of `l`
/// are mapped to the points of `m` (straightness, Sec. 4.5.1). `None` when `Π` is singular.
///
/// ```
/// use nalgebra::{Matrix3, Vector2};
/// let pi = Matrix3::new(1.0, 0.0, 2.0, 0.0, 1.0, 3.0, 0.0, 0.0, 1.0); // translation by (2, 3)
/// let l = hom::line_through(&Vector2::new(0.0, 0.0), &Vector2::new(1.0, 0.0)); // y = 0
/// let m = hom::transform_line(&pi, &l).unwrap();
/// let on_m = hom::to_homogeneous(&Vector2::new(7.0, 3.0)); // y = 3
/// assert!(m.dot(&on_m).abs() < 1e-12);
/// ```
#[must_use]
pub fn transform_line(pi: &Matrix3<f64>, l: &Line) -> Option<Line> {
    Some(pi.try_inverse()?.transpose() * l)
}
