//! `docam homography`: a homography from point correspondences (App. A and beyond).

use clap::ValueEnum;
use docam::estimate::{self, Cost, HomographyOptions, Method, RobustOptions};
use nalgebra::{Matrix3, Vector2};
use serde::Serialize;

use crate::Failure;
use crate::points::parse_points;

/// Arguments of `docam homography`.
#[derive(clap::Args)]
pub struct Args {
    /// Source points (the plane, ρ): "x,y x,y ...", at least 4.
    #[arg(
        long,
        required_unless_present = "sample",
        conflicts_with = "sample",
        allow_hyphen_values = true
    )]
    src: Option<String>,
    /// Destination points (the image, μ), as many as --src, in the same order.
    #[arg(
        long,
        required_unless_present = "sample",
        conflicts_with = "sample",
        allow_hyphen_values = true
    )]
    dst: Option<String>,
    /// Use the paper's Fig. 12 correspondences (Eq. 128-129) as the input; prints Eq. 130 beside.
    #[arg(long)]
    sample: bool,
    /// Estimation method.
    #[arg(long, value_enum, default_value_t = MethodArg::Normalized)]
    method: MethodArg,
    /// Refine by Levenberg-Marquardt on the geometric error.
    #[arg(long)]
    refine: bool,
    /// The geometric error minimized by --refine.
    #[arg(long, value_enum, default_value_t = CostArg::Reprojection, requires = "refine")]
    cost: CostArg,
    /// Inlier threshold of ransac/lmeds, in destination units (pixels).
    #[arg(long, default_value_t = RobustOptions::default().threshold)]
    threshold: f64,
    /// Seed of the random sampling of ransac/lmeds.
    #[arg(long, default_value_t = RobustOptions::default().seed)]
    seed: u64,
    /// Print the result as JSON.
    #[arg(long)]
    json: bool,
}

#[derive(Clone, Copy, ValueEnum)]
enum MethodArg {
    /// The direct linear transformation of App. A as written.
    Dlt,
    /// The DLT on Hartley-normalized points (the default).
    Normalized,
    /// RANSAC with the normalized DLT; reports the inliers.
    Ransac,
    /// Least median of squares (needs at least 50% inliers).
    Lmeds,
}

#[derive(Clone, Copy, ValueEnum)]
enum CostArg {
    /// One-sided reprojection error in the destination.
    Reprojection,
    /// Symmetric transfer error (forward and backward).
    Symmetric,
}

#[derive(Serialize)]
struct Report {
    /// G row-major, scaled as `normalization` says.
    matrix: [[f64; 3]; 3],
    /// "g33" (g33 = 1) or "frobenius" (unit norm, when g33 is 0).
    normalization: &'static str,
    /// One-sided reprojection RMS over the inliers, destination units.
    rms: f64,
    inliers: Vec<bool>,
    inlier_count: usize,
    method: &'static str,
    refined: bool,
    near_singular: bool,
}

/// Runs `docam homography`.
pub fn run(args: &Args) -> Result<(), Failure> {
    let (src, dst) = if args.sample {
        (
            docam::article::points(&docam::article::FIG12_PAGE_CORNERS).to_vec(),
            docam::article::points(&docam::article::FIG12_IMAGE_CORNERS).to_vec(),
        )
    } else {
        (
            points_arg("--src", args.src.as_deref())?,
            points_arg("--dst", args.dst.as_deref())?,
        )
    };
    if src.len() != dst.len() {
        return Err(Failure::Usage(format!(
            "--src has {} points but --dst has {}",
            src.len(),
            dst.len()
        )));
    }
    if !(args.threshold > 0.0 && args.threshold.is_finite()) {
        return Err(Failure::Usage(format!(
            "--threshold must be a positive number, got {}",
            args.threshold
        )));
    }
    let (method, method_name) = match args.method {
        MethodArg::Dlt => (Method::Dlt, "dlt"),
        MethodArg::Normalized => (Method::Normalized, "normalized"),
        MethodArg::Ransac => (Method::Ransac, "ransac"),
        MethodArg::Lmeds => (Method::Lmeds, "lmeds"),
    };
    let opts = HomographyOptions {
        method,
        robust: RobustOptions {
            threshold: args.threshold,
            seed: args.seed,
            ..RobustOptions::default()
        },
        refine: args.refine.then_some(match args.cost {
            CostArg::Reprojection => Cost::Reprojection,
            CostArg::Symmetric => Cost::SymmetricTransfer,
        }),
    };
    let fit = estimate::find_homography(&src, &dst, &opts)
        .map_err(|e| Failure::Compute(e.to_string()))?;
    let (matrix, normalization) = display_scale(&fit.matrix);
    let report = Report {
        matrix: std::array::from_fn(|r| std::array::from_fn(|c| matrix[(r, c)])),
        normalization,
        rms: fit.rms,
        inlier_count: fit.inliers.iter().filter(|&&i| i).count(),
        inliers: fit.inliers,
        method: method_name,
        refined: args.refine,
        near_singular: fit.near_singular,
    };
    if args.json {
        let text =
            serde_json::to_string_pretty(&report).map_err(|e| Failure::Compute(e.to_string()))?;
        println!("{text}");
    } else {
        print_text(&report, args.sample);
    }
    Ok(())
}

fn points_arg(name: &str, text: Option<&str>) -> Result<Vec<Vector2<f64>>, Failure> {
    let text = text.ok_or_else(|| Failure::Usage(format!("{name} is required (or --sample)")))?;
    parse_points(text).map_err(|e| Failure::Usage(format!("{name}: {e}")))
}

/// G scaled so that g33 = 1, or to unit Frobenius norm with a positive largest entry when g33 is
/// (relatively) zero.
fn display_scale(g: &Matrix3<f64>) -> (Matrix3<f64>, &'static str) {
    if g[(2, 2)].abs() > 1e-12 * g.amax() {
        (g / g[(2, 2)], "g33")
    } else {
        let largest = g
            .iter()
            .fold(0.0_f64, |a, &v| if v.abs() > a.abs() { v } else { a });
        (g / (g.norm() * largest.signum()), "frobenius")
    }
}

fn print_text(r: &Report, sample: bool) {
    let scale = if r.normalization == "g33" {
        "g33 = 1"
    } else {
        "unit Frobenius norm"
    };
    println!("G ({}, {scale}):", r.method);
    for row in &r.matrix {
        println!("  {:>12.6} {:>12.6} {:>12.6}", row[0], row[1], row[2]);
    }
    println!(
        "reprojection RMS: {:.3e} over {} of {} points",
        r.rms,
        r.inlier_count,
        r.inliers.len()
    );
    if r.near_singular {
        println!("warning: the estimate is near-singular; the points may be nearly degenerate");
    }
    if sample {
        let paper = docam::article::matrix(&docam::article::FIG12_HOMOGRAPHY);
        let ours = docam::article::matrix(&r.matrix);
        let (p, o) = (unit_frobenius(&paper), unit_frobenius(&ours));
        println!("paper's G (Eq. 130), and ours, both scaled to unit Frobenius norm with g33 > 0:");
        for i in 0..3 {
            println!(
                "  {:>9.4} {:>9.4} {:>9.4}   |  {:>9.4} {:>9.4} {:>9.4}",
                p[(i, 0)],
                p[(i, 1)],
                p[(i, 2)],
                o[(i, 0)],
                o[(i, 1)],
                o[(i, 2)]
            );
        }
        println!(
            "max abs difference: {:.2e} (the paper prints 4 decimals)",
            (p - o).amax()
        );
    }
}

fn unit_frobenius(g: &Matrix3<f64>) -> Matrix3<f64> {
    g / (g.norm() * g[(2, 2)].signum())
}
