//! The error type of chessboard and square-grid detection.

use super::BoardSize;

/// Why no board was returned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ChessboardError {
    /// A board size that is not `COLUMNSxROWS` with both numbers in 3..=200 (inner corners for a
    /// chessboard, squares for a square grid).
    #[error("invalid board size {0:?}: expected COLUMNSxROWS, e.g. 9x6, each from 3 to 200")]
    InvalidSize(String),
    /// An option outside its documented range.
    #[error("option {name} = {value} is out of range")]
    InvalidOption {
        /// The option's field name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The image is too small to hold a board (its working copy's shorter side is under 16
    /// pixels).
    #[error("an image of {width}×{height} pixels is too small for board detection")]
    ImageTooSmall {
        /// The width (pixels).
        width: u32,
        /// The height (pixels).
        height: u32,
    },
    /// Nothing in the image looks like a corner of a board: it is blank, too dark or of too
    /// little contrast.
    #[error("no board corners in the image (blank, too dark or too little contrast)")]
    NoCorners,
    /// Corners were found, but no complete board of the requested size: the board is missing,
    /// partly outside the frame or hidden, or has another size.
    #[error(
        "no complete {wanted} board found{}",
        largest.map_or(String::new(), |l| format!(" (the largest grid found is {l}; a board partly out of the frame or hidden is refused)"))
    )]
    NotFound {
        /// The size asked for.
        wanted: BoardSize,
        /// The largest grid found instead (columns × rows as it was found), if any.
        largest: Option<BoardSize>,
    },
    /// A grid of squares ([`find_square_grid`](super::find_square_grid)) needs every square
    /// found, and a different number of dark squares was.
    #[error("found {found} dark squares, the grid needs {wanted}")]
    SquareCount {
        /// Squares found.
        found: usize,
        /// Squares the grid has (columns · rows).
        wanted: usize,
    },
    /// The right number of squares was found but they do not lie on a grid of the requested
    /// size (every centre within 0.3 of a distinct grid position under one homography).
    #[error("the {found} squares found do not form a {wanted} grid")]
    NotAGrid {
        /// Squares found.
        found: usize,
        /// The grid size asked for (squares).
        wanted: BoardSize,
    },
}
