//! The edge map of the working copy and the candidate lines through it: the Y, Cb, Cr planes
//! blurred ([`DetectOptions::blur_sigma`]), their gradient less the light's trend
//! ([`gradient::trend`]) and lifted where the photo is quiet
//! ([`gradient::Gradient::lift_quiet_blocks`]), edge points by hysteresis between thresholds
//! lowered to the photo's own gradient level ([`HIGH_PER_LEVEL`]), and the Hough lines through
//! them ([`find_lines`]).

use super::DetectOptions;
use super::edges::edge_points;
use super::gradient::{self, gradient, median, trend};
use super::hough::find_lines;
use crate::detect::geometry::Line;
use crate::imgproc::Planes;
use crate::imgproc::gaussian::{blur_in_place, kernel};
use crate::imgproc::luma::ycbcr;

/// A line must be supported by at least this fraction of the working copy's long side in edge
/// points (and at least [`MIN_LINE_VOTES`]).
const MIN_LINE_FRACTION: f32 = 0.06;
/// See [`MIN_LINE_FRACTION`].
const MIN_LINE_VOTES: f32 = 15.0;
/// The hysteresis thresholds are lowered, keeping their ratio, so that the high one is at most
/// this many times the image's gradient level (the median magnitude: under pure noise a
/// magnitude this far above the median has a probability of about 10⁻⁵), and at least
/// [`MIN_HIGH_THRESHOLD`] (grey levels per working pixel).
const HIGH_PER_LEVEL: f32 = 4.0;
/// See [`HIGH_PER_LEVEL`].
const MIN_HIGH_THRESHOLD: f32 = 0.6;
/// The gradient is scaled up by at most this factor where a block of [`LOCAL_LEVEL_BLOCK`]
/// working pixels square is quieter than the image ([`gradient::Gradient::lift_quiet_blocks`]).
const MAX_LOCAL_GAIN: f32 = 3.0;
/// See [`MAX_LOCAL_GAIN`].
const LOCAL_LEVEL_BLOCK: usize = 16;
/// A point adds at most this many times the high threshold to its line's run
/// ([`super::hough::FoundLine::run`]), so a faint but long side outranks short strong print.
const RUN_CAP_PER_HIGH: f32 = 4.0;

/// The edge map of the working copy and the candidate lines through it.
pub(super) struct EdgeMap {
    /// The multi-channel gradient of the blurred working copy.
    pub grad: gradient::Gradient,
    /// The image's gradient level (the median magnitude; grey levels per working pixel).
    pub level: f32,
    /// The low hysteresis threshold in use (grey levels per working pixel).
    pub low: f32,
    /// The candidate lines, strongest first (working pixels).
    pub lines: Vec<Line>,
}

/// The edge map of the working copy `planes`.
pub(super) fn edge_map(planes: &Planes, o: &DetectOptions) -> EdgeMap {
    let (pw, ph) = (planes.width, planes.height);

    // Edge channels: Y, Cb, Cr (BT.601) for colour, the grey plane otherwise; blurred.
    let kernel = kernel(o.blur_sigma);
    let mut scratch = Vec::new();
    let mut channels = edge_channels(&planes.planes);
    for c in &mut channels {
        blur_in_place(c, &mut scratch, pw, ph, &kernel);
    }
    drop(scratch);
    let refs: Vec<&[f32]> = channels.iter().map(Vec::as_slice).collect();
    // The slope of the light across the photo, taken out of every channel's derivatives.
    let trends: Vec<[f32; 2]> = refs.iter().map(|c| trend(c, pw, ph)).collect();
    let mut grad = gradient(&refs, pw, ph, &trends);

    // Thresholds relative to the image's own gradient level where that is lower than the
    // options' (a white page on a white desk), never higher; and relative to the local level
    // where that is lower still (a side across a smooth scrap of white paper).
    let level = gradient_level(&grad.mag, pw, ph);
    grad.lift_quiet_blocks(level, LOCAL_LEVEL_BLOCK, MAX_LOCAL_GAIN);
    let high = (HIGH_PER_LEVEL * level)
        .max(MIN_HIGH_THRESHOLD)
        .min(o.high_threshold);
    let low = o.low_threshold * high / o.high_threshold;
    let points = edge_points(&grad, low, high);
    let min_votes = (MIN_LINE_FRACTION * pw.max(ph) as f32).max(MIN_LINE_VOTES);
    let min_strength = min_votes * low;
    let lines: Vec<Line> = find_lines(
        &points,
        pw,
        ph,
        min_votes,
        min_strength,
        o.max_lines,
        RUN_CAP_PER_HIGH * high,
    )
    .iter()
    .map(|f| f.line)
    .collect();
    EdgeMap {
        grad,
        level,
        low,
        lines,
    }
}

/// The planes the edges are computed on: Y, Cb, Cr (BT.601) of RGB planes, or the grey plane.
fn edge_channels(planes: &[Vec<f32>]) -> Vec<Vec<f32>> {
    match planes {
        [r, g, b] => {
            let n = r.len();
            let (mut y, mut cb, mut cr) = (vec![0f32; n], vec![0f32; n], vec![0f32; n]);
            for i in 0..n {
                [y[i], cb[i], cr[i]] = ycbcr([r[i], g[i], b[i]]);
            }
            vec![y, cb, cr]
        }
        other => other.to_vec(),
    }
}

/// The median gradient magnitude of the working copy's interior, over every other row and
/// column (grey levels per working pixel): the level of its noise and texture.
fn gradient_level(mag: &[f32], width: usize, height: usize) -> f32 {
    let mut sample: Vec<f32> = (1..height.saturating_sub(1))
        .step_by(2)
        .flat_map(|y| {
            let row = mag.get(y * width + 1..(y + 1) * width - 1).unwrap_or(&[]);
            row.iter().step_by(2).copied()
        })
        .collect();
    median(&mut sample)
}
