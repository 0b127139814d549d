//! App. B.3 of the paper: the intrinsic matrix K (Eq. 156) from the estimated W̃ (Eq. 155) by
//! Eq. 147, and the focal length by Eq. 148 with s_x = s_y = 752/2 · 6e-3 mm (Eq. 157), printed
//! beside the paper's values; then the whole closed form (Eq. 138–147) on homographies made from
//! that K, to show the sign of W̃ the SVD returns and the K recovered.
//!
//! Run: `cargo run -p docam --example appb_calibration`. Exits with status 1 if Eq. 147 on Eq. 155
//! does not give Eq. 156 to the paper's 4 decimals (up to the rounding of Eq. 155), or the round
//! trip does not recover K.

use std::process::ExitCode;

use docam::article;
use docam::calib::closed_form;
use docam::calib::closed_form::{
    intrinsics_from_w, intrinsics_from_w_as_printed, normalize_sign, solve_w,
};
use docam::camera::{Intrinsics, focal_from_k};
use nalgebra::{Matrix3, Rotation3, Vector3};

/// Eq. 155 is printed to 4 decimals; its entries of about 5e-4 (w12) carry a 10 % rounding error,
/// which moves k12 by about 1e-3. The other entries of K are checked to this tolerance.
const TOLERANCE: f64 = 1.5e-3;

fn print_matrix(name: &str, m: &Matrix3<f64>) {
    println!("{name}");
    for r in 0..3 {
        println!("  [{:9.4} {:9.4} {:9.4}]", m[(r, 0)], m[(r, 1)], m[(r, 2)]);
    }
}

fn main() -> ExitCode {
    let w = article::matrix(&article::APPB_W);
    let published_k = article::matrix(&article::APPB_K);
    let unit_mm = 752.0 / 2.0 * 6e-3; // Eq. 157
    println!("App. B.3: camera parameters from homographies (752x480 px, 6 um pixels, 6 mm lens)");
    println!();
    print_matrix("W~ of Eq. 155 (paper):", &w);
    let mut eigenvalues: Vec<f64> = w.symmetric_eigenvalues().iter().copied().collect();
    eigenvalues.sort_by(f64::total_cmp);
    println!(
        "  eigenvalues {eigenvalues:.4?}: negative definite, so lambda = det W~ / d < 0 in Eq. 147"
    );
    println!();

    let (Ok(as_printed), Ok(corrected), Ok(positive)) = (
        intrinsics_from_w_as_printed(&w),
        intrinsics_from_w(&w),
        normalize_sign(&w),
    ) else {
        eprintln!("Eq. 147 is not defined on Eq. 155");
        return ExitCode::FAILURE;
    };
    print_matrix("K of Eq. 156 (paper):", &published_k);
    print_matrix(
        "K by Eq. 147 on Eq. 155 as printed (no sign normalization):",
        &as_printed.matrix(),
    );
    print_matrix(
        "K by Eq. 147 on -W~ (positive definite, as W = K^-T K^-1 must be):",
        &corrected.matrix(),
    );
    println!(
        "  k12: paper {:.4}, Eq. 147 as printed {:.4}, after the sign normalization {:.4} (the sign flips:",
        published_k[(0, 1)],
        as_printed.skew,
        corrected.skew
    );
    println!(
        "  with W~ = lambda W, Eq. 147's sqrt(lambda / (w11 d)) is 1/|lambda| ..., so k12 carries the sign of lambda)"
    );
    let check = (positive - (-w)).norm() < 1e-15;
    println!();

    let paper_k = Intrinsics {
        fx: published_k[(0, 0)],
        fy: published_k[(1, 1)],
        skew: published_k[(0, 1)],
        cx: published_k[(0, 2)],
        cy: published_k[(1, 2)],
    };
    let (Ok(f_paper_k), Ok(f_ours)) = (
        focal_from_k(&paper_k, unit_mm, unit_mm, 0.0),
        focal_from_k(&corrected, unit_mm, unit_mm, 0.0),
    ) else {
        eprintln!("Eq. 148 failed");
        return ExitCode::FAILURE;
    };
    println!("f by Eq. 148 (s_x = s_y = 752/2 * 6e-3 mm = {unit_mm:.3} mm, sigma = 0):");
    println!(
        "  paper (text of B.3)          {:.4} mm",
        article::APPB_FOCAL_MM
    );
    println!(
        "  from the printed Eq. 156     {f_paper_k:.4} mm  (with sigma = 0 as the paper says: 6.0032 does not follow from the printed K)"
    );
    println!("  from Eq. 147 on Eq. 155      {f_ours:.4} mm  (nominal lens: 6 mm)");
    println!(
        "  tau_x = s_x k13 = {:.4} mm, tau_y = s_y k23 = {:.4} mm (Eq. 149-150)",
        unit_mm * corrected.cx,
        unit_mm * corrected.cy
    );
    println!();

    let entries_agree = [
        (as_printed.fx, paper_k.fx),
        (as_printed.fy, paper_k.fy),
        (as_printed.skew, paper_k.skew),
        (as_printed.cx, paper_k.cx),
        (as_printed.cy, paper_k.cy),
    ]
    .iter()
    .all(|(a, b)| (a - b).abs() <= TOLERANCE);

    // The closed form end to end: 15 views of the plane under the corrected K (normalized units).
    let gs: Vec<Matrix3<f64>> = (0..15)
        .map(|i| {
            let a = f64::from(i);
            let r =
                Rotation3::from_euler_angles(0.5 * (0.7 * a).sin(), 0.5 * (1.3 * a).cos(), 0.4 * a);
            let t = Vector3::new(0.1 * (a * 0.5).cos(), -0.1 * a.sin(), 3.0 + 0.1 * a);
            let m = r.matrix();
            corrected.matrix() * Matrix3::from_columns(&[m.column(0).into(), m.column(1).into(), t])
        })
        .collect();
    let (Ok(w_svd), Ok(k_back)) = (solve_w(&gs, false), closed_form(&gs, false)) else {
        eprintln!("the closed form failed on synthetic views");
        return ExitCode::FAILURE;
    };
    println!("Closed form (Eq. 138-147) on 15 synthetic homographies G = K [r1 r2 t] with that K:");
    print_matrix(
        "  W~ from the SVD null vector (unit norm, sign as the SVD returns it):",
        &w_svd,
    );
    print_matrix("  K recovered (sign normalized):", &k_back.matrix());
    let round_trip = (k_back.matrix() - corrected.matrix()).norm() < 1e-9;

    if entries_agree && round_trip && check {
        println!(
            "\nOK: Eq. 147 on Eq. 155 gives Eq. 156 (to {TOLERANCE}); the round trip recovers K."
        );
        ExitCode::SUCCESS
    } else {
        eprintln!(
            "\nMISMATCH: entries agree {entries_agree}, round trip {round_trip}, sign check {check}"
        );
        ExitCode::FAILURE
    }
}
