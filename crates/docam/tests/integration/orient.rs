//! `docam::orient` on pages printed by the scene generator (its own 5×7 font, the text known),
//! and `scan` turning a page photographed sideways upright.

use docam::enhance::Mode;
use docam::image::{Image, PixelFormat};
use docam::orient::{OrientOptions, Rotation, detect_orientation};
use docam::rectify::Paper;
use docam::scan::{FocalPolicy, OrientPolicy, PaperPolicy, Photo, ScanOptions, scan};
use docam_scenes::{Category, FlatOptions, GenerateOptions, SceneSpec, render_flat};
use nalgebra::Vector2;

/// The page of the scene of `category` and `seed`, printed flat and upright at `dpi`.
fn printed(category: Category, seed: u64, dpi: f64) -> Image {
    let options = GenerateOptions {
        size: Some((640, 480)),
        ..GenerateOptions::default()
    };
    let spec = SceneSpec::generate(category, seed, &options).unwrap();
    let (w, h) = spec.page.kind.size_mm();
    let px = |mm: f64| (mm / 25.4 * dpi).round() as u32;
    render_flat(
        &spec.page,
        px(w),
        px(h),
        &FlatOptions {
            samples: 2,
            ..FlatOptions::default()
        },
    )
    .unwrap()
}

#[test]
fn a_printed_document_turned_each_quarter_comes_back_upright() {
    for seed in [11, 12, 13] {
        let page = printed(Category::Clean, seed, 150.0);
        for turn in Rotation::ALL {
            let found = detect_orientation(
                &turn.apply(page.clone()).unwrap(),
                &OrientOptions::default(),
            );
            assert_eq!(
                found.rotation,
                Some(turn.inverse()),
                "seed {seed}, turned {turn:?}: {found:?}"
            );
            assert!(
                found.confidence > 0.3 && found.text_lines >= 20,
                "{found:?}"
            );
        }
    }
}

#[test]
fn a_document_at_300_dpi_reads_its_direction_from_the_reduced_page() {
    let page = printed(Category::Clean, 21, 300.0);
    assert_eq!((page.width(), page.height()), (2480, 3508), "an A4 page");
    let found = detect_orientation(
        &Rotation::Cw270.apply(page).unwrap(),
        &OrientOptions::default(),
    );
    assert_eq!(found.rotation, Some(Rotation::Cw90), "{found:?}");
}

#[test]
fn a_blank_sheet_is_unknown_and_so_is_an_all_ink_one() {
    for value in [250u8, 12] {
        let sheet = Image::filled(1240, 1754, PixelFormat::Rgb, &[value, value, value]).unwrap();
        let found = detect_orientation(&sheet, &OrientOptions::default());
        assert_eq!(found.rotation, None, "{value}: {found:?}");
        assert_eq!(found.confidence, 0.0);
    }
}

#[test]
fn scan_turns_a_sideways_document_upright_and_swaps_the_paper() {
    // A photo that is the printed page seen head-on, lying a quarter turn counter-clockwise.
    let upright = printed(Category::Clean, 31, 150.0);
    let photo = Rotation::Cw270.apply(upright).unwrap();
    let (w, h) = (
        f64::from(photo.width()) - 0.5,
        f64::from(photo.height()) - 0.5,
    );
    let v = Vector2::new;
    let corners = [v(-0.5, -0.5), v(w, -0.5), v(w, h), v(-0.5, h)];
    let options = ScanOptions {
        focal: FocalPolicy::Given(2000.0),
        paper: PaperPolicy::Fixed(Paper::A4),
        dpi: 150.0,
        mode: Mode::Photo,
        orient: OrientPolicy::Auto,
        ..ScanOptions::default()
    };
    let scanned = scan(&Photo::from(photo.clone()), Some(corners), &options).unwrap();
    assert_eq!(scanned.report.orientation.rotation, Rotation::Cw90);
    assert_eq!(
        (scanned.page.width(), scanned.page.height()),
        (1240, 1754),
        "portrait A4 at 150 dpi"
    );
    let paper = scanned.report.paper.unwrap();
    assert_eq!((paper.width_mm, paper.height_mm), (210.0, 297.0));
    let kept = scan(
        &Photo::from(photo.clone()),
        Some(corners),
        &ScanOptions {
            orient: OrientPolicy::None,
            ..options.clone()
        },
    )
    .unwrap();
    // The aspect is the output's: measured on the landscape page, reported for the portrait one.
    assert!((scanned.report.measured_aspect * kept.report.measured_aspect - 1.0).abs() < 1e-12);
    assert!(kept.report.measured_aspect < 1.0 && kept.report.paper.unwrap().width_mm == 297.0);
    assert_eq!(scanned.report.output.dpi, Some(150.0));
    // The corners stay the photo's; the output's top-left is the photo's bottom-left corner.
    assert_eq!(
        scanned.report.corners.report_order()
            [scanned.report.orientation.rotation.top_left_corner()],
        v(-0.5, h)
    );
    // A second pass over the output finds it upright.
    let again = detect_orientation(&scanned.page, &OrientOptions::default());
    assert_eq!(again.rotation, Some(Rotation::None), "{again:?}");

    assert_eq!(
        (kept.page.width(), kept.page.height()),
        (1754, 1240),
        "as it lay: landscape"
    );
    assert_eq!(
        (
            kept.report.orientation.rotation,
            kept.report.orientation.detected
        ),
        (Rotation::None, None)
    );
}

#[test]
fn receipts_and_cards_in_capitals_are_read_by_their_stems_and_never_turned_wrong() {
    for category in [Category::Receipt, Category::Card] {
        let mut answered = 0;
        for seed in 40..46 {
            let page = printed(category, seed, 300.0);
            for turn in Rotation::ALL {
                let found = detect_orientation(
                    &turn.apply(page.clone()).unwrap(),
                    &OrientOptions::default(),
                );
                if let Some(rotation) = found.rotation {
                    assert_eq!(
                        rotation,
                        turn.inverse(),
                        "{category:?} seed {seed}, turned {turn:?}: {found:?}"
                    );
                    answered += 1;
                }
            }
        }
        // bench/orient: 91 % of receipts and 82 % of cards answered (100 pages each).
        assert!(answered >= 12, "{category:?}: {answered} of 24 answered");
    }
}
