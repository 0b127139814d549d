//! The page geometry on arbitrary floats: four corners and a focal length through
//! `PageCorners::from_points`, the Sec. 6 pose and its refinement, the page's focal fit, and a
//! whole scan of a small photo (output capped so that an execution stays fast).
#![no_main]

use docam::camera::Intrinsics;
use docam::enhance::Mode;
use docam::image::{Image, PixelFormat};
use docam::rectify::{
    FocalFitOptions, PageCorners, RefineOptions, estimate_pose, fit_page_focal, refine_pose,
};
use docam::scan::{FocalPolicy, OrientPolicy, PaperPolicy, Photo, ScanLimits, ScanOptions, scan};
use libfuzzer_sys::fuzz_target;
use nalgebra::Vector2;

/// The photo's size (pixels).
const SIZE: (u32, u32) = (64, 48);

fuzz_target!(|data: &[u8]| {
    let values: Vec<f64> = data
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .collect();
    let [x1, y1, x2, y2, x3, y3, x4, y4, f, dpi] = match values.get(..10) {
        Some(v) => <[f64; 10]>::try_from(v).unwrap(),
        None => return,
    };
    let v = Vector2::new;
    let points = [v(x1, y1), v(x2, y2), v(x3, y3), v(x4, y4)];
    let (width, height) = SIZE;
    if let Ok(corners) = PageCorners::from_points(points) {
        let _ = fit_page_focal(&corners, width, height, &FocalFitOptions::default());
        let k = Intrinsics {
            fx: f,
            fy: f,
            skew: 0.0,
            cx: 31.5,
            cy: 23.5,
        };
        if let Ok(sec6) = estimate_pose(&corners, &k.matrix()) {
            let _ = refine_pose(&corners, &k.matrix(), &sec6.pose, &RefineOptions::default());
        }
    }
    let photo = Image::from_fn(width, height, PixelFormat::Gray, |x, y, p| {
        p[0] = ((x * 7 + y * 3) % 256) as u8;
    })
    .unwrap();
    let options = ScanOptions {
        focal: if f.is_sign_positive() {
            FocalPolicy::Given(f)
        } else {
            FocalPolicy::Auto
        },
        paper: if dpi.is_sign_positive() {
            PaperPolicy::Auto
        } else {
            PaperPolicy::None
        },
        dpi: dpi.abs(),
        mode: Mode::Photo,
        orient: OrientPolicy::None,
        threads: 1,
        limits: ScanLimits {
            max_output_pixels: 1 << 16,
            ..ScanLimits::default()
        },
        ..ScanOptions::default()
    };
    if let Ok(scanned) = scan(&Photo::from(photo), Some(points), &options) {
        let page = scanned.page;
        assert!(u64::from(page.width()) * u64::from(page.height()) <= 1 << 16);
    }
});
