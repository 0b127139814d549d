//! The detector's per-row loops over whole images (blur taps, saddle response, candidate test),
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
        let mut row = [0.0; 3];
        scale(&mut row, &[1.0, 2.0, 3.0], 2.0);
        add_pair(&mut row, &[1.0, 1.0, 1.0], &[0.0, 1.0, 2.0], 0.5);
        assert_eq!(row, [2.5, 5.0, 7.5]);
    }
}
