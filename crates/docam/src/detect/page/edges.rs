//! Edge points: non-maximum suppression across the gradient and hysteresis (after Canny, "A
//! computational approach to edge detection", IEEE PAMI 8(6), 1986).

use super::gradient::Gradient;

/// An edge pixel of the working image: its position, the unit normal of the edge there (the
/// gradient direction, up to sign), the gradient magnitude (grey levels per pixel) and its weight
/// as evidence of a page's side ([`ONE_SIDED_WEIGHT`] or [`TWO_SIDED_WEIGHT`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct EdgePoint {
    pub x: f32,
    pub y: f32,
    pub nx: f32,
    pub ny: f32,
    pub mag: f32,
    pub weight: f32,
}

/// The weight of an edge point with no other edge point in the band [`BAND_NEAR`] to
/// [`BAND_FAR`] on at least one side along its normal: a page's side has the desk on one side
/// and usually a blank margin on the other, while the edge of a line of text (at the working
/// resolution a grey band a few pixels high) has the band's other edge and the next line on both
/// sides, and so has a line through wood grain or a weave.
pub(crate) const ONE_SIDED_WEIGHT: f32 = 1.0;
/// The weight of an edge point with other edge points on both sides.
pub(crate) const TWO_SIDED_WEIGHT: f32 = 0.25;
const _: () = assert!(TWO_SIDED_WEIGHT < ONE_SIDED_WEIGHT);
/// The band on each side of an edge point searched for other edge points (working pixels along
/// the normal, sampled every half pixel so no 8-connected edge slips between the samples). It
/// begins beyond the point's own neighbours along a curved or aliased edge.
const BAND_NEAR: f32 = 2.0;
const BAND_FAR: f32 = 6.0;

/// tan 22.5°: the bound between the horizontal, diagonal and vertical gradient sectors.
const TAN_22_5: f32 = 0.414_213_57;

/// The pixels whose gradient magnitude is a local maximum across the edge (compared with the two
/// neighbours along the gradient direction, quantized to 0°, 45°, 90°, 135°), at least `low`,
/// and 8-connected through such pixels to one of magnitude at least `high` (grey levels per
/// pixel). Returned in row order of the seeds' discovery, each weighted by whether it has
/// other edge points on both sides ([`ONE_SIDED_WEIGHT`]).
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
                weight: ONE_SIDED_WEIGHT,
            });
            // Candidates are interior pixels, so every neighbour index is in range.
            for j in [
                i - w - 1,
                i - w,
                i - w + 1,
                i - 1,
                i + 1,
                i + w - 1,
                i + w,
                i + w + 1,
            ] {
                if class[j] == 1 || class[j] == 2 {
                    class[j] = 3;
                    stack.push(j);
                }
            }
        }
    }
    for p in &mut points {
        if busy(&class, w, h, p, 1.0) && busy(&class, w, h, p, -1.0) {
            p.weight = TWO_SIDED_WEIGHT;
        }
    }
    points
}

/// Whether an accepted edge point (class 3) lies in the band [`BAND_NEAR`]–[`BAND_FAR`] from
/// `p` along `sign` × its normal (samples outside the image count as empty).
fn busy(class: &[u8], w: usize, h: usize, p: &EdgePoint, sign: f32) -> bool {
    let steps = (2.0 * (BAND_FAR - BAND_NEAR)) as usize;
    (0..=steps).any(|k| {
        let d = sign * (BAND_NEAR + 0.5 * k as f32);
        // The nearest pixel: truncation of a non-negative value is the floor.
        let (x, y) = (p.x + d * p.nx + 0.5, p.y + d * p.ny + 0.5);
        x >= 0.0
            && y >= 0.0
            && (x as usize) < w
            && (y as usize) < h
            && class[y as usize * w + x as usize] == 3
    })
}

#[cfg(test)]
mod tests {
    use super::super::gradient::gradient;
    use super::*;
    use crate::imgproc::gaussian::{blur_in_place, kernel};

    #[test]
    fn a_blurred_step_gives_one_thin_line_of_edge_points() {
        let (w, h) = (40, 30);
        let step: Vec<f32> = (0..w * h)
            .map(|i| if i % w < 20 { 50.0 } else { 150.0 })
            .collect();
        let mut smooth = step.clone();
        blur_in_place(&mut smooth, &mut Vec::new(), w, h, &kernel(1.0));
        let g = gradient(&[&smooth], w, h, &[]);
        let pts = edge_points(&g, 2.0, 5.0);
        assert_eq!(pts.len(), h - 2);
        assert!(
            pts.iter()
                .all(|p| (p.x == 19.0 || p.x == 20.0) && (p.nx - 1.0).abs() < 1e-6)
        );
        assert!(edge_points(&g, 1000.0, 1000.0).is_empty());
    }

    #[test]
    fn edges_with_edges_on_both_sides_weigh_less_than_a_lone_edge() {
        // A lone step at x = 10, then from x = 30 stripes 4 px wide and 4 px apart (the edges of
        // lines of text at the working resolution).
        let (w, h) = (60, 20);
        let image: Vec<f32> = (0..w * h)
            .map(|i| {
                let x = i % w;
                let stripe = x >= 30 && (x - 30) % 8 < 4;
                if x < 10 || stripe { 60.0 } else { 200.0 }
            })
            .collect();
        let mut smooth = image.clone();
        blur_in_place(&mut smooth, &mut Vec::new(), w, h, &kernel(1.0));
        let g = gradient(&[&smooth], w, h, &[]);
        let pts = edge_points(&g, 2.0, 5.0);
        let interior = |p: &&EdgePoint| (3.0..17.0).contains(&p.y);
        let lone: Vec<_> = pts.iter().filter(interior).filter(|p| p.x < 20.0).collect();
        let inner: Vec<_> = pts
            .iter()
            .filter(interior)
            .filter(|p| (40.0..50.0).contains(&p.x))
            .collect();
        assert!(!lone.is_empty() && !inner.is_empty());
        assert!(lone.iter().all(|p| p.weight == ONE_SIDED_WEIGHT));
        assert!(inner.iter().all(|p| p.weight == TWO_SIDED_WEIGHT));
    }
}
