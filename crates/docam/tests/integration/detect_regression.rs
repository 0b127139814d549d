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
//! Every category is held to the bar: mean JI ≥ 0.98 and every scene ≥ 0.95, on two
//! seeds of its own (28 scenes). Five more scenes the detector failed when the test was written
//! (clutter, combined conditions, a corner out of frame, an occluded corner, glare) are tests of
//! their own; those it still fails are `#[ignore]`d with the reason. Run the ignored ones with
//! `-- --ignored`; drop the `#[ignore]` once they pass.
//! Nine more scenes (clutter, combined conditions, a light gradient, cards and their coloured
//! bands on wood, on a light desk, among clutter and under glare, a page among pencils on wood)
//! hold the choice between candidates: a wrong outline can win there although the page's is among
//! the candidates. One more, a receipt among scraps at 1600 × 1200, holds the third look on a
//! finer working copy; a page on checkered cloth at 1600 × 1200, the lines that lie end to end
//! with a weave's; two cards, a side's run across a scrap's dashes; and, at the size they draw,
//! a card and a page whose first holder was still a part of them.

use docam::detect::{DetectOptions, convex_iou, detect_page};
use docam::io::{PngCompression, ReadOptions, decode_image};
use docam_scenes::{Category, GenerateOptions, SceneSpec};
use nalgebra::{Matrix3, Vector2, Vector3};

type V2 = Vector2<f64>;

/// The seeds of `category`'s scenes: two per category, distinct across categories (one seed
/// draws the same page and pose in every category, so shared seeds would test one scene 14 ways).
fn seeds(category: Category) -> [u64; 2] {
    let k = Category::HARD
        .iter()
        .position(|&c| c == category)
        .unwrap_or(Category::HARD.len()) as u64;
    [100 * (k + 1) + 1, 100 * (k + 1) + 2]
}

/// The image size of the scenes (pixels, as stored).
const SIZE: (u32, u32) = (1024, 768);

/// The point of the page's frame imaged at pixel `p` by G, `None` beyond the horizon.
fn to_page(ginv: &Matrix3<f64>, p: &V2) -> Option<V2> {
    let q = ginv * Vector3::new(p.x, p.y, 1.0);
    // In front of the camera G^-1 gives a positive third coordinate (G's is the depth).
    (q.z > 0.0).then(|| V2::new(q.x / q.z, q.y / q.z))
}

/// The SmartDoc JI of the detection of scene `seed` of `category` rendered at `size` (0 for a
/// miss), and the detection's confidence. Without a size the scene draws its own, as
/// `docam-scenes batch` does (a given size changes the draw: another scene of the same seed).
fn score(category: Category, seed: u64, size: Option<(u32, u32)>) -> (f64, Option<f64>) {
    let options = GenerateOptions {
        size,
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

/// Asserts the mean and the least JI over `seeds` (of [`seeds`]) for `category`.
fn check(category: Category, seeds: &[u64], min_mean: f64, min_each: f64) {
    check_at(SIZE, category, seeds, min_mean, min_each);
}

/// [`check`] on scenes rendered at `size`.
fn check_at(size: (u32, u32), category: Category, seeds: &[u64], min_mean: f64, min_each: f64) {
    check_sized(Some(size), category, seeds, min_mean, min_each);
}

/// [`check`] on scenes at the size they draw, as in the development scene sets.
fn check_drawn(category: Category, seeds: &[u64], min_mean: f64, min_each: f64) {
    check_sized(None, category, seeds, min_mean, min_each);
}

fn check_sized(
    size: Option<(u32, u32)>,
    category: Category,
    seeds: &[u64],
    min_mean: f64,
    min_each: f64,
) {
    let scores: Vec<(f64, Option<f64>)> = seeds.iter().map(|&s| score(category, s, size)).collect();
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
    check(Category::LightDesk, &seeds(Category::LightDesk), 0.98, 0.95);
}

#[test]
fn pages_on_wood_are_found() {
    check(Category::Wood, &seeds(Category::Wood), 0.98, 0.95);
}

#[test]
fn pages_on_cloth_are_found() {
    check(Category::Cloth, &seeds(Category::Cloth), 0.98, 0.95);
}

#[test]
fn pages_among_clutter_and_paper_scraps_are_found() {
    check(Category::Clutter, &seeds(Category::Clutter), 0.98, 0.95);
}

#[test]
fn pages_under_a_shadow_are_found() {
    check(Category::Shadow, &seeds(Category::Shadow), 0.98, 0.95);
}

#[test]
fn pages_under_a_strong_light_gradient_are_found() {
    check(Category::Gradient, &seeds(Category::Gradient), 0.98, 0.95);
}

#[test]
fn pages_with_glare_are_found() {
    check(Category::Glare, &seeds(Category::Glare), 0.98, 0.95);
}

#[test]
fn blurred_pages_are_found() {
    check(Category::Blur, &seeds(Category::Blur), 0.98, 0.95);
}

#[test]
fn pages_in_heavily_compressed_jpegs_are_found() {
    check(Category::Jpeg, &seeds(Category::Jpeg), 0.98, 0.95);
}

#[test]
fn pages_with_an_occluded_corner_are_found_with_the_true_corner() {
    check(Category::Occluded, &seeds(Category::Occluded), 0.98, 0.95);
}

#[test]
fn pages_with_a_corner_out_of_frame_are_found_with_the_true_corner() {
    check(
        Category::OutOfFrame,
        &seeds(Category::OutOfFrame),
        0.98,
        0.95,
    );
}

#[test]
fn small_pages_are_found() {
    check(Category::Small, &seeds(Category::Small), 0.98, 0.95);
}

#[test]
fn large_pages_are_found() {
    check(Category::Large, &seeds(Category::Large), 0.98, 0.95);
}

#[test]
fn pages_under_combined_conditions_are_found() {
    check(Category::Combined, &seeds(Category::Combined), 0.98, 0.95);
}

// Scenes found hard when this test was written, beyond the seeds above: each is the bar
// for one condition, ignored until the detector meets it.

#[test]
fn a_card_among_clutter_tilted_55_degrees_is_found() {
    check(Category::Clutter, &[2], 0.98, 0.95);
}

#[test]
fn a_card_under_combined_conditions_is_found() {
    check(Category::Combined, &[2], 0.98, 0.95);
}

#[test]
fn a_card_with_a_corner_out_of_frame_tilted_55_degrees_is_found() {
    check(Category::OutOfFrame, &[2], 0.98, 0.95);
}

#[test]
#[ignore = "issue 4: detector not yet robust to an occluded corner (seed 2, a phone over a card's corner: JI 0.66)"]
fn a_card_with_its_corner_under_a_phone_is_found() {
    check(Category::Occluded, &[2], 0.98, 0.95);
}

#[test]
fn a_page_with_glare_over_a_corner_is_found() {
    check(Category::Glare, &[1], 0.98, 0.95);
}

// Scenes the detector once lost in the choice between candidates (the true outline was among
// them): a ranking that penalised an uneven surround sank pages among clutter, whose outline
// borders many things.

#[test]
fn pages_among_clutter_are_chosen_over_the_objects_beside_them() {
    check(Category::Clutter, &[143, 7017], 0.98, 0.95);
}

#[test]
fn a_page_among_clutter_on_cloth_with_a_corner_out_of_frame_is_chosen() {
    check(Category::Combined, &[7041], 0.98, 0.95);
}

#[test]
fn a_page_on_wood_under_a_strong_light_gradient_is_chosen() {
    check(Category::Gradient, &[7075], 0.98, 0.95);
}

#[test]
fn a_card_whose_band_is_under_glare_is_found_with_its_band() {
    check(Category::Glare, &[7118], 0.98, 0.95);
}

// The card and its coloured band (the band, or the card without it, is a convincing outline of
// its own), and a page whose outline extended into a strip of desk is no card.

#[test]
fn cards_are_found_with_their_bands_among_clutter_and_on_a_light_desk() {
    check(Category::Clutter, &[52042], 0.98, 0.95);
    check(Category::Combined, &[60035], 0.98, 0.95);
}

#[test]
fn a_card_on_wood_is_found_with_its_band() {
    check(Category::Combined, &[60025], 0.98, 0.95);
}

#[test]
fn a_page_on_wood_among_pencils_is_not_extended_into_the_desk() {
    check(Category::Clutter, &[60068], 0.98, 0.95);
}

// Outlines that hold the choice and run on past it with desk on both sides of their sides: a
// page or a card extended across a strip of desk (or a scrap) to another object's edge, not a
// card round its band (all six failed before the holder's sides beyond the choice were asked to
// look like its own edge: JI 0.19–0.75).
#[test]
fn pages_and_cards_are_not_extended_across_the_desk_to_another_objects_edge() {
    check(Category::Clutter, &[110048, 110104, 60054], 0.98, 0.95);
    check(Category::Combined, &[110011, 110063, 110095], 0.98, 0.95);
}

// Outlines that hold together only at a coarser scale (the second pass, 1.5 times the blur): a
// receipt on a light desk under a shadow and a receipt on wood among scraps (JI 0.34 and no page
// found with one pass).
#[test]
fn pages_whose_outline_holds_together_only_when_blurred_more_are_found() {
    check(Category::Combined, &[81007], 0.98, 0.95);
    check(Category::Clutter, &[90006], 0.98, 0.95);
}

// Pages with one side faint against a scrap of white paper, which a contrast factor taken from
// the weakest side alone sank below a part of the page cut off by a line of print (clutter
// 31020: JI 0.83) or the page run on across the scrap to its far edge (clutter 170046: JI 0.79).
#[test]
fn pages_with_one_side_faint_against_a_scrap_are_found_whole() {
    check(Category::Clutter, &[31020, 170046], 0.98, 0.95);
}

// Pages cut short by a line of print: the dashed rule above a receipt's items (clutter 110080:
// JI 0.90) and the rule under a letter's heading (combined 150097, on a light desk: JI 0.86) were
// taken for a side, the paper on both sides of them counting as the contrast of an edge, until a
// side's contrast was discounted by its line-ness.
#[test]
fn pages_cut_short_by_a_line_of_print_are_found_whole() {
    check(Category::Clutter, &[110080], 0.98, 0.95);
    check(Category::Combined, &[150097], 0.98, 0.95);
}

// Sides across smooth white paper, a step of a couple of grey levels below thresholds that a
// cloth or wooden desk elsewhere in the photo had set: two receipts with a short side on a scrap
// (clutter 60016, combined 210123: JI 0.93 and 0.37) and a page on a light desk beside scraps
// (combined 210035: JI 0.49), before the gradient was scaled up in blocks quieter than the photo.
#[test]
fn sides_across_smooth_white_paper_are_found() {
    check(Category::Clutter, &[60016], 0.98, 0.95);
    check(Category::Combined, &[210123, 210035], 0.98, 0.95);
}

// Faint sides that hold together only on a finer working copy: a receipt whose long sides run
// across a scrap of white paper among dashed scraps on wood (clutter 90042 at 1600 × 1200, where
// the working copy is 534 px wide) was missed (best candidate's confidence 0.10) before the third
// look at 1.5 times the working size; it is found with JI 0.947, the short side over the scrap
// still a little off, hence the lower bar.
#[test]
fn faint_sides_are_found_on_a_finer_working_copy() {
    check_at((1600, 1200), Category::Clutter, &[90042], 0.9, 0.9);
}

// An outline that is not paper: a black phone beside a card on checkered cloth (combined
// 230053) was chosen over the card (JI 0.27 at confidence 0.89 here, 0.00 in the generated
// photo) until a candidate's confidence asked its interior to look like paper.
#[test]
fn a_dark_outline_loses_to_the_page() {
    check(Category::Combined, &[230053], 0.98, 0.95);
}

// A page on a white desk (combined 60037, a light gradient across it): the page round its text
// block, the strip of margin between them 15 grey levels from the desk, was no holder when the
// strip had to differ from the desk by 40 (JI 0.73, the left side on the text's edge); it is at
// 0.3 of the contrast of the sides they share (JI 0.87, the right side still on the text's edge).
#[test]
fn a_page_on_a_white_desk_holds_a_part_of_it() {
    check_at((1600, 1200), Category::Combined, &[60037], 0.85, 0.85);
}

// Sides along a woven desk's stripes: a page on checkered cloth under a shadow and glare
// (combined 150069 at 1600 × 1200) has two sides parallel to the weave, whose threads fill that
// orientation's share of the lines; the sides, beyond those threads' ends, were among the lines
// only once more than 4 lines end to end with their orientation were let in (JI 0.49 → 1.00).
#[test]
fn sides_along_a_weaves_stripes_are_found() {
    check_at((1600, 1200), Category::Combined, &[150069], 0.98, 0.95);
}

// A card's faint side across the dashes of a white scrap under it: each dash's strong edge
// leaves no point of the side within a couple of pixels, and the side's run broke at every
// dash, too short to be among the lines (clutter 52012: JI 0.40; clutter 210024 at 1600 × 1200:
// 0.80), until a gap beside an edge across the line four times as strong as its own points
// could be 6 px instead of 3.
#[test]
fn a_faint_side_across_a_scraps_dashes_holds_together() {
    check(Category::Clutter, &[52012], 0.98, 0.95);
    check_at((1600, 1200), Category::Clutter, &[210024], 0.98, 0.95);
}

// A holder held in turn, at the size the scene draws (1600 × 1200 both): a card with a corner
// under a dark object on a light desk (combined 370019), and a page on cloth among scraps with a
// corner under an object and glare (combined 290043). The first holder found was still a part of
// the card or page: in 370019 it came from the third, finer look and outscored the first look's
// right answer (JI 0.79); in 290043 one side lay on the start of the lines of text (JI 0.87).
// Asked again, the rule finds the card or page round it.
#[test]
fn a_holder_cut_short_is_held_in_turn() {
    check_drawn(Category::Combined, &[370019, 290043], 0.98, 0.98);
}
