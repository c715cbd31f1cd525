"""The common point of a system's lines (urdfscrew.screws.interpretation.common_point).

Derivations here: a line (s ; p × s) passes through P when its moment about P vanishes,
X
absorb; the point is the minimum-norm least-squares P of those rows.
"""

import numpy as np

from urdfscrew.screws.interpretation import common_point


def test_three_lines_through_a_point_meet_there():
    # Lines through P = (0.2, -0.1, 0.3) along x, y and (1, 1, 1)/sqrt(3): the point is P.
    p = np.array([0.2, -0.1, 0.3])
    dirs = np.array([[1.0, 0, 0], [0, 1.0, 0], np.ones(3) / np.sqrt(3)])
    rows = np.array([np.r_[s, np.cross(p, s)] for s in dirs])
    np.testing.assert_allclose(common_point(rows, np.zeros((0, 3)), 1e-9), p, atol=1e-12)


def test_a_planar_motions_z_line_beside_its_in_plane_couples_takes_the_frame_centre():
    # A planar motion: a rotation about a z-line through (0.2, -0.1, 0) and translations along
    # x and y. The couples move the line anywhere in the plane, so every point is common: the
    # projected rows (I - Σ c cᵀ) skew(z) vanish, and the minimum-norm point is the origin of
    # the frame. Computed bases carry round-off (1e-16 here) in the directions: the point
    # must not be that round-off divided by round-off (it was about 0.1 to 0.2 before).
    rng = np.random.default_rng(0)
    p0 = np.array([0.2, -0.1, 0.0])
    for _ in range(5):
        cd = np.array([[1.0, 0, 0], [0, 1.0, 0]]) + rng.normal(size=(2, 3)) * 1e-16
        cd = np.linalg.qr(cd.T)[0].T  # orthonormal, as the callers pass them
        s = np.array([0, 0, 1.0]) + rng.normal(size=3) * 1e-16
        p = common_point(np.array([np.r_[s, np.cross(p0, s)]]), cd, 1e-9)
        np.testing.assert_allclose(p, np.zeros(3), atol=1e-12)
