//! Whiteness: how much an outline's interior looks like paper, light and nearly grey
//! ([`Evidence::paper`]).
//!
//! Among clutter, a dark phone, a blue folder or a card's red band has four straight, well
//! contrasted sides too, and can outscore the page beside or under it; pages, receipts and cards
//! are paper (the measurements behind the thresholds are in bench/scan/TUNING.md). The factor is
//! a soft one, at least [`MIN_WHITENESS`]: a dark card alone on a desk is still found, with a lower
//! confidence; it loses only to a light outline of comparable evidence.
//!
//! [`Evidence::paper`]: super::Evidence::paper

use super::quad::{Candidate, interior_colour};
use crate::detect::geometry::falling_ramp;
use crate::imgproc::Planes;
use crate::imgproc::luma::{luma, ycbcr};

/// The photo's white is this quantile of its luma (a glare spot above it moves it little).
const WHITE_QUANTILE: f64 = 0.99;
/// The white is taken over every this many pixels of every this many rows of the working copy.
const WHITE_STRIDE: usize = 4;
/// The interior's median luma counts as paper from this fraction of the photo's white, and
/// the factor reaches [`MIN_WHITENESS`] at the lower one.
const LUMA_FULL: f64 = 0.5;
const LUMA_LOW: f64 = 0.25;
/// The interior's median chroma (grey levels, √(Cb² + Cr²)) counts as paper up to this, and
/// the factor reaches [`MIN_WHITENESS`] at the higher one. Absolute, not relative to the white: a
/// bright coloured desk would pull the white off grey, while a camera's white balance keeps
/// paper near grey.
const CHROMA_FULL: f64 = 15.0;
const CHROMA_LOW: f64 = 40.0;
/// The smallest whiteness.
pub(crate) const MIN_WHITENESS: f64 = 0.5;

/// The photo's white: the [`WHITE_QUANTILE`] of the working copy's luma.
pub(crate) struct White {
    luma: f32,
}

impl White {
    /// The white of the working copy `planes` (RGB or grey).
    pub(crate) fn of(planes: &Planes) -> White {
        let (w, h) = (planes.width, planes.height);
        let mut luma: Vec<f32> = (0..h)
            .step_by(WHITE_STRIDE)
            .flat_map(|y| (0..w).step_by(WHITE_STRIDE).map(move |x| y * w + x))
            .map(|i| match &planes.planes[..] {
                [r, g, b] => luma([r[i], g[i], b[i]]),
                grey => grey[0][i],
            })
            .collect();
        let at = (luma.len().saturating_sub(1) as f64 * WHITE_QUANTILE) as usize;
        let (_, &mut luma, _) = luma.select_nth_unstable_by(at, f32::total_cmp);
        White { luma }
    }

    /// The whiteness of an outline, in [[`MIN_WHITENESS`], 1]: the smaller of a luma term and a
    /// chroma term of its interior's median colour ([`interior_colour`]), each 1 while it looks
    /// like paper and falling linearly to [`MIN_WHITENESS`]; 1 when the interior cannot be sampled.
    pub(crate) fn whiteness(&self, c: &Candidate, planes: &Planes) -> f64 {
        let Some(colour) = interior_colour(c, planes) else {
            return 1.0;
        };
        let (y, chroma) = luma_and_chroma(planes, colour);
        let relative = f64::from(y) / f64::from(self.luma.max(1.0));
        let chroma = f64::from(chroma);
        // Rising in the luma: the ramp from LUMA_LOW (0) to LUMA_FULL (1).
        let luma_term = falling_ramp(relative, LUMA_FULL, LUMA_LOW);
        let chroma_term = falling_ramp(chroma, CHROMA_FULL, CHROMA_LOW);
        MIN_WHITENESS + (1.0 - MIN_WHITENESS) * luma_term.min(chroma_term)
    }
}

/// The luma and the chroma √(Cb² + Cr²) (BT.601) of a colour of `planes`; grey has no chroma.
fn luma_and_chroma(planes: &Planes, colour: [f32; 3]) -> (f32, f32) {
    if planes.planes.len() == 3 {
        let [y, cb, cr] = ycbcr(colour);
        (y, cb.hypot(cr))
    } else {
        (colour[0], 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 100 × 100 grey desk (120) with, side by side over rows 10–90, a white page on columns
    /// 5–30, the same page in shadow (0.65 of its luma) on 35–60 and `object` on 65–95.
    fn desk_with(object: [f32; 3], grey: bool) -> Planes {
        let colour = |x: usize| match x {
            5..=30 => [230.0, 230.0, 226.0],
            35..=60 => [150.0, 150.0, 147.0],
            65..=95 => object,
            _ => [120.0; 3],
        };
        let pixel = |i: usize| {
            if (10..=90).contains(&(i / 100)) {
                colour(i % 100)
            } else {
                [120.0; 3]
            }
        };
        let planes = (0..if grey { 1 } else { 3 })
            .map(|k| (0..100 * 100).map(|i| pixel(i)[k]).collect())
            .collect();
        Planes {
            width: 100,
            height: 100,
            planes,
        }
    }

    fn factors(planes: &Planes) -> [f64; 3] {
        let white = White::of(planes);
        [(5.0, 30.0), (35.0, 60.0), (65.0, 95.0)]
            .map(|(x0, x1)| white.whiteness(&Candidate::rectangle(x0, 10.0, x1, 90.0), planes))
    }

    #[test]
    fn pages_in_light_or_shadow_are_white_and_dark_or_coloured_objects_are_not() {
        // A blue folder (luma 71, 0.31 of the white; chroma 55) and a black phone (0.17).
        assert_eq!(
            factors(&desk_with([40.0, 70.0, 160.0], false)),
            [1.0, 1.0, MIN_WHITENESS]
        );
        assert_eq!(
            factors(&desk_with([40.0, 40.0, 40.0], false)),
            [1.0, 1.0, MIN_WHITENESS]
        );
        // A pale yellow note (luma 224, chroma 21): a quarter of the way down the chroma ramp.
        let yellow = factors(&desk_with([235.0, 225.0, 190.0], false))[2];
        assert!((yellow - (1.0 - 0.5 * 0.23)).abs() < 0.02, "{yellow}");
        // Grey photos have luma only.
        assert_eq!(
            factors(&desk_with([40.0; 3], true)),
            [1.0, 1.0, MIN_WHITENESS]
        );
    }
}
