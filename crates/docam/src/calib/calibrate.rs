//! The calibration pipeline: homographies, the closed form, Levenberg–Marquardt, statistics.

use nalgebra::{Matrix3, Rotation3, Vector2, Vector3};

use super::closed_form::{closed_form, focal_only, minimum_views, pose_from_homography};
use super::lm::{
    self, CX, CY, CameraVector, FULL, FX, FY, K1, LmResult, LmSettings, Parametrization, Pose, SKEW,
};
use super::{
    CalibError, CalibWarning, Calibration, CalibrationOptions, ParameterStdDev, PlanarView,
    ViewResult,
};
use crate::camera::{Intrinsics, LensCamera, NormalizedFrame};
use crate::estimate::dlt_normalized;

/// Relative σ above which a parameter is reported as poorly determined (fx, fy: σ/f; cx, cy,
/// skew: σ/fx).
const RELATIVE_SIGMA_LIMIT: f64 = 0.01;
/// A distortion term is poorly determined when σ/|k| exceeds this …
const DISTORTION_RELATIVE_LIMIT: f64 = 0.5;
/// … and 1σ of the whole distortion (all terms, with their correlations) at the farthest image
/// corner exceeds this (pixels).
const DISTORTION_EFFECT_LIMIT_PX: f64 = 0.5;
/// Largest board tilt (degrees) below which the views are too frontal.
const FRONTAL_TILT_DEG: f64 = 10.0;
/// Largest angle between board normals (degrees) below which the views are alike.
const ALIKE_NORMALS_DEG: f64 = 10.0;
/// A view is an outlier when its RMS exceeds this times the median view RMS …
const OUTLIER_FACTOR: f64 = 3.0;
/// … and this many pixels.
const OUTLIER_FLOOR_PX: f64 = 0.1;
/// The halves disagree when the cross-validation RMS exceeds this (pixels) …
const HALVES_LIMIT_PX: f64 = 1.0;
/// … and this times the overall RMS.
const HALVES_FACTOR: f64 = 3.0;
/// The cross-validation grid of pixels, columns × rows.
const GRID: (u32, u32) = (16, 12);
/// Gauss–Newton iterations aligning the two halves' camera frames.
const ALIGN_ITERATIONS: usize = 10;

/// Calibrates a camera from views of a planar target: per view the homography (normalized DLT,
/// on the paper's normalized image units of Eq. 157 for conditioning), the closed-form K of
/// App. B (Eq. 138–147; zero skew unless `options.skew`), each view's pose (Eq. 151–154), then
/// Levenberg–Marquardt on the reprojection error over the free intrinsics, the distortion terms
/// of `options.model` (started from a linear least-squares fit with K and the poses held, Zhang
/// Sec. 3.3, or from zero when that does not help) and every pose, with an analytic Jacobian and the Schur
/// complement of the block-arrow normal equations. `width` × `height` is the image size
/// (pixels).
///
/// When the views defeat the full closed form (W̃ not definite, typically nearly frontal views),
/// the refinement starts instead from the principal point at the image centre, zero skew and the
/// focal lengths of the same constraints, and [`CalibWarning::ClosedFormFailed`] says so.
///
/// The result carries σ of every estimated parameter, per-view and overall RMS, outlier views,
/// the split-half cross-validation figure and warnings (see [`Calibration`], [`CalibWarning`]).
///
/// # Errors
/// [`CalibError::InvalidImageSize`], [`CalibError::InvalidOption`] (a fixed aspect ratio that
/// is not positive, a negative tolerance), [`CalibError::TooFewViews`] (2 with zero skew, 3 with skew),
/// [`CalibError::LengthMismatch`], [`CalibError::TooFewPoints`] (4 per view),
/// [`CalibError::NonFinite`], [`CalibError::TooFewObservations`],
/// [`CalibError::DegenerateHomography`], [`CalibError::DegenerateViews`],
/// [`CalibError::NotPositiveDefinite`], [`CalibError::BoardBehindCamera`],
/// [`CalibError::Refinement`].
///
/// See the [module documentation](super) for an example.
pub fn calibrate(
    views: &[PlanarView],
    width: u32,
    height: u32,
    options: &CalibrationOptions,
) -> Result<Calibration, CalibError> {
    let fit = fit(views, width, height, options)?;
    let views_out = view_results(&fit);
    let (cross_validation_px, cross_validation_max_px) = if options.cross_validate {
        cross_validate(views, &fit, options)
            .map_or((None, None), |(rms, max)| (Some(rms), Some(max)))
    } else {
        (None, None)
    };
    let mut warnings = warnings(&fit, &views_out, options);
    if let Some(rms_px) =
        cross_validation_px.filter(|&cv| cv > HALVES_LIMIT_PX && cv > HALVES_FACTOR * fit.rms_px)
    {
        // After the parameter warnings, before outliers and convergence (the enum's order).
        let at = warnings
            .iter()
            .position(|w| {
                matches!(
                    w,
                    CalibWarning::OutlierViews { .. } | CalibWarning::NotConverged { .. }
                )
            })
            .unwrap_or(warnings.len());
        warnings.insert(at, CalibWarning::HalvesDisagree { rms_px });
    }
    Ok(Calibration {
        camera: fit.camera,
        std_dev: fit.std_dev,
        rms_px: fit.rms_px,
        views: views_out,
        cross_validation_px,
        cross_validation_max_px,
        warnings,
        iterations: fit.lm.iterations,
    })
}

/// One calibration without the diagnostics.
struct Fit {
    camera: LensCamera,
    std_dev: ParameterStdDev,
    /// Covariance of the full camera vector (fx, fy, skew, cx, cy, k1, k2, p1, p2, k3).
    covariance: Option<[[f64; FULL]; FULL]>,
    rms_px: f64,
    lm: LmResult,
    /// Why the full closed form failed, when the refinement started from [`focal_only`].
    closed_form_error: Option<CalibError>,
    points: Vec<usize>,
}

fn validate(
    views: &[PlanarView],
    width: u32,
    height: u32,
    options: &CalibrationOptions,
) -> Result<(), CalibError> {
    if width == 0 || height == 0 {
        return Err(CalibError::InvalidImageSize { width, height });
    }
    let ratio = options.aspect_ratio;
    if options.fix_aspect_ratio && !(ratio.is_finite() && ratio > 0.0) {
        return Err(CalibError::InvalidOption {
            name: "aspect_ratio",
            value: ratio,
        });
    }
    if !(options.tolerance.is_finite() && options.tolerance >= 0.0) {
        return Err(CalibError::InvalidOption {
            name: "tolerance",
            value: options.tolerance,
        });
    }
    let (needed, reason) = minimum_views(!options.skew);
    if views.len() < needed {
        return Err(CalibError::TooFewViews {
            needed,
            got: views.len(),
            reason,
        });
    }
    for (v, view) in views.iter().enumerate() {
        if view.board.len() != view.image.len() {
            return Err(CalibError::LengthMismatch {
                view: v,
                board: view.board.len(),
                image: view.image.len(),
            });
        }
        if view.board.len() < 4 {
            return Err(CalibError::TooFewPoints {
                view: v,
                got: view.board.len(),
                needed: 4,
            });
        }
        let finite = |p: &Vector2<f64>| p.x.is_finite() && p.y.is_finite();
        if let Some(index) = view
            .board
            .iter()
            .zip(&view.image)
            .position(|(b, i)| !(finite(b) && finite(i)))
        {
            return Err(CalibError::NonFinite { view: v, index });
        }
    }
    Ok(())
}

/// A unit vector of the full camera vector.
fn unit(k: usize) -> CameraVector {
    let mut e = [0.0; FULL];
    e[k] = 1.0;
    e
}

fn parametrization(options: &CalibrationOptions) -> Parametrization {
    let mut columns = Vec::new();
    if options.fix_aspect_ratio {
        let mut e = unit(FX);
        e[FY] = options.aspect_ratio;
        columns.push(e);
    } else {
        columns.push(unit(FX));
        columns.push(unit(FY));
    }
    if options.skew {
        columns.push(unit(SKEW));
    }
    if !options.fix_principal_point {
        columns.push(unit(CX));
        columns.push(unit(CY));
    }
    columns.extend(options.model.terms().iter().map(|&t| unit(K1 + t)));
    Parametrization { columns }
}

fn fit(
    views: &[PlanarView],
    width: u32,
    height: u32,
    options: &CalibrationOptions,
) -> Result<Fit, CalibError> {
    validate(views, width, height, options)?;
    let frame = NormalizedFrame::new(width, height)
        .map_err(|_| CalibError::InvalidImageSize { width, height })?;
    let homographies = views
        .iter()
        .enumerate()
        .map(|(v, view)| {
            let image: Vec<Vector2<f64>> = view
                .image
                .iter()
                .map(|mu| frame.to_normalized(mu))
                .collect();
            dlt_normalized(&view.board, &image)
                .map_err(|source| CalibError::DegenerateHomography { view: v, source })
        })
        .collect::<Result<Vec<Matrix3<f64>>, CalibError>>()?;
    let (k_normalized, closed_form_error) = match closed_form(&homographies, !options.skew) {
        Ok(k) => (k, None),
        Err(
            error @ (CalibError::NotPositiveDefinite { .. } | CalibError::DegenerateViews { .. }),
        ) => {
            // The frame is centred on the image: this presumes the principal point there.
            (
                focal_only(&homographies).map_err(|_| error.clone())?,
                Some(error),
            )
        }
        Err(error) => return Err(error),
    };
    let mut k = frame.denormalize_intrinsics(&k_normalized);
    if options.fix_principal_point {
        let centre = frame.centre();
        k.cx = centre.x;
        k.cy = centre.y;
    }
    if options.fix_aspect_ratio {
        let a = options.aspect_ratio;
        k.fx = (k.fx + k.fy / a) / 2.0;
        k.fy = a * k.fx;
    }
    let to_pixels = frame.inverse_matrix();
    let poses = homographies
        .iter()
        .enumerate()
        .map(|(v, g)| {
            let pose = pose_from_homography(&k, &(to_pixels * g)).map_err(|e| match e {
                CalibError::BoardBehindCamera { .. } => CalibError::BoardBehindCamera { view: v },
                _ => CalibError::DegenerateHomography {
                    view: v,
                    source: crate::estimate::EstimateError::Degenerate(
                        "no pose fits the homography".into(),
                    ),
                },
            })?;
            let rotation = pose.rotation.inverse();
            Ok(Pose {
                rotation,
                translation: -(rotation * pose.position),
            })
        })
        .collect::<Result<Vec<Pose>, CalibError>>()?;

    let param = parametrization(options);
    let points: Vec<usize> = views.iter().map(|v| v.board.len()).collect();
    let observations = 2 * points.iter().sum::<usize>();
    let parameters = param.columns.len() + 6 * views.len();
    if observations <= parameters {
        return Err(CalibError::TooFewObservations {
            parameters,
            observations,
        });
    }
    let mut camera0: CameraVector = [
        k.fx,
        k.fy,
        if options.skew { k.skew } else { 0.0 },
        k.cx,
        k.cy,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ];
    if let Some(d) = initial_distortion(&camera0, &poses, views, options.model.terms()) {
        for (&t, value) in options.model.terms().iter().zip(d) {
            camera0[K1 + t] = value;
        }
    }
    let settings = LmSettings {
        max_iterations: options.max_iterations,
        tolerance: options.tolerance,
    };
    let lm = lm::refine(camera0, poses, views, &param, settings)?;

    let ssr: f64 = lm.view_ssr.iter().sum();
    let s2 = ssr / (observations - parameters) as f64;
    // Covariance of the full camera vector, s² E (JᵀJ)^-1_free Eᵀ (zero rows for fixed entries).
    let covariance = lm.intrinsic_inverse.as_ref().map(|inverse| {
        let mut cov = [[0.0; FULL]; FULL];
        for (i, row) in cov.iter_mut().enumerate() {
            for (j, entry) in row.iter_mut().enumerate() {
                for (a, ca) in param.columns.iter().enumerate() {
                    for (b, cb) in param.columns.iter().enumerate() {
                        *entry += s2 * ca[i] * inverse[(a, b)] * cb[j];
                    }
                }
            }
        }
        cov
    });
    let mut sigma = [None; FULL];
    if let Some(cov) = &covariance {
        for (k, s) in sigma.iter_mut().enumerate() {
            if param.columns.iter().any(|c| c[k] != 0.0) {
                *s = Some(cov[k][k].max(0.0).sqrt());
            }
        }
    }
    let c = lm.camera;
    let camera = LensCamera {
        intrinsics: Intrinsics {
            fx: c[FX],
            fy: c[FY],
            skew: c[SKEW],
            cx: c[CX],
            cy: c[CY],
        },
        distortion: lm::distortion_of(&c),
        width,
        height,
    };
    let rms_px = (ssr / points.iter().sum::<usize>() as f64).sqrt();
    Ok(Fit {
        camera,
        std_dev: ParameterStdDev::from_array(sigma),
        covariance,
        rms_px,
        lm,
        points,
        closed_form_error,
    })
}

/// The distortion terms `terms` by linear least squares with K and the poses held (Zhang,
/// Sec. 3.3, for any of the terms: the distortion is linear in its coefficients, so
/// observed − ideal pixel = K_2×2 Σ_t c_t b_t(x)). `None` when the system is singular, or when
/// the solution does not lower the reprojection error (the refinement then starts from zero).
fn initial_distortion(
    camera: &CameraVector,
    poses: &[Pose],
    views: &[PlanarView],
    terms: &[usize],
) -> Option<Vec<f64>> {
    if terms.is_empty() {
        return None;
    }
    let n = terms.len();
    let mut ata = nalgebra::DMatrix::<f64>::zeros(n, n);
    let mut atb = nalgebra::DVector::<f64>::zeros(n);
    let (fx, fy, skew) = (camera[FX], camera[FY], camera[SKEW]);
    let mut cost_zero = 0.0;
    for (view, pose) in views.iter().zip(poses) {
        for (p, mu) in view.board.iter().zip(&view.image) {
            let q = pose.rotation * Vector3::new(p.x, p.y, 0.0) + pose.translation;
            if q.z.is_nan() || q.z <= 0.0 {
                return None;
            }
            let x = Vector2::new(q.x / q.z, q.y / q.z);
            let ideal = lm::project_only(camera, pose, p)?;
            let target = mu - ideal;
            cost_zero += target.norm_squared();
            let basis = lm::distortion_basis(&x);
            let columns: Vec<Vector2<f64>> = terms
                .iter()
                .map(|&t| Vector2::new(fx * basis[t].x + skew * basis[t].y, fy * basis[t].y))
                .collect();
            for a in 0..n {
                atb[a] += columns[a].dot(&target);
                for b in 0..n {
                    ata[(a, b)] += columns[a].dot(&columns[b]);
                }
            }
        }
    }
    let solution = ata.cholesky()?.solve(&atb);
    let mut trial = *camera;
    for (&t, value) in terms.iter().zip(solution.iter()) {
        trial[K1 + t] = *value;
    }
    let cost: Option<f64> = views
        .iter()
        .zip(poses)
        .flat_map(|(view, pose)| {
            view.board
                .iter()
                .zip(&view.image)
                .map(move |(p, mu)| (pose, p, mu))
        })
        .map(|(pose, p, mu)| {
            lm::project_only(&trial, pose, p).map(|pixel| (pixel - mu).norm_squared())
        })
        .sum();
    (cost? < cost_zero && solution.iter().all(|v| v.is_finite()))
        .then(|| solution.iter().copied().collect())
}

/// The angle (degrees) between two unit vectors.
fn angle_deg(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    a.dot(b).clamp(-1.0, 1.0).acos().to_degrees()
}

fn view_results(fit: &Fit) -> Vec<ViewResult> {
    let mut results: Vec<ViewResult> = fit
        .lm
        .poses
        .iter()
        .zip(&fit.lm.view_ssr)
        .zip(&fit.points)
        .map(|((pose, ssr), &n)| {
            let normal = pose.rotation * Vector3::z();
            ViewResult {
                rotation: pose.rotation,
                translation: pose.translation,
                rms_px: (ssr / n as f64).sqrt(),
                tilt_deg: normal.z.abs().clamp(0.0, 1.0).acos().to_degrees(),
                outlier: false,
            }
        })
        .collect();
    if results.len() >= 3 {
        let mut rms: Vec<f64> = results.iter().map(|v| v.rms_px).collect();
        rms.sort_by(f64::total_cmp);
        let median = if rms.len() % 2 == 1 {
            rms[rms.len() / 2]
        } else {
            (rms[rms.len() / 2 - 1] + rms[rms.len() / 2]) / 2.0
        };
        for v in &mut results {
            v.outlier = v.rms_px > OUTLIER_FACTOR * median && v.rms_px > OUTLIER_FLOOR_PX;
        }
    }
    results
}

fn warnings(fit: &Fit, views: &[ViewResult], options: &CalibrationOptions) -> Vec<CalibWarning> {
    let mut warnings = Vec::new();
    if let Some(error) = &fit.closed_form_error {
        warnings.push(CalibWarning::ClosedFormFailed {
            reason: error.to_string(),
        });
    }
    let recommended = minimum_views(!options.skew).0 + 1;
    if views.len() < recommended {
        warnings.push(CalibWarning::TooFewViews {
            views: views.len(),
            recommended,
        });
    }
    let max_tilt_deg = views.iter().map(|v| v.tilt_deg).fold(0.0, f64::max);
    if max_tilt_deg < FRONTAL_TILT_DEG {
        warnings.push(CalibWarning::TooFrontal { max_tilt_deg });
    }
    let normals: Vec<_> = views.iter().map(|v| v.rotation * Vector3::z()).collect();
    let mut max_difference_deg: f64 = 0.0;
    for (i, a) in normals.iter().enumerate() {
        for b in &normals[i + 1..] {
            max_difference_deg = max_difference_deg.max(angle_deg(a, b));
        }
    }
    if max_difference_deg < ALIKE_NORMALS_DEG {
        warnings.push(CalibWarning::ViewsAlike { max_difference_deg });
    }
    let k = &fit.camera.intrinsics;
    let sigma = fit.std_dev.entries();
    for &(name, s) in &sigma[..5] {
        let Some(s) = s else { continue };
        let scale = match name {
            "fx" => k.fx.abs(),
            "fy" => k.fy.abs(),
            _ => k.fx.abs(),
        };
        let relative_sigma = s / scale;
        if relative_sigma.is_nan() || relative_sigma > RELATIVE_SIGMA_LIMIT {
            warnings.push(CalibWarning::PoorlyDetermined {
                parameter: name,
                relative_sigma,
            });
        }
    }
    // The farthest image corner, on the normalized plane (ignoring the distortion itself), and
    // 1σ of the modelled distortion there (pixels), with the correlations of the terms.
    let corner = farthest_corner(&fit.camera);
    let basis = lm::distortion_basis(&corner);
    let pixel_basis: Vec<Vector2<f64>> = basis
        .iter()
        .map(|b| Vector2::new(k.fx * b.x + k.skew * b.y, k.fy * b.y))
        .collect();
    let effect_px = fit.covariance.as_ref().map_or(0.0, |cov| {
        let mut variance = 0.0;
        for (a, ba) in pixel_basis.iter().enumerate() {
            for (b, bb) in pixel_basis.iter().enumerate() {
                variance += ba.dot(bb) * cov[K1 + a][K1 + b];
            }
        }
        variance.max(0.0).sqrt()
    });
    let values = fit.camera.distortion.to_array();
    let visible = effect_px.is_nan() || effect_px > DISTORTION_EFFECT_LIMIT_PX;
    for (t, &(name, s)) in sigma[5..].iter().enumerate() {
        let Some(s) = s else { continue };
        let relative_sigma = s / values[t].abs();
        let loose = relative_sigma.is_nan() || relative_sigma > DISTORTION_RELATIVE_LIMIT;
        if loose && visible {
            warnings.push(CalibWarning::PoorlyDetermined {
                parameter: name,
                relative_sigma,
            });
        }
    }
    let outliers: Vec<usize> = views
        .iter()
        .enumerate()
        .filter(|(_, v)| v.outlier)
        .map(|(i, _)| i)
        .collect();
    if !outliers.is_empty() {
        warnings.push(CalibWarning::OutlierViews { views: outliers });
    }
    if !fit.lm.converged {
        warnings.push(CalibWarning::NotConverged {
            iterations: fit.lm.iterations,
        });
    }
    warnings
}

/// The image corner farthest from the principal point, as a point of the normalized image
/// plane (K^-1, without the distortion).
fn farthest_corner(camera: &LensCamera) -> Vector2<f64> {
    let k = &camera.intrinsics;
    let (w, h) = (
        f64::from(camera.width) - 1.0,
        f64::from(camera.height) - 1.0,
    );
    [
        Vector2::new(0.0, 0.0),
        Vector2::new(w, 0.0),
        Vector2::new(0.0, h),
        Vector2::new(w, h),
    ]
    .iter()
    .map(|p| {
        let y = (p.y - k.cy) / k.fy;
        Vector2::new((p.x - k.cx - k.skew * y) / k.fx, y)
    })
    .filter(|x| x.x.is_finite() && x.y.is_finite())
    .fold(Vector2::zeros(), |best, x| {
        if x.norm() > best.norm() { x } else { best }
    })
}

/// Split-half cross-validation: (RMS, max) distance (pixels) between the projections by the two
/// half-calibrations of the rays of a grid of pixels (rays of the full calibration), after the
/// rotation of one camera frame that best aligns them (a camera frame is only defined through the
/// board poses, so a small common rotation of them is not a difference between the cameras; the
/// same reasoning as mrcal's projection differences).
fn cross_validate(
    views: &[PlanarView],
    full: &Fit,
    options: &CalibrationOptions,
) -> Option<(f64, f64)> {
    let halves: [Vec<PlanarView>; 2] =
        [0, 1].map(|parity| views.iter().skip(parity).step_by(2).cloned().collect());
    let needed = minimum_views(!options.skew).0;
    if halves.iter().any(|h| h.len() < needed) {
        return None;
    }
    let (width, height) = (full.camera.width, full.camera.height);
    let a = fit(&halves[0], width, height, options).ok()?.camera;
    let b = fit(&halves[1], width, height, options).ok()?.camera;
    let mut rays = Vec::new();
    for j in 0..GRID.1 {
        for i in 0..GRID.0 {
            let pixel = Vector2::new(
                (f64::from(i) + 0.5) * f64::from(width) / f64::from(GRID.0) - 0.5,
                (f64::from(j) + 0.5) * f64::from(height) / f64::from(GRID.1) - 0.5,
            );
            if let Some(x) = full.camera.pixel_to_normalized(&pixel) {
                rays.push((Vector3::new(x.x, x.y, 1.0), a.normalized_to_pixel(&x)));
            }
        }
    }
    // Residuals of camera b under the rotation ω (Rodrigues vector) against camera a.
    let residuals = |omega: &Vector3<f64>| -> Option<Vec<Vector2<f64>>> {
        let r = Rotation3::new(*omega);
        rays.iter()
            .map(|(ray, target)| {
                let q = r * ray;
                (q.z > 0.0)
                    .then(|| b.normalized_to_pixel(&Vector2::new(q.x / q.z, q.y / q.z)) - target)
            })
            .collect()
    };
    let cost = |res: &[Vector2<f64>]| res.iter().map(Vector2::norm_squared).sum::<f64>();
    let mut omega = Vector3::zeros();
    let mut current = residuals(&omega)?;
    for _ in 0..ALIGN_ITERATIONS {
        // Gauss–Newton with a central-difference Jacobian (3 unknowns).
        let h = 1e-7;
        let mut columns = Vec::with_capacity(3);
        for k in 0..3 {
            let mut step = Vector3::zeros();
            step[k] = h;
            let (plus, minus) = (residuals(&(omega + step))?, residuals(&(omega - step))?);
            columns.push(
                plus.iter()
                    .zip(&minus)
                    .map(|(p, m)| (p - m) / (2.0 * h))
                    .collect::<Vec<_>>(),
            );
        }
        let mut jtj = Matrix3::zeros();
        let mut jtr = Vector3::zeros();
        for (n, r) in current.iter().enumerate() {
            for a in 0..3 {
                jtr[a] += columns[a][n].dot(r);
                for b in 0..3 {
                    jtj[(a, b)] += columns[a][n].dot(&columns[b][n]);
                }
            }
        }
        let Some(step) = jtj.cholesky().map(|c| c.solve(&-jtr)) else {
            break;
        };
        let candidate = omega + step;
        match residuals(&candidate) {
            Some(next) if cost(&next) < cost(&current) => {
                let done = step.norm() < 1e-12;
                omega = candidate;
                current = next;
                if done {
                    break;
                }
            }
            _ => break,
        }
    }
    let distances: Vec<f64> = current.iter().map(Vector2::norm).collect();
    let max = distances.iter().copied().fold(0.0, f64::max);
    (!distances.is_empty()).then(|| {
        (
            (distances.iter().map(|d| d * d).sum::<f64>() / distances.len() as f64).sqrt(),
            max,
        )
    })
}
