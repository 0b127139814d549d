//! Rendered images show the page where the ground truth says, antialiased, and repeat exactly.

use docam::image::Image;
use docam::io::PngCompression;
use docam_scenes::{
    Background, Category, GenerateOptions, GroundTruth, Mark, Rgb8, SceneError, SceneSpec,
    encode_scene, matrix_from_rows,
};
use nalgebra::{Vector2, Vector3};

fn options(w: u32, h: u32) -> GenerateOptions {
    GenerateOptions {
        size: Some((w, h)),
        ..GenerateOptions::default()
    }
}

fn luma(img: &Image, x: u32, y: u32) -> f64 {
    let p = img.pixel(x, y).unwrap();
    0.299 * f64::from(p[0]) + 0.587 * f64::from(p[1]) + 0.114 * f64::from(p[2])
}

/// Signed distances of `p` to the lines of the quad's sides, negative inside (corners in
/// clockwise screen order, as the ground truth gives them).
fn side_distances(c: &[[f64; 2]; 4], p: Vector2<f64>) -> [f64; 4] {
    [0, 1, 2, 3].map(|i| {
        let a = Vector2::from(c[i]);
        let b = Vector2::from(c[(i + 1) % 4]);
        let d = (b - a).normalize();
        // TL → TR → BR → BL turns clockwise on screen (y down), so n = (d.y, −d.x) points out.
        let n = Vector2::new(d.y, -d.x);
        n.dot(&(p - a))
    })
}

fn srgb_to_linear(c: f64) -> f64 {
    let v = c / 255.0;
    if v <= 0.04045 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

#[test]
fn the_page_is_brighter_than_the_desk_in_every_basic_category() {
    for category in Category::BASIC {
        for seed in 0..6 {
            let spec = SceneSpec::generate(category, seed, &options(320, 240)).unwrap();
            let truth = spec.ground_truth().unwrap();
            let img = spec.render().unwrap();
            let (mut page, mut desk) = ((0.0, 0usize), (0.0, 0usize));
            for y in 0..img.height() {
                for x in 0..img.width() {
                    let d =
                        side_distances(&truth.corners, Vector2::new(f64::from(x), f64::from(y)));
                    let outside = d.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                    let v = luma(&img, x, y);
                    if outside < -3.0 {
                        page = (page.0 + v, page.1 + 1);
                    } else if outside > 3.0 {
                        desk = (desk.0 + v, desk.1 + 1);
                    }
                }
            }
            let (pm, dm) = (page.0 / page.1 as f64, desk.0 / desk.1 as f64);
            assert!(
                pm > dm + 80.0,
                "{category:?} seed {seed}: page {pm:.0}, desk {dm:.0}"
            );
        }
    }
}

#[test]
fn the_same_spec_renders_the_same_bytes_and_other_seeds_differ() {
    let a = SceneSpec::generate(Category::Clean, 21, &options(320, 240)).unwrap();
    let b = SceneSpec::generate(Category::Clean, 21, &options(320, 240)).unwrap();
    let (ia, ib) = (a.render().unwrap(), b.render().unwrap());
    assert_eq!(ia, ib);
    assert_eq!(
        encode_scene(&a, &ia, "a", PngCompression::Fast).unwrap(),
        encode_scene(&b, &ib, "a", PngCompression::Fast).unwrap()
    );
    let c = SceneSpec::generate(Category::Clean, 22, &options(320, 240)).unwrap();
    assert_ne!(ia.data(), c.render().unwrap().data());
}

#[test]
fn a_spec_read_back_from_its_json_ground_truth_renders_the_same_bytes() {
    for category in Category::ALL {
        let spec = SceneSpec::generate(category, 5, &options(320, 240)).unwrap();
        let json = docam_scenes::truth_json(&spec.ground_truth().unwrap()).unwrap();
        let back: GroundTruth = serde_json::from_str(&json).unwrap();
        assert_eq!(back.scene, spec);
        assert_eq!(back.scene.render().unwrap(), spec.render().unwrap());
    }
}

#[test]
fn shortcuts_for_bare_paper_and_desk_match_supersampling_every_pixel() {
    for category in Category::ALL {
        for seed in 0..3 {
            let mut spec = SceneSpec::generate(category, seed, &options(320, 240)).unwrap();
            spec.photometric.blur_sigma_px = 0.0;
            spec.photometric.noise_sigma = 0.0;
            spec.render.background_samples = spec.render.supersampling;
            let adaptive = spec.render().unwrap();
            spec.render.exhaustive = true;
            let uniform = spec.render().unwrap();
            let worst = adaptive
                .data()
                .iter()
                .zip(uniform.data())
                .map(|(a, b)| a.abs_diff(*b))
                .max()
                .unwrap();
            assert!(worst <= 1, "{category:?} seed {seed}: {worst}");
        }
    }
}

/// The scene with a flat grey desk and no light gradient, vignetting, blur or noise.
fn plain(category: Category, seed: u64, desk: Rgb8, size: (u32, u32)) -> SceneSpec {
    let mut spec = SceneSpec::generate(category, seed, &options(size.0, size.1)).unwrap();
    spec.background = Background::Solid { color: desk };
    let p = &mut spec.photometric;
    (
        p.gradient,
        p.vignette,
        p.blur_sigma_px,
        p.noise_sigma,
        p.exposure,
    ) = (0.0, 0.0, 0.0, 0.0, 1.0);
    spec
}

#[test]
fn edge_pixels_mix_paper_and_desk_by_the_area_they_cover() {
    let desk = Rgb8([40, 40, 40]);
    let (mut mixed, mut errors) = (0, Vec::new());
    let mut signed = Vec::new();
    for seed in 0..4 {
        let spec = plain(Category::Clean, seed, desk, (320, 240));
        let truth = spec.ground_truth().unwrap();
        let img = spec.render().unwrap();
        let paper = srgb_to_linear(f64::from(spec.page.paper.0[1]));
        let dark = srgb_to_linear(40.0);
        let c = truth.corners.map(Vector2::from);
        for y in 0..img.height() {
            for x in 0..img.width() {
                let p = Vector2::new(f64::from(x), f64::from(y));
                if c.iter().any(|k| (k - p).norm() < 4.0) {
                    continue;
                }
                let d = side_distances(&truth.corners, p);
                // Pixels crossed by exactly one side, the others well away.
                let near = d.iter().filter(|v| v.abs() < 1.0).count();
                if near != 1 || d.iter().any(|&v| v > 1.0) {
                    continue;
                }
                // The covered area, by a fine grid over the pixel.
                let n = 64;
                let mut inside = 0;
                for j in 0..n {
                    for i in 0..n {
                        let q = p + Vector2::new(
                            (f64::from(i) + 0.5) / f64::from(n) - 0.5,
                            (f64::from(j) + 0.5) / f64::from(n) - 0.5,
                        );
                        if side_distances(&truth.corners, q).iter().all(|&v| v < 0.0) {
                            inside += 1;
                        }
                    }
                }
                let cover = f64::from(inside) / f64::from(n * n);
                let expected = cover * paper + (1.0 - cover) * dark;
                let got = srgb_to_linear(f64::from(img.pixel(x, y).unwrap()[1]));
                let err = (got - expected).abs() / (paper - dark);
                signed.push((got - expected) / (paper - dark));
                // 8 × 8 samples in an n-rooks pattern leave a corner triangle of up to about 1/16
                // of the pixel between samples.
                assert!(
                    err <= 0.08,
                    "seed {seed} ({x}, {y}): cover {cover:.3}, got {got:.3}, expected {expected:.3}"
                );
                errors.push(err);
                if (0.25..0.75).contains(&cover) {
                    mixed += 1;
                }
            }
        }
    }
    let mean = errors.iter().sum::<f64>() / errors.len() as f64;
    let bias = signed.iter().sum::<f64>() / signed.len() as f64;
    assert!(mean < 0.015, "mean coverage error {mean:.4}");
    assert!(bias.abs() < 0.002, "mean signed coverage error {bias:.4}");
    assert!(mixed > 100, "{mixed} half-covered pixels");
}

#[test]
fn printed_marks_are_darker_than_bare_paper_where_the_ground_truth_puts_them() {
    for category in Category::BASIC {
        let spec = plain(category, 2, Rgb8([30, 30, 30]), (640, 480));
        let truth = spec.ground_truth().unwrap();
        let img = spec.render().unwrap();
        let ginv = matrix_from_rows(&truth.homography).try_inverse().unwrap();
        let boxes: Vec<(f64, f64, f64, f64)> = spec
            .page
            .marks
            .iter()
            .map(|m| match m {
                Mark::Text(t) => (
                    t.x_mm,
                    t.y_mm,
                    t.x_mm + t.width_mm(),
                    t.y_mm + 7.0 * t.cell_mm,
                ),
                Mark::Block(b) => (b.x_mm, b.y_mm, b.x_mm + b.width_mm, b.y_mm + b.height_mm),
            })
            .collect();
        let (w, h) = (truth.page.width_mm, truth.page.height_mm);
        let (mut ink, mut bare) = ((0.0, 0usize), (0.0, 0usize));
        for y in 0..img.height() {
            for x in 0..img.width() {
                let r = ginv * Vector3::new(f64::from(x), f64::from(y), 1.0);
                let (px, py) = (1000.0 * r.x / r.z, 1000.0 * r.y / r.z);
                if !(2.0..w - 2.0).contains(&px) || !(2.0..h - 2.0).contains(&py) {
                    continue;
                }
                let pad = 1.5;
                let in_box = |b: &(f64, f64, f64, f64), pad: f64| {
                    px > b.0 - pad && px < b.2 + pad && py > b.1 - pad && py < b.3 + pad
                };
                let v = luma(&img, x, y);
                if boxes.iter().any(|b| in_box(b, 0.0)) {
                    ink = (ink.0 + v, ink.1 + 1);
                } else if !boxes.iter().any(|b| in_box(b, pad)) {
                    bare = (bare.0 + v, bare.1 + 1);
                }
            }
        }
        let (im, bm) = (ink.0 / ink.1 as f64, bare.0 / bare.1 as f64);
        assert!(
            ink.1 > 50 && bare.1 > 50,
            "{category:?}: {} / {}",
            ink.1,
            bare.1
        );
        assert!(im < bm - 10.0, "{category:?}: marks {im:.0}, paper {bm:.0}");
    }
}

#[test]
fn sensor_noise_has_the_spread_the_spec_gives() {
    let mut spec = plain(Category::Clean, 1, Rgb8([60, 60, 60]), (320, 240));
    let clean = spec.render().unwrap();
    spec.photometric.noise_sigma = 2.0;
    let noisy = spec.render().unwrap();
    let diffs: Vec<f64> = clean
        .data()
        .iter()
        .zip(noisy.data())
        .map(|(a, b)| f64::from(*b) - f64::from(*a))
        .collect();
    let n = diffs.len() as f64;
    let mean = diffs.iter().sum::<f64>() / n;
    let sd = (diffs.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / n).sqrt();
    assert!(mean.abs() < 0.05, "{mean}");
    assert!((sd - 2.0).abs() < 0.15, "{sd}");
}

#[test]
fn bad_render_parameters_are_refused() {
    let spec = SceneSpec::generate(Category::Card, 1, &options(160, 120)).unwrap();
    let mut s = spec.clone();
    s.render.supersampling = 0;
    assert!(matches!(s.render(), Err(SceneError::InvalidOptions(_))));
    let mut s = spec.clone();
    (s.width, s.height) = (20_000, 10_000); // 200 Mpx: refused before allocating
    assert!(matches!(s.render(), Err(SceneError::InvalidOptions(_))));
    let mut s = spec.clone();
    s.photometric.noise_sigma = -1.0;
    assert!(matches!(s.render(), Err(SceneError::InvalidOptions(_))));
    let mut s = spec.clone();
    if let Some(Mark::Text(t)) = s.page.marks.iter_mut().find(|m| matches!(m, Mark::Text(_))) {
        t.text.push('é');
    }
    assert_eq!(s.render(), Err(SceneError::UnsupportedChar('é')));
    let mut s = spec.clone();
    s.pose.position_m[2] = 0.0; // the pinhole on the desk
    assert!(s.render().is_err());
    let mut s = spec;
    s.pose.position_m[2] = 0.5; // under the desk: the page is behind the camera
    assert!(s.render().is_err());
}
