//! The separable Gaussian blur: one kernel ([`kernel`]) and two convolutions over f32 planes
//! that differ only in the order of their sums, and so in the last bits of a result:
//! [`blur_rows`] (a ring of rows, symmetric taps paired; chessboards and [`super::Plane`]) and
//! [`blur_in_place`] (taps in order; the page detector's working copy). Each detector keeps its
//! own, so that its results stay bit for bit what they are.

use super::lanes;

/// The normalized Gaussian kernel of standard deviation `sigma` (pixels, > 0), radius
/// max(1, ⌈3σ⌉), sampled at the integers.
pub(crate) fn kernel(sigma: f32) -> Vec<f32> {
    let radius = (3.0 * sigma).ceil().max(1.0) as usize;
    let mut k: Vec<f32> = (0..=2 * radius)
        .map(|i| {
            let x = i as f32 - radius as f32;
            (-0.5 * x * x / (sigma * sigma)).exp()
        })
        .collect();
    let sum: f32 = k.iter().sum();
    k.iter_mut().for_each(|v| *v /= sum);
    k
}

/// The separable Gaussian blur (standard deviation `sigma`, pixels, edges clamped) of the
/// `width` × `height` plane whose row y `fill(y, row)` writes, in the buffer `into` (its
/// contents replaced), row-major. The horizontal pass goes to a ring of 2 r + 1 rows in `scratch` (r the kernel's radius), each output row made as soon as
/// the rows it needs are there, so the intermediate plane is never stored whole. Each output
/// value is written once, the taps symmetric about it summed in pairs.
pub(crate) fn blur_rows(
    width: usize,
    height: usize,
    sigma: f32,
    scratch: &mut Vec<f32>,
    into: Vec<f32>,
    mut fill: impl FnMut(usize, &mut [f32]),
) -> Vec<f32> {
    let (w, h) = (width, height);
    let mut data = into;
    data.clear();
    data.resize(w * h, 0.0);
    if w == 0 || h == 0 {
        return data;
    }
    let kernel = kernel(sigma);
    let r = kernel.len() / 2;
    let span = 2 * r + 1;
    scratch.resize((span + 1) * w, 0.0);
    let (ring, line) = scratch.split_at_mut(span * w);
    let kc = kernel[r];
    let mut next = 0;
    for (y, out) in data.chunks_exact_mut(w).enumerate() {
        // Rows max(y − r, 0) ..= min(y + r, h − 1) are needed; the ring holds the last `span`.
        while next <= (y + r).min(h - 1) {
            fill(next, line);
            blur_line(
                line,
                &kernel,
                &mut ring[(next % span) * w..(next % span + 1) * w],
            );
            next += 1;
        }
        let row = |yy: usize| &ring[(yy % span) * w..(yy % span + 1) * w];
        lanes::scale(out, row(y), kc);
        for (j, &kj) in kernel[r + 1..].iter().enumerate() {
            let d = j + 1;
            lanes::add_pair(out, row(y.saturating_sub(d)), row((y + d).min(h - 1)), kj);
        }
    }
    data
}

/// One row blurred by a symmetric `kernel` (odd length), edges clamped, into `out`.
fn blur_line(line: &[f32], kernel: &[f32], out: &mut [f32]) {
    let w = line.len();
    let r = kernel.len() / 2;
    let clamped = |x: usize| {
        kernel
            .iter()
            .enumerate()
            .map(|(k, kv)| kv * line[(x + k).saturating_sub(r).min(w - 1)])
            .sum::<f32>()
    };
    if w <= 2 * r {
        for (x, o) in out.iter_mut().enumerate() {
            *o = clamped(x);
        }
        return;
    }
    for x in (0..r).chain(w - r..w) {
        out[x] = clamped(x);
    }
    // Tap pair by tap pair over the whole row (vectorizes, unlike a dot product per pixel).
    let n = w - 2 * r;
    let inner = &mut out[r..w - r];
    lanes::scale(inner, &line[r..r + n], kernel[r]);
    for (j, &kj) in kernel[r + 1..].iter().enumerate() {
        let d = j + 1;
        lanes::add_pair(inner, &line[r - d..r - d + n], &line[r + d..r + d + n], kj);
    }
}

/// Separable convolution of `plane` (`width × height`) in place with the odd-length `kernel`
/// in x and in y, borders replicated, each output the sum of its taps in order (the page
/// detector's working copy). `scratch` holds the horizontal pass.
pub(crate) fn blur_in_place(
    plane: &mut [f32],
    scratch: &mut Vec<f32>,
    width: usize,
    height: usize,
    kernel: &[f32],
) {
    let r = kernel.len() / 2;
    scratch.clear();
    scratch.resize(width * height, 0.0);
    let mut pad = vec![0f32; width + 2 * r];
    for (row, out) in plane
        .chunks_exact(width)
        .zip(scratch.chunks_exact_mut(width))
    {
        let (first, last) = (row[0], row[width - 1]);
        pad[..r].fill(first);
        pad[r..r + width].copy_from_slice(row);
        pad[r + width..].fill(last);
        out.fill(0.0);
        for (i, &k) in kernel.iter().enumerate() {
            for (o, &p) in out.iter_mut().zip(&pad[i..i + width]) {
                *o += k * p;
            }
        }
    }
    for (y, out) in plane.chunks_exact_mut(width).enumerate().take(height) {
        out.fill(0.0);
        for (i, &k) in kernel.iter().enumerate() {
            let sy = (y + i).saturating_sub(r).min(height - 1);
            let row = &scratch[sy * width..(sy + 1) * width];
            for (o, &p) in out.iter_mut().zip(row) {
                *o += k * p;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blur_preserves_a_constant_and_the_mean_of_an_impulse() {
        let k = kernel(1.3);
        assert!((k.iter().sum::<f32>() - 1.0).abs() < 1e-6);
        let (w, h) = (21, 17);
        let mut out = vec![0f32; w * h];
        out[8 * w + 10] = 100.0;
        let mut scratch = Vec::new();
        blur_in_place(&mut out, &mut scratch, w, h, &k);
        assert!((out.iter().sum::<f32>() - 100.0).abs() < 1e-3);
        assert!(out[8 * w + 10] > out[8 * w + 11] && out[8 * w + 11] > out[8 * w + 12]);
        assert!((out[8 * w + 11] - out[8 * w + 9]).abs() < 1e-4);
        let mut flat = vec![7f32; w * h];
        blur_in_place(&mut flat, &mut scratch, w, h, &k);
        assert!(flat.iter().all(|v| (v - 7.0).abs() < 1e-4));
    }
}
