//! Integration tests of the pinhole camera (Sec. 5), its plane homography, the intrinsic-parameter
//! conversions, the rotations of Sec. 6.2.3 and the paper's numbers of Sec. 6.3 and App. B.3.

use std::f64::consts::PI;

use docam::article;
use docam::camera::{
    Camera, CameraError, EulerZyz, Extrinsics, Intrinsics, NormalizedFrame, PhysicalIntrinsics,
    Sampling, focal_from_k, physical_from_k, rodrigues_from_rotation, rotation_from_rodrigues,
    rotation_z,
};
use nalgebra::{Rotation3, Vector2, Vector3};
use proptest::prelude::*;

fn vec3(range: f64) -> impl Strategy<Value = Vector3<f64>> {
    (-range..range, -range..range, -range..range).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

/// A rotation from a Rodrigues vector, built with nalgebra's own exponential map so that the
/// rotations tested do not depend on the code under test.
fn rotation() -> impl Strategy<Value = Rotation3<f64>> {
    vec3(PI).prop_map(Rotation3::new)
}

fn physical_intrinsics() -> impl Strategy<Value = PhysicalIntrinsics> {
    (
        2e-3..1e-2,
        2e-3..1e-2,
        -0.5..0.5,
        0.5..10.0,
        0.5..10.0,
        2.0..50.0,
    )
        .prop_map(|(sx, sy, sigma, tx, ty, f)| {
            let sampling = Sampling::new(sx, sy, sigma, Vector2::new(tx, ty));
            sampling
                .and_then(|s| PhysicalIntrinsics::new(s, f))
                .unwrap_or_else(|e| panic!("strategy made invalid intrinsics: {e}"))
        })
}

fn intrinsics() -> impl Strategy<Value = Intrinsics> {
    (
        100.0..5000.0,
        100.0..5000.0,
        -20.0..20.0,
        -100.0..4000.0,
        -100.0..3000.0,
    )
        .prop_map(|(fx, fy, skew, cx, cy)| Intrinsics {
            fx,
            fy,
            skew,
            cx,
            cy,
        })
}

/// A camera pose and a reference plane (Q, s) with its origin in front of the camera and not seen
/// edge-on.
fn scene() -> impl Strategy<Value = (Extrinsics, Rotation3<f64>, Vector3<f64>)> {
    (
        rotation(),
        vec3(10.0),
        rotation(),
        (-1.0..1.0, -1.0..1.0, 1.0..10.0),
    )
        .prop_filter_map("plane seen edge-on", |(r, t, q, (x, y, z))| {
            let pose = Extrinsics::new(r, t);
            let s = pose.to_world(&Vector3::new(x, y, z));
            let q3 = q.matrix().column(2).into_owned();
            let d = s - t;
            (q3.dot(&d).abs() > 0.1 * d.norm()).then_some((pose, q, s))
        })
}

fn close(a: &Vector2<f64>, b: &Vector2<f64>, tol: f64) -> bool {
    (a - b).norm() <= tol * (1.0 + a.norm().max(b.norm()))
}

/// a − b wrapped to (−π, π].
fn angle_difference(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    if d > PI { d - 2.0 * PI } else { d }
}

proptest! {
    #[test]
    fn camera_projection_of_plane_points_equals_the_plane_homography(
        k in physical_intrinsics(),
        (pose, q, s) in scene(),
        rho in (-1.0..1.0f64, -1.0..1.0f64).prop_map(|(x, y)| Vector2::new(x, y)),
    ) {
        let camera = Camera::from_physical(&k, pose).unwrap();
        let g = camera.plane_homography(&q, &s).unwrap();
        let p = hom::reference_plane(&q, &s) * hom::to_homogeneous(&rho); // Eq. 84
        prop_assume!(camera.depth(&p).abs() > 0.1);
        let via_c = camera.project(&p).unwrap();
        let via_g = g.project(&rho).unwrap();
        prop_assert!(close(&via_c, &via_g, 1e-9), "C: {via_c:?}, G: {via_g:?}");
        // The same through the 3×4 camera matrix C = K L (Eq. 83).
        let via_matrix = hom::from_homogeneous(&(camera.matrix() * hom::to_homogeneous(&p))).unwrap();
        prop_assert!(close(&via_c, &via_matrix, 1e-9));
    }

    #[test]
    fn inverse_plane_homography_recovers_the_plane_point(
        k in intrinsics(),
        (pose, q, s) in scene(),
        rho in (-1.0..1.0f64, -1.0..1.0f64).prop_map(|(x, y)| Vector2::new(x, y)),
    ) {
        let camera = Camera::new(&k, pose).unwrap();
        let g = camera.plane_homography(&q, &s).unwrap();
        let p = hom::reference_plane(&q, &s) * hom::to_homogeneous(&rho);
        prop_assume!(camera.depth(&p).abs() > 0.1);
        let mu = g.project(&rho).unwrap();
        let back = g.project_inverse(&mu).unwrap(); // Eq. 89
        prop_assert!(close(&back, &rho, 1e-9), "{back:?} vs {rho:?}");
    }

    #[test]
    fn det_g_is_q3_dot_s_minus_t_over_sx_sy_f(k in physical_intrinsics(), (pose, q, s) in scene()) {
        let camera = Camera::from_physical(&k, pose).unwrap();
        let g = camera.plane_homography(&q, &s).unwrap();
        let q3 = q.matrix().column(2).into_owned();
        let sampling = k.sampling();
        let expected = q3.dot(&(s - pose.position)) / (sampling.sx() * sampling.sy() * k.focal());
        let det = g.matrix().determinant();
        prop_assert!((det - expected).abs() <= 1e-9 * expected.abs(), "{det} vs {expected}");
    }

    #[test]
    fn plane_through_the_pinhole_is_refused(
        k in intrinsics(), r in rotation(), t in vec3(10.0), q in rotation(), a in -5.0..5.0f64, b in -5.0..5.0f64,
    ) {
        let camera = Camera::new(&k, Extrinsics::new(r, t)).unwrap();
        // s − t in the plane spanned by q1 and q2: the pinhole is a point of the plane.
        let s = t + q.matrix().column(0) * a + q.matrix().column(1) * b;
        prop_assert_eq!(camera.plane_homography(&q, &s).unwrap_err(), CameraError::PinholeOnPlane);
        // A millimetre off the plane (length units: metres here) is fine.
        let off = s + q.matrix().column(2) * 1e-3;
        prop_assert!(camera.plane_homography(&q, &off).is_ok());
    }

    #[test]
    fn pixel_and_physical_intrinsics_round_trip(k in intrinsics(), f in 1.0..100.0f64) {
        let back = k.to_physical(f).unwrap().to_intrinsics();
        prop_assert!((back.matrix() - k.matrix()).norm() <= 1e-9 * k.matrix().norm());
        // The paper's K (Eq. 78) is f^-1 times the pixel K.
        let paper = k.to_physical(f).unwrap().matrix();
        prop_assert!((paper * f - k.matrix()).norm() <= 1e-9 * k.matrix().norm());
    }

    #[test]
    fn intrinsics_from_any_nonzero_multiple_of_k(k in intrinsics(), scale in 1e-3..1e3f64, negative: bool) {
        let lambda = if negative { -scale } else { scale };
        let back = Intrinsics::from_matrix(&(k.matrix() * lambda)).unwrap();
        prop_assert!((back.matrix() - k.matrix()).norm() <= 1e-9 * k.matrix().norm());
    }

    #[test]
    fn physical_intrinsics_are_recovered_by_eq_148_to_150(k in physical_intrinsics()) {
        let s = k.sampling();
        let fit = physical_from_k(&k.to_intrinsics(), s.sx(), s.sy(), s.skew()).unwrap();
        prop_assert!((fit.focal() - k.focal()).abs() <= 1e-9 * k.focal());
        let tau = fit.sampling().principal_point() - s.principal_point();
        prop_assert!(tau.norm() <= 1e-9 * s.principal_point().norm());
    }

    #[test]
    fn normalized_intrinsics_round_trip_and_project_alike(
        k in intrinsics(), width in 1u32..8000, height in 1u32..8000, p in vec3(1.0),
    ) {
        let frame = NormalizedFrame::new(width, height).unwrap();
        let kn = frame.normalize_intrinsics(&k);
        let back = frame.denormalize_intrinsics(&kn);
        prop_assert!((back.matrix() - k.matrix()).norm() <= 1e-9 * k.matrix().norm());
        let pc = p + Vector3::new(0.0, 0.0, 2.0);
        let mu = hom::from_homogeneous(&(k.matrix() * pc)).unwrap();
        let mu_n = hom::from_homogeneous(&(kn.matrix() * pc)).unwrap();
        prop_assert!(close(&frame.to_normalized(&mu), &mu_n, 1e-12));
        prop_assert!(close(&hom::project(&frame.matrix(), &mu).unwrap(), &mu_n, 1e-12));
    }

    #[test]
    fn euler_angles_round_trip(phi in -PI..PI, theta in 1e-3..(PI - 1e-3), gamma in -PI..PI) {
        let e = EulerZyz { phi, theta, gamma };
        let back = EulerZyz::from_rotation(&e.rotation());
        prop_assert!(angle_difference(back.phi, phi).abs() < 1e-9, "{back:?} vs {e:?}");
        prop_assert!((back.theta - theta).abs() < 1e-9, "{back:?} vs {e:?}");
        prop_assert!(angle_difference(back.gamma, gamma).abs() < 1e-9, "{back:?} vs {e:?}");
        prop_assert!(back.phi > -PI && back.phi <= PI && back.gamma > -PI && back.gamma <= PI);
    }

    #[test]
    fn euler_angles_of_any_rotation_rebuild_it(q in rotation()) {
        let e = EulerZyz::from_rotation(&q);
        prop_assert!((e.rotation().matrix() - q.matrix()).norm() < 1e-12);
        prop_assert!((0.0..=PI).contains(&e.theta));
    }

    #[test]
    fn euler_angles_near_and_at_gimbal_rebuild_the_rotation(
        phi in -PI..PI, gamma in -PI..PI, exponent in -16.0..-1.0f64, flip: bool,
    ) {
        let small = 10f64.powf(exponent);
        for theta in [0.0, small, PI - small, PI] {
            let theta = if flip { -theta } else { theta };
            let q = EulerZyz { phi, theta, gamma }.rotation();
            let e = EulerZyz::from_rotation(&q);
            prop_assert!((e.rotation().matrix() - q.matrix()).norm() < 1e-12, "{e:?} θ = {theta}");
        }
    }

    #[test]
    fn euler_rotation_has_q3_with_azimuth_phi_and_polar_angle_theta(
        phi in -PI..PI, theta in 1e-3..(PI - 1e-3), gamma in -PI..PI,
    ) {
        // Eq. 105: tan φ = q_23 / q_13, cos θ = q_33.
        let q = EulerZyz { phi, theta, gamma }.rotation();
        let q3 = q.matrix().column(2);
        prop_assert!(angle_difference(q3[1].atan2(q3[0]), phi).abs() < 1e-9);
        prop_assert!((q3[2] - theta.cos()).abs() < 1e-12);
    }

    #[test]
    fn rodrigues_matches_nalgebra_exponential_map(v in vec3(4.0)) {
        let ours = rotation_from_rodrigues(&v);
        prop_assert!((ours.matrix() - Rotation3::new(v).matrix()).norm() < 1e-12);
    }

    #[test]
    fn rodrigues_round_trips_below_a_half_turn(
        axis in vec3(1.0).prop_filter("zero axis", |a| a.norm() > 1e-3), angle in 0.0..(PI - 1e-6),
    ) {
        let v = axis.normalize() * angle;
        let back = rodrigues_from_rotation(&rotation_from_rodrigues(&v));
        prop_assert!((back - v).norm() < 1e-9, "{back:?} vs {v:?}");
    }

    #[test]
    fn rodrigues_is_accurate_for_tiny_angles(
        axis in vec3(1.0).prop_filter("zero axis", |a| a.norm() > 1e-3), exponent in -300.0..-3.0f64,
    ) {
        let theta = 10f64.powf(exponent);
        let v = axis.normalize() * theta;
        let r = rotation_from_rodrigues(&v);
        let back = rodrigues_from_rotation(&r);
        // Component-wise: a norm of vectors this small underflows.
        prop_assert!((back - v).amax() <= 1e-9 * theta, "{back:?} vs {v:?}");
        // The antisymmetric part of R is (sin θ / θ) [v]×.
        let m = r.matrix();
        let half_difference = (m[(1, 0)] - m[(0, 1)]) / 2.0;
        prop_assert!((half_difference - v.z * (theta.sin() / theta)).abs() <= 1e-12 * theta);
    }

    #[test]
    fn rodrigues_near_a_half_turn_rebuilds_the_rotation(
        axis in vec3(1.0).prop_filter("zero axis", |a| a.norm() > 1e-3), exponent in -16.0..-6.0f64,
    ) {
        let axis = axis.normalize();
        for angle in [PI, PI - 10f64.powf(exponent)] {
            let r = rotation_from_rodrigues(&(axis * angle));
            let back = rodrigues_from_rotation(&r);
            prop_assert!((back.norm() - angle).abs() < 1e-9);
            prop_assert!((rotation_from_rodrigues(&back).matrix() - r.matrix()).norm() < 1e-9);
            prop_assert!(back.normalize().cross(&axis).norm() < 1e-9);
        }
    }
}

#[test]
fn point_behind_the_camera_projects_and_has_negative_depth() {
    let k = Intrinsics {
        fx: 800.0,
        fy: 800.0,
        skew: 0.0,
        cx: 320.0,
        cy: 240.0,
    };
    let pose = Extrinsics::new(
        Rotation3::from_euler_angles(0.3, -0.2, 0.5),
        Vector3::new(1.0, 2.0, 3.0),
    );
    let camera = Camera::new(&k, pose).unwrap();
    let in_front = pose.to_world(&Vector3::new(0.2, -0.1, 2.0));
    let behind = pose.to_world(&Vector3::new(-0.2, 0.1, -2.0));
    assert!(camera.depth(&in_front) > 0.0 && camera.depth(&behind) < 0.0);
    // Through the pinhole, the point −p_c behind the camera lands on the pixel of p_c.
    let (a, b) = (
        camera.project(&in_front).unwrap(),
        camera.project(&behind).unwrap(),
    );
    assert!((a - b).norm() < 1e-9);
}

#[test]
fn point_on_the_principal_plane_does_not_project() {
    let k = Intrinsics {
        fx: 800.0,
        fy: 800.0,
        skew: 0.0,
        cx: 320.0,
        cy: 240.0,
    };
    // A rotation about z keeps the principal plane z_c = 0 at z = t_z, exactly in floating point.
    let pose = Extrinsics::new(rotation_z(0.5), Vector3::new(1.0, 2.0, 3.0));
    let camera = Camera::new(&k, pose).unwrap();
    let p = Vector3::new(0.7, -1.3, 3.0);
    assert_eq!(camera.depth(&p), 0.0);
    assert_eq!(camera.project(&p), None);
}

#[test]
fn ray_through_the_pixel_of_a_point_reaches_it_at_its_depth() {
    // Eq. 79 with the paper's K: K^-1 H[μ] = H_f[β] lies on the image plane z_c = f.
    let sampling = Sampling::new(5e-3, 5e-3, 0.0, Vector2::new(1.6, 1.2)).unwrap();
    let k = PhysicalIntrinsics::new(sampling, 8.0).unwrap();
    let camera = Camera::from_physical(&k, Extrinsics::identity()).unwrap();
    let p = Vector3::new(30.0, -20.0, 500.0);
    let h_f_beta = camera.ray(&camera.project(&p).unwrap());
    assert!((h_f_beta.z - 8.0).abs() < 1e-12);
    assert!((h_f_beta * (500.0 / 8.0) - p).norm() < 1e-9);
}

#[test]
fn extrinsic_matrix_is_r_transpose_and_minus_r_transpose_t() {
    let r = Rotation3::from_euler_angles(0.4, 0.1, -0.9);
    let t = Vector3::new(0.5, -2.0, 1.5);
    let l = Extrinsics::new(r, t).matrix();
    let rt = r.matrix().transpose();
    assert!((l.fixed_view::<3, 3>(0, 0) - rt).norm() < 1e-15);
    assert!((l.column(3) + rt * t).norm() < 1e-15);
}

/// Eq. 156, in the normalized units of a 752 × 480 image.
fn k_eq156() -> Intrinsics {
    Intrinsics::from_matrix(&article::matrix(&article::APPB_K)).unwrap()
}

/// s, and Q = Q_z(φ) Q_y(θ) Q_z(γ), of Eq. 117.
fn sec63_pose() -> (Rotation3<f64>, Vector3<f64>) {
    let [phi, theta, gamma] = article::SEC63_EULER;
    (
        EulerZyz { phi, theta, gamma }.rotation(),
        Vector3::from(article::SEC63_TRANSLATION),
    )
}

#[test]
fn focal_of_eq_156_is_six_millimetres_as_in_app_b3() {
    // s_x = s_y = 752/2 · 6e-3 mm (Eq. 157), σ = 0.
    let unit = NormalizedFrame::new(752, 480).unwrap().unit_length(6e-3);
    assert!((unit - 2.256).abs() < 1e-15);
    let f = focal_from_k(&k_eq156(), unit, unit, 0.0).unwrap();
    // With σ = 0 and s_x = s_y, Eq. 148 is the mean of s k_11 and s k_22.
    assert!((f - 2.256 * (2.6563 + 2.6674) / 2.0).abs() < 1e-12);
    // The paper reports 6.0032 mm. Eq. 156 as printed gives 6.0051 mm: they agree to the three
    // significant figures of "≈ 6.00 mm", not to four decimals (the 4-decimal rounding of K moves f
    // by at most 1e-4 mm, so the gap of 1.9e-3 mm is not rounding of Eq. 156).
    assert!((f - article::APPB_FOCAL_MM).abs() < 2.5e-3, "f = {f}");
    assert!((f - 6.0).abs() < 0.01);
}

#[test]
fn sec_6_3_reference_plane_matches_eq_118() {
    // Eq. 117 → Q (Eq. 107) → Π = [q1 q2 s] (Eq. 84), against Eq. 118 printed to 4 decimals.
    let (q, s) = sec63_pose();
    let pi = hom::reference_plane(&q, &s);
    assert!(
        (pi - article::matrix(&article::SEC63_PLANE)).amax() <= 1e-4,
        "{pi}"
    );
}

#[test]
fn sec_6_3_homography_of_the_centred_camera_is_k_times_pi() {
    // Eq. 86 with R = I, t = 0: G = K Π.
    let (q, s) = sec63_pose();
    let camera = Camera::new(&k_eq156(), Extrinsics::identity()).unwrap();
    let g = camera.plane_homography(&q, &s).unwrap();
    let expected = k_eq156().matrix() * hom::reference_plane(&q, &s);
    assert!((g.matrix() - expected).norm() < 1e-12);
    // Its third row is that of Π (K's third row is [0 0 1]), as in Eq. 119.
    let eq119 = article::matrix(&article::SEC63_HOMOGRAPHY);
    assert!((g.matrix().row(2) - eq119.row(2)).amax() <= 1e-4);
}
