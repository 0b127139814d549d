//! Requests too large to carry out are errors naming the limit: a huge `--dpi`, too many
//! `--threads`, huge or endless input files, absurd camera files. No abort, no backtrace.

use std::path::{Path, PathBuf};
use std::process::Output;

use crate::common;
use crate::common::{docam, stderr_of};

fn workdir(name: &str) -> PathBuf {
    common::workdir("limits", name)
}

/// The one line of a clear failure: the exit code, the message, and no trace of a panic or an
/// allocation failure.
fn assert_clean_failure(out: &Output, code: i32, needle: &str) {
    let err = stderr_of(out);
    assert_eq!(out.status.code(), Some(code), "{err}");
    assert!(err.contains(needle), "{needle:?} not in {err}");
    for trace in ["panicked", "backtrace", "memory allocation"] {
        assert!(!err.contains(trace), "{err}");
    }
}

#[test]
fn a_huge_dpi_exits_1_naming_the_limit_and_a_dpi_that_fits() {
    let dir = workdir("dpi");
    for dpi in ["100000", "1e300"] {
        let out = docam(&dir, &["scan", "--dpi", dpi, "-o", "page.png"]);
        assert_clean_failure(
            &out,
            1,
            "above the limit of 200.0 Mpx: lower the dpi to at most",
        );
        assert!(!dir.join("page.png").exists());
    }
}

#[test]
fn too_many_threads_is_a_usage_error() {
    let dir = workdir("threads");
    for command in ["scan", "undistort"] {
        let out = docam(&dir, &[command, "--threads", "100000000"]);
        assert_clean_failure(&out, 2, "at most 1024 threads");
        assert_eq!(stderr_of(&out).trim_end().lines().count(), 1);
    }
}

/// The sample page's corners as the report gives them.
fn sample_corners(dir: &Path) -> String {
    let out = docam(dir, &["scan", "--report", "sample.json", "-o", "first.png"]);
    assert!(out.status.success(), "{}", stderr_of(&out));
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("sample.json")).unwrap()).unwrap();
    let corners = report[0]["corners"].as_array().unwrap();
    let values: Vec<String> = corners
        .iter()
        .flat_map(|c| c.as_array().unwrap().iter().map(ToString::to_string))
        .collect();
    values.join(",")
}

#[test]
fn a_corners_file_of_two_million_lines_is_read() {
    let dir = workdir("million");
    let corners = sample_corners(&dir);
    std::fs::copy(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../examples/sample-page.jpg"
        ),
        dir.join("photo.jpg"),
    )
    .unwrap();
    let mut csv = String::from("input,x1,y1,x2,y2,x3,y3,x4,y4\n");
    for n in 0..2_000_000 {
        csv.push_str(&format!("IMG_{n}.jpg,1,2,3,4,5,6,7,8\n"));
    }
    csv.push_str(&format!("photo.jpg,{corners}\n"));
    std::fs::write(dir.join("corners.csv"), csv).unwrap();
    let out = docam(
        &dir,
        &[
            "scan",
            "photo.jpg",
            "--corners-from",
            "corners.csv",
            "-o",
            "page.png",
        ],
    );
    assert!(out.status.success(), "{}", stderr_of(&out));
    assert!(dir.join("page.png").exists());
}

#[test]
fn a_text_file_above_the_size_limit_or_endless_is_refused() {
    let dir = workdir("textsize");
    let huge = dir.join("huge.csv");
    // Sparse: the size is checked before a byte is read.
    std::fs::File::create(&huge)
        .unwrap()
        .set_len(docam::io::MAX_TEXT_FILE_BYTES + 1)
        .unwrap();
    let huge = huge.to_str().unwrap();
    for args in [
        vec!["scan", "--corners-from", huge],
        vec!["scan", "--camera", huge],
        vec!["scan", "--corners-from", "/dev/zero"],
        vec!["calibrate", "--points", huge, "--image-size", "640x480"],
    ] {
        let out = docam(&dir, &args);
        let code = if args[0] == "scan" { 2 } else { 1 };
        assert_clean_failure(&out, code, "larger than the limit of 256 MiB");
    }
}

#[test]
fn camera_files_with_absurd_values_are_refused_in_one_line() {
    let dir = workdir("camera");
    let json = |k: &str, d: &str| {
        format!(
            r#"{{"camera_matrix": [{k}], "distortion_coefficients": [{d}],
                "image_width": 1600, "image_height": 1200}}"#
        )
    };
    let files = [
        ("f1e300.json", json("1e300, 0, 800, 0, 1e300, 600, 0, 0, 1", "0, 0, 0, 0, 0")),
        ("c1e300.json", json("1500, 0, 1e300, 0, 1500, 1e300, 0, 0, 1", "0, 0, 0, 0, 0")),
        ("f1e999.json", json("1e999, 0, 800, 0, 1500, 600, 0, 0, 1", "0, 0, 0, 0, 0")),
        ("zero.json", json("0, 0, 800, 0, 0, 600, 0, 0, 1", "0, 0, 0, 0, 0")),
        (
            "nan.yaml",
            "%YAML:1.0\n---\nimage_width: 1600\nimage_height: 1200\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ .nan, 0., 800., 0., 1500., 600., 0., 0., 1. ]\ndistortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ 0., 0., 0., 0., 0. ]\n".to_owned(),
        ),
        (
            "inf.yaml",
            "image_width: 1600\nimage_height: 1200\ncamera_name: x\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: [1500, 0, 800, 0, .inf, 600, 0, 0, 1]\ndistortion_model: plumb_bob\ndistortion_coefficients:\n  rows: 1\n  cols: 5\n  data: [0, 0, 0, 0, 0]\n".to_owned(),
        ),
    ];
    for (name, text) in files {
        std::fs::write(dir.join(name), text).unwrap();
        let out = docam(&dir, &["scan", "--camera", name, "-o", "page.png"]);
        assert_clean_failure(&out, 2, "--camera");
        assert_eq!(stderr_of(&out).trim_end().lines().count(), 1, "{name}");
        assert!(!dir.join("page.png").exists(), "{name}");
    }
}

#[test]
fn merging_more_pages_than_one_pdf_holds_is_a_usage_error_before_any_scan() {
    let dir = workdir("merge");
    let inputs: Vec<String> = (0..5001).map(|k| format!("missing-{k}.jpg")).collect();
    let mut args = vec!["scan", "--merge"];
    args.extend(inputs.iter().map(String::as_str));
    let out = docam(&dir, &args);
    assert_clean_failure(&out, 2, "at most 5000 pages into one PDF");
    assert!(!dir.join("scan.pdf").exists());
}
