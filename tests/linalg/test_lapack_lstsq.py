"""``linalg.lapack_lstsq``: NumPy's least squares without its wrapper, bit for bit."""

import numpy as np
import pytest

from urdfscrew.linalg.lapack_lstsq import lstsq


@pytest.mark.parametrize("shape", [(3, 3), (6, 3), (9, 3), (2, 3), (5, 2)])
@pytest.mark.parametrize("rcond", [1e-9, 1e-12, None])
def test_the_same_solution_as_numpy(shape, rcond):
    rng = np.random.default_rng(sum(shape))
    a, b = rng.standard_normal(shape), rng.standard_normal(shape[0])
    a_rank1 = np.outer(rng.standard_normal(shape[0]), rng.standard_normal(shape[1]))
    for x in (a, a_rank1, np.asfortranarray(a), a.T.copy().T):
        assert np.array_equal(lstsq(x, b, rcond), np.linalg.lstsq(x, b, rcond=rcond)[0])


@pytest.mark.filterwarnings("error")  # nothing said on stderr, as NumPy's own call
def test_what_it_solves_and_other_inputs_go_to_numpy():
    # The skew matrix of z (rank 2): z x p = (-p_y, p_x, 0) = (0.2, 0.3, 0) holds for
    # p = (0.3, -0.2, t), and the minimum-norm solution has t = 0.
    skew = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    p = lstsq(skew, np.array([0.2, 0.3, 0.0]), 1e-9)
    assert np.allclose(p, [0.3, -0.2, 0.0], atol=1e-15)
    ints = np.array([[2, 0], [0, 4]])  # not float64: NumPy's own call
    assert np.array_equal(lstsq(ints, np.array([2.0, 2.0]), 1e-9), [1.0, 0.5])
    nan = np.array([[np.nan, 1.0], [1.0, 2.0]])  # not finite: NumPy's result or its error
    try:
        expected = np.linalg.lstsq(nan, np.ones(2), rcond=1e-9)[0]
    except np.linalg.LinAlgError:
        with pytest.raises(np.linalg.LinAlgError):
            lstsq(nan, np.ones(2), 1e-9)
    else:
        assert np.array_equal(lstsq(nan, np.ones(2), 1e-9), expected, equal_nan=True)
