//! Integration tests of the lens warps of `docam::warp`: undistortion and homography-then-
//! distortion, against photos made in the test from an analytic ideal image by the lens model
//! (each photo pixel takes the ideal image's value at its undistorted position, so the photos
//! are exact up to rounding and no resampling of the code under test is involved).

use docam::camera::{Distortion, Intrinsics, LensCamera};
use docam::image::{Image, PixelFormat};
use docam::warp::{
    Interpolation, NewCamera, UndistortOptions, WarpError, WarpOptions, undistort,
    undistorted_intrinsics, warp, warp_through_lens,
};
use nalgebra::{Matrix3, Vector2};

const FILL: u8 = 3;

/// A smooth ideal image: values 28…228, never the fill value.
fn ideal(x: f64, y: f64) -> f64 {
    128.0 + 100.0 * (x / 7.0).sin() * (y / 9.0).cos()
}

fn lens() -> LensCamera {
    LensCamera {
        intrinsics: Intrinsics {
            fx: 300.0,
            fy: 305.0,
            skew: 0.0,
            cx: 161.0,
            cy: 118.5,
        },
        distortion: Distortion {
            k1: -0.3,
            k2: 0.08,
            p1: 1e-3,
            p2: -5e-4,
            k3: 0.0,
        },
        width: 320,
        height: 240,
    }
}

/// The photo of the ideal image through `camera`'s lens.
fn photo(camera: &LensCamera, format: PixelFormat) -> Image {
    Image::from_fn(camera.width, camera.height, format, |x, y, p| {
        let seen = Vector2::new(f64::from(x), f64::from(y));
        let at = camera.undistort_pixel(&seen).expect("inside the field");
        let v = ideal(at.x, at.y).round() as u8;
        for (c, o) in p.iter_mut().enumerate() {
            *o = v.wrapping_add(c as u8);
        }
    })
    .unwrap()
}

fn options() -> WarpOptions {
    WarpOptions {
        fill: [FILL; 4],
        ..WarpOptions::default()
    }
}

/// Mean and largest |output − expected| over the output pixels that are not fill, and their count.
fn compare(out: &Image, expected: impl Fn(f64, f64) -> f64) -> (f64, f64, usize) {
    let (mut sum, mut max, mut n) = (0.0, 0.0_f64, 0);
    for y in 0..out.height() {
        for x in 0..out.width() {
            let v = out.pixel(x, y).unwrap()[0];
            if v == FILL {
                continue;
            }
            let e = (f64::from(v) - expected(f64::from(x), f64::from(y))).abs();
            sum += e;
            max = max.max(e);
            n += 1;
        }
    }
    (sum / n as f64, max, n)
}

#[test]
fn undistort_recovers_the_ideal_image_of_a_distorted_photo() {
    let camera = lens();
    let photo = photo(&camera, PixelFormat::Gray);
    let out = undistort(
        &photo,
        &camera,
        &UndistortOptions {
            warp: options(),
            ..UndistortOptions::default()
        },
    )
    .unwrap();
    assert_eq!((out.width(), out.height()), (320, 240));
    let (mean, max, n) = compare(&out, ideal);
    // Bilinear interpolation of a smooth image plus two roundings.
    assert!(mean < 0.6 && max <= 3.0, "mean {mean:.3}, max {max}");
    // Barrel distortion squeezes a wider field into the photo: with the same K the whole output
    // sees the photo.
    assert_eq!(n, 320 * 240);
    // The photo itself is far from the ideal image (the test has teeth).
    let (raw_mean, _, _) = compare(&photo, ideal);
    assert!(raw_mean > 10.0, "{raw_mean}");
}

#[test]
fn undistort_recovers_the_ideal_image_with_bicubic_and_in_rgb() {
    let camera = lens();
    let photo = photo(&camera, PixelFormat::Rgb);
    let options = UndistortOptions {
        warp: WarpOptions {
            interpolation: Interpolation::Bicubic,
            ..options()
        },
        ..UndistortOptions::default()
    };
    let out = undistort(&photo, &camera, &options).unwrap();
    let (mean, max, _) = compare(&out, ideal);
    assert!(mean < 0.6 && max <= 3.0, "mean {mean:.3}, max {max}");
    // Channels keep their offsets.
    let p = out.pixel(160, 120).unwrap();
    assert_eq!((p[1].wrapping_sub(p[0]), p[2].wrapping_sub(p[0])), (1, 2));
}

#[test]
fn undistort_without_distortion_is_the_identity() {
    let camera = LensCamera {
        distortion: Distortion::default(),
        ..lens()
    };
    let photo = photo(&camera, PixelFormat::Rgba);
    let out = undistort(&photo, &camera, &UndistortOptions::default()).unwrap();
    assert_eq!(out, photo);
}

#[test]
fn alpha_zero_leaves_no_fill_and_alpha_one_keeps_every_photo_pixel() {
    let camera = lens();
    let photo = photo(&camera, PixelFormat::Gray);
    let run = |alpha: f64| {
        let options = UndistortOptions {
            camera: NewCamera::Alpha(alpha),
            warp: options(),
            ..UndistortOptions::default()
        };
        undistort(&photo, &camera, &options).unwrap()
    };
    let filled = run(0.0);
    assert!(
        filled.data().iter().all(|&v| v != FILL),
        "α = 0 left fill pixels"
    );
    let k0 = undistorted_intrinsics(&camera, &NewCamera::Alpha(0.0), 320, 240).unwrap();
    let (mean, max, _) = compare(&filled, |u, v| {
        // output pixel → normalized point of K'; the ideal image's pixel of it is K of that point
        let y = (v - k0.cy) / k0.fy;
        let x = (u - k0.cx) / k0.fx;
        let k = camera.intrinsics;
        ideal(k.fx * x + k.cx, k.fy * y + k.cy)
    });
    assert!(mean < 0.6 && max <= 3.0, "mean {mean:.3}, max {max}");

    let all = run(1.0);
    // The undistorted border bows inward at the middle of the sides (it reaches farthest out at
    // the photo's corners): there the output sees beyond the photo.
    assert_eq!(all.pixel(0, 120), Some(&[FILL][..]));
    assert_eq!(all.pixel(160, 0), Some(&[FILL][..]));
    let k1 = undistorted_intrinsics(&camera, &NewCamera::Alpha(1.0), 320, 240).unwrap();
    // Every border point of the photo lands inside the output.
    for t in 0..=100 {
        let (s, r) = (
            f64::from(t) / 100.0 * 320.0 - 0.5,
            f64::from(t) / 100.0 * 240.0 - 0.5,
        );
        for p in [(s, -0.5), (s, 239.5), (-0.5, r), (319.5, r)] {
            let x = camera.pixel_to_normalized(&Vector2::new(p.0, p.1)).unwrap();
            let (u, v) = (k1.fx * x.x + k1.cx, k1.fy * x.y + k1.cy);
            assert!(
                (-0.5 - 1e-6..=319.5 + 1e-6).contains(&u)
                    && (-0.5 - 1e-6..=239.5 + 1e-6).contains(&v),
                "{p:?} → ({u}, {v})"
            );
        }
    }
}

#[test]
fn the_output_size_and_k_can_be_chosen() {
    let camera = lens();
    let photo = photo(&camera, PixelFormat::Gray);
    // Half the size with K halved (pixel centres: c' = (c + ½)/2 − ½).
    let k = camera.intrinsics;
    let half = Intrinsics {
        fx: k.fx / 2.0,
        fy: k.fy / 2.0,
        skew: 0.0,
        cx: (k.cx + 0.5) / 2.0 - 0.5,
        cy: (k.cy + 0.5) / 2.0 - 0.5,
    };
    let options = UndistortOptions {
        camera: NewCamera::Given(half),
        size: Some((160, 120)),
        warp: options(),
    };
    let out = undistort(&photo, &camera, &options).unwrap();
    assert_eq!((out.width(), out.height()), (160, 120));
    let (mean, _, _) = compare(&out, |u, v| ideal(2.0 * u + 0.5, 2.0 * v + 0.5));
    // A 2× shrink of a smooth image (antialiased): small differences.
    assert!(mean < 2.0, "mean {mean:.3}");
}

#[test]
fn undistort_refuses_a_photo_of_another_size_and_bad_options() {
    let camera = lens();
    let small = Image::new(160, 120, PixelFormat::Gray).unwrap();
    assert!(matches!(
        undistort(&small, &camera, &UndistortOptions::default()),
        Err(WarpError::CameraSize { width: 160, .. })
    ));
    let photo = photo(&camera, PixelFormat::Gray);
    let bad = UndistortOptions {
        camera: NewCamera::Alpha(1.5),
        ..UndistortOptions::default()
    };
    assert!(matches!(
        undistort(&photo, &camera, &bad),
        Err(WarpError::InvalidAlpha(_))
    ));
    let singular = LensCamera {
        intrinsics: Intrinsics {
            fx: 0.0,
            ..camera.intrinsics
        },
        ..camera
    };
    assert!(matches!(
        undistort(&photo, &singular, &UndistortOptions::default()),
        Err(WarpError::InvalidLens(_))
    ));
}

#[test]
fn warp_through_lens_follows_the_homography_to_the_ideal_image_then_the_lens() {
    let camera = lens();
    let photo = photo(&camera, PixelFormat::Gray);
    // A perspective map from a 200 × 150 output onto the ideal image.
    let h = Matrix3::new(1.1, 0.15, 30.0, -0.05, 1.2, 20.0, 2e-4, 3e-4, 1.0);
    let out = warp_through_lens(&photo, &h, &camera, 200, 150, &options()).unwrap();
    let (mean, max, n) = compare(&out, |u, v| {
        let w = h[(2, 0)] * u + h[(2, 1)] * v + h[(2, 2)];
        ideal(
            (h[(0, 0)] * u + h[(0, 1)] * v + h[(0, 2)]) / w,
            (h[(1, 0)] * u + h[(1, 1)] * v + h[(1, 2)]) / w,
        )
    });
    assert!(mean < 0.6 && max <= 3.0, "mean {mean:.3}, max {max}");
    assert!(n > 200 * 150 * 9 / 10, "{n}");
    // Ignoring the lens gives the wrong picture.
    let plain = warp(&photo, &h, 200, 150, &options()).unwrap();
    let (wrong, _, _) = compare(&plain, |u, v| {
        let w = h[(2, 0)] * u + h[(2, 1)] * v + h[(2, 2)];
        ideal(
            (h[(0, 0)] * u + h[(0, 1)] * v + h[(0, 2)]) / w,
            (h[(1, 0)] * u + h[(1, 1)] * v + h[(1, 2)]) / w,
        )
    });
    assert!(wrong > 5.0, "{wrong}");
}

#[test]
fn warp_through_a_lens_without_distortion_matches_the_homography_warp() {
    let camera = LensCamera {
        distortion: Distortion::default(),
        ..lens()
    };
    let photo = photo(&camera, PixelFormat::Rgb);
    let h = Matrix3::new(0.9, 0.1, 25.0, -0.08, 1.05, 12.0, -1e-4, 2e-4, 1.0);
    for interpolation in [Interpolation::Bilinear, Interpolation::Bicubic] {
        let o = WarpOptions {
            interpolation,
            ..options()
        };
        let a = warp_through_lens(&photo, &h, &camera, 180, 160, &o).unwrap();
        let b = warp(&photo, &h, 180, 160, &o).unwrap();
        let worst = a
            .data()
            .iter()
            .zip(b.data())
            .map(|(&x, &y)| x.abs_diff(y))
            .max()
            .unwrap();
        assert!(worst <= 1, "{interpolation:?}: {worst}");
    }
}

#[test]
fn the_thread_count_does_not_change_the_result() {
    let camera = lens();
    let photo = photo(&camera, PixelFormat::Gray);
    let run = |threads: usize| {
        let o = UndistortOptions {
            warp: WarpOptions {
                threads,
                ..options()
            },
            ..UndistortOptions::default()
        };
        undistort(&photo, &camera, &o).unwrap()
    };
    assert_eq!(run(1), run(0));
    assert_eq!(run(1), run(3));
}

#[test]
fn points_beyond_the_fold_back_of_the_lens_are_filled_not_ghosted() {
    // k1 = −0.5: r (1 − 0.5 r²) peaks at r² = 2/3; further out the polynomial would fold back
    // into the photo.
    let camera = LensCamera {
        intrinsics: Intrinsics {
            fx: 100.0,
            fy: 100.0,
            skew: 0.0,
            cx: 159.5,
            cy: 119.5,
        },
        distortion: Distortion::radial(-0.5, 0.0),
        width: 320,
        height: 240,
    };
    let photo = Image::filled(320, 240, PixelFormat::Gray, &[200]).unwrap();
    let out = undistort(
        &photo,
        &camera,
        &UndistortOptions {
            warp: options(),
            ..UndistortOptions::default()
        },
    )
    .unwrap();
    // E.g. output (0, 119.5): x = −1.595, r² = 2.54, x_d = x (1 − 0.5 r²) = +0.43 — inside the
    // photo, on the wrong side: it must be fill, not a ghost of the photo.
    let r2 = |u: f64, v: f64| ((u - 159.5) / 100.0).powi(2) + ((v - 119.5) / 100.0).powi(2);
    for y in 0..240 {
        for x in 0..320 {
            let v = out.pixel(x, y).unwrap()[0];
            if r2(f64::from(x), f64::from(y)) > 2.0 / 3.0 + 0.01 {
                assert_eq!(v, FILL, "({x}, {y})");
            }
        }
    }
    assert_eq!(out.pixel(159, 119), Some(&[200][..]));
}
