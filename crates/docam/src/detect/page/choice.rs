//! The choice among the candidate outlines of one look ([`Ranking`]).
//!
//! The best [`TOP_CANDIDATES`] outlines by edge support (near-duplicates within
//! [`SAME_OUTLINE_PX`] dropped) are scored: their confidence before refinement, edge · contrast
//! · paper · in_frame · plausibility, times [`area_weight`]. The answer is the outline of
//! highest score after refinement ([`Ranking::best`]), found by branch and bound: refinement can
//! only lower a confidence, so outlines are refined in the order of their bounds until the best
//! score reaches the next bound, at most [`MAX_REFINED`] of them. Between equally convincing
//! outlines the page is the larger one (a table or a text block on a page has four straight
//! sides too).
//!
//! The background round the outline plays no part in the score, except for one case: a card's
//! coloured band, or a card without its band, has one side that borders the rest of the card,
//! not the desk. An outline that holds the answer ([`Ranking::holder_of`]) replaces it when the
//! strip between the two is unlike the desk ([`quad::strip_difference`]) and the holder's sides
//! beyond the answer look like its own edge ([`quad::extension_likeness`]). The rule is asked
//! again of the holder, up to [`HOLDER_ROUNDS`] times: a holder may still be a part of the page,
//! one side on the start of its lines of text. The tuning of these thresholds is told in
//! bench/scan/TUNING.md.

use nalgebra::Vector2;

use super::quad::{self, Candidate, extension_likeness, strip_difference};
use super::refine::{Polarity, refine};
use super::{DetectOptions, Evidence, PageDetection, plausibility, whiteness};
use crate::detect::DetectError;
use crate::imgproc::{Planes, View};
use crate::rectify::start_at_topmost_side;

/// Outlines kept after the ranking by edge support alone (before contrast and plausibility).
pub(super) const TOP_CANDIDATES: usize = 64;
/// Outlines whose corners are all this close to a better one's are dropped (working pixels).
const SAME_OUTLINE_PX: f64 = 2.0;
/// At most this many outlines are refined in the search for the best score.
const MAX_REFINED: usize = 12;
/// A holder's score must be at least this fraction of the held answer's.
const HOLDER_SCORE: f64 = 2.0 / 3.0;
/// A holder's area must be at least this many times the held answer's.
const HOLDER_AREA: f64 = 1.15;
/// The strip between holder and answer must differ from the desk by this much
/// ([`quad::strip_difference`], grey levels), or by [`STRIP_PER_CONTRAST`] times the contrast of
/// the weakest of the answer's sides that the holder carries, when that is less (a white page
/// on a white desk).
const MIN_STRIP_DIFFERENCE: f64 = 40.0;
/// See [`MIN_STRIP_DIFFERENCE`].
const STRIP_PER_CONTRAST: f64 = 0.3;
/// The holder's sides beyond the answer must be at least this fraction as contrasted as its own
/// weakest side ([`quad::extension_likeness`]).
const MIN_EXTENSION_LIKENESS: f64 = 0.7;
/// At most this many holders are refined per round.
const MAX_HOLDERS: usize = 4;
/// The holder rule is applied to its own answer until no holder is found, at most this many
/// times.
pub(super) const HOLDER_ROUNDS: usize = 3;
/// A corner counts as inside an outline up to this far outside it (working pixels).
const HOLD_TOLERANCE: f64 = 3.0;
/// A side's colour difference below this (grey levels) leaves its polarity unknown.
const MIN_POLARITY_CONTRAST: f32 = 2.0;

/// An outline with its contrast and the confidence before plausibility and refinement.
struct Scored {
    candidate: Candidate,
    contrast: quad::Contrast,
    /// edge · contrast · in_frame · paper: the confidence before plausibility and refinement.
    partial: f64,
    /// [`Evidence::paper`].
    paper: f64,
    /// partial · (area fraction)^¼: an upper bound on the choice's score, which is this ×
    /// plausibility × refinement's factor.
    reach: f64,
}

/// An outline after refinement.
#[derive(Clone)]
pub(super) struct Verified {
    index: usize,
    plausibility: f64,
    confidence: f64,
    /// The choice's score: confidence · (area fraction)^¼.
    score: f64,
    corners: [Vector2<f64>; 4],
    inliers: [f64; 4],
}

/// The scored outlines of one look at the working copy `planes` of `view` (downscaled by
/// `factor`), best reach first, and what is known of their plausibility.
pub(super) struct Ranking<'a> {
    view: &'a View<'a>,
    planes: &'a Planes,
    factor: usize,
    options: &'a DetectOptions,
    scored: Vec<Scored>,
    /// Plausibility per scored outline, once asked ([`Ranking::plausibility`]).
    plausibilities: Vec<Option<f64>>,
}

impl<'a> Ranking<'a> {
    /// The outlines `candidates` ranked: the best [`TOP_CANDIDATES`] by edge support without
    /// near-duplicates, scored with the contrast `contrast_full` that counts as full
    /// ([`quad::Contrast::term`]).
    pub(super) fn new(
        view: &'a View<'a>,
        planes: &'a Planes,
        factor: usize,
        options: &'a DetectOptions,
        mut candidates: Vec<Candidate>,
        contrast_full: f64,
    ) -> Self {
        let cheap =
            |c: &Candidate| edge_term(&c.support) * c.in_frame * area_weight(c.area_fraction);
        candidates.sort_by(|a, b| cheap(b).total_cmp(&cheap(a)));
        let mut kept: Vec<Candidate> = Vec::with_capacity(TOP_CANDIDATES);
        for c in candidates {
            if kept.len() == TOP_CANDIDATES {
                break;
            }
            if !kept.iter().any(|k| same_outline(&k.corners, &c.corners)) {
                kept.push(c);
            }
        }
        let white = whiteness::White::of(planes);
        let mut scored: Vec<Scored> = kept
            .into_iter()
            .map(|candidate| {
                let contrast = quad::contrast(&candidate, planes);
                let paper = white.whiteness(&candidate, planes);
                let partial = edge_term(&candidate.support)
                    * candidate.in_frame
                    * contrast.term(contrast_full)
                    * paper;
                Scored {
                    reach: partial * area_weight(candidate.area_fraction),
                    partial,
                    paper,
                    candidate,
                    contrast,
                }
            })
            .collect();
        scored.sort_by(|a, b| b.reach.total_cmp(&a.reach));
        let plausibilities = vec![None; scored.len()];
        Self {
            view,
            planes,
            factor,
            options,
            scored,
            plausibilities,
        }
    }

    /// A working pixel in full-resolution pixels.
    fn to_full(&self, p: &Vector2<f64>) -> Vector2<f64> {
        let f = self.factor as f64;
        p * f + Vector2::repeat((f - 1.0) / 2.0)
    }

    /// [`Evidence::plausibility`] of outline `index`, asked once.
    fn plausibility(&mut self, index: usize) -> f64 {
        if let Some(p) = self.plausibilities[index] {
            return p;
        }
        let full = self.scored[index]
            .candidate
            .corners
            .map(|p| self.to_full(&p));
        let (w, h) = (self.view.width, self.view.height);
        let p = plausibility::plausibility(&full, w, h, self.options.intrinsics.as_ref());
        self.plausibilities[index] = Some(p);
        p
    }

    /// Outline `index` refined at full resolution, with its confidence and score.
    fn verify(&mut self, index: usize) -> Option<Verified> {
        let plausibility = self.plausibility(index);
        let o = self.options;
        let chosen = &self.scored[index];
        let coarse_full = chosen.candidate.corners.map(|p| self.to_full(&p));
        let (corners, inliers) = if o.refine {
            let polarities = [0, 1, 2, 3]
                .map(|k| polarity(&chosen.contrast.difference[k], self.planes.planes.len()));
            let r = refine(self.view, &coarse_full, &polarities, self.factor, o.srgb);
            (r.corners, r.inliers)
        } else {
            (coarse_full, [1.0; 4])
        };
        let refined_term = inliers.iter().product::<f64>().powf(0.25);
        let confidence = (chosen.partial * plausibility * refined_term).clamp(0.0, 1.0);
        confidence.is_finite().then(|| Verified {
            index,
            plausibility,
            confidence,
            score: confidence * area_weight(chosen.candidate.area_fraction),
            corners,
            inliers,
        })
    }

    /// The outline of highest score, confidence × [`area_weight`], by branch and bound: the
    /// score is at most its bound, reach × plausibility (refinement's factor is at most 1), so
    /// outlines are refined in the order of their bounds until the best score found reaches the
    /// next bound. Plausibility is asked only of outlines whose reach (≥ bound) could still beat
    /// the bounds known.
    pub(super) fn best(&mut self) -> Option<Verified> {
        let mut pending: Vec<(usize, f64)> = Vec::new(); // (index, bound), not yet refined
        let mut next = 0;
        let mut refined = 0;
        let mut best: Option<Verified> = None;
        while refined < MAX_REFINED {
            while let Some(reach) = self.scored.get(next).map(|s| s.reach)
                && pending.iter().all(|e| e.1 < reach)
            {
                let p = self.plausibility(next);
                pending.push((next, reach * p));
                next += 1;
            }
            // The highest bound, the earliest outline on a tie.
            let Some(at) = (0..pending.len()).reduce(|a, b| {
                if pending[b].1 > pending[a].1
                    || pending[b].1 == pending[a].1 && pending[b].0 < pending[a].0
                {
                    b
                } else {
                    a
                }
            }) else {
                break;
            };
            let (i, bound) = pending.swap_remove(at);
            if bound <= 0.0 || best.as_ref().is_some_and(|v| v.score >= bound) {
                break;
            }
            refined += 1;
            if let Some(v) = self.verify(i)
                && best.as_ref().is_none_or(|b| v.score > b.score)
            {
                best = Some(v);
            }
        }
        best
    }

    /// The best outline that holds the answer `held` across a strip unlike the desk (module
    /// docs), if any: at least [`HOLDER_AREA`] times its area, with at least [`HOLDER_SCORE`]
    /// of its score; at most [`MAX_HOLDERS`] are refined.
    pub(super) fn holder_of(&mut self, held: &Verified) -> Option<Verified> {
        let wanted = HOLDER_SCORE * held.score;
        let mut holder: Option<Verified> = None;
        let mut tried = 0;
        for i in 0..self.scored.len() {
            let (s, inner) = (&self.scored[i], &self.scored[held.index]);
            if tried == MAX_HOLDERS || s.reach < wanted {
                break;
            }
            if s.candidate.area_fraction < HOLDER_AREA * inner.candidate.area_fraction
                || !holds(&s.candidate, &inner.candidate)
                || strip_difference(&s.candidate, &inner.candidate, self.planes)
                    .is_none_or(|d| d < strip_needed(&s.candidate, inner))
                || extension_likeness(&s.candidate, &s.contrast, &inner.candidate, self.planes)
                    .is_some_and(|l| l < MIN_EXTENSION_LIKENESS)
            {
                continue;
            }
            let reach = s.reach;
            if reach * self.plausibility(i) < wanted {
                continue;
            }
            tried += 1;
            if let Some(v) = self.verify(i)
                && v.score >= wanted
                && v.confidence >= self.options.min_confidence
                && holder.as_ref().is_none_or(|h| v.score > h.score)
            {
                holder = Some(v);
            }
        }
        holder
    }

    /// The detection of the answer `best`, or why there is none.
    pub(super) fn detection(&self, best: Option<Verified>) -> Result<PageDetection, DetectError> {
        let Some(Verified {
            index,
            plausibility,
            confidence,
            corners,
            inliers,
            ..
        }) = best
        else {
            return Err(DetectError::NoPageFound {
                best_confidence: Some(0.0),
            });
        };
        if confidence < self.options.min_confidence {
            return Err(DetectError::NoPageFound {
                best_confidence: Some(confidence),
            });
        }
        let chosen = &self.scored[index];
        let cand = &chosen.candidate;
        let (corners, shift) = start_at_topmost_side(corners);
        let side = |a: [f64; 4]| [0, 1, 2, 3].map(|k| a[(k + shift) % 4]);
        Ok(PageDetection {
            corners,
            confidence,
            evidence: Evidence {
                edge_support: side(cand.support),
                in_frame: cand.in_frame,
                contrast: side(chosen.contrast.sides),
                lineness: side(chosen.contrast.lineness),
                plausibility,
                paper: chosen.paper,
                area_fraction: cand.area_fraction,
                refined_inliers: side(inliers),
            },
        })
    }
}

/// The strip difference a holder needs round `inner` ([`MIN_STRIP_DIFFERENCE`]): that, or
/// [`STRIP_PER_CONTRAST`] of the weakest of the inner outline's sides that the holder carries,
/// when that is less.
fn strip_needed(holder: &Candidate, inner: &Scored) -> f64 {
    let weakest = (0..4)
        .filter(|&k| holder.carries_side_of(&inner.candidate, k))
        .map(|k| inner.contrast.sides[k])
        .fold(f64::INFINITY, f64::min);
    MIN_STRIP_DIFFERENCE.min(STRIP_PER_CONTRAST * weakest)
}

/// √(s₁ s₂ s₃ s₄): the squared geometric mean of the side supports.
fn edge_term(support: &[f64; 4]) -> f64 {
    support.iter().product::<f64>().max(0.0).sqrt()
}

/// Whether two outlines (working pixels) have every corner within [`SAME_OUTLINE_PX`] of one of
/// the other's.
fn same_outline(a: &[Vector2<f64>; 4], b: &[Vector2<f64>; 4]) -> bool {
    a.iter().all(|p| {
        b.iter()
            .any(|q| (p - q).norm_squared() <= SAME_OUTLINE_PX * SAME_OUTLINE_PX)
    })
}

/// Whether `outer` is a different outline from `inner` that holds it (every corner of `inner`
/// inside `outer`, within [`HOLD_TOLERANCE`]) and carries at least two of its sides on its
/// lines.
fn holds(outer: &Candidate, inner: &Candidate) -> bool {
    if same_outline(&outer.corners, &inner.corners) || outer.area_fraction <= inner.area_fraction {
        return false;
    }
    let shared = (0..4).filter(|&k| outer.carries_side_of(inner, k)).count();
    // Clockwise on the screen, the interior is where the side's cross product is positive.
    let inside = |p: &Vector2<f64>| {
        (0..4).all(|k| {
            let (a, b) = (outer.corners[k], outer.corners[(k + 1) % 4]);
            let d = b - a;
            d.perp(&(p - a)) >= -HOLD_TOLERANCE * d.norm()
        })
    };
    shared >= 2 && inner.corners.iter().all(inside)
}

/// The choice's preference for larger outlines: (area fraction)^¼.
fn area_weight(area_fraction: f64) -> f64 {
    area_fraction.max(0.0).powf(0.25)
}

/// The polarity for refining a side whose inside − outside colour difference is `d`: d / |d|,
/// or unknown when |d| is tiny.
fn polarity(d: &[f32; 3], nplanes: usize) -> Polarity {
    let d = if nplanes == 1 { [d[0], 0.0, 0.0] } else { *d };
    let norm = d.iter().map(|v| v * v).sum::<f32>().sqrt();
    if norm >= MIN_POLARITY_CONTRAST {
        Polarity {
            direction: d.map(|v| v / norm),
            known: true,
        }
    } else {
        Polarity {
            direction: [0.0; 3],
            known: false,
        }
    }
}
