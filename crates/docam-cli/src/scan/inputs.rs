//! What `docam scan` reads besides the photos: corner files and camera files.

use std::collections::HashMap;
use std::path::Path;

use docam::camera::Intrinsics;
use nalgebra::{Matrix3, Vector2};
use serde::Deserialize;

/// The corners of each input of a batch (`--corners-from FILE`), by the input's path as given
/// on the command line or by its file name.
pub struct CornerTable(HashMap<String, [Vector2<f64>; 4]>);

impl CornerTable {
    /// Reads a JSON object `{ "path": [[x, y], [x, y], [x, y], [x, y]], ... }` or CSV lines
    /// `path,x1,y1,x2,y2,x3,y3,x4,y4` (a header line and `#` comments are skipped).
    pub fn read(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let what = |e: String| format!("{}: {e}", path.display());
        if text.trim_start().starts_with('{') {
            let raw: HashMap<String, [[f64; 2]; 4]> =
                serde_json::from_str(&text).map_err(|e| what(format!("not a JSON object of input → four [x, y] corners: {e}")))?;
            Ok(Self(raw.into_iter().map(|(k, c)| (k, c.map(|[x, y]| Vector2::new(x, y)))).collect()))
        } else {
            let mut table = HashMap::new();
            for (number, line) in text.lines().enumerate() {
                let line = line.trim();
                if line.is_empty() || line.starts_with('#') {
                    continue;
                }
                let fields: Vec<&str> = line.split(',').map(str::trim).collect();
                let values: Option<Vec<f64>> = fields.get(1..).map(|v| v.iter().filter_map(|s| s.parse().ok()).collect());
                match values {
                    Some(v) if fields.len() == 9 && v.len() == 8 => {
                        let corners = std::array::from_fn(|k| Vector2::new(v[2 * k], v[2 * k + 1]));
                        table.insert(fields[0].to_owned(), corners);
                    }
                    _ if number == 0 => {} // a header
                    _ => return Err(what(format!("line {}: expected path,x1,y1,x2,y2,x3,y3,x4,y4", number + 1))),
                }
            }
            Ok(Self(table))
        }
    }

    /// The corners of `input`, looked up by its path as given, then by its file name.
    pub fn get(&self, input: &str) -> Option<[Vector2<f64>; 4]> {
        self.0.get(input).copied().or_else(|| {
            let name = Path::new(input).file_name()?.to_str()?;
            self.0.get(name).copied()
        })
    }
}

/// A camera file as `docam scan --camera` reads it: JSON with the pixel intrinsics and the image
/// size they were calibrated at.
#[derive(Deserialize)]
struct CameraFile {
    /// K, row-major (pixels).
    camera_matrix: [[f64; 3]; 3],
    image_width: u32,
    image_height: u32,
}

/// A calibrated camera, and the image size it belongs to.
#[derive(Clone, Copy)]
pub struct CameraModel {
    k: Intrinsics,
    width: u32,
    height: u32,
}

impl CameraModel {
    /// Reads a JSON camera file `{"camera_matrix": [[fx, s, cx], [0, fy, cy], [0, 0, 1]],
    /// "image_width": W, "image_height": H}`.
    pub fn read(path: &Path) -> Result<Self, String> {
        let what = |e: String| format!("{}: {e}", path.display());
        let text = std::fs::read_to_string(path).map_err(|e| what(e.to_string()))?;
        let file: CameraFile = serde_json::from_str(&text).map_err(|e| what(format!("not a camera file: {e}")))?;
        let m = Matrix3::from_fn(|r, c| file.camera_matrix[r][c]);
        let k = Intrinsics::from_matrix(&m).map_err(|e| what(e.to_string()))?;
        if file.image_width == 0 || file.image_height == 0 {
            return Err(what("image_width and image_height must be positive".into()));
        }
        Ok(Self { k, width: file.image_width, height: file.image_height })
    }

    /// K for a photo of `width × height` pixels: the calibrated K, scaled when the photo is the
    /// calibrated size resized (same aspect within a pixel); any other size is an error.
    pub fn for_image(&self, width: u32, height: u32) -> Result<Intrinsics, String> {
        if (width, height) == (self.width, self.height) {
            return Ok(self.k);
        }
        let scale = f64::from(width) / f64::from(self.width);
        if (f64::from(self.height) * scale - f64::from(height)).abs() > 1.0 {
            return Err(format!(
                "the camera was calibrated for {}×{} images; this image is {width}×{height}",
                self.width, self.height
            ));
        }
        // pixel centres: u' + ½ = scale (u + ½)
        let shift = |c: f64| scale * (c + 0.5) - 0.5;
        let k = self.k;
        Ok(Intrinsics { fx: k.fx * scale, fy: k.fy * scale, skew: k.skew * scale, cx: shift(k.cx), cy: shift(k.cy) })
    }
}
