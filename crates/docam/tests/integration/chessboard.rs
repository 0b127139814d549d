//! Chessboard and square-grid detection: synthetic boards with exact corners
//! (`docam_scenes::board`), the real webcam set and Zhang's photographs (the repository's data/).

use std::path::PathBuf;
use std::time::Instant;

use docam::detect::chessboard::{
    BoardSize, ChessboardError, ChessboardOptions, SubpixelWindow, find_chessboard,
    find_square_grid, square_grid_points,
};
use docam::image::{Image, PixelFormat};
use docam_scenes::board::BoardRender;
use nalgebra::{Matrix3, Vector2};

fn size(columns: u32, rows: u32) -> BoardSize {
    BoardSize { columns, rows }
}

fn max_error(found: &[Vector2<f64>], truth: &[Vector2<f64>]) -> f64 {
    assert_eq!(found.len(), truth.len());
    found
        .iter()
        .zip(truth)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max)
}

fn rms(found: &[Vector2<f64>], truth: &[Vector2<f64>]) -> f64 {
    assert_eq!(found.len(), truth.len());
    let s: f64 = found
        .iter()
        .zip(truth)
        .map(|(a, b)| (a - b).norm_squared())
        .sum();
    (s / found.len() as f64).sqrt()
}

fn find(image: &Image, s: BoardSize) -> Vec<Vector2<f64>> {
    match find_chessboard(image, s, &ChessboardOptions::default()) {
        Ok(b) => b.corners,
        Err(e) => panic!("board {s} not found: {e}"),
    }
}

/// The image turned 90° clockwise, and the map of its points.
fn rotate_cw(image: &Image) -> Image {
    let (w, h) = (image.width(), image.height());
    Image::from_fn(h, w, PixelFormat::Gray, |x, y, p| {
        p[0] = image.pixel(y, h - 1 - x).map_or(0, |v| v[0]);
    })
    .unwrap()
}

fn rotate_point_cw(p: &Vector2<f64>, height: u32) -> Vector2<f64> {
    Vector2::new(f64::from(height) - 1.0 - p.y, p.x)
}

/// The order turned by 180° on the board: corner k ↔ n − 1 − k.
fn half_turn(corners: &[Vector2<f64>]) -> Vec<Vector2<f64>> {
    corners.iter().rev().copied().collect()
}

#[test]
fn a_9x6_board_keeps_its_corner_order_at_any_roll_and_tilt() {
    // 9 + 6 is odd: the colour of the corner squares fixes the order completely, so the
    // detected order is the board's own (the renderer's first cell is black).
    for (roll, tilt, axis) in [
        (0.0, 0.0, 0.0),
        (37.0, 30.0, 20.0),
        (90.0, 20.0, 100.0),
        (143.0, 45.0, 60.0),
        (180.0, 10.0, 0.0),
        (251.0, 50.0, 150.0),
        (300.0, 60.0, 10.0),
    ] {
        let board = BoardRender::looking_at(9, 6, 640, 480, 36.0, roll, tilt, axis).unwrap();
        let truth = board.corners().unwrap();
        let found = find(&board.render().unwrap(), size(9, 6));
        let e = max_error(&found, &truth);
        assert!(e < 0.25, "roll {roll}°, tilt {tilt}°: max error {e} px");
    }
}

#[test]
fn turning_the_image_by_quarter_turns_keeps_the_physical_order_of_a_9x6_board() {
    let board = BoardRender::looking_at(9, 6, 480, 480, 30.0, 15.0, 35.0, 70.0).unwrap();
    let mut image = board.render().unwrap();
    let mut expected = board.corners().unwrap();
    for turn in 1..4 {
        image = rotate_cw(&image);
        expected = expected.iter().map(|p| rotate_point_cw(p, 480)).collect();
        let found = find(&image, size(9, 6));
        let e = max_error(&found, &expected);
        assert!(e < 0.25, "after {turn} quarter turns: max error {e} px");
    }
}

#[test]
fn a_7x7_board_starts_at_a_black_corner_square_the_topmost_of_the_two() {
    // 8 × 8 squares: colour leaves the board's own order and its half turn; the topmost first
    // corner decides.
    for roll in [0.0, 20.0, 75.0, 110.0, 160.0, 200.0, 290.0] {
        assert_topmost_of_two_orders(
            BoardRender::looking_at(7, 7, 480, 480, 34.0, roll, 25.0, 30.0).unwrap(),
            size(7, 7),
            roll,
        );
    }
}

#[test]
fn an_8x6_board_starts_at_the_topmost_of_its_two_orders() {
    // 9 × 7 squares, all four corner squares black: colour cannot decide, the image rule does.
    for roll in [5.0, 80.0, 170.0, 260.0] {
        assert_topmost_of_two_orders(
            BoardRender::looking_at(8, 6, 640, 480, 34.0, roll, 30.0, 45.0).unwrap(),
            size(8, 6),
            roll,
        );
    }
}

/// Of the board's order and its half turn, the one whose first corner is higher in the image is
/// found (to 0.25 px).
fn assert_topmost_of_two_orders(board: BoardRender, board_size: BoardSize, roll: f64) {
    let truth = board.corners().unwrap();
    let turned = half_turn(&truth);
    let expected = if truth[0].y <= turned[0].y {
        truth
    } else {
        turned
    };
    let found = find(&board.render().unwrap(), board_size);
    let e = max_error(&found, &expected);
    assert!(e < 0.25, "roll {roll}°: max error {e} px");
}

#[test]
fn rows_hold_as_many_corners_as_the_columns_asked_for() {
    let board = BoardRender::looking_at(9, 6, 640, 480, 36.0, 10.0, 20.0, 0.0).unwrap();
    let truth = board.corners().unwrap();
    let image = board.render().unwrap();
    let found = find(&image, size(6, 9));
    assert_eq!(found.len(), 54);
    // Along a row of the 6x9 order is one step along a column of the board (9 corners apart
    // in its own order), and every corner is one of the board's.
    let index = |p: &Vector2<f64>| {
        truth
            .iter()
            .position(|t| (t - p).norm() < 0.2)
            .unwrap_or_else(|| panic!("{p} is no corner of the board"))
    };
    let (a, b, c) = (index(&found[0]), index(&found[1]), index(&found[6]));
    assert_eq!(a.abs_diff(b), 9, "row step");
    assert_eq!(a.abs_diff(c), 1, "next row");
}

#[test]
fn a_steep_soft_distorted_unevenly_lit_low_contrast_board_is_found() {
    let mut board = BoardRender::looking_at(9, 6, 800, 600, 42.0, 20.0, 60.0, 10.0).unwrap();
    board.distortion = -0.12;
    board.blur_sigma = 1.8;
    board.noise_sigma = 3.0;
    board.light_gradient = 0.9;
    board.black = 70.0;
    board.white = 140.0;
    board.background = 60.0;
    let truth = board.corners().unwrap();
    let found = find(&board.render().unwrap(), size(9, 6));
    let e = max_error(&found, &truth);
    assert!(e < 0.4, "max error {e} px");
}

#[test]
fn a_board_partly_out_of_the_frame_is_refused() {
    let board = BoardRender::looking_at(9, 6, 640, 480, 44.0, 0.0, 10.0, 0.0).unwrap();
    // Shift it right until its last column of inner corners is out of view.
    let corners = board.corners().unwrap();
    let right = corners.iter().map(|p| p.x).fold(0.0, f64::max);
    let shift = 640.0 - right + 10.0;
    let mut moved = board.clone();
    moved.homography =
        Matrix3::new(1.0, 0.0, shift, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0) * board.homography;
    let result = find_chessboard(
        &moved.render().unwrap(),
        size(9, 6),
        &ChessboardOptions::default(),
    );
    match result {
        Err(ChessboardError::NotFound {
            wanted,
            largest: Some(largest),
        }) => {
            assert_eq!(wanted, size(9, 6));
            assert!(largest.count() < 54, "{largest}");
        }
        other => panic!("expected NotFound with a partial grid, got {other:?}"),
    }
}

#[test]
fn a_board_of_another_size_is_refused() {
    let board = BoardRender::looking_at(9, 6, 640, 480, 36.0, 0.0, 20.0, 0.0).unwrap();
    let image = board.render().unwrap();
    for other in [size(8, 6), size(9, 7), size(7, 7)] {
        let r = find_chessboard(&image, other, &ChessboardOptions::default());
        assert!(
            matches!(r, Err(ChessboardError::NotFound { .. })),
            "{other}: {r:?}"
        );
    }
}

#[test]
fn blank_dark_and_noise_images_are_refused_quickly() {
    let options = ChessboardOptions::default();
    let blank = Image::filled(640, 480, PixelFormat::Gray, &[128]).unwrap();
    let black = Image::filled(640, 480, PixelFormat::Rgb, &[0, 0, 0]).unwrap();
    for (name, image) in [("blank", &blank), ("black", &black)] {
        let r = find_chessboard(image, size(9, 6), &options);
        assert_eq!(r, Err(ChessboardError::NoCorners), "{name}");
    }
    // A large dark photo with sensor noise (the case of opencv#23558): an error, at once.
    let mut state = 0x9e37_79b9_u32;
    let dark = Image::from_fn(4000, 3000, PixelFormat::Gray, |_, _, p| {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        p[0] = 3 + (state % 5) as u8;
    })
    .unwrap();
    let t = Instant::now();
    let r = find_chessboard(&dark, size(9, 6), &options);
    println!("dark 4000×3000 with noise: {r:?} in {:?}", t.elapsed());
    assert!(r.is_err());
    // A board too dark to tell black from white (contrast 6 grey levels).
    let mut dim = BoardRender::looking_at(9, 6, 640, 480, 36.0, 0.0, 0.0, 0.0).unwrap();
    (dim.black, dim.white, dim.background, dim.noise_sigma) = (2.0, 8.0, 1.0, 1.0);
    assert!(find_chessboard(&dim.render().unwrap(), size(9, 6), &options).is_err());
}

#[test]
fn subpixel_error_scales_with_the_square_and_beats_a_fixed_11x11_window() {
    // Renders with exact corners (8 × 8 supersampled), blur σ = 1 px, noise σ = 2 grey levels,
    // contrast 190, tilted 35°.
    println!("square px | RMS px: window 0.6 × square | fixed ±5 (11 × 11) | no refinement");
    for (square, width, height) in [
        (12.0, 320, 240),
        (22.0, 400, 300),
        (40.0, 640, 480),
        (80.0, 800, 600),
    ] {
        let (cols, rows) = if square > 50.0 { (6, 4) } else { (9, 6) };
        let mut board =
            BoardRender::looking_at(cols, rows, width, height, square, 12.0, 35.0, 30.0).unwrap();
        board.blur_sigma = 1.0;
        board.noise_sigma = 2.0;
        board.supersample = 8;
        board.seed = 7;
        let image = board.render().unwrap();
        let truth = board.corners().unwrap();
        let run = |subpixel| {
            let o = ChessboardOptions {
                subpixel,
                ..ChessboardOptions::default()
            };
            rms(
                &find_chessboard(&image, size(cols, rows), &o)
                    .unwrap()
                    .corners,
                &truth,
            )
        };
        let (auto, fixed, off) = (
            run(ChessboardOptions::default().subpixel),
            run(SubpixelWindow::Fixed(5.0)),
            run(SubpixelWindow::Off),
        );
        println!("{square:9} | {auto:.4} | {fixed:.4} | {off:.4}");
        assert!(auto < 0.05, "{square} px: {auto}");
        assert!(auto <= fixed, "{square} px: {auto} vs fixed {fixed}");
        if square >= 22.0 {
            assert!(auto < 0.7 * fixed, "{square} px: {auto} vs fixed {fixed}");
        }
    }
}

fn data(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../data")
        .join(path)
}

#[test]
fn every_webcam_board_is_found_and_ordered_consistently() {
    // 7x7 inner corners (8 × 8 squares): corner 0 is at a black corner square, the topmost of
    // the two such; the first rows of all ten views run the same way.
    let names = [
        "left00", "left01", "left02", "left03", "left04", "right00", "right01", "right02",
        "right03", "right04",
    ];
    let mut directions = Vec::new();
    for name in names {
        let path = data(&format!("webcam-7x7/{name}.jpg"));
        let image = docam::io::read_image(&path, &Default::default())
            .unwrap()
            .image;
        let t = Instant::now();
        let board = find_chessboard(&image, size(7, 7), &ChessboardOptions::default())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        println!(
            "{name}: found in {:?}, square {:.1} px",
            t.elapsed(),
            board.square_px
        );
        let c = &board.corners;
        assert_eq!(c.len(), 49);
        // The cell at corner 0 is darker than its two neighbours along the first row and column.
        let grey = |ks: [usize; 4]| {
            let m = ks.iter().map(|&k| c[k]).sum::<Vector2<f64>>() / 4.0;
            f64::from(image.pixel(m.x.round() as u32, m.y.round() as u32).unwrap()[0])
        };
        let first = grey([0, 1, 7, 8]);
        assert!(
            first + 20.0 < grey([1, 2, 8, 9]) && first + 20.0 < grey([7, 8, 14, 15]),
            "{name}"
        );
        assert!(
            c[0].y < c[48].y,
            "{name}: corner 0 is the topmost of the two black corners"
        );
        directions.push((c[6] - c[0]).normalize());
    }
    for (a, da) in names.iter().zip(&directions) {
        for (b, db) in names.iter().zip(&directions) {
            assert!(
                da.dot(db) > 0.8,
                "first rows of {a} and {b} run differently: {da} vs {db}"
            );
        }
    }
}

fn read_points(path: &PathBuf) -> Vec<Vector2<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    let v: Vec<f64> = text
        .split_whitespace()
        .map(|t| t.parse().unwrap())
        .collect();
    v.chunks_exact(2)
        .map(|c| Vector2::new(c[0], c[1]))
        .collect()
}

#[test]
fn zhangs_model_is_the_square_grid_of_side_half_an_inch_and_pitch_8_9ths() {
    let model = read_points(&data("zhang/Model.txt"));
    let ours = square_grid_points(size(8, 8), 0.5, 0.888889);
    assert!(max_error(&ours, &model) < 1e-5);
}

#[test]
fn zhangs_square_corners_are_found_in_the_order_of_his_data_files() {
    for i in 1..=5 {
        let path = data(&format!("zhang/images/CalibIm{i}.png"));
        let image = docam::io::read_image(&path, &Default::default())
            .unwrap()
            .image;
        let truth = read_points(&data(&format!("zhang/data{i}.txt")));
        let t = Instant::now();
        let grid =
            find_square_grid(&image, size(8, 8)).unwrap_or_else(|e| panic!("image {i}: {e}"));
        let (r, m) = (rms(&grid.corners, &truth), max_error(&grid.corners, &truth));
        println!(
            "CalibIm{i}: {:?}, RMS {r:.3} px, max {m:.3} px from data{i}.txt",
            t.elapsed()
        );
        assert!(r < 0.3 && m < 1.0, "image {i}: RMS {r}, max {m}");
    }
}

#[test]
fn a_square_grid_of_another_size_or_a_chessboard_is_refused() {
    let path = data("zhang/images/CalibIm1.png");
    let image = docam::io::read_image(&path, &Default::default())
        .unwrap()
        .image;
    let r = find_square_grid(&image, size(8, 7));
    assert_eq!(
        r.err(),
        Some(ChessboardError::SquareCount {
            found: 64,
            wanted: 56
        })
    );
    let blank = Image::filled(320, 240, PixelFormat::Gray, &[200]).unwrap();
    assert_eq!(
        find_square_grid(&blank, size(8, 8)).err(),
        Some(ChessboardError::NoCorners)
    );
}

#[test]
fn a_large_photo_is_searched_on_a_downscaled_copy_and_refined_at_full_resolution() {
    // 2000 × 1500: a working copy downscaled by 2; squares of 90 px at full resolution.
    let mut board = BoardRender::looking_at(9, 6, 2000, 1500, 90.0, 8.0, 30.0, 60.0).unwrap();
    board.supersample = 2;
    board.blur_sigma = 2.0;
    board.noise_sigma = 2.0;
    let truth = board.corners().unwrap();
    let image = board.render().unwrap();
    let t = Instant::now();
    let found = find_chessboard(&image, size(9, 6), &ChessboardOptions::default()).unwrap();
    println!("2000 × 1500: found in {:?}", t.elapsed());
    let e = max_error(&found.corners, &truth);
    assert!(e < 0.15, "max error {e} px");
    assert!((found.square_px - 90.0).abs() < 20.0, "{}", found.square_px);
}
