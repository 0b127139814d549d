//! Edge points: non-maximum suppression across the gradient and hysteresis (after Canny, "A
//! computational approach to edge detection", IEEE PAMI 8(6), 1986).

use super::kernels::Gradient;

/// An edge pixel of the working image: its position, the unit normal of the edge there (the
/// gradient direction, up to sign) and the gradient magnitude (grey levels per pixel).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct EdgePoint {
    pub x: f32,
    pub y: f32,
    pub nx: f32,
    pub ny: f32,
    pub mag: f32,
}

/// tan 22.5°: the bound between the horizontal, diagonal and vertical gradient sectors.
const TAN_22_5: f32 = 0.414_213_57;

/// The pixels whose gradient magnitude is a local maximum across the edge (compared with the two
/// neighbours along the gradient direction, quantized to 0°, 45°, 90°, 135°), at least `low`,
/// and 8-connected through such pixels to one of magnitude at least `high` (grey levels per
/// pixel). Returned in row order of the seeds' discovery.
pub(crate) fn edge_points(g: &Gradient, low: f32, high: f32) -> Vec<EdgePoint> {
    let (w, h) = (g.width, g.height);
    // 0: not an edge candidate, 1: weak, 2: strong, 3: accepted.
    let mut class = vec![0u8; w * h];
    for y in 1..h.saturating_sub(1) {
        for x in 1..w - 1 {
            let i = y * w + x;
            let m = g.mag[i];
            if m < low {
                continue;
            }
            let (ax, ay) = (g.gx[i].abs(), g.gy[i].abs());
            let (a, b) = if ay <= ax * TAN_22_5 {
                (i - 1, i + 1)
            } else if ax <= ay * TAN_22_5 {
                (i - w, i + w)
            } else if (g.gx[i] > 0.0) == (g.gy[i] > 0.0) {
                (i - w - 1, i + w + 1)
            } else {
                (i - w + 1, i + w - 1)
            };
            // Strict on one side, not on the other: a plateau of two keeps exactly one pixel.
            if m > g.mag[a] && m >= g.mag[b] {
                class[i] = if m >= high { 2 } else { 1 };
            }
        }
    }
    let mut points = Vec::new();
    let mut stack = Vec::new();
    for seed in 0..w * h {
        if class[seed] != 2 {
            continue;
        }
        class[seed] = 3;
        stack.push(seed);
        while let Some(i) = stack.pop() {
            let (x, y) = (i % w, i / w);
            let m = g.mag[i];
            points.push(EdgePoint {
                x: x as f32,
                y: y as f32,
                nx: g.gx[i] / m,
                ny: g.gy[i] / m,
                mag: m,
            });
            // Candidates are interior pixels, so every neighbour index is in range.
            for j in [i - w - 1, i - w, i - w + 1, i - 1, i + 1, i + w - 1, i + w, i + w + 1] {
                if class[j] == 1 || class[j] == 2 {
                    class[j] = 3;
                    stack.push(j);
                }
            }
        }
    }
    points
}

#[cfg(test)]
mod tests {
    use super::super::kernels::{blur, gaussian_kernel, gradient};
    use super::*;

    #[test]
    fn a_blurred_step_gives_one_thin_line_of_edge_points() {
        let (w, h) = (40, 30);
        let step: Vec<f32> = (0..w * h).map(|i| if i % w < 20 { 50.0 } else { 150.0 }).collect();
        let mut smooth = step.clone();
        blur(&mut smooth, &mut Vec::new(), w, h, &gaussian_kernel(1.0));
        let g = gradient(&[&smooth], w, h);
        let pts = edge_points(&g, 2.0, 5.0);
        assert_eq!(pts.len(), h - 2);
        assert!(pts.iter().all(|p| (p.x == 19.0 || p.x == 20.0) && (p.nx - 1.0).abs() < 1e-6));
        assert!(edge_points(&g, 1000.0, 1000.0).is_empty());
    }
}
