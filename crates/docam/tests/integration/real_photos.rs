//! The page detector on the real photos kept in data/real-docs (its SOURCE.md): each page is
//! found whole, JI ≥ 0.95 against the annotated corners.

use docam::detect::{DetectOptions, convex_iou, detect_page};
use docam::io::{ReadOptions, read_image};
use nalgebra::Vector2;

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/real-docs");

/// The photo and its corners (TL, TR, BR, BL, pixels).
fn real(name: &str) -> (docam::image::Image, Vec<Vector2<f64>>) {
    let truth: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(format!("{DATA}/{name}.json")).unwrap())
            .unwrap();
    let corners = truth["corners"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| Vector2::new(c[0].as_f64().unwrap(), c[1].as_f64().unwrap()))
        .collect();
    let photo = read_image(format!("{DATA}/{name}.jpg"), &ReadOptions::default()).unwrap();
    (photo.image, corners)
}

#[test]
fn pages_at_a_tenth_of_a_video_frame_are_found_whole_not_with_a_strip_of_desk() {
    // Page shares of the frame 8.8 % and 13.1 %; detected before with JI 0.40 (page and desk)
    // and 0.77 (a side on the frame's border).
    for name in [
        "sd15_background03_letter001_f0097",
        "sd15_background01_tax001_f0104",
    ] {
        let (photo, truth) = real(name);
        let found = detect_page(&photo, &DetectOptions::default()).unwrap();
        let ji = convex_iou(&found.corners, &truth);
        assert!(ji >= 0.95, "{name}: JI {ji:.3}");
    }
}

#[test]
fn a_phone_photos_bent_sides_do_not_lose_the_page_to_a_part_cut_at_a_line_of_text() {
    // 12 MP; before, the answer was the page below a line of text (JI 0.44, confidence 0.43).
    let name = "txl_a4-on-white-background";
    let (photo, truth) = real(name);
    let found = detect_page(&photo, &DetectOptions::default()).unwrap();
    let ji = convex_iou(&found.corners, &truth);
    assert!(ji >= 0.95, "{name}: JI {ji:.3}");
    assert!(
        found.confidence >= 0.5,
        "{name}: confidence {}",
        found.confidence
    );
}
