//! Checks of the input correspondences, shared by every estimator, and the small geometric
//! predicates they rest on.

use nalgebra::Vector2;

use super::{EstimateError, PointSet};

/// Relative tolerance of the degeneracy checks (dimensionless).
///
/// * Two points of a set are *repeated* when their distance is at most this times the diagonal of
///   the set's bounding box.
/// * Points are *collinear* when each lies within this times `|q − p|` of the line through two
///   of them, `p` and `q`, chosen far apart (for three points: the farthest pair).
pub const DEGENERACY_TOLERANCE: f64 = 1e-9;

/// The minimum number of correspondences of a homography (8 degrees of freedom, Eq. 124).
pub(crate) const MIN_POINTS: usize = 4;

/// Equal lengths, at least four correspondences, finite coordinates.
pub(crate) fn check_structure(
    src: &[Vector2<f64>],
    dst: &[Vector2<f64>],
) -> Result<(), EstimateError> {
    if src.len() != dst.len() {
        return Err(EstimateError::LengthMismatch {
            src: src.len(),
            dst: dst.len(),
        });
    }
    if src.len() < MIN_POINTS {
        return Err(EstimateError::TooFewPoints {
            needed: MIN_POINTS,
            got: src.len(),
        });
    }
    if let Some(index) = src
        .iter()
        .zip(dst)
        .position(|(s, d)| !(s.iter().all(|c| c.is_finite()) && d.iter().all(|c| c.is_finite())))
    {
        return Err(EstimateError::NonFinite { index });
    }
    Ok(())
}

/// Every check: [`check_structure`], no repeated point in either set, and four points in general
/// position in each set. Used by the direct estimators.
pub(crate) fn validate(src: &[Vector2<f64>], dst: &[Vector2<f64>]) -> Result<(), EstimateError> {
    check_structure(src, dst)?;
    check_repeated(src)?;
    check_repeated(dst)?;
    check_general_position(src, PointSet::Src)?;
    check_general_position(dst, PointSet::Dst)
}

/// The checks of the robust estimators: as [`validate`], but with more than four points repeated
/// points are allowed (a sample containing them is degenerate and skipped; with real matches a
/// point matched twice is an outlier, not an error).
pub(crate) fn validate_robust(
    src: &[Vector2<f64>],
    dst: &[Vector2<f64>],
) -> Result<(), EstimateError> {
    check_structure(src, dst)?;
    if src.len() == MIN_POINTS {
        return validate(src, dst);
    }
    check_general_position(src, PointSet::Src)?;
    check_general_position(dst, PointSet::Dst)
}

/// The diagonal of the bounding box of `points` (0 for fewer than two distinct points).
pub(crate) fn extent(points: &[Vector2<f64>]) -> f64 {
    let mut lo = Vector2::repeat(f64::INFINITY);
    let mut hi = Vector2::repeat(f64::NEG_INFINITY);
    for p in points {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    if points.is_empty() {
        0.0
    } else {
        (hi - lo).norm()
    }
}

/// `Err(RepeatedPoint)` naming the smallest index pair of coinciding points, if any. A sweep over
/// the points sorted by x: O(n log n) for points in general position.
fn check_repeated(points: &[Vector2<f64>]) -> Result<(), EstimateError> {
    let tol = DEGENERACY_TOLERANCE * extent(points);
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&i, &j| points[i].x.total_cmp(&points[j].x));
    let mut found: Option<(usize, usize)> = None;
    for (k, &i) in order.iter().enumerate() {
        for &j in &order[k + 1..] {
            if points[j].x - points[i].x > tol {
                break;
            }
            if (points[j] - points[i]).norm() <= tol {
                let pair = (i.min(j), i.max(j));
                found = Some(found.map_or(pair, |f| f.min(pair)));
            }
        }
    }
    match found {
        Some((first, second)) => Err(EstimateError::RepeatedPoint { first, second }),
        None => Ok(()),
    }
}

/// `Err(Collinear)` when all points of the set, or all but one, lie on a line: then no four of
/// them are in general position and the homography is not determined. With four points this is
/// exactly "three of the four are collinear".
fn check_general_position(points: &[Vector2<f64>], set: PointSet) -> Result<(), EstimateError> {
    match collinear_subset(points) {
        Some(indices) => Err(EstimateError::Collinear { set, indices }),
        None => Ok(()),
    }
}

/// The indices of `n` or `n − 1` collinear points of `points`, if there are that many.
///
/// If at least `n − 1` points lie on a line ℓ, then ℓ passes through two far-apart points found
/// without knowing ℓ: with `a` the point farthest from the centroid and `b` the point farthest
/// from `a`, either both are on ℓ, or the one point off ℓ is `a` or `b`; so the candidates are the
/// lines through (a, b), and through the same construction with `a`, resp. `b`, left out. O(n).
fn collinear_subset(points: &[Vector2<f64>]) -> Option<Vec<usize>> {
    let n = points.len();
    if n < 3 {
        return None;
    }
    let centroid = points.iter().sum::<Vector2<f64>>() / n as f64;
    let farthest = |from: &Vector2<f64>, skip: Option<usize>| -> Option<usize> {
        (0..n).filter(|&i| Some(i) != skip).max_by(|&i, &j| {
            (points[i] - from)
                .norm_squared()
                .total_cmp(&(points[j] - from).norm_squared())
        })
    };
    let pair_without = |skip: Option<usize>| -> Option<(usize, usize)> {
        let a = farthest(&centroid, skip)?;
        let b = farthest(&points[a], skip)?;
        Some((a, b))
    };
    let (a, b) = pair_without(None)?;
    for (p, q) in [Some((a, b)), pair_without(Some(a)), pair_without(Some(b))]
        .into_iter()
        .flatten()
    {
        let on: Vec<usize> = (0..n)
            .filter(|&i| near_line(&points[p], &points[q], &points[i]))
            .collect();
        if on.len() + 1 >= n {
            return Some(on);
        }
    }
    None
}

/// `r` lies within [`DEGENERACY_TOLERANCE`] · |q − p| of the line through `p` and `q` (always
/// true when `p = q`: no line is defined and any point counts as on it).
fn near_line(p: &Vector2<f64>, q: &Vector2<f64>, r: &Vector2<f64>) -> bool {
    let d = q - p;
    let e = r - p;
    (d.x * e.y - d.y * e.x).abs() <= DEGENERACY_TOLERANCE * d.norm_squared()
}

/// Three points are collinear (or two of them coincide), judged against the line through the
/// farthest pair.
pub(crate) fn collinear3(a: &Vector2<f64>, b: &Vector2<f64>, c: &Vector2<f64>) -> bool {
    let (ab, ac, bc) = (
        (b - a).norm_squared(),
        (c - a).norm_squared(),
        (c - b).norm_squared(),
    );
    if ab >= ac && ab >= bc {
        near_line(a, b, c)
    } else if ac >= bc {
        near_line(a, c, b)
    } else {
        near_line(b, c, a)
    }
}

/// Four points with no three collinear (and none repeated).
pub(crate) fn general_position4(p: &[Vector2<f64>; 4]) -> bool {
    !(collinear3(&p[0], &p[1], &p[2])
        || collinear3(&p[0], &p[1], &p[3])
        || collinear3(&p[0], &p[2], &p[3])
        || collinear3(&p[1], &p[2], &p[3]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> Vector2<f64> {
        Vector2::new(x, y)
    }

    #[test]
    fn collinear_subset_finds_all_but_one_whichever_point_is_off() {
        let line: Vec<Vector2<f64>> = (0..6)
            .map(|k| v(k as f64 * 10.0, 5.0 + k as f64 * 3.0))
            .collect();
        for off in 0..=line.len() {
            let mut pts = line.clone();
            // an off-line point far away, in the middle, or close: each position in the list
            pts.insert(off, v(25.0, -400.0));
            let on = collinear_subset(&pts).expect("n - 1 points are collinear");
            assert_eq!(on.len(), line.len());
            assert!(!on.contains(&off));
        }
    }

    #[test]
    fn collinear_subset_is_none_with_two_points_off_the_line() {
        let mut pts: Vec<Vector2<f64>> = (0..6).map(|k| v(k as f64, 2.0 * k as f64)).collect();
        pts.push(v(0.0, 7.0));
        pts.push(v(5.0, -3.0));
        assert_eq!(collinear_subset(&pts), None);
    }

    #[test]
    fn collinearity_tolerance_is_relative_to_the_size_of_the_points() {
        for scale in [1e-6, 1.0, 1e6] {
            let (a, b) = (v(0.0, 0.0), v(scale, 0.0));
            assert!(collinear3(
                &a,
                &b,
                &v(0.5 * scale, 0.1 * DEGENERACY_TOLERANCE * scale)
            ));
            assert!(!collinear3(
                &a,
                &b,
                &v(0.5 * scale, 10.0 * DEGENERACY_TOLERANCE * scale)
            ));
        }
    }

    #[test]
    fn repeated_point_reports_the_smallest_pair() {
        let pts = [
            v(0.0, 0.0),
            v(3.0, 1.0),
            v(1.0, 1.0),
            v(3.0, 1.0),
            v(1.0, 1.0),
        ];
        assert_eq!(
            check_repeated(&pts),
            Err(EstimateError::RepeatedPoint {
                first: 1,
                second: 3
            })
        );
    }
}
