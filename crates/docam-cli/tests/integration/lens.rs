//! `docam undistort` and `docam scan --camera` run as a user would, on photos made by the test
//! through a known lens: an ideal image (analytic, or a page rendered by a homography warp) is
//! distorted by remapping each photo pixel to its undistorted position with the lens model.

use crate::common;
use crate::common::{docam, stderr_of};

use std::path::{Path, PathBuf};

use docam::camera::{Distortion, EulerZyz, Intrinsics, LensCamera};
use docam::image::{Image, PixelFormat};
use docam::io::{self, CameraFileFormat, PngOptions, ReadOptions};
use docam::warp::{WarpOptions, warp};
use nalgebra::{Matrix3, Vector2, Vector3};

fn workdir(name: &str) -> PathBuf {
    common::workdir("lens", name)
}

fn read(path: &Path) -> Image {
    io::read_image(path, &ReadOptions::default()).unwrap().image
}

// ------------------------------------------------------------------------------------------
// docam undistort
// ------------------------------------------------------------------------------------------

fn small_lens() -> LensCamera {
    LensCamera {
        intrinsics: Intrinsics {
            fx: 600.0,
            fy: 598.0,
            skew: 0.0,
            cx: 322.0,
            cy: 237.5,
        },
        distortion: Distortion {
            k1: -0.28,
            k2: 0.09,
            p1: 6e-4,
            p2: -4e-4,
            k3: 0.0,
        },
        width: 640,
        height: 480,
    }
}

/// A smooth ideal image (values 28…228).
fn ideal(x: f64, y: f64) -> f64 {
    128.0 + 100.0 * (x / 11.0).sin() * (y / 13.0).cos()
}

/// Writes the gray photo of the ideal image through `camera` as a PNG.
fn write_distorted(path: &Path, camera: &LensCamera) {
    let photo = Image::from_fn(camera.width, camera.height, PixelFormat::Gray, |x, y, p| {
        let at = camera
            .undistort_pixel(&Vector2::new(f64::from(x), f64::from(y)))
            .unwrap();
        p[0] = ideal(at.x, at.y).round() as u8;
    })
    .unwrap();
    io::write_png(path, &photo, &PngOptions::default()).unwrap();
}

/// Mean |image − ideal(scale · (x + ½) − ½, ...)| over the image.
fn error_to_ideal(image: &Image, scale: f64) -> f64 {
    let mut sum = 0.0;
    for y in 0..image.height() {
        for x in 0..image.width() {
            let (u, v) = (
                scale * (f64::from(x) + 0.5) - 0.5,
                scale * (f64::from(y) + 0.5) - 0.5,
            );
            sum += (f64::from(image.pixel(x, y).unwrap()[0]) - ideal(u, v)).abs();
        }
    }
    sum / f64::from(image.width() * image.height())
}

#[test]
fn undistort_writes_the_ideal_image_from_every_camera_file_format() {
    let dir = workdir("formats");
    let camera = small_lens();
    write_distorted(&dir.join("photo.png"), &camera);
    let raw = error_to_ideal(&read(&dir.join("photo.png")), 1.0);
    let mut results = Vec::new();
    for (format, name) in [
        (CameraFileFormat::Json, "cam.json"),
        (CameraFileFormat::OpenCvYaml, "cam.yml"),
        (CameraFileFormat::RosYaml, "ros.yaml"),
    ] {
        io::write_camera_file(&dir.join(name), &camera, format).unwrap();
        let output = format!("flat-{}.png", format.name());
        let out = docam(
            &dir,
            &["undistort", "photo.png", "--camera", name, "-o", &output],
        );
        assert!(out.status.success(), "{name}: {}", stderr_of(&out));
        assert!(
            String::from_utf8_lossy(&out.stdout).contains(&format!("wrote {output} (640×480 px)"))
        );
        let flat = read(&dir.join(&output));
        let error = error_to_ideal(&flat, 1.0);
        assert!(
            error < 0.7 && raw > 10.0,
            "{name}: error {error:.3} (photo {raw:.1})"
        );
        results.push(flat);
    }
    assert!(
        results.windows(2).all(|w| w[0] == w[1]),
        "the three files describe one camera"
    );
}

#[test]
fn undistort_scales_the_camera_for_a_resized_photo_and_writes_the_new_camera() {
    let dir = workdir("resized");
    let camera = small_lens();
    io::write_camera_file(&dir.join("cam.json"), &camera, CameraFileFormat::Json).unwrap();
    // The same lens at half the resolution: K halved (pixel centres), same distortion.
    let k = camera.intrinsics;
    let half = LensCamera {
        intrinsics: Intrinsics {
            fx: k.fx / 2.0,
            fy: k.fy / 2.0,
            skew: 0.0,
            cx: (k.cx + 0.5) / 2.0 - 0.5,
            cy: (k.cy + 0.5) / 2.0 - 0.5,
        },
        width: 320,
        height: 240,
        ..camera
    };
    let half_ideal = |x: f64, y: f64| ideal(2.0 * x + 0.5, 2.0 * y + 0.5);
    let photo = Image::from_fn(320, 240, PixelFormat::Gray, |x, y, p| {
        let at = half
            .undistort_pixel(&Vector2::new(f64::from(x), f64::from(y)))
            .unwrap();
        p[0] = half_ideal(at.x, at.y).round() as u8;
    })
    .unwrap();
    io::write_png(dir.join("small.png"), &photo, &PngOptions::default()).unwrap();
    let out = docam(
        &dir,
        &[
            "undistort",
            "small.png",
            "--camera",
            "cam.json",
            "--alpha",
            "1",
            "--write-camera",
            "new.yml",
        ],
    );
    assert!(out.status.success(), "{}", stderr_of(&out));
    let flat = read(&dir.join("small-undistorted.png"));
    assert_eq!((flat.width(), flat.height()), (320, 240));
    let new = io::read_camera_file(&dir.join("new.yml")).unwrap();
    assert!(new.distortion.is_zero() && (new.width, new.height) == (320, 240));
    // α = 1 under barrel distortion: a shorter focal length than the photo's, to keep it all.
    assert!(
        new.intrinsics.fx < half.intrinsics.fx,
        "{:?}",
        new.intrinsics
    );
    // The output is the ideal image seen by K' = new.
    let mut sum = 0.0;
    let mut n = 0.0;
    for y in 20..220 {
        for x in 20..300 {
            let nk = new.intrinsics;
            let (nx, ny) = (
                (f64::from(x) - nk.cx) / nk.fx,
                (f64::from(y) - nk.cy) / nk.fy,
            );
            let hk = half.intrinsics;
            let (u, v) = (hk.fx * nx + hk.cx, hk.fy * ny + hk.cy);
            sum += (f64::from(flat.pixel(x, y).unwrap()[0]) - half_ideal(u, v)).abs();
            n += 1.0;
        }
    }
    assert!(sum / n < 1.5, "mean error {:.3}", sum / n);
}

#[test]
fn an_undistort_batch_goes_on_past_a_bad_file_and_exits_1() {
    let dir = workdir("batch");
    let camera = small_lens();
    io::write_camera_file(&dir.join("cam.yml"), &camera, CameraFileFormat::OpenCvYaml).unwrap();
    write_distorted(&dir.join("a.png"), &camera);
    std::fs::write(dir.join("b.png"), b"not an image").unwrap();
    let wrong_size = Image::new(500, 500, PixelFormat::Gray).unwrap();
    io::write_png(dir.join("c.png"), &wrong_size, &PngOptions::default()).unwrap();
    write_distorted(&dir.join("d.png"), &camera);
    let out = docam(
        &dir,
        &[
            "undistort",
            "a.png",
            "b.png",
            "c.png",
            "d.png",
            "--camera",
            "cam.yml",
            "--out-dir",
            "out",
            "--format",
            "jpg",
        ],
    );
    assert_eq!(out.status.code(), Some(1), "{}", stderr_of(&out));
    let err = stderr_of(&out);
    assert!(
        err.contains("b.png") && err.contains("c.png: the camera was calibrated for 640×480"),
        "{err}"
    );
    assert!(err.contains("2 of 4 inputs failed"), "{err}");
    for name in ["out/a-undistorted.jpg", "out/d-undistorted.jpg"] {
        assert_eq!(read(&dir.join(name)).width(), 640, "{name}");
    }
    assert!(!dir.join("out/b-undistorted.jpg").exists());
}

#[test]
fn undistort_usage_errors_are_one_line_with_exit_code_2() {
    let dir = workdir("usage");
    let camera = small_lens();
    io::write_camera_file(&dir.join("cam.json"), &camera, CameraFileFormat::Json).unwrap();
    write_distorted(&dir.join("a.png"), &camera);
    std::fs::write(dir.join("broken.yml"), "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   data: [ 1., 0., 2.\n").unwrap();
    let cases: [(&[&str], &str); 7] = [
        (&["undistort", "a.png"], "--camera"),
        (&["undistort", "--camera", "cam.json"], "INPUTS"),
        (
            &[
                "undistort",
                "a.png",
                "a.png",
                "--camera",
                "cam.json",
                "-o",
                "x.png",
            ],
            "--out-dir for several",
        ),
        (
            &["undistort", "a.png", "--camera", "cam.json", "--alpha", "2"],
            "--alpha must be between 0 and 1",
        ),
        (
            &["undistort", "a.png", "--camera", "missing.json"],
            "missing.json",
        ),
        (
            &["undistort", "a.png", "--camera", "broken.yml"],
            "line 8: unclosed bracket",
        ),
        (
            &["undistort", "a.png", "--camera", "cam.json", "-o", "x.tif"],
            ".png, .jpg or .jpeg",
        ),
    ];
    for (args, needle) in cases {
        let out = docam(&dir, args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr_of(&out));
        let err = stderr_of(&out);
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(
            err.contains(needle),
            "{args:?}: {err:?} should mention {needle:?}"
        );
    }
}

#[test]
fn undistort_never_overwrites_its_input() {
    let dir = workdir("overwrite");
    let camera = small_lens();
    io::write_camera_file(&dir.join("cam.json"), &camera, CameraFileFormat::Json).unwrap();
    write_distorted(&dir.join("a.png"), &camera);
    let before = std::fs::read(dir.join("a.png")).unwrap();
    let out = docam(
        &dir,
        &["undistort", "a.png", "--camera", "cam.json", "-o", "a.png"],
    );
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr_of(&out).contains("is the input"),
        "{}",
        stderr_of(&out)
    );
    assert_eq!(std::fs::read(dir.join("a.png")).unwrap(), before);
}

// ------------------------------------------------------------------------------------------
// docam scan --camera
// ------------------------------------------------------------------------------------------

const PAGE_W: u32 = 420;
const PAGE_H: u32 = 594;

fn page_lens() -> LensCamera {
    LensCamera {
        intrinsics: Intrinsics {
            fx: 1400.0,
            fy: 1400.0,
            skew: 0.0,
            cx: 803.0,
            cy: 597.0,
        },
        distortion: Distortion {
            k1: -0.2,
            k2: 0.06,
            p1: 5e-4,
            p2: -5e-4,
            k3: 0.0,
        },
        width: 1600,
        height: 1200,
    }
}

/// Bilinear sample of a gray image, `None` outside.
fn sample(image: &Image, x: f64, y: f64) -> Option<f64> {
    let (w, h) = (f64::from(image.width()), f64::from(image.height()));
    if !(x >= 0.0 && y >= 0.0 && x <= w - 1.0 && y <= h - 1.0) {
        return None;
    }
    let (x0, y0) = (x.floor().min(w - 2.0), y.floor().min(h - 2.0));
    let (fx, fy) = (x - x0, y - y0);
    let at =
        |dx: f64, dy: f64| f64::from(image.pixel((x0 + dx) as u32, (y0 + dy) as u32).unwrap()[0]);
    Some(
        (at(0.0, 0.0) * (1.0 - fx) + at(1.0, 0.0) * fx) * (1.0 - fy)
            + (at(0.0, 1.0) * (1.0 - fx) + at(1.0, 1.0) * fx) * fy,
    )
}

/// Writes the distorted photo of a framed page (dark 12 px frame, white inside) and returns
/// its true corners as seen (observed pixels) as a `--corners` argument.
fn write_page_photo(path: &Path, camera: &LensCamera) -> String {
    write_photo_of(path, camera, 90)
}

/// [`write_page_photo`] with the page's 12 px frame printed at grey level `frame` (235: no frame,
/// a plain page — the detector cannot mistake the frame's inner edge for the page's).
fn write_photo_of(path: &Path, camera: &LensCamera, frame: u8) -> String {
    let page = Image::from_fn(PAGE_W, PAGE_H, PixelFormat::Gray, |x, y, p| {
        let border = x < 12 || y < 12 || x >= PAGE_W - 12 || y >= PAGE_H - 12;
        p[0] = if border { frame } else { 235 };
    })
    .unwrap();
    let aspect = f64::from(PAGE_H) / f64::from(PAGE_W);
    let (a, b) = (1.0 / aspect.hypot(1.0), aspect / aspect.hypot(1.0));
    let (w, h) = (f64::from(PAGE_W), f64::from(PAGE_H));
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
    let q = EulerZyz {
        phi: 0.45,
        theta: 0.5,
        gamma: -0.35,
    }
    .rotation();
    let g = camera.intrinsics.matrix()
        * hom::reference_plane(&q, &Vector3::new(0.0, 0.0, 2.2))
        * to_frame;
    let ideal = warp(
        &page,
        &g.try_inverse().unwrap(),
        1600,
        1200,
        &WarpOptions {
            fill: [40; 4],
            ..WarpOptions::default()
        },
    )
    .unwrap();
    let photo = Image::from_fn(1600, 1200, PixelFormat::Gray, |x, y, p| {
        let at = camera
            .undistort_pixel(&Vector2::new(f64::from(x), f64::from(y)))
            .unwrap();
        p[0] = sample(&ideal, at.x, at.y).map_or(40, |v| v.round() as u8);
    })
    .unwrap();
    io::write_png(path, &photo, &PngOptions::default()).unwrap();
    let at = |x: f64, y: f64| {
        camera
            .distort_pixel(&hom::project(&g, &Vector2::new(x, y)).unwrap())
            .unwrap()
    };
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

/// The largest distance (pixels) of the frame's inner left and right edges from straight lines.
fn bowing(page: &Image) -> f64 {
    let (w, h) = (page.width() as usize, page.height() as usize);
    let threshold = (90.0 + 235.0) / 2.0;
    let mut worst = 0.0_f64;
    for from_right in [false, true] {
        let points: Vec<(f64, f64)> = (h / 10..h * 9 / 10)
            .filter_map(|y| {
                let profile: Vec<f64> = (0..w / 3)
                    .map(|i| {
                        f64::from(
                            page.pixel(
                                if from_right {
                                    (w - 1 - i) as u32
                                } else {
                                    i as u32
                                },
                                y as u32,
                            )
                            .unwrap()[0],
                        )
                    })
                    .collect();
                let i = profile
                    .windows(2)
                    .position(|p| p[0] < threshold && p[1] >= threshold)?;
                Some((
                    y as f64,
                    i as f64 + (threshold - profile[i]) / (profile[i + 1] - profile[i]),
                ))
            })
            .collect();
        let n = points.len() as f64;
        let (ms, mt) = (
            points.iter().map(|p| p.0).sum::<f64>() / n,
            points.iter().map(|p| p.1).sum::<f64>() / n,
        );
        let beta = points.iter().map(|p| (p.0 - ms) * (p.1 - mt)).sum::<f64>()
            / points.iter().map(|p| (p.0 - ms).powi(2)).sum::<f64>();
        for &(s, t) in &points {
            worst = worst.max((t - mt - beta * (s - ms)).abs());
        }
    }
    worst
}

fn report(dir: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(dir.join("r.json")).unwrap()).unwrap()
}

#[test]
fn scan_with_a_camera_file_undistorts_the_corners_and_the_page_and_says_so() {
    let dir = workdir("scan");
    let camera = page_lens();
    let corners = write_page_photo(&dir.join("photo.png"), &camera);
    io::write_camera_file(&dir.join("cam.yaml"), &camera, CameraFileFormat::RosYaml).unwrap();
    let truth = f64::from(PAGE_H) / f64::from(PAGE_W);

    let out = docam(
        &dir,
        &[
            "scan",
            "photo.png",
            "--corners",
            &corners,
            "--camera",
            "cam.yaml",
            "--mode",
            "photo",
            "--paper",
            "none",
            "-o",
            "with.png",
            "--report",
            "r.json",
        ],
    );
    assert!(out.status.success(), "{}", stderr_of(&out));
    assert!(
        String::from_utf8_lossy(&out.stdout)
            .contains("from camera_file, lens distortion corrected"),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let with = report(&dir);
    assert_eq!(with[0]["focal"]["source"], "camera_file");
    assert_eq!(with[0]["camera"]["file"], "cam.yaml");
    assert_eq!(with[0]["camera"]["distortion_coefficients"][0], -0.2);
    assert!(with[0]["camera"]["undistorted_corners"][0][0].is_f64());
    let with_error = (with[0]["measured_aspect"].as_f64().unwrap() / truth - 1.0).abs();

    let out = docam(
        &dir,
        &[
            "scan",
            "photo.png",
            "--corners",
            &corners,
            "--focal",
            "1400",
            "--mode",
            "photo",
            "--paper",
            "none",
            "-o",
            "without.png",
            "--report",
            "r.json",
        ],
    );
    assert!(out.status.success(), "{}", stderr_of(&out));
    let without = report(&dir);
    assert!(without[0]["camera"].is_null());
    let without_error = (without[0]["measured_aspect"].as_f64().unwrap() / truth - 1.0).abs();

    let (bow_with, bow_without) = (
        bowing(&read(&dir.join("with.png"))),
        bowing(&read(&dir.join("without.png"))),
    );
    assert!(
        with_error < 1e-4 && without_error > 5e-3,
        "aspect errors {with_error:e} with, {without_error:e} without"
    );
    assert!(
        bow_with < 0.5 && bow_without > 1.5,
        "bowing {bow_with:.3} px with, {bow_without:.3} px without"
    );
}

#[test]
fn scan_still_reads_the_minimal_json_camera_file() {
    let dir = workdir("minimal");
    let camera = LensCamera {
        distortion: Distortion::default(),
        ..page_lens()
    };
    let corners = write_page_photo(&dir.join("photo.png"), &camera);
    std::fs::write(dir.join("cam.json"), r#"{"camera_matrix": [[1400, 0, 803], [0, 1400, 597], [0, 0, 1]], "image_width": 1600, "image_height": 1200}"#).unwrap();
    let out = docam(
        &dir,
        &[
            "scan",
            "photo.png",
            "--corners",
            &corners,
            "--camera",
            "cam.json",
            "--paper",
            "none",
            "-o",
            "p.png",
            "--report",
            "r.json",
        ],
    );
    assert!(out.status.success(), "{}", stderr_of(&out));
    let r = report(&dir);
    assert_eq!(r[0]["focal"]["source"], "camera_file");
    assert!(
        (r[0]["measured_aspect"].as_f64().unwrap() / (f64::from(PAGE_H) / f64::from(PAGE_W)) - 1.0)
            .abs()
            < 1e-6
    );
}

#[test]
fn scan_with_a_camera_detects_the_page_on_the_distorted_photo() {
    let dir = workdir("detect");
    let camera = page_lens();
    write_photo_of(&dir.join("photo.png"), &camera, 235);
    io::write_camera_file(&dir.join("cam.yml"), &camera, CameraFileFormat::OpenCvYaml).unwrap();
    let out = docam(
        &dir,
        &[
            "scan",
            "photo.png",
            "--camera",
            "cam.yml",
            "--paper",
            "none",
            "-o",
            "p.png",
            "--report",
            "r.json",
        ],
    );
    assert!(out.status.success(), "{}", stderr_of(&out));
    let r = report(&dir);
    assert_eq!(r[0]["corners_source"], "detected");
    let error =
        (r[0]["measured_aspect"].as_f64().unwrap() / (f64::from(PAGE_H) / f64::from(PAGE_W)) - 1.0)
            .abs();
    // The page is found on the undistorted photo, where its sides are straight: measured 2.3e-5
    // (1.8e-2 when it was found on the distorted photo, its bowed sides fitted by straight lines).
    assert!(error < 1e-3, "aspect error {error:e} from detected corners");
}
