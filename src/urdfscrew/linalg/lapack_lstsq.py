"""``numpy.linalg.lstsq(a, b, rcond)[0]`` without its Python wrapper: the same LAPACK call and bits.

The companion of :mod:`urdfscrew.linalg.lapack_svd` for the least-squares points of
interpretable bases (the common point of a screw system's lines: 3 to 9 rows, 3 unknowns),
where NumPy's wrapper (checks, type dispatch, residuals and rank it also returns, the
floating-point error context) costs about the decomposition. :func:`lstsq` calls the
generalised ufunc ``numpy.linalg.lstsq`` calls (``gelsd`` through
``numpy.linalg._umath_linalg``) with the same arguments, and returns its solution. Any other
input (not float64 arrays of shapes (m, n) and (m,), empty, or a NumPy without that module),
or a solution that is not finite (an input that was not, or a failed call), is done again by
``numpy.linalg.lstsq``, which returns its result or raises its
:class:`numpy.linalg.LinAlgError`.
"""

from __future__ import annotations

import math

import numpy as np

try:  # NumPy's own LAPACK bindings (numpy.linalg.lstsq calls this)
    from numpy.linalg import _umath_linalg as _gufuncs

    _LSTSQ = _gufuncs.lstsq
except (ImportError, AttributeError):  # pragma: no cover - another NumPy layout
    _LSTSQ = None


def lstsq(a: np.ndarray, b: np.ndarray, rcond: float | None) -> np.ndarray:
    """``numpy.linalg.lstsq(a, b, rcond=rcond)[0]`` for a vector ``b``: shape (n,), same bits.

    Args:
        a: shape (m, n).
        b: shape (m,).
        rcond: the cut-off of small singular values, relative to the largest (NumPy's; None:
            NumPy's default, by NumPy's own call).
    """
    if (_LSTSQ is None or type(a) is not np.ndarray or type(b) is not np.ndarray
            or a.dtype != np.float64 or b.dtype != np.float64 or a.ndim != 2 or b.ndim != 1
            or a.size == 0 or b.shape[0] != a.shape[0] or rcond is None):
        return np.linalg.lstsq(a, b, rcond=rcond)[0]
    with np.errstate(invalid="ignore", over="ignore", divide="ignore", under="ignore"):
        x = _LSTSQ(a, b[:, None], float(rcond), signature="ddd->ddid")[0]
    x = x[:, 0].copy()
    if not math.isfinite(float(x.sum())):  # not finite, or failed: NumPy's own call
        return np.linalg.lstsq(a, b, rcond=rcond)[0]
    return x
