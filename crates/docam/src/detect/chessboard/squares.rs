//! Grids of separate black squares on white, as in Zhang's calibration photographs
//! (`data/zhang`): [`find_square_grid`] (method and order in its documentation) and
//! [`square_grid_points`].

use super::{BoardSize, ChessboardError};
use crate::estimate::dlt_normalized;
use crate::image::Image;
use crate::imgproc::Plane;
use nalgebra::{Matrix3, Vector2};

/// A detected grid of squares.
#[derive(Debug, Clone, PartialEq)]
pub struct SquareGrid {
    /// Four corners per square, in the order of [`find_square_grid`] (pixels).
    pub corners: Vec<Vector2<f64>>,
    /// Squares along a row and rows of squares (as asked).
    pub size: BoardSize,
}

/// The board coordinates of a grid of squares in the order of [`SquareGrid::corners`], as in
/// Zhang's `Model.txt`: square (row r from the bottom, column c) has its bottom-left corner at
/// (c · pitch, −r · pitch), its top-left at (c · pitch, −r · pitch − side); units of `side`.
///
/// ```
/// use docam::detect::chessboard::{BoardSize, square_grid_points};
/// let p = square_grid_points(BoardSize { columns: 8, rows: 8 }, 0.5, 0.888889);
/// assert_eq!(p.len(), 256);
/// assert_eq!(p[1], nalgebra::Vector2::new(0.5, -0.5)); // Model.txt: "0 -0.5 0.5 -0.5 0.5 0 0 0"
/// assert!((p[32] - nalgebra::Vector2::new(0.0, -1.388889)).norm() < 1e-12);
/// ```
#[must_use]
pub fn square_grid_points(squares: BoardSize, side: f64, pitch: f64) -> Vec<Vector2<f64>> {
    let mut out = Vec::with_capacity(4 * squares.count());
    for r in 0..squares.rows {
        for c in 0..squares.columns {
            let (x, y) = (f64::from(c) * pitch, -f64::from(r) * pitch);
            out.extend([
                Vector2::new(x, y - side),
                Vector2::new(x + side, y - side),
                Vector2::new(x + side, y),
                Vector2::new(x, y),
            ]);
        }
    }
    out
}

/// A dark blob taken for a square.
struct Blob {
    centre: Vector2<f64>,
    area: f64,
    /// Its corners, clockwise on the screen.
    quad: [Vector2<f64>; 4],
}

/// Finds a grid of `squares` (columns × rows of separate dark squares on a light ground) and
/// returns the four corners of every square in Zhang's order. On his five photographs they lie
/// 0.11–0.17 px RMS (at most 0.8 px) from the corners of his data files.
///
/// The method:
/// 1. **Squares.** The luma, blurred by σ = 1 px, is thresholded by Otsu's method; the dark
///    4-connected components not touching the image border, of 20 px to 5% of the frame, whose
///    quadrilateral (its corners: the pixel farthest from the centroid, the pixel farthest from
///    that, and the pixels farthest on either side of the line through the two) covers 80–120%
///    of their pixel count are squares; those of 0.4–2.5 times the median area are kept.
/// 2. **Grid.** The four squares at the corners of the grid are the vertices of the
///    largest-area quadrilateral among the 12 sharpest vertices of the convex hull of the
///    centres. A homography from the grid
///    indices of these four to their centres, refitted to all, must put every centre within
///    0.3 of a distinct grid position; of the four rotations of the indices that do (two when
///    columns ≠ rows), the one whose rows run most nearly left to right in the image is used.
/// 3. **Refinement.** Each side of each square is located at points along its middle 60%: the
///    crossing of the grey halfway between the levels 4 px inside and outside, along the side's
///    normal, at full resolution (linear interpolation between samples ½ px apart); a
///    total-least-squares line through them; the corners are where neighbouring lines meet.
///    Twice, the second time from the first's corners.
///
/// # Order (Zhang's `Model.txt` / `dataN.txt`)
/// Board frame: x along the rows, y to the next row **down** the image (not mirrored). Squares
/// row by row **from the bottom row up**, each row left to right; each square's four corners
/// in the order top-left, top-right, bottom-right, bottom-left of the board frame — board
/// points (x, y − side), (x + side, y − side), (x + side, y), (x, y) for the square whose
/// bottom-left corner is (x, y); see [`square_grid_points`]. The choice among the grid's
/// rotations is image-based (rows most nearly left to right), as Zhang's files are.
///
/// ```no_run
/// use docam::detect::chessboard::{BoardSize, find_square_grid};
/// let photo = docam::io::read_image("CalibIm1.png", &Default::default())?.image;
/// let grid = find_square_grid(&photo, BoardSize { columns: 8, rows: 8 })?;
/// assert_eq!(grid.corners.len(), 256); // in the order of Zhang's data1.txt
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`ChessboardError::InvalidSize`] for a size outside 3..=200, [`ChessboardError::ImageTooSmall`]
/// under 16 px, [`ChessboardError::NoCorners`] when no square is found,
/// [`ChessboardError::SquareCount`] when another number of squares is found,
/// [`ChessboardError::NotAGrid`] when they do not make a grid of this size.
pub fn find_square_grid(image: &Image, squares: BoardSize) -> Result<SquareGrid, ChessboardError> {
    let squares = squares.validate()?;
    let full = Plane::luma(image);
    if full.width.min(full.height) < 16 {
        return Err(ChessboardError::ImageTooSmall {
            width: image.width(),
            height: image.height(),
        });
    }
    let blurred = full.blur(1.0);
    let blobs = dark_squares(&blurred);
    if blobs.is_empty() {
        return Err(ChessboardError::NoCorners);
    }
    if blobs.len() != squares.count() {
        return Err(ChessboardError::SquareCount {
            found: blobs.len(),
            wanted: squares.count(),
        });
    }
    let not_grid = || ChessboardError::NotAGrid {
        found: blobs.len(),
        wanted: squares,
    };
    let (cols, rows) = (squares.columns as usize, squares.rows as usize);
    let index = grid_indices(&blobs, cols, rows).ok_or_else(not_grid)?;
    let mut corners = vec![Vector2::zeros(); 4 * blobs.len()];
    for (blob, &(c, r, h)) in blobs.iter().zip(&index) {
        let refined = refine_quad(&blurred, &blob.quad).unwrap_or(blob.quad);
        // Which refined corner is which: by its position relative to the centre in grid
        // coordinates (x along rows, y down).
        let inv = h.try_inverse().ok_or_else(not_grid)?;
        let centre = hom::project(&inv, &blob.centre).ok_or_else(not_grid)?;
        let zhang_row = rows - 1 - r;
        let base = 4 * (zhang_row * cols + c);
        for p in refined {
            let g = hom::project(&inv, &p).ok_or_else(not_grid)?;
            let slot = match (g.x > centre.x, g.y > centre.y) {
                (false, false) => 0,
                (true, false) => 1,
                (true, true) => 2,
                (false, true) => 3,
            };
            corners[base + slot] = p;
        }
    }
    Ok(SquareGrid {
        corners,
        size: squares,
    })
}

/// Otsu's threshold of a plane (grey levels).
fn otsu(p: &Plane) -> f32 {
    let mut hist = [0f64; 256];
    for v in &p.data {
        hist[v.clamp(0.0, 255.0) as usize] += 1.0;
    }
    let total: f64 = hist.iter().sum();
    let sum: f64 = hist.iter().enumerate().map(|(i, h)| i as f64 * h).sum();
    let (mut w0, mut s0, mut best, mut t) = (0.0, 0.0, -1.0, 128usize);
    for (i, h) in hist.iter().enumerate() {
        w0 += h;
        s0 += i as f64 * h;
        let w1 = total - w0;
        if w0 == 0.0 || w1 == 0.0 {
            continue;
        }
        let (m0, m1) = (s0 / w0, (sum - s0) / w1);
        let between = w0 * w1 * (m0 - m1) * (m0 - m1);
        if between > best {
            best = between;
            t = i;
        }
    }
    t as f32 + 0.5
}

/// The dark blobs of step 1.
fn dark_squares(p: &Plane) -> Vec<Blob> {
    let t = otsu(p);
    let (w, h) = (p.width, p.height);
    let max_area = w * h / 20;
    let mut seen = vec![false; w * h];
    let mut blobs = Vec::new();
    let mut stack = Vec::new();
    let mut pixels: Vec<(usize, usize)> = Vec::new();
    for start in 0..w * h {
        if seen[start] || p.data[start] >= t {
            continue;
        }
        seen[start] = true;
        stack.push(start);
        pixels.clear();
        let mut border = false;
        let mut count = 0usize;
        while let Some(k) = stack.pop() {
            let (x, y) = (k % w, k / w);
            count += 1;
            if count <= max_area {
                pixels.push((x, y));
            }
            border |= x == 0 || y == 0 || x == w - 1 || y == h - 1;
            let mut visit = |n: usize| {
                if !seen[n] && p.data[n] < t {
                    seen[n] = true;
                    stack.push(n);
                }
            };
            if x > 0 {
                visit(k - 1);
            }
            if x + 1 < w {
                visit(k + 1);
            }
            if y > 0 {
                visit(k - w);
            }
            if y + 1 < h {
                visit(k + w);
            }
        }
        if border || !(20..=max_area).contains(&count) {
            continue;
        }
        if let Some(b) = quad_of(&pixels) {
            blobs.push(b);
        }
    }
    let mut areas: Vec<f64> = blobs.iter().map(|b| b.area).collect();
    areas.sort_by(f64::total_cmp);
    let median = areas.get(areas.len() / 2).copied().unwrap_or(0.0);
    blobs.retain(|b| b.area >= 0.4 * median && b.area <= 2.5 * median);
    blobs
}

/// The quadrilateral of a blob's pixels, if it covers 80–120% of them.
fn quad_of(pixels: &[(usize, usize)]) -> Option<Blob> {
    let pts: Vec<Vector2<f64>> = pixels
        .iter()
        .map(|&(x, y)| Vector2::new(x as f64, y as f64))
        .collect();
    let n = pts.len() as f64;
    let centre = pts.iter().sum::<Vector2<f64>>() / n;
    let far = |from: Vector2<f64>| {
        pts.iter().copied().max_by(|a, b| {
            (a - from)
                .norm_squared()
                .total_cmp(&(b - from).norm_squared())
        })
    };
    let a = far(centre)?;
    let c = far(a)?;
    let d = c - a;
    let side = |p: &Vector2<f64>| d.x * (p.y - a.y) - d.y * (p.x - a.x);
    let b = pts
        .iter()
        .copied()
        .max_by(|p, q| side(p).total_cmp(&side(q)))?;
    let e = pts
        .iter()
        .copied()
        .min_by(|p, q| side(p).total_cmp(&side(q)))?;
    // a, b, c, e: b is on the positive side of a→c (clockwise on the screen, y down).
    let quad = [a, b, c, e];
    let area = 0.5
        * (0..4)
            .map(|k| {
                let (p, q) = (quad[k], quad[(k + 1) % 4]);
                p.x * q.y - p.y * q.x
            })
            .sum::<f64>();
    let ratio = area.abs() / n;
    (0.8..=1.2).contains(&ratio).then_some(Blob {
        centre,
        area: n,
        quad: if area > 0.0 { quad } else { [a, e, c, b] },
    })
}

/// A square's place: column, row from the top, and the homography grid → image.
type Placement = (usize, usize, Matrix3<f64>);

/// For each blob, its [`Placement`] (step 2).
fn grid_indices(blobs: &[Blob], cols: usize, rows: usize) -> Option<Vec<Placement>> {
    let centres: Vec<Vector2<f64>> = blobs.iter().map(|b| b.centre).collect();
    let hull = sharpest(&convex_hull(&centres), SHARPEST);
    if hull.len() < 4 {
        return None;
    }
    let area = |q: [Vector2<f64>; 4]| {
        0.5 * (0..4)
            .map(|k| q[k].x * q[(k + 1) % 4].y - q[k].y * q[(k + 1) % 4].x)
            .sum::<f64>()
    };
    let mut best: Option<([Vector2<f64>; 4], f64)> = None;
    let n = hull.len();
    for i in 0..n {
        for j in i + 1..n {
            for k in j + 1..n {
                for l in k + 1..n {
                    let q = [hull[i], hull[j], hull[k], hull[l]];
                    let a = area(q);
                    if best.as_ref().is_none_or(|b| a > b.1) {
                        best = Some((q, a));
                    }
                }
            }
        }
    }
    let (quad, _) = best?;
    let (c1, r1) = ((cols - 1) as f64, (rows - 1) as f64);
    let grid = [
        Vector2::new(0.0, 0.0),
        Vector2::new(c1, 0.0),
        Vector2::new(c1, r1),
        Vector2::new(0.0, r1),
    ];
    let mut chosen: Option<(Vec<Placement>, f64)> = None;
    for start in 0..4 {
        let dst: Vec<Vector2<f64>> = (0..4).map(|k| quad[(start + k) % 4]).collect();
        let Ok(h0) = dlt_normalized(&grid, &dst) else {
            continue;
        };
        let Some(assigned) = assign(&centres, &h0, cols, rows) else {
            continue;
        };
        let src: Vec<Vector2<f64>> = assigned
            .iter()
            .map(|&(c, r)| Vector2::new(c as f64, r as f64))
            .collect();
        let Ok(h) = dlt_normalized(&src, &centres) else {
            continue;
        };
        let Some(again) = assign(&centres, &h, cols, rows) else {
            continue;
        };
        let (Some(o), Some(x)) = (
            hom::project(&h, &Vector2::new(0.0, 0.0)),
            hom::project(&h, &Vector2::new(c1, 0.0)),
        ) else {
            continue;
        };
        let dir = (x - o).normalize().x;
        if chosen.as_ref().is_none_or(|c| dir > c.1) {
            chosen = Some((again.into_iter().map(|(c, r)| (c, r, h)).collect(), dir));
        }
    }
    chosen.map(|c| c.0)
}

/// The grid's corner squares are searched among this many hull vertices (the sharpest).
const SHARPEST: usize = 12;

/// The `n` vertices of a convex polygon with the smallest interior angles, in polygon order.
fn sharpest(hull: &[Vector2<f64>], n: usize) -> Vec<Vector2<f64>> {
    let m = hull.len();
    if m <= n {
        return hull.to_vec();
    }
    let turn = |k: usize| {
        let (prev, p, next) = (hull[(k + m - 1) % m], hull[k], hull[(k + 1) % m]);
        let (a, b) = (prev - p, next - p);
        a.dot(&b) / (a.norm() * b.norm()).max(1e-12) // cos of the interior angle
    };
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&a, &b| turn(b).total_cmp(&turn(a)));
    order.truncate(n);
    order.sort_unstable();
    order.into_iter().map(|k| hull[k]).collect()
}

/// Grid positions of the centres under `h` (grid → image), if every one is within 0.3 of a
/// distinct position of the grid.
fn assign(
    centres: &[Vector2<f64>],
    h: &Matrix3<f64>,
    cols: usize,
    rows: usize,
) -> Option<Vec<(usize, usize)>> {
    let inv = h.try_inverse()?;
    let mut taken = vec![false; cols * rows];
    let mut out = Vec::with_capacity(centres.len());
    for p in centres {
        let g = hom::project(&inv, p)?;
        let (c, r) = (g.x.round(), g.y.round());
        if (g.x - c).abs() > 0.3 || (g.y - r).abs() > 0.3 || c < 0.0 || r < 0.0 {
            return None;
        }
        let (c, r) = (c as usize, r as usize);
        if c >= cols || r >= rows || std::mem::replace(&mut taken[r * cols + c], true) {
            return None;
        }
        out.push((c, r));
    }
    Some(out)
}

/// The convex hull (Andrew's monotone chain), counter-clockwise in x-right/y-up terms.
fn convex_hull(points: &[Vector2<f64>]) -> Vec<Vector2<f64>> {
    let mut p: Vec<Vector2<f64>> = points.to_vec();
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    let cross = |o: &Vector2<f64>, a: &Vector2<f64>, b: &Vector2<f64>| {
        (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
    };
    let mut hull: Vec<Vector2<f64>> = Vec::with_capacity(p.len() + 1);
    for pass in 0..2 {
        let start = hull.len();
        for q in &p {
            while hull.len() >= start + 2
                && cross(&hull[hull.len() - 2], &hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(*q);
        }
        hull.pop();
        if pass == 0 {
            p.reverse();
        }
    }
    hull
}

/// The square's corners refined by fitting lines to its sides (step 3), or `None` when a side
/// cannot be located.
fn refine_quad(p: &Plane, quad: &[Vector2<f64>; 4]) -> Option<[Vector2<f64>; 4]> {
    let mut q = *quad;
    for _ in 0..2 {
        let mut lines = [(Vector2::zeros(), 0.0); 4];
        for k in 0..4 {
            let (a, b) = (q[k], q[(k + 1) % 4]);
            lines[k] = fit_side(p, a, b)?;
        }
        let mut next = q;
        for k in 0..4 {
            let (n1, d1) = lines[(k + 3) % 4];
            let (n2, d2) = lines[k];
            let det = n1.x * n2.y - n1.y * n2.x;
            if det.abs() < 1e-6 {
                return None;
            }
            next[k] = Vector2::new((d1 * n2.y - d2 * n1.y) / det, (n1.x * d2 - n2.x * d1) / det);
            if (next[k] - quad[k]).norm() > 4.0 {
                return None;
            }
        }
        q = next;
    }
    Some(q)
}

/// The line n · x = d (|n| = 1) through the edge points along the middle 60% of side a → b of
/// a clockwise dark quadrilateral.
fn fit_side(p: &Plane, a: Vector2<f64>, b: Vector2<f64>) -> Option<(Vector2<f64>, f64)> {
    let along = b - a;
    let len = along.norm();
    if len < 4.0 {
        return None;
    }
    let t = along / len;
    // Outward normal of a clockwise (screen) polygon: to the left of a → b in x-right/y-down.
    let out = Vector2::new(t.y, -t.x);
    let n = ((0.6 * len) as usize).max(4);
    let mut pts = Vec::with_capacity(n);
    for i in 0..n {
        let s = 0.2 + 0.6 * (i as f64 + 0.5) / n as f64;
        let m = a + along * s;
        let inside = p.sample(&(m - out * 4.0))?;
        let outside = p.sample(&(m + out * 4.0))?;
        let mid = 0.5 * (inside + outside);
        if outside - inside < 10.0 {
            continue;
        }
        let mut prev = (-4.0, inside);
        let mut found = None;
        for k in -7..=8 {
            let o = f64::from(k) * 0.5;
            let v = p.sample(&(m + out * o))?;
            if prev.1 < mid && v >= mid {
                let f = f64::from((mid - prev.1) / (v - prev.1));
                found = Some(prev.0 + f * (o - prev.0));
                break;
            }
            prev = (o, v);
        }
        if let Some(o) = found {
            pts.push(m + out * o);
        }
    }
    if pts.len() < 3 {
        return None;
    }
    // Total least squares: the normal is the eigenvector of the smallest eigenvalue.
    let c = pts.iter().sum::<Vector2<f64>>() / pts.len() as f64;
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for q in &pts {
        let d = q - c;
        sxx += d.x * d.x;
        sxy += d.x * d.y;
        syy += d.y * d.y;
    }
    let angle = 0.5 * (2.0 * sxy).atan2(sxx - syy); // direction of the line
    let nrm = Vector2::new(-angle.sin(), angle.cos());
    Some((nrm, nrm.dot(&c)))
}
