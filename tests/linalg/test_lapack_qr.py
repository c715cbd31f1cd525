"""``linalg.lapack_qr``: NumPy's QR without its wrapper gives NumPy's ``Q``, bit for bit."""

import numpy as np
import pytest

from urdfscrew.linalg.lapack_qr import qr_q


@pytest.mark.parametrize("shape", [(6, 2), (6, 3), (3, 1), (3, 3), (2, 6), (1, 3), (9, 4)])
def test_the_same_q_as_numpy(shape):
    a = np.random.default_rng(sum(shape)).standard_normal(shape)
    # C order, a transposed view (how the interpretable bases call it) and Fortran order
    for x in (a, a.T, np.asfortranarray(a)):
        q = qr_q(x)
        assert np.array_equal(q, np.linalg.qr(x)[0])
        k = min(x.shape)
        assert q.shape == (x.shape[0], k)
        assert np.allclose(q.T @ q, np.eye(k), atol=1e-14)  # orthonormal columns


@pytest.mark.filterwarnings("error")  # nothing said on stderr, as NumPy's own call
def test_rank_deficient_and_other_inputs_go_as_numpy():
    a = np.array([[1.0, 2.0], [2.0, 4.0], [0.0, 0.0]])  # rank 1: still NumPy's Q
    assert np.array_equal(qr_q(a), np.linalg.qr(a)[0])
    ints = np.array([[3, 0], [0, 4]])  # not float64: NumPy's own call
    assert np.array_equal(qr_q(ints), np.linalg.qr(ints)[0])
    nan = np.array([[np.nan, 1.0], [1.0, 2.0]])  # not finite: NumPy's own result
    assert np.array_equal(qr_q(nan), np.linalg.qr(nan)[0], equal_nan=True)
    x = np.zeros((3, 0))  # empty: NumPy's
    assert qr_q(x).shape == np.linalg.qr(x)[0].shape
