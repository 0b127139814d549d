//! The illustrative example of Sec. 6.3 (Eq. 117–119) and the focal length of App. B.3.
//!
//! From s, φ, θ, γ of Eq. 117 it builds Q = Q_z(φ) Q_y(θ) Q_z(γ) (Eq. 107) and the reference plane
//! Π = [q_1 q_2 s] (Eq. 84), compared with Eq. 118 (must agree to 1e-4, else the process exits
//! with status 1); then G = K Π with K of Eq. 156 (Eq. 86 with R = I, t = 0), compared with
//! Eq. 119; and f of Eq. 148 for Eq. 156 with s_x = s_y = 752/2 · 6e-3 mm (Eq. 157), compared with
//! the paper's 6.0032 mm.
//!
//! Run with `cargo run -p docam --example sec6_3_plane`.

use std::error::Error;
use std::process::ExitCode;

use docam::article;
use docam::camera::{Camera, EulerZyz, Extrinsics, Intrinsics, NormalizedFrame, focal_from_k};
use nalgebra::{Matrix3, Vector3};

/// The tolerance of the Π check: Eq. 118 is printed to 4 decimals.
const PI_TOLERANCE: f64 = 1e-4;

fn print_side_by_side(title: &str, computed: &Matrix3<f64>, published: &Matrix3<f64>) -> f64 {
    println!("{title}");
    println!("  {:<36}  {:<30}", "computed", "paper");
    for i in 0..3 {
        let row = |m: &Matrix3<f64>, digits: usize| {
            (0..3)
                .map(|j| format!("{:>10.*}", digits, m[(i, j)]))
                .collect::<Vec<_>>()
                .join(" ")
        };
        println!("  {}    {}", row(computed, 6), row(published, 4));
    }
    let diff = (computed - published).amax();
    println!("  max |computed − paper| = {diff:.3e}");
    diff
}

fn run() -> Result<ExitCode, Box<dyn Error>> {
    let s = Vector3::from(article::SEC63_TRANSLATION); // Eq. 117
    let [phi, theta, gamma] = article::SEC63_EULER;
    let angles = EulerZyz { phi, theta, gamma };
    let pi_paper = article::matrix(&article::SEC63_PLANE); // Eq. 118
    let g_paper = article::matrix(&article::SEC63_HOMOGRAPHY); // Eq. 119
    // Eq. 156, in the normalized units of a 752 × 480 image (App. B.3)
    let k156 = Intrinsics::from_matrix(&article::matrix(&article::APPB_K))?;

    println!(
        "Sec. 6.3, Eq. 117: s = [{:.4}, {:.4}, {:.4}]^T, φ = {}, θ = {}, γ = {}",
        s.x, s.y, s.z, angles.phi, angles.theta, angles.gamma
    );
    println!();

    let q = angles.rotation(); // Eq. 107
    let pi = hom::reference_plane(&q, &s); // Eq. 84
    let pi_diff = print_side_by_side("Π = [q1 q2 s] (Eq. 84) vs Eq. 118", &pi, &pi_paper);
    let pi_ok = pi_diff <= PI_TOLERANCE;
    println!(
        "  {} (tolerance {PI_TOLERANCE:e})",
        if pi_ok { "agrees" } else { "DISAGREES" }
    );
    println!();

    // Eq. 86 with R = I and t = 0: G = K Π.
    let camera = Camera::new(&k156, Extrinsics::identity())?;
    let g = camera.plane_homography(&q, &s)?;
    print_side_by_side(
        "G = K Π (Eq. 86, K of Eq. 156) vs Eq. 119",
        g.matrix(),
        &g_paper,
    );
    // Diagnostic: the K for which the paper's own Eq. 118 and Eq. 119 agree, G_119 Π_118^-1.
    let implied = pi_paper.try_inverse().map(|inv| g_paper * inv);
    if let Some(k_implied) = implied {
        println!("  the K implied by the paper's numbers, G_119 Π_118^-1 (cf. Eq. 156):");
        for i in 0..3 {
            println!(
                "    {:>10.4} {:>10.4} {:>10.4}",
                k_implied[(i, 0)],
                k_implied[(i, 1)],
                k_implied[(i, 2)]
            );
        }
    }
    println!();

    // App. B.3: f by Eq. 148 with s_x = s_y = 752/2 · 6e-3 mm (Eq. 157) and σ = 0.
    let unit = NormalizedFrame::new(752, 480)?.unit_length(6e-3);
    let f = focal_from_k(&k156, unit, unit, 0.0)?;
    println!(
        "f (Eq. 148, K of Eq. 156, s_x = s_y = {unit:.4} mm, σ = 0) = {f:.4} mm; paper: {:.4} mm; difference {:+.4} mm",
        article::APPB_FOCAL_MM,
        f - article::APPB_FOCAL_MM
    );
    if let Some(m) = implied {
        // Its entries below the diagonal are only rounding-level (~1e-5), not zero, so the upper
        // triangle is read directly, normalized to K_33 = 1.
        let k33 = m[(2, 2)];
        let k_implied = Intrinsics {
            fx: m[(0, 0)] / k33,
            fy: m[(1, 1)] / k33,
            skew: m[(0, 1)] / k33,
            cx: m[(0, 2)] / k33,
            cy: m[(1, 2)] / k33,
        };
        let f_implied = focal_from_k(&k_implied, unit, unit, 0.0)?;
        println!("f (Eq. 148, the K implied by Eq. 118–119)         = {f_implied:.4} mm");
    }

    Ok(if pi_ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

fn main() -> ExitCode {
    match run() {
        Ok(code) => code,
        Err(e) => {
            eprintln!("sec6_3_plane: {e}");
            ExitCode::FAILURE
        }
    }
}
