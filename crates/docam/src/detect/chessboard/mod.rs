//! Chessboard detection with subpixel corners, for camera calibration (issue 5).
//!
//! [`find_chessboard`] returns the whole grid of inner corners of a board of a given
//! [`BoardSize`] — or an error; a partial board is never returned. The method:
//!
//! 1. **Working copy.** Luma (BT.601), area-averaged down by the smallest integer factor that
//!    brings the long side to at most [`ChessboardOptions::working_size`] pixels.
//! 2. **Saddle response.** R = σ² √max(0, −det ∇²L_σ) on the working copy blurred at σ = 1.2 px
//!    — and, only when steps 3–4 find no board on that, again with the larger of the responses
//!    at σ = 1.2 and 2.4 px (for corners too blurred for the fine scale): the scale-normalized
//!    Hessian determinant, negative at a saddle. At an ideal x-corner of contrast C it is C / π grey levels at any scale, at an
//!    L-corner about half of that, on a straight edge 0. Candidates are its local maxima
//!    (5 × 5 suppression) of at least [`ChessboardOptions::min_response`], the
//!    [`ChessboardOptions::max_candidates`] strongest.
//! 3. **Seed.** From a candidate s (strongest first, at most [`ChessboardOptions::max_seeds`]
//!    tried), steps u, v to two of its nearest candidates at an angle; the nine positions
//!    s + a u + b v (a, b ∈ {−1, 0, 1}) must each hold a response maximum within 0.3 of a step,
//!    fit one homography from grid indices, and every one of the nine must be an **x-corner**:
//!    the four cells round it (their grey sampled through the local homography at three points
//!    of each, within 0.4 of a square of the corner) alternate black and white — each white cell lighter than each black one by
//!    30% of the corner's contrast, the contrast at least [`ChessboardOptions::min_contrast`].
//! 4. **Growth.** A row or column is added on any side while every one of its corners is found:
//!    its position predicted by the homography fitted to the grid's corners within two rows and
//!    columns (which follows perspective and, locally, lens distortion), a response maximum
//!    within 0.3 of the local step of it, and the x-corner test with the colour the grid's
//!    parity demands. The ring of squares round a board's inner corners makes the test fail one
//!    step beyond them (a square meets the white margin there), so the grid stops at the inner
//!    corners. A grid of the requested size (in either orientation) is the answer; a larger or
//!    smaller one is not (see [`ChessboardError::NotFound`]).
//! 5. **Order** (below), then **subpixel refinement** at full resolution ([`SubpixelWindow`]),
//!    from the corners' peaks in the map of both scales (computed round each corner when the
//!    fine scale alone found the board), so the result is the same whichever pass found it.
//!
//! Work is bounded per image: at most two passes of filters over the working copy, each followed
//! by at most `max_seeds` seeds, each with at most 40 trial steps of nine searches and a growth of at most
//! (max(columns, rows) + 2)² corner searches, each in a disc of 0.3 step. A blank or dark image
//! has no candidates and returns at once.
//!
//! # Corner order
//! Row-major: `corners[r * columns + c]` is inner corner c of row r; a row holds
//! [`BoardSize::columns`] corners (so the axis along which the board has `columns` corners
//! defines the rows; for a non-square board this fixes the axes). The order is never mirrored:
//! going along a row and then to the next row turns clockwise on the screen, as board x (along
//! a row) and y (to the next row) do on a board seen from its printed side, so
//! [`board_points`] and the corners correspond through a homography of positive orientation.
//! What remains is a rotation of the board by 180° (or by 90° for a square board):
//! - **Colour first.** The first corner is one whose adjacent square inside the grid (between
//!   corners 0, 1, `columns` and `columns` + 1) is black — equivalently the board's corner
//!   square there is black. This breaks the 180° symmetry when `columns + rows` is odd (e.g.
//!   9x6: 10 × 7 squares), and for a square board of odd size (e.g. 7x7, 8 × 8 squares) it
//!   leaves two of the four rotations.
//! - **Then the image** — *an image-based rule*, used only where colour cannot decide (both
//!   sizes even, e.g. 8x6; or the 180° left over on 7x7): the first corner is the topmost of
//!   the candidates (smallest y). For a board seen roughly upright the two candidates are
//!   opposite corners, far apart in y, so the choice is stable under small rotations of the
//!   camera; it flips when the board turns through about ±45° (where the two are level), and a
//!   half turn of the board is not seen.
//!
//! Corners are in pixels of the image as given (CONVENTIONS.md: x right, y down, (0, 0) the centre
//! of the top-left pixel).
//!
//! # Accuracy (tests/chessboard.rs)
//! On renders with exact corners (tilted 35°, blur σ = 1 px, noise σ = 2 grey levels, contrast
//! 190) the RMS corner error with the default window is about 0.032, 0.019, 0.021 and 0.013 px
//! for squares of 12, 22, 40 and 80 px, against 0.048, 0.045, 0.050 and 0.044 px for the same
//! refinement with a fixed ±5 px (11 × 11) window; OpenCV 5.1's findChessboardCorners +
//! cornerSubPix 11 × 11 gave 0.035, 0.031, 0.042 and 0.034 px on the same images. Heavy blur on
//! strongly foreshortened squares (σ = 1.8 px on rows 10 px apart) leaves errors of 0.1–0.3 px.
//! The whole board must be in view, and of the ring of squares round its inner corners at least
//! the 0.4 of a square next to them. On 55 random renders (squares 10–70 px, tilt up to 60°,
//! blur up to 2.5 px, noise up to 6 grey levels, contrast from 30, light gradients, barrel
//! distortion) every board with its ring in view was found in the right order; five with
//! squares of 11–17 px foreshortened by 46–59° under blur of 1.4–2.1 px had a corner off by
//! 0.6–1 px (RMS 0.26–0.43 px).

mod error;
mod grow;
mod response;
mod squares;
mod subpix;

use std::borrow::Cow;
use std::fmt;
use std::str::FromStr;

use nalgebra::{Matrix2, Vector2};

pub use error::ChessboardError;
pub use squares::{SquareGrid, find_square_grid, square_grid_points};

use crate::image::Image;
use crate::imgproc::Plane;
use grow::{Finder, Grid};
use response::Response;

/// A board's size: the number of inner corners along a row (`columns`) and of rows. "9x6" is 9
/// columns × 6 rows of inner corners (a board of 10 × 7 squares).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct BoardSize {
    /// Inner corners along a row.
    pub columns: u32,
    /// Rows of inner corners.
    pub rows: u32,
}

impl BoardSize {
    /// The number of corners, columns · rows.
    #[must_use]
    pub fn count(&self) -> usize {
        self.columns as usize * self.rows as usize
    }

    fn validate(self) -> Result<Self, ChessboardError> {
        if (3..=200).contains(&self.columns) && (3..=200).contains(&self.rows) {
            Ok(self)
        } else {
            Err(ChessboardError::InvalidSize(self.to_string()))
        }
    }
}

impl fmt::Display for BoardSize {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}x{}", self.columns, self.rows)
    }
}

impl FromStr for BoardSize {
    type Err = ChessboardError;

    /// Parses `COLUMNSxROWS` ('x', 'X' or '×'), e.g. "9x6"; both from 3 to 200.
    ///
    /// ```
    /// use docam::detect::chessboard::BoardSize;
    /// let s: BoardSize = "9x6".parse()?;
    /// assert_eq!((s.columns, s.rows), (9, 6));
    /// assert!("9x".parse::<BoardSize>().is_err());
    /// assert!("2x6".parse::<BoardSize>().is_err());
    /// # Ok::<(), docam::detect::chessboard::ChessboardError>(())
    /// ```
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || ChessboardError::InvalidSize(s.to_owned());
        let (c, r) = s.trim().split_once(['x', 'X', '×']).ok_or_else(bad)?;
        let columns = c.trim().parse().map_err(|_| bad())?;
        let rows = r.trim().parse().map_err(|_| bad())?;
        BoardSize { columns, rows }.validate().map_err(|_| bad())
    }
}

/// How the corners are refined to a fraction of a pixel (at full resolution, by the
/// gradient-orthogonality criterion of Förstner / OpenCV's `cornerSubPix`, biweight window).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SubpixelWindow {
    /// No refinement: the response maxima of the working copy, located by parabolas.
    Off,
    /// The window is the ellipse of grid offsets of length below this fraction of a square
    /// round the corner (its axes this fraction of the local steps along the corner's row and
    /// column, full-resolution pixels; scaled down to semi-axes of at most 40 px, up to at
    /// least 2 px). In (0, 1): below 1 it never reaches the next corners, whatever the
    /// perspective.
    Relative(f64),
    /// A fixed half-window in full-resolution pixels, in [1.5, 100] (5 ≈ OpenCV's 11 × 11).
    Fixed(f64),
}

/// Parameters of [`find_chessboard`]. [`Default`] gives the values documented per field.
#[derive(Debug, Clone, PartialEq)]
pub struct ChessboardOptions {
    /// Upper bound on the long side of the working copy (pixels; default 1280, at least 64).
    pub working_size: u32,
    /// The smallest saddle response of a corner (grey levels, see the module documentation;
    /// default 2, > 0).
    pub min_response: f32,
    /// The smallest mean white − black difference round a corner (grey levels; default 8, > 0).
    pub min_contrast: f32,
    /// At most this many candidate corners are kept (default 4000, at least 9).
    pub max_candidates: usize,
    /// At most this many seeds are tried (default 60, at least 1).
    pub max_seeds: usize,
    /// The subpixel refinement (default `Relative(0.6)`: with the biweight window that is about
    /// a flat window of ±0.35 square; on renders with blur and noise it gives about half the
    /// RMS of a fixed 11 × 11 on 22–80 px squares — see tests/chessboard.rs).
    pub subpixel: SubpixelWindow,
}

impl Default for ChessboardOptions {
    fn default() -> Self {
        Self {
            working_size: 1280,
            min_response: 2.0,
            min_contrast: 8.0,
            max_candidates: 4000,
            max_seeds: 60,
            subpixel: SubpixelWindow::Relative(0.6),
        }
    }
}

impl ChessboardOptions {
    fn validate(&self) -> Result<(), ChessboardError> {
        let bad = |name, value: f64| Err(ChessboardError::InvalidOption { name, value });
        if self.working_size < 64 {
            return bad("working_size", f64::from(self.working_size));
        }
        if !(self.min_response > 0.0 && self.min_response.is_finite()) {
            return bad("min_response", f64::from(self.min_response));
        }
        if !(self.min_contrast > 0.0 && self.min_contrast.is_finite()) {
            return bad("min_contrast", f64::from(self.min_contrast));
        }
        if self.max_candidates < 9 {
            return bad("max_candidates", self.max_candidates as f64);
        }
        if self.max_seeds < 1 {
            return bad("max_seeds", self.max_seeds as f64);
        }
        match self.subpixel {
            SubpixelWindow::Relative(f) if !(f > 0.0 && f < 1.0) => bad("subpixel", f),
            SubpixelWindow::Fixed(h) if !(1.5..=100.0).contains(&h) => bad("subpixel", h),
            _ => Ok(()),
        }
    }
}

/// The largest semi-axis of a [`SubpixelWindow::Relative`] window (pixels).
const MAX_SEMI_AXIS: f64 = 40.0;

/// A detected board.
#[derive(Debug, Clone, PartialEq)]
pub struct Chessboard {
    /// The inner corners, row-major in the order of the [module documentation](self), pixels.
    pub corners: Vec<Vector2<f64>>,
    /// The board's size (as asked).
    pub size: BoardSize,
    /// The median distance between neighbouring corners (full-resolution pixels).
    pub square_px: f64,
}

/// The board's own coordinates of its inner corners, in the order of [`Chessboard::corners`]:
/// corner (row r, column c) at (c · square, r · square) on the plane Z = 0, in the unit of
/// `square`.
///
/// ```
/// use docam::detect::chessboard::{BoardSize, board_points};
/// let p = board_points(BoardSize { columns: 9, rows: 6 }, 0.025);
/// assert_eq!(p.len(), 54);
/// assert_eq!(p[10], nalgebra::Vector2::new(0.025, 0.025));
/// ```
#[must_use]
pub fn board_points(size: BoardSize, square: f64) -> Vec<Vector2<f64>> {
    (0..size.rows)
        .flat_map(|r| {
            (0..size.columns)
                .map(move |c| Vector2::new(f64::from(c) * square, f64::from(r) * square))
        })
        .collect()
}

/// Finds the whole grid of inner corners of a chessboard of `size` (method, corner order and
/// bounds in the [module documentation](self)). Grey, RGB and RGBA images (alpha ignored).
///
/// ```
/// use docam::detect::chessboard::{BoardSize, ChessboardOptions, find_chessboard};
/// use docam::image::{Image, PixelFormat};
/// // 6 × 5 squares of 30 px (5x4 inner corners), the first at (40, 30), on white.
/// let photo = Image::from_fn(260, 210, PixelFormat::Gray, |x, y, p| {
///     let (i, j) = ((f64::from(x) + 0.5 - 40.0) / 30.0, (f64::from(y) + 0.5 - 30.0) / 30.0);
///     let on = (0.0..6.0).contains(&i) && (0.0..5.0).contains(&j);
///     p[0] = if on && (i.floor() + j.floor()) as i64 % 2 == 0 { 30 } else { 220 };
/// })?;
/// let size = BoardSize { columns: 5, rows: 4 };
/// let board = find_chessboard(&photo, size, &ChessboardOptions::default())?;
/// // Inner corner (r, c) lies at (70 + 30 c, 60 + 30 r) − ½ (pixel centres at integers).
/// for (k, p) in board.corners.iter().enumerate() {
///     let (r, c) = ((k / 5) as f64, (k % 5) as f64);
///     assert!((p.x - (69.5 + 30.0 * c)).abs() < 0.05 && (p.y - (59.5 + 30.0 * r)).abs() < 0.05);
/// }
/// let blank = Image::filled(260, 210, PixelFormat::Gray, &[128])?;
/// assert!(find_chessboard(&blank, size, &ChessboardOptions::default()).is_err());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`ChessboardError::InvalidSize`] / [`ChessboardError::InvalidOption`] for arguments out of
/// range, [`ChessboardError::ImageTooSmall`], [`ChessboardError::NoCorners`] for an image with
/// nothing corner-like (blank, dark), [`ChessboardError::NotFound`] when no complete board of
/// this size is found.
pub fn find_chessboard(
    image: &Image,
    size: BoardSize,
    options: &ChessboardOptions,
) -> Result<Chessboard, ChessboardError> {
    find_chessboard_with(image, size, options, &mut ChessboardBuffers::default())
}

/// The working memory of [`find_chessboard_with`]: kept from one call to the next, it saves
/// allocating (and the system mapping) the detector's planes again for every image of a set.
#[derive(Debug, Default)]
pub struct ChessboardBuffers {
    colours: Vec<f32>,
    response: Vec<f32>,
    scratch: Vec<f32>,
}

/// [`find_chessboard`] with its planes in `buffers` (reused from a previous call, and left
/// there for the next): the same result.
///
/// ```
/// use docam::detect::chessboard::{
///     BoardSize, ChessboardBuffers, ChessboardOptions, find_chessboard, find_chessboard_with,
/// };
/// use docam::image::{Image, PixelFormat};
/// // 6 × 5 squares of 30 px (5x4 inner corners) on white, and a blank image of another size.
/// let photo = Image::from_fn(260, 210, PixelFormat::Gray, |x, y, p| {
///     let (i, j) = ((f64::from(x) + 0.5 - 40.0) / 30.0, (f64::from(y) + 0.5 - 30.0) / 30.0);
///     let on = (0.0..6.0).contains(&i) && (0.0..5.0).contains(&j);
///     p[0] = if on && (i.floor() + j.floor()) as i64 % 2 == 0 { 30 } else { 220 };
/// })?;
/// let blank = Image::filled(300, 190, PixelFormat::Gray, &[128])?;
/// let (size, options) = (BoardSize { columns: 5, rows: 4 }, ChessboardOptions::default());
/// let mut buffers = ChessboardBuffers::default();
/// let first = find_chessboard_with(&photo, size, &options, &mut buffers)?;
/// assert!(find_chessboard_with(&blank, size, &options, &mut buffers).is_err());
/// let again = find_chessboard_with(&photo, size, &options, &mut buffers)?;
/// assert_eq!(first, again);
/// assert_eq!(first, find_chessboard(&photo, size, &options)?);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// As [`find_chessboard`].
pub fn find_chessboard_with(
    image: &Image,
    size: BoardSize,
    options: &ChessboardOptions,
    buffers: &mut ChessboardBuffers,
) -> Result<Chessboard, ChessboardError> {
    let size = size.validate()?;
    options.validate()?;
    let (width, height) = (image.width() as usize, image.height() as usize);
    let factor = width
        .max(height)
        .div_ceil(options.working_size as usize)
        .max(1);
    if (width / factor).min(height / factor) < 16 {
        return Err(ChessboardError::ImageTooSmall {
            width: image.width(),
            height: image.height(),
        });
    }
    // The full-resolution luma apart from the working copy only when that is smaller.
    let full = (factor > 1).then(|| Plane::luma(image));
    let scratch = &mut buffers.scratch;
    let colours = match &full {
        Some(full) => full
            .downscale(factor)
            .blur_with(subpix::REFINE_BLUR, scratch),
        None => Plane::luma_blurred(
            image,
            subpix::REFINE_BLUR,
            scratch,
            std::mem::take(&mut buffers.colours),
        ),
    };
    let mut response = Response::saddle(
        &colours,
        subpix::REFINE_BLUR,
        std::mem::take(&mut buffers.response),
    );
    let found = search_and_finish(
        &colours,
        &mut response,
        full.as_ref(),
        size,
        factor,
        options,
        scratch,
    );
    buffers.colours = colours.data;
    buffers.response = response.data;
    found
}

/// Steps 3–5 on the working copy blurred at the fine scale (`colours`) and its response: the
/// search at the fine scale, then, if that finds no board, at both.
fn search_and_finish(
    colours: &Plane,
    response: &mut Response,
    full: Option<&Plane>,
    size: BoardSize,
    factor: usize,
    options: &ChessboardOptions,
    scratch: &mut Vec<f32>,
) -> Result<Chessboard, ChessboardError> {
    let search_in = |response: &Response| {
        let finder = Finder {
            plane: colours,
            response,
            min_contrast: options.min_contrast,
            min_response: options.min_response,
        };
        let candidates = response.candidates(options.min_response, options.max_candidates);
        search(&finder, &candidates, size, options.max_seeds)
    };
    let finish_grid = |grid: &Grid| {
        // The full-resolution image blurred by REFINE_BLUR: the working copy's when it is that.
        let smooth = match (full, options.subpixel) {
            (_, SubpixelWindow::Off) => None,
            (None, _) => Some(Cow::Borrowed(colours)),
            (Some(full), _) => Some(Cow::Owned(full.blur(subpix::REFINE_BLUR))),
        };
        finish(smooth.as_deref(), grid, size, factor, options.subpixel)
    };
    // The fine scale alone first; the coarse one only when that finds no board.
    let extra = (COARSE_SCALE * COARSE_SCALE - subpix::REFINE_BLUR * subpix::REFINE_BLUR).sqrt();
    if let Search::Found(mut grid) = search_in(response) {
        // The corners where the map of both scales has them (a few hundredths of a pixel from
        // the fine scale's peaks), so that the refinement starts where it always did.
        for p in &mut grid.pts {
            if let Some(q) = response.two_scale_peak(colours, extra, COARSE_SCALE, p) {
                *p = q;
            }
        }
        return Ok(finish_grid(&grid));
    }
    response.raise(&colours.blur_with(extra, scratch), COARSE_SCALE);
    match search_in(response) {
        Search::Found(grid) => Ok(finish_grid(&grid)),
        Search::NoCandidates => Err(ChessboardError::NoCorners),
        Search::Largest(largest) => Err(ChessboardError::NotFound {
            wanted: size,
            largest: largest.map(|g| BoardSize {
                columns: g.cols as u32,
                rows: g.rows as u32,
            }),
        }),
    }
}

/// The coarse scale of the saddle response (pixels), used when the fine one,
/// [`subpix::REFINE_BLUR`], finds no board.
const COARSE_SCALE: f32 = 2.4;

/// What a search of the candidates of one response map gave.
enum Search {
    /// A grid of the requested size.
    Found(Grid),
    /// No candidates at all.
    NoCandidates,
    /// No grid of the requested size; the largest grown, if any.
    Largest(Option<Grid>),
}

/// Seeds (at most `max_seeds`, strongest candidate first, skipping those already in a grown
/// grid) and grows grids until one has the requested size.
fn search(
    finder: &Finder<'_>,
    candidates: &[(Vector2<f64>, f32)],
    size: BoardSize,
    max_seeds: usize,
) -> Search {
    if candidates.is_empty() {
        return Search::NoCandidates;
    }
    let cap = size.columns.max(size.rows) as usize + 1;
    let mut used = vec![false; candidates.len()];
    let mut largest: Option<Grid> = None;
    let mut seeds = 0;
    for k in 0..candidates.len() {
        if seeds == max_seeds {
            break;
        }
        if used[k] {
            continue;
        }
        seeds += 1;
        let Some(seed) = finder.seed(candidates[k], candidates) else {
            continue;
        };
        let grid = finder.grow(seed, cap);
        let fits = |r: usize, c: usize| r == size.rows as usize && c == size.columns as usize;
        if fits(grid.rows, grid.cols) || fits(grid.cols, grid.rows) {
            return Search::Found(grid);
        }
        for (u, (p, _)) in used.iter_mut().zip(candidates) {
            if !*u && grid.pts.iter().any(|q| (p - q).norm_squared() < 4.0) {
                *u = true;
            }
        }
        if largest
            .as_ref()
            .is_none_or(|l| grid.pts.len() > l.pts.len())
        {
            largest = Some(grid);
        }
    }
    Search::Largest(largest)
}

/// Orders the grid (see the module documentation), maps it to full resolution and refines it
/// on `smooth`, the full-resolution image blurred by [`subpix::REFINE_BLUR`] (`None` with
/// [`SubpixelWindow::Off`]).
fn finish(
    smooth: Option<&Plane>,
    grid: &Grid,
    size: BoardSize,
    factor: usize,
    subpixel: SubpixelWindow,
) -> Chessboard {
    let g = order(grid, size);
    let f = factor as f64;
    let shift = Vector2::repeat((f - 1.0) / 2.0);
    let coarse: Vec<Vector2<f64>> = g.pts.iter().map(|p| p * f + shift).collect();
    let (rows, cols) = (g.rows, g.cols);
    // The grid steps at corner k along its row and column (central differences inside).
    let steps_at = |k: usize| {
        let (r, c) = (k / cols, k % cols);
        let step = |a: usize, b: usize, n: f64| (coarse[b] - coarse[a]) / n;
        let along = match (c > 0, c + 1 < cols) {
            (true, true) => step(k - 1, k + 1, 2.0),
            (false, _) => step(k, k + 1, 1.0),
            (true, false) => step(k - 1, k, 1.0),
        };
        let down = match (r > 0, r + 1 < rows) {
            (true, true) => step(k - cols, k + cols, 2.0),
            (false, _) => step(k, k + cols, 1.0),
            (true, false) => step(k - cols, k, 1.0),
        };
        (along, down)
    };
    let corners = coarse
        .iter()
        .enumerate()
        .map(|(k, &p)| {
            let Some(smooth) = smooth else {
                return p;
            };
            let window = match subpixel {
                SubpixelWindow::Off => return p,
                SubpixelWindow::Relative(frac) => {
                    let (u, v) = steps_at(k);
                    let w = Matrix2::from_columns(&[u * frac, v * frac]);
                    // Semi-axes at most 40 px (bounded work on large squares), at least 2.
                    let narrow = (u.norm().min(v.norm()) * frac).max(1e-9);
                    let wide = u.norm().max(v.norm()) * frac;
                    w * (MAX_SEMI_AXIS / wide).min(1.0).max(2.0 / narrow)
                }
                SubpixelWindow::Fixed(h) => Matrix2::identity() * h,
            };
            // The coarse corner is within about a working pixel of the true one.
            subpix::refine(smooth, p, &window, 3 + factor as isize).unwrap_or(p)
        })
        .collect();
    let local_square = |k: usize| {
        let (u, v) = steps_at(k);
        0.5 * (u.norm() + v.norm())
    };
    let mut steps: Vec<f64> = (0..coarse.len()).map(local_square).collect();
    steps.sort_by(f64::total_cmp);
    Chessboard {
        corners,
        size,
        square_px: steps.get(steps.len() / 2).copied().unwrap_or(0.0),
    }
}

/// The grid in the documented order: of its eight index symmetries, those with `size.columns`
/// corners a row and positive orientation; of those, one whose first cell is black if any; of
/// those, the one whose first corner has the smallest y (the topmost).
fn order(grid: &Grid, size: BoardSize) -> Grid {
    let flip_cols = |g: &Grid| g.transpose().flip_rows().transpose();
    let mut variants = Vec::with_capacity(8);
    for base in [grid.clone(), grid.transpose()] {
        let r = base.flip_rows();
        variants.push(flip_cols(&base));
        variants.push(flip_cols(&r));
        variants.push(r);
        variants.push(base);
    }
    let orientation = |g: &Grid| {
        let mut s = 0.0;
        for i in 0..g.rows - 1 {
            for j in 0..g.cols - 1 {
                let (p, a, b) = (g.get(i, j), g.get(i, j + 1), g.get(i + 1, j));
                let (u, v) = (a - p, b - p);
                s += u.x * v.y - u.y * v.x;
            }
        }
        s
    };
    let key = |g: &Grid| (g.white00, g.pts[0].y);
    variants
        .into_iter()
        .filter(|g| g.cols == size.columns as usize && g.rows == size.rows as usize)
        .filter(|g| orientation(g) > 0.0)
        .min_by(|a, b| {
            let (ka, kb) = (key(a), key(b));
            ka.0.cmp(&kb.0).then(ka.1.total_cmp(&kb.1))
        })
        .unwrap_or_else(|| grid.clone())
}
