//! The ceilings of a scan (`docam::scan::ScanLimits`, `MAX_THREADS`): an output too large, or
//! too many threads, is an error naming the limit before anything is allocated.

use docam::enhance::Mode;
use docam::image::{Image, PixelFormat};
use docam::rectify::Paper;
use docam::scan::{
    FocalPolicy, LimitExceeded, MAX_THREADS, PaperPolicy, Photo, ScanError, ScanLimits,
    ScanOptions, page_bytes, scan,
};
use nalgebra::Vector2;

/// A 400 × 300 photo of a bright 300 × 200 page seen head-on, and its corners.
fn head_on() -> (Photo, [Vector2<f64>; 4]) {
    let photo = Image::from_fn(400, 300, PixelFormat::Rgb, |x, y, p| {
        let page = (50..350).contains(&x) && (50..250).contains(&y);
        p.fill(if page { 230 } else { 20 });
    })
    .unwrap();
    let v = Vector2::new;
    let corners = [
        v(49.5, 49.5),
        v(349.5, 49.5),
        v(349.5, 249.5),
        v(49.5, 249.5),
    ];
    (Photo::from(photo), corners)
}

fn options(dpi: f64, mode: Mode) -> ScanOptions {
    ScanOptions {
        focal: FocalPolicy::Given(500.0),
        paper: PaperPolicy::Fixed(Paper::A4),
        dpi,
        mode,
        ..ScanOptions::default()
    }
}

#[test]
fn a_huge_dpi_is_refused_naming_the_pixel_limit_and_a_dpi_that_fits() {
    let (photo, corners) = head_on();
    let err = scan(&photo, Some(corners), &options(100_000.0, Mode::Photo)).unwrap_err();
    let message = err.to_string();
    let ScanError::OutputTooLarge {
        exceeded: LimitExceeded::Pixels { pixels, limit },
        max_dpi: Some(max_dpi),
        ..
    } = err
    else {
        panic!("expected the pixel limit, got {err:?}");
    };
    assert!(pixels > limit, "{message}");
    assert!(
        message.contains("Mpx") && message.contains("lower the dpi"),
        "{message}"
    );
    // The dpi the message suggests is within the limit (A4 at 1438 dpi is about 200 Mpx).
    assert!((1000.0..1500.0).contains(&max_dpi), "{max_dpi}");
    let small = ScanLimits {
        max_output_pixels: 2_000_000,
        ..ScanLimits::default()
    };
    let err = scan(
        &photo,
        Some(corners),
        &ScanOptions {
            limits: small,
            ..options(300.0, Mode::Photo)
        },
    )
    .unwrap_err();
    let ScanError::OutputTooLarge {
        max_dpi: Some(fits),
        ..
    } = err
    else {
        panic!("expected the pixel limit, got {err:?}");
    };
    let scanned = scan(
        &photo,
        Some(corners),
        &ScanOptions {
            limits: small,
            ..options(fits.floor(), Mode::Photo)
        },
    )
    .unwrap();
    let (w, h) = (scanned.page.width(), scanned.page.height());
    assert!(u64::from(w) * u64::from(h) <= 2_000_000, "{w}×{h}");
}

#[test]
fn the_memory_limit_counts_the_mode_s_buffers() {
    let (photo, corners) = head_on();
    // A4 landscape at 100 dpi: 1169 × 827 px. Black and white holds the integral images too.
    let (w, h) = (1169, 827);
    let bw = page_bytes(w, h, PixelFormat::Rgb, Mode::Bw);
    let color = page_bytes(w, h, PixelFormat::Rgb, Mode::Color);
    assert!(bw > color);
    let limits = ScanLimits {
        max_page_bytes: (bw + color) / 2,
        ..ScanLimits::default()
    };
    let run = |mode| {
        scan(
            &photo,
            Some(corners),
            &ScanOptions {
                limits,
                ..options(100.0, mode)
            },
        )
    };
    let page = run(Mode::Color).unwrap().page;
    assert_eq!((page.width(), page.height()), (w, h));
    match run(Mode::Bw) {
        Err(ScanError::OutputTooLarge {
            exceeded: LimitExceeded::Memory { bytes, limit },
            ..
        }) => assert_eq!((bytes, limit), (bw, limits.max_page_bytes)),
        other => panic!("expected the memory limit, got {other:?}"),
    }
}

#[test]
fn corners_far_outside_the_photo_without_a_paper_size_are_refused_before_the_warp() {
    let (photo, _) = head_on();
    // A square 2·10⁶ px a side around the image centre, seen head-on by a long lens.
    let (cx, cy, r) = (199.5, 149.5, 1e6);
    let v = Vector2::new;
    let far = [
        v(cx - r, cy - r),
        v(cx + r, cy - r),
        v(cx + r, cy + r),
        v(cx - r, cy + r),
    ];
    let err = scan(
        &photo,
        Some(far),
        &ScanOptions {
            focal: FocalPolicy::Given(1e7),
            paper: PaperPolicy::None,
            ..options(300.0, Mode::Photo)
        },
    )
    .unwrap_err();
    assert!(
        matches!(err, ScanError::OutputTooLarge { max_dpi: None, .. }),
        "{err:?}"
    );
    assert!(err.to_string().contains("corners"), "{err}");
}

#[test]
fn more_threads_than_the_limit_are_refused() {
    let (photo, corners) = head_on();
    let err = scan(
        &photo,
        Some(corners),
        &ScanOptions {
            threads: MAX_THREADS + 1,
            ..options(100.0, Mode::Photo)
        },
    )
    .unwrap_err();
    assert!(matches!(err, ScanError::TooManyThreads(n) if n == MAX_THREADS + 1));
}
