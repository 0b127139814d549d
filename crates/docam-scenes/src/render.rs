//! The renderer: each pixel of the displayed image averages samples of the scene. A sample at the
//! pixel position μ looks up the desk point ρ = P_{G^-1}\[μ\] (Eq. 89) and takes the printed page's
//! colour there when ρ is on the page, else the desk's; both are lit by the light on the desk.
//! Samples are mixed in linear light, then blurred, encoded to sRGB and given sensor noise.
//!
//! Sampling is adaptive but fine where it matters: pixels that the page's edge crosses get
//! `RenderOptions::edge_samples`² samples, pixels inside the page that meet a printed mark's
//! bounding box `supersampling`², pixels that see only the desk `background_samples`², and pixels
//! that see only bare paper one (bare paper under a linear light has no detail to lose). Samples
//! form an n-rooks pattern, so edges at every angle are resolved.

use nalgebra::{Matrix3, Vector2};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use docam::image::{Image, PixelFormat};

use crate::SceneError;
use crate::background::{BackgroundRaster, detail, floor, hash};
use crate::color::{Encoder, Linear};
use crate::hard::{Conditions, Prop, Shape};
use crate::page::PageRaster;
use crate::scene::SceneSpec;

/// The half diagonal of a pixel: the farthest a point of the pixel is from its centre.
const HALF_DIAGONAL: f64 = std::f64::consts::FRAC_1_SQRT_2 + 1e-9;

/// The largest number of samples per pixel side accepted.
pub const MAX_SAMPLES: u32 = 16;

/// The largest image rendered, width × height (pixels): 100 megapixels (the renderer holds two
/// linear-light copies, 24 bytes a pixel).
pub const MAX_PIXELS: u64 = 100_000_000;

/// Everything a row of pixels needs.
struct Ctx<'a> {
    /// G^-1 scaled to give ρ in mm: row-major.
    hinv: [f64; 9],
    /// |det| of `hinv`, for the footprint.
    det: f64,
    page: &'a PageRaster,
    desk: &'a BackgroundRaster,
    horizon: Linear,
    /// The page's edges in the image as lines (a, b, c) with a x + b y + c the signed distance in
    /// pixels, negative inside.
    edges: [[f64; 3]; 4],
    exposure: f64,
    gradient: f64,
    gradient_dir: (f64, f64),
    page_centre_mm: (f64, f64),
    half_diagonal_mm: f64,
    vignette: f64,
    principal: (f64, f64),
    inv_r2max: f64,
    n: u32,
    ne: u32,
    nb: u32,
    exhaustive: bool,
    /// Props, shadow and glare; `None` for a scene without them, which then renders exactly as
    /// before they existed.
    hard: Option<HardRaster>,
}

/// A shape prepared for sampling.
enum ShapeRaster {
    /// A convex polygon as its sides' lines (a, b, c), a² + b² = 1, a x + b y + c the signed
    /// distance (mm), positive outside.
    Polygon(Vec<[f64; 3]>),
    Ring {
        cx: f64,
        cy: f64,
        r: f64,
        half_width: f64,
    },
}

impl ShapeRaster {
    fn new(shape: &Shape) -> Self {
        match shape {
            Shape::Polygon { points_mm } => {
                let n = points_mm.len();
                let twice: f64 = (0..n)
                    .map(|i| {
                        let (a, b) = (points_mm[i], points_mm[(i + 1) % n]);
                        a[0] * b[1] - b[0] * a[1]
                    })
                    .sum();
                let s = if twice >= 0.0 { 1.0 } else { -1.0 };
                let lines = (0..n)
                    .filter_map(|i| {
                        let (p, q) = (points_mm[i], points_mm[(i + 1) % n]);
                        let (ex, ey) = (q[0] - p[0], q[1] - p[1]);
                        let len = ex.hypot(ey);
                        (len > 0.0).then(|| {
                            let (a, b) = (s * ey / len, -s * ex / len);
                            [a, b, -(a * p[0] + b * p[1])]
                        })
                    })
                    .collect::<Vec<_>>();
                // Fewer than three sides enclose nothing.
                Self::Polygon(if lines.len() < 3 { Vec::new() } else { lines })
            }
            Shape::Ring {
                centre_mm,
                radius_mm,
                width_mm,
            } => Self::Ring {
                cx: centre_mm[0],
                cy: centre_mm[1],
                r: *radius_mm,
                half_width: width_mm / 2.0,
            },
        }
    }

    /// The signed distance (mm) at (x, y), negative inside (as `Shape::signed_distance`).
    #[inline]
    fn distance(&self, x: f64, y: f64) -> f64 {
        match self {
            Self::Polygon(lines) if lines.is_empty() => f64::INFINITY,
            Self::Polygon(lines) => lines
                .iter()
                .map(|l| l[0] * x + l[1] * y + l[2])
                .fold(f64::NEG_INFINITY, f64::max),
            Self::Ring {
                cx,
                cy,
                r,
                half_width,
            } => ((x - cx).hypot(y - cy) - r).abs() - half_width,
        }
    }
}

/// Printed lines on a prop, prepared.
struct StripesRaster {
    dir: (f64, f64),
    period: f64,
    width: f64,
    words: bool,
    color: Linear,
    seed: u64,
}

/// The length of a word cell on a scrap's text line (mm), and the least and most share of a cell
/// a word fills (drawn per cell).
const WORD_CELL_MM: f64 = 7.0;
const WORD_FILL: (f64, f64) = (0.35, 0.9);
/// The share of word cells that hold a word.
const WORD_CHANCE: f64 = 0.8;

struct PropRaster {
    shape: ShapeRaster,
    color: Linear,
    opacity: f32,
    over_page: bool,
    stripes: Option<StripesRaster>,
}

impl PropRaster {
    fn new(p: &Prop) -> Self {
        Self {
            shape: ShapeRaster::new(&p.shape),
            color: p.color.to_linear(),
            opacity: p.opacity.clamp(0.0, 1.0) as f32,
            over_page: p.over_page,
            stripes: p.stripes.map(|s| StripesRaster {
                dir: (s.angle.cos(), s.angle.sin()),
                period: s.period_mm.max(1e-3),
                width: s.width_mm.clamp(0.0, s.period_mm.max(1e-3)),
                words: s.words,
                color: s.color.to_linear(),
                seed: s.seed,
            }),
        }
    }

    /// The prop's own colour at (x, y) (mm), its print included, faded to the print's mean
    /// coverage where the print is finer than the footprint.
    #[inline]
    fn surface(&self, x: f64, y: f64, footprint: f64) -> Linear {
        let Some(s) = &self.stripes else {
            return self.color;
        };
        let along = x * s.dir.0 + y * s.dir.1;
        let across = -x * s.dir.1 + y * s.dir.0;
        let line = floor(across / s.period);
        let on_line = across - line * s.period < s.width;
        let (inked, mean) = if s.words {
            let cell = floor(along / WORD_CELL_MM);
            let fill = WORD_FILL.0
                + (WORD_FILL.1 - WORD_FILL.0) * hash(cell as i64, line as i64, s.seed ^ 0x5bd1);
            let in_word = along - cell * WORD_CELL_MM < fill * WORD_CELL_MM
                && hash(cell as i64, line as i64, s.seed) < WORD_CHANCE;
            let mean_fill = (WORD_FILL.0 + WORD_FILL.1) / 2.0;
            (
                on_line && in_word,
                s.width / s.period * mean_fill * WORD_CHANCE,
            )
        } else {
            (on_line, s.width / s.period)
        };
        let k = detail(s.width, footprint);
        let t = (k * f64::from(u8::from(inked)) + (1.0 - k) * mean) as f32;
        [0, 1, 2].map(|i| self.color[i] + (s.color[i] - self.color[i]) * t)
    }

    /// What is seen at (x, y) through this prop, given what lies under it: the prop where it is
    /// opaque, a tint of `under` where it is a stain.
    #[inline]
    fn over(&self, under: Linear, x: f64, y: f64, footprint: f64) -> Linear {
        if self.opacity >= 1.0 {
            return self.surface(x, y, footprint);
        }
        let c = self.color;
        let max = c[0].max(c[1]).max(c[2]).max(1e-6);
        let op = self.opacity;
        let dark = 1.0 - 0.3 * op;
        [0, 1, 2].map(|i| under[i] * (1.0 - op + op * c[i] / max) * dark)
    }
}

/// Shadow and highlights, prepared.
struct HardRaster {
    props: Vec<PropRaster>,
    shadow: Option<(ShapeRaster, f64, f64)>,
    /// Highlights: centre (mm), 1 / radius² (1/mm²), strength.
    glare: Vec<(f64, f64, f64, f64)>,
}

impl HardRaster {
    fn new(c: &Conditions) -> Option<Self> {
        if c.is_empty() {
            return None;
        }
        Some(Self {
            props: c.props.iter().map(PropRaster::new).collect(),
            shadow: c.shadow.as_ref().map(|s| {
                (
                    ShapeRaster::new(&Shape::Polygon {
                        points_mm: s.points_mm.clone(),
                    }),
                    s.penumbra_mm.max(1e-3),
                    s.strength.clamp(0.0, 1.0),
                )
            }),
            glare: c
                .glare
                .iter()
                .map(|g| {
                    (
                        g.centre_mm[0],
                        g.centre_mm[1],
                        1.0 / (g.radius_mm * g.radius_mm).max(1e-6),
                        g.strength.max(0.0),
                    )
                })
                .collect(),
        })
    }
}

impl Ctx<'_> {
    /// ρ (mm) and w for the pixel position (u, v), `None` beyond the horizon.
    #[inline]
    fn map(&self, u: f64, v: f64) -> Option<(f64, f64, f64)> {
        let h = &self.hinv;
        let w = h[6] * u + h[7] * v + h[8];
        if w <= 0.0 {
            return None;
        }
        let x = h[0] * u + h[1] * v + h[2];
        let y = h[3] * u + h[4] * v + h[5];
        Some((x / w, y / w, w))
    }

    /// The light falling on the desk at (x, y) (mm).
    #[inline]
    fn light(&self, x: f64, y: f64) -> f32 {
        let along = (x - self.page_centre_mm.0) * self.gradient_dir.0
            + (y - self.page_centre_mm.1) * self.gradient_dir.1;
        (self.exposure * (1.0 + self.gradient * along / self.half_diagonal_mm).max(0.05)) as f32
    }

    /// The desk's footprint (mm across) of the pixel at (u, v): √|det J| of the map to the desk,
    /// |det J| = |det G^-1| / w³.
    #[inline]
    fn footprint(&self, u: f64, v: f64) -> f64 {
        match self.map(u, v) {
            Some((_, _, w)) => (self.det / (w * w * w)).sqrt(),
            None => f64::INFINITY,
        }
    }

    /// The largest signed distance from (u, v) to the page's edge lines (pixels, negative inside).
    #[inline]
    fn edge_distance(&self, u: f64, v: f64) -> f64 {
        self.edges
            .iter()
            .map(|e| e[0] * u + e[1] * v + e[2])
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The lit colour of the scene at (u, v), page or desk.
    #[inline]
    fn sample_any(&self, u: f64, v: f64, footprint: f64) -> Linear {
        match self.map(u, v) {
            None => self.horizon.map(|c| c * self.exposure as f32),
            Some((x, y, _)) => {
                let c = if self.page.contains(x, y) {
                    self.page.sample(x, y)
                } else {
                    self.desk.sample(x, y, footprint)
                };
                let l = self.light(x, y);
                c.map(|c| c * l)
            }
        }
    }

    /// The lit colour of the page at (u, v), a point known to be on the page.
    #[inline]
    fn sample_page(&self, u: f64, v: f64) -> Linear {
        match self.map(u, v) {
            Some((x, y, _)) => {
                let l = self.light(x, y);
                self.page.sample(x, y).map(|c| c * l)
            }
            None => self.horizon,
        }
    }

    /// The lit colour of the desk at (u, v), a point known to be off the page.
    #[inline]
    fn sample_desk(&self, u: f64, v: f64, footprint: f64) -> Linear {
        match self.map(u, v) {
            Some((x, y, _)) => {
                let l = self.light(x, y);
                self.desk.sample(x, y, footprint).map(|c| c * l)
            }
            None => self.horizon.map(|c| c * self.exposure as f32),
        }
    }

    /// Whether the pixel at (u, v), known to be inside the page, may show ink.
    fn pixel_may_ink(&self, u: f64, v: f64) -> bool {
        let mut b = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for (du, dv) in [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)] {
            let Some((x, y, _)) = self.map(u + du, v + dv) else {
                return true;
            };
            b = (b.0.min(x), b.1.max(x), b.2.min(y), b.3.max(y));
        }
        self.page.may_ink(b.0, b.2, b.1, b.3)
    }

    /// The mean of `n` × `n` samples of `f` over the pixel at (u, v), one per cell of an n × n
    /// grid, offset within its cell so that the n² samples have n² distinct x and n² distinct y
    /// positions (an n-rooks pattern): an edge at any angle, axis-aligned ones included, is
    /// resolved to about 1/n² of the pixel's area.
    #[inline]
    fn supersample(&self, u: f64, v: f64, n: u32, f: impl Fn(f64, f64) -> Linear) -> Linear {
        let mut acc = [0.0f32; 3];
        let nf = f64::from(n);
        for j in 0..n {
            let jf = f64::from(j);
            for i in 0..n {
                let i_f = f64::from(i);
                let su = u - 0.5 + (i_f + (jf + 0.5) / nf) / nf;
                let sv = v - 0.5 + (jf + (i_f + 0.5) / nf) / nf;
                let c = f(su, sv);
                for (a, c) in acc.iter_mut().zip(c) {
                    *a += c;
                }
            }
        }
        let inv = 1.0 / (n * n) as f32;
        acc.map(|a| a * inv)
    }

    /// The colour of pixel (u, v) in linear light, vignetting included.
    fn pixel(&self, u: f64, v: f64) -> Linear {
        if let Some(hard) = &self.hard {
            return self.pixel_hard(u, v, hard);
        }
        let fp = self.footprint(u, v);
        let d = self.edge_distance(u, v);
        let c = if d > HALF_DIAGONAL {
            let n = if self.exhaustive { self.n } else { self.nb };
            self.supersample(u, v, n, |su, sv| self.sample_desk(su, sv, fp))
        } else if d < -HALF_DIAGONAL {
            if self.exhaustive || self.pixel_may_ink(u, v) {
                self.supersample(u, v, self.n, |su, sv| self.sample_page(su, sv))
            } else {
                match self.map(u, v) {
                    Some((x, y, _)) => {
                        let l = self.light(x, y);
                        self.page.paper().map(|c| c * l)
                    }
                    None => self.horizon,
                }
            }
        } else {
            self.supersample(u, v, self.ne, |su, sv| self.sample_any(su, sv, fp))
        };
        let (du, dv) = (u - self.principal.0, v - self.principal.1);
        let vig = (1.0 - self.vignette * (du * du + dv * dv) * self.inv_r2max) as f32;
        c.map(|c| c * vig)
    }
}

impl Ctx<'_> {
    /// The light at (x, y) (mm) with shadow and highlights: a factor on the surface's colour
    /// and light added to it.
    #[inline]
    fn light_hard(&self, x: f64, y: f64, hard: &HardRaster) -> (f32, f32) {
        let mut l = f64::from(self.light(x, y));
        if let Some((shape, penumbra, strength)) = &hard.shadow {
            let d = shape.distance(x, y);
            let t = (0.5 - d / penumbra).clamp(0.0, 1.0);
            l *= 1.0 - strength * t * t * (3.0 - 2.0 * t);
        }
        let mut add = 0.0;
        for &(gx, gy, inv_r2, strength) in &hard.glare {
            let d2 = (x - gx).powi(2) + (y - gy).powi(2);
            add += strength * (-d2 * inv_r2).exp();
        }
        (l as f32, (add * self.exposure) as f32)
    }

    /// The unlit colour at desk point (x, y) (mm): props over the page, the page, props under
    /// it, the desk.
    #[inline]
    fn surface_hard(&self, x: f64, y: f64, footprint: f64, hard: &HardRaster) -> Linear {
        let mut c = if self.page.contains(x, y) {
            self.page.sample(x, y)
        } else {
            let mut c = self.desk.sample(x, y, footprint);
            for p in hard.props.iter().filter(|p| !p.over_page) {
                if p.shape.distance(x, y) < 0.0 {
                    c = p.over(c, x, y, footprint);
                }
            }
            c
        };
        for p in hard.props.iter().filter(|p| p.over_page) {
            if p.shape.distance(x, y) < 0.0 {
                c = p.over(c, x, y, footprint);
            }
        }
        c
    }

    /// The lit colour at pixel position (u, v) with props, shadow and highlights.
    #[inline]
    fn sample_hard(&self, u: f64, v: f64, footprint: f64, hard: &HardRaster) -> Linear {
        match self.map(u, v) {
            None => self.horizon.map(|c| c * self.exposure as f32),
            Some((x, y, _)) => {
                let c = self.surface_hard(x, y, footprint, hard);
                let (mul, add) = self.light_hard(x, y, hard);
                c.map(|c| c * mul + add)
            }
        }
    }

    /// The colour of pixel (u, v) of a scene with props, shadow or highlights: as
    /// [`Ctx::pixel`], with pixels near a prop's outline sampled as finely as the page's edge.
    fn pixel_hard(&self, u: f64, v: f64, hard: &HardRaster) -> Linear {
        let fp = self.footprint(u, v);
        let d = self.edge_distance(u, v);
        let centre = self.map(u, v);
        // A pixel's footprint reaches at most a few footprints from its centre, even foreshortened.
        let reach = 3.0 * fp;
        let (near_prop, under_prop) = match centre {
            Some((x, y, _)) => hard.props.iter().fold((false, false), |(n, o), p| {
                let dist = p.shape.distance(x, y);
                (n || dist.abs() < reach, o || (p.over_page && dist < 0.0))
            }),
            None => (false, false),
        };
        let sample = |su: f64, sv: f64| self.sample_hard(su, sv, fp, hard);
        let c = if near_prop || d.abs() <= HALF_DIAGONAL {
            self.supersample(u, v, self.ne, sample)
        } else if d < -HALF_DIAGONAL && !under_prop {
            if self.exhaustive || self.pixel_may_ink(u, v) {
                self.supersample(u, v, self.n, sample)
            } else {
                sample(u, v)
            }
        } else {
            let n = if self.exhaustive { self.n } else { self.nb };
            self.supersample(u, v, n, sample)
        };
        let (du, dv) = (u - self.principal.0, v - self.principal.1);
        let vig = (1.0 - self.vignette * (du * du + dv * dv) * self.inv_r2max) as f32;
        c.map(|c| c * vig)
    }
}

/// Renders `spec` (see the module docs).
pub(crate) fn render(spec: &SceneSpec) -> Result<Image, SceneError> {
    let ro = spec.render;
    if ![ro.supersampling, ro.edge_samples, ro.background_samples]
        .iter()
        .all(|n| (1..=MAX_SAMPLES).contains(n))
    {
        return Err(SceneError::InvalidOptions(
            "samples per pixel side must be in 1..=16",
        ));
    }
    let ph = spec.photometric;
    let finite = [
        ph.exposure,
        ph.gradient,
        ph.gradient_angle,
        ph.vignette,
        ph.blur_sigma_px,
        ph.noise_sigma,
    ];
    if !finite.iter().all(|v| v.is_finite()) || ph.blur_sigma_px < 0.0 || ph.noise_sigma < 0.0 {
        return Err(SceneError::InvalidOptions(
            "photometric parameters must be finite, blur and noise non-negative",
        ));
    }
    if u64::from(spec.width) * u64::from(spec.height) > MAX_PIXELS {
        return Err(SceneError::InvalidOptions(
            "the image may have at most MAX_PIXELS (100 megapixels)",
        ));
    }
    let page = PageRaster::new(&spec.page)?;
    let desk = BackgroundRaster::new(&spec.background);
    let g = spec.homography()?;
    let to_mm = Matrix3::from_diagonal(&nalgebra::Vector3::new(1000.0, 1000.0, 1.0));
    let hinv_m = to_mm * g.inverse_matrix();
    let truth = spec.ground_truth()?;
    let corners = truth.corners.map(|c| Vector2::new(c[0], c[1]));

    let (wmm, hmm) = page.size_mm();
    let (w, h) = (spec.width as usize, spec.height as usize);
    let principal = (spec.camera.cx, spec.camera.cy);
    let r2max = [
        (0.0, 0.0),
        (w as f64 - 1.0, 0.0),
        (0.0, h as f64 - 1.0),
        (w as f64 - 1.0, h as f64 - 1.0),
    ]
    .iter()
    .map(|&(x, y)| (x - principal.0).powi(2) + (y - principal.1).powi(2))
    .fold(1.0, f64::max);
    let ctx = Ctx {
        hinv: [0, 1, 2, 3, 4, 5, 6, 7, 8].map(|i| hinv_m[(i / 3, i % 3)]),
        det: hinv_m.determinant().abs(),
        page: &page,
        desk: &desk,
        horizon: spec.horizon.to_linear(),
        edges: edge_lines(&corners),
        exposure: ph.exposure,
        gradient: ph.gradient,
        gradient_dir: (ph.gradient_angle.cos(), ph.gradient_angle.sin()),
        page_centre_mm: (wmm / 2.0, hmm / 2.0),
        half_diagonal_mm: wmm.hypot(hmm) / 2.0,
        vignette: ph.vignette,
        principal,
        inv_r2max: 1.0 / r2max,
        n: ro.supersampling,
        ne: ro.edge_samples,
        nb: ro.background_samples,
        exhaustive: ro.exhaustive,
        hard: HardRaster::new(&spec.conditions),
    };

    let stride = w * 3;
    let mut linear = vec![0.0f32; stride * h];
    linear
        .par_chunks_mut(stride)
        .enumerate()
        .for_each(|(y, row)| {
            for (x, px) in row.chunks_exact_mut(3).enumerate() {
                px.copy_from_slice(&ctx.pixel(x as f64, y as f64));
            }
        });
    if ph.blur_sigma_px > 0.0 {
        linear = gaussian_blur(&linear, w, h, ph.blur_sigma_px);
    }
    let bytes = encode(&linear, stride, ph.noise_sigma, ph.noise_seed);
    Ok(Image::from_vec(
        spec.width,
        spec.height,
        PixelFormat::Rgb,
        bytes,
    )?)
}

/// The lines of the quadrilateral's sides as (a, b, c), with a² + b² = 1 and the inside negative.
fn edge_lines(c: &[Vector2<f64>; 4]) -> [[f64; 3]; 4] {
    let centroid = (c[0] + c[1] + c[2] + c[3]) / 4.0;
    [0, 1, 2, 3].map(|i| {
        let (p, q) = (c[i], c[(i + 1) % 4]);
        let d = q - p;
        let len = d.norm().max(f64::MIN_POSITIVE);
        let (a, b) = (d.y / len, -d.x / len);
        let cc = -(a * p.x + b * p.y);
        if a * centroid.x + b * centroid.y + cc > 0.0 {
            [-a, -b, -cc]
        } else {
            [a, b, cc]
        }
    })
}

/// The image blurred by a Gaussian of standard deviation `sigma` pixels (separable, borders
/// clamped), kernel radius ⌈3σ⌉.
fn gaussian_blur(src: &[f32], w: usize, h: usize, sigma: f64) -> Vec<f32> {
    let radius = (3.0 * sigma).ceil() as usize;
    let weights: Vec<f32> = (0..=2 * radius)
        .map(|i| {
            let x = i as f64 - radius as f64;
            (-x * x / (2.0 * sigma * sigma)).exp()
        })
        .map(|v| v as f32)
        .collect();
    let sum: f32 = weights.iter().sum();
    let weights: Vec<f32> = weights.iter().map(|v| v / sum).collect();
    let stride = w * 3;
    let mut horizontal = vec![0.0f32; src.len()];
    horizontal
        .par_chunks_mut(stride)
        .zip(src.par_chunks(stride))
        .for_each(|(out, row)| {
            for x in 0..w {
                let mut acc = [0.0f32; 3];
                for (k, wt) in weights.iter().enumerate() {
                    let sx = (x + k).saturating_sub(radius).min(w - 1);
                    for (c, a) in acc.iter_mut().enumerate() {
                        *a += wt * row[sx * 3 + c];
                    }
                }
                out[x * 3..x * 3 + 3].copy_from_slice(&acc);
            }
        });
    let mut out = vec![0.0f32; src.len()];
    out.par_chunks_mut(stride).enumerate().for_each(|(y, row)| {
        for (k, wt) in weights.iter().enumerate() {
            let sy = (y + k).saturating_sub(radius).min(h - 1);
            let s = &horizontal[sy * stride..(sy + 1) * stride];
            for (o, v) in row.iter_mut().zip(s) {
                *o += wt * v;
            }
        }
    });
    out
}

/// sRGB bytes of the linear image, with Gaussian noise of `sigma` code values drawn from a
/// ChaCha8 stream per row (so rows can be encoded in parallel and still repeat exactly).
fn encode(linear: &[f32], stride: usize, sigma: f64, seed: u64) -> Vec<u8> {
    let enc = Encoder::new();
    let sigma = sigma as f32;
    let mut out = vec![0u8; linear.len()];
    out.par_chunks_mut(stride)
        .zip(linear.par_chunks(stride))
        .enumerate()
        .for_each(|(y, (dst, src))| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            rng.set_stream(y as u64);
            let mut spare: Option<f32> = None;
            for (d, &v) in dst.iter_mut().zip(src) {
                let mut code = enc.encode(v);
                if sigma > 0.0 {
                    let n = match spare.take() {
                        Some(n) => n,
                        None => {
                            let (a, b) = gaussian_pair(&mut rng);
                            spare = Some(b);
                            a
                        }
                    };
                    code += sigma * n;
                }
                // Rounds half up; `as` saturates below 0 and above 255.
                *d = (code + 0.5) as u8;
            }
        });
    out
}

/// Two independent standard normal values (Box–Muller).
fn gaussian_pair(rng: &mut ChaCha8Rng) -> (f32, f32) {
    let scale = 1.0 / (1u64 << 53) as f64;
    // u1 in (0, 1], so its logarithm is finite.
    let u1 = ((rng.next_u64() >> 11) + 1) as f64 * scale;
    let u2 = (rng.next_u64() >> 11) as f64 * scale;
    let r = (-2.0 * u1.ln()).sqrt();
    let a = std::f64::consts::TAU * u2;
    ((r * a.cos()) as f32, (r * a.sin()) as f32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blur_keeps_a_constant_image_constant_and_spreads_a_point() {
        let (w, h) = (9, 7);
        let flat = vec![0.5f32; w * h * 3];
        let blurred = gaussian_blur(&flat, w, h, 1.0);
        assert!(blurred.iter().all(|v| (v - 0.5).abs() < 1e-6));
        let mut dot = vec![0.0f32; w * h * 3];
        dot[(3 * w + 4) * 3] = 1.0;
        let spread = gaussian_blur(&dot, w, h, 1.0);
        let total: f32 = spread.iter().sum();
        assert!((total - 1.0).abs() < 1e-5);
        assert!(spread[(3 * w + 4) * 3] < 0.2 && spread[(3 * w + 5) * 3] > 0.05);
    }

    #[test]
    fn noise_has_the_requested_spread() {
        let linear = vec![0.2f32; 3 * 20_000];
        let noisy = encode(&linear, 3 * 200, 2.0, 1);
        let m = noisy.iter().map(|&v| f64::from(v)).sum::<f64>() / noisy.len() as f64;
        let var = noisy
            .iter()
            .map(|&v| (f64::from(v) - m).powi(2))
            .sum::<f64>()
            / noisy.len() as f64;
        // Rounding adds 1/12 to the variance of 4.
        assert!(
            (var.sqrt() - (4.0f64 + 1.0 / 12.0).sqrt()).abs() < 0.1,
            "{}",
            var.sqrt()
        );
    }
}
