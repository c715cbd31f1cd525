"""``linalg.lapack_svd``: NumPy's SVD without its wrapper gives NumPy's values, bit for bit."""

import numpy as np
import pytest

from urdfscrew.linalg.lapack_svd import svd


@pytest.mark.parametrize("shape", [(5, 6), (6, 5), (3, 3), (1, 6), (6, 1), (66, 69),
                                   (1, 5, 6), (4, 2, 3)])
def test_the_same_decomposition_as_numpy(shape):
    a = np.random.default_rng(sum(shape)).standard_normal(shape)
    for full in (True, False):
        ours, theirs = svd(a, full_matrices=full), np.linalg.svd(a, full_matrices=full)
        assert all(np.array_equal(x, y) for x, y in zip(ours, theirs, strict=True))
    assert np.array_equal(svd(a, compute_uv=False), np.linalg.svd(a, compute_uv=False))


def test_what_numpy_refuses_it_refuses_and_other_inputs_go_to_numpy():
    with pytest.raises(np.linalg.LinAlgError):
        svd(np.array([[np.nan, 1.0], [1.0, 2.0]]))
    empty = svd(np.zeros((0, 6)))
    assert empty[1].shape == (0,) and empty[2].shape == (6, 6)
    ints = np.array([[3, 0], [0, 4]])  # not float64: NumPy's own call, singular values 4, 3
    assert np.array_equal(svd(ints, compute_uv=False), [4.0, 3.0])
