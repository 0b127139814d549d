//! Corner refinement at full resolution: for each side, edge positions to a fraction of a pixel
//! along normals across the side, a robust straight-line fit, and the corners where neighbouring
//! sides' lines meet.

use nalgebra::Vector2;

use super::geometry::{Line, is_convex, signed_area};
use super::kernels::View;

/// Band half-widths (full-resolution pixels): the first pass searches ±(1.5 · factor + 3)
/// about the coarse side, the second ±[`FINE_BAND`] about the first pass's line.
const FINE_BAND: usize = 4;
/// Profiles are averaged over this many pixels either side along the edge.
const ALONG: i32 = 2;
/// Samples per side at most, and their spacing at least (pixels).
const MAX_SAMPLES: usize = 256;
const MIN_SPACING: f64 = 2.0;
/// The ends of each side left out: this fraction of its length plus the band.
const END_SKIP: f64 = 0.04;
/// Fewer edge points than this on a side and its line is not refitted.
const MIN_POINTS: usize = 8;
/// A point counts as an inlier of the fitted line within this distance (pixels).
const INLIER_DISTANCE: f64 = 1.0;
/// Peaks weaker than this fraction of the side's median peak are dropped.
const WEAK_PEAK: f32 = 0.25;

/// How the colour channels are combined into the one value whose step marks a side.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Projection {
    /// Weights of the (up to three) channels.
    pub weights: [f32; 3],
    /// Whether the value rises from outside to inside (the weights are signed so); when false
    /// the polarity is unknown and the derivative's magnitude is used.
    pub signed: bool,
}

/// The refined quadrilateral (full-resolution pixels, the input's corner order) and, per side,
/// the fraction of its sample positions inside the image whose edge point lies within
/// [`INLIER_DISTANCE`] of the final line.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Refined {
    pub corners: [Vector2<f64>; 4],
    pub inliers: [f64; 4],
}

/// Refine a clockwise quadrilateral (full-resolution pixels) found at `factor` times smaller
/// scale. Side k runs from corner k to corner k + 1.
pub(crate) fn refine(
    view: &View<'_>,
    corners: &[Vector2<f64>; 4],
    projections: &[Projection; 4],
    factor: usize,
) -> Refined {
    let coarse_band = (1.5 * factor as f64 + 3.0).ceil() as usize;
    let mut lines: [Option<Line>; 4] = [None; 4];
    for k in 0..4 {
        lines[k] = Line::through(&corners[k], &corners[(k + 1) % 4]);
    }
    let mut current = *corners;
    let mut inliers = [0.0; 4];
    for band in [coarse_band, FINE_BAND] {
        let mut next = lines;
        for k in 0..4 {
            let (a, b) = (current[k], current[(k + 1) % 4]);
            if let Some((line, frac)) = fit_side(view, &a, &b, &projections[k], band) {
                next[k] = Some(line);
                inliers[k] = frac;
            } else {
                inliers[k] = 0.0;
            }
        }
        let mut moved = current;
        let mut ok = true;
        for k in 0..4 {
            match (next[(k + 3) % 4], next[k]) {
                (Some(p), Some(q)) => match p.meet(&q) {
                    Some(x) => moved[k] = x,
                    None => ok = false,
                },
                _ => ok = false,
            }
        }
        if ok && is_convex(&moved) && signed_area(&moved) > 0.0 {
            lines = next;
            current = moved;
        }
    }
    Refined {
        corners: current,
        inliers,
    }
}

/// The line of one side from edge points in a band of half-width `band` about a→b, and the
/// inlier fraction; `None` when too few edge points are found.
fn fit_side(
    view: &View<'_>,
    a: &Vector2<f64>,
    b: &Vector2<f64>,
    projection: &Projection,
    band: usize,
) -> Option<(Line, f64)> {
    let len = (b - a).norm();
    if len.is_nan() || len <= 0.0 {
        return None;
    }
    let along = (b - a) / len;
    // Clockwise on the screen (y down), the interior is to the right of a→b.
    let inward = Vector2::new(-along.y, along.x);
    let skip = END_SKIP * len + band as f64;
    let usable = len - 2.0 * skip;
    if usable <= 0.0 {
        return None;
    }
    let count = ((usable / MIN_SPACING).floor() as usize + 1).clamp(2, MAX_SAMPLES);
    let r = band as i32;
    let mut profile = vec![0f32; 2 * band + 1];
    let mut points: Vec<Vector2<f64>> = Vec::with_capacity(count);
    let mut strengths: Vec<f32> = Vec::with_capacity(count);
    let mut positions_inside = 0usize;
    for j in 0..count {
        let t = skip + usable * j as f64 / (count - 1) as f64;
        let p = a + along * t;
        let mut complete = true;
        for (s, value) in (-r..=r).zip(profile.iter_mut()) {
            let q = p + inward * f64::from(s);
            let mut sum = 0f32;
            for u in -ALONG..=ALONG {
                let e = q + along * f64::from(u);
                match sample(view, &projection.weights, e.x, e.y) {
                    Some(v) => sum += v,
                    None => complete = false,
                }
            }
            *value = sum;
        }
        if !complete {
            continue;
        }
        positions_inside += 1;
        // Central differences; the strongest rise (or change) of the value inward.
        let mut best: Option<(usize, f32)> = None;
        for i in 1..2 * band {
            let mut d = profile[i + 1] - profile[i - 1];
            if !projection.signed {
                d = d.abs();
            }
            if best.is_none_or(|(_, m)| d > m) {
                best = Some((i, d));
            }
        }
        let Some((i, peak)) = best else { continue };
        if peak.is_nan() || peak <= 0.0 || i < 2 || i > 2 * band - 2 {
            continue;
        }
        let deriv = |k: usize| {
            let d = profile[k + 1] - profile[k - 1];
            if projection.signed { d } else { d.abs() }
        };
        let (dm, d0, dp) = (deriv(i - 1), peak, deriv(i + 1));
        // Vertex of the parabola through the logarithms (exact for a Gaussian peak), or
        // through the values when a neighbour is not positive.
        let offset = if dm > 0.0 && dp > 0.0 {
            let (lm, l0, lp) = (dm.ln(), d0.ln(), dp.ln());
            let den = lm - 2.0 * l0 + lp;
            if den < 0.0 { 0.5 * (lm - lp) / den } else { 0.0 }
        } else {
            let den = dm - 2.0 * d0 + dp;
            if den < 0.0 { 0.5 * (dm - dp) / den } else { 0.0 }
        };
        let offset = f64::from(offset.clamp(-0.5, 0.5));
        let s = (i as i32 - r) as f64 + offset;
        points.push(p + inward * s);
        strengths.push(peak);
    }
    if points.len() < MIN_POINTS {
        return None;
    }
    let mut sorted = strengths.clone();
    sorted.sort_by(f32::total_cmp);
    let median = sorted[sorted.len() / 2];
    let mut weights: Vec<f64> = strengths
        .iter()
        .map(|&s| if s >= WEAK_PEAK * median { 1.0 } else { 0.0 })
        .collect();
    let line = robust_fit(&points, &mut weights)?;
    let inside = points
        .iter()
        .zip(&strengths)
        .filter(|(p, s)| **s >= WEAK_PEAK * median && line.distance(p).abs() <= INLIER_DISTANCE)
        .count();
    Some((line, inside as f64 / positions_inside.max(1) as f64))
}

/// Iteratively reweighted total least squares with Tukey's biweight, the scale from the median
/// absolute residual (at least 0.1 px). `weights` start as the prior weights (0 excludes).
fn robust_fit(points: &[Vector2<f64>], weights: &mut [f64]) -> Option<Line> {
    let prior: Vec<f64> = weights.to_vec();
    let mut line = Line::fit(points, weights)?;
    let mut residuals = Vec::with_capacity(points.len());
    for _ in 0..4 {
        residuals.clear();
        residuals.extend(
            points
                .iter()
                .zip(&prior)
                .filter(|(_, w)| **w > 0.0)
                .map(|(p, _)| line.distance(p).abs()),
        );
        residuals.sort_by(f64::total_cmp);
        let mad = residuals.get(residuals.len() / 2).copied().unwrap_or(0.0);
        let c = 4.685 * (1.4826 * mad).max(0.1);
        for ((w, p), w0) in weights.iter_mut().zip(points).zip(&prior) {
            let u = line.distance(p) / c;
            *w = if u.abs() < 1.0 { w0 * (1.0 - u * u).powi(2) } else { 0.0 };
        }
        line = Line::fit(points, weights)?;
    }
    Some(line)
}

/// The projection of the channels at (x, y) by bilinear interpolation; `None` outside
/// [0, w − 1] × [0, h − 1].
#[inline]
fn sample(view: &View<'_>, weights: &[f32; 3], x: f64, y: f64) -> Option<f32> {
    let (w, h) = (view.width, view.height);
    if !(x >= 0.0 && y >= 0.0 && x <= (w - 1) as f64 && y <= (h - 1) as f64) {
        return None;
    }
    let x0 = (x.floor() as usize).min(w.saturating_sub(2));
    let y0 = (y.floor() as usize).min(h.saturating_sub(2));
    let (fx, fy) = ((x - x0 as f64) as f32, (y - y0 as f64) as f32);
    let c = view.channels;
    let x1 = (x0 + 1).min(w - 1);
    let y1 = (y0 + 1).min(h - 1);
    let value = |xx: usize, yy: usize| -> f32 {
        let i = yy * view.stride + xx * c;
        if c >= 3 {
            weights[0] * f32::from(view.data[i])
                + weights[1] * f32::from(view.data[i + 1])
                + weights[2] * f32::from(view.data[i + 2])
        } else {
            weights[0] * f32::from(view.data[i])
        }
    };
    let (v00, v01, v10, v11) = (value(x0, y0), value(x1, y0), value(x0, y1), value(x1, y1));
    let top = v00 + (v01 - v00) * fx;
    let bottom = v10 + (v11 - v10) * fx;
    Some(top + (bottom - top) * fy)
}
