//! Scans a photo of a page as `docam scan PHOTO [--camera FILE]` does, with the library's defaults:
//! `cargo run --release -p docam --example scan_photo -- PHOTO [CAMERA_FILE]` writes
//! page-scan.png and prints the report.
use docam::scan::{FocalPolicy, Photo, ScanOptions, scan};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let photo = Photo::open(args.next().ok_or("usage: scan_photo PHOTO [CAMERA_FILE]")?)?;
    let mut options = ScanOptions::default();
    if let Some(file) = args.next() {
        options.focal = FocalPolicy::Lens(docam::io::read_camera_file(file.as_ref())?);
    }
    let scanned = scan(&photo, None, &options)?;
    docam::io::write_png("page-scan.png", &scanned.page, &Default::default())?;
    println!("{}", serde_json::to_string_pretty(&scanned.report)?);
    Ok(())
}
