//! Straight lines through edge points: a Hough transform in (θ, ρ) in which each point votes
//! only near its own normal direction (O'Gorman & Clowes, "Finding picture edges through
//! collinearity of feature points", IEEE Trans. Computers C-25(4), 1976), then a total
//! least-squares refit of each peak to the points near it.

use nalgebra::Vector2;

use super::edges::EdgePoint;
use super::geometry::Line;

/// Angular resolution of the accumulator: bins over [0, π).
const THETA_BINS: usize = 360;
/// Each point votes in the bins within this many of its own normal angle (±6°: wide enough for
/// the gradient directions along an aliased staircase edge).
const VOTE_SPREAD: isize = 12;
/// Refit: points within this distance of the line (working pixels)…
const FIT_DISTANCE: f64 = 1.5;
/// …whose normal is within this angle of the line's (cos 10°).
const FIT_COS: f64 = 0.984_807_7;
/// Two lines are one when their normals are within 2° and they are within this distance of
/// each other everywhere over the image (working pixels).
const SAME_LINE_DISTANCE: f64 = 3.0;
const SAME_LINE_COS: f64 = 0.999_391;

/// A line found in the working image, with the number of edge points that support it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FoundLine {
    /// The line in working-image pixels.
    pub line: Line,
    /// Edge points within [`FIT_DISTANCE`] and aligned with it.
    pub support: usize,
}

/// Up to `max_lines` distinct lines through the edge points of a `width × height` image, each
/// supported by at least `min_votes` points, strongest first.
pub(crate) fn find_lines(
    points: &[EdgePoint],
    width: usize,
    height: usize,
    min_votes: f32,
    max_lines: usize,
) -> Vec<FoundLine> {
    let cx = (width as f64 - 1.0) / 2.0;
    let cy = (height as f64 - 1.0) / 2.0;
    let radius = ((width * width + height * height) as f64).sqrt() / 2.0 + 2.0;
    let r = radius.ceil() as usize;
    let nrho = 2 * r + 1;
    let dtheta = std::f64::consts::PI / THETA_BINS as f64;
    let table: Vec<(f32, f32)> = (0..THETA_BINS)
        .map(|t| {
            let a = t as f64 * dtheta;
            (a.cos() as f32, a.sin() as f32)
        })
        .collect();
    let mut acc = vec![0f32; THETA_BINS * nrho];
    for p in points {
        let (x, y) = (p.x - cx as f32, p.y - cy as f32);
        // The normal's angle folded into [0, π).
        let mut a = p.ny.atan2(p.nx);
        if a < 0.0 {
            a += std::f32::consts::PI;
        }
        let centre = (a / dtheta as f32).round() as isize;
        for dt in -VOTE_SPREAD..=VOTE_SPREAD {
            let t = (centre + dt).rem_euclid(THETA_BINS as isize) as usize;
            let (c, s) = table[t];
            let rho = x * c + y * s + r as f32;
            let i0 = rho.floor();
            let frac = rho - i0;
            let i0 = i0 as usize;
            if i0 + 1 < nrho {
                acc[t * nrho + i0] += 1.0 - frac;
                acc[t * nrho + i0 + 1] += frac;
            }
        }
    }
    // Local maxima over ±2 bins in θ (wrapping to −ρ across θ = π) and ±2 in ρ.
    let mut peaks: Vec<(f32, usize, usize)> = Vec::new();
    for t in 0..THETA_BINS {
        for i in 2..nrho - 2 {
            let v = acc[t * nrho + i];
            if v < min_votes {
                continue;
            }
            let mut is_max = true;
            'nb: for dt in -2isize..=2 {
                let tt = t as isize + dt;
                let (tt, mirror) = if tt < 0 {
                    (tt + THETA_BINS as isize, true)
                } else if tt >= THETA_BINS as isize {
                    (tt - THETA_BINS as isize, true)
                } else {
                    (tt, false)
                };
                let ii = if mirror { nrho - 1 - i } else { i };
                for di in -2isize..=2 {
                    if dt == 0 && di == 0 {
                        continue;
                    }
                    let j = (ii as isize + di) as usize;
                    let u = acc[tt as usize * nrho + j];
                    // Ties go to the earlier cell, so a flat top yields one peak.
                    if u > v || (u == v && (dt, di) < (0, 0)) {
                        is_max = false;
                        break 'nb;
                    }
                }
            }
            if is_max {
                peaks.push((v, t, i));
            }
        }
    }
    peaks.sort_by(|a, b| b.0.total_cmp(&a.0));
    let centre = Vector2::new(cx, cy);
    let diag = radius;
    let mut lines: Vec<FoundLine> = Vec::new();
    let mut near: Vec<Vector2<f64>> = Vec::new();
    for &(_, t, i) in &peaks {
        if lines.len() >= max_lines {
            break;
        }
        let theta = t as f64 * dtheta;
        let rho = i as f64 - r as f64;
        let coarse = Line::from_angle(theta, rho);
        // Back to image coordinates: n · (p − centre) = ρ.
        let coarse = Line {
            n: coarse.n,
            c: rho + coarse.n.dot(&centre),
        };
        let Some(found) = refit(points, &coarse, &mut near) else {
            continue;
        };
        if (found.support as f32) < min_votes {
            continue;
        }
        if lines
            .iter()
            .any(|l| same_line(&l.line, &found.line, &centre, diag))
        {
            continue;
        }
        lines.push(found);
    }
    lines.sort_by_key(|l| std::cmp::Reverse(l.support));
    lines
}

/// Two refits of `line` to the aligned edge points near it.
fn refit(points: &[EdgePoint], line: &Line, near: &mut Vec<Vector2<f64>>) -> Option<FoundLine> {
    let mut line = *line;
    let mut support = 0;
    for _ in 0..2 {
        near.clear();
        for p in points {
            let q = Vector2::new(f64::from(p.x), f64::from(p.y));
            let cos = line.n.x * f64::from(p.nx) + line.n.y * f64::from(p.ny);
            if line.distance(&q).abs() <= FIT_DISTANCE && cos.abs() >= FIT_COS {
                near.push(q);
            }
        }
        support = near.len();
        let fit = Line::fit(near, &vec![1.0; near.len()])?;
        line = if fit.n.dot(&line.n) < 0.0 { fit.flipped() } else { fit };
    }
    Some(FoundLine { line, support })
}

/// Whether two lines are nearly parallel and within [`SAME_LINE_DISTANCE`] of each other over
/// the disc of radius `radius` about `centre` that holds the image.
fn same_line(a: &Line, b: &Line, centre: &Vector2<f64>, radius: f64) -> bool {
    let b = if a.n.dot(&b.n) < 0.0 { b.flipped() } else { *b };
    if a.n.dot(&b.n) < SAME_LINE_COS {
        return false;
    }
    // Distance of b's points from a at the two ends of b's chord through the disc.
    let foot = b.point_at(b.abscissa(centre));
    let d = b.direction();
    [foot + d * radius, foot - d * radius]
        .iter()
        .all(|p| a.distance(p).abs() <= SAME_LINE_DISTANCE)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn segment(from: (f32, f32), to: (f32, f32), n: usize) -> Vec<EdgePoint> {
        let (dx, dy) = (to.0 - from.0, to.1 - from.1);
        let len = (dx * dx + dy * dy).sqrt();
        (0..n)
            .map(|k| {
                let t = k as f32 / (n - 1) as f32;
                EdgePoint {
                    x: (from.0 + t * dx).round(),
                    y: (from.1 + t * dy).round(),
                    nx: -dy / len,
                    ny: dx / len,
                }
            })
            .collect()
    }

    #[test]
    fn finds_the_four_sides_of_a_rectangle_and_nothing_else() {
        let mut pts = segment((20.0, 10.0), (180.0, 10.0), 161);
        pts.extend(segment((180.0, 10.0), (180.0, 120.0), 111));
        pts.extend(segment((180.0, 120.0), (20.0, 120.0), 161));
        pts.extend(segment((20.0, 120.0), (20.0, 10.0), 111));
        let lines = find_lines(&pts, 200, 130, 40.0, 10);
        assert_eq!(lines.len(), 4);
        for (n, c) in [((0.0, 1.0), 10.0), ((1.0, 0.0), 180.0), ((0.0, 1.0), 120.0), ((1.0, 0.0), 20.0)] {
            let want = Line {
                n: Vector2::new(n.0, n.1),
                c,
            };
            assert!(
                lines.iter().any(|l| same_line(&l.line, &want, &Vector2::new(100.0, 65.0), 120.0)),
                "missing line {want:?} in {lines:?}"
            );
        }
    }

    #[test]
    fn finds_an_oblique_line_across_the_angle_wrap() {
        // Normal at 179.5°: votes straddle θ = 0 / π.
        let a = 179.5f32.to_radians();
        let (nx, ny) = (a.cos(), a.sin());
        let pts: Vec<EdgePoint> = (0..150)
            .map(|k| {
                let t = k as f32 - 75.0;
                EdgePoint {
                    x: 100.0 - ny * t + nx * 3.0,
                    y: 80.0 + nx * t + ny * 3.0,
                    nx,
                    ny,
                }
            })
            .collect();
        let lines = find_lines(&pts, 200, 160, 40.0, 10);
        assert_eq!(lines.len(), 1);
        let l = lines[0].line;
        assert!(l.n.dot(&Vector2::new(f64::from(nx), f64::from(ny))).abs() > 0.9999);
    }
}
