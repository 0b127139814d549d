//! Robust estimation from correspondences with outliers: RANSAC (M. A. Fischler and R. C. Bolles,
//! Comm. ACM 24(6), 1981) and least median of squares (P. J. Rousseeuw, J. Amer. Statist. Assoc.
//! 79(388), 1984; Rousseeuw & Leroy, Robust Regression and Outlier Detection, 1987).
//!
//! Both draw minimal samples of four correspondences with a seeded ChaCha8 generator, skip the
//! degenerate ones (three collinear or two coincident points in either set), fit the exact
//! four-point homography, score it, and finally re-fit the best model on its inliers with the
//! normalized DLT.

use nalgebra::{Matrix3, Vector2};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::EstimateError;
use super::dlt::{four_point, orient, solve_normalized};
use super::validate::{MIN_POINTS, extent, general_position4, validate_robust};

/// Options of [`ransac`] and [`lmeds`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobustOptions {
    /// RANSAC's inlier threshold on the one-sided reprojection error ‖P_G\[ρ] − μ‖, in `dst` units
    /// (pixels for image points); default 3. Ignored by [`lmeds`], which needs no threshold.
    pub threshold: f64,
    /// The probability, in (0, 1], that at least one drawn sample is outlier-free; sets the
    /// adaptive number of samples (default 0.995). With 1 every allowed sample is drawn.
    pub confidence: f64,
    /// The maximum number of samples drawn, degenerate ones included (default 2000).
    pub max_iterations: usize,
    /// The seed of the ChaCha8 generator: equal inputs and options give equal results.
    pub seed: u64,
}

impl Default for RobustOptions {
    fn default() -> Self {
        RobustOptions {
            threshold: 3.0,
            confidence: 0.995,
            max_iterations: 2000,
            seed: 0,
        }
    }
}

/// The result of [`ransac`] and [`lmeds`].
#[derive(Debug, Clone, PartialEq)]
pub struct RobustFit {
    /// G, with `dst ≈ P_G[src]` on the inliers (Eq. 85): the normalized DLT of the inliers of the
    /// best sample's model, re-fitted on the inliers of each re-fit while they change and the
    /// method's criterion does not get worse (at most 10 times; usually this ends at a fit of its
    /// own inliers). Unit Frobenius norm, the sign that gives the inliers positive scale (as
    /// [`dlt`](fn@super::dlt)).
    pub matrix: Matrix3<f64>,
    /// The inliers of `matrix` by the method's rule: for [`ransac`] the correspondences with
    /// ‖P_G\[ρ_k] − μ_k‖ ≤ threshold, for [`lmeds`] those within 2.5 σ.
    pub inliers: Vec<bool>,
    /// The number of samples drawn (degenerate ones included).
    pub iterations: usize,
}

/// At most this many re-fits on the growing inlier set.
const MAX_REFITS: usize = 10;

/// RANSAC: draws minimal samples, keeps the model with the most correspondences whose
/// reprojection error ‖P_G\[ρ_k] − μ_k‖ is at most `opts.threshold` (ties: the smaller sum of
/// their squared errors), and re-fits it on those inliers with the normalized DLT.
///
/// The number of samples adapts to the best inlier ratio w found so far:
/// N = ⌈log(1 − confidence) / log(1 − w⁴)⌉, at most `opts.max_iterations`.
///
/// More than four points may contain repeated points (samples with them are skipped); with
/// exactly four, the input is checked as by [`dlt`](fn@super::dlt).
///
/// # Errors
/// [`EstimateError::LengthMismatch`], [`EstimateError::TooFewPoints`],
/// [`EstimateError::NonFinite`], [`EstimateError::Collinear`] (no four points in general position
/// in a set), [`EstimateError::RepeatedPoint`] (four points only),
/// [`EstimateError::InvalidOption`] (threshold not positive and finite, confidence outside
/// (0, 1]), [`EstimateError::NoConsensus`] (no non-degenerate sample drawn).
///
/// ```
/// use docam::estimate::{ransac, RobustOptions};
/// use nalgebra::{Matrix3, Vector2};
/// let truth = Matrix3::new(1.1, 0.2, 30.0, -0.1, 0.9, 20.0, 1e-4, 3e-4, 1.0);
/// let src: Vec<_> = (0..40).map(|k| Vector2::new((k % 8) as f64 * 80.0, (k / 8) as f64 * 100.0)).collect();
/// let mut dst: Vec<_> = src.iter().map(|p| hom::project(&truth, p).unwrap()).collect();
/// for k in [3, 11, 17, 30] {
///     dst[k] += Vector2::new(40.0, -25.0); // gross outliers
/// }
/// let fit = ransac(&src, &dst, &RobustOptions::default())?;
/// assert_eq!(fit.inliers.iter().filter(|&&i| !i).count(), 4);
/// assert!(!fit.inliers[3] && !fit.inliers[30]);
/// # Ok::<(), docam::estimate::EstimateError>(())
/// ```
pub fn ransac(
    src: &[Vector2<f64>],
    dst: &[Vector2<f64>],
    opts: &RobustOptions,
) -> Result<RobustFit, EstimateError> {
    validate_robust(src, dst)?;
    check_confidence(opts.confidence)?;
    if !(opts.threshold > 0.0 && opts.threshold.is_finite()) {
        return Err(EstimateError::InvalidOption {
            name: "threshold",
            value: opts.threshold,
        });
    }
    let threshold2 = opts.threshold * opts.threshold;
    let n = src.len();
    let mut sampler = Sampler::new(src, dst, opts.seed);
    let mut r2 = vec![0.0; n];
    let mut best: Option<(usize, f64, Matrix3<f64>)> = None;
    let mut needed = opts.max_iterations;
    while sampler.drawn < needed {
        let Some(g) = sampler.draw() else { continue };
        squared_residuals(&g, src, dst, &mut r2);
        let (count, sse) = r2
            .iter()
            .filter(|&&r| r <= threshold2)
            .fold((0, 0.0), |(c, s), r| (c + 1, s + r));
        let better = best
            .as_ref()
            .is_none_or(|&(bc, bs, _)| count > bc || (count == bc && sse < bs));
        if better {
            best = Some((count, sse, g));
            needed = adaptive_samples(
                opts.confidence,
                count as f64 / n as f64,
                opts.max_iterations,
            );
        }
    }
    let (_, _, g) = best.ok_or(EstimateError::NoConsensus)?;
    // RANSAC's own criterion: more inliers, then a smaller sum of their squared errors
    let evaluate = |g: &Matrix3<f64>, r2: &mut [f64]| -> (Vec<bool>, Score) {
        squared_residuals(g, src, dst, r2);
        let mask: Vec<bool> = r2.iter().map(|&r| r <= threshold2).collect();
        let count = mask.iter().filter(|&&i| i).count();
        let sse = r2.iter().filter(|&&r| r <= threshold2).sum();
        (mask, (-(count as f64), sse))
    };
    Ok(refit(src, dst, &g, evaluate, &mut r2, sampler.drawn))
}

/// Least median of squares: draws minimal samples and keeps the model with the smallest median
/// of the squared reprojection errors r_k² = ‖P_G\[ρ_k] − μ_k‖² (the lower median, the
/// ⌈n/2⌉-th smallest). Its inliers are the r_k ≤ 2.5 σ with Rousseeuw's robust scale
/// σ = 1.4826 (1 + 5 / (n − 4)) √median (floored at 10⁻⁹ × the size of `dst`, the rounding of an
/// exact fit); the model is re-fitted on them with the normalized DLT. `opts.threshold` is not
/// used.
///
/// LMedS needs at least 50 % inliers: with more outliers than that the median is an outlier's
/// error and the fit breaks down. It draws as many samples as that worst case needs,
/// N = ⌈log(1 − confidence) / log(1 − 0.5⁴)⌉ (83 for confidence 0.995), at most
/// `opts.max_iterations`. (The inlier ratio of the best model so far cannot shorten this as in
/// RANSAC: a bad model has a large σ and would count almost every point as an inlier.) With
/// exactly four points the (exact) fit has every point as inlier.
///
/// # Errors
/// As [`ransac`] (without the threshold check).
///
/// ```
/// use docam::estimate::{lmeds, RobustOptions};
/// use nalgebra::{Matrix3, Vector2};
/// let truth = Matrix3::new(1.1, 0.2, 30.0, -0.1, 0.9, 20.0, 1e-4, 3e-4, 1.0);
/// let src: Vec<_> = (0..40).map(|k| Vector2::new((k % 8) as f64 * 80.0, (k / 8) as f64 * 100.0)).collect();
/// let mut dst: Vec<_> = src.iter().map(|p| hom::project(&truth, p).unwrap()).collect();
/// for k in [3, 11, 17, 30] {
///     dst[k] += Vector2::new(40.0, -25.0); // gross outliers
/// }
/// let fit = lmeds(&src, &dst, &RobustOptions::default())?;
/// assert_eq!(fit.inliers.iter().filter(|&&i| !i).count(), 4);
/// assert!(!fit.inliers[11] && !fit.inliers[17]);
/// # Ok::<(), docam::estimate::EstimateError>(())
/// ```
pub fn lmeds(
    src: &[Vector2<f64>],
    dst: &[Vector2<f64>],
    opts: &RobustOptions,
) -> Result<RobustFit, EstimateError> {
    validate_robust(src, dst)?;
    check_confidence(opts.confidence)?;
    let n = src.len();
    let floor = LMEDS_SIGMA_FLOOR * extent(dst);
    let mut sampler = Sampler::new(src, dst, opts.seed);
    let mut r2 = vec![0.0; n];
    let mut scratch = vec![0.0; n];
    let mut best: Option<(f64, Matrix3<f64>)> = None;
    // with four points every sample is the same set: one draw decides
    let needed = if n == MIN_POINTS {
        opts.max_iterations.min(1)
    } else {
        adaptive_samples(opts.confidence, LMEDS_INLIER_RATIO, opts.max_iterations)
    };
    while sampler.drawn < needed {
        let Some(g) = sampler.draw() else { continue };
        squared_residuals(&g, src, dst, &mut r2);
        let median = lower_median(&r2, &mut scratch);
        if best.as_ref().is_none_or(|&(m, _)| median < m) {
            best = Some((median, g));
        }
    }
    let (_, g) = best.ok_or(EstimateError::NoConsensus)?;
    // LMedS's own criterion: a smaller median
    let evaluate = |g: &Matrix3<f64>, r2: &mut [f64]| -> (Vec<bool>, Score) {
        squared_residuals(g, src, dst, r2);
        let median = lower_median(r2, &mut scratch);
        (lmeds_inliers(r2, median, floor), (median, 0.0))
    };
    Ok(refit(src, dst, &g, evaluate, &mut r2, sampler.drawn))
}

/// The smallest inlier ratio LMedS is built for (its breakdown point).
const LMEDS_INLIER_RATIO: f64 = 0.5;

/// LMedS's σ never drops below this times the diagonal of the bounding box of `dst`.
const LMEDS_SIGMA_FLOOR: f64 = 1e-9;

/// Rousseeuw's inlier rule r ≤ 2.5 σ, σ = 1.4826 (1 + 5 / (n − 4)) √median (every point with
/// n = 4, where the fit is exact and the correction undefined).
fn lmeds_inliers(r2: &[f64], median: f64, floor: f64) -> Vec<bool> {
    let n = r2.len();
    if n <= MIN_POINTS {
        return vec![true; n];
    }
    let sigma = (1.4826 * (1.0 + 5.0 / (n - MIN_POINTS) as f64) * median.sqrt()).max(floor);
    let bound = (2.5 * sigma).powi(2);
    r2.iter().map(|&r| r <= bound).collect()
}

/// The ⌈n/2⌉-th smallest of `values` (selection in O(n), on a copy in `scratch`).
fn lower_median(values: &[f64], scratch: &mut [f64]) -> f64 {
    scratch.copy_from_slice(values);
    let k = (scratch.len() - 1) / 2;
    let (_, median, _) = scratch.select_nth_unstable_by(k, f64::total_cmp);
    *median
}

fn check_confidence(confidence: f64) -> Result<(), EstimateError> {
    if confidence > 0.0 && confidence <= 1.0 {
        Ok(())
    } else {
        Err(EstimateError::InvalidOption {
            name: "confidence",
            value: confidence,
        })
    }
}

/// N = ⌈log(1 − confidence) / log(1 − w⁴)⌉ samples give, with probability `confidence`, one
/// made of four inliers when the inlier ratio is w; at most `max`.
fn adaptive_samples(confidence: f64, w: f64, max: usize) -> usize {
    let good = w.powi(MIN_POINTS as i32);
    if good >= 1.0 {
        return max.min(1);
    }
    let n = (1.0 - confidence).ln() / (-good).ln_1p();
    if n.is_finite() && n >= 0.0 {
        (n.ceil() as usize).min(max)
    } else {
        max
    }
}

/// r_k² = ‖P_G\[ρ_k] − μ_k‖² into `out`; +∞ for a point sent to infinity.
fn squared_residuals(
    g: &Matrix3<f64>,
    src: &[Vector2<f64>],
    dst: &[Vector2<f64>],
    out: &mut [f64],
) {
    for ((rho, mu), r) in src.iter().zip(dst).zip(out.iter_mut()) {
        *r = hom::project(g, rho).map_or(f64::INFINITY, |p| (p - mu).norm_squared());
    }
}

/// How well a model fits by the robust method's own criterion, compared lexicographically,
/// smaller is better.
type Score = (f64, f64);

/// Re-fits the best sample's model `g` on its inliers by the normalized DLT (always), then again
/// on the re-fit's inliers while they change and the method's score does not get worse (at most
/// [`MAX_REFITS`] times). `evaluate` gives a model's inliers and score. Returns the last accepted
/// re-fit (or `g` itself if the first re-fit fails) with its own inliers.
fn refit(
    src: &[Vector2<f64>],
    dst: &[Vector2<f64>],
    g: &Matrix3<f64>,
    mut evaluate: impl FnMut(&Matrix3<f64>, &mut [f64]) -> (Vec<bool>, Score),
    r2: &mut [f64],
    iterations: usize,
) -> RobustFit {
    let (mut fitted_on, _) = evaluate(g, r2);
    let mut matrix = fit_subset(src, dst, &fitted_on).unwrap_or(*g);
    let (mut inliers, mut score) = evaluate(&matrix, r2);
    for _ in 0..MAX_REFITS {
        if inliers == fitted_on {
            break; // a fixed point: the matrix is the fit of its own inliers
        }
        let Some(h) = fit_subset(src, dst, &inliers) else {
            break;
        };
        let (h_inliers, h_score) = evaluate(&h, r2);
        if h_score > score {
            break;
        }
        (matrix, fitted_on, inliers, score) = (h, inliers, h_inliers, h_score);
    }
    let inlier_src = src
        .iter()
        .zip(&inliers)
        .filter(|(_, i)| **i)
        .map(|(p, _)| p);
    RobustFit {
        matrix: orient(&matrix, inlier_src),
        inliers,
        iterations,
    }
}

/// The normalized DLT of the correspondences selected by `mask`.
fn fit_subset(src: &[Vector2<f64>], dst: &[Vector2<f64>], mask: &[bool]) -> Option<Matrix3<f64>> {
    let (s, d): (Vec<Vector2<f64>>, Vec<Vector2<f64>>) = src
        .iter()
        .zip(dst)
        .zip(mask)
        .filter(|(_, i)| **i)
        .map(|((s, d), _)| (*s, *d))
        .unzip();
    if s.len() < MIN_POINTS {
        return None;
    }
    solve_normalized(&s, &d)
        .ok()
        .map(|solution| solution.matrix)
}

/// Draws minimal samples: four distinct indices by a partial Fisher–Yates shuffle of a
/// persistent permutation, uniformly over the 4-subsets.
struct Sampler<'a> {
    src: &'a [Vector2<f64>],
    dst: &'a [Vector2<f64>],
    rng: ChaCha8Rng,
    order: Vec<usize>,
    /// Samples drawn so far, degenerate ones included.
    drawn: usize,
}

impl<'a> Sampler<'a> {
    fn new(src: &'a [Vector2<f64>], dst: &'a [Vector2<f64>], seed: u64) -> Self {
        Sampler {
            src,
            dst,
            rng: ChaCha8Rng::seed_from_u64(seed),
            order: (0..src.len()).collect(),
            drawn: 0,
        }
    }

    /// The exact homography of the next sample, `None` if the sample is degenerate or its
    /// homography not representable (an entry overflows, or every entry underflows to 0).
    fn draw(&mut self) -> Option<Matrix3<f64>> {
        self.drawn += 1;
        let n = self.order.len();
        for k in 0..MIN_POINTS {
            let j = self.rng.random_range(k..n);
            self.order.swap(k, j);
        }
        let pick = |points: &[Vector2<f64>]| -> [Vector2<f64>; 4] {
            std::array::from_fn(|k| points[self.order[k]])
        };
        let (s, d) = (pick(self.src), pick(self.dst));
        if !(general_position4(&s) && general_position4(&d)) {
            return None;
        }
        four_point(&s, &d).filter(|g| g.iter().all(|v| v.is_finite()) && g.amax() > 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn adaptive_sample_count_follows_the_formula() {
        // w = 0.5, p = 0.995: log(0.005) / log(1 - 1/16) = 82.1
        assert_eq!(adaptive_samples(0.995, 0.5, 2000), 83);
        assert_eq!(adaptive_samples(0.995, 0.5, 50), 50);
        assert_eq!(adaptive_samples(0.995, 1.0, 2000), 1);
        assert_eq!(adaptive_samples(1.0, 0.9, 2000), 2000);
        assert_eq!(adaptive_samples(0.99, 0.0, 2000), 2000);
    }

    #[test]
    fn lower_median_is_the_middle_or_the_lower_middle_value() {
        let mut scratch = [0.0; 5];
        assert_eq!(lower_median(&[5.0, 1.0, 4.0, 2.0, 3.0], &mut scratch), 3.0);
        let mut scratch = [0.0; 4];
        assert_eq!(lower_median(&[4.0, 1.0, 3.0, 2.0], &mut scratch), 2.0);
    }

    #[test]
    fn lmeds_inlier_rule_uses_rousseeuw_scale() {
        // n = 9: σ = 1.4826 · 2 · √median
        let median: f64 = 4.0;
        let sigma = 1.4826 * 2.0 * median.sqrt();
        let edge = 2.5 * sigma;
        let r2 = [
            0.0,
            1.0,
            4.0,
            4.0,
            4.0,
            9.0,
            (edge * 0.999).powi(2),
            (edge * 1.001).powi(2),
            1e6,
        ];
        let mask = lmeds_inliers(&r2, median, 0.0);
        assert_eq!(
            mask,
            [true, true, true, true, true, true, true, false, false]
        );
    }

    #[test]
    fn sampler_draws_four_distinct_indices() {
        let pts: Vec<Vector2<f64>> = (0..6)
            .map(|k| Vector2::new(k as f64, (k * k) as f64))
            .collect();
        let mut s = Sampler::new(&pts, &pts, 7);
        for _ in 0..200 {
            let _ = s.draw();
            let mut idx = s.order[..4].to_vec();
            idx.sort_unstable();
            idx.dedup();
            assert_eq!(idx.len(), 4);
        }
        assert_eq!(s.drawn, 200);
    }
}
