//! Candidate quadrilaterals from four lines, and the evidence that scores them: edge support
//! along the sides, the part of the outline inside the frame, the area, and the contrast between
//! the two sides of each side.

use nalgebra::Vector2;

use super::gradient::{Gradient, median};
use crate::detect::geometry::{Line, falling_ramp, is_convex, signed_area};
use crate::imgproc::Planes;

/// A line's edge support, sampled once per working pixel along its whole length: prefix counts
/// of the samples that lie inside the image and of those with a strong aligned gradient.
#[derive(Debug, Clone)]
pub(crate) struct Coverage {
    /// Abscissa ([`Line::abscissa`]) of sample 0.
    start: f64,
    /// `covered[k]`: supported samples among the first k.
    covered: Vec<u32>,
    /// `inside[k]`: samples inside the image among the first k.
    inside: Vec<u32>,
}

/// A sample of a line counts as supported when a pixel within one pixel of it across the line
/// has gradient magnitude ≥ `threshold` (grey levels per pixel) and a gradient within the angle
/// whose cosine is `cos_tol` of the line's normal (either sign).
pub(crate) fn coverage(line: &Line, g: &Gradient, threshold: f32, cos_tol: f32) -> Coverage {
    let (w, h) = (g.width as f64, g.height as f64);
    let ts = [
        (0.0, 0.0),
        (w - 1.0, 0.0),
        (0.0, h - 1.0),
        (w - 1.0, h - 1.0),
    ]
    .map(|(x, y)| line.abscissa(&Vector2::new(x, y)));
    let lo = ts.iter().copied().fold(f64::INFINITY, f64::min).floor() - 1.0;
    let hi = ts.iter().copied().fold(f64::NEG_INFINITY, f64::max).ceil() + 1.0;
    let n = (hi - lo).max(0.0) as usize + 1;
    let mut covered = Vec::with_capacity(n + 1);
    let mut inside = Vec::with_capacity(n + 1);
    let (mut nc, mut ni) = (0u32, 0u32);
    covered.push(0);
    inside.push(0);
    let (nx, ny) = (line.n.x as f32, line.n.y as f32);
    for k in 0..n {
        let p = line.point_at(lo + k as f64);
        if pixel(p.x, p.y, g.width, g.height).is_some() {
            ni += 1;
            let supported = (-1..=1).any(|off| {
                let q = p + line.n * f64::from(off);
                pixel(q.x, q.y, g.width, g.height).is_some_and(|i| {
                    let m = g.mag[i];
                    m >= threshold && (g.gx[i] * nx + g.gy[i] * ny).abs() >= cos_tol * m
                })
            });
            if supported {
                nc += 1;
            }
        }
        covered.push(nc);
        inside.push(ni);
    }
    Coverage {
        start: lo,
        covered,
        inside,
    }
}

/// The index of the pixel nearest to (x, y), or `None` outside a `w × h` image.
#[inline]
fn pixel(x: f64, y: f64, w: usize, h: usize) -> Option<usize> {
    let (fx, fy) = (x + 0.5, y + 0.5);
    // Non-negative, so truncation is the floor.
    (fx >= 0.0 && fy >= 0.0 && fx < w as f64 && fy < h as f64)
        .then(|| fy as usize * w + fx as usize)
}

impl Coverage {
    /// Over the abscissae [ta, tb]: (supported samples / samples inside the image, samples inside
    /// / all samples, samples inside). The first two are 0 when there are no samples.
    fn support(&self, ta: f64, tb: f64) -> (f64, f64, u32) {
        let (ta, tb) = if ta <= tb { (ta, tb) } else { (tb, ta) };
        let n = self.covered.len() - 1;
        let a = ((ta - self.start).ceil().max(0.0) as usize).min(n);
        let b = (((tb - self.start).floor() + 1.0).max(0.0) as usize).min(n);
        if b <= a {
            return (0.0, 0.0, 0);
        }
        let inside = self.inside[b] - self.inside[a];
        let covered = self.covered[b] - self.covered[a];
        let support = if inside > 0 {
            f64::from(covered) / f64::from(inside)
        } else {
            0.0
        };
        (support, f64::from(inside) / (b - a) as f64, inside)
    }
}

/// Limits on the candidates (working pixels, fractions of the frame).
#[derive(Debug, Clone, Copy)]
pub(crate) struct QuadLimits {
    pub min_area_fraction: f64,
    pub max_area_fraction: f64,
}

/// Adjacent sides must meet at an angle whose sine is at least this (about 17.5°).
const MIN_CORNER_SINE: f64 = 0.3;
/// Corners may lie outside the frame by this fraction of its width or height.
const FRAME_MARGIN: f64 = 0.1;
/// At least this fraction of each side's samples must lie inside the frame.
const MIN_SIDE_IN_FRAME: f64 = 0.25;
/// Each side, at least this many samples inside the frame.
const MIN_SIDE_SAMPLES: u32 = 12;
/// A side whose support is below this cannot belong to the best candidate.
const MIN_SIDE_SUPPORT: f64 = 0.25;
/// Side supports are measured without this fraction of the side's length at each end (and at
/// least [`END_SKIP_PX`]), where the neighbouring side's edge and the rounded corner interfere.
const END_SKIP: f64 = 0.05;
const END_SKIP_PX: f64 = 2.0;

/// A convex quadrilateral from four lines (working pixels), corners clockwise on the screen;
/// side k runs from corner k to corner k + 1 on `lines[k]`.
#[derive(Debug, Clone)]
pub(crate) struct Candidate {
    pub corners: [Vector2<f64>; 4],
    pub lines: [Line; 4],
    /// Per side, the fraction of its samples inside the frame that have edge support.
    pub support: [f64; 4],
    /// The fraction of the outline's samples inside the frame.
    pub in_frame: f64,
    /// Area over the frame's area.
    pub area_fraction: f64,
}

#[cfg(test)]
impl Candidate {
    /// A rectangle with corners (x0, y0), (x1, y0), (x1, y1), (x0, y1), clockwise on the screen,
    /// fully supported, in a frame of 100 × 100 working pixels.
    pub(crate) fn rectangle(x0: f64, y0: f64, x1: f64, y1: f64) -> Candidate {
        let corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)].map(|(x, y)| Vector2::new(x, y));
        let lines = [0, 1, 2, 3]
            .map(|k| Line::through(&corners[k], &corners[(k + 1) % 4]).expect("distinct corners"));
        Candidate {
            corners,
            lines,
            support: [1.0; 4],
            in_frame: 1.0,
            area_fraction: (x1 - x0) * (y1 - y0) / 1e4,
        }
    }
}

/// A side of one outline counts as lying on a line of another when both its ends are this close
/// to it (working pixels): near-duplicate lines of one edge make outlines that share it.
const SHARED_SIDE_PX: f64 = 2.0;

impl Candidate {
    /// Whether side k of `other` lies on one of this outline's lines (within
    /// [`SHARED_SIDE_PX`] at both ends).
    pub fn carries_side_of(&self, other: &Candidate, k: usize) -> bool {
        (0..4).any(|j| self.carries_on(j, other, k))
    }

    /// Whether side k of `other` lies on this outline's line j (within [`SHARED_SIDE_PX`] at
    /// both ends).
    fn carries_on(&self, j: usize, other: &Candidate, k: usize) -> bool {
        let (a, b) = (other.corners[k % 4], other.corners[(k + 1) % 4]);
        let line = &self.lines[j];
        line.distance(&a).abs() <= SHARED_SIDE_PX && line.distance(&b).abs() <= SHARED_SIDE_PX
    }
}

/// Every convex quadrilateral of four of `lines` that passes the geometric limits, with its
/// edge support. Quadrilaterals are 4-cycles of lines in which consecutive lines meet at a
/// valid corner (an angle whose sine is at least [`MIN_CORNER_SINE`], in or near the frame);
/// the cycles are walked from their smallest line, so each is met once per direction and kept
/// once, and a path is abandoned as soon as one of its sides lacks support.
pub(crate) fn candidates(
    lines: &[Line],
    coverages: &[Coverage],
    width: usize,
    height: usize,
    limits: &QuadLimits,
) -> Vec<Candidate> {
    let n = lines.len();
    let (w, h) = (width as f64, height as f64);
    // corner[i * n + j]: where lines i and j meet, when that can be a corner.
    let mut corner: Vec<Option<Vector2<f64>>> = vec![None; n * n];
    for i in 0..n {
        for j in i + 1..n {
            let (p, q) = (&lines[i], &lines[j]);
            if p.n.perp(&q.n).abs() < MIN_CORNER_SINE {
                continue;
            }
            if let Some(x) = p.meet(q).filter(|x| in_margin(x, w, h)) {
                corner[i * n + j] = Some(x);
                corner[j * n + i] = Some(x);
            }
        }
    }
    let adjacent: Vec<Vec<usize>> = (0..n)
        .map(|i| (0..n).filter(|&j| corner[i * n + j].is_some()).collect())
        .collect();
    // The side on line `j` between its corners with lines `i` and `k`, when supported.
    let side = |i: usize, j: usize, k: usize| -> Option<(f64, f64, f64)> {
        let (a, b) = (corner[j * n + i]?, corner[j * n + k]?);
        side_support(&lines[j], &coverages[j], &a, &b)
    };
    let frame_area = w * h;
    let mut out = Vec::new();
    for a in 0..n {
        for &b in &adjacent[a] {
            if b <= a {
                continue;
            }
            for &c in &adjacent[b] {
                if c <= a || c == b || side(a, b, c).is_none() {
                    continue;
                }
                for &d in &adjacent[c] {
                    // d > b: the reverse walk a, d, c, b finds the same quadrilateral.
                    if d <= b || corner[d * n + a].is_none() {
                        continue;
                    }
                    if let Some(cand) =
                        candidate([a, b, c, d], lines, coverages, w, h, frame_area, limits)
                    {
                        out.push(cand);
                    }
                }
            }
        }
    }
    out
}

/// Whether a corner lies in the frame widened by [`FRAME_MARGIN`].
fn in_margin(x: &Vector2<f64>, w: f64, h: f64) -> bool {
    x.x >= -FRAME_MARGIN * w
        && x.x <= (1.0 + FRAME_MARGIN) * w
        && x.y >= -FRAME_MARGIN * h
        && x.y <= (1.0 + FRAME_MARGIN) * h
}

/// The support of the side of `line` from corner `a` to corner `b`, its ends left out: (support,
/// fraction in the frame, length), or `None` when the side fails [`MIN_SIDE_IN_FRAME`],
/// [`MIN_SIDE_SAMPLES`] or [`MIN_SIDE_SUPPORT`].
fn side_support(
    line: &Line,
    coverage: &Coverage,
    a: &Vector2<f64>,
    b: &Vector2<f64>,
) -> Option<(f64, f64, f64)> {
    let (ta, tb) = (line.abscissa(a), line.abscissa(b));
    let len = (tb - ta).abs();
    let skip = (END_SKIP * len).max(END_SKIP_PX);
    let (ta, tb) = if ta < tb {
        (ta + skip, tb - skip)
    } else {
        (ta - skip, tb + skip)
    };
    let (s, frac, inside) = coverage.support(ta, tb);
    (frac >= MIN_SIDE_IN_FRAME && inside >= MIN_SIDE_SAMPLES && s >= MIN_SIDE_SUPPORT)
        .then_some((s, frac, len))
}

/// The quadrilateral of the lines `order` (side k on line `order[k]`), if it passes the limits.
fn candidate(
    order: [usize; 4],
    lines: &[Line],
    coverages: &[Coverage],
    w: f64,
    h: f64,
    frame_area: f64,
    limits: &QuadLimits,
) -> Option<Candidate> {
    let l = order.map(|i| lines[i]);
    // Corner k where the lines of sides k − 1 and k meet.
    let mut corners = [Vector2::zeros(); 4];
    for k in 0..4 {
        let (p, q) = (&l[(k + 3) % 4], &l[k]);
        if p.n.perp(&q.n).abs() < MIN_CORNER_SINE {
            return None;
        }
        let x = p.meet(q)?;
        if !in_margin(&x, w, h) {
            return None;
        }
        corners[k] = x;
    }
    if !is_convex(&corners) {
        return None;
    }
    let area = signed_area(&corners);
    let area_fraction = area.abs() / frame_area;
    if area_fraction < limits.min_area_fraction || area_fraction > limits.max_area_fraction {
        return None;
    }
    let (corners, l, idx) = if area < 0.0 {
        let [c0, c1, c2, c3] = corners;
        let [l0, l1, l2, l3] = l;
        let [i0, i1, i2, i3] = order;
        ([c0, c3, c2, c1], [l3, l2, l1, l0], [i3, i2, i1, i0])
    } else {
        (corners, l, order)
    };
    let mut support = [0.0; 4];
    let (mut inside_total, mut all_total) = (0.0, 0.0);
    for k in 0..4 {
        let (s, frac, len) = side_support(
            &l[k],
            &coverages[idx[k]],
            &corners[k],
            &corners[(k + 1) % 4],
        )?;
        support[k] = s;
        inside_total += frac * len;
        all_total += len;
    }
    Some(Candidate {
        corners,
        lines: l,
        support,
        in_frame: inside_total / all_total,
        area_fraction,
    })
}

/// Contrast across the sides, from colours sampled just inside and just outside each side.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Contrast {
    /// Per side, mean inside − mean outside (grey levels per channel; unused channels 0).
    pub difference: [[f32; 3]; 4],
    /// Per side, the median over its samples of the distance between the colours just inside
    /// and just outside (Euclidean over the channels, grey levels); 0 for a side without a
    /// sample pair in the frame.
    pub sides: [f64; 4],
    /// Per side, how much it looks like a line drawn on one surface rather than the edge
    /// between two, in [0, 1]: the median over its samples of d / (d + c), for c the distance
    /// between the colours just inside and just outside and d the largest distance, over the
    /// points within [`LINE_PROBE`] working pixels across the side, from the colour there to
    /// the nearer of the two. Across a step edge, blurred or not, the colours run from one
    /// side's to the other's (about 1/3: the step's midpoint is halfway); across a line of
    /// print, a table's rule or the edge of a column of text, with the same paper either
    /// side, they dip to the ink and come back (near 1). 0 for a side without a sample pair.
    pub lineness: [f64; 4],
}

impl Contrast {
    /// The contrast factor of the confidence, in [0, 1]: the geometric mean over the sides of
    /// min(1, c / `full`) for each side's contrast c. The median over a side's samples keeps a
    /// side robust to a corner under an object, a scrap against part of it or a glare spot; an
    /// outline that runs along a desk's texture for most of a side loses there. The mean over
    /// the sides, not the weakest side alone, lets a page with one side faint against a scrap of
    /// the same paper outscore a part of it cut off by a line of print, a rule or a pen — the
    /// edge support of that faint side already counts against it. Each side's term is
    /// multiplied by its [`line_factor`]: the contrast across a line of print is the ink's,
    /// not an edge's.
    pub fn term(&self, full: f64) -> f64 {
        self.sides
            .iter()
            .zip(&self.lineness)
            .map(|(&c, &l)| (c / full).clamp(0.0, 1.0) * line_factor(l))
            .product::<f64>()
            .powf(0.25)
    }
}

/// The line-ness ([`Contrast::lineness`]) up to which a side counts as an edge, and the one at
/// which its factor would reach 0; the factor falls linearly between them but stays at least
/// [`MIN_LINE_FACTOR`] (a page's side on a white desk can show as a thin shadow line; the
/// measurements behind them are in bench/scan/TUNING.md).
const EDGE_LINENESS: f64 = 0.5;
const LINE_LINENESS: f64 = 0.9;
const MIN_LINE_FACTOR: f64 = 0.1;
/// The line-ness probes the colours at these offsets across a side (working pixels): a line
/// of print a few working pixels wide, even with the coarse side a pixel or two off it.
const LINE_PROBE: [f64; 5] = [-2.0, -1.0, 0.0, 1.0, 2.0];

/// The factor by which a side of line-ness `l` ([`Contrast::lineness`]) keeps its contrast:
/// 1 up to [`EDGE_LINENESS`], falling linearly towards 0 at [`LINE_LINENESS`], at least
/// [`MIN_LINE_FACTOR`].
fn line_factor(l: f64) -> f64 {
    falling_ramp(l, EDGE_LINENESS, LINE_LINENESS).max(MIN_LINE_FACTOR)
}

/// Samples per side for the contrast, and their distance from the side (working pixels).
const CONTRAST_SAMPLES: usize = 16;
const CONTRAST_OFFSET: f64 = 3.0;

/// The colour pairs [`CONTRAST_OFFSET`] working pixels either side of the segment a → b (`n`
/// a unit normal, pointing to the first of each pair), at [`CONTRAST_SAMPLES`] points over its
/// middle 80 %, each with its point on the segment; pairs with a sample outside the frame are
/// left out.
fn pairs_across<'a>(
    planes: &'a Planes,
    a: Vector2<f64>,
    b: Vector2<f64>,
    n: Vector2<f64>,
) -> impl Iterator<Item = (Vector2<f64>, [f32; 3], [f32; 3])> + 'a {
    (0..CONTRAST_SAMPLES).filter_map(move |j| {
        let t = 0.1 + 0.8 * j as f64 / (CONTRAST_SAMPLES - 1) as f64;
        let p = a + (b - a) * t;
        Some((
            p,
            bilinear(planes, p + n * CONTRAST_OFFSET)?,
            bilinear(planes, p - n * CONTRAST_OFFSET)?,
        ))
    })
}

/// The largest distance, over the points [`LINE_PROBE`] across `p` along `n`, from the colour
/// there to the nearer of `inside` and `outside` ([`Contrast::lineness`]).
fn dip_across(
    planes: &Planes,
    p: Vector2<f64>,
    n: Vector2<f64>,
    inside: &[f32; 3],
    outside: &[f32; 3],
) -> f32 {
    LINE_PROBE
        .iter()
        .filter_map(|&o| bilinear(planes, p + n * o))
        .map(|m| colour_distance(&m, inside).min(colour_distance(&m, outside)))
        .fold(0.0, f32::max)
}

/// The Euclidean distance between two colours.
fn colour_distance(u: &[f32; 3], v: &[f32; 3]) -> f32 {
    u.iter()
        .zip(v)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f32>()
        .sqrt()
}

/// The contrast of a candidate's sides on the (unblurred) working planes.
pub(crate) fn contrast(c: &Candidate, planes: &Planes) -> Contrast {
    let centroid = c.corners.iter().sum::<Vector2<f64>>() / 4.0;
    let mut difference = [[0f32; 3]; 4];
    let mut sides = [0f64; 4];
    let mut lineness = [0f64; 4];
    let mut distances: Vec<f32> = Vec::with_capacity(CONTRAST_SAMPLES);
    let mut ratios: Vec<f32> = Vec::with_capacity(CONTRAST_SAMPLES);
    for k in 0..4 {
        let (a, b) = (c.corners[k], c.corners[(k + 1) % 4]);
        let mut normal = c.lines[k].n;
        if normal.dot(&(centroid - a)) < 0.0 {
            normal = -normal;
        }
        let mut sum = [0f32; 3];
        distances.clear();
        ratios.clear();
        for (p, vi, vo) in pairs_across(planes, a, b, normal) {
            sum.iter_mut()
                .zip(vi.iter().zip(&vo))
                .for_each(|(s, (i, o))| *s += i - o);
            let step = colour_distance(&vi, &vo);
            let dip = dip_across(planes, p, normal, &vi, &vo);
            distances.push(step);
            ratios.push(if dip + step > 0.0 {
                dip / (dip + step)
            } else {
                0.0
            });
        }
        if !distances.is_empty() {
            let count = distances.len() as f32;
            difference[k] = sum.map(|s| s / count);
        }
        sides[k] = f64::from(median(&mut distances));
        lineness[k] = f64::from(median(&mut ratios));
    }
    Contrast {
        difference,
        sides,
        lineness,
    }
}

/// An extension (below) counts when it is at least this fraction of the holder's side, and
/// is measured when at least this many of its sample pairs are in the frame.
const MIN_EXTENSION: f64 = 0.05;
const MIN_EXTENSION_PAIRS: usize = 4;

/// How much the parts of `holder`'s sides that run beyond `held` (an outline it holds) look
/// like the holder's own edge: the contrast (as in [`Contrast::sides`]) of the strongest of
/// those *extensions* — a holder's side beyond the end of a side of `held` that lies on its
/// line — over the weakest contrast among the holder's sides that carry none of `held`'s
/// (`holder_contrast`, the holder's [`contrast`]). A card's sides run on past its band with
/// the body against the desk, as its far side does; the sides of a page continued across a
/// strip of desk to a scrap's edge have desk on both sides there. `None` when there is no
/// extension to measure (out of frame, or too short).
pub(crate) fn extension_likeness(
    holder: &Candidate,
    holder_contrast: &Contrast,
    held: &Candidate,
    planes: &Planes,
) -> Option<f64> {
    let mut own_edge = f64::INFINITY;
    let mut strongest: Option<f64> = None;
    let mut distances: Vec<f32> = Vec::with_capacity(CONTRAST_SAMPLES);
    for j in 0..4 {
        let (a, b) = (holder.corners[j], holder.corners[(j + 1) % 4]);
        let mut carried = (0..4).filter(|&k| holder.carries_on(j, held, k)).peekable();
        if carried.peek().is_none() {
            own_edge = own_edge.min(holder_contrast.sides[j]);
            continue;
        }
        let along = |p: Vector2<f64>| (p - a).dot(&(b - a)) / (b - a).norm_squared();
        for k in carried {
            let (t0, t1) = {
                let (u, v) = (along(held.corners[k]), along(held.corners[(k + 1) % 4]));
                (u.min(v), u.max(v))
            };
            for (lo, hi) in [(0.0, t0), (t1, 1.0)] {
                if hi - lo < MIN_EXTENSION {
                    continue;
                }
                let (p, q) = (a + (b - a) * lo, a + (b - a) * hi);
                distances.clear();
                distances.extend(
                    pairs_across(planes, p, q, holder.lines[j].n)
                        .map(|(_, u, v)| colour_distance(&u, &v)),
                );
                if distances.len() >= MIN_EXTENSION_PAIRS {
                    let c = f64::from(median(&mut distances));
                    strongest = Some(strongest.map_or(c, |s| s.max(c)));
                }
            }
        }
    }
    // A holder all of whose sides carry the held outline's has no edge of its own to compare.
    strongest.map(|e| {
        if own_edge.is_finite() {
            e / own_edge
        } else {
            0.0
        }
    })
}

/// The strip by which a holder extends the outline it holds is sampled on this grid over the
/// holder (in its corners' bilinear parameters), at points at least [`STRIP_MARGIN`] working
/// pixels from both outlines.
const STRIP_GRID: usize = 14;
const STRIP_MARGIN: f64 = 2.0;
/// The desk round the held outline is sampled at every working pixel from this near to this
/// far outside its sides (a band across a few periods of a grain or a weave that runs along
/// the side).
const DESK_NEAR: usize = 3;
const DESK_FAR: usize = 10;
/// Both the strip and the desk need at least this many samples in the frame.
const MIN_STRIP_SAMPLES: usize = 8;

/// How unlike the desk is the strip by which `holder` extends `held` (an outline it holds,
/// sharing some of its lines): the distance (grey levels, Euclidean over the channels) between
/// the channel-wise interquartile mean colour of the strip — the part of `holder` outside
/// `held` — and that of the desk just outside `held` along its sides that lie on `holder`'s
/// lines. Robust means of areas (a pencil across the strip does not count; the two colours
/// of a grain or a weave average out), so a strip of wood grain or checkered cloth, however strong the edge that bounds
/// it, measures near 0 against the same desk beside the page, while the rest of a card round
/// its coloured band, or the band beside the rest, measures its difference from the desk; the
/// desk is taken where `held` borders it for sure, not beyond the holder, which among clutter
/// may be another object. `None` without [`MIN_STRIP_SAMPLES`] samples of each in the frame.
pub(crate) fn strip_difference(
    holder: &Candidate,
    held: &Candidate,
    planes: &Planes,
) -> Option<f64> {
    let mut strip: [Vec<f32>; 3] = std::array::from_fn(|_| Vec::new());
    for p in grid_over(&holder.corners) {
        if depth(&holder.corners, &p) < STRIP_MARGIN || depth(&held.corners, &p) > -STRIP_MARGIN {
            continue;
        }
        if let Some(colour) = bilinear(planes, p) {
            strip.iter_mut().zip(colour).for_each(|(s, v)| s.push(v));
        }
    }
    let centroid = held.corners.iter().sum::<Vector2<f64>>() / 4.0;
    let mut desk: [Vec<f32>; 3] = std::array::from_fn(|_| Vec::new());
    for k in 0..4 {
        if !holder.carries_side_of(held, k) {
            continue;
        }
        let (a, b) = (held.corners[k], held.corners[(k + 1) % 4]);
        let mut normal = held.lines[k].n;
        if normal.dot(&(centroid - a)) < 0.0 {
            normal = -normal;
        }
        for j in 0..CONTRAST_SAMPLES {
            let t = 0.1 + 0.8 * j as f64 / (CONTRAST_SAMPLES - 1) as f64;
            for offset in DESK_NEAR..=DESK_FAR {
                if let Some(colour) = bilinear(planes, a + (b - a) * t - normal * offset as f64) {
                    desk.iter_mut().zip(colour).for_each(|(s, v)| s.push(v));
                }
            }
        }
    }
    if strip[0].len() < MIN_STRIP_SAMPLES || desk[0].len() < MIN_STRIP_SAMPLES {
        return None;
    }
    let d2: f32 = strip
        .iter_mut()
        .zip(desk.iter_mut())
        .map(|(s, d)| interquartile_mean(s) - interquartile_mean(d))
        .map(|v| v * v)
        .sum();
    Some(f64::from(d2.sqrt()))
}

/// The [`STRIP_GRID`] × [`STRIP_GRID`] points of an outline at the centres of a regular grid of
/// its corners' bilinear parameters.
fn grid_over(corners: &[Vector2<f64>; 4]) -> impl Iterator<Item = Vector2<f64>> + '_ {
    let [a, b, c, d] = *corners;
    (0..STRIP_GRID * STRIP_GRID).map(move |k| {
        let u = ((k / STRIP_GRID) as f64 + 0.5) / STRIP_GRID as f64;
        let v = ((k % STRIP_GRID) as f64 + 0.5) / STRIP_GRID as f64;
        a * ((1.0 - u) * (1.0 - v)) + b * (u * (1.0 - v)) + c * (u * v) + d * ((1.0 - u) * v)
    })
}

/// The channel-wise median colour of an outline's interior, over the points of
/// [`grid_over`] at least [`STRIP_MARGIN`] inside it: the paper, through print, a photo on the
/// page or a glare spot of less than half its area. `None` without [`MIN_STRIP_SAMPLES`]
/// samples in the frame.
pub(crate) fn interior_colour(c: &Candidate, planes: &Planes) -> Option<[f32; 3]> {
    let mut interior: [Vec<f32>; 3] = std::array::from_fn(|_| Vec::new());
    for p in grid_over(&c.corners) {
        if depth(&c.corners, &p) < STRIP_MARGIN {
            continue;
        }
        if let Some(colour) = bilinear(planes, p) {
            interior.iter_mut().zip(colour).for_each(|(s, v)| s.push(v));
        }
    }
    (interior[0].len() >= MIN_STRIP_SAMPLES).then(|| interior.each_mut().map(|v| median(v)))
}

/// How deep p lies inside the convex outline (corners clockwise on the screen): the smallest
/// signed distance to its sides' lines, negative outside (working pixels).
fn depth(corners: &[Vector2<f64>; 4], p: &Vector2<f64>) -> f64 {
    (0..4)
        .map(|k| {
            let (a, b) = (corners[k], corners[(k + 1) % 4]);
            let d = b - a;
            d.perp(&(p - a)) / d.norm()
        })
        .fold(f64::INFINITY, f64::min)
}

/// The mean of the middle half of the values (reordered); 0 for none.
fn interquartile_mean(v: &mut [f32]) -> f32 {
    v.sort_by(f32::total_cmp);
    let (lo, hi) = (v.len() / 4, v.len() - v.len() / 4);
    let middle = v.get(lo..hi).unwrap_or(&[]);
    if middle.is_empty() {
        0.0
    } else {
        middle.iter().sum::<f32>() / middle.len() as f32
    }
}

/// Bilinear sample of every plane at p; `None` outside [0, w − 1] × [0, h − 1].
fn bilinear(planes: &Planes, p: Vector2<f64>) -> Option<[f32; 3]> {
    let (w, h) = (planes.width, planes.height);
    if !(p.x >= 0.0 && p.y >= 0.0 && p.x <= (w - 1) as f64 && p.y <= (h - 1) as f64) {
        return None;
    }
    let x0 = (p.x as usize).min(w.saturating_sub(2));
    let y0 = (p.y as usize).min(h.saturating_sub(2));
    let (fx, fy) = ((p.x - x0 as f64) as f32, (p.y - y0 as f64) as f32);
    let (x1, y1) = ((x0 + 1).min(w - 1), (y0 + 1).min(h - 1));
    let mut out = [0f32; 3];
    for (o, plane) in out.iter_mut().zip(&planes.planes) {
        let v00 = plane[y0 * w + x0];
        let v01 = plane[y0 * w + x1];
        let v10 = plane[y1 * w + x0];
        let v11 = plane[y1 * w + x1];
        let top = v00 + (v01 - v00) * fx;
        let bottom = v10 + (v11 - v10) * fx;
        *o = top + (bottom - top) * fy;
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 100 × 100 RGB desk of vertical stripes (3 px dark, 3 px light) with a light card on
    /// [30, 70]², its top 10 rows a red band.
    fn card_on_stripes() -> Planes {
        let colour = |x: usize, y: usize| -> [f32; 3] {
            if (30..=70).contains(&x) && (30..=70).contains(&y) {
                if y < 40 {
                    [200.0, 30.0, 40.0]
                } else {
                    [225.0, 223.0, 220.0]
                }
            } else if x % 6 < 3 {
                [40.0, 40.0, 40.0]
            } else {
                [180.0, 170.0, 150.0]
            }
        };
        let planes = (0..3)
            .map(|ch| {
                (0..100 * 100)
                    .map(|i| colour(i % 100, i / 100)[ch])
                    .collect()
            })
            .collect();
        Planes {
            width: 100,
            height: 100,
            planes,
        }
    }

    #[test]
    fn a_card_differs_from_the_desk_beyond_its_band() {
        let planes = card_on_stripes();
        let (band, card) = (
            Candidate::rectangle(30.0, 30.0, 70.0, 40.0),
            Candidate::rectangle(30.0, 30.0, 70.0, 70.0),
        );
        // The strip below the band is the card's light rest, the desk beyond it striped.
        let d = strip_difference(&card, &band, &planes).expect("the card's new side is in view");
        assert!(d > 50.0, "strip difference {d}");
    }

    #[test]
    fn an_outline_extended_into_the_desk_measures_the_strip_like_the_desk() {
        let planes = card_on_stripes();
        let (card, extended) = (
            Candidate::rectangle(30.0, 30.0, 70.0, 70.0),
            Candidate::rectangle(30.0, 30.0, 70.0, 85.0),
        );
        // The strip is desk, as is what lies beside the card. Stripes 3 px wide along two of
        // the card's sides are the worst case (a few columns of one colour more than of the
        // other in a sample): the difference stays well below the 40 at which a holder wins.
        let d = strip_difference(&extended, &card, &planes).expect("the new side is in view");
        assert!(d < 30.0, "strip difference {d}");
        // Nothing new: the same outline has no strip.
        assert_eq!(strip_difference(&card, &card, &planes), None);
    }

    #[test]
    fn support_counts_only_samples_inside_the_frame() {
        let cov = Coverage {
            start: -2.0,
            // samples at t = −2, −1, 0, 1, 2, 3: inside from t = 0, supported at t = 1 and 2
            covered: vec![0, 0, 0, 0, 1, 2, 2],
            inside: vec![0, 0, 0, 1, 2, 3, 4],
        };
        let (s, frac, inside) = cov.support(-2.0, 3.0);
        assert_eq!(inside, 4);
        assert!((s - 0.5).abs() < 1e-12 && (frac - 4.0 / 6.0).abs() < 1e-12);
        let (s, frac, _) = cov.support(2.5, 0.5);
        assert_eq!((s, frac), (1.0, 1.0));
        assert_eq!(cov.support(10.0, 20.0), (0.0, 0.0, 0));
    }
}
