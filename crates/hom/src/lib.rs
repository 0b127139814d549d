//! Operator-based homogeneous coordinates and the projective geometry of the line and the plane,
//! after R. Juarez-Salazar and V. H. Diaz-Ramirez, "Operator-based homogeneous coordinates:
//! application in camera document scanning", Opt. Eng. 56(7) 070801 (2017), Sec. 2–4.
//!
//! Points are nalgebra vectors (`Vector2<f64>` for the plane); the operators work for points of
//! any dimension n through nalgebra's type-level dimensions. Every operator that divides by a
//! scale returns an [`Option`]: `None` for an ideal point, never a silent division by zero.
//!
//! | paper | equation | function |
//! |---|---|---|
//! | `H[x] = [x; 1]` | Eq. 2 | [`to_homogeneous`] |
//! | `H_0[x] = [x; 0]` | Eq. 4 | [`direction`] |
//! | `H_s[x] = [x; s]` | Eq. 6 | [`to_homogeneous_with`] |
//! | `S[y], the last entry` | Eq. 3 | [`scale_of`] |
//! | `H_0^-1[y]` | Eq. 8 | [`truncate`] |
//! | `H_s^-1[y] = s/S[y] · H_0^-1[y]` | Eq. 9 | [`from_homogeneous_with`] |
//! | `H^-1[y] = H_1^-1[y]` | Eq. 9 | [`from_homogeneous`], batch [`from_homogeneous_into`] |
//! | `Ξ_s` | Eq. 13 | [`xi`] |
//! | `ideal point H_0[x], x ≠ 0` | Eq. 5 | [`is_ideal`] (with a tolerance) |
//! | `P_M[x] = H^-1[M H[x]]` | Eq. 14 | [`project`], batch [`project_into`], [`project_iter`] |
//! | `P_{M,s}[x] = H_s^-1[M H_s[x]]` | Eq. 15 | [`project_with`] |
//! | `P_{M,s}^-1 = P_{M^-1,s}` | Eq. 17 | [`project_inverse_with`] |
//! | `Π_1 = [q_1 s], det Π_1` | Eq. 26 | [`reference_line`], [`reference_line_distance`] |
//! | `P_{Π_1}[x], the 1-D projection` | Eq. 27 | [`project_1d`] |
//! | `l^T H[x] = 0` | Eq. 32 | [`Line`] |
//! | `l = H[x_1] × H[x_2]` | Eq. 33 | [`line_through`], [`join`] |
//! | `λ H[x] = l_1 × l_2` | Eq. 34 | [`meet`] |
//! | `x = H^-1[l_1 × l_2]` | Eq. 35 | [`intersection`] |
//! | `parallel lines l, l + δ H[0_2]` | Eq. 36 | [`parallel_line`], [`are_parallel`] |
//! | `ψ = [-l_2, l_1, 0] = l × l_∞` | Eq. 44, 47 | [`ideal_point`] |
//! | `l_∞ = H[0_2]` | Eq. 46 | [`LINE_AT_INFINITY`] |
//! | `λ d = H_0^-1[l × l_∞]` | Eq. 48 | [`line_direction`] |
//! | `Π_2 = [q_1 q_2 s]` | Eq. 54 | [`reference_plane`] |
//! | `q_3 = q_1 × q_2, det Π_2` | Eq. 66, Sec. 4.4 | [`reference_plane_normal`], [`reference_plane_distance`] |
//! | `P_{Π_2}[x], the 2-D projection` | Eq. 55 | [`project`] with Π_2 |
//! | `m = Π^-T l` | Eq. 59 | [`transform_line`] |
//! | `(M u) × (M v) = det(M) M^-T (u × v)` | Eq. 64 | [`cofactor`] |
//! | `m_∞ = Π_2^-T l_∞ ∥ q_3` | Eq. 67 | [`horizon`] |
//!
//! ```
//! use nalgebra::{Matrix3, Vector2};
//! // The point (1, 2) seen through a homography; the same point through λG (Eq. 16).
//! let g = Matrix3::new(1.0, 0.2, 3.0, 0.1, 1.0, -1.0, 0.01, 0.02, 1.0);
//! let x = Vector2::new(1.0, 2.0);
//! let a = hom::project(&g, &x).unwrap();
//! let b = hom::project(&(-4.0 * g), &x).unwrap();
//! assert!((a - b).norm() < 1e-12);
//! ```
#![deny(missing_docs)]

mod line;
mod operators;
mod projection;
mod reference;

pub use line::{
    LINE_AT_INFINITY, Line, are_parallel, cofactor, ideal_point, intersection, join,
    line_direction, line_through, meet, parallel_line, transform_line,
};
pub use operators::{
    direction, from_homogeneous, from_homogeneous_into, from_homogeneous_with, is_ideal, scale_of,
    to_homogeneous, to_homogeneous_with, truncate, xi,
};
pub use projection::{
    ProjMatrix, project, project_into, project_inverse_with, project_iter, project_with,
};
pub use reference::{
    horizon, project_1d, reference_line, reference_line_distance, reference_plane,
    reference_plane_distance, reference_plane_normal,
};
