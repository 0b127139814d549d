//! Per-row loops over whole images (blur taps, the chessboard saddle response and candidate test),
//! each compiled twice: for the baseline target and — chosen at run time on x86-64 — with AVX2,
//! eight f32 lanes instead of four. The operations are the same (no FMA contraction), so the
//! results are bit for bit the same.

/// Defines `$name` calling `$body` compiled with AVX2 when the CPU has it.
macro_rules! dispatch {
    ($(#[$doc:meta])* fn $name:ident / $avx2:ident ($($arg:ident: $ty:ty),*) = $body:ident) => {
        $(#[$doc])*
        pub(crate) fn $name($($arg: $ty),*) {
            #[cfg(target_arch = "x86_64")]
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU has AVX2, the only requirement of `$avx2`.
                unsafe { $avx2($($arg),*) };
                return;
            }
            $body($($arg),*);
        }

        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2")]
        fn $avx2($($arg: $ty),*) {
            $body($($arg),*);
        }
    };
}

dispatch! {
    /// `out[i] = k · centre[i]`.
    fn scale / scale_avx2(out: &mut [f32], centre: &[f32], k: f32) = scale_body
}

dispatch! {
    /// `out[i] += k · (a[i] + b[i])`: one symmetric pair of taps.
    fn add_pair / add_pair_avx2(out: &mut [f32], a: &[f32], b: &[f32], k: f32) = add_pair_body
}

dispatch! {
    /// The saddle response σ² √max(0, ixy² − ixx iyy) of the pixels whose 3 × 3 neighbourhoods
    /// are rows `up`, `mid`, `down` at offsets 0, 1, 2 (each `out.len() + 2` long), raised into
    /// `out` where larger.
    fn saddle_row / saddle_row_avx2(out: &mut [f32], up: &[f32], mid: &[f32], down: &[f32], s2: f32) = saddle_row_body
}

dispatch! {
    /// Marks the pixels of row `mid` (offsets 1 ..= len, neighbourhoods as in [`saddle_row`])
    /// that are at least `min` and the maximum of their 3 × 3 neighbourhood, ties going to the
    /// earlier pixel: earlier neighbours (the row above, the left one) strictly smaller, later
    /// ones not larger.
    fn max_marks / max_marks_avx2(marks: &mut [bool], up: &[f32], mid: &[f32], down: &[f32], min: f32) = max_marks_body
}

dispatch! {
    /// Adds to `sums` (Σ a, Σ b, Σ d, Σ a ex + b ey, Σ b ex + d ey) the weighted gradient
    /// products of one row of a subpixel window ([`super::subpix`]): pixel k of `products` (gx²,
    /// gx gy, gy²) at dx = dx0 + k from the window's centre and ex = ex0 + k from its centre
    /// pixel, weight w = (1 − t)² for t = q00 dx² + t1 dx + ty below 1 (else 0), so
    /// (a, b, d) = w (gx², gx gy, gy²); `coef` is (q00, t1, ty, ey). Four partial sums per
    /// total, so the order of the additions differs from a plain loop by rounding only.
    fn window_row / window_row_avx2(products: &[[f64; 3]], dx0: f64, ex0: f64, coef: [f64; 4], sums: &mut [f64; 5]) = window_row_body
}

#[inline(always)]
fn window_row_body(products: &[[f64; 3]], dx0: f64, ex0: f64, coef: [f64; 4], sums: &mut [f64; 5]) {
    let [q00, t1, ty, ey] = coef;
    let mut acc = [[0.0f64; 4]; 5];
    let term = |k: f64, [gxx, gxy, gyy]: [f64; 3]| {
        let (dx, ex) = (dx0 + k, ex0 + k);
        let t = q00 * dx * dx + t1 * dx + ty;
        let wgt = if t < 1.0 { (1.0 - t) * (1.0 - t) } else { 0.0 };
        let (a, b, d) = (wgt * gxx, wgt * gxy, wgt * gyy);
        [a, b, d, a * ex + b * ey, b * ex + d * ey]
    };
    let chunks = products.chunks_exact(4);
    let rest = chunks.remainder();
    let mut k0 = 0.0;
    for chunk in chunks {
        for (l, &g) in chunk.iter().enumerate() {
            let v = term(k0 + l as f64, g);
            for (a, v) in acc.iter_mut().zip(v) {
                a[l] += v;
            }
        }
        k0 += 4.0;
    }
    for (l, &g) in rest.iter().enumerate() {
        let v = term(k0 + l as f64, g);
        for (a, v) in acc.iter_mut().zip(v) {
            a[l] += v;
        }
    }
    for (s, a) in sums.iter_mut().zip(acc) {
        *s += (a[0] + a[1]) + (a[2] + a[3]);
    }
}

#[inline(always)]
fn scale_body(out: &mut [f32], centre: &[f32], k: f32) {
    for (o, v) in out.iter_mut().zip(centre) {
        *o = k * v;
    }
}

#[inline(always)]
fn add_pair_body(out: &mut [f32], a: &[f32], b: &[f32], k: f32) {
    for ((o, a), b) in out.iter_mut().zip(a).zip(b) {
        *o += k * (a + b);
    }
}

#[inline(always)]
fn saddle_row_body(out: &mut [f32], up: &[f32], mid: &[f32], down: &[f32], s2: f32) {
    let n = out.len();
    if up.len() < n + 2 || mid.len() < n + 2 || down.len() < n + 2 {
        return;
    }
    let (u0, u1, u2) = (&up[..n], &up[1..n + 1], &up[2..n + 2]);
    let (m0, m1, m2) = (&mid[..n], &mid[1..n + 1], &mid[2..n + 2]);
    let (d0, d1, d2) = (&down[..n], &down[1..n + 1], &down[2..n + 2]);
    for x in 0..n {
        let ixx = m2[x] - 2.0 * m1[x] + m0[x];
        let iyy = d1[x] - 2.0 * m1[x] + u1[x];
        let ixy = 0.25 * (d2[x] - u2[x] - d0[x] + u0[x]);
        let neg_det = max(ixy * ixy - ixx * iyy, 0.0);
        out[x] = max(out[x], s2 * neg_det.sqrt());
    }
}

#[inline(always)]
fn max_marks_body(marks: &mut [bool], up: &[f32], mid: &[f32], down: &[f32], min: f32) {
    let n = marks.len();
    if up.len() < n + 2 || mid.len() < n + 2 || down.len() < n + 2 {
        marks.fill(false);
        return;
    }
    let (u0, u1, u2) = (&up[..n], &up[1..n + 1], &up[2..n + 2]);
    let (m0, m1, m2) = (&mid[..n], &mid[1..n + 1], &mid[2..n + 2]);
    let (d0, d1, d2) = (&down[..n], &down[1..n + 1], &down[2..n + 2]);
    for x in 0..n {
        let v = m1[x];
        let earlier = max(max(u0[x], u1[x]), max(u2[x], m0[x]));
        let later = max(max(d0[x], d1[x]), max(d2[x], m2[x]));
        marks[x] = (v >= min) & (v > earlier) & (v >= later);
    }
}

/// The larger of a and b (b when they are unordered): one `maxps` lane, unlike `f32::max`,
/// which must handle NaN. The planes here hold no NaN.
#[inline(always)]
fn max(a: f32, b: f32) -> f32 {
    if a > b { a } else { b }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_row_loops_compute_what_they_state() {
        // Ties: 9 beats all; 1 is below `min`; the first 7 ties with the 7 to its right and
        // the 7 below it, both later: a maximum.
        let up = [1.0, 2.0, 3.0, 4.0, 5.0];
        let mid = [2.0, 9.0, 1.0, 7.0, 7.0];
        let down = [0.0, 1.0, 2.0, 7.0, 0.0];
        let mut marks = [false; 3];
        max_marks(&mut marks, &up, &mid, &down, 2.0);
        assert_eq!(marks, [true, false, true]);
        // 37 pixels (the eight-lane loop and its remainder) against the formulas written out.
        let row =
            |seed: usize| -> Vec<f32> { (0..39).map(|i| ((i * seed + 7) % 17) as f32).collect() };
        let (up, mid, down) = (row(5), row(11), row(3));
        let mut out = vec![1.5f32; 37];
        saddle_row(&mut out, &up, &mid, &down, 2.0);
        let mut marks = vec![false; 37];
        max_marks(&mut marks, &up, &mid, &down, 3.0);
        let mut saddles = 0;
        for x in 0..37 {
            let ixx = mid[x + 2] - 2.0 * mid[x + 1] + mid[x];
            let iyy = down[x + 1] - 2.0 * mid[x + 1] + up[x + 1];
            let ixy = 0.25 * (down[x + 2] - up[x + 2] - down[x] + up[x]);
            let r = 2.0 * (ixy * ixy - ixx * iyy).max(0.0).sqrt();
            saddles += usize::from(r > 1.5);
            assert_eq!(out[x], r.max(1.5), "saddle at {x}");
            let v = mid[x + 1];
            let earlier = [up[x], up[x + 1], up[x + 2], mid[x]];
            let later = [mid[x + 2], down[x], down[x + 1], down[x + 2]];
            let is_max =
                v >= 3.0 && earlier.iter().all(|&n| n < v) && later.iter().all(|&n| n <= v);
            assert_eq!(marks[x], is_max, "mark at {x}");
        }
        assert!(saddles > 0 && marks.iter().any(|&m| m));
        // A window row of 11 pixels (two blocks of four and a remainder), some outside (t ≥ 1).
        let products: Vec<[f64; 3]> = (0..11)
            .map(|k| {
                let k = f64::from(k);
                [k * k + 1.0, 3.0 - k, 0.5 * k + 2.0]
            })
            .collect();
        let (dx0, ex0, coef) = (-5.3, -5.0, [0.04, 0.01, 0.2, 1.0]);
        let mut sums = [1.0; 5];
        window_row(&products, dx0, ex0, coef, &mut sums);
        let mut want = [1.0; 5];
        let mut outside = 0;
        for (k, &[gxx, gxy, gyy]) in products.iter().enumerate() {
            let (dx, ex) = (dx0 + k as f64, ex0 + k as f64);
            let t = coef[0] * dx * dx + coef[1] * dx + coef[2];
            if t >= 1.0 {
                outside += 1;
                continue;
            }
            let w = (1.0 - t) * (1.0 - t);
            let (a, b, d) = (w * gxx, w * gxy, w * gyy);
            for (s, v) in want
                .iter_mut()
                .zip([a, b, d, a * ex + b * coef[3], b * ex + d * coef[3]])
            {
                *s += v;
            }
        }
        assert!(outside > 0 && outside < 11);
        for (s, w) in sums.iter().zip(want) {
            assert!((s - w).abs() <= 1e-12 * w.abs().max(1.0), "{s} vs {w}");
        }
        let mut row = [0.0; 3];
        scale(&mut row, &[1.0, 2.0, 3.0], 2.0);
        add_pair(&mut row, &[1.0, 1.0, 1.0], &[0.0, 1.0, 2.0], 0.5);
        assert_eq!(row, [2.5, 5.0, 7.5]);
    }
}
