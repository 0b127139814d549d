//! Levenberg–Marquardt refinement of intrinsics, distortion and every view's pose on the
//! reprojection error, with an analytic Jacobian and the block-arrow structure of the normal
//! equations solved by the Schur complement on the shared (intrinsic) block.
//!
//! Parameters. The camera is the full vector `[fx, fy, skew, cx, cy, k1, k2, p1, p2, k3]`
//! (pixels, then dimensionless); the free intrinsic parameters are a linear map of it
//! (`full = base + E δ`, one column of E per free parameter), which expresses fixed parameters
//! (no column) and a fixed aspect ratio (one column e_fx + a e_fy). A view's pose maps the board
//! to the camera, p_c = R p + t; R is updated multiplicatively, R ← exp(\[δ\]_×) R, so its
//! Jacobian at δ = 0 is −\[R p\]_× (no singularity), and stored as a rotation (its Rodrigues
//! vector is reported).

use nalgebra::{
    DMatrix, DVector, Dyn, Matrix2, Matrix3, Matrix6, OMatrix, Rotation3, SMatrix, SVector, U6,
    Vector2, Vector3, Vector6,
};

use super::{CalibError, PlanarView};
use crate::camera::Distortion;

/// Index of each parameter in the full camera vector.
pub(crate) const FX: usize = 0;
pub(crate) const FY: usize = 1;
pub(crate) const SKEW: usize = 2;
pub(crate) const CX: usize = 3;
pub(crate) const CY: usize = 4;
/// Index of k1; k2, p1, p2, k3 follow (OpenCV's order).
pub(crate) const K1: usize = 5;
/// Length of the full camera vector.
pub(crate) const FULL: usize = 10;

/// The full camera vector.
pub(crate) type CameraVector = [f64; FULL];
type Row10 = SMatrix<f64, 2, FULL>;
type Jac6 = SMatrix<f64, 2, 6>;

/// A view's pose, board → camera: p_c = R p + t.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Pose {
    pub rotation: Rotation3<f64>,
    pub translation: Vector3<f64>,
}

/// The distortion of a camera vector.
pub(crate) fn distortion_of(c: &CameraVector) -> Distortion {
    Distortion {
        k1: c[K1],
        k2: c[K1 + 1],
        p1: c[K1 + 2],
        p2: c[K1 + 3],
        k3: c[K1 + 4],
    }
}

/// The pixel of the board point `p` (plane z = 0) seen in view `pose` by camera `c`, with the
/// Jacobians with respect to the full camera vector (2×10) and to the pose (2×6: rotation
/// increment δ, then t). `None` when the point is not in front of the camera.
pub(crate) fn project(
    c: &CameraVector,
    pose: &Pose,
    p: &Vector2<f64>,
) -> Option<(Vector2<f64>, Row10, Jac6)> {
    let rp = pose.rotation * Vector3::new(p.x, p.y, 0.0);
    let pc = rp + pose.translation;
    if pc.z.is_nan() || pc.z <= 0.0 {
        return None;
    }
    let inv_z = 1.0 / pc.z;
    let x = Vector2::new(pc.x * inv_z, pc.y * inv_z);
    let distortion = distortion_of(c);
    let (xd, d_xd_x) = distortion.distort_with_jacobian(&x);
    let (fx, fy, skew) = (c[FX], c[FY], c[SKEW]);
    let pixel = Vector2::new(fx * xd.x + skew * xd.y + c[CX], fy * xd.y + c[CY]);
    let kp = Matrix2::new(fx, skew, 0.0, fy);

    let mut j_camera = Row10::zeros();
    j_camera[(0, FX)] = xd.x;
    j_camera[(0, SKEW)] = xd.y;
    j_camera[(0, CX)] = 1.0;
    j_camera[(1, FY)] = xd.y;
    j_camera[(1, CY)] = 1.0;
    for (k, b) in distortion_basis(&x).iter().enumerate() {
        let column = kp * b;
        j_camera[(0, K1 + k)] = column.x;
        j_camera[(1, K1 + k)] = column.y;
    }

    let d_x_pc = SMatrix::<f64, 2, 3>::new(inv_z, 0.0, -x.x * inv_z, 0.0, inv_z, -x.y * inv_z);
    let chain = kp * d_xd_x * d_x_pc; // ∂pixel/∂p_c, 2×3
    let mut j_pose = Jac6::zeros();
    j_pose
        .fixed_view_mut::<2, 3>(0, 0)
        .copy_from(&(chain * -cross(&rp)));
    j_pose.fixed_view_mut::<2, 3>(0, 3).copy_from(&chain);
    Some((pixel, j_camera, j_pose))
}

/// ∂x_d/∂(k1, k2, p1, p2, k3) at the normalized point `x`: the displacement each coefficient
/// makes per unit (the distortion is linear in its coefficients).
pub(crate) fn distortion_basis(x: &Vector2<f64>) -> [Vector2<f64>; 5] {
    let r2 = x.norm_squared();
    let (u, v) = (x.x, x.y);
    [
        Vector2::new(u * r2, v * r2),
        Vector2::new(u * r2 * r2, v * r2 * r2),
        Vector2::new(2.0 * u * v, r2 + 2.0 * v * v),
        Vector2::new(r2 + 2.0 * u * u, 2.0 * u * v),
        Vector2::new(u * r2 * r2 * r2, v * r2 * r2 * r2),
    ]
}

/// \[a\]_×.
fn cross(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// The pose after the increment `step` (rotation increment, then translation).
pub(crate) fn apply_pose_step(pose: &Pose, step: &Vector6<f64>) -> Pose {
    let delta = Rotation3::new(Vector3::new(step[0], step[1], step[2]));
    Pose {
        rotation: Rotation3::from_matrix_unchecked(orthonormalize(
            &(delta * pose.rotation).into_inner(),
        )),
        translation: pose.translation + Vector3::new(step[3], step[4], step[5]),
    }
}

/// The nearest rotation (keeps products of many updates orthonormal).
fn orthonormalize(m: &Matrix3<f64>) -> Matrix3<f64> {
    let svd = m.svd(true, true);
    match (svd.u, svd.v_t) {
        (Some(u), Some(v_t)) => u * v_t,
        _ => *m,
    }
}

/// The free intrinsic parameters: `full = base + Σ_j columns[j] δ_j`.
#[derive(Debug, Clone)]
pub(crate) struct Parametrization {
    /// One column (in the full camera vector) per free parameter.
    pub columns: Vec<CameraVector>,
}

impl Parametrization {
    fn count(&self) -> usize {
        self.columns.len()
    }

    fn apply(&self, c: &CameraVector, step: &[f64]) -> CameraVector {
        let mut out = *c;
        for (column, &s) in self.columns.iter().zip(step) {
            for (o, &e) in out.iter_mut().zip(column) {
                *o += e * s;
            }
        }
        out
    }

    /// E, the 10 × p matrix of the columns.
    fn matrix(&self) -> DMatrix<f64> {
        DMatrix::from_fn(FULL, self.count(), |k, j| self.columns[j][k])
    }
}

/// Options of the refinement.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LmSettings {
    pub max_iterations: usize,
    pub tolerance: f64,
}

/// The refined model and what the statistics need.
#[derive(Debug, Clone)]
pub(crate) struct LmResult {
    pub camera: CameraVector,
    pub poses: Vec<Pose>,
    pub iterations: usize,
    pub converged: bool,
    /// Per view, the sum of squared residuals (px²).
    pub view_ssr: Vec<f64>,
    /// (JᵀJ)^-1 of the free intrinsic parameters at the optimum (the inverse of the undamped
    /// Schur complement), or `None` when it is singular.
    pub intrinsic_inverse: Option<DMatrix<f64>>,
}

/// Normal equations of the block-arrow system at one point of the parameter space.
struct Normal {
    u: DMatrix<f64>,
    b_i: DVector<f64>,
    v: Vec<Matrix6<f64>>,
    w: Vec<OMatrix<f64, Dyn, U6>>,
    b_p: Vec<Vector6<f64>>,
}

/// Sum of squared residuals per view, or `None` when a point is behind a camera.
fn view_ssr(c: &CameraVector, poses: &[Pose], views: &[PlanarView]) -> Option<Vec<f64>> {
    views
        .iter()
        .zip(poses)
        .map(|(view, pose)| {
            view.board
                .iter()
                .zip(&view.image)
                .try_fold(0.0, |acc, (p, mu)| {
                    let pixel = project_only(c, pose, p)?;
                    Some(acc + (pixel - mu).norm_squared())
                })
        })
        .collect::<Option<Vec<f64>>>()
        .filter(|v| v.iter().all(|x| x.is_finite()))
}

/// The pixel alone (no Jacobian).
pub(crate) fn project_only(
    c: &CameraVector,
    pose: &Pose,
    p: &Vector2<f64>,
) -> Option<Vector2<f64>> {
    let pc = pose.rotation * Vector3::new(p.x, p.y, 0.0) + pose.translation;
    if pc.z.is_nan() || pc.z <= 0.0 {
        return None;
    }
    let xd = distortion_of(c).distort(&Vector2::new(pc.x / pc.z, pc.y / pc.z));
    Some(Vector2::new(
        c[FX] * xd.x + c[SKEW] * xd.y + c[CX],
        c[FY] * xd.y + c[CY],
    ))
}

/// The normal equations, accumulated on the entries of the full camera vector that some free
/// parameter moves (plain loops over the upper triangle per point) and reduced to the free
/// parameters once: U = Eᵀ U_full E, W_j = Eᵀ W_full,j, b = Eᵀ b_full.
fn normal_equations(
    c: &CameraVector,
    poses: &[Pose],
    views: &[PlanarView],
    param: &Parametrization,
) -> Option<Normal> {
    let e = param.matrix();
    let e_t = e.transpose();
    let active: Vec<usize> = (0..FULL)
        .filter(|&k| param.columns.iter().any(|col| col[k] != 0.0))
        .collect();
    let mut u_full = [[0.0; FULL]; FULL];
    let mut b_full = [0.0; FULL];
    let mut v = Vec::with_capacity(views.len());
    let mut w = Vec::with_capacity(views.len());
    let mut b_p = Vec::with_capacity(views.len());
    for (view, pose) in views.iter().zip(poses) {
        let mut v_j = [[0.0; 6]; 6];
        let mut w_full = [[0.0; 6]; FULL];
        let mut b_j = [0.0; 6];
        for (point, mu) in view.board.iter().zip(&view.image) {
            let (pixel, j_camera, j_pose) = project(c, pose, point)?;
            let r = pixel - mu;
            let (a, b): ([f64; FULL], [f64; FULL]) = (
                std::array::from_fn(|k| j_camera[(0, k)]),
                std::array::from_fn(|k| j_camera[(1, k)]),
            );
            let (pc, pd): ([f64; 6], [f64; 6]) = (
                std::array::from_fn(|k| j_pose[(0, k)]),
                std::array::from_fn(|k| j_pose[(1, k)]),
            );
            for (n, &i) in active.iter().enumerate() {
                let row = &mut u_full[i];
                for &j in &active[n..] {
                    row[j] += a[i] * a[j] + b[i] * b[j];
                }
                let w_row = &mut w_full[i];
                for k in 0..6 {
                    w_row[k] += a[i] * pc[k] + b[i] * pd[k];
                }
                b_full[i] -= a[i] * r.x + b[i] * r.y;
            }
            for k in 0..6 {
                for l in k..6 {
                    v_j[k][l] += pc[k] * pc[l] + pd[k] * pd[l];
                }
                b_j[k] -= pc[k] * r.x + pd[k] * r.y;
            }
        }
        let v_j = Matrix6::from_fn(|k, l| if k <= l { v_j[k][l] } else { v_j[l][k] });
        v.push(v_j);
        w.push(&e_t * SMatrix::<f64, FULL, 6>::from_fn(|i, k| w_full[i][k]));
        b_p.push(Vector6::from_column_slice(&b_j));
    }
    let u_full =
        SMatrix::<f64, FULL, FULL>::from_fn(
            |i, j| if i <= j { u_full[i][j] } else { u_full[j][i] },
        );
    let u = &e_t * u_full * &e;
    let b_i = &e_t * SVector::<f64, FULL>::from_column_slice(&b_full);
    Some(Normal { u, b_i, v, w, b_p })
}

/// The intrinsic step, the pose steps and the Schur complement.
type SchurSolution = (DVector<f64>, Vec<Vector6<f64>>, DMatrix<f64>);

/// Solves the damped block-arrow system (Marquardt: the diagonal scaled by 1 + λ) by the Schur
/// complement on the intrinsic block. Returns the intrinsic step, the pose steps and the
/// Schur complement (with λ = 0, the intrinsic block of (JᵀJ)^-1 is its inverse).
fn solve(normal: &Normal, lambda: f64) -> Option<SchurSolution> {
    let p = normal.u.nrows();
    let mut s = normal.u.clone();
    for a in 0..p {
        s[(a, a)] *= 1.0 + lambda;
    }
    let mut rhs = normal.b_i.clone();
    let mut v_inverses = Vec::with_capacity(normal.v.len());
    for ((v_j, w_j), b_j) in normal.v.iter().zip(&normal.w).zip(&normal.b_p) {
        let mut damped = *v_j;
        for k in 0..6 {
            damped[(k, k)] *= 1.0 + lambda;
        }
        let v_inv = damped.cholesky()?.inverse();
        let w_v_inv = w_j * v_inv; // p×6
        s -= &w_v_inv * w_j.transpose();
        rhs -= &w_v_inv * b_j;
        v_inverses.push(v_inv);
    }
    let step_i = if p == 0 {
        DVector::zeros(0)
    } else {
        s.clone().cholesky()?.solve(&rhs)
    };
    let steps_p = normal
        .v
        .iter()
        .zip(&normal.w)
        .zip(&normal.b_p)
        .zip(&v_inverses)
        .map(|(((_, w_j), b_j), v_inv)| {
            let wt_step: Vector6<f64> =
                Vector6::from_iterator((w_j.transpose() * &step_i).iter().copied());
            v_inv * (b_j - wt_step)
        })
        .collect();
    let all_finite = step_i.iter().all(|x| x.is_finite());
    all_finite.then_some((step_i, steps_p, s))
}

/// Levenberg–Marquardt from `camera`, `poses` on the views' reprojection error.
pub(crate) fn refine(
    camera: CameraVector,
    poses: Vec<Pose>,
    views: &[PlanarView],
    param: &Parametrization,
    settings: LmSettings,
) -> Result<LmResult, CalibError> {
    let mut camera = camera;
    let mut poses = poses;
    let mut ssr = view_ssr(&camera, &poses, views).ok_or_else(|| {
        CalibError::Refinement("the initial estimate puts a board point behind the camera".into())
    })?;
    let mut cost: f64 = ssr.iter().sum();
    let points: usize = views.iter().map(|v| v.board.len()).sum();
    let mut lambda = 1e-3;
    let mut iterations = 0;
    let mut converged = false;
    'outer: while iterations < settings.max_iterations {
        let normal = normal_equations(&camera, &poses, views, param)
            .ok_or_else(|| CalibError::Refinement("a board point went behind the camera".into()))?;
        loop {
            if iterations >= settings.max_iterations {
                break 'outer;
            }
            iterations += 1;
            let Some((step_i, steps_p, _)) = solve(&normal, lambda) else {
                lambda *= 10.0;
                if lambda > 1e16 {
                    return Err(CalibError::Refinement(
                        "the normal equations are singular".into(),
                    ));
                }
                continue;
            };
            let new_camera = param.apply(&camera, step_i.as_slice());
            let new_poses: Vec<Pose> = poses
                .iter()
                .zip(&steps_p)
                .map(|(pose, s)| apply_pose_step(pose, s))
                .collect();
            // Effect of the step in pixels, from the diagonal of JᵀJ.
            let effect: f64 = step_i
                .iter()
                .enumerate()
                .map(|(a, d)| normal.u[(a, a)] * d * d)
                .sum::<f64>()
                + normal
                    .v
                    .iter()
                    .zip(&steps_p)
                    .map(|(v_j, s)| (0..6).map(|k| v_j[(k, k)] * s[k] * s[k]).sum::<f64>())
                    .sum::<f64>();
            let tiny_step = effect <= 1e-24 * points as f64;
            match view_ssr(&new_camera, &new_poses, views) {
                Some(new_ssr) if new_ssr.iter().sum::<f64>() < cost => {
                    let new_cost: f64 = new_ssr.iter().sum();
                    let small_gain = cost - new_cost <= settings.tolerance * cost;
                    camera = new_camera;
                    poses = new_poses;
                    ssr = new_ssr;
                    cost = new_cost;
                    lambda = (lambda / 10.0).max(1e-12);
                    if small_gain || tiny_step {
                        converged = true;
                        break 'outer;
                    }
                    continue 'outer;
                }
                _ => {
                    if tiny_step || lambda > 1e12 {
                        converged = true;
                        break 'outer;
                    }
                    lambda *= 10.0;
                }
            }
        }
    }
    let intrinsic_inverse = normal_equations(&camera, &poses, views, param)
        .and_then(|normal| solve(&normal, 0.0))
        .and_then(|(_, _, s)| {
            if s.nrows() == 0 {
                Some(s)
            } else {
                s.cholesky().map(|c| c.inverse())
            }
        });
    Ok(LmResult {
        camera,
        poses,
        iterations,
        converged,
        view_ssr: ssr,
        intrinsic_inverse,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_camera() -> CameraVector {
        [
            820.0, 790.0, 1.5, 330.0, 250.0, -0.28, 0.11, 1.2e-3, -8e-4, -0.03,
        ]
    }

    fn sample_pose() -> Pose {
        Pose {
            rotation: Rotation3::from_euler_angles(0.4, -0.3, 0.2),
            translation: Vector3::new(-0.2, 0.1, 2.5),
        }
    }

    #[test]
    fn analytic_jacobian_matches_central_differences() {
        let c = sample_camera();
        let pose = sample_pose();
        for p in [
            Vector2::new(0.3, -0.2),
            Vector2::new(-0.5, 0.6),
            Vector2::new(0.0, 0.0),
        ] {
            let (pixel, j_camera, j_pose) = project(&c, &pose, &p).unwrap();
            assert!((pixel - project_only(&c, &pose, &p).unwrap()).norm() < 1e-12);
            for k in 0..FULL {
                let h = 1e-6 * c[k].abs().max(1.0);
                let (mut plus, mut minus) = (c, c);
                plus[k] += h;
                minus[k] -= h;
                let numeric = (project_only(&plus, &pose, &p).unwrap()
                    - project_only(&minus, &pose, &p).unwrap())
                    / (2.0 * h);
                let analytic = Vector2::new(j_camera[(0, k)], j_camera[(1, k)]);
                assert!(
                    (analytic - numeric).norm() < 1e-6 * (1.0 + analytic.norm()),
                    "camera {k}: {analytic} vs {numeric}"
                );
            }
            for k in 0..6 {
                let h = 1e-7;
                let mut step = Vector6::zeros();
                step[k] = h;
                let plus = project_only(&c, &apply_pose_step(&pose, &step), &p).unwrap();
                let minus = project_only(&c, &apply_pose_step(&pose, &-step), &p).unwrap();
                let numeric = (plus - minus) / (2.0 * h);
                let analytic = Vector2::new(j_pose[(0, k)], j_pose[(1, k)]);
                assert!(
                    (analytic - numeric).norm() < 1e-5 * (1.0 + analytic.norm()),
                    "pose {k}: {analytic} vs {numeric}"
                );
            }
        }
    }

    #[test]
    fn points_behind_the_camera_have_no_projection() {
        let pose = Pose {
            rotation: Rotation3::identity(),
            translation: Vector3::new(0.0, 0.0, -1.0),
        };
        assert!(project(&sample_camera(), &pose, &Vector2::new(0.1, 0.1)).is_none());
    }

    #[test]
    fn schur_step_equals_the_dense_gauss_newton_step() {
        let truth = sample_camera();
        let poses = vec![
            sample_pose(),
            Pose {
                rotation: Rotation3::from_euler_angles(-0.3, 0.35, 1.0),
                translation: Vector3::new(0.1, -0.2, 3.0),
            },
        ];
        let views: Vec<PlanarView> = poses
            .iter()
            .enumerate()
            .map(|(j, pose)| {
                let board: Vec<Vector2<f64>> = (0..20)
                    .map(|k| {
                        Vector2::new(f64::from(k % 5) * 0.1 - 0.2, f64::from(k / 5) * 0.1 - 0.15)
                    })
                    .collect();
                let image = board
                    .iter()
                    .enumerate()
                    .map(|(k, p)| {
                        project_only(&truth, pose, p).unwrap()
                            + Vector2::new((k as f64 + j as f64).sin(), (k as f64 * 1.3).cos())
                    })
                    .collect();
                PlanarView { board, image }
            })
            .collect();
        let param = Parametrization {
            columns: (0..FULL)
                .filter(|&k| k != SKEW)
                .map(|k| {
                    let mut e = [0.0; FULL];
                    e[k] = 1.0;
                    e
                })
                .collect(),
        };
        let normal = normal_equations(&truth, &poses, &views, &param).unwrap();
        let (step_i, steps_p, _) = solve(&normal, 0.0).unwrap();
        // Dense J, rows 2 per point, columns: free intrinsics then 6 per view.
        let p = param.columns.len();
        let n: usize = views.iter().map(|v| v.board.len()).sum();
        let mut j = DMatrix::zeros(2 * n, p + 6 * views.len());
        let mut r = DVector::zeros(2 * n);
        let mut row = 0;
        let e = param.matrix();
        for (v, (view, pose)) in views.iter().zip(&poses).enumerate() {
            for (pt, mu) in view.board.iter().zip(&view.image) {
                let (pixel, jc, jp) = project(&truth, pose, pt).unwrap();
                let ji = DMatrix::from_fn(2, FULL, |r, c| jc[(r, c)]) * &e;
                for a in 0..p {
                    j[(row, a)] = ji[(0, a)];
                    j[(row + 1, a)] = ji[(1, a)];
                }
                for k in 0..6 {
                    j[(row, p + 6 * v + k)] = jp[(0, k)];
                    j[(row + 1, p + 6 * v + k)] = jp[(1, k)];
                }
                r[row] = pixel.x - mu.x;
                r[row + 1] = pixel.y - mu.y;
                row += 2;
            }
        }
        let dense = (j.transpose() * &j)
            .lu()
            .solve(&(-(j.transpose() * r)))
            .unwrap();
        for a in 0..p {
            assert!(
                (dense[a] - step_i[a]).abs() < 1e-7 * (1.0 + dense[a].abs()),
                "intrinsic {a}"
            );
        }
        for (v, s) in steps_p.iter().enumerate() {
            for k in 0..6 {
                assert!(
                    (dense[p + 6 * v + k] - s[k]).abs() < 1e-7 * (1.0 + s[k].abs()),
                    "view {v} pose {k}"
                );
            }
        }
    }
}
