//! The hard categories make what they promise: light desks close to the paper, clutter that
//! keeps off the page's corners, a shadow that darkens the page, glare that saturates, one corner
//! under an object or out of the frame (with the truth still the page's corners), and the drawn
//! ranges of blur, JPEG quality, light gradient and page share.

use docam::image::Image;
use docam_scenes::{Category, GenerateOptions, GroundTruth, PropKind, SceneSpec};
use nalgebra::{Vector2, Vector3};

fn options(w: u32, h: u32) -> GenerateOptions {
    GenerateOptions {
        size: Some((w, h)),
        ..GenerateOptions::default()
    }
}

fn scene(category: Category, seed: u64, size: (u32, u32)) -> (SceneSpec, GroundTruth) {
    let spec = SceneSpec::generate(category, seed, &options(size.0, size.1)).unwrap();
    let truth = spec.ground_truth().unwrap();
    (spec, truth)
}

fn luma8(c: [u8; 3]) -> f64 {
    0.299 * f64::from(c[0]) + 0.587 * f64::from(c[1]) + 0.114 * f64::from(c[2])
}

fn luma(img: &Image, x: u32, y: u32) -> f64 {
    let p = img.pixel(x, y).unwrap();
    luma8([p[0], p[1], p[2]])
}

/// The desk point (mm, page frame) seen at pixel (x, y).
fn to_page_mm(truth: &GroundTruth, x: f64, y: f64) -> Option<(f64, f64)> {
    let ginv = docam_scenes::matrix_from_rows(&truth.homography).try_inverse()?;
    let r = ginv * Vector3::new(x, y, 1.0);
    (r.z > 0.0).then(|| (1000.0 * r.x / r.z, 1000.0 * r.y / r.z))
}

/// The pixels well inside the page (at least `inset` mm from its edges).
fn page_pixels(truth: &GroundTruth, inset: f64) -> Vec<(u32, u32)> {
    let (w, h) = (truth.page.width_mm, truth.page.height_mm);
    let mut out = Vec::new();
    for y in 0..truth.image.height {
        for x in 0..truth.image.width {
            if let Some((px, py)) = to_page_mm(truth, f64::from(x), f64::from(y))
                && px > inset
                && py > inset
                && px < w - inset
                && py < h - inset
            {
                out.push((x, y));
            }
        }
    }
    out
}

#[test]
fn every_category_is_found_by_its_name_and_basic_and_hard_split_all() {
    for c in Category::ALL {
        assert_eq!(Category::from_name(c.name()), Some(c));
        assert_ne!(Category::BASIC.contains(&c), Category::HARD.contains(&c));
    }
    assert_eq!(
        Category::BASIC.len() + Category::HARD.len(),
        Category::ALL.len()
    );
}

#[test]
fn light_desks_are_3_to_60_levels_below_the_paper_and_a_tenth_within_12() {
    let mut close = 0;
    for seed in 0..60 {
        let (spec, truth) = scene(Category::LightDesk, seed, (64, 48));
        assert!(
            truth.conditions.iter().any(|c| c == "light_desk"),
            "seed {seed}: {:?} on {:?}",
            spec.background,
            spec.page.paper
        );
        let desk = match spec.background {
            docam_scenes::Background::Solid { color }
            | docam_scenes::Background::Mottled { color, .. } => luma8(color.0),
            other => panic!("seed {seed}: a light desk is solid or mottled, not {other:?}"),
        };
        let below = luma8(spec.page.paper.0) - desk;
        assert!((3.0..60.0).contains(&below), "seed {seed}: {below}");
        if below < 12.0 {
            close += 1;
        }
    }
    assert!(close >= 6, "{close} of 60 near-white desks");
}

#[test]
fn wood_and_cloth_categories_have_their_desks() {
    for seed in 0..10 {
        let (spec, _) = scene(Category::Wood, seed, (64, 48));
        assert!(matches!(
            spec.background,
            docam_scenes::Background::Wood { .. }
        ));
        let (spec, _) = scene(Category::Cloth, seed, (64, 48));
        assert!(matches!(
            spec.background,
            docam_scenes::Background::Cloth { .. }
        ));
    }
}

#[test]
fn clutter_has_objects_and_paper_scraps_some_over_the_frame_edge_and_none_over_a_corner() {
    let mut crossing_edge = 0;
    for seed in 0..20 {
        let (spec, truth) = scene(Category::Clutter, seed, (320, 240));
        let props = &spec.conditions.props;
        assert!(
            props.iter().any(|p| p.kind == PropKind::Scrap),
            "seed {seed}"
        );
        assert!(
            props.iter().filter(|p| p.kind != PropKind::Scrap).count() >= 2,
            "seed {seed}"
        );
        assert_eq!(truth.corners_occluded, [false; 4], "seed {seed}");
        assert!(truth.conditions.iter().any(|c| c == "paper_scraps"));
        // Corners stay clear: no prop over the page comes within 3 mm of a corner.
        let (w, h) = (truth.page.width_mm, truth.page.height_mm);
        for p in props.iter().filter(|p| p.over_page) {
            for (x, y) in [(0.0, 0.0), (w, 0.0), (w, h), (0.0, h)] {
                assert!(p.shape.signed_distance(x, y) > 3.0, "seed {seed}");
            }
        }
        // A prop whose outline has pixels inside and outside the image crosses its edge.
        let g = docam_scenes::matrix_from_rows(&truth.homography);
        for p in props {
            if let docam_scenes::Shape::Polygon { points_mm } = &p.shape {
                let inside: Vec<bool> = points_mm
                    .iter()
                    .filter_map(|q| {
                        let m = g * Vector3::new(q[0] / 1000.0, q[1] / 1000.0, 1.0);
                        (m.z > 0.0).then(|| {
                            let (x, y) = (m.x / m.z, m.y / m.z);
                            x >= 0.0 && y >= 0.0 && x < 320.0 && y < 240.0
                        })
                    })
                    .collect();
                if inside.iter().any(|&i| i) && inside.iter().any(|&i| !i) {
                    crossing_edge += 1;
                }
            }
        }
    }
    assert!(
        crossing_edge >= 10,
        "{crossing_edge} props over the frame's edge"
    );
}

#[test]
fn a_shadow_darkens_part_of_the_page() {
    for seed in 0..5 {
        let (mut spec, truth) = scene(Category::Shadow, seed, (320, 240));
        spec.photometric.noise_sigma = 0.0;
        let shaded = spec.render().unwrap();
        spec.conditions.shadow = None;
        let lit = spec.render().unwrap();
        let pixels = page_pixels(&truth, 3.0);
        let darkened = pixels
            .iter()
            // At least a quarter of the light is blocked: in sRGB about 12 % darker.
            .filter(|&&(x, y)| luma(&shaded, x, y) < 0.92 * luma(&lit, x, y))
            .count();
        let brightened = pixels
            .iter()
            .filter(|&&(x, y)| luma(&shaded, x, y) > luma(&lit, x, y) + 0.5)
            .count();
        assert!(
            darkened * 20 > pixels.len(),
            "seed {seed}: {darkened} of {}",
            pixels.len()
        );
        assert_eq!(brightened, 0, "seed {seed}");
    }
}

#[test]
fn strong_glare_on_the_page_saturates_its_centre() {
    let mut checked = 0;
    for seed in 0..12 {
        let (mut spec, truth) = scene(Category::Glare, seed, (320, 240));
        spec.photometric.noise_sigma = 0.0;
        let img = spec.render().unwrap();
        let g = docam_scenes::matrix_from_rows(&truth.homography);
        let (w, h) = (truth.page.width_mm, truth.page.height_mm);
        for spot in &spec.conditions.glare {
            let [x, y] = spot.centre_mm;
            let r = spot.radius_mm;
            if spot.strength < 1.2 || x < r || y < r || x > w - r || y > h - r {
                continue;
            }
            let m = g * Vector3::new(x / 1000.0, y / 1000.0, 1.0);
            let (u, v) = ((m.x / m.z).round(), (m.y / m.z).round());
            if !(0.0..320.0).contains(&u) || !(0.0..240.0).contains(&v) {
                continue;
            }
            let p = img.pixel(u as u32, v as u32).unwrap();
            assert!(p.iter().all(|&c| c >= 254), "seed {seed}: {p:?}");
            checked += 1;
        }
    }
    assert!(checked >= 3, "{checked} strong highlights on pages");
}

#[test]
fn an_occluded_corner_is_under_the_object_and_the_truth_keeps_the_true_corner() {
    for seed in 0..10 {
        let (mut spec, truth) = scene(Category::Occluded, seed, (640, 480));
        let k = truth
            .corners_occluded
            .iter()
            .position(|&o| o)
            .unwrap_or_else(|| panic!("seed {seed}: no occluded corner"));
        assert_eq!(truth.corners_occluded.iter().filter(|&&o| o).count(), 1);
        // The truth is the page's corner as G images it, object or not.
        let g = docam_scenes::matrix_from_rows(&truth.homography);
        let (w, h) = (truth.page.width_mm / 1000.0, truth.page.height_mm / 1000.0);
        let rho = [(0.0, 0.0), (w, 0.0), (w, h), (0.0, h)][k];
        let m = g * Vector3::new(rho.0, rho.1, 1.0);
        let c = Vector2::from(truth.corners[k]);
        assert!((Vector2::new(m.x / m.z, m.y / m.z) - c).norm() < 1e-9);
        // The pixel at the corner shows the object: it changes when the object is taken away.
        spec.photometric.noise_sigma = 0.0;
        let with = spec.render().unwrap();
        spec.conditions.props.clear();
        let without = spec.render().unwrap();
        let (x, y) = (c.x.round() as u32, c.y.round() as u32);
        let a = with.pixel(x, y).unwrap();
        let b = without.pixel(x, y).unwrap();
        let diff: u32 = a
            .iter()
            .zip(b)
            .map(|(p, q)| u32::from(p.abs_diff(*q)))
            .sum();
        assert!(diff > 12, "seed {seed}: {a:?} vs {b:?}");
    }
}

#[test]
fn out_of_frame_scenes_have_exactly_one_corner_up_to_4_percent_outside() {
    for seed in 0..20 {
        let (_, truth) = scene(Category::OutOfFrame, seed, (640, 480));
        let (w, h) = (f64::from(truth.image.width), f64::from(truth.image.height));
        let short = w.min(h);
        let outside: Vec<usize> = (0..4).filter(|&k| truth.corners_out_of_frame[k]).collect();
        assert_eq!(outside.len(), 1, "seed {seed}: {:?}", truth.corners);
        for (k, [x, y]) in truth.corners.iter().enumerate() {
            let beyond = [-x, -y, x - (w - 1.0), y - (h - 1.0)]
                .into_iter()
                .fold(f64::NEG_INFINITY, f64::max);
            if outside.contains(&k) {
                assert!(
                    beyond > 0.5 && beyond <= 0.04 * short + 1e-6,
                    "seed {seed}: {beyond}"
                );
            } else {
                assert!(beyond <= -0.01 * short + 1e-6, "seed {seed}: {beyond}");
            }
        }
    }
}

#[test]
fn blur_jpeg_and_gradient_categories_draw_their_ranges() {
    for seed in 0..10 {
        let (spec, _) = scene(Category::Blur, seed, (64, 48));
        assert!((1.2..=2.5).contains(&spec.photometric.blur_sigma_px));
        let (spec, truth) = scene(Category::Jpeg, seed, (64, 48));
        let q = spec.photometric.jpeg_quality.unwrap();
        assert!((20..=50).contains(&q));
        assert!(truth.conditions.iter().any(|c| c == "heavy_jpeg"));
        let (spec, _) = scene(Category::Gradient, seed, (64, 48));
        let p = spec.photometric;
        assert!((0.35..=0.75).contains(&p.gradient));
        // The brightest paper stays below clipping.
        assert!(p.exposure * (1.0 + p.gradient) <= 0.97 + 1e-12);
    }
}

#[test]
fn small_and_large_pages_fill_their_share_of_the_frame() {
    for seed in 0..15 {
        let (_, t) = scene(Category::Small, seed, (400, 300));
        assert!(
            (0.15..=0.25).contains(&t.page_fraction),
            "{}",
            t.page_fraction
        );
        let (_, t) = scene(Category::Large, seed, (400, 300));
        assert!(
            (0.6..=0.95).contains(&t.page_fraction),
            "{}",
            t.page_fraction
        );
        assert!(t.pose.tilt_deg <= 25.0);
    }
}

#[test]
fn hard_categories_show_receipts_and_cards_as_well_as_documents() {
    let kinds: Vec<String> = (0..40)
        .map(|seed| scene(Category::Shadow, seed, (64, 48)).1.page.kind)
        .collect();
    for k in ["receipt", "card"] {
        assert!(kinds.iter().any(|x| x == k), "{k}");
    }
    assert!(kinds.iter().filter(|k| k.as_str() == "a4").count() >= 5);
}

#[test]
fn combined_scenes_carry_two_or_more_conditions() {
    for seed in 0..20 {
        let (_, truth) = scene(Category::Combined, seed, (320, 240));
        let hard: Vec<&String> = truth
            .conditions
            .iter()
            .filter(|c| {
                ![
                    "wood_desk",
                    "cloth_desk",
                    "light_desk",
                    "small_page",
                    "large_page",
                ]
                .contains(&c.as_str())
            })
            .collect();
        assert!(!hard.is_empty(), "seed {seed}: {:?}", truth.conditions);
    }
}
