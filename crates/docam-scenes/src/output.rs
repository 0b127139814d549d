//! Writing scenes: the image as PNG and the ground truth as JSON beside it.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use docam::image::{Image, PixelFormat};

use crate::truth::FileTruth;
use crate::{GroundTruth, SceneError, SceneSpec};

/// What can go wrong when writing a scene.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    /// The scene could not be rendered.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// A file could not be written.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The PNG encoder failed.
    #[error("PNG encoding failed: {0}")]
    Png(#[from] png::EncodingError),
    /// The ground truth could not be serialized.
    #[error("JSON encoding failed: {0}")]
    Json(#[from] serde_json::Error),
}

/// How hard the PNG encoder works: either way the pixels are the same and equal images give
/// equal bytes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PngCompression {
    /// Quick to write (batches of large scenes).
    Fast,
    /// Small files (committed samples).
    Small,
}

/// The image as a PNG file's bytes (8-bit gray, RGB or RGBA).
///
/// ```
/// use docam::image::{Image, PixelFormat};
/// use docam_scenes::{PngCompression, encode_png};
/// let img = Image::filled(4, 3, PixelFormat::Rgb, &[10, 20, 30])?;
/// let png = encode_png(&img, PngCompression::Fast)?;
/// assert_eq!(&png[1..4], b"PNG");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// Errors: [`WriteError::Png`] from the encoder.
pub fn encode_png(image: &Image, compression: PngCompression) -> Result<Vec<u8>, WriteError> {
    let mut bytes = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut bytes, image.width(), image.height());
        enc.set_color(match image.format() {
            PixelFormat::Gray => png::ColorType::Grayscale,
            PixelFormat::Rgb => png::ColorType::Rgb,
            PixelFormat::Rgba => png::ColorType::Rgba,
        });
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(match compression {
            PngCompression::Fast => png::Compression::Fast,
            PngCompression::Small => png::Compression::High,
        });
        let mut writer = enc.write_header()?;
        writer.write_image_data(image.data())?;
        writer.finish()?;
    }
    Ok(bytes)
}

fn write_file(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    let io = |source| WriteError::Io {
        path: path.to_path_buf(),
        source,
    };
    let mut f = fs::File::create(path).map_err(io)?;
    f.write_all(bytes).map_err(io)?;
    f.sync_all().map_err(io)
}

/// The ground truth as pretty-printed JSON with a final newline.
///
/// Errors: [`WriteError::Json`].
pub fn truth_json(truth: &GroundTruth) -> Result<String, WriteError> {
    let mut s = serde_json::to_string_pretty(truth)?;
    s.push('\n');
    Ok(s)
}

/// Writes `image`, the rendering of `spec` ([`SceneSpec::render`]), as `DIR/STEM.png` and the
/// ground truth as `DIR/STEM.json` (with its `file` filled in). Returns the ground truth and the
/// PNG's size in bytes.
///
/// ```
/// use docam_scenes::{Category, GenerateOptions, PngCompression, SceneSpec, write_scene};
/// let options = GenerateOptions { size: Some((160, 120)), ..GenerateOptions::default() };
/// let spec = SceneSpec::generate(Category::Card, 2, &options)?;
/// let dir = std::env::temp_dir();
/// let (truth, bytes) = write_scene(&spec, &spec.render()?, &dir, "doc-card", PngCompression::Fast)?;
/// assert!(dir.join("doc-card.json").exists() && bytes > 0);
/// assert_eq!(truth.file.unwrap().name, "doc-card.png");
/// # std::fs::remove_file(dir.join("doc-card.json"))?;
/// # std::fs::remove_file(dir.join("doc-card.png"))?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// Errors: [`WriteError::Scene`] when the spec has no ground truth, [`WriteError::Io`] when a file
/// cannot be written, and the encoders' errors.
pub fn write_scene(
    spec: &SceneSpec,
    image: &Image,
    dir: &Path,
    stem: &str,
    compression: PngCompression,
) -> Result<(GroundTruth, usize), WriteError> {
    let png = encode_png(image, compression)?;
    let mut truth = spec.ground_truth()?;
    let name = format!("{stem}.png");
    truth.file = Some(FileTruth {
        name: name.clone(),
        format: "png".to_string(),
        displayed_pixels: true,
    });
    write_file(&dir.join(&name), &png)?;
    write_file(
        &dir.join(format!("{stem}.json")),
        truth_json(&truth)?.as_bytes(),
    )?;
    Ok((truth, png.len()))
}
