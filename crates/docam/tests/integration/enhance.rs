//! The enhancement on generated photos with shading and a shadow (the test's own half-plane
//! shadow over clean scenes, and the generator's shadow category), against the clean flat page
//! (docam_scenes::render_flat): each scene is scanned with its true corners and true K, so the
//! page geometry is right and only the look is measured.
//!
//! Measures: PSNR over all channels, and SSIM (Wang, Bovik, Sheikh & Simoncelli, IEEE TIP 2004)
//! on the luma with 7 × 7 uniform windows on a 3-pixel grid, C1 = (0.01·255)², C2 = (0.03·255)²;
//! both on the page without a 2 % border (the warp blends the desk into the outermost pixels).
//! Run with `--nocapture` to see the figures.

use docam::enhance::{self, EnhanceOptions, IntegralImage, Mode};
use docam::image::{Image, PixelFormat};
use docam::scan::{FocalPolicy, OrientPolicy, PaperPolicy, Photo, ScanOptions, scan};
use docam_scenes::{Category, FlatOptions, GenerateOptions, PageKind, SceneSpec, render_flat};
use nalgebra::Vector2;
use proptest::prelude::*;

/// A clean-category scene of 1600 × 1200 pixels, the page filling 50–80 % of it, with a strong
/// light gradient and vignetting.
fn scene(seed: u64) -> SceneSpec {
    scene_sized(seed, (1600, 1200), (0.5, 0.8))
}

/// As [`scene`], `size` pixels, the page filling `fill` of the image.
fn scene_sized(seed: u64, size: (u32, u32), fill: (f64, f64)) -> SceneSpec {
    let options = GenerateOptions {
        size: Some(size),
        fill,
        max_tilt_deg: 35.0,
        ..GenerateOptions::default()
    };
    let mut spec = SceneSpec::generate(Category::Clean, seed, &options).unwrap();
    spec.photometric.gradient = 0.35;
    spec.photometric.exposure = 0.9 / 1.35;
    spec.photometric.vignette = 0.15;
    spec
}

fn srgb_to_linear(v: f64) -> f64 {
    if v <= 0.04045 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

fn linear_to_srgb(v: f64) -> f64 {
    if v <= 0.003_130_8 {
        v * 12.92
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

/// The photo with each pixel's light multiplied by `light(x, y)` per channel, in linear light.
fn relight(photo: &Image, light: impl Fn(f64, f64) -> [f64; 3]) -> Image {
    let decode: Vec<f64> = (0..=255)
        .map(|c| srgb_to_linear(f64::from(c) / 255.0))
        .collect();
    Image::from_fn(photo.width(), photo.height(), photo.format(), |x, y, p| {
        let src = photo.pixel(x, y).unwrap();
        let l = light(f64::from(x), f64::from(y));
        for c in 0..3 {
            let v = decode[usize::from(src[c])] * l[c];
            p[c] = (255.0 * linear_to_srgb(v.clamp(0.0, 1.0)) + 0.5) as u8;
        }
    })
    .unwrap()
}

/// A soft shadow across the photo: the light falls to `1 - depth` beyond a line through the
/// image centre at `angle`, over a penumbra `soft` pixels wide.
fn shadow(photo: &Image, angle: f64, depth: f64, soft: f64) -> Image {
    let (cx, cy) = (
        f64::from(photo.width()) / 2.0,
        f64::from(photo.height()) / 2.0,
    );
    let (nx, ny) = (angle.cos(), angle.sin());
    relight(photo, |x, y| {
        let d = ((x - cx) * nx + (y - cy) * ny) / soft;
        let t = (d + 0.5).clamp(0.0, 1.0);
        let s = 1.0 - depth * t * t * (3.0 - 2.0 * t);
        [s; 3]
    })
}

/// The scan of `photo` (of `spec`) with the true corners and K, in `mode`, and the clean flat
/// page at the scan's size and orientation.
fn scan_and_reference(spec: &SceneSpec, photo: &Image, mode: Mode) -> (Image, Image) {
    let truth = spec.ground_truth().unwrap();
    let corners = truth.corners.map(|c| Vector2::new(c[0], c[1]));
    let options = ScanOptions {
        focal: FocalPolicy::Camera(spec.camera.intrinsics()),
        paper: PaperPolicy::None,
        mode,
        orient: OrientPolicy::None,
        ..ScanOptions::default()
    };
    let scanned = scan(&Photo::from(photo.clone()), Some(corners), &options).unwrap();
    let top_corner = corners
        .iter()
        .position(|c| (c - scanned.report.corners.report_order()[0]).norm() < 1e-9)
        .unwrap();
    let flat = render_flat(
        &spec.page,
        scanned.page.width(),
        scanned.page.height(),
        &FlatOptions {
            top_corner,
            ..FlatOptions::default()
        },
    )
    .unwrap();
    (scanned.page, flat)
}

/// The image without a border of 2 % of each side.
fn inner(img: &Image) -> Image {
    let (w, h) = (img.width(), img.height());
    let (mx, my) = (w / 50, h / 50);
    Image::from_fn(w - 2 * mx, h - 2 * my, img.format(), |x, y, p| {
        p.copy_from_slice(img.pixel(x + mx, y + my).unwrap())
    })
    .unwrap()
}

fn psnr(a: &Image, b: &Image) -> f64 {
    let (a, b) = (inner(a), inner(b));
    assert_eq!(a.format(), b.format());
    let mse = a
        .data()
        .iter()
        .zip(b.data())
        .map(|(&x, &y)| (f64::from(x) - f64::from(y)).powi(2))
        .sum::<f64>()
        / a.data().len() as f64;
    10.0 * (255.0f64.powi(2) / mse.max(1e-12)).log10()
}

fn ssim(a: &Image, b: &Image) -> f64 {
    let (a, b) = (
        inner(&enhance::to_gray(a).unwrap()),
        inner(&enhance::to_gray(b).unwrap()),
    );
    let (w, h) = (a.width() as usize, a.height() as usize);
    let (c1, c2) = ((0.01f64 * 255.0).powi(2), (0.03f64 * 255.0).powi(2));
    let (da, db) = (a.data(), b.data());
    let (mut total, mut n) = (0.0, 0usize);
    for y in (0..h - 7).step_by(3) {
        for x in (0..w - 7).step_by(3) {
            let (mut sa, mut sb, mut saa, mut sbb, mut sab) = (0.0, 0.0, 0.0, 0.0, 0.0);
            for j in 0..7 {
                for i in 0..7 {
                    let (p, q) = (
                        f64::from(da[(y + j) * w + x + i]),
                        f64::from(db[(y + j) * w + x + i]),
                    );
                    sa += p;
                    sb += q;
                    saa += p * p;
                    sbb += q * q;
                    sab += p * q;
                }
            }
            let m = 49.0;
            let (ma, mb) = (sa / m, sb / m);
            let (va, vb, cov) = (saa / m - ma * ma, sbb / m - mb * mb, sab / m - ma * mb);
            total += ((2.0 * ma * mb + c1) * (2.0 * cov + c2))
                / ((ma * ma + mb * mb + c1) * (va + vb + c2));
            n += 1;
        }
    }
    total / n as f64
}

/// Scenes 1–3 with their gradient, vignetting and a shadow taking 55 % of the light.
fn shaded_photos() -> Vec<(SceneSpec, Image)> {
    shaded_photos_sized((1600, 1200), (0.5, 0.8))
}

/// As [`shaded_photos`], `size` pixels, the page filling `fill` of the image.
fn shaded_photos_sized(size: (u32, u32), fill: (f64, f64)) -> Vec<(SceneSpec, Image)> {
    [(1u64, 0.4), (2, 2.0), (3, -1.9)]
        .into_iter()
        .map(|(seed, angle)| {
            let spec = scene_sized(seed, size, fill);
            let photo = shadow(&spec.render().unwrap(), angle, 0.55, 60.0);
            (spec, photo)
        })
        .collect()
}

#[test]
fn color_mode_is_far_closer_to_the_clean_page_than_the_photo_under_shading_and_shadow() {
    for (spec, photo) in shaded_photos() {
        let (color, flat) = scan_and_reference(&spec, &photo, Mode::Color);
        let (raw, _) = scan_and_reference(&spec, &photo, Mode::Photo);
        let (p_color, p_raw) = (psnr(&color, &flat), psnr(&raw, &flat));
        let (s_color, s_raw) = (ssim(&color, &flat), ssim(&raw, &flat));
        eprintln!(
            "seed {}: color PSNR {p_color:.2} dB SSIM {s_color:.4}; photo PSNR {p_raw:.2} dB SSIM {s_raw:.4}",
            spec.seed
        );
        assert!(
            p_color > p_raw + 8.0,
            "seed {}: color {p_color:.2} dB vs photo {p_raw:.2} dB",
            spec.seed
        );
        assert!(p_color > 20.0, "seed {}: color {p_color:.2} dB", spec.seed);
        assert!(
            s_color > s_raw + 0.1,
            "seed {}: SSIM color {s_color:.4} vs photo {s_raw:.4}",
            spec.seed
        );
    }
}

/// The scene generator's shadow scenes 1–3 of `page` at 1600 × 1200, scanned in color and photo
/// modes, with the clean page: (seed, color, photo, clean).
fn generated_shadow_scans(page: PageKind) -> Vec<(u64, Image, Image, Image)> {
    let options = GenerateOptions {
        size: Some((1600, 1200)),
        fill: (0.5, 0.8),
        max_tilt_deg: 35.0,
        page: Some(page),
        ..GenerateOptions::default()
    };
    [1u64, 2, 3]
        .into_iter()
        .map(|seed| {
            let spec = SceneSpec::generate(Category::Shadow, seed, &options).unwrap();
            let photo = spec.render().unwrap();
            let (color, flat) = scan_and_reference(&spec, &photo, Mode::Color);
            let (raw, _) = scan_and_reference(&spec, &photo, Mode::Photo);
            (seed, color, raw, flat)
        })
        .collect()
}

#[test]
fn color_mode_removes_the_scene_generators_own_shadows() {
    // A4 documents (cards have their own test below).
    for (seed, color, raw, flat) in generated_shadow_scans(PageKind::A4) {
        let (p_color, p_raw) = (psnr(&color, &flat), psnr(&raw, &flat));
        let (q_color, q_raw) = (paper_psnr(&color, &flat), paper_psnr(&raw, &flat));
        eprintln!(
            "shadow scene {seed}: color PSNR {p_color:.2} dB, on bare paper {q_color:.2} dB; photo {p_raw:.2} dB, on bare paper {q_raw:.2} dB"
        );
        // At 2 MP the small print's blur bounds both PSNRs; on bare paper the light alone counts.
        assert!(
            p_color > p_raw + 3.0,
            "seed {seed}: color {p_color:.2} dB vs photo {p_raw:.2} dB"
        );
        assert!(
            q_color > q_raw + 10.0,
            "seed {seed}: bare paper, color {q_color:.2} dB vs photo {q_raw:.2} dB"
        );
    }
}

#[test]
fn color_mode_keeps_a_cards_colour_band_and_still_whitens_its_paper_under_a_shadow() {
    // The band is wider than the background's closing window: without telling print from light
    // it would be divided out and come out white.
    for (seed, color, raw, flat) in generated_shadow_scans(PageKind::Card) {
        // The band: the clean page's strongly coloured pixels (away from the border).
        let (a, f) = (inner(&color), inner(&flat));
        let band: Vec<usize> = f
            .data()
            .chunks_exact(3)
            .enumerate()
            .filter(|(_, p)| p.iter().max().unwrap() - p.iter().min().unwrap() > 80)
            .map(|(i, _)| i)
            .collect();
        assert!(
            band.len() * 10 > f.data().len() / 3,
            "seed {seed}: the card has no band to look at"
        );
        let mean = |img: &Image, c: usize| {
            band.iter()
                .map(|&i| f64::from(img.data()[3 * i + c]))
                .sum::<f64>()
                / band.len() as f64
        };
        let error = (0..3)
            .map(|c| (mean(&a, c) - mean(&f, c)).abs())
            .fold(0.0, f64::max);
        let (q_color, q_raw) = (paper_psnr(&color, &flat), paper_psnr(&raw, &flat));
        eprintln!(
            "card under a shadow {seed}: band colour off by {error:.1} levels at most; bare paper color {q_color:.2} dB, photo {q_raw:.2} dB"
        );
        assert!(
            error < 30.0,
            "seed {seed}: the band's mean colour is off by {error:.1} levels"
        );
        assert!(
            q_color > q_raw + 8.0,
            "seed {seed}: bare paper, color {q_color:.2} dB vs photo {q_raw:.2} dB"
        );
    }
}

/// PSNR over the pixels whose clean page is bare white paper with no ink within 3 pixels (the
/// light's error alone, not the print's blur), without the 2 % border.
fn paper_psnr(a: &Image, flat: &Image) -> f64 {
    let (a, f) = (inner(a), inner(&enhance::to_gray(flat).unwrap()));
    let (w, h) = (f.width() as usize, f.height() as usize);
    let (fd, c) = (f.data(), a.channels());
    let mut near_ink = vec![false; w * h];
    for y in 0..h {
        for x in 0..w {
            if fd[y * w + x] < 255 {
                for yy in y.saturating_sub(3)..(y + 4).min(h) {
                    for xx in x.saturating_sub(3)..(x + 4).min(w) {
                        near_ink[yy * w + xx] = true;
                    }
                }
            }
        }
    }
    let (mut se, mut n) = (0.0, 0usize);
    for (i, px) in a.data().chunks_exact(c).enumerate() {
        if !near_ink[i] {
            se += px
                .iter()
                .map(|&v| (255.0 - f64::from(v)).powi(2))
                .sum::<f64>();
            n += c;
        }
    }
    10.0 * (255.0f64.powi(2) / (se / n as f64).max(1e-12)).log10()
}

#[test]
fn gray_mode_is_far_closer_to_the_clean_page_luma_than_the_photo_luma() {
    for (spec, photo) in shaded_photos().into_iter().take(2) {
        let (gray, flat) = scan_and_reference(&spec, &photo, Mode::Gray);
        let (raw, _) = scan_and_reference(&spec, &photo, Mode::Photo);
        assert_eq!(gray.format(), PixelFormat::Gray);
        let flat = enhance::to_gray(&flat).unwrap();
        let (p_gray, p_raw) = (
            psnr(&gray, &flat),
            psnr(&enhance::to_gray(&raw).unwrap(), &flat),
        );
        eprintln!(
            "seed {}: gray PSNR {p_gray:.2} dB; photo luma {p_raw:.2} dB",
            spec.seed
        );
        assert!(
            p_gray > p_raw + 8.0,
            "seed {}: gray {p_gray:.2} dB vs photo {p_raw:.2} dB",
            spec.seed
        );
    }
}

/// F-measure of the ink of `bw` (0) against the ink of the clean page (luma < 128).
fn ink_f_measure(bw: &Image, flat: &Image) -> f64 {
    let (bw, flat) = (inner(bw), inner(&enhance::to_gray(flat).unwrap()));
    let (mut tp, mut fp, mut fn_) = (0u64, 0u64, 0u64);
    for (&b, &f) in bw.data().iter().zip(flat.data()) {
        match (b == 0, f < 128) {
            (true, true) => tp += 1,
            (true, false) => fp += 1,
            (false, true) => fn_ += 1,
            (false, false) => {}
        }
    }
    2.0 * tp as f64 / (2 * tp + fp + fn_) as f64
}

#[test]
fn bw_mode_gives_only_black_and_white_and_its_ink_is_the_clean_pages_ink() {
    // 8 MP photos: at 2 MP the body text's strokes are about a pixel wide, below what any
    // threshold can place.
    for (spec, photo) in shaded_photos_sized((3264, 2448), (0.5, 0.8)) {
        let (bw, flat) = scan_and_reference(&spec, &photo, Mode::Bw);
        assert_eq!(bw.format(), PixelFormat::Gray);
        assert!(
            bw.data().iter().all(|&v| v == 0 || v == 255),
            "seed {}",
            spec.seed
        );
        let f = ink_f_measure(&bw, &flat);
        eprintln!("seed {}: bw ink F-measure {f:.3}", spec.seed);
        assert!(f > 0.8, "seed {}: F-measure {f:.3}", spec.seed);
    }
}

#[test]
fn color_output_hardly_changes_under_a_uniform_gain_or_a_colour_cast() {
    let spec = scene(4);
    let photo = spec.render().unwrap();
    let (base, _) = scan_and_reference(&spec, &photo, Mode::Color);
    for gains in [[0.6; 3], [0.9, 1.0, 0.7], [0.75, 0.8, 1.0]] {
        let lit = relight(&photo, |_, _| gains);
        let (out, _) = scan_and_reference(&spec, &lit, Mode::Color);
        let (a, b) = (inner(&base), inner(&out));
        let mean_abs = a
            .data()
            .iter()
            .zip(b.data())
            .map(|(&x, &y)| (f64::from(x) - f64::from(y)).abs())
            .sum::<f64>()
            / a.data().len() as f64;
        eprintln!("gains {gains:?}: mean |difference| {mean_abs:.3} code values");
        assert!(
            mean_abs < 1.5,
            "gains {gains:?}: mean |difference| {mean_abs:.3}"
        );
    }
}

#[test]
fn color_mode_keeps_ink_colours_while_whitening_the_paper() {
    // Cream paper (240, 230, 200) lit from dim to bright, with a red bar and a blue bar.
    let page = Image::from_fn(600, 400, PixelFormat::Rgb, |x, y, p| {
        let light = 0.45 + 0.5 * f64::from(x) / 599.0;
        let reflect: [f64; 3] = match (x, y) {
            (100..500, 100..120) => [200.0, 30.0, 40.0],
            (100..500, 250..270) => [20.0, 90.0, 170.0],
            _ => [240.0, 230.0, 200.0],
        };
        for c in 0..3 {
            p[c] =
                (255.0 * linear_to_srgb(srgb_to_linear(reflect[c] / 255.0) * light)).round() as u8;
        }
    })
    .unwrap();
    let out = enhance::enhance(&page, &EnhanceOptions::default()).unwrap();
    for x in [30, 300, 570] {
        assert_eq!(
            out.pixel(x, 50),
            Some(&[255u8, 255, 255][..]),
            "paper at x = {x}"
        );
        let red = out.pixel(x.clamp(110, 490), 110).unwrap();
        assert!(
            red[0] > 180 && red[1] < 90 && red[2] < 100,
            "red at x = {x}: {red:?}"
        );
        let blue = out.pixel(x.clamp(110, 490), 260).unwrap();
        assert!(
            blue[2] > 150 && blue[0] < 80 && blue[1] < 130,
            "blue at x = {x}: {blue:?}"
        );
    }
    // The red is the same across the light's range.
    let (l, r) = (out.pixel(110, 110).unwrap(), out.pixel(490, 110).unwrap());
    assert!(
        (i32::from(l[0]) - i32::from(r[0])).abs() <= 8,
        "{l:?} vs {r:?}"
    );
}

proptest! {
    #[test]
    fn integral_image_window_sums_are_exact(
        w in 1u32..40, h in 1u32..40, seed in any::<u64>(),
        x0 in 0usize..45, y0 in 0usize..45, dx in 0usize..45, dy in 0usize..45,
    ) {
        let img = Image::from_fn(w, h, PixelFormat::Gray, |x, y, p| {
            let v = (u64::from(x) * 0x9E37_79B9 + u64::from(y) * 0x85EB_CA6B) ^ seed;
            p[0] = (v.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 56) as u8;
        }).unwrap();
        let ii = IntegralImage::new(&img).unwrap();
        let (x1, y1) = (x0 + dx, y0 + dy);
        let (mut sum, mut sq, mut n) = (0u64, 0u64, 0u32);
        for y in y0.min(h as usize)..y1.min(h as usize) {
            for x in x0.min(w as usize)..x1.min(w as usize) {
                let v = u64::from(img.pixel(x as u32, y as u32).unwrap()[0]);
                sum += v;
                sq += v * v;
                n += 1;
            }
        }
        let got = ii.window(x0, y0, x1, y1);
        prop_assert_eq!((got.count, u64::from(got.sum), got.sum_sq), (n, sum, sq));
    }
}
