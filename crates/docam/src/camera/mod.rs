//! The pinhole camera of Sec. 5: sampling and intrinsic parameters, extrinsic parameters, the
//! camera matrix, the plane homography, and the rotations of Sec. 6.2.3.
//!
//! Units: lengths on the sensor and in the scene (pixel size s_x, s_y, principal point τ, focal
//! length f, positions) are in one length unit of the caller's choice (e.g. mm), used throughout.
//! Pixel-unit quantities (μ, the usual K) are in pixels with the convention of CONVENTIONS.md (x right,
//! y down, (0, 0) at the centre of the top-left pixel), or in the paper's normalized units (App. B,
//! Eq. 157: origin at the image centre, unit = half the image width) through [`NormalizedFrame`].
//! Angles are in radians.
//!
//! | paper | equation | item |
//! |---|---|---|
//! | sampling u = (β_x + τ_x)/s_x + σβ_y, v = (β_y + τ_y)/s_y | Eq. 73–75 | [`Sampling`], [`Sampling::to_pixels`] |
//! | S | Eq. 76 | [`Sampling::matrix`] |
//! | K = S Ξ_f^-1 | Eq. 77–78 | [`PhysicalIntrinsics::matrix`] |
//! | K with k_33 = 1 (pixel units) | Eq. 146 | [`Intrinsics`] |
//! | H_f\[β\] = K^-1 H\[μ\] | Eq. 79 | [`Camera::ray`] |
//! | least-squares f, τ_x, τ_y from K | Eq. 148–150 | [`focal_from_k`], [`physical_from_k`] |
//! | normalized units | Eq. 157 | [`NormalizedFrame`] |
//! | p_c = R^T (p − t) = L H\[p\] | Eq. 81 | [`Extrinsics::to_camera`] |
//! | L = [R^T  −R^T t] | Eq. 82 | [`Extrinsics::matrix`] |
//! | μ = H^-1[C H\[p\]], C = K L | Eq. 83 | [`Camera::project`], [`Camera::matrix`] |
//! | G = K R^T Π̄, Π̄ = [q_1 q_2 s − t] | Eq. 86–87 | [`Camera::plane_homography`] |
//! | μ = P_G\[ρ\] | Eq. 85 | [`PlaneHomography::project`] |
//! | ρ = P_{G^-1}\[μ\] | Eq. 89 | [`PlaneHomography::project_inverse`] |
//! | Q_z, Q_y | Eq. 107 | [`rotation_z`], [`rotation_y`] |
//! | Q = Q_z(φ) Q_y(θ) Q_z(γ) | Eq. 107 | [`EulerZyz`] |
//! | tan φ = q_23 / q_13, cos θ = q_33 | Eq. 105 | [`EulerZyz::from_rotation`] |
//! | Q̄_z^T(γ) | Eq. 110 | [`qz_bar_transpose`] |
//! | axis-angle (Rodrigues vector) | — | [`rotation_from_rodrigues`], [`rodrigues_from_rotation`] |
//! | lens distortion (Brown–Conrady, OpenCV's order) | — | [`Distortion`], [`LensCamera`] |
//!
//! ```
//! use docam::camera::{Camera, Extrinsics, Intrinsics};
//! use nalgebra::{Rotation3, Vector2, Vector3};
//! // A camera at the origin looking along +z, and the plane z = 2 (Q = I, s = (0, 0, 2)).
//! let k = Intrinsics { fx: 800.0, fy: 800.0, skew: 0.0, cx: 320.0, cy: 240.0 };
//! let camera = Camera::new(&k, Extrinsics::identity())?;
//! let g = camera.plane_homography(&Rotation3::identity(), &Vector3::new(0.0, 0.0, 2.0))?;
//! let rho = Vector2::new(0.5, -0.25);
//! let mu = g.project(&rho).unwrap();
//! assert!((mu - camera.project(&Vector3::new(0.5, -0.25, 2.0)).unwrap()).norm() < 1e-12);
//! assert!((g.project_inverse(&mu).unwrap() - rho).norm() < 1e-12);
//! # Ok::<(), docam::camera::CameraError>(())
//! ```

mod distortion;
mod error;
mod extrinsics;
mod homography;
mod intrinsics;
mod lens;
mod normalized;
mod pinhole;
mod rotation;

pub use distortion::Distortion;
pub use error::CameraError;
pub use extrinsics::Extrinsics;
pub use homography::{PlaneHomography, SINGULARITY_TOLERANCE};
pub use intrinsics::{
    FULL_FRAME_DIAGONAL_MM, Intrinsics, PhysicalIntrinsics, Sampling, equivalent_focal_to_pixels,
    focal_from_k, physical_from_k,
};
pub use lens::LensCamera;
pub use normalized::NormalizedFrame;
pub use pinhole::Camera;
pub use rotation::{
    EulerZyz, GIMBAL_TOLERANCE, qz_bar_transpose, rodrigues_from_rotation, rotation_from_rodrigues,
    rotation_y, rotation_z,
};
