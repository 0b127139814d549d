//! `docam.hom`: the operators of Sec. 2 ([`hom`]) and the lines of Sec. 4 on numpy arrays, one
//! point (shape (n,)) or a batch (shape (N, n)), for points of dimension n = 1, 2 or 3. Where an
//! operator has no value (an ideal point, a point sent to infinity) the row is NaN.

use nalgebra::{Matrix3, Rotation3, SMatrix, SVector, Vector2, Vector3};
use numpy::IntoPyArray;
use numpy::ndarray::{Array1, Array2};
use pyo3::prelude::*;

use crate::convert::{float_array, matrix3, matrix3_to_array};
use crate::errors::{failed, value_error};

/// One row (shape (w,)) or a batch of rows (shape (N, w)) of an array argument.
struct Rows {
    data: Vec<f64>,
    width: usize,
    batch: Option<usize>,
}

impl Rows {
    fn of(value: &Bound<'_, PyAny>, name: &str) -> PyResult<Self> {
        let (data, shape) = float_array(value, name)?;
        match shape.as_slice() {
            [w] if *w > 0 => Ok(Rows {
                data,
                width: *w,
                batch: None,
            }),
            [n, w] if *w > 0 => Ok(Rows {
                data,
                width: *w,
                batch: Some(*n),
            }),
            _ => Err(value_error(format!(
                "{name} must be one point (shape (n,)) or a batch (shape (N, n)), got {shape:?}"
            ))),
        }
    }

    /// `of`, with rows of `width` entries.
    fn of_width(value: &Bound<'_, PyAny>, name: &str, width: usize) -> PyResult<Self> {
        let rows = Self::of(value, name)?;
        if rows.width != width {
            return Err(value_error(format!(
                "{name} must have {width} entries per row, got {}",
                rows.width
            )));
        }
        Ok(rows)
    }

    fn count(&self) -> usize {
        self.batch.unwrap_or(1)
    }

    fn row(&self, k: usize) -> &[f64] {
        &self.data[k * self.width..(k + 1) * self.width]
    }

    fn vector<const N: usize>(&self, k: usize) -> SVector<f64, N> {
        SVector::from_column_slice(self.row(k))
    }
}

/// The batch shape shared by two arguments (one row of either is broadcast).
fn common_batch(a: &Rows, b: &Rows) -> PyResult<Option<usize>> {
    match (a.batch, b.batch) {
        (Some(n), Some(m)) if n != m => Err(value_error(format!(
            "batches of {n} and {m} rows cannot be paired"
        ))),
        (n, m) => Ok(n.or(m)),
    }
}

/// Row `k` of `rows`, or its only row when it is not a batch.
fn pick(rows: &Rows, k: usize) -> usize {
    if rows.batch.is_some() { k } else { 0 }
}

/// An output of `width` entries per row (shape (width,) or (N, width); width 0 gives a scalar
/// per row: shape () or (N,)), filled by `fill(k, row)`.
fn output<'py>(
    py: Python<'py>,
    batch: Option<usize>,
    width: usize,
    mut fill: impl FnMut(usize, &mut [f64]),
) -> PyResult<Bound<'py, PyAny>> {
    let entries = width.max(1);
    let count = batch.unwrap_or(1);
    let mut data = vec![f64::NAN; count * entries];
    for (k, row) in data.chunks_exact_mut(entries).enumerate() {
        fill(k, row);
    }
    match (batch, width) {
        (None, 0) => Ok(data[0].into_pyobject(py)?.into_any()),
        (None, _) => Ok(Array1::from(data).into_pyarray(py).into_any()),
        (Some(n), _) => {
            let array = Array2::from_shape_vec((n, entries), data).map_err(value_error)?;
            if width == 0 {
                Ok(array
                    .into_shape_with_order(n)
                    .map_err(value_error)?
                    .into_pyarray(py)
                    .into_any())
            } else {
                Ok(array.into_pyarray(py).into_any())
            }
        }
    }
}

/// Runs `$body` with the const `$N` set to the point dimension `$n` (1 to 3).
macro_rules! with_dim {
    ($n:expr, $N:ident => $body:expr) => {
        match $n {
            1 => {
                const $N: usize = 1;
                $body
            }
            2 => {
                const $N: usize = 2;
                $body
            }
            3 => {
                const $N: usize = 3;
                $body
            }
            n => Err(value_error(format!(
                "points of dimension {n}: docam.hom works with points of dimension 1 to 3"
            ))),
        }
    };
}

/// Copies `v` into `row`.
fn put<const M: usize>(row: &mut [f64], v: &SVector<f64, M>) {
    row.copy_from_slice(v.as_slice());
}

/// H_s (Eq. 6): [x; s].
#[pyfunction]
#[pyo3(name = "H_s")]
fn h_s<'py>(py: Python<'py>, x: &Bound<'py, PyAny>, s: f64) -> PyResult<Bound<'py, PyAny>> {
    let x = Rows::of(x, "x")?;
    with_dim!(x.width, N => output(py, x.batch, N + 1, |k, row| {
        put(row, &hom::to_homogeneous_with(&x.vector::<N>(k), s));
    }))
}

/// H (Eq. 2): [x; 1].
#[pyfunction]
#[pyo3(name = "H")]
fn h<'py>(py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    h_s(py, x, 1.0)
}

/// H_0 (Eq. 4): [x; 0], the ideal point in the direction of x.
#[pyfunction]
#[pyo3(name = "H_0")]
fn h_0<'py>(py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    h_s(py, x, 0.0)
}

/// S (Eq. 3): the scale, the last entry of y.
#[pyfunction]
#[pyo3(name = "S")]
fn s<'py>(py: Python<'py>, y: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let y = Rows::of(y, "y")?;
    with_dim!(y.width - 1 , N => output(py, y.batch, 0, |k, row| {
        row[0] = hom::scale_of(&y.vector::<{ N + 1 }>(k));
    }))
}

/// H_0⁻¹ (Eq. 8): y without its last entry.
#[pyfunction]
#[pyo3(name = "H_0_inv")]
fn h_0_inv<'py>(py: Python<'py>, y: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let y = Rows::of(y, "y")?;
    with_dim!(y.width - 1, N => output(py, y.batch, N, |k, row| {
        put(row, &hom::truncate(&y.vector::<{ N + 1 }>(k)));
    }))
}

/// H_s⁻¹ (Eq. 9): s / S[y] · H_0⁻¹[y]; NaN for an ideal point (and for s = 0).
#[pyfunction]
#[pyo3(name = "H_s_inv")]
fn h_s_inv<'py>(py: Python<'py>, y: &Bound<'py, PyAny>, s: f64) -> PyResult<Bound<'py, PyAny>> {
    let y = Rows::of(y, "y")?;
    with_dim!(y.width - 1, N => output(py, y.batch, N, |k, row| {
        if let Some(x) = hom::from_homogeneous_with(&y.vector::<{ N + 1 }>(k), s) {
            put(row, &x);
        }
    }))
}

/// H⁻¹ (Eq. 9, s = 1): the point of y; NaN for an ideal point.
#[pyfunction]
#[pyo3(name = "H_inv")]
fn h_inv<'py>(py: Python<'py>, y: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    h_s_inv(py, y, 1.0)
}

/// Ξ_s (Eq. 13): diag(1, …, 1, s), (n+1)×(n+1), so that H_s[x] = Ξ_s H[x].
#[pyfunction]
#[pyo3(name = "Xi", signature = (s, n = 2))]
fn xi<'py>(py: Python<'py>, s: f64, n: usize) -> PyResult<Bound<'py, PyAny>> {
    with_dim!(n, N => {
        let m: SMatrix<f64, { N + 1 }, { N + 1 }> = hom::xi::<nalgebra::Const<N>>(s);
        let array = Array2::from_shape_fn((N + 1, N + 1), |(r, c)| m[(r, c)]);
        Ok(array.into_pyarray(py).into_any())
    })
}

/// Whether y is an ideal point (Eq. 5): |S[y]| ≤ tol · ‖H_0⁻¹[y]‖.
#[pyfunction]
#[pyo3(signature = (y, tol = 1e-12))]
fn is_ideal<'py>(py: Python<'py>, y: &Bound<'py, PyAny>, tol: f64) -> PyResult<Bound<'py, PyAny>> {
    let y = Rows::of(y, "y")?;
    let flags: Vec<bool> = with_dim!(y.width - 1, N => Ok((0..y.count())
        .map(|k| hom::is_ideal(&y.vector::<{ N + 1 }>(k), tol))
        .collect()))?;
    match y.batch {
        None => Ok(flags[0].into_pyobject(py)?.to_owned().into_any()),
        Some(_) => Ok(Array1::from(flags).into_pyarray(py).into_any()),
    }
}

/// The (n+1)×(n+1) matrix M and its point dimension n.
fn square(m: &Bound<'_, PyAny>) -> PyResult<(Vec<f64>, usize)> {
    let (data, shape) = float_array(m, "M")?;
    match shape.as_slice() {
        [a, b] if a == b && *a >= 2 => Ok((data, a - 1)),
        _ => Err(value_error(format!(
            "M must be a square (n+1)×(n+1) matrix, got shape {shape:?}"
        ))),
    }
}

/// P_{M,s} (Eq. 15): H_s⁻¹[M H_s[x]]; NaN where x is sent to infinity.
#[pyfunction]
#[pyo3(name = "P_s")]
#[allow(non_snake_case)]
fn p_s<'py>(
    py: Python<'py>,
    M: &Bound<'py, PyAny>,
    x: &Bound<'py, PyAny>,
    s: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let (m, n) = square(M)?;
    let x = Rows::of_width(x, "x", n)?;
    with_dim!(n, N => {
        let m = SMatrix::<f64, { N + 1 }, { N + 1 }>::from_row_slice(&m);
        output(py, x.batch, N, |k, row| {
            if let Some(p) = hom::project_with(&m, &x.vector::<N>(k), s) {
                put(row, &p);
            }
        })
    })
}

/// P_M (Eq. 14): H⁻¹[M H[x]]; NaN where x is sent to infinity.
#[pyfunction]
#[pyo3(name = "P")]
#[allow(non_snake_case)]
fn p<'py>(
    py: Python<'py>,
    M: &Bound<'py, PyAny>,
    x: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    p_s(py, M, x, 1.0)
}

/// P_{M,s}⁻¹ = P_{M⁻¹,s} (Eq. 17); DocamError for a singular M.
#[pyfunction]
#[pyo3(name = "P_s_inv")]
#[allow(non_snake_case)]
fn p_s_inv<'py>(
    py: Python<'py>,
    M: &Bound<'py, PyAny>,
    x: &Bound<'py, PyAny>,
    s: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let (m, n) = square(M)?;
    let x = Rows::of_width(x, "x", n)?;
    with_dim!(n, N => {
        let m = SMatrix::<f64, { N + 1 }, { N + 1 }>::from_row_slice(&m);
        if m.try_inverse().is_none() {
            return Err(failed("M is singular: P_M has no inverse"));
        }
        output(py, x.batch, N, |k, row| {
            if let Some(p) = hom::project_inverse_with(&m, &x.vector::<N>(k), s) {
                put(row, &p);
            }
        })
    })
}

/// The line through two points of the plane (Eq. 33): H[x1] × H[x2].
#[pyfunction]
fn line_through<'py>(
    py: Python<'py>,
    x1: &Bound<'py, PyAny>,
    x2: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    binary(py, x1, x2, ("x1", "x2"), 2, 3, |a, b, row| {
        put(
            row,
            &hom::line_through(
                &Vector2::from_column_slice(a),
                &Vector2::from_column_slice(b),
            ),
        );
    })
}

/// The line through two homogeneous points (Eq. 33): y1 × y2.
#[pyfunction]
fn join<'py>(
    py: Python<'py>,
    y1: &Bound<'py, PyAny>,
    y2: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    binary(py, y1, y2, ("y1", "y2"), 3, 3, |a, b, row| {
        put(
            row,
            &hom::join(
                &Vector3::from_column_slice(a),
                &Vector3::from_column_slice(b),
            ),
        );
    })
}

/// The homogeneous meet of two lines (Eq. 34): l1 × l2 (ideal for parallel lines).
#[pyfunction]
fn meet<'py>(
    py: Python<'py>,
    l1: &Bound<'py, PyAny>,
    l2: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    binary(py, l1, l2, ("l1", "l2"), 3, 3, |a, b, row| {
        put(
            row,
            &hom::meet(
                &Vector3::from_column_slice(a),
                &Vector3::from_column_slice(b),
            ),
        );
    })
}

/// The point where two lines cross (Eq. 35): H⁻¹[l1 × l2]; NaN for parallel lines.
#[pyfunction]
fn intersection<'py>(
    py: Python<'py>,
    l1: &Bound<'py, PyAny>,
    l2: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    binary(py, l1, l2, ("l1", "l2"), 3, 2, |a, b, row| {
        if let Some(x) = hom::intersection(
            &Vector3::from_column_slice(a),
            &Vector3::from_column_slice(b),
        ) {
            put(row, &x);
        }
    })
}

/// Whether two lines are parallel (Eq. 36), within a relative tolerance.
#[pyfunction]
#[pyo3(signature = (l1, l2, tol = 1e-12))]
fn are_parallel<'py>(
    py: Python<'py>,
    l1: &Bound<'py, PyAny>,
    l2: &Bound<'py, PyAny>,
    tol: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let (a, b) = (Rows::of_width(l1, "l1", 3)?, Rows::of_width(l2, "l2", 3)?);
    let batch = common_batch(&a, &b)?;
    let flags: Vec<bool> = (0..batch.unwrap_or(1))
        .map(|k| {
            hom::are_parallel(
                &Vector3::from_column_slice(a.row(pick(&a, k))),
                &Vector3::from_column_slice(b.row(pick(&b, k))),
                tol,
            )
        })
        .collect();
    match batch {
        None => Ok(flags[0].into_pyobject(py)?.to_owned().into_any()),
        Some(_) => Ok(Array1::from(flags).into_pyarray(py).into_any()),
    }
}

/// The line l + δ H[0_2] (Eq. 36), parallel to l.
#[pyfunction]
fn parallel_line<'py>(
    py: Python<'py>,
    l: &Bound<'py, PyAny>,
    delta: f64,
) -> PyResult<Bound<'py, PyAny>> {
    unary(py, l, "l", 3, |v, row| {
        put(row, &hom::parallel_line(&v, delta))
    })
}

/// The ideal point of a line (Eq. 44, 47): [−l2, l1, 0] = l × l_∞.
#[pyfunction]
fn ideal_point<'py>(py: Python<'py>, l: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    unary(py, l, "l", 3, |v, row| put(row, &hom::ideal_point(&v)))
}

/// The direction of a line (Eq. 48): H_0⁻¹[l × l_∞].
#[pyfunction]
fn line_direction<'py>(py: Python<'py>, l: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    unary(py, l, "l", 2, |v, row| put(row, &hom::line_direction(&v)))
}

/// The image of the line l under the 2-D projection Π (Eq. 59): Π⁻ᵀ l; DocamError for a
/// singular Π.
#[pyfunction]
#[allow(non_snake_case)]
fn transform_line<'py>(
    py: Python<'py>,
    Pi: &Bound<'py, PyAny>,
    l: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let pi = matrix3(Pi, "Pi")?;
    if pi.try_inverse().is_none() {
        return Err(failed("Pi is singular: it maps no line to a line"));
    }
    unary(py, l, "l", 3, |v, row| {
        if let Some(m) = hom::transform_line(&pi, &v) {
            put(row, &m);
        }
    })
}

/// Π_2 = [q_1 q_2 s] (Eq. 54), the reference plane of the rotation q and the origin s.
#[pyfunction]
fn reference_plane<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    s: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
    let q = matrix3(q, "q")?;
    if !((q.transpose() * q - Matrix3::identity()).amax() < 1e-9 && q.determinant() > 0.0) {
        return Err(value_error(
            "q must be a rotation matrix (orthonormal, det 1)",
        ));
    }
    let s = Rows::of_width(s, "s", 3)?;
    if s.batch.is_some() {
        return Err(value_error("s must be one point, shape (3,)"));
    }
    let q = Rotation3::from_matrix_unchecked(q);
    Ok(matrix3_to_array(
        py,
        &hom::reference_plane(&q, &s.vector::<3>(0)),
    ))
}

/// m_∞ = Π⁻ᵀ l_∞ (Eq. 67), the horizon of the plane Π; NaN for a singular Π.
#[pyfunction]
#[allow(non_snake_case)]
fn horizon<'py>(py: Python<'py>, Pi: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let pi = matrix3(Pi, "Pi")?;
    output(py, None, 3, |_, row| {
        if let Some(m) = hom::horizon(&pi) {
            put(row, &m);
        }
    })
}

/// A map of rows of 3 entries (lines, homogeneous points) to rows of `width`.
fn unary<'py>(
    py: Python<'py>,
    value: &Bound<'py, PyAny>,
    name: &str,
    width: usize,
    f: impl Fn(Vector3<f64>, &mut [f64]),
) -> PyResult<Bound<'py, PyAny>> {
    let rows = Rows::of_width(value, name, 3)?;
    output(py, rows.batch, width, |k, row| f(rows.vector::<3>(k), row))
}

/// A map of pairs of rows of `input` entries (one of either broadcast) to rows of `width`.
fn binary<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
    names: (&str, &str),
    input: usize,
    width: usize,
    f: impl Fn(&[f64], &[f64], &mut [f64]),
) -> PyResult<Bound<'py, PyAny>> {
    let (a, b) = (
        Rows::of_width(a, names.0, input)?,
        Rows::of_width(b, names.1, input)?,
    );
    let batch = common_batch(&a, &b)?;
    output(py, batch, width, |k, row| {
        f(a.row(pick(&a, k)), b.row(pick(&b, k)), row)
    })
}

pub fn register(parent: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = parent.py();
    let m = PyModule::new(py, "hom")?;
    m.add(
        "__doc__",
        "The operators of homogeneous coordinates (Sec. 2, Table 1) and the lines of the plane \
         (Sec. 4) on numpy arrays: one point (shape (n,)) or a batch (shape (N, n)), n = 1 to 3. \
         Where an operator has no value (an ideal point, a point sent to infinity) the row is NaN.",
    )?;
    for f in [
        wrap_pyfunction!(h, &m)?,
        wrap_pyfunction!(h_s, &m)?,
        wrap_pyfunction!(h_0, &m)?,
        wrap_pyfunction!(s, &m)?,
        wrap_pyfunction!(h_inv, &m)?,
        wrap_pyfunction!(h_s_inv, &m)?,
        wrap_pyfunction!(h_0_inv, &m)?,
        wrap_pyfunction!(xi, &m)?,
        wrap_pyfunction!(is_ideal, &m)?,
        wrap_pyfunction!(p, &m)?,
        wrap_pyfunction!(p_s, &m)?,
        wrap_pyfunction!(p_s_inv, &m)?,
        wrap_pyfunction!(line_through, &m)?,
        wrap_pyfunction!(join, &m)?,
        wrap_pyfunction!(meet, &m)?,
        wrap_pyfunction!(intersection, &m)?,
        wrap_pyfunction!(are_parallel, &m)?,
        wrap_pyfunction!(parallel_line, &m)?,
        wrap_pyfunction!(ideal_point, &m)?,
        wrap_pyfunction!(line_direction, &m)?,
        wrap_pyfunction!(transform_line, &m)?,
        wrap_pyfunction!(reference_plane, &m)?,
        wrap_pyfunction!(horizon, &m)?,
    ] {
        m.add_function(f)?;
    }
    let l_inf = hom::LINE_AT_INFINITY;
    m.add("LINE_AT_INFINITY", (l_inf.x, l_inf.y, l_inf.z))?;
    parent.add_submodule(&m)?;
    Ok(())
}
