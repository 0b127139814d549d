//! The noncentered pinhole camera (Sec. 5.2–5.3): C = K L (Eq. 83) and the plane homography
//! G = K R^T Π̄ (Eq. 86–87).

use nalgebra::{Matrix3, Matrix3x4, Rotation3, Vector2, Vector3};

use super::homography::{PlaneHomography, SINGULARITY_TOLERANCE};
use super::intrinsics::check_finite;
use super::{CameraError, Extrinsics, Intrinsics, PhysicalIntrinsics};

/// A pinhole camera: an intrinsic matrix K (upper triangular, of any nonzero scale — the paper's K
/// of Eq. 78 or the pixel K of Eq. 146) and the extrinsics R, t (Eq. 80–82).
///
/// The scale of K is kept as given, so [`Camera::matrix`] and the matrix of
/// [`Camera::plane_homography`] have the paper's scale when K is the paper's (e.g.
/// det G = q_3^T (s − t) / (s_x s_y f) after Eq. 88).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    k: Matrix3<f64>,
    k_inv: Matrix3<f64>,
    extrinsics: Extrinsics,
}

impl Camera {
    /// The camera with pixel-unit intrinsics `k` (Eq. 146) at the pose `extrinsics`.
    ///
    /// Errors: those of [`Camera::from_matrix`] (a singular or non-finite K, a non-finite position).
    ///
    /// ```
    /// use docam::camera::{Camera, Extrinsics, Intrinsics};
    /// let k = Intrinsics { fx: 800.0, fy: 800.0, skew: 0.0, cx: 320.0, cy: 240.0 };
    /// assert!(Camera::new(&k, Extrinsics::identity()).is_ok());
    /// assert!(Camera::new(&Intrinsics { fx: 0.0, ..k }, Extrinsics::identity()).is_err());
    /// ```
    pub fn new(k: &Intrinsics, extrinsics: Extrinsics) -> Result<Self, CameraError> {
        Self::from_matrix(&k.matrix(), extrinsics)
    }

    /// The camera with the paper's intrinsics K = S Ξ_f^-1 (Eq. 78) at the pose `extrinsics`; its
    /// matrices have the paper's scale.
    ///
    /// Errors: those of [`Camera::from_matrix`]; for valid physical intrinsics only a non-finite
    /// pose ([`CameraError::NonFinite`]) or an absurd f/s_x > 1e12 ([`CameraError::SingularIntrinsics`]).
    ///
    /// ```
    /// use docam::camera::{Camera, Extrinsics, PhysicalIntrinsics, Sampling};
    /// use nalgebra::Vector2;
    /// let k = PhysicalIntrinsics::new(Sampling::new(6e-3, 6e-3, 0.0, Vector2::new(2.25, 1.44))?, 6.0)?;
    /// let camera = Camera::from_physical(&k, Extrinsics::identity())?;
    /// assert!((camera.k()[(2, 2)] - 1.0 / 6.0).abs() < 1e-15);
    /// # Ok::<(), docam::camera::CameraError>(())
    /// ```
    pub fn from_physical(
        k: &PhysicalIntrinsics,
        extrinsics: Extrinsics,
    ) -> Result<Self, CameraError> {
        Self::from_matrix(&k.matrix(), extrinsics)
    }

    /// The camera with intrinsic matrix `k` (upper triangular, any nonzero scale, checked as in
    /// [`Intrinsics::from_matrix`]) at the pose `extrinsics`.
    ///
    /// Errors: those of [`Intrinsics::from_matrix`]; [`CameraError::NonFinite`] for a non-finite
    /// position or rotation.
    ///
    /// ```
    /// use docam::camera::{Camera, CameraError, Extrinsics};
    /// use nalgebra::Matrix3;
    /// let lower = Matrix3::new(1.0, 0.0, 0.0, 0.5, 1.0, 0.0, 0.0, 0.0, 1.0);
    /// assert!(matches!(Camera::from_matrix(&lower, Extrinsics::identity()),
    ///                  Err(CameraError::NotUpperTriangular { .. })));
    /// ```
    pub fn from_matrix(k: &Matrix3<f64>, extrinsics: Extrinsics) -> Result<Self, CameraError> {
        let normalized = Intrinsics::from_matrix(k)?;
        let k_inv = normalized
            .inverse_matrix()
            .map(|m| m / k[(2, 2)])
            .ok_or(CameraError::SingularIntrinsics)?;
        for v in extrinsics.position.iter() {
            check_finite("camera position t", *v)?;
        }
        for v in extrinsics.rotation.matrix().iter() {
            check_finite("camera rotation R", *v)?;
        }
        Ok(Self {
            k: *k,
            k_inv,
            extrinsics,
        })
    }

    /// The intrinsic matrix K, with the scale it was given.
    #[must_use]
    pub fn k(&self) -> &Matrix3<f64> {
        &self.k
    }

    /// The pixel-unit intrinsics, K normalized to K_33 = 1.
    ///
    /// ```
    /// use docam::camera::{Camera, Extrinsics, Intrinsics};
    /// let k = Intrinsics { fx: 800.0, fy: 780.0, skew: 0.5, cx: 320.0, cy: 240.0 };
    /// let camera = Camera::from_matrix(&(k.matrix() * 3.0), Extrinsics::identity())?;
    /// assert!((camera.intrinsics().matrix() - k.matrix()).norm() < 1e-12);
    /// # Ok::<(), docam::camera::CameraError>(())
    /// ```
    #[must_use]
    pub fn intrinsics(&self) -> Intrinsics {
        Intrinsics::from_upper_triangle(&self.k)
    }

    /// The extrinsics R, t.
    #[must_use]
    pub fn extrinsics(&self) -> &Extrinsics {
        &self.extrinsics
    }

    /// The camera matrix C = K L (Eq. 83), 3×4.
    ///
    /// ```
    /// use docam::camera::{Camera, Extrinsics, Intrinsics};
    /// use nalgebra::{Rotation3, Vector3};
    /// let k = Intrinsics { fx: 800.0, fy: 800.0, skew: 0.0, cx: 320.0, cy: 240.0 };
    /// let pose = Extrinsics::new(Rotation3::from_euler_angles(0.1, 0.2, 0.3), Vector3::new(0.5, 0.0, -4.0));
    /// let camera = Camera::new(&k, pose)?;
    /// let p = Vector3::new(0.2, -0.1, 1.0);
    /// let mu = hom::from_homogeneous(&(camera.matrix() * hom::to_homogeneous(&p))).unwrap();
    /// assert!((mu - camera.project(&p).unwrap()).norm() < 1e-9);
    /// # Ok::<(), docam::camera::CameraError>(())
    /// ```
    #[must_use]
    pub fn matrix(&self) -> Matrix3x4<f64> {
        self.k * self.extrinsics.matrix()
    }

    /// The depth z_c of the world point `p` (length units): its coordinate along the optical axis
    /// in the camera frame (Eq. 81). Positive in front of the camera, negative behind it, zero on
    /// the principal plane.
    ///
    /// ```
    /// use docam::camera::{Camera, Extrinsics, Intrinsics};
    /// use nalgebra::Vector3;
    /// let k = Intrinsics { fx: 800.0, fy: 800.0, skew: 0.0, cx: 320.0, cy: 240.0 };
    /// let camera = Camera::new(&k, Extrinsics::identity())?;
    /// assert_eq!(camera.depth(&Vector3::new(1.0, 2.0, -3.0)), -3.0);
    /// # Ok::<(), docam::camera::CameraError>(())
    /// ```
    #[must_use]
    pub fn depth(&self, p: &Vector3<f64>) -> f64 {
        self.extrinsics.to_camera(p).z
    }

    /// μ = H^-1[C H\[p\]] (Eq. 83): the pixel at which the world point `p` is imaged.
    ///
    /// `None` when p is on the camera's principal plane (z_c = 0, the point is imaged at
    /// infinity). A point behind the camera (z_c < 0) still projects, through the pinhole, as the
    /// algebra says: the pixel is that of the point −p_c in front of it. Check [`Camera::depth`]
    /// when only visible points count.
    ///
    /// ```
    /// use docam::camera::{Camera, Extrinsics, Intrinsics};
    /// use nalgebra::{Vector2, Vector3};
    /// let k = Intrinsics { fx: 800.0, fy: 800.0, skew: 0.0, cx: 320.0, cy: 240.0 };
    /// let camera = Camera::new(&k, Extrinsics::identity())?;
    /// assert_eq!(camera.project(&Vector3::new(1.0, 0.5, 2.0)), Some(Vector2::new(720.0, 440.0)));
    /// assert_eq!(camera.project(&Vector3::new(-1.0, -0.5, -2.0)), Some(Vector2::new(720.0, 440.0)));
    /// assert_eq!(camera.project(&Vector3::new(1.0, 0.5, 0.0)), None);
    /// # Ok::<(), docam::camera::CameraError>(())
    /// ```
    #[must_use]
    pub fn project(&self, p: &Vector3<f64>) -> Option<Vector2<f64>> {
        hom::from_homogeneous(&(self.k * self.extrinsics.to_camera(p)))
    }

    /// K^-1 H\[μ\] (Eq. 79): the direction of the ray through the pixel `mu`, in the camera frame.
    /// With the paper's K this is H_f\[β\], the point of the image plane z_c = f (length units); with
    /// a pixel K it is the point of the plane z_c = 1.
    ///
    /// ```
    /// use docam::camera::{Camera, Extrinsics, Intrinsics};
    /// use nalgebra::Vector3;
    /// let k = Intrinsics { fx: 800.0, fy: 800.0, skew: 0.0, cx: 320.0, cy: 240.0 };
    /// let camera = Camera::new(&k, Extrinsics::identity())?;
    /// let p = Vector3::new(0.3, -0.2, 2.0);
    /// let ray = camera.ray(&camera.project(&p).unwrap());
    /// assert!((ray * 2.0 - p).norm() < 1e-12);
    /// # Ok::<(), docam::camera::CameraError>(())
    /// ```
    #[must_use]
    pub fn ray(&self, mu: &Vector2<f64>) -> Vector3<f64> {
        self.k_inv * hom::to_homogeneous(mu)
    }

    /// The homography G = K R^T Π̄ with Π̄ = [q_1  q_2  s − t] (Eq. 86–87) of the reference plane
    /// Π = [q_1  q_2  s] (Eq. 84, [`hom::reference_plane`]) with orientation `q` and origin `s`
    /// (world coordinates, length units): the plane point ρ (length units, in the plane's frame) is
    /// imaged at μ = P_G\[ρ\] (Eq. 85), and ρ = P_{G^-1}\[μ\] (Eq. 89).
    ///
    /// Errors: [`CameraError::PinholeOnPlane`] when the pinhole t lies on the plane: det G =
    /// det K · q_3^T (s − t) (after Eq. 88) is zero relative to det K · ‖s − t‖, its value when the
    /// plane faces the pinhole, i.e. |q_3^T (s − t)| ≤ [`super::SINGULARITY_TOLERANCE`] · ‖s − t‖
    /// (this includes s = t); also when G fails the scale-free test of [`PlaneHomography::new`],
    /// which only an extremely ill-conditioned K can cause for a plane that passes the first
    /// test. [`CameraError::NonFinite`] for a non-finite s.
    ///
    /// ```
    /// use docam::camera::{Camera, CameraError, Extrinsics, Intrinsics};
    /// use nalgebra::{Rotation3, Vector2, Vector3};
    /// let k = Intrinsics { fx: 800.0, fy: 800.0, skew: 0.0, cx: 320.0, cy: 240.0 };
    /// let pose = Extrinsics::new(Rotation3::from_euler_angles(0.2, -0.1, 0.4), Vector3::new(0.3, 0.2, -3.0));
    /// let camera = Camera::new(&k, pose)?;
    /// let q = Rotation3::from_euler_angles(-0.3, 0.2, 0.0);
    /// let s = Vector3::new(0.1, -0.2, 1.0);
    /// let g = camera.plane_homography(&q, &s)?;
    /// let rho = Vector2::new(0.4, 0.7);
    /// let p = hom::reference_plane(&q, &s) * hom::to_homogeneous(&rho); // Eq. 84
    /// assert!((g.project(&rho).unwrap() - camera.project(&p).unwrap()).norm() < 1e-9);
    /// // A plane through the pinhole is refused.
    /// assert_eq!(camera.plane_homography(&q, &pose.position).unwrap_err(), CameraError::PinholeOnPlane);
    /// # Ok::<(), CameraError>(())
    /// ```
    pub fn plane_homography(
        &self,
        q: &Rotation3<f64>,
        s: &Vector3<f64>,
    ) -> Result<PlaneHomography, CameraError> {
        for v in s.iter() {
            check_finite("plane origin s", *v)?;
        }
        let s_minus_t = s - self.extrinsics.position;
        let q3 = q.matrix().column(2);
        if q3.dot(&s_minus_t).abs() <= SINGULARITY_TOLERANCE * s_minus_t.norm() {
            return Err(CameraError::PinholeOnPlane);
        }
        let mut pi_bar = hom::reference_plane(q, s);
        pi_bar.set_column(2, &s_minus_t);
        let g = self.k * self.extrinsics.rotation.matrix().transpose() * pi_bar;
        PlaneHomography::new(g).map_err(|_| CameraError::PinholeOnPlane)
    }
}
