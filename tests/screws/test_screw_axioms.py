"""Property-based tests (hypothesis) of the screw-algebra axioms.

Conventions: ray coordinates, direction first. A line is ``(s ; r x s)``, a couple ``(0 ; s)``,
a general screw ``(s ; r x s + h s)``; the reciprocal product is
``a o b = a_s . b_0 + b_s . a_0``.

Every expected value below is derived in this file from the mathematics (constructions with a
known order, closest points of two lines, the definition of the product), never from the
output of the code under test. Random draws are kept well conditioned: floats are bounded and
near-degenerate draws are rejected by explicit conditioning checks (``assume``), so that each
property has one clear-cut answer. Every test is derandomised, so CI is reproducible.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, event, given, settings
from hypothesis import strategies as st

from urdfscrew.screws.screw import Screw, couple, line, reciprocal_product, screw
from urdfscrew.screws.systems import Scale, ScrewSystem

# ---------------------------------------------------------------------------------------------
# Settings
# ---------------------------------------------------------------------------------------------

FAST = settings(max_examples=100, deadline=None, derandomize=True)
SYSTEMS = settings(
    max_examples=30, deadline=None, derandomize=True,
    suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow],
)

#: Where the data of a random system sits: at the origin, one unit away, 1e3 units away.
OFFSETS = (0.0, 1.0, 1e3)

#: Conditioning check of the random draws: a singular value that should be non-zero must be at
#: least this (rows have unit norm in the frame of the construction), far above any tolerance.
WELL = 1e-3

#: A singular value that the mathematics says is zero must be below this (pure round-off).
ROUNDOFF = 1e-10

#: Tolerance of "reciprocal product is zero", relative to the norms of the factors.
RECIPROCITY_TOL = 1e-9

# ---------------------------------------------------------------------------------------------
# Independent helpers (the mathematics, written here)
# ---------------------------------------------------------------------------------------------


def rp(a, b) -> float:
    """Reciprocal product of two 6-vectors, by its definition."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    return float(a[:3] @ b[3:] + b[:3] @ a[3:])


def about(rows, centre) -> np.ndarray:
    """Rows (k, 6) with moments taken about ``centre``: ``(s ; s0 - c x s)``."""
    rows = np.asarray(rows, dtype=float).reshape(-1, 6)
    s = rows[:, :3]
    return np.concatenate([s, rows[:, 3:] - np.cross(np.asarray(centre, dtype=float), s)], axis=1)


def unit_rows(rows) -> np.ndarray:
    rows = np.asarray(rows, dtype=float).reshape(-1, 6)
    n = np.linalg.norm(rows, axis=1)
    return rows[n > 0] / n[n > 0, None]


def singular_values(rows, size: int) -> np.ndarray:
    """Singular values of ``rows`` padded with zeros to ``size`` entries."""
    rows = np.asarray(rows, dtype=float)
    sv = np.linalg.svd(rows, compute_uv=False) if rows.size else np.zeros(0)
    return np.concatenate([sv, np.zeros(max(0, size - sv.size))])


def frame_singular_values(rows, centre) -> tuple[np.ndarray, np.ndarray]:
    """Singular values of the unit rows about ``centre``, and of their direction parts.

    The construction frame: moments about the construction's own centre, length 1 (the data of
    every construction lies within a few units of its centre).
    """
    u = unit_rows(about(rows, centre))
    return singular_values(u, 6), singular_values(u[:, :3], 3)


def independent_rank(rows, centre) -> int:
    """Rank of ``rows`` in the construction frame; rejects draws without a clear gap."""
    sv, _ = frame_singular_values(rows, centre)
    assume(not np.any((sv > ROUNDOFF) & (sv < WELL)))
    return int(np.sum(sv >= WELL))


def norm_about(x, centre) -> float:
    return float(np.linalg.norm(about(x, centre)[0]))


def closest_points(p1, d1, p2, d2) -> tuple[np.ndarray, np.ndarray]:
    """Feet of the common perpendicular of two non-parallel lines (least squares in t1, t2)."""
    # minimise |p1 + t1 d1 - p2 - t2 d2|^2: normal equations of a 2x2 system.
    a = np.array([[d1 @ d1, -(d1 @ d2)], [d1 @ d2, -(d2 @ d2)]])
    b = np.array([(p2 - p1) @ d1, (p2 - p1) @ d2])
    t1, t2 = np.linalg.solve(a, b)
    return p1 + t1 * d1, p2 + t2 * d2


# ---------------------------------------------------------------------------------------------
# Strategies
# ---------------------------------------------------------------------------------------------

UNIT_FLOAT = st.floats(-1.0, 1.0, allow_nan=False, allow_infinity=False)


@st.composite
def vectors3(draw, bound: float = 1.0) -> np.ndarray:
    return bound * np.array([draw(UNIT_FLOAT) for _ in range(3)])


@st.composite
def directions(draw) -> np.ndarray:
    """A unit 3-vector, uniform on the sphere (z and azimuth), never degenerate."""
    z = draw(UNIT_FLOAT)
    phi = draw(st.floats(0.0, 2.0 * np.pi))
    rho = np.sqrt(max(0.0, 1.0 - z * z))
    return np.array([rho * np.cos(phi), rho * np.sin(phi), z])


def plane_basis(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors spanning the plane normal to the unit vector ``n``."""
    axis = np.eye(3)[int(np.argmin(np.abs(n)))]  # the coordinate axis least aligned with n
    e1 = np.cross(n, axis)
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(n, e1)


@st.composite
def in_plane_directions(draw, n: np.ndarray) -> np.ndarray:
    e1, e2 = plane_basis(n)
    theta = draw(st.floats(0.0, 2.0 * np.pi))
    return np.cos(theta) * e1 + np.sin(theta) * e2


@st.composite
def vectors6(draw, bound: float = 10.0) -> np.ndarray:
    return np.concatenate([draw(vectors3(bound)), draw(vectors3(bound))])


@st.composite
def rotations(draw) -> np.ndarray:
    """A rotation by Rodrigues' formula about a random axis, by an angle in [0, pi]."""
    k = draw(directions())
    theta = draw(st.floats(0.0, np.pi))
    kx = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    rot = np.eye(3) + np.sin(theta) * kx + (1.0 - np.cos(theta)) * (kx @ kx)
    assert np.allclose(rot.T @ rot, np.eye(3), atol=1e-12) and np.linalg.det(rot) > 0
    return rot


@st.composite
def translations_(draw) -> np.ndarray:
    """A translation 0, ~1 or ~1e3 units long."""
    return draw(st.sampled_from(OFFSETS)) * draw(vectors3())


@st.composite
def centres(draw) -> np.ndarray:
    """Centre of a construction: at the origin, ~1 unit away or ~1e3 units away."""
    return draw(st.sampled_from(OFFSETS)) * draw(directions())


AMPLITUDES = st.floats(0.2, 5.0) | st.floats(-5.0, -0.2)


@dataclass
class Construction:
    """Screws built with a known span: ``order`` and ``rotations`` derived from the geometry."""

    family: str
    screws: list[Screw]
    centre: np.ndarray
    order: int
    rotations: int

    @property
    def rows(self) -> np.ndarray:
        return np.array([sc.vector for sc in self.screws], dtype=float).reshape(-1, 6)

    @property
    def translations(self) -> int:
        return self.order - self.rotations

    def system(self) -> ScrewSystem:
        return ScrewSystem(self.rows)


FAMILIES = ("generic", "concurrent", "parallel", "planar", "pencil", "dependent")


@st.composite
def constructions(draw, centre: np.ndarray | None = None, family: str | None = None
                  ) -> Construction:
    """k = 0..6 screws (up to 8 for "dependent") of one family, with their order by theory.

    - generic: nl lines/general screws and nc couples in general position. The direction map
      has rank r = min(nl, 3); the couples in the span are the nc couples and the nl - r
      combinations with zero direction: translations min(3, nc + nl - r).
    - concurrent: m lines through one point p and c couples. About p the lines are (d ; 0), the
      couples (0 ; c): order min(m, 3) + min(c, 3), rotations min(m, 3).
    - parallel: m >= 1 parallel lines along u and c couples. About the first line's point p0:
      (u ; 0), (u ; (p_i - p0) x u) and couples; the differences are couples normal to u (rank
      min(m - 1, 2)): order 1 + min(min(m - 1, 2) + c, 3), rotations 1.
    - planar: m lines in one plane, the planar force system: order min(m, 3), rotations
      min(m, 2) (three lines in a plane hold the couple normal to it).
    - pencil: m lines through one point in one plane: order = rotations = min(m, 2).
    - dependent: a generic construction plus random combinations of its screws and possibly
      the zero screw; the span, hence order and rotations, are those of the generic part.

    Every screw carries a random amplitude (sign included): it does not change the span.
    """
    q = draw(centres()) if centre is None else centre
    fam = draw(st.sampled_from(FAMILIES)) if family is None else family

    def amp() -> float:
        return draw(AMPLITUDES)

    def point() -> np.ndarray:
        return q + draw(vectors3())

    screws: list[Screw] = []
    if fam in ("generic", "dependent"):
        k = draw(st.integers(0, 6))
        kinds = draw(st.lists(st.sampled_from(("line", "couple", "screw")), min_size=k,
                              max_size=k))
        for kind in kinds:
            if kind == "line":
                screws.append(line(draw(directions()), point()).scaled(amp()))
            elif kind == "couple":
                screws.append(couple(draw(directions())).scaled(amp()))
            else:
                pitch = draw(st.floats(-1.0, 1.0))
                screws.append(screw(draw(directions()), point(), pitch).scaled(amp()))
        nc = kinds.count("couple")
        nl = k - nc
        rot = min(nl, 3)
        order = rot + min(3, nc + nl - rot)
        if fam == "dependent" and k:
            base = np.array([sc.vector for sc in screws])
            for _ in range(draw(st.integers(1, 3))):
                coeffs = np.array([draw(UNIT_FLOAT) for _ in range(k)])
                assume(np.linalg.norm(coeffs) > 0.3)
                # Each screw in a combination clearly present or absent: a coefficient of 1e-7
                # makes a row that is independent to 1e-7 only, or whose direction parts
                # nearly cancel (read as a line millions of units away, which drags the default
                # scale: see urdfscrew.screws.systems), and the claimed order is then marginal.
                assume(all(c == 0.0 or abs(c) >= 1e-2 for c in coeffs))
                screws.append(Screw.from_vector(coeffs @ base))
            if draw(st.booleans()):
                screws.append(Screw(np.zeros(3), np.zeros(3)))
            perm = draw(st.permutations(range(len(screws))))
            screws = [screws[i] for i in perm]
    elif fam == "concurrent":
        m = draw(st.integers(0, 4))
        c = draw(st.integers(0, 6 - m))
        p = point()
        screws += [line(draw(directions()), p).scaled(amp()) for _ in range(m)]
        screws += [couple(draw(directions())).scaled(amp()) for _ in range(c)]
        order, rot = min(m, 3) + min(c, 3), min(m, 3)
    elif fam == "parallel":
        m = draw(st.integers(1, 4))
        c = draw(st.integers(0, 6 - m))
        u = draw(directions())
        screws += [line(u, point()).scaled(amp()) for _ in range(m)]
        screws += [couple(draw(directions())).scaled(amp()) for _ in range(c)]
        order, rot = 1 + min(min(m - 1, 2) + c, 3), 1
    elif fam == "planar":
        m = draw(st.integers(0, 5))
        n = draw(directions())
        e1, e2 = plane_basis(n)
        for _ in range(m):
            pt = q + draw(UNIT_FLOAT) * e1 + draw(UNIT_FLOAT) * e2
            screws.append(line(draw(in_plane_directions(n)), pt).scaled(amp()))
        order, rot = min(m, 3), min(m, 2)
    else:  # pencil
        m = draw(st.integers(0, 4))
        n = draw(directions())
        p = point()
        for _ in range(m):
            screws.append(line(draw(in_plane_directions(n)), p).scaled(amp()))
        order = rot = min(m, 2)
    if len(screws) > 1 and fam != "dependent":
        perm = draw(st.permutations(range(len(screws))))
        screws = [screws[i] for i in perm]
    con = Construction(fam, screws, np.asarray(q, dtype=float), order, rot)
    # Conditioning check: the generic position the formulas assume must hold clearly.
    sv, dsv = frame_singular_values(con.rows, con.centre)
    assume(order == 0 or sv[order - 1] >= WELL)
    assume(rot == 0 or dsv[rot - 1] >= WELL)
    event(f"order {order}")
    event(f"{order}-system with {order - rot} translations")
    event(f"centre {float(np.linalg.norm(q)):g} from the origin")
    return con


# ---------------------------------------------------------------------------------------------
# Constructors and the reciprocal product
# ---------------------------------------------------------------------------------------------


@FAST
@given(d=vectors3(), p=vectors3(1e3), h=st.floats(-5.0, 5.0))
def test_constructors_match_their_definitions(d, p, h):
    n = float(np.linalg.norm(d))
    assume(n > 1e-3)
    u = d / n
    np.testing.assert_allclose(line(d, p).vector, np.concatenate([u, np.cross(p, u)]),
                               rtol=1e-13, atol=1e-12)
    np.testing.assert_allclose(couple(d).vector, np.concatenate([np.zeros(3), u]),
                               rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(screw(d, p, h).vector,
                               np.concatenate([u, np.cross(p, u) + h * u]),
                               rtol=1e-13, atol=1e-12)


@FAST
@given(a=vectors6(), b=vectors6())
def test_reciprocal_product_is_symmetric_and_matches_definition(a, b):
    sa, sb = Screw.from_vector(a), Screw.from_vector(b)
    assert reciprocal_product(sa, sb) == reciprocal_product(sb, sa)
    assert reciprocal_product(a, b) == reciprocal_product(b, a)
    assert abs(reciprocal_product(sa, sb) - rp(a, b)) <= 1e-13 * (
        np.linalg.norm(a) * np.linalg.norm(b))


@FAST
@given(a=vectors6(), b=vectors6(), c=vectors6(), alpha=st.floats(-10.0, 10.0),
       beta=st.floats(-10.0, 10.0))
def test_reciprocal_product_is_bilinear(a, b, c, alpha, beta):
    combo = Screw.from_vector(alpha * a + beta * b)
    scale = (abs(alpha) * np.linalg.norm(a) + abs(beta) * np.linalg.norm(b)) * np.linalg.norm(c)
    expected = alpha * rp(a, c) + beta * rp(b, c)
    assert abs(reciprocal_product(combo, c) - expected) <= 1e-12 * scale
    assert abs(reciprocal_product(c, combo) - expected) <= 1e-12 * scale


@FAST
@given(d=directions(), p=vectors3(1e3), h=st.floats(-5.0, 5.0), k=AMPLITUDES)
def test_line_is_self_reciprocal_and_screw_gives_twice_its_pitch(d, p, h, k):
    # s . (r x s) = 0, so (s ; r x s) o (s ; r x s) = 2 s . (r x s) = 0.
    ln = line(d, p).scaled(k)
    assert abs(reciprocal_product(ln, ln)) <= 1e-14 * k * k * (1.0 + np.linalg.norm(p))
    # (s ; r x s + h s) o itself = 2 h |s|^2.
    sc = screw(d, p, h).scaled(k)
    assert abs(reciprocal_product(sc, sc) - 2.0 * h * k * k) <= 1e-13 * k * k * (
        1.0 + np.linalg.norm(p) + abs(h))


@FAST
@given(q=centres(), n=directions(), data=st.data(),
       x=st.lists(UNIT_FLOAT, min_size=4, max_size=4), parallel=st.booleans(),
       k1=AMPLITUDES, k2=AMPLITUDES)
def test_coplanar_lines_are_reciprocal(q, n, data, x, parallel, k1, k2):
    # Two lines in the plane through q normal to n: intersecting, or parallel.
    d1 = data.draw(in_plane_directions(n))
    d2 = d1 if parallel else data.draw(in_plane_directions(n))
    e1, e2 = plane_basis(n)
    p1 = q + x[0] * e1 + x[1] * e2
    p2 = q + x[2] * e1 + x[3] * e2
    for v in (d1, d2, p2 - p1):  # truly coplanar
        assert abs(v @ n) <= 1e-12 * (1 + np.linalg.norm(q))
    l1, l2 = line(d1, p1).scaled(k1), line(d2, p2).scaled(k2)
    bound = abs(k1 * k2) * (1.0 + np.linalg.norm(q))
    assert abs(reciprocal_product(l1, l2)) <= 1e-13 * bound


@FAST
@given(p1=vectors3(), d1=directions(), p2=vectors3(), d2=directions(), offset=translations_())
def test_skew_lines_product_is_minus_distance_times_sine(p1, d1, p2, d2, offset):
    # Observation 1: for unit lines, l1 o l2 = -a sin(alpha), where a is the signed distance
    # from line 1 to line 2 along n = d1 x d2 / |d1 x d2| and alpha in (0, pi) the angle from
    # d1 to d2. a and alpha are computed here from the closest points of the two lines.
    p1, p2 = p1 + offset, p2 + offset
    cross = np.cross(d1, d2)
    sin_alpha = float(np.linalg.norm(cross))
    assume(sin_alpha > 0.1)  # not parallel
    f1, f2 = closest_points(p1, d1, p2, d2)
    gap = f2 - f1
    scale = 1.0 + np.linalg.norm(offset)
    assert abs(gap @ d1) <= 1e-9 * scale and abs(gap @ d2) <= 1e-9 * scale  # common normal
    n = cross / sin_alpha
    a = float(gap @ n)
    assert abs(np.linalg.norm(gap) - abs(a)) <= 1e-9 * scale
    alpha = float(np.arctan2(sin_alpha, d1 @ d2))
    assume(abs(a) > 0.05)  # truly skew
    value = reciprocal_product(line(d1, p1), line(d2, p2))
    assert abs(value - (-a * np.sin(alpha))) <= 1e-9 * scale
    assert abs(value) >= 0.9 * 0.05 * 0.1  # skew lines are not reciprocal


@FAST
@given(a=st.floats(-3.0, 3.0), alpha=st.floats(0.05, np.pi - 0.05), t1=UNIT_FLOAT,
       t2=UNIT_FLOAT, rot=rotations(), p=translations_())
def test_skew_lines_in_canonical_position_then_moved(a, alpha, t1, t2, rot, p):
    # Line 1 is the x axis, line 2 crosses the z axis at height a with direction at angle alpha
    # from x in the xy plane: common perpendicular the z axis, d1 x d2 = sin(alpha) z, so the
    # product is -a sin(alpha). The pair is then moved rigidly (x -> R x + p, by hand).
    d1 = np.array([1.0, 0.0, 0.0])
    d2 = np.array([np.cos(alpha), np.sin(alpha), 0.0])
    r1 = t1 * d1
    r2 = np.array([0.0, 0.0, a]) + t2 * d2
    l1 = line(rot @ d1, rot @ r1 + p)
    l2 = line(rot @ d2, rot @ r2 + p)
    scale = 1.0 + np.linalg.norm(p)
    assert abs(reciprocal_product(l1, l2) + a * np.sin(alpha)) <= 1e-9 * scale


@FAST
@given(c1=directions(), c2=directions(), k1=AMPLITUDES, k2=AMPLITUDES)
def test_couples_are_reciprocal_to_each_other(c1, c2, k1, k2):
    # (0 ; c1) o (0 ; c2) = 0 . c2 + 0 . c1: exactly zero.
    assert reciprocal_product(couple(c1).scaled(k1), couple(c2).scaled(k2)) == 0.0
    assert reciprocal_product(Screw(np.zeros(3), k1 * c1), Screw(np.zeros(3), k2 * c2)) == 0.0


@FAST
@given(d=directions(), p=vectors3(1e3), c=directions(), perpendicular=st.booleans(),
       data=st.data())
def test_line_and_couple_reciprocal_iff_perpendicular(d, p, c, perpendicular, data):
    # (d ; p x d) o (0 ; c) = d . c = cos(angle between the line and the couple's axis).
    if perpendicular:
        c = data.draw(in_plane_directions(d))
    angle = float(np.arctan2(np.linalg.norm(np.cross(d, c)), d @ c))
    assume(perpendicular or abs(np.cos(angle)) > 0.05)
    value = reciprocal_product(line(d, p), couple(c))
    assert abs(value - np.cos(angle)) <= 1e-12
    assert (abs(value) <= 1e-12) == perpendicular


# ---------------------------------------------------------------------------------------------
# Screw systems
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("family", FAMILIES)
@SYSTEMS
@given(data=st.data())
def test_constructions_have_the_order_the_theory_says(family, data):
    con = data.draw(constructions(family=family), label="construction")
    # A check of this file's mathematics, independent of the code: in the construction frame the
    # singular values beyond the claimed order are round-off, the claimed ones are clear.
    sv, dsv = frame_singular_values(con.rows, con.centre)
    assert np.all(sv[con.order:] < ROUNDOFF), (con.family, sv)
    assert np.all(dsv[con.rotations:] < ROUNDOFF), (con.family, dsv)
    assert np.all(sv[: con.order] >= WELL) and np.all(dsv[: con.rotations] >= WELL)


@pytest.mark.parametrize("family", FAMILIES)
@SYSTEMS
@given(data=st.data())
def test_order_and_counts_match_construction(family, data):
    con = data.draw(constructions(family=family), label="construction")
    sys_ = con.system()
    assert (sys_.order, sys_.rotations, sys_.translations) == (
        con.order, con.rotations, con.translations), con.family
    assert ScrewSystem(con.screws).order == con.order  # a sequence of Screw is accepted alike
    for sc in con.screws:
        assert sys_.contains(sc)


@pytest.mark.parametrize("family", FAMILIES)
@SYSTEMS
@given(data=st.data())
def test_reciprocal_has_complementary_order_and_is_an_involution(family, data):
    con = data.draw(constructions(family=family), label="construction")
    sys_ = con.system()
    rec = sys_.reciprocal()
    assert rec.order == 6 - con.order
    assert rec.basis.shape == (6 - con.order, 6)
    # The basis is conditioned in the system's own frame. A system with no spread of its own (a
    # line, concurrent lines) takes its distance from the world origin as its length; where
    # that is ~1e-8 of the construction's unit, its couples are ~1e-8 of its forces seen from
    # the construction frame, and their rank there is round-off, not geometry: not a fair draw.
    assume(sys_.scale.length >= 1e-6)
    assert independent_rank(rec.basis, con.centre) == 6 - con.order
    back = rec.reciprocal()
    assert back.order == con.order
    assert back == sys_ and sys_ == back
    for sc in con.screws:
        assert back.contains(sc)


@pytest.mark.parametrize("family", FAMILIES)
@SYSTEMS
@given(data=st.data())
def test_reciprocal_basis_annihilates_the_system(family, data):
    con = data.draw(constructions(family=family), label="construction")
    # Relative to the norms of the factors, moments taken about the construction's centre (the
    # product itself does not depend on that point).
    sys_ = con.system()
    rec = sys_.reciprocal()
    q = con.centre
    for y in rec.basis:
        ny = norm_about(y, q)
        for x in list(sys_.basis) + [sc.vector for sc in con.screws if np.any(sc.vector)]:
            value = reciprocal_product(x, y)
            assert abs(value) <= RECIPROCITY_TOL * norm_about(x, q) * ny, (con.family, value)


@st.composite
def related_pairs(draw, family: str) -> tuple[Construction, Construction, list[Screw]]:
    """Two constructions about one centre (A of ``family``), B also holding j screws of A."""
    q = draw(centres())
    a = draw(constructions(centre=q, family=family))
    b = draw(constructions(centre=q))
    j = draw(st.integers(0, len(a.screws)))
    shared = a.screws[:j]
    return a, b, shared


@pytest.mark.parametrize("family", FAMILIES)
@SYSTEMS
@given(data=st.data())
def test_union_and_intersection(family, data):
    ca, cb, shared = data.draw(related_pairs(family), label="pair")
    q = ca.centre
    b_rows = np.vstack([cb.rows, np.array([sc.vector for sc in shared]).reshape(-1, 6)])
    dim_b = independent_rank(b_rows, q)
    dim_union = independent_rank(np.vstack([ca.rows, b_rows]), q)
    a, b = ca.system(), ScrewSystem(b_rows)
    assert (a.order, b.order) == (ca.order, dim_b)
    union, inter = a.union(b), a.intersection(b)
    # Only clear decisions test the axioms: a draw the library itself reports as marginal (a
    # decision within a factor 100 of the tolerance, e.g. a direction tilted by 1e-8) is
    # rejected; its outcome can flip with the last bits of an SVD.
    assume(not any(s.marginal for s in (a, b, union, inter)))
    assert union.order == dim_union
    assert union.order + inter.order == a.order + b.order
    assert inter.order == ca.order + dim_b - dim_union
    assert union.contains_system(a) and union.contains_system(b)
    assert a.contains_system(inter) and b.contains_system(inter)
    for sc in shared:
        assert inter.contains(sc)
    assert b.union(a) == union and b.intersection(a) == inter


# ---------------------------------------------------------------------------------------------
# Invariance under rigid motions and under a change of length unit
# ---------------------------------------------------------------------------------------------


def counts(system: ScrewSystem) -> tuple[int, int, int]:
    return system.order, system.translations, system.rotations


@pytest.mark.parametrize("family", FAMILIES)
@SYSTEMS
@given(data=st.data(), rot=rotations(), p=translations_())
def test_counts_invariant_under_rigid_motion(family, data, rot, p):
    con = data.draw(constructions(family=family), label="construction")
    moved = [sc.transformed(rot, p) for sc in con.screws]
    for old, new in zip(con.screws, moved, strict=True):
        s = rot @ old.s
        np.testing.assert_allclose(new.vector, np.concatenate([s, rot @ old.s0 + np.cross(p, s)]),
                                   rtol=0, atol=1e-12 * (1 + np.linalg.norm(old.vector))
                                   * (1 + np.linalg.norm(p)))
    expected = (con.order, con.translations, con.rotations)
    sys_ = con.system()
    moved_sys = ScrewSystem(np.array([sc.vector for sc in moved]).reshape(-1, 6))
    assert counts(moved_sys) == expected
    assert counts(sys_.transformed(rot, p)) == expected
    assert sys_.transformed(rot, p) == moved_sys
    assert counts(moved_sys.reciprocal()) == counts(sys_.reciprocal())
    # The product itself is invariant.
    scr = con.screws
    for i in range(len(scr)):
        for j in range(i, len(scr)):
            tol = 1e-12 * (1 + np.linalg.norm(p) + np.linalg.norm(con.centre)) ** 2 * (
                np.linalg.norm(scr[i].vector) * np.linalg.norm(scr[j].vector))
            assert abs(reciprocal_product(moved[i], moved[j])
                       - reciprocal_product(scr[i], scr[j])) <= tol


@pytest.mark.parametrize("family", FAMILIES)
@SYSTEMS
@given(data=st.data(), factor=st.sampled_from((1000.0, 1e-3, 25.4)),
       length=st.floats(0.5, 2.0))
def test_counts_invariant_under_change_of_unit(family, data, factor, length):
    con = data.draw(constructions(family=family), label="construction")
    scaled = [sc.with_length_unit(factor) for sc in con.screws]
    for old, new in zip(con.screws, scaled, strict=True):
        assert np.array_equal(new.s, old.s)
        np.testing.assert_allclose(new.s0, factor * old.s0, rtol=1e-15, atol=0)
    rows = np.array([sc.vector for sc in scaled]).reshape(-1, 6)
    expected = (con.order, con.translations, con.rotations)
    sys_ = ScrewSystem(rows)
    assert counts(sys_) == expected
    assert counts(sys_.reciprocal()) == counts(con.system().reciprocal())
    # With an explicit scale (the mechanism's length and centre), converted alike.
    given_old = ScrewSystem(con.rows, length=length, centre=con.centre)
    given_new = ScrewSystem(rows, length=length * factor, centre=con.centre * factor)
    assert counts(given_old) == expected and counts(given_new) == expected
    # Moments scale, so the product scales by the factor.
    for i in range(len(scaled)):
        for j in range(i, len(scaled)):
            want = factor * reciprocal_product(con.screws[i], con.screws[j])
            tol = 1e-13 * abs(factor) * (np.linalg.norm(con.screws[i].vector)
                                         * np.linalg.norm(con.screws[j].vector))
            assert abs(reciprocal_product(scaled[i], scaled[j]) - want) <= tol


@FAST
@given(a=vectors6(), b=vectors6(), length=st.floats(1e-3, 1e3), c=translations_())
def test_scale_normalisation_round_trip_and_product(a, b, length, c):
    # (s ; s0) -> (s ; (s0 - c x s) / L): invertible, and divides every product by L.
    scale = Scale.given(length, c)
    rows = np.vstack([a, b])
    norm = scale.normalise(rows)
    np.testing.assert_allclose(norm, np.vstack([about(a, c), about(b, c)])
                               / np.array([1, 1, 1, length, length, length]),
                               rtol=1e-12, atol=1e-12 * (1 + np.linalg.norm(c)) * 10 / length)
    back = scale.denormalise(norm)
    np.testing.assert_allclose(back, rows, rtol=0,
                               atol=1e-12 * (1 + np.linalg.norm(c)) * 10)
    bound = (np.linalg.norm(a) * np.linalg.norm(b)) * (1 + np.linalg.norm(c)) ** 2
    assert abs(rp(norm[0], norm[1]) * length - rp(a, b)) <= 1e-12 * bound


def test_union_and_intersection_of_nested_systems_far_from_origin():
    # The shrunk counterexample of test_union_and_intersection, kept as a plain regression test.
    # B is spanned by two parallel lines along u, one unit apart, 1e3 units from the origin, and
    # a couple c; A is spanned by c alone. A is inside B, so A u B = B (order 3: the only
    # direction is u, so 1 rotation and 2 translations) and A n B = A (order 1).
    u = np.array([np.sqrt(0.75), 0.0, 0.5])
    c = couple([1.0, 1.0, 0.0])
    q = np.array([1000.0, 0.0, 0.0])
    a = ScrewSystem([c])
    b = ScrewSystem([line(u, q), line(u, q + [0.0, 1.0, 0.0]), c])
    assert counts(a) == (1, 1, 0) and counts(b) == (3, 2, 1)
    assert counts(a.union(b)) == (3, 2, 1)
    assert a.union(b) == b
    assert counts(a.intersection(b)) == (1, 1, 0)
    assert a.intersection(b).contains(c)
