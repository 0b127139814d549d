//! Table 1 of the paper (P1–P25), each law a property test for n = 1, 2 and 3
//! (`pNN_…::n1`, `::n2`, `::n3`). Conventions of the table: λ ≠ 0, γ1 and γ2 any scalars,
//! x an n-vector (Eq. 1), Ξ_s the matrix of Eq. 13 ([`hom::xi`]), y = λ H_s[x], M (n+1)×(n+1),
//! W m×(n+1).
//!
//! Where the printed table is wrong or unreadable, the test states what is tested instead:
//! - P6 is garbled in print. Read as H_s[W H_s[x]] = [W; H[0_n]^T] H_s[x] = [W H_s[x]; s]: the
//!   matrix W with the row H[0_n]^T = [0 … 0 1] appended maps H_s[x] to H_s of its image.
//! - P19 and P20 omit the condition s ≠ 0 (and P19 needs s/λ ≠ 0): P_{M,0} is not defined,
//!   because H_0 has no inverse of the form of Eq. 9.
//! - P22 writes 𝕀_n; M is (n+1)×(n+1), so the identity is 𝕀_{n+1}.
//! - P24 as printed, H_s[P_{M,s}[x]] = s / S[M H[x]] · M H[x], holds only for s = 1 (for M = 𝕀
//!   and s = 2 its left side is [x; 2] and its right side [2x; 2]). What follows from P2 and Eq. 15
//!   is H_s[P_{M,s}[x]] = s / S[M H_s[x]] · M H_s[x]: that is tested, and the printed form at s = 1.
//!
//! Tolerances: see `common` (ROUNDING = 1e-14, PROJ = 1e-13, SOLVE = 1e-12, each relative to the
//! magnitude named at the comparison).

use hom::{
    from_homogeneous, from_homogeneous_with, project, project_inverse_with, project_with, scale_of,
    to_homogeneous, to_homogeneous_with, truncate, xi,
};
use proptest::prelude::*;

law! {
    /// P1: H_s^-1[H_s[x]] = x, s ≠ 0.
    p01_inverse_undoes_h_s(x in point(), s in nonzero()) {
        let hx = to_homogeneous_with(&x, s);
        let back = some("H_s^-1[H_s[x]]", from_homogeneous_with(&hx, s))?;
        // ROUNDING relative to ‖H_s[x]‖
        close("P1", &back, &x, ROUNDING, hx.norm())?;
    }
}

law! {
    /// P2: H_s[H_s^-1[y]] = (s / S[y]) y, s ≠ 0.
    p02_h_s_of_inverse_rescales_y(y in hvec(), s in nonzero()) {
        let x = some("H_s^-1[y]", from_homogeneous_with(&y, s))?;
        let rhs = y * (s / scale_of(&y));
        // ROUNDING relative to |s| ‖y‖ / |S[y]| = ‖right side‖
        close("P2", &to_homogeneous_with(&x, s), &rhs, ROUNDING, inv_mag(&y, s))?;
    }
}

law! {
    /// P3: x = H_s^-1[y] ⟺ (S[y] / s) H_s[x] = y, s ≠ 0. Both directions: from x to y = λ H_s[x],
    /// and from a random y to x.
    p03_inverse_iff_rescaled_h_s(
        x in point(), lambda in nonzero(), s in nonzero(), y in hvec()
    ) {
        // ⇐: y1 = λ H_s[x] satisfies (S[y1] / s) H_s[x] = y1, so H_s^-1[y1] must be x.
        let hx = to_homogeneous_with(&x, s);
        let y1 = hx * lambda;
        // ROUNDING relative to ‖y1‖, then to ‖H_s[x]‖
        close("P3 premise", &(hx * (scale_of(&y1) / s)), &y1, ROUNDING, y1.norm())?;
        let x1 = some("H_s^-1[y1]", from_homogeneous_with(&y1, s))?;
        close("P3 ⇐", &x1, &x, ROUNDING, hx.norm())?;
        // ⇒: x2 = H_s^-1[y] gives back y as (S[y] / s) H_s[x2]. ROUNDING relative to ‖y‖.
        let x2 = some("H_s^-1[y]", from_homogeneous_with(&y, s))?;
        let y2 = to_homogeneous_with(&x2, s) * (scale_of(&y) / s);
        close("P3 ⇒", &y2, &y, ROUNDING, y.norm())?;
    }
}

law! {
    /// P4: H_s[λ x] = λ H_{s/λ}[x] (any s, zero included).
    p04_h_s_of_scaled_point(x in point(), lambda in nonzero(), s in coord()) {
        let lhs = to_homogeneous_with(&(x * lambda), s);
        let rhs = to_homogeneous_with(&x, s / lambda) * lambda;
        // ROUNDING relative to ‖H_s[λ x]‖
        close("P4", &lhs, &rhs, ROUNDING, lhs.norm())?;
    }
}

law! {
    /// P5: λ H_s[x] = H_{λ s}[λ x] (any s, zero included).
    p05_scaled_h_s(x in point(), lambda in nonzero(), s in coord()) {
        let lhs = to_homogeneous_with(&x, s) * lambda;
        let rhs = to_homogeneous_with(&(x * lambda), lambda * s);
        // ROUNDING relative to ‖λ H_s[x]‖
        close("P5", &lhs, &rhs, ROUNDING, lhs.norm())?;
    }
}

law! {
    /// P6 (garbled in print): H_s[W H_s[x]] = [W; H[0_n]^T] H_s[x] = [W H_s[x]; s], for W of size
    /// m×(n+1) (m = 3, 4, 2 for n = 1, 2, 3).
    p06_h_s_of_w_h_s_is_w_with_row_h_0_applied(x in point(), s in coord(), w in wide()) {
        let hx = to_homogeneous_with(&x, s);
        let wx = w * hx;
        let lhs = to_homogeneous_with(&wx, s);
        // [W; H[0_n]^T]: W with the row [0 … 0 1] appended
        let last = to_homogeneous(&V::zeros());
        let wb = Wb::from_fn(|i, j| if i < w.nrows() { w[(i, j)] } else { last[j] });
        // ROUNDING relative to ‖W‖ ‖H_s[x]‖
        let mag = w.norm() * hx.norm();
        close("P6 matrix form", &lhs, &(wb * hx), ROUNDING, mag)?;
        close("P6 head", &truncate(&lhs), &wx, ROUNDING, mag)?;
        prop_assert_eq!(scale_of(&lhs), s);
    }
}

law! {
    /// P7: H_s[x1 ± x2] = H_{s1}[x1] ± H_{s2}[x2] with s1 ± s2 = s.
    p07_h_s_of_sum_and_difference(
        x1 in point(), x2 in point(), s1 in coord(), s2 in coord()
    ) {
        let (h1, h2) = (to_homogeneous_with(&x1, s1), to_homogeneous_with(&x2, s2));
        // ROUNDING relative to ‖H_{s1}[x1]‖ + ‖H_{s2}[x2]‖
        let mag = h1.norm() + h2.norm();
        close("P7 +", &to_homogeneous_with(&(x1 + x2), s1 + s2), &(h1 + h2), ROUNDING, mag)?;
        close("P7 −", &to_homogeneous_with(&(x1 - x2), s1 - s2), &(h1 - h2), ROUNDING, mag)?;
    }
}

law! {
    /// P8: H_s^-1[λ y] = H_s^-1[y], s ≠ 0.
    p08_inverse_invariant_to_scaling_of_y(y in hvec(), lambda in nonzero(), s in nonzero()) {
        let lhs = some("H_s^-1[λ y]", from_homogeneous_with(&(y * lambda), s))?;
        let rhs = some("H_s^-1[y]", from_homogeneous_with(&y, s))?;
        // ROUNDING relative to |s| ‖y‖ / |S[y]|
        close("P8", &lhs, &rhs, ROUNDING, inv_mag(&y, s))?;
    }
}

law! {
    /// P9: λ H_s^-1[y] = H_{λ s}^-1[y], s ≠ 0.
    p09_scaled_inverse_is_inverse_with_scaled_s(
        y in hvec(), lambda in nonzero(), s in nonzero()
    ) {
        let lhs = some("H_s^-1[y]", from_homogeneous_with(&y, s))? * lambda;
        let rhs = some("H_{λs}^-1[y]", from_homogeneous_with(&y, lambda * s))?;
        // ROUNDING relative to |λ s| ‖y‖ / |S[y]|
        close("P9", &lhs, &rhs, ROUNDING, inv_mag(&y, lambda * s))?;
    }
}

law! {
    /// P10: H_0^-1[γ1 y1 + γ2 y2] = γ1 H_0^-1[y1] + γ2 H_0^-1[y2] (any y, scale 0 included).
    p10_truncate_is_linear(y1 in any_hvec(), y2 in any_hvec(), g1 in coord(), g2 in coord()) {
        let lhs = truncate(&(y1 * g1 + y2 * g2));
        let rhs = truncate(&y1) * g1 + truncate(&y2) * g2;
        // ROUNDING relative to |γ1| ‖y1‖ + |γ2| ‖y2‖
        close("P10", &lhs, &rhs, ROUNDING, g1.abs() * y1.norm() + g2.abs() * y2.norm())?;
    }
}

law! {
    /// P11: S[γ1 x1 + γ2 x2] = γ1 S[x1] + γ2 S[x2], for n-vectors and for (n+1)-vectors.
    p11_scale_is_linear(
        x1 in point(), x2 in point(), y1 in any_hvec(), y2 in any_hvec(),
        g1 in coord(), g2 in coord()
    ) {
        // ROUNDING relative to |γ1| ‖x1‖ + |γ2| ‖x2‖ (and the same for y)
        close_f64(
            "P11 (n-vectors)",
            scale_of(&(x1 * g1 + x2 * g2)),
            g1 * scale_of(&x1) + g2 * scale_of(&x2),
            ROUNDING,
            g1.abs() * x1.norm() + g2.abs() * x2.norm(),
        )?;
        close_f64(
            "P11 ((n+1)-vectors)",
            scale_of(&(y1 * g1 + y2 * g2)),
            g1 * scale_of(&y1) + g2 * scale_of(&y2),
            ROUNDING,
            g1.abs() * y1.norm() + g2.abs() * y2.norm(),
        )?;
    }
}

law! {
    /// P12: H_s^-1[y1 + y2] = (S[y1] H_s^-1[y1] + S[y2] H_s^-1[y2]) / S[y1 + y2], s ≠ 0.
    p12_inverse_of_sum_is_scale_weighted_mean(y1 in hvec(), y2 in hvec(), s in nonzero()) {
        let y12 = y1 + y2;
        prop_assume!(away_from_infinity(&y12));
        let (a, b, c) = (scale_of(&y1), scale_of(&y2), scale_of(&y12));
        let x1 = some("H_s^-1[y1]", from_homogeneous_with(&y1, s))?;
        let x2 = some("H_s^-1[y2]", from_homogeneous_with(&y2, s))?;
        let lhs = some("H_s^-1[y1 + y2]", from_homogeneous_with(&y12, s))?;
        let rhs = (x1 * a + x2 * b) / c;
        // ROUNDING relative to |s| (‖y1‖ + ‖y2‖) / |S[y1 + y2]|
        let mag = s.abs() * (y1.norm() + y2.norm()) / c.abs();
        close("P12", &lhs, &rhs, ROUNDING, mag)?;
    }
}

law! {
    /// P13: H_s^-1[y1 + y2] − H_s^-1[y1] = S[y2] / S[y1 + y2] · (H_s^-1[y2] − H_s^-1[y1]), s ≠ 0.
    p13_inverse_of_sum_moves_along_the_segment(y1 in hvec(), y2 in hvec(), s in nonzero()) {
        let y12 = y1 + y2;
        prop_assume!(away_from_infinity(&y12));
        let (b, c) = (scale_of(&y2), scale_of(&y12));
        let x1 = some("H_s^-1[y1]", from_homogeneous_with(&y1, s))?;
        let x2 = some("H_s^-1[y2]", from_homogeneous_with(&y2, s))?;
        let x12 = some("H_s^-1[y1 + y2]", from_homogeneous_with(&y12, s))?;
        let lhs = x12 - x1;
        let rhs = (x2 - x1) * (b / c);
        // ROUNDING relative to |s| (‖y1‖ + ‖y2‖) / |S[y1 + y2]| + ‖x1‖ + |S[y2] / S[y1 + y2]| (‖x1‖ + ‖x2‖)
        let mag = s.abs() * (y1.norm() + y2.norm()) / c.abs()
            + x1.norm()
            + (b / c).abs() * (x1.norm() + x2.norm());
        close("P13", &lhs, &rhs, ROUNDING, mag)?;
    }
}

law! {
    /// P14: H_s[x] = Ξ_s H[x] (any s, zero included).
    p14_h_s_is_xi_s_times_h(x in point(), s in coord()) {
        let lhs = to_homogeneous_with(&x, s);
        // ROUNDING relative to ‖H_s[x]‖
        close("P14", &lhs, &(xi::<D>(s) * to_homogeneous(&x)), ROUNDING, lhs.norm())?;
    }
}

law! {
    /// P15: H_s^-1[y] = H^-1[Ξ_s^-1 y], s ≠ 0.
    p15_inverse_is_h_inverse_of_xi_s_inverse_y(y in hvec(), s in nonzero()) {
        let xi_inv = some("Ξ_s^-1", xi::<D>(s).try_inverse())?;
        let lhs = some("H_s^-1[y]", from_homogeneous_with(&y, s))?;
        let rhs = some("H^-1[Ξ_s^-1 y]", from_homogeneous(&(xi_inv * y)))?;
        // ROUNDING relative to |s| ‖y‖ / |S[y]|
        close("P15", &lhs, &rhs, ROUNDING, inv_mag(&y, s))?;
    }
}

law! {
    /// P16: P_{λM,s}[x] = P_{M,s}[x], s ≠ 0.
    p16_projection_invariant_to_scaling_of_m(
        m in matrix(), x in point(), lambda in nonzero(), s in nonzero()
    ) {
        let y = m * to_homogeneous_with(&x, s);
        prop_assume!(away_from_infinity(&y));
        let lhs = some("P_{λM,s}[x]", project_with(&(m * lambda), &x, s))?;
        let rhs = some("P_{M,s}[x]", project_with(&m, &x, s))?;
        // PROJ relative to |s| ‖M H_s[x]‖ / |S[M H_s[x]]|
        close("P16", &lhs, &rhs, PROJ, inv_mag(&y, s))?;
    }
}

law! {
    /// P17: P_{M,s}^-1[x] = P_{M^-1,s}[x], det M ≠ 0: P_{M^-1,s} undoes P_{M,s} and the reverse,
    /// and `project_inverse_with` is P_{M^-1,s}.
    p17_inverse_projection_is_projection_by_inverse(m in matrix(), x in point(), s in nonzero()) {
        let m_inv = some("M^-1", m.try_inverse())?;
        let hx = to_homogeneous_with(&x, s);
        prop_assume!(away_from_infinity(&(m * hx)) && away_from_infinity(&(m_inv * hx)));
        // P_{M^-1,s}[P_{M,s}[x]] = x; SOLVE relative to ‖H_s[x]‖ + ‖H_s[P_{M,s}[x]]‖
        let fwd = some("P_{M,s}[x]", project_with(&m, &x, s))?;
        let back = some("P_{M^-1,s}[P_{M,s}[x]]", project_with(&m_inv, &fwd, s))?;
        close("P17 M^-1 after M", &back, &x, SOLVE, hx.norm() + to_homogeneous_with(&fwd, s).norm())?;
        // P_{M,s}[P_{M^-1,s}[x]] = x
        let inv = some("P_{M^-1,s}[x]", project_with(&m_inv, &x, s))?;
        let again = some("P_{M,s}[P_{M^-1,s}[x]]", project_with(&m, &inv, s))?;
        close("P17 M after M^-1", &again, &x, SOLVE, hx.norm() + to_homogeneous_with(&inv, s).norm())?;
        // project_inverse_with(M) = P_{M^-1,s}; PROJ relative to |s| ‖M^-1 H_s[x]‖ / |S[·]|
        let pinv = some("P_{M,s}^-1[x]", project_inverse_with(&m, &x, s))?;
        close("P17 project_inverse_with", &pinv, &inv, PROJ, inv_mag(&(m_inv * hx), s))?;
    }
}

law! {
    /// P18: x2 = P_{M,s}[x1] ⟺ P_{M^-1,s}[x2] = x1, det M ≠ 0. Both directions, and a point x3
    /// other than x2 (‖x3 − x2‖ ≥ 1) is not mapped back onto x1.
    p18_projection_by_m_iff_projection_by_inverse(
        m in matrix(), x1 in point(), z in point(), d in point(), s in nonzero()
    ) {
        let m_inv = some("M^-1", m.try_inverse())?;
        prop_assume!(d.norm() >= 1.0);
        prop_assume!(away_from_infinity(&(m * to_homogeneous_with(&x1, s))));
        prop_assume!(away_from_infinity(&(m_inv * to_homogeneous_with(&z, s))));
        // ⇒: x2 = P_{M,s}[x1] gives P_{M^-1,s}[x2] = x1 (SOLVE relative to ‖H_s[x1]‖ + ‖H_s[x2]‖)
        let x2 = some("P_{M,s}[x1]", project_with(&m, &x1, s))?;
        let mag = to_homogeneous_with(&x1, s).norm() + to_homogeneous_with(&x2, s).norm();
        let back = some("P_{M^-1,s}[x2]", project_with(&m_inv, &x2, s))?;
        close("P18 ⇒", &back, &x1, SOLVE, mag)?;
        // ⇐: z1 = P_{M^-1,s}[z] gives P_{M,s}[z1] = z
        let z1 = some("P_{M^-1,s}[z]", project_with(&m_inv, &z, s))?;
        let z2 = some("P_{M,s}[z1]", project_with(&m, &z1, s))?;
        let zmag = to_homogeneous_with(&z, s).norm() + to_homogeneous_with(&z1, s).norm();
        close("P18 ⇐", &z2, &z, SOLVE, zmag)?;
        // only x2 maps back onto x1: x3 = x2 + d lands at least 1e-6 · mag away (P is one-to-one)
        if let Some(b3) = project_with(&m_inv, &(x2 + d), s) {
            prop_assert!((b3 - x1).norm() > 1e-6 * mag, "x2 + d mapped back onto x1: {b3:?}");
        }
    }
}

law! {
    /// P19: P_{M,s}[λ x] = λ P_{M,s/λ}[x] (s ≠ 0, which the table omits).
    p19_projection_of_scaled_point(m in matrix(), x in point(), lambda in nonzero(), s in nonzero()) {
        let y = m * to_homogeneous_with(&(x * lambda), s);
        prop_assume!(away_from_infinity(&y));
        let lhs = some("P_{M,s}[λx]", project_with(&m, &(x * lambda), s))?;
        let rhs = some("P_{M,s/λ}[x]", project_with(&m, &x, s / lambda))? * lambda;
        // PROJ relative to |s| ‖M H_s[λx]‖ / |S[M H_s[λx]]|
        close("P19", &lhs, &rhs, PROJ, inv_mag(&y, s))?;
    }
}

law! {
    /// P20: λ P_{M,s}[x] = P_{M,λs}[λ x] (s ≠ 0, which the table omits).
    p20_scaled_projection(m in matrix(), x in point(), lambda in nonzero(), s in nonzero()) {
        let y = m * to_homogeneous_with(&x, s);
        prop_assume!(away_from_infinity(&y));
        let lhs = some("P_{M,s}[x]", project_with(&m, &x, s))? * lambda;
        let rhs = some("P_{M,λs}[λx]", project_with(&m, &(x * lambda), lambda * s))?;
        // PROJ relative to |λ s| ‖M H_s[x]‖ / |S[M H_s[x]]|
        close("P20", &lhs, &rhs, PROJ, inv_mag(&y, lambda * s))?;
    }
}

law! {
    /// P21: P_{M2,s}[P_{M1,s}[x]] = P_{M2 M1,s}[x].
    p21_projections_compose(m1 in matrix(), m2 in matrix(), x in point(), s in nonzero()) {
        let y1 = m1 * to_homogeneous_with(&x, s);
        prop_assume!(away_from_infinity(&y1));
        let x1 = some("P_{M1,s}[x]", project_with(&m1, &x, s))?;
        let y2 = m2 * to_homogeneous_with(&x1, s);
        prop_assume!(away_from_infinity(&y2));
        let lhs = some("P_{M2,s}[P_{M1,s}[x]]", project_with(&m2, &x1, s))?;
        let rhs = some("P_{M2 M1,s}[x]", project_with(&(m2 * m1), &x, s))?;
        // SOLVE relative to |s| ‖y1‖ / |S[y1]| + |s| ‖y2‖ / |S[y2]|: the error of the first
        // projection is carried through the second one
        close("P21", &lhs, &rhs, SOLVE, inv_mag(&y1, s) + inv_mag(&y2, s))?;
    }
}

law! {
    /// P22: P_{𝕀,s}[x] = x, with 𝕀 the (n+1)×(n+1) identity (printed 𝕀_n), s ≠ 0.
    p22_identity_projection_is_identity(x in point(), s in nonzero()) {
        let p = some("P_{I,s}[x]", project_with(&M::identity(), &x, s))?;
        // ROUNDING relative to ‖H_s[x]‖
        close("P22", &p, &x, ROUNDING, to_homogeneous_with(&x, s).norm())?;
    }
}

law! {
    /// P23: P_{M,s}[x] = P_{Ξ_s^-1 M Ξ_s}[x], s ≠ 0, with Ξ_s from `hom::xi`.
    p23_projection_with_s_is_projection_by_similar_matrix(
        m in matrix(), x in point(), s in nonzero()
    ) {
        let y = m * to_homogeneous_with(&x, s);
        prop_assume!(away_from_infinity(&y));
        let xi_s = xi::<D>(s);
        let similar = some("Ξ_s^-1", xi_s.try_inverse())? * m * xi_s;
        let lhs = some("P_{M,s}[x]", project_with(&m, &x, s))?;
        let rhs = some("P_{Ξ^-1 M Ξ}[x]", project(&similar, &x))?;
        // PROJ relative to |s| ‖M H_s[x]‖ / |S[M H_s[x]]|
        close("P23", &lhs, &rhs, PROJ, inv_mag(&y, s))?;
    }
}

law! {
    /// P24 (corrected): H_s[P_{M,s}[x]] = s / S[M H_s[x]] · M H_s[x], s ≠ 0; and the printed form
    /// H[P_M[x]] = M H[x] / S[M H[x]], which is the case s = 1.
    p24_h_s_of_projection_is_rescaled_m_h_s(m in matrix(), x in point(), s in nonzero()) {
        let y = m * to_homogeneous_with(&x, s);
        let y1 = m * to_homogeneous(&x);
        prop_assume!(away_from_infinity(&y) && away_from_infinity(&y1));
        let lhs = to_homogeneous_with(&some("P_{M,s}[x]", project_with(&m, &x, s))?, s);
        // PROJ relative to |s| ‖M H_s[x]‖ / |S[M H_s[x]]| = ‖right side‖
        close("P24", &lhs, &(y * (s / scale_of(&y))), PROJ, inv_mag(&y, s))?;
        let lhs1 = to_homogeneous(&some("P_M[x]", project(&m, &x))?);
        close("P24 at s = 1", &lhs1, &(y1 / scale_of(&y1)), PROJ, inv_mag(&y1, 1.0))?;
    }
}

/// P24 as printed (H in place of H_s on the right) is not the law for s ≠ 1: with M = 𝕀, s = 2 and
/// x = 1 its left side is H_2[x] = [1, 1, 2] and its right side 2 H[x] = [2, 2, 2].
#[test]
fn p24_printed_form_with_h_fails_for_s_other_than_1() {
    let x = nalgebra::Vector2::new(1.0, 1.0);
    let m = nalgebra::Matrix3::identity();
    let s = 2.0;
    let lhs = to_homogeneous_with(&project_with(&m, &x, s).unwrap(), s);
    let mh = m * to_homogeneous(&x);
    let printed = mh * (s / scale_of(&mh));
    let corrected = {
        let mhs = m * to_homogeneous_with(&x, s);
        mhs * (s / scale_of(&mhs))
    };
    assert_eq!(lhs, corrected);
    assert_eq!(lhs, nalgebra::Vector3::new(1.0, 1.0, 2.0));
    assert_eq!(printed, nalgebra::Vector3::new(2.0, 2.0, 2.0));
}

law! {
    /// P25: P_{M,s}[H_s^-1[y]] = H_s^-1[M y], s ≠ 0.
    p25_projection_of_inverse_is_inverse_of_m_y(m in matrix(), y in hvec(), s in nonzero()) {
        let my = m * y;
        prop_assume!(away_from_infinity(&my));
        let x = some("H_s^-1[y]", from_homogeneous_with(&y, s))?;
        let lhs = some("P_{M,s}[H_s^-1[y]]", project_with(&m, &x, s))?;
        let rhs = some("H_s^-1[M y]", from_homogeneous_with(&my, s))?;
        // PROJ relative to |s| ‖M y‖ / |S[M y]|
        close("P25", &lhs, &rhs, PROJ, inv_mag(&my, s))?;
    }
}
