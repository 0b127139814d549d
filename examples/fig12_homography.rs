//! Fig. 12 / App. A of the paper: the homography of a letter-size page from its four imaged
//! corners by the DLT (Eq. 124–127), printed beside the paper's Eq. 130.
//!
//! Run: `cargo run -p docam --example fig12_homography`. Exits with status 1 if an entry differs
//! from Eq. 130 by more than 2e-3 (the paper prints four decimals).

use std::process::ExitCode;

use docam::article;
use docam::estimate::{dlt, reprojection_rms};
use nalgebra::Matrix3;

// Eq. 128, the corners ρ_k of the page, is missing from the text: only "ρ_k = (±1, ±1.2941)" can
// be read from it. The signs follow from the paper's own G (Eq. 130): mapping the μ_k back to the
// page by Eq. 89, ρ_k = P_{G⁻¹}[μ_k], gives
//   (0.9998, 1.2939), (−1.0001, 1.2942), (−0.9999, −1.2939), (1.0000, −1.2943),
// which round to `article::FIG12_PAGE_CORNERS` (checked again at run time below). This also agrees
// with the corner numbering of Sec. 6.2 (Fig. 10): ρ_2 is ρ_1 mirrored about the y axis, ρ_4 is ρ_3
// mirrored, and 1–3, 2–4 are the diagonals.

const TOLERANCE: f64 = 2e-3;

fn main() -> ExitCode {
    let mu = article::points(&article::FIG12_IMAGE_CORNERS); // Eq. 129
    let rho = article::points(&article::FIG12_PAGE_CORNERS); // Eq. 128, reconstructed
    let published = article::matrix(&article::FIG12_HOMOGRAPHY); // Eq. 130

    println!("Fig. 12 (App. A): homography of a letter-size page from its four imaged corners");
    println!();
    println!(
        "Eq. 128 reconstructed: rho_k from P_{{G^-1}}[mu_k] with the paper's G (Eq. 89), rounded"
    );
    println!("  k   mu_k (Eq. 129)        P_{{G^-1}}[mu_k]         rho_k used");
    let Some(paper_inv) = published.try_inverse() else {
        eprintln!("Eq. 130 is singular");
        return ExitCode::FAILURE;
    };
    let mut signs_agree = true;
    for (k, (m, r)) in mu.iter().zip(&rho).enumerate() {
        let Some(back) = hom::project(&paper_inv, m) else {
            eprintln!("Eq. 130 sends mu_{} to infinity", k + 1);
            return ExitCode::FAILURE;
        };
        signs_agree &= back.x.signum() == r.x.signum() && back.y.signum() == r.y.signum();
        println!(
            "  {}   ({:7.4}, {:7.4})    ({:7.4}, {:7.4})    ({:+.0}, {:+.4})",
            k + 1,
            m.x,
            m.y,
            back.x,
            back.y,
            r.x,
            r.y
        );
    }
    if !signs_agree {
        eprintln!("the sign assignment of rho_k does not match Eq. 130");
        return ExitCode::FAILURE;
    }

    let g = match dlt(&rho, &mu) {
        Ok(g) => g,
        Err(e) => {
            eprintln!("DLT failed: {e}");
            return ExitCode::FAILURE;
        }
    };
    // unit Frobenius norm (the constraint ‖ḡ‖ = 1 of App. A) and g33 > 0, as Eq. 130
    let g = g / g.norm();
    let g = if g[(2, 2)] < 0.0 { -g } else { g };

    println!();
    println!("G by the DLT (unit Frobenius norm, g33 > 0)      G of Eq. 130");
    for i in 0..3 {
        let row =
            |m: &Matrix3<f64>| format!("{:8.4} {:8.4} {:8.4}", m[(i, 0)], m[(i, 1)], m[(i, 2)]);
        println!("  [{}]              [{}]", row(&g), row(&published));
    }
    let diff = (g - published).abs().max();
    println!();
    println!(
        "max |G - G_paper| = {diff:.2e} (tolerance {TOLERANCE:.0e}; the paper prints 4 decimals)"
    );
    println!(
        "reprojection RMS of the corners: computed G {:.1e}, Eq. 130 {:.1e} (normalized image units)",
        reprojection_rms(&g, &rho, &mu, None),
        reprojection_rms(&published, &rho, &mu, None)
    );
    if diff > TOLERANCE {
        eprintln!("FAIL: the computed G differs from Eq. 130 by more than {TOLERANCE:e}");
        return ExitCode::FAILURE;
    }
    println!("OK");
    ExitCode::SUCCESS
}
