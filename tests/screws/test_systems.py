"""Tests of urdfscrew.screws.systems: the API, scale handling, interpretable bases, names."""

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew.screws.screw import Screw


def rows(*screws):
    return np.array([s.vector for s in screws])


def assert_interpretable(system):
    """Return (#couples, #lines, #screws) after checking kinds and span."""
    basis = system.interpretable_basis()
    assert len(basis) == system.order
    counts = {"couple": 0, "line": 0, "screw": 0}
    seen_line = seen_screw = False
    for sc in basis:
        s, s0 = sc.s, sc.s0
        if np.linalg.norm(s) == 0:
            kind = "couple"
            assert not (seen_line or seen_screw), "couples come first"
        elif abs(s @ s0) <= 1e-9 * np.linalg.norm(s) * np.linalg.norm(sc.vector):
            kind = "line"
            assert not seen_screw, "lines come before general screws"
            seen_line = True
        else:
            kind = "screw"
            seen_screw = True
        counts[kind] += 1
        assert system.contains(sc)
    assert us.ScrewSystem(rows(*basis)) == system
    return counts["couple"], counts["line"], counts["screw"]


def test_empty_and_full_systems():
    empty = us.ScrewSystem(np.zeros((0, 6)))
    assert empty.order == 0 and empty.basis.shape == (0, 6)
    assert empty.reciprocal().order == 6
    assert us.ScrewSystem([]).order == 0
    full = us.ScrewSystem(np.eye(6))
    assert full.order == 6 and full.reciprocal().order == 0
    assert full.translations == 3 and full.rotations == 3


def test_dependent_rows_give_the_span_order():
    a, b = us.line([1, 0, 0], [0, 0, 0]), us.line([0, 1, 0], [0, 0, 1])
    rws = np.vstack([rows(a, b), 2 * a.vector - 3 * b.vector])
    system = us.ScrewSystem(rws)
    assert system.order == 2
    assert system.basis.shape == (2, 6)
    assert system.singular_values.shape == (3,)
    assert system.singular_values[-1] < 1e-12


def test_contains_and_equality():
    s = us.ScrewSystem(rows(us.line([1, 0, 0], [0, 0, 0]), us.couple([0, 1, 0])))
    assert s.contains(us.line([1, 0, 0], [0, 0, 5]))  # differs by the couple 5·(0,1,0)... r×s
    assert not s.contains(us.couple([0, 0, 1]))
    assert s == us.ScrewSystem(rows(us.line([1, 0, 0], [0, 0, 5]), us.couple([0, 1, 0])))
    assert s != us.ScrewSystem(rows(us.line([1, 0, 0], [0, 0, 0]), us.couple([0, 0, 1])))


def test_union_and_intersection_of_coordinate_subspaces():
    e = np.eye(6)
    a, b = us.ScrewSystem(e[[0, 1, 3]]), us.ScrewSystem(e[[1, 2, 3, 4]])
    assert a.union(b) == us.ScrewSystem(e[[0, 1, 2, 3, 4]])
    assert a.intersection(b) == us.ScrewSystem(e[[1, 3]])
    assert a.intersection(us.ScrewSystem(e[[5]])).order == 0


def test_translations_count_couples_inside():
    # Two parallel revolute axes: 1T1R (the difference of two parallel lines is a couple).
    two = us.ScrewSystem(rows(us.line([0, 0, 1], [0, 0, 0]), us.line([0, 0, 1], [1, 0, 0])))
    assert (two.order, two.translations, two.rotations) == (2, 1, 1)
    three = us.ScrewSystem(
        rows(*(us.line([0, 0, 1], p) for p in ([0, 0, 0], [1, 0, 0], [0, 1, 0])))
    )
    assert (three.order, three.translations, three.rotations) == (3, 2, 1)


@pytest.mark.parametrize("offset", [0.0, 1e3, 1e6])
@pytest.mark.parametrize("unit", [1.0, 1e-3, 1e3])
def test_orders_do_not_depend_on_unit_or_origin(offset, unit):
    # A planar pencil (2 lines through P) plus a couple normal to its plane: order 3, 1T2R,
    # at any distance from the origin and in any unit.
    p = (np.array([0.2, -0.1, 0.3]) + offset) * unit
    sys_ = us.ScrewSystem(
        rows(
            us.line([1, 0, 0], p),
            us.line([1, 1, 0], p),
            us.couple([0, 0, 1]),
            us.line([2, 1, 0], p),
        )
    )
    assert (sys_.order, sys_.translations, sys_.rotations) == (3, 1, 2)
    assert sys_.reciprocal().order == 3


def test_given_length_is_used_and_validated():
    s = us.ScrewSystem(np.eye(6)[:2], length=0.5, centre=[1, 2, 3])
    assert s.scale.length == 0.5 and s.scale.explicit
    with pytest.raises(us.ScrewError, match="positive"):
        us.ScrewSystem(np.eye(6)[:2], length=-1)
    with pytest.raises(us.ScrewError, match="tol"):
        us.ScrewSystem(np.eye(6)[:2], tol=2.0)


@pytest.mark.parametrize(
    "value, match",
    [
        (np.zeros((2, 5)), r"shape \(k, 6\)"),
        (np.zeros((2, 3, 6)), r"shape \(k, 6\)"),
        ([[np.nan, 0, 0, 0, 0, 0]], "finite"),
        ([[np.inf, 0, 0, 0, 0, 0]], "finite"),
        ("screws", "shape|array"),
    ],
)
def test_bad_rows_rejected(value, match):
    with pytest.raises(us.ScrewError, match=match):
        us.ScrewSystem(value)


def test_interpretable_basis_of_two_skew_lines_is_two_lines():
    s = us.ScrewSystem(rows(us.line([1, 0, 0], [0, 0, 0]), us.line([0, 1, 0], [0, 0, 1])))
    assert assert_interpretable(s) == (0, 2, 0)


def test_equal_pitch_screws_have_no_line():
    # a(x-screw) + b(y-screw), both of pitch h through O: direction (a,b,0), moment h(a,b,0):
    # every member has pitch h, so no line and no couple exists.
    h = 0.3
    s = us.ScrewSystem(rows(us.screw([1, 0, 0], [0, 0, 0], h), us.screw([0, 1, 0], [0, 0, 0], h)))
    assert assert_interpretable(s) == (0, 0, 2)


def test_screw_plus_perpendicular_line_has_one_line():
    # a(1,0,0; h,0,0) + b(0,1,0; 0,0,0): s·s0 = h a², zero only for a = 0.
    s = us.ScrewSystem(rows(us.screw([1, 0, 0], [0, 0, 0], 0.2), us.line([0, 1, 0], [0, 0, 0])))
    assert assert_interpretable(s) == (0, 1, 1)


def test_screw_with_couple_along_it_becomes_line_plus_couple():
    # A helical twist with the translation along its own axis spans C: a line and a couple.
    s = us.ScrewSystem(rows(us.screw([0, 0, 1], [1, 0, 0], 0.5), us.couple([0, 0, 1])))
    assert assert_interpretable(s) == (1, 1, 0)


def test_random_systems_interpretable_bases_span_them():
    rng = np.random.default_rng(7)
    for k in range(1, 7):
        for _ in range(10):
            s = us.ScrewSystem(rng.normal(size=(k, 6)))
            c, ln, sc = assert_interpretable(s)
            # Couples appear from order 4 (k directions in R^3 leave k - 3 couples). From
            # order 4 on, a generic system's couples tilt every member's pitch, so a line basis
            # exists; orders 2 and 3 may hold no line at all (e.g. a cylindroid whose
            # principal pitches share a sign), and a random 1-system is a general screw.
            assert c == max(0, k - 3)
            if k >= 4:
                assert sc == 0
            if k == 1:
                assert (c, ln, sc) == (0, 0, 1)


@pytest.mark.parametrize(
    "system, role, expected",
    [
        (us.pairs.spherical([1, 2, 3]).constraint, "wrench", "all forces through (1, 2, 3)"),
        (
            us.pairs.spherical([0, 0, 0]).motion,
            "twist",
            "rotations about all lines through (0, 0, 0)",
        ),
        (us.pairs.prismatic([0, 0, 1]).motion, "twist", "translation along (0, 0, 1)"),
        (us.ScrewSystem(np.eye(6)[3:]), "wrench", "all moments"),
        (
            us.pairs.planar([0, 0, 1]).motion,
            "twist",
            "rotations about all lines parallel to (0, 0, 1), with all translations"
            " perpendicular to (0, 0, 1)",
        ),
        (
            us.pairs.universal([1, 0, 0], [0, 1, 0], [0, 0, 2]).motion,
            "twist",
            "the planar pencil of rotations through (0, 0, 2) in the plane normal to (0, 0, 1)",
        ),
    ],
)
def test_system_names(system, role, expected):
    assert system.name(role) == expected


def test_describe_gives_one_sentence_per_screw():
    c = us.pairs.revolute([0, 0, 1], [1, 0, 0]).constraint
    text = c.describe("wrench")
    assert len(text) == 5
    assert sum(t.startswith("moment along") for t in text) == 2
    assert sum(t.startswith("force along the line through") for t in text) == 3


def test_to_dict_carries_decision_data():
    d = us.pairs.cylindrical([0, 0, 1], [0, 0, 0]).constraint.to_dict("wrench")
    assert d["order"] == 4 and d["translations"] == 2 and d["rotations"] == 2
    assert len(d["screws"]) == 4 and d["tol"] == us.DEFAULT_TOL
    assert {s["kind"] for s in d["screws"]} == {"line", "couple"}
    assert len(d["singular_values"]) == 2  # from the 2 motion screws behind the decision


def test_marginal_flag_near_tolerance():
    # Two lines at an angle of 1e-9 rad: the second singular value is ~1e-9, at the tolerance.
    a = us.line([1, 0, 0], [0, 0, 0])
    b = Screw.from_vector(us.line([1, 1e-9, 0], [0, 0, 0]).vector)
    assert us.ScrewSystem(rows(a, b)).marginal
    assert not us.ScrewSystem(rows(a, us.line([0, 1, 0], [0, 0, 0]))).marginal


def test_transformed_system_moves_with_its_screws():
    s = us.pairs.spherical([0, 0, 0]).constraint
    rot = np.array([[0, -1, 0], [1, 0, 0], [0, 0, 1.0]])
    moved = s.transformed(rot, [1, 2, 3])
    assert moved == us.pairs.spherical([1, 2, 3]).constraint



def test_transformed_default_scale_resolves_no_round_off():
    # One x-line 1.45e-11 above the origin: its default scale has L = 1.45e-11 (the distance
    # of the point its axes meet in from the origin). Moved up by 0.5 it is the x-line at
    # z = 0.5 + 1.45e-11, the system built directly from that line. With L kept at 1.45e-11,
    # the round-off of the moved moments (~1e-17) reads as a different line; a length of at
    # least 1e-6 of the centre's distance resolves the geometry and not the round-off.
    s = np.array([0.21875, 0.0, 0.0])
    near = us.ScrewSystem(np.array([[*s, 0.0, 3.18117702e-12, 0.0]]))
    moved = near.transformed(np.eye(3), np.array([0.0, 0.0, 0.5]))
    z = 0.5 + 3.18117702e-12 / 0.21875
    direct = us.ScrewSystem(np.array([[*s, *np.cross([0.0, 0.0, z], s)]]))
    assert moved.scale.length >= 1e-6 * 0.5
    assert moved == direct and direct == moved
    # A different line (z off by 1e-3 of the length) is still told apart.
    other = us.ScrewSystem(np.array([[*s, *np.cross([0.0, 0.0, z + 5e-4], s)]]))
    assert moved != other
    # An explicit scale moves with the system.
    given = us.ScrewSystem(np.array([[*s, 0.0, 0.0, 0.0]]), scale=us.Scale.given(2.0))
    assert given.transformed(np.eye(3), np.array([0.0, 0.0, 0.5])).scale.centre == (0, 0, 0.5)


def test_a_tiny_pitch_does_not_set_the_default_length():
    # Two proportional screws (the second 1.888 times the first, exactly to round-off in
    # world units) span one freedom: order 1, whatever their pitch. With pitch 1e-9 and
    # coordinates about 1 (the axis 1.1 from the origin), their RMS pitch 1e-9 is the spread
    # the default length would take; the moments' round-off (~2e-16) over that length reads
    # 2e-7, far above the rank tolerance 1e-9, and the two were found independent (order 2,
    # a couple). A length below ε / tol = 2.2e-7 of the largest coordinate reads round-off at
    # the tolerance: the largest coordinate is then the length. (Found by the property test of
    # tests/screws/test_screw_axioms.py when the editable install fed the library's constants
    # to Hypothesis.)
    u = np.array([1.0, 2.0, -1.8])
    u /= np.linalg.norm(u)
    p = np.array([0.8829, -0.5597, -0.1236])
    pitch = 1e-9
    a = np.concatenate([u, np.cross(p, u) + pitch * u])
    b = Screw.from_vector(1.8884283175337622 * a)
    sys_ = us.ScrewSystem(rows(Screw.from_vector(a), b))
    assert sys_.order == 1 and sys_.translations == 0
    assert sys_.scale.length > 2.2e-7 * np.abs(p).max()
    # Geometry above that scale is still told apart: a parallel line 1e-7 away is a second
    # freedom (the line and a couple: rotations 1, translations 1).
    off = p + 1e-7 * np.cross(u, [0.0, 0.0, 1.0]) / np.linalg.norm(np.cross(u, [0, 0, 1.0]))
    two = us.ScrewSystem(rows(us.line(u, p), us.line(u, off)))
    assert (two.order, two.rotations, two.translations) == (2, 1, 1)


def test_what_is_derived_from_a_system_is_kept_on_it_and_read_only():
    # A system is immutable, so its reciprocal, its interpretable basis and its direction
    # singular values are computed once. The reciprocal of the planar motion (z-rotations
    # about the origin, x and y translations) is that of the planar constraints: the force
    # along z through the origin and the couples about x and y (a 3-system; every member has
    # the form (0, 0, fz ; mx, my, 0)).
    planar = us.ScrewSystem(np.array([[0, 0, 1, 0, 0, 0], [0, 0, 0, 1, 0, 0],
                                      [0, 0, 0, 0, 1, 0]], dtype=float))
    rec = planar.reciprocal()
    assert rec is planar.reciprocal()
    assert rec.order == 3
    assert np.allclose(rec.basis[:, [0, 1, 5]], 0.0)
    basis = planar.interpretable_basis()
    assert basis == planar.interpretable_basis()
    assert all(x is y for x, y in zip(basis, planar.interpretable_basis(), strict=True))
    sv = planar.direction_singular_values
    assert sv is planar.direction_singular_values and not sv.flags.writeable
    # one direction (z) among the three: 1 rotation, 2 translations
    assert (planar.rotations, planar.translations) == (1, 2)
    other = us.Scale.given(2.0, (1.0, 0.0, 0.0))
    assert planar.rescaled(other) is planar.rescaled(other)
    assert planar.rescaled(other) == planar


def test_kinds_are_those_of_the_interpretable_basis_in_either_order_of_calls():
    # A planar motion: translations along x and y (couples) and the rotation about the z line
    # through (0.2, -0.1, 0) (moment about the origin p x z = (-0.1, -0.2, 0)): two couples and
    # one line, whichever of kinds() and interpretable_basis() is asked first (they share one
    # interpretation of the system), and the same basis either way.
    from urdfscrew.screws.screw import couple

    planar = rows(couple([1, 0, 0]), couple([0, 1, 0]),
                  Screw([0, 0, 1], [-0.1, -0.2, 0.0]))
    first_kinds = us.ScrewSystem(planar)
    kinds = first_kinds.kinds()
    assert kinds == ("couple", "couple", "line")
    first_basis = us.ScrewSystem(planar)
    basis = first_basis.interpretable_basis()
    assert first_basis.kinds() == kinds
    again = first_kinds.interpretable_basis()
    assert all(np.array_equal(a.vector, b.vector) for a, b in zip(basis, again, strict=True))
    line = basis[2]
    assert np.allclose(line.s, [0, 0, 1]) and np.allclose(line.s0, [-0.1, -0.2, 0.0])
