//! The projective geometry of Sec. 3.2 (the reference line Π_1) and Sec. 4 (lines of the plane,
//! parallels, ideal points, the reference plane Π_2 and the properties of the 2-D projection) as
//! property tests.
//!
//! Where the paper's printed equation differs from what is tested:
//! - Eq. 43 and Eq. 47 hold up to a nonzero factor (the same point by Eq. 11): l × l̄ = −λδ ψ for
//!   l̄ = λ (l + δ l_∞), and l × l_∞ = [l_2, −l_1, 0] = −ψ (Eq. 44 has ψ = [−l_2, l_1, 0]); the
//!   printed "ψ = l × l_∞" has the wrong sign as an equality of vectors. ψ = l_∞ × l exactly.
//! - Eq. 67 prints m_∞ = Π_2^-1 l_∞; the line image is Π_2^-T l_∞ (Eq. 59), which is what the
//!   next line, (cof Π_2) l_∞ / det Π_2, computes. Π_2^-1 l_∞ is in general not parallel to q_3
//!   (see `eq67_printed_inverse_in_place_of_inverse_transpose_is_not_the_horizon`).
//! - Sec. 4.4 names the columns of a singular Π_2 "r_1, r_2, t": they are q_1, q_2, s.
//!
//! Tolerances: see `common` (ROUNDING = 1e-14, PROJ = 1e-13, SOLVE = 1e-12, each relative to the
//! magnitude named at the comparison).

use crate::common::plane::*;
use crate::common::*;
use hom::{
    LINE_AT_INFINITY, are_parallel, cofactor, direction, from_homogeneous, horizon, ideal_point,
    intersection, is_ideal, join, line_direction, line_through, meet, parallel_line, project,
    project_1d, reference_line, reference_line_distance, reference_plane, reference_plane_distance,
    reference_plane_normal, scale_of, to_homogeneous, transform_line, truncate,
};
use nalgebra::{Matrix2, Matrix3, Rotation3, Vector1, Vector2, Vector3};
use proptest::prelude::*;

/// The 2-D cross product (the z component of [a; 0] × [b; 0]).
fn cross2(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

proptest! {
    /// Eq. 25: the point x of the line y = 0 goes to p = Q H_0[x] + s = Π_1 H[x].
    #[test]
    fn eq25_reference_line_maps_x_to_q_h0_x_plus_s(q in rotation2(), s in vec2(), x in coord()) {
        let pi1 = reference_line(&q, &s);
        let x = Vector1::new(x);
        let p = pi1 * to_homogeneous(&x);
        // ROUNDING relative to |x| + ‖s‖
        close("Eq. 25", &p, &(q.matrix() * direction(&x) + s), ROUNDING, x.x.abs() + s.norm())?;
    }

    /// Sec. 3.2: det Π_1 is the signed distance of the reference line from the origin, along the
    /// normal q_2: det Π_1 = q_2^T s, and |det Π_1| = ‖s − (q_1^T s) q_1‖ (the nearest point of the
    /// line to the origin); Π_1 is singular when the line passes through the origin.
    #[test]
    fn eq26_det_pi1_is_signed_distance_of_the_line_from_the_origin(
        q in rotation2(), s in vec2(), t in coord()
    ) {
        let pi1 = reference_line(&q, &s);
        let (q1, q2) = (q.matrix().column(0).into_owned(), q.matrix().column(1).into_owned());
        let det = reference_line_distance(&pi1);
        // ROUNDING relative to ‖s‖
        close_f64("det Π_1 = q_2^T s", det, q2.dot(&s), ROUNDING, s.norm())?;
        let nearest = s - q1 * q1.dot(&s);
        close_f64("|det Π_1| = distance", det.abs(), nearest.norm(), ROUNDING, s.norm())?;
        // through the origin: s = t q_1 gives det Π_1 = 0
        let through = reference_line(&q, &(q1 * t));
        close_f64("det Π_1 through 0", reference_line_distance(&through), 0.0, ROUNDING, t.abs())?;
    }

    /// Eq. 27: α = P_{Π_1}[x] is where the ray from the origin through p = Π_1 H[x] meets the
    /// projective line y = 1 (p ∝ H[α]), and P_{Π_1^-1}[α] = x (Fig. 3).
    #[test]
    fn eq27_project_1d_sees_p_from_the_origin_on_the_line_y_1(
        (q, s) in line_pose(), x in coord()
    ) {
        let pi1 = reference_line(&q, &s);
        let hx = to_homogeneous(&Vector1::new(x));
        let p = pi1 * hx;
        prop_assume!(away_from_infinity(&p));
        let alpha = some("P_{Π_1}[x]", project_1d(&pi1, x))?;
        let ha = to_homogeneous(&Vector1::new(alpha));
        // PROJ relative to ‖p‖
        close("Eq. 27, p ∝ H[α]", &p, &(ha * scale_of(&p)), PROJ, p.norm())?;
        let pi1_inv: Matrix2<f64> = some("Π_1^-1", pi1.try_inverse())?;
        let back = some("P_{Π_1^-1}[α]", project(&pi1_inv, &Vector1::new(alpha)))?;
        // SOLVE relative to ‖H[x]‖ + ‖H[α]‖
        close("Eq. 27 inverse", &back, &Vector1::new(x), SOLVE, hx.norm() + ha.norm())?;
    }

    /// Eq. 33: l = H[x_1] × H[x_2] contains x_1 and x_2 (Eq. 32); `join` of any multiples of
    /// H[x_1], H[x_2] is the same line.
    #[test]
    fn eq33_line_through_two_points_contains_both(
        x1 in vec2(), x2 in vec2(), l1 in nonzero(), l2 in nonzero()
    ) {
        prop_assume!((x1 - x2).norm() >= 0.1);
        let l = line_through(&x1, &x2);
        let (h1, h2) = (to_homogeneous(&x1), to_homogeneous(&x2));
        // ROUNDING relative to ‖H[x_1]‖ ‖H[x_2]‖ ‖H[x_i]‖ (l is a difference of products of
        // that size: its rounding error scales with them, not with ‖l‖)
        let hh = h1.norm() * h2.norm();
        close_f64("l^T H[x1]", l.dot(&h1), 0.0, ROUNDING, hh * h1.norm())?;
        close_f64("l^T H[x2]", l.dot(&h2), 0.0, ROUNDING, hh * h2.norm())?;
        let j = join(&(h1 * l1), &(h2 * l2));
        // the same line: j × l = 0, ROUNDING relative to |λ_1 λ_2| (‖H[x_1]‖ ‖H[x_2]‖)²
        close("join ∝ l", &j.cross(&l), &Vector3::zeros(), ROUNDING, (l1 * l2).abs() * hh * hh)?;
    }

    /// Eq. 34, 35: x = H^-1[l_1 × l_2] lies on both lines, and l_1 × l_2 = S[l_1 × l_2] H[x].
    #[test]
    fn eq35_intersection_lies_on_both_lines(l1 in line(), l2 in line()) {
        prop_assume!(sin_angle(&l1, &l2) >= 0.1);
        prop_assert!(!are_parallel(&l1, &l2, 1e-12));
        let x = some("l1 ∩ l2", intersection(&l1, &l2))?;
        let hx = to_homogeneous(&x);
        // PROJ relative to ‖l_i‖ ‖H[x]‖ (|sin| ≥ 0.1 bounds the conditioning by 10)
        close_f64("l1^T H[x]", l1.dot(&hx), 0.0, PROJ, l1.norm() * hx.norm())?;
        close_f64("l2^T H[x]", l2.dot(&hx), 0.0, PROJ, l2.norm() * hx.norm())?;
        let y = meet(&l1, &l2);
        close("Eq. 34", &y, &(hx * scale_of(&y)), PROJ, y.norm())?;
    }

    /// Eq. 36, 43, 44: l and l̄ = λ (l + δ H[0_2]) are parallel and meet at the ideal point
    /// ψ = [−l_2, l_1, 0]: l × l̄ = −λ δ ψ (the same point as ψ, Eq. 11), an ideal point (Eq. 5),
    /// and ψ = H[0_2] × l as Eq. 43 writes it. With λ = 1 the meet's scale is exactly 0 and
    /// `intersection` is None.
    #[test]
    fn eq36_43_44_parallel_lines_meet_at_the_ideal_point_psi(
        l in line(), delta in nonzero(), lambda in nonzero()
    ) {
        let lbar = parallel_line(&l, delta) * lambda;
        prop_assert!(are_parallel(&l, &lbar, 1e-12));
        let psi = ideal_point(&l);
        prop_assert_eq!(psi, Vector3::new(-l.y, l.x, 0.0));
        // Eq. 43: ψ = H[0_2] × l exactly (a product of one entry by 1, the rest by 0)
        prop_assert_eq!(LINE_AT_INFINITY.cross(&l), psi);
        let y = meet(&l, &lbar);
        // ROUNDING relative to |λ| ‖l‖ (‖l‖ + |δ|)
        let mag = lambda.abs() * l.norm() * (l.norm() + delta.abs());
        close("l × l̄ = −λδψ", &y, &(psi * (-lambda * delta)), ROUNDING, mag)?;
        prop_assert!(is_ideal(&y, 1e-12), "the meet of parallels is not ideal: {y:?}");
        prop_assert_eq!(intersection(&l, &parallel_line(&l, delta)), None);
    }

    /// Eq. 46, 47: ψ lies on l and on l_∞ = H[0_2] = [0, 0, 1]; l × l_∞ = −ψ (printed as ψ),
    /// the same point.
    #[test]
    fn eq46_47_ideal_point_lies_on_l_and_l_infinity_and_is_l_cross_l_infinity(l in line()) {
        let psi = ideal_point(&l);
        prop_assert_eq!(LINE_AT_INFINITY, to_homogeneous(&Vector2::zeros()));
        prop_assert_eq!(LINE_AT_INFINITY.dot(&psi), 0.0);
        // ROUNDING relative to ‖l‖²
        close_f64("l^T ψ", l.dot(&psi), 0.0, ROUNDING, l.norm_squared())?;
        close("l × l_∞ = −ψ", &l.cross(&LINE_AT_INFINITY), &(-psi), ROUNDING, l.norm())?;
    }

    /// Eq. 37–41 with Eq. 38: for unit d and t with H_0[t] × H_0[d] = H[0_2], the line through
    /// α_i = a + γ_i d is (γ_2 − γ_1) l with l = H[a] × H_0[d] (Eq. 39, 40), and the line through
    /// β_i = a + γ̄_i d + δ t is (γ̄_2 − γ̄_1) (l + δ H[0_2]) (Eq. 41).
    #[test]
    fn eq37_41_offset_line_is_l_plus_delta_l_infinity(
        a in vec2(), phi in angle(), g in (coord(), coord()), gbar in (coord(), coord()),
        delta in nonzero()
    ) {
        let d = Vector2::new(phi.cos(), phi.sin());
        let t = Vector2::new(d.y, -d.x);
        // Eq. 38, ROUNDING relative to 1
        close("Eq. 38", &direction(&t).cross(&direction(&d)), &to_homogeneous(&Vector2::zeros()), ROUNDING, 1.0)?;
        let l = to_homogeneous(&a).cross(&direction(&d));
        let (al1, al2) = (a + d * g.0, a + d * g.1);
        let (be1, be2) = (a + d * gbar.0 + t * delta, a + d * gbar.1 + t * delta);
        // ROUNDING relative to (1 + ‖a‖ + |γ_1| + |γ_2| + |δ|)², the size of the terms of the
        // cross products before they cancel
        let mag = (1.0 + a.norm() + g.0.abs().max(gbar.0.abs()) + g.1.abs().max(gbar.1.abs()) + delta.abs()).powi(2);
        close("Eq. 39", &line_through(&al1, &al2), &(l * (g.1 - g.0)), ROUNDING, mag)?;
        close(
            "Eq. 41",
            &line_through(&be1, &be2),
            &(parallel_line(&l, delta) * (gbar.1 - gbar.0)),
            ROUNDING,
            mag,
        )?;
    }

    /// Eq. 40, 42, 45, 48: for l = H[a] × H_0[d], d^T H_0^-1[l] = 0 (Eq. 42); the direction
    /// `line_direction(l)` = H_0^-1[ψ] and H_0^-1[l × l_∞] are multiples of d (Eq. 45, 48) and
    /// orthogonal to H_0^-1[l]; the points a + γ d lie on l.
    #[test]
    fn eq42_45_48_direction_is_orthogonal_to_the_normal_and_along_the_line(
        a in vec2(), phi in angle(), r in nonzero(), gamma in coord()
    ) {
        let d = Vector2::new(phi.cos(), phi.sin()) * r;
        let l = to_homogeneous(&a).cross(&direction(&d));
        let n = truncate(&l);
        // ROUNDING relative to ‖d‖ ‖l‖
        close_f64("Eq. 42", d.dot(&n), 0.0, ROUNDING, d.norm() * l.norm())?;
        let ld = line_direction(&l);
        prop_assert_eq!(ld, truncate(&ideal_point(&l)));
        // ROUNDING relative to ‖λd‖ ‖d‖
        close_f64("Eq. 45, λ d ∥ d", cross2(&ld, &d), 0.0, ROUNDING, ld.norm() * d.norm())?;
        let ld48 = truncate(&l.cross(&LINE_AT_INFINITY));
        close_f64("Eq. 48, λ d ∥ d", cross2(&ld48, &d), 0.0, ROUNDING, ld48.norm() * d.norm())?;
        close_f64("H_0^-1[ψ] ⊥ H_0^-1[l]", ld.dot(&n), 0.0, ROUNDING, ld.norm() * n.norm())?;
        let hp = to_homogeneous(&(a + d * gamma));
        close_f64("a + γ d on l", l.dot(&hp), 0.0, ROUNDING, l.norm() * hp.norm())?;
    }

    /// Eq. 45, 48 for a line through two points: `line_direction` is along x_2 − x_1.
    #[test]
    fn eq45_48_line_direction_of_the_line_through_two_points_is_along_it(
        x1 in vec2(), x2 in vec2()
    ) {
        prop_assume!((x1 - x2).norm() >= 0.1);
        let ld = line_direction(&line_through(&x1, &x2));
        let e = x2 - x1;
        // ROUNDING relative to ‖x_2 − x_1‖ ‖H[x_1]‖ ‖H[x_2]‖ (λd is a difference of products of
        // size ‖H[x_1]‖ ‖H[x_2]‖)
        let mag = e.norm() * to_homogeneous(&x1).norm() * to_homogeneous(&x2).norm();
        close_f64("λ d ∥ x2 − x1", cross2(&ld, &e), 0.0, ROUNDING, mag)?;
        prop_assert!(ld.norm() > 0.0);
    }

    /// Eq. 53, 55: p = Π_2 H[x] = Q H_0[x] + s lies in the plane through s with normal q_3, and
    /// α = P_{Π_2}[x] is where the ray from the origin through p meets z = 1 (p ∝ H[α]).
    #[test]
    fn eq53_55_reference_plane_maps_x_into_the_plane(q in rotation3(), s in vec3(), x in vec2()) {
        let pi2 = reference_plane(&q, &s);
        let p = pi2 * to_homogeneous(&x);
        let mag = x.norm() + s.norm();
        // ROUNDING relative to ‖x‖ + ‖s‖
        close("Eq. 53", &p, &(q.matrix() * direction(&x) + s), ROUNDING, mag)?;
        let q3 = q.matrix().column(2).into_owned();
        close_f64("p in the plane", q3.dot(&(p - s)), 0.0, ROUNDING, mag)?;
        prop_assume!(away_from_infinity(&p));
        let alpha = some("P_{Π_2}[x]", project(&pi2, &x))?;
        // PROJ relative to ‖p‖
        close("Eq. 55, p ∝ H[α]", &p, &(to_homogeneous(&alpha) * scale_of(&p)), PROJ, p.norm())?;
    }

    /// Sec. 4.4: q_1 × q_2 is the normal q_3 of the reference plane, and det Π_2 = q_3^T s its
    /// signed distance from the origin: |det Π_2| = ‖s − q_1 q_1^T s − q_2 q_2^T s‖ (the nearest
    /// point of the plane to the origin); Π_2 is singular when the plane passes through the origin.
    #[test]
    fn eq54_det_pi2_is_signed_distance_of_the_plane_from_the_origin(
        q in rotation3(), s in vec3(), u in vec2()
    ) {
        let pi2 = reference_plane(&q, &s);
        let qm = q.matrix();
        let (q1, q2, q3) = (qm.column(0), qm.column(1), qm.column(2));
        // ROUNDING relative to 1, then to ‖s‖
        close("q_3 = q_1 × q_2", &reference_plane_normal(&pi2), &q3, ROUNDING, 1.0)?;
        let det = reference_plane_distance(&pi2);
        close_f64("det Π_2 = q_3^T s", det, q3.dot(&s), ROUNDING, s.norm())?;
        let nearest = s - q1 * q1.dot(&s) - q2 * q2.dot(&s);
        close_f64("|det Π_2| = distance", det.abs(), nearest.norm(), ROUNDING, s.norm())?;
        let through = reference_plane(&q, &(q1 * u.x + q2 * u.y));
        close_f64("det Π_2 through 0", reference_plane_distance(&through), 0.0, ROUNDING, u.norm())?;
    }

    /// Sec. 4.5.1, Eq. 56–59 (straightness): the points x of a line l are mapped by P_Π onto the
    /// line m = Π^-T l (`transform_line`); and Eq. 57: l^T H[P_{Π^-1}[α]] = l^T Π^-1 H[α] /
    /// S[Π^-1 H[α]] = m^T H[α] / S[Π^-1 H[α]] for any α. Π is Π_2 or a general homography.
    #[test]
    fn eq56_59_straightness_points_of_l_map_onto_m(
        pi in projection(), l in line(), gamma in coord(), alpha in vec2()
    ) {
        let m = some("Π^-T l", transform_line(&pi, &l))?;
        // a point of l: the foot of the perpendicular from the origin, moved by γ along l
        let n = truncate(&l);
        let foot = n * (-l.z / n.norm_squared());
        let x = foot + line_direction(&l).normalize() * gamma;
        let hx = to_homogeneous(&x);
        // ROUNDING relative to ‖l‖ ‖H[x]‖
        close_f64("x on l", l.dot(&hx), 0.0, ROUNDING, l.norm() * hx.norm())?;
        let y = pi * hx;
        prop_assume!(away_from_infinity(&y));
        let a = some("P_Π[x]", project(&pi, &x))?;
        let ha = to_homogeneous(&a);
        // SOLVE relative to ‖m‖ ‖H[α]‖ (Π^-T has condition ≤ ≈ 100)
        close_f64("Eq. 58, α on m", m.dot(&ha), 0.0, SOLVE, m.norm() * ha.norm())?;
        // Eq. 57 at an arbitrary α
        let pi_inv = some("Π^-1", pi.try_inverse())?;
        let z = pi_inv * to_homogeneous(&alpha);
        prop_assume!(away_from_infinity(&z));
        let back = to_homogeneous(&some("P_{Π^-1}[α]", project(&pi_inv, &alpha))?);
        let lhs = l.dot(&back);
        // SOLVE relative to ‖l‖ ‖H[P_{Π^-1}[α]]‖
        let mag = l.norm() * back.norm();
        close_f64("Eq. 57", lhs, l.dot(&z) / scale_of(&z), SOLVE, mag)?;
        close_f64("Eq. 57 with m", lhs, m.dot(&to_homogeneous(&alpha)) / scale_of(&z), SOLVE, mag)?;
    }

    /// Sec. 4.5.2, Eq. 60–65 (meet preservation): if x_0 = H^-1[l_1 × l_2] (Eq. 60) then
    /// α_0 = P_Π[x_0] (Eq. 61) is the meet of m_i = Π^-T l_i (Eq. 62): H^-1[m_1 × m_2] =
    /// H^-1[Π (l_1 × l_2)] = α_0 (Eq. 63, 65), with m_1 × m_2 = Π (l_1 × l_2) / det Π (Eq. 64).
    #[test]
    fn eq60_65_projection_preserves_the_meet(pi in projection(), l1 in line(), l2 in line()) {
        prop_assume!(sin_angle(&l1, &l2) >= 0.1);
        let x0 = some("Eq. 60", intersection(&l1, &l2))?;
        let y0 = pi * to_homogeneous(&x0);
        prop_assume!(away_from_infinity(&y0));
        let a0 = some("Eq. 61", project(&pi, &x0))?;
        let (m1, m2) = (some("m1", transform_line(&pi, &l1))?, some("m2", transform_line(&pi, &l2))?);
        let ha0 = to_homogeneous(&a0);
        // SOLVE relative to ‖H[α_0]‖
        close("Eq. 63", &some("m1 ∩ m2", intersection(&m1, &m2))?, &a0, SOLVE, ha0.norm())?;
        let y = pi * meet(&l1, &l2);
        close("Eq. 63, last line", &some("H^-1[Π(l1 × l2)]", from_homogeneous(&y))?, &a0, SOLVE, ha0.norm())?;
        // Eq. 64 as used in Eq. 63; SOLVE relative to ‖Π^-1‖² ‖l_1‖ ‖l_2‖
        let pi_inv = some("Π^-1", pi.try_inverse())?;
        let mag = pi_inv.norm_squared() * l1.norm() * l2.norm();
        close("m1 × m2 = Π(l1 × l2) / det Π", &meet(&m1, &m2), &(y / pi.determinant()), SOLVE, mag)?;
        // SOLVE relative to ‖m_i‖ ‖H[α_0]‖
        close_f64("α_0 on m1", m1.dot(&ha0), 0.0, SOLVE, m1.norm() * ha0.norm())?;
        close_f64("α_0 on m2", m2.dot(&ha0), 0.0, SOLVE, m2.norm() * ha0.norm())?;
    }

    /// Eq. 64: (M u) × (M v) = cof(M) (u × v) for every 3×3 M (`cofactor`), singular ones included
    /// (rank 2: c_3 = a c_1 + b c_2; rank 1: all columns multiples of one).
    #[test]
    fn eq64_cross_product_identity_with_cofactor(
        m in vec3().prop_flat_map(|c1| (Just(c1), vec3(), vec3(), coord(), coord(), 0..3u8)),
        u in vec3(), v in vec3()
    ) {
        let (c1, c2, c3, a, b, rank) = m;
        let m = match rank {
            0 => Matrix3::from_columns(&[c1, c2, c3]),
            1 => Matrix3::from_columns(&[c1, c2, c1 * a + c2 * b]),
            _ => Matrix3::from_columns(&[c1, c1 * a, c1 * b]),
        };
        let lhs = (m * u).cross(&(m * v));
        // ROUNDING relative to ‖M‖² ‖u‖ ‖v‖
        close("Eq. 64", &lhs, &(cofactor(&m) * u.cross(&v)), ROUNDING, m.norm_squared() * u.norm() * v.norm())?;
        if rank == 2 {
            // rank 1: the cofactor matrix vanishes
            close("cof of rank 1", &cofactor(&m), &Matrix3::zeros(), ROUNDING, m.norm_squared())?;
        }
    }

    /// Eq. 64: cof(M) = det(M) M^-T for a nonsingular M (cond ≤ 4).
    #[test]
    fn eq64_cofactor_is_det_times_inverse_transpose(m in d2::matrix()) {
        let inv_t = some("M^-1", m.try_inverse())?.transpose();
        // SOLVE relative to ‖M‖²
        close("cof M = det M M^-T", &cofactor(&m), &(inv_t * m.determinant()), SOLVE, m.norm_squared())?;
    }

    /// Sec. 4.5.3, Eq. 66, 67: the horizon m_∞ = Π_2^-T l_∞ (`horizon`) is q_3 / det Π_2, parallel
    /// to the normal q_3 = q_1 × q_2 (`reference_plane_normal`); (cof Π_2) l_∞ = q_3 with
    /// cof Π_2 = [q_2 × s, −q_1 × s, q_1 × q_2] as printed; every ideal point Π_2 H_0[x] lies on m_∞.
    #[test]
    fn eq66_67_horizon_is_parallel_to_the_plane_normal((q, s) in plane_pose(), x in vec2()) {
        let pi2 = reference_plane(&q, &s);
        let m_inf = some("m_∞", horizon(&pi2))?;
        let q3 = reference_plane_normal(&pi2);
        let det = reference_plane_distance(&pi2);
        // SOLVE relative to 1 / |det Π_2| (‖q_3‖ = 1)
        close("m_∞ = q_3 / det Π_2", &m_inf, &(q3 / det), SOLVE, 1.0 / det.abs())?;
        close("m_∞ × q_3", &m_inf.cross(&q3), &Vector3::zeros(), SOLVE, m_inf.norm())?;
        close("m_∞ = transform_line(l_∞)", &m_inf, &some("Π^-T l_∞", transform_line(&pi2, &LINE_AT_INFINITY))?, ROUNDING, m_inf.norm())?;
        let (q1, q2) = (q.matrix().column(0).into_owned(), q.matrix().column(1).into_owned());
        let printed = Matrix3::from_columns(&[q2.cross(&s), -q1.cross(&s), q1.cross(&q2)]);
        // ROUNDING relative to ‖s‖ + 1
        close("Eq. 67 cofactor", &cofactor(&pi2), &printed, ROUNDING, s.norm() + 1.0)?;
        close("(cof Π_2) l_∞ = q_3", &(cofactor(&pi2) * LINE_AT_INFINITY), &q3, ROUNDING, s.norm() + 1.0)?;
        let ideal = pi2 * direction(&x);
        // SOLVE relative to ‖m_∞‖ ‖Π_2 H_0[x]‖
        close_f64("ideal points on m_∞", m_inf.dot(&ideal), 0.0, SOLVE, m_inf.norm() * ideal.norm())?;
    }
}

/// Eq. 67 as printed, m_∞ = Π_2^-1 l_∞, is not the horizon: for a tilted plane Π_2^-1 l_∞ is not
/// parallel to q_3, while Π_2^-T l_∞ is.
#[test]
fn eq67_printed_inverse_in_place_of_inverse_transpose_is_not_the_horizon() {
    let q = Rotation3::from_euler_angles(0.5, 0.0, 0.0);
    let pi2 = reference_plane(&q, &Vector3::new(1.0, 2.0, 3.0));
    let q3 = reference_plane_normal(&pi2);
    let printed = pi2.try_inverse().unwrap() * LINE_AT_INFINITY;
    let m_inf = horizon(&pi2).unwrap();
    assert!(m_inf.cross(&q3).norm() < 1e-12 * m_inf.norm());
    assert!(printed.cross(&q3).norm() > 0.1 * printed.norm());
}
