//! Calibration (docam::calib): the paper's App. B closed form, the refinement on synthetic boards
//! with known truth, Zhang's published results, σ coverage, warnings, errors and the readers.

use docam::article;
use docam::calib::closed_form::{
    intrinsics_from_w, intrinsics_from_w_as_printed, pose_from_homography, solve_w,
};
use docam::calib::{
    CalibError, CalibWarning, CalibrationOptions, DistortionModel, PlanarView, calibrate,
    closed_form, points_file, zhang,
};
use docam::camera::{Distortion, Intrinsics, LensCamera};
use nalgebra::{Matrix3, Rotation3, Vector2, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const ZHANG: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/zhang");
const WEBCAM: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/webcam-7x7");

fn zhang_views() -> Vec<PlanarView> {
    let read = |name: &str| std::fs::read_to_string(format!("{ZHANG}/{name}")).unwrap();
    let model = read("Model.txt");
    let data: Vec<String> = (1..=5).map(|i| read(&format!("data{i}.txt"))).collect();
    let data: Vec<&str> = data.iter().map(String::as_str).collect();
    zhang::read_views(&model, &data).unwrap()
}

fn relative(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

// ---------------------------------------------------------------- synthetic boards

/// A 9 × 6 board of 30 mm squares (metres), row-major.
fn board() -> Vec<Vector2<f64>> {
    (0..54)
        .map(|k| Vector2::new(f64::from(k % 9) * 0.03, f64::from(k / 9) * 0.03))
        .collect()
}

/// Board → camera poses: the board's centre 0.5 m in front, tilted by `tilt` (radians) about an
/// axis in the image plane at angle `azimuth`, spun about its normal by `spin`.
fn pose(tilt: f64, azimuth: f64, spin: f64, offset: (f64, f64)) -> (Rotation3<f64>, Vector3<f64>) {
    let axis = nalgebra::Unit::new_normalize(Vector3::new(azimuth.cos(), azimuth.sin(), 0.0));
    let r = Rotation3::from_axis_angle(&axis, tilt)
        * Rotation3::from_axis_angle(&Vector3::z_axis(), spin);
    let centre = Vector3::new(0.12, 0.075, 0.0);
    let t = Vector3::new(offset.0, offset.1, 0.5) - r * centre;
    (r, t)
}

/// Eight varied views, tilted 20–35° in different directions, the board pushed towards each
/// corner of the image in turn so that the distortion is seen out to the corners.
fn good_poses() -> Vec<(Rotation3<f64>, Vector3<f64>)> {
    let corners = [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)];
    (0..8)
        .map(|i| {
            let a = f64::from(i);
            let (sx, sy) = corners[i as usize % 4];
            pose(
                (20.0 + 15.0 * (a * 0.37).sin().abs()).to_radians(),
                a * 0.8 + 0.3,
                0.2 * (a * 1.7).sin(),
                (0.045 * sx, 0.04 * sy),
            )
        })
        .collect()
}

/// Eight views all within 6° of fronto-parallel.
fn frontal_poses() -> Vec<(Rotation3<f64>, Vector3<f64>)> {
    (0..8)
        .map(|i| {
            let a = f64::from(i);
            pose(
                (3.0 + 3.0 * (a * 0.9).sin().abs()).to_radians(),
                a * 0.8,
                0.3 * (a * 1.3).sin(),
                (0.02 * (a * 2.1).cos(), 0.01 * a.sin()),
            )
        })
        .collect()
}

fn truth(model: DistortionModel, skew: f64) -> LensCamera {
    let all = [-0.25, 0.12, 8e-4, -6e-4, -0.03];
    let mut d = [0.0; 5];
    for &t in model.terms() {
        d[t] = all[t];
    }
    LensCamera {
        intrinsics: Intrinsics {
            fx: 800.0,
            fy: 790.0,
            skew,
            cx: 322.5,
            cy: 236.0,
        },
        distortion: Distortion::from_slice(&d).unwrap(),
        width: 640,
        height: 480,
    }
}

fn synthesize(
    camera: &LensCamera,
    poses: &[(Rotation3<f64>, Vector3<f64>)],
    noise_px: f64,
    rng: &mut ChaCha8Rng,
) -> Vec<PlanarView> {
    poses
        .iter()
        .map(|(r, t)| {
            let board = board();
            let image = board
                .iter()
                .map(|p| {
                    let q = r * Vector3::new(p.x, p.y, 0.0) + t;
                    let pixel = camera.normalized_to_pixel(&Vector2::new(q.x / q.z, q.y / q.z));
                    assert!(
                        pixel.x > 0.0 && pixel.x < 639.0 && pixel.y > 0.0 && pixel.y < 479.0,
                        "{pixel}"
                    );
                    pixel + noise_px * Vector2::new(gaussian(rng), gaussian(rng))
                })
                .collect();
            PlanarView { board, image }
        })
        .collect()
}

/// A standard normal sample (Box–Muller).
fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// (name, estimate, truth, σ) of every estimated camera parameter.
fn parameters(
    result: &docam::calib::Calibration,
    truth: &LensCamera,
) -> Vec<(&'static str, f64, f64, Option<f64>)> {
    let (k, t) = (&result.camera.intrinsics, &truth.intrinsics);
    let (d, dt) = (
        result.camera.distortion.to_array(),
        truth.distortion.to_array(),
    );
    let estimates = [k.fx, k.fy, k.skew, k.cx, k.cy, d[0], d[1], d[2], d[3], d[4]];
    let truths = [
        t.fx, t.fy, t.skew, t.cx, t.cy, dt[0], dt[1], dt[2], dt[3], dt[4],
    ];
    result
        .std_dev
        .entries()
        .iter()
        .zip(estimates.iter().zip(&truths))
        .map(|(&(name, s), (&e, &t))| (name, e, t, s))
        .collect()
}

#[test]
fn noise_free_synthetic_boards_are_recovered_to_1e_8_relative_for_every_model() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for model in DistortionModel::ALL {
        for skew in [false, true] {
            let camera = truth(model, if skew { 0.8 } else { 0.0 });
            let views = synthesize(&camera, &good_poses(), 0.0, &mut rng);
            let options = CalibrationOptions {
                model,
                skew,
                ..CalibrationOptions::default()
            };
            let result = calibrate(&views, 640, 480, &options).unwrap();
            for (name, estimate, expected, sigma) in parameters(&result, &camera) {
                if sigma.is_none() {
                    assert_eq!(
                        estimate, 0.0,
                        "{model} skew {skew}: {name} is not estimated"
                    );
                    continue;
                }
                let error = (estimate - expected).abs() / expected.abs();
                assert!(
                    error < 1e-8,
                    "{model} skew {skew}: {name} = {estimate}, truth {expected}, relative error {error:e}"
                );
            }
            assert!(result.rms_px < 1e-9, "{model}: rms {}", result.rms_px);
            for (view, input) in result.views.iter().zip(&views) {
                let back = view.project(&result.camera, &input.board[10]).unwrap();
                assert!((back - input.image[10]).norm() < 1e-8);
            }
            for (view, (r, t)) in result.views.iter().zip(good_poses()) {
                assert!((view.rotation.matrix() - r.matrix()).norm() < 1e-9);
                assert!((view.translation - t).norm() < 1e-9);
            }
        }
    }
}

#[test]
fn errors_under_gaussian_noise_agree_with_the_reported_sigma_over_200_trials() {
    let camera = truth(DistortionModel::K1K2, 0.0);
    let options = CalibrationOptions {
        model: DistortionModel::K1K2,
        cross_validate: false,
        ..CalibrationOptions::default()
    };
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let trials = 200;
    let names = ["fx", "fy", "cx", "cy", "k1", "k2"];
    let mut within = [[0usize; 2]; 6];
    for _ in 0..trials {
        let views = synthesize(&camera, &good_poses(), 0.2, &mut rng);
        let result = calibrate(&views, 640, 480, &options).unwrap();
        for (name, estimate, expected, sigma) in parameters(&result, &camera) {
            let Some(i) = names.iter().position(|n| *n == name) else {
                continue;
            };
            let sigma = sigma.unwrap();
            let error = (estimate - expected).abs();
            within[i][0] += usize::from(error <= sigma);
            within[i][1] += usize::from(error <= 2.0 * sigma);
        }
    }
    for (name, [one, two]) in names.iter().zip(within) {
        let (one, two) = (one as f64 / trials as f64, two as f64 / trials as f64);
        println!(
            "{name}: |error| <= 1 sigma in {:.1} %, <= 2 sigma in {:.1} % of {trials} trials",
            100.0 * one,
            100.0 * two
        );
        assert!(one >= 0.55 && two >= 0.88, "{name}: coverage {one} / {two}");
    }
}

#[test]
fn near_frontal_views_are_flagged_too_frontal_and_poorly_determined() {
    let camera = truth(DistortionModel::K1K2, 0.0);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let views = synthesize(&camera, &frontal_poses(), 0.2, &mut rng);
    let result = calibrate(&views, 640, 480, &CalibrationOptions::default()).unwrap();
    println!("{:?}\n{:?}", result.std_dev, result.warnings);
    for w in &result.warnings {
        println!("warning: {w}");
    }
    assert!(
        result
            .warnings
            .iter()
            .any(|w| matches!(w, CalibWarning::TooFrontal { .. }))
    );
    assert!(result.warnings.iter().any(|w| matches!(
        w,
        CalibWarning::PoorlyDetermined {
            parameter: "fx",
            ..
        }
    )));
}

#[test]
fn varied_views_raise_no_warning_and_cross_validate_within_a_pixel() {
    let camera = truth(DistortionModel::K1K2, 0.0);
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let views = synthesize(&camera, &good_poses(), 0.2, &mut rng);
    let result = calibrate(&views, 640, 480, &CalibrationOptions::default()).unwrap();
    assert!(result.warnings.is_empty(), "{:?}", result.warnings);
    assert!(result.views.iter().all(|v| !v.outlier));
    // 0.2 px per coordinate: the RMS of ‖r‖ is about 0.2 √2 √(1 − p / 2N) ≈ 0.28 px.
    assert!((result.rms_px - 0.28).abs() < 0.03, "rms {}", result.rms_px);
    let cv = result.cross_validation_px.unwrap();
    let cv_max = result.cross_validation_max_px.unwrap();
    println!("cross-validation: rms {cv:.3} px, max {cv_max:.3} px");
    assert!(cv > 0.0 && cv < 1.0 && cv_max >= cv);
}

#[test]
fn a_view_with_bad_corners_is_flagged_as_an_outlier() {
    let camera = truth(DistortionModel::K1K2, 0.0);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut views = synthesize(&camera, &good_poses(), 0.2, &mut rng);
    for p in &mut views[3].image {
        *p += 3.0 * Vector2::new(gaussian(&mut rng), gaussian(&mut rng));
    }
    let result = calibrate(&views, 640, 480, &CalibrationOptions::default()).unwrap();
    let flagged: Vec<usize> = (0..views.len())
        .filter(|&v| result.views[v].outlier)
        .collect();
    assert_eq!(flagged, vec![3]);
    assert!(
        result
            .warnings
            .contains(&CalibWarning::OutlierViews { views: vec![3] })
    );
}

#[test]
fn fixed_principal_point_and_aspect_ratio_are_held_and_have_no_sigma() {
    let mut camera = truth(DistortionModel::K1, 0.0);
    camera.intrinsics.fy = camera.intrinsics.fx;
    camera.intrinsics.cx = 319.5;
    camera.intrinsics.cy = 239.5;
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let views = synthesize(&camera, &good_poses(), 0.0, &mut rng);
    let options = CalibrationOptions {
        model: DistortionModel::K1,
        fix_principal_point: true,
        fix_aspect_ratio: true,
        ..CalibrationOptions::default()
    };
    let result = calibrate(&views, 640, 480, &options).unwrap();
    let k = result.camera.intrinsics;
    assert_eq!((k.cx, k.cy), (319.5, 239.5));
    assert_eq!(k.fx, k.fy);
    assert!(relative(k.fx, 800.0) < 1e-9);
    assert!(relative(result.camera.distortion.k1, -0.25) < 1e-9);
    let s = result.std_dev;
    assert!(s.cx.is_none() && s.cy.is_none() && s.skew.is_none() && s.k2.is_none());
    assert_eq!(s.fx, s.fy);
}

// ---------------------------------------------------------------- the closed form (App. B)

#[test]
fn eq147_on_eq155_gives_eq156_and_the_sign_normalization_corrects_k12() {
    let w = article::matrix(&article::APPB_W);
    let printed = article::matrix(&article::APPB_K);
    let as_printed = intrinsics_from_w_as_printed(&w).unwrap().matrix();
    // Eq. 155 has 4 decimals; w12 = 0.0005 is known to 10 %, so k12 to about 1e-3.
    assert!(
        (as_printed - printed).amax() < 1.5e-3,
        "{as_printed} vs {printed}"
    );
    let corrected = intrinsics_from_w(&w).unwrap();
    assert!(corrected.skew > 0.0 && (corrected.skew + as_printed[(0, 1)]).abs() < 1e-15);
    assert!((corrected.fx - as_printed[(0, 0)]).abs() < 1e-15);
    // Eq. 148 with s_x = s_y = 752/2 · 6e-3 mm (Eq. 157), σ = 0: about 6.00 mm.
    let s = 752.0 / 2.0 * 6e-3;
    let f = docam::camera::focal_from_k(&corrected, s, s, 0.0).unwrap();
    assert!(
        (f - 6.0054).abs() < 1e-4 && (f - article::APPB_FOCAL_MM).abs() < 3e-3,
        "f = {f}"
    );
}

/// G = K [r1 r2 t] (Eq. 132 in Zhang's board → camera convention) of a few poses.
fn exact_homographies(k: &Intrinsics, count: usize) -> Vec<Matrix3<f64>> {
    good_poses()
        .iter()
        .take(count)
        .map(|(r, t)| {
            let m = r.matrix();
            k.matrix() * Matrix3::from_columns(&[m.column(0).into(), m.column(1).into(), *t])
        })
        .collect()
}

#[test]
fn closed_form_recovers_k_from_three_exact_homographies_and_two_with_zero_skew() {
    let k = Intrinsics {
        fx: 812.0,
        fy: 797.0,
        skew: 1.3,
        cx: 318.0,
        cy: 251.0,
    };
    let fit = closed_form(&exact_homographies(&k, 3), false).unwrap();
    assert!((fit.matrix() - k.matrix()).amax() < 1e-6, "{fit:?}");
    let k0 = Intrinsics { skew: 0.0, ..k };
    let fit = closed_form(&exact_homographies(&k0, 2), true).unwrap();
    assert!((fit.matrix() - k0.matrix()).amax() < 1e-6, "{fit:?}");
    assert_eq!(fit.skew, 0.0);
}

#[test]
fn closed_form_is_indifferent_to_the_scale_and_sign_of_each_homography() {
    let k = Intrinsics {
        fx: 812.0,
        fy: 797.0,
        skew: 0.0,
        cx: 318.0,
        cy: 251.0,
    };
    let gs = exact_homographies(&k, 4);
    let scaled: Vec<Matrix3<f64>> = gs
        .iter()
        .enumerate()
        .map(|(i, g)| g * (if i % 2 == 0 { -3.0 } else { 1e-3 }))
        .collect();
    let (a, b) = (
        closed_form(&gs, false).unwrap(),
        closed_form(&scaled, false).unwrap(),
    );
    assert!((a.matrix() - b.matrix()).amax() < 1e-6);
    // Either sign of the null vector gives the same K.
    let w = solve_w(&gs, false).unwrap();
    assert_eq!(
        intrinsics_from_w(&w).unwrap(),
        intrinsics_from_w(&-w).unwrap()
    );
}

#[test]
fn closed_form_needs_three_views_with_skew_and_two_without() {
    let k = Intrinsics {
        fx: 812.0,
        fy: 797.0,
        skew: 0.0,
        cx: 318.0,
        cy: 251.0,
    };
    assert!(matches!(
        closed_form(&exact_homographies(&k, 2), false),
        Err(CalibError::TooFewViews {
            needed: 3,
            got: 2,
            ..
        })
    ));
    assert!(matches!(
        closed_form(&exact_homographies(&k, 1), true),
        Err(CalibError::TooFewViews {
            needed: 2,
            got: 1,
            ..
        })
    ));
}

#[test]
fn parallel_boards_do_not_determine_the_intrinsics() {
    let k = Intrinsics {
        fx: 812.0,
        fy: 797.0,
        skew: 0.0,
        cx: 318.0,
        cy: 251.0,
    };
    let (r, t) = good_poses()[0];
    let m = r.matrix();
    let gs: Vec<Matrix3<f64>> = (0..4)
        .map(|i| {
            let shift = Vector3::new(
                0.01 * f64::from(i),
                -0.02 * f64::from(i),
                0.1 * f64::from(i),
            );
            k.matrix() * Matrix3::from_columns(&[m.column(0).into(), m.column(1).into(), t + shift])
        })
        .collect();
    assert!(matches!(
        closed_form(&gs, false),
        Err(CalibError::DegenerateViews { .. } | CalibError::NotPositiveDefinite { .. })
    ));
}

#[test]
fn pose_from_homography_is_the_camera_pose_of_eq_151_to_154() {
    let k = Intrinsics {
        fx: 812.0,
        fy: 797.0,
        skew: 0.5,
        cx: 318.0,
        cy: 251.0,
    };
    let (r, t) = good_poses()[2];
    let m = r.matrix();
    let g = k.matrix() * Matrix3::from_columns(&[m.column(0).into(), m.column(1).into(), t]);
    let pose = pose_from_homography(&k, &(-0.01 * g)).unwrap();
    // The paper's R is the camera orientation (board → camera rotation transposed), t its position.
    assert!((pose.rotation.matrix() - r.matrix().transpose()).amax() < 1e-12);
    assert!((pose.position - (-(r.inverse() * t))).amax() < 1e-12);
}

// ---------------------------------------------------------------- Zhang's data

#[test]
fn zhang_with_skew_and_k1_k2_reproduces_the_published_calibration() {
    let options = CalibrationOptions {
        model: DistortionModel::K1K2,
        skew: true,
        ..CalibrationOptions::default()
    };
    let result = calibrate(&zhang_views(), 640, 480, &options).unwrap();
    let k = result.camera.intrinsics;
    let d = result.camera.distortion;
    println!(
        "alpha {:.4} (832.5)  beta {:.4} (832.53)  gamma {:.6} (0.204494)  u0 {:.4} (303.959)  v0 {:.4} (206.585)",
        k.fx, k.fy, k.skew, k.cx, k.cy
    );
    println!(
        "k1 {:.6} (-0.228601)  k2 {:.6} (0.190353)  rms {:.5} px (0.3364)  iterations {}",
        d.k1, d.k2, result.rms_px, result.iterations
    );
    println!("sigma {:?}", result.std_dev);
    assert!(relative(k.fx, 832.5) < 1e-4);
    assert!(relative(k.fy, 832.53) < 1e-4);
    assert!((k.skew - 0.204494).abs() < 1e-3);
    assert!((k.cx - 303.959).abs() < 0.01);
    assert!((k.cy - 206.585).abs() < 0.01);
    assert!(relative(d.k1, -0.228601) < 1e-3);
    assert!(relative(d.k2, 0.190353) < 1e-3);
    assert!((result.rms_px - 0.3364).abs() < 5e-5);
    // The first view's published pose (calibration-result-zhang-withdistortion.txt).
    let r1 = Matrix3::new(
        0.992759, -0.026319, 0.117201, 0.0139247, 0.994339, 0.105341, -0.11931, -0.102947, 0.987505,
    );
    assert!((result.views[0].rotation.matrix() - r1).amax() < 1e-4);
    assert!((result.views[0].translation - Vector3::new(-3.84019, 3.65164, 12.791)).amax() < 1e-3);
}

#[test]
fn zhang_without_skew_is_close_to_the_published_figures_and_its_halves_disagree() {
    // Default options: no skew, k1 k2. Five views: halves of 3 and 2 views.
    let result = calibrate(&zhang_views(), 640, 480, &CalibrationOptions::default()).unwrap();
    let k = result.camera.intrinsics;
    println!(
        "no skew: {k:?} {:?} rms {:.4} cv {:?} / {:?}",
        result.camera.distortion,
        result.rms_px,
        result.cross_validation_px,
        result.cross_validation_max_px
    );
    assert!(relative(k.fx, 832.5) < 1e-3 && relative(k.fy, 832.53) < 1e-3);
    assert!((result.rms_px - 0.3364).abs() < 2e-3);
    let cv = result.cross_validation_px.unwrap();
    assert!(
        result
            .warnings
            .contains(&CalibWarning::HalvesDisagree { rms_px: cv }),
        "{:?}",
        result.warnings
    );
}

#[test]
fn zhang_without_distortion_reproduces_the_published_pinhole_calibration() {
    let options = CalibrationOptions {
        model: DistortionModel::None,
        skew: true,
        ..CalibrationOptions::default()
    };
    let result = calibrate(&zhang_views(), 640, 480, &options).unwrap();
    let k = result.camera.intrinsics;
    println!(
        "alpha {:.4} (867.307)  beta {:.4} (867.194)  gamma {:.6} (0.05411)  u0 {:.4} (299.159)  v0 {:.4} (218.676)  rms {:.4} px",
        k.fx, k.fy, k.skew, k.cx, k.cy, result.rms_px
    );
    assert!(relative(k.fx, 867.307) < 1e-5);
    assert!(relative(k.fy, 867.194) < 1e-5);
    assert!((k.skew - 0.05411).abs() < 1e-4);
    assert!((k.cx - 299.159).abs() < 0.002);
    assert!((k.cy - 218.676).abs() < 0.002);
    assert!(result.camera.distortion.is_zero());
}

// ---------------------------------------------------------------- input errors

fn two_good_views() -> Vec<PlanarView> {
    let camera = truth(DistortionModel::None, 0.0);
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    synthesize(&camera, &good_poses()[..3], 0.0, &mut rng)
}

#[test]
fn malformed_views_are_refused_with_the_view_and_point_named() {
    let options = CalibrationOptions::default();
    let mut views = two_good_views();
    views[1].image.pop();
    assert_eq!(
        calibrate(&views, 640, 480, &options),
        Err(CalibError::LengthMismatch {
            view: 1,
            board: 54,
            image: 53
        })
    );
    let mut views = two_good_views();
    views[2].board.truncate(3);
    views[2].image.truncate(3);
    assert_eq!(
        calibrate(&views, 640, 480, &options),
        Err(CalibError::TooFewPoints {
            view: 2,
            got: 3,
            needed: 4
        })
    );
    let mut views = two_good_views();
    views[0].image[7].x = f64::NAN;
    assert_eq!(
        calibrate(&views, 640, 480, &options),
        Err(CalibError::NonFinite { view: 0, index: 7 })
    );
    let mut views = two_good_views();
    for p in &mut views[1].board {
        p.y = 0.0; // every board point on one line
    }
    assert!(matches!(
        calibrate(&views, 640, 480, &options),
        Err(CalibError::DegenerateHomography { view: 1, .. })
    ));
    assert!(matches!(
        calibrate(&two_good_views()[..1], 640, 480, &options),
        Err(CalibError::TooFewViews { .. })
    ));
    assert_eq!(
        calibrate(&two_good_views(), 0, 480, &options),
        Err(CalibError::InvalidImageSize {
            width: 0,
            height: 480
        })
    );
    let bad_ratio = CalibrationOptions {
        fix_aspect_ratio: true,
        aspect_ratio: -1.0,
        ..options
    };
    assert_eq!(
        calibrate(&two_good_views(), 640, 480, &bad_ratio),
        Err(CalibError::InvalidOption {
            name: "aspect_ratio",
            value: -1.0
        })
    );
}

// ---------------------------------------------------------------- readers

#[test]
fn zhang_files_read_as_256_points_per_view() {
    let views = zhang_views();
    assert_eq!(views.len(), 5);
    assert!(
        views
            .iter()
            .all(|v| v.board.len() == 256 && v.image.len() == 256)
    );
    assert_eq!(views[0].board[1], Vector2::new(0.5, -0.5));
    assert!(matches!(
        zhang::read_model("0 1 x 2"),
        Err(CalibError::Parse { line: 1, .. })
    ));
    assert!(matches!(
        zhang::read_data("0 1 2"),
        Err(CalibError::Parse { .. })
    ));
    assert!(matches!(
        zhang::read_views("0 0 1 0", &["1 2"]),
        Err(CalibError::LengthMismatch { view: 0, .. })
    ));
}

#[test]
fn corner_files_read_the_same_views_from_csv_and_json() {
    let views = two_good_views();
    let csv = points_file::to_csv(&views);
    assert_eq!(points_file::read_views(&csv).unwrap(), views);
    let json: Vec<String> = views
        .iter()
        .map(|v| {
            let list = |pts: &[Vector2<f64>]| {
                pts.iter()
                    .map(|p| format!("[{:?}, {:?}]", p.x, p.y))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            format!(
                "{{\"board\": [{}], \"image\": [{}]}}",
                list(&v.board),
                list(&v.image)
            )
        })
        .collect();
    let json = format!("  [{}]", json.join(",\n"));
    assert_eq!(points_file::read_views(&json).unwrap(), views);
}

#[test]
fn corner_file_errors_name_the_line() {
    assert!(matches!(
        points_file::read_views("view,x,y\n"),
        Err(CalibError::Parse { line: 1, .. })
    ));
    let text = "# corners\nview,board_x,board_y,image_x,image_y\n\na,0,0,1,2\na,1,0,abc,2\n";
    assert!(matches!(
        points_file::read_views(text),
        Err(CalibError::Parse { line: 5, .. })
    ));
    assert!(matches!(
        points_file::read_views("view,board_x,board_y,image_x,image_y\na,0,0,1\n"),
        Err(CalibError::Parse { line: 2, .. })
    ));
    assert!(matches!(
        points_file::read_views(r#"[{"board": [[0, 0]], "image": []}]"#),
        Err(CalibError::Parse { .. })
    ));
    assert!(matches!(
        points_file::read_views("[{"),
        Err(CalibError::Parse { .. })
    ));
}

#[test]
fn views_that_defeat_the_closed_form_still_calibrate_from_the_image_centre_with_a_warning() {
    let camera = truth(DistortionModel::K1, 0.0);
    let poses: Vec<_> = (0..6)
        .map(|i| {
            let a = f64::from(i);
            pose(
                (1.0 + 0.5 * (a * 0.9).sin().abs()).to_radians(),
                a * 1.1,
                0.2 * a,
                (0.01 * a.cos(), 0.01 * a.sin()),
            )
        })
        .collect();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let views = synthesize(&camera, &poses, 0.3, &mut rng);
    // The full closed form (on the paper's normalized units) finds no definite W̃ here.
    let frame = docam::camera::NormalizedFrame::new(640, 480).unwrap();
    let gs: Vec<Matrix3<f64>> = views
        .iter()
        .map(|v| {
            let image: Vec<_> = v.image.iter().map(|p| frame.to_normalized(p)).collect();
            docam::estimate::dlt_normalized(&v.board, &image).unwrap()
        })
        .collect();
    let direct = closed_form(&gs, true);
    println!("closed form: {direct:?}");
    assert!(direct.is_err());
    let result = calibrate(
        &views,
        640,
        480,
        &CalibrationOptions {
            model: DistortionModel::K1,
            ..CalibrationOptions::default()
        },
    )
    .unwrap();
    for w in &result.warnings {
        println!("warning: {w}");
    }
    assert!(matches!(
        result.warnings[0],
        CalibWarning::ClosedFormFailed { .. }
    ));
    assert!(
        result
            .warnings
            .iter()
            .any(|w| matches!(w, CalibWarning::TooFrontal { .. }))
    );
    assert!(result.rms_px < 0.5, "rms {}", result.rms_px);
}

#[test]
fn two_views_suffice_with_zero_skew_and_warn_of_too_few_views() {
    let camera = truth(DistortionModel::K1, 0.0);
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let views = synthesize(&camera, &good_poses()[..2], 0.0, &mut rng);
    let options = CalibrationOptions {
        model: DistortionModel::K1,
        ..CalibrationOptions::default()
    };
    let result = calibrate(&views, 640, 480, &options).unwrap();
    assert!(relative(result.camera.intrinsics.fx, 800.0) < 1e-8);
    assert!(relative(result.camera.intrinsics.cy, 236.0) < 1e-8);
    assert!(relative(result.camera.distortion.k1, -0.25) < 1e-8);
    assert!(result.warnings.contains(&CalibWarning::TooFewViews {
        views: 2,
        recommended: 3
    }));
    assert_eq!(result.cross_validation_px, None); // halves of one view cannot be calibrated
    let with_skew = CalibrationOptions {
        skew: true,
        ..options
    };
    assert!(matches!(
        calibrate(&views, 640, 480, &with_skew),
        Err(CalibError::TooFewViews {
            needed: 3,
            got: 2,
            ..
        })
    ));
}

#[test]
fn a_strongly_distorted_wide_angle_lens_is_recovered_from_noise_free_views() {
    let camera = LensCamera {
        intrinsics: Intrinsics {
            fx: 420.0,
            fy: 418.0,
            skew: 0.0,
            cx: 317.0,
            cy: 243.0,
        },
        distortion: Distortion {
            k1: -0.42,
            k2: 0.21,
            p1: 1e-3,
            p2: -2e-3,
            k3: -0.05,
        },
        width: 640,
        height: 480,
    };
    let poses: Vec<_> = good_poses().iter().map(|(r, t)| (*r, t * 0.55)).collect();
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let views = synthesize(&camera, &poses, 0.0, &mut rng);
    let options = CalibrationOptions {
        model: DistortionModel::K1K2P1P2K3,
        ..CalibrationOptions::default()
    };
    let result = calibrate(&views, 640, 480, &options).unwrap();
    println!(
        "{:?} {:?} iterations {}",
        result.camera.intrinsics, result.camera.distortion, result.iterations
    );
    for (name, estimate, expected, sigma) in parameters(&result, &camera) {
        if sigma.is_some() {
            assert!(
                relative(estimate, expected) < 1e-8,
                "{name}: {estimate} vs {expected}"
            );
        }
    }
}

#[test]
fn the_webcam_set_fits_like_opencv_and_is_flagged_as_badly_conditioned() {
    use docam::detect::chessboard::{BoardSize, ChessboardOptions, board_points, find_chessboard};
    let size: BoardSize = "7x7".parse().unwrap();
    for camera in ["left", "right"] {
        let views: Vec<PlanarView> = (0..5)
            .map(|i| {
                let image = docam::io::read_image(
                    format!("{WEBCAM}/{camera}0{i}.jpg"),
                    &Default::default(),
                )
                .unwrap()
                .image;
                let board = find_chessboard(&image, size, &ChessboardOptions::default()).unwrap();
                PlanarView {
                    board: board_points(size, 1.0),
                    image: board.corners,
                }
            })
            .collect();
        let options = CalibrationOptions {
            model: DistortionModel::K1K2P1P2K3,
            ..CalibrationOptions::default()
        };
        let result = calibrate(&views, 640, 480, &options).unwrap();
        let k = result.camera.intrinsics;
        println!(
            "{camera}: fx {:.1} ± {:.1}, fy {:.1} ± {:.1}, k2 {:.2} ± {:.2}, rms {:.4} px, cross-validation {:?} px",
            k.fx,
            result.std_dev.fx.unwrap(),
            k.fy,
            result.std_dev.fy.unwrap(),
            result.camera.distortion.k2,
            result.std_dev.k2.unwrap(),
            result.rms_px,
            result.cross_validation_px
        );
        for w in &result.warnings {
            println!("  warning: {w}");
        }
        // OpenCV 5.1 on its own corners: about 0.34 px (SOURCE.md).
        assert!(result.rms_px < 0.45, "{camera}: rms {}", result.rms_px);
        assert!(
            result.warnings.iter().any(|w| matches!(
                w,
                CalibWarning::PoorlyDetermined {
                    parameter: "fx" | "fy",
                    ..
                }
            )),
            "{camera}: {:?}",
            result.warnings
        );
    }
}
