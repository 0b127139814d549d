//! A scene: every parameter of one synthetic photo (camera, pose, page, desk, light, optics,
//! sensor, EXIF), drawn from a seed by [`SceneSpec::generate`]. A spec renders to the same pixels
//! every time ([`SceneSpec::render`]) and yields its exact ground truth
//! ([`SceneSpec::ground_truth`]); serialized to JSON and back it renders the same bytes.
//!
//! Frames and units: the page's frame has its origin at the page's top-left corner (as printed),
//! x along the top edge, y down the left edge, z = x × y into the desk; plane points ρ are in
//! metres there (page content is laid out in mm). The desk is the plane z = 0 and the camera is on
//! the side z < 0. Pixels follow CONVENTIONS.md: x right, y down, (0, 0) at the centre of the top-left
//! pixel, in the displayed image.

use std::f64::consts::PI;

use nalgebra::{Matrix3, Rotation3, Vector2, Vector3};
use serde::{Deserialize, Serialize};

use docam::camera::{Camera, EulerZyz, Extrinsics, Intrinsics, PlaneHomography};

use crate::SceneError;
use crate::background::Background;
use crate::color::Rgb8;
use crate::content;
use crate::exif::{Exif, Orientation, SensorFocal, focal_35mm};
use crate::hard::{self, Conditions, DeskKind, DeskMap, Layout, Recipe};
use crate::page::{Page, PageKind};
use crate::random::Draw;

/// What a scene is meant to test. The basic categories ([`Category::BASIC`]) show a page on a
/// dark, contrasting desk and nothing else; the hard ones ([`Category::HARD`]) each add one
/// condition of [`crate::hard`] (or change the desk, the light or the page's place in the frame),
/// and [`Category::Combined`] mixes several. Hard categories show a document page (A4, Letter,
/// Legal, A5) in 70 % of scenes, a receipt or a card in 15 % each.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Category {
    /// A document page (A4, Letter, Legal, A5) on a dark, contrasting desk (solid, wood-like or
    /// cloth), all four corners in view, no clutter.
    Clean,
    /// A till receipt (about 80 mm wide, 200–320 mm long) on a contrasting desk.
    Receipt,
    /// An ID-1 card on a contrasting desk.
    Card,
    /// A white or light grey desk, solid or mottled, 3–55 grey levels below the paper (a third of
    /// them within 12: near-white on white).
    LightDesk,
    /// A wood desk of any tone, pale to dark.
    Wood,
    /// A woven cloth of any colours, dark to white.
    Cloth,
    /// Other objects on a contrasting desk: blocks (phones, books), a pen (sometimes across the
    /// page, never over a corner), a mug ring, and paper scraps partly in view, some over the
    /// frame's edge.
    Clutter,
    /// A soft shadow (a hand's, an arm's or a phone's) across the page.
    Shadow,
    /// A strong light gradient: 35–75 % across the page.
    Gradient,
    /// Specular highlights that saturate, on the page and beside it.
    Glare,
    /// A mildly blurred photo: Gaussian σ 1.2–2.5 px.
    Blur,
    /// Heavy JPEG compression (quality 20–50) and sensor noise σ 2–5.
    Jpeg,
    /// One corner under an object (a thumb, a phone, a mug); the truth is the true corner.
    Occluded,
    /// One corner 0.5–4 % of the image's short side outside the frame.
    OutOfFrame,
    /// A small page: 15–25 % of the frame.
    Small,
    /// A large page: 60–95 % of the frame (documents and cards, tilt up to 25°).
    Large,
    /// Two to four of the conditions above together, on any desk.
    Combined,
}

impl Category {
    /// Every category the generator can make, in a fixed order.
    pub const ALL: [Category; 17] = [
        Category::Clean,
        Category::Receipt,
        Category::Card,
        Category::LightDesk,
        Category::Wood,
        Category::Cloth,
        Category::Clutter,
        Category::Shadow,
        Category::Gradient,
        Category::Glare,
        Category::Blur,
        Category::Jpeg,
        Category::Occluded,
        Category::OutOfFrame,
        Category::Small,
        Category::Large,
        Category::Combined,
    ];

    /// The basic categories: a page on a dark, contrasting desk, every corner in view.
    pub const BASIC: [Category; 3] = [Category::Clean, Category::Receipt, Category::Card];

    /// The hard categories of page detection.
    pub const HARD: [Category; 14] = [
        Category::LightDesk,
        Category::Wood,
        Category::Cloth,
        Category::Clutter,
        Category::Shadow,
        Category::Gradient,
        Category::Glare,
        Category::Blur,
        Category::Jpeg,
        Category::Occluded,
        Category::OutOfFrame,
        Category::Small,
        Category::Large,
        Category::Combined,
    ];

    /// The lower-case name used in file names and on the command line.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Category::Clean => "clean",
            Category::Receipt => "receipt",
            Category::Card => "card",
            Category::LightDesk => "light_desk",
            Category::Wood => "wood",
            Category::Cloth => "cloth",
            Category::Clutter => "clutter",
            Category::Shadow => "shadow",
            Category::Gradient => "gradient",
            Category::Glare => "glare",
            Category::Blur => "blur",
            Category::Jpeg => "jpeg",
            Category::Occluded => "occluded",
            Category::OutOfFrame => "out_of_frame",
            Category::Small => "small",
            Category::Large => "large",
            Category::Combined => "combined",
        }
    }

    /// The category named `name` (as [`Category::name`] spells it).
    ///
    /// ```
    /// use docam_scenes::Category;
    /// assert_eq!(Category::from_name("receipt"), Some(Category::Receipt));
    /// assert_eq!(Category::from_name("light_desk"), Some(Category::LightDesk));
    /// assert_eq!(Category::from_name("bright"), None);
    /// ```
    #[must_use]
    pub fn from_name(name: &str) -> Option<Category> {
        Category::ALL.into_iter().find(|c| c.name() == name)
    }

    /// Whether the category is one of [`Category::BASIC`].
    #[must_use]
    pub fn is_basic(self) -> bool {
        Category::BASIC.contains(&self)
    }

    /// The conditions a scene of this category gets (`Combined` draws its own).
    fn recipe(self, draw: &mut Draw) -> Recipe {
        let plain = Recipe::PLAIN;
        match self {
            Category::Clean | Category::Receipt | Category::Card => plain,
            Category::LightDesk => Recipe {
                desk: DeskKind::Light,
                ..plain
            },
            Category::Wood => Recipe {
                desk: DeskKind::Wood,
                ..plain
            },
            Category::Cloth => Recipe {
                desk: DeskKind::Cloth,
                ..plain
            },
            Category::Clutter => Recipe {
                clutter: true,
                ..plain
            },
            Category::Shadow => Recipe {
                shadow: true,
                ..plain
            },
            Category::Gradient => Recipe {
                gradient: true,
                ..plain
            },
            Category::Glare => Recipe {
                glare: true,
                ..plain
            },
            Category::Blur => Recipe {
                blur: true,
                ..plain
            },
            Category::Jpeg => Recipe {
                jpeg: true,
                ..plain
            },
            Category::Occluded => Recipe {
                occluded: true,
                ..plain
            },
            Category::OutOfFrame => Recipe {
                out_of_frame: true,
                ..plain
            },
            Category::Small => Recipe {
                fill: Some((0.15, 0.25)),
                ..plain
            },
            Category::Large => Recipe {
                fill: Some((0.6, 0.95)),
                ..plain
            },
            Category::Combined => Recipe::combined(draw),
        }
    }
}

/// Pixel-unit pinhole intrinsics (K of Eq. 146, k_33 = 1), serializable.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pinhole {
    /// Focal length along x (pixels).
    pub fx: f64,
    /// Focal length along y (pixels).
    pub fy: f64,
    /// Principal point x (pixels).
    pub cx: f64,
    /// Principal point y (pixels).
    pub cy: f64,
    /// Skew (pixels); 0 for square pixels.
    pub skew: f64,
}

impl Pinhole {
    /// As `docam::camera::Intrinsics`.
    #[must_use]
    pub fn intrinsics(&self) -> Intrinsics {
        Intrinsics {
            fx: self.fx,
            fy: self.fy,
            skew: self.skew,
            cx: self.cx,
            cy: self.cy,
        }
    }
}

/// The camera's pose in the page's frame (Eq. 80–82): orientation R = Q_z(φ) Q_y(θ) Q_z(γ)
/// (Eq. 107, [`EulerZyz`]), whose columns are the camera axes in page coordinates, and position t.
/// θ is the tilt: the angle between the optical axis and the page's normal; φ its azimuth; γ the
/// in-plane rotation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// φ (radians).
    pub phi: f64,
    /// θ, the tilt (radians).
    pub theta: f64,
    /// γ (radians).
    pub gamma: f64,
    /// The pinhole's position t in the page's frame (metres).
    pub position_m: [f64; 3],
}

impl Pose {
    /// R, the camera axes as columns in page coordinates.
    #[must_use]
    pub fn rotation(&self) -> Rotation3<f64> {
        EulerZyz {
            phi: self.phi,
            theta: self.theta,
            gamma: self.gamma,
        }
        .rotation()
    }

    /// The extrinsics (R, t).
    #[must_use]
    pub fn extrinsics(&self) -> Extrinsics {
        Extrinsics::new(self.rotation(), Vector3::from(self.position_m))
    }
}

/// Light, optics and sensor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Photometric {
    /// The light's overall strength (a factor on linear reflectance; 1 maps white paper to white).
    pub exposure: f64,
    /// A linear illumination gradient on the desk: the light changes by this fraction from the
    /// page's centre to its corners' distance along `gradient_angle`.
    pub gradient: f64,
    /// The direction in which the light grows, from the page's x axis (radians).
    pub gradient_angle: f64,
    /// Lens vignetting: the light falls by this fraction at the image corner farthest from the
    /// principal point, quadratically in the distance.
    pub vignette: f64,
    /// The standard deviation of a Gaussian lens blur (pixels); 0 for none.
    pub blur_sigma_px: f64,
    /// The standard deviation of Gaussian sensor noise (8-bit code values); 0 for none.
    pub noise_sigma: f64,
    /// The seed of the sensor noise.
    pub noise_seed: u64,
    /// The JPEG quality (1–100) the photo is saved at; `None` saves it as PNG. The compression is
    /// the last step of the photo, applied when the file is written ([`crate::encode_scene`]);
    /// [`SceneSpec::render`] gives the pixels before it.
    pub jpeg_quality: Option<u8>,
}

/// How finely the renderer samples each pixel (n for n × n samples).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct RenderOptions {
    /// n for pixels that may show printed ink.
    pub supersampling: u32,
    /// n for pixels that the page's edge crosses.
    pub edge_samples: u32,
    /// n for pixels that see only the desk.
    pub background_samples: u32,
    /// Skip the shortcuts: pixels that see only the desk or only bare paper get `supersampling`
    /// too (slow; for checking the shortcuts).
    pub exhaustive: bool,
}

impl Default for RenderOptions {
    fn default() -> Self {
        Self {
            supersampling: 4,
            edge_samples: 8,
            background_samples: 2,
            exhaustive: false,
        }
    }
}

/// Every parameter of one synthetic photo.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneSpec {
    /// The seed the scene was drawn from.
    pub seed: u64,
    /// What the scene tests.
    pub category: Category,
    /// The displayed image width (pixels).
    pub width: u32,
    /// The displayed image height (pixels).
    pub height: u32,
    /// K in the displayed image.
    pub camera: Pinhole,
    /// The camera's pose in the page's frame.
    pub pose: Pose,
    /// The page and its print.
    pub page: Page,
    /// The desk.
    pub background: Background,
    /// The colour seen beyond the desk's horizon (sRGB), where a ray misses the desk plane.
    pub horizon: Rgb8,
    /// Light, optics and sensor.
    pub photometric: Photometric,
    /// The EXIF the photo would carry.
    pub exif: Exif,
    /// Sampling of the renderer.
    pub render: RenderOptions,
    /// Props, shadow and glare (none in the basic categories; left out of the JSON then).
    #[serde(default, skip_serializing_if = "Conditions::is_empty")]
    pub conditions: Conditions,
}

/// The ranges scenes are drawn from.
#[derive(Debug, Clone, PartialEq)]
pub struct GenerateOptions {
    /// A fixed stored image size (width, height, pixels, landscape as a sensor stores it); `None`
    /// draws one of 1600×1200, 2048×1536, 2592×1944, 3264×2448, 4000×3000.
    pub size: Option<(u32, u32)>,
    /// A fixed page kind; `None` lets the category choose.
    pub page: Option<PageKind>,
    /// The largest tilt θ (degrees).
    pub max_tilt_deg: f64,
    /// The page's share of the image area: (least, most).
    pub fill: (f64, f64),
    /// The least distance from a page corner to the image border, as a fraction of the image's
    /// short side.
    pub corner_margin: f64,
    /// Whether scenes saved as JPEG may carry EXIF tags (orientation, focal length); PNG scenes
    /// never do.
    pub exif: bool,
    /// Whether to add sensor noise.
    pub noise: bool,
    /// Whether to add lens blur.
    pub blur: bool,
    /// Whether scenes may be saved as JPEG (70 % of them, quality 75–95; see
    /// [`Photometric::jpeg_quality`]); otherwise all are PNG.
    pub jpeg: bool,
}

impl Default for GenerateOptions {
    fn default() -> Self {
        Self {
            size: None,
            page: None,
            max_tilt_deg: 60.0,
            fill: (0.15, 0.95),
            corner_margin: 0.02,
            exif: true,
            noise: true,
            blur: true,
            jpeg: true,
        }
    }
}

const SIZES: [(u32, u32); 5] = [
    (1600, 1200),
    (2048, 1536),
    (2592, 1944),
    (3264, 2448),
    (4000, 3000),
];

/// Pose draws before giving up on placing the page.
const PLACEMENT_ATTEMPTS: usize = 400;

/// Failed pose draws after which the target share of the image is lowered by 10%.
const RETARGET_EVERY: usize = 10;

impl SceneSpec {
    /// The scene of `category` drawn from `seed` within `options`.
    ///
    /// Errors: [`SceneError::InvalidOptions`] for ranges that cannot be drawn from (a fill outside
    /// (0, 1], a tilt outside [0°, 85°), an image under 16 pixels a side or over
    /// [`crate::MAX_PIXELS`]); [`SceneError::NoPlacement`] when
    /// no pose within the options fits the page in the image.
    ///
    /// ```
    /// use docam_scenes::{Category, GenerateOptions, SceneSpec};
    /// let options = GenerateOptions { size: Some((320, 240)), ..GenerateOptions::default() };
    /// let a = SceneSpec::generate(Category::Clean, 7, &options)?;
    /// assert_eq!(a, SceneSpec::generate(Category::Clean, 7, &options)?);
    /// let truth = a.ground_truth()?;
    /// assert!(truth.corners.iter().all(|c| c[0] > 0.0 && c[1] > 0.0));
    /// # Ok::<(), docam_scenes::SceneError>(())
    /// ```
    pub fn generate(
        category: Category,
        seed: u64,
        options: &GenerateOptions,
    ) -> Result<SceneSpec, SceneError> {
        check_options(options)?;
        let mut draw = Draw::new(seed);

        let kind = options
            .page
            .unwrap_or_else(|| page_kind(category, &mut draw));
        let page = content::page(kind, &mut draw);
        // The basic categories draw exactly what they drew before the hard ones existed.
        let recipe = if category.is_basic() {
            Recipe::PLAIN
        } else {
            category.recipe(&mut draw)
        };
        let background = if category.is_basic() {
            contrasting_desk(&mut draw)
        } else {
            hard::desk(recipe.desk, page.paper, &mut draw)
        };
        let horizon = Rgb8([38, 40, 44]);

        // Photos saved as JPEG may carry EXIF; PNG files carry none.
        let jpeg_quality = if options.jpeg && draw.chance(0.7) {
            Some(draw.int(75, 95) as u8)
        } else {
            None
        };
        let exif = options.exif && jpeg_quality.is_some();
        let orientation = if exif && draw.chance(0.5) {
            let o = [
                Orientation::Normal,
                Orientation::Normal,
                Orientation::Rotate90Cw,
                Orientation::Rotate90Cw,
                Orientation::Rotate90Ccw,
                Orientation::Rotate180,
            ];
            draw.pick(&o).copied()
        } else {
            None
        };
        let (sw, sh) = match options.size {
            Some(s) => s,
            None => draw.pick(&SIZES).copied().unwrap_or(SIZES[0]),
        };
        let (width, height) = if orientation.is_some_and(Orientation::swaps_axes) {
            (sh, sw)
        } else {
            (sw, sh)
        };
        let long = f64::from(width.max(height));
        let f = draw.uniform(0.7, 1.6) * long;
        let camera = Pinhole {
            fx: f,
            fy: f,
            cx: (f64::from(width) - 1.0) / 2.0 + draw.uniform(-0.015, 0.015) * f64::from(width),
            cy: (f64::from(height) - 1.0) / 2.0 + draw.uniform(-0.015, 0.015) * f64::from(height),
            skew: 0.0,
        };
        // Some photos carry the 35 mm-equivalent focal length, some the focal length with the
        // sensor's resolution, some both, some neither.
        let focal_length_35mm = if exif && draw.chance(0.6) {
            let f35 = focal_35mm(f, width, height).round();
            (f35 >= 1.0 && f35 <= f64::from(u16::MAX)).then_some(f35 as u16)
        } else {
            None
        };
        let sensor = if exif && draw.chance(0.4) {
            Some(SensorFocal::from_pitch(f, draw.uniform(0.8, 2.4)))
        } else {
            None
        };

        let placing = placement_options(category, recipe, options);
        let mut pose = place(&camera, width, height, kind, &placing, &mut draw)?;
        if recipe.out_of_frame {
            let mut pushed = None;
            for _ in 0..10 {
                pushed = push_corner_out(&camera, width, height, kind, &pose, &mut draw);
                if pushed.is_some() {
                    break;
                }
                pose = place(&camera, width, height, kind, &placing, &mut draw)?;
            }
            pose = pushed.ok_or(SceneError::NoPlacement {
                attempts: PLACEMENT_ATTEMPTS,
            })?;
        }

        // The light peaks at 1 + gradient on the page; exposure keeps that below clipping.
        let gradient = draw.uniform(0.0, 0.25);
        let photometric = Photometric {
            exposure: draw.uniform(0.82, 0.97) / (1.0 + gradient),
            gradient,
            gradient_angle: draw.uniform(-PI, PI),
            vignette: draw.uniform(0.0, 0.15),
            blur_sigma_px: if options.blur {
                draw.uniform(0.0, 0.8)
            } else {
                0.0
            },
            noise_sigma: if options.noise {
                draw.uniform(0.5, 2.5)
            } else {
                0.0
            },
            noise_seed: draw.seed(),
            jpeg_quality,
        };
        let mut photometric = photometric;
        let mut conditions = Conditions::default();
        if !category.is_basic() {
            conditions = hard_conditions(
                recipe,
                &camera,
                &pose,
                (width, height),
                &page,
                options,
                &mut photometric,
                &mut draw,
            )?;
        }
        Ok(SceneSpec {
            seed,
            category,
            width,
            height,
            camera,
            pose,
            page,
            background,
            horizon,
            photometric,
            exif: Exif {
                orientation,
                focal_length_35mm,
                sensor,
            },
            render: RenderOptions::default(),
            conditions,
        })
    }

    /// The camera (K and pose).
    ///
    /// Errors: [`SceneError::Camera`] for a K or pose `docam::camera` refuses (singular,
    /// non-finite).
    pub fn docam_camera(&self) -> Result<Camera, SceneError> {
        Ok(Camera::new(
            &self.camera.intrinsics(),
            self.pose.extrinsics(),
        )?)
    }

    /// G, the homography from the page's frame (metres) to pixels: G = K R^T Π̄ (Eq. 86–87) with
    /// the page's plane Π through the origin with Q = I (Eq. 84).
    ///
    /// Errors: as [`SceneSpec::docam_camera`], and [`SceneError::Camera`] when the pinhole lies on
    /// the page's plane.
    pub fn homography(&self) -> Result<PlaneHomography, SceneError> {
        Ok(self
            .docam_camera()?
            .plane_homography(&Rotation3::identity(), &Vector3::zeros())?)
    }

    /// The page's corners in the page's frame (metres): TL, TR, BR, BL as printed.
    #[must_use]
    pub fn page_corners_m(&self) -> [Vector2<f64>; 4] {
        let (w, h) = self.page.kind.size_mm();
        corners_m(w, h)
    }
}

fn corners_m(width_mm: f64, height_mm: f64) -> [Vector2<f64>; 4] {
    let (w, h) = (width_mm / 1000.0, height_mm / 1000.0);
    [
        Vector2::new(0.0, 0.0),
        Vector2::new(w, 0.0),
        Vector2::new(w, h),
        Vector2::new(0.0, h),
    ]
}

fn check_options(o: &GenerateOptions) -> Result<(), SceneError> {
    let (lo, hi) = o.fill;
    if !(lo > 0.0 && lo <= hi && hi <= 1.0) {
        return Err(SceneError::InvalidOptions(
            "fill must satisfy 0 < least <= most <= 1",
        ));
    }
    if !(o.max_tilt_deg >= 0.0 && o.max_tilt_deg < 85.0) {
        return Err(SceneError::InvalidOptions(
            "max_tilt_deg must be in [0, 85)",
        ));
    }
    if !(o.corner_margin >= 0.0 && o.corner_margin < 0.25) {
        return Err(SceneError::InvalidOptions(
            "corner_margin must be in [0, 0.25)",
        ));
    }
    if let Some((w, h)) = o.size
        && (w < 16 || h < 16 || u64::from(w) * u64::from(h) > crate::MAX_PIXELS)
    {
        return Err(SceneError::InvalidOptions(
            "the image must be at least 16 pixels a side and at most 100 megapixels",
        ));
    }
    if let Some(k) = o.page {
        let (w, h) = k.size_mm();
        if !(w.is_finite() && h.is_finite() && w > 0.0 && h > 0.0) {
            return Err(SceneError::InvalidPage(
                "page size must be positive and finite",
            ));
        }
    }
    Ok(())
}

/// The options `place` works with: the category's share of the frame (within the caller's
/// range where they overlap) and, for large pages, a tilt of at most 25°.
fn placement_options(
    category: Category,
    recipe: Recipe,
    options: &GenerateOptions,
) -> GenerateOptions {
    let mut o = options.clone();
    if let Some((lo, hi)) = recipe.fill {
        let (a, b) = (lo.max(options.fill.0), hi.min(options.fill.1));
        o.fill = if a <= b { (a, b) } else { (lo, hi) };
    }
    if category == Category::Large {
        o.max_tilt_deg = o.max_tilt_deg.min(25.0);
    }
    o
}

/// The hard conditions of `recipe` for a scene with this camera, pose and page: the photometric
/// changes (gradient, blur, JPEG) made in place, and the props, shadow and glare returned.
#[allow(clippy::too_many_arguments)]
fn hard_conditions(
    recipe: Recipe,
    pinhole: &Pinhole,
    pose: &Pose,
    (width, height): (u32, u32),
    page: &Page,
    options: &GenerateOptions,
    photometric: &mut Photometric,
    draw: &mut Draw,
) -> Result<Conditions, SceneError> {
    if recipe.gradient {
        let gradient = draw.uniform(0.35, 0.75);
        photometric.gradient = gradient;
        photometric.exposure = draw.uniform(0.82, 0.97) / (1.0 + gradient);
    }
    if recipe.blur && options.blur {
        photometric.blur_sigma_px = draw.uniform(1.2, 2.5);
    }
    if recipe.jpeg && options.jpeg {
        photometric.jpeg_quality = Some(draw.int(20, 50) as u8);
        if options.noise {
            photometric.noise_sigma = draw.uniform(2.0, 5.0);
        }
    }
    let camera = Camera::new(&pinhole.intrinsics(), pose.extrinsics())?;
    let g = camera.plane_homography(&Rotation3::identity(), &Vector3::zeros())?;
    let map = DeskMap::new(g.matrix(), width, height).ok_or(SceneError::PageNotInView)?;
    let layout = Layout {
        map: &map,
        page_mm: page.kind.size_mm(),
        paper: page.paper,
    };
    let mut conditions = Conditions::default();
    if recipe.clutter {
        conditions.props = hard::clutter(&layout, draw);
    }
    if recipe.occluded {
        let first = draw.int(0, 3);
        for k in 0..4 {
            if let Some(p) = hard::occluder(&layout, (first + k) % 4, draw) {
                conditions.props.push(p);
                break;
            }
        }
    }
    if recipe.shadow {
        conditions.shadow = Some(hard::shadow(&layout, draw));
    }
    if recipe.glare {
        conditions.glare = hard::glare(&layout, draw);
    }
    Ok(conditions)
}

/// Moves the camera across its optical axis so that one page corner lies 0.5–4 % of the image's
/// short side outside the frame, past the border nearest it, while the other three stay at least
/// 1 % of the short side inside; `None` when no corner can be so placed.
fn push_corner_out(
    pinhole: &Pinhole,
    width: u32,
    height: u32,
    kind: PageKind,
    pose: &Pose,
    draw: &mut Draw,
) -> Option<Pose> {
    let k = pinhole.intrinsics();
    let (wmm, hmm) = kind.size_mm();
    let page = corners_m(wmm, hmm);
    let r = pose.rotation();
    let t = Vector3::from(pose.position_m);
    let (wf, hf) = (f64::from(width), f64::from(height));
    let short = wf.min(hf);
    let amount = draw.uniform(0.005, 0.04) * short;
    let first = draw.int(0, 3);
    let image = image_corners(&k, &r, &t, &page)?;
    for j in 0..4 {
        let i = (first + j) % 4;
        let c = image[i];
        let p = Vector3::new(page[i].x, page[i].y, 0.0);
        let cam = r.inverse() * (p - t);
        // The border nearest the corner, and the move along the camera's x or y axis that puts
        // the corner at the target: u = fx X / Z + cx, so X must become (u − cx) Z / fx.
        let borders = [c.x, wf - 1.0 - c.x, c.y, hf - 1.0 - c.y];
        let nearest = (0..4)
            .min_by(|&a, &b| borders[a].total_cmp(&borders[b]))
            .unwrap_or(0);
        let (axis, delta) = match nearest {
            0 => (0, cam.x - (-amount - pinhole.cx) * cam.z / pinhole.fx),
            1 => (
                0,
                cam.x - (wf - 1.0 + amount - pinhole.cx) * cam.z / pinhole.fx,
            ),
            2 => (1, cam.y - (-amount - pinhole.cy) * cam.z / pinhole.fy),
            _ => (
                1,
                cam.y - (hf - 1.0 + amount - pinhole.cy) * cam.z / pinhole.fy,
            ),
        };
        let moved = t + delta * r.matrix().column(axis).into_owned();
        let Some(now) = image_corners(&k, &r, &moved, &page) else {
            continue;
        };
        let margin = 0.01 * short;
        let others_inside = (0..4).filter(|&m| m != i).all(|m| {
            let q = now[m];
            q.x >= margin && q.y >= margin && q.x <= wf - 1.0 - margin && q.y <= hf - 1.0 - margin
        });
        let q = now[i];
        let out = q.x < -0.5 || q.y < -0.5 || q.x > wf - 0.5 || q.y > hf - 0.5;
        if others_inside && out {
            return Some(Pose {
                position_m: [moved.x, moved.y, moved.z],
                ..*pose
            });
        }
    }
    None
}

fn page_kind(category: Category, draw: &mut Draw) -> PageKind {
    let document = |draw: &mut Draw| {
        let kinds = [
            PageKind::A4,
            PageKind::A4,
            PageKind::A4,
            PageKind::Letter,
            PageKind::Letter,
            PageKind::Legal,
            PageKind::A5,
            PageKind::A5,
        ];
        draw.pick(&kinds).copied().unwrap_or(PageKind::A4)
    };
    let receipt = |draw: &mut Draw| PageKind::Receipt {
        width_mm: draw.uniform(76.0, 80.0),
        length_mm: draw.uniform(200.0, 320.0),
    };
    match category {
        Category::Clean | Category::Receipt | Category::Card => basic_page_kind(category, draw),
        Category::Large => {
            if draw.chance(0.85) {
                document(draw)
            } else {
                PageKind::Card
            }
        }
        _ => {
            let u = draw.uniform(0.0, 1.0);
            if u < 0.7 {
                document(draw)
            } else if u < 0.85 {
                receipt(draw)
            } else {
                PageKind::Card
            }
        }
    }
}

fn basic_page_kind(category: Category, draw: &mut Draw) -> PageKind {
    match category {
        Category::Clean => {
            let kinds = [
                PageKind::A4,
                PageKind::A4,
                PageKind::A4,
                PageKind::Letter,
                PageKind::Letter,
                PageKind::Legal,
                PageKind::A5,
                PageKind::A5,
            ];
            draw.pick(&kinds).copied().unwrap_or(PageKind::A4)
        }
        Category::Receipt => PageKind::Receipt {
            width_mm: draw.uniform(76.0, 80.0),
            length_mm: draw.uniform(200.0, 320.0),
        },
        _ => PageKind::Card,
    }
}

/// A dark desk that contrasts with paper: solid, wood-like or cloth.
pub(crate) fn contrasting_desk(draw: &mut Draw) -> Background {
    let dark = |draw: &mut Draw, lo: f64, hi: f64| {
        let v = draw.uniform(lo, hi);
        let tint = [
            draw.uniform(0.8, 1.2),
            draw.uniform(0.8, 1.2),
            draw.uniform(0.8, 1.2),
        ];
        Rgb8(tint.map(|t| (v * t).clamp(0.0, 255.0) as u8))
    };
    match draw.int(0, 2) {
        0 => Background::Solid {
            color: dark(draw, 25.0, 80.0),
        },
        1 => {
            let base = draw.uniform(70.0, 115.0);
            let light = Rgb8([base as u8, (base * 0.68) as u8, (base * 0.45) as u8]);
            let d = draw.uniform(0.45, 0.65);
            let dark = Rgb8([
                (base * d) as u8,
                (base * 0.68 * d) as u8,
                (base * 0.45 * d) as u8,
            ]);
            Background::Wood {
                light,
                dark,
                angle: draw.uniform(-PI, PI),
                ring_mm: draw.uniform(5.0, 14.0),
                warp: draw.uniform(1.0, 4.0),
                seed: draw.seed(),
            }
        }
        _ => Background::Cloth {
            warp: dark(draw, 30.0, 85.0),
            weft: dark(draw, 30.0, 85.0),
            thread_mm: draw.uniform(0.6, 1.8),
            angle: draw.uniform(-PI, PI),
            seed: draw.seed(),
        },
    }
}

/// The image of the page's corners, or `None` when a corner is not in front of the camera.
fn image_corners(
    k: &Intrinsics,
    r: &Rotation3<f64>,
    t: &Vector3<f64>,
    page: &[Vector2<f64>; 4],
) -> Option<[Vector2<f64>; 4]> {
    let camera = Camera::new(k, Extrinsics::new(*r, *t)).ok()?;
    let mut out = [Vector2::zeros(); 4];
    for (o, p) in out.iter_mut().zip(page) {
        let p3 = Vector3::new(p.x, p.y, 0.0);
        if camera.depth(&p3) <= 0.0 {
            return None;
        }
        *o = camera.project(&p3)?;
    }
    Some(out)
}

/// The area of a simple polygon (shoelace formula, absolute value).
pub(crate) fn polygon_area(p: &[Vector2<f64>]) -> f64 {
    let n = p.len();
    let twice: f64 = (0..n)
        .map(|i| {
            let (a, b) = (p[i], p[(i + 1) % n]);
            a.x * b.y - b.x * a.y
        })
        .sum();
    twice.abs() / 2.0
}

/// Draws a pose that shows the whole page within the margins at a drawn share of the image.
///
/// The tilt and a target share of the image are drawn, then for each try the azimuth and in-plane
/// rotation (half the time with the page nearly square to the frame): the camera is moved along its optical
/// axis until the page's image has the target area and across it until the image is where a drawn
/// offset puts it within the free room. When the page does not fit, a new rotation is drawn, and
/// every [`RETARGET_EVERY`] tries the target is lowered (not below the least share).
fn place(
    pinhole: &Pinhole,
    width: u32,
    height: u32,
    kind: PageKind,
    options: &GenerateOptions,
    draw: &mut Draw,
) -> Result<Pose, SceneError> {
    let k = pinhole.intrinsics();
    let (wmm, hmm) = kind.size_mm();
    let page = corners_m(wmm, hmm);
    let centre = Vector3::new(wmm / 2000.0, hmm / 2000.0, 0.0);
    let (wf, hf) = (f64::from(width), f64::from(height));
    let image_area = wf * hf;
    let margin = options.corner_margin * wf.min(hf);
    let (lo, hi) = options.fill;
    let f = pinhole.fx;

    // The tilt is drawn once, so tilts are uniform whatever share they allow.
    let theta = draw.uniform(0.0, options.max_tilt_deg.to_radians());
    let mut target = draw.uniform(lo, hi);
    for attempt in 0..PLACEMENT_ATTEMPTS {
        // A share no rotation reaches is lowered slowly, so shares are drawn nearly uniformly
        // over what the page kind and frame allow.
        if attempt > 0 && attempt % RETARGET_EVERY == 0 {
            target = (target * 0.9).max(lo);
        }
        let phi = draw.uniform(-PI, PI);
        // Half the photos hold the page roughly square to the frame (the page's image is turned
        // by about −(φ + γ) for moderate tilts), which lets it fill most of the frame; the other
        // half turn it any way.
        let gamma = if draw.chance(0.5) {
            let quarter = draw.int(0, 3) as f64 * PI / 2.0;
            wrap_angle(-phi + quarter + draw.uniform(-0.17, 0.17))
        } else {
            draw.uniform(-PI, PI)
        };
        let r = EulerZyz { phi, theta, gamma }.rotation();
        let axis = r * Vector3::z();
        let offset = (draw.uniform(-1.0, 1.0), draw.uniform(-1.0, 1.0));
        // Start frontal-like: the page's area A images to f² A / d².
        let mut d = f * (wmm * hmm * 1e-6 / (target * image_area)).sqrt();
        let mut aim = centre;
        let mut fits = None;
        for _ in 0..12 {
            let t = aim - d * axis;
            let Some(c) = image_corners(&k, &r, &t, &page) else {
                d *= 1.5;
                continue;
            };
            let area = polygon_area(&c);
            let (min_x, max_x, min_y, max_y) = bounds(&c);
            let inside = min_x >= margin
                && min_y >= margin
                && max_x <= wf - 1.0 - margin
                && max_y <= hf - 1.0 - margin;
            let share = area / image_area;
            if inside && (lo..=hi).contains(&share) && (share / target - 1.0).abs() < 0.02 {
                fits = Some(t);
                break;
            }
            // Recentre: a shift of the camera by δ along its x axis moves the image of a point
            // at depth z by −f δ / z.
            let room_x = ((wf - 1.0 - 2.0 * margin) - (max_x - min_x)).max(0.0) / 2.0;
            let room_y = ((hf - 1.0 - 2.0 * margin) - (max_y - min_y)).max(0.0) / 2.0;
            let want_x = (wf - 1.0) / 2.0 + offset.0 * room_x;
            let want_y = (hf - 1.0) / 2.0 + offset.1 * room_y;
            let du = want_x - (min_x + max_x) / 2.0;
            let dv = want_y - (min_y + max_y) / 2.0;
            let z = (r.inverse() * (centre - t)).z;
            let shift = r * Vector3::new(-du * z / f, -dv * z / f, 0.0);
            let t = t + shift;
            // The new aim is where the optical axis meets the desk.
            let along = -t.z / axis.z;
            aim = t + along * axis;
            d = along * (share / target).sqrt();
        }
        if let Some(t) = fits {
            return Ok(Pose {
                phi,
                theta,
                gamma,
                position_m: [t.x, t.y, t.z],
            });
        }
    }
    Err(SceneError::NoPlacement {
        attempts: PLACEMENT_ATTEMPTS,
    })
}

/// The angle in [−π, π) equal to `a` modulo 2π.
fn wrap_angle(a: f64) -> f64 {
    (a + PI).rem_euclid(2.0 * PI) - PI
}

fn bounds(c: &[Vector2<f64>; 4]) -> (f64, f64, f64, f64) {
    c.iter().fold(
        (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ),
        |(a, b, e, g), p| (a.min(p.x), b.max(p.x), e.min(p.y), g.max(p.y)),
    )
}

/// A 3×3 matrix as rows.
pub(crate) fn rows(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    [0, 1, 2].map(|i| [m[(i, 0)], m[(i, 1)], m[(i, 2)]])
}
