//! Parsing of point lists given on the command line: `"x,y x,y ..."`.

use nalgebra::Vector2;

/// Parses `"x,y x,y ..."` (points separated by whitespace or `;`, coordinates by a comma) into
/// points. The error names the offending point by its position, numbered from 0 as in the
/// library's messages.
pub fn parse_points(text: &str) -> Result<Vec<Vector2<f64>>, String> {
    text.split(|c: char| c.is_whitespace() || c == ';')
        .filter(|s| !s.is_empty())
        .enumerate()
        .map(|(i, item)| {
            parse_point(item).ok_or_else(|| {
                format!("point {i} (numbered from 0) '{item}' is not of the form x,y")
            })
        })
        .collect()
}

fn parse_point(item: &str) -> Option<Vector2<f64>> {
    let (x, y) = item.split_once(',')?;
    let p = Vector2::new(x.trim().parse::<f64>().ok()?, y.trim().parse::<f64>().ok()?);
    (p.x.is_finite() && p.y.is_finite()).then_some(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_space_and_semicolon_separated_points() {
        let pts = parse_points(" 1,2  -3.5,4e1;5,6 ").unwrap();
        assert_eq!(
            pts,
            vec![
                Vector2::new(1.0, 2.0),
                Vector2::new(-3.5, 40.0),
                Vector2::new(5.0, 6.0)
            ]
        );
    }

    #[test]
    fn names_the_bad_point() {
        assert_eq!(
            parse_points("1,2 3;4").unwrap_err(),
            "point 1 (numbered from 0) '3' is not of the form x,y"
        );
        assert_eq!(
            parse_points("1,2 x,4").unwrap_err(),
            "point 1 (numbered from 0) 'x,4' is not of the form x,y"
        );
        assert!(parse_points("1,2 nan,4").is_err());
        assert!(parse_points("1,2,3").is_err());
    }
}
