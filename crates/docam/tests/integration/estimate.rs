//! Homography estimation on synthetic correspondences with a known G: exact recovery, noise
//! statistics, refinement, robustness to outliers, and every degenerate input.

use docam::estimate::{
    Cost, EstimateError, HomographyOptions, Method, PointSet, RefineOptions, RobustFit,
    RobustOptions, dlt, dlt_normalized, find_homography, lmeds, ransac, refine, reprojection_rms,
};
use nalgebra::{Matrix3, Rotation3, Vector2};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const WIDTH: f64 = 640.0;
const HEIGHT: f64 = 480.0;

fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// A standard normal variate (Box–Muller).
fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>(); // (0, 1]
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// A camera homography (Eq. 86, G = K Rᵀ Π̄): a page whose coordinates are pixels of a 640×480
/// frame, seen by a camera with focal length 500–900 px, tilted up to ±30° about x and y and
/// rolled arbitrarily, at a distance where the page roughly fills a 640×480 image.
fn random_homography(rng: &mut ChaCha8Rng) -> Matrix3<f64> {
    let f = rng.random_range(500.0..900.0);
    let k = Matrix3::new(f, 0.0, WIDTH / 2.0, 0.0, f, HEIGHT / 2.0, 0.0, 0.0, 1.0);
    let tilt = 30f64.to_radians();
    let r = Rotation3::from_euler_angles(
        rng.random_range(-tilt..tilt),
        rng.random_range(-tilt..tilt),
        rng.random_range(-std::f64::consts::PI..std::f64::consts::PI),
    );
    let s = 1.0 / 700.0; // page units per frame pixel
    let (r1, r2) = (
        r.matrix().column(0).into_owned(),
        r.matrix().column(1).into_owned(),
    );
    let t = nalgebra::Vector3::new(
        rng.random_range(-0.1..0.1),
        rng.random_range(-0.1..0.1),
        rng.random_range(1.0..1.4),
    );
    let third = t - s * (WIDTH / 2.0) * r1 - s * (HEIGHT / 2.0) * r2;
    k * Matrix3::from_columns(&[s * r1, s * r2, third])
}

fn random_points(rng: &mut ChaCha8Rng, n: usize) -> Vec<Vector2<f64>> {
    (0..n)
        .map(|_| Vector2::new(rng.random_range(0.0..WIDTH), rng.random_range(0.0..HEIGHT)))
        .collect()
}

/// Four points near the corners of the frame (in general position by construction).
fn corner_points(rng: &mut ChaCha8Rng) -> Vec<Vector2<f64>> {
    [(0.0, 0.0), (WIDTH, 0.0), (WIDTH, HEIGHT), (0.0, HEIGHT)]
        .iter()
        .map(|&(x, y)| {
            Vector2::new(
                x + rng.random_range(-60.0..60.0),
                y + rng.random_range(-60.0..60.0),
            )
        })
        .collect()
}

fn image(g: &Matrix3<f64>, src: &[Vector2<f64>]) -> Vec<Vector2<f64>> {
    src.iter()
        .map(|p| hom::project(g, p).expect("the page is in front of the camera"))
        .collect()
}

/// ‖a/‖a‖ ∓ b/‖b‖‖ with the sign that aligns them: the relative difference of two homographies
/// after fixing scale and sign.
fn relative_difference(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    let (a, b) = (a / a.norm(), b / b.norm());
    (a - b).norm().min((a + b).norm())
}

/// The largest distance between the images of a grid over the frame under two homographies, in
/// pixels: how differently they map the page.
fn max_transfer_difference(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    let mut worst: f64 = 0.0;
    for i in 0..=8 {
        for j in 0..=6 {
            let p = Vector2::new(WIDTH * i as f64 / 8.0, HEIGHT * j as f64 / 6.0);
            let d = hom::project(a, &p).expect("finite") - hom::project(b, &p).expect("finite");
            worst = worst.max(d.norm());
        }
    }
    worst
}

fn v(x: f64, y: f64) -> Vector2<f64> {
    Vector2::new(x, y)
}

// ---------------------------------------------------------------------------------------------
// Exact data

#[test]
fn dlt_and_normalized_dlt_recover_g_exactly_from_four_points() {
    let mut rng = rng(1);
    for _ in 0..50 {
        let g = random_homography(&mut rng);
        let src = corner_points(&mut rng);
        let dst = image(&g, &src);
        for (name, estimate) in [
            ("dlt", dlt(&src, &dst)),
            ("dlt_normalized", dlt_normalized(&src, &dst)),
        ] {
            let e = relative_difference(&estimate.expect("general position"), &g);
            assert!(e < 1e-9, "{name}: relative error {e:e}");
        }
    }
}

#[test]
fn dlt_and_normalized_dlt_recover_g_exactly_from_100_points() {
    let mut rng = rng(2);
    let mut worst = [0.0f64; 2];
    for _ in 0..50 {
        let g = random_homography(&mut rng);
        let src = random_points(&mut rng, 100);
        let dst = image(&g, &src);
        for (k, estimate) in [dlt(&src, &dst), dlt_normalized(&src, &dst)]
            .into_iter()
            .enumerate()
        {
            worst[k] = worst[k].max(relative_difference(
                &estimate.expect("general position"),
                &g,
            ));
        }
    }
    eprintln!(
        "exact data, 100 points, 50 homographies: worst relative error dlt {:.1e}, dlt_normalized {:.1e}",
        worst[0], worst[1]
    );
    assert!(worst[0] < 1e-9 && worst[1] < 1e-9, "{worst:?}");
}

#[test]
fn estimates_have_unit_norm_and_give_the_points_positive_scale() {
    let mut rng = rng(3);
    let g = random_homography(&mut rng);
    let src = random_points(&mut rng, 20);
    let dst = image(&(-g), &src); // the sign of the truth must not matter
    for m in [
        dlt(&src, &dst).expect("ok"),
        dlt_normalized(&src, &dst).expect("ok"),
    ] {
        assert!((m.norm() - 1.0).abs() < 1e-12);
        assert!(
            src.iter()
                .all(|p| (m * nalgebra::Vector3::new(p.x, p.y, 1.0)).z > 0.0)
        );
    }
}

#[test]
fn find_homography_on_exact_data_has_zero_rms_all_inliers_and_is_not_near_singular() {
    let mut rng = rng(4);
    let g = random_homography(&mut rng);
    let src = random_points(&mut rng, 30);
    let dst = image(&g, &src);
    for method in [
        Method::Dlt,
        Method::Normalized,
        Method::Ransac,
        Method::Lmeds,
    ] {
        for refine in [
            None,
            Some(Cost::Reprojection),
            Some(Cost::SymmetricTransfer),
        ] {
            let opts = HomographyOptions {
                method,
                refine,
                ..HomographyOptions::default()
            };
            let h = find_homography(&src, &dst, &opts).expect("ok");
            // 1e-9 of the frame size (the raw DLT's conditioning costs it some digits)
            assert!(h.rms < 1e-9 * WIDTH, "{method:?} {refine:?}: rms {}", h.rms);
            assert!(h.inliers.iter().all(|&i| i), "{method:?} {refine:?}");
            assert!(!h.near_singular, "{method:?} {refine:?}");
            assert!(
                relative_difference(&h.matrix, &g) < 1e-9,
                "{method:?} {refine:?}"
            );
        }
    }
}

#[test]
fn fig12_corners_give_the_homography_of_eq_130() {
    // App. A: ρ_k of Eq. 128 (reconstructed, see docam::article), μ_k of Eq. 129, G of Eq. 130
    // (printed with four decimals, unit Frobenius norm, g33 > 0)
    let rho = docam::article::points(&docam::article::FIG12_PAGE_CORNERS);
    let mu = docam::article::points(&docam::article::FIG12_IMAGE_CORNERS);
    let paper = docam::article::matrix(&docam::article::FIG12_HOMOGRAPHY);
    for g in [
        dlt(&rho, &mu).expect("ok"),
        dlt_normalized(&rho, &mu).expect("ok"),
    ] {
        assert!(
            g[(2, 2)] > 0.0,
            "the positive-scale sign convention gives g33 > 0 here"
        );
        assert!((g - paper).abs().max() < 1e-4, "{g}");
    }
}

// ---------------------------------------------------------------------------------------------
// Noise

/// The expected squared reprojection RMS of the maximum-likelihood estimate with n points,
/// 8 degrees of freedom and Gaussian noise σ in each image coordinate (none in `src`):
/// E[rms²] = 2σ² (1 − 8 / (2n)) — the 2 because the RMS is of the 2-D distance, i.e. σ² per
/// coordinate times 2 (Hartley & Zisserman, Multiple View Geometry, 2nd ed., Result 5.2).
fn expected_rms2(sigma: f64, n: usize) -> f64 {
    2.0 * sigma * sigma * (1.0 - 8.0 / (2.0 * n as f64))
}

/// Mean over trials of rms² / [`expected_rms2`], for (normalized DLT, refined).
fn residual_ratios(seed: u64, n: usize, trials: usize, sigma: f64) -> (f64, f64) {
    let mut rng = rng(seed);
    let expected = expected_rms2(sigma, n);
    let (mut linear, mut refined) = (0.0, 0.0);
    for _ in 0..trials {
        let g = random_homography(&mut rng);
        let src = random_points(&mut rng, n);
        let dst: Vec<_> = image(&g, &src)
            .into_iter()
            .map(|p| p + sigma * Vector2::new(gaussian(&mut rng), gaussian(&mut rng)))
            .collect();
        let estimate = dlt_normalized(&src, &dst).expect("ok");
        let r = refine(&estimate, &src, &dst, &RefineOptions::default()).expect("ok");
        let dlt_rms = reprojection_rms(&estimate, &src, &dst, None);
        assert_eq!(r.initial_rms, dlt_rms);
        assert!(
            r.final_rms <= r.initial_rms,
            "refinement made it worse: {} > {}",
            r.final_rms,
            r.initial_rms
        );
        assert_eq!(r.final_rms, reprojection_rms(&r.matrix, &src, &dst, None));
        linear += dlt_rms * dlt_rms / expected;
        refined += r.final_rms * r.final_rms / expected;
    }
    (linear / trials as f64, refined / trials as f64)
}

#[test]
fn noisy_image_points_give_the_expected_rms_for_100_points_and_refinement_is_not_worse() {
    let (linear, refined) = residual_ratios(10, 100, 300, 0.5);
    eprintln!(
        "sigma 0.5 px, n = 100, 300 trials: E[rms^2] / (2 sigma^2 (1 - 8/2n)): dlt_normalized {linear:.4}, refined {refined:.4}"
    );
    assert!((0.95..1.05).contains(&refined), "refined {refined}");
    assert!(
        (0.95..1.10).contains(&linear) && linear >= refined,
        "dlt {linear}"
    );
}

#[test]
fn noisy_image_points_give_the_expected_rms_for_10_points_which_is_well_below_sigma() {
    // with n = 10 the factor 1 − 8/(2n) is 0.6: a test that would fail for E[rms²] = σ²
    let (linear, refined) = residual_ratios(11, 10, 600, 0.5);
    eprintln!(
        "sigma 0.5 px, n = 10, 600 trials: E[rms^2] / (2 sigma^2 (1 - 8/2n)): dlt_normalized {linear:.4}, refined {refined:.4}"
    );
    assert!((0.92..1.08).contains(&refined), "refined {refined}");
    assert!(linear >= refined && linear < 1.2, "dlt {linear}");
}

#[test]
fn symmetric_transfer_refinement_lowers_its_cost_with_noise_in_both_sets() {
    let mut rng = rng(12);
    let sigma = 0.5;
    for _ in 0..50 {
        let g = random_homography(&mut rng);
        let clean = random_points(&mut rng, 40);
        let dst: Vec<_> = image(&g, &clean)
            .into_iter()
            .map(|p| p + sigma * v(gaussian(&mut rng), gaussian(&mut rng)))
            .collect();
        let src: Vec<_> = clean
            .iter()
            .map(|p| p + sigma * v(gaussian(&mut rng), gaussian(&mut rng)))
            .collect();
        let estimate = dlt_normalized(&src, &dst).expect("ok");
        let opts = RefineOptions {
            cost: Cost::SymmetricTransfer,
            ..RefineOptions::default()
        };
        let r = refine(&estimate, &src, &dst, &opts).expect("ok");
        assert!(
            r.final_rms < r.initial_rms,
            "{} !< {}",
            r.final_rms,
            r.initial_rms
        );
        // each transfer residual carries the noise of both sets, ≈ 2 × 2σ² per point for a
        // homography that roughly preserves scale: rms ≈ 2σ
        assert!(
            r.final_rms > 1.2 * sigma && r.final_rms < 2.8 * sigma,
            "{}",
            r.final_rms
        );
    }
}

#[test]
fn refinement_from_a_perturbed_start_converges_to_the_truth_on_exact_data() {
    let mut rng = rng(13);
    for cost in [Cost::Reprojection, Cost::SymmetricTransfer] {
        for _ in 0..20 {
            let g = random_homography(&mut rng);
            let src = random_points(&mut rng, 25);
            let dst = image(&g, &src);
            let mut start = g / g.norm();
            for x in start.iter_mut() {
                *x *= 1.0 + 1e-3 * gaussian(&mut rng);
            }
            let r = refine(
                &start,
                &src,
                &dst,
                &RefineOptions {
                    cost,
                    ..RefineOptions::default()
                },
            )
            .expect("ok");
            assert!(
                r.initial_rms > 0.1,
                "the start is off by {} px",
                r.initial_rms
            );
            assert!(
                r.final_rms < 1e-8,
                "{cost:?}: final rms {:e} after {} iterations",
                r.final_rms,
                r.iterations
            );
            assert!(relative_difference(&r.matrix, &g) < 1e-9);
            assert!((r.matrix.norm() - 1.0).abs() < 1e-12 && r.matrix.dot(&start) > 0.0);
        }
    }
}

#[test]
fn refinement_started_at_its_optimum_does_not_make_the_error_worse() {
    let mut rng = rng(14);
    let g = random_homography(&mut rng);
    let src = random_points(&mut rng, 50);
    let dst: Vec<_> = image(&g, &src)
        .into_iter()
        .map(|p| p + 0.5 * v(gaussian(&mut rng), gaussian(&mut rng)))
        .collect();
    for cost in [Cost::Reprojection, Cost::SymmetricTransfer] {
        let opts = RefineOptions {
            cost,
            ..RefineOptions::default()
        };
        let first =
            refine(&dlt_normalized(&src, &dst).expect("ok"), &src, &dst, &opts).expect("ok");
        let again = refine(&first.matrix, &src, &dst, &opts).expect("ok");
        assert!(again.final_rms <= again.initial_rms);
        assert!((again.initial_rms - first.final_rms).abs() <= 1e-12 * first.final_rms);
        assert!(
            again.final_rms >= first.final_rms * (1.0 - 1e-9),
            "the first run had not converged"
        );
    }
}

#[test]
fn refinement_with_zero_iterations_returns_the_input() {
    let mut rng = rng(15);
    let g = random_homography(&mut rng);
    let src = random_points(&mut rng, 10);
    let dst: Vec<_> = image(&g, &src)
        .into_iter()
        .map(|p| p + v(1.0, -1.0))
        .collect();
    let r = refine(
        &g,
        &src,
        &dst,
        &RefineOptions {
            max_iterations: 0,
            ..RefineOptions::default()
        },
    )
    .expect("ok");
    assert_eq!((r.matrix, r.iterations), (g, 0));
    assert_eq!(r.initial_rms, r.final_rms);
    assert!((r.initial_rms - 2f64.sqrt()).abs() < 1e-9);
}

// ---------------------------------------------------------------------------------------------
// Outliers

struct Contaminated {
    g: Matrix3<f64>,
    src: Vec<Vector2<f64>>,
    dst: Vec<Vector2<f64>>,
    outlier: Vec<bool>,
}

/// n correspondences of which `fraction` are outliers, displaced 30–200 px from their true
/// image in a random direction; the inliers have Gaussian noise `sigma` in the image.
fn contaminated(seed: u64, n: usize, fraction: f64, sigma: f64) -> Contaminated {
    let mut rng = rng(seed);
    let g = random_homography(&mut rng);
    let src = random_points(&mut rng, n);
    let mut dst = image(&g, &src);
    let outliers = (fraction * n as f64).round() as usize;
    let mut outlier = vec![false; n];
    for k in 0..n {
        if k < outliers {
            let angle = rng.random_range(0.0..std::f64::consts::TAU);
            dst[k] += rng.random_range(30.0..200.0) * v(angle.cos(), angle.sin());
            outlier[k] = true;
        } else {
            dst[k] += sigma * v(gaussian(&mut rng), gaussian(&mut rng));
        }
    }
    Contaminated {
        g,
        src,
        dst,
        outlier,
    }
}

fn check_robust_fit(name: &str, data: &Contaminated, fit: &RobustFit, max_transfer: f64) {
    let true_inliers = data.outlier.iter().filter(|&&o| !o).count();
    let found = fit
        .inliers
        .iter()
        .zip(&data.outlier)
        .filter(|&(&i, &o)| i && !o)
        .count();
    let accepted_outliers = fit
        .inliers
        .iter()
        .zip(&data.outlier)
        .filter(|&(&i, &o)| i && o)
        .count();
    assert!(
        found as f64 >= 0.99 * true_inliers as f64,
        "{name}: found {found} of {true_inliers} inliers"
    );
    assert_eq!(accepted_outliers, 0, "{name}: accepted outliers");
    let transfer = max_transfer_difference(&fit.matrix, &data.g);
    assert!(
        transfer < max_transfer,
        "{name}: maps the frame up to {transfer} px off the truth"
    );
}

#[test]
fn ransac_and_lmeds_find_the_inliers_and_g_with_30_percent_outliers() {
    let mut worst = [0.0f64; 2];
    for seed in 20..30 {
        let data = contaminated(seed, 200, 0.3, 0.5);
        let opts = RobustOptions {
            seed,
            ..RobustOptions::default()
        };
        for (k, (name, fit)) in [
            ("ransac", ransac(&data.src, &data.dst, &opts)),
            ("lmeds", lmeds(&data.src, &data.dst, &opts)),
        ]
        .into_iter()
        .enumerate()
        {
            let fit = fit.expect("a model");
            check_robust_fit(name, &data, &fit, 1.0);
            worst[k] = worst[k].max(max_transfer_difference(&fit.matrix, &data.g));
        }
    }
    eprintln!(
        "30% outliers, 200 points, sigma 0.5 px, 10 scenes: worst transfer error over the frame ransac {:.3} px, lmeds {:.3} px",
        worst[0], worst[1]
    );
}

#[test]
fn ransac_and_lmeds_recover_g_exactly_from_exact_inliers_with_30_percent_outliers() {
    for seed in 30..35 {
        let data = contaminated(seed, 100, 0.3, 0.0);
        let opts = RobustOptions {
            seed,
            ..RobustOptions::default()
        };
        for (name, fit) in [
            ("ransac", ransac(&data.src, &data.dst, &opts)),
            ("lmeds", lmeds(&data.src, &data.dst, &opts)),
        ] {
            let fit = fit.expect("a model");
            let expected: Vec<bool> = data.outlier.iter().map(|o| !o).collect();
            assert_eq!(fit.inliers, expected, "{name}");
            assert!(relative_difference(&fit.matrix, &data.g) < 1e-9, "{name}");
        }
    }
}

#[test]
fn ransac_inliers_are_exactly_the_points_within_the_threshold_of_the_returned_matrix() {
    for seed in 36..40 {
        let data = contaminated(seed, 120, 0.3, 1.0);
        let opts = RobustOptions {
            seed,
            threshold: 2.5,
            ..RobustOptions::default()
        };
        let fit = ransac(&data.src, &data.dst, &opts).expect("a model");
        for (k, inlier) in fit.inliers.iter().enumerate() {
            let r = (hom::project(&fit.matrix, &data.src[k]).expect("finite") - data.dst[k]).norm();
            assert_eq!(*inlier, r <= opts.threshold, "point {k}: residual {r}");
        }
    }
}

#[test]
fn lmeds_tolerates_45_percent_outliers() {
    for seed in 40..50 {
        let data = contaminated(seed, 200, 0.45, 0.5);
        let fit = lmeds(
            &data.src,
            &data.dst,
            &RobustOptions {
                seed,
                ..RobustOptions::default()
            },
        )
        .expect("a model");
        check_robust_fit("lmeds", &data, &fit, 1.0);
    }
}

#[test]
fn ransac_sample_count_adapts_to_the_inlier_ratio() {
    let clean = contaminated(50, 100, 0.0, 0.0);
    let fit = ransac(&clean.src, &clean.dst, &RobustOptions::default()).expect("ok");
    assert!(
        fit.iterations <= 3,
        "no outliers: {} samples",
        fit.iterations
    );
    let dirty = contaminated(51, 200, 0.3, 0.5);
    let fit = ransac(&dirty.src, &dirty.dst, &RobustOptions::default()).expect("ok");
    // w = 0.7: ⌈log(0.005) / log(1 − 0.7⁴)⌉ = 20, reached once the best model has all inliers
    assert!(
        (20..=200).contains(&fit.iterations),
        "30% outliers: {} samples",
        fit.iterations
    );
    let capped = ransac(
        &dirty.src,
        &dirty.dst,
        &RobustOptions {
            max_iterations: 7,
            ..RobustOptions::default()
        },
    )
    .expect("ok");
    assert!(capped.iterations <= 7);
}

#[test]
fn robust_fits_are_deterministic_for_a_seed() {
    let data = contaminated(60, 150, 0.3, 1.0);
    for seed in [0, 1, 12345] {
        let opts = RobustOptions {
            seed,
            ..RobustOptions::default()
        };
        assert_eq!(
            ransac(&data.src, &data.dst, &opts),
            ransac(&data.src, &data.dst, &opts)
        );
        assert_eq!(
            lmeds(&data.src, &data.dst, &opts),
            lmeds(&data.src, &data.dst, &opts)
        );
    }
}

#[test]
fn ransac_threshold_decides_which_points_are_inliers() {
    let mut data = contaminated(61, 60, 0.0, 0.0);
    data.dst[5] += v(2.0, 0.0); // 2 px off
    let loose = ransac(
        &data.src,
        &data.dst,
        &RobustOptions {
            threshold: 3.0,
            ..RobustOptions::default()
        },
    )
    .expect("ok");
    let tight = ransac(
        &data.src,
        &data.dst,
        &RobustOptions {
            threshold: 1.0,
            ..RobustOptions::default()
        },
    )
    .expect("ok");
    assert!(loose.inliers[5]);
    assert!(!tight.inliers[5] && tight.inliers.iter().filter(|&&i| i).count() == 59);
}

#[test]
fn find_homography_with_ransac_and_refinement_reports_rms_over_the_inliers() {
    let data = contaminated(62, 200, 0.3, 0.5);
    let opts = HomographyOptions {
        method: Method::Ransac,
        refine: Some(Cost::Reprojection),
        ..HomographyOptions::default()
    };
    let h = find_homography(&data.src, &data.dst, &opts).expect("ok");
    let inliers = h.inliers.iter().filter(|&&i| i).count();
    assert_eq!(inliers, 140);
    assert_eq!(
        h.rms,
        reprojection_rms(&h.matrix, &data.src, &data.dst, Some(&h.inliers))
    );
    // one realization: rms² / E[rms²] has a standard deviation of √(2 / (2n − 8)); allow 3
    let ratio = h.rms * h.rms / expected_rms2(0.5, 140);
    assert!(
        (ratio - 1.0).abs() < 3.0 * (2.0 / 272.0f64).sqrt(),
        "rms² / E[rms²] = {ratio}"
    );
    let unrefined = find_homography(
        &data.src,
        &data.dst,
        &HomographyOptions {
            refine: None,
            ..opts
        },
    )
    .expect("ok");
    assert!(h.rms <= unrefined.rms);
    assert!(!h.near_singular);
}

#[test]
fn robust_fits_accept_repeated_points_among_more_than_four() {
    let mut data = contaminated(63, 50, 0.2, 0.0);
    data.src[20] = data.src[30];
    data.dst[20] = data.dst[30];
    data.src[21] = data.src[31]; // the same plane point seen at two places: one is an outlier
    for fit in [
        ransac(&data.src, &data.dst, &RobustOptions::default()),
        lmeds(&data.src, &data.dst, &RobustOptions::default()),
    ] {
        let fit = fit.expect("repeated points are allowed");
        assert!(fit.inliers[20] && fit.inliers[30] && !fit.inliers[21]);
    }
    assert!(matches!(
        dlt(&data.src, &data.dst),
        Err(EstimateError::RepeatedPoint {
            first: 20,
            second: 30
        })
    ));
}

// ---------------------------------------------------------------------------------------------
// Degenerate input

fn square() -> (Vec<Vector2<f64>>, Vec<Vector2<f64>>) {
    let src = vec![
        v(0.0, 0.0),
        v(100.0, 0.0),
        v(100.0, 100.0),
        v(0.0, 100.0),
        v(30.0, 60.0),
    ];
    let g = Matrix3::new(1.2, 0.1, 10.0, -0.2, 0.9, 20.0, 1e-4, 2e-4, 1.0);
    let dst = image(&g, &src);
    (src, dst)
}

/// The error of every estimator on the same input (ransac and lmeds with default options).
fn all_errors(
    src: &[Vector2<f64>],
    dst: &[Vector2<f64>],
) -> Vec<(&'static str, Result<(), EstimateError>)> {
    let refined = refine(&Matrix3::identity(), src, dst, &RefineOptions::default()).map(|_| ());
    vec![
        ("dlt", dlt(src, dst).map(|_| ())),
        ("dlt_normalized", dlt_normalized(src, dst).map(|_| ())),
        (
            "ransac",
            ransac(src, dst, &RobustOptions::default()).map(|_| ()),
        ),
        (
            "lmeds",
            lmeds(src, dst, &RobustOptions::default()).map(|_| ()),
        ),
        (
            "find_homography",
            find_homography(src, dst, &HomographyOptions::default()).map(|_| ()),
        ),
        ("refine", refined),
    ]
}

fn assert_all(
    src: &[Vector2<f64>],
    dst: &[Vector2<f64>],
    expected: &EstimateError,
    skip_refine: bool,
) {
    for (name, result) in all_errors(src, dst) {
        if skip_refine && name == "refine" {
            continue;
        }
        assert_eq!(result.as_ref().err(), Some(expected), "{name}");
    }
}

#[test]
fn fewer_than_four_points_is_too_few_points() {
    let (src, dst) = square();
    assert_all(
        &src[..3],
        &dst[..3],
        &EstimateError::TooFewPoints { needed: 4, got: 3 },
        false,
    );
    assert_all(
        &[],
        &[],
        &EstimateError::TooFewPoints { needed: 4, got: 0 },
        false,
    );
}

#[test]
fn slices_of_different_lengths_are_a_length_mismatch() {
    let (src, dst) = square();
    assert_all(
        &src,
        &dst[..4],
        &EstimateError::LengthMismatch { src: 5, dst: 4 },
        false,
    );
}

#[test]
fn nan_or_infinite_coordinates_name_their_correspondence() {
    let (mut src, mut dst) = square();
    src[2].y = f64::NAN;
    assert_all(&src, &dst, &EstimateError::NonFinite { index: 2 }, false);
    let (src_ok, _) = square();
    dst[4].x = f64::INFINITY;
    assert_all(&src_ok, &dst, &EstimateError::NonFinite { index: 4 }, false);
}

#[test]
fn repeated_points_in_src_or_dst_are_reported_with_their_indices() {
    let (mut src, dst) = square();
    src[4] = src[1];
    for (name, result) in all_errors(&src, &dst)
        .into_iter()
        .filter(|(n, _)| ["dlt", "dlt_normalized", "find_homography"].contains(n))
    {
        assert_eq!(
            result,
            Err(EstimateError::RepeatedPoint {
                first: 1,
                second: 4
            }),
            "{name}"
        );
    }
    let (src, mut dst) = square();
    dst[3] = dst[0] + v(1e-12, 0.0); // coincident within the relative tolerance
    assert_eq!(
        dlt(&src, &dst),
        Err(EstimateError::RepeatedPoint {
            first: 0,
            second: 3
        })
    );
    // with exactly four points the robust fits check like the direct ones
    assert_eq!(
        ransac(&src[..4], &dst[..4], &RobustOptions::default()),
        Err(EstimateError::RepeatedPoint {
            first: 0,
            second: 3
        })
    );
    assert_eq!(
        lmeds(&src[..4], &dst[..4], &RobustOptions::default()),
        Err(EstimateError::RepeatedPoint {
            first: 0,
            second: 3
        })
    );
}

#[test]
fn three_of_four_collinear_is_collinear_in_src_or_dst() {
    let src = [v(0.0, 0.0), v(50.0, 50.0), v(100.0, 100.0), v(0.0, 100.0)];
    let dst = [
        v(10.0, 10.0),
        v(300.0, 20.0),
        v(310.0, 250.0),
        v(5.0, 240.0),
    ];
    let in_src = EstimateError::Collinear {
        set: PointSet::Src,
        indices: vec![0, 1, 2],
    };
    assert_all(&src, &dst, &in_src, true);
    let in_dst = EstimateError::Collinear {
        set: PointSet::Dst,
        indices: vec![0, 1, 2],
    };
    assert_all(&dst, &src, &in_dst, true);
    // relative tolerance: the same at any scale, and a point off the line by 1e-11 of the size counts
    let tiny: Vec<_> = src.iter().map(|p| p * 1e-6).collect();
    assert_eq!(dlt(&tiny, &dst).err(), Some(in_src.clone()));
    let mut nearly = src;
    nearly[1].y += 1e-9;
    assert_eq!(dlt(&nearly, &dst).err(), Some(in_src));
}

#[test]
fn all_points_collinear_is_collinear_with_every_index() {
    let src: Vec<_> = (0..10)
        .map(|k| v(10.0 * k as f64, 3.0 + 5.0 * k as f64))
        .collect();
    let dst: Vec<_> = (0..10)
        .map(|k| v((k * k) as f64, (k * 7 % 10) as f64))
        .collect();
    let expected = EstimateError::Collinear {
        set: PointSet::Src,
        indices: (0..10).collect(),
    };
    assert_all(&src, &dst, &expected, true);
    let expected = EstimateError::Collinear {
        set: PointSet::Dst,
        indices: (0..10).collect(),
    };
    assert_all(&dst, &src, &expected, true);
}

#[test]
fn all_points_but_one_collinear_is_collinear_without_that_index() {
    let mut src: Vec<_> = (0..8)
        .map(|k| v(10.0 * k as f64, 3.0 + 5.0 * k as f64))
        .collect();
    src[5] = v(20.0, 90.0);
    let dst: Vec<_> = (0..8)
        .map(|k| v((k * k) as f64, (k * 7 % 10) as f64))
        .collect();
    let expected = EstimateError::Collinear {
        set: PointSet::Src,
        indices: vec![0, 1, 2, 3, 4, 6, 7],
    };
    assert_all(&src, &dst, &expected, true);
}

#[test]
fn nearly_degenerate_configurations_are_flagged_near_singular() {
    let (src, dst) = square();
    let h = find_homography(&src[..4], &dst[..4], &HomographyOptions::default()).expect("ok");
    assert!(!h.near_singular);
    // the fourth point 1e-7 of the size off the line of the other three: above the collinearity
    // tolerance, but G is barely determined
    let src = [
        v(0.0, 0.0),
        v(50.0, 50.0 + 1e-5),
        v(100.0, 100.0),
        v(0.0, 100.0),
    ];
    let dst = [
        v(10.0, 10.0),
        v(300.0, 20.0),
        v(310.0, 250.0),
        v(5.0, 240.0),
    ];
    for method in [
        Method::Dlt,
        Method::Normalized,
        Method::Ransac,
        Method::Lmeds,
    ] {
        let h = find_homography(
            &src,
            &dst,
            &HomographyOptions {
                method,
                ..HomographyOptions::default()
            },
        )
        .expect("not collinear");
        assert!(h.near_singular, "{method:?}");
    }
}

#[test]
fn robust_fits_without_a_model_or_with_bad_options_say_so() {
    let data = contaminated(70, 30, 0.2, 0.5);
    let none = RobustOptions {
        max_iterations: 0,
        ..RobustOptions::default()
    };
    assert_eq!(
        ransac(&data.src, &data.dst, &none),
        Err(EstimateError::NoConsensus)
    );
    assert_eq!(
        lmeds(&data.src, &data.dst, &none),
        Err(EstimateError::NoConsensus)
    );
    // 100 collinear points and two off the line: a sample in general position needs both of
    // those, one chance in ~850 per sample; none of these three samples (seeded) has them
    let mut src: Vec<_> = (0..100)
        .map(|k| v(5.0 * k as f64, 2.0 * k as f64))
        .collect();
    src.push(v(100.0, 300.0));
    src.push(v(400.0, -200.0));
    let dst: Vec<_> = src.iter().map(|p| v(p.x + 3.0, p.y * 1.1)).collect();
    let few = RobustOptions {
        max_iterations: 3,
        ..RobustOptions::default()
    };
    assert_eq!(ransac(&src, &dst, &few), Err(EstimateError::NoConsensus));
    for (name, value, opts) in [
        (
            "threshold",
            0.0,
            RobustOptions {
                threshold: 0.0,
                ..RobustOptions::default()
            },
        ),
        (
            "threshold",
            f64::INFINITY,
            RobustOptions {
                threshold: f64::INFINITY,
                ..RobustOptions::default()
            },
        ),
        (
            "confidence",
            0.0,
            RobustOptions {
                confidence: 0.0,
                ..RobustOptions::default()
            },
        ),
        (
            "confidence",
            1.5,
            RobustOptions {
                confidence: 1.5,
                ..RobustOptions::default()
            },
        ),
    ] {
        assert_eq!(
            ransac(&data.src, &data.dst, &opts),
            Err(EstimateError::InvalidOption { name, value })
        );
    }
    let opts = RobustOptions {
        confidence: -1.0,
        ..RobustOptions::default()
    };
    assert_eq!(
        lmeds(&data.src, &data.dst, &opts),
        Err(EstimateError::InvalidOption {
            name: "confidence",
            value: -1.0
        })
    );
}

#[test]
fn refine_rejects_a_homography_that_sends_a_point_to_infinity_or_is_singular() {
    let (src, dst) = square();
    // the line x = 100 goes to infinity: src[1] and src[2] are on it
    let vanishing = Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, -0.01, 0.0, 1.0);
    assert!(matches!(
        refine(&vanishing, &src, &dst, &RefineOptions::default()),
        Err(EstimateError::Degenerate(_))
    ));
    let flat = Matrix3::new(1.0, 2.0, 0.0, 2.0, 4.0, 0.0, 0.0, 0.0, 1.0); // rank 2
    let symmetric = RefineOptions {
        cost: Cost::SymmetricTransfer,
        ..RefineOptions::default()
    };
    assert!(matches!(
        refine(&flat, &src, &dst, &symmetric),
        Err(EstimateError::Degenerate(_))
    ));
    assert!(refine(&flat, &src, &dst, &RefineOptions::default()).is_ok()); // one-sided: defined
    let nan = Matrix3::from_element(f64::NAN);
    assert!(matches!(
        refine(&nan, &src, &dst, &RefineOptions::default()),
        Err(EstimateError::Degenerate(_))
    ));
    let bad = RefineOptions {
        tolerance: -1.0,
        ..RefineOptions::default()
    };
    assert_eq!(
        refine(&Matrix3::identity(), &src, &dst, &bad),
        Err(EstimateError::InvalidOption {
            name: "tolerance",
            value: -1.0
        })
    );
}

#[test]
fn reprojection_rms_handles_masks_empty_selections_and_points_at_infinity() {
    let (src, dst) = square();
    let shift = Matrix3::new(1.0, 0.0, 3.0, 0.0, 1.0, 4.0, 0.0, 0.0, 1.0);
    let moved: Vec<_> = src.iter().map(|p| p + v(3.0, 4.0)).collect();
    assert_eq!(reprojection_rms(&shift, &src, &moved, None), 0.0);
    assert!((reprojection_rms(&Matrix3::identity(), &src, &moved, None) - 5.0).abs() < 1e-12);
    assert!(reprojection_rms(&shift, &src, &dst, Some(&[false; 5])).is_nan());
    let vanishing = Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, -0.01, 0.0, 1.0);
    assert_eq!(
        reprojection_rms(&vanishing, &src, &dst, None),
        f64::INFINITY
    );
    assert!(
        reprojection_rms(
            &vanishing,
            &src,
            &dst,
            Some(&[true, false, false, true, true])
        )
        .is_finite()
    );
}
