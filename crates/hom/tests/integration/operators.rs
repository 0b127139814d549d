//! The equations of Sec. 2 beyond Table 1 (Eq. 5, 9, 11, 13, 14–18) as property tests for
//! n = 1, 2 and 3: ideal points, the `Option` results of H^-1 and P_M, and the batch functions.
//!
//! Tolerances: see `common` (ROUNDING = 1e-14, PROJ = 1e-13, SOLVE = 1e-12, each relative to the
//! magnitude named at the comparison).

use hom::{
    direction, from_homogeneous, from_homogeneous_into, from_homogeneous_with, is_ideal, project,
    project_into, project_inverse_with, project_iter, project_with, scale_of, to_homogeneous,
    to_homogeneous_with, truncate, xi,
};
use proptest::prelude::*;

/// A scalar λ with |λ| log-uniform in [1e-6, 1e6], either sign: Eq. 11 holds for every λ ≠ 0.
fn wide_lambda() -> impl Strategy<Value = f64> {
    (-6.0f64..=6.0, any::<bool>()).prop_map(|(e, neg)| {
        let m = 10f64.powf(e);
        if neg { -m } else { m }
    })
}

/// A scale t: exactly ±0 (an ideal point) or |t| log-uniform in [1e-300, 1e300], either sign;
/// with a head in [-10, 10]^n the quotient head / t is always representable.
fn scale_or_zero() -> impl Strategy<Value = f64> {
    prop_oneof![
        1 => Just(0.0),
        1 => Just(-0.0),
        4 => (-300.0f64..=300.0, any::<bool>()).prop_map(|(e, neg)| {
            let m = 10f64.powf(e);
            if neg { -m } else { m }
        }),
    ]
}

law! {
    /// Eq. 11: H_s^-1[λ y] = H_s^-1[y] for s, λ ≠ 0 (λ over twelve decades, either sign), and
    /// Eq. 30: H^-1[λ H[x]] = x.
    eq11_inverse_is_invariant_to_lambda(
        y in hvec(), x in point(), lambda in wide_lambda(), s in nonzero()
    ) {
        let lhs = some("H_s^-1[λ y]", from_homogeneous_with(&(y * lambda), s))?;
        let rhs = some("H_s^-1[y]", from_homogeneous_with(&y, s))?;
        // ROUNDING relative to |s| ‖y‖ / |S[y]|
        close("Eq. 11", &lhs, &rhs, ROUNDING, inv_mag(&y, s))?;
        let hx = to_homogeneous(&x);
        let back = some("H^-1[λ H[x]]", from_homogeneous(&(hx * lambda)))?;
        // ROUNDING relative to ‖H[x]‖
        close("Eq. 30", &back, &x, ROUNDING, hx.norm())?;
    }
}

law! {
    /// Eq. 5: λ H_0[x] with x ≠ 0 is an ideal point (`is_ideal` for every tolerance ≥ 0), λ H[x]
    /// is not (tolerance 1e-12: |S| = |λ| ≥ 0.1 > 1e-12 ‖λ x‖), and the zero vector is no point.
    eq05_is_ideal_on_h_0_of_x_and_not_on_h_of_x(x in point(), lambda in nonzero()) {
        prop_assume!(x.norm() >= 1e-3);
        prop_assert!(is_ideal(&(direction(&x) * lambda), 0.0));
        prop_assert!(is_ideal(&(direction(&x) * lambda), 1e-12));
        prop_assert!(!is_ideal(&(to_homogeneous(&x) * lambda), 1e-12));
        prop_assert!(!is_ideal(&Hv::zeros(), 1e-12));
        // and H^-1 has no answer for it
        prop_assert!(from_homogeneous(&(direction(&x) * lambda)).is_none());
    }
}

law! {
    /// Eq. 9: H^-1[y] and H_s^-1[y] are None exactly when S[y] = 0 (an ideal point) and otherwise
    /// the point s / S[y] · H_0^-1[y] (scales from 1e-300 to 1e300); `from_homogeneous_into` agrees.
    eq09_inverse_is_none_exactly_for_ideal_points(x in point(), t in scale_or_zero(), s in nonzero()) {
        let y = to_homogeneous_with(&x, t);
        let r1 = from_homogeneous(&y);
        let rs = from_homogeneous_with(&y, s);
        if t == 0.0 {
            prop_assert!(r1.is_none() && rs.is_none(), "ideal point gave {r1:?}, {rs:?}");
        } else {
            let r1 = some("H^-1[y]", r1)?;
            let rs = some("H_s^-1[y]", rs)?;
            // ROUNDING relative to ‖x‖ / |t| (and |s| ‖x‖ / |t|)
            close("Eq. 9, s = 1", &r1, &(x / t), ROUNDING, x.norm() / t.abs())?;
            close("Eq. 9", &rs, &(x * (s / t)), ROUNDING, s.abs() * x.norm() / t.abs())?;
        }
        // H_0 has no inverse of the form of Eq. 9: s = 0 is always None
        prop_assert!(from_homogeneous_with(&y, 0.0).is_none());
        let mut out = [None, Some(V::zeros())];
        from_homogeneous_into(&[y, direction(&x)], &mut out);
        prop_assert_eq!(out[0], from_homogeneous(&y));
        prop_assert_eq!(out[1], None);
    }
}

/// Any f64 at all: normal, subnormal, zero, infinite or NaN.
fn any_f64() -> impl Strategy<Value = f64> {
    proptest::num::f64::ANY
}

law! {
    /// H^-1, H_s^-1, P_M and P_{M,s} never return a non-finite point, whatever the input (huge,
    /// subnormal, infinite, NaN): the answer is None or finite, and None whenever S = 0.
    eq09_eq15_results_are_never_inf_or_nan(
        y in proptest::collection::vec(any_f64(), NH),
        m in proptest::collection::vec(any_f64(), NH * NH),
        x in proptest::collection::vec(any_f64(), N),
        s in any_f64()
    ) {
        let (y, m, x) = (Hv::from_iterator(y), M::from_iterator(m), V::from_iterator(x));
        let results = [
            from_homogeneous(&y),
            from_homogeneous_with(&y, s),
            project(&m, &x),
            project_with(&m, &x, s),
        ];
        for r in results.iter().flatten() {
            prop_assert!(r.iter().all(|v| v.is_finite()), "non-finite result {r:?}");
        }
        if scale_of(&y) == 0.0 {
            prop_assert!(results[0].is_none() && results[1].is_none());
        }
        if s == 0.0 {
            prop_assert!(results[1].is_none() && results[3].is_none());
        }
    }
}

law! {
    /// Eq. 14: P_M[x] is None when M sends x to an ideal point. The last row of M is replaced by
    /// r with r_1 = 1, r_{n+1} = −x_1 (zeros elsewhere), so S[M H[x]] = x_1 − x_1 = 0 exactly.
    eq14_projection_is_none_for_points_sent_to_infinity(m in matrix(), x in point()) {
        let mut m = m;
        for j in 0..NH {
            m[(N, j)] = 0.0;
        }
        m[(N, 0)] = 1.0;
        m[(N, N)] = -x[0];
        prop_assert_eq!(scale_of(&(m * to_homogeneous(&x))), 0.0);
        prop_assert_eq!(project(&m, &x), None);
        let mut out = [Some(x)];
        project_into(&m, &[x], &mut out);
        prop_assert_eq!(out[0], None);
    }
}

law! {
    /// Eq. 16: P_{λM}[x] = P_M[x] (λ over twelve decades), point by point through the batch
    /// functions `project_iter` and `project_into`, which agree with `project`.
    eq16_projection_is_invariant_to_lambda_m(
        m in matrix(), xs in proptest::collection::vec(point(), 1..8), lambda in wide_lambda()
    ) {
        let scaled = m * lambda;
        let mut out = vec![None; xs.len()];
        project_into(&scaled, &xs, &mut out);
        for ((x, a), b) in xs.iter().zip(project_iter(&scaled, &xs)).zip(out) {
            prop_assert_eq!(a, project(&scaled, x));
            prop_assert_eq!(b, a);
            let y = m * to_homogeneous(x);
            if away_from_infinity(&y) {
                let a = some("P_{λM}[x]", a)?;
                let p = some("P_M[x]", project(&m, x))?;
                // PROJ relative to ‖M H[x]‖ / |S[M H[x]]|
                close("Eq. 16", &a, &p, PROJ, inv_mag(&y, 1.0))?;
            }
        }
    }
}

law! {
    /// Eq. 17: `project_inverse_with` is P_{M,s}^-1 = P_{M^-1,s}: it undoes P_{M,s}; it is None for
    /// a singular M (first row zero, so det M = 0 exactly).
    eq17_inverse_projection_undoes_the_projection(m in matrix(), x in point(), s in nonzero()) {
        let hx = to_homogeneous_with(&x, s);
        prop_assume!(away_from_infinity(&(m * hx)));
        let b = some("P_{M,s}[x]", project_with(&m, &x, s))?;
        let a = some("P_{M,s}^-1[b]", project_inverse_with(&m, &b, s))?;
        // SOLVE relative to ‖H_s[x]‖ + ‖H_s[b]‖
        close("Eq. 17", &a, &x, SOLVE, hx.norm() + to_homogeneous_with(&b, s).norm())?;
        let mut singular = m;
        for j in 0..NH {
            singular[(0, j)] = 0.0;
        }
        prop_assert_eq!(project_inverse_with(&singular, &x, s), None);
    }
}

law! {
    /// Eq. 13 and 18: `xi(s)` is diag(1, …, 1, s), and P_{M,s}[x] = P_{Ξ_s^-1 M Ξ_s}[x], with Ξ_s
    /// and Ξ_s^-1 = diag(1, …, 1, 1/s) written out by hand.
    eq18_projection_with_s_is_projection_by_xi_conjugate(m in matrix(), x in point(), s in nonzero()) {
        let mut xi_s = M::identity();
        xi_s[(N, N)] = s;
        let mut xi_inv = M::identity();
        xi_inv[(N, N)] = 1.0 / s;
        prop_assert_eq!(xi::<D>(s), xi_s);
        let y = m * to_homogeneous_with(&x, s);
        prop_assume!(away_from_infinity(&y));
        let lhs = some("P_{M,s}[x]", project_with(&m, &x, s))?;
        let rhs = some("P_{Ξ^-1 M Ξ}[x]", project(&(xi_inv * m * xi_s), &x))?;
        // PROJ relative to |s| ‖M H_s[x]‖ / |S[M H_s[x]]|
        close("Eq. 18", &lhs, &rhs, PROJ, inv_mag(&y, s))?;
        // and H_0^-1 of the image is the same direction: the similar matrix only rescales S
        let z = xi_inv * m * xi_s * to_homogeneous(&x);
        close("Eq. 18 heads", &truncate(&z), &truncate(&y), PROJ, y.norm())?;
    }
}
