//! A least-squares refinement of the page's pose and aspect ratio: the rectangle whose image
//! best matches the four corners, seeded by Sec. 6.

use std::f64::consts::FRAC_PI_2;

use nalgebra::{Matrix3, Rotation3, SMatrix, SVector, Vector2, Vector3};

use crate::camera::{EulerZyz, Intrinsics, rotation_from_rodrigues};

use super::pose::{Fitted, PagePose, centred_camera, corner_signs};
use super::{PageCorners, RectifyError};

/// The iteration stops when a step changes no parameter by more than this (radians for the
/// rotation and α, relative for s).
const STEP_TOLERANCE: f64 = 1e-13;

/// Options of [`refine_pose`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RefineOptions {
    /// The most Levenberg–Marquardt iterations (accepted or rejected steps). Default 100.
    pub max_iterations: usize,
    /// Convergence: the iteration stops when a step lowers the sum of squared residuals by less
    /// than this fraction of it (dimensionless; default 1e-14), or when the step is below
    /// rounding level (1e-13 in every parameter).
    pub tolerance: f64,
}

impl Default for RefineOptions {
    fn default() -> Self {
        Self {
            max_iterations: 100,
            tolerance: 1e-14,
        }
    }
}

/// The result of [`refine_pose`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RefinedPose {
    /// The refined pose. Its [`PagePose::aspect`] is the fitted rectangle's b / a, its
    /// [`PagePose::rectangle_rms`] the minimized RMS corner distance.
    pub pose: PagePose,
    /// [`PagePose::rectangle_rms`] of the seed (image units).
    pub initial_rms: f64,
    /// The number of iterations taken.
    pub iterations: usize,
    /// Whether the convergence test was met (rather than the iteration limit).
    pub converged: bool,
}

/// The parameters: the page's rotation Q, its centre s, and α with a = cos α, b = sin α, the
/// half-sides of the page on the unit circle (aspect = tan α, 0 < α < π/2).
#[derive(Debug, Clone, Copy)]
struct State {
    rotation: Rotation3<f64>,
    translation: Vector3<f64>,
    alpha: f64,
}

/// The 8 residuals P_{KΠ}[ρ̂_k] − μ_k (image units) and, if asked, their 8×7 Jacobian with
/// respect to (ω, s, α), ω the rotation vector of a right perturbation Q exp(\[ω\]_×). `None`
/// when a corner is not in front of the camera.
fn residuals(
    k: &Matrix3<f64>,
    mu: &[Vector2<f64>; 4],
    signs: &[[f64; 2]; 4],
    x: &State,
    jacobian: Option<&mut SMatrix<f64, 8, 7>>,
) -> Option<SVector<f64, 8>> {
    let (sin_a, cos_a) = x.alpha.sin_cos();
    let q = x.rotation.matrix();
    let mut r = SVector::<f64, 8>::zeros();
    let mut rows = SMatrix::<f64, 8, 7>::zeros();
    for (i, ([sx, sy], m)) in signs.iter().zip(mu).enumerate() {
        let v = Vector3::new(sx * cos_a, sy * sin_a, 0.0);
        let p = q * v + x.translation; // Eq. 106
        if p.z <= 0.0 {
            return None;
        }
        let u = k * p;
        let projected = Vector2::new(u.x / u.z, u.y / u.z);
        r[2 * i] = projected.x - m.x;
        r[2 * i + 1] = projected.y - m.y;
        // dμ/du · K, then the chain to ω, s, α.
        let a = nalgebra::Matrix2x3::new(
            1.0 / u.z,
            0.0,
            -u.x / (u.z * u.z),
            0.0,
            1.0 / u.z,
            -u.y / (u.z * u.z),
        ) * k;
        let v_cross = Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0);
        let d_omega = a * (-(q * v_cross));
        let d_alpha = a * (q * Vector3::new(-sx * sin_a, sy * cos_a, 0.0));
        rows.fixed_view_mut::<2, 3>(2 * i, 0).copy_from(&d_omega);
        rows.fixed_view_mut::<2, 3>(2 * i, 3).copy_from(&a);
        rows.fixed_view_mut::<2, 1>(2 * i, 6).copy_from(&d_alpha);
    }
    if let Some(j) = jacobian {
        *j = rows;
    }
    r.iter().all(|v| v.is_finite()).then_some(r)
}

/// Refines a page pose by Levenberg–Marquardt: the rotation Q, the centre s and the aspect
/// ratio (7 unknowns) of the rectangle on the unit circle whose corners, imaged through K,
/// are nearest to the given corners in the least-squares sense — min Σ_k ‖P_{KΠ}[ρ̂_k] − μ_k‖²
/// with ρ̂_k = (±a, ±b), a = cos α, b = sin α (Eq. 84–85 with Eq. 106). This is the maximum
/// likelihood pose for independent Gaussian noise of equal variance on the corner coordinates.
/// Unlike Sec. 6 it uses that the page's sides are perpendicular in 3-D.
///
/// `initial` seeds it (from [`super::estimate_pose`]); its corner numbering
/// ([`PagePose::mirrored_numbering`]) is kept. `k` as for [`super::estimate_pose`]; the
/// residuals are in the units of the corners. Steps that would put a corner behind the camera or
/// α outside (0, π/2) are refused (the damping grows instead).
///
/// Errors: [`RectifyError::Camera`] for a K the camera model refuses;
/// [`RectifyError::Degenerate`] when the seed puts a corner behind the camera or its aspect is not
/// positive, or the refined pose cannot be assembled.
///
/// ```
/// use docam::camera::{EulerZyz, Intrinsics};
/// use docam::rectify::{estimate_pose, refine_pose, PageCorners, RefineOptions};
/// use nalgebra::{Vector2, Vector3};
/// let k = Intrinsics { fx: 3000.0, fy: 3000.0, skew: 0.0, cx: 1999.5, cy: 1499.5 };
/// let q = EulerZyz { phi: 1.0, theta: 55f64.to_radians(), gamma: 0.4 }.rotation();
/// let s = Vector3::new(-0.1, 0.1, 2.2);
/// let aspect: f64 = 1.2941; // US Letter
/// let (a, b) = (1.0 / aspect.hypot(1.0), aspect / aspect.hypot(1.0));
/// let g = k.matrix() * hom::reference_plane(&q, &s);
/// let noise = [(0.4, -0.3), (-0.5, 0.2), (0.1, 0.6), (-0.2, -0.4)]; // pixels
/// let mu: Vec<Vector2<f64>> = [(a, b), (-a, b), (-a, -b), (a, -b)].iter().zip(noise)
///     .map(|(&(x, y), (nx, ny))| hom::project(&g, &Vector2::new(x, y)).unwrap() + Vector2::new(nx, ny))
///     .collect();
/// let corners = PageCorners::new([mu[0], mu[1], mu[2], mu[3]])?;
/// let seed = estimate_pose(&corners, &k.matrix())?;
/// let refined = refine_pose(&corners, &k.matrix(), &seed.pose, &RefineOptions::default())?;
/// assert!(refined.converged && refined.pose.rectangle_rms <= refined.initial_rms);
/// assert!((refined.pose.aspect / aspect - 1.0).abs() < 2e-3);
/// # Ok::<(), docam::rectify::RectifyError>(())
/// ```
pub fn refine_pose(
    corners: &PageCorners,
    k: &Matrix3<f64>,
    initial: &PagePose,
    options: &RefineOptions,
) -> Result<RefinedPose, RectifyError> {
    let camera = centred_camera(k)?;
    let k_px = Intrinsics::from_matrix(k)?.matrix();
    let mu = corners.sec6();
    let signs = corner_signs(initial.mirrored_numbering);
    if !(initial.aspect.is_finite() && initial.aspect > 0.0) {
        return Err(RectifyError::Degenerate(
            "the seed's aspect ratio is not positive",
        ));
    }
    let mut x = State {
        rotation: initial.rotation,
        translation: initial.translation,
        alpha: initial.aspect.atan(),
    };
    let mut jac = SMatrix::<f64, 8, 7>::zeros();
    let mut r = residuals(&k_px, mu, &signs, &x, Some(&mut jac)).ok_or(
        RectifyError::Degenerate("the seed puts a corner behind the camera"),
    )?;
    let mut cost = r.norm_squared();
    let mut lambda = 1e-3;
    let mut iterations = 0;
    let mut converged = false;
    while iterations < options.max_iterations {
        iterations += 1;
        let jtj = jac.transpose() * jac;
        let gradient = jac.transpose() * r;
        let floor = 1e-12 * jtj.diagonal().max();
        let mut damped = jtj;
        for i in 0..7 {
            damped[(i, i)] += lambda * jtj[(i, i)].max(floor);
        }
        let step = damped.cholesky().map(|c| c.solve(&(-gradient)));
        // A step below rounding level in every parameter (ω in radians, s relative to ‖s‖, α in
        // radians): nothing is left to gain.
        if let Some(step) = &step {
            let size = step
                .fixed_rows::<3>(0)
                .amax()
                .max(step.fixed_rows::<3>(3).amax() / x.translation.norm())
                .max(step[6].abs());
            if size <= STEP_TOLERANCE {
                converged = true;
                break;
            }
        }
        let trial = step.and_then(|step| {
            let candidate = State {
                rotation: x.rotation * rotation_from_rodrigues(&step.fixed_rows::<3>(0).into()),
                translation: x.translation + step.fixed_rows::<3>(3),
                alpha: x.alpha + step[6],
            };
            (candidate.alpha > 0.0 && candidate.alpha < FRAC_PI_2).then_some(candidate)
        });
        let accepted = trial.and_then(|candidate| {
            let mut j = SMatrix::<f64, 8, 7>::zeros();
            residuals(&k_px, mu, &signs, &candidate, Some(&mut j))
                .filter(|rc| rc.norm_squared() < cost)
                .map(|rc| (candidate, rc, j))
        });
        match accepted {
            Some((candidate, rc, j)) => {
                let new_cost = rc.norm_squared();
                let decrease = cost - new_cost;
                x = candidate;
                r = rc;
                jac = j;
                cost = new_cost;
                lambda = (lambda / 10.0).max(1e-12);
                if decrease <= options.tolerance * (cost + decrease) {
                    converged = true;
                    break;
                }
            }
            None => {
                lambda *= 10.0;
                // No step helps even when it is all but a gradient step: at a minimum.
                if lambda > 1e12 {
                    converged = true;
                    break;
                }
            }
        }
        if cost == 0.0 {
            converged = true;
            break;
        }
    }
    let angles = EulerZyz::from_rotation(&x.rotation);
    let normal = x.rotation.matrix().column(2).into_owned();
    let pose = PagePose::assemble(
        &camera,
        corners,
        x.rotation,
        x.translation,
        angles,
        normal,
        Some(Fitted {
            aspect: x.alpha.tan(),
            mirrored_numbering: initial.mirrored_numbering,
        }),
    )?;
    Ok(RefinedPose {
        pose,
        initial_rms: initial.rectangle_rms,
        iterations,
        converged,
    })
}
