//! The direct linear transformation (App. A, Eq. 120–127), on raw and on Hartley-normalized
//! coordinates, and the exact four-point solution used for the samples of the robust fits.

use nalgebra::{DMatrix, Matrix3, Vector2, Vector3};

use super::EstimateError;
use super::normalize::Similarity;
use super::validate::validate;

/// Iteration limit handed to nalgebra's SVD (it converges in a few dozen sweeps on a 9-column
/// matrix; the limit only turns a pathological input into an error instead of a hang).
const MAX_SVD_ITERATIONS: usize = 10_000;

/// The Hartley-normalized DLT matrix must have rank 8: σ_8 > `RANK_TOLERANCE` · σ_1, or the
/// correspondences do not determine a unique homography.
const RANK_TOLERANCE: f64 = 1e-12;

/// A DLT solution: G and the singular values σ_1 ≥ … ≥ σ_9 of the system matrix it came from.
#[derive(Debug, Clone, Copy)]
pub(crate) struct DltSolution {
    pub matrix: Matrix3<f64>,
    pub singular_values: [f64; 9],
}

/// The direct linear transformation of App. A on the raw coordinates: stacks the rows
/// A_k (Eq. 127) of every correspondence into 𝔸 (Eq. 126) and returns G from the right-singular
/// vector ḡ of the smallest singular value of 𝔸, ‖ḡ‖ = 1 (Eq. 120, rows of G).
///
/// `src` are the points ρ_k of the reference plane, `dst` the points μ_k of the image (any units);
/// the result maps `src` to `dst`: `dst ≈ hom::project(&g, &src)` (Eq. 85). G has unit Frobenius
/// norm and the sign that gives the points positive scale, Σ_k S\[G H\[ρ_k]] > 0 (Eq. 88; if
/// that sum vanishes, the entry of largest magnitude is positive).
///
/// With four points 𝔸 is 8×9; it is padded with a zero row so that the SVD yields the full 9×9
/// V and the null vector is exact. With coordinates of very different magnitudes (pixels) the
/// system is badly conditioned: prefer [`dlt_normalized`].
///
/// # Errors
/// [`EstimateError::LengthMismatch`], [`EstimateError::TooFewPoints`] (fewer than 4),
/// [`EstimateError::NonFinite`], [`EstimateError::RepeatedPoint`], [`EstimateError::Collinear`]
/// (all points, or all but one, of a set on a line), [`EstimateError::Degenerate`] (the SVD did
/// not converge).
///
/// ```
/// use docam::estimate::dlt;
/// use nalgebra::{Matrix3, Vector2};
/// let truth = Matrix3::new(2.0, 0.1, 3.0, -0.2, 1.5, 1.0, 0.01, 0.02, 1.0);
/// let src = [Vector2::new(0.0, 0.0), Vector2::new(4.0, 0.0), Vector2::new(4.0, 3.0), Vector2::new(0.0, 3.0)];
/// let dst: Vec<_> = src.iter().map(|p| hom::project(&truth, p).unwrap()).collect();
/// let g = dlt(&src, &dst)?;
/// let truth = truth / truth.norm(); // the same scale (unit Frobenius norm) and sign (g33 > 0 here)
/// assert!((g - truth).norm() < 1e-12);
/// # Ok::<(), docam::estimate::EstimateError>(())
/// ```
pub fn dlt(src: &[Vector2<f64>], dst: &[Vector2<f64>]) -> Result<Matrix3<f64>, EstimateError> {
    validate(src, dst)?;
    let solution = null_vector(src, dst)?;
    Ok(orient(&solution.matrix, src))
}

/// The DLT of App. A on Hartley-normalized coordinates — the default estimator: each point set is
/// moved by a similarity T so that its centroid is at the origin and its mean distance from it
/// is √2, the DLT ([`dlt`]) solves for Ĝ between the normalized sets, and
/// G = T_dst⁻¹ Ĝ T_src. This makes the system well conditioned whatever the units (R. Hartley,
/// "In defense of the eight-point algorithm", IEEE TPAMI 19(6), 1997).
///
/// Scale and sign of G as for [`dlt`].
///
/// # Errors
/// As [`dlt`]; also [`EstimateError::Degenerate`] when the normalized system has rank below 8
/// (σ_8 ≤ 10⁻¹² σ_1).
///
/// ```
/// use docam::estimate::dlt_normalized;
/// use nalgebra::{Matrix3, Vector2};
/// // a camera-like homography from a page in millimetres to pixels
/// let truth = Matrix3::new(2.1, 0.3, 320.0, -0.1, 1.9, 240.0, 2e-4, 4e-4, 1.0);
/// let src: Vec<_> = (0..5).flat_map(|i| (0..4).map(move |j| Vector2::new(50.0 * i as f64, 70.0 * j as f64))).collect();
/// let dst: Vec<_> = src.iter().map(|p| hom::project(&truth, p).unwrap()).collect();
/// let g = dlt_normalized(&src, &dst)?;
/// for (p, q) in src.iter().zip(&dst) {
///     assert!((hom::project(&g, p).unwrap() - q).norm() < 1e-9);
/// }
/// # Ok::<(), docam::estimate::EstimateError>(())
/// ```
pub fn dlt_normalized(
    src: &[Vector2<f64>],
    dst: &[Vector2<f64>],
) -> Result<Matrix3<f64>, EstimateError> {
    validate(src, dst)?;
    Ok(solve_normalized(src, dst)?.matrix)
}

/// The normalized DLT without the input checks (the caller has made them, or knows the points
/// contain four in general position): G oriented as by [`dlt`], and the singular values of the
/// normalized system.
pub(crate) fn solve_normalized(
    src: &[Vector2<f64>],
    dst: &[Vector2<f64>],
) -> Result<DltSolution, EstimateError> {
    let coincide = |set| EstimateError::Degenerate(format!("all points of {set} coincide"));
    let t_src = Similarity::of(src).ok_or_else(|| coincide("src"))?;
    let t_dst = Similarity::of(dst).ok_or_else(|| coincide("dst"))?;
    let normalized = null_vector(&t_src.apply_all(src), &t_dst.apply_all(dst))?;
    let sv = normalized.singular_values;
    let full_rank = sv[7] > RANK_TOLERANCE * sv[0]; // false for NaN too
    if !full_rank {
        return Err(EstimateError::Degenerate(
            "the DLT matrix has rank below 8: the correspondences do not determine a unique homography".into(),
        ));
    }
    let g = t_dst.inverse_matrix() * normalized.matrix * t_src.matrix();
    Ok(DltSolution {
        matrix: orient(&g, src),
        singular_values: sv,
    })
}

/// Builds 𝔸 (Eq. 126, rows A_k of Eq. 127), padded with zero rows to at least 9, and returns the
/// right-singular vector of its smallest singular value as G (rows ḡ_1, ḡ_2, ḡ_3, Eq. 120).
/// A taller 𝔸 is first reduced to the 9×9 R of its Householder QR decomposition, which has the
/// same singular values and right-singular vectors (and is cheaper to decompose).
fn null_vector(src: &[Vector2<f64>], dst: &[Vector2<f64>]) -> Result<DltSolution, EstimateError> {
    let rows = (2 * src.len()).max(9);
    let mut a = DMatrix::<f64>::zeros(rows, 9);
    for (k, (rho, mu)) in src.iter().zip(dst).enumerate() {
        let h = [rho.x, rho.y, 1.0]; // H[ρ_k]
        for (j, &hj) in h.iter().enumerate() {
            a[(2 * k, j)] = hj;
            a[(2 * k, 6 + j)] = -mu.x * hj;
            a[(2 * k + 1, 3 + j)] = hj;
            a[(2 * k + 1, 6 + j)] = -mu.y * hj;
        }
    }
    let a = if rows > 9 { a.qr().r() } else { a };
    let svd = a
        .try_svd(false, true, f64::EPSILON, MAX_SVD_ITERATIONS)
        .ok_or_else(|| {
            EstimateError::Degenerate("the SVD of the DLT matrix did not converge".into())
        })?;
    let v_t = svd.v_t.ok_or_else(|| {
        EstimateError::Degenerate("the SVD of the DLT matrix returned no V".into())
    })?;
    let mut order: Vec<usize> = (0..svd.singular_values.len()).collect();
    order.sort_by(|&i, &j| svd.singular_values[j].total_cmp(&svd.singular_values[i]));
    let mut singular_values = [0.0; 9];
    for (s, &i) in singular_values.iter_mut().zip(&order) {
        *s = svd.singular_values[i];
    }
    let smallest = order[order.len() - 1];
    let g = Matrix3::from_row_iterator(v_t.row(smallest).iter().copied());
    if !g.iter().all(|x| x.is_finite()) {
        return Err(EstimateError::Degenerate(
            "the DLT solution is not finite".into(),
        ));
    }
    Ok(DltSolution {
        matrix: g,
        singular_values,
    })
}

/// G scaled to unit Frobenius norm, with the sign that gives `points` positive scale
/// Σ_k S\[G H\[ρ_k]] > 0 (Eq. 88); when that sum is negligible, the entry of largest magnitude is
/// made positive.
pub(crate) fn orient<'a>(
    g: &Matrix3<f64>,
    points: impl IntoIterator<Item = &'a Vector2<f64>>,
) -> Matrix3<f64> {
    // Divided by the largest entry first, entry by entry: the norm of a G with entries beyond
    // 1e154 overflows, and the reciprocal of a subnormal one does.
    let largest = g.amax();
    let g = g.map(|v| v / largest);
    let g = g / g.norm();
    let third = g.row(2);
    let (sum, abs_sum) = points.into_iter().fold((0.0, 0.0), |(s, a), p| {
        let w = third[0] * p.x + third[1] * p.y + third[2];
        (s + w, a + w.abs())
    });
    let negative = if sum.abs() > 1e-12 * abs_sum {
        sum < 0.0
    } else {
        g.iter()
            .copied()
            .max_by(|a, b| a.abs().total_cmp(&b.abs()))
            .is_some_and(|m| m < 0.0)
    };
    if negative { -g } else { g }
}

/// The homography through four correspondences, exactly: the projective bases of `src` and
/// `dst`, B_src, B_dst (the matrices that send e_1, e_2, e_3, (1, 1, 1) to the four points), give
/// G = B_dst B_src⁻¹. `None` when three points of a set are collinear (the caller checks this
/// first with a tolerance; this catches what the arithmetic cannot represent). Not normalized.
pub(crate) fn four_point(src: &[Vector2<f64>; 4], dst: &[Vector2<f64>; 4]) -> Option<Matrix3<f64>> {
    fn basis(p: &[Vector2<f64>; 4]) -> Option<Matrix3<f64>> {
        let h = |q: &Vector2<f64>| Vector3::new(q.x, q.y, 1.0);
        let m = Matrix3::from_columns(&[h(&p[0]), h(&p[1]), h(&p[2])]);
        let lambda = m.lu().solve(&h(&p[3]))?;
        lambda
            .iter()
            .all(|l| *l != 0.0)
            .then(|| m * Matrix3::from_diagonal(&lambda))
    }
    let g = basis(dst)? * basis(src)?.try_inverse()?;
    g.iter().all(|x| x.is_finite()).then_some(g)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn four_point_solution_maps_the_four_points_exactly() {
        let g = Matrix3::new(1.2, -0.3, 40.0, 0.2, 0.9, -15.0, 1e-3, -2e-3, 1.0);
        let src = [
            Vector2::new(10.0, 20.0),
            Vector2::new(300.0, 30.0),
            Vector2::new(280.0, 400.0),
            Vector2::new(5.0, 350.0),
        ];
        let dst = src.map(|p| hom::project(&g, &p).unwrap_or_default());
        let h = four_point(&src, &dst).expect("general position");
        let h = h / h[(2, 2)];
        assert!((h - g).norm() < 1e-10 * g.norm());
    }

    #[test]
    fn four_point_solution_fails_with_three_collinear_points() {
        let src = [
            Vector2::new(0.0, 0.0),
            Vector2::new(1.0, 1.0),
            Vector2::new(2.0, 2.0),
            Vector2::new(0.0, 1.0),
        ];
        let dst = [
            Vector2::new(0.0, 0.0),
            Vector2::new(1.0, 0.0),
            Vector2::new(1.0, 1.0),
            Vector2::new(0.0, 1.0),
        ];
        assert_eq!(four_point(&src, &dst), None);
    }

    #[test]
    fn orientation_gives_the_points_positive_scale() {
        let g = -Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
        let pts = [Vector2::new(1.0, 2.0)];
        let o = orient(&g, &pts);
        assert!((o.norm() - 1.0).abs() < 1e-15);
        assert!(o[(2, 2)] > 0.0);
    }
}
