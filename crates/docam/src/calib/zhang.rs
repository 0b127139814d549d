//! Zhang's data files (Microsoft Research's calibration example; see data/zhang/SOURCE.md):
//! `Model.txt`, the model plane's points (inches, Z = 0), and `data1.txt` … `data5.txt`, the
//! image points of each view (pixels), in the same order. Both are whitespace-separated numbers,
//! read as consecutive (x, y) pairs (Zhang writes one square's four corners, 8 numbers, a line).

use nalgebra::Vector2;

use super::{CalibError, PlanarView};

/// Reads whitespace-separated numbers as (x, y) pairs.
fn read_pairs(text: &str) -> Result<Vec<Vector2<f64>>, CalibError> {
    let mut numbers = Vec::new();
    for (l, line) in text.lines().enumerate() {
        for token in line.split_whitespace() {
            let value: f64 = token.parse().map_err(|_| CalibError::Parse {
                line: l + 1,
                message: format!("`{token}` is not a number"),
            })?;
            if !value.is_finite() {
                return Err(CalibError::Parse {
                    line: l + 1,
                    message: format!("`{token}` is not finite"),
                });
            }
            numbers.push(value);
        }
    }
    if numbers.len() % 2 != 0 {
        return Err(CalibError::Parse {
            line: 0,
            message: format!(
                "{} numbers: coordinates come in (x, y) pairs",
                numbers.len()
            ),
        });
    }
    Ok(numbers
        .chunks_exact(2)
        .map(|p| Vector2::new(p[0], p[1]))
        .collect())
}

/// The model plane's points of `Model.txt` (Zhang's inches, on Z = 0).
///
/// # Errors
/// [`CalibError::Parse`] for a token that is not a finite number or an odd count of numbers.
///
/// ```
/// let model = docam::calib::zhang::read_model("0 -0.5 0.5 -0.5 0.5 0 0 0\n")?;
/// assert_eq!(model.len(), 4);
/// assert_eq!(model[1], nalgebra::Vector2::new(0.5, -0.5));
/// # Ok::<(), docam::calib::CalibError>(())
/// ```
pub fn read_model(text: &str) -> Result<Vec<Vector2<f64>>, CalibError> {
    read_pairs(text)
}

/// The image points of one `dataN.txt` (pixels), in the order of the model's points.
///
/// # Errors
/// As [`read_model`].
pub fn read_data(text: &str) -> Result<Vec<Vector2<f64>>, CalibError> {
    read_pairs(text)
}

/// The views of Zhang's example: the model's text and each view's data text.
///
/// # Errors
/// As [`read_model`]; [`CalibError::LengthMismatch`] when a view's point count differs from the
/// model's.
pub fn read_views(model: &str, data: &[&str]) -> Result<Vec<PlanarView>, CalibError> {
    let board = read_model(model)?;
    data.iter()
        .enumerate()
        .map(|(v, text)| {
            let image = read_data(text)?;
            if image.len() != board.len() {
                return Err(CalibError::LengthMismatch {
                    view: v,
                    board: board.len(),
                    image: image.len(),
                });
            }
            Ok(PlanarView {
                board: board.clone(),
                image,
            })
        })
        .collect()
}
