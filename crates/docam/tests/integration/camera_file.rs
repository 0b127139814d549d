//! Integration tests of `docam::io::camera_file`: fixtures written by OpenCV 5.1's
//! `cv2.FileStorage` (YAML and JSON) and in the layouts OpenCV's calibration sample, tutorial
//! and flow style and ROS's camera_calibration and camera_calibration_parsers write, round trips
//! through all three formats, and errors that name the line.
// The expected values are written digit for digit as the fixtures give them.
#![allow(clippy::excessive_precision)]

use std::path::{Path, PathBuf};

use docam::camera::{Distortion, Intrinsics, LensCamera};
use docam::io::{
    CameraFile, CameraFileError, CameraFileFormat, CameraMetadata, format_camera,
    format_camera_with, parse_camera, parse_camera_file, read_camera_file,
    read_camera_file_with_metadata, write_camera_file, write_camera_file_with,
};
use proptest::prelude::*;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/camera")
        .join(name)
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("docam-camera-file-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn intrinsics(fx: f64, fy: f64, cx: f64, cy: f64) -> Intrinsics {
    Intrinsics {
        fx,
        fy,
        skew: 0.0,
        cx,
        cy,
    }
}

const ALL: [CameraFileFormat; 3] = [
    CameraFileFormat::Json,
    CameraFileFormat::OpenCvYaml,
    CameraFileFormat::RosYaml,
];

#[test]
fn the_opencv_calibration_sample_output_is_read_with_its_metadata() {
    let file = read_camera_file_with_metadata(&fixture("opencv_calibration_sample.yml")).unwrap();
    assert_eq!(file.format, CameraFileFormat::OpenCvYaml);
    let c = file.camera;
    assert_eq!((c.width, c.height), (640, 480));
    assert_eq!(
        c.intrinsics,
        intrinsics(
            5.3591573396163199e+02,
            5.3591573396163199e+02,
            3.4228315473308373e+02,
            2.3557082909788173e+02
        )
    );
    assert_eq!(
        c.distortion.to_array(),
        [
            -2.6637260909660682e-01,
            -3.8588898922304653e-02,
            1.7831947042852964e-03,
            -2.8122100441115472e-04,
            2.3839153080878486e-01
        ]
    );
    assert_eq!(file.metadata.rms_px, Some(3.9259098018864353e-01));
    assert_eq!(file.metadata.views, Some(3));
    assert_eq!(
        file.metadata.calibration_time.as_deref(),
        Some("Sat Dec 12 08:41:07 2026")
    );
}

#[test]
fn the_opencv_tutorial_output_with_comments_and_a_5x1_distortion_is_read() {
    let c = read_camera_file(&fixture("opencv_tutorial_5x1.yml")).unwrap();
    assert_eq!((c.width, c.height), (1280, 720));
    assert_eq!(
        c.intrinsics,
        intrinsics(1.0473587196765620e+03, 1.0473587196765620e+03, 639.5, 359.5)
    );
    assert_eq!(
        c.distortion,
        Distortion {
            k1: 1.1934391744722385e-01,
            k2: -8.0617035734452394e-01,
            p1: 0.0,
            p2: 0.0,
            k3: 1.5183620311785223e+00
        }
    );
}

#[test]
fn opencv_flow_style_with_four_coefficients_over_several_lines_is_read() {
    let c = read_camera_file(&fixture("opencv_flow.yml")).unwrap();
    assert_eq!((c.width, c.height), (752, 480));
    assert_eq!(c.intrinsics.fy, 4.6027473208867787e+02);
    assert_eq!(
        c.distortion,
        Distortion {
            k1: -2.9178836614209839e-01,
            k2: 8.1990359946419578e-02,
            p1: 5.2518578624718127e-05,
            p2: -1.3966538897398461e-04,
            k3: 0.0
        }
    );
}

#[test]
fn eight_coefficients_are_read_when_the_rational_terms_are_zero_and_refused_otherwise() {
    let text = std::fs::read_to_string(fixture("opencv_rational_zero.yml")).unwrap();
    let c = parse_camera(&text).unwrap();
    assert_eq!(c.distortion.k3, -5.8252980804334775e-01);
    let nonzero = text.replace(
        "-5.8252980804334775e-01, 0., 0., 0. ]",
        "-5.8252980804334775e-01, 1.5e-03, 0., 0. ]",
    );
    assert_ne!(nonzero, text);
    match parse_camera(&nonzero) {
        Err(e @ CameraFileError::TooManyCoefficients { line: 11, count: 8 }) => {
            assert!(e.to_string().contains("k1, k2, p1, p2, k3"), "{e}");
        }
        other => panic!("expected TooManyCoefficients at line 11, got {other:?}"),
    }
}

/// Written by `cv2.FileStorage` of OpenCV 5.1.0 (`%YAML 1.2`, shortest round-trip numbers) in
/// YAML and JSON.
#[test]
fn files_written_by_opencv_5_filestorage_are_read() {
    for name in ["opencv5_filestorage.yml", "opencv5_filestorage.json"] {
        let file = read_camera_file_with_metadata(&fixture(name)).unwrap();
        let expected = if name.ends_with(".yml") {
            CameraFileFormat::OpenCvYaml
        } else {
            CameraFileFormat::Json
        };
        assert_eq!(file.format, expected, "{name}");
        assert_eq!((file.camera.width, file.camera.height), (4000, 3000));
        assert_eq!(
            file.camera.intrinsics,
            intrinsics(3000.0, 3010.0, 1999.5, 1502.25)
        );
        assert_eq!(
            file.camera.distortion.to_array(),
            [-0.25, 0.08, 1e-3, -5e-4, 0.01],
            "{name}"
        );
    }
}

#[test]
fn opencv_filestorage_json_is_read() {
    let file = read_camera_file_with_metadata(&fixture("opencv_storage.json")).unwrap();
    assert_eq!(file.format, CameraFileFormat::Json);
    assert_eq!(file.camera.intrinsics.cx, 3.4228315473308373e+02);
    assert_eq!(file.camera.distortion.k3, 2.3839153080878486e-01);
}

#[test]
fn ros_camera_calibration_output_with_aligned_columns_is_read() {
    let file = read_camera_file_with_metadata(&fixture("ros_camera_calibration.yaml")).unwrap();
    assert_eq!(file.format, CameraFileFormat::RosYaml);
    assert_eq!(file.metadata.camera_name.as_deref(), Some("narrow_stereo"));
    let c = file.camera;
    assert_eq!((c.width, c.height), (640, 480));
    assert_eq!(
        c.intrinsics,
        intrinsics(496.29263, 496.09669, 329.05537, 238.01562)
    );
    assert_eq!(
        c.distortion.to_array(),
        [0.087962, -0.174155, 0.000462, 0.000706, 0.0]
    );
}

#[test]
fn ros_camera_calibration_parsers_output_is_read() {
    let file = read_camera_file_with_metadata(&fixture("ros_parsers.yaml")).unwrap();
    assert_eq!(file.format, CameraFileFormat::RosYaml);
    assert_eq!(
        file.metadata.camera_name.as_deref(),
        Some("00b09d0100990bb6")
    );
    assert_eq!(
        file.camera.intrinsics,
        intrinsics(538.63, 539.723, 457.698, 297.003)
    );
    assert_eq!(file.camera.distortion.p2, -0.00015829);
}

#[test]
fn the_minimal_json_of_earlier_scan_camera_files_is_read_without_distortion() {
    let file = read_camera_file_with_metadata(&fixture("docam_minimal.json")).unwrap();
    assert_eq!(file.format, CameraFileFormat::Json);
    assert_eq!(
        file.camera.intrinsics,
        intrinsics(1200.0, 1200.0, 1000.0, 750.0)
    );
    assert_eq!((file.camera.width, file.camera.height), (2000, 1500));
    assert!(file.camera.distortion.is_zero());
    assert_eq!(file.metadata, CameraMetadata::default());
}

/// Every fixture reads to exactly these values (the shortest decimals of the `f64`s nearest to
/// the fixtures' digits): K, distortion, image size, metadata and layout, also with Windows line
/// ends and a byte-order mark; no fixture is left out.
#[test]
fn every_fixture_reads_to_exactly_its_values() {
    use CameraFileFormat::{Json, OpenCvYaml, RosYaml};
    let expected = [
        (
            "docam_minimal.json",
            Json,
            [1200.0, 1200.0, 1000.0, 750.0],
            [0.0, 0.0, 0.0, 0.0, 0.0],
            (2000, 1500),
            CameraMetadata::default(),
        ),
        (
            "opencv5_filestorage.json",
            Json,
            [3000.0, 3010.0, 1999.5, 1502.25],
            [-0.25, 0.08, 0.001, -0.0005, 0.01],
            (4000, 3000),
            CameraMetadata::default(),
        ),
        (
            "opencv5_filestorage.yml",
            OpenCvYaml,
            [3000.0, 3010.0, 1999.5, 1502.25],
            [-0.25, 0.08, 0.001, -0.0005, 0.01],
            (4000, 3000),
            CameraMetadata {
                rms_px: Some(0.31),
                ..CameraMetadata::default()
            },
        ),
        (
            "opencv_calibration_sample.yml",
            OpenCvYaml,
            [
                535.915733961632,
                535.915733961632,
                342.28315473308373,
                235.57082909788173,
            ],
            [
                -0.2663726090966068,
                -0.03858889892230465,
                0.0017831947042852964,
                -0.0002812210044111547,
                0.23839153080878486,
            ],
            (640, 480),
            CameraMetadata {
                rms_px: Some(0.3925909801886435),
                views: Some(3),
                calibration_time: Some("Sat Dec 12 08:41:07 2026".into()),
                ..CameraMetadata::default()
            },
        ),
        (
            "opencv_flow.yml",
            OpenCvYaml,
            [
                461.2033639965803,
                460.27473208867787,
                366.070550032711,
                248.33103823474562,
            ],
            [
                -0.2917883661420984,
                0.08199035994641958,
                5.251857862471813e-5,
                -0.0001396653889739846,
                0.0,
            ],
            (752, 480),
            CameraMetadata::default(),
        ),
        (
            "opencv_rational_zero.yml",
            OpenCvYaml,
            [
                1390.242667744717,
                1393.1827331190418,
                955.8501760202123,
                497.2057558136638,
            ],
            [
                0.04800744964363127,
                0.06310486396938818,
                -0.003911816788715069,
                -0.006727740708450831,
                -0.5825298080433478,
            ],
            (1920, 1080),
            CameraMetadata::default(),
        ),
        (
            "opencv_storage.json",
            Json,
            [
                535.915733961632,
                535.915733961632,
                342.28315473308373,
                235.57082909788173,
            ],
            [
                -0.2663726090966068,
                -0.03858889892230465,
                0.0017831947042852964,
                -0.0002812210044111547,
                0.23839153080878486,
            ],
            (640, 480),
            CameraMetadata::default(),
        ),
        (
            "opencv_tutorial_5x1.yml",
            OpenCvYaml,
            [1047.358719676562, 1047.358719676562, 639.5, 359.5],
            [
                0.11934391744722385,
                -0.8061703573445239,
                0.0,
                0.0,
                1.5183620311785222,
            ],
            (1280, 720),
            CameraMetadata {
                rms_px: Some(0.22917566546427473),
                views: Some(25),
                calibration_time: Some("Fri 11 Dec 2026 17:05:12 CET".into()),
                ..CameraMetadata::default()
            },
        ),
        (
            "ros_camera_calibration.yaml",
            RosYaml,
            [496.29263, 496.09669, 329.05537, 238.01562],
            [0.087962, -0.174155, 0.000462, 0.000706, 0.0],
            (640, 480),
            CameraMetadata {
                camera_name: Some("narrow_stereo".into()),
                ..CameraMetadata::default()
            },
        ),
        (
            "ros_parsers.yaml",
            RosYaml,
            [538.63, 539.723, 457.698, 297.003],
            [-0.30678, 0.0825017, 0.0028784, -0.00015829, 0.0],
            (800, 600),
            CameraMetadata {
                camera_name: Some("00b09d0100990bb6".into()),
                ..CameraMetadata::default()
            },
        ),
    ];
    for (name, format, [fx, fy, cx, cy], d, (width, height), metadata) in expected.clone() {
        let camera = LensCamera {
            intrinsics: intrinsics(fx, fy, cx, cy),
            distortion: Distortion::from_slice(&d).unwrap(),
            width,
            height,
        };
        let file = read_camera_file_with_metadata(&fixture(name)).unwrap();
        assert_eq!(
            file,
            CameraFile {
                camera,
                metadata,
                format
            },
            "{name}"
        );
        let text = std::fs::read_to_string(fixture(name)).unwrap();
        let windows = format!("\u{feff}{}", text.replace('\n', "\r\n"));
        assert_eq!(
            parse_camera_file(&windows).unwrap(),
            file,
            "{name} with CRLF and a BOM"
        );
    }
    let fixtures = std::fs::read_dir(fixture("")).unwrap().count();
    assert_eq!(fixtures, expected.len());
}

fn sample_camera() -> LensCamera {
    LensCamera {
        intrinsics: Intrinsics {
            fx: 1234.5678901234567,
            fy: 1229.0000000000002,
            skew: 0.31,
            cx: 1010.25,
            cy: 748.125,
        },
        distortion: Distortion {
            k1: -0.2812345678901234,
            k2: 0.0712,
            p1: 1.25e-3,
            p2: -4.5e-4,
            k3: -1.0e-2,
        },
        width: 2016,
        height: 1512,
    }
}

#[test]
fn all_three_formats_round_trip_exactly_through_files_with_metadata() {
    let dir = scratch("roundtrip");
    let metadata = CameraMetadata {
        camera_name: Some("rig \"left\" #2".into()),
        model: Some("k1k2p1p2k3".into()),
        rms_px: Some(0.2134567),
        views: Some(14),
        calibration_time: Some("2026-12-12T08:00:00Z".into()),
    };
    for format in ALL {
        let path = dir.join(format!("camera.{}", format.name()));
        write_camera_file_with(&path, &sample_camera(), &metadata, format).unwrap();
        let back = read_camera_file_with_metadata(&path).unwrap();
        assert_eq!(back.format, format);
        assert_eq!(back.camera, sample_camera(), "{format}");
        let expected = match format {
            CameraFileFormat::Json => metadata.clone(),
            CameraFileFormat::OpenCvYaml => CameraMetadata {
                rms_px: metadata.rms_px,
                views: metadata.views,
                calibration_time: metadata.calibration_time.clone(),
                ..CameraMetadata::default()
            },
            CameraFileFormat::RosYaml => CameraMetadata {
                camera_name: metadata.camera_name.clone(),
                ..CameraMetadata::default()
            },
        };
        assert_eq!(back.metadata, expected, "{format}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_written_layouts_are_the_ones_opencv_and_ros_read() {
    let c = sample_camera();
    let opencv = format_camera(&c, CameraFileFormat::OpenCvYaml);
    assert!(opencv.starts_with("%YAML:1.0\n---\nimage_width: 2016\nimage_height: 1512\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 1.2345678901234567e+03, 3.1000000000000000e-01,"), "{opencv}");
    assert!(
        opencv.contains(
            "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
        ),
        "{opencv}"
    );
    let ros = format_camera_with(&c, &CameraMetadata::default(), CameraFileFormat::RosYaml);
    for key in [
        "image_width: 2016\n",
        "camera_name: camera\n",
        "camera_matrix:\n  rows: 3\n  cols: 3\n  data: [",
        "distortion_model: plumb_bob\n",
        "rectification_matrix:\n  rows: 3\n",
        "projection_matrix:\n  rows: 3\n  cols: 4\n",
    ] {
        assert!(ros.contains(key), "{key:?} in {ros}");
    }
    let json = format_camera(&c, CameraFileFormat::Json);
    assert!(json.contains("\"camera_matrix\": [[1234.5678901234567, 0.31, 1010.25], [0.0, 1229.0000000000002, 748.125], [0.0, 0.0, 1.0]]"), "{json}");
}

#[test]
fn an_invalid_camera_is_not_written_and_an_existing_file_is_kept() {
    let dir = scratch("invalid");
    let path = dir.join("camera.json");
    std::fs::write(&path, b"old").unwrap();
    let mut bad = sample_camera();
    bad.intrinsics.fx = f64::NAN;
    assert!(matches!(
        write_camera_file(&path, &bad, CameraFileFormat::Json),
        Err(CameraFileError::InvalidCamera(_))
    ));
    let mut empty = sample_camera();
    empty.height = 0;
    assert!(matches!(
        write_camera_file(&path, &empty, CameraFileFormat::RosYaml),
        Err(CameraFileError::InvalidCamera(_))
    ));
    assert_eq!(std::fs::read(&path).unwrap(), b"old");
    let missing_dir = dir.join("no/such/camera.yml");
    assert!(matches!(
        write_camera_file(&missing_dir, &sample_camera(), CameraFileFormat::OpenCvYaml),
        Err(CameraFileError::Write(_))
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_missing_file_is_a_read_error_naming_it() {
    let path = fixture("no-such-camera.json");
    match read_camera_file(&path) {
        Err(e @ CameraFileError::Read { .. }) => {
            assert!(e.to_string().contains("no-such-camera.json"), "{e}")
        }
        other => panic!("{other:?}"),
    }
}

/// (file text, expected line, fragment of the message) for broken files.
const BROKEN: &[(&str, usize, &str)] = &[
    (
        "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 1., 0., 2., 0.,\n       1., 2., 0., 0. ]\n",
        9,
        "rows × cols = 3 × 3 but data has 8 numbers",
    ),
    (
        "image_width: 640\nimage_height: 480\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: [500, 0, 320, 0, 500, 240, 0, 0, 1\n",
        6,
        "unclosed bracket",
    ),
    (
        "image_width: 640\nimage_height: 480\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: [500, 0, 320, 0, x500, 240, 0, 0, 1]\n",
        6,
        "`x500` is not a number",
    ),
    (
        "image_width: -640\nimage_height: 480\ncamera_matrix: [[500, 0, 320], [0, 500, 240], [0, 0, 1]]\n",
        1,
        "not a whole number",
    ),
    (
        "image_width: 0\nimage_height: 480\ncamera_matrix: [[500, 0, 320], [0, 500, 240], [0, 0, 1]]\n",
        1,
        "at least 1 pixel",
    ),
    (
        "{\"image_width\": 640, \"image_height\": 480,\n \"camera_matrix\": [[500, 0, 320], [0, 500, 240]]}\n",
        2,
        "expected a 3×3 matrix, found 2×3",
    ),
    (
        "{\"image_width\": 640, \"image_height\": 480,\n \"camera_matrix\": [[500, 0, 320], [0, 500, 240], [1, 0, 1]]}\n",
        2,
        "not upper triangular",
    ),
    (
        "{\"image_width\": 640, \"image_height\": 480,\n \"camera_matrix\": [[500, 0, 320], [0, 500, 240], [0, 0, 1]],\n \"distortion_coefficients\": [0.1, .nan]}\n",
        3,
        "expected value",
    ),
    (
        "image_width: 640\nimage_height: 480\ncamera_matrix: [[500, 0, 320], [0, 500, 240], [0, 0, 1]]\ndistortion_coefficients: [0.1, .nan]\n",
        4,
        "not a finite number",
    ),
    (
        "image_width: 640\nimage_height: 480\ncamera_matrix: {rows: 3, cols: 3, data: [5, 0, 3, 0, 5, 2, 0, 0, 1]}\ndistortion_model: equidistant\n",
        4,
        "equidistant distortion model is not supported",
    ),
    (
        "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\nfisheye_model: 1\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 1., 0., 2., 0., 1., 2., 0., 0., 1. ]\n",
        5,
        "fisheye",
    ),
    (
        "image_width: 640\nimage_height: 480\ncamera_matrix: [[500, 0, 320], [0, 500, 240], [0, 0, 1]]\ndistortion_coefficients: [[0.1, 0.2], [0.3, 0.4]]\n",
        4,
        "1×n or n×1",
    ),
];

#[test]
fn broken_files_give_errors_that_name_the_line_and_the_problem() {
    for &(text, line, fragment) in BROKEN {
        let message = match parse_camera(text) {
            Ok(c) => panic!("accepted {text:?} as {c:?}"),
            Err(e) => e.to_string(),
        };
        assert!(
            message.starts_with(&format!("line {line}: ")),
            "{message:?} for {text:?}"
        );
        assert!(message.contains(fragment), "{message:?} for {text:?}");
    }
}

#[test]
fn files_without_the_required_keys_say_which_is_missing() {
    let no_height = "image_width: 640\ncamera_matrix: [[500, 0, 320], [0, 500, 240], [0, 0, 1]]\n";
    assert!(matches!(
        parse_camera(no_height),
        Err(CameraFileError::Missing {
            key: "image_height"
        })
    ));
    assert!(matches!(
        parse_camera("image_width: 640\n"),
        Err(CameraFileError::NotACameraFile(_))
    ));
    assert!(matches!(
        parse_camera("- 1\n- 2\n"),
        Err(CameraFileError::NotACameraFile(_))
    ));
    assert!(matches!(
        parse_camera(""),
        Err(CameraFileError::NotACameraFile(_))
    ));
}

#[test]
fn the_format_is_sniffed_from_the_contents_and_named_for_the_command_line() {
    assert_eq!(
        CameraFileFormat::sniff("{\"camera_matrix\": []}"),
        Some(CameraFileFormat::Json)
    );
    assert_eq!(
        CameraFileFormat::sniff("camera_matrix: !!opencv-matrix\n  rows: 3\n"),
        Some(CameraFileFormat::OpenCvYaml)
    );
    assert_eq!(
        CameraFileFormat::sniff("camera_matrix:\n  rows: 3\n"),
        Some(CameraFileFormat::RosYaml)
    );
    assert_eq!(CameraFileFormat::sniff("hello: world\n"), None);
    assert_eq!(CameraFileFormat::sniff("[unclosed\n"), None);
    for format in ALL {
        assert_eq!(format.name().parse::<CameraFileFormat>().unwrap(), format);
    }
    assert!(matches!(
        "xml".parse::<CameraFileFormat>(),
        Err(CameraFileError::UnknownFormatName(_))
    ));
}

fn finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        -1e4..1e4f64,
        -1.0..1.0f64,
        (-300i32..300).prop_map(|e| 1.2345678901234567 * 10f64.powi(e))
    ]
}

proptest! {
    #[test]
    fn any_finite_camera_round_trips_through_every_format(
        fx in 1.0..1e5f64, fy in 1.0..1e5f64, skew in -1e3..1e3f64, cx in -1e4..1e5f64, cy in -1e4..1e5f64,
        d in proptest::array::uniform5(finite()), width in 1u32..100_000, height in 1u32..100_000,
    ) {
        let camera = LensCamera {
            intrinsics: Intrinsics { fx, fy, skew, cx, cy },
            distortion: Distortion::from_slice(&d).unwrap(),
            width,
            height,
        };
        for format in ALL {
            let text = format_camera(&camera, format);
            let back = parse_camera_file(&text).map_err(|e| TestCaseError::fail(format!("{format}: {e}\n{text}")))?;
            prop_assert_eq!(back.camera, camera);
            prop_assert_eq!(back.format, format);
        }
    }
}
