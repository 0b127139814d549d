//! Illumination flattening: estimate the paper's background, divide it out in linear light.
//!
//! 1. Block statistics: the page is cut into b × b blocks, b = ⌈short side / 256⌉, and each
//!    block's per-channel maximum (and mean) is kept — one pass over the bytes, rows in parallel.
//!    The maximum already drops strokes thinner than a block.
//! 2. On that small copy, in linear light: a morphological closing (a max filter then a min filter,
//!    square window of side 2r + 1, r = short side / 16, i.e. 1/8 of the page's short side:
//!    28 mm on A4) removes every dark mark narrower than the window — text, rules, small logos —
//!    while a closing keeps steps wider than the window where they are, so a shadow's edge stays
//!    put. Max and min filters run in O(1) per sample (van Herk / Gil–Werman).
//!    Large printed areas survive the closing (it cannot tell a card's colour band from a
//!    coloured light): the samples whose chromaticity is off the paper's, or that are far darker
//!    than any shadow, are taken for print and replaced by the paper around them, filled in from
//!    the paper inwards — so such an area keeps its colour relative to the paper.
//! 3. Two box blurs of radius r / 2 smooth the background (borders use the part of the window
//!    inside the page). Its values are floored at 8 % of the brightest, so a large dark region
//!    that the closing could not remove is not amplified into noise.
//! 4. Levels: the white point is 93 % of the paper's level relative to the background (the 90th
//!    percentile over blocks of block mean / background: the block maximum sits above the
//!    noise's mean), so paper, noise included, maps to 255; black stays at 0 and ink keeps its
//!    colour relative to the paper.
//! 5. Every pixel: linear value × gain / background (bilinear between block centres), encoded
//!    back to sRGB through tables.
//!
//! Known limits: a large printed area of the paper's own hue and not very dark (a wide light-grey
//! tint) is still taken for background and comes out white; a coloured light that changes hue
//! across the page by more than the tolerance is taken for print where it does.

use rayon::prelude::*;

use super::EnhanceError;
use crate::image::Image;

/// The short side of the background copy (samples).
const LOW_RES_SIDE: usize = 256;
/// The closing's radius as a fraction of the copy's short side.
const CLOSING_FRACTION: f64 = 1.0 / 16.0;
/// The background's floor as a fraction of its maximum.
const FLOOR_FRACTION: f32 = 0.08;
/// How far (in each channel's share of the sum) a background sample's chromaticity may be from
/// the paper's and still be paper: shadows and light gradients change it far less, a coloured
/// band or a large logo far more (a red band's red share is ≈ 0.9 against the paper's ≈ 0.33).
const CHROMA_TOLERANCE: f32 = 0.06;
/// Background samples darker than this fraction of the paper's level are printed areas, not
/// shadow (the deepest shadows of the scene generator leave 40 % of the light).
const DARK_FRACTION: f32 = 0.12;
/// The white point as a fraction of the paper's level.
const WHITE_FRACTION: f32 = 0.93;
/// The percentile of block mean / background taken as the paper's level.
const PAPER_PERCENTILE: f64 = 0.9;
/// Entries of the linear → sRGB table, over [0, 1].
const ENCODE_STEPS: usize = 1 << 14;

/// The page with its illumination and paper colour divided out (see the module docs): paper is
/// white, ink keeps its colour. Grey pages are flattened as one channel, RGB and RGBA as three
/// (alpha is copied); the format and size are kept.
///
/// ```
/// use docam::enhance::flatten;
/// use docam::image::{Image, PixelFormat};
/// // Grey paper under a light falling from 230 to 100 across the page.
/// let page = Image::from_fn(300, 200, PixelFormat::Gray, |x, _, p| p[0] = (230 - x * 130 / 299) as u8)?;
/// let flat = flatten(&page)?;
/// assert!(flat.data().iter().all(|&v| v == 255));
/// # Ok::<(), docam::enhance::EnhanceError>(())
/// ```
///
/// # Errors
/// [`EnhanceError::Image`] only if the output cannot be allocated.
pub fn flatten(page: &Image) -> Result<Image, EnhanceError> {
    let mut out = Image::new(page.width(), page.height(), page.format())?;
    match page.channels() {
        1 => flatten_into::<1, 1>(page, &mut out),
        3 => flatten_into::<3, 3>(page, &mut out),
        _ => flatten_into::<4, 3>(page, &mut out),
    }
    Ok(out)
}

/// The background model: gain / background at the block centres (row-major, `width × height`
/// blocks of `block` pixels, the planes interleaved per block).
struct Background {
    width: usize,
    height: usize,
    block: usize,
    scale: Vec<f32>,
}

/// Flattens the first `P` of `C` interleaved channels of `page` into `out` (same size and format).
fn flatten_into<const C: usize, const P: usize>(page: &Image, out: &mut Image) {
    let bg = background::<C, P>(page);
    let decode = decode_table();
    let encode = encode_table();
    let (w, stride) = (page.width() as usize, page.stride());
    // Horizontal interpolation between block centres, the same for every row.
    let xmap: Vec<(usize, usize, f32)> =
        (0..w).map(|x| lerp_index(x, bg.block, bg.width)).collect();
    let src = page.data();
    let row_len = bg.width * P;
    out.data_mut()
        .par_chunks_mut(stride)
        .zip(src.par_chunks(stride))
        .enumerate()
        .for_each_init(
            || (vec![0f32; row_len], vec![0f32; w * P]),
            |(block_row, gains), (y, (dst, src))| {
                // The gains of this row: between two rows of blocks, then between block centres.
                let (y0, y1, wy) = lerp_index(y, bg.block, bg.height);
                let (r0, r1) = (
                    &bg.scale[y0 * row_len..][..row_len],
                    &bg.scale[y1 * row_len..][..row_len],
                );
                for ((s, &a), &b) in block_row.iter_mut().zip(r0).zip(r1) {
                    *s = a + wy * (b - a);
                }
                for (g, &(j0, j1, wx)) in gains.chunks_exact_mut(P).zip(&xmap) {
                    let (a, b) = (&block_row[j0 * P..][..P], &block_row[j1 * P..][..P]);
                    for c in 0..P {
                        g[c] = a[c] + wx * (b[c] - a[c]);
                    }
                }
                if C == P {
                    apply(dst, src, gains, &decode, &encode);
                } else {
                    for ((d, s), g) in dst
                        .chunks_exact_mut(C)
                        .zip(src.chunks_exact(C))
                        .zip(gains.chunks_exact(P))
                    {
                        apply(&mut d[..P], &s[..P], g, &decode, &encode);
                        d[P..].copy_from_slice(&s[P..]);
                    }
                }
            },
        );
}

/// dst = sRGB(linear(src) × gain), byte by byte.
#[inline]
fn apply(
    dst: &mut [u8],
    src: &[u8],
    gains: &[f32],
    decode: &[f32; 256],
    encode: &[u8; ENCODE_STEPS],
) {
    for ((d, &s), &g) in dst.iter_mut().zip(src).zip(gains) {
        let v = decode[usize::from(s)] * g;
        let i = ((v * (ENCODE_STEPS - 1) as f32 + 0.5) as usize).min(ENCODE_STEPS - 1);
        *d = encode[i];
    }
}

/// The block below and above pixel `x` for bilinear interpolation between block centres
/// (block i's centre is pixel i·b + (b − 1)/2), and the weight of the second; clamped at the ends.
#[inline]
fn lerp_index(x: usize, block: usize, blocks: usize) -> (usize, usize, f32) {
    let f = (x as f32 + 0.5) / block as f32 - 0.5;
    if f <= 0.0 {
        return (0, 0, 0.0);
    }
    let i = f as usize;
    if i + 1 >= blocks {
        let last = blocks - 1;
        return (last, last, 0.0);
    }
    (i, i + 1, f - i as f32)
}

/// Estimates the background of the first `P` channels (steps 1–4 of the module docs).
fn background<const C: usize, const P: usize>(page: &Image) -> Background {
    let (w, h) = (page.width() as usize, page.height() as usize);
    let block = w.min(h).div_ceil(LOW_RES_SIDE).max(1);
    let (bw, bh) = (w.div_ceil(block), h.div_ceil(block));
    let (maxima, means) = block_stats::<C, P>(page, block, bw);
    let decode = decode_table();
    let r = ((bw.min(bh) as f64 * CLOSING_FRACTION).round() as usize).max(1);
    let blur = (r / 2).max(1);

    let n = bw * bh;
    let mut planes: Vec<Vec<f32>> = (0..P)
        .map(|c| {
            (0..n)
                .map(|i| decode[usize::from(maxima[i * P + c])])
                .collect()
        })
        .collect();
    let mut scratch = Scratch::default();
    for plane in &mut planes {
        closing(plane, bw, bh, r, &mut scratch);
    }
    let mut printed = printed_areas(&planes);
    fill_from_paper(&mut planes, &mut printed, bw, bh);
    for plane in &mut planes {
        for _ in 0..2 {
            separable(plane, bw, bh, &mut scratch, |line, s| {
                box_fit(line, blur, s)
            });
        }
        let floor = FLOOR_FRACTION * plane.iter().copied().fold(0.0, f32::max);
        let floor = floor.max(1e-4);
        for v in plane.iter_mut() {
            *v = v.max(floor);
        }
    }

    // The paper's level relative to the background (mean over channels).
    let mut ratios: Vec<f32> = (0..n)
        .map(|i| {
            let sum: f32 = (0..P)
                .map(|c| decode[usize::from(means[i * P + c])] / planes[c][i])
                .sum();
            sum / P as f32
        })
        .collect();
    let k = ((n - 1) as f64 * PAPER_PERCENTILE).round() as usize;
    let paper = ratios
        .select_nth_unstable_by(k, f32::total_cmp)
        .1
        .clamp(0.25, 1.0);
    let gain = 1.0 / (WHITE_FRACTION * paper);

    let mut scale = vec![0f32; n * P];
    for (i, s) in scale.chunks_exact_mut(P).enumerate() {
        for (c, s) in s.iter_mut().enumerate() {
            *s = gain / planes[c][i];
        }
    }
    Background {
        width: bw,
        height: bh,
        block,
        scale,
    }
}

/// Which samples of the closed background are printed areas rather than paper: those whose
/// chromaticity (each channel's share of the sum, in linear light) is more than
/// [`CHROMA_TOLERANCE`] from the paper's, or whose brightness (the channels' mean) is below
/// [`DARK_FRACTION`] of the paper's. The paper is the brighter half of the samples: its level the
/// 90th percentile of their brightness, its chromaticity their per-channel median. Light and
/// shadow scale the channels alike, so they change brightness, not chromaticity.
fn printed_areas(planes: &[Vec<f32>]) -> Vec<bool> {
    let n = planes.first().map_or(0, Vec::len);
    if n == 0 {
        return Vec::new();
    }
    let brightness: Vec<f32> = (0..n)
        .map(|i| planes.iter().map(|p| p[i]).sum::<f32>() / planes.len() as f32)
        .collect();
    let mut sorted = brightness.clone();
    sorted.sort_unstable_by(f32::total_cmp);
    let median = sorted[n / 2];
    let level = sorted[((n - 1) as f64 * PAPER_PERCENTILE).round() as usize];
    let chroma =
        |i: usize, c: usize| planes[c][i] / (brightness[i] * planes.len() as f32).max(1e-6);
    let paper: Vec<usize> = (0..n).filter(|&i| brightness[i] >= median).collect();
    let reference: Vec<f32> = (0..planes.len())
        .map(|c| {
            let mut shares: Vec<f32> = paper.iter().map(|&i| chroma(i, c)).collect();
            let mid = shares.len() / 2;
            *shares.select_nth_unstable_by(mid, f32::total_cmp).1
        })
        .collect();
    (0..n)
        .map(|i| {
            brightness[i] < DARK_FRACTION * level
                || (planes.len() > 1
                    && reference
                        .iter()
                        .enumerate()
                        .any(|(c, &r)| (chroma(i, c) - r).abs() > CHROMA_TOLERANCE))
        })
        .collect()
}

/// Replaces the background at the printed samples by the paper around them, layer by layer from
/// the paper inwards (each sample the mean of its known 8-neighbours), so a large printed area
/// keeps its colour relative to the paper instead of being taken for the light falling on it.
/// Leaves everything as it is when no sample is paper.
fn fill_from_paper(planes: &mut [Vec<f32>], printed: &mut [bool], w: usize, h: usize) {
    if printed.iter().all(|&p| p) {
        return;
    }
    let neighbours = move |i: usize| {
        let (x, y) = ((i % w) as isize, (i / w) as isize);
        (-1..=1isize)
            .flat_map(move |dy| (-1..=1isize).map(move |dx| (x + dx, y + dy)))
            .filter(move |&(nx, ny)| {
                (nx, ny) != (x, y) && nx >= 0 && ny >= 0 && nx < w as isize && ny < h as isize
            })
            .map(move |(nx, ny)| ny as usize * w + nx as usize)
    };
    let mut frontier: Vec<usize> = (0..w * h)
        .filter(|&i| printed[i] && neighbours(i).any(|j| !printed[j]))
        .collect();
    let mut queued = vec![false; w * h];
    let mut values = Vec::new();
    while !frontier.is_empty() {
        values.clear();
        for &i in &frontier {
            let known: Vec<usize> = neighbours(i).filter(|&j| !printed[j]).collect();
            values.extend(
                planes
                    .iter()
                    .map(|p| known.iter().map(|&j| p[j]).sum::<f32>() / known.len() as f32),
            );
        }
        let channels = planes.len();
        for (k, &i) in frontier.iter().enumerate() {
            for (c, plane) in planes.iter_mut().enumerate() {
                plane[i] = values[k * channels + c];
            }
            printed[i] = false;
        }
        let mut next = Vec::new();
        for &i in &frontier {
            for j in neighbours(i) {
                if printed[j] && !queued[j] {
                    queued[j] = true;
                    next.push(j);
                }
            }
        }
        frontier = next;
    }
}

/// Per block of `block × block` pixels (`blocks_x` across; partial blocks at the right and bottom
/// edges), the maximum and the rounded mean code value of the first `P` channels, interleaved.
fn block_stats<const C: usize, const P: usize>(
    page: &Image,
    block: usize,
    blocks_x: usize,
) -> (Vec<u8>, Vec<u8>) {
    let w = page.width() as usize;
    let stride = page.stride();
    let rows: Vec<(Vec<u8>, Vec<u8>)> = page
        .data()
        .par_chunks(stride * block)
        .map(|band| {
            let mut max = vec![0u8; blocks_x * P];
            let mut sum = vec![0u32; blocks_x * P];
            for row in band.chunks_exact(stride) {
                for (bx, (m, s)) in max
                    .chunks_exact_mut(P)
                    .zip(sum.chunks_exact_mut(P))
                    .enumerate()
                {
                    let x0 = bx * block;
                    let x1 = (x0 + block).min(w);
                    for px in row[x0 * C..x1 * C].chunks_exact(C) {
                        for c in 0..P {
                            m[c] = m[c].max(px[c]);
                            s[c] += u32::from(px[c]);
                        }
                    }
                }
            }
            let rows_in = band.len() / stride;
            let mean = sum
                .iter()
                .enumerate()
                .map(|(i, &s)| {
                    let bx = i / P;
                    let count = ((bx * block + block).min(w) - bx * block) * rows_in;
                    ((s as usize + count / 2) / count) as u8
                })
                .collect();
            (max, mean)
        })
        .collect();
    let (mut maxima, mut means) = (
        Vec::with_capacity(rows.len() * blocks_x * P),
        Vec::with_capacity(rows.len() * blocks_x * P),
    );
    for (m, s) in rows {
        maxima.extend_from_slice(&m);
        means.extend_from_slice(&s);
    }
    (maxima, means)
}

/// The morphological closing (max filter, then min filter, square window of side 2r + 1) of a
/// `w × h` plane, in place, on the plane extended by 2r samples of its edge values on every side:
/// so a ramp that runs into the edge is kept as it is (without the extension the closing would
/// flatten its last r samples), while a dark mark touching the edge counts as background.
fn closing(plane: &mut [f32], w: usize, h: usize, r: usize, scratch: &mut Scratch) {
    let pad = 2 * r;
    let (pw, ph) = (w + 2 * pad, h + 2 * pad);
    let mut ext: Vec<f32> = (0..ph)
        .flat_map(|y| {
            let row = &plane[y.saturating_sub(pad).min(h - 1) * w..][..w];
            (0..pw).map(move |x| row[x.saturating_sub(pad).min(w - 1)])
        })
        .collect();
    separable(&mut ext, pw, ph, scratch, |line, s| {
        extreme(line, r, s, f32::NEG_INFINITY, f32::max)
    });
    separable(&mut ext, pw, ph, scratch, |line, s| {
        extreme(line, r, s, f32::INFINITY, f32::min)
    });
    for (y, row) in plane.chunks_exact_mut(w).enumerate() {
        row.copy_from_slice(&ext[(y + pad) * pw + pad..][..w]);
    }
}

/// Buffers reused by the line filters.
#[derive(Default)]
struct Scratch {
    line: Vec<f32>,
    a: Vec<f32>,
    b: Vec<f32>,
    sums: Vec<f64>,
    moments: Vec<f64>,
}

/// Applies the in-place line filter `op` to every row, then to every column, of a `w × h` plane.
fn separable(
    plane: &mut [f32],
    w: usize,
    h: usize,
    scratch: &mut Scratch,
    op: impl Fn(&mut [f32], &mut Scratch),
) {
    let mut line = std::mem::take(&mut scratch.line);
    for row in plane.chunks_exact_mut(w) {
        op(row, scratch);
    }
    line.resize(h, 0.0);
    for x in 0..w {
        for (l, v) in line.iter_mut().zip(plane[x..].iter().step_by(w)) {
            *l = *v;
        }
        op(&mut line, scratch);
        for (v, l) in plane[x..].iter_mut().step_by(w).zip(&line) {
            *v = *l;
        }
    }
    scratch.line = line;
}

/// The running extreme (`op` = max or min, `pad` its identity) over windows of 2r + 1 samples
/// centred on each sample, truncated at the ends, in place: van Herk / Gil–Werman, three
/// comparisons per sample whatever r.
fn extreme(line: &mut [f32], r: usize, s: &mut Scratch, pad: f32, op: fn(f32, f32) -> f32) {
    let n = line.len();
    let k = 2 * r + 1;
    let m = n + 2 * r;
    let padded = |i: usize| {
        if i >= r && i < r + n {
            line[i - r]
        } else {
            pad
        }
    };
    s.a.resize(m, 0.0);
    s.b.resize(m, 0.0);
    // a: prefix extremes within blocks of k; b: suffix extremes within them.
    for i in 0..m {
        let v = padded(i);
        s.a[i] = if i % k == 0 { v } else { op(s.a[i - 1], v) };
    }
    for i in (0..m).rev() {
        let v = padded(i);
        s.b[i] = if i % k == k - 1 || i == m - 1 {
            v
        } else {
            op(s.b[i + 1], v)
        };
    }
    for (j, v) in line.iter_mut().enumerate() {
        *v = op(s.b[j], s.a[j + 2 * r]);
    }
}

/// A box filter that keeps ramps: at each sample, the least-squares line through the samples of
/// the window of 2r + 1 centred on it (truncated at the ends), evaluated at the sample, in place,
/// from prefix sums. Inside the line this is the window's mean; near the ends it extrapolates
/// instead of pulling the value toward the interior.
fn box_fit(line: &mut [f32], r: usize, s: &mut Scratch) {
    let n = line.len();
    s.sums.clear();
    s.sums.push(0.0);
    s.moments.clear();
    s.moments.push(0.0);
    let (mut acc, mut acc_i) = (0.0f64, 0.0f64);
    for (i, &v) in line.iter().enumerate() {
        acc += f64::from(v);
        acc_i += i as f64 * f64::from(v);
        s.sums.push(acc);
        s.moments.push(acc_i);
    }
    for (j, v) in line.iter_mut().enumerate() {
        let (lo, hi) = (j.saturating_sub(r), (j + r + 1).min(n));
        let count = (hi - lo) as f64;
        let mean_i = (lo + hi - 1) as f64 / 2.0;
        let mean_v = (s.sums[hi] - s.sums[lo]) / count;
        let var_i = (count * count - 1.0) / 12.0;
        let slope = if var_i > 0.0 {
            ((s.moments[hi] - s.moments[lo]) / count - mean_i * mean_v) / var_i
        } else {
            0.0
        };
        *v = (mean_v + slope * (j as f64 - mean_i)) as f32;
    }
}

/// sRGB code value → linear light (IEC 61966-2-1).
fn decode_table() -> [f32; 256] {
    std::array::from_fn(|i| srgb_to_linear(i as f64 / 255.0) as f32)
}

/// Linear light in [0, 1] (steps of 1 / (ENCODE_STEPS − 1)) → sRGB code value, rounded.
fn encode_table() -> Box<[u8; ENCODE_STEPS]> {
    let scale = 1.0 / (ENCODE_STEPS - 1) as f64;
    let mut table = Box::new([0u8; ENCODE_STEPS]);
    for (i, t) in table.iter_mut().enumerate() {
        *t = (255.0 * linear_to_srgb(i as f64 * scale) + 0.5).min(255.0) as u8;
    }
    table
}

fn srgb_to_linear(v: f64) -> f64 {
    if v <= 0.04045 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

fn linear_to_srgb(v: f64) -> f64 {
    if v <= 0.003_130_8 {
        v * 12.92
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute(line: &[f32], r: usize, op: fn(f32, f32) -> f32) -> Vec<f32> {
        (0..line.len())
            .map(|j| {
                let (lo, hi) = (j.saturating_sub(r), (j + r + 1).min(line.len()));
                line[lo..hi].iter().copied().reduce(op).unwrap()
            })
            .collect()
    }

    #[test]
    fn running_extremes_equal_the_brute_force_for_every_radius() {
        let line: Vec<f32> = (0..37u32).map(|i| ((i * 7919) % 101) as f32).collect();
        let mut s = Scratch::default();
        for r in [1, 2, 3, 5, 18, 40] {
            for (pad, op) in [
                (f32::NEG_INFINITY, f32::max as fn(f32, f32) -> f32),
                (f32::INFINITY, f32::min),
            ] {
                let mut got = line.clone();
                extreme(&mut got, r, &mut s, pad, op);
                assert_eq!(got, brute(&line, r, op), "r = {r}");
            }
        }
    }

    #[test]
    fn box_fit_averages_inside_and_keeps_a_ramp_at_the_ends() {
        let mut s = Scratch::default();
        let mut ramp: Vec<f32> = (0..20).map(|i| 2.0 + 0.5 * i as f32).collect();
        let expected = ramp.clone();
        box_fit(&mut ramp, 4, &mut s);
        for (got, want) in ramp.iter().zip(&expected) {
            assert!((got - want).abs() < 1e-5, "{got} vs {want}");
        }
        let mut bump = vec![0.0, 0.0, 9.0, 0.0, 0.0];
        box_fit(&mut bump, 1, &mut s);
        assert!((bump[2] - 3.0).abs() < 1e-6 && (bump[1] - 3.0).abs() < 1e-6);
    }

    #[test]
    fn the_tables_invert_each_other_on_every_code() {
        let (decode, encode) = (decode_table(), encode_table());
        for (code, &lin) in decode.iter().enumerate() {
            let i = (lin * (ENCODE_STEPS - 1) as f32 + 0.5) as usize;
            assert_eq!(usize::from(encode[i]), code);
        }
    }

    #[test]
    fn interpolation_clamps_at_the_first_and_last_block_centres() {
        assert_eq!(lerp_index(0, 4, 3), (0, 0, 0.0));
        assert_eq!(lerp_index(11, 4, 3), (2, 2, 0.0));
        // Pixel 5 is at 5.5 / 4 − 0.5 = 0.875 block spacings from block 0's centre.
        let (i, j, w) = lerp_index(5, 4, 3);
        assert_eq!((i, j), (0, 1));
        assert!((w - 0.875).abs() < 1e-6);
    }
}
