//! The library's `docam::scan::scan`, with its defaults, gives what `docam scan` gives: the same
//! page byte for byte and the same report, but for what only the CLI knows (the timings, the
//! output's path and the camera file's name).

use docam::camera::{Distortion, Intrinsics, LensCamera};
use docam::io::{self, PngOptions};
use docam::scan::{FocalPolicy, Photo, ScanOptions, scan};
use serde_json::Value;

use crate::common::{docam, stderr_of, workdir};

const SAMPLE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../examples/sample-page.jpg"
);

/// The report without the timings, the output's path and the camera file's name.
fn comparable(mut report: Value) -> Value {
    let object = report.as_object_mut().unwrap();
    object.remove("timing_ms");
    object["output"].as_object_mut().unwrap().remove("path");
    if let Some(camera) = object["camera"].as_object_mut() {
        camera.remove("file");
    }
    report
}

fn the_library_scans_as_the_cli(name: &str, camera: Option<LensCamera>) {
    let dir = workdir("library", name);
    let mut args = vec!["scan", SAMPLE, "-o", "cli.png", "--report", "cli.json"];
    let mut options = ScanOptions::default();
    if let Some(lens) = camera {
        let k = lens.intrinsics;
        let d = lens.distortion.to_array();
        let json = format!(
            r#"{{"camera_matrix": [[{}, 0, {}], [0, {}, {}], [0, 0, 1]], "distortion_coefficients": {d:?}, "image_width": {}, "image_height": {}}}"#,
            k.fx, k.cx, k.fy, k.cy, lens.width, lens.height
        );
        std::fs::write(dir.join("camera.json"), json).unwrap();
        args.extend(["--camera", "camera.json"]);
        options.focal = FocalPolicy::Lens(lens);
    }
    let out = docam(&dir, &args);
    assert!(out.status.success(), "{}", stderr_of(&out));

    let scanned = scan(&Photo::open(SAMPLE).unwrap(), None, &options).unwrap();
    let page = io::encode_png(&scanned.page, &PngOptions::default()).unwrap();
    assert!(
        page == std::fs::read(dir.join("cli.png")).unwrap(),
        "the pages differ"
    );
    let cli: Vec<Value> =
        serde_json::from_slice(&std::fs::read(dir.join("cli.json")).unwrap()).unwrap();
    // Both through the same text: serde_json's parsing may be off by an ulp, the same for both.
    let library = serde_json::from_str(&serde_json::to_string(&scanned.report).unwrap()).unwrap();
    assert_eq!(comparable(cli[0].clone()), comparable(library));
}

#[test]
fn the_library_with_its_defaults_scans_as_docam_scan() {
    the_library_scans_as_the_cli("pinhole", None);
}

#[test]
fn the_library_with_a_lens_scans_as_docam_scan_with_its_camera_file() {
    // Calibrated on photos twice the sample's size: both scale K to the photo.
    let lens = LensCamera {
        intrinsics: Intrinsics {
            fx: 3200.0,
            fy: 3200.0,
            skew: 0.0,
            cx: 1599.5,
            cy: 1199.5,
        },
        distortion: Distortion::radial(-0.05, 0.01),
        width: 3200,
        height: 2400,
    };
    the_library_scans_as_the_cli("lens", Some(lens));
}
