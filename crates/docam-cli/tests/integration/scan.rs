//! `docam scan` run as a user would, on photos rendered by the test from a known page and camera.

use crate::common;
use crate::common::{docam, stderr_of};

use std::path::{Path, PathBuf};

use docam::camera::{EulerZyz, Intrinsics};
use docam::image::{Image, PixelFormat};
use docam::io::{self, PngOptions, ReadOptions};
use docam::orient::{OrientOptions, Rotation, detect_orientation};
use docam::warp::{WarpOptions, warp};
use nalgebra::{Matrix3, Vector2, Vector3};

const FOCAL: f64 = 1400.0;

fn workdir(name: &str) -> PathBuf {
    common::workdir("scan", name)
}

/// Writes a 1600 × 1200 PNG photo of an A4 page (210 × 297 units, a checkerboard of 15 units) on
/// a green desk, tilted by `tilt`, and returns its corners (TL, TR, BR, BL) as a `--corners`
/// argument.
fn write_photo(path: &Path, tilt: f64) -> String {
    write_photo_with(
        path,
        tilt,
        |x, y| if (x / 15 + y / 15) % 2 == 0 { 40 } else { 230 },
        [20, 60, 30, 255],
    )
}

/// [`write_photo`] of a page of grey levels `paper(x, y)` on a desk of colour `desk`.
fn write_photo_with(
    path: &Path,
    tilt: f64,
    paper: impl Fn(u32, u32) -> u8,
    desk: [u8; 4],
) -> String {
    let (pw, ph) = (210u32, 297u32);
    let page = Image::from_fn(pw, ph, PixelFormat::Rgb, |x, y, p| p.fill(paper(x, y))).unwrap();
    let aspect = f64::from(ph) / f64::from(pw);
    let (a, b) = (1.0 / aspect.hypot(1.0), aspect / aspect.hypot(1.0));
    let (w, h) = (f64::from(pw), f64::from(ph));
    let to_frame = Matrix3::new(
        2.0 * a / w,
        0.0,
        -a + a / w,
        0.0,
        2.0 * b / h,
        -b + b / h,
        0.0,
        0.0,
        1.0,
    );
    let k = Intrinsics {
        fx: FOCAL,
        fy: FOCAL,
        skew: 0.0,
        cx: 799.5,
        cy: 599.5,
    };
    let q = EulerZyz {
        phi: 0.4,
        theta: tilt,
        gamma: -0.3,
    }
    .rotation();
    let g = k.matrix() * hom::reference_plane(&q, &Vector3::new(0.0, 0.0, 2.5)) * to_frame;
    let photo = warp(
        &page,
        &g.try_inverse().unwrap(),
        1600,
        1200,
        &WarpOptions {
            fill: desk,
            ..WarpOptions::default()
        },
    )
    .unwrap();
    io::write_png(path, &photo, &PngOptions::default()).unwrap();
    let at = |x: f64, y: f64| hom::project(&g, &Vector2::new(x, y)).unwrap();
    [
        at(-0.5, -0.5),
        at(w - 0.5, -0.5),
        at(w - 0.5, h - 0.5),
        at(-0.5, h - 0.5),
    ]
    .iter()
    .map(|c| format!("{},{}", c.x, c.y))
    .collect::<Vec<_>>()
    .join(" ")
}

#[test]
fn a_page_found_with_a_low_confidence_is_written_with_a_warning_to_check_its_corners() {
    let dir = workdir("low-confidence");
    // A blank page 2 grey levels from the desk in red and green: found, but with a contrast
    // (2.8 levels) below what the detector calls full.
    write_photo_with(
        &dir.join("faint.png"),
        0.5,
        |_, _| 200,
        [198, 198, 200, 255],
    );
    let out = docam(
        &dir,
        &[
            "scan",
            "faint.png",
            "-o",
            "faint-page.png",
            "--report",
            "r.json",
        ],
    );
    assert!(out.status.success(), "{}", stderr_of(&out));
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("r.json")).unwrap()).unwrap();
    let confidence = report[0]["detection"]["confidence"].as_f64().unwrap();
    assert!(confidence < 0.5, "confidence {confidence}");
    let warning =
        format!("warning: faint.png: the page was found with a low confidence ({confidence:.2})");
    assert!(stderr_of(&out).contains(&warning), "{}", stderr_of(&out));
    assert!(dir.join("faint-page.png").exists());

    // A page that stands out from its desk gets no warning.
    write_photo(&dir.join("clear.png"), 0.5);
    let out = docam(&dir, &["scan", "clear.png", "-o", "clear-page.png"]);
    assert!(out.status.success(), "{}", stderr_of(&out));
    assert!(!stderr_of(&out).contains("warning"), "{}", stderr_of(&out));
}

fn image_size(path: &Path) -> (u32, u32) {
    let decoded = io::read_image(path, &ReadOptions::default()).unwrap();
    (decoded.image.width(), decoded.image.height())
}

#[test]
fn scan_writes_the_page_at_its_paper_size_and_a_report() {
    let dir = workdir("one");
    let corners = write_photo(&dir.join("photo.png"), 0.7);
    let out = docam(
        &dir,
        &[
            "scan",
            "photo.png",
            "--corners",
            &corners,
            "--focal",
            "1400",
            "-o",
            "page.png",
            "--report",
            "r.json",
            "--interpolation",
            "bicubic",
        ],
    );
    assert!(out.status.success(), "{}", stderr_of(&out));
    assert!(String::from_utf8_lossy(&out.stdout).contains("wrote page.png"));
    assert_eq!(image_size(&dir.join("page.png")), (2480, 3508)); // A4 at 300 dpi
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("r.json")).unwrap()).unwrap();
    let page = &report[0];
    assert_eq!(page["input"], "photo.png");
    assert_eq!(page["image"]["width"], 1600);
    assert_eq!(page["corners_source"], "given");
    assert_eq!(page["focal"]["source"], "given");
    assert_eq!(page["paper"]["name"], "a4");
    assert!((page["measured_aspect"].as_f64().unwrap() / (297.0 / 210.0) - 1.0).abs() < 1e-9);
    assert!((page["plane"]["theta"].as_f64().unwrap() - 0.7).abs() < 1e-9);
    assert_eq!(page["output"]["width"], 2480);
    assert_eq!(page["output"]["dpi"], 300.0);
    assert!(page["timing_ms"]["rectify"].as_f64().unwrap() >= 0.0);
}

#[test]
fn a_batch_goes_on_past_a_bad_file_names_it_and_exits_non_zero() {
    let dir = workdir("batch");
    let c1 = write_photo(&dir.join("a.png"), 0.5);
    std::fs::write(dir.join("b.png"), b"not an image").unwrap();
    let c3 = write_photo(&dir.join("c.png"), 0.9);
    std::fs::write(
        dir.join("corners.csv"),
        format!(
            "input,x1,y1,x2,y2,x3,y3,x4,y4\na.png,{}\nc.png,{}\n",
            c1.replace(' ', ","),
            c3.replace(' ', ",")
        ),
    )
    .unwrap();
    std::fs::create_dir_all(dir.join("out")).unwrap();
    std::fs::write(dir.join("out/b-scan.png"), b"old").unwrap();
    let out = docam(
        &dir,
        &[
            "scan",
            "a.png",
            "b.png",
            "c.png",
            "--corners-from",
            "corners.csv",
            "--focal",
            "1400",
            "-o",
            "out",
            "--report",
            "r.json",
        ],
    );
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr_of(&out).contains("b.png"), "{}", stderr_of(&out));
    assert_eq!(image_size(&dir.join("out/a-scan.png")), (2480, 3508));
    assert_eq!(image_size(&dir.join("out/c-scan.png")), (2480, 3508));
    assert_eq!(
        std::fs::read(dir.join("out/b-scan.png")).unwrap(),
        b"old",
        "an existing output is never clobbered by a failure"
    );
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("r.json")).unwrap()).unwrap();
    assert_eq!(report.as_array().unwrap().len(), 3);
    assert_eq!(report[1]["input"], "b.png");
    assert!(report[1]["error"].is_string());
}

#[test]
fn merge_writes_one_pdf_in_input_order() {
    let dir = workdir("merge");
    let c1 = write_photo(&dir.join("a.png"), 0.4);
    let c2 = write_photo(&dir.join("b.png"), 0.8);
    let table = format!(
        r#"{{"a.png": {}, "b.png": {}}}"#,
        json_corners(&c1),
        json_corners(&c2)
    );
    std::fs::write(dir.join("corners.json"), table).unwrap();
    let out = docam(
        &dir,
        &[
            "scan",
            "a.png",
            "b.png",
            "--corners-from",
            "corners.json",
            "--merge",
            "-o",
            "both.pdf",
        ],
    );
    assert!(out.status.success(), "{}", stderr_of(&out));
    let pdf = std::fs::read(dir.join("both.pdf")).unwrap();
    assert!(pdf.starts_with(b"%PDF-"));
    let count = |needle: &[u8]| pdf.windows(needle.len()).filter(|w| *w == needle).count();
    assert_eq!(
        count(b"/Type /Page") - count(b"/Type /Pages"),
        2,
        "two pages"
    );
}

fn json_corners(arg: &str) -> String {
    let pts: Vec<String> = arg.split(' ').map(|p| format!("[{p}]")).collect();
    format!("[{}]", pts.join(","))
}

#[test]
fn bad_arguments_exit_with_code_2_and_one_line() {
    let dir = workdir("args");
    let corners = write_photo(&dir.join("photo.png"), 0.5);
    for (args, needle) in [
        (
            vec!["scan", "photo.png", "--corners", &corners, "--dpi", "0"],
            "--dpi",
        ),
        (
            vec!["scan", "photo.png", "--corners", &corners, "--paper", "a3"],
            "a3",
        ),
        (
            vec!["scan", "photo.png", "--corners", "1,2 3,4 5,6"],
            "4 points",
        ),
        (
            vec!["scan", "photo.png", "--corners", &corners, "--focal", "-3"],
            "--focal",
        ),
        (
            vec![
                "scan",
                "photo.png",
                "--corners",
                &corners,
                "--merge",
                "--format",
                "png",
            ],
            "--merge",
        ),
    ] {
        let out = docam(&dir, &args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr_of(&out));
        let err = stderr_of(&out);
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains(needle), "{err}");
    }
}

#[test]
fn corners_that_are_no_page_fail_with_code_1() {
    let dir = workdir("nopage");
    write_photo(&dir.join("photo.png"), 0.5);
    let out = docam(
        &dir,
        &[
            "scan",
            "photo.png",
            "--corners",
            "0,0 100,0 200,0 50,80",
            "-o",
            "x.png",
        ],
    );
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr_of(&out).contains("collinear"), "{}", stderr_of(&out));
    assert!(!dir.join("x.png").exists());
}

#[test]
fn scan_with_no_input_scans_the_built_in_sample_and_says_where() {
    let dir = workdir("sample");
    let out = docam(&dir, &["scan", "--report", "r.json"]);
    assert!(out.status.success(), "{}", stderr_of(&out));
    assert!(String::from_utf8_lossy(&out.stdout).contains("wrote sample-page-scan.png"));
    assert!(dir.join("sample-page-scan.png").exists());
    // the detected corners are the ground truth's (examples/sample-page.json), up to where the
    // cycle starts: the report's TL is the photo's top, the ground truth's is the print's
    let truth: serde_json::Value =
        serde_json::from_str(include_str!("../../../../examples/sample-page.json")).unwrap();
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("r.json")).unwrap()).unwrap();
    assert_eq!(report[0]["corners_source"], "detected");
    let point =
        |v: &serde_json::Value| Vector2::new(v[0].as_f64().unwrap(), v[1].as_f64().unwrap());
    let found: Vec<_> = (0..4).map(|k| point(&report[0]["corners"][k])).collect();
    let expected: Vec<_> = (0..4).map(|k| point(&truth["corners"][k])).collect();
    let worst = (0..4)
        .map(|shift| {
            (0..4)
                .map(|k| (found[k] - expected[(k + shift) % 4]).norm())
                .fold(0.0, f64::max)
        })
        .fold(f64::INFINITY, f64::min);
    assert!(worst < 1.0, "corner error {worst:.2} px");
    assert_eq!(report[0]["paper"]["name"], "a4");

    // The page lies sideways in the photo (its printed top to the right); --orient auto (the
    // default) writes it upright: portrait, the printed top-left corner at the output's top left.
    assert_eq!(image_size(&dir.join("sample-page-scan.png")), (2480, 3508));
    assert_eq!(report[0]["orientation"]["policy"], "auto");
    assert_eq!(report[0]["orientation"]["found"], true);
    assert!(
        report[0]["orientation"]["confidence"].as_f64().unwrap() > 0.3,
        "{}",
        report[0]["orientation"]
    );
    assert_eq!(
        (
            report[0]["output"]["width"].as_u64(),
            report[0]["output"]["height"].as_u64()
        ),
        (Some(2480), Some(3508))
    );
    assert_eq!(
        (
            report[0]["paper"]["width_mm"].as_f64(),
            report[0]["paper"]["height_mm"].as_f64()
        ),
        (Some(210.0), Some(297.0))
    );
    let top_left = report[0]["output"]["top_left_corner"].as_u64().unwrap() as usize;
    assert!(
        (found[top_left] - expected[0]).norm() < 1.0,
        "the output's top-left corner is the printed top-left"
    );
    let rotation = report[0]["orientation"]["rotation"].as_u64().unwrap() as usize;
    assert_eq!(top_left, (4 - rotation / 90) % 4);
    // A second pass over the output finds it upright.
    let page = io::read_image(dir.join("sample-page-scan.png"), &ReadOptions::default())
        .unwrap()
        .image;
    let again = detect_orientation(&page, &OrientOptions::default());
    assert_eq!(again.rotation, Some(Rotation::None), "{again:?}");
}

#[test]
fn orient_none_keeps_the_sample_as_it_lay_in_the_photo() {
    let dir = workdir("sample-none");
    let out = docam(
        &dir,
        &[
            "scan", "--orient", "none", "--mode", "gray", "--report", "r.json",
        ],
    );
    assert!(out.status.success(), "{}", stderr_of(&out));
    assert_eq!(
        image_size(&dir.join("sample-page-scan.png")),
        (3508, 2480),
        "sideways, as in the photo"
    );
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("r.json")).unwrap()).unwrap();
    assert_eq!(report[0]["orientation"]["policy"], "none");
    assert_eq!(report[0]["orientation"]["rotation"], 0);
    assert!(report[0]["orientation"]["confidence"].is_null());
    assert_eq!(report[0]["output"]["top_left_corner"], 0);
    assert_eq!(
        (
            report[0]["paper"]["width_mm"].as_f64(),
            report[0]["paper"]["height_mm"].as_f64()
        ),
        (Some(297.0), Some(210.0))
    );
    let page = io::read_image(dir.join("sample-page-scan.png"), &ReadOptions::default())
        .unwrap()
        .image;
    let found = detect_orientation(&page, &OrientOptions::default());
    assert_eq!(
        found.rotation,
        Some(Rotation::Cw270),
        "its printed top at the right, the text running down: {found:?}"
    );
}

#[test]
fn the_sample_as_pdf_is_a_portrait_a4_page_holding_the_upright_image() {
    let dir = workdir("sample-pdf");
    let out = docam(
        &dir,
        &[
            "scan", "--format", "pdf", "-o", "page.pdf", "--mode", "gray",
        ],
    );
    assert!(out.status.success(), "{}", stderr_of(&out));
    let pdf = std::fs::read(dir.join("page.pdf")).unwrap();
    let text = String::from_utf8_lossy(&pdf);
    let start = text.find("/MediaBox [").unwrap() + "/MediaBox [".len();
    let inner = &text[start..start + text[start..].find(']').unwrap()];
    let v: Vec<f64> = inner
        .split_whitespace()
        .map(|t| t.parse().unwrap())
        .collect();
    // A4 portrait in points: 210 × 297 mm.
    assert!(
        (v[2] - 210.0 / 25.4 * 72.0).abs() < 0.01 && (v[3] - 297.0 / 25.4 * 72.0).abs() < 0.01,
        "{v:?}"
    );
    assert!(
        text.contains("/Width 2480") && text.contains("/Height 3508"),
        "the image is the upright page"
    );
}
