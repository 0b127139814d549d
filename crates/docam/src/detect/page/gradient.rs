//! The page detector's gradient: the multi-channel Scharr gradient (Di Zenzo's structure
//! tensor), the light's trend and the lift of quiet blocks, row by row over plain row-major
//! buffers allocated once per call, with inner loops the compiler vectorizes.

/// The gradient field of a multi-channel image (grey levels per pixel): for each pixel, the
/// magnitude and an orientation of the strongest change.
#[derive(Debug, Clone)]
pub(crate) struct Gradient {
    pub width: usize,
    pub height: usize,
    /// x component of the equivalent gradient (magnitude × unit direction).
    pub gx: Vec<f32>,
    /// y component of the equivalent gradient.
    pub gy: Vec<f32>,
    /// Magnitude √λ_max of the structure tensor; 0 on the one-pixel border.
    pub mag: Vec<f32>,
}

impl Gradient {
    /// Scales the gradient up where it is quieter than `level` (the image's gradient level):
    /// in each `block × block` block, by `level` over the block's local level (the median
    /// magnitude over every other row and column), between 1 and `max_gain`, interpolated
    /// bilinearly between the blocks' centres so that neighbouring pixels are scaled alike
    /// (non-maximum suppression compares them). Thresholds on the scaled magnitude then stand
    /// relative to the local noise where that is below the image's: a faint edge across smooth
    /// paper counts as an edge there, while a textured desk elsewhere still sets the level.
    pub(crate) fn lift_quiet_blocks(&mut self, level: f32, block: usize, max_gain: f32) {
        let (w, h) = (self.width, self.height);
        if w == 0 || h == 0 || block == 0 {
            return;
        }
        let (bw, bh) = (w.div_ceil(block), h.div_ceil(block));
        let mut gains = vec![1f32; bw * bh];
        let mut sample = Vec::with_capacity(block * block / 4 + 1);
        for by in 0..bh {
            for bx in 0..bw {
                sample.clear();
                for y in (by * block..((by + 1) * block).min(h)).step_by(2) {
                    let row = &self.mag[y * w..(y + 1) * w];
                    sample.extend(row[bx * block..((bx + 1) * block).min(w)].iter().step_by(2));
                }
                let local = median(&mut sample);
                gains[by * bw + bx] = (level / local.max(f32::MIN_POSITIVE)).clamp(1.0, max_gain);
            }
        }
        if gains.iter().all(|&g| g == 1.0) {
            return;
        }
        // Pixel i lies between block centres i0 and i0 + 1 at fraction t (clamped at the ends).
        let between = |i: usize, blocks: usize| {
            let at = ((i as f32 + 0.5) / block as f32 - 0.5).clamp(0.0, (blocks - 1) as f32);
            let i0 = (at as usize).min(blocks.saturating_sub(2));
            (i0, (i0 + 1).min(blocks - 1), at - i0 as f32)
        };
        let columns: Vec<(usize, usize, f32)> = (0..w).map(|x| between(x, bw)).collect();
        for y in 0..h {
            let (y0, y1, ty) = between(y, bh);
            let (upper, lower) = (
                &gains[y0 * bw..(y0 + 1) * bw],
                &gains[y1 * bw..(y1 + 1) * bw],
            );
            for (x, &(x0, x1, tx)) in columns.iter().enumerate() {
                let top = upper[x0] + (upper[x1] - upper[x0]) * tx;
                let bottom = lower[x0] + (lower[x1] - lower[x0]) * tx;
                let gain = top + (bottom - top) * ty;
                let i = y * w + x;
                self.gx[i] *= gain;
                self.gy[i] *= gain;
                self.mag[i] *= gain;
            }
        }
    }
}

/// The Scharr derivatives of the interior pixels of one row, from the rows above (`up`), at
/// (`mid`) and below (`dn`), all of length m + 2, into `dx` and `dy` of length m: (3, 10, 3)
/// smoothing across, central difference along, over 32, so a unit ramp gives 1.
#[inline]
fn scharr_row(up: &[f32], mid: &[f32], dn: &[f32], dx: &mut [f32], dy: &mut [f32]) {
    let m = dx.len();
    let (u0, u1, u2) = (&up[..m], &up[1..m + 1], &up[2..m + 2]);
    let (m0, m2) = (&mid[..m], &mid[2..m + 2]);
    let (d0, d1, d2) = (&dn[..m], &dn[1..m + 1], &dn[2..m + 2]);
    let dy = &mut dy[..m];
    const S: f32 = 1.0 / 32.0;
    for i in 0..m {
        dx[i] = (3.0 * (u2[i] - u0[i]) + 10.0 * (m2[i] - m0[i]) + 3.0 * (d2[i] - d0[i])) * S;
        dy[i] = (3.0 * (d0[i] - u0[i]) + 10.0 * (d1[i] - u1[i]) + 3.0 * (d2[i] - u2[i])) * S;
    }
}

/// Every this many rows and columns a pixel's derivatives enter [`trend`].
const TREND_STEP: usize = 4;

/// The typical Scharr derivatives (∂/∂x, ∂/∂y) of a `width × height` plane (width, height ≥
/// 3; grey levels per pixel): their medians over the interior pixels of every
/// [`TREND_STEP`]-th row and column. Edges and texture cover a small part of a photo, so this is
/// the slope of its light: a light gradient across the desk, which [`gradient`] can subtract.
/// On a white page on a white desk under such a gradient (a few grey levels per working pixel
/// across the page's side, against a slope of a grey level per pixel) the slope turns each
/// side's normal by 5–10°, as far as a point's vote reaches in the Hough transform, and in
/// opposite senses on opposite sides.
pub(crate) fn trend(plane: &[f32], width: usize, height: usize) -> [f32; 2] {
    let (mut sx, mut sy) = (Vec::new(), Vec::new());
    for y in (1..height.saturating_sub(1)).step_by(TREND_STEP) {
        let (up, mid, dn) = ((y - 1) * width, y * width, (y + 1) * width);
        for x in (1..width.saturating_sub(1)).step_by(TREND_STEP) {
            let at = |i: usize| plane.get(i).copied().unwrap_or(0.0);
            let dx = (3.0 * (at(up + x + 1) - at(up + x - 1))
                + 10.0 * (at(mid + x + 1) - at(mid + x - 1))
                + 3.0 * (at(dn + x + 1) - at(dn + x - 1)))
                / 32.0;
            let dy = (3.0 * (at(dn + x - 1) - at(up + x - 1))
                + 10.0 * (at(dn + x) - at(up + x))
                + 3.0 * (at(dn + x + 1) - at(up + x + 1)))
                / 32.0;
            sx.push(dx);
            sy.push(dy);
        }
    }
    [median(&mut sx), median(&mut sy)]
}

/// The median of `v` (the upper one of an even count; 0 when empty), reordering it.
pub(crate) fn median(v: &mut [f32]) -> f32 {
    if v.is_empty() {
        return 0.0;
    }
    let mid = v.len() / 2;
    *v.select_nth_unstable_by(mid, f32::total_cmp).1
}

/// The multi-channel gradient of Di Zenzo ("A note on the gradient of a multi-image", CVGIP
/// 33, 1986) after subtracting `trend[c]` (when given) from plane c's derivatives: the
/// structure tensor J = Σ_c ∇I_c ∇I_cᵀ over the planes, its largest
/// eigenvalue λ_max (magnitude √λ_max) and eigenvector (the orientation, defined up to sign; the
/// sign is chosen to agree with the first plane's gradient). For one plane this is the ordinary
/// Scharr gradient. All planes are `width × height` with width, height ≥ 3; the one-pixel
/// border gets magnitude 0. Row by row, with row buffers allocated once.
pub(crate) fn gradient(
    planes: &[&[f32]],
    width: usize,
    height: usize,
    trend: &[[f32; 2]],
) -> Gradient {
    let (w, n) = (width, width * height);
    let m = w - 2;
    let mut gx = vec![0f32; n];
    let mut gy = vec![0f32; n];
    let mut mag = vec![0f32; n];
    let mut dx = vec![0f32; m];
    let mut dy = vec![0f32; m];
    let (mut fx, mut fy) = (vec![0f32; m], vec![0f32; m]);
    let (mut jxx, mut jxy, mut jyy) = (vec![0f32; m], vec![0f32; m], vec![0f32; m]);
    for y in 1..height - 1 {
        let out = y * w + 1..y * w + 1 + m;
        let (ox, oy, om) = (&mut gx[out.clone()], &mut gy[out.clone()], &mut mag[out]);
        let (a, b, c) = ((y - 1) * w, y * w, (y + 1) * w);
        if let [p] = planes {
            scharr_row(&p[a..a + w], &p[b..b + w], &p[c..c + w], ox, oy);
            let [tx, ty] = trend.first().copied().unwrap_or([0.0; 2]);
            for ((m, x), y) in om.iter_mut().zip(ox.iter_mut()).zip(oy.iter_mut()) {
                *x -= tx;
                *y -= ty;
                *m = (*x * *x + *y * *y).sqrt();
            }
            continue;
        }
        jxx.fill(0.0);
        jxy.fill(0.0);
        jyy.fill(0.0);
        for (k, p) in planes.iter().enumerate() {
            scharr_row(&p[a..a + w], &p[b..b + w], &p[c..c + w], &mut dx, &mut dy);
            if let Some(&[tx, ty]) = trend.get(k) {
                dx.iter_mut().for_each(|v| *v -= tx);
                dy.iter_mut().for_each(|v| *v -= ty);
            }
            if k == 0 {
                fx.copy_from_slice(&dx);
                fy.copy_from_slice(&dy);
            }
            for i in 0..m {
                jxx[i] += dx[i] * dx[i];
                jxy[i] += dx[i] * dy[i];
                jyy[i] += dy[i] * dy[i];
            }
        }
        for i in 0..m {
            let (sxx, sxy, syy) = (jxx[i], jxy[i], jyy[i]);
            let half = 0.5 * (sxx - syy);
            let disc = (half * half + sxy * sxy).sqrt();
            let lambda = 0.5 * (sxx + syy) + disc;
            // Eigenvector (λ − J_yy, J_xy) when J_xx ≥ J_yy, else (J_xy, λ − J_xx): the
            // better conditioned of the two.
            let (vx, vy) = if sxx >= syy {
                (lambda - syy, sxy)
            } else {
                (sxy, lambda - sxx)
            };
            let norm = (vx * vx + vy * vy).sqrt();
            let mg = lambda.max(0.0).sqrt();
            let sign = if vx * fx[i] + vy * fy[i] < 0.0 {
                -1.0
            } else {
                1.0
            };
            let scale = if norm > 0.0 { sign * mg / norm } else { 0.0 };
            ox[i] = vx * scale;
            oy[i] = vy * scale;
            om[i] = if norm > 0.0 { mg } else { 0.0 };
        }
    }
    Gradient {
        width,
        height,
        gx,
        gy,
        mag,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_trend_of_a_lit_step_is_the_light_s_slope_and_removing_it_restores_the_step_s_normal() {
        // A faint vertical step (3 grey levels at x = 40) under a light slope of (0.4, 0.3) grey
        // levels per pixel: the slope turns the step's gradient by about 6°.
        let (w, h) = (80, 60);
        let lit: Vec<f32> = (0..w * h)
            .map(|i| {
                let (x, y) = ((i % w) as f32, (i / w) as f32);
                100.0 + 0.4 * x + 0.3 * y + if x >= 40.0 { 3.0 } else { 0.0 }
            })
            .collect();
        let [tx, ty] = trend(&lit, w, h);
        assert!(
            (tx - 0.4).abs() < 1e-4 && (ty - 0.3).abs() < 1e-4,
            "{tx} {ty}"
        );
        let i = 30 * w + 40;
        let raw = gradient(&[&lit], w, h, &[]);
        assert!((raw.gy[i] / raw.gx[i]).atan().to_degrees() > 5.0);
        let level = gradient(&[&lit, &lit, &lit], w, h, &[[tx, ty]; 3]);
        assert!(
            level.gy[i].abs() < 1e-4 * level.gx[i].abs(),
            "{}",
            level.gy[i]
        );
        assert!(level.mag[30 * w + 10] < 1e-4);
    }

    #[test]
    fn gradient_of_a_ramp_is_its_slope_in_every_channel_combination() {
        let (w, h) = (8, 6);
        let ramp: Vec<f32> = (0..w * h)
            .map(|i| 2.0 * (i % w) as f32 + 0.5 * (i / w) as f32)
            .collect();
        let flat = vec![3f32; w * h];
        let one = gradient(&[&ramp], w, h, &[]);
        let three = gradient(&[&ramp, &flat, &flat], w, h, &[]);
        for g in [&one, &three] {
            let i = 3 * w + 4;
            assert!((g.gx[i] - 2.0).abs() < 1e-5 && (g.gy[i] - 0.5).abs() < 1e-5);
            assert!((g.mag[i] - 4.25f32.sqrt()).abs() < 1e-5);
            assert_eq!(g.mag[0], 0.0);
        }
    }

    #[test]
    fn quiet_blocks_are_lifted_towards_the_photo_s_level_and_busy_ones_left_alone() {
        // 64 × 32: the left 40 columns textured (magnitude 3, the photo's level), the right 24
        // smooth paper (0.5) with gradients along x; blocks of 8.
        let (w, h) = (64, 32);
        let mag: Vec<f32> = (0..w * h)
            .map(|i| if i % w < 40 { 3.0 } else { 0.5 })
            .collect();
        let mut g = Gradient {
            width: w,
            height: h,
            gx: mag.clone(),
            gy: vec![0.0; w * h],
            mag,
        };
        g.lift_quiet_blocks(3.0, 8, 3.0);
        for y in 0..h {
            // Textured blocks keep their gradient; deep in the smooth part it is scaled by 3
            // (3 / 0.5 = 6, capped), and the direction is kept.
            assert_eq!(g.mag[y * w + 10], 3.0);
            assert!((g.mag[y * w + 60] - 1.5).abs() < 1e-6);
            assert_eq!(g.gx[y * w + 60], g.mag[y * w + 60]);
            assert_eq!(g.gy[y * w + 60], 0.0);
        }
        // Between a textured and a smooth block's centres the gain is interpolated.
        let edge = g.mag[16 * w + 42];
        assert!(edge > 0.5 && edge < 1.5, "{edge}");

        let before = g.mag.clone();
        g.lift_quiet_blocks(0.0, 8, 3.0);
        assert_eq!(g.mag, before, "a photo of level 0 has no quieter block");
    }
}
