//! The paper's Sec. 6.2 estimate of the page's plane (Eq. 90–116).

use std::f64::consts::PI;

use nalgebra::{Matrix2, Matrix3, Matrix4x2, SVD, Vector2, Vector3};

use crate::camera::{EulerZyz, GIMBAL_TOLERANCE, qz_bar_transpose, rotation_y, rotation_z};

use super::pose::{PagePose, centred_camera, wrap_angle};
use super::{PageCorners, RectifyError};

/// The page counts as seen edge-on when, for some corner μ_k (or the centre μ_0), the sine of the
/// angle between its ray K^-1 H\[μ_k\] and the page's plane is at most this (dimensionless): the
/// depth ζ_k of Eq. 102 is then not determined. No page that can be scanned comes near it.
pub const EDGE_ON_TOLERANCE: f64 = 1e-4;

/// Iteration limit for nalgebra's SVD of the 4×2 matrix 𝔹 (it converges in a handful).
const MAX_SVD_ITERATIONS: usize = 1000;

/// T = diag(−1, 1) (Eq. 92), the mirror about the page's y-axis.
const T: Matrix2<f64> = Matrix2::new(-1.0, 0.0, 0.0, 1.0);

/// The result of [`estimate_pose`]: the pose and shape of the page, with the intermediate
/// quantities of Sec. 6.2 that say how well they are determined.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sec6Pose {
    /// The pose: q_3, s, φ, θ, γ, Q, Π, G, ρ_k and the aspect ratio.
    pub pose: PagePose,
    /// μ_0 = H^-1[m_1 × m_2] (Eq. 95), where the diagonals meet: the image of the page's centre
    /// (image units).
    pub center: Vector2<f64>,
    /// μ_a ∝ m_3 × m_4 (Eq. 95), where the lines of the sides μ_3–μ_4 and μ_1–μ_2 meet: the
    /// vanishing point of the page's x-axis, homogeneous in image units, unit norm. Ideal (third
    /// entry 0, [`hom::is_ideal`]) when those sides are parallel in the image.
    pub vanishing_a: Vector3<f64>,
    /// μ_b ∝ m_5 × m_6 (Eq. 95), the vanishing point of the page's y-axis (sides μ_4–μ_1 and
    /// μ_2–μ_3), as [`Sec6Pose::vanishing_a`].
    pub vanishing_b: Vector3<f64>,
    /// ξ_k (Eq. 103), k = 1 … 4: the scale for which corner k lies on the unit circle about the
    /// centre. Equal for exact corners; ξ (Eq. 104) is their mean.
    pub xi: [f64; 4],
    /// The smallest singular value of 𝔹 (Eq. 115), the residual of the symmetry fit for γ (page
    /// units; 0 for exact corners and the right K). A measure of how far the corners, mapped
    /// back with this normal, are from a rectangle's.
    pub symmetry_residual: f64,
    /// |cos| of the angle between the directions K^-1 μ_a and K^-1 μ_b (Eq. 96) of the page's
    /// two axes, which are perpendicular for a rectangle (0 for exact corners and the right K).
    /// Sec. 6 does not use this constraint; it measures the inconsistency of corners and K.
    pub orthogonality: f64,
}

/// The unit line through two homogeneous points (Eq. 94 up to a scale that only conditions the
/// later products).
fn unit_line(y1: &Vector3<f64>, y2: &Vector3<f64>) -> Vector3<f64> {
    let m = hom::join(y1, y2);
    m / m.norm()
}

/// 𝓑\[δ\] = [[δ_y, δ_x], [−δ_x, δ_y]] (Eq. 113), so that Q̄_z^T(γ) δ = 𝓑\[δ\] Γ (Eq. 112).
fn b_matrix(d: &Vector2<f64>) -> Matrix2<f64> {
    Matrix2::new(d.y, d.x, -d.x, d.y)
}

/// The pose and aspect ratio of a rectangular page from its four image corners and the
/// intrinsic matrix K, by the method of Sec. 6.2 exactly (Eq. 90–116), for a centred camera
/// (R = I, t = 0).
///
/// `k` is upper triangular of any nonzero scale: the pixel K (Eq. 146, e.g.
/// [`crate::camera::Intrinsics::matrix`]) or the paper's K (Eq. 78), in the units of the
/// corners; a K with k_33 < 0 is used as −K, the same camera. G has the scale of the K used. The
/// statements about mirroring assume det K > 0 (f_x, f_y > 0, as for every real camera). The
/// steps:
///
/// 1. the lines m_1 … m_6 through the corners (Eq. 94): the diagonals m_1 = μ_3 × μ_1,
///    m_2 = μ_2 × μ_4 and the sides m_3 = μ_3 × μ_4, m_4 = μ_1 × μ_2, m_5 = μ_4 × μ_1,
///    m_6 = μ_2 × μ_3 (homogeneous: H\[μ_i\] × H\[μ_j\]);
/// 2. μ_0 = H^-1[m_1 × m_2], and μ_a ∝ m_3 × m_4, μ_b ∝ m_5 × m_6 (Eq. 95) kept homogeneous, so
///    either or both may be ideal points (sides parallel in the image; a page seen head-on has
///    both ideal) — nothing below divides by their scale;
/// 3. the normal q_3 = K^T[(m_3 × m_4) × (m_5 × m_6)] / ‖·‖ (Eq. 99), signed so that the camera
///    sees the page, q_3 · K^-1 H\[μ_0\] > 0 (then s_z > 0 and the page is not mirrored, see
///    [`PagePose::normal`]);
/// 4. ξ_k = ‖(q_3^T H_f\[β_0\] / q_3^T H_f\[β_k\]) H_f\[β_k\] − H_f\[β_0\]‖^-1 (Eq. 103) with
///    H_f\[β_i\] = K^-1 H\[μ_i\] (Eq. 96), ξ = mean ξ_k (Eq. 104), s = ξ H_f\[β_0\] (Eq. 100) and
///    the plane points p_k = ζ_k H_f\[β_k\], ζ_k = ξ q_3^T H_f\[β_0\] / q_3^T H_f\[β_k\]
///    (Eq. 101–102);
/// 5. tan φ = q_23 / q_13, cos θ = q_33 (Eq. 105), evaluated with atan2 (φ = 0 when q_3 = ±z);
/// 6. δ_k = H_0^-1[Q_y^T(θ) Q_z^T(φ) (p_k − s)] (Eq. 108), 𝔹 (Eq. 113–115), Γ = the
///    right-singular vector of the smallest singular value of 𝔹 (nalgebra's thin SVD of the 4×2
///    𝔹 has the full 2×2 V), tan γ = H^-1\[Γ\] (Eq. 116). Eq. 114 fixes Γ only up to sign, i.e.
///    γ up to π (the page turned upside down also satisfies Eq. 111); γ is taken so that the
///    side μ_1–μ_2 is at ρ_y > 0, as in the numbering of [`PageCorners`];
/// 7. Q = Q_z(φ) Q_y(θ) Q_z(γ) (Eq. 107), Π = [q_1 q_2 s] (Eq. 84), G = K Π (Eq. 86 with R = I,
///    t = 0) and ρ_k = P_{G^-1}\[μ_k\] (Eq. 89).
///
/// The aspect ratio is height / width of the back-projected corners ρ_k: the mean length of
/// the sides ρ_4–ρ_1 and ρ_2–ρ_3 over the mean length of ρ_3–ρ_4 and ρ_1–ρ_2 (for exact corners,
/// b / a). With the normal fixed, the ρ_k of noisy corners form a parallelogram (its opposite
/// sides are parallel because q_3 comes from the vanishing points), so the two sides of each
/// pair have equal length, and this aspect depends on q_3 (and K) alone — not on ξ or γ.
///
/// The numbering may run either way round the quadrilateral: if μ_1 … μ_4 go round the other
/// way from [`PageCorners`]'s page frame, the pose, G and the aspect are the same and ρ_1 comes
/// out at (−a, b) ([`PagePose::mirrored_numbering`]).
///
/// Corner noise enters the normal through the vanishing points alone, and Sec. 6 does not use
/// the perpendicularity of the page's sides in 3-D (reported as [`Sec6Pose::orthogonality`]);
/// [`super::refine_pose`] fits the pose and the aspect to the corners in the least-squares sense.
///
/// Errors: [`RectifyError::Camera`] for a K the camera model refuses (singular, not upper
/// triangular, not finite), [`RectifyError::EdgeOn`], and [`RectifyError::Degenerate`] when an
/// intermediate is not finite.
///
/// ```
/// use docam::camera::{Intrinsics, EulerZyz};
/// use docam::rectify::{estimate_pose, PageCorners};
/// use nalgebra::{Vector2, Vector3};
/// // An A4 page (aspect √2) tilted 40°, photographed by a 4000 × 3000 camera.
/// let k = Intrinsics { fx: 3000.0, fy: 3000.0, skew: 0.0, cx: 1999.5, cy: 1499.5 };
/// let q = EulerZyz { phi: 0.3, theta: 40f64.to_radians(), gamma: -0.2 }.rotation();
/// let s = Vector3::new(0.1, -0.05, 2.5);
/// let aspect = 2f64.sqrt();
/// let (a, b) = (1.0 / aspect.hypot(1.0), aspect / aspect.hypot(1.0));
/// let rho = [(a, b), (-a, b), (-a, -b), (a, -b)].map(|(x, y)| Vector2::new(x, y));
/// let g = k.matrix() * hom::reference_plane(&q, &s); // G = K Π (Eq. 86)
/// let mu = rho.map(|r| hom::project(&g, &r).unwrap()); // μ_k = P_G[ρ_k] (Eq. 85)
/// let found = estimate_pose(&PageCorners::new(mu)?, &k.matrix())?;
/// assert!((found.pose.aspect - aspect).abs() < 1e-9);
/// assert!((found.pose.normal - q.matrix().column(2)).norm() < 1e-9);
/// assert!((found.pose.translation - s).norm() < 1e-9);
/// # Ok::<(), docam::rectify::RectifyError>(())
/// ```
pub fn estimate_pose(corners: &PageCorners, k: &Matrix3<f64>) -> Result<Sec6Pose, RectifyError> {
    let camera = centred_camera(k)?;
    let mu = corners.sec6();
    // Conditioning: μ' = P_N[μ], K' = N K; the rays K'^-1 H[μ'] equal K^-1 H[μ].
    let n = corners.conditioning();
    let n_inv = n
        .try_inverse()
        .ok_or(RectifyError::Degenerate("the corners have no extent"))?;
    let h = mu.map(|m| n * hom::to_homogeneous(&m));

    // Eq. 94: diagonals m_1, m_2 and sides m_3 … m_6.
    let m1 = unit_line(&h[2], &h[0]);
    let m2 = unit_line(&h[1], &h[3]);
    let m3 = unit_line(&h[2], &h[3]);
    let m4 = unit_line(&h[0], &h[1]);
    let m5 = unit_line(&h[3], &h[0]);
    let m6 = unit_line(&h[1], &h[2]);

    // Eq. 95: μ_0 finite (the diagonals of a convex quadrilateral cross inside it); μ_a, μ_b
    // homogeneous.
    let center_n = hom::from_homogeneous(&hom::meet(&m1, &m2))
        .ok_or(RectifyError::Degenerate("the diagonals do not meet"))?;
    let center = hom::project(&n_inv, &center_n)
        .ok_or(RectifyError::Degenerate("the diagonals do not meet"))?;
    let va = hom::meet(&m3, &m4);
    let vb = hom::meet(&m5, &m6);

    // Eq. 99: q_3 ∝ K^T (μ_a × μ_b), in the conditioned frame K' = N K.
    let k_n = n * camera.k();
    let normal_raw = k_n.transpose() * va.cross(&vb);
    let norm = normal_raw.norm();
    if !(norm.is_finite() && norm > 0.0) {
        return Err(RectifyError::Degenerate(
            "the vanishing points do not determine a normal",
        ));
    }
    // Eq. 96: H_f[β_i] = K^-1 H[μ_i].
    let r0 = camera.ray(&center);
    let r = mu.map(|m| camera.ray(&m));
    let q3 = if normal_raw.dot(&r0) < 0.0 {
        -normal_raw / norm
    } else {
        normal_raw / norm
    };
    let elevation = r
        .iter()
        .chain(std::iter::once(&r0))
        .map(|ray| q3.dot(ray) / ray.norm())
        .fold(f64::INFINITY, f64::min);
    if elevation.is_nan() || elevation <= EDGE_ON_TOLERANCE {
        return Err(RectifyError::EdgeOn { elevation });
    }

    // Eq. 102–104: ζ_k / ξ and ξ_k, then ξ and s (Eq. 100).
    let d0 = q3.dot(&r0);
    let on_plane = r.map(|ray| ray * (d0 / q3.dot(&ray))); // p_k / ξ
    let xi = on_plane.map(|p| 1.0 / (p - r0).norm());
    let xi_mean = xi.iter().sum::<f64>() / 4.0;
    let s = r0 * xi_mean;
    let p = on_plane.map(|p| p * xi_mean); // Eq. 101

    // Eq. 105, with θ from atan2 (accurate at every angle) and φ = 0 at the gimbal case.
    let sin_theta = q3.x.hypot(q3.y);
    let phi = if sin_theta <= GIMBAL_TOLERANCE {
        0.0
    } else {
        wrap_angle(q3.y.atan2(q3.x))
    };
    let theta = sin_theta.atan2(q3.z);

    // Eq. 108: δ_k.
    let undo = (rotation_z(phi) * rotation_y(theta)).inverse();
    let delta = p.map(|pk| (undo * (pk - s)).xy());

    // Eq. 113–115 and the smallest right-singular vector of 𝔹 (Eq. 114).
    let top = b_matrix(&delta[1]) - T * b_matrix(&delta[0]);
    let bottom = b_matrix(&delta[3]) - T * b_matrix(&delta[2]);
    let bb = Matrix4x2::from_rows(&[top.row(0), top.row(1), bottom.row(0), bottom.row(1)]);
    if !bb.iter().all(|v| v.is_finite()) {
        return Err(RectifyError::Degenerate(
            "the symmetry matrix is not finite",
        ));
    }
    let svd = SVD::try_new(bb, false, true, f64::EPSILON, MAX_SVD_ITERATIONS).ok_or(
        RectifyError::Degenerate("the SVD of the symmetry matrix did not converge"),
    )?;
    let v_t = svd.v_t.ok_or(RectifyError::Degenerate(
        "the SVD returned no right-singular vectors",
    ))?;
    // Sorted in descending order: the last row of V^T belongs to the smallest singular value.
    let gamma_vec = v_t.row(1);
    let symmetry_residual = svd.singular_values[1];

    // Eq. 116, then the choice between γ and γ + π (Eq. 109 for the test).
    let mut gamma = wrap_angle(gamma_vec[0].atan2(gamma_vec[1]));
    let rho = delta.map(|d| qz_bar_transpose(gamma) * d);
    if rho[0].y + rho[1].y < rho[2].y + rho[3].y {
        gamma = wrap_angle(gamma + PI);
    }

    // Eq. 107, 84, 86, 89.
    let angles = EulerZyz { phi, theta, gamma };
    let rotation = angles.rotation();
    let pose = PagePose::assemble(&camera, corners, rotation, s, angles, q3, None)?;

    // K'^-1 μ_a and K'^-1 μ_b: the directions of the page's axes (Eq. 96).
    let k_n_inv = k_n
        .try_inverse()
        .ok_or(RectifyError::Degenerate("K is not invertible"))?;
    let (dir_a, dir_b) = (k_n_inv * va, k_n_inv * vb);
    let orthogonality = (dir_a.dot(&dir_b) / (dir_a.norm() * dir_b.norm())).abs();
    let to_image = |v: &Vector3<f64>| {
        let w = n_inv * v;
        w / w.norm()
    };
    Ok(Sec6Pose {
        pose,
        center,
        vanishing_a: to_image(&va),
        vanishing_b: to_image(&vb),
        xi,
        symmetry_residual,
        orthogonality,
    })
}
