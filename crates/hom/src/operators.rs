//! The operators of Sec. 2.1: H, H_s, H_0, S, H_0^-1, H_s^-1, H^-1 and the matrix Xi_s.
//!
//! A point of dimension n is an `OVector<f64, D>` with `D` = n (for n = 2 that is
//! `nalgebra::Vector2<f64>`); its homogeneous coordinates are an `OVector<f64, D + 1>`.
//! Every function works for any n that nalgebra's type-level dimensions allow (n = 1, 2, 3, …).

use nalgebra::{
    DefaultAllocator, Dim, DimName, DimNameAdd, DimNameDiff, DimNameSub, DimNameSum, OMatrix,
    OVector, Storage, U1, Vector, allocator::Allocator,
};

/// H_s (Eq. 6): appends the scale `s` to `x`, giving `[x; s]`.
///
/// ```
/// use nalgebra::{Vector2, Vector3};
/// assert_eq!(hom::to_homogeneous_with(&Vector2::new(1.0, 2.0), 3.0), Vector3::new(1.0, 2.0, 3.0));
/// ```
#[must_use]
pub fn to_homogeneous_with<D, S>(x: &Vector<f64, D, S>, s: f64) -> OVector<f64, DimNameSum<D, U1>>
where
    D: DimName + DimNameAdd<U1>,
    S: Storage<f64, D>,
    DefaultAllocator: Allocator<DimNameSum<D, U1>>,
{
    let n = D::DIM;
    OVector::<f64, DimNameSum<D, U1>>::from_fn(|i, _| if i < n { x[i] } else { s })
}

/// H (Eq. 2): the homogeneous coordinates `[x; 1]` of the point `x`.
///
/// ```
/// use nalgebra::{Vector2, Vector3};
/// assert_eq!(hom::to_homogeneous(&Vector2::new(1.0, 2.0)), Vector3::new(1.0, 2.0, 1.0));
/// ```
#[must_use]
pub fn to_homogeneous<D, S>(x: &Vector<f64, D, S>) -> OVector<f64, DimNameSum<D, U1>>
where
    D: DimName + DimNameAdd<U1>,
    S: Storage<f64, D>,
    DefaultAllocator: Allocator<DimNameSum<D, U1>>,
{
    to_homogeneous_with(x, 1.0)
}

/// H_0 (Eq. 4): `[x; 0]`, the ideal point in the direction of `x` (Eq. 5).
///
/// ```
/// use nalgebra::{Vector2, Vector3};
/// assert_eq!(hom::direction(&Vector2::new(1.0, 2.0)), Vector3::new(1.0, 2.0, 0.0));
/// ```
#[must_use]
pub fn direction<D, S>(x: &Vector<f64, D, S>) -> OVector<f64, DimNameSum<D, U1>>
where
    D: DimName + DimNameAdd<U1>,
    S: Storage<f64, D>,
    DefaultAllocator: Allocator<DimNameSum<D, U1>>,
{
    to_homogeneous_with(x, 0.0)
}

/// S (Eq. 3): the scale, i.e. the last entry, of any vector with at least one entry.
///
/// ```
/// use nalgebra::Vector3;
/// assert_eq!(hom::scale_of(&Vector3::new(4.0, 5.0, 6.0)), 6.0);
/// ```
#[must_use]
pub fn scale_of<D, S>(y: &Vector<f64, D, S>) -> f64
where
    D: DimName,
    S: Storage<f64, D>,
{
    y[D::DIM - 1]
}

/// H_0^-1 (Eq. 8): `y` without its last entry. Linear (Eq. 10); defined for ideal points too.
///
/// ```
/// use nalgebra::{Vector2, Vector3};
/// assert_eq!(hom::truncate(&Vector3::new(4.0, 5.0, 0.0)), Vector2::new(4.0, 5.0));
/// ```
#[must_use]
pub fn truncate<D1, S>(y: &Vector<f64, D1, S>) -> OVector<f64, DimNameDiff<D1, U1>>
where
    D1: DimName + DimNameSub<U1>,
    S: Storage<f64, D1>,
    DefaultAllocator: Allocator<DimNameDiff<D1, U1>>,
{
    OVector::<f64, DimNameDiff<D1, U1>>::from_fn(|i, _| y[i])
}

/// H_s^-1 (Eq. 9): `s / S[y] · H_0^-1[y]`, the point whose H_s is proportional to `y`.
///
/// Returns `None` when `s = 0` (H_0 has no inverse of this form: use [`truncate`]), when `y` is an
/// ideal point (`S[y] = 0`), or when the quotient is not finite (NaN input, or a scale so small
/// that the division overflows).
///
/// ```
/// use nalgebra::{Vector2, Vector3};
/// let y = Vector3::new(2.0, 4.0, 2.0);
/// assert_eq!(hom::from_homogeneous_with(&y, 3.0), Some(Vector2::new(3.0, 6.0)));
/// assert_eq!(hom::from_homogeneous_with(&Vector3::new(1.0, 1.0, 0.0), 3.0), None);
/// ```
#[must_use]
pub fn from_homogeneous_with<D1, S>(
    y: &Vector<f64, D1, S>,
    s: f64,
) -> Option<OVector<f64, DimNameDiff<D1, U1>>>
where
    D1: DimName + DimNameSub<U1>,
    S: Storage<f64, D1>,
    DefaultAllocator: Allocator<DimNameDiff<D1, U1>>,
{
    scaled_head(y, scale_of(y), s)
}

/// H^-1 (Eq. 9 with s = 1): the point `x` of the homogeneous vector `y = λ H[x]`.
///
/// Returns `None` for an ideal point (`S[y] = 0`) or a non-finite result — never a silent
/// division by zero and never the numerator passed through.
///
/// ```
/// use nalgebra::{Vector2, Vector3};
/// assert_eq!(hom::from_homogeneous(&Vector3::new(2.0, 4.0, 2.0)), Some(Vector2::new(1.0, 2.0)));
/// assert_eq!(hom::from_homogeneous(&Vector3::new(2.0, 4.0, 0.0)), None);
/// ```
#[must_use]
pub fn from_homogeneous<D1, S>(y: &Vector<f64, D1, S>) -> Option<OVector<f64, DimNameDiff<D1, U1>>>
where
    D1: DimName + DimNameSub<U1>,
    S: Storage<f64, D1>,
    DefaultAllocator: Allocator<DimNameDiff<D1, U1>>,
{
    from_homogeneous_with(y, 1.0)
}

/// H^-1 over a slice: `out[i] = H^-1[ys[i]]`, without allocating. Processes
/// `min(ys.len(), out.len())` points.
///
/// ```
/// use nalgebra::{Vector2, Vector3};
/// let ys = [Vector3::new(2.0, 4.0, 2.0), Vector3::new(1.0, 0.0, 0.0)];
/// let mut out = [None; 2];
/// hom::from_homogeneous_into(&ys, &mut out);
/// assert_eq!(out, [Some(Vector2::new(1.0, 2.0)), None]);
/// ```
pub fn from_homogeneous_into<D1>(
    ys: &[OVector<f64, D1>],
    out: &mut [Option<OVector<f64, DimNameDiff<D1, U1>>>],
) where
    D1: DimName + DimNameSub<U1>,
    DefaultAllocator: Allocator<D1> + Allocator<DimNameDiff<D1, U1>>,
{
    for (y, o) in ys.iter().zip(out.iter_mut()) {
        *o = from_homogeneous(y);
    }
}

/// Xi_s (Eq. 13): the (n+1)×(n+1) matrix diag(1, …, 1, s), so that `H_s[x] = Xi_s H[x]` (Eq. 12,
/// P14). The type parameter is the point dimension n.
///
/// ```
/// use nalgebra::{Matrix3, U2};
/// assert_eq!(hom::xi::<U2>(5.0), Matrix3::from_diagonal(&[1.0, 1.0, 5.0].into()));
/// ```
#[must_use]
pub fn xi<D>(s: f64) -> OMatrix<f64, DimNameSum<D, U1>, DimNameSum<D, U1>>
where
    D: DimName + DimNameAdd<U1>,
    DefaultAllocator: Allocator<DimNameSum<D, U1>, DimNameSum<D, U1>>,
{
    let mut m = OMatrix::<f64, DimNameSum<D, U1>, DimNameSum<D, U1>>::identity();
    m[(D::DIM, D::DIM)] = s;
    m
}

/// Whether `y` is an ideal point (Eq. 5) up to a relative tolerance: `|S[y]| ≤ tol · ‖H_0^-1[y]‖`.
/// The zero vector is no point at all and is not ideal. Use it where a computed point (e.g. a
/// vanishing point, the meet of nearly parallel lines) should be treated as lying at infinity.
///
/// ```
/// use nalgebra::Vector3;
/// assert!(hom::is_ideal(&Vector3::new(1.0, 2.0, 1e-14), 1e-12));
/// assert!(!hom::is_ideal(&Vector3::new(1.0, 2.0, 1e-3), 1e-12));
/// ```
#[must_use]
pub fn is_ideal<D1, S>(y: &Vector<f64, D1, S>, tol: f64) -> bool
where
    D1: DimName,
    S: Storage<f64, D1>,
{
    let n = D1::DIM - 1;
    let head = y.rows_generic(0, nalgebra::Dyn(n)).norm();
    head > 0.0 && scale_of(y).abs() <= tol * head
}

/// `k · H_0^-1[y]` with `k = s / scale`, or `None` if that is not a finite point. Shared by H_s^-1
/// and P_{M,s}, whose inputs differ only in how nalgebra knows the output dimension.
pub(crate) fn scaled_head<D, R, S>(
    y: &Vector<f64, R, S>,
    scale: f64,
    s: f64,
) -> Option<OVector<f64, D>>
where
    D: DimName,
    R: Dim,
    S: Storage<f64, R>,
    DefaultAllocator: Allocator<D>,
{
    if s == 0.0 || scale == 0.0 {
        return None;
    }
    let k = s / scale;
    let x = OVector::<f64, D>::from_fn(|i, _| y[i] * k);
    x.iter().all(|v| v.is_finite()).then_some(x)
}
