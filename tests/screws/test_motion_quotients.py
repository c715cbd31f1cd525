"""Quotients of screw systems: the simplest representative of each gained freedom.

Every case is built from screws whose quotient is known exactly (derivations in the comments).
"""

import numpy as np

import urdfscrew as us
from parallel_geometry import couple, is_line_through, line, same_screw
from urdfscrew.screws.motion_quotients import limit_subsystem, quotient_representatives

X, Y, Z = np.eye(3)
C0 = np.array([0.2, -0.1, 0.3])


def test_translation_gained_beyond_the_rotations_about_a_point():
    # H = rotations about C0 ⊕ translation z, G = rotations about C0: the class of the couple z
    # (H ∩ couples = {z}, G ∩ couples = {0}), whatever basis H is given in.
    mix = [line(X, C0) + 0.7 * couple(Z), line(Y, C0) - 0.2 * couple(Z), line(Z, C0), couple(Z)]
    here = us.ScrewSystem(mix)
    generic = us.ScrewSystem([line(e, C0) for e in (X, Y, Z)])
    (g,) = quotient_representatives(here, generic)
    assert g.kind == "couple" and same_screw(g.vector, couple(Z), tol=1e-12)


def test_rotation_gained_is_the_line_through_the_common_point_orthogonal_to_the_generic_ones():
    # H = lines through P ⊕ translation z (reciprocal of a planar pencil through P in z = c);
    # G = rotations about the lines through P along a and z, translation z. No translation is
    # gained (both hold z); the directions of H are R³, those of G span{a, z}: the gained
    # direction is z × a, and the member of H with that direction of zero pitch nearest P is
    # the line through P itself (adding the couple z moves it within the plane).
    p = np.array([0.4, 0.1, 0.35])
    a = np.array([np.cos(0.3), np.sin(0.3), 0.0])
    here = us.ScrewSystem([line(X, p), line(Y, p), line(Z, p) + couple(Z), couple(Z)])
    generic = us.ScrewSystem([line(a, p), line(Z, p), couple(Z)])
    (g,) = quotient_representatives(here, generic)
    assert g.kind == "line"
    assert is_line_through(g.vector, p, np.cross(Z, a), tol=1e-9)


def test_two_freedoms_gained_a_translation_and_a_rotation():
    # H = every motion (6-system), G = rotations about the lines through C0 along x and y and
    # the translation along x: the gained couples are those ⊥ x (y and z); then one rotation,
    # its direction ⊥ x, y: a line along z. Together with G they span every motion.
    here = us.ScrewSystem(np.eye(6))
    generic = us.ScrewSystem([line(X, C0), line(Y, C0), couple(X)])
    reps = quotient_representatives(here, generic)
    assert [r.kind for r in reps] == ["couple", "couple", "line"]
    dirs = np.array([r.vector[3:] for r in reps[:2]])
    assert np.allclose(np.abs(dirs @ X), 0.0, atol=1e-12)
    assert np.linalg.norm(np.cross(reps[2].direction, Z)) < 1e-12
    assert us.ScrewSystem([*generic.basis, *[r.vector for r in reps]]).order == 6


def test_nothing_gained_and_no_generic_system():
    here = us.ScrewSystem([line(Z, C0)])
    assert quotient_representatives(here, here) == ()
    (g,) = quotient_representatives(here, None)
    assert is_line_through(g.vector, C0, Z)


def test_limit_extrapolates_a_system_turning_with_the_step():
    # G(ε) = rotations about the lines through C0 along x, and along y turned about x by ε
    # (plus ε² wobble along z): the limit is span{x, y} at C0. One sample is off by C0(ε),
    # three (ε, ε/2, ε/4, Richardson) by C0(ε³).
    def g(eps):
        d = np.array([0.0, np.cos(eps), np.sin(eps)]) + eps**2 * np.array([0.3, 0.0, 0.5])
        return us.ScrewSystem([line(X, C0), line(d, C0)])

    here = us.ScrewSystem([line(e, C0) for e in (X, Y, Z)])
    exact = us.ScrewSystem([line(X, C0), line(Y, C0)])
    eps = 1e-2
    one = limit_subsystem(here, 2, [g(eps)])
    three = limit_subsystem(here, 2, [g(eps), g(eps / 2), g(eps / 4)])
    err1 = max(exact.residual(b) for b in one.basis)
    err3 = max(exact.residual(b) for b in three.basis)
    assert 1e-3 < err1 < 1e-1
    assert err3 < 1e-5
