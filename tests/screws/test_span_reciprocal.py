"""ScrewSystem.from_normalised_rows(..., span_reciprocal=True): the reciprocal from the same SVD.

Reciprocity is checked from its definition (``x ∘ y = x_s · y_0 + y_s · x_0 = 0`` for every
member pair, in the normalised frame the rows are in), the order from ``6 − order``, and the
span against the reciprocal the system computes on its own (equal projectors): the shortcut
may give another orthonormal basis, never another space.
"""

from __future__ import annotations

import numpy as np

from urdfscrew.screws.systems import Scale, ScrewSystem


def recip(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The reciprocal products of every row of a with every row of b."""
    return a[:, :3] @ b[:, 3:].T + a[:, 3:] @ b[:, :3].T


def test_the_reciprocal_from_the_same_svd_is_the_reciprocal_span():
    rng = np.random.default_rng(5)
    scale = Scale.given(1.0)
    for k in (1, 3, 4, 5):
        rows = rng.normal(size=(k, 6))
        if k == 4:
            rows[3] = rows[0] - 2.0 * rows[1]  # a dependent row: order 3
        shortcut = ScrewSystem.from_normalised_rows(rows, scale, span_reciprocal=True)
        plain = ScrewSystem.from_normalised_rows(rows, scale)
        w, w0 = shortcut.reciprocal(), plain.reciprocal()
        order = 3 if k == 4 else k
        assert shortcut.order == plain.order == order
        assert w.order == 6 - order
        assert np.abs(recip(rows, w.normalised_basis)).max() < 1e-12
        b, b0 = w.normalised_basis, w0.normalised_basis
        assert np.allclose(b @ b.T, np.eye(6 - order), atol=1e-12)
        assert np.allclose(b.T @ b, b0.T @ b0, atol=1e-12)
