//! Corner refinement at full resolution: for each side, edge positions to a fraction of a pixel
//! along normals across the side, a robust straight-line fit, and the corners where neighbouring
//! sides' lines meet. The edge strength along a normal is the length of the colour vector's
//! derivative (Di Zenzo's gradient along a fixed direction), so a side that borders the desk
//! with several colours (a coloured band, a printed frame) is found along all of them.

use nalgebra::Vector2;

use crate::detect::geometry::{Line, is_convex, signed_area};
use crate::imgproc::View;

/// Band half-widths (full-resolution pixels): the first pass searches ±(1.5 · factor + 3)
/// about the coarse side, the second ±[`FINE_BAND`] about the first pass's line.
const FINE_BAND: usize = 4;
/// Profiles are averaged over this many pixels either side along the edge, in the first
/// (wide) and the second (narrow) pass.
const COARSE_ALONG: i32 = 1;
const ALONG: i32 = 2;
/// Samples per side at most in the first (wide) and the second (narrow) pass, and their
/// spacing at least (pixels).
const MAX_COARSE_SAMPLES: usize = 64;
const MAX_SAMPLES: usize = 256;
const MIN_SPACING: f64 = 2.0;
/// The ends of each side left out: this fraction of its length plus the band.
const END_SKIP: f64 = 0.04;
/// Fewer edge points than this on a side and its line is not refitted.
const MIN_POINTS: usize = 8;
/// An edge point of the first (wide) pass counts as an inlier of its side within this distance
/// of the parabola fitted through the side's points (pixels). A real page's side is smooth but
/// not straight: lens distortion and paper that does not lie flat bend it by up to about 0.5 %
/// of its length, more than the second pass's band (bench/scan/TUNING.md).
const INLIER_DISTANCE: f64 = 2.0;
/// Tukey's biweight constant (95 % efficiency under Gaussian noise), and the factor from the
/// median absolute residual to the noise's standard deviation.
const TUKEY_C: f64 = 4.685;
/// See [`TUKEY_C`].
const MAD_TO_SIGMA: f64 = 1.4826;
/// The robust fits' scale is at least this (pixels).
const MIN_SCALE: f64 = 0.1;
/// The colour difference between the ends of a profile (per pixel averaged along the side, in
/// the refinement's units) from which it gives the polarity at that position.
const LOCAL_POLARITY: f32 = 8.0;
/// Peaks weaker than this fraction of the side's median peak are dropped.
const WEAK_PEAK: f32 = 0.05;

/// The sRGB decoding (IEC 61966-2-1) of each 8-bit value, scaled to 0–255: linear light.
fn srgb_to_linear_table() -> [f32; 256] {
    let mut t = [0f32; 256];
    for (i, v) in t.iter_mut().enumerate() {
        let c = i as f64 / 255.0;
        let lin = if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        };
        *v = (255.0 * lin) as f32;
    }
    t
}

/// The identity table: values as stored.
fn identity_table() -> [f32; 256] {
    std::array::from_fn(|i| i as f32)
}

/// Which way the colour changes across a side, from outside to inside.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Polarity {
    /// Unit colour direction (channels; unused ones 0) of inside − outside.
    pub direction: [f32; 3],
    /// When false the direction is unknown and changes either way count.
    pub known: bool,
}

/// The refined quadrilateral (full-resolution pixels, the input's corner order) and, per side,
/// the fraction of the first pass's sample positions inside the image whose edge point lies
/// within [`INLIER_DISTANCE`] of the parabola through the side's edge points.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Refined {
    pub corners: [Vector2<f64>; 4],
    pub inliers: [f64; 4],
}

/// Refine a clockwise quadrilateral (full-resolution pixels) found at `factor` times smaller
/// scale. Side k runs from corner k to corner k + 1. With `srgb`, the pixel values are decoded
/// to linear light first: a lens blurs light, so the steepest point of a blurred step is at the
/// edge in linear light, while in the sRGB-encoded values it lies towards the darker side (by
/// a few tenths of the blur's width).
pub(crate) fn refine(
    view: &View<'_>,
    corners: &[Vector2<f64>; 4],
    polarities: &[Polarity; 4],
    factor: usize,
    srgb: bool,
) -> Refined {
    let table = if srgb {
        srgb_to_linear_table()
    } else {
        identity_table()
    };
    let coarse_band = (1.5 * factor as f64 + 3.0).ceil() as usize;
    let mut lines: [Option<Line>; 4] = [None; 4];
    for k in 0..4 {
        lines[k] = Line::through(&corners[k], &corners[(k + 1) % 4]);
    }
    let mut current = *corners;
    let mut inliers = [0.0; 4];
    let passes = [
        Pass {
            band: coarse_band,
            max_samples: MAX_COARSE_SAMPLES,
            spread: COARSE_ALONG,
        },
        Pass {
            band: FINE_BAND,
            max_samples: MAX_SAMPLES,
            spread: ALONG,
        },
    ];
    for (i, pass) in passes.iter().enumerate() {
        let mut next = lines;
        for k in 0..4 {
            let (a, b) = (current[k], current[(k + 1) % 4]);
            let fit = fit_side(view, &table, &a, &b, &polarities[k], pass);
            if i == 0 {
                inliers[k] = fit.as_ref().map_or(0.0, |f| f.inliers);
            }
            if let Some(f) = fit {
                next[k] = Some(f.line);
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

/// One pass of the refinement over a side.
#[derive(Debug, Clone, Copy)]
struct Pass {
    /// Half-width of the band searched about the side (pixels).
    band: usize,
    /// Sample positions along the side, at most.
    max_samples: usize,
    /// Profiles are averaged over ±`spread` pixels along the side.
    spread: i32,
}

/// A side's refined line, and the fraction of its sample positions inside the image whose edge
/// point lies within [`INLIER_DISTANCE`] of the parabola through its edge points.
struct SideFit {
    line: Line,
    inliers: f64,
}

/// The line of one side from edge points found by `pass` about a→b; `None` when too few edge
/// points are found.
fn fit_side(
    view: &View<'_>,
    table: &[f32; 256],
    a: &Vector2<f64>,
    b: &Vector2<f64>,
    polarity: &Polarity,
    pass: &Pass,
) -> Option<SideFit> {
    let Pass {
        band,
        max_samples,
        spread,
    } = *pass;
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
    let count = ((usable / MIN_SPACING).floor() as usize + 1).clamp(2, max_samples);
    let r = band as i32;
    let mut profile = vec![[0f32; 3]; 2 * band + 1];
    let mut strength = vec![0f32; 2 * band + 1];
    let mut points: Vec<Vector2<f64>> = Vec::with_capacity(count);
    let mut strengths: Vec<f32> = Vec::with_capacity(count);
    let mut positions_inside = 0usize;
    for j in 0..count {
        let t = skip + usable * j as f64 / (count - 1) as f64;
        let p = a + along * t;
        let mut complete = true;
        for (s, value) in (-r..=r).zip(profile.iter_mut()) {
            let q = p + inward * f64::from(s);
            let mut sum = [0f32; 3];
            for u in -spread..=spread {
                let e = q + along * f64::from(u);
                match sample(view, table, e.x, e.y) {
                    Some(v) => {
                        for (a, b) in sum.iter_mut().zip(v) {
                            *a += b;
                        }
                    }
                    None => complete = false,
                }
            }
            *value = sum;
        }
        if !complete {
            continue;
        }
        positions_inside += 1;
        // Central differences of the colour; the strongest change of the polarity here (inside
        // end − outside end of the profile, when clear; else the side's).
        let ends: [f32; 3] = std::array::from_fn(|c| {
            (profile[2 * band][c] - profile[0][c]) / (2 * spread + 1) as f32
        });
        let ends_norm = ends.iter().map(|v| v * v).sum::<f32>().sqrt();
        let local = if ends_norm >= LOCAL_POLARITY {
            Polarity {
                direction: ends.map(|v| v / ends_norm),
                known: true,
            }
        } else {
            *polarity
        };
        let polarity = &local;
        strength[0] = 0.0;
        strength[2 * band] = 0.0;
        for i in 1..2 * band {
            let (hi, lo) = (&profile[i + 1], &profile[i - 1]);
            let d = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
            let along_polarity: f32 = d.iter().zip(&polarity.direction).map(|(a, b)| a * b).sum();
            strength[i] = if polarity.known && along_polarity <= 0.0 {
                0.0
            } else {
                (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
            };
        }
        let mut i = 1;
        for k in 2..2 * band {
            if strength[k] > strength[i] {
                i = k;
            }
        }
        let peak = strength[i];
        if peak.is_nan() || peak <= 0.0 || i < 2 || i > 2 * band - 2 {
            continue;
        }
        let (dm, d0, dp) = (strength[i - 1], peak, strength[i + 1]);
        // Vertex of the parabola through the logarithms (exact for a Gaussian peak), or
        // through the values when a neighbour is not positive.
        let offset = if dm > 0.0 && dp > 0.0 {
            let (lm, l0, lp) = (dm.ln(), d0.ln(), dp.ln());
            let den = lm - 2.0 * l0 + lp;
            if den < 0.0 {
                0.5 * (lm - lp) / den
            } else {
                0.0
            }
        } else {
            let den = dm - 2.0 * d0 + dp;
            if den < 0.0 {
                0.5 * (dm - dp) / den
            } else {
                0.0
            }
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
    let prior = weights.clone();
    let line = robust_fit(&points, &mut weights)?;
    // The side's own frame: position along it (in lengths) and offset across it (pixels).
    let along_offset: Vec<(f64, f64)> = points
        .iter()
        .map(|p| ((p - a).dot(&along) / len, (p - a).dot(&inward)))
        .collect();
    let inside = robust_parabola(&along_offset, &prior).map_or(0, |c| {
        along_offset
            .iter()
            .zip(&prior)
            .filter(|((t, s), w)| **w > 0.0 && (parabola(&c, *t) - s).abs() <= INLIER_DISTANCE)
            .count()
    });
    Some(SideFit {
        line,
        inliers: inside as f64 / positions_inside.max(1) as f64,
    })
}

/// c₀ + c₁ t + c₂ t².
fn parabola(c: &[f64; 3], t: f64) -> f64 {
    c[0] + t * (c[1] + t * c[2])
}

/// The parabola s = c₀ + c₁ t + c₂ t² through the points (t, s) by iteratively reweighted least
/// squares with Tukey's biweight ([`tukey_reweight`]); `prior` weights start it (0 excludes).
fn robust_parabola(points: &[(f64, f64)], prior: &[f64]) -> Option<[f64; 3]> {
    let fit = |weights: &[f64]| {
        let mut normal = nalgebra::Matrix3::<f64>::zeros();
        let mut rhs = nalgebra::Vector3::<f64>::zeros();
        for (&(t, s), &w) in points.iter().zip(weights) {
            let v = nalgebra::Vector3::new(1.0, t, t * t);
            normal += v * v.transpose() * w;
            rhs += v * (s * w);
        }
        normal.lu().solve(&rhs).map(|c| [c[0], c[1], c[2]])
    };
    let mut weights = prior.to_vec();
    let mut c = fit(&weights)?;
    let mut residuals = vec![0.0; points.len()];
    for _ in 0..4 {
        for (r, &(t, s)) in residuals.iter_mut().zip(points) {
            *r = s - parabola(&c, t);
        }
        tukey_reweight(&residuals, prior, &mut weights);
        c = fit(&weights)?;
    }
    Some(c)
}

/// Tukey's biweight of each residual, times its prior weight, the scale from the median
/// absolute residual of the points with a prior weight (at least [`MIN_SCALE`]).
fn tukey_reweight(residuals: &[f64], prior: &[f64], weights: &mut [f64]) {
    let mut magnitudes: Vec<f64> = residuals
        .iter()
        .zip(prior)
        .filter(|(_, w)| **w > 0.0)
        .map(|(r, _)| r.abs())
        .collect();
    magnitudes.sort_by(f64::total_cmp);
    let mad = magnitudes.get(magnitudes.len() / 2).copied().unwrap_or(0.0);
    let c = TUKEY_C * (MAD_TO_SIGMA * mad).max(MIN_SCALE);
    for ((w, r), w0) in weights.iter_mut().zip(residuals).zip(prior) {
        let u = r / c;
        *w = if u.abs() < 1.0 {
            w0 * (1.0 - u * u).powi(2)
        } else {
            0.0
        };
    }
}

/// Iteratively reweighted total least squares with Tukey's biweight ([`tukey_reweight`]).
/// `weights` start as the prior weights (0 excludes).
fn robust_fit(points: &[Vector2<f64>], weights: &mut [f64]) -> Option<Line> {
    let prior: Vec<f64> = weights.to_vec();
    let mut line = Line::fit(points, weights)?;
    let mut residuals = vec![0.0; points.len()];
    for _ in 0..4 {
        for (r, p) in residuals.iter_mut().zip(points) {
            *r = line.distance(p);
        }
        tukey_reweight(&residuals, &prior, weights);
        line = Line::fit(points, weights)?;
    }
    Some(line)
}

/// The channels at (x, y), each byte mapped through `table`, by bilinear interpolation (grey in
/// the first, the others 0); `None` outside [0, w − 1] × [0, h − 1].
#[inline]
fn sample(view: &View<'_>, table: &[f32; 256], x: f64, y: f64) -> Option<[f32; 3]> {
    let (w, h) = (view.width, view.height);
    if !(x >= 0.0 && y >= 0.0 && x <= (w - 1) as f64 && y <= (h - 1) as f64) {
        return None;
    }
    // Non-negative, so truncation is the floor.
    let x0 = (x as usize).min(w.saturating_sub(2));
    let y0 = (y as usize).min(h.saturating_sub(2));
    let (fx, fy) = ((x - x0 as f64) as f32, (y - y0 as f64) as f32);
    let c = view.channels;
    let x1 = (x0 + 1).min(w - 1);
    let y1 = (y0 + 1).min(h - 1);
    let value = |xx: usize, yy: usize| -> [f32; 3] {
        let i = yy * view.stride + xx * c;
        if c >= 3 {
            [
                table[usize::from(view.data[i])],
                table[usize::from(view.data[i + 1])],
                table[usize::from(view.data[i + 2])],
            ]
        } else {
            [table[usize::from(view.data[i])], 0.0, 0.0]
        }
    };
    let (v00, v01, v10, v11) = (value(x0, y0), value(x1, y0), value(x0, y1), value(x1, y1));
    let mut out = [0f32; 3];
    for k in 0..3 {
        let top = v00[k] + (v01[k] - v00[k]) * fx;
        let bottom = v10[k] + (v11[k] - v10[k]) * fx;
        out[k] = top + (bottom - top) * fy;
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_robust_parabola_follows_a_bent_side_past_outliers() {
        // A side bent by 12 px at its middle (s = 48 t (1 − t)), every fifth point 30 px off.
        let truth = |t: f64| 3.0 + 48.0 * t * (1.0 - t);
        let points: Vec<(f64, f64)> = (0..100)
            .map(|i| {
                let t = f64::from(i) / 99.0;
                (t, truth(t) + if i % 5 == 0 { 30.0 } else { 0.0 })
            })
            .collect();
        let c = robust_parabola(&points, &[1.0; 100]).unwrap();
        for t in [0.0, 0.25, 0.5, 0.75, 1.0] {
            assert!((parabola(&c, t) - truth(t)).abs() < 1e-6, "at {t}");
        }
        // A line through the same points misses the middle by a quarter of the bend or more.
        let line = robust_fit(
            &points
                .iter()
                .map(|&(t, s)| Vector2::new(1000.0 * t, s))
                .collect::<Vec<_>>(),
            &mut [1.0; 100],
        )
        .unwrap();
        assert!(line.distance(&Vector2::new(500.0, truth(0.5))).abs() > 3.0);
    }

    #[test]
    fn points_without_prior_weight_do_not_move_the_parabola() {
        let points: Vec<(f64, f64)> = (0..20)
            .map(|i| (f64::from(i) / 19.0, if i < 10 { 1.0 } else { 50.0 }))
            .collect();
        let prior: Vec<f64> = (0..20).map(|i| if i < 10 { 1.0 } else { 0.0 }).collect();
        let c = robust_parabola(&points, &prior);
        // Ten points on t in [0, 0.47]: the constant 1 fits them exactly.
        let c = c.unwrap();
        assert!((parabola(&c, 0.2) - 1.0).abs() < 1e-9);
    }
}
