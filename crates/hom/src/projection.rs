//! The projection operators of Sec. 2.2: P_M (Eq. 14), P_{M,s} (Eq. 15) and the inverse
//! P_{M,s}^-1 = P_{M^-1,s} (Eq. 17), for points of any dimension n with an (n+1)×(n+1) matrix M.

use nalgebra::{
    DefaultAllocator, DimName, DimNameAdd, DimNameSum, OMatrix, OVector, Storage, U1, Vector,
    allocator::Allocator,
};

use crate::operators::{scaled_head, to_homogeneous_with};

/// The (n+1)×(n+1) matrix type that acts on points of dimension `D`.
pub type ProjMatrix<D> = OMatrix<f64, DimNameSum<D, U1>, DimNameSum<D, U1>>;

/// P_{M,s} (Eq. 15): `H_s^-1[M H_s[x]]`.
///
/// Returns `None` when `s = 0`, when `M H_s[x]` is an ideal point (`x` is mapped to infinity), or
/// when the result is not finite.
///
/// ```
/// use nalgebra::{Matrix3, Vector2};
/// let m = Matrix3::new(2.0, 0.0, 1.0,
///                      0.0, 2.0, 0.0,
///                      0.0, 0.0, 1.0);
/// // P_{M,s} = P_{Xi_s^-1 M Xi_s} (Eq. 18): with s = 2 the translation column counts twice.
/// assert_eq!(hom::project_with(&m, &Vector2::new(1.0, 1.0), 2.0), Some(Vector2::new(4.0, 2.0)));
/// assert_eq!(hom::project(&m, &Vector2::new(1.0, 1.0)), Some(Vector2::new(3.0, 2.0)));
/// ```
#[must_use]
pub fn project_with<D, S>(
    m: &ProjMatrix<D>,
    x: &Vector<f64, D, S>,
    s: f64,
) -> Option<OVector<f64, D>>
where
    D: DimName + DimNameAdd<U1>,
    S: Storage<f64, D>,
    DefaultAllocator: Allocator<D>
        + Allocator<DimNameSum<D, U1>>
        + Allocator<DimNameSum<D, U1>, DimNameSum<D, U1>>,
{
    let y = m * to_homogeneous_with(x, s);
    scaled_head(&y, y[D::DIM], s)
}

/// P_M (Eq. 14): `H^-1[M H[x]]`, the projective transformation of the point `x` by `M`.
///
/// Returns `None` when `x` is mapped to an ideal point (or to a non-finite one).
///
/// ```
/// use nalgebra::{Matrix3, Vector2};
/// let g = Matrix3::new(1.0, 0.0, 0.0,
///                      0.0, 1.0, 0.0,
///                      1.0, 0.0, 1.0);
/// assert_eq!(hom::project(&g, &Vector2::new(1.0, 4.0)), Some(Vector2::new(0.5, 2.0)));
/// assert_eq!(hom::project(&g, &Vector2::new(-1.0, 4.0)), None); // on the line sent to infinity
/// ```
#[must_use]
pub fn project<D, S>(m: &ProjMatrix<D>, x: &Vector<f64, D, S>) -> Option<OVector<f64, D>>
where
    D: DimName + DimNameAdd<U1>,
    S: Storage<f64, D>,
    DefaultAllocator: Allocator<D>
        + Allocator<DimNameSum<D, U1>>
        + Allocator<DimNameSum<D, U1>, DimNameSum<D, U1>>,
{
    project_with(m, x, 1.0)
}

/// P_{M,s}^-1 = P_{M^-1,s} (Eq. 17): the inverse projection. `None` when `M` is singular or the
/// point is mapped to infinity.
///
/// ```
/// use nalgebra::{Matrix3, Vector2};
/// let g = Matrix3::new(2.0, 0.0, 1.0,
///                      0.0, 3.0, 0.0,
///                      0.0, 0.0, 1.0);
/// assert_eq!(hom::project_inverse_with(&g, &Vector2::new(3.0, 3.0), 1.0), Some(Vector2::new(1.0, 1.0)));
/// ```
#[must_use]
pub fn project_inverse_with<D, S>(
    m: &ProjMatrix<D>,
    x: &Vector<f64, D, S>,
    s: f64,
) -> Option<OVector<f64, D>>
where
    D: DimName + DimNameAdd<U1>,
    S: Storage<f64, D>,
    DefaultAllocator: Allocator<D>
        + Allocator<DimNameSum<D, U1>>
        + Allocator<DimNameSum<D, U1>, DimNameSum<D, U1>>,
{
    let inv = m.clone().try_inverse()?;
    project_with(&inv, x, s)
}

/// P_M over a slice: `out[i] = P_M[xs[i]]`, without allocating. Processes
/// `min(xs.len(), out.len())` points.
///
/// ```
/// use nalgebra::{Matrix3, Vector2};
/// let g = Matrix3::new_translation(&Vector2::new(1.0, 0.0));
/// let xs = [Vector2::new(0.0, 0.0), Vector2::new(1.0, 2.0)];
/// let mut out = [None; 2];
/// hom::project_into(&g, &xs, &mut out);
/// assert_eq!(out, [Some(Vector2::new(1.0, 0.0)), Some(Vector2::new(2.0, 2.0))]);
/// ```
pub fn project_into<D>(
    m: &ProjMatrix<D>,
    xs: &[OVector<f64, D>],
    out: &mut [Option<OVector<f64, D>>],
) where
    D: DimName + DimNameAdd<U1>,
    DefaultAllocator: Allocator<D>
        + Allocator<DimNameSum<D, U1>>
        + Allocator<DimNameSum<D, U1>, DimNameSum<D, U1>>,
{
    for (x, o) in xs.iter().zip(out.iter_mut()) {
        *o = project(m, x);
    }
}

/// P_M as a lazy iterator over a slice of points: nothing is allocated.
///
/// ```
/// use nalgebra::{Matrix3, Vector2};
/// let g = Matrix3::new_scaling(2.0);
/// let xs = [Vector2::new(1.0, 2.0)];
/// let ys: Vec<_> = hom::project_iter(&g, &xs).collect();
/// assert_eq!(ys, [Some(Vector2::new(2.0, 4.0))]);
/// // λM is the same projection as M (Eq. 16)
/// assert_eq!(hom::project_iter(&(g * 3.0), &xs).next(), Some(ys[0]));
/// ```
pub fn project_iter<'a, D>(
    m: &'a ProjMatrix<D>,
    xs: &'a [OVector<f64, D>],
) -> impl Iterator<Item = Option<OVector<f64, D>>> + 'a
where
    D: DimName + DimNameAdd<U1>,
    DefaultAllocator: Allocator<D>
        + Allocator<DimNameSum<D, U1>>
        + Allocator<DimNameSum<D, U1>, DimNameSum<D, U1>>,
{
    xs.iter().map(move |x| project(m, x))
}
