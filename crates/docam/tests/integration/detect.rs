//! Page detection on synthetic photos rendered here with exact corners: a light page (with
//! lines of "text") seen by a pinhole camera over a darker textured desk, antialiased by
//! supersampling and blurred in linear light, encoded to sRGB, with noise.

use docam::camera::EulerZyz;
use docam::detect::{DetectError, DetectOptions, PageDetection, convex_iou, detect_page};
use docam::image::{Image, PixelFormat};
use docam::io::{PngCompression, ReadOptions, decode_image};
use nalgebra::{Matrix3, Vector2, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

type V2 = Vector2<f64>;

/// A photographed page: the page plane's homography G (page units → pixels, Eq. 86) and its
/// half extents, the colours, the desk's texture, blur and noise.
#[derive(Clone)]
struct Scene {
    width: u32,
    height: u32,
    g: Matrix3<f64>,
    half: (f64, f64),
    /// sRGB colours (0–255) of the page and the desk.
    page: [f64; 3],
    desk: [f64; 3],
    /// Relative amplitude of the desk's value-noise texture.
    texture: f64,
    /// Relative brightness change of the page across it (a light gradient).
    shading: f64,
    text: bool,
    /// Gaussian blur (pixels) and noise (grey levels) of the photo.
    blur: f64,
    noise: f64,
    format: PixelFormat,
    seed: u64,
}

/// The page's homography for a camera of focal `f` pixels at the image centre looking at a page
/// with Euler angles (φ, θ, γ) at distance `z` (page units), shifted by (dx, dy).
fn camera_page(
    width: u32,
    height: u32,
    f: f64,
    angles: (f64, f64, f64),
    shift: (f64, f64, f64),
) -> Matrix3<f64> {
    let k = Matrix3::new(
        f,
        0.0,
        (f64::from(width) - 1.0) / 2.0,
        0.0,
        f,
        (f64::from(height) - 1.0) / 2.0,
        0.0,
        0.0,
        1.0,
    );
    let q = EulerZyz {
        phi: angles.0,
        theta: angles.1,
        gamma: angles.2,
    }
    .rotation();
    k * hom::reference_plane(&q, &Vector3::new(shift.0, shift.1, shift.2))
}

fn project(g: &Matrix3<f64>, p: V2) -> V2 {
    hom::project(g, &p).expect("the page is in front of the camera")
}

/// An A4 page (half extents 0.5 × 0.5√2) with text, light on a darker blue-grey desk, in an
/// 800 × 600 RGB photo with 1 px blur and noise of 3 grey levels.
fn base_scene(g: Matrix3<f64>) -> Scene {
    Scene {
        width: 800,
        height: 600,
        g,
        half: (0.5, 0.5 * 2f64.sqrt()),
        page: [230.0, 228.0, 222.0],
        desk: [70.0, 80.0, 95.0],
        texture: 0.3,
        shading: 0.06,
        text: true,
        blur: 1.0,
        noise: 3.0,
        format: PixelFormat::Rgb,
        seed: 1,
    }
}

impl Scene {
    /// The page's corners in the image, in the page's own order (ρ = (−a, −b), (a, −b), (a, b),
    /// (−a, b)).
    fn page_corners(&self) -> [V2; 4] {
        let (a, b) = self.half;
        [(-a, -b), (a, -b), (a, b), (-a, b)].map(|(x, y)| project(&self.g, V2::new(x, y)))
    }

    /// The corners as the detector must report them: clockwise on the screen, starting at the
    /// left end of the side whose midpoint is highest in the image.
    fn expected(&self) -> [V2; 4] {
        let mut q = self.page_corners();
        let area: f64 = (0..4).map(|i| q[i].perp(&q[(i + 1) % 4])).sum();
        if area < 0.0 {
            q = [q[0], q[3], q[2], q[1]];
        }
        let top = (0..4)
            .min_by(|&i, &j| {
                let yi = q[i].y + q[(i + 1) % 4].y;
                let yj = q[j].y + q[(j + 1) % 4].y;
                yi.total_cmp(&yj)
            })
            .unwrap();
        [0, 1, 2, 3].map(|k| q[(top + k) % 4])
    }
}

/// Value noise in [−1, 1]: random values on a grid of `cell` pixels, smoothly interpolated.
struct ValueNoise {
    cell: f64,
    cols: usize,
    values: Vec<f64>,
}

impl ValueNoise {
    fn new(rng: &mut ChaCha8Rng, width: u32, height: u32, cell: f64) -> Self {
        let cols = (f64::from(width) / cell) as usize + 3;
        let rows = (f64::from(height) / cell) as usize + 3;
        let values = (0..cols * rows)
            .map(|_| rng.random_range(-1.0..1.0))
            .collect();
        Self { cell, cols, values }
    }

    fn at(&self, x: f64, y: f64) -> f64 {
        let (u, v) = (x / self.cell + 1.0, y / self.cell + 1.0);
        let (i, j) = (u.floor() as usize, v.floor() as usize);
        let s = |t: f64| t * t * (3.0 - 2.0 * t);
        let (fx, fy) = (s(u - u.floor()), s(v - v.floor()));
        let g = |i: usize, j: usize| self.values[j * self.cols + i];
        let top = g(i, j) + (g(i + 1, j) - g(i, j)) * fx;
        let bottom = g(i, j + 1) + (g(i + 1, j + 1) - g(i, j + 1)) * fx;
        top + (bottom - top) * fy
    }
}

/// sRGB decoding and encoding (IEC 61966-2-1), values 0–255.
fn to_linear(v: f64) -> f64 {
    let c = v / 255.0;
    255.0
        * if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
}

fn to_srgb(v: f64) -> f64 {
    let c = (v / 255.0).clamp(0.0, 1.0);
    255.0
        * if c <= 0.003_130_8 {
            12.92 * c
        } else {
            1.055 * c.powf(1.0 / 2.4) - 0.055
        }
}

fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

/// Separable Gaussian blur of an interleaved f64 image, borders replicated.
fn blur(img: &mut [f64], width: usize, height: usize, channels: usize, sigma: f64) {
    if sigma <= 0.0 {
        return;
    }
    let r = (3.0 * sigma).ceil() as isize;
    let k: Vec<f64> = (-r..=r)
        .map(|i| (-0.5 * (i * i) as f64 / (sigma * sigma)).exp())
        .collect();
    let sum: f64 = k.iter().sum();
    let k: Vec<f64> = k.iter().map(|v| v / sum).collect();
    let mut tmp = vec![0.0; img.len()];
    for y in 0..height {
        for x in 0..width {
            for c in 0..channels {
                tmp[(y * width + x) * channels + c] = (-r..=r)
                    .map(|i| {
                        let xx = (x as isize + i).clamp(0, width as isize - 1) as usize;
                        k[(i + r) as usize] * img[(y * width + xx) * channels + c]
                    })
                    .sum();
            }
        }
    }
    for y in 0..height {
        for x in 0..width {
            for c in 0..channels {
                img[(y * width + x) * channels + c] = (-r..=r)
                    .map(|i| {
                        let yy = (y as isize + i).clamp(0, height as isize - 1) as usize;
                        k[(i + r) as usize] * tmp[(yy * width + x) * channels + c]
                    })
                    .sum();
            }
        }
    }
}

/// Supersampling factor per axis for the page's outline.
const SUPERSAMPLE: usize = 8;

fn render(s: &Scene) -> Image {
    let (w, h) = (s.width as usize, s.height as usize);
    let mut rng = ChaCha8Rng::seed_from_u64(s.seed);
    let octaves = [(48.0, 0.5), (15.0, 0.3), (5.0, 0.2)]
        .map(|(cell, amp)| (ValueNoise::new(&mut rng, s.width, s.height, cell), amp));
    let ginv = s.g.try_inverse().expect("G is invertible");
    // The outline as four lines a·x + b·y + c ≥ 0 inside.
    let mut q = s.page_corners();
    let area: f64 = (0..4).map(|i| q[i].perp(&q[(i + 1) % 4])).sum();
    if area < 0.0 {
        q.reverse();
    }
    let lines: Vec<(V2, f64)> = (0..4)
        .map(|i| {
            let (a, b) = (q[i], q[(i + 1) % 4]);
            let d = (b - a).normalize();
            let n = V2::new(-d.y, d.x); // interior side for clockwise order on the screen
            (n, -n.dot(&a))
        })
        .collect();
    let inside = |x: f64, y: f64| lines.iter().all(|(n, c)| n.x * x + n.y * y + c >= 0.0);
    let (a, b) = s.half;
    let mut img = vec![0.0; w * h * 3];
    for y in 0..h {
        for x in 0..w {
            let (fx, fy) = (x as f64, y as f64);
            let dmin = lines
                .iter()
                .map(|(n, c)| n.x * fx + n.y * fy + c)
                .fold(f64::INFINITY, f64::min);
            let cover = if dmin > 1.0 {
                1.0
            } else if dmin < -1.0 {
                0.0
            } else {
                let mut count = 0;
                for i in 0..SUPERSAMPLE {
                    for j in 0..SUPERSAMPLE {
                        let sx = fx + (i as f64 + 0.5) / SUPERSAMPLE as f64 - 0.5;
                        let sy = fy + (j as f64 + 0.5) / SUPERSAMPLE as f64 - 0.5;
                        if inside(sx, sy) {
                            count += 1;
                        }
                    }
                }
                count as f64 / (SUPERSAMPLE * SUPERSAMPLE) as f64
            };
            let tex: f64 = octaves.iter().map(|(n, amp)| amp * n.at(fx, fy)).sum();
            let desk = s.desk.map(|c| c * (1.0 + s.texture * tex));
            let mut page = s.page;
            if cover > 0.0 {
                // Page coordinates of the pixel, for shading and text.
                let p = ginv * Vector3::new(fx, fy, 1.0);
                let (u, v) = (p.x / p.z, p.y / p.z);
                let shade = 1.0 - s.shading * (u / a + v / b);
                let pitch = 2.0 * b / 40.0;
                let row = ((v + b) / pitch).floor();
                let in_row = ((v + b) / pitch).fract() < 0.45;
                let word = ((u + a) / (0.09 * a)).floor();
                let is_text = s.text
                    && u.abs() < 0.8 * a
                    && v.abs() < 0.85 * b
                    && in_row
                    && ((row * 7.0 + word * 13.0) % 5.0) != 0.0
                    && ((u + a) / (0.09 * a)).fract() < 0.8;
                let ink = if is_text { 0.35 } else { 1.0 };
                page = page.map(|c| c * shade * ink);
            }
            for c in 0..3 {
                img[(y * w + x) * 3 + c] =
                    cover * to_linear(page[c]) + (1.0 - cover) * to_linear(desk[c]);
            }
        }
    }
    blur(&mut img, w, h, 3, s.blur);
    let rgb: Vec<u8> = img
        .iter()
        .map(|&v| {
            (to_srgb(v) + s.noise * gaussian(&mut rng))
                .round()
                .clamp(0.0, 255.0) as u8
        })
        .collect();
    let data = match s.format {
        PixelFormat::Rgb => rgb,
        PixelFormat::Rgba => rgb
            .chunks_exact(3)
            .flat_map(|p| [p[0], p[1], p[2], 255])
            .collect(),
        PixelFormat::Gray => rgb
            .chunks_exact(3)
            .map(|p| {
                (0.299 * f64::from(p[0]) + 0.587 * f64::from(p[1]) + 0.114 * f64::from(p[2]))
                    .round() as u8
            })
            .collect(),
    };
    Image::from_vec(s.width, s.height, s.format, data).expect("consistent size")
}

/// A random scene: A4 page, tilt up to `max_tilt`, any in-plane rotation, filling a good part of
/// an 800 × 600 frame with all corners at least 10 px inside.
fn random_scene(seed: u64, max_tilt: f64) -> Scene {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    loop {
        let f = rng.random_range(600.0..1400.0);
        let angles = (
            rng.random_range(-3.2..3.2),
            rng.random_range(0.0..max_tilt),
            rng.random_range(-3.2..3.2),
        );
        let z = rng.random_range(2.6..4.5) * f / 1000.0;
        let shift = (
            rng.random_range(-0.15..0.15),
            rng.random_range(-0.1..0.1),
            z,
        );
        let g = camera_page(800, 600, f, angles, shift);
        let scene = Scene {
            desk: [
                rng.random_range(60.0..120.0),
                rng.random_range(50.0..100.0),
                rng.random_range(40.0..90.0),
            ],
            blur: rng.random_range(0.6..1.4),
            seed,
            ..base_scene(g)
        };
        let c = scene.page_corners();
        let margin_ok = c
            .iter()
            .all(|p| p.x > 10.0 && p.y > 10.0 && p.x < 789.0 && p.y < 589.0);
        let area = (0..4)
            .map(|i| c[i].perp(&c[(i + 1) % 4]))
            .sum::<f64>()
            .abs()
            / 2.0;
        let frac = area / 480_000.0;
        if margin_ok && (0.2..0.85).contains(&frac) {
            return scene;
        }
    }
}

/// Every corner at least 10 px inside the frame: the scene shows the whole page.
fn assert_in_view(scene: &Scene) {
    let (w, h) = (f64::from(scene.width), f64::from(scene.height));
    for p in scene.page_corners() {
        assert!(
            p.x > 10.0 && p.y > 10.0 && p.x < w - 11.0 && p.y < h - 11.0,
            "corner {p:?} not in view"
        );
    }
}

fn corner_errors(found: &PageDetection, want: &[V2; 4]) -> [f64; 4] {
    [0, 1, 2, 3].map(|k| (found.corners[k] - want[k]).norm())
}

fn detect(scene: &Scene) -> Result<PageDetection, DetectError> {
    detect_page(&render(scene), &DetectOptions::default())
}

#[test]
fn corners_of_tilted_pages_on_textured_desks_are_within_a_pixel() {
    let mut errors = Vec::new();
    let mut jaccard = Vec::new();
    for seed in 0..12 {
        let scene = random_scene(100 + seed, 50f64.to_radians());
        let want = scene.expected();
        let found = detect(&scene).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        let e = corner_errors(&found, &want);
        assert!(
            e.iter().all(|&e| e < 1.0),
            "seed {seed}: corner errors {e:?} px, found {:?}, want {want:?}",
            found.corners
        );
        assert!(
            found.confidence > 0.5,
            "seed {seed}: confidence {}",
            found.confidence
        );
        errors.extend(e);
        jaccard.push(convex_iou(&found.corners, &want));
    }
    let mean = errors.iter().sum::<f64>() / errors.len() as f64;
    let max = errors.iter().copied().fold(0.0, f64::max);
    let ji = jaccard.iter().sum::<f64>() / jaccard.len() as f64;
    println!(
        "corner error over {} corners: mean {mean:.3} px, max {max:.3} px; mean JI {ji:.5}",
        errors.len()
    );
    assert!(ji > 0.99);
}

#[test]
fn corner_order_is_tl_tr_br_bl_under_any_in_plane_rotation() {
    let (width, height) = (800, 600);
    // Rotations about the optical axis in 25° steps, skipping those within 5° of the ties at
    // 45° + k·90° (two sides equally near the top).
    let angles: Vec<f64> = (0..15)
        .map(|k| 10.0 + 25.0 * f64::from(k))
        .filter(|a: &f64| {
            ((a - 45.0).rem_euclid(90.0)).min(90.0 - (a - 45.0).rem_euclid(90.0)) > 5.0
        })
        .collect();
    assert!(angles.len() >= 10);
    for (i, deg) in angles.iter().enumerate() {
        let g = camera_page(
            width,
            height,
            900.0,
            (0.0, 0.25, deg.to_radians()),
            (0.02, 0.0, 2.8),
        );
        let scene = Scene {
            seed: 7 + i as u64,
            ..base_scene(g)
        };
        assert_in_view(&scene);
        let want = scene.expected();
        let found = detect(&scene).unwrap_or_else(|e| panic!("{deg}°: {e}"));
        let e = corner_errors(&found, &want);
        assert!(
            e.iter().all(|&e| e < 1.0),
            "{deg}°: errors {e:?}, found {:?}, want {want:?}",
            found.corners
        );
        // TL is the left end of the top side, and the order runs clockwise on the screen.
        let c = found.corners;
        assert!(
            c[0].x < c[1].x,
            "{deg}°: TL {:?} right of TR {:?}",
            c[0],
            c[1]
        );
        let area: f64 = (0..4).map(|k| c[k].perp(&c[(k + 1) % 4])).sum();
        assert!(area > 0.0);
    }
}

#[test]
fn no_page_is_found_on_a_textured_desk_alone() {
    let mut scene = random_scene(5, 0.5);
    // Shrink the page to nothing, far outside the frame.
    scene.half = (1e-6, 1e-6);
    scene.g = camera_page(800, 600, 900.0, (0.0, 0.0, 0.0), (100.0, 100.0, 2.0));
    for seed in 0..4 {
        scene.seed = seed;
        scene.texture = 0.5;
        match detect(&scene) {
            Err(DetectError::NoPageFound { .. }) => {}
            other => panic!("seed {seed}: expected no page, got {other:?}"),
        }
    }
    let flat = Image::filled(800, 600, PixelFormat::Rgb, &[128, 120, 110]).unwrap();
    assert_eq!(
        detect_page(&flat, &DetectOptions::default()),
        Err(DetectError::NoPageFound {
            best_confidence: None
        })
    );
}

#[test]
fn a_page_below_the_minimum_area_is_not_reported() {
    let g = camera_page(800, 600, 900.0, (0.3, 0.2, 0.1), (0.0, 0.0, 7.0));
    let scene = Scene {
        text: false,
        seed: 3,
        ..base_scene(g)
    };
    assert_in_view(&scene);
    let c = scene.page_corners();
    let frac = (0..4)
        .map(|i| c[i].perp(&c[(i + 1) % 4]))
        .sum::<f64>()
        .abs()
        / 2.0
        / 480_000.0;
    assert!(frac < 0.1, "area fraction {frac}");
    assert!(matches!(
        detect(&scene),
        Err(DetectError::NoPageFound { .. })
    ));
    // The same page is found when the limit allows it.
    let small = DetectOptions {
        min_area_fraction: 0.02,
        ..DetectOptions::default()
    };
    let found = detect_page(&render(&scene), &small).expect("found with a lower limit");
    assert!(
        corner_errors(&found, &scene.expected())
            .iter()
            .all(|&e| e < 1.0)
    );
}

#[test]
fn a_corner_slightly_out_of_view_is_found_where_the_sides_meet() {
    let g = camera_page(800, 600, 900.0, (0.2, 0.3, 0.15), (0.0, 0.0, 2.8));
    let mut scene = Scene {
        desk: [90.0, 70.0, 50.0],
        seed: 11,
        ..base_scene(g)
    };
    // Shift the image so that the lowest corner lies 15 px below the frame.
    let c = scene.page_corners();
    let lowest = c.iter().map(|p| p.y).fold(f64::NEG_INFINITY, f64::max);
    let dy = 600.0 + 15.0 - lowest;
    scene.g = Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, dy, 0.0, 0.0, 1.0) * scene.g;
    let want = scene.expected();
    assert!(want.iter().filter(|p| p.y > 599.5).count() == 1);
    let found = detect(&scene).expect("page found");
    let e = corner_errors(&found, &want);
    assert!(e.iter().all(|&e| e < 1.0), "errors {e:?}");
    assert!(found.evidence.in_frame < 1.0);
}

#[test]
fn grey_rgb_and_rgba_photos_give_the_same_corners() {
    let mut scene = random_scene(42, 0.6);
    let mut results = Vec::new();
    for format in [PixelFormat::Rgb, PixelFormat::Rgba, PixelFormat::Gray] {
        scene.format = format;
        let found = detect(&scene).unwrap_or_else(|e| panic!("{format:?}: {e}"));
        assert!(
            corner_errors(&found, &scene.expected())
                .iter()
                .all(|&e| e < 1.0),
            "{format:?}"
        );
        results.push(found.corners);
    }
    assert_eq!(results[0], results[1], "alpha must not change anything");
}

#[test]
fn a_page_of_the_desks_luma_is_found_by_its_colour() {
    let g = camera_page(800, 600, 1000.0, (0.5, 0.35, -0.2), (0.0, 0.0, 3.0));
    // Equal BT.601 luma (144 and ≈ 143.5): a grey page on a teal desk.
    let scene = Scene {
        page: [144.0, 144.0, 144.0],
        desk: [100.0, 160.0, 173.0],
        texture: 0.05,
        shading: 0.0,
        text: false,
        noise: 2.0,
        seed: 5,
        ..base_scene(g)
    };
    assert_in_view(&scene);
    let found = detect(&scene).expect("page found by chroma");
    assert!(
        corner_errors(&found, &scene.expected())
            .iter()
            .all(|&e| e < 1.0)
    );
    grey_copy_has_no_page_at_the_working_scale(&scene, found.confidence);
}

/// The same scene in grey has no edge to find at the working scale (one pass, no retries); the
/// third look at full resolution can make out the 0.4 grey levels of luma between page and
/// desk, but with less than half the confidence the colour gives.
fn grey_copy_has_no_page_at_the_working_scale(scene: &Scene, colour_confidence: f64) {
    let mut grey = scene.clone();
    grey.format = PixelFormat::Gray;
    let photo = render(&grey);
    let one_pass = DetectOptions {
        retry_below: 0.0,
        ..DetectOptions::default()
    };
    assert!(matches!(
        detect_page(&photo, &one_pass),
        Err(DetectError::NoPageFound { .. })
    ));
    if let Ok(found) = detect_page(&photo, &DetectOptions::default()) {
        assert!(
            found.confidence < 0.5 * colour_confidence,
            "grey {} against colour {colour_confidence}",
            found.confidence
        );
    }
}

#[test]
fn confidence_grows_with_the_contrast_of_the_page() {
    let g = camera_page(800, 600, 900.0, (0.1, 0.3, 0.2), (0.0, 0.0, 3.0));
    let base = Scene {
        desk: [100.0, 100.0, 100.0],
        texture: 0.1,
        shading: 0.0,
        text: false,
        format: PixelFormat::Gray,
        seed: 9,
        ..base_scene(g)
    };
    let mut last = 0.0;
    for page in [118.0, 125.0, 140.0, 200.0] {
        let scene = Scene {
            page: [page; 3],
            ..base.clone()
        };
        assert_in_view(&scene);
        let found = detect(&scene).unwrap_or_else(|e| panic!("page grey {page}: {e}"));
        assert!(
            found.confidence >= last,
            "page grey {page}: {} < {last}",
            found.confidence
        );
        last = found.confidence;
    }
    assert!(last > 0.8);
}

#[test]
fn options_out_of_range_are_refused_by_name() {
    let img = Image::filled(100, 100, PixelFormat::Gray, &[0]).unwrap();
    let cases: [(DetectOptions, &str); 6] = [
        (
            DetectOptions {
                working_size: 10,
                ..Default::default()
            },
            "working_size",
        ),
        (
            DetectOptions {
                blur_sigma: f32::NAN,
                ..Default::default()
            },
            "blur_sigma",
        ),
        (
            DetectOptions {
                high_threshold: 1.0,
                ..Default::default()
            },
            "high_threshold",
        ),
        (
            DetectOptions {
                min_area_fraction: 0.9,
                max_area_fraction: 0.5,
                ..Default::default()
            },
            "max_area_fraction",
        ),
        (
            DetectOptions {
                min_confidence: 1.5,
                ..Default::default()
            },
            "min_confidence",
        ),
        (
            DetectOptions {
                retry_below: -0.1,
                ..Default::default()
            },
            "retry_below",
        ),
    ];
    for (options, name) in cases {
        match detect_page(&img, &options) {
            Err(DetectError::InvalidOption { name: n, .. }) => assert_eq!(n, name),
            other => panic!("{name}: {other:?}"),
        }
    }
}

#[test]
fn an_image_too_small_to_hold_a_page_is_an_error() {
    let img = Image::filled(640, 20, PixelFormat::Gray, &[0]).unwrap();
    assert_eq!(
        detect_page(&img, &DetectOptions::default()),
        Err(DetectError::ImageTooSmall {
            width: 640,
            height: 20
        })
    );
}

/// Detection on scenes of the project's generator (`docam-scenes`), each photo written to its
/// file format (JPEG for most, with EXIF orientation on some; else PNG) and read back by
/// `docam::io` as the displayed image: per scene the Jaccard index in the image and in the
/// page's frame (both quadrilaterals mapped back by the true homography, as in ICDAR 2015
/// SmartDoc), and the largest corner error; a failed detection counts as JI 0.
fn scene_figures(
    category: docam_scenes::Category,
    seeds: std::ops::Range<u64>,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    use docam_scenes::{GenerateOptions, SceneSpec};
    let options = GenerateOptions {
        size: Some((1024, 768)),
        ..GenerateOptions::default()
    };
    let (mut image_ji, mut page_ji, mut errors) = (Vec::new(), Vec::new(), Vec::new());
    for seed in seeds {
        let spec = SceneSpec::generate(category, seed, &options).expect("scene");
        let truth = spec.ground_truth().expect("truth");
        let want = truth.corners.map(|[x, y]| V2::new(x, y));
        let g = docam_scenes::matrix_from_rows(&truth.homography);
        let ginv = g.try_inverse().expect("G is invertible");
        let to_page = |q: &[V2; 4]| q.map(|p| project(&ginv, p));
        let rendered = spec.render().expect("render");
        let file = docam_scenes::encode_scene(&spec, &rendered, "scene", PngCompression::Fast)
            .expect("encode");
        let photo = decode_image(&file.bytes, &ReadOptions::default())
            .expect("decode")
            .image;
        match detect_page(&photo, &DetectOptions::default()) {
            Ok(found) => {
                image_ji.push(convex_iou(&found.corners, &want));
                page_ji.push(convex_iou(&to_page(&found.corners), &to_page(&want)));
                // Corners are matched to the nearest true corner: the truth is in the page's
                // printed order, the detection in the photo's.
                let worst = found
                    .corners
                    .iter()
                    .map(|c| {
                        want.iter()
                            .map(|w| (c - w).norm())
                            .fold(f64::INFINITY, f64::min)
                    })
                    .fold(0.0, f64::max);
                errors.push(worst);
            }
            Err(e) => {
                println!("{} seed {seed}: {e}", category.name());
                image_ji.push(0.0);
                page_ji.push(0.0);
            }
        }
    }
    (image_ji, page_ji, errors)
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

#[test]
fn clean_generated_scenes_have_a_mean_jaccard_index_of_at_least_0_98() {
    let (image_ji, page_ji, errors) = scene_figures(docam_scenes::Category::Clean, 0..20);
    let min = image_ji.iter().copied().fold(1.0, f64::min);
    let max_error = errors.iter().copied().fold(0.0, f64::max);
    println!(
        "20 clean scenes (1024 × 768): mean JI {:.5} (min {min:.5}), SmartDoc JI in the page frame {:.5}; \
         largest corner error per scene: mean {:.3} px, max {max_error:.3} px",
        mean(&image_ji),
        mean(&page_ji),
        mean(&errors)
    );
    assert!(mean(&image_ji) >= 0.98, "mean JI {}", mean(&image_ji));
    assert!(
        mean(&page_ji) >= 0.98,
        "mean page-frame JI {}",
        mean(&page_ji)
    );
}

#[test]
fn generated_receipts_and_cards_are_found() {
    for category in [
        docam_scenes::Category::Receipt,
        docam_scenes::Category::Card,
    ] {
        let (image_ji, page_ji, errors) = scene_figures(category, 100..106);
        println!(
            "6 {} scenes: mean JI {:.5}, page-frame JI {:.5}, max corner error {:.3} px",
            category.name(),
            mean(&image_ji),
            mean(&page_ji),
            errors.iter().copied().fold(0.0, f64::max)
        );
        assert!(
            mean(&image_ji) >= 0.98,
            "{}: mean JI {}",
            category.name(),
            mean(&image_ji)
        );
    }
}

#[test]
fn edges_are_located_in_linear_light_so_a_blurred_page_keeps_its_size() {
    let g = camera_page(800, 600, 900.0, (0.3, 0.4, 0.2), (0.0, 0.0, 3.0));
    let scene = Scene {
        page: [240.0, 240.0, 235.0],
        desk: [40.0, 45.0, 50.0],
        texture: 0.1,
        text: false,
        blur: 2.5,
        seed: 21,
        ..base_scene(g)
    };
    assert_in_view(&scene);
    let want = scene.expected();
    let area = |q: &[V2; 4]| (0..4).map(|k| q[k].perp(&q[(k + 1) % 4])).sum::<f64>() / 2.0;
    let photo = render(&scene);
    let linear = detect_page(&photo, &DetectOptions::default()).expect("page");
    let encoded = detect_page(
        &photo,
        &DetectOptions {
            srgb: false,
            ..DetectOptions::default()
        },
    )
    .expect("page");
    let growth = |q: &[V2; 4]| area(q) / area(&want) - 1.0;
    println!(
        "area growth with sRGB decoding {:+.5}, without {:+.5}",
        growth(&linear.corners),
        growth(&encoded.corners)
    );
    assert!(corner_errors(&linear, &want).iter().all(|&e| e < 0.2));
    assert!(growth(&linear.corners).abs() < 5e-4);
    // In the encoded values the steepest point of a bright-on-dark edge lies outside the page.
    assert!(growth(&encoded.corners) > 2e-3);
}
