//! Straight lines through edge points: a Hough transform in (θ, ρ) in which each point votes
//! only near its own normal direction (O'Gorman & Clowes, "Finding picture edges through
//! collinearity of feature points", IEEE Trans. Computers C-25(4), 1976), then a total
//! least-squares refit of each peak to the points near it.

use nalgebra::Vector2;

use super::edges::EdgePoint;
use super::gradient::median;
use crate::detect::geometry::Line;

/// Angular resolution of the accumulator: bins over [0, π) (1°; the refit does the rest).
const THETA_BINS: usize = 180;
/// Each point votes in the bins within this many of its own normal angle (±4°: wide enough for
/// the gradient directions along an aliased staircase edge).
const VOTE_SPREAD: isize = 4;
/// Refit: points within this distance of the line (working pixels)…
const FIT_DISTANCE: f64 = 1.5;
/// …whose normal is within this angle of the line's (cos 10°).
const FIT_COS: f64 = 0.984_807_7;
/// Two lines are one when their normals are within 2° and they are within this distance of
/// each other everywhere over the image (working pixels).
const SAME_LINE_DISTANCE: f64 = 3.0;
const SAME_LINE_COS: f64 = 0.999_391;

/// A line found in the working image, with the edge points that support it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FoundLine {
    /// The line in working-image pixels.
    pub line: Line,
    /// The number of edge points within [`FIT_DISTANCE`] and aligned with it.
    pub support: usize,
    /// The sum of the votes (weight × capped gradient magnitude, see [`find_lines`]) of the
    /// longest run of those points: consecutive along the line with gaps of at most [`MAX_GAP`],
    /// or [`MAX_CROSSING_GAP`] beside a much stronger edge across the line (grey levels per
    /// pixel). Long straight edges have long runs; a Hough line through a desk's texture
    /// gathers many short pieces.
    pub run: f32,
    /// The ends of that run: the feet on the line of its first and last points (pixels).
    pub ends: [Vector2<f64>; 2],
}

/// Orientation sectors of the accumulator (10° each), each refitting at most its share of the
/// peaks.
const SECTORS: usize = 18;
/// At most this many of the first `max_lines` lines returned lie within 10° (cos 10° =
/// [`SIMILAR_COS`]) of one another's orientation; lines beyond them ([`MAX_END_TO_END`]) must not
/// be [`similar`] to this many: side by side over at least [`SIMILAR_OVERLAP`] of the shorter
/// one's run ([`FoundLine::run`]).
const MAX_SIMILAR: usize = 8;
const SIMILAR_COS: f64 = 0.984_807_7;
const SIMILAR_OVERLAP: f64 = 0.5;
/// At most this many lines beyond `max_lines`: those turned away by the orientation bound
/// alone although they lie end to end with the lines of their orientation (see [`similar`]).
/// They are taken by run from every orientation, and a desk's grain, broken into pieces end to
/// end, offers many (bench/scan/TUNING.md).
const MAX_END_TO_END: usize = 8;

/// The largest gap between consecutive points of a run (working pixels).
const MAX_GAP: f64 = 3.0;
/// The largest gap next to a point of an edge across the line (working pixels), and how much
/// stronger than the line's own points (their median magnitude) that edge must be. A strong
/// edge across a faint side — a dash of a scrap under a white page's side, the end of a ruled
/// line — leaves no point of the side within a couple of pixels of it: its gradient dominates
/// there, and the side's is no maximum. The side's run then breaks at every dash. Text rows
/// are as strong as the strokes across them, and do not bridge their gaps (bench/scan/TUNING.md).
const MAX_CROSSING_GAP: f64 = 6.0;
/// See [`MAX_CROSSING_GAP`].
const CROSSING_RATIO: f32 = 4.0;

/// At most this many accumulator peaks per line asked for are refitted.
const PEAKS_PER_LINE: usize = 8;
/// Peaks are refitted until this many distinct lines per line asked for are found; the longest
/// runs among them are kept.
const FITTED_PER_LINE: usize = 2;

/// Up to `max_lines` distinct lines through the edge points of a `width × height` image, each
/// supported by at least `min_votes` points, strongest (by the votes summed over their longest
/// run, [`FoundLine::run`]) first, then up to [`MAX_END_TO_END`] more that lie end to end with
/// lines of their orientation. A point's vote is its weight ([`EdgePoint::weight`]: less for
/// a point with edges on both sides, as along a line of text) times its gradient magnitude
/// capped at `cap` (so a faint but long side outweighs short strong print, and the edges of
/// the many lines of text parallel to a side do not crowd it out of its orientation's peaks);
/// accumulator cells below `min_strength` are not peaks.
pub(crate) fn find_lines(
    points: &[EdgePoint],
    width: usize,
    height: usize,
    min_votes: f32,
    min_strength: f32,
    max_lines: usize,
    cap: f32,
) -> Vec<FoundLine> {
    let cx = (width as f64 - 1.0) / 2.0;
    let cy = (height as f64 - 1.0) / 2.0;
    let radius = ((width * width + height * height) as f64).sqrt() / 2.0 + 2.0;
    let r = radius.ceil() as usize;
    let nrho = 2 * r + 1;
    let dtheta = std::f64::consts::PI / THETA_BINS as f64;
    let table: Vec<(f32, f32)> = (0..THETA_BINS)
        .map(|t| {
            let a = t as f64 * dtheta;
            (a.cos() as f32, a.sin() as f32)
        })
        .collect();
    let mut acc = vec![0f32; THETA_BINS * nrho];
    for p in points {
        let (x, y) = (p.x - cx as f32, p.y - cy as f32);
        // The normal's angle folded into [0, π).
        let mut a = p.ny.atan2(p.nx);
        if a < 0.0 {
            a += std::f32::consts::PI;
        }
        // a ≥ 0, so truncation after adding ½ rounds (without a libm call).
        let centre = (a / dtheta as f32 + 0.5) as isize;
        let vote = p.weight * p.mag.min(cap);
        for dt in -VOTE_SPREAD..=VOTE_SPREAD {
            let t = (centre + dt).rem_euclid(THETA_BINS as isize) as usize;
            let (c, s) = table[t];
            // ρ + r > 0 for points in the image: truncation is the floor.
            let rho = x * c + y * s + r as f32;
            let i0 = rho as usize;
            let frac = rho - i0 as f32;
            if i0 + 1 < nrho {
                acc[t * nrho + i0] += (1.0 - frac) * vote;
                acc[t * nrho + i0 + 1] += frac * vote;
            }
        }
    }
    // Local maxima over ±2 bins in θ (wrapping to −ρ across θ = π) and ±2 in ρ.
    let mut peaks: Vec<(f32, usize, usize)> = Vec::new();
    for t in 0..THETA_BINS {
        for i in 2..nrho - 2 {
            let v = acc[t * nrho + i];
            if v < min_strength {
                continue;
            }
            let mut is_max = true;
            'nb: for dt in -2isize..=2 {
                let tt = t as isize + dt;
                let (tt, mirror) = if tt < 0 {
                    (tt + THETA_BINS as isize, true)
                } else if tt >= THETA_BINS as isize {
                    (tt - THETA_BINS as isize, true)
                } else {
                    (tt, false)
                };
                let ii = if mirror { nrho - 1 - i } else { i };
                for di in -2isize..=2 {
                    if dt == 0 && di == 0 {
                        continue;
                    }
                    let j = (ii as isize + di) as usize;
                    let u = acc[tt as usize * nrho + j];
                    // Ties go to the earlier cell, so a flat top yields one peak.
                    if u > v || (u == v && (dt, di) < (0, 0)) {
                        is_max = false;
                        break 'nb;
                    }
                }
            }
            if is_max {
                peaks.push((v, t, i));
            }
        }
    }
    peaks.sort_by(|a, b| b.0.total_cmp(&a.0));
    // The strongest peaks of each orientation sector: a desk's texture (wood grain, a weave)
    // fills its own orientations with peaks and must not crowd out the page's other sides.
    let quota = PEAKS_PER_LINE * max_lines / SECTORS;
    let mut per_sector = [0usize; SECTORS];
    peaks.retain(|&(_, t, _)| {
        let s = t * SECTORS / THETA_BINS;
        per_sector[s] += 1;
        per_sector[s] <= quota
    });
    let mut at = vec![u32::MAX; width * height];
    for (k, p) in points.iter().enumerate() {
        // Edge points sit on pixel centres of the image.
        at[p.y as usize * width + p.x as usize] = k as u32;
    }
    let index = PointIndex {
        points,
        at: &at,
        width,
        height,
    };
    let centre = Vector2::new(cx, cy);
    let mut lines: Vec<FoundLine> = Vec::new();
    let mut near = Vec::new();
    let mut scratch = RunScratch::default();
    for &(_, t, i) in &peaks {
        if lines.len() >= FITTED_PER_LINE * max_lines {
            break;
        }
        let theta = t as f64 * dtheta;
        let rho = i as f64 - r as f64;
        let n = Vector2::new(theta.cos(), theta.sin());
        // Back to image coordinates: n · (p − centre) = ρ.
        let coarse = Line {
            n,
            c: rho + n.dot(&centre),
        };
        let Some(mut found) = refit(&index, &coarse, &mut near) else {
            continue;
        };
        (found.run, found.ends) = longest_run(&index, &found.line, &near, cap, &mut scratch);
        if (found.support as f32) < min_votes {
            continue;
        }
        if lines
            .iter()
            .any(|l| same_line(&l.line, &found.line, &centre, radius))
        {
            continue;
        }
        lines.push(found);
    }
    lines.sort_by(|a, b| b.run.total_cmp(&a.run));
    // At most MAX_SIMILAR lines within 10° of any orientation, longest runs first; and up to
    // MAX_END_TO_END more that this bound alone turned away, when they do not lie side by side
    // with MAX_SIMILAR of those kept.
    let mut kept: Vec<FoundLine> = Vec::with_capacity(max_lines + MAX_END_TO_END);
    let mut end_to_end: Vec<FoundLine> = Vec::new();
    for l in lines {
        if kept.len() == max_lines {
            break;
        }
        let oriented = |k: &&FoundLine| k.line.n.dot(&l.line.n).abs() >= SIMILAR_COS;
        if kept.iter().filter(oriented).count() < MAX_SIMILAR {
            kept.push(l);
        } else if end_to_end.len() < MAX_END_TO_END
            && kept.iter().filter(|k| similar(k, &l)).count() < MAX_SIMILAR
        {
            end_to_end.push(l);
        }
    }
    kept.extend(end_to_end);
    kept
}

/// Scratch space of [`longest_run`].
#[derive(Default)]
struct RunScratch {
    /// Per point, its abscissa along the line, its vote, and whether it is a crossing point.
    along: Vec<(f64, f32, bool)>,
    crossing: Vec<usize>,
    magnitudes: Vec<f32>,
}

/// [`FoundLine::run`] and [`FoundLine::ends`] of the points `near` of `line`. Edge points on
/// the line but across it, at least [`CROSSING_RATIO`] times as strong as the median of the
/// line's own, bridge gaps of up to [`MAX_CROSSING_GAP`] with no vote of their own.
fn longest_run(
    index: &PointIndex<'_>,
    line: &Line,
    near: &[usize],
    cap: f32,
    s: &mut RunScratch,
) -> (f32, [Vector2<f64>; 2]) {
    let foot = |k: usize| {
        let p = &index.points[k];
        line.abscissa(&Vector2::new(f64::from(p.x), f64::from(p.y)))
    };
    s.along.clear();
    s.along.extend(near.iter().map(|&k| {
        let p = &index.points[k];
        (foot(k), p.weight * p.mag.min(cap), false)
    }));
    s.magnitudes.clear();
    s.magnitudes
        .extend(near.iter().map(|&k| index.points[k].mag));
    if !s.magnitudes.is_empty() {
        let typical = median(&mut s.magnitudes);
        index.walk(line, false, &mut s.crossing);
        s.along.extend(
            s.crossing
                .iter()
                .filter(|&&k| index.points[k].mag >= CROSSING_RATIO * typical)
                .map(|&k| (foot(k), 0.0, true)),
        );
    }
    s.along.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (mut best, mut current) = (0f32, 0f32);
    let (mut start, mut span) = (0.0, (0.0, 0.0));
    let (mut last, mut last_crossing) = (f64::NEG_INFINITY, false);
    for &(t, vote, crossing) in &s.along {
        let gap = if crossing || last_crossing {
            MAX_CROSSING_GAP
        } else {
            MAX_GAP
        };
        if t - last > gap {
            current = 0.0;
        }
        // A run starts at a point of the line's own, not at a crossing one.
        if current == 0.0 {
            start = t;
        }
        current += vote;
        (last, last_crossing) = (t, crossing);
        if current > best {
            best = current;
            span = (start, t);
        }
    }
    (best, [line.point_at(span.0), line.point_at(span.1)])
}

/// Whether two lines lie side by side: normals within 10° ([`SIMILAR_COS`]) and runs
/// overlapping over at least [`SIMILAR_OVERLAP`] of the shorter one's length. Parallel lines
/// that lie end to end (a receipt's short side beyond the ruled lines of a notebook under it, the
/// sides of two pages in a row) do not.
fn similar(a: &FoundLine, b: &FoundLine) -> bool {
    if a.line.n.dot(&b.line.n).abs() < SIMILAR_COS {
        return false;
    }
    let interval = |ends: &[Vector2<f64>; 2]| {
        let (s, t) = (a.line.abscissa(&ends[0]), a.line.abscissa(&ends[1]));
        (s.min(t), s.max(t))
    };
    let (a0, a1) = interval(&a.ends);
    let (b0, b1) = interval(&b.ends);
    let overlap = a1.min(b1) - a0.max(b0);
    overlap >= SIMILAR_OVERLAP * (a1 - a0).min(b1 - b0)
}

/// Edge points and, per pixel, the index of the point on it (`u32::MAX` for none).
struct PointIndex<'a> {
    points: &'a [EdgePoint],
    at: &'a [u32],
    width: usize,
    height: usize,
}

impl PointIndex<'_> {
    /// The points within [`FIT_DISTANCE`] of `line` whose normal is within the angle of
    /// [`FIT_COS`] of the line's.
    fn near(&self, line: &Line, out: &mut Vec<usize>) {
        self.walk(line, true, out);
    }

    /// The points within [`FIT_DISTANCE`] of `line` whose normal is (`aligned`) or is not
    /// within the angle of [`FIT_COS`] of the line's, found by walking the pixels of the band
    /// column by column (a line nearer horizontal) or row by row: each pixel is visited once.
    fn walk(&self, line: &Line, aligned: bool, out: &mut Vec<usize>) {
        out.clear();
        let (nx, ny) = (line.n.x, line.n.y);
        let horizontal = ny.abs() >= nx.abs();
        let (along, across, a, b) = if horizontal {
            (self.width, self.height, nx, ny)
        } else {
            (self.height, self.width, ny, nx)
        };
        // Pixels (u, v) with u along the walk: the line is a·u + b·v = c, |b| ≥ 1/√2.
        let half = FIT_DISTANCE / b.abs();
        let top = across as f64 - 1.0;
        for u in 0..along {
            let v = (line.c - a * u as f64) / b;
            let (lo, hi) = ((v - half).max(0.0), (v + half).min(top));
            if !(hi >= 0.0 && lo <= top) {
                continue;
            }
            // Non-negative, so truncation is the floor; the distance test below trims the
            // range's ends.
            for v in lo as usize..=hi as usize {
                let pixel = if horizontal {
                    v * self.width + u
                } else {
                    u * self.width + v
                };
                let k = self.at[pixel];
                if k == u32::MAX {
                    continue;
                }
                let p = &self.points[k as usize];
                let q = Vector2::new(f64::from(p.x), f64::from(p.y));
                let cos = nx * f64::from(p.nx) + ny * f64::from(p.ny);
                if line.distance(&q).abs() <= FIT_DISTANCE && (cos.abs() >= FIT_COS) == aligned {
                    out.push(k as usize);
                }
            }
        }
    }
}

/// Two refits of `line` to the aligned edge points near it.
fn refit(index: &PointIndex<'_>, line: &Line, near: &mut Vec<usize>) -> Option<FoundLine> {
    let mut line = *line;
    let mut pts = Vec::new();
    let mut found = None;
    for _ in 0..2 {
        index.near(&line, near);
        pts.clear();
        pts.extend(near.iter().map(|&k| {
            let p = &index.points[k];
            Vector2::new(f64::from(p.x), f64::from(p.y))
        }));
        let fit = Line::fit(&pts, &vec![1.0; pts.len()])?;
        line = if fit.n.dot(&line.n) < 0.0 {
            fit.flipped()
        } else {
            fit
        };
        found = Some(FoundLine {
            line,
            support: near.len(),
            run: 0.0,
            ends: [Vector2::zeros(); 2],
        });
    }
    found
}

/// Whether two lines are nearly parallel and within [`SAME_LINE_DISTANCE`] of each other over
/// the disc of radius `radius` about `centre` that holds the image.
fn same_line(a: &Line, b: &Line, centre: &Vector2<f64>, radius: f64) -> bool {
    let b = if a.n.dot(&b.n) < 0.0 { b.flipped() } else { *b };
    if a.n.dot(&b.n) < SAME_LINE_COS {
        return false;
    }
    // Distance of b's points from a at the two ends of b's chord through the disc.
    let foot = b.point_at(b.abscissa(centre));
    let d = b.direction();
    [foot + d * radius, foot - d * radius]
        .iter()
        .all(|p| a.distance(p).abs() <= SAME_LINE_DISTANCE)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn segment(from: (f32, f32), to: (f32, f32), n: usize) -> Vec<EdgePoint> {
        let (dx, dy) = (to.0 - from.0, to.1 - from.1);
        let len = (dx * dx + dy * dy).sqrt();
        (0..n)
            .map(|k| {
                let t = k as f32 / (n - 1) as f32;
                EdgePoint {
                    x: (from.0 + t * dx).round(),
                    y: (from.1 + t * dy).round(),
                    nx: -dy / len,
                    ny: dx / len,
                    mag: 10.0,
                    weight: 1.0,
                }
            })
            .collect()
    }

    #[test]
    fn a_faint_line_holds_together_across_strong_edges_that_cross_it() {
        // A faint horizontal side (magnitude 1) with no points for 3 px either side of five
        // dashes across it (vertical edges): strong dashes (magnitude 20) bridge the gaps, weak
        // ones (2, under 4 times the side's) do not, and the run is one piece between dashes.
        let run_with_dashes = |dash: f32| {
            let dashes = [50.0f32, 90.0, 130.0, 170.0, 210.0];
            let mut pts: Vec<EdgePoint> = segment((10.0, 60.0), (250.0, 60.0), 241)
                .into_iter()
                .filter(|p| dashes.iter().all(|d| (p.x - d).abs() > 3.0))
                .map(|p| EdgePoint { mag: 1.0, ..p })
                .collect();
            for &d in &dashes {
                pts.extend(
                    segment((d, 55.0), (d, 65.0), 11)
                        .into_iter()
                        .map(|p| EdgePoint { mag: dash, ..p }),
                );
            }
            let lines = find_lines(&pts, 260, 120, 15.0, 20.0, 10, f32::INFINITY);
            let side = lines
                .iter()
                .find(|l| {
                    l.line.n.y.abs() > 0.99 && l.line.distance(&Vector2::new(0.0, 60.0)).abs() < 1.0
                })
                .expect("the faint side is found");
            let ends = side.ends.map(|e| e.x);
            (side.run, ends[0].min(ends[1]), ends[0].max(ends[1]))
        };
        let (strong, from, to) = run_with_dashes(20.0);
        assert!(from < 11.0 && to > 249.0, "the run spans {from}..{to}");
        let (weak, weak_from, weak_to) = run_with_dashes(2.0);
        assert!(
            weak_to - weak_from < 50.0 && strong > 4.0 * weak,
            "runs {strong} and {weak}, the weak one over {weak_from}..{weak_to}"
        );
    }

    #[test]
    fn finds_the_four_sides_of_a_rectangle_and_nothing_else() {
        let mut pts = segment((20.0, 10.0), (180.0, 10.0), 161);
        pts.extend(segment((180.0, 10.0), (180.0, 120.0), 111));
        pts.extend(segment((180.0, 120.0), (20.0, 120.0), 161));
        pts.extend(segment((20.0, 120.0), (20.0, 10.0), 111));
        let lines = find_lines(&pts, 200, 130, 40.0, 400.0, 10, f32::INFINITY);
        assert_eq!(lines.len(), 4);
        for (n, c) in [
            ((0.0, 1.0), 10.0),
            ((1.0, 0.0), 180.0),
            ((0.0, 1.0), 120.0),
            ((1.0, 0.0), 20.0),
        ] {
            let want = Line {
                n: Vector2::new(n.0, n.1),
                c,
            };
            assert!(
                lines
                    .iter()
                    .any(|l| same_line(&l.line, &want, &Vector2::new(100.0, 65.0), 120.0)),
                "missing line {want:?} in {lines:?}"
            );
        }
    }

    #[test]
    fn a_faint_lone_side_is_found_among_many_strong_lines_of_text_parallel_to_it() {
        // A page's top side (magnitude 1.5, one-sided) above 30 text-band edges (magnitude 40,
        // edges on both sides), all horizontal and shorter than the side.
        let mut pts = segment((20.0, 10.0), (380.0, 10.0), 361)
            .into_iter()
            .map(|p| EdgePoint { mag: 1.5, ..p })
            .collect::<Vec<_>>();
        for k in 0..30 {
            let y = 20.0 + 4.0 * k as f32;
            pts.extend(
                segment((40.0, y), (340.0, y), 301)
                    .into_iter()
                    .map(|p| EdgePoint {
                        mag: 40.0,
                        weight: super::super::edges::TWO_SIDED_WEIGHT,
                        ..p
                    }),
            );
        }
        let lines = find_lines(&pts, 400, 150, 40.0, 40.0, 30, 6.0);
        let side = Line {
            n: Vector2::new(0.0, 1.0),
            c: 10.0,
        };
        let centre = Vector2::new(200.0, 75.0);
        assert!(
            lines
                .iter()
                .any(|l| same_line(&l.line, &side, &centre, 210.0)),
            "the side is missing from {lines:?}"
        );
    }

    /// Whether some line of `lines` is within 1° and, at the midpoint of the segment a–b, within
    /// 2 px of that segment.
    fn has_side(lines: &[Line], a: Vector2<f64>, b: Vector2<f64>) -> bool {
        let Some(side) = Line::through(&a, &b) else {
            return false;
        };
        let mid = (a + b) / 2.0;
        lines.iter().any(|l| {
            l.n.dot(&side.n).abs() >= 1f64.to_radians().cos() && l.distance(&mid).abs() <= 2.0
        })
    }

    /// Asserts that every side of the scenes `seeds` of `category` (rendered at 1600 × 1200) is
    /// among the lines.
    fn assert_sides_among_lines(category: docam_scenes::Category, seeds: &[u64]) {
        use super::super::DetectOptions;
        use super::super::lines::edge_map;
        use crate::imgproc::{View, downscale::downscale};
        use docam_scenes::{GenerateOptions, SceneSpec};
        let options = GenerateOptions {
            size: Some((1600, 1200)),
            ..GenerateOptions::default()
        };
        for &seed in seeds {
            let spec = SceneSpec::generate(category, seed, &options).unwrap();
            let corners = spec.ground_truth().unwrap().corners;
            // docam-scenes' image type is that of the docam it depends on, not this crate's.
            let image = spec.render().unwrap();
            let view = View {
                data: image.data(),
                width: image.width() as usize,
                height: image.height() as usize,
                stride: image.stride(),
                channels: image.channels(),
            };
            let o = DetectOptions::default();
            let factor = view
                .width
                .max(view.height)
                .div_ceil(o.working_size as usize);
            let lines = edge_map(&downscale(&view, factor), &o).lines;
            // Corners in working pixels (the downscale's block centres).
            let f = factor as f64;
            let working = corners.map(|[x, y]| Vector2::new(x, y).add_scalar(-(f - 1.0) / 2.0) / f);
            for k in 0..4 {
                assert!(
                    has_side(&lines, working[k], working[(k + 1) % 4]),
                    "{} seed {seed}: side {k} is not among the {} lines",
                    category.name(),
                    lines.len()
                );
            }
        }
    }

    #[test]
    fn every_side_of_a_page_on_a_light_desk_is_among_the_candidate_lines() {
        // Seeds whose faint sides (white or light grey desks, lines of text parallel to them)
        // were missing from the lines when votes were not capped.
        assert_sides_among_lines(docam_scenes::Category::LightDesk, &[21, 72, 140, 157, 191]);
    }

    #[test]
    fn every_side_of_a_faint_page_under_a_light_gradient_is_among_the_candidate_lines() {
        // Light desks under strong light gradients (a page on a mottled desk, a receipt on a
        // plain one): two opposite sides were missing while the light's slope turned their
        // normals by 5-10 degrees.
        assert_sides_among_lines(docam_scenes::Category::Combined, &[7111, 60037]);
    }

    #[test]
    fn parallel_lines_end_to_end_do_not_compete_for_one_orientations_share() {
        // Ten ruled lines side by side (more than MAX_SIMILAR), and beyond their ends a shorter
        // parallel line: a receipt's short side next to a notebook.
        let mut pts = Vec::new();
        for k in 0..10 {
            let y = 10.0 + 5.0 * k as f32;
            pts.extend(segment((20.0, y), (200.0, y), 181));
        }
        pts.extend(segment((250.0, 100.0), (330.0, 100.0), 81));
        let lines = find_lines(&pts, 400, 130, 40.0, 400.0, 30, f32::INFINITY);
        let centre = Vector2::new(200.0, 65.0);
        let want = |c: f64| Line {
            n: Vector2::new(0.0, 1.0),
            c,
        };
        let has = |c: f64| {
            lines
                .iter()
                .any(|l| same_line(&l.line, &want(c), &centre, 210.0))
        };
        assert!(has(100.0), "the line beyond the others' ends is missing");
        let side_by_side = (0..10).filter(|&k| has(10.0 + 5.0 * k as f64)).count();
        assert_eq!(side_by_side, MAX_SIMILAR);
    }

    #[test]
    fn finds_an_oblique_line_across_the_angle_wrap() {
        // Normal at 179.5°: votes straddle θ = 0 / π.
        let a = 179.5f32.to_radians();
        let (nx, ny) = (a.cos(), a.sin());
        let pts: Vec<EdgePoint> = (0..150)
            .map(|k| {
                let t = k as f32 - 75.0;
                EdgePoint {
                    x: (100.0 - ny * t + nx * 3.0).round(),
                    y: (80.0 + nx * t + ny * 3.0).round(),
                    nx,
                    ny,
                    mag: 10.0,
                    weight: 1.0,
                }
            })
            .collect();
        let lines = find_lines(&pts, 200, 160, 40.0, 400.0, 10, f32::INFINITY);
        assert_eq!(lines.len(), 1);
        let l = lines[0].line;
        assert!(l.n.dot(&Vector2::new(f64::from(nx), f64::from(ny))).abs() > 0.9999);
    }
}
