//! The scanner end to end on a photo rendered from a known flat page under a known camera.

use docam::camera::{EulerZyz, Intrinsics};
use docam::enhance::Mode;
use docam::image::{Image, PixelFormat};
use docam::rectify::{FocalSource, Paper};
use docam::scan::{FocalPolicy, PaperPolicy, Photo, ScanOptions, scan};
use docam::warp::{WarpOptions, warp};
use nalgebra::{Matrix3, Vector2, Vector3};

const PAGE_W: u32 = 420;
const PAGE_H: u32 = 594; // A4 at 50.8 dpi
const FOCAL: f64 = 1400.0;

/// A flat A4 page with content: a grey frame, bars and a checker, on white.
fn flat_page() -> Image {
    Image::from_fn(PAGE_W, PAGE_H, PixelFormat::Rgb, |x, y, p| {
        let v = if x < 12 || y < 12 || x >= PAGE_W - 12 || y >= PAGE_H - 12 {
            90
        } else if (100..500).contains(&y) && (x / 30 + y / 30) % 2 == 0 {
            30
        } else {
            235
        };
        p.copy_from_slice(&[v, v, (v as u16 * 9 / 10) as u8]);
    })
    .unwrap()
}

/// Maps page pixels (u, v) to the page frame ρ of docam::rectify (corners (±a, ±b) on the unit
/// circle, ρ_y down).
fn page_pixels_to_frame() -> Matrix3<f64> {
    let aspect = f64::from(PAGE_H) / f64::from(PAGE_W);
    let a = 1.0 / aspect.hypot(1.0);
    let b = aspect * a;
    let (w, h) = (f64::from(PAGE_W), f64::from(PAGE_H));
    Matrix3::new(
        2.0 * a / w,
        0.0,
        -a + a / w,
        0.0,
        2.0 * b / h,
        -b + b / h,
        0.0,
        0.0,
        1.0,
    )
}

/// A 1600 × 1200 photo of the page tilted by `tilt` radians, with the true corners (TL, TR, BR, BL).
fn shoot(tilt: f64) -> (Image, [Vector2<f64>; 4], Intrinsics) {
    let k = Intrinsics {
        fx: FOCAL,
        fy: FOCAL,
        skew: 0.0,
        cx: 799.5,
        cy: 599.5,
    };
    let q = EulerZyz {
        phi: 0.7,
        theta: tilt,
        gamma: -0.6,
    }
    .rotation();
    let g = k.matrix() * hom::reference_plane(&q, &Vector3::new(0.02, -0.03, 2.3));
    let page_to_photo = g * page_pixels_to_frame();
    let edge = |x: f64, y: f64| hom::project(&page_to_photo, &Vector2::new(x, y)).unwrap();
    let (w, h) = (f64::from(PAGE_W) - 0.5, f64::from(PAGE_H) - 0.5);
    let corners = [edge(-0.5, -0.5), edge(w, -0.5), edge(w, h), edge(-0.5, h)];
    let photo = warp(
        &flat_page(),
        &page_to_photo.try_inverse().unwrap(),
        1600,
        1200,
        &WarpOptions {
            fill: [40, 60, 50, 255],
            ..WarpOptions::default()
        },
    )
    .unwrap();
    (photo, corners, k)
}

fn psnr(a: &Image, b: &Image) -> f64 {
    let mse = a
        .data()
        .iter()
        .zip(b.data())
        .map(|(&x, &y)| (f64::from(x) - f64::from(y)).powi(2))
        .sum::<f64>()
        / a.data().len() as f64;
    10.0 * (255.0f64.powi(2) / mse).log10()
}

#[test]
fn scan_recovers_the_flat_page_from_exact_corners_and_k() {
    let (photo, corners, k) = shoot(0.6);
    let options = ScanOptions {
        focal: FocalPolicy::Camera(k),
        paper: PaperPolicy::Fixed(Paper::A4),
        dpi: 50.8,
        mode: Mode::Photo,
        ..ScanOptions::default()
    };
    // corners in a scrambled order: the scanner orders them
    let scrambled = [corners[2], corners[0], corners[3], corners[1]];
    let scanned = scan(&Photo::from(photo.clone()), Some(scrambled), &options).unwrap();
    assert!(
        (scanned.report.measured_aspect - f64::from(PAGE_H) / f64::from(PAGE_W)).abs() < 1e-9,
        "{}",
        scanned.report.measured_aspect
    );
    assert_eq!(
        (scanned.page.width(), scanned.page.height()),
        (PAGE_W, PAGE_H)
    );
    let quality = psnr(&scanned.page, &flat_page());
    // two bilinear resamplings of sharp edges: measured 29.0 dB
    assert!(quality > 27.0, "PSNR {quality:.1} dB");
    assert_eq!(scanned.report.focal.source, FocalSource::CameraFile);
    assert_eq!(scanned.report.focal.principal_point, [k.cx, k.cy]);
}

#[test]
fn a_snapped_paper_size_keeps_the_output_corners_on_the_photo_corners() {
    // A focal length 15 % off: the measured aspect is off too, yet snaps to A4; the output must
    // still show the whole page edge to edge (stretched by the snap), not a crop or a border.
    let (photo, corners, _) = shoot(0.6);
    let options = ScanOptions {
        focal: FocalPolicy::Given(FOCAL * 0.85),
        paper: PaperPolicy::Fixed(Paper::A4),
        dpi: 50.8,
        mode: Mode::Photo,
        ..ScanOptions::default()
    };
    let scanned = scan(&Photo::from(photo.clone()), Some(corners), &options).unwrap();
    let truth = f64::from(PAGE_H) / f64::from(PAGE_W);
    assert!(
        (scanned.report.measured_aspect / truth - 1.0).abs() > 0.005,
        "{}",
        scanned.report.measured_aspect
    );
    assert_eq!(
        (scanned.page.width(), scanned.page.height()),
        (PAGE_W, PAGE_H)
    );
    let quality = psnr(&scanned.page, &flat_page());
    assert!(quality > 24.0, "PSNR {quality:.1} dB");
}

#[test]
fn scan_measures_the_true_aspect_and_snaps_to_a4() {
    for tilt in [0.0, 0.3, 0.6, 1.0] {
        let (photo, corners, _) = shoot(tilt);
        let options = ScanOptions {
            focal: FocalPolicy::Given(FOCAL),
            ..ScanOptions::default()
        };
        let scanned = scan(&Photo::from(photo.clone()), Some(corners), &options).unwrap();
        let truth = f64::from(PAGE_H) / f64::from(PAGE_W);
        assert!(
            (scanned.report.measured_aspect / truth - 1.0).abs() < 1e-9,
            "tilt {tilt}: {}",
            scanned.report.measured_aspect
        );
        let paper = scanned.report.paper.expect("snapped");
        assert_eq!(paper.paper, Paper::A4);
        // A4 at 300 dpi
        assert_eq!((scanned.page.width(), scanned.page.height()), (2480, 3508));
        assert_eq!(scanned.report.output.dpi, Some(300.0));
        assert!(
            (scanned.report.plane.angles.theta - tilt).abs() < 1e-9,
            "tilt {tilt}"
        );
    }
}

#[test]
fn scan_without_k_takes_exif_then_the_page_then_the_prior() {
    // EXIF first
    let (photo, corners, _) = shoot(0.8);
    let scanned = scan(
        &Photo {
            exif_focal_px: Some(1000.0),
            ..Photo::from(photo.clone())
        },
        Some(corners),
        &ScanOptions::default(),
    )
    .unwrap();
    assert_eq!(
        (scanned.report.focal.source, scanned.report.focal.px),
        (FocalSource::Exif, 1000.0)
    );
    // without a camera, the principal point is the image centre (CONVENTIONS.md)
    let centre = [
        (f64::from(photo.width()) - 1.0) / 2.0,
        (f64::from(photo.height()) - 1.0) / 2.0,
    ];
    assert_eq!(scanned.report.focal.principal_point, centre);
    // without EXIF, the page's vanishing points
    let scanned = scan(
        &Photo::from(photo.clone()),
        Some(corners),
        &ScanOptions::default(),
    )
    .unwrap();
    assert_eq!(
        scanned.report.focal.source,
        FocalSource::PageVanishingPoints
    );
    // The page's f is weighed against the focal prior for corners with 2 px of noise
    // (rectify::fit_page_focal), so exact corners land near, not on, the true f: 1397.6 px of
    // 1400 measured.
    assert!(
        (scanned.report.focal.px / FOCAL - 1.0).abs() < 1e-2,
        "{}",
        scanned.report.focal.px
    );
    // a frontal page: f is not observable, the prior is next
    let (photo, corners, _) = shoot(0.0);
    let scanned = scan(
        &Photo::from(photo.clone()),
        Some(corners),
        &ScanOptions::default(),
    )
    .unwrap();
    assert_eq!(scanned.report.focal.source, FocalSource::Prior);
}

#[test]
fn scan_without_a_paper_size_keeps_the_source_resolution() {
    let (photo, corners, k) = shoot(0.5);
    let options = ScanOptions {
        focal: FocalPolicy::Camera(k),
        paper: PaperPolicy::None,
        ..ScanOptions::default()
    };
    let scanned = scan(&Photo::from(photo.clone()), Some(corners), &options).unwrap();
    assert!(scanned.report.paper.is_none() && scanned.report.output.dpi.is_none());
    let [tl, tr, br, bl] = scanned.report.corners.report_order();
    let across = (tr - tl).norm().max((br - bl).norm());
    let down = (bl - tl).norm().max((br - tr).norm());
    let (w, h) = (
        f64::from(scanned.page.width()),
        f64::from(scanned.page.height()),
    );
    assert!(
        w >= across.round() && h >= down.round(),
        "{w}×{h} for sides {across:.1}, {down:.1}"
    );
    assert!((h / w / scanned.report.measured_aspect - 1.0).abs() < 0.01);
}

#[test]
fn scan_refuses_corners_that_are_no_page() {
    let (photo, _, k) = shoot(0.5);
    let options = ScanOptions {
        focal: FocalPolicy::Camera(k),
        ..ScanOptions::default()
    };
    let v = Vector2::new;
    let collinear = [v(0.0, 0.0), v(100.0, 0.0), v(200.0, 0.0), v(50.0, 80.0)];
    assert!(scan(&Photo::from(photo.clone()), Some(collinear), &options).is_err());
    let nan = [
        v(f64::NAN, 0.0),
        v(100.0, 0.0),
        v(100.0, 100.0),
        v(0.0, 100.0),
    ];
    assert!(scan(&Photo::from(photo.clone()), Some(nan), &options).is_err());
    let bad_dpi = ScanOptions {
        dpi: 0.0,
        ..options
    };
    let square = [v(0.0, 0.0), v(100.0, 0.0), v(100.0, 100.0), v(0.0, 100.0)];
    assert!(scan(&Photo::from(photo.clone()), Some(square), &bad_dpi).is_err());
}
