//! The readable summary `docam calibrate` prints on stdout: the inputs and their fit, the
//! parameters ± 1σ, the overall and cross-validation figures, and the warnings in plain words.

use std::fmt::Write;

use docam::calib::{Calibration, DistortionModel};

use super::Input;

/// What the summary says about the setup besides the calibration itself.
pub struct Setup<'a> {
    /// What the views are of, e.g. "a 7×7 chessboard (square 1)" or "Zhang's model plane".
    pub target: &'a str,
    /// The distortion model estimated.
    pub model: DistortionModel,
    /// The skew was estimated.
    pub skew: bool,
    /// fy / fx was held.
    pub fix_aspect_ratio: bool,
}

/// The summary text (several lines, ending with a newline).
pub fn summary(inputs: &[Input], setup: &Setup<'_>, calibration: &Calibration) -> String {
    let mut out = String::new();
    let used = inputs.iter().filter(|i| i.view.is_some()).count();
    let cam = &calibration.camera;
    let _ = writeln!(
        out,
        "calibrated from {used} of {} inputs with {}; image {}×{} px; distortion model {}{}",
        inputs.len(),
        setup.target,
        cam.width,
        cam.height,
        setup.model.name(),
        if setup.skew { ", with skew" } else { "" }
    );

    let name_width = inputs
        .iter()
        .map(|i| i.name.chars().count())
        .max()
        .unwrap_or(0);
    let _ = writeln!(out, "\nviews:");
    for input in inputs {
        let view = input.view.and_then(|v| calibration.views.get(v));
        match (view, &input.error) {
            (Some(v), _) => {
                let _ = writeln!(
                    out,
                    "  {:<name_width$}  {:>4} points  RMS {:.3} px  tilt {:>5.1}°{}",
                    input.name,
                    input.corners.len(),
                    v.rms_px,
                    v.tilt_deg,
                    if v.outlier {
                        "  OUTLIER: fits much worse than the others"
                    } else {
                        ""
                    }
                );
            }
            (None, error) => {
                let why = error.as_deref().unwrap_or("not used");
                let _ = writeln!(out, "  {:<name_width$}  skipped: {why}", input.name);
            }
        }
    }

    let k = &cam.intrinsics;
    let d = &cam.distortion;
    let s = &calibration.std_dev;
    let _ = writeln!(out, "\ncamera (± 1σ):");
    let rows: [(&str, f64, Option<f64>, &str, &str); 10] = [
        ("fx", k.fx, s.fx, "px", "fixed"),
        ("fy", k.fy, s.fy, "px", "fixed"),
        ("skew", k.skew, s.skew, "px", "fixed; --skew estimates it"),
        ("cx", k.cx, s.cx, "px", "fixed at the image centre"),
        ("cy", k.cy, s.cy, "px", "fixed at the image centre"),
        ("k1", d.k1, s.k1, "", "not estimated"),
        ("k2", d.k2, s.k2, "", "not estimated"),
        ("p1", d.p1, s.p1, "", "not estimated"),
        ("p2", d.p2, s.p2, "", "not estimated"),
        ("k3", d.k3, s.k3, "", "not estimated"),
    ];
    for (name, value, sigma, unit, why_none) in rows {
        let line = match sigma {
            Some(sigma) => with_sigma(value, sigma, unit),
            None if name == "fy" && setup.fix_aspect_ratio => {
                format!("{value:.4} {unit} (aspect ratio fixed)")
            }
            None if value == 0.0 => format!("0 ({why_none})"),
            None => format!("{} {unit} ({why_none})", trim(value, 6)),
        };
        let _ = writeln!(out, "  {name:<4} {}", line.trim_end());
    }

    let points: usize = inputs
        .iter()
        .filter(|i| i.view.is_some())
        .map(|i| i.corners.len())
        .sum();
    let _ = writeln!(
        out,
        "\nRMS reprojection error: {:.4} px over {points} points",
        calibration.rms_px
    );
    match (
        calibration.cross_validation_px,
        calibration.cross_validation_max_px,
    ) {
        (Some(rms), max) => {
            let max = max.map_or(String::new(), |m| format!(", max {m:.2} px"));
            let _ = writeln!(
                out,
                "cross-validation: the cameras calibrated on two halves of the views differ by {rms:.2} px RMS{max} over the image"
            );
        }
        (None, _) => {
            let _ = writeln!(
                out,
                "cross-validation: not available (too few views to calibrate two halves, or a half failed)"
            );
        }
    }
    if calibration.warnings.is_empty() {
        let _ = writeln!(out, "no warnings");
    } else {
        let _ = writeln!(out, "\nwarnings:");
        for w in &calibration.warnings {
            let _ = writeln!(out, "  - {w}");
        }
    }
    out
}

/// `value ± sigma unit (relative %)`: σ to two significant digits, the value to the same decimal
/// place (at least 2 decimals), the relative σ when the value is not zero.
fn with_sigma(value: f64, sigma: f64, unit: &str) -> String {
    let decimals = if sigma > 0.0 && sigma.is_finite() {
        usize::try_from((1 - sigma.log10().floor() as i64).clamp(2, 8)).unwrap_or(2)
    } else {
        4
    };
    let relative = if value != 0.0 && sigma.is_finite() {
        format!(" ({:.2} %)", 100.0 * sigma / value.abs())
    } else {
        String::new()
    };
    let unit = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    format!("{value:.decimals$} ± {sigma:.decimals$}{unit}{relative}")
}

/// `value` with at most `decimals` decimals, trailing zeros removed.
fn trim(value: f64, decimals: usize) -> String {
    let s = format!("{value:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::{trim, with_sigma};

    #[test]
    fn a_value_is_shown_to_the_decimal_place_of_its_sigma() {
        assert_eq!(
            with_sigma(832.4997, 0.3812, "px"),
            "832.50 ± 0.38 px (0.05 %)"
        );
        assert_eq!(
            with_sigma(1149.49, 16.48, "px"),
            "1149.49 ± 16.48 px (1.43 %)"
        );
        assert_eq!(
            with_sigma(-0.228601, 0.00412, ""),
            "-0.2286 ± 0.0041 (1.80 %)"
        );
    }

    #[test]
    fn a_zero_sigma_or_value_still_prints() {
        assert_eq!(with_sigma(0.0, 0.01, "px"), "0.000 ± 0.010 px");
        assert_eq!(with_sigma(2.5, 0.0, ""), "2.5000 ± 0.0000 (0.00 %)");
    }

    #[test]
    fn trailing_zeros_are_trimmed() {
        assert_eq!(trim(319.5, 6), "319.5");
        assert_eq!(trim(320.0, 6), "320");
    }
}
