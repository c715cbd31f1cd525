"""``numpy.linalg.svd`` without its Python wrapper: the same LAPACK call, the same bits.

An analysis decomposes some fifty small matrices (5 x 6 and the like), where the wrapper's
checks, type dispatch and floating-point error context cost about as much as the
decomposition itself. :func:`svd` calls the generalised ufunc that ``numpy.linalg.svd`` calls
(``gesdd`` through ``numpy.linalg._umath_linalg``), on finite float64 arrays, and returns what
it returns. Where the decomposition fails (LAPACK did not converge: its singular values are
then not finite) it is done again by ``numpy.linalg.svd``, which raises its
:class:`numpy.linalg.LinAlgError`. Any other input (not float64, empty, not finite, or a NumPy
without that module) goes to ``numpy.linalg.svd`` directly.
"""

from __future__ import annotations

import math

import numpy as np

try:  # NumPy's own LAPACK bindings (numpy.linalg.svd calls these)
    from numpy.linalg import _umath_linalg as _gufuncs

    _FULL, _THIN, _VALUES = _gufuncs.svd_f, _gufuncs.svd_s, _gufuncs.svd
except (ImportError, AttributeError):  # pragma: no cover - another NumPy layout
    _FULL = _THIN = _VALUES = None


def svd(a: np.ndarray, full_matrices: bool = True, compute_uv: bool = True):
    """``numpy.linalg.svd(a, full_matrices, compute_uv)`` (the same values, bit for bit).

    Args:
        a: shape (..., m, n).
        full_matrices, compute_uv: as NumPy's.

    Returns:
        ``(u, s, vt)``, or ``s`` without ``compute_uv``, as NumPy's.

    Raises:
        numpy.linalg.LinAlgError: the decomposition did not converge (NumPy's error).
    """
    if (_FULL is None or type(a) is not np.ndarray or a.dtype != np.float64 or a.ndim < 2
            or a.size == 0 or not math.isfinite(float(a.sum()))):
        return np.linalg.svd(a, full_matrices=full_matrices, compute_uv=compute_uv)
    if compute_uv:
        u, s, vt = (_FULL if full_matrices else _THIN)(a, signature="d->ddd")
    else:
        s = _VALUES(a, signature="d->d")
    if not math.isfinite(float(s.sum())):  # failed: NumPy's own call raises its error
        return np.linalg.svd(a, full_matrices=full_matrices, compute_uv=compute_uv)
    return (u, s, vt) if compute_uv else s
