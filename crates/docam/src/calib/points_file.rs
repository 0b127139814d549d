//! A plain corner file: the board and image points of every view, in CSV or JSON.
//!
//! CSV: a header line `view,board_x,board_y,image_x,image_y`, then one point a line. `view` is any
//! label without commas (e.g. the image's file name or a number); the views are taken in the order
//! their labels first appear, and a view's points in the order of their lines. `board_x`,
//! `board_y` are the point on the board (plane Z = 0, any length unit), `image_x`, `image_y` its
//! pixel. Blank lines and lines starting with `#` are ignored; fields may be padded with spaces.
//!
//! ```text
//! view,board_x,board_y,image_x,image_y
//! left00.jpg,0,0,312.25,201.5
//! left00.jpg,0.025,0,340.75,202.0
//! ```
//!
//! JSON: an array with one object per view, each with `board` and `image`, arrays of `[x, y]`
//! pairs of the same length (other keys are ignored):
//!
//! ```text
//! [{"board": [[0, 0], [0.025, 0], ...], "image": [[312.25, 201.5], [340.75, 202.0], ...]}, ...]
//! ```
//!
//! [`read_views`] tells the two apart by the first character that is not white space (`[` is
//! JSON); [`to_csv`] writes the CSV form.

use nalgebra::Vector2;

use super::{CalibError, PlanarView};

/// The CSV header.
pub const CSV_HEADER: &str = "view,board_x,board_y,image_x,image_y";

/// The views of a corner file, CSV or JSON (module docs).
///
/// # Errors
/// [`CalibError::Parse`] naming the line (CSV) or the view (JSON, line 0) at fault: a missing or
/// wrong header, a wrong field count, a field that is not a finite number, malformed JSON, a view
/// whose `board` and `image` differ in length.
///
/// ```
/// let text = "view,board_x,board_y,image_x,image_y\na,0,0,10,20\na,1,0,30,21\nb,0,0,11,19\n";
/// let views = docam::calib::points_file::read_views(text)?;
/// assert_eq!((views.len(), views[0].board.len(), views[1].image[0].y), (2, 2, 19.0));
/// let json = r#"[{"board": [[0, 0], [1, 0]], "image": [[10, 20], [30, 21]]}]"#;
/// assert_eq!(docam::calib::points_file::read_views(json)?[0].image[1].x, 30.0);
/// # Ok::<(), docam::calib::CalibError>(())
/// ```
pub fn read_views(text: &str) -> Result<Vec<PlanarView>, CalibError> {
    if text.trim_start().starts_with('[') {
        read_json(text)
    } else {
        read_csv(text)
    }
}

fn parse_error(line: usize, message: impl Into<String>) -> CalibError {
    CalibError::Parse {
        line,
        message: message.into(),
    }
}

fn read_csv(text: &str) -> Result<Vec<PlanarView>, CalibError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let Some((header_line, header)) = lines.next() else {
        return Err(parse_error(0, "the corner file is empty"));
    };
    let fields: Vec<String> = header
        .split(',')
        .map(|f| f.trim().to_ascii_lowercase())
        .collect();
    if fields.join(",") != CSV_HEADER {
        return Err(parse_error(
            header_line,
            format!("expected the header `{CSV_HEADER}`, got `{header}`"),
        ));
    }
    let mut labels: Vec<String> = Vec::new();
    let mut views: Vec<PlanarView> = Vec::new();
    for (line, row) in lines {
        let fields: Vec<&str> = row.split(',').map(str::trim).collect();
        if fields.len() != 5 {
            return Err(parse_error(
                line,
                format!("expected 5 fields, got {}", fields.len()),
            ));
        }
        let mut numbers = [0.0; 4];
        for (value, field) in numbers.iter_mut().zip(&fields[1..]) {
            *value = field
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| parse_error(line, format!("`{field}` is not a finite number")))?;
        }
        let index = match labels.iter().position(|l| l == fields[0]) {
            Some(i) => i,
            None => {
                labels.push(fields[0].to_string());
                views.push(PlanarView::default());
                views.len() - 1
            }
        };
        let view = &mut views[index];
        view.board.push(Vector2::new(numbers[0], numbers[1]));
        view.image.push(Vector2::new(numbers[2], numbers[3]));
    }
    Ok(views)
}

fn read_json(text: &str) -> Result<Vec<PlanarView>, CalibError> {
    let value: serde_json::Value = serde_json::from_str(text)
        .map_err(|e| parse_error(e.line(), format!("malformed JSON: {e}")))?;
    let array = value
        .as_array()
        .ok_or_else(|| parse_error(0, "expected an array of views"))?;
    array
        .iter()
        .enumerate()
        .map(|(v, object)| {
            let points = |key: &str| -> Result<Vec<Vector2<f64>>, CalibError> {
                let list = object
                    .get(key)
                    .and_then(serde_json::Value::as_array)
                    .ok_or_else(|| {
                        parse_error(0, format!("view {v}: `{key}` must be an array of [x, y]"))
                    })?;
                list.iter()
                    .enumerate()
                    .map(|(k, p)| {
                        let pair = p.as_array().filter(|a| a.len() == 2);
                        let xy = pair.and_then(|a| Some((a[0].as_f64()?, a[1].as_f64()?)));
                        xy.filter(|(x, y)| x.is_finite() && y.is_finite())
                            .map(|(x, y)| Vector2::new(x, y))
                            .ok_or_else(|| {
                                parse_error(
                                    0,
                                    format!("view {v}: `{key}` point {k} is not a pair of numbers"),
                                )
                            })
                    })
                    .collect()
            };
            let (board, image) = (points("board")?, points("image")?);
            if board.len() != image.len() {
                return Err(parse_error(
                    0,
                    format!(
                        "view {v}: {} board points but {} image points",
                        board.len(),
                        image.len()
                    ),
                ));
            }
            Ok(PlanarView { board, image })
        })
        .collect()
}

/// The views as CSV (module docs), labelled 0, 1, … in order; numbers are written so that they
/// read back exactly.
///
/// ```
/// use docam::calib::{points_file, PlanarView};
/// use nalgebra::Vector2;
/// let views = vec![PlanarView { board: vec![Vector2::new(0.1, 0.0)], image: vec![Vector2::new(1.0 / 3.0, 2.5)] }];
/// assert_eq!(points_file::read_views(&points_file::to_csv(&views))?, views);
/// # Ok::<(), docam::calib::CalibError>(())
/// ```
#[must_use]
pub fn to_csv(views: &[PlanarView]) -> String {
    let mut out = format!("{CSV_HEADER}\n");
    for (v, view) in views.iter().enumerate() {
        for (b, i) in view.board.iter().zip(&view.image) {
            out.push_str(&format!("{v},{:?},{:?},{:?},{:?}\n", b.x, b.y, i.x, i.y));
        }
    }
    out
}
