//! The pose of a page relative to a centred pinhole camera, as recovered by Sec. 6 or refined.

use std::f64::consts::PI;

use nalgebra::{Matrix3, Rotation3, Vector2, Vector3};

use crate::camera::{Camera, EulerZyz, Extrinsics, PlaneHomography};

use super::{PageCorners, RectifyError};

/// The pose of a rectangular page seen by a centred pinhole camera (R = I, t = 0; Sec. 6.1), and
/// its shape. The page frame is that of Fig. 10(a): origin at the centre of the page, x- and
/// y-axes along its sides, corners on the unit circle (so lengths on the plane are in units of
/// half the page's diagonal). Camera-frame vectors are in those same units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PagePose {
    /// q_3, the unit normal of the page's plane (Eq. 99), with the sign for which the camera
    /// sees the page: q_3 · s > 0, i.e. q_3 points from the camera's side of the plane to the
    /// other (for a page straight ahead, q_3 ≈ +z). With this sign the page frame, drawn with
    /// ρ_x to the right and ρ_y downward, is the page as the camera sees it, not mirrored.
    pub normal: Vector3<f64>,
    /// s, the centre of the page in the camera frame (Eq. 100), s_z > 0.
    pub translation: Vector3<f64>,
    /// φ, θ (Eq. 105) and γ (Eq. 116) of Q = Q_z(φ) Q_y(θ) Q_z(γ) (Eq. 107), radians; φ = 0 when
    /// the normal is ±z (sin θ ≤ [`crate::camera::GIMBAL_TOLERANCE`]; γ then carries the whole
    /// rotation about z).
    pub angles: EulerZyz,
    /// Q = [q_1 q_2 q_3] (Eq. 107): the page's axes in the camera frame.
    pub rotation: Rotation3<f64>,
    /// Π = [q_1 q_2 s] (Eq. 84 with Eq. 54): p = Π H\[ρ\] is the camera-frame point of the page
    /// point ρ.
    pub plane: Matrix3<f64>,
    /// G = K Π (Eq. 86 with R = I, t = 0), with the scale of the K given, and its inverse:
    /// μ = P_G\[ρ\] (Eq. 85), ρ = P_{G^-1}\[μ\] (Eq. 89).
    pub homography: PlaneHomography,
    /// ρ_k = P_{G^-1}\[μ_k\] (Eq. 89), the given image corners mapped back onto the page (Sec. 6.2
    /// numbering). For exact corners these are (±a, ±b) with a² + b² = 1.
    pub page_corners: [Vector2<f64>; 4],
    /// The page's aspect ratio, height / width = b / a (dimensionless): the extent along ρ_y
    /// (sides μ_4–μ_1 and μ_2–μ_3) over the extent along ρ_x (sides μ_3–μ_4 and μ_1–μ_2). How
    /// it is averaged over noisy corners depends on the estimator: see
    /// [`super::estimate_pose`] and [`super::refine_pose`].
    pub aspect: f64,
    /// The root mean square distance (image units, e.g. pixels) between the given corners μ_k
    /// and the corners of the exact rectangle of this aspect and pose, P_G\[ρ̂_k\] with ρ̂_k the
    /// corners of [`PagePose::rectangle`]: how well a rectangle in this pose explains the
    /// corners.
    pub rectangle_rms: f64,
    /// Whether μ_1 … μ_4 run round the page the other way from the module's page frame, so that
    /// ρ_1 = (−a, b), ρ_2 = (a, b), ρ_3 = (a, −b), ρ_4 = (−a, −b). The pose, G and the aspect
    /// are the same either way; only the labels of the corners differ.
    pub mirrored_numbering: bool,
}

impl PagePose {
    /// The corners ρ̂_k of the exact rectangle of [`PagePose::aspect`] on the unit circle, in the
    /// numbering of the given corners: (±a, ±b) with a = 1/√(1 + aspect²), b = aspect · a (page
    /// units). Mapped by [`PagePose::homography`] they are the corners of the page as this pose
    /// sees it.
    ///
    /// ```
    /// use docam::rectify::{estimate_pose, PageCorners};
    /// use nalgebra::{Matrix3, Vector2};
    /// let k = Matrix3::new(1000.0, 0.0, 500.0, 0.0, 1000.0, 400.0, 0.0, 0.0, 1.0);
    /// let v = Vector2::new;
    /// // a page seen head-on: the rectangle is the image quadrilateral scaled
    /// let corners = PageCorners::from_report_order([v(300.0, 100.0), v(700.0, 100.0), v(700.0, 700.0), v(300.0, 700.0)])?;
    /// let pose = estimate_pose(&corners, &k)?.pose;
    /// let [r1, r2, r3, r4] = pose.rectangle();
    /// assert!((r1.y / r1.x - 1.5).abs() < 1e-12 && (r1.norm() - 1.0).abs() < 1e-12);
    /// assert!(r2.x < 0.0 && r3.y < 0.0 && r4.x > 0.0); // ρ_2 = Tρ_1, ρ_3 = −ρ_1, ρ_4 = Tρ_3
    /// # Ok::<(), docam::rectify::RectifyError>(())
    /// ```
    #[must_use]
    pub fn rectangle(&self) -> [Vector2<f64>; 4] {
        rectangle(self.aspect, self.mirrored_numbering)
    }

    /// The recovered page corners in the report order TL, TR, BR, BL (ρ_3, ρ_4, ρ_1, ρ_2).
    #[must_use]
    pub fn page_corners_report_order(&self) -> [Vector2<f64>; 4] {
        let [r1, r2, r3, r4] = self.page_corners;
        [r3, r4, r1, r2]
    }

    /// Assembles the pose from Q and s: Π (Eq. 84), G = K Π (Eq. 86), ρ_k (Eq. 89). `fitted`
    /// gives the aspect and numbering of a fitted rectangle; when `None` they are read from the
    /// back-projected corners.
    pub(crate) fn assemble(
        camera: &Camera,
        corners: &PageCorners,
        rotation: Rotation3<f64>,
        translation: Vector3<f64>,
        angles: EulerZyz,
        normal: Vector3<f64>,
        fitted: Option<Fitted>,
    ) -> Result<Self, RectifyError> {
        let plane = hom::reference_plane(&rotation, &translation);
        let homography = camera.plane_homography(&rotation, &translation)?;
        let mu = corners.sec6();
        let mut page_corners = [Vector2::zeros(); 4];
        for (rho, m) in page_corners.iter_mut().zip(mu) {
            *rho = homography
                .project_inverse(m)
                .ok_or(RectifyError::Degenerate(
                    "a corner maps to infinity on the page",
                ))?;
        }
        let [r1, r2, r3, r4] = page_corners;
        let (aspect, mirrored_numbering) = match fitted {
            Some(f) => (f.aspect, f.mirrored_numbering),
            // ρ_1 lies on the +x side of ρ_2 in the module's numbering, on the −x side when
            // mirrored.
            None => (side_aspect(&page_corners), (r1.x + r4.x) < (r2.x + r3.x)),
        };
        if !(aspect.is_finite() && aspect > 0.0) {
            return Err(RectifyError::Degenerate(
                "the aspect ratio is not finite and positive",
            ));
        }
        let ideal = rectangle(aspect, mirrored_numbering);
        let mut sum = 0.0;
        for (rho, m) in ideal.iter().zip(mu) {
            let projected = homography.project(rho).ok_or(RectifyError::Degenerate(
                "a rectangle corner maps to infinity",
            ))?;
            sum += (projected - m).norm_squared();
        }
        Ok(Self {
            normal,
            translation,
            angles,
            rotation,
            plane,
            homography,
            page_corners,
            aspect,
            rectangle_rms: (sum / 4.0).sqrt(),
            mirrored_numbering,
        })
    }
}

/// The aspect ratio and corner numbering of a fitted rectangle.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Fitted {
    pub aspect: f64,
    pub mirrored_numbering: bool,
}

/// The centred camera (R = I, t = 0) of Sec. 6 with intrinsic matrix `k`, taken with k_33 > 0: −K
/// is the same camera (Eq. 16), but only with k_33 > 0 do the rays K^-1 H\[μ\] (Eq. 96) point
/// forward, so that s_z > 0.
pub(crate) fn centred_camera(k: &Matrix3<f64>) -> Result<Camera, RectifyError> {
    let k = if k[(2, 2)] < 0.0 { -k } else { *k };
    Ok(Camera::from_matrix(&k, Extrinsics::identity())?)
}

/// The signs (σ_x, σ_y) of ρ_k = (σ_x a, σ_y b) in the module's numbering, or mirrored.
pub(crate) fn corner_signs(mirrored: bool) -> [[f64; 2]; 4] {
    let sx = if mirrored { -1.0 } else { 1.0 };
    [[sx, 1.0], [-sx, 1.0], [-sx, -1.0], [sx, -1.0]]
}

/// The rectangle of the given aspect on the unit circle.
fn rectangle(aspect: f64, mirrored: bool) -> [Vector2<f64>; 4] {
    let a = 1.0 / aspect.hypot(1.0);
    let b = aspect * a;
    corner_signs(mirrored).map(|[sx, sy]| Vector2::new(sx * a, sy * b))
}

/// height / width of four page corners: the mean length of the two sides along ρ_y
/// (ρ_4–ρ_1, ρ_2–ρ_3) over the mean length of the two along ρ_x (ρ_3–ρ_4, ρ_1–ρ_2).
pub(crate) fn side_aspect(rho: &[Vector2<f64>; 4]) -> f64 {
    let [r1, r2, r3, r4] = rho;
    let width = (r1 - r2).norm() + (r4 - r3).norm();
    let height = (r1 - r4).norm() + (r2 - r3).norm();
    height / width
}

/// An angle in (−π, π].
pub(crate) fn wrap_angle(angle: f64) -> f64 {
    let a = angle.rem_euclid(2.0 * PI);
    if a > PI { a - 2.0 * PI } else { a }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_angle_maps_into_the_half_open_interval() {
        assert_eq!(wrap_angle(PI), PI);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-15);
        assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-15);
        assert!((wrap_angle(-0.25) + 0.25).abs() < 1e-15);
        assert!((wrap_angle(7.0) - (7.0 - 2.0 * PI)).abs() < 1e-15);
    }

    #[test]
    fn side_aspect_of_a_parallelogram_is_its_side_ratio() {
        let v = Vector2::new;
        // sides along x of length 2, slanted sides of length √(0.5² + 3²)
        let rho = [v(1.25, 1.5), v(-0.75, 1.5), v(-1.25, -1.5), v(0.75, -1.5)];
        assert!((side_aspect(&rho) - 0.5f64.hypot(3.0) / 2.0).abs() < 1e-15);
    }

    #[test]
    fn rectangles_are_on_the_unit_circle_in_both_numberings() {
        for mirrored in [false, true] {
            let r = rectangle(1.5, mirrored);
            assert!(r.iter().all(|p| (p.norm() - 1.0).abs() < 1e-15));
            assert!((r[0].y / r[0].x.abs() - 1.5).abs() < 1e-15);
            // ρ_2 = T ρ_1 and ρ_4 = T ρ_3 (Eq. 91)
            assert_eq!((r[1].x, r[1].y), (-r[0].x, r[0].y));
            assert_eq!((r[3].x, r[3].y), (-r[2].x, r[2].y));
            assert_eq!(r[0].x < 0.0, mirrored);
        }
    }
}
