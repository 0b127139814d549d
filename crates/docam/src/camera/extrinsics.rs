//! Extrinsic parameters (Sec. 5.2, Eq. 80–82): the orientation R and position t of the camera in
//! the world frame.

use nalgebra::{Matrix3x4, Rotation3, Vector3};

/// The pose of the camera in the world frame Oxyz (Fig. 9): `rotation` R, whose columns are the
/// camera axes x_c, y_c, z_c in world coordinates, and `position` t, the pinhole in world
/// coordinates (length units). A world point p is seen from the camera as p_c = R^T (p − t)
/// (Eq. 81).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extrinsics {
    /// The orientation R of the camera (camera axes as columns, in world coordinates).
    pub rotation: Rotation3<f64>,
    /// The position t of the pinhole in world coordinates (length units).
    pub position: Vector3<f64>,
}

impl Default for Extrinsics {
    fn default() -> Self {
        Self::identity()
    }
}

impl Extrinsics {
    /// The pose with orientation `rotation` and position `position`.
    #[must_use]
    pub fn new(rotation: Rotation3<f64>, position: Vector3<f64>) -> Self {
        Self { rotation, position }
    }

    /// The centred camera, R = I and t = 0 (Sec. 5.1; used in Sec. 6).
    ///
    /// ```
    /// use docam::camera::Extrinsics;
    /// use nalgebra::Vector3;
    /// let p = Vector3::new(1.0, 2.0, 3.0);
    /// assert_eq!(Extrinsics::identity().to_camera(&p), p);
    /// ```
    #[must_use]
    pub fn identity() -> Self {
        Self {
            rotation: Rotation3::identity(),
            position: Vector3::zeros(),
        }
    }

    /// The matrix of extrinsic parameters L = [R^T  −R^T t] (Eq. 82), 3×4, so that
    /// p_c = L H\[p\] (Eq. 81).
    ///
    /// ```
    /// use docam::camera::Extrinsics;
    /// use nalgebra::{Rotation3, Vector3};
    /// let e = Extrinsics::new(Rotation3::from_euler_angles(0.1, -0.4, 0.7), Vector3::new(1.0, 2.0, -3.0));
    /// let p = Vector3::new(0.5, 0.25, 4.0);
    /// assert!((e.matrix() * hom::to_homogeneous(&p) - e.to_camera(&p)).norm() < 1e-12);
    /// ```
    #[must_use]
    pub fn matrix(&self) -> Matrix3x4<f64> {
        let rt = self.rotation.matrix().transpose();
        let mut l = Matrix3x4::zeros();
        l.fixed_view_mut::<3, 3>(0, 0).copy_from(&rt);
        l.set_column(3, &(-(rt * self.position)));
        l
    }

    /// p_c = R^T (p − t) (Eq. 81): the world point `p` in the camera frame (length units).
    ///
    /// ```
    /// use docam::camera::Extrinsics;
    /// use nalgebra::{Rotation3, Vector3};
    /// let e = Extrinsics::new(Rotation3::identity(), Vector3::new(0.0, 0.0, -2.0));
    /// assert_eq!(e.to_camera(&Vector3::zeros()), Vector3::new(0.0, 0.0, 2.0));
    /// ```
    #[must_use]
    pub fn to_camera(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rotation.inverse_transform_vector(&(p - self.position))
    }

    /// p = R p_c + t: the camera-frame point `p_c` in world coordinates; the inverse of
    /// [`Extrinsics::to_camera`].
    ///
    /// ```
    /// use docam::camera::Extrinsics;
    /// use nalgebra::{Rotation3, Vector3};
    /// let e = Extrinsics::new(Rotation3::from_euler_angles(0.3, 0.2, 0.1), Vector3::new(1.0, -1.0, 0.5));
    /// let p = Vector3::new(2.0, 3.0, 4.0);
    /// assert!((e.to_world(&e.to_camera(&p)) - p).norm() < 1e-12);
    /// ```
    #[must_use]
    pub fn to_world(&self, p_c: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * p_c + self.position
    }
}
