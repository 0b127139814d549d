//! Synthetic photos of printed pages with exact ground truth, for docam's tests and benchmarks.
//!
//! A scene is a page of known size and print (A4, Letter, Legal, A5, a receipt or an ID-1 card,
//! with text in the project's own [`font`]) lying on a desk, photographed by a pinhole camera
//! with known K at a random pose (tilt up to 60°, any in-plane rotation, the page filling
//! 15–95% of the frame, every corner in view). The hard [`Category`]s add what makes page
//! detection hard ([`hard`]: light desks, wood, cloth, clutter and paper scraps, a shadow, glare,
//! strong light gradients, blur, heavy JPEG, an occluded corner or one out of frame, small and
//! large pages). [`SceneSpec::generate`] draws every parameter from a
//! seed; [`SceneSpec::render`] makes the image (supersampled, so edges and print are
//! antialiased; lit by a gradient, vignetted, blurred, with sensor noise); and
//! [`SceneSpec::ground_truth`] gives the exact corners in displayed pixels, K, the page's aspect,
//! the pose and the printed text. The geometry is `docam::camera`'s: G = K R^T Π̄ (Eq. 86–87) maps
//! the page to the image, and the renderer samples through P_{G^-1} (Eq. 89). [`write_scene`]
//! saves the photo through `docam::io` — as JPEG with the EXIF a phone writes (orientation, focal
//! length; [`exif`]) for most scenes, else PNG — with the ground truth as JSON beside it.
//!
//! ```
//! use docam_scenes::{Category, GenerateOptions, SceneSpec};
//! let options = GenerateOptions { size: Some((160, 120)), ..GenerateOptions::default() };
//! let spec = SceneSpec::generate(Category::Card, 3, &options)?;
//! let image = spec.render()?;
//! assert_eq!((image.width(), image.height()), (spec.width, spec.height));
//! let truth = spec.ground_truth()?;
//! assert!((truth.page.aspect - 53.98 / 85.6).abs() < 1e-12);
//! # Ok::<(), docam_scenes::SceneError>(())
//! ```
#![deny(missing_docs)]

mod background;
pub mod board;
mod color;
mod content;
pub mod exif;
mod flat;
pub mod font;
pub mod hard;
mod output;
mod page;
mod random;
mod render;
mod scene;
mod truth;

pub use background::Background;
pub use color::Rgb8;
pub use exif::{Exif, Orientation, SensorFocal};
pub use flat::{FlatOptions, render_flat};
pub use hard::{Conditions, Glare, Prop, PropKind, Shadow, Shape, Stripes};
pub use output::{EncodedScene, WriteError, encode_scene, truth_json, write_scene};
pub use page::{Block, BlockRole, Mark, Page, PageKind, TextLine, TextRole};
pub use render::{MAX_PIXELS, MAX_SAMPLES};
pub use scene::{Category, GenerateOptions, Photometric, Pinhole, Pose, RenderOptions, SceneSpec};
pub use truth::{
    CameraTruth, ExifTruth, FORMAT, FileTruth, GroundTruth, ImageTruth, PageTruth, PoseTruth,
    matrix_from_rows,
};

use docam::camera::CameraError;
use docam::image::{Image, ImageError};

/// What can go wrong when generating or rendering a scene.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SceneError {
    /// Generation options or render parameters out of their ranges.
    #[error("invalid options: {0}")]
    InvalidOptions(&'static str),
    /// A page with an impossible size or mark.
    #[error("invalid page: {0}")]
    InvalidPage(&'static str),
    /// Text with a character the font has no glyph for.
    #[error("the font has no glyph for {0:?}")]
    UnsupportedChar(char),
    /// No pose within the options puts the whole page in the image.
    #[error("no camera pose within the options shows the whole page (after {attempts} tries)")]
    NoPlacement {
        /// Rotations drawn.
        attempts: usize,
    },
    /// A page corner is not in front of the camera.
    #[error("a page corner is not in front of the camera")]
    PageNotInView,
    /// An EXIF orientation other than 1, 3, 6 or 8.
    #[error("unsupported EXIF orientation {0} (expected 1, 3, 6 or 8)")]
    UnsupportedOrientation(u16),
    /// The camera model refused K or the pose.
    #[error("camera: {0}")]
    Camera(#[from] CameraError),
    /// The image could not be made.
    #[error("image: {0}")]
    Image(#[from] ImageError),
}

impl SceneSpec {
    /// The displayed image of the scene, 8-bit RGB, the same bytes on every call.
    ///
    /// ```
    /// use docam_scenes::{Category, GenerateOptions, SceneSpec};
    /// let options = GenerateOptions { size: Some((320, 240)), ..GenerateOptions::default() };
    /// let spec = SceneSpec::generate(Category::Receipt, 4, &options)?;
    /// let image = spec.render()?;
    /// assert_eq!(image, spec.render()?);
    /// // The page's centre is bright paper.
    /// let c = spec.ground_truth()?.corners;
    /// let (x, y) = ((c[0][0] + c[2][0]) / 2.0, (c[0][1] + c[2][1]) / 2.0);
    /// assert!(image.pixel(x as u32, y as u32).unwrap()[1] > 120);
    /// # Ok::<(), docam_scenes::SceneError>(())
    /// ```
    ///
    /// Errors: [`SceneError::InvalidOptions`] for sampling outside 1..=[`MAX_SAMPLES`], an image
    /// over [`MAX_PIXELS`], or non-finite or negative photometric parameters; the errors of [`SceneSpec::ground_truth`];
    /// [`SceneError::Image`] for an impossible size; [`SceneError::UnsupportedChar`] and
    /// [`SceneError::InvalidPage`] for bad print.
    pub fn render(&self) -> Result<Image, SceneError> {
        render::render(self)
    }
}
