"""The operators of homogeneous coordinates (Sec. 2, Table 1) and the lines of the plane
(Sec. 4) on numpy arrays: one point (shape (n,)) or a batch (shape (N, n)), n = 1 to 3. Where an
operator has no value (an ideal point, a point sent to infinity) the row is NaN."""

from typing import Union

import numpy as np
import numpy.typing as npt

_FloatArray = npt.NDArray[np.float64]
_ArrayLike = npt.ArrayLike

LINE_AT_INFINITY: tuple[float, float, float]

def H(x: _ArrayLike) -> _FloatArray:
    """H[x] = [x; 1] (Eq. 2)."""
def H_s(x: _ArrayLike, s: float) -> _FloatArray:
    """H_s[x] = [x; s] (Eq. 6)."""
def H_0(x: _ArrayLike) -> _FloatArray:
    """H_0[x] = [x; 0] (Eq. 4)."""
def S(y: _ArrayLike) -> Union[float, _FloatArray]:
    """S[y], the last entry (Eq. 3)."""
def H_inv(y: _ArrayLike) -> _FloatArray:
    """H⁻¹[y] (Eq. 9, s = 1); NaN for an ideal point."""
def H_s_inv(y: _ArrayLike, s: float) -> _FloatArray:
    """H_s⁻¹[y] = s / S[y] · H_0⁻¹[y] (Eq. 9); NaN for an ideal point."""
def H_0_inv(y: _ArrayLike) -> _FloatArray:
    """H_0⁻¹[y], y without its last entry (Eq. 8)."""
def Xi(s: float, n: int = 2) -> _FloatArray:
    """Ξ_s = diag(1, …, 1, s), (n+1)×(n+1) (Eq. 13)."""
def is_ideal(y: _ArrayLike, tol: float = 1e-12) -> Union[bool, npt.NDArray[np.bool_]]:
    """Whether y is an ideal point (Eq. 5), within a relative tolerance."""
def P(M: _ArrayLike, x: _ArrayLike) -> _FloatArray:
    """P_M[x] = H⁻¹[M H[x]] (Eq. 14)."""
def P_s(M: _ArrayLike, x: _ArrayLike, s: float) -> _FloatArray:
    """P_{M,s}[x] = H_s⁻¹[M H_s[x]] (Eq. 15)."""
def P_s_inv(M: _ArrayLike, x: _ArrayLike, s: float) -> _FloatArray:
    """P_{M,s}⁻¹ = P_{M⁻¹,s} (Eq. 17); DocamError for a singular M."""
def line_through(x1: _ArrayLike, x2: _ArrayLike) -> _FloatArray:
    """l = H[x1] × H[x2] (Eq. 33)."""
def join(y1: _ArrayLike, y2: _ArrayLike) -> _FloatArray:
    """l = y1 × y2 (Eq. 33)."""
def meet(l1: _ArrayLike, l2: _ArrayLike) -> _FloatArray:
    """λ H[x] = l1 × l2 (Eq. 34)."""
def intersection(l1: _ArrayLike, l2: _ArrayLike) -> _FloatArray:
    """x = H⁻¹[l1 × l2] (Eq. 35); NaN for parallel lines."""
def are_parallel(
    l1: _ArrayLike, l2: _ArrayLike, tol: float = 1e-12
) -> Union[bool, npt.NDArray[np.bool_]]:
    """Whether the lines are parallel (Eq. 36)."""
def parallel_line(l: _ArrayLike, delta: float) -> _FloatArray:
    """l + δ H[0_2] (Eq. 36)."""
def ideal_point(l: _ArrayLike) -> _FloatArray:
    """ψ = [−l2, l1, 0] = l × l_∞ (Eq. 44, 47)."""
def line_direction(l: _ArrayLike) -> _FloatArray:
    """λ d = H_0⁻¹[l × l_∞] (Eq. 48)."""
def transform_line(Pi: _ArrayLike, l: _ArrayLike) -> _FloatArray:
    """m = Π⁻ᵀ l (Eq. 59); DocamError for a singular Π."""
def reference_plane(q: _ArrayLike, s: _ArrayLike) -> _FloatArray:
    """Π_2 = [q_1 q_2 s] (Eq. 54) of a rotation q and an origin s."""
def horizon(Pi: _ArrayLike) -> _FloatArray:
    """m_∞ = Π⁻ᵀ l_∞ (Eq. 67); NaN for a singular Π."""
