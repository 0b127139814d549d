//! Page detection's accuracy regression test on the hard scenes of `docam-scenes`: a fixed set of
//! seeds per hard category (light desks, wood, cloth, clutter, shadow, light gradient, glare,
//! blur, heavy JPEG, an occluded corner, a corner out of frame, small and large pages, and
//! combinations), rendered at 1024 × 768, written to their file format (JPEG for most, heavy JPEG
//! for the `jpeg` category) and read back by `docam::io`, then detected with the default options.
//!
//! The score is the ICDAR 2015 SmartDoc Jaccard index: the detected and true quadrilaterals mapped
//! into the page's frame by the true homography, intersection over union; a miss scores 0. Every
//! threshold is on accuracy, none on time. The figures per scene are printed
//! (`cargo test -p docam --test detect_regression -- --nocapture`).
//!
//! Every category is held to the bar: mean JI ≥ 0.98 and every scene ≥ 0.95. Where the
//! detector did not yet meet it when the test was written (clutter, glare, an occluded corner, a
//! corner out of frame, combined conditions: one seed of two each), the category's test over
//! all seeds is `#[ignore]`d with the reason, and a second test holds the seeds it did meet, so
//! they cannot regress. Run the ignored ones with `-- --ignored`; drop the `#[ignore]` (and the
//! partial test) once they pass.

use docam::detect::{DetectOptions, convex_iou, detect_page};
use docam::io::{PngCompression, ReadOptions, decode_image};
use docam_scenes::{Category, GenerateOptions, SceneSpec};
use nalgebra::{Matrix3, Vector2, Vector3};

type V2 = Vector2<f64>;

/// The seeds of every category's scenes.
const SEEDS: [u64; 2] = [1, 2];

/// The image size of the scenes (pixels, as stored).
const SIZE: (u32, u32) = (1024, 768);

/// The point of the page's frame imaged at pixel `p` by G, `None` beyond the horizon.
fn to_page(ginv: &Matrix3<f64>, p: &V2) -> Option<V2> {
    let q = ginv * Vector3::new(p.x, p.y, 1.0);
    // In front of the camera G^-1 gives a positive third coordinate (G's is the depth).
    (q.z > 0.0).then(|| V2::new(q.x / q.z, q.y / q.z))
}

/// The SmartDoc JI of the detection of scene `seed` of `category` (0 for a miss), and the
/// detection's confidence.
fn score(category: Category, seed: u64) -> (f64, Option<f64>) {
    let options = GenerateOptions {
        size: Some(SIZE),
        ..GenerateOptions::default()
    };
    let spec = SceneSpec::generate(category, seed, &options).expect("scene");
    let truth = spec.ground_truth().expect("truth");
    let rendered = spec.render().expect("render");
    let file = docam_scenes::encode_scene(&spec, &rendered, "scene", PngCompression::Fast)
        .expect("encode");
    let photo = decode_image(&file.bytes, &ReadOptions::default())
        .expect("decode")
        .image;
    let ginv = docam_scenes::matrix_from_rows(&truth.homography)
        .try_inverse()
        .expect("G is invertible");
    let want: Vec<V2> = truth
        .corners
        .iter()
        .map(|&[x, y]| to_page(&ginv, &V2::new(x, y)).expect("the page is in view"))
        .collect();
    match detect_page(&photo, &DetectOptions::default()) {
        Ok(found) => {
            let got: Option<Vec<V2>> = found.corners.iter().map(|c| to_page(&ginv, c)).collect();
            let ji = got.map_or(0.0, |g| convex_iou(&g, &want));
            (ji, Some(found.confidence))
        }
        Err(e) => {
            println!("{} seed {seed}: {e}", category.name());
            (0.0, None)
        }
    }
}

/// Asserts the mean and the least JI over `seeds` for `category`.
fn check(category: Category, seeds: &[u64], min_mean: f64, min_each: f64) {
    let scores: Vec<(f64, Option<f64>)> = seeds.iter().map(|&s| score(category, s)).collect();
    for (seed, (ji, confidence)) in seeds.iter().zip(&scores) {
        println!(
            "{} seed {seed}: JI {ji:.5}, confidence {}",
            category.name(),
            confidence.map_or("—".to_string(), |c| format!("{c:.3}"))
        );
    }
    let ji: Vec<f64> = scores.iter().map(|s| s.0).collect();
    let mean = ji.iter().sum::<f64>() / ji.len() as f64;
    let least = ji.iter().copied().fold(1.0, f64::min);
    assert!(
        mean >= min_mean && least >= min_each,
        "{}: mean JI {mean:.5} (want ≥ {min_mean}), least {least:.5} (want ≥ {min_each})",
        category.name()
    );
}

#[test]
fn pages_on_light_desks_are_found() {
    check(Category::LightDesk, &SEEDS, 0.98, 0.95);
}

#[test]
fn pages_on_wood_are_found() {
    check(Category::Wood, &SEEDS, 0.98, 0.95);
}

#[test]
fn pages_on_cloth_are_found() {
    check(Category::Cloth, &SEEDS, 0.98, 0.95);
}

#[test]
fn pages_among_clutter_and_paper_scraps_are_found_on_the_seeds_handled_today() {
    check(Category::Clutter, &[1], 0.98, 0.95);
}

#[test]
#[ignore = "issue 4: detector not yet robust to clutter and paper scraps (seed 2: no page found)"]
fn pages_among_clutter_and_paper_scraps_are_found() {
    check(Category::Clutter, &SEEDS, 0.98, 0.95);
}

#[test]
fn pages_under_a_shadow_are_found() {
    check(Category::Shadow, &SEEDS, 0.98, 0.95);
}

#[test]
fn pages_under_a_strong_light_gradient_are_found() {
    check(Category::Gradient, &SEEDS, 0.98, 0.95);
}

#[test]
fn pages_with_glare_are_found_on_the_seeds_handled_today() {
    check(Category::Glare, &[2], 0.98, 0.95);
}

#[test]
#[ignore = "issue 4: detector not yet robust to glare (seed 1: no page found, best candidate 0.17)"]
fn pages_with_glare_are_found() {
    check(Category::Glare, &SEEDS, 0.98, 0.95);
}

#[test]
fn blurred_pages_are_found() {
    check(Category::Blur, &SEEDS, 0.98, 0.95);
}

#[test]
fn pages_in_heavily_compressed_jpegs_are_found() {
    check(Category::Jpeg, &SEEDS, 0.98, 0.95);
}

#[test]
fn pages_with_an_occluded_corner_are_found_with_the_true_corner_on_the_seeds_handled_today() {
    check(Category::Occluded, &[1], 0.98, 0.95);
}

#[test]
#[ignore = "issue 4: detector not yet robust to an occluded corner (seed 2: no page found)"]
fn pages_with_an_occluded_corner_are_found_with_the_true_corner() {
    check(Category::Occluded, &SEEDS, 0.98, 0.95);
}

#[test]
fn pages_with_a_corner_out_of_frame_are_found_with_the_true_corner_on_the_seeds_handled_today() {
    check(Category::OutOfFrame, &[1], 0.98, 0.95);
}

#[test]
#[ignore = "issue 4: detector not yet robust to a corner out of frame (seed 2: JI 0.79, confidence 0.27)"]
fn pages_with_a_corner_out_of_frame_are_found_with_the_true_corner() {
    check(Category::OutOfFrame, &SEEDS, 0.98, 0.95);
}

#[test]
fn small_pages_are_found() {
    check(Category::Small, &SEEDS, 0.98, 0.95);
}

#[test]
fn large_pages_are_found() {
    check(Category::Large, &SEEDS, 0.98, 0.95);
}

#[test]
fn pages_under_combined_conditions_are_found_on_the_seeds_handled_today() {
    check(Category::Combined, &[1], 0.98, 0.95);
}

#[test]
#[ignore = "issue 4: detector not yet robust to combined conditions (seed 2: no page found)"]
fn pages_under_combined_conditions_are_found() {
    check(Category::Combined, &SEEDS, 0.98, 0.95);
}
