//! `docam calibrate` run as a user would: on Zhang's data (data/zhang), on the real webcam
//! chessboard set (data/webcam-7x7), and with bad arguments.

use crate::common;
use crate::common::stderr_of;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data");

fn zhang_dir() -> PathBuf {
    Path::new(DATA).join("zhang")
}

fn webcam(camera: &str) -> Vec<String> {
    (0..5)
        .map(|i| {
            Path::new(DATA)
                .join(format!("webcam-7x7/{camera}{i:02}.jpg"))
                .display()
                .to_string()
        })
        .collect()
}

fn webcam_left() -> Vec<String> {
    webcam("left")
}

/// The arguments `--zhang Model.txt data1.txt … data5.txt`.
fn zhang_args() -> Vec<String> {
    let d = zhang_dir();
    let mut args = vec![
        "--zhang".to_owned(),
        d.join("Model.txt").display().to_string(),
    ];
    args.extend((1..=5).map(|i| d.join(format!("data{i}.txt")).display().to_string()));
    args
}

fn workdir(name: &str) -> PathBuf {
    common::workdir("calibrate", name)
}

fn docam<S: AsRef<str>>(dir: &Path, args: &[S]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_docam"))
        .current_dir(dir)
        .arg("calibrate")
        .args(args.iter().map(AsRef::as_ref))
        .output()
        .expect("the docam binary runs")
}

fn stdout_of(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn report(dir: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(dir.join("report.json")).expect("the report is written"))
        .expect("the report is JSON")
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("{v} is not a number"))
}

fn assert_relative(got: f64, want: f64, tolerance: f64, what: &str) {
    assert!(
        (got / want - 1.0).abs() <= tolerance,
        "{what}: {got} vs {want} (relative tolerance {tolerance})"
    );
}

fn assert_absolute(got: f64, want: f64, tolerance: f64, what: &str) {
    assert!(
        (got - want).abs() <= tolerance,
        "{what}: {got} vs {want} (tolerance {tolerance})"
    );
}

/// Zhang's published result with skew and k1, k2 (calibration-result-zhang-withdistortion.txt).
fn assert_zhangs_numbers(r: &Value) {
    let c = &r["camera"];
    assert_relative(num(&c["fx"]), 832.5, 1e-4, "alpha");
    assert_relative(num(&c["fy"]), 832.53, 1e-4, "beta");
    assert_absolute(num(&c["cx"]), 303.959, 0.01, "u0");
    assert_absolute(num(&c["cy"]), 206.585, 0.01, "v0");
    assert_relative(num(&c["k1"]), -0.228601, 1e-3, "k1");
    assert_relative(num(&c["k2"]), 0.190353, 1e-3, "k2");
    assert_relative(num(&c["skew"]), 0.204494, 0.02, "gamma");
    assert_absolute(num(&r["rms_px"]), 0.3364, 5e-5, "RMS");
}

#[test]
fn zhangs_data_with_skew_and_k1k2_reproduces_his_published_result() {
    let dir = workdir("zhang");
    let mut args = zhang_args();
    args.extend(["--skew", "--model", "k1k2", "--report", "report.json"].map(String::from));
    let out = docam(&dir, &args);
    assert!(out.status.success(), "{}", stderr_of(&out));
    let r = report(&dir);
    assert_zhangs_numbers(&r);
    assert_eq!(r["model"], "k1k2");
    assert_eq!(r["skew"], true);
    assert_eq!(r["images"].as_array().unwrap().len(), 5);
    assert!(
        r["images"]
            .as_array()
            .unwrap()
            .iter()
            .all(|i| i["found"] == true && i["corners"].as_array().unwrap().len() == 256)
    );
    assert!(r["std_dev"]["fx"].as_f64().is_some_and(|s| s > 0.0));
    assert!(
        r["std_dev"]["p1"].is_null(),
        "p1 is not estimated with k1k2"
    );

    let summary = stdout_of(&out);
    for line in [
        "fx   832.50 ±",
        "fy   832.53 ±",
        "cx   303.96 ±",
        "cy   206.59 ±",
        "RMS reprojection error: 0.3364 px over 1280 points",
    ] {
        assert!(
            summary.contains(line),
            "the summary lacks `{line}`:\n{summary}"
        );
    }
}

#[test]
fn zhangs_data_without_distortion_matches_his_pinhole_result() {
    let dir = workdir("zhang-none");
    let mut args = zhang_args();
    args.extend(["--skew", "--model", "none", "--report", "report.json"].map(String::from));
    let out = docam(&dir, &args);
    assert!(out.status.success(), "{}", stderr_of(&out));
    let c = &report(&dir)["camera"];
    assert_relative(num(&c["fx"]), 867.307, 1e-4, "alpha");
    assert_relative(num(&c["fy"]), 867.194, 1e-4, "beta");
    assert_absolute(num(&c["cx"]), 299.159, 0.01, "u0");
    assert_absolute(num(&c["cy"]), 218.676, 0.01, "v0");
    assert_eq!(num(&c["k1"]), 0.0);
}

#[test]
fn zhangs_photographs_with_squares_8x8_give_every_grid_and_his_intrinsics_within_a_pixel() {
    let dir = workdir("zhang-photos");
    let d = zhang_dir();
    let mut args = vec![
        "--zhang".to_owned(),
        d.join("Model.txt").display().to_string(),
    ];
    args.extend((1..=5).map(|i| {
        d.join(format!("images/CalibIm{i}.png"))
            .display()
            .to_string()
    }));
    args.extend(["--squares", "8x8", "--skew", "--report", "report.json"].map(String::from));
    let out = docam(&dir, &args);
    assert!(out.status.success(), "{}", stderr_of(&out));
    let r = report(&dir);
    assert!(
        r["images"]
            .as_array()
            .unwrap()
            .iter()
            .all(|i| i["found"] == true && i["corners"].as_array().unwrap().len() == 256)
    );
    let c = &r["camera"];
    // measured from the photos, not Zhang's corner files: his figures to about a pixel
    assert_absolute(num(&c["fx"]), 832.5, 1.5, "alpha");
    assert_absolute(num(&c["fy"]), 832.53, 1.5, "beta");
    assert_absolute(num(&c["cx"]), 303.959, 1.0, "u0");
    assert_absolute(num(&c["cy"]), 206.585, 1.0, "v0");
    assert!(num(&r["rms_px"]) < 0.4, "RMS {}", r["rms_px"]);
}

#[test]
fn a_view_with_corrupted_corners_is_marked_as_an_outlier() {
    let dir = workdir("outlier");
    let d = zhang_dir();
    // view 5 with every point moved by up to 3 px (a fixed pseudo-random pattern)
    let text = std::fs::read_to_string(d.join("data5.txt")).unwrap();
    let moved: Vec<String> = text
        .split_whitespace()
        .enumerate()
        .map(|(k, t)| {
            let v: f64 = t.parse().unwrap();
            let k = k as f64;
            format!(
                "{}",
                v + 3.0
                    * if k % 2.0 == 0.0 {
                        (1.7 * k).sin()
                    } else {
                        (2.3 * k).cos()
                    }
            )
        })
        .collect();
    std::fs::write(dir.join("bad5.txt"), moved.join(" ")).unwrap();
    let mut args = vec![
        "--zhang".to_owned(),
        d.join("Model.txt").display().to_string(),
    ];
    args.extend((1..=4).map(|i| d.join(format!("data{i}.txt")).display().to_string()));
    args.extend(["bad5.txt", "--report", "report.json"].map(String::from));
    let out = docam(&dir, &args);
    assert!(out.status.success(), "{}", stderr_of(&out));
    let r = report(&dir);
    let flags: Vec<bool> = r["images"]
        .as_array()
        .unwrap()
        .iter()
        .map(|i| i["outlier"] == true)
        .collect();
    assert_eq!(flags, [false, false, false, false, true]);
    let summary = stdout_of(&out);
    let line = summary
        .lines()
        .find(|l| l.trim_start().starts_with("bad5.txt"))
        .unwrap_or_default();
    assert!(line.contains("OUTLIER"), "{summary}");
    assert!(
        !summary
            .lines()
            .filter(|l| l.contains("data"))
            .any(|l| l.contains("OUTLIER")),
        "{summary}"
    );
}

#[test]
fn a_corner_file_of_zhangs_points_gives_the_same_calibration_as_zhang() {
    let dir = workdir("points");
    let d = zhang_dir();
    let numbers = |name: &str| -> Vec<f64> {
        std::fs::read_to_string(d.join(name))
            .unwrap()
            .split_whitespace()
            .map(|t| t.parse().unwrap())
            .collect()
    };
    let model = numbers("Model.txt");
    let mut csv = String::from("view,board_x,board_y,image_x,image_y\n");
    for v in 1..=5 {
        let data = numbers(&format!("data{v}.txt"));
        for (b, i) in model.chunks(2).zip(data.chunks(2)) {
            csv.push_str(&format!("data{v},{},{},{},{}\n", b[0], b[1], i[0], i[1]));
        }
    }
    std::fs::write(dir.join("corners.csv"), csv).unwrap();
    let out = docam(
        &dir,
        &[
            "--points",
            "corners.csv",
            "--image-size",
            "640x480",
            "--skew",
            "--report",
            "report.json",
        ],
    );
    assert!(out.status.success(), "{}", stderr_of(&out));
    let r = report(&dir);
    assert_zhangs_numbers(&r);
    assert_eq!(r["images"][0]["path"], "view 1");
}

#[test]
fn the_camera_file_is_written_in_the_format_asked_for() {
    let dir = workdir("camera-file");
    for (file, format, key) in [
        ("camera.json", None, "\"camera_matrix\""),
        ("camera.yaml", None, "!!opencv-matrix"),
        ("ros.yaml", Some("ros"), "distortion_model"),
    ] {
        let mut args = zhang_args();
        args.extend(["--skew", "-o", file].map(String::from));
        if let Some(f) = format {
            args.extend(["--format".to_owned(), f.to_owned()]);
        }
        let out = docam(&dir, &args);
        assert!(out.status.success(), "{}", stderr_of(&out));
        assert!(
            stdout_of(&out).contains(&format!("wrote {file}")),
            "{}",
            stdout_of(&out)
        );
        let text = std::fs::read_to_string(dir.join(file)).unwrap();
        assert!(text.contains(key), "{file} lacks `{key}`:\n{text}");
        let camera = docam::io::camera_file::read_camera_file(&dir.join(file)).unwrap();
        assert_relative(camera.intrinsics.fx, 832.5, 1e-4, file);
        assert_relative(camera.distortion.k1, -0.228601, 1e-3, file);
        assert_eq!((camera.width, camera.height), (640, 480));
    }
}

#[test]
fn the_webcam_set_finds_every_left_board_and_warns_that_the_calibration_is_badly_conditioned() {
    let dir = workdir("webcam");
    let mut args = webcam_left();
    args.extend(
        [
            "--board",
            "7x7",
            "--model",
            "k1k2p1p2k3",
            "--report",
            "report.json",
        ]
        .map(String::from),
    );
    let out = docam(&dir, &args);
    assert!(out.status.success(), "{}", stderr_of(&out));
    let r = report(&dir);
    let images = r["images"].as_array().unwrap();
    assert_eq!(images.len(), 5);
    for image in images {
        assert_eq!(image["found"], true, "{image}");
        assert_eq!(image["corners"].as_array().unwrap().len(), 49);
    }
    assert_eq!(r["board"]["columns"], 7);
    let warnings: Vec<&str> = r["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(Value::as_str)
        .collect();
    assert!(
        warnings.iter().any(|w| w.contains("poorly determined")
            || w.contains("face the camera")
            || w.contains("same orientation")),
        "no conditioning warning in {warnings:?}"
    );
    let summary = stdout_of(&out);
    assert!(summary.contains("warnings:"), "{summary}");
    assert!(
        summary.contains("calibrated from 5 of 5 inputs with a 7×7 chessboard"),
        "{summary}"
    );
}

#[test]
fn the_webcam_set_finds_every_right_board_too() {
    let dir = workdir("webcam-right");
    let mut args = webcam("right");
    args.extend(["--board", "7x7", "--report", "report.json"].map(String::from));
    let out = docam(&dir, &args);
    assert!(out.status.success(), "{}", stderr_of(&out));
    let r = report(&dir);
    let images = r["images"].as_array().unwrap();
    assert_eq!(
        images
            .iter()
            .filter(|i| i["found"] == true && i["corners"].as_array().unwrap().len() == 49)
            .count(),
        5
    );
    assert!(
        !r["warnings"].as_array().unwrap().is_empty(),
        "five near-frontal views and no warning"
    );
}

#[test]
fn a_missing_image_is_reported_and_the_others_are_calibrated() {
    let dir = workdir("missing");
    let mut args = webcam_left();
    args.insert(2, "missing.jpg".to_owned());
    args.extend(["--board", "7x7", "--report", "report.json"].map(String::from));
    let out = docam(&dir, &args);
    assert!(out.status.success(), "{}", stderr_of(&out));
    let stderr = stderr_of(&out);
    assert!(
        stderr.contains("missing.jpg") && stderr.contains("skipped"),
        "{stderr}"
    );
    assert!(
        !stderr.contains('\x1b'),
        "no progress bar when stderr is not a terminal: {stderr:?}"
    );
    let r = report(&dir);
    let missing = &r["images"][2];
    assert_eq!(missing["path"], "missing.jpg");
    assert_eq!(missing["found"], false);
    assert!(missing["error"].as_str().is_some_and(|e| !e.is_empty()));
    assert_eq!(
        r["images"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|i| i["found"] == true)
            .count(),
        5
    );
    let summary = stdout_of(&out);
    assert!(
        summary.lines().any(
            |l| l.trim_start().starts_with("missing.jpg") && l.contains("skipped: cannot read")
        ),
        "{summary}"
    );
}

#[test]
fn too_few_boards_fail_with_exit_code_1_and_one_line() {
    let dir = workdir("too-few");
    let first = webcam_left().remove(0);
    let out = docam(&dir, &[first.as_str(), "missing.jpg", "--board", "7x7"]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr_of(&out));
    let stderr = stderr_of(&out);
    let last = stderr.lines().last().unwrap_or_default();
    assert!(
        last.starts_with("error: 1 of 2 inputs give a view"),
        "{stderr}"
    );
}

#[test]
fn a_bad_board_value_is_a_usage_error_on_one_line() {
    let dir = workdir("bad-board");
    for bad in ["9by6", "2x6", "9x"] {
        let out = docam(&dir, &["photo.jpg", "--board", bad]);
        assert_eq!(
            out.status.code(),
            Some(2),
            "--board {bad}: {}",
            stderr_of(&out)
        );
        let stderr = stderr_of(&out);
        assert_eq!(
            stderr.trim_end().lines().count(),
            1,
            "--board {bad}: {stderr}"
        );
        assert!(stderr.contains("--board"), "{stderr}");
    }
}

#[test]
fn missing_or_conflicting_arguments_are_usage_errors() {
    let dir = workdir("usage");
    let zhang = zhang_dir().join("Model.txt").display().to_string();
    let photo = zhang_dir()
        .join("images/CalibIm1.png")
        .display()
        .to_string();
    let cases: [&[&str]; 7] = [
        &["photo.jpg"],                                     // no --board
        &[],                                                // nothing to calibrate
        &["photo.jpg", "--board", "9x6", "--square", "-1"], // a negative square
        &["--points", "corners.csv"],                       // no --image-size
        &["--zhang", &zhang, "--board", "9x6", "d.txt"],    // two sources
        &["--zhang", &zhang, "d.txt", "--model", "k4"],     // an unknown model
        &["--zhang", &zhang, &photo],                       // photos without --squares
    ];
    for args in cases {
        let out = docam(&dir, args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr_of(&out));
        assert_eq!(
            stderr_of(&out).trim_end().lines().count(),
            1,
            "{args:?}: {}",
            stderr_of(&out)
        );
    }
}
