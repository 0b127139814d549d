//! Integration and property tests of `docam::warp`: the pixel convention, exactness, edges and
//! fill, the fast kernels against a plain f64 reference, antialiasing and threads.

use crate::common::noise;
use docam::image::{Image, PixelFormat};
use docam::warp::{Interpolation, WarpError, WarpOptions, warp, warp_forward, warp_into};
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;

const FORMATS: [PixelFormat; 3] = [PixelFormat::Gray, PixelFormat::Rgb, PixelFormat::Rgba];
const INTERPOLATIONS: [Interpolation; 2] = [Interpolation::Bilinear, Interpolation::Bicubic];

fn translation(tx: f64, ty: f64) -> Matrix3<f64> {
    Matrix3::new(1.0, 0.0, tx, 0.0, 1.0, ty, 0.0, 0.0, 1.0)
}

fn opts(interpolation: Interpolation) -> WarpOptions {
    WarpOptions {
        interpolation,
        ..WarpOptions::default()
    }
}

// ------------------------------------------------------------------------------------------
// The reference: straightforward f64, one pixel at a time, written from the module's docs.
// ------------------------------------------------------------------------------------------

fn keys(s: f64) -> f64 {
    let a = -0.5;
    let s = s.abs();
    if s <= 1.0 {
        (a + 2.0) * s.powi(3) - (a + 3.0) * s * s + 1.0
    } else if s < 2.0 {
        a * s.powi(3) - 5.0 * a * s * s + 8.0 * a * s - 4.0 * a
    } else {
        0.0
    }
}

/// Output pixel (u, v) = source value at P_H[(u, v)], taps clamped to the image, outside → fill.
fn reference(src: &Image, h: &Matrix3<f64>, width: u32, height: u32, o: &WarpOptions) -> Image {
    let (sw, sh) = (f64::from(src.width()), f64::from(src.height()));
    let c = src.channels();
    let centre = h * Vector3::new(
        (f64::from(width) - 1.0) / 2.0,
        (f64::from(height) - 1.0) / 2.0,
        1.0,
    );
    let sign = if centre.z < 0.0 { -1.0 } else { 1.0 };
    let at = |x: i64, y: i64, ch: usize| -> f64 {
        let x = x.clamp(0, i64::from(src.width()) - 1) as u32;
        let y = y.clamp(0, i64::from(src.height()) - 1) as u32;
        f64::from(src.pixel(x, y).unwrap()[ch])
    };
    Image::from_fn(width, height, src.format(), |u, v, px| {
        let p = h * Vector3::new(f64::from(u), f64::from(v), 1.0) * sign;
        let (x, y) = (p.x / p.z, p.y / p.z);
        let inside = p.z > 0.0 && x >= -0.5 && x <= sw - 0.5 && y >= -0.5 && y <= sh - 0.5;
        for (ch, out) in px.iter_mut().enumerate().take(c) {
            if !inside {
                *out = o.fill[ch];
                continue;
            }
            let (fx, fy) = (x.floor(), y.floor());
            let (tx, ty) = (x - fx, y - fy);
            let (ix, iy) = (fx as i64, fy as i64);
            let value = match o.interpolation {
                Interpolation::Bilinear => {
                    let top = at(ix, iy, ch) * (1.0 - tx) + at(ix + 1, iy, ch) * tx;
                    let bottom = at(ix, iy + 1, ch) * (1.0 - tx) + at(ix + 1, iy + 1, ch) * tx;
                    top * (1.0 - ty) + bottom * ty
                }
                Interpolation::Bicubic => {
                    let mut sum = 0.0;
                    for j in -1..=2 {
                        for i in -1..=2 {
                            let w = keys(tx - i as f64) * keys(ty - j as f64);
                            sum += w * at(ix + i, iy + j, ch);
                        }
                    }
                    sum
                }
            };
            *out = value.round().clamp(0.0, 255.0) as u8;
        }
    })
    .unwrap()
}

fn max_abs_diff(a: &Image, b: &Image) -> u8 {
    assert_eq!(
        (a.width(), a.height(), a.format()),
        (b.width(), b.height(), b.format())
    );
    a.data()
        .iter()
        .zip(b.data())
        .map(|(&x, &y)| x.abs_diff(y))
        .max()
        .unwrap_or(0)
}

// ------------------------------------------------------------------------------------------
// Exactness and the pixel convention
// ------------------------------------------------------------------------------------------

#[test]
fn an_integer_translation_is_bit_exact_for_every_format_and_interpolation() {
    for format in FORMATS {
        let src = noise(37, 29, format, 7);
        for interpolation in INTERPOLATIONS {
            for simd in [true, false] {
                for (tx, ty) in [(0, 0), (3, -2), (-5, 4), (30, 20)] {
                    let o = WarpOptions {
                        simd,
                        fill: [11, 22, 33, 44],
                        ..opts(interpolation)
                    };
                    let h = translation(f64::from(tx), f64::from(ty));
                    let out = warp(&src, &h, 41, 33, &o).unwrap();
                    for v in 0..33 {
                        for u in 0..41 {
                            let (x, y) = (u as i32 + tx, v as i32 + ty);
                            let expected = if (0..37).contains(&x) && (0..29).contains(&y) {
                                src.pixel(x as u32, y as u32).unwrap()
                            } else {
                                &o.fill[..format.channels()]
                            };
                            assert_eq!(
                                out.pixel(u, v).unwrap(),
                                expected,
                                "{format:?} {interpolation:?} simd={simd} t=({tx},{ty}) at ({u},{v})"
                            );
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn maps_taking_pixel_centres_to_pixel_centres_are_lossless() {
    let src = noise(20, 13, PixelFormat::Rgb, 3);
    // Output (u, v) ← source (19 − u, v): a mirror about the vertical centre line x = 9.5.
    let mirror = Matrix3::new(-1.0, 0.0, 19.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
    // Output (u, v) ← source (v, 12 − u): a quarter turn; the output is 13 × 20.
    let turn = Matrix3::new(0.0, 1.0, 0.0, -1.0, 0.0, 12.0, 0.0, 0.0, 1.0);
    for interpolation in INTERPOLATIONS {
        let o = opts(interpolation);
        let m = warp(&src, &mirror, 20, 13, &o).unwrap();
        let t = warp(&src, &turn, 13, 20, &o).unwrap();
        for y in 0..13 {
            for x in 0..20 {
                assert_eq!(m.pixel(19 - x, y), src.pixel(x, y));
                assert_eq!(t.pixel(12 - y, x), src.pixel(x, y));
            }
        }
    }
}

#[test]
fn a_half_pixel_shift_gives_the_mean_of_neighbouring_pixel_centres() {
    // (0, 0) is the centre of the top-left pixel, so x = 0.5 is halfway between pixels 0 and 1.
    let src = Image::from_fn(5, 1, PixelFormat::Gray, |x, _, p| p[0] = (40 * x) as u8).unwrap();
    for simd in [true, false] {
        let o = WarpOptions {
            simd,
            ..WarpOptions::default()
        };
        let out = warp(&src, &translation(0.5, 0.0), 4, 1, &o).unwrap();
        assert_eq!(out.data(), &[20, 60, 100, 140]);
        let out = warp(&src, &translation(0.25, 0.0), 4, 1, &o).unwrap();
        assert_eq!(out.data(), &[10, 50, 90, 130]);
    }
}

#[test]
fn samples_in_the_outer_half_pixel_border_clamp_to_the_edge_and_beyond_it_get_the_fill() {
    let src = Image::from_fn(4, 3, PixelFormat::Gray, |x, y, p| {
        p[0] = (50 + 10 * x + y) as u8
    })
    .unwrap();
    for interpolation in INTERPOLATIONS {
        for simd in [true, false] {
            let o = WarpOptions {
                simd,
                fill: [7, 0, 0, 0],
                ..opts(interpolation)
            };
            // Bilinear in the border reads the edge pixel; bicubic reads the image extended by
            // its edge pixels (taps clamped), as the reference does.
            let border = |out: &Image, u: u32, v: u32, x: u32, y: u32, t: &Matrix3<f64>| {
                let expected = match interpolation {
                    Interpolation::Bilinear => src.pixel(x, y).unwrap().to_vec(),
                    Interpolation::Bicubic => {
                        reference(&src, t, 5, 3, &o).pixel(u, v).unwrap().to_vec()
                    }
                };
                assert_eq!(
                    out.pixel(u, v).unwrap(),
                    &expected[..],
                    "{interpolation:?} simd={simd} ({u},{v})"
                );
            };
            // x = u − 0.4: u = 0 → −0.4 (border), u = 4 → 3.6 (past 3.5: fill).
            let t = translation(-0.4, 0.0);
            let out = warp(&src, &t, 5, 3, &o).unwrap();
            border(&out, 0, 1, 0, 1, &t);
            assert_eq!(out.pixel(4, 1), Some(&[7u8][..]));
            // x = u − 0.6: u = 0 → −0.6, outside.
            let out = warp(&src, &translation(-0.6, 0.0), 5, 3, &o).unwrap();
            assert_eq!(out.pixel(0, 1), Some(&[7u8][..]));
            // u = 1 → x = 0.4, inside (the source has no value below 50).
            assert_ne!(out.pixel(1, 1), Some(&[7u8][..]));
            // (x, y) = (u + 0.45, v + 0.45): (3, 2) → (3.45, 2.45), in the bottom-right border.
            let t = translation(0.45, 0.45);
            let out = warp(&src, &t, 5, 3, &o).unwrap();
            border(&out, 3, 2, 3, 2, &t);
            assert_eq!(out.pixel(4, 2), Some(&[7u8][..]));
        }
    }
}

#[test]
fn the_fill_value_is_per_channel() {
    let src = noise(8, 8, PixelFormat::Rgba, 1);
    let o = WarpOptions {
        fill: [1, 2, 3, 4],
        ..WarpOptions::default()
    };
    let out = warp(&src, &translation(100.0, 0.0), 10, 3, &o).unwrap();
    assert!(out.data().chunks_exact(4).all(|p| p == [1, 2, 3, 4]));
}

#[test]
fn pixels_beyond_the_vanishing_line_get_the_fill() {
    // w = 1 − u/20: the vanishing line is the column u = 20, crossing the 40 × 10 output.
    let src = noise(50, 50, PixelFormat::Gray, 5);
    let h = Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, -0.05, 0.0, 1.0);
    for simd in [true, false] {
        let o = WarpOptions {
            fill: [3, 0, 0, 0],
            simd,
            antialias: false,
            ..WarpOptions::default()
        };
        let out = warp(&src, &h, 40, 10, &o).unwrap();
        assert!(max_abs_diff(&out, &reference(&src, &h, 40, 10, &o)) <= 1);
        for v in 0..10 {
            for u in 20..40 {
                assert_eq!(out.pixel(u, v), Some(&[3u8][..]));
            }
        }
    }
}

#[test]
fn warp_forward_is_warp_by_the_inverse_map() {
    let src = noise(30, 30, PixelFormat::Rgb, 9);
    let forward = Matrix3::new(0.9, 0.1, 2.0, -0.05, 1.1, -1.0, 0.001, 0.002, 1.0);
    let inverse = forward.try_inverse().unwrap();
    let o = WarpOptions::default();
    assert_eq!(
        warp_forward(&src, &forward, 25, 25, &o).unwrap(),
        warp(&src, &inverse, 25, 25, &o).unwrap()
    );
}

#[test]
fn bad_homographies_sizes_and_formats_are_refused() {
    let src = noise(4, 4, PixelFormat::Gray, 1);
    let o = WarpOptions::default();
    let mut nan = Matrix3::identity();
    nan[(0, 1)] = f64::NAN;
    assert!(matches!(
        warp(&src, &nan, 4, 4, &o),
        Err(WarpError::NonFiniteHomography)
    ));
    assert!(matches!(
        warp_forward(&src, &nan, 4, 4, &o),
        Err(WarpError::NonFiniteHomography)
    ));
    let rank_two = Matrix3::new(1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 0.0, 1.0);
    assert!(matches!(
        warp(&src, &rank_two, 4, 4, &o),
        Err(WarpError::SingularHomography)
    ));
    assert!(matches!(
        warp_forward(&src, &rank_two, 4, 4, &o),
        Err(WarpError::SingularHomography)
    ));
    assert!(matches!(
        warp(&src, &Matrix3::identity(), 0, 4, &o),
        Err(WarpError::OutputSize(_))
    ));
    let mut dst = Image::new(4, 4, PixelFormat::Rgb).unwrap();
    assert!(matches!(
        warp_into(&src, &Matrix3::identity(), &mut dst, &o),
        Err(WarpError::FormatMismatch {
            source_format: PixelFormat::Gray,
            output: PixelFormat::Rgb
        })
    ));
}

#[test]
fn one_pixel_wide_or_high_sources_are_warped_with_edge_clamping() {
    for (w, h) in [(1, 1), (1, 5), (6, 1)] {
        let src = noise(w, h, PixelFormat::Rgb, 2);
        let m = Matrix3::new(0.7, 0.1, -0.3, 0.05, 0.6, -0.2, 0.0, 0.0, 1.0);
        for interpolation in INTERPOLATIONS {
            let o = WarpOptions {
                antialias: false,
                ..opts(interpolation)
            };
            let out = warp(&src, &m, 9, 9, &o).unwrap();
            assert!(max_abs_diff(&out, &reference(&src, &m, 9, 9, &o)) <= 1);
        }
    }
}

// ------------------------------------------------------------------------------------------
// Fast paths against the reference
// ------------------------------------------------------------------------------------------

/// A page homography of the kind `docam scan` uses: output (page) pixels to photo pixels, for a
/// 4:3 photo of `sw × sh` and an A4-shaped output of `ow × oh`, with the page tilted in depth.
fn page_homography(sw: f64, sh: f64, ow: f64, oh: f64) -> Matrix3<f64> {
    // Corners TL, TR, BR, BL of the page in the photo.
    let photo =
        [(0.255, 0.087), (0.738, 0.14), (0.795, 0.927), (0.19, 0.9)].map(|(x, y)| (x * sw, y * sh));
    let page = [
        (0.0, 0.0),
        (ow - 1.0, 0.0),
        (ow - 1.0, oh - 1.0),
        (0.0, oh - 1.0),
    ];
    homography_from_corners(&page, &photo)
}

/// The homography taking the four points `from` to `to` (DLT with h33 = 1, 8 × 8 solve).
fn homography_from_corners(from: &[(f64, f64); 4], to: &[(f64, f64); 4]) -> Matrix3<f64> {
    let mut a = nalgebra::SMatrix::<f64, 8, 8>::zeros();
    let mut b = nalgebra::SVector::<f64, 8>::zeros();
    for (k, (&(x, y), &(u, v))) in from.iter().zip(to).enumerate() {
        let r = 2 * k;
        a.row_mut(r)
            .copy_from_slice(&[x, y, 1.0, 0.0, 0.0, 0.0, -u * x, -u * y]);
        a.row_mut(r + 1)
            .copy_from_slice(&[0.0, 0.0, 0.0, x, y, 1.0, -v * x, -v * y]);
        b[r] = u;
        b[r + 1] = v;
    }
    let h = a.lu().solve(&b).unwrap();
    Matrix3::new(h[0], h[1], h[2], h[3], h[4], h[5], h[6], h[7], 1.0)
}

#[test]
fn a_realistic_page_warp_matches_the_reference_on_long_rows() {
    let src = noise(640, 480, PixelFormat::Rgb, 11);
    let h = page_homography(640.0, 480.0, 397.0, 561.0);
    for interpolation in INTERPOLATIONS {
        for simd in [true, false] {
            let o = WarpOptions {
                simd,
                antialias: false,
                ..opts(interpolation)
            };
            let out = warp(&src, &h, 397, 561, &o).unwrap();
            let d = max_abs_diff(&out, &reference(&src, &h, 397, 561, &o));
            assert!(d <= 1, "{interpolation:?} simd={simd}: max difference {d}");
        }
    }
}

fn arb_format() -> impl Strategy<Value = PixelFormat> {
    prop::sample::select(FORMATS.to_vec())
}

/// A random plausible homography: a near-affine part, a shift that may move the source partly
/// out of view, and a perspective row strong enough to put the vanishing line in some outputs.
fn arb_homography() -> impl Strategy<Value = Matrix3<f64>> {
    (
        (0.3..2.5f64, -0.6..0.6f64, -15.0..40.0f64),
        (-0.6..0.6f64, 0.3..2.5f64, -15.0..40.0f64),
        (-0.04..0.04f64, -0.04..0.04f64),
    )
        .prop_map(|((a, b, c), (d, e, f), (g, h))| Matrix3::new(a, b, c, d, e, f, g, h, 1.0))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn fast_bilinear_is_within_one_grey_level_of_the_f64_reference(
        format in arb_format(),
        (sw, sh) in (1u32..48, 1u32..48),
        (ow, oh) in (1u32..60, 1u32..40),
        h in arb_homography(),
        seed in any::<u64>(),
        fill in any::<[u8; 4]>(),
    ) {
        let src = noise(sw, sh, format, seed);
        for simd in [true, false] {
            let o = WarpOptions { simd, fill, antialias: false, threads: 1, ..WarpOptions::default() };
            let out = warp(&src, &h, ow, oh, &o).unwrap();
            let d = max_abs_diff(&out, &reference(&src, &h, ow, oh, &o));
            prop_assert!(d <= 1, "simd={} max difference {}", simd, d);
        }
    }

    #[test]
    fn bicubic_is_within_one_grey_level_of_the_f64_reference(
        format in arb_format(),
        (sw, sh) in (1u32..48, 1u32..48),
        (ow, oh) in (1u32..60, 1u32..40),
        h in arb_homography(),
        seed in any::<u64>(),
    ) {
        let src = noise(sw, sh, format, seed);
        for simd in [true, false] {
            let o = WarpOptions { simd, antialias: false, threads: 1, ..opts(Interpolation::Bicubic) };
            let out = warp(&src, &h, ow, oh, &o).unwrap();
            let d = max_abs_diff(&out, &reference(&src, &h, ow, oh, &o));
            prop_assert!(d <= 1, "simd={} max difference {}", simd, d);
        }
    }
}

#[test]
fn every_thread_count_gives_the_same_output() {
    let src = noise(300, 200, PixelFormat::Rgb, 4);
    let h = page_homography(300.0, 200.0, 150.0, 212.0);
    let run = |threads| {
        let o = WarpOptions {
            threads,
            ..WarpOptions::default()
        };
        warp(&src, &h, 150, 212, &o).unwrap()
    };
    let one = run(1);
    assert_eq!(one, run(0));
    assert_eq!(one, run(2));
    assert_eq!(one, run(3));
}

// ------------------------------------------------------------------------------------------
// Round trip and antialiasing
// ------------------------------------------------------------------------------------------

/// A synthetic page with sharp detail, rendered with exact area coverage (16 × 16 samples per
/// pixel) as a camera or scanner would: dark "text" strokes 2–4.5 px wide in words and lines,
/// 1.5 px rules, and a 4 px checkerboard in the bottom quarter, contrast 20 / 235.
fn synthetic_page(width: u32, height: u32) -> Image {
    let ink = |x: f64, y: f64| {
        let line = (y / 14.0).floor();
        let in_line = y.rem_euclid(14.0) >= 4.0 && line % 2.0 == 0.0;
        let word = ((x / 9.0).floor() * 7.0 + line * 13.0).rem_euclid(23.0) > 6.0;
        let stroke = x.rem_euclid(7.0) < 2.0 + (line / 2.0).rem_euclid(3.0) * 1.25;
        let rule = y.rem_euclid(50.0) < 1.5 || x.rem_euclid(64.0) < 1.5;
        let checker = y > f64::from(height) * 0.75
            && ((x / 4.0).floor() + (y / 4.0).floor()).rem_euclid(2.0) == 0.0;
        (in_line && word && stroke) || rule || checker
    };
    const N: u32 = 16;
    Image::from_fn(width, height, PixelFormat::Gray, |x, y, p| {
        let mut dark = 0u32;
        for j in 0..N {
            for i in 0..N {
                let sx = f64::from(x) - 0.5 + (f64::from(i) + 0.5) / f64::from(N);
                let sy = f64::from(y) - 0.5 + (f64::from(j) + 0.5) / f64::from(N);
                dark += u32::from(ink(sx, sy));
            }
        }
        let c = f64::from(dark) / f64::from(N * N);
        p[0] = (235.0 - 215.0 * c).round() as u8;
    })
    .unwrap()
}

/// The 3 × 3 box blur of a gray image (edges clamped): what a one-pixel blur does to the page.
fn box_blur(img: &Image) -> Image {
    let (w, h) = (i64::from(img.width()), i64::from(img.height()));
    Image::from_fn(img.width(), img.height(), PixelFormat::Gray, |x, y, p| {
        let mut sum = 0u32;
        for dy in -1..=1 {
            for dx in -1..=1 {
                let sx = (i64::from(x) + dx).clamp(0, w - 1) as u32;
                let sy = (i64::from(y) + dy).clamp(0, h - 1) as u32;
                sum += u32::from(img.pixel(sx, sy).unwrap()[0]);
            }
        }
        p[0] = ((sum + 4) / 9) as u8;
    })
    .unwrap()
}

/// PSNR (dB) of `b` against `a` over the pixels where `mask` holds.
fn psnr(a: &Image, b: &Image, mask: impl Fn(u32, u32) -> bool) -> f64 {
    let (mut se, mut n) = (0.0, 0usize);
    for y in 0..a.height() {
        for x in 0..a.width() {
            if mask(x, y) {
                let d = f64::from(a.pixel(x, y).unwrap()[0]) - f64::from(b.pixel(x, y).unwrap()[0]);
                se += d * d;
                n += 1;
            }
        }
    }
    10.0 * (255.0f64.powi(2) / (se / n as f64)).log10()
}

#[test]
fn a_round_trip_of_a_synthetic_page_stays_sharp() {
    // The page (320 × 400) is photographed by a mild perspective that enlarges it by about
    // 1.3× (a few corner tiles of the return map pass the antialiasing threshold), then rectified
    // back by the inverse map, both with default options. PSNR over the page minus an 8 px
    // margin. Measured: bilinear 25.4 dB, bicubic 33.4 dB; a 3 × 3 box blur of the page scores
    // 18.3 dB, and a bilinear round trip by a quarter-pixel shift 23.1 dB.
    let page = synthetic_page(320, 400);
    let corners = [(0.0, 0.0), (319.0, 0.0), (319.0, 399.0), (0.0, 399.0)];
    let photo = [(20.0, 15.0), (400.0, 40.0), (430.0, 520.0), (10.0, 560.0)];
    let page_to_photo = homography_from_corners(&corners, &photo);
    let photo_to_page = page_to_photo.try_inverse().unwrap();
    let inner = |x: u32, y: u32| (8..312).contains(&x) && (8..392).contains(&y);
    let blurred = psnr(&page, &box_blur(&page), inner);
    let mut results = Vec::new();
    for (interpolation, floor) in [
        (Interpolation::Bilinear, 24.5),
        (Interpolation::Bicubic, 32.0),
    ] {
        let o = opts(interpolation);
        // warp's map is output → source: for the photo, photo → page.
        let shot = warp(&page, &photo_to_page, 450, 580, &o).unwrap();
        let back = warp(&shot, &page_to_photo, 320, 400, &o).unwrap();
        let p = psnr(&page, &back, inner);
        eprintln!("{interpolation:?}: round trip PSNR {p:.2} dB (3 × 3 blur: {blurred:.2} dB)");
        results.push(p);
        assert!(p >= floor, "{interpolation:?}: PSNR {p:.2} dB < {floor} dB");
        assert!(
            p > blurred + 5.0,
            "{interpolation:?}: PSNR {p:.2} dB, 3 × 3 blur {blurred:.2} dB"
        );
    }
    // Bicubic keeps edges sharper than bilinear.
    assert!(results[1] > results[0] + 5.0, "{results:?}");
}

fn mean_and_std(img: &Image) -> (f64, f64) {
    let n = img.data().len() as f64;
    let mean = img.data().iter().map(|&v| f64::from(v)).sum::<f64>() / n;
    let var = img
        .data()
        .iter()
        .map(|&v| (f64::from(v) - mean).powi(2))
        .sum::<f64>()
        / n;
    (mean, var.sqrt())
}

#[test]
fn antialiasing_turns_a_shrunk_fine_checkerboard_grey() {
    // A 1 px checkerboard (0/255) shrunk by 2.5× and 4.5×, turned by 0.1 and 0.3 rad so that no
    // sample grid lines up with it; the map stays inside the source. Its area average is 127.5.
    let src = Image::from_fn(500, 500, PixelFormat::Gray, |x, y, p| {
        p[0] = if (x + y) % 2 == 0 { 255 } else { 0 }
    })
    .unwrap();
    for angle in [0.1f64, 0.3] {
        for scale in [2.5f64, 4.5] {
            let (c, s) = (angle.cos() * scale, angle.sin() * scale);
            let h = Matrix3::new(c, -s, 120.0, s, c, 5.0, 0.0, 0.0, 1.0);
            let on = warp(&src, &h, 60, 60, &WarpOptions::default()).unwrap();
            let plain = WarpOptions {
                antialias: false,
                ..WarpOptions::default()
            };
            let off = warp(&src, &h, 60, 60, &plain).unwrap();
            let (mean_on, std_on) = mean_and_std(&on);
            let (_, std_off) = mean_and_std(&off);
            let case = format!("angle {angle} scale {scale}");
            assert!((mean_on - 127.5).abs() < 2.0, "{case}: mean {mean_on}");
            assert!(std_on < 5.0, "{case}: antialiased std {std_on}");
            assert!(
                std_off > 40.0,
                "{case}: plain std {std_off}, expected aliasing"
            );
        }
    }
}

#[test]
fn antialiasing_keeps_a_constant_image_constant_and_smooth_content_unchanged() {
    let value = [10, 128, 250, 77];
    let shrink = Matrix3::new(2.5, 0.3, 5.0, 0.2, 3.1, 5.0, 0.0005, 0.0003, 1.0);
    for format in FORMATS {
        let c = format.channels();
        let flat = Image::filled(200, 150, format, &value[..c]).unwrap();
        for interpolation in INTERPOLATIONS {
            for simd in [true, false] {
                let o = WarpOptions {
                    simd,
                    ..opts(interpolation)
                };
                let out = warp(&flat, &shrink, 60, 45, &o).unwrap();
                assert!(
                    out.data().chunks_exact(c).all(|p| p == &value[..c]),
                    "{format:?} {interpolation:?} simd={simd}"
                );
            }
        }
    }
    // On a smooth ramp, the box prefilter of a linear function is the function at the centre.
    let ramp = Image::from_fn(300, 300, PixelFormat::Gray, |x, y, p| {
        p[0] = ((x + y) / 3) as u8
    })
    .unwrap();
    let uniform = Matrix3::new(3.0, 0.0, 1.0, 0.0, 3.0, 1.0, 0.0, 0.0, 1.0);
    let aa = warp(&ramp, &uniform, 90, 90, &WarpOptions::default()).unwrap();
    let plain = warp(
        &ramp,
        &uniform,
        90,
        90,
        &WarpOptions {
            antialias: false,
            ..WarpOptions::default()
        },
    )
    .unwrap();
    assert!(max_abs_diff(&aa, &plain) <= 1);
}

#[test]
fn an_antialiased_pixel_is_the_mean_of_a_regular_grid_of_samples_inside_it() {
    // A uniform shrink by 2.8 × 2.2 (plus a shift): every tile gets k_u × k_v = 3 × 3 samples per
    // output pixel, at u + (i + ½)/3 − ½, v + (j + ½)/3 − ½. The same samples, taken by a plain
    // warp onto a 3× finer grid and box-averaged here, give the same output (to rounding).
    let src = noise(200, 160, PixelFormat::Rgb, 8);
    let h = Matrix3::new(2.8, 0.0, 3.0, 0.0, 2.2, 2.0, 0.0, 0.0, 1.0);
    let (w, hh) = (60u32, 60u32);
    let aa = warp(&src, &h, w, hh, &WarpOptions::default()).unwrap();
    let third = 1.0 / 3.0;
    let fine_to_out = Matrix3::new(
        third,
        0.0,
        third / 2.0 - 0.5,
        0.0,
        third,
        third / 2.0 - 0.5,
        0.0,
        0.0,
        1.0,
    );
    let plain = WarpOptions {
        antialias: false,
        ..WarpOptions::default()
    };
    let fine = warp(&src, &(h * fine_to_out), 3 * w, 3 * hh, &plain).unwrap();
    for v in 0..hh {
        for u in 0..w {
            for c in 0..3 {
                let mut sum = 0u32;
                for j in 0..3 {
                    for i in 0..3 {
                        sum += u32::from(fine.pixel(3 * u + i, 3 * v + j).unwrap()[c]);
                    }
                }
                let mean = (sum + 4) / 9;
                let got = u32::from(aa.pixel(u, v).unwrap()[c]);
                assert!(
                    got.abs_diff(mean) <= 1,
                    "({u},{v}) channel {c}: {got} vs {mean}"
                );
            }
        }
    }
    // And the antialiased output is not the plain one.
    assert!(max_abs_diff(&aa, &warp(&src, &h, w, hh, &plain).unwrap()) > 20);
}
