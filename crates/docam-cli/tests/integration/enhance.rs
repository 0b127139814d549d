//! `docam scan --mode`: the enhancement chosen on the command line, and named in the report.

use crate::common;
use crate::common::docam;

use std::path::{Path, PathBuf};

use docam::image::{Image, PixelFormat};
use docam::io::{self, PngOptions, ReadOptions};

fn workdir(name: &str) -> PathBuf {
    common::workdir("enhance", name)
}

/// A frontal photo: a 400 × 300 px page, lit from 120 on the left to 230 on the right, with dark
/// bars, on a dark desk; the page's corners as a `--corners` argument.
fn write_photo(path: &Path) -> &'static str {
    let photo = Image::from_fn(600, 500, PixelFormat::Rgb, |x, y, p| {
        let on_page = (100..500).contains(&x) && (100..400).contains(&y);
        let light = 120 + (x.saturating_sub(100) * 110 / 400).min(110);
        let bar = (y / 10) % 4 == 0 && (150..450).contains(&x) && (150..350).contains(&y);
        let v = if !on_page {
            30
        } else if bar {
            light / 8
        } else {
            light
        };
        p.fill(v as u8);
    })
    .unwrap();
    io::write_png(path, &photo, &PngOptions::default()).unwrap();
    "99.5,99.5 499.5,99.5 499.5,399.5 99.5,399.5"
}

fn report_mode(dir: &Path) -> String {
    let text = std::fs::read_to_string(dir.join("r.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    json[0]["mode"].as_str().unwrap().to_owned()
}

#[test]
fn the_default_mode_is_color_a_white_page() {
    let dir = workdir("default");
    let corners = write_photo(&dir.join("p.png"));
    let out = docam(
        &dir,
        &[
            "scan",
            "p.png",
            "--corners",
            corners,
            "--paper",
            "none",
            "--focal",
            "800",
            "-o",
            "out.png",
            "--report",
            "r.json",
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(report_mode(&dir), "color");
    let page = io::read_image(dir.join("out.png"), &ReadOptions::default())
        .unwrap()
        .image;
    // Paper at both ends of the light's range is white.
    assert_eq!(page.pixel(10, 10), Some(&[255u8, 255, 255][..]));
    assert_eq!(
        page.pixel(page.width() - 10, 10),
        Some(&[255u8, 255, 255][..])
    );
}

#[test]
fn mode_bw_writes_a_grey_page_of_black_and_white_only() {
    let dir = workdir("bw");
    let corners = write_photo(&dir.join("p.png"));
    let out = docam(
        &dir,
        &[
            "scan",
            "p.png",
            "--corners",
            corners,
            "--paper",
            "none",
            "--focal",
            "800",
            "--mode",
            "bw",
            "-o",
            "out.png",
            "--report",
            "r.json",
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(report_mode(&dir), "bw");
    let page = io::read_image(dir.join("out.png"), &ReadOptions::default())
        .unwrap()
        .image;
    assert_eq!(page.format(), PixelFormat::Gray);
    assert!(page.data().iter().all(|&v| v == 0 || v == 255));
    assert!(page.data().contains(&0) && page.data().contains(&255));
}

#[test]
fn mode_photo_keeps_the_light_and_an_unknown_mode_is_a_usage_error() {
    let dir = workdir("photo");
    let corners = write_photo(&dir.join("p.png"));
    let out = docam(
        &dir,
        &[
            "scan",
            "p.png",
            "--corners",
            corners,
            "--paper",
            "none",
            "--focal",
            "800",
            "--mode",
            "photo",
            "-o",
            "out.png",
            "--report",
            "r.json",
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(report_mode(&dir), "photo");
    let page = io::read_image(dir.join("out.png"), &ReadOptions::default())
        .unwrap()
        .image;
    assert!(page.pixel(10, 150).unwrap()[0] < 135);
    let bad = docam(
        &dir,
        &["scan", "p.png", "--corners", corners, "--mode", "sepia"],
    );
    assert_eq!(bad.status.code(), Some(2));
}
