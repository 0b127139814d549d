//! The numbers the article (the paper) publishes, for its examples to be reproduced: the Fig. 12
//! homography (App. A, Eq. 128–130), the document-scanning example (Sec. 6.3, Eq. 117–119) and the
//! calibration example (App. B.3, Eq. 155–157). Values are as printed (4 decimals); coordinates are
//! in the paper's normalized image units (App. B, Eq. 157: half the image width = 1).

/// ρ_k, the corners of the letter-size page of Fig. 12 on the reference plane (Eq. 128, aspect
/// 1:1.2941). Eq. 128 itself is lost from the published text; this order is the one the paper's
/// G (Eq. 130) implies: `P_{G^-1}[μ_k]` rounds to these (to 5e-4). It is the corner numbering of
/// Sec. 6.2: ρ_2 = Tρ_1, ρ_4 = Tρ_3 (Eq. 91), so 1–3 and 2–4 are the diagonals.
pub const FIG12_PAGE_CORNERS: [[f64; 2]; 4] = [
    [1.0, 1.2941],
    [-1.0, 1.2941],
    [-1.0, -1.2941],
    [1.0, -1.2941],
];

/// μ_k, the imaged corners of the page in Fig. 12(a) (Eq. 129), normalized image units.
pub const FIG12_IMAGE_CORNERS: [[f64; 2]; 4] = [
    [-0.2858, 0.5661],
    [0.3826, -0.0938],
    [-0.2884, -0.5403],
    [-0.8479, -0.1135],
];

/// G of Eq. 130, row-major, mapping [`FIG12_PAGE_CORNERS`] to [`FIG12_IMAGE_CORNERS`] (up to scale).
pub const FIG12_HOMOGRAPHY: [[f64; 3]; 3] = [
    [-0.2437, 0.2292, -0.2442],
    [0.2258, 0.1870, -0.0888],
    [-0.0524, -0.0989, 0.8497],
];

/// The translation s of the page's plane estimated in Sec. 6.3 (Eq. 117).
pub const SEC63_TRANSLATION: [f64; 3] = [-0.2289, 0.0561, 2.9236];
/// The Euler angles (φ, θ, γ) of Eq. 117, radians, of Q = Q_z(φ) Q_y(θ) Q_z(γ) (Eq. 107).
pub const SEC63_EULER: [f64; 3] = [0.6776, 0.9879, 2.3041];
/// Π = [q_1 q_2 s] of Eq. 118, row-major.
pub const SEC63_PLANE: [[f64; 3]; 3] = [
    [-0.7528, 0.1010, -0.2289],
    [0.3478, -0.7779, 0.0561],
    [0.5588, 0.6202, 2.9236],
];
/// G = K Π of Eq. 119, row-major, with K of Eq. 156.
pub const SEC63_HOMOGRAPHY: [[f64; 3]; 3] = [
    [-2.0219, 0.2429, -0.7272],
    [0.9237, -2.0786, 0.1298],
    [0.5588, 0.6202, 2.9236],
];

/// W̃ of Eq. 155 (row-major), the SVD solution of Eq. 143 for the camera of App. B.3. Negative
/// definite: its sign must be normalized before Eq. 147 (CONVENTIONS.md, pitfalls).
pub const APPB_W: [[f64; 3]; 3] = [
    [-0.1389, 0.0005, -0.0058],
    [0.0005, -0.1378, -0.0008],
    [-0.0058, -0.0008, -0.9806],
];
/// K of Eq. 156 (row-major), the paper's intrinsics in normalized units of a 752×480 image.
pub const APPB_K: [[f64; 3]; 3] = [
    [2.6563, -0.0103, -0.0419],
    [0.0, 2.6674, -0.0059],
    [0.0, 0.0, 1.0],
];
/// The focal length the paper obtains from Eq. 148 with Eq. 156 (mm).
pub const APPB_FOCAL_MM: f64 = 6.0032;

/// A row-major 3×3 array as an nalgebra matrix.
///
/// ```
/// let g = docam::article::matrix(&docam::article::FIG12_HOMOGRAPHY);
/// assert_eq!(g[(2, 2)], 0.8497);
/// ```
#[must_use]
pub fn matrix(rows: &[[f64; 3]; 3]) -> nalgebra::Matrix3<f64> {
    nalgebra::Matrix3::from_fn(|r, c| rows[r][c])
}

/// A list of 2-D points as nalgebra vectors.
///
/// ```
/// let mu = docam::article::points(&docam::article::FIG12_IMAGE_CORNERS);
/// assert_eq!(mu[3].x, -0.8479);
/// ```
#[must_use]
pub fn points<const N: usize>(pts: &[[f64; 2]; N]) -> [nalgebra::Vector2<f64>; N] {
    pts.map(|[x, y]| nalgebra::Vector2::new(x, y))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fig12_corner_order_is_the_one_eq130_implies() {
        let g_inv = matrix(&FIG12_HOMOGRAPHY).try_inverse().unwrap();
        for (mu, rho) in points(&FIG12_IMAGE_CORNERS)
            .iter()
            .zip(points(&FIG12_PAGE_CORNERS))
        {
            let back = hom::project(&g_inv, mu).unwrap();
            assert!((back - rho).amax() < 5e-4, "{back} vs {rho}");
        }
    }
}
