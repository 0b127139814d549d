//! The ground truth is exact and self-consistent, and scenes are drawn within their stated ranges.

use docam::camera::{Camera, Extrinsics, Intrinsics};
use docam::camera::{FULL_FRAME_DIAGONAL_MM, equivalent_focal_to_pixels};
use docam_scenes::exif::focal_35mm;
use docam_scenes::{
    Category, GenerateOptions, GroundTruth, Orientation, PageKind, SceneSpec, matrix_from_rows,
    truth_json,
};
use nalgebra::{Rotation3, Vector2, Vector3};

fn small() -> GenerateOptions {
    GenerateOptions {
        size: Some((640, 480)),
        ..GenerateOptions::default()
    }
}

fn truths(options: &GenerateOptions, seeds: std::ops::Range<u64>) -> Vec<GroundTruth> {
    let mut out = Vec::new();
    for category in Category::ALL {
        for seed in seeds.clone() {
            let spec = SceneSpec::generate(category, seed, options).unwrap();
            out.push(spec.ground_truth().unwrap());
        }
    }
    out
}

fn page_corners_m(t: &GroundTruth) -> [Vector3<f64>; 4] {
    let (w, h) = (t.page.width_mm / 1000.0, t.page.height_mm / 1000.0);
    [
        Vector3::new(0.0, 0.0, 0.0),
        Vector3::new(w, 0.0, 0.0),
        Vector3::new(w, h, 0.0),
        Vector3::new(0.0, h, 0.0),
    ]
}

#[test]
fn saved_corners_are_the_projection_of_the_page_by_the_saved_camera_and_pose_to_1e_9() {
    for truth in truths(&small(), 0..15) {
        // Through JSON, as a consumer reads it.
        let saved: GroundTruth = serde_json::from_str(&truth_json(&truth).unwrap()).unwrap();
        let k = Intrinsics::from_matrix(&matrix_from_rows(&saved.camera.k)).unwrap();
        let r = Rotation3::from_matrix_unchecked(matrix_from_rows(&saved.pose.camera_rotation));
        let t = Vector3::from(saved.pose.camera_position_m);
        let camera = Camera::new(&k, Extrinsics::new(r, t)).unwrap();
        for (p, c) in page_corners_m(&saved).iter().zip(saved.corners) {
            assert!(camera.depth(p) > 0.0);
            let mu = camera.project(p).unwrap();
            assert!((mu - Vector2::from(c)).norm() < 1e-9, "{mu} vs {c:?}");
        }
    }
}

#[test]
fn saved_homography_maps_the_page_corners_to_the_saved_corners() {
    for truth in truths(&small(), 0..10) {
        let g = matrix_from_rows(&truth.homography);
        for (p, c) in page_corners_m(&truth).iter().zip(truth.corners) {
            let mu = hom::project(&g, &Vector2::new(p.x, p.y)).unwrap();
            assert!((mu - Vector2::from(c)).norm() < 1e-9);
            // Scaled so that the third coordinate is the depth.
            let depth = (g * Vector3::new(p.x, p.y, 1.0)).z;
            let r = matrix_from_rows(&truth.pose.camera_rotation);
            let pc = r.transpose() * (p - Vector3::from(truth.pose.camera_position_m));
            assert!((depth - pc.z).abs() < 1e-12);
        }
    }
}

#[test]
fn page_pose_in_the_camera_frame_images_the_corners_and_its_normal_has_the_tilt() {
    for truth in truths(&small(), 0..10) {
        let q = matrix_from_rows(&truth.pose.plane_rotation);
        let s = Vector3::from(truth.pose.plane_origin_m);
        let k = matrix_from_rows(&truth.camera.k);
        for (p, c) in page_corners_m(&truth).iter().zip(truth.corners) {
            // p_c = Q ρ + s (Eq. 84 with the centred camera of Sec. 6).
            let pc = q * p + s;
            let mu = hom::from_homogeneous(&(k * pc)).unwrap();
            assert!((mu - Vector2::from(c)).norm() < 1e-9);
        }
        let centre = q * Vector3::new(truth.page.width_mm, truth.page.height_mm, 0.0) / 2000.0 + s;
        assert!((centre - Vector3::from(truth.pose.plane_centre_m)).norm() < 1e-12);
        let tilt = q[(2, 2)].clamp(-1.0, 1.0).acos().to_degrees();
        assert!((tilt - truth.pose.tilt_deg).abs() < 1e-6);
        assert!((truth.pose.plane_euler_zyz[1].to_degrees() - truth.pose.tilt_deg).abs() < 1e-6);
    }
}

#[test]
fn corners_are_in_view_within_the_margin_and_the_page_fills_15_to_95_percent() {
    let options = GenerateOptions::default();
    for truth in truths(&options, 0..40) {
        // A corner out of view is what those categories are for (tests/hard.rs checks them).
        if truth.corners_out_of_frame.contains(&true) {
            assert!(
                matches!(
                    truth.scene.category,
                    Category::OutOfFrame | Category::Combined
                ),
                "{:?}",
                truth.scene.category
            );
            continue;
        }
        let (w, h) = (f64::from(truth.image.width), f64::from(truth.image.height));
        let margin = options.corner_margin * w.min(h);
        for [x, y] in truth.corners {
            assert!(x >= margin && x <= w - 1.0 - margin, "{x} in {w}");
            assert!(y >= margin && y <= h - 1.0 - margin, "{y} in {h}");
        }
        assert!(
            (0.15..=0.95).contains(&truth.page_fraction),
            "{}",
            truth.page_fraction
        );
        assert!(truth.pose.tilt_deg <= 60.0);
    }
}

#[test]
fn corners_are_in_printed_order_tl_tr_br_bl() {
    for truth in truths(&small(), 0..10) {
        let c = truth.corners.map(Vector2::from);
        // The page is seen from its printed side, so TL → TR → BR runs clockwise on screen
        // (y down): the cross product of successive sides is positive.
        for i in 0..4 {
            let (a, b, d) = (c[i], c[(i + 1) % 4], c[(i + 2) % 4]);
            let (u, v) = (b - a, d - b);
            assert!(u.x * v.y - u.y * v.x > 0.0, "{c:?}");
        }
    }
}

#[test]
fn page_size_and_aspect_are_those_of_the_page_kind() {
    let letter = GenerateOptions {
        page: Some(PageKind::Letter),
        ..small()
    };
    let t = SceneSpec::generate(Category::Clean, 5, &letter)
        .unwrap()
        .ground_truth()
        .unwrap();
    assert_eq!(
        (t.page.kind.as_str(), t.page.width_mm, t.page.height_mm),
        ("letter", 215.9, 279.4)
    );
    assert!((t.page.aspect - 11.0 / 8.5).abs() < 1e-12);
    for truth in truths(&small(), 0..20) {
        assert!((truth.page.aspect - truth.page.height_mm / truth.page.width_mm).abs() < 1e-15);
        match truth.page.kind.as_str() {
            "receipt" => {
                assert_eq!(truth.page.kind, "receipt");
                assert!((76.0..=80.0).contains(&truth.page.width_mm));
                assert!((200.0..=320.0).contains(&truth.page.height_mm));
            }
            "card" => {
                assert_eq!((truth.page.width_mm, truth.page.height_mm), (85.6, 53.98))
            }
            _ => assert!(["a4", "letter", "legal", "a5"].contains(&truth.page.kind.as_str())),
        }
        match truth.scene.category {
            Category::Receipt => assert_eq!(truth.page.kind, "receipt"),
            Category::Card => assert_eq!(truth.page.kind, "card"),
            Category::Clean => assert!(truth.page.aspect > 1.0),
            _ => {}
        }
    }
}

#[test]
fn intrinsics_have_square_pixels_a_centred_principal_point_and_focal_0_7_to_1_6_long_sides() {
    for truth in truths(&GenerateOptions::default(), 0..30) {
        let c = &truth.camera;
        let (w, h) = (f64::from(truth.image.width), f64::from(truth.image.height));
        assert_eq!((c.fx, c.skew), (c.fy, 0.0));
        let ratio = c.fx / w.max(h);
        assert!((0.7..=1.6).contains(&ratio), "{ratio}");
        assert!((c.cx - (w - 1.0) / 2.0).abs() <= 0.015 * w);
        assert!((c.cy - (h - 1.0) / 2.0).abs() <= 0.015 * h);
        assert!(w * h >= 1600.0 * 1200.0 && w * h <= 4000.0 * 3000.0);
    }
}

#[test]
fn exif_focal_tag_is_the_rounded_35mm_equivalent_by_the_diagonal_rule() {
    let all = truths(&GenerateOptions::default(), 0..40);
    let tagged: Vec<_> = all
        .iter()
        .filter(|t| t.exif.tags.focal_length_35mm.is_some())
        .collect();
    assert!(!tagged.is_empty() && tagged.len() < all.len());
    for t in tagged {
        let diag = f64::from(t.image.width).hypot(f64::from(t.image.height));
        let exact = t.camera.fx * FULL_FRAME_DIAGONAL_MM / diag;
        let back = equivalent_focal_to_pixels(exact, t.image.width, t.image.height);
        assert!((back / t.camera.fx - 1.0).abs() < 1e-12);
        assert!((exact - focal_35mm(t.camera.fx, t.image.width, t.image.height)).abs() < 1e-12);
        assert!((t.exif.focal_35mm_exact - exact).abs() < 1e-12);
        assert_eq!(t.exif.tags.focal_length_35mm, Some(exact.round() as u16));
    }
}

#[test]
fn exif_sensor_tags_give_the_focal_length_in_pixels_to_1e_6() {
    let all = truths(&GenerateOptions::default(), 0..40);
    let tagged: Vec<_> = all
        .iter()
        .filter_map(|t| t.exif.tags.sensor.map(|s| (t, s)))
        .collect();
    assert!(!tagged.is_empty() && tagged.len() < all.len());
    for (t, s) in tagged {
        assert!(
            (s.focal_px() / t.camera.fx - 1.0).abs() < 1e-6,
            "{s:?} vs {}",
            t.camera.fx
        );
    }
}

#[test]
fn quarter_turn_orientations_give_portrait_displayed_images_and_all_tags_occur() {
    let all = truths(&GenerateOptions::default(), 0..60);
    let mut seen = std::collections::HashSet::new();
    for t in &all {
        let o = t.exif.tags.orientation;
        seen.insert(o.map(u16::from));
        // Sensors store landscape; a quarter-turn tag means a portrait photo on screen.
        let portrait = t.image.height > t.image.width;
        assert_eq!(portrait, o.is_some_and(Orientation::swaps_axes), "{o:?}");
    }
    for v in [None, Some(1), Some(3), Some(6), Some(8)] {
        assert!(seen.contains(&v), "orientation {v:?} never drawn");
    }
}

#[test]
fn poses_span_tilts_up_to_60_degrees_and_every_in_plane_direction() {
    let all = truths(&GenerateOptions::default(), 0..40);
    let max_tilt = all.iter().map(|t| t.pose.tilt_deg).fold(0.0, f64::max);
    assert!(max_tilt > 50.0, "{max_tilt}");
    // The direction of the page's top edge on screen falls in every quadrant.
    let mut quadrants = [false; 4];
    for t in &all {
        let d = Vector2::from(t.corners[1]) - Vector2::from(t.corners[0]);
        let q = ((d.y.atan2(d.x) + std::f64::consts::PI) / std::f64::consts::FRAC_PI_2) as usize;
        quadrants[q.min(3)] = true;
    }
    assert_eq!(quadrants, [true; 4]);
}

#[test]
fn ground_truth_text_is_the_printed_text() {
    let spec = SceneSpec::generate(Category::Clean, 9, &small()).unwrap();
    let truth = spec.ground_truth().unwrap();
    let printed: Vec<_> = spec.page.text_lines().map(|l| l.text.clone()).collect();
    let saved: Vec<_> = truth.text.iter().map(|l| l.text.clone()).collect();
    assert_eq!(printed, saved);
    assert!(saved.iter().map(String::len).sum::<usize>() > 500);
}

#[test]
fn generation_is_deterministic_and_seeds_differ() {
    let a = SceneSpec::generate(Category::Clean, 11, &small()).unwrap();
    let b = SceneSpec::generate(Category::Clean, 11, &small()).unwrap();
    let c = SceneSpec::generate(Category::Clean, 12, &small()).unwrap();
    assert_eq!(a, b);
    assert_ne!(a, c);
}

#[test]
fn impossible_options_are_refused() {
    let bad_fill = GenerateOptions {
        fill: (0.5, 0.2),
        ..small()
    };
    assert!(matches!(
        SceneSpec::generate(Category::Clean, 1, &bad_fill),
        Err(docam_scenes::SceneError::InvalidOptions(_))
    ));
    let tiny = GenerateOptions {
        size: Some((8, 8)),
        ..small()
    };
    assert!(SceneSpec::generate(Category::Clean, 1, &tiny).is_err());
    let huge = GenerateOptions {
        size: Some((20_000, 10_000)),
        ..small()
    };
    assert!(matches!(
        SceneSpec::generate(Category::Clean, 1, &huge),
        Err(docam_scenes::SceneError::InvalidOptions(_))
    ));
    // A receipt cannot fill 90% of a 4:3 frame: no pose fits.
    let full = GenerateOptions {
        fill: (0.9, 0.95),
        ..small()
    };
    assert!(matches!(
        SceneSpec::generate(Category::Receipt, 1, &full),
        Err(docam_scenes::SceneError::NoPlacement { .. })
    ));
}
