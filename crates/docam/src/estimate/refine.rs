//! Levenberg–Marquardt refinement of a homography on the geometric error, with an analytic
//! Jacobian.
//!
//! The problem is solved in Hartley-normalized coordinates (see `normalize.rs`), where the nine
//! entries of Ĝ = T_dst G T_src⁻¹ have comparable sensitivities; residuals are scaled back to the
//! caller's units, so the cost minimized is exactly the cost in the caller's units. The scale
//! gauge of G (λG maps like G, Eq. 16) is removed by renormalizing ‖Ĝ‖_F = 1 after every step;
//! the Jacobian is orthogonal to Ĝ, and the Marquardt damping keeps the 9×9 system definite.

use nalgebra::{Matrix3, SMatrix, SVector, Vector2, Vector3};

use super::EstimateError;
use super::normalize::Similarity;
use super::validate::check_structure;

type Matrix9 = SMatrix<f64, 9, 9>;
type Vector9 = SVector<f64, 9>;

/// The geometric error minimized by [`refine`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Cost {
    /// One-sided reprojection error Σ_k ‖P_G\[ρ_k] − μ_k‖² (residuals in `dst` units): the
    /// maximum-likelihood cost when only the image points μ_k are noisy (the default).
    #[default]
    Reprojection,
    /// Symmetric transfer error Σ_k ‖P_G\[ρ_k] − μ_k‖² + ‖P_{G⁻¹}\[μ_k] − ρ_k‖² (Eq. 85 and 89;
    /// forward residuals in `dst` units, backward ones in `src` units): for noise in both sets.
    SymmetricTransfer,
}

/// Options of [`refine`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RefineOptions {
    /// The cost to minimize (default [`Cost::Reprojection`]).
    pub cost: Cost,
    /// The maximum number of Levenberg–Marquardt iterations, each one damped linear solve
    /// (default 100). With 0 the input is returned unchanged.
    pub max_iterations: usize,
    /// Relative stopping tolerance, dimensionless (default 1e-10): stop when an accepted step
    /// lowers the cost by less than this fraction, or when a step changes the unit-norm Ĝ by
    /// less than this.
    pub tolerance: f64,
}

impl Default for RefineOptions {
    fn default() -> Self {
        RefineOptions {
            cost: Cost::Reprojection,
            max_iterations: 100,
            tolerance: 1e-10,
        }
    }
}

/// The result of [`refine`].
#[derive(Debug, Clone, PartialEq)]
pub struct Refinement {
    /// The refined G (unit Frobenius norm, the sign of the input) — or the input itself, unchanged,
    /// when no step lowered the cost.
    pub matrix: Matrix3<f64>,
    /// The number of iterations performed (damped solves, accepted or not).
    pub iterations: usize,
    /// The RMS of the cost at the input G: √(cost / m) with m = n for [`Cost::Reprojection`]
    /// (then it is [`reprojection_rms`](super::reprojection_rms), in `dst` units) and m = 2n for
    /// [`Cost::SymmetricTransfer`] (a mix of `dst` and `src` units).
    pub initial_rms: f64,
    /// The same RMS at the returned matrix; never larger than `initial_rms`.
    pub final_rms: f64,
}

/// Refines the homography `g` (with `dst ≈ P_G[src]`, Eq. 85) by Levenberg–Marquardt on the
/// geometric error `opts.cost`, with an analytic Jacobian. Never returns a matrix with a larger
/// error than `g`. Usually started from [`dlt_normalized`](super::dlt_normalized) or a robust fit
/// (on its inliers).
///
/// # Errors
/// [`EstimateError::LengthMismatch`], [`EstimateError::TooFewPoints`],
/// [`EstimateError::NonFinite`] (a point), [`EstimateError::InvalidOption`] (`tolerance` negative
/// or not finite), [`EstimateError::Degenerate`] when `g` is not finite, maps one of the points
/// `src` to infinity, is singular (with [`Cost::SymmetricTransfer`]), or all points of a set
/// coincide. Collinear or repeated points are accepted: the cost is still defined.
///
/// ```
/// use docam::estimate::{dlt_normalized, refine, RefineOptions};
/// use nalgebra::{Matrix3, Vector2};
/// let truth = Matrix3::new(1.1, 0.2, 30.0, -0.1, 0.9, 20.0, 1e-4, 3e-4, 1.0);
/// let src: Vec<_> = (0..30).map(|k| Vector2::new((k % 6) as f64 * 100.0, (k / 6) as f64 * 90.0)).collect();
/// // the image points, with a deterministic "noise" of up to half a pixel
/// let dst: Vec<_> = src.iter().enumerate()
///     .map(|(k, p)| hom::project(&truth, p).unwrap() + 0.5 * Vector2::new((k as f64 * 1.7).sin(), (k as f64 * 2.3).cos()))
///     .collect();
/// let g = dlt_normalized(&src, &dst)?;
/// let r = refine(&g, &src, &dst, &RefineOptions::default())?;
/// assert!(r.final_rms <= r.initial_rms);
/// assert!(r.final_rms < 0.6);
/// # Ok::<(), docam::estimate::EstimateError>(())
/// ```
pub fn refine(
    g: &Matrix3<f64>,
    src: &[Vector2<f64>],
    dst: &[Vector2<f64>],
    opts: &RefineOptions,
) -> Result<Refinement, EstimateError> {
    check_structure(src, dst)?;
    if !(opts.tolerance >= 0.0 && opts.tolerance.is_finite()) {
        return Err(EstimateError::InvalidOption {
            name: "tolerance",
            value: opts.tolerance,
        });
    }
    if !g.iter().all(|x| x.is_finite()) {
        return Err(EstimateError::Degenerate(
            "the homography to refine has a non-finite entry".into(),
        ));
    }
    let initial_rms = cost_rms(g, src, dst, opts.cost).ok_or_else(|| {
        EstimateError::Degenerate(match opts.cost {
            Cost::Reprojection => "the homography to refine maps a point of src to infinity".into(),
            Cost::SymmetricTransfer => {
                "the homography to refine is singular or maps a point to infinity (src to dst or back)".into()
            }
        })
    })?;
    let unchanged = |iterations| Refinement {
        matrix: *g,
        iterations,
        initial_rms,
        final_rms: initial_rms,
    };

    let coincide = |set| EstimateError::Degenerate(format!("all points of {set} coincide"));
    let t_src = Similarity::of(src).ok_or_else(|| coincide("src"))?;
    let t_dst = Similarity::of(dst).ok_or_else(|| coincide("dst"))?;
    let problem = Problem {
        src: t_src.apply_all(src),
        dst: t_dst.apply_all(dst),
        forward_weight: 1.0 / t_dst.scale,
        backward_weight: 1.0 / t_src.scale,
        cost: opts.cost,
    };
    let start = t_dst.matrix() * g * t_src.inverse_matrix();
    // The cost is defined at `start` in arithmetic (it is at `g`); `None` is rounding at the edge.
    let Some(minimum) = problem.minimize(&(start / start.norm()), opts) else {
        return Ok(unchanged(0));
    };
    let iterations = minimum.iterations;
    if minimum.accepted == 0 {
        return Ok(unchanged(iterations));
    }
    let mut matrix = t_dst.inverse_matrix() * minimum.matrix * t_src.matrix();
    matrix /= matrix.norm();
    if matrix.dot(g) < 0.0 {
        matrix = -matrix;
    }
    // The cost was lowered in the normalized frame, which equals the caller's cost exactly in
    // arithmetic; recheck in the caller's frame so that rounding can never make it worse.
    match cost_rms(&matrix, src, dst, opts.cost) {
        Some(final_rms) if final_rms <= initial_rms => Ok(Refinement {
            matrix,
            iterations,
            initial_rms,
            final_rms,
        }),
        _ => Ok(unchanged(iterations)),
    }
}

/// √(cost / m) of [`Refinement::initial_rms`] in the caller's frame; `None` when undefined.
fn cost_rms(
    g: &Matrix3<f64>,
    src: &[Vector2<f64>],
    dst: &[Vector2<f64>],
    cost: Cost,
) -> Option<f64> {
    let mut sum = 0.0;
    for (rho, mu) in src.iter().zip(dst) {
        sum += (hom::project(g, rho)? - mu).norm_squared();
    }
    let m = match cost {
        Cost::Reprojection => src.len(),
        Cost::SymmetricTransfer => {
            let g_inv = g.try_inverse()?;
            for (rho, mu) in src.iter().zip(dst) {
                sum += (hom::project(&g_inv, mu)? - rho).norm_squared();
            }
            2 * src.len()
        }
    };
    let rms = (sum / m as f64).sqrt();
    rms.is_finite().then_some(rms)
}

/// The least-squares problem in the normalized frame. A residual of the caller's frame is the
/// normalized one times `forward_weight` = 1 / s_dst (in `dst`) or `backward_weight` = 1 / s_src
/// (in `src`), s the scales of the two similarities.
struct Problem {
    src: Vec<Vector2<f64>>,
    dst: Vec<Vector2<f64>>,
    forward_weight: f64,
    backward_weight: f64,
    cost: Cost,
}

/// Residuals (up to 4) and their Jacobian rows with respect to the entries of G, row-major
/// (g_11, g_12, …, g_33), of one correspondence.
#[derive(Debug, Clone, Copy, Default)]
struct PointTerms {
    rows: usize,
    residuals: [f64; 4],
    jacobian: [[f64; 9]; 4],
}

/// The outcome of [`Problem::minimize`].
struct Minimum {
    /// The last accepted Ĝ (`start` if none was), unit Frobenius norm.
    matrix: Matrix3<f64>,
    /// Steps that lowered the cost.
    accepted: usize,
    /// Damped solves performed.
    iterations: usize,
}

/// The Marquardt damping starts at this fraction of diag(JᵀJ) and stays within these bounds.
const LAMBDA_START: f64 = 1e-3;
const LAMBDA_MIN: f64 = 1e-12;
const LAMBDA_MAX: f64 = 1e12;

impl Problem {
    /// The residuals of one correspondence at G (and G⁻¹ for the symmetric cost), with their
    /// analytic Jacobian. With y = G H\[ρ] = (a, b, w) and P_G\[ρ] = (u, v) = (a/w, b/w):
    /// ∂u/∂ḡ_1 = H\[ρ]ᵀ/w, ∂u/∂ḡ_3 = −u H\[ρ]ᵀ/w, ∂v/∂ḡ_2 = H\[ρ]ᵀ/w, ∂v/∂ḡ_3 = −v H\[ρ]ᵀ/w.
    /// Backward, with M = G⁻¹, z = M H\[μ], ρ' = H⁻¹\[z] and dM = −M dG M:
    /// ∂ρ'/∂g_ij = −(z_j / z_3) (M_{1i} − ρ'_x M_{3i}, M_{2i} − ρ'_y M_{3i}) (1-based indices).
    /// `None` when a point goes to infinity.
    fn point_terms(
        &self,
        g: &Matrix3<f64>,
        g_inv: Option<&Matrix3<f64>>,
        rho: &Vector2<f64>,
        mu: &Vector2<f64>,
    ) -> Option<PointTerms> {
        let mut t = PointTerms::default();
        let h = Vector3::new(rho.x, rho.y, 1.0);
        let y = g * h;
        let w = y.z;
        let (u, v) = (y.x / w, y.y / w);
        if !(u.is_finite() && v.is_finite()) {
            return None;
        }
        let wf = self.forward_weight;
        t.residuals[0] = wf * (u - mu.x);
        t.residuals[1] = wf * (v - mu.y);
        for j in 0..3 {
            let hj = wf * h[j] / w;
            t.jacobian[0][j] = hj;
            t.jacobian[0][6 + j] = -u * hj;
            t.jacobian[1][3 + j] = hj;
            t.jacobian[1][6 + j] = -v * hj;
        }
        t.rows = 2;
        if let Some(m) = g_inv {
            let z = m * Vector3::new(mu.x, mu.y, 1.0);
            let (px, py) = (z.x / z.z, z.y / z.z);
            if !(px.is_finite() && py.is_finite()) {
                return None;
            }
            let wb = self.backward_weight;
            t.residuals[2] = wb * (px - rho.x);
            t.residuals[3] = wb * (py - rho.y);
            for i in 0..3 {
                let cx = m[(0, i)] - px * m[(2, i)];
                let cy = m[(1, i)] - py * m[(2, i)];
                for j in 0..3 {
                    let f = -wb * z[j] / z.z;
                    t.jacobian[2][3 * i + j] = f * cx;
                    t.jacobian[3][3 * i + j] = f * cy;
                }
            }
            t.rows = 4;
        }
        Some(t)
    }

    /// G⁻¹ when the cost needs it: `Some(None)` for the one-sided cost, `None` when singular.
    fn inverse_if_needed(&self, g: &Matrix3<f64>) -> Option<Option<Matrix3<f64>>> {
        match self.cost {
            Cost::Reprojection => Some(None),
            Cost::SymmetricTransfer => g.try_inverse().map(Some),
        }
    }

    /// The cost Σ r² at G; `None` when undefined.
    fn cost_at(&self, g: &Matrix3<f64>) -> Option<f64> {
        let g_inv = self.inverse_if_needed(g)?;
        let mut sum = 0.0;
        for (rho, mu) in self.src.iter().zip(&self.dst) {
            let t = self.point_terms(g, g_inv.as_ref(), rho, mu)?;
            sum += t.residuals[..t.rows].iter().map(|r| r * r).sum::<f64>();
        }
        sum.is_finite().then_some(sum)
    }

    /// JᵀJ, Jᵀr and the cost Σ r² at G, accumulated point by point (J is never stored).
    fn linearize(&self, g: &Matrix3<f64>) -> Option<(Matrix9, Vector9, f64)> {
        let g_inv = self.inverse_if_needed(g)?;
        let mut jtj = Matrix9::zeros();
        let mut jtr = Vector9::zeros();
        let mut cost = 0.0;
        for (rho, mu) in self.src.iter().zip(&self.dst) {
            let t = self.point_terms(g, g_inv.as_ref(), rho, mu)?;
            for (row, r) in t.jacobian[..t.rows].iter().zip(&t.residuals) {
                let j = Vector9::from_row_slice(row);
                jtj.ger(1.0, &j, &j, 1.0);
                jtr.axpy(*r, &j, 1.0);
                cost += r * r;
            }
        }
        (cost.is_finite() && jtj.iter().all(|x| x.is_finite())).then_some((jtj, jtr, cost))
    }

    /// Levenberg–Marquardt from the unit-norm `start`; `None` when the cost is undefined there.
    fn minimize(&self, start: &Matrix3<f64>, opts: &RefineOptions) -> Option<Minimum> {
        let (mut jtj, mut jtr, mut cost) = self.linearize(start)?;
        let mut g = *start;
        let mut lambda = LAMBDA_START;
        let mut accepted = 0;
        let mut iterations = 0;
        while iterations < opts.max_iterations && cost > 0.0 {
            iterations += 1;
            let max_diag = (0..9).map(|k| jtj[(k, k)]).fold(0.0, f64::max);
            let mut a = jtj;
            for k in 0..9 {
                a[(k, k)] += lambda * jtj[(k, k)].max(1e-12 * max_diag);
            }
            let Some(chol) = a.cholesky() else {
                lambda *= 10.0;
                if lambda > LAMBDA_MAX {
                    break;
                }
                continue;
            };
            let delta = chol.solve(&(-jtr));
            let candidate = g + Matrix3::from_row_iterator(delta.iter().copied());
            let candidate = candidate / candidate.norm();
            let step = (candidate - g).norm();
            match self.cost_at(&candidate) {
                Some(c) if c < cost => {
                    let decrease = (cost - c) / cost;
                    let Some(linear) = self.linearize(&candidate) else {
                        break;
                    };
                    (jtj, jtr, cost) = linear;
                    g = candidate;
                    accepted += 1;
                    lambda = (lambda / 10.0).max(LAMBDA_MIN);
                    if decrease <= opts.tolerance || step <= opts.tolerance {
                        break;
                    }
                }
                _ => {
                    lambda *= 10.0;
                    if step <= opts.tolerance || lambda > LAMBDA_MAX {
                        break;
                    }
                }
            }
        }
        Some(Minimum {
            matrix: g,
            accepted,
            iterations,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn problem(cost: Cost) -> Problem {
        Problem {
            src: Vec::new(),
            dst: Vec::new(),
            forward_weight: 0.7,
            backward_weight: 1.3,
            cost,
        }
    }

    /// Central differences of the residuals of `point_terms` with respect to g_ij.
    fn numeric_jacobian(
        p: &Problem,
        g: &Matrix3<f64>,
        rho: &Vector2<f64>,
        mu: &Vector2<f64>,
    ) -> [[f64; 9]; 4] {
        let residuals = |g: &Matrix3<f64>| {
            let inv = p.inverse_if_needed(g).expect("invertible");
            p.point_terms(g, inv.as_ref(), rho, mu)
                .expect("finite")
                .residuals
        };
        let mut jac = [[0.0; 9]; 4];
        for k in 0..9 {
            let h = 1e-6;
            let mut plus = *g;
            let mut minus = *g;
            plus[(k / 3, k % 3)] += h;
            minus[(k / 3, k % 3)] -= h;
            let (rp, rm) = (residuals(&plus), residuals(&minus));
            for r in 0..4 {
                jac[r][k] = (rp[r] - rm[r]) / (2.0 * h);
            }
        }
        jac
    }

    #[test]
    fn analytic_jacobian_matches_central_differences_for_both_costs() {
        let g = Matrix3::new(0.8, -0.2, 0.1, 0.15, 0.9, -0.3, 0.05, -0.12, 1.1);
        let cases = [
            (Vector2::new(0.3, -0.7), Vector2::new(0.25, -0.6)),
            (Vector2::new(-1.2, 0.4), Vector2::new(-0.9, 0.5)),
            (Vector2::new(1.5, 1.1), Vector2::new(1.2, 0.7)),
        ];
        for cost in [Cost::Reprojection, Cost::SymmetricTransfer] {
            let p = problem(cost);
            let inv = p.inverse_if_needed(&g).expect("invertible");
            for (rho, mu) in &cases {
                let t = p.point_terms(&g, inv.as_ref(), rho, mu).expect("finite");
                assert_eq!(t.rows, if cost == Cost::Reprojection { 2 } else { 4 });
                let numeric = numeric_jacobian(&p, &g, rho, mu);
                for (r, (analytic, numeric)) in
                    t.jacobian.iter().zip(&numeric).take(t.rows).enumerate()
                {
                    for (k, (&a, &n)) in analytic.iter().zip(numeric).enumerate() {
                        assert!(
                            (a - n).abs() <= 1e-7 * (1.0 + n.abs()),
                            "{cost:?} row {r} entry {k}: analytic {a}, numeric {n}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn jacobian_is_orthogonal_to_g_because_the_residuals_are_scale_invariant() {
        let g = Matrix3::new(0.8, -0.2, 0.1, 0.15, 0.9, -0.3, 0.05, -0.12, 1.1);
        let gv = Vector9::from_iterator(g.transpose().iter().copied()); // row-major
        let p = problem(Cost::SymmetricTransfer);
        let inv = p.inverse_if_needed(&g).expect("invertible");
        let t = p
            .point_terms(
                &g,
                inv.as_ref(),
                &Vector2::new(0.4, 0.2),
                &Vector2::new(0.1, 0.3),
            )
            .expect("finite");
        for row in &t.jacobian {
            assert!(Vector9::from_row_slice(row).dot(&gv).abs() < 1e-12);
        }
    }
}
