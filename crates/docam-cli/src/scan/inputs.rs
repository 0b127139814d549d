//! What `docam scan` reads besides the photos: corner files (camera files: [`crate::camera`]).

use std::collections::HashMap;
use std::path::Path;

use nalgebra::Vector2;

/// The corners of each input of a batch (`--corners-from FILE`), by the input's path as given
/// on the command line or by its file name.
pub struct CornerTable(HashMap<String, [Vector2<f64>; 4]>);

impl CornerTable {
    /// Reads a JSON object `{ "path": [[x, y], [x, y], [x, y], [x, y]], ... }` or CSV lines
    /// `path,x1,y1,x2,y2,x3,y3,x4,y4` (a header line and `#` comments are skipped).
    pub fn read(path: &Path) -> Result<Self, String> {
        let what = |e: String| format!("{}: {e}", path.display());
        let text = docam::io::read_text(path).map_err(|e| what(e.to_string()))?;
        Self::parse(&text).map_err(what)
    }

    /// The table of a corner file's text (see [`CornerTable::read`]).
    pub fn parse(text: &str) -> Result<Self, String> {
        if text.trim_start().starts_with('{') {
            let raw: HashMap<String, [[f64; 2]; 4]> = serde_json::from_str(text)
                .map_err(|e| format!("not a JSON object of input → four [x, y] corners: {e}"))?;
            Ok(Self(
                raw.into_iter()
                    .map(|(k, c)| (k, c.map(|[x, y]| Vector2::new(x, y))))
                    .collect(),
            ))
        } else {
            let mut table = HashMap::new();
            for (number, line) in text.lines().enumerate() {
                let line = line.trim();
                if line.is_empty() || line.starts_with('#') {
                    continue;
                }
                let fields: Vec<&str> = line.split(',').map(str::trim).collect();
                let values: Option<Vec<f64>> = fields
                    .get(1..)
                    .map(|v| v.iter().filter_map(|s| s.parse().ok()).collect());
                match values {
                    Some(v) if fields.len() == 9 && v.len() == 8 => {
                        let corners = std::array::from_fn(|k| Vector2::new(v[2 * k], v[2 * k + 1]));
                        table.insert(fields[0].to_owned(), corners);
                    }
                    _ if number == 0 => {} // a header
                    _ => {
                        return Err(format!(
                            "line {}: expected path,x1,y1,x2,y2,x3,y3,x4,y4",
                            number + 1
                        ));
                    }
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
