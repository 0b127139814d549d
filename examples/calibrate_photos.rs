//! Calibrates a camera from photos of a chessboard (inner corners COLUMNSxROWS), as
//! `docam calibrate PHOTO... --board COLUMNSxROWS --square 1` does with the default k1k2 model:
//! `cargo run --release -p docam --example calibrate_photos -- 7x7 data/webcam-7x7/left0*.jpg`.
use docam::calib::{CalibrationOptions, PlanarView, calibrate};
use docam::detect::chessboard::{BoardSize, board_points, find_chessboard};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let size: BoardSize = args.first().ok_or("COLUMNSxROWS PHOTO...")?.parse()?;
    let (mut views, mut pixels) = (Vec::new(), (0, 0));
    for path in &args[1..] {
        let photo = docam::io::read_image(path, &Default::default())?.image;
        pixels = (photo.width(), photo.height());
        let image = find_chessboard(&photo, size, &Default::default())?.corners;
        let board = board_points(size, 1.0);
        views.push(PlanarView { board, image });
    }
    let result = calibrate(&views, pixels.0, pixels.1, &CalibrationOptions::default())?;
    println!("{:#?}\nRMS {:.3} px", result.camera, result.rms_px);
    println!("{:#?}", result.warnings);
    Ok(())
}
