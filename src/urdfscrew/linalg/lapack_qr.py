"""``numpy.linalg.qr(a)[0]`` without its Python wrapper: the same LAPACK calls, the same bits.

The companion of :mod:`urdfscrew.linalg.lapack_svd` for the orthonormal bases an analysis takes
of small matrices (the couples and directions of interpretable bases: QR of 6 x 2, 3 x 1),
where NumPy's wrapper (checks, type dispatch, the triangle ``R`` it also builds) costs about
twice the decomposition. :func:`qr_q` calls the generalised ufuncs ``numpy.linalg.qr`` calls
(``geqrf`` then ``orgqr``, through ``numpy.linalg._umath_linalg``) on a float64 copy made as
NumPy makes it, and returns its ``Q``. Any other input (not a float64 2-D array, empty, or a
NumPy without that module), or a ``Q`` that is not finite (an input that was not, or a failed
call), is done again by ``numpy.linalg.qr``, which returns its result or raises its
:class:`numpy.linalg.LinAlgError`.
"""

from __future__ import annotations

import math

import numpy as np

try:  # NumPy's own LAPACK bindings (numpy.linalg.qr calls these)
    from numpy.linalg import _umath_linalg as _gufuncs

    _QR_RAW, _QR_REDUCED = _gufuncs.qr_r_raw, _gufuncs.qr_reduced
except (ImportError, AttributeError):  # pragma: no cover - another NumPy layout
    _QR_RAW = _QR_REDUCED = None


def qr_q(a: np.ndarray) -> np.ndarray:
    """``numpy.linalg.qr(a)[0]`` (mode ``"reduced"``): shape (m, min(m, n)), the same bits.

    Args:
        a: shape (m, n).
    """
    if (_QR_RAW is None or type(a) is not np.ndarray or a.dtype != np.float64 or a.ndim != 2
            or a.size == 0):
        return np.linalg.qr(a)[0]
    work = a.astype(np.float64, copy=True)  # as NumPy copies it (its memory order kept)
    tau = _QR_RAW(work, signature="d->d")
    q = _QR_REDUCED(work, tau, signature="dd->d")
    if not math.isfinite(float(q.sum())):  # not finite, or failed: NumPy's own call
        return np.linalg.qr(a)[0]
    return q
