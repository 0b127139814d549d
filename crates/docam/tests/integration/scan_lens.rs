//! The scanner with a calibrated lens: a page photographed through a known distortion (a pinhole
//! photo rendered by warping a flat page, then distorted in this test by remapping it with the
//! lens model's inverse), scanned with and without the lens.

use docam::camera::{CameraError, Distortion, EulerZyz, Intrinsics, LensCamera};
use docam::enhance::Mode;
use docam::image::{Image, PixelFormat};
use docam::rectify::FocalSource;
use docam::scan::{FocalPolicy, PaperPolicy, Photo, Scan, ScanError, ScanOptions, scan};
use docam::warp::{WarpOptions, warp};
use nalgebra::{Matrix3, Vector2, Vector3};

const PAGE_W: u32 = 420;
const PAGE_H: u32 = 594; // A4 at 50.8 dpi
const FRAME: u32 = 12;
const BACKGROUND: [u8; 3] = [40, 60, 50];

/// A flat A4 page: a dark frame of [`FRAME`] px, a checker band in the middle, white elsewhere.
fn flat_page() -> Image {
    Image::from_fn(PAGE_W, PAGE_H, PixelFormat::Rgb, |x, y, p| {
        let v = if x < FRAME || y < FRAME || x >= PAGE_W - FRAME || y >= PAGE_H - FRAME {
            90
        } else if (200..400).contains(&y) && (x / 30 + y / 30) % 2 == 0 {
            30
        } else {
            235
        };
        p.copy_from_slice(&[v, v, v]);
    })
    .unwrap()
}

fn lens() -> LensCamera {
    LensCamera {
        intrinsics: Intrinsics {
            fx: 1400.0,
            fy: 1400.0,
            skew: 0.0,
            cx: 805.0,
            cy: 596.0,
        },
        distortion: Distortion {
            k1: -0.2,
            k2: 0.06,
            p1: 8e-4,
            p2: -6e-4,
            k3: 0.0,
        },
        width: 1600,
        height: 1200,
    }
}

/// Bilinear sample of channel `c` at (x, y), `None` outside.
fn sample(image: &Image, x: f64, y: f64, c: usize) -> Option<f64> {
    let (w, h) = (f64::from(image.width()), f64::from(image.height()));
    if !(x >= 0.0 && y >= 0.0 && x <= w - 1.0 && y <= h - 1.0) {
        return None;
    }
    let (x0, y0) = (x.floor().min(w - 2.0), y.floor().min(h - 2.0));
    let (fx, fy) = (x - x0, y - y0);
    let at =
        |dx: f64, dy: f64| f64::from(image.pixel((x0 + dx) as u32, (y0 + dy) as u32).unwrap()[c]);
    Some(
        (at(0.0, 0.0) * (1.0 - fx) + at(1.0, 0.0) * fx) * (1.0 - fy)
            + (at(0.0, 1.0) * (1.0 - fx) + at(1.0, 1.0) * fx) * fy,
    )
}

/// The distorted photo of the page tilted by `tilt`, the true corners in it (TL, TR, BR, BL,
/// observed pixels) and the camera.
fn shoot(tilt: f64) -> (Image, [Vector2<f64>; 4], LensCamera) {
    let camera = lens();
    let k = camera.intrinsics;
    let q = EulerZyz {
        phi: 0.5,
        theta: tilt,
        gamma: -0.4,
    }
    .rotation();
    let g = k.matrix() * hom::reference_plane(&q, &Vector3::new(0.03, -0.02, 2.2));
    let aspect = f64::from(PAGE_H) / f64::from(PAGE_W);
    let a = 1.0 / aspect.hypot(1.0);
    let b = aspect * a;
    let (w, h) = (f64::from(PAGE_W), f64::from(PAGE_H));
    let page_to_frame = Matrix3::new(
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
    let page_to_ideal = g * page_to_frame;
    let ideal = warp(
        &flat_page(),
        &page_to_ideal.try_inverse().unwrap(),
        1600,
        1200,
        &WarpOptions {
            fill: [BACKGROUND[0], BACKGROUND[1], BACKGROUND[2], 255],
            ..WarpOptions::default()
        },
    )
    .unwrap();
    let photo = Image::from_fn(1600, 1200, PixelFormat::Rgb, |x, y, p| {
        let at = camera
            .undistort_pixel(&Vector2::new(f64::from(x), f64::from(y)))
            .unwrap();
        for (c, o) in p.iter_mut().enumerate() {
            *o = sample(&ideal, at.x, at.y, c).map_or(BACKGROUND[c], |v| v.round() as u8);
        }
    })
    .unwrap();
    let edge = |x: f64, y: f64| {
        let ideal = hom::project(&page_to_ideal, &Vector2::new(x, y)).unwrap();
        camera.distort_pixel(&ideal).unwrap()
    };
    let (r, s) = (w - 0.5, h - 0.5);
    (
        photo,
        [edge(-0.5, -0.5), edge(r, -0.5), edge(r, s), edge(-0.5, s)],
        camera,
    )
}

/// The first position along `profile` where it rises through `threshold` (linear interpolation).
fn rising(profile: &[f64], threshold: f64) -> Option<f64> {
    profile
        .windows(2)
        .position(|p| p[0] < threshold && p[1] >= threshold)
        .map(|i| {
            let (a, b) = (profile[i], profile[i + 1]);
            i as f64 + (threshold - a) / (b - a)
        })
}

/// The largest distance (output pixels) of the inner edge of the page's frame from the straight
/// line fitted to it, over its four sides: 0 for a perfectly rectified page.
fn bowing(page: &Image) -> f64 {
    let (w, h) = (page.width() as usize, page.height() as usize);
    let value = |x: usize, y: usize| f64::from(page.pixel(x as u32, y as u32).unwrap()[0]);
    let threshold = (90.0 + 235.0) / 2.0;
    // Rows and columns 10 %–90 % along each side, avoiding the checker band's rows.
    let scale_y = h as f64 / f64::from(PAGE_H);
    let rows: Vec<usize> = (h / 10..h * 9 / 10)
        .filter(|&y| !(190.0..410.0).contains(&(y as f64 / scale_y)))
        .collect();
    let cols: Vec<usize> = (w / 10..w * 9 / 10).collect();
    let mut worst = 0.0_f64;
    let mut side = |points: Vec<(f64, f64)>| {
        // Fit t = α + β s by least squares; the residuals are the bowing.
        let n = points.len() as f64;
        let (ms, mt) = (
            points.iter().map(|p| p.0).sum::<f64>() / n,
            points.iter().map(|p| p.1).sum::<f64>() / n,
        );
        let sst: f64 = points.iter().map(|p| (p.0 - ms).powi(2)).sum();
        let beta = points.iter().map(|p| (p.0 - ms) * (p.1 - mt)).sum::<f64>() / sst;
        for &(s, t) in &points {
            worst = worst.max((t - mt - beta * (s - ms)).abs());
        }
    };
    let half_w = w / 3;
    let half_h = h / 3;
    side(
        rows.iter()
            .filter_map(|&y| {
                rising(
                    &(0..half_w).map(|x| value(x, y)).collect::<Vec<_>>(),
                    threshold,
                )
                .map(|x| (y as f64, x))
            })
            .collect(),
    );
    side(
        rows.iter()
            .filter_map(|&y| {
                rising(
                    &(0..half_w).map(|x| value(w - 1 - x, y)).collect::<Vec<_>>(),
                    threshold,
                )
                .map(|x| (y as f64, x))
            })
            .collect(),
    );
    side(
        cols.iter()
            .filter_map(|&x| {
                rising(
                    &(0..half_h).map(|y| value(x, y)).collect::<Vec<_>>(),
                    threshold,
                )
                .map(|y| (x as f64, y))
            })
            .collect(),
    );
    side(
        cols.iter()
            .filter_map(|&x| {
                rising(
                    &(0..half_h).map(|y| value(x, h - 1 - y)).collect::<Vec<_>>(),
                    threshold,
                )
                .map(|y| (x as f64, y))
            })
            .collect(),
    );
    worst
}

fn scan_with(photo: &Image, corners: [Vector2<f64>; 4], focal: FocalPolicy) -> Scan {
    // Geometry only: the enhancement would move the grey levels the bowing is measured on.
    let options = ScanOptions {
        focal,
        paper: PaperPolicy::None,
        mode: Mode::Photo,
        ..ScanOptions::default()
    };
    scan(&Photo::from(photo.clone()), Some(corners), &options).unwrap()
}

#[test]
fn with_the_lens_the_aspect_is_exact_and_the_page_edges_are_straight_without_it_they_bow() {
    let truth = f64::from(PAGE_H) / f64::from(PAGE_W);
    let (photo, corners, camera) = shoot(0.55);
    let with = scan_with(&photo, corners, FocalPolicy::Lens(camera));
    let without = scan_with(&photo, corners, FocalPolicy::Camera(camera.intrinsics));
    assert_eq!(with.report.focal.source, FocalSource::CameraFile);
    let with_error = (with.report.measured_aspect / truth - 1.0).abs();
    let without_error = (without.report.measured_aspect / truth - 1.0).abs();
    assert!(
        with_error < 1e-6,
        "aspect error with the lens {with_error:e}"
    );
    assert!(
        without_error > 5e-3,
        "aspect error without the lens {without_error:e}"
    );
    // Measured: aspect error 1e-16 with the lens, 1.05e-2 without; bowing 0.17 px and 3.2 px.
    let (bow_with, bow_without) = (bowing(&with.page), bowing(&without.page));
    assert!(bow_with < 0.5, "bowing with the lens {bow_with:.3} px");
    assert!(
        bow_without > 2.0,
        "bowing without the lens {bow_without:.3} px"
    );
    // The corners are reported as seen, and undistorted for the geometry.
    assert_eq!(with.report.corners.report_order(), corners);
    let camera_used = with.report.camera.expect("the lens camera is reported");
    for (i, c) in camera_used
        .undistorted_corners
        .report_order()
        .iter()
        .enumerate()
    {
        assert!((camera.distort_pixel(c).unwrap() - corners[i]).norm() < 1e-6);
    }
    assert!(without.report.camera.is_none());
}

#[test]
fn a_lens_without_distortion_scans_as_the_pinhole_camera() {
    let (photo, corners, camera) = shoot(0.4);
    let pinhole = LensCamera {
        distortion: Distortion::default(),
        ..camera
    };
    let a = scan_with(&photo, corners, FocalPolicy::Lens(pinhole));
    let b = scan_with(&photo, corners, FocalPolicy::Camera(camera.intrinsics));
    assert_eq!(a.report.measured_aspect, b.report.measured_aspect);
    assert_eq!(a.page, b.page);
}

#[test]
fn a_lens_for_another_aspect_is_refused_and_one_for_the_photo_before_resizing_is_scaled() {
    let (photo, corners, camera) = shoot(0.4);
    let other_aspect = LensCamera {
        width: 800,
        height: 500,
        ..camera
    };
    let options = |camera| ScanOptions {
        focal: FocalPolicy::Lens(camera),
        paper: PaperPolicy::None,
        mode: Mode::Photo,
        ..ScanOptions::default()
    };
    assert!(matches!(
        scan(
            &Photo::from(photo.clone()),
            Some(corners),
            &options(other_aspect)
        ),
        Err(ScanError::Camera(CameraError::ImageSizeMismatch {
            camera_width: 800,
            ..
        }))
    ));
    // The same camera calibrated on photos twice the size: K is scaled to this photo.
    let double = LensCamera {
        intrinsics: Intrinsics {
            fx: 2.0 * camera.intrinsics.fx,
            fy: 2.0 * camera.intrinsics.fy,
            skew: 2.0 * camera.intrinsics.skew,
            cx: 2.0 * camera.intrinsics.cx + 0.5,
            cy: 2.0 * camera.intrinsics.cy + 0.5,
        },
        width: 2 * camera.width,
        height: 2 * camera.height,
        ..camera
    };
    let scaled = scan(&Photo::from(photo.clone()), Some(corners), &options(double)).unwrap();
    let exact = scan(&Photo::from(photo), Some(corners), &options(camera)).unwrap();
    let used = scaled.report.camera.expect("the lens camera is reported");
    assert_eq!(used.camera, camera);
    assert_eq!(scaled.report.measured_aspect, exact.report.measured_aspect);
}

#[test]
fn a_page_whose_sides_bow_through_the_lens_is_found_with_confidence() {
    // The detector without the camera: the sides bow by a few pixels, as on real phone photos.
    // Their edges counted within 1 px of a straight line gave confidences of 0.42 and 0.53.
    use docam::detect::{DetectOptions, convex_iou, detect_page};
    for tilt in [0.3, 0.6] {
        let (photo, corners, _) = shoot(tilt);
        let found = detect_page(&photo, &DetectOptions::default()).unwrap();
        assert!(
            found.confidence >= 0.8,
            "tilt {tilt}: confidence {}",
            found.confidence
        );
        // Straight lines through bowed sides meet beyond the true corners: measured 0.957, 0.946.
        let ji = convex_iou(&found.corners, &corners);
        assert!(ji >= 0.94, "tilt {tilt}: JI {ji:.4}");
    }
}
