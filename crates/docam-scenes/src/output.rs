//! Writing scenes through `docam::io`: the photo (JPEG with its EXIF block when the scene has a
//! JPEG quality, else PNG) and the ground truth as JSON beside it.
//!
//! A JPEG holds what a camera would store: the pixels turned back by the scene's EXIF orientation
//! ([`crate::exif::stored_image`]) and the tags of [`crate::exif::tiff_block`], so a reader that
//! applies the orientation (as `docam::io::read_image` does) sees the displayed image the ground
//! truth describes. A PNG holds the displayed pixels and no EXIF.

use std::path::Path;

use docam::image::Image;
use docam::io::{IoError, JpegOptions, PngCompression, PngOptions, encode_jpeg, encode_png};

use crate::exif::{stored_image, tiff_block};
use crate::truth::FileTruth;
use crate::{GroundTruth, Orientation, SceneError, SceneSpec};

/// What can go wrong when writing a scene.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    /// The scene has no ground truth, or its pixels could not be turned for storage.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// Encoding or writing a file failed.
    #[error(transparent)]
    Io(#[from] IoError),
    /// The ground truth could not be serialized.
    #[error("JSON encoding failed: {0}")]
    Json(#[from] serde_json::Error),
}

/// The photo file of a scene: its bytes and what they are.
#[derive(Debug, Clone, PartialEq)]
pub struct EncodedScene {
    /// The file's bytes.
    pub bytes: Vec<u8>,
    /// The file's description for the ground truth (its `name` is `STEM.png` or `STEM.jpg`).
    pub file: FileTruth,
}

/// Encodes `image`, the rendering of `spec` ([`SceneSpec::render`]), as the scene's photo file
/// named `STEM.jpg` or `STEM.png` (see the module docs). `png` sets the PNG encoder's effort.
///
/// ```
/// use docam_scenes::{Category, GenerateOptions, SceneSpec, encode_scene};
/// use docam::io::{PngCompression, ReadOptions, decode_image};
/// let options = GenerateOptions { size: Some((160, 120)), jpeg: false, ..GenerateOptions::default() };
/// let spec = SceneSpec::generate(Category::Card, 2, &options)?;
/// let image = spec.render()?;
/// let encoded = encode_scene(&spec, &image, "card", PngCompression::Fast)?;
/// assert_eq!((encoded.file.name.as_str(), encoded.file.format.as_str()), ("card.png", "png"));
/// assert_eq!(decode_image(&encoded.bytes, &ReadOptions::default())?.image, image);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// Errors: [`WriteError::Io`] from the encoders (e.g. an EXIF block too large, which these tags
/// never make), [`WriteError::Scene`] when the pixels cannot be turned.
pub fn encode_scene(
    spec: &SceneSpec,
    image: &Image,
    stem: &str,
    png: PngCompression,
) -> Result<EncodedScene, WriteError> {
    match spec.photometric.jpeg_quality {
        Some(quality) => {
            let orientation = spec.exif.orientation.unwrap_or(Orientation::Normal);
            let stored = match orientation {
                Orientation::Normal => None,
                o => Some(stored_image(image, o)?),
            };
            let exif = tiff_block(&spec.exif);
            let file = FileTruth {
                name: format!("{stem}.jpg"),
                format: "jpeg".to_string(),
                exif: exif.is_some(),
                displayed_pixels: stored.is_none(),
            };
            let options = JpegOptions {
                quality,
                exif,
                ..JpegOptions::default()
            };
            let bytes = encode_jpeg(stored.as_ref().unwrap_or(image), &options)?;
            Ok(EncodedScene { bytes, file })
        }
        None => {
            let options = PngOptions {
                compression: png,
                dpi: None,
            };
            Ok(EncodedScene {
                bytes: encode_png(image, &options)?,
                file: FileTruth {
                    name: format!("{stem}.png"),
                    format: "png".to_string(),
                    exif: false,
                    displayed_pixels: true,
                },
            })
        }
    }
}

/// The ground truth as pretty-printed JSON with a final newline.
///
/// Errors: [`WriteError::Json`].
pub fn truth_json(truth: &GroundTruth) -> Result<String, WriteError> {
    let mut s = serde_json::to_string_pretty(truth)?;
    s.push('\n');
    Ok(s)
}

/// Writes the photo of `image`, the rendering of `spec`, as `DIR/STEM.jpg` or `DIR/STEM.png`
/// ([`encode_scene`]) and the ground truth as `DIR/STEM.json` (with its `file` filled in), each
/// atomically (`docam::io::write_atomic`). Returns the ground truth and the photo's size in bytes.
///
/// ```
/// use docam_scenes::{Category, GenerateOptions, SceneSpec, write_scene};
/// use docam::io::PngCompression;
/// let options = GenerateOptions { size: Some((160, 120)), ..GenerateOptions::default() };
/// let spec = SceneSpec::generate(Category::Card, 2, &options)?;
/// let dir = std::env::temp_dir();
/// let (truth, bytes) = write_scene(&spec, &spec.render()?, &dir, "doc-card", PngCompression::Fast)?;
/// let file = truth.file.unwrap();
/// assert!(dir.join(&file.name).exists() && dir.join("doc-card.json").exists() && bytes > 0);
/// # std::fs::remove_file(dir.join("doc-card.json"))?;
/// # std::fs::remove_file(dir.join(&file.name))?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// Errors: [`WriteError::Scene`] when the spec has no ground truth, [`WriteError::Io`] when a file
/// cannot be encoded or written, [`WriteError::Json`].
pub fn write_scene(
    spec: &SceneSpec,
    image: &Image,
    dir: &Path,
    stem: &str,
    png: PngCompression,
) -> Result<(GroundTruth, usize), WriteError> {
    let encoded = encode_scene(spec, image, stem, png)?;
    let mut truth = spec.ground_truth()?;
    docam::io::write_atomic(dir.join(&encoded.file.name), &encoded.bytes)?;
    truth.file = Some(encoded.file);
    docam::io::write_atomic(
        dir.join(format!("{stem}.json")),
        truth_json(&truth)?.as_bytes(),
    )?;
    Ok((truth, encoded.bytes.len()))
}
