//! Shared strategies, conditioning checks and a relative-closeness check for the property tests
//! of `hom` (Juarez-Salazar & Diaz-Ramirez, Opt. Eng. 56(7) 070801, 2017, Sec. 2–4).
//!
//! Inputs are well-conditioned by construction: coordinates in a bounded box, scalars λ, s with
//! |·| in [0.1, 10], matrices Q1 · diag(σ) · Q2 with orthogonal Q1, Q2 and |σ| in [0.5, 2]
//! (condition number ≤ 4), and the tests reject (`prop_assume!`) points that a matrix maps near
//! infinity (|S[y]| < 0.05 ‖y‖).
//!
//! Every comparison is relative: `‖a − b‖ ≤ tol · mag`, where `mag` is the magnitude of the
//! quantities the computation went through (stated at each use), never a fixed floor.

// Each test binary (table1, operators, geometry) uses a different subset of these helpers.
#![allow(dead_code)]

use nalgebra::{Dim, Matrix, RawStorage, Storage, Vector};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

/// Tolerance for results that are exact up to a handful of roundings (≈ 45 ulp of the magnitude;
/// the worst error seen over 20 000 cases per test is ≈ 3 ulp).
pub const ROUNDING: f64 = 1e-14;
/// Tolerance for one projection `H_s^-1[M H_s[x]]` with cond M ≤ 4 and |S| ≥ 0.05 ‖M H_s[x]‖
/// (≈ 450 ulp of |s| ‖M H_s[x]‖ / |S|; the worst error seen is ≈ 26 ulp).
pub const PROJ: f64 = 1e-13;
/// Tolerance for chains through a matrix inverse or a composition of projections (≈ 4500 ulp of
/// the magnitude; the worst error seen is ≈ 230 ulp, in Eq. 17 and P18).
pub const SOLVE: f64 = 1e-12;

/// Half width of the box of coordinates: points have entries in [-10, 10].
pub const COORD: f64 = 10.0;
/// A homogeneous vector y counts as safely finite (not near infinity) when |S[y]| ≥ this · ‖y‖:
/// then its point H^-1[y] has norm ≤ ‖y‖ / |S[y]| ≤ 20.
pub const MIN_SCALE_RATIO: f64 = 0.05;

/// A coordinate in [-10, 10] (also used for the "any scalars" γ of Table 1, zero included).
pub fn coord() -> impl Strategy<Value = f64> + Clone {
    -COORD..=COORD
}

/// A nonzero scalar (λ or s) with |v| log-uniform in [0.1, 10] and either sign.
pub fn nonzero() -> impl Strategy<Value = f64> + Clone {
    (-1.0f64..=1.0, any::<bool>()).prop_map(|(e, neg)| {
        let m = 10f64.powf(e);
        if neg { -m } else { m }
    })
}

/// A singular value of the test matrices: |σ| in [0.5, 2], either sign.
pub fn sigma() -> impl Strategy<Value = f64> + Clone {
    (0.5f64..=2.0, any::<bool>()).prop_map(|(m, neg)| if neg { -m } else { m })
}

/// Whether the homogeneous vector `y` is safely away from an ideal point:
/// |S[y]| ≥ `MIN_SCALE_RATIO` · ‖y‖.
pub fn away_from_infinity<R: Dim, S: Storage<f64, R>>(y: &Vector<f64, R, S>) -> bool {
    let n = y.len();
    n > 0 && y[n - 1].abs() >= MIN_SCALE_RATIO * y.norm()
}

/// The magnitude that the error of `H_s^-1[y]` scales with: |s| ‖y‖ / |S[y]|.
pub fn inv_mag<R: Dim, S: Storage<f64, R>>(y: &Vector<f64, R, S>, s: f64) -> f64 {
    let n = y.len();
    s.abs() * y.norm() / y[n - 1].abs()
}

/// The value of an `Option` the law says exists, or a failed case naming it.
pub fn some<T>(what: &str, v: Option<T>) -> Result<T, TestCaseError> {
    v.ok_or_else(|| TestCaseError::fail(format!("{what}: got None")))
}

/// Checks `‖a − b‖ ≤ tol · mag` (Frobenius norm); fails the case with both values otherwise.
/// A non-finite entry (inf, NaN) anywhere fails.
pub fn close<R: Dim, C: Dim, S1: RawStorage<f64, R, C>, S2: RawStorage<f64, R, C>>(
    what: &str,
    a: &Matrix<f64, R, C, S1>,
    b: &Matrix<f64, R, C, S2>,
    tol: f64,
    mag: f64,
) -> Result<(), TestCaseError> {
    if !a.iter().chain(b.iter()).all(|v| v.is_finite()) {
        return Err(TestCaseError::fail(format!(
            "{what}: a non-finite value\n a = {:?}\n b = {:?}",
            a.iter().collect::<Vec<_>>(),
            b.iter().collect::<Vec<_>>(),
        )));
    }
    // scaled by the largest entry so that huge values do not overflow the sum of squares
    let big = a
        .iter()
        .zip(b.iter())
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    let diff = if big > 0.0 {
        big * a
            .iter()
            .zip(b.iter())
            .map(|(x, y)| ((x - y) / big).powi(2))
            .sum::<f64>()
            .sqrt()
    } else {
        big
    };
    let bound = tol * mag;
    if diff <= bound {
        Ok(())
    } else {
        Err(TestCaseError::fail(format!(
            "{what}: ‖a − b‖ = {diff:e} > {tol:e} · {mag:e}\n a = {:?}\n b = {:?}",
            a.iter().collect::<Vec<_>>(),
            b.iter().collect::<Vec<_>>(),
        )))
    }
}

/// Checks `|a − b| ≤ tol · mag` for scalars.
pub fn close_f64(what: &str, a: f64, b: f64, tol: f64, mag: f64) -> Result<(), TestCaseError> {
    if (a - b).abs() <= tol * mag {
        Ok(())
    } else {
        Err(TestCaseError::fail(format!(
            "{what}: |{a:e} − {b:e}| = {:e} > {tol:e} · {mag:e}",
            (a - b).abs()
        )))
    }
}

/// The types and strategies of one point dimension n, for the laws that hold for every n.
macro_rules! point_dim {
    ($name:ident, $n:ty, $m:ty, $doc:literal) => {
        #[doc = $doc]
        pub mod $name {
            use super::*;
            use nalgebra::{DimName, DimNameSum, OMatrix, OVector, U1};
            use proptest::collection::vec;

            /// The point dimension n.
            pub type D = $n;
            /// n + 1, the dimension of homogeneous coordinates.
            pub type Dh = DimNameSum<D, U1>;
            /// A point x (Eq. 1).
            pub type V = OVector<f64, D>;
            /// A homogeneous vector y (Eq. 7).
            pub type Hv = OVector<f64, Dh>;
            /// An (n+1)×(n+1) matrix M.
            pub type M = OMatrix<f64, Dh, Dh>;
            /// The row count m of the matrix W of P6.
            pub type Mw = $m;
            /// An m×(n+1) matrix W (P6).
            pub type W = OMatrix<f64, Mw, Dh>;
            /// An (m+1)×(n+1) matrix, W with a row appended (P6).
            pub type Wb = OMatrix<f64, DimNameSum<Mw, U1>, Dh>;
            /// n.
            pub const N: usize = <D as DimName>::DIM;
            /// n + 1.
            pub const NH: usize = N + 1;

            /// A point with coordinates in [-10, 10].
            pub fn point() -> impl Strategy<Value = V> + Clone {
                vec(coord(), N).prop_map(V::from_iterator)
            }

            /// Any (n+1)-vector with entries in [-10, 10] (its scale may be 0).
            pub fn any_hvec() -> impl Strategy<Value = Hv> + Clone {
                vec(coord(), NH).prop_map(Hv::from_iterator)
            }

            /// A homogeneous vector y = H_t[x] with x in the box and |t| in [0.1, 10] (every y with
            /// S[y] ≠ 0 is λ H_s[x] for some λ, x, as Table 1 assumes).
            pub fn hvec() -> impl Strategy<Value = Hv> + Clone {
                (point(), nonzero()).prop_map(|(x, t)| hom::to_homogeneous_with(&x, t))
            }

            /// A random orthogonal (n+1)×(n+1) matrix: the Q of the QR decomposition of a matrix
            /// with entries in [-1, 1] (Householder, so orthogonal to rounding whatever the input).
            pub fn orthogonal() -> impl Strategy<Value = M> + Clone {
                vec(-1.0f64..=1.0, NH * NH)
                    .prop_map(|v| nalgebra::linalg::QR::new(M::from_iterator(v)).q())
            }

            /// A well-conditioned (n+1)×(n+1) matrix Q1 · diag(σ) · Q2, |σ_i| in [0.5, 2]: its
            /// singular values are the |σ_i|, so cond M ≤ 4 and ‖M‖ ≤ 2.
            pub fn matrix() -> impl Strategy<Value = M> + Clone {
                (orthogonal(), vec(sigma(), NH), orthogonal())
                    .prop_map(|(q1, s, q2)| q1 * M::from_diagonal(&Hv::from_iterator(s)) * q2)
            }

            /// An m×(n+1) matrix W with entries in [-10, 10] (P6 needs no conditioning).
            pub fn wide() -> impl Strategy<Value = W> + Clone {
                vec(coord(), <Mw as DimName>::DIM * NH).prop_map(W::from_iterator)
            }
        }
    };
}

point_dim!(
    d1,
    nalgebra::U1,
    nalgebra::U3,
    "Points of the line, n = 1 (W of P6 is 3×2)."
);
point_dim!(
    d2,
    nalgebra::U2,
    nalgebra::U4,
    "Points of the plane, n = 2 (W of P6 is 4×3)."
);
point_dim!(
    d3,
    nalgebra::U3,
    nalgebra::U2,
    "Points of space, n = 3 (W of P6 is 2×4)."
);

/// One law as a property test for n = 1, 2 and 3:
/// `law! { /// doc \n name(x in point(), …) { body } }` makes the tests `name::n1`, `name::n2`,
/// `name::n3`, each with the types (`V`, `Hv`, `M`, …) and strategies (`point()`, `matrix()`, …)
/// of `common::d1`, `d2`, `d3` in scope, and the shared helpers of `common`.
#[allow(unused_macros)]
macro_rules! law {
    ($(#[$meta:meta])* $name:ident ( $($args:tt)+ ) $body:block) => {
        $(#[$meta])*
        mod $name {
            #[allow(unused_imports)]
            use super::*;
            law!(@dim n1 d1 ($($args)+) $body);
            law!(@dim n2 d2 ($($args)+) $body);
            law!(@dim n3 d3 ($($args)+) $body);
        }
    };
    (@dim $n:ident $d:ident ($($args:tt)+) $body:block) => {
        #[test]
        fn $n() {
            #[allow(unused_imports)]
            use $crate::common::$d::*;
            #[allow(unused_imports)]
            use $crate::common::*;
            proptest::proptest!(|($($args)+)| $body);
        }
    };
}

/// Strategies for the plane geometry of Sec. 3.2 and Sec. 4 (n = 2, and the reference line).
pub mod plane {
    use super::*;
    use nalgebra::{Matrix3, Rotation2, Rotation3, Vector2, Vector3};
    use std::f64::consts::PI;

    /// An angle in [-π, π].
    pub fn angle() -> impl Strategy<Value = f64> + Clone {
        -PI..=PI
    }

    /// A rotation of the plane by an angle in [-π, π].
    pub fn rotation2() -> impl Strategy<Value = Rotation2<f64>> + Clone {
        angle().prop_map(Rotation2::new)
    }

    /// A rotation of space from roll, pitch, yaw in [-π, π] × [-π/2, π/2] × [-π, π].
    pub fn rotation3() -> impl Strategy<Value = Rotation3<f64>> + Clone {
        (angle(), -PI / 2.0..=PI / 2.0, angle())
            .prop_map(|(r, p, y)| Rotation3::from_euler_angles(r, p, y))
    }

    /// A 2-vector with entries in [-10, 10].
    pub fn vec2() -> impl Strategy<Value = Vector2<f64>> + Clone {
        (coord(), coord()).prop_map(|(a, b)| Vector2::new(a, b))
    }

    /// A 3-vector with entries in [-10, 10].
    pub fn vec3() -> impl Strategy<Value = Vector3<f64>> + Clone {
        (coord(), coord(), coord()).prop_map(|(a, b, c)| Vector3::new(a, b, c))
    }

    /// A signed distance from the origin with |d| in [0.5, 5].
    pub fn distance() -> impl Strategy<Value = f64> + Clone {
        (0.5f64..=5.0, any::<bool>()).prop_map(|(m, neg)| if neg { -m } else { m })
    }

    /// The rotation Q and translation s of a reference line (Eq. 25) at distance |d| in [0.5, 5]
    /// from the origin: s = Q [a, d] with a in [-5, 5].
    pub fn line_pose() -> impl Strategy<Value = (Rotation2<f64>, Vector2<f64>)> + Clone {
        (rotation2(), -5.0f64..=5.0, distance()).prop_map(|(q, a, d)| (q, q * Vector2::new(a, d)))
    }

    /// The rotation Q and translation s of a reference plane (Eq. 53) at distance |d| in [0.5, 5]
    /// from the origin: s = Q [a, b, d] with a, b in [-5, 5], so cond Π_2 ≤ ≈ 100.
    pub fn plane_pose() -> impl Strategy<Value = (Rotation3<f64>, Vector3<f64>)> + Clone {
        (rotation3(), -5.0f64..=5.0, -5.0f64..=5.0, distance())
            .prop_map(|(q, a, b, d)| (q, q * Vector3::new(a, b, d)))
    }

    /// A 2-D projection: Π_2 of a reference plane, or a general homography (cond ≤ 4).
    pub fn projection() -> impl Strategy<Value = Matrix3<f64>> + Clone {
        prop_oneof![
            plane_pose().prop_map(|(q, s)| hom::reference_plane(&q, &s)),
            super::d2::matrix(),
        ]
    }

    /// A line λ [cos θ, sin θ, c] with c in [-10, 10] (its distance from the origin) and |λ| in
    /// [0.1, 10]: never near the line at infinity.
    pub fn line() -> impl Strategy<Value = hom::Line> + Clone {
        (angle(), coord(), nonzero()).prop_map(|(t, c, l)| Vector3::new(t.cos(), t.sin(), c) * l)
    }

    /// |sin| of the angle between two lines (between their normals H_0^-1[l]).
    pub fn sin_angle(l1: &hom::Line, l2: &hom::Line) -> f64 {
        let (n1, n2) = (hom::truncate(l1), hom::truncate(l2));
        (n1.x * n2.y - n1.y * n2.x).abs() / (n1.norm() * n2.norm())
    }
}
