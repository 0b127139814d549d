//! Integration tests of `docam::rectify` on synthetic pages with known truth: rectangles of known
//! aspect ratio in random poses (tilt up to 60°, any in-plane rotation), imaged exactly by a
//! pinhole camera with known K, with and without corner noise.
//!
//! The tests whose names start with `report_` also print their figures; see them with
//! `cargo test -p docam --test rectify report_ -- --nocapture --test-threads 1`.

use std::f64::consts::{FRAC_PI_2, PI};

use docam::article;
use docam::camera::{CameraError, EulerZyz, Intrinsics};
use docam::estimate::dlt_normalized;
use docam::rectify::{
    DEFAULT_SNAP_TOLERANCE, FocalConstraint, FocalOptions, FocalRejection, JointFocalOptions,
    PageCorners, Paper, RectifyError, RefineOptions, Sec6Pose, estimate_pose, focal_constraint,
    focal_from_page, focal_from_pages, focal_prior, refine_pose, snap,
};
use nalgebra::{Matrix3, Rotation3, Vector2, Vector3};
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const WIDTH: u32 = 4000;
const HEIGHT: u32 = 3000;

/// Aspect ratios (height / width) of the pages used: A4, Letter, Legal, a receipt 1:4, an ID-1
/// card in landscape, and a square.
const ASPECTS: [f64; 6] = [
    std::f64::consts::SQRT_2,
    279.4 / 215.9,
    355.6 / 215.9,
    4.0,
    53.98 / 85.6,
    1.0,
];

fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>(); // (0, 1]
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
}

/// Square pixels, no skew, principal point at the image centre.
fn camera(focal: f64) -> Intrinsics {
    Intrinsics {
        fx: focal,
        fy: focal,
        skew: 0.0,
        cx: (f64::from(WIDTH) - 1.0) / 2.0,
        cy: (f64::from(HEIGHT) - 1.0) / 2.0,
    }
}

/// ρ_k of a page of the given aspect on the unit circle, in the Sec. 6.2 numbering.
fn page(aspect: f64) -> [Vector2<f64>; 4] {
    let a = 1.0 / aspect.hypot(1.0);
    let b = aspect * a;
    [(a, b), (-a, b), (-a, -b), (a, -b)].map(|(x, y)| Vector2::new(x, y))
}

fn project(
    k: &Matrix3<f64>,
    q: &Rotation3<f64>,
    s: &Vector3<f64>,
    rho: &[Vector2<f64>; 4],
) -> [Vector2<f64>; 4] {
    let g = k * hom::reference_plane(q, s);
    rho.map(|r| hom::project(&g, &r).expect("the page is in front of the camera"))
}

/// A synthetic photograph of a page: the truth and the exact image corners.
#[derive(Debug, Clone, Copy)]
struct Scene {
    k: Intrinsics,
    rotation: Rotation3<f64>,
    translation: Vector3<f64>,
    aspect: f64,
    mu: [Vector2<f64>; 4],
}

impl Scene {
    fn normal(&self) -> Vector3<f64> {
        self.rotation.matrix().column(2).into_owned()
    }
}

/// A page of `aspect` with tilt θ = `tilt` (radians: the angle between its normal and the optical
/// axis), random azimuth φ and in-plane rotation γ, its centre within ±10 % of the frame's centre,
/// at the distance that makes its image span `fill` of the 4000 × 3000 frame in the tighter
/// direction, all corners inside the frame.
fn scene(rng: &mut ChaCha8Rng, k: &Intrinsics, aspect: f64, tilt: f64, fill: f64) -> Scene {
    let rho = page(aspect);
    let (w, h) = (f64::from(WIDTH), f64::from(HEIGHT));
    loop {
        let angles = EulerZyz {
            phi: rng.random_range(-PI..PI),
            theta: tilt,
            gamma: rng.random_range(-PI..PI),
        };
        let q = angles.rotation();
        let aim = Vector2::new(
            w / 2.0 + rng.random_range(-0.1..0.1) * w,
            h / 2.0 + rng.random_range(-0.1..0.1) * h,
        );
        let dir = Vector3::new((aim.x - k.cx) / k.fx, (aim.y - k.cy) / k.fy, 1.0);
        let mut d = 4.0;
        for _ in 0..8 {
            let mu = project(&k.matrix(), &q, &(dir * d), &rho);
            let lo = mu
                .iter()
                .fold(Vector2::repeat(f64::INFINITY), |a, p| a.inf(p));
            let hi = mu
                .iter()
                .fold(Vector2::repeat(f64::NEG_INFINITY), |a, p| a.sup(p));
            d *= ((hi.x - lo.x) / w).max((hi.y - lo.y) / h) / fill;
        }
        let s = dir * d;
        let in_front = rho
            .iter()
            .all(|r| (q * Vector3::new(r.x, r.y, 0.0) + s).z > 0.05 * d);
        if !in_front {
            continue;
        }
        let mu = project(&k.matrix(), &q, &s, &rho);
        let inside = mu
            .iter()
            .all(|p| p.x >= 0.0 && p.x <= w - 1.0 && p.y >= 0.0 && p.y <= h - 1.0);
        if inside {
            return Scene {
                k: *k,
                rotation: q,
                translation: s,
                aspect,
                mu,
            };
        }
    }
}

fn gaussian_noise(rng: &mut ChaCha8Rng, mu: &[Vector2<f64>; 4], sigma: f64) -> [Vector2<f64>; 4] {
    mu.map(|m| m + sigma * Vector2::new(gaussian(rng), gaussian(rng)))
}

fn uniform_noise(rng: &mut ChaCha8Rng, mu: &[Vector2<f64>; 4], half: f64) -> [Vector2<f64>; 4] {
    mu.map(|m| m + Vector2::new(rng.random_range(-half..half), rng.random_range(-half..half)))
}

fn percentile(values: &[f64], p: f64) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * p).round() as usize]
}

fn relative_error(estimate: f64, truth: f64) -> f64 {
    (estimate / truth - 1.0).abs()
}

fn sec6(mu: [Vector2<f64>; 4], k: &Intrinsics) -> Sec6Pose {
    estimate_pose(&PageCorners::new(mu).unwrap(), &k.matrix()).unwrap()
}

/// Checks everything Sec. 6 recovers against the truth of an exact scene.
fn assert_recovers(found: &Sec6Pose, truth: &Scene, tol: f64) {
    let pose = &found.pose;
    assert!(
        relative_error(pose.aspect, truth.aspect) < tol,
        "aspect {} vs {}",
        pose.aspect,
        truth.aspect
    );
    assert!(
        (pose.normal - truth.normal()).norm() < tol,
        "normal {} vs {}",
        pose.normal,
        truth.normal()
    );
    assert!((pose.translation - truth.translation).norm() < tol * truth.translation.norm());
    assert!((pose.rotation.matrix() - truth.rotation.matrix()).norm() < tol);
    assert!((pose.angles.rotation().matrix() - truth.rotation.matrix()).norm() < tol);
    for (rho, expected) in pose.page_corners.iter().zip(page(truth.aspect)) {
        assert!((rho - expected).norm() < tol, "ρ {rho} vs {expected}");
    }
    let g_true = truth.k.matrix() * hom::reference_plane(&truth.rotation, &truth.translation);
    assert!((pose.homography.matrix() - g_true).norm() < tol * g_true.norm());
    assert!(!pose.mirrored_numbering);
    assert!(
        pose.rectangle_rms < 1e-6,
        "rectangle rms {}",
        pose.rectangle_rms
    );
    assert!(found.symmetry_residual < 1e-9);
    assert!(found.orthogonality < 1e-9);
    for xi in found.xi {
        assert!((xi / found.xi[0] - 1.0).abs() < 1e-9);
    }
}

// ---------------------------------------------------------------------------------------------
// Sec. 6 on exact corners

#[test]
fn sec6_recovers_normal_aspect_and_pose_of_exact_corners_to_1e9() {
    let mut rng = rng(1);
    // A general K: non-square pixels, skew, principal point off the centre.
    let k_general = Intrinsics {
        fx: 2900.0,
        fy: 3100.0,
        skew: 4.0,
        cx: 2100.0,
        cy: 1400.0,
    };
    for k in [camera(3000.0), camera(1400.0), camera(9000.0), k_general] {
        for aspect in ASPECTS {
            for _ in 0..40 {
                let tilt = rng.random_range(0.0..60f64.to_radians());
                let fill = rng.random_range(0.3..0.9);
                let truth = scene(&mut rng, &k, aspect, tilt, fill);
                assert_recovers(&sec6(truth.mu, &k), &truth, 1e-9);
            }
        }
    }
}

#[test]
fn sec6_recovers_steep_views_up_to_80_degrees() {
    let mut rng = rng(2);
    let k = camera(3000.0);
    for tilt_deg in [65.0, 70.0, 75.0, 80.0] {
        for aspect in ASPECTS {
            let truth = scene(&mut rng, &k, aspect, f64::to_radians(tilt_deg), 0.6);
            assert_recovers(&sec6(truth.mu, &k), &truth, 1e-8);
        }
    }
}

/// A scene with a rotation given directly (not from random Euler angles).
fn scene_with(
    k: &Intrinsics,
    rotation: Rotation3<f64>,
    translation: Vector3<f64>,
    aspect: f64,
) -> Scene {
    let mu = project(&k.matrix(), &rotation, &translation, &page(aspect));
    Scene {
        k: *k,
        rotation,
        translation,
        aspect,
        mu,
    }
}

#[test]
fn sec6_works_when_the_x_sides_are_parallel_in_the_image() {
    // Tilted about the page's own x-axis: q_1 = (1, 0, 0) exactly, so the sides μ_3–μ_4 and
    // μ_1–μ_2 are exactly parallel in the image and μ_a is an ideal point.
    let k = camera(3000.0);
    for (theta, s) in [
        (0.3, Vector3::new(0.1, -0.2, 3.0)),
        (-0.8, Vector3::new(-0.3, 0.1, 2.5)),
        (1.05, Vector3::new(0.0, 0.0, 2.8)),
    ] {
        for aspect in ASPECTS {
            let truth = scene_with(
                &k,
                Rotation3::from_axis_angle(&Vector3::x_axis(), theta),
                s,
                aspect,
            );
            let found = sec6(truth.mu, &k);
            assert_eq!(found.vanishing_a.z, 0.0, "μ_a is ideal");
            assert!(!hom::is_ideal(&found.vanishing_b, 1e-6));
            assert_recovers(&found, &truth, 1e-9);
        }
    }
}

#[test]
fn sec6_works_when_the_y_sides_are_parallel_in_the_image() {
    let k = camera(3000.0);
    for (theta, s) in [
        (0.4, Vector3::new(0.2, 0.1, 3.0)),
        (-1.0, Vector3::new(-0.1, -0.1, 2.6)),
    ] {
        for aspect in ASPECTS {
            let truth = scene_with(
                &k,
                Rotation3::from_axis_angle(&Vector3::y_axis(), theta),
                s,
                aspect,
            );
            let found = sec6(truth.mu, &k);
            assert_eq!(found.vanishing_b.z, 0.0, "μ_b is ideal");
            assert!(!hom::is_ideal(&found.vanishing_a, 1e-6));
            assert_recovers(&found, &truth, 1e-9);
        }
    }
}

#[test]
fn sec6_works_for_a_page_seen_head_on_with_both_vanishing_points_ideal() {
    let k = camera(3000.0);
    for s in [Vector3::new(0.0, 0.0, 2.0), Vector3::new(0.3, -0.2, 3.5)] {
        for aspect in ASPECTS {
            let truth = scene_with(&k, Rotation3::identity(), s, aspect);
            let found = sec6(truth.mu, &k);
            assert_eq!((found.vanishing_a.z, found.vanishing_b.z), (0.0, 0.0));
            assert_eq!(found.pose.normal, Vector3::z());
            assert_eq!((found.pose.angles.phi, found.pose.angles.theta), (0.0, 0.0));
            assert_recovers(&found, &truth, 1e-9);
        }
    }
}

#[test]
fn sec6_works_head_on_with_an_in_plane_rotation() {
    // Rotated about the optical axis only: both side pairs parallel up to rounding, so μ_a and
    // μ_b are ideal or nearly so; γ carries the whole rotation.
    let k = camera(3000.0);
    for gamma in [0.3, 1.2, -2.5, FRAC_PI_2, PI] {
        let truth = scene_with(
            &k,
            Rotation3::from_axis_angle(&Vector3::z_axis(), gamma),
            Vector3::new(-0.1, 0.2, 3.0),
            ASPECTS[0],
        );
        let found = sec6(truth.mu, &k);
        assert!(hom::is_ideal(&found.vanishing_a, 1e-9) || found.vanishing_a.z == 0.0);
        assert!(hom::is_ideal(&found.vanishing_b, 1e-9) || found.vanishing_b.z == 0.0);
        assert_recovers(&found, &truth, 1e-9);
        let expected = if gamma == PI { PI } else { gamma };
        assert!((found.pose.angles.gamma - expected).abs() < 1e-9);
    }
}

#[test]
fn sec6_recovers_the_pose_of_eq117_through_k_of_eq156() {
    // The paper's corners of Sec. 6.3 are not published; its pose (Eq. 117) projected through K
    // of Eq. 156 (normalized units) to four corners is recovered to 1e-9, for any aspect.
    let k156 = article::matrix(&article::APPB_K);
    let k = Intrinsics::from_matrix(&k156).unwrap();
    let [phi, theta, gamma] = article::SEC63_EULER;
    let angles = EulerZyz { phi, theta, gamma };
    let s = Vector3::from(article::SEC63_TRANSLATION);
    for aspect in [279.4 / 215.9, 1.0, 2.0_f64.sqrt(), 0.5] {
        let truth = scene_with(&k, angles.rotation(), s, aspect);
        let found = estimate_pose(&PageCorners::new(truth.mu).unwrap(), &k156).unwrap();
        assert_recovers(&found, &truth, 1e-9);
        let got = found.pose.angles;
        assert!((got.phi - phi).abs() < 1e-9);
        assert!((got.theta - theta).abs() < 1e-9);
        assert!((got.gamma - gamma).abs() < 1e-9);
        assert!((found.pose.translation - s).norm() < 1e-9);
        // Π = [q_1 q_2 s] agrees with the paper's Eq. 118 to its 4 printed decimals.
        let pi118 = article::matrix(&article::SEC63_PLANE);
        assert!((found.pose.plane - pi118).amax() < 1e-4);
    }
}

proptest! {
    #[test]
    fn sec6_inverts_the_projection_of_any_page_in_front_of_the_camera(
        phi in -PI..PI,
        theta in 0.0..1.2f64,
        gamma in -PI..PI,
        sx in -0.5..0.5f64,
        sy in -0.5..0.5f64,
        sz in 1.5..6.0f64,
        aspect in 0.2..5.0f64,
        focal in 800.0..8000.0f64,
    ) {
        let k = camera(focal);
        let rotation = EulerZyz { phi, theta, gamma }.rotation();
        let truth = scene_with(&k, rotation, Vector3::new(sx, sy, sz), aspect);
        let corners = PageCorners::new(truth.mu);
        prop_assume!(corners.is_ok());
        let found = estimate_pose(&corners.unwrap(), &k.matrix()).unwrap();
        prop_assert!(relative_error(found.pose.aspect, aspect) < 1e-8);
        prop_assert!((found.pose.normal - truth.normal()).norm() < 1e-8);
        prop_assert!((found.pose.rotation.matrix() - rotation.matrix()).norm() < 1e-8);
    }
}

// ---------------------------------------------------------------------------------------------
// Corner numbering

#[test]
fn corners_in_report_order_map_tl_tr_br_bl_to_rho_3_4_1_2() {
    let k = camera(3000.0);
    let mut rng = rng(3);
    // A card in landscape: wider than tall, aspect < 1.
    let truth = scene(&mut rng, &k, 53.98 / 85.6, 0.5, 0.7);
    let [m1, m2, m3, m4] = truth.mu;
    let corners = PageCorners::from_report_order([m3, m4, m1, m2]).unwrap();
    assert_eq!(*corners.sec6(), truth.mu);
    let pose = estimate_pose(&corners, &k.matrix()).unwrap().pose;
    assert!(relative_error(pose.aspect, 53.98 / 85.6) < 1e-9);
    let [tl, tr, br, bl] = pose.page_corners_report_order();
    // In the page frame ρ_x is to the right and ρ_y down: TL has both negative.
    assert!(tl.x < 0.0 && tl.y < 0.0 && tr.x > 0.0 && tr.y < 0.0);
    assert!(br.x > 0.0 && br.y > 0.0 && bl.x < 0.0 && bl.y > 0.0);
}

#[test]
fn corners_numbered_the_other_way_round_give_the_same_pose_with_mirrored_labels() {
    let k = camera(3000.0);
    let mut rng = rng(4);
    for aspect in ASPECTS {
        let truth = scene(&mut rng, &k, aspect, 0.7, 0.7);
        let [m1, m2, m3, m4] = truth.mu;
        // The mirror numbering: ρ'_1 = ρ_2, ρ'_2 = ρ_1, ρ'_3 = ρ_4, ρ'_4 = ρ_3 (Eq. 91 still holds).
        let found = sec6([m2, m1, m4, m3], &k);
        let pose = &found.pose;
        assert!(pose.mirrored_numbering);
        assert!(relative_error(pose.aspect, aspect) < 1e-9);
        assert!((pose.normal - truth.normal()).norm() < 1e-9);
        let g_true = k.matrix() * hom::reference_plane(&truth.rotation, &truth.translation);
        assert!((pose.homography.matrix() - g_true).norm() < 1e-9 * g_true.norm());
        let rho = page(aspect);
        for (got, expected) in pose
            .page_corners
            .iter()
            .zip([rho[1], rho[0], rho[3], rho[2]])
        {
            assert!((got - expected).norm() < 1e-9);
        }
        let refined = refine_pose(
            &PageCorners::new([m2, m1, m4, m3]).unwrap(),
            &k.matrix(),
            pose,
            &RefineOptions::default(),
        )
        .unwrap();
        assert!(refined.pose.mirrored_numbering);
        assert!(relative_error(refined.pose.aspect, aspect) < 1e-9);
    }
}

// ---------------------------------------------------------------------------------------------
// Errors

#[test]
fn invalid_corners_are_refused_with_the_reason() {
    let v = Vector2::new;
    let good = [
        v(900.0, 700.0),
        v(120.0, 680.0),
        v(200.0, 90.0),
        v(850.0, 60.0),
    ];
    let mut bad = good;
    bad[2].y = f64::NAN;
    assert_eq!(
        PageCorners::new(bad),
        Err(RectifyError::NonFiniteCorner { index: 3 })
    );
    bad[2].y = f64::INFINITY;
    assert_eq!(
        PageCorners::new(bad),
        Err(RectifyError::NonFiniteCorner { index: 3 })
    );
    // μ_4 on the line μ_1 μ_3
    let mut collinear = good;
    collinear[3] = good[0] + (good[2] - good[0]) * 0.4;
    assert_eq!(
        PageCorners::new(collinear),
        Err(RectifyError::CollinearCorners { corners: [1, 3, 4] })
    );
    // two corners coincide
    let mut repeated = good;
    repeated[1] = good[0];
    assert!(matches!(
        PageCorners::new(repeated),
        Err(RectifyError::CollinearCorners { .. })
    ));
    // concave: μ_4 pushed inside the triangle μ_1 μ_2 μ_3
    let mut concave = good;
    concave[3] = v(500.0, 450.0);
    assert_eq!(PageCorners::new(concave), Err(RectifyError::NotConvex));
    // self-crossing: two corners swapped
    assert_eq!(
        PageCorners::new([good[0], good[2], good[1], good[3]]),
        Err(RectifyError::NotConvex)
    );
    assert!(PageCorners::new(good).is_ok());
}

#[test]
fn a_singular_or_malformed_k_is_refused() {
    let v = Vector2::new;
    let corners = PageCorners::new([
        v(900.0, 700.0),
        v(120.0, 680.0),
        v(200.0, 90.0),
        v(850.0, 60.0),
    ])
    .unwrap();
    let singular = Matrix3::new(0.0, 0.0, 500.0, 0.0, 1000.0, 400.0, 0.0, 0.0, 1.0);
    assert_eq!(
        estimate_pose(&corners, &singular).unwrap_err(),
        RectifyError::Camera(CameraError::SingularIntrinsics)
    );
    let lower = Matrix3::new(1000.0, 0.0, 500.0, 0.0, 1000.0, 400.0, 0.5, 0.0, 1.0);
    assert!(matches!(
        estimate_pose(&corners, &lower),
        Err(RectifyError::Camera(CameraError::NotUpperTriangular { .. }))
    ));
    let nan = Matrix3::new(f64::NAN, 0.0, 500.0, 0.0, 1000.0, 400.0, 0.0, 0.0, 1.0);
    assert!(matches!(
        estimate_pose(&corners, &nan),
        Err(RectifyError::Camera(CameraError::NonFinite { .. }))
    ));
}

#[test]
fn a_page_seen_edge_on_is_refused() {
    // Tilted to 90° − 1e-6 about its x-axis with its centre on the optical axis' plane y = 0, so
    // the pinhole is 3e-6 from the page's plane: the image is a sliver (not collinear to the 1e-9
    // test), and every corner ray grazes the plane.
    let k = camera(3000.0);
    let rotation = Rotation3::from_axis_angle(&Vector3::x_axis(), FRAC_PI_2 - 1e-6);
    let truth = scene_with(&k, rotation, Vector3::new(0.1, 0.0, 3.0), 1.0);
    let corners = PageCorners::new(truth.mu).unwrap();
    assert!(matches!(
        estimate_pose(&corners, &k.matrix()),
        Err(RectifyError::EdgeOn { elevation }) if elevation < 1e-4
    ));
}

// ---------------------------------------------------------------------------------------------
// The second, independent estimate: decomposing the DLT homography of the unit square

/// Aspect (height / width) and normal from the DLT homography H of the unit square
/// (0,0) (1,0) (1,1) (0,1) → TL, TR, BR, BL: H ∝ K [W r_1  H r_2  t] with r_1 along TL→TR (the
/// width W) and r_2 along TL→BL (the height H), so aspect = ‖K^-1 h_2‖ / ‖K^-1 h_1‖ and the normal
/// is r_1 × r_2 ∝ (K^-1 h_1) × (K^-1 h_2) (the overall sign of H cancels in the product).
fn dlt_pose(corners: &PageCorners, k: &Intrinsics) -> (f64, Vector3<f64>) {
    let square = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)].map(|(x, y)| Vector2::new(x, y));
    let h = dlt_normalized(&square, &corners.report_order()).unwrap();
    let k_inv = k.inverse_matrix().unwrap();
    let h1 = k_inv * h.column(0);
    let h2 = k_inv * h.column(1);
    (h2.norm() / h1.norm(), h1.cross(&h2).normalize())
}

#[test]
fn dlt_decomposition_agrees_with_sec6_on_exact_corners() {
    let mut rng = rng(5);
    let k = camera(3000.0);
    for aspect in ASPECTS {
        for _ in 0..20 {
            let tilt = rng.random_range(0.0..60f64.to_radians());
            let truth = scene(&mut rng, &k, aspect, tilt, 0.7);
            let corners = PageCorners::new(truth.mu).unwrap();
            let found = estimate_pose(&corners, &k.matrix()).unwrap().pose;
            let (dlt_aspect, dlt_normal) = dlt_pose(&corners, &k);
            assert!(relative_error(dlt_aspect, found.aspect) < 1e-9);
            assert!((dlt_normal - found.normal).norm() < 1e-9);
        }
    }
}

#[test]
fn dlt_decomposition_agrees_with_sec6_within_the_noise() {
    // With σ = 0.5 px the two estimates differ by less than their own error spread.
    let mut rng = rng(6);
    let k = camera(3000.0);
    let (mut diff, mut err) = (Vec::new(), Vec::new());
    let mut angle = Vec::new();
    for _ in 0..1000 {
        let tilt = rng.random_range(0.0..60f64.to_radians());
        let truth = scene(&mut rng, &k, ASPECTS[0], tilt, 0.8);
        let corners = PageCorners::new(gaussian_noise(&mut rng, &truth.mu, 0.5)).unwrap();
        let found = estimate_pose(&corners, &k.matrix()).unwrap().pose;
        let (dlt_aspect, dlt_normal) = dlt_pose(&corners, &k);
        diff.push(relative_error(dlt_aspect, found.aspect));
        err.push(relative_error(found.aspect, truth.aspect));
        angle.push(dlt_normal.angle(&found.normal));
    }
    assert!(percentile(&diff, 0.5) < percentile(&err, 0.5));
    assert!(percentile(&angle, 0.95) < 0.5f64.to_radians());
}

// ---------------------------------------------------------------------------------------------
// The refinement

#[test]
fn refinement_keeps_exact_corners_exact() {
    let mut rng = rng(7);
    let k = camera(3000.0);
    for aspect in ASPECTS {
        for _ in 0..10 {
            let tilt = rng.random_range(0.0..60f64.to_radians());
            let truth = scene(&mut rng, &k, aspect, tilt, 0.7);
            let corners = PageCorners::new(truth.mu).unwrap();
            let seed = estimate_pose(&corners, &k.matrix()).unwrap();
            let refined =
                refine_pose(&corners, &k.matrix(), &seed.pose, &RefineOptions::default()).unwrap();
            assert!(refined.converged);
            let pose = refined.pose;
            assert!(relative_error(pose.aspect, aspect) < 1e-9);
            assert!((pose.normal - truth.normal()).norm() < 1e-9);
            assert!(
                (pose.translation - truth.translation).norm() < 1e-9 * truth.translation.norm()
            );
            assert!(pose.rectangle_rms < 1e-6);
        }
    }
}

#[test]
fn refinement_lowers_the_corner_misfit_and_makes_the_axes_perpendicular() {
    let mut rng = rng(8);
    let k = camera(3000.0);
    let mut normal_sec6 = Vec::new();
    let mut normal_refined = Vec::new();
    for _ in 0..500 {
        let tilt = rng.random_range(10f64.to_radians()..60f64.to_radians());
        let truth = scene(&mut rng, &k, ASPECTS[1], tilt, 0.8);
        let corners = PageCorners::new(gaussian_noise(&mut rng, &truth.mu, 0.5)).unwrap();
        let seed = estimate_pose(&corners, &k.matrix()).unwrap();
        let refined =
            refine_pose(&corners, &k.matrix(), &seed.pose, &RefineOptions::default()).unwrap();
        assert!(refined.converged);
        assert!(refined.pose.rectangle_rms <= seed.pose.rectangle_rms + 1e-12);
        assert_eq!(refined.initial_rms, seed.pose.rectangle_rms);
        normal_sec6.push(seed.pose.normal.angle(&truth.normal()));
        normal_refined.push(refined.pose.normal.angle(&truth.normal()));
    }
    // The least-squares pose has the smaller normal error.
    assert!(percentile(&normal_refined, 0.5) < percentile(&normal_sec6, 0.5));
}

// ---------------------------------------------------------------------------------------------
// Aspect error against corner noise

/// The aspect error (relative) of Sec. 6 and of the refinement, and the normal error (radians),
/// over `trials` A4 pages at `tilt`, with the noise `add` applied to exact corners.
struct Trials {
    sec6: Vec<f64>,
    refined: Vec<f64>,
    normal_sec6: Vec<f64>,
    normal_refined: Vec<f64>,
    /// The length (pixels) of the page's shorter side in the image, mean of its two sides.
    short_side_px: Vec<f64>,
}

fn trials(
    seed: u64,
    trials: usize,
    tilt: f64,
    fill: f64,
    mut add: impl FnMut(&mut ChaCha8Rng, &[Vector2<f64>; 4]) -> [Vector2<f64>; 4],
) -> Trials {
    let mut rng = rng(seed);
    let k = camera(3000.0);
    let mut out = Trials {
        sec6: Vec::new(),
        refined: Vec::new(),
        normal_sec6: Vec::new(),
        normal_refined: Vec::new(),
        short_side_px: Vec::new(),
    };
    for _ in 0..trials {
        let truth = scene(&mut rng, &k, ASPECTS[0], tilt, fill);
        let corners = PageCorners::new(add(&mut rng, &truth.mu)).unwrap();
        let seed = estimate_pose(&corners, &k.matrix()).unwrap();
        let refined =
            refine_pose(&corners, &k.matrix(), &seed.pose, &RefineOptions::default()).unwrap();
        out.sec6
            .push(relative_error(seed.pose.aspect, truth.aspect));
        out.refined
            .push(relative_error(refined.pose.aspect, truth.aspect));
        out.normal_sec6
            .push(seed.pose.normal.angle(&truth.normal()));
        out.normal_refined
            .push(refined.pose.normal.angle(&truth.normal()));
        let [m1, m2, m3, m4] = truth.mu;
        let width = ((m1 - m2).norm() + (m4 - m3).norm()) / 2.0;
        let height = ((m1 - m4).norm() + (m2 - m3).norm()) / 2.0;
        out.short_side_px.push(width.min(height));
    }
    out
}

const TILTS_DEG: [f64; 7] = [0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0];

#[test]
fn report_aspect_error_vs_gaussian_noise_and_tilt() {
    // A4 pages filling 80 % of a 4000 × 3000 frame, f = 3000 px, Gaussian corner noise.
    println!("aspect error |â/a − 1| (%), median / p95 over 1000 pages, fill 0.8, f = 3000 px");
    println!(
        "{:>6} {:>8} {:>17} {:>17} {:>26} {:>12}",
        "tilt°", "σ px", "Sec. 6", "refined", "normal err p95 (°) 6 / ref", "short side"
    );
    let mut p95_by_sigma = Vec::new();
    for sigma in [0.1, 0.25, 0.5, 1.0] {
        let mut at_60 = (0.0, 0.0);
        for tilt in TILTS_DEG {
            let t = trials(100, 1000, tilt.to_radians(), 0.8, |rng, mu| {
                gaussian_noise(rng, mu, sigma)
            });
            println!(
                "{tilt:>6} {sigma:>8} {:>8.4} /{:>7.4} {:>8.4} /{:>7.4} {:>15.4} / {:.4} {:>9.0} px",
                100.0 * percentile(&t.sec6, 0.5),
                100.0 * percentile(&t.sec6, 0.95),
                100.0 * percentile(&t.refined, 0.5),
                100.0 * percentile(&t.refined, 0.95),
                percentile(&t.normal_sec6, 0.95).to_degrees(),
                percentile(&t.normal_refined, 0.95).to_degrees(),
                percentile(&t.short_side_px, 0.5),
            );
            // The least-squares optimum is no better for the aspect than Sec. 6: the error is
            // the information four corners carry, not a weakness of the method.
            let (p6, pr) = (percentile(&t.sec6, 0.95), percentile(&t.refined, 0.95));
            assert!(
                (pr / p6 - 1.0).abs() < 0.05,
                "tilt {tilt}, σ {sigma}: {p6} vs {pr}"
            );
            at_60 = (p6, pr);
        }
        p95_by_sigma.push((sigma, at_60.0));
    }
    // The error grows in proportion to the noise.
    for pair in p95_by_sigma.windows(2) {
        let ((s0, e0), (s1, e1)) = (pair[0], pair[1]);
        assert!(
            ((e1 / e0) / (s1 / s0) - 1.0).abs() < 0.1,
            "{e0} at σ {s0}, {e1} at σ {s1}"
        );
    }
}

#[test]
fn aspect_p95_is_within_0_1_percent_up_to_60_degrees_at_quarter_pixel_noise() {
    for tilt in TILTS_DEG {
        let t = trials(101, 1000, tilt.to_radians(), 0.8, |rng, mu| {
            gaussian_noise(rng, mu, 0.25)
        });
        assert!(
            percentile(&t.sec6, 0.95) <= 1e-3,
            "tilt {tilt}: Sec. 6 p95 {}",
            percentile(&t.sec6, 0.95)
        );
        assert!(
            percentile(&t.refined, 0.95) <= 1e-3,
            "tilt {tilt}: refined p95 {}",
            percentile(&t.refined, 0.95)
        );
    }
}

#[test]
fn report_aspect_error_with_uniform_half_pixel_noise() {
    // Corners within ±0.5 px (uniform, σ = 0.29 px): the median is within 0.1 % at every tilt up to
    // 60°, the p95 within 0.12 %.
    println!("aspect error (%), corners ±0.5 px uniform, fill 0.8, f = 3000 px, 2000 pages");
    for tilt in TILTS_DEG {
        let t = trials(102, 2000, tilt.to_radians(), 0.8, |rng, mu| {
            uniform_noise(rng, mu, 0.5)
        });
        let (m6, p6) = (percentile(&t.sec6, 0.5), percentile(&t.sec6, 0.95));
        let (mr, pr) = (percentile(&t.refined, 0.5), percentile(&t.refined, 0.95));
        println!(
            "tilt {tilt:>4}°: Sec. 6 median {:.4} p95 {:.4}; refined median {:.4} p95 {:.4}",
            100.0 * m6,
            100.0 * p6,
            100.0 * mr,
            100.0 * pr
        );
        assert!(m6 <= 1e-3 && mr <= 1e-3);
        assert!(p6 <= 1.2e-3 && pr <= 1.2e-3);
    }
}

#[test]
fn at_half_pixel_gaussian_noise_and_60_degrees_the_p95_exceeds_0_1_percent_for_both_estimators() {
    // The requirement "±0.5 px → ≤ 0.1 % at 60°" read as Gaussian σ = 0.5 px in the p95 is not met by
    // four corners on a page filling 80 % of a 12 Mpx frame — by Sec. 6 nor by the least-squares
    // pose. This test pins that finding (it fails if the error were to drop below 0.1 %).
    let t = trials(103, 2000, 60f64.to_radians(), 0.8, |rng, mu| {
        gaussian_noise(rng, mu, 0.5)
    });
    let (p6, pr) = (percentile(&t.sec6, 0.95), percentile(&t.refined, 0.95));
    assert!(
        p6 > 1e-3 && pr > 1e-3 && p6 < 2.5e-3 && pr < 2.5e-3,
        "{p6} {pr}"
    );
    assert!(percentile(&t.sec6, 0.5) < 1e-3);
}

// ---------------------------------------------------------------------------------------------
// The focal length from the page

#[test]
fn focal_from_page_is_exact_for_exact_corners() {
    let mut rng = rng(20);
    for _ in 0..200 {
        let focal = rng.random_range(0.4..2.5) * f64::from(WIDTH);
        let k = camera(focal);
        let aspect = ASPECTS[rng.random_range(0..ASPECTS.len())];
        let tilt = rng.random_range(20f64.to_radians()..60f64.to_radians());
        let truth = scene(&mut rng, &k, aspect, tilt, 0.7);
        let corners = PageCorners::new(truth.mu).unwrap();
        match focal_from_page(&corners, WIDTH, HEIGHT, &FocalOptions::default()) {
            Ok(f) => {
                assert!(
                    relative_error(f.focal, focal) < 1e-9,
                    "{} vs {focal}",
                    f.focal
                );
                assert_eq!(f.principal_point, Vector2::new(k.cx, k.cy));
            }
            // a tilt about (nearly) one of the page's axes leaves f unobservable
            Err(FocalRejection::Unobservable { .. }) => {}
            Err(other) => panic!("{other}"),
        }
    }
}

#[test]
fn focal_from_page_refuses_parallel_sides_frontal_views_and_implausible_f() {
    let k = camera(3000.0);
    // Tilted about the page's x-axis: μ_a ideal, f does not enter the constraint.
    let tilted = scene_with(
        &k,
        Rotation3::from_axis_angle(&Vector3::x_axis(), 0.9),
        Vector3::new(0.0, 0.1, 3.0),
        1.3,
    );
    let corners = PageCorners::new(tilted.mu).unwrap();
    assert_eq!(
        focal_from_page(&corners, WIDTH, HEIGHT, &FocalOptions::default()),
        Err(FocalRejection::IdealVanishingPoint)
    );
    // Nearly so: the same with a tiny in-plane turn.
    let near = scene_with(
        &k,
        Rotation3::from_axis_angle(&Vector3::x_axis(), 0.9)
            * Rotation3::from_axis_angle(&Vector3::z_axis(), 1e-4),
        Vector3::new(0.0, 0.1, 3.0),
        1.3,
    );
    let corners = PageCorners::new(near.mu).unwrap();
    assert!(matches!(
        focal_from_page(&corners, WIDTH, HEIGHT, &FocalOptions::default()),
        Err(FocalRejection::Unobservable { .. })
    ));
    // A nearly frontal view.
    let frontal = scene_with(
        &k,
        EulerZyz {
            phi: 0.7,
            theta: 0.01,
            gamma: 0.4,
        }
        .rotation(),
        Vector3::new(0.0, 0.0, 3.0),
        1.3,
    );
    let corners = PageCorners::new(frontal.mu).unwrap();
    assert!(matches!(
        focal_from_page(&corners, WIDTH, HEIGHT, &FocalOptions::default()),
        Err(FocalRejection::Unobservable { .. })
    ));
    // f = 0.2 × the long side: outside 0.3–3×.
    let wide = camera(800.0);
    let truth = scene_with(
        &wide,
        EulerZyz {
            phi: 0.7,
            theta: 0.8,
            gamma: 0.4,
        }
        .rotation(),
        Vector3::new(0.0, 0.0, 1.5),
        1.3,
    );
    let corners = PageCorners::new(truth.mu).unwrap();
    assert!(matches!(
        focal_from_page(&corners, WIDTH, HEIGHT, &FocalOptions::default()),
        Err(FocalRejection::OutOfRange { focal, min, max }) if (focal - 800.0).abs() < 1e-6 && min == 1200.0 && max == 12000.0
    ));
    // Vanishing points on the same side of the centre: (v_a − c)·(v_b − c) > 0, f² < 0.
    let c = Vector2::new(k.cx, k.cy);
    let (va, vb) = (
        c + Vector2::new(3000.0, 0.0),
        c + Vector2::new(2000.0, 3500.0),
    );
    let o = c + Vector2::new(-600.0, -500.0);
    let (p, q) = (o + (va - o) * 0.3, o + (vb - o) * 0.3);
    let far = hom::intersection(&hom::line_through(&p, &vb), &hom::line_through(&q, &va)).unwrap();
    let corners = PageCorners::new([o, p, far, q]).unwrap();
    assert!(matches!(
        focal_from_page(&corners, WIDTH, HEIGHT, &FocalOptions::default()),
        Err(FocalRejection::NotPositive { f_squared }) if f_squared < 0.0
    ));
    assert_eq!(
        focal_constraint(&corners, 0, HEIGHT),
        Err(FocalRejection::InvalidImageSize {
            width: 0,
            height: HEIGHT
        })
    );
}

#[test]
fn focal_sigma_predicts_the_spread_of_the_estimates() {
    // (f̂ − f) / (σ_rel f σ_px) is close to a standard normal: its RMS is near 1.
    let k = camera(3000.0);
    for tilt_deg in [25.0, 45.0, 60.0] {
        let mut rng = rng(21);
        let mut z = Vec::new();
        for _ in 0..2000 {
            let truth = scene(&mut rng, &k, ASPECTS[0], f64::to_radians(tilt_deg), 0.8);
            let corners = PageCorners::new(gaussian_noise(&mut rng, &truth.mu, 0.5)).unwrap();
            let c = focal_constraint(&corners, WIDTH, HEIGHT).unwrap();
            if c.relative_sigma() < 0.02 {
                z.push((c.f_squared.sqrt() - 3000.0) / (3000.0 * c.relative_sigma() * 0.5));
            }
        }
        let median_abs = percentile(&z.iter().map(|v| v.abs()).collect::<Vec<_>>(), 0.5);
        assert!(z.len() > 1000);
        assert!(
            (median_abs / 0.6745 - 1.0).abs() < 0.1,
            "tilt {tilt_deg}: median |z| {median_abs}"
        );
    }
}

#[test]
fn report_focal_from_page_vs_tilt() {
    println!("f from one page (f = 3000 px, A4, fill 0.8, σ = 0.5 px, 2000 pages per tilt)");
    let k = camera(3000.0);
    for tilt_deg in [5.0, 10.0, 20.0, 30.0, 45.0, 60.0] {
        let mut rng = rng(22);
        let (mut accepted, mut err, mut aspect) = (0, Vec::new(), Vec::new());
        for _ in 0..2000 {
            let truth = scene(&mut rng, &k, ASPECTS[0], f64::to_radians(tilt_deg), 0.8);
            let corners = PageCorners::new(gaussian_noise(&mut rng, &truth.mu, 0.5)).unwrap();
            if let Ok(f) = focal_from_page(&corners, WIDTH, HEIGHT, &FocalOptions::default()) {
                accepted += 1;
                err.push(relative_error(f.focal, 3000.0));
                let pose = estimate_pose(&corners, &camera(f.focal).matrix())
                    .unwrap()
                    .pose;
                aspect.push(relative_error(pose.aspect, truth.aspect));
            }
        }
        if err.is_empty() {
            println!("tilt {tilt_deg:>4}°: accepted 0 / 2000");
            continue;
        }
        println!(
            "tilt {tilt_deg:>4}°: accepted {accepted:>4} / 2000; |f̂/f − 1| median {:.3} % p90 {:.3} %; aspect error with f̂ median {:.3} % p90 {:.3} %",
            100.0 * percentile(&err, 0.5),
            100.0 * percentile(&err, 0.9),
            100.0 * percentile(&aspect, 0.5),
            100.0 * percentile(&aspect, 0.9)
        );
        if tilt_deg >= 20.0 {
            assert!(percentile(&err, 0.5) < 5e-3);
            assert!(percentile(&aspect, 0.5) < 1.5e-3);
        }
    }
}

#[test]
fn focal_guard_limit_trades_rejections_for_aspect() {
    // Tilt uniform in 0–60°, σ = 0.5 px; a rejected page falls back to an f 15 % off (a prior).
    // A strict limit sends many pages to the poor fallback; the default 0.1 gives the better aspect.
    let k = camera(3000.0);
    let p90 = |limit: f64| {
        let mut rng = rng(23);
        let mut e = Vec::new();
        for _ in 0..3000 {
            let tilt = rng.random_range(0.0..60f64.to_radians());
            let truth = scene(&mut rng, &k, ASPECTS[0], tilt, 0.8);
            let corners = PageCorners::new(gaussian_noise(&mut rng, &truth.mu, 0.5)).unwrap();
            let options = FocalOptions {
                max_relative_sigma: limit,
                ..FocalOptions::default()
            };
            let f = focal_from_page(&corners, WIDTH, HEIGHT, &options).map_or(3450.0, |f| f.focal);
            let pose = estimate_pose(&corners, &camera(f).matrix()).unwrap().pose;
            e.push(relative_error(pose.aspect, truth.aspect));
        }
        percentile(&e, 0.9)
    };
    let (strict, default) = (p90(0.01), p90(FocalOptions::default().max_relative_sigma));
    println!(
        "aspect p90 with fallback: limit 0.01 → {:.3} %, default → {:.3} %",
        100.0 * strict,
        100.0 * default
    );
    assert!(default < 0.5 * strict);
    assert!(default < 5e-3);
}

#[test]
fn focal_prior_is_26mm_equivalent_by_the_diagonal() {
    assert!((focal_prior(4000, 3000) - 3004.6).abs() < 0.1);
    assert!((focal_prior(3000, 4000) - focal_prior(4000, 3000)).abs() < 1e-9);
}

// ---------------------------------------------------------------------------------------------
// One focal length for many pages from one camera

/// A batch of `n` pages (tilt uniform in 0–60°, random aspects) photographed by a camera of focal
/// length `focal`, with Gaussian corner noise σ.
fn batch(rng: &mut ChaCha8Rng, focal: f64, n: usize, sigma: f64) -> Vec<(Scene, PageCorners)> {
    let k = camera(focal);
    (0..n)
        .map(|_| {
            let aspect = ASPECTS[rng.random_range(0..ASPECTS.len())];
            let tilt = rng.random_range(0.0..60f64.to_radians());
            let fill = rng.random_range(0.5..0.9);
            let truth = scene(rng, &k, aspect, tilt, fill);
            let corners = PageCorners::new(gaussian_noise(rng, &truth.mu, sigma)).unwrap();
            (truth, corners)
        })
        .collect()
}

fn constraints(pages: &[(Scene, PageCorners)]) -> Vec<FocalConstraint> {
    pages
        .iter()
        .filter_map(|(_, c)| focal_constraint(c, WIDTH, HEIGHT).ok())
        .collect()
}

#[test]
fn report_joint_focal_beats_per_page_estimates_on_noisy_batches() {
    let mut rng = rng(30);
    let (mut joint_err, mut page_err) = (Vec::new(), Vec::new());
    let (mut joint_aspect, mut page_aspect) = (Vec::new(), Vec::new());
    for _ in 0..200 {
        let focal = rng.random_range(0.6..1.5) * f64::from(WIDTH);
        let pages = batch(&mut rng, focal, 10, 1.0);
        let joint = focal_from_pages(&constraints(&pages), &JointFocalOptions::default()).unwrap();
        joint_err.push(relative_error(joint.focal, focal));
        for (truth, corners) in &pages {
            // per page: its own f if accepted, else the prior
            let f = focal_from_page(corners, WIDTH, HEIGHT, &FocalOptions::default())
                .map_or(focal_prior(WIDTH, HEIGHT), |f| f.focal);
            if let Ok(own) = focal_from_page(corners, WIDTH, HEIGHT, &FocalOptions::default()) {
                page_err.push(relative_error(own.focal, focal));
            }
            let pose = |f: f64| estimate_pose(corners, &camera(f).matrix()).unwrap().pose;
            page_aspect.push(relative_error(pose(f).aspect, truth.aspect));
            joint_aspect.push(relative_error(pose(joint.focal).aspect, truth.aspect));
        }
    }
    println!(
        "σ = 1 px, batches of 10: |f̂/f − 1| joint median {:.3} % p90 {:.3} %; per page (accepted) median {:.3} % p90 {:.3} %",
        100.0 * percentile(&joint_err, 0.5),
        100.0 * percentile(&joint_err, 0.9),
        100.0 * percentile(&page_err, 0.5),
        100.0 * percentile(&page_err, 0.9)
    );
    println!(
        "aspect error with the joint f median {:.3} % p90 {:.3} %; with per-page f (else prior) median {:.3} % p90 {:.3} %",
        100.0 * percentile(&joint_aspect, 0.5),
        100.0 * percentile(&joint_aspect, 0.9),
        100.0 * percentile(&page_aspect, 0.5),
        100.0 * percentile(&page_aspect, 0.9)
    );
    assert!(percentile(&joint_err, 0.5) < 0.5 * percentile(&page_err, 0.5));
    assert!(percentile(&joint_err, 0.9) < 0.5 * percentile(&page_err, 0.9));
    assert!(percentile(&joint_aspect, 0.9) < percentile(&page_aspect, 0.9));
}

#[test]
fn joint_focal_is_not_spoiled_by_bad_pages() {
    // Batches of 10 pages (σ = 0.5 px) of which two are bad: one with a corner 80 px off, one
    // photographed by a camera of twice the focal length (for f, a non-rectangle). The joint f
    // stays within 1 %; a plain inverse-variance mean of the f² estimates does not.
    let mut rng = rng(31);
    let (mut joint_err, mut plain_err) = (Vec::new(), Vec::new());
    for _ in 0..100 {
        let focal = rng.random_range(0.6..1.5) * f64::from(WIDTH);
        let mut pages = batch(&mut rng, focal, 10, 0.5);
        let mut mu = pages[0].0.mu;
        mu[2] += Vector2::new(80.0, -60.0);
        pages[0].1 = PageCorners::new(mu).unwrap();
        let other = scene(&mut rng, &camera(2.0 * focal), 1.3, 50f64.to_radians(), 0.7);
        pages[1].1 = PageCorners::new(other.mu).unwrap();
        let cs: Vec<FocalConstraint> = pages
            .iter()
            .map(|(_, c)| focal_constraint(c, WIDTH, HEIGHT).unwrap())
            .collect();
        let joint = focal_from_pages(&cs, &JointFocalOptions::default()).unwrap();
        assert!(
            relative_error(joint.focal, focal) < 0.01,
            "{} vs {focal}",
            joint.focal
        );
        joint_err.push(relative_error(joint.focal, focal));
        let (sw, swu) = cs.iter().fold((0.0, 0.0), |(sw, swu), c| {
            let w = 1.0 / (c.f_squared_sigma * c.f_squared_sigma);
            (sw + w, swu + w * c.f_squared)
        });
        plain_err.push(relative_error((swu / sw).max(0.0).sqrt(), focal));
    }
    println!(
        "with 2 bad pages in 10: joint median {:.3} % p90 {:.3} %; plain mean median {:.3} % p90 {:.3} %",
        100.0 * percentile(&joint_err, 0.5),
        100.0 * percentile(&joint_err, 0.9),
        100.0 * percentile(&plain_err, 0.5),
        100.0 * percentile(&plain_err, 0.9)
    );
    assert!(percentile(&plain_err, 0.5) > 3.0 * percentile(&joint_err, 0.5));
}

#[test]
fn joint_focal_refuses_an_empty_batch() {
    assert_eq!(
        focal_from_pages(&[], &JointFocalOptions::default()),
        Err(FocalRejection::NoPages)
    );
    let negative = FocalConstraint {
        f_squared: -1e6,
        f_squared_sigma: 1e5,
        long_side: 4000.0,
    };
    assert_eq!(
        focal_from_pages(&[negative], &JointFocalOptions::default()),
        Err(FocalRejection::NoPages)
    );
}

// ---------------------------------------------------------------------------------------------
// Paper sizes

#[test]
fn snap_picks_the_paper_within_two_percent_in_either_orientation() {
    let tol = DEFAULT_SNAP_TOLERANCE;
    for (paper, (short, long)) in [
        (Paper::A4, (210.0, 297.0)),
        (Paper::Letter, (215.9, 279.4)),
        (Paper::Legal, (215.9, 355.6)),
        (Paper::Tabloid, (279.4, 431.8)),
        (Paper::IdCard, (53.98, 85.6)),
        (Paper::BusinessCard, (50.8, 88.9)),
    ] {
        let exact = long / short;
        for factor in [0.99, 1.0, 1.008] {
            let measured = exact * factor;
            let fit = snap(measured, tol).unwrap();
            assert_eq!(fit.paper, paper, "{measured}");
            assert_eq!((fit.width_mm, fit.height_mm), (short, long));
            assert_eq!(fit.measured_aspect, measured);
            assert!((fit.aspect - exact).abs() < 1e-12);
            let landscape = snap(1.0 / measured, tol).unwrap();
            assert_eq!(landscape.paper, paper);
            assert_eq!((landscape.width_mm, landscape.height_mm), (long, short));
        }
    }
}

#[test]
fn snap_leaves_aspects_between_sizes_alone_and_calls_long_strips_receipts() {
    let tol = DEFAULT_SNAP_TOLERANCE;
    for between in [1.0, 1.2, 1.35, 1.47, 1.9, 2.2] {
        assert_eq!(snap(between, tol), None, "{between}");
    }
    assert_eq!(snap(2.0_f64.sqrt() * 1.025, tol), None); // 2.5 % off A4
    let receipt = snap(4.2, tol).unwrap();
    assert_eq!(receipt.paper, Paper::Receipt);
    assert_eq!(receipt.aspect, 4.2);
    assert_eq!((receipt.width_mm, receipt.height_mm), (80.0, 80.0 * 4.2));
    let sideways = snap(1.0 / 3.0, tol).unwrap();
    assert_eq!((sideways.width_mm, sideways.height_mm), (240.0, 80.0));
    assert_eq!(snap(f64::NAN, tol), None);
    assert_eq!(snap(-1.4, tol), None);
}

#[test]
fn where_two_windows_overlap_the_nearer_paper_wins() {
    // Tabloid 1.5455 and the ID-1 card 1.5858 are 2.6 % apart: both fit 1.560 and 1.572.
    let tol = DEFAULT_SNAP_TOLERANCE;
    assert!(Paper::Tabloid.fit(1.560, tol).is_some() && Paper::IdCard.fit(1.560, tol).is_some());
    assert_eq!(snap(1.560, tol).unwrap().paper, Paper::Tabloid);
    assert_eq!(snap(1.572, tol).unwrap().paper, Paper::IdCard);
}

#[test]
fn a5_is_never_guessed_but_fits_when_asked() {
    let a5 = 210.0 / 148.0;
    assert_eq!(snap(a5, DEFAULT_SNAP_TOLERANCE).unwrap().paper, Paper::A4);
    let fit = Paper::A5.fit(a5, DEFAULT_SNAP_TOLERANCE).unwrap();
    assert_eq!((fit.width_mm, fit.height_mm), (148.0, 210.0));
    let small = Paper::Receipt58.fit(2.0, DEFAULT_SNAP_TOLERANCE).unwrap();
    assert_eq!((small.width_mm, small.height_mm), (58.0, 116.0));
}

#[test]
fn paper_names_round_trip() {
    for paper in Paper::ALL {
        assert_eq!(paper.name().parse::<Paper>(), Ok(paper));
        assert_eq!(paper.to_string(), paper.name());
    }
    assert!("foolscap".parse::<Paper>().is_err());
}

#[test]
fn a_measured_a4_page_snaps_to_a4() {
    // End to end: noisy corners of an A4 page → Sec. 6 aspect → A4, with the exact √2 kept apart
    // from the measured value.
    let mut rng = rng(40);
    let k = camera(3000.0);
    for _ in 0..200 {
        let tilt = rng.random_range(0.0..60f64.to_radians());
        let truth = scene(&mut rng, &k, ASPECTS[0], tilt, 0.7);
        let corners = PageCorners::new(gaussian_noise(&mut rng, &truth.mu, 1.0)).unwrap();
        let aspect = estimate_pose(&corners, &k.matrix()).unwrap().pose.aspect;
        let fit = snap(aspect, DEFAULT_SNAP_TOLERANCE).unwrap();
        assert_eq!(fit.paper, Paper::A4);
        assert_eq!(fit.measured_aspect, aspect);
        assert!((fit.aspect - 297.0 / 210.0).abs() < 1e-12);
    }
}

#[test]
fn a_k_of_negative_scale_is_the_same_camera() {
    let mut rng = rng(9);
    let k = camera(3000.0);
    let truth = scene(&mut rng, &k, ASPECTS[2], 0.6, 0.7);
    let corners = PageCorners::new(truth.mu).unwrap();
    let found = estimate_pose(&corners, &(-2.0 * k.matrix())).unwrap().pose;
    assert!(found.translation.z > 0.0);
    assert!((found.translation - truth.translation).norm() < 1e-9);
    assert!(relative_error(found.aspect, ASPECTS[2]) < 1e-9);
    let refined = refine_pose(&corners, &(-k.matrix()), &found, &RefineOptions::default()).unwrap();
    assert!((refined.pose.translation - truth.translation).norm() < 1e-9);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]
    #[test]
    fn any_corners_and_any_k_give_a_result_or_an_error_never_a_panic(
        xs in proptest::array::uniform8(-1e4..1e4f64),
        scale in prop_oneof![Just(1e-6), Just(1.0), Just(1e6), Just(1e150)],
        fx in prop_oneof![Just(0.0), Just(-500.0), 1e-3..1e5f64],
        fy in 1e-3..1e5f64,
        skew in -100.0..100.0f64,
        cx in -1e4..1e4f64,
        cy in -1e4..1e4f64,
    ) {
        let mu = [0, 1, 2, 3].map(|i| Vector2::new(xs[2 * i], xs[2 * i + 1]) * scale);
        let k = Matrix3::new(fx, skew, cx, 0.0, fy, cy, 0.0, 0.0, 1.0);
        if let Ok(corners) = PageCorners::new(mu) {
            if let Ok(found) = estimate_pose(&corners, &k) {
                prop_assert!(found.pose.aspect.is_finite() && found.pose.aspect > 0.0);
                prop_assert!(found.pose.normal.iter().all(|v| v.is_finite()));
                if let Ok(refined) = refine_pose(&corners, &k, &found.pose, &RefineOptions::default()) {
                    prop_assert!(refined.pose.aspect.is_finite() && refined.pose.aspect > 0.0);
                    prop_assert!(refined.pose.rectangle_rms <= found.pose.rectangle_rms * (1.0 + 1e-9));
                }
            }
            let _ = focal_from_page(&corners, WIDTH, HEIGHT, &FocalOptions::default());
        }
    }
}

#[test]
fn refinement_converges_in_a_few_iterations() {
    let mut rng = rng(10);
    let k = camera(3000.0);
    let mut iterations = Vec::new();
    for _ in 0..500 {
        let tilt = rng.random_range(0.0..60f64.to_radians());
        let truth = scene(&mut rng, &k, ASPECTS[0], tilt, 0.8);
        let corners = PageCorners::new(gaussian_noise(&mut rng, &truth.mu, 0.5)).unwrap();
        let seed = estimate_pose(&corners, &k.matrix()).unwrap();
        let refined =
            refine_pose(&corners, &k.matrix(), &seed.pose, &RefineOptions::default()).unwrap();
        assert!(refined.converged);
        iterations.push(refined.iterations as f64);
    }
    println!(
        "iterations median {} p99 {}",
        percentile(&iterations, 0.5),
        percentile(&iterations, 0.99)
    );
    assert!(percentile(&iterations, 0.5) <= 8.0 && percentile(&iterations, 0.99) <= 20.0);
}
