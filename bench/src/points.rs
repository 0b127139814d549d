//! The point-set file written by bench/homography.py: the 8-byte magic `DOCAMPT1`, the number of
//! sets and the number of points per set (each a little-endian u64), then for every set and point
//! the little-endian f64 quadruple (src x, src y, dst x, dst y).

use std::path::Path;

use nalgebra::Vector2;
use thiserror::Error;

/// The magic bytes that open a point-set file.
const MAGIC: &[u8; 8] = b"DOCAMPT1";

/// One set of correspondences: `dst[i]` is the observed image of `src[i]`.
pub struct PointSet {
    /// Points in the source plane (the page, millimetres).
    pub src: Vec<Vector2<f64>>,
    /// Their observed images (pixels).
    pub dst: Vec<Vector2<f64>>,
}

/// Why a point-set file could not be read.
#[derive(Debug, Error)]
pub enum PointsError {
    /// The file could not be read at all.
    #[error("cannot read point sets {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file does not start with the magic bytes and the two counts.
    #[error("{path} is not a docam point-set file (missing magic or header)")]
    BadHeader {
        /// The file.
        path: String,
    },
    /// The header's counts do not match the file's length, or are zero.
    #[error(
        "{path}: header says {sets} sets of {points} points, but the file holds {bytes} bytes of data"
    )]
    BadLength {
        /// The file.
        path: String,
        /// Sets announced by the header.
        sets: u64,
        /// Points per set announced by the header.
        points: u64,
        /// Bytes found after the header.
        bytes: usize,
    },
}

/// Reads every set of a point-set file.
pub fn read(path: &Path) -> Result<Vec<PointSet>, PointsError> {
    let name = || path.display().to_string();
    let bytes = std::fs::read(path).map_err(|source| PointsError::Io {
        path: name(),
        source,
    })?;
    let (header, body) = bytes
        .split_first_chunk::<24>()
        .ok_or_else(|| PointsError::BadHeader { path: name() })?;
    let (magic, counts) = header.split_at(8);
    if magic != MAGIC {
        return Err(PointsError::BadHeader { path: name() });
    }
    let (sets_bytes, points_bytes) = counts.split_at(8);
    let count = |b: &[u8]| b.try_into().map(u64::from_le_bytes).ok();
    let (sets, points) = count(sets_bytes)
        .zip(count(points_bytes))
        .ok_or_else(|| PointsError::BadHeader { path: name() })?;
    let bad_length = || PointsError::BadLength {
        path: name(),
        sets,
        points,
        bytes: body.len(),
    };

    let expected = sets
        .checked_mul(points)
        .and_then(|n| n.checked_mul(32))
        .and_then(|n| usize::try_from(n).ok())
        .ok_or_else(bad_length)?;
    let per_set = usize::try_from(points).map_err(|_| bad_length())?;
    if expected != body.len() || per_set == 0 {
        return Err(bad_length());
    }

    let (words, _) = body.as_chunks::<8>();
    let values: Vec<f64> = words.iter().map(|w| f64::from_le_bytes(*w)).collect();
    let (quads, _) = values.as_chunks::<4>();
    Ok(quads
        .chunks_exact(per_set)
        .map(|set| PointSet {
            src: set
                .iter()
                .map(|[sx, sy, _, _]| Vector2::new(*sx, *sy))
                .collect(),
            dst: set
                .iter()
                .map(|[_, _, dx, dy]| Vector2::new(*dx, *dy))
                .collect(),
        })
        .collect())
}
