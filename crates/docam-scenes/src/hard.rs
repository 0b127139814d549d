//! The hard cases of page detection, as orthogonal conditions a scene may carry on top of its
//! page, desk, pose and light: objects on the desk ([`Prop`]: clutter, paper scraps, a mug ring,
//! an object over one corner), a soft shadow across the page ([`Shadow`]), specular highlights
//! ([`Glare`]), and the drawing of each category's conditions (a recipe per category).
//!
//! Everything here lies on the desk's plane and is given in the page's frame (mm, origin at the
//! page's top-left corner, x along its top edge, y down its left edge), so it is foreshortened
//! by the same perspective as the page. Props are flat: an object over a corner is drawn as if
//! it lay on the page (its outline in the photo is the outline it has there).

use std::f64::consts::PI;

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::background::Background;
use crate::color::{Rgb8, luma};
use crate::random::Draw;

/// The outline of a prop on the desk (mm, page frame).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Shape {
    /// A convex polygon (either winding).
    Polygon {
        /// The vertices (mm).
        points_mm: Vec<[f64; 2]>,
    },
    /// A ring (annulus): the points whose distance from the centre is within half the width of
    /// the radius.
    Ring {
        /// The centre (mm).
        centre_mm: [f64; 2],
        /// The ring's mid radius (mm).
        radius_mm: f64,
        /// The ring's width (mm).
        width_mm: f64,
    },
}

impl Shape {
    /// A signed distance to the outline at (x, y) (mm): negative inside. For a polygon it is the
    /// largest signed distance to its sides' lines (exact inside and along the sides, less than
    /// the Euclidean distance beyond a vertex); for a ring it is exact.
    ///
    /// ```
    /// use docam_scenes::Shape;
    /// let square = Shape::Polygon { points_mm: vec![[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]] };
    /// assert_eq!(square.signed_distance(5.0, 5.0), -5.0);
    /// assert_eq!(square.signed_distance(13.0, 5.0), 3.0);
    /// let ring = Shape::Ring { centre_mm: [0.0, 0.0], radius_mm: 40.0, width_mm: 4.0 };
    /// assert!(ring.signed_distance(0.0, 41.0) < 0.0 && ring.signed_distance(0.0, 0.0) > 0.0);
    /// ```
    #[must_use]
    pub fn signed_distance(&self, x: f64, y: f64) -> f64 {
        match self {
            Shape::Polygon { points_mm } => polygon_distance(points_mm, x, y),
            Shape::Ring {
                centre_mm,
                radius_mm,
                width_mm,
            } => {
                let r = (x - centre_mm[0]).hypot(y - centre_mm[1]);
                (r - radius_mm).abs() - width_mm / 2.0
            }
        }
    }
}

/// The largest signed distance from (x, y) to the lines of a convex polygon's sides, negative
/// inside; +∞ for fewer than three vertices.
fn polygon_distance(p: &[[f64; 2]], x: f64, y: f64) -> f64 {
    let n = p.len();
    if n < 3 {
        return f64::INFINITY;
    }
    // The sign of the winding: positive for counter-clockwise in (x right, y down) coordinates.
    let twice: f64 = (0..n)
        .map(|i| {
            let (a, b) = (p[i], p[(i + 1) % n]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum();
    let s = if twice >= 0.0 { 1.0 } else { -1.0 };
    let mut d = f64::NEG_INFINITY;
    for i in 0..n {
        let (a, b) = (p[i], p[(i + 1) % n]);
        let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
        let len = ex.hypot(ey);
        if len <= 0.0 {
            continue;
        }
        // Outward normal of side a→b for a positively wound polygon: (ey, −ex) / len.
        let dist = s * ((x - a[0]) * ey - (y - a[1]) * ex) / len;
        d = d.max(dist);
    }
    d
}

/// What a prop is, for the ground truth's description and the benchmark.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PropKind {
    /// A dark or coloured object: a phone, a book, a wallet.
    Block,
    /// A pen.
    Pen,
    /// A mug's ring stain on the desk.
    MugRing,
    /// Another piece of paper, partly in view.
    Scrap,
    /// An object over one of the page's corners (a thumb, a phone, a mug).
    Occluder,
}

/// Printed lines on a prop (a scrap's text or ruling), in the page's frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Stripes {
    /// The direction of the lines from the page's x axis (radians).
    pub angle: f64,
    /// The line spacing (mm).
    pub period_mm: f64,
    /// The line thickness (mm).
    pub width_mm: f64,
    /// Whether the lines are broken into words (text) rather than solid (ruling).
    pub words: bool,
    /// The ink colour (sRGB).
    pub color: Rgb8,
    /// The seed of the word breaks.
    pub seed: u64,
}

/// An object lying on the desk (or on the page).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Prop {
    /// What it is.
    pub kind: PropKind,
    /// Its outline.
    pub shape: Shape,
    /// Its colour (sRGB).
    pub color: Rgb8,
    /// 1 for an opaque object; below 1 a stain that tints what lies under it by this much.
    pub opacity: f64,
    /// Whether it lies over the page (else under it: the page covers it).
    pub over_page: bool,
    /// Printed lines on it, if any.
    pub stripes: Option<Stripes>,
}

/// A soft shadow on the desk and page, cast by an occluder between the light and the desk (a
/// hand, a phone): inside the polygon the light is multiplied by 1 − `strength`, with a
/// smooth penumbra of width `penumbra_mm` about the outline.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Shadow {
    /// The umbra's outline, a convex polygon (mm, page frame).
    pub points_mm: Vec<[f64; 2]>,
    /// The width of the penumbra (mm).
    pub penumbra_mm: f64,
    /// The fraction of the light the occluder blocks (0–1).
    pub strength: f64,
}

/// A specular highlight: light added to the scene regardless of the surface's colour, peaking
/// at `strength` × the exposure at its centre and falling as exp(−(d / radius)²); a strength
/// above about 0.2 saturates the centre on paper.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Glare {
    /// The centre (mm, page frame).
    pub centre_mm: [f64; 2],
    /// The 1/e radius (mm).
    pub radius_mm: f64,
    /// The peak (a multiple of the exposure, linear light).
    pub strength: f64,
}

/// The hard conditions of a scene: props, a shadow and glare (empty for the basic categories).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Conditions {
    /// Objects on the desk, in painting order (later ones on top within their layer).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub props: Vec<Prop>,
    /// A shadow across the page.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shadow: Option<Shadow>,
    /// Specular highlights.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub glare: Vec<Glare>,
}

impl Conditions {
    /// Whether there are no props, shadow or glare.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.props.is_empty() && self.shadow.is_none() && self.glare.is_empty()
    }
}

/// The kind of desk a recipe asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum DeskKind {
    /// Dark and contrasting (the basic categories' desks).
    Contrasting,
    /// White or light grey, solid or mottled: 0–55 levels below the paper.
    Light,
    /// Wood of any tone, pale to dark.
    Wood,
    /// A woven cloth of any colours.
    Cloth,
    /// Any of the above.
    Any,
}

/// Which conditions a scene gets: what a category means.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Recipe {
    pub(crate) desk: DeskKind,
    pub(crate) clutter: bool,
    pub(crate) shadow: bool,
    pub(crate) gradient: bool,
    pub(crate) glare: bool,
    pub(crate) blur: bool,
    pub(crate) jpeg: bool,
    pub(crate) occluded: bool,
    pub(crate) out_of_frame: bool,
    /// The page's share of the frame, when the category narrows it.
    pub(crate) fill: Option<(f64, f64)>,
}

impl Recipe {
    /// A contrasting desk and nothing else.
    pub(crate) const PLAIN: Recipe = Recipe {
        desk: DeskKind::Contrasting,
        clutter: false,
        shadow: false,
        gradient: false,
        glare: false,
        blur: false,
        jpeg: false,
        occluded: false,
        out_of_frame: false,
        fill: None,
    };

    /// A random mix of two to four conditions on any desk (the `combined` category).
    pub(crate) fn combined(draw: &mut Draw) -> Recipe {
        let mut r = Recipe {
            desk: DeskKind::Any,
            ..Recipe::PLAIN
        };
        let n = draw.int(2, 4);
        for _ in 0..n {
            match draw.int(0, 7) {
                0 => r.clutter = true,
                1 => r.shadow = true,
                2 => r.gradient = true,
                3 => r.glare = true,
                4 => r.blur = true,
                5 => r.jpeg = true,
                6 => r.occluded = true,
                _ => r.out_of_frame = true,
            }
        }
        // A corner either out of view or under an object, not both.
        if r.occluded && r.out_of_frame {
            r.out_of_frame = false;
        }
        r
    }
}

/// A desk of `kind` for a page of colour `paper`.
pub(crate) fn desk(kind: DeskKind, paper: Rgb8, draw: &mut Draw) -> Background {
    let kind = match kind {
        DeskKind::Any => match draw.int(0, 3) {
            0 => DeskKind::Contrasting,
            1 => DeskKind::Light,
            2 => DeskKind::Wood,
            _ => DeskKind::Cloth,
        },
        k => k,
    };
    match kind {
        DeskKind::Contrasting | DeskKind::Any => crate::scene::contrasting_desk(draw),
        DeskKind::Light => light_desk(paper, draw),
        DeskKind::Wood => wood_desk(draw),
        DeskKind::Cloth => cloth_desk(draw),
    }
}

/// A white or light grey desk: its luma 12–55 levels below the paper's, or 3–12 below it (a
/// third of them: near-white on white). Never closer than [`MIN_LIGHT_DESK_GAP`]: the renderer
/// gives a page no edge of its own (no thickness, no contact shadow), so on a desk of the paper's
/// own grey the page is not in the pixels at all (combined 470021 of the development sets, drawn
/// when the gap started at 0: 0.0 and 0.5 grey levels across two of its sides).
fn light_desk(paper: Rgb8, draw: &mut Draw) -> Background {
    let p = paper.0.map(f64::from);
    let paper_luma = luma(p);
    let below = if draw.chance(0.35) {
        draw.uniform(MIN_LIGHT_DESK_GAP, 12.0)
    } else {
        draw.uniform(12.0, 55.0)
    };
    let v = paper_luma - below;
    let tint = [
        draw.uniform(-5.0, 5.0),
        draw.uniform(-3.0, 3.0),
        draw.uniform(-5.0, 5.0),
    ];
    // The tint moves the luma by up to 4 levels; the gap stays at least MIN_LIGHT_DESK_GAP.
    let tinted = tint.map(|t| (v + t).clamp(0.0, 255.0).floor());
    let lift = (MIN_LIGHT_DESK_GAP - (paper_luma - luma(tinted)))
        .max(0.0)
        .ceil();
    let color = Rgb8(tinted.map(|c| (c - lift).clamp(0.0, 255.0) as u8));
    if draw.chance(0.4) {
        Background::Solid { color }
    } else {
        Background::Mottled {
            color,
            amplitude: draw.uniform(0.02, 0.08),
            scale_mm: draw.uniform(3.0, 40.0),
            seed: draw.seed(),
        }
    }
}

/// The least luma gap between a light desk and the paper (grey levels).
const MIN_LIGHT_DESK_GAP: f64 = 3.0;

/// Wood from pale birch and pine to dark walnut.
fn wood_desk(draw: &mut Draw) -> Background {
    let base = draw.uniform(80.0, 225.0);
    let (g, b) = (draw.uniform(0.62, 0.85), draw.uniform(0.4, 0.65));
    let light = Rgb8([
        base as u8,
        (base * g).clamp(0.0, 255.0) as u8,
        (base * b).clamp(0.0, 255.0) as u8,
    ]);
    let d = draw.uniform(0.55, 0.85);
    let dark = Rgb8([(base * d) as u8, (base * g * d) as u8, (base * b * d) as u8]);
    Background::Wood {
        light,
        dark,
        angle: draw.uniform(-PI, PI),
        ring_mm: draw.uniform(3.0, 16.0),
        warp: draw.uniform(0.5, 4.0),
        seed: draw.seed(),
    }
}

/// A woven cloth: dark, saturated or light (linen, a white tablecloth).
fn cloth_desk(draw: &mut Draw) -> Background {
    let colour = |draw: &mut Draw| {
        let v = match draw.int(0, 2) {
            0 => draw.uniform(30.0, 90.0),
            1 => draw.uniform(90.0, 170.0),
            _ => draw.uniform(170.0, 235.0),
        };
        let tint = [
            draw.uniform(0.6, 1.3),
            draw.uniform(0.6, 1.3),
            draw.uniform(0.6, 1.3),
        ];
        Rgb8(tint.map(|t| (v * t).clamp(0.0, 255.0) as u8))
    };
    let warp = colour(draw);
    // Half the cloths are woven from one yarn.
    let weft = if draw.chance(0.5) {
        let k = draw.uniform(0.85, 1.0);
        Rgb8(warp.0.map(|c| (f64::from(c) * k) as u8))
    } else {
        colour(draw)
    };
    Background::Cloth {
        warp,
        weft,
        thread_mm: draw.uniform(0.4, 2.5),
        angle: draw.uniform(-PI, PI),
        seed: draw.seed(),
    }
}

/// Maps displayed pixels to the desk (mm, page frame): the inverse of G scaled to mm.
pub(crate) struct DeskMap {
    to_desk: Matrix3<f64>,
    width: f64,
    height: f64,
}

impl DeskMap {
    /// From G (page metres → pixels) and the image size.
    pub(crate) fn new(g_m: &Matrix3<f64>, width: u32, height: u32) -> Option<Self> {
        let to_image = g_m * Matrix3::from_diagonal(&Vector3::new(1e-3, 1e-3, 1.0));
        Some(Self {
            to_desk: to_image.try_inverse()?,
            width: f64::from(width),
            height: f64::from(height),
        })
    }

    /// The desk point (mm) seen at pixel (u, v), `None` beyond the horizon (G's third
    /// coordinate is the depth, so a point in front of the camera has a positive one).
    pub(crate) fn desk(&self, u: f64, v: f64) -> Option<[f64; 2]> {
        let p = self.to_desk * Vector3::new(u, v, 1.0);
        (p.z > 0.0).then(|| [p.x / p.z, p.y / p.z])
    }

    /// A random pixel of the image, `near_border` ones within 8 % of the short side of an edge.
    fn random_pixel(&self, near_border: bool, draw: &mut Draw) -> (f64, f64) {
        if near_border {
            let m = 0.08 * self.width.min(self.height);
            match draw.int(0, 3) {
                0 => (draw.uniform(-m, m), draw.uniform(0.0, self.height)),
                1 => (
                    self.width + draw.uniform(-m, m),
                    draw.uniform(0.0, self.height),
                ),
                2 => (draw.uniform(0.0, self.width), draw.uniform(-m, m)),
                _ => (
                    draw.uniform(0.0, self.width),
                    self.height + draw.uniform(-m, m),
                ),
            }
        } else {
            (
                draw.uniform(0.0, self.width),
                draw.uniform(0.0, self.height),
            )
        }
    }
}

/// What the condition drawing needs to know about the scene.
pub(crate) struct Layout<'a> {
    pub(crate) map: &'a DeskMap,
    /// Page width and height (mm).
    pub(crate) page_mm: (f64, f64),
    /// The paper colour.
    pub(crate) paper: Rgb8,
}

impl Layout<'_> {
    fn corners(&self) -> [[f64; 2]; 4] {
        let (w, h) = self.page_mm;
        [[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]]
    }

    fn short_side(&self) -> f64 {
        self.page_mm.0.min(self.page_mm.1)
    }
}

/// A rectangle centred at `c` (mm) of size `a` × `b` (mm) turned by `angle`.
fn rectangle(c: [f64; 2], a: f64, b: f64, angle: f64) -> Vec<[f64; 2]> {
    let (s, co) = angle.sin_cos();
    [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)]
        .iter()
        .map(|&(i, j)| {
            let (x, y) = (i * a, j * b);
            [c[0] + x * co - y * s, c[1] + x * s + y * co]
        })
        .collect()
}

/// An ellipse of semi-axes `a`, `b` (mm) centred at `c`, turned by `angle`, as a 24-gon.
fn ellipse(c: [f64; 2], a: f64, b: f64, angle: f64) -> Vec<[f64; 2]> {
    let (s, co) = angle.sin_cos();
    (0..24)
        .map(|k| {
            let t = f64::from(k) * 2.0 * PI / 24.0;
            let (x, y) = (a * t.cos(), b * t.sin());
            [c[0] + x * co - y * s, c[1] + x * s + y * co]
        })
        .collect()
}

/// A pen: a long hexagon with a pointed tip, `length` × `width` mm, centred at `c`.
fn pen(c: [f64; 2], length: f64, width: f64, angle: f64) -> Vec<[f64; 2]> {
    let (s, co) = angle.sin_cos();
    let (l, w) = (length / 2.0, width / 2.0);
    [
        (-l, -w),
        (l - 3.0 * w, -w),
        (l, 0.0),
        (l - 3.0 * w, w),
        (-l, w),
        (-l - 0.4 * w, 0.0),
    ]
    .iter()
    .map(|&(x, y)| [c[0] + x * co - y * s, c[1] + x * s + y * co])
    .collect()
}

/// A dark or saturated colour of an everyday object.
fn object_colour(draw: &mut Draw) -> Rgb8 {
    if draw.chance(0.5) {
        let v = draw.uniform(15.0, 70.0);
        Rgb8([
            v as u8,
            v as u8,
            (v * draw.uniform(0.9, 1.2)).min(255.0) as u8,
        ])
    } else {
        let palette = [
            [180, 40, 40],
            [40, 90, 170],
            [230, 180, 40],
            [40, 140, 80],
            [200, 110, 40],
            [120, 60, 140],
            [150, 150, 155],
        ];
        let base = draw.pick(&palette).copied().unwrap_or([150, 150, 155]);
        let k = draw.uniform(0.7, 1.1);
        Rgb8(base.map(|c| (f64::from(c) * k).clamp(0.0, 255.0) as u8))
    }
}

/// Whether `shape` keeps at least `margin` mm from every page corner.
fn clear_of_corners(shape: &Shape, layout: &Layout, margin: f64) -> bool {
    layout
        .corners()
        .iter()
        .all(|c| shape.signed_distance(c[0], c[1]) > margin)
}

/// Clutter: 3–7 objects (blocks, a pen, a mug ring) and 1–4 paper scraps, some overlapping the
/// frame's edge; objects over the page keep clear of its corners.
pub(crate) fn clutter(layout: &Layout, draw: &mut Draw) -> Vec<Prop> {
    let mut props = Vec::new();
    let n_objects = draw.int(2, 5);
    let n_scraps = draw.int(1, 4);
    let margin = 0.08 * layout.short_side() + 3.0;
    let mut tries = 0;
    let (mut objects, mut scraps) = (0, 0);
    while (objects < n_objects || scraps < n_scraps) && tries < 200 {
        tries += 1;
        let scrap = objects >= n_objects || (scraps < n_scraps && draw.chance(0.5));
        let (u, v) = layout.map.random_pixel(draw.chance(0.5), draw);
        let Some(c) = layout.map.desk(u, v) else {
            continue;
        };
        let angle = draw.uniform(-PI, PI);
        let prop = if scrap {
            let a = draw.uniform(40.0, 170.0);
            let b = draw.uniform(30.0, 120.0);
            let shade = draw.uniform(-18.0, 6.0);
            let color = Rgb8(
                layout
                    .paper
                    .0
                    .map(|p| (f64::from(p) + shade).clamp(0.0, 255.0) as u8),
            );
            let stripes = match draw.int(0, 3) {
                0 => None,
                1 => Some(Stripes {
                    angle,
                    period_mm: draw.uniform(6.0, 9.0),
                    width_mm: draw.uniform(0.25, 0.5),
                    words: false,
                    color: Rgb8([120, 150, 200]),
                    seed: draw.seed(),
                }),
                _ => Some(Stripes {
                    angle,
                    period_mm: draw.uniform(4.0, 7.0),
                    width_mm: draw.uniform(0.8, 1.6),
                    words: true,
                    color: {
                        let v = draw.uniform(70.0, 130.0) as u8;
                        Rgb8([v, v, v.saturating_add(4)])
                    },
                    seed: draw.seed(),
                }),
            };
            Prop {
                kind: PropKind::Scrap,
                shape: Shape::Polygon {
                    points_mm: rectangle(c, a, b, angle),
                },
                color,
                opacity: 1.0,
                over_page: false,
                stripes,
            }
        } else {
            match draw.int(0, 4) {
                0 | 1 => Prop {
                    kind: PropKind::Block,
                    shape: Shape::Polygon {
                        points_mm: rectangle(
                            c,
                            draw.uniform(60.0, 200.0),
                            draw.uniform(40.0, 140.0),
                            angle,
                        ),
                    },
                    color: object_colour(draw),
                    opacity: 1.0,
                    over_page: false,
                    stripes: None,
                },
                2 | 3 => Prop {
                    kind: PropKind::Pen,
                    shape: Shape::Polygon {
                        points_mm: pen(
                            c,
                            draw.uniform(120.0, 150.0),
                            draw.uniform(7.0, 11.0),
                            angle,
                        ),
                    },
                    color: object_colour(draw),
                    opacity: 1.0,
                    over_page: draw.chance(0.4),
                    stripes: None,
                },
                _ => Prop {
                    kind: PropKind::MugRing,
                    shape: Shape::Ring {
                        centre_mm: c,
                        radius_mm: draw.uniform(33.0, 45.0),
                        width_mm: draw.uniform(1.5, 5.0),
                    },
                    color: Rgb8([
                        draw.uniform(90.0, 140.0) as u8,
                        draw.uniform(55.0, 80.0) as u8,
                        draw.uniform(25.0, 45.0) as u8,
                    ]),
                    opacity: draw.uniform(0.25, 0.6),
                    over_page: false,
                    stripes: None,
                },
            }
        };
        if prop.over_page && !clear_of_corners(&prop.shape, layout, margin) {
            continue;
        }
        if prop.kind == PropKind::Scrap {
            scraps += 1;
        } else {
            objects += 1;
        }
        props.push(prop);
    }
    props
}

/// An object over corner `corner` (0 TL, 1 TR, 2 BR, 3 BL as printed): a thumb, a phone or a
/// mug, covering the corner by at least 2 mm and keeping clear of the other three.
pub(crate) fn occluder(layout: &Layout, corner: usize, draw: &mut Draw) -> Option<Prop> {
    let corners = layout.corners();
    let c = *corners.get(corner)?;
    let (w, h) = layout.page_mm;
    let out = {
        let (dx, dy) = (c[0] - w / 2.0, c[1] - h / 2.0);
        let n = dx.hypot(dy).max(1e-9);
        (dx / n, dy / n)
    };
    let kind = draw.int(0, 2);
    let mut scale = 1.0;
    for _ in 0..30 {
        let s = layout.short_side();
        let (shape, color) = match kind {
            0 => {
                // A thumb: an ellipse about 20 × 28 mm (smaller on cards).
                let a = (draw.uniform(9.0, 13.0) * scale).min(0.3 * s);
                let b = a * draw.uniform(1.3, 1.7);
                let k = draw.uniform(0.2, 0.7);
                let centre = [c[0] + out.0 * k * a, c[1] + out.1 * k * a];
                let skin = [
                    [224, 172, 140],
                    [198, 134, 100],
                    [141, 85, 54],
                    [240, 200, 170],
                ];
                let base = draw.pick(&skin).copied().unwrap_or([224, 172, 140]);
                (
                    Shape::Polygon {
                        points_mm: ellipse(centre, a, b, draw.uniform(-PI, PI)),
                    },
                    Rgb8(base),
                )
            }
            1 => {
                // A phone's corner over the page's.
                let a = 70.0 * scale;
                let b = 145.0 * scale;
                let k = draw.uniform(0.2, 0.45);
                let centre = [c[0] + out.0 * k * b, c[1] + out.1 * k * b];
                (
                    Shape::Polygon {
                        points_mm: rectangle(centre, a, b, draw.uniform(-PI, PI)),
                    },
                    object_colour(draw),
                )
            }
            _ => {
                // A mug's base.
                let r = (draw.uniform(35.0, 45.0) * scale).min(0.45 * s);
                let k = draw.uniform(0.1, 0.8);
                let centre = [c[0] + out.0 * k * r, c[1] + out.1 * k * r];
                (
                    Shape::Polygon {
                        points_mm: ellipse(centre, r, r, 0.0),
                    },
                    object_colour(draw),
                )
            }
        };
        let covers = shape.signed_distance(c[0], c[1]) < -2.0;
        let others_clear = corners
            .iter()
            .enumerate()
            .filter(|&(i, _)| i != corner)
            .all(|(_, p)| shape.signed_distance(p[0], p[1]) > 0.15 * s);
        if covers && others_clear {
            return Some(Prop {
                kind: PropKind::Occluder,
                shape,
                color,
                opacity: 1.0,
                over_page: true,
                stripes: None,
            });
        }
        scale *= 0.85;
    }
    None
}

/// A soft shadow across the page: a hand's or arm's (a long band with a rounded end reaching in
/// from beyond the page) or a phone's (a rectangle over part of the page).
pub(crate) fn shadow(layout: &Layout, draw: &mut Draw) -> Shadow {
    let (w, h) = layout.page_mm;
    let s = layout.short_side();
    let diag = w.hypot(h);
    let end = [w * draw.uniform(0.25, 0.75), h * draw.uniform(0.25, 0.75)];
    let points_mm = if draw.chance(0.6) {
        // An arm: from 1.5 diagonals away in a drawn direction to `end`, with a rounded end.
        let a = draw.uniform(-PI, PI);
        let (dx, dy) = (a.cos(), a.sin());
        let start = [end[0] + 1.5 * diag * dx, end[1] + 1.5 * diag * dy];
        let half = s * draw.uniform(0.12, 0.3);
        let (nx, ny) = (-dy, dx);
        let mut p = vec![
            [start[0] + half * nx, start[1] + half * ny],
            [end[0] + half * nx, end[1] + half * ny],
        ];
        // The rounded end, a half circle about `end` on its far side.
        for k in 1..8 {
            let t = PI / 2.0 + f64::from(k) * PI / 8.0;
            let (ct, st) = (t.cos(), t.sin());
            // In the band's frame: along = −dir, across = n.
            let along = -ct;
            let across = st;
            p.push([
                end[0] - half * along * dx + half * across * nx,
                end[1] - half * along * dy + half * across * ny,
            ]);
        }
        p.push([end[0] - half * nx, end[1] - half * ny]);
        p.push([start[0] - half * nx, start[1] - half * ny]);
        p
    } else {
        let a = s * draw.uniform(0.3, 0.7);
        let b = a * draw.uniform(1.4, 2.2);
        rectangle(end, a, b, draw.uniform(-PI, PI))
    };
    Shadow {
        points_mm,
        penumbra_mm: s * draw.uniform(0.02, 0.12),
        strength: draw.uniform(0.25, 0.6),
    }
}

/// One to three highlights, most on the page, some on the desk beside it.
pub(crate) fn glare(layout: &Layout, draw: &mut Draw) -> Vec<Glare> {
    let (w, h) = layout.page_mm;
    let s = layout.short_side();
    (0..draw.int(1, 3))
        .map(|_| {
            let centre = if draw.chance(0.7) {
                [w * draw.uniform(0.05, 0.95), h * draw.uniform(0.05, 0.95)]
            } else {
                [w * draw.uniform(-0.3, 1.3), h * draw.uniform(-0.3, 1.3)]
            };
            Glare {
                centre_mm: centre,
                radius_mm: s * draw.uniform(0.04, 0.18),
                strength: draw.uniform(0.4, 2.5),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polygon_distance_is_negative_inside_and_the_side_distance_outside_for_both_windings() {
        let square = vec![[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]];
        let mut reversed = square.clone();
        reversed.reverse();
        for p in [&square, &reversed] {
            assert!((polygon_distance(p, 5.0, 5.0) + 5.0).abs() < 1e-12);
            assert!((polygon_distance(p, 12.0, 5.0) - 2.0).abs() < 1e-12);
            assert!((polygon_distance(p, 5.0, 1.0) + 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn a_ring_holds_the_points_within_half_its_width_of_its_radius() {
        let ring = Shape::Ring {
            centre_mm: [0.0, 0.0],
            radius_mm: 10.0,
            width_mm: 2.0,
        };
        assert!(ring.signed_distance(10.5, 0.0) < 0.0);
        assert!(ring.signed_distance(0.0, 0.0) > 0.0);
        assert!((ring.signed_distance(0.0, 13.0) - 2.0).abs() < 1e-12);
    }
}
