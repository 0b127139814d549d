//! The ground truth of a scene, as saved beside its image: the page's corners in displayed pixels,
//! K, the page's size and aspect, the pose both ways round (camera in the page's frame, page in the
//! camera's frame with the paper's angles), G, the EXIF tags, the printed text, and the full
//! [`SceneSpec`] that renders the image again.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use docam::camera::EulerZyz;

use crate::SceneError;
use crate::exif::{Exif, FOCAL_35MM_RULE};
use crate::page::TextLine;
use crate::scene::{SceneSpec, polygon_area, rows};

/// The version tag of the ground-truth format.
pub const FORMAT: &str = "docam-scenes/1";

/// The displayed image.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImageTruth {
    /// Width (pixels, displayed).
    pub width: u32,
    /// Height (pixels, displayed).
    pub height: u32,
}

/// The photo file beside the ground truth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FileTruth {
    /// The file name, relative to the ground truth's folder.
    pub name: String,
    /// The encoding: `jpeg` or `png`.
    pub format: String,
    /// Whether the file carries an EXIF block (the tags of `exif`).
    pub exif: bool,
    /// Whether the file's pixels are stored as displayed: false when the EXIF orientation turns
    /// them for display (the corners and K are always in the displayed image).
    pub displayed_pixels: bool,
}

/// The page.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PageTruth {
    /// `a4`, `letter`, `legal`, `a5`, `receipt` or `card`.
    pub kind: String,
    /// Width as printed (mm).
    pub width_mm: f64,
    /// Height as printed (mm).
    pub height_mm: f64,
    /// height / width.
    pub aspect: f64,
}

/// K in the displayed image (pixels).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CameraTruth {
    /// Focal length along x (pixels).
    pub fx: f64,
    /// Focal length along y (pixels).
    pub fy: f64,
    /// Principal point x (pixels).
    pub cx: f64,
    /// Principal point y (pixels).
    pub cy: f64,
    /// Skew (pixels).
    pub skew: f64,
    /// K as rows (Eq. 146).
    pub k: [[f64; 3]; 3],
}

/// The pose both ways round.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PoseTruth {
    /// R as rows: the camera axes (columns) in the page's frame.
    pub camera_rotation: [[f64; 3]; 3],
    /// t: the pinhole in the page's frame (metres).
    pub camera_position_m: [f64; 3],
    /// Q = R^T as rows: the page's axes q_1, q_2, q_3 (columns) in the camera's frame, q_3 the
    /// page's normal pointing away from the camera (Eq. 84).
    pub plane_rotation: [[f64; 3]; 3],
    /// s = −R^T t: the page's top-left corner in the camera's frame (metres).
    pub plane_origin_m: [f64; 3],
    /// The page's centre in the camera's frame (metres).
    pub plane_centre_m: [f64; 3],
    /// φ, θ, γ of Q = Q_z(φ) Q_y(θ) Q_z(γ) (Eq. 105–107, radians; θ ∈ [0, π], φ, γ ∈ (−π, π],
    /// as `EulerZyz::from_rotation` gives them).
    pub plane_euler_zyz: [f64; 3],
    /// The tilt θ: the angle between the optical axis and the page's normal (degrees).
    pub tilt_deg: f64,
}

/// The EXIF tags the photo would carry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExifTruth {
    /// The tags.
    #[serde(flatten)]
    pub tags: Exif,
    /// The exact 35 mm-equivalent focal length (mm) behind `focal_length_35mm`.
    pub focal_35mm_exact: f64,
    /// How `focal_length_35mm` follows from the focal length in pixels.
    pub focal_35mm_rule: String,
}

/// The ground truth of one scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GroundTruth {
    /// [`FORMAT`].
    pub format: String,
    /// The photo file, once written ([`crate::write_scene`] fills it in).
    pub file: Option<FileTruth>,
    /// The displayed image.
    pub image: ImageTruth,
    /// The page's corners TL, TR, BR, BL (as printed) in displayed pixels, exact: μ = P_G\[ρ\]
    /// (Eq. 85) of the corners ρ.
    pub corners: [[f64; 2]; 4],
    /// The page.
    pub page: PageTruth,
    /// K.
    pub camera: CameraTruth,
    /// The pose.
    pub pose: PoseTruth,
    /// G as rows: page frame (metres) → displayed pixels, G = K R^T Π̄ (Eq. 86–87), scaled so that
    /// the third coordinate of G H\[ρ\] is the depth of ρ (metres).
    pub homography: [[f64; 3]; 3],
    /// The page's share of the image area.
    pub page_fraction: f64,
    /// EXIF.
    pub exif: ExifTruth,
    /// The printed text, in painting order.
    pub text: Vec<TextLine>,
    /// What makes the scene hard, as tags (see [`SceneSpec::condition_tags`]); left out of the
    /// JSON when there is none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub conditions: Vec<String>,
    /// Per corner (TL, TR, BR, BL as printed), whether an object lies over it (the corner is
    /// still the page's true corner); left out of the JSON when none is.
    #[serde(default, skip_serializing_if = "no_corner")]
    pub corners_occluded: [bool; 4],
    /// Per corner, whether it lies outside the image ([−½, width − ½] × [−½, height − ½]); left
    /// out of the JSON when none does.
    #[serde(default, skip_serializing_if = "no_corner")]
    pub corners_out_of_frame: [bool; 4],
    /// Every parameter of the scene.
    pub scene: SceneSpec,
}

impl SceneSpec {
    /// The exact ground truth of the scene.
    ///
    /// ```
    /// use docam_scenes::{Category, GenerateOptions, SceneSpec};
    /// use nalgebra::{Vector2, Vector3};
    /// let options = GenerateOptions { size: Some((640, 480)), ..GenerateOptions::default() };
    /// let spec = SceneSpec::generate(Category::Clean, 1, &options)?;
    /// let truth = spec.ground_truth()?;
    /// // The bottom-right corner, projected by the camera, is the third saved corner.
    /// let camera = spec.docam_camera()?;
    /// let br = Vector3::new(truth.page.width_mm, truth.page.height_mm, 0.0) / 1000.0;
    /// let mu = camera.project(&br).unwrap();
    /// assert!((mu - Vector2::from(truth.corners[2])).norm() < 1e-9);
    /// # Ok::<(), docam_scenes::SceneError>(())
    /// ```
    ///
    /// Errors: as [`SceneSpec::homography`]; [`SceneError::PageNotInView`] when a corner is not
    /// in front of the camera (a hand-edited spec).
    pub fn ground_truth(&self) -> Result<GroundTruth, SceneError> {
        let g = self.homography()?;
        let mut corners = [[0.0; 2]; 4];
        let mut pts = [nalgebra::Vector2::zeros(); 4];
        let camera = self.docam_camera()?;
        for ((c, p), rho) in corners.iter_mut().zip(&mut pts).zip(self.page_corners_m()) {
            if camera.depth(&Vector3::new(rho.x, rho.y, 0.0)) <= 0.0 {
                return Err(SceneError::PageNotInView);
            }
            *p = g.project(&rho).ok_or(SceneError::PageNotInView)?;
            *c = [p.x, p.y];
        }
        let (w, h) = self.page.kind.size_mm();
        let r = self.pose.rotation();
        let t = Vector3::from(self.pose.position_m);
        let q = r.inverse();
        let s = -(q * t);
        let centre = q * (Vector3::new(w / 2000.0, h / 2000.0, 0.0) - t);
        let e = EulerZyz::from_rotation(&q);
        let k = self.camera.intrinsics().matrix();
        let f35 = crate::exif::focal_35mm(self.camera.fx, self.width, self.height);
        Ok(GroundTruth {
            format: FORMAT.to_string(),
            file: None,
            image: ImageTruth {
                width: self.width,
                height: self.height,
            },
            corners,
            page: PageTruth {
                kind: self.page.kind.name().to_string(),
                width_mm: w,
                height_mm: h,
                aspect: h / w,
            },
            camera: CameraTruth {
                fx: self.camera.fx,
                fy: self.camera.fy,
                cx: self.camera.cx,
                cy: self.camera.cy,
                skew: self.camera.skew,
                k: rows(&k),
            },
            pose: PoseTruth {
                camera_rotation: rows(r.matrix()),
                camera_position_m: self.pose.position_m,
                plane_rotation: rows(q.matrix()),
                plane_origin_m: [s.x, s.y, s.z],
                plane_centre_m: [centre.x, centre.y, centre.z],
                plane_euler_zyz: [e.phi, e.theta, e.gamma],
                tilt_deg: self.pose.theta.to_degrees(),
            },
            homography: rows(g.matrix()),
            page_fraction: polygon_area(&pts) / (f64::from(self.width) * f64::from(self.height)),
            exif: ExifTruth {
                tags: self.exif,
                focal_35mm_exact: f35,
                focal_35mm_rule: FOCAL_35MM_RULE.to_string(),
            },
            text: self.page.text_lines().cloned().collect(),
            conditions: self
                .condition_tags()
                .iter()
                .map(|t| t.to_string())
                .collect(),
            corners_occluded: corners.map(|[x, y]| self.occluded_at(x, y, &g)),
            corners_out_of_frame: corners.map(|[x, y]| {
                let (w, h) = (f64::from(self.width), f64::from(self.height));
                !(x >= -0.5 && y >= -0.5 && x <= w - 0.5 && y <= h - 0.5)
            }),
            scene: self.clone(),
        })
    }
}

/// A 3×3 matrix from rows (as the ground truth stores K, R, Q and G).
///
/// ```
/// let m = docam_scenes::matrix_from_rows(&[[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]]);
/// assert_eq!(m[(0, 2)], 3.0);
/// ```
#[must_use]
pub fn matrix_from_rows(m: &[[f64; 3]; 3]) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| m[i][j])
}

/// Whether no flag is set (the JSON then leaves the field out).
fn no_corner(flags: &[bool; 4]) -> bool {
    !flags.iter().any(|&f| f)
}

impl SceneSpec {
    /// Tags naming what makes the scene hard, in a fixed order: the desk (`light_desk` for a
    /// desk whose mean luma is within 60 levels of the paper's, `wood_desk`, `cloth_desk`),
    /// `clutter`, `paper_scraps`, `occluded_corner`, `corner_out_of_frame`, `shadow`, `glare`,
    /// `strong_gradient` (over 25 %), `blur` (σ over 1 px), `heavy_jpeg` (quality under 60),
    /// `small_page` (under 25 % of the frame), `large_page` (over 70 %).
    ///
    /// Errors: as [`SceneSpec::homography`].
    ///
    /// ```
    /// use docam_scenes::{Category, GenerateOptions, SceneSpec};
    /// let options = GenerateOptions { size: Some((320, 240)), ..GenerateOptions::default() };
    /// let spec = SceneSpec::generate(Category::Shadow, 1, &options)?;
    /// assert!(spec.condition_tags().contains(&"shadow"));
    /// # Ok::<(), docam_scenes::SceneError>(())
    /// ```
    #[must_use]
    pub fn condition_tags(&self) -> Vec<&'static str> {
        use crate::hard::PropKind;
        let mut tags = Vec::new();
        let luma = |c: crate::Rgb8| crate::color::luma(c.0.map(f64::from));
        let desk = match self.background {
            crate::Background::Solid { color } | crate::Background::Mottled { color, .. } => {
                luma(color)
            }
            crate::Background::Wood { light, dark, .. } => (luma(light) + luma(dark)) / 2.0,
            crate::Background::Cloth { warp, weft, .. } => (luma(warp) + luma(weft)) / 2.0,
        };
        if luma(self.page.paper) - desk < 60.0 {
            tags.push("light_desk");
        }
        match self.background {
            crate::Background::Wood { .. } if !self.category.is_basic() => tags.push("wood_desk"),
            crate::Background::Cloth { .. } if !self.category.is_basic() => tags.push("cloth_desk"),
            _ => {}
        }
        let props = &self.conditions.props;
        if props
            .iter()
            .any(|p| !matches!(p.kind, PropKind::Scrap | PropKind::Occluder))
        {
            tags.push("clutter");
        }
        if props.iter().any(|p| p.kind == PropKind::Scrap) {
            tags.push("paper_scraps");
        }
        if let Ok(t) = self.ground_truth_corners() {
            if let Ok(g) = self.homography()
                && t.iter().any(|&[x, y]| self.occluded_at(x, y, &g))
            {
                tags.push("occluded_corner");
            }
            let (w, h) = (f64::from(self.width), f64::from(self.height));
            if t.iter()
                .any(|&[x, y]| !(x >= -0.5 && y >= -0.5 && x <= w - 0.5 && y <= h - 0.5))
            {
                tags.push("corner_out_of_frame");
            }
            let area = crate::scene::polygon_area(&t.map(|[x, y]| nalgebra::Vector2::new(x, y)));
            let share = area / (w * h);
            if share < 0.25 {
                tags.push("small_page");
            }
            if share > 0.7 {
                tags.push("large_page");
            }
        }
        if self.conditions.shadow.is_some() {
            tags.push("shadow");
        }
        if !self.conditions.glare.is_empty() {
            tags.push("glare");
        }
        let ph = &self.photometric;
        if ph.gradient > 0.25 {
            tags.push("strong_gradient");
        }
        if ph.blur_sigma_px > 1.0 {
            tags.push("blur");
        }
        if ph.jpeg_quality.is_some_and(|q| q < 60) {
            tags.push("heavy_jpeg");
        }
        tags
    }

    /// The page's corners in displayed pixels (TL, TR, BR, BL as printed).
    fn ground_truth_corners(&self) -> Result<[[f64; 2]; 4], SceneError> {
        let g = self.homography()?;
        let mut out = [[0.0; 2]; 4];
        for (o, rho) in out.iter_mut().zip(self.page_corners_m()) {
            let p = g.project(&rho).ok_or(SceneError::PageNotInView)?;
            *o = [p.x, p.y];
        }
        Ok(out)
    }

    /// Whether an object over the page covers the pixel (x, y).
    fn occluded_at(&self, x: f64, y: f64, g: &docam::camera::PlaneHomography) -> bool {
        let Some(rho) = g.project_inverse(&nalgebra::Vector2::new(x, y)) else {
            return false;
        };
        let (mx, my) = (rho.x * 1000.0, rho.y * 1000.0);
        self.conditions
            .props
            .iter()
            .any(|p| p.over_page && p.opacity >= 1.0 && p.shape.signed_distance(mx, my) < 0.0)
    }
}
