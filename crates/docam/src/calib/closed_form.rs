//! The closed form of App. B: intrinsics from the homographies of several views of a plane
//! (Eq. 136–147) and each view's pose from its homography and K (Eq. 151–154).

use nalgebra::{DMatrix, Matrix2x6, Matrix3, Rotation3, RowSVector, SymmetricEigen, Vector3};

use super::CalibError;
use crate::camera::{Extrinsics, Intrinsics};

/// Iteration limit handed to nalgebra's SVD (a 6-column system converges in a few sweeps).
const MAX_SVD_ITERATIONS: usize = 10_000;

/// The stacked system must have a one-dimensional null space: its second smallest singular value
/// must exceed this times the largest.
const RANK_TOLERANCE: f64 = 1e-10;

/// 𝒱_ij\[G\] of Eq. 139 (a 1×6 row, `i`, `j` the columns of G numbered from 1 as in the paper):
/// g_i^T W g_j = 𝒱_ij\[G\] w with w = (w11, w22, w33, w12, w13, w23) (Eq. 138, 140).
///
/// ```
/// use docam::calib::closed_form::bilinear_row;
/// use nalgebra::{Matrix3, Vector6};
/// let g = Matrix3::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 10.0);
/// let w = Vector6::new(1.0, 2.0, 3.0, 0.1, 0.2, 0.3); // w11 w22 w33 w12 w13 w23
/// let w_matrix = Matrix3::new(1.0, 0.1, 0.2, 0.1, 2.0, 0.3, 0.2, 0.3, 3.0);
/// let direct = (g.column(0).transpose() * w_matrix * g.column(1))[0];
/// assert!(((bilinear_row(&g, 1, 2) * w)[0] - direct).abs() < 1e-12);
/// ```
#[must_use]
pub fn bilinear_row(g: &Matrix3<f64>, i: usize, j: usize) -> RowSVector<f64, 6> {
    let (a, b) = (g.column(i.clamp(1, 3) - 1), g.column(j.clamp(1, 3) - 1));
    RowSVector::<f64, 6>::from_row_slice(&[
        a[0] * b[0],
        a[1] * b[1],
        a[2] * b[2],
        a[1] * b[0] + a[0] * b[1],
        a[2] * b[0] + a[0] * b[2],
        a[2] * b[1] + a[1] * b[2],
    ])
}

/// V\[G\] of Eq. 142, the 2×6 matrix of the two constraints of Eq. 136 on w (Eq. 141):
/// rows 𝒱_12\[G\] and 𝒱_11\[G\] − 𝒱_22\[G\].
#[must_use]
pub fn constraint_matrix(g: &Matrix3<f64>) -> Matrix2x6<f64> {
    let mut v = Matrix2x6::zeros();
    v.set_row(0, &bilinear_row(g, 1, 2));
    v.set_row(1, &(bilinear_row(g, 1, 1) - bilinear_row(g, 2, 2)));
    v
}

/// 𝕍 of Eq. 144: the V\[G_k\] (Eq. 142) of every homography stacked, 2m × 6. Each G_k is first
/// scaled to unit Frobenius norm (a homography is defined up to scale; this weighs the views
/// equally and does not change the exact solution).
#[must_use]
pub fn stacked_system(homographies: &[Matrix3<f64>]) -> DMatrix<f64> {
    let mut v = DMatrix::zeros(2 * homographies.len(), 6);
    for (k, g) in homographies.iter().enumerate() {
        let v_k = constraint_matrix(&(g / g.norm()));
        v.view_mut((2 * k, 0), (2, 6)).copy_from(&v_k);
    }
    v
}

/// W̃ (Eq. 145): the solution w̃ of 𝕍 w = 0 (Eq. 143) as the right-singular vector of 𝕍's
/// smallest singular value, ‖w̃‖ = 1, as a symmetric matrix (Eq. 137, 140). Its sign is the
/// arbitrary one of the SVD (normalize it with [`normalize_sign`] before Eq. 147).
///
/// With `zero_skew` the unknown w12 is removed (for zero skew, w12 = −k12/(k11² k22) = 0), so two
/// views suffice, as the paper says; otherwise three are needed.
///
/// # Errors
/// [`CalibError::TooFewViews`], [`CalibError::InvalidHomography`] (a non-finite or zero matrix),
/// [`CalibError::DegenerateViews`] when the null space is not one-dimensional.
pub fn solve_w(homographies: &[Matrix3<f64>], zero_skew: bool) -> Result<Matrix3<f64>, CalibError> {
    let (needed, reason) = minimum_views(zero_skew);
    if homographies.len() < needed {
        return Err(CalibError::TooFewViews {
            needed,
            got: homographies.len(),
            reason,
        });
    }
    if let Some(index) = homographies
        .iter()
        .position(|g| !g.iter().all(|x| x.is_finite()) || g.norm() == 0.0)
    {
        return Err(CalibError::InvalidHomography { index });
    }
    let full = stacked_system(homographies);
    // Unknown columns: all six, or without w12 (column 3).
    let columns: Vec<usize> = if zero_skew {
        vec![0, 1, 2, 4, 5]
    } else {
        (0..6).collect()
    };
    let n = columns.len();
    let rows = full.nrows().max(n);
    let mut system = DMatrix::zeros(rows, n);
    for (c, &source) in columns.iter().enumerate() {
        system
            .view_mut((0, c), (full.nrows(), 1))
            .copy_from(&full.column(source));
    }
    let svd = system
        .try_svd(false, true, f64::EPSILON, MAX_SVD_ITERATIONS)
        .ok_or(CalibError::DegenerateViews { ratio: f64::NAN })?;
    let v_t = svd
        .v_t
        .ok_or(CalibError::DegenerateViews { ratio: f64::NAN })?;
    let mut order: Vec<usize> = (0..svd.singular_values.len()).collect();
    order.sort_by(|&i, &j| svd.singular_values[j].total_cmp(&svd.singular_values[i]));
    let sv = |k: usize| svd.singular_values[order[k]];
    let ratio = sv(n - 2) / sv(0);
    if ratio.is_nan() || ratio <= RANK_TOLERANCE {
        return Err(CalibError::DegenerateViews { ratio });
    }
    let mut w = [0.0; 6];
    for (c, &target) in columns.iter().enumerate() {
        w[target] = v_t[(order[n - 1], c)];
    }
    let [w11, w22, w33, w12, w13, w23] = w;
    Ok(Matrix3::new(w11, w12, w13, w12, w22, w23, w13, w23, w33))
}

/// The number of views the closed form needs, and why.
pub(crate) fn minimum_views(zero_skew: bool) -> (usize, &'static str) {
    if zero_skew {
        (2, "with zero skew")
    } else {
        (3, "with skew")
    }
}

/// W̃ with the sign that makes it positive definite, as W = K^-T K^-1 is (Eq. 137). An SVD null
/// vector has an arbitrary sign; the paper's own Eq. 155 is negative definite, and Eq. 147 on it
/// flips the sign of k12 (CONVENTIONS.md, pitfalls). The sign is chosen by the trace.
///
/// # Errors
/// [`CalibError::NotPositiveDefinite`] when W̃ is not definite either way (or not finite).
///
/// ```
/// use docam::calib::closed_form::normalize_sign;
/// use docam::article;
/// let w = normalize_sign(&article::matrix(&article::APPB_W))?; // Eq. 155 is negative definite
/// assert!(w[(0, 0)] > 0.0 && w.cholesky().is_some());
/// # Ok::<(), docam::calib::CalibError>(())
/// ```
pub fn normalize_sign(w: &Matrix3<f64>) -> Result<Matrix3<f64>, CalibError> {
    let symmetric = (w + w.transpose()) / 2.0;
    let signed = if symmetric.trace() < 0.0 {
        -symmetric
    } else {
        symmetric
    };
    let mut eigenvalues: Vec<f64> = SymmetricEigen::new(signed)
        .eigenvalues
        .iter()
        .copied()
        .collect();
    eigenvalues.sort_by(f64::total_cmp);
    let eigenvalues = [eigenvalues[0], eigenvalues[1], eigenvalues[2]];
    if eigenvalues[0] > 0.0 && eigenvalues.iter().all(|e| e.is_finite()) {
        Ok(signed)
    } else {
        Err(CalibError::NotPositiveDefinite { eigenvalues })
    }
}

/// Eq. 147 exactly as printed, on W̃ as given (no sign normalization): λ = det W̃ / d,
/// k11 = √(λ/w̃11), k22 = √(λ w̃11/d), k12 = −w̃12 √(λ/(w̃11 d)), k13 = (w̃12 w̃23 − w̃22 w̃13)/d,
/// k23 = (w̃12 w̃13 − w̃11 w̃23)/d, with d = w̃11 w̃22 − w̃12². K is in the units of the homographies'
/// image side (pixels, or the paper's normalized units).
///
/// On a negative definite W̃ (λ < 0) this returns k12 with the wrong sign — the paper's Eq. 156
/// from Eq. 155 is such a case. Use [`intrinsics_from_w`] for the correct K.
///
/// # Errors
/// [`CalibError::NotPositiveDefinite`] when a square root or a quotient is not defined
/// (d ≤ 0, λ/w̃11 < 0, …).
///
/// ```
/// use docam::calib::closed_form::intrinsics_from_w_as_printed;
/// use docam::article;
/// let k = intrinsics_from_w_as_printed(&article::matrix(&article::APPB_W))?; // Eq. 155 → Eq. 156
/// let printed = article::APPB_K;
/// assert!((k.fx - printed[0][0]).abs() < 5e-4 && (k.skew - printed[0][1]).abs() < 1.5e-3);
/// # Ok::<(), docam::calib::CalibError>(())
/// ```
pub fn intrinsics_from_w_as_printed(w: &Matrix3<f64>) -> Result<Intrinsics, CalibError> {
    let (w11, w22, w12, w13, w23) = (w[(0, 0)], w[(1, 1)], w[(0, 1)], w[(0, 2)], w[(1, 2)]);
    let d = w11 * w22 - w12 * w12;
    let lambda = w.determinant() / d;
    let k = Intrinsics {
        fx: (lambda / w11).sqrt(),
        fy: (lambda * w11 / d).sqrt(),
        skew: -w12 * (lambda / (w11 * d)).sqrt(),
        cx: (w12 * w23 - w22 * w13) / d,
        cy: (w12 * w13 - w11 * w23) / d,
    };
    let finite = [k.fx, k.fy, k.skew, k.cx, k.cy]
        .iter()
        .all(|x| x.is_finite());
    if d > 0.0 && finite && k.fx > 0.0 && k.fy > 0.0 {
        Ok(k)
    } else {
        let mut eigenvalues: Vec<f64> = SymmetricEigen::new(*w)
            .eigenvalues
            .iter()
            .copied()
            .collect();
        eigenvalues.sort_by(f64::total_cmp);
        Err(CalibError::NotPositiveDefinite {
            eigenvalues: [eigenvalues[0], eigenvalues[1], eigenvalues[2]],
        })
    }
}

/// K from W̃ (Eq. 145–147): [`normalize_sign`], then Eq. 147.
///
/// # Errors
/// [`CalibError::NotPositiveDefinite`].
///
/// ```
/// use docam::calib::closed_form::intrinsics_from_w;
/// use docam::camera::Intrinsics;
/// let k = Intrinsics { fx: 800.0, fy: 780.0, skew: 1.5, cx: 320.0, cy: 240.0 };
/// let k_inv = k.inverse_matrix().unwrap();
/// let w = -3.0 * k_inv.transpose() * k_inv; // any nonzero multiple, either sign (Eq. 145)
/// let back = intrinsics_from_w(&w)?;
/// assert!((back.fx - 800.0).abs() < 1e-8 && (back.skew - 1.5).abs() < 1e-8);
/// # Ok::<(), docam::calib::CalibError>(())
/// ```
pub fn intrinsics_from_w(w: &Matrix3<f64>) -> Result<Intrinsics, CalibError> {
    intrinsics_from_w_as_printed(&normalize_sign(w)?)
}

/// The closed-form intrinsics of App. B from the homographies G_k (board plane → image, any
/// scale or sign, Eq. 132) of m views: 𝕍 (Eq. 144), w̃ by SVD (Eq. 143), the sign of W̃
/// normalized, K by Eq. 147. Three views in general; two with `zero_skew` (then skew = 0
/// exactly). K is in the units of the image side of the homographies; for conditioning, give
/// homographies to coordinates of order 1 (e.g. the paper's normalized units of Eq. 157, as
/// [`calibrate`](fn@super::calibrate) does) and convert K back.
///
/// # Errors
/// [`CalibError::TooFewViews`], [`CalibError::InvalidHomography`],
/// [`CalibError::DegenerateViews`], [`CalibError::NotPositiveDefinite`].
///
/// ```
/// use docam::calib::closed_form;
/// use docam::camera::Intrinsics;
/// use nalgebra::{Matrix3, Rotation3, Vector3};
/// let k = Intrinsics { fx: 2.6, fy: 2.65, skew: 0.01, cx: -0.04, cy: 0.02 };
/// let views = [(0.3, -0.2, 0.1), (-0.25, 0.35, -0.4), (0.1, 0.4, 1.2), (-0.4, -0.1, 2.0)];
/// let gs: Vec<Matrix3<f64>> = views.iter().map(|&(a, b, c)| {
///     let r = Rotation3::from_euler_angles(a, b, c); // board → camera
///     let t = Vector3::new(0.1, -0.2, 5.0);
///     k.matrix() * Matrix3::from_columns(&[r.matrix().column(0).into(), r.matrix().column(1).into(), t])
/// }).collect();
/// let fit = closed_form(&gs, false)?;
/// assert!((fit.fx - 2.6).abs() < 1e-9 && (fit.skew - 0.01).abs() < 1e-9 && (fit.cy - 0.02).abs() < 1e-9);
/// # Ok::<(), docam::calib::CalibError>(())
/// ```
pub fn closed_form(
    homographies: &[Matrix3<f64>],
    zero_skew: bool,
) -> Result<Intrinsics, CalibError> {
    let mut k = intrinsics_from_w(&solve_w(homographies, zero_skew)?)?;
    if zero_skew {
        k.skew = 0.0;
    }
    Ok(k)
}

/// A fallback for views the full closed form cannot use (nearly frontal or noisy views make W̃
/// indefinite): the same constraints (Eq. 136, 141) with the principal point at the origin of the
/// image coordinates and zero skew, so that W = diag(1/fx², 1/fy², 1) and only w11, w22, w33
/// are unknown (or, when that is still not definite, one focal length for both axes). The
/// homographies must map to coordinates centred on the presumed principal point (e.g. the
/// paper's normalized units, Eq. 157, centred on the image).
pub(crate) fn focal_only(homographies: &[Matrix3<f64>]) -> Result<Intrinsics, CalibError> {
    let full = stacked_system(homographies);
    let solve = |columns: &[Vec<(usize, f64)>]| -> Option<Vec<f64>> {
        // Each unknown is a combination of the columns of 𝕍 (column, coefficient).
        let n = columns.len();
        let mut system = DMatrix::<f64>::zeros(full.nrows().max(n), n);
        for (c, parts) in columns.iter().enumerate() {
            for &(source, coefficient) in parts {
                for r in 0..full.nrows() {
                    system[(r, c)] += coefficient * full[(r, source)];
                }
            }
        }
        let svd = system.try_svd(false, true, f64::EPSILON, MAX_SVD_ITERATIONS)?;
        let v_t = svd.v_t?;
        let smallest = (0..svd.singular_values.len())
            .min_by(|&i, &j| svd.singular_values[i].total_cmp(&svd.singular_values[j]))?;
        let w: Vec<f64> = v_t.row(smallest).iter().copied().collect();
        let sign = if w[n - 1] < 0.0 { -1.0 } else { 1.0 };
        let w: Vec<f64> = w.iter().map(|x| x * sign).collect();
        w.iter().all(|&x| x > 0.0 && x.is_finite()).then_some(w)
    };
    if let Some(w) = solve(&[vec![(0, 1.0)], vec![(1, 1.0)], vec![(2, 1.0)]]) {
        return Ok(Intrinsics {
            fx: (w[2] / w[0]).sqrt(),
            fy: (w[2] / w[1]).sqrt(),
            skew: 0.0,
            cx: 0.0,
            cy: 0.0,
        });
    }
    if let Some(w) = solve(&[vec![(0, 1.0), (1, 1.0)], vec![(2, 1.0)]]) {
        let f = (w[1] / w[0]).sqrt();
        return Ok(Intrinsics {
            fx: f,
            fy: f,
            skew: 0.0,
            cx: 0.0,
            cy: 0.0,
        });
    }
    Err(CalibError::NotPositiveDefinite {
        eigenvalues: [f64::NAN; 3],
    })
}

/// The pose of the camera for one view (B.2, Eq. 151–154), in the paper's convention
/// ([`Extrinsics`]: orientation R and position t of the camera in the board's frame, the board
/// being the plane z = 0).
///
/// An estimated G has an arbitrary scale and sign, while Eq. 151–154 assume the G of Eq. 132, for
/// which ‖K^-1 g_1‖ = ‖K^-1 g_2‖ = 1. G is first divided by the mean of ‖K^-1 g_1‖ and ‖K^-1 g_2‖,
/// with the sign that puts the board's origin in front of the camera (third entry of −R^T t,
/// i.e. of K^-1 g_3, positive). Then R̃^T = [h_1 h_2 h_1 × h_2] (Eq. 151–152), R = U V^T from the
/// SVD of R̃ (Eq. 153), t = −R K^-1 g_3 (Eq. 154).
///
/// # Errors
/// [`CalibError::InvalidHomography`] (index 0) for a non-finite or singular G or K,
/// [`CalibError::BoardBehindCamera`] (view 0) when the board's origin projects through the
/// camera centre.
///
/// ```
/// use docam::calib::closed_form::pose_from_homography;
/// use docam::camera::{Camera, Extrinsics, Intrinsics};
/// use nalgebra::{Rotation3, Vector3};
/// let k = Intrinsics { fx: 800.0, fy: 800.0, skew: 0.0, cx: 320.0, cy: 240.0 };
/// let truth = Extrinsics::new(Rotation3::from_euler_angles(3.0, 0.2, 0.1), Vector3::new(0.5, -0.3, 4.0));
/// let g = Camera::new(&k, truth)?.plane_homography(&Rotation3::identity(), &Vector3::zeros())?;
/// let pose = pose_from_homography(&k, &(-7.0 * g.matrix()))?; // any scale or sign
/// assert!((pose.position - truth.position).norm() < 1e-9);
/// assert!((pose.rotation.matrix() - truth.rotation.matrix()).norm() < 1e-12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn pose_from_homography(k: &Intrinsics, g: &Matrix3<f64>) -> Result<Extrinsics, CalibError> {
    let invalid = CalibError::InvalidHomography { index: 0 };
    let k_inv = k.inverse_matrix().ok_or_else(|| invalid.clone())?;
    let m = k_inv * g;
    let scale = (m.column(0).norm() + m.column(1).norm()) / 2.0;
    if !(scale > 0.0 && scale.is_finite()) {
        return Err(invalid);
    }
    let third = m[(2, 2)];
    if third == 0.0 {
        return Err(CalibError::BoardBehindCamera { view: 0 });
    }
    let m = m * (third.signum() / scale);
    let (h1, h2): (Vector3<f64>, Vector3<f64>) = (m.column(0).into(), m.column(1).into());
    let r_tilde_t = Matrix3::from_columns(&[h1, h2, h1.cross(&h2)]); // Eq. 151
    let r_tilde = r_tilde_t.transpose();
    let svd = r_tilde.svd(true, true);
    let (Some(u), Some(v_t)) = (svd.u, svd.v_t) else {
        return Err(invalid);
    };
    let r = u * v_t; // Eq. 153
    if !(r.iter().all(|x| x.is_finite()) && r.determinant() > 0.0) {
        return Err(invalid);
    }
    let t = -r * m.column(2); // Eq. 154
    Ok(Extrinsics::new(Rotation3::from_matrix_unchecked(r), t))
}
