//! Fig. 12 / App. A of the paper: the homography of a letter-size page from its four imaged
//! corners by the DLT (Eq. 124–127), printed beside the paper's Eq. 130.
//!
//! Run: `cargo run -p docam --example fig12_homography`. Exits with status 1 if an entry differs
//! from Eq. 130 by more than 2e-3 (the paper prints four decimals).

use std::process::ExitCode;

use docam::estimate::{dlt, reprojection_rms};
use nalgebra::{Matrix3, Vector2};

/// Height / width of letter paper (11 in / 8.5 in), App. A.
const ASPECT: f64 = 1.2941;

/// The imaged corners μ_k of Eq. 129, in the paper's normalized image units (App. B, Eq. 157).
const MU: [[f64; 2]; 4] = [[-0.2858, 0.5661], [0.3826, -0.0938], [-0.2884, -0.5403], [-0.8479, -0.1135]];

/// Eq. 128, the corners ρ_k of the page, is missing from the text: only "ρ_k = (±1, ±1.2941)" can
/// be read from it. The signs follow from the paper's own G (Eq. 130): mapping the μ_k back to
/// the page by Eq. 89, ρ_k = P_{G⁻¹}[μ_k], gives
///   (0.9998, 1.2939), (−1.0001, 1.2942), (−0.9999, −1.2939), (1.0000, −1.2943),
/// which round to the signs below (checked again at run time). This also agrees with the corner
/// numbering of Sec. 6.2 (Fig. 10): ρ_2 is ρ_1 mirrored about the y axis, ρ_4 is ρ_3 mirrored,
/// and 1–3, 2–4 are the diagonals.
const RHO: [[f64; 2]; 4] = [[1.0, ASPECT], [-1.0, ASPECT], [-1.0, -ASPECT], [1.0, -ASPECT]];

/// Eq. 130 as printed.
#[rustfmt::skip]
const G_PAPER: [f64; 9] = [
    -0.2437,  0.2292, -0.2442,
     0.2258,  0.1870, -0.0888,
    -0.0524, -0.0989,  0.8497,
];

const TOLERANCE: f64 = 2e-3;

fn main() -> ExitCode {
    let mu: Vec<Vector2<f64>> = MU.iter().map(|&[u, v]| Vector2::new(u, v)).collect();
    let rho: Vec<Vector2<f64>> = RHO.iter().map(|&[x, y]| Vector2::new(x, y)).collect();
    let paper = Matrix3::from_row_slice(&G_PAPER);

    println!("Fig. 12 (App. A): homography of a letter-size page from its four imaged corners");
    println!();
    println!("Eq. 128 reconstructed: rho_k from P_{{G^-1}}[mu_k] with the paper's G (Eq. 89), rounded");
    println!("  k   mu_k (Eq. 129)        P_{{G^-1}}[mu_k]         rho_k used");
    let Some(paper_inv) = paper.try_inverse() else {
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
        let row = |m: &Matrix3<f64>| format!("{:8.4} {:8.4} {:8.4}", m[(i, 0)], m[(i, 1)], m[(i, 2)]);
        println!("  [{}]              [{}]", row(&g), row(&paper));
    }
    let diff = (g - paper).abs().max();
    println!();
    println!("max |G - G_paper| = {diff:.2e} (tolerance {TOLERANCE:.0e}; the paper prints 4 decimals)");
    println!(
        "reprojection RMS of the corners: computed G {:.1e}, Eq. 130 {:.1e} (normalized image units)",
        reprojection_rms(&g, &rho, &mu, None),
        reprojection_rms(&paper, &rho, &mu, None)
    );
    if diff > TOLERANCE {
        eprintln!("FAIL: the computed G differs from Eq. 130 by more than {TOLERANCE:e}");
        return ExitCode::FAILURE;
    }
    println!("OK");
    ExitCode::SUCCESS
}
