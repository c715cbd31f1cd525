"""Property tests of the screw core (observations of Zhao et al. 2009, section 2,
linear-algebra identities, invariances and input validation).

Randomness is seeded (numpy default_rng) so every run is reproducible.
Conventions: ray coordinates (s ; s0), a o b = a_s . b_0 + b_s . a_0.
"""

from __future__ import annotations

import numpy as np
import pytest

import urdfscrew as us

X = np.array([1.0, 0.0, 0.0])
Y = np.array([0.0, 1.0, 0.0])
Z = np.array([0.0, 0.0, 1.0])
ORG = np.zeros(3)

# ---------------------------------------------------------------------------
# Independent helpers
# ---------------------------------------------------------------------------


def lvec(s, r):
    s = np.asarray(s, dtype=float)
    return np.concatenate([s, np.cross(np.asarray(r, dtype=float), s)])


def cvec(s):
    return np.concatenate([np.zeros(3), np.asarray(s, dtype=float)])


def svec(s, r, h):
    s = np.asarray(s, dtype=float)
    return np.concatenate([s, np.cross(np.asarray(r, dtype=float), s) + h * s])


def rp(a, b):
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    return float(a[:3] @ b[3:] + b[:3] @ a[3:])


def rank(rows, rtol=1e-9, ref=None):
    """Numerical rank; threshold rtol * ref (ref defaults to the largest singular value)."""
    rows = np.atleast_2d(np.asarray(rows, dtype=float))
    if rows.size == 0:
        return 0
    sv = np.linalg.svd(rows, compute_uv=False)
    ref = sv[0] if ref is None else ref
    if sv.size == 0 or ref == 0.0:
        return 0
    return int(np.sum(sv > rtol * ref))


def unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def random_rotation(rng):
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q @ np.diag(np.sign(np.diag(r)))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def adjoint(R, p):
    """6x6 map of a screw (s; s0) under the rigid motion x -> R x + p:
    s' = R s,  s0' = R s0 + p x (R s)   (a line through r goes through R r + p)."""
    P = np.array([[0, -p[2], p[1]], [p[2], 0, -p[0]], [-p[1], p[0], 0]], dtype=float)
    A = np.zeros((6, 6))
    A[:3, :3] = R
    A[3:, 3:] = R
    A[3:, :3] = P @ R
    return A


def random_rows(rng, order, extra):
    """(order + extra) rows spanning a random subspace of dimension `order`."""
    n = order + extra
    if order == 0:
        return np.zeros((n, 6))
    B = rng.normal(size=(order, 6))
    C = rng.normal(size=(n, order))
    return C @ B


ORDER_EXTRA = [(k, e) for k in range(7) for e in (0, 1, 3)]


# ---------------------------------------------------------------------------
# Observations 1-3
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("seed", range(5))
def test_observation1_intersecting_lines_are_reciprocal(seed):
    rng = np.random.default_rng(seed)
    q = rng.normal(size=3) * 10
    d1, d2 = rng.normal(size=3), rng.normal(size=3)
    # points on each line other than the intersection point
    l1 = us.line(d1, q + 2.0 * d1)
    l2 = us.line(d2, q - 3.0 * d2)
    assert rp(lvec(d1, q), lvec(d2, q)) == pytest.approx(0.0, abs=1e-9)
    assert us.reciprocal_product(l1, l2) == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("seed", range(5))
def test_observation1_parallel_lines_are_reciprocal(seed):
    rng = np.random.default_rng(100 + seed)
    d = rng.normal(size=3)
    r1, r2 = rng.normal(size=3) * 5, rng.normal(size=3) * 5
    # (d; r1 x d) o (d; r2 x d) = d.(r2 x d) + d.(r1 x d) = 0
    assert us.reciprocal_product(us.line(d, r1), us.line(-2.0 * d, r2)) == pytest.approx(
        0.0, abs=1e-9
    )


@pytest.mark.parametrize("a, alpha", [(1.0, np.pi / 2), (0.5, np.pi / 6), (2.0, 2.0), (3.0, -1.0)])
def test_observation1_skew_lines_product_is_minus_a_sin_alpha(a, alpha):
    # L1 along x through ORG; L2 through (0,0,a) with direction (cos a, sin a, 0).
    # Common perpendicular: the z-axis, length a; twist angle alpha.
    # L2 moment: (0,0,a) x (c, s, 0) = (-a s, a c, 0).
    # L1 o L2 = x.(-a s, a c, 0) + (c,s,0).0 = -a sin(alpha)   (paper, obs. 1)
    s2 = np.array([np.cos(alpha), np.sin(alpha), 0.0])
    L1, L2 = us.line(X, ORG), us.line(s2, [0.0, 0.0, a])
    assert us.reciprocal_product(L1, L2) == pytest.approx(-a * np.sin(alpha))
    assert rp(lvec(X, ORG), lvec(s2, [0, 0, a])) == pytest.approx(-a * np.sin(alpha))
    assert abs(us.reciprocal_product(L1, L2)) > 1e-3  # skew -> not reciprocal


@pytest.mark.parametrize("seed", range(5))
def test_observation1_skew_lines_invariant_form(seed):
    # after an arbitrary rigid motion |L1 o L2| = a |sin alpha| still holds
    rng = np.random.default_rng(200 + seed)
    a, alpha = rng.uniform(0.2, 3.0), rng.uniform(0.2, 2.9)
    R, p = random_rotation(rng), rng.normal(size=3) * 20
    l1 = us.Screw.from_vector(lvec(X, ORG)).transformed(R, p)
    l2 = us.Screw.from_vector(lvec([np.cos(alpha), np.sin(alpha), 0], [0, 0, a])).transformed(R, p)
    assert abs(us.reciprocal_product(l1, l2)) == pytest.approx(a * np.sin(alpha), rel=1e-9)


@pytest.mark.parametrize("seed", range(5))
def test_observation2_couples_always_reciprocal(seed):
    rng = np.random.default_rng(300 + seed)
    c1, c2 = us.couple(rng.normal(size=3)), us.couple(rng.normal(size=3))
    assert us.reciprocal_product(c1, c2) == 0.0
    assert rp(cvec(rng.normal(size=3)), cvec(rng.normal(size=3))) == 0.0


@pytest.mark.parametrize("seed", range(5))
def test_observation3_line_couple_reciprocal_iff_perpendicular(seed):
    rng = np.random.default_rng(400 + seed)
    d, r = rng.normal(size=3), rng.normal(size=3) * 10
    perp = np.cross(d, rng.normal(size=3))
    L = us.line(unit(d), r)
    assert us.reciprocal_product(L, us.couple(perp)) == pytest.approx(0.0, abs=1e-9)
    # L o C = s_l . s_c  (for unit vectors: cos of the angle) -> nonzero otherwise
    c = unit(rng.normal(size=3))
    assert us.reciprocal_product(L, cvec(c)) == pytest.approx(unit(d) @ c)
    assert us.reciprocal_product(L, us.couple(unit(d))) == pytest.approx(1.0)


@pytest.mark.parametrize(
    "h1, h2, a, alpha", [(0.3, -0.1, 1.5, 0.7), (0.0, 0.0, 2.0, 1.2), (1.0, 2.0, 0.0, 0.4)]
)
def test_general_screw_product_formula(h1, h2, a, alpha):
    # $1 along x through ORG, pitch h1: (x; h1 x).
    # $2 through (0,0,a), direction (c,s,0), pitch h2: (c,s,0; -a s + h2 c, a c + h2 s, 0)
    # $1 o $2 = (-a s + h2 c) + h1 c = (h1 + h2) cos(alpha) - a sin(alpha)
    s2 = [np.cos(alpha), np.sin(alpha), 0.0]
    val = us.reciprocal_product(us.screw(X, ORG, h1), us.screw(s2, [0, 0, a], h2))
    assert val == pytest.approx((h1 + h2) * np.cos(alpha) - a * np.sin(alpha))


@pytest.mark.parametrize("seed", range(5))
def test_reciprocal_product_symmetric(seed):
    rng = np.random.default_rng(500 + seed)
    a, b = rng.normal(size=6), rng.normal(size=6)
    assert us.reciprocal_product(a, b) == pytest.approx(us.reciprocal_product(b, a))
    assert us.reciprocal_product(a, b) == pytest.approx(rp(a, b))
    sa, sb = us.Screw.from_vector(a), us.Screw.from_vector(b)
    assert us.reciprocal_product(sa, sb) == pytest.approx(us.reciprocal_product(sb, sa))
    assert us.reciprocal_product(sa, b) == pytest.approx(rp(a, b))


def test_reciprocal_product_of_screw_with_itself_is_twice_pitch():
    # (s; r x s + h s) o itself = 2 s.(r x s + h s) = 2 h |s|^2
    assert us.reciprocal_product(svec(Y, [1, 2, 3], 0.7), svec(Y, [1, 2, 3], 0.7)) == (
        pytest.approx(1.4)
    )


# ---------------------------------------------------------------------------
# Linear-algebra properties of ScrewSystem
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("order, extra", ORDER_EXTRA)
def test_order_and_reciprocal_order_sum_to_six(order, extra):
    rng = np.random.default_rng(1000 + 10 * order + extra)
    S = us.ScrewSystem(random_rows(rng, order, extra))
    assert S.order == order
    assert S.reciprocal().order == 6 - order
    assert np.asarray(S.basis).shape == (order, 6)


@pytest.mark.parametrize("order, extra", ORDER_EXTRA)
def test_double_reciprocal_is_identity(order, extra):
    rng = np.random.default_rng(2000 + 10 * order + extra)
    S = us.ScrewSystem(random_rows(rng, order, extra))
    assert S.reciprocal().reciprocal() == S


@pytest.mark.parametrize("order, extra", ORDER_EXTRA)
def test_reciprocal_basis_is_reciprocal_and_complementary(order, extra):
    rng = np.random.default_rng(3000 + 10 * order + extra)
    rows = random_rows(rng, order, extra)
    S = us.ScrewSystem(rows)
    B = np.asarray(S.basis, dtype=float).reshape(-1, 6)
    Br = np.asarray(S.reciprocal().basis, dtype=float).reshape(-1, 6)
    assert rank(B) == order
    assert rank(Br) == 6 - order
    delta = np.block([[np.zeros((3, 3)), np.eye(3)], [np.eye(3), np.zeros((3, 3))]])
    if order and order < 6:
        scale = np.abs(B).max() * np.abs(Br).max()
        assert np.abs(B @ delta @ Br.T).max() < 1e-9 * scale
    # the basis spans exactly the input rows
    if order:
        assert rank(np.vstack([rows, B])) == order


@pytest.mark.parametrize("order, extra", ORDER_EXTRA)
def test_contains_rows_and_rejects_outside(order, extra):
    rng = np.random.default_rng(4000 + 10 * order + extra)
    rows = random_rows(rng, order, extra)
    S = us.ScrewSystem(rows)
    for r in rows:
        assert S.contains(r)
        if order:
            assert S.contains(us.Screw.from_vector(r))
    if order < 6:
        assert not S.contains(rng.normal(size=6))


@pytest.mark.parametrize("order", range(1, 7))
def test_equality_is_span_equality(order):
    rng = np.random.default_rng(5000 + order)
    rows = random_rows(rng, order, 0)
    mix = rng.normal(size=(order + 2, order))
    assert us.ScrewSystem(rows) == us.ScrewSystem(mix @ rows)
    if order < 6:
        other = np.vstack([rows[:-1], rng.normal(size=(1, 6))])
        assert not (us.ScrewSystem(rows) == us.ScrewSystem(other))


def test_empty_and_zero_systems():
    for rows in (np.zeros((0, 6)), np.zeros((3, 6))):
        S = us.ScrewSystem(rows)
        assert S.order == 0
        assert S.translations == 0 and S.rotations == 0
        assert np.asarray(S.basis).shape == (0, 6)
        assert S.reciprocal().order == 6
        assert S.reciprocal() == us.ScrewSystem(np.eye(6))
        assert S.interpretable_basis() == ()
    full = us.ScrewSystem(np.eye(6))
    assert full.translations == 3 and full.rotations == 3
    assert full.reciprocal().order == 0


@pytest.mark.parametrize("a, b", [(1, 2), (2, 3), (3, 3), (4, 4), (2, 2), (0, 3), (5, 1)])
def test_union_intersection_dimensions_and_duality(a, b):
    rng = np.random.default_rng(6000 + 10 * a + b)
    A = us.ScrewSystem(random_rows(rng, a, 1))
    B = us.ScrewSystem(random_rows(rng, b, 1))
    U, inter = A.union(B), A.intersection(B)
    # generic subspaces: dim(A + B) = min(6, a + b); Grassmann: dim(A cap B) = a + b - dim
    assert U.order == min(6, a + b)
    assert inter.order == a + b - U.order
    for v in np.asarray(inter.basis).reshape(-1, 6):
        assert A.contains(v) and B.contains(v)
    for v in np.vstack([np.asarray(A.basis).reshape(-1, 6), np.asarray(B.basis).reshape(-1, 6)]):
        assert U.contains(v)
    # (A + B)^r = A^r cap B^r  and  (A cap B)^r = A^r + B^r
    assert U.reciprocal() == A.reciprocal().intersection(B.reciprocal())
    assert inter.reciprocal() == A.reciprocal().union(B.reciprocal())


def test_union_intersection_of_nested_systems():
    rng = np.random.default_rng(6500)
    big = random_rows(rng, 4, 0)
    A = us.ScrewSystem(big[:2])
    B = us.ScrewSystem(big)
    assert A.union(B) == B
    assert A.intersection(B) == A


def mixed_rows(rng, n_lines, n_couples, n_dep):
    rows = [lvec(rng.normal(size=3), rng.normal(size=3) * 3) for _ in range(n_lines)]
    rows += [cvec(rng.normal(size=3)) for _ in range(n_couples)]
    rows = np.array(rows).reshape(-1, 6)
    if n_dep and len(rows):
        rows = np.vstack([rows, rng.normal(size=(n_dep, len(rows))) @ rows])
    return rows


@pytest.mark.parametrize(
    "n_lines, n_couples", [(1, 0), (0, 1), (2, 1), (1, 2), (3, 0), (0, 3), (2, 2), (4, 1), (3, 3)]
)
def test_translations_rotations_consistency(n_lines, n_couples):
    rng = np.random.default_rng(7000 + 10 * n_lines + n_couples)
    S = us.ScrewSystem(mixed_rows(rng, n_lines, n_couples, 2))
    B = np.asarray(S.basis, dtype=float).reshape(-1, 6)
    # rotations = rank of the direction parts (the kernel of (s; s0) -> s is S cap couples)
    ref = np.abs(B).max() if B.size else 0.0
    assert S.rotations == rank(B[:, :3], ref=ref)
    assert S.translations == S.order - rank(B[:, :3], ref=ref)
    assert S.translations + S.rotations == S.order
    # A couple (0; v) is reciprocal to (s; s0) iff v . s = 0, so the couples of the
    # reciprocal system are the v orthogonal to all direction parts of S:
    #   S.reciprocal().translations == 3 - S.rotations
    assert S.reciprocal().translations == 3 - S.rotations
    # For n_lines <= 3 random lines their directions are independent, so a combination
    # sum a_i L_i + couple is a couple only if all a_i = 0: the couples of S are exactly
    # the span of the given couples, and each line contributes one rotation.
    if n_lines <= 3:
        assert S.rotations == n_lines
        assert S.translations == n_couples


def test_singular_values_behind_order():
    # 3 independent rows + their sum: exactly 3 clearly non-zero singular values
    rows = np.array([lvec(X, ORG), lvec(Y, [0, 0, -1]), lvec(Z, [1, 1, 0])])
    rows = np.vstack([rows, rows.sum(axis=0)])
    S = us.ScrewSystem(rows)
    sv = np.asarray(S.singular_values, dtype=float)
    assert S.order == 3
    assert np.all(sv >= 0)
    assert np.sum(sv > 1e-8 * sv.max()) == 3


# ---------------------------------------------------------------------------
# Screw objects
# ---------------------------------------------------------------------------


def test_line_attributes():
    d, r = np.array([0.0, 3.0, 4.0]), np.array([2.0, 1.0, -1.0])
    L = us.line(d, r)
    assert L.kind == "line"
    assert L.pitch == pytest.approx(0.0, abs=1e-12)
    assert np.allclose(L.direction, d / 5.0)
    assert np.allclose(np.cross(L.s, d), 0) and L.s @ d > 0
    assert np.allclose(L.s0, np.cross(r, L.s))
    # foot of the perpendicular from ORG: r - (r . u) u, u = d/|d|
    u = d / 5.0
    assert np.allclose(L.point, r - (r @ u) * u)
    assert np.allclose(L.vector, np.concatenate([L.s, L.s0]))


def test_couple_attributes():
    C = us.couple([0.0, -2.0, 0.0])
    assert C.kind == "couple"
    assert C.pitch == np.inf
    assert np.allclose(C.s, 0)
    assert np.allclose(C.direction, [0, -1, 0])
    assert C.point is None
    assert np.allclose(np.cross(C.s0, Y), 0) and C.s0 @ Y < 0


def test_general_screw_attributes():
    d, r, h = np.array([1.0, 1.0, 0.0]), np.array([0.0, 0.0, 2.0]), 0.25
    G = us.screw(d, r, h)
    assert G.kind == "screw"
    assert G.pitch == pytest.approx(h)
    u = d / np.sqrt(2)
    assert np.allclose(G.direction, u)
    assert np.allclose(G.s0, np.cross(r, G.s) + h * G.s)
    assert np.allclose(G.point, r - (r @ u) * u)


def test_from_vector_classifies_kind_and_pitch():
    v_line = lvec([1, 2, 3], [4, -5, 6])
    v_couple = cvec([1, -1, 2])
    v_screw = svec([0, 1, 0], [1, 0, 0], -0.4)
    a = us.Screw.from_vector(v_line)
    assert a.kind == "line" and a.pitch == pytest.approx(0.0, abs=1e-12)
    assert np.allclose(a.vector, v_line)
    assert np.allclose(a.point, np.cross(v_line[:3], v_line[3:]) / (v_line[:3] @ v_line[:3]))
    b = us.Screw.from_vector(v_couple)
    assert b.kind == "couple" and b.pitch == np.inf and b.point is None
    c = us.Screw.from_vector(v_screw)
    assert c.kind == "screw" and c.pitch == pytest.approx(-0.4)
    # foot of perpendicular for a screw: s x s0 / |s|^2 (the pitch part drops out)
    assert np.allclose(c.point, [1, 0, 0])


def test_normalized():
    L = us.Screw.from_vector(lvec([0, 0, 5], [1, 2, 0])).normalized()
    assert np.linalg.norm(L.s) == pytest.approx(1.0)
    assert np.allclose(L.vector, lvec([0, 0, 1], [1, 2, 0]))
    C = us.Screw.from_vector(cvec([0, 3, 4])).normalized()
    assert np.linalg.norm(C.s0) == pytest.approx(1.0)
    assert np.allclose(C.vector, cvec([0, 0.6, 0.8]))


@pytest.mark.parametrize("seed", range(5))
def test_transformed_matches_rigid_motion(seed):
    rng = np.random.default_rng(8000 + seed)
    R, p = random_rotation(rng), rng.normal(size=3) * 1e3
    d, r = rng.normal(size=3), rng.normal(size=3)
    # line through r along d -> line through R r + p along R d
    moved = us.line(d, r).transformed(R, p)
    assert moved.kind == "line"
    expected = lvec(R @ d, R @ r + p)
    assert rank(np.vstack([moved.vector, expected])) == 1
    assert np.allclose(moved.vector, adjoint(R, p) @ us.line(d, r).vector)
    # couple: direction rotated, translation irrelevant
    cm = us.couple(d).transformed(R, p)
    assert np.allclose(cm.s, 0) and np.allclose(cm.direction, unit(R @ d))
    # general screw keeps its pitch
    g = us.screw(d, r, 0.3).transformed(R, p)
    assert g.pitch == pytest.approx(0.3, rel=1e-6)
    v = rng.normal(size=6)
    assert np.allclose(us.Screw.from_vector(v).transformed(R, p).vector, adjoint(R, p) @ v)


@pytest.mark.parametrize("seed", range(5))
def test_reciprocal_product_invariant_under_transformed(seed):
    rng = np.random.default_rng(9000 + seed)
    R, p = random_rotation(rng), rng.normal(size=3) * 50
    a, b = us.Screw.from_vector(rng.normal(size=6)), us.Screw.from_vector(rng.normal(size=6))
    before = us.reciprocal_product(a, b)
    after = us.reciprocal_product(a.transformed(R, p), b.transformed(R, p))
    assert after == pytest.approx(before, rel=1e-8, abs=1e-8)


# ---------------------------------------------------------------------------
# Invariance of the counts on the paper's systems
# ---------------------------------------------------------------------------

A_AX = np.array([1.0, 2.0, -2.0]) / 3.0
P_PT = np.array([0.4, -1.3, 2.2])

# name -> (rows, order, translations) ; all counts derived by hand in
# test_seed_examples.py
SEED_SYSTEMS = {
    "R": ([lvec(A_AX, P_PT)], 1, 0),
    "P": ([cvec(A_AX)], 1, 1),
    "C": ([lvec(A_AX, P_PT), cvec(A_AX)], 2, 1),
    "U": ([lvec(X, P_PT), lvec(A_AX, P_PT)], 2, 0),
    "S": ([lvec(X, P_PT), lvec(Y, P_PT), lvec(Z, P_PT)], 3, 0),
    "E": ([cvec(X), cvec(Y), lvec(Z, [0.3, 0.2, 0])], 3, 2),
    "H": ([svec(A_AX, P_PT, 0.4)], 1, 0),
    "RR_parallel": ([lvec(Z, ORG), lvec(Z, [1, 0, 0])], 2, 1),
    "RRR_parallel": ([lvec(Z, ORG), lvec(Z, [1, 0, 0]), lvec(Z, [0.3, 1.2, 0])], 3, 2),
    "RRR_parallel_coplanar": ([lvec(Z, [0, y, 0]) for y in (0.0, 1.0, 2.5)], 2, 1),
    "RRR_general": ([[1, 0, 0, 0, 0, 0], [0, 1, 0, 1, 0, 0], [0, 0, 1, 1, -1, 0]], 3, 0),
    "RRR_coplanar": ([lvec(X, ORG), lvec(Y, ORG), lvec([1, -1, 0], [1, 0, 0])], 3, 1),
    "RRR_concurrent": ([lvec(X, P_PT), lvec([1, 1, 0], P_PT), lvec([0.2, -0.4, 1], P_PT)], 3, 0),
    "cube1": (
        [[0, 1, 0, -1, 0, 0], [0, 0, 1, 0, 0, 0], [0, 0, 1, 1, 0, 0], [0, 0, 1, 1, 1, 0]],
        4,
        2,
    ),
    "cube1_reciprocal": ([[0, 0, 1, 1, 0, 0], [0, 0, 0, 1, 0, 0]], 2, 1),
    "cube2": ([cvec(X), cvec(Y), cvec(Z)], 3, 3),
    "cube3": ([lvec(X, [0, 0, 1]), lvec(Y, ORG), cvec(Z), cvec(X), cvec(Y)], 5, 3),
    "UU_parallel_motion": (
        [
            lvec(X, [0.2, 0.1, 0]),
            lvec([1, 1, 0], [0.2, 0.1, 0]),
            lvec(Y, [0.9, -0.4, 1.5]),
            lvec([1, -2, 0], [0.9, -0.4, 1.5]),
        ],
        4,
        2,
    ),
}


def _counts(S):
    return S.order, S.translations, S.rotations


@pytest.mark.parametrize("name", sorted(SEED_SYSTEMS))
def test_seed_system_counts(name):
    rows, order, tr = SEED_SYSTEMS[name]
    S = us.ScrewSystem(np.array(rows, dtype=float))
    assert _counts(S) == (order, tr, order - tr)
    # reciprocal couples are the vectors orthogonal to the direction parts:
    assert S.reciprocal().translations == 3 - (order - tr)


@pytest.mark.parametrize("name", sorted(SEED_SYSTEMS))
@pytest.mark.parametrize("seed", range(3))
def test_counts_invariant_under_far_rigid_motion(name, seed):
    rows, order, tr = SEED_SYSTEMS[name]
    rng = np.random.default_rng(10_000 + seed)
    R = random_rotation(rng)
    p = unit(rng.normal(size=3)) * 1e3  # mechanism placed 1000 units from the origin
    moved = np.array(rows, dtype=float) @ adjoint(R, p).T
    S = us.ScrewSystem(moved)
    assert _counts(S) == (order, tr, order - tr)
    Sr = S.reciprocal()
    assert Sr.order == 6 - order
    assert Sr.translations == 3 - (order - tr)
    # covariance: the reciprocal of the moved system is the moved reciprocal system
    Sr0 = us.ScrewSystem(np.array(rows, dtype=float)).reciprocal()
    moved_r = np.asarray(Sr0.basis, dtype=float).reshape(-1, 6) @ adjoint(R, p).T
    assert Sr == us.ScrewSystem(moved_r)


@pytest.mark.parametrize("name", sorted(SEED_SYSTEMS))
def test_counts_invariant_under_transformed_method(name):
    rows, order, tr = SEED_SYSTEMS[name]
    rng = np.random.default_rng(11_000)
    R, p = random_rotation(rng), np.array([1e3, -2e3, 5e2])
    moved = np.array(
        [us.Screw.from_vector(np.array(r, dtype=float)).transformed(R, p).vector for r in rows]
    )
    assert _counts(us.ScrewSystem(moved)) == (order, tr, order - tr)


@pytest.mark.parametrize("name", sorted(SEED_SYSTEMS))
@pytest.mark.parametrize("k", [1e3, 1e-3])
def test_counts_invariant_under_length_unit_change(name, k):
    # Changing the length unit by k multiplies every moment part by k:
    # lines (s; k r x s); couples (0; k s) keep their direction.
    rows, order, tr = SEED_SYSTEMS[name]
    scale = np.diag([1, 1, 1, k, k, k])
    scaled = np.array(rows, dtype=float) @ scale
    S = us.ScrewSystem(scaled)
    assert _counts(S) == (order, tr, order - tr)
    assert S.reciprocal().order == 6 - order
    assert S.reciprocal().translations == 3 - (order - tr)


@pytest.mark.parametrize("name", ["RR_parallel", "cube1", "RRR_general", "UU_parallel_motion"])
def test_counts_with_explicit_length(name):
    # a mechanism in millimetres, told its characteristic length
    rows, order, tr = SEED_SYSTEMS[name]
    scaled = np.array(rows, dtype=float) @ np.diag([1, 1, 1, 1e3, 1e3, 1e3])
    S = us.ScrewSystem(scaled, length=1e3)
    assert _counts(S) == (order, tr, order - tr)


def _kind_counts(S):
    kinds = [b.kind for b in S.interpretable_basis()]
    return kinds.count("couple"), kinds.count("line"), kinds.count("screw")


def _expected_kind_counts(name, reciprocal):
    # Every seed system except H is spanned by lines and couples (its own rows), and a
    # basis with the most couples has exactly `translations` of them; so the expected
    # interpretable basis is (translations couples, rotations lines, 0 general).
    # H motion: only multiples of a pitch-h screw -> (0, 0, 1).
    # Reciprocals: couples = 3 - rotations(S); a line/couple basis exists for all of
    # them (constructed by hand in test_seed_examples.py, incl. the helical constraint
    # 2 couples + 3 lines), so lines = (6 - order) - couples.
    _, order, tr = SEED_SYSTEMS[name]
    if not reciprocal:
        return (0, 0, 1) if name == "H" else (tr, order - tr, 0)
    couples = 3 - (order - tr)
    return couples, 6 - order - couples, 0


@pytest.mark.parametrize("name", sorted(SEED_SYSTEMS))
@pytest.mark.parametrize("where", ["origin", "far", "mm"])
def test_interpretable_counts_invariant(name, where):
    rows = np.array(SEED_SYSTEMS[name][0], dtype=float)
    if where == "far":
        rng = np.random.default_rng(12_000)
        rows = rows @ adjoint(random_rotation(rng), np.array([800.0, -600.0, 300.0])).T
    elif where == "mm":
        rows = rows @ np.diag([1, 1, 1, 1e3, 1e3, 1e3])
    S = us.ScrewSystem(rows)
    assert _kind_counts(S) == _expected_kind_counts(name, reciprocal=False)
    assert _kind_counts(S.reciprocal()) == _expected_kind_counts(name, reciprocal=True)
    for sys_ in (S, S.reciprocal()):
        vecs = np.array([b.vector for b in sys_.interpretable_basis()]).reshape(-1, 6)
        assert sys_ == us.ScrewSystem(vecs)
        for b in sys_.interpretable_basis():
            s, s0 = np.asarray(b.s, dtype=float), np.asarray(b.s0, dtype=float)
            if b.kind == "couple":
                assert np.linalg.norm(s) <= 1e-9 * np.linalg.norm(s0)
            elif b.kind == "line":
                # zero pitch, relative to the size of the moment
                assert abs(s @ s0) <= 1e-9 * np.linalg.norm(s) * max(
                    np.linalg.norm(s0), np.linalg.norm(s)
                )


@pytest.mark.parametrize("seed", range(3))
def test_pairs_far_from_origin(seed):
    rng = np.random.default_rng(13_000 + seed)
    p = unit(rng.normal(size=3)) * 1e3
    a, b = unit(rng.normal(size=3)), unit(rng.normal(size=3))
    cases = [
        (us.pairs.revolute(a, p), 1, 0, (2, 3, 0)),
        (us.pairs.prismatic(a), 1, 1, (3, 2, 0)),
        (us.pairs.cylindrical(a, p), 2, 1, (2, 2, 0)),
        (us.pairs.universal(a, b, p), 2, 0, (1, 3, 0)),
        (us.pairs.spherical(p), 3, 0, (0, 3, 0)),
        (us.pairs.planar(a), 3, 2, (2, 1, 0)),
        (us.pairs.helical(a, p, 0.2), 1, 0, (2, 3, 0)),
    ]
    for pair, order, tr, cons_counts in cases:
        assert (pair.motion.order, pair.motion.translations) == (order, tr)
        assert pair.constraint.order == 6 - order
        assert pair.constraint.translations == 3 - (order - tr)
        assert _kind_counts(pair.constraint) == cons_counts
        assert pair.motion.reciprocal() == pair.constraint


def test_general_pitch_system_has_no_line_basis():
    # span{(x; h x), (y; h y)}: every member (a,b,0; ha,hb,0) has pitch h -> neither a
    # line nor a couple exists in it: both basis elements must be general screws.
    h = 0.5
    S = us.ScrewSystem(np.array([svec(X, ORG, h), svec(Y, ORG, h)]))
    basis = S.interpretable_basis()
    assert len(basis) == 2
    for b in basis:
        assert b.kind == "screw"
        assert b.pitch == pytest.approx(h)
    assert S == us.ScrewSystem(np.array([b.vector for b in basis]))


# ---------------------------------------------------------------------------
# Bad input
# ---------------------------------------------------------------------------


def test_screw_error_hierarchy():
    assert issubclass(us.ScrewError, us.UrdfScrewError)
    assert issubclass(us.UrdfScrewError, Exception)


@pytest.mark.parametrize(
    "bad", [np.zeros(5), np.zeros((3, 7)), np.zeros((2, 5)), np.zeros((2, 3, 6))]
)
def test_screw_system_wrong_shape(bad):
    with pytest.raises(us.ScrewError, match=r"(?i)shape"):
        us.ScrewSystem(bad)


@pytest.mark.parametrize("bad", [np.zeros(5), np.zeros(7), np.zeros((3, 7))])
def test_screw_from_vector_wrong_shape(bad):
    with pytest.raises(us.ScrewError, match=r"(?i)shape"):
        us.Screw.from_vector(bad)


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_screw_system_non_finite(value):
    rows = np.eye(6)[:3].copy()
    rows[1, 4] = value
    with pytest.raises(us.ScrewError, match=r"(?i)nan|inf|finite"):
        us.ScrewSystem(rows)


@pytest.mark.parametrize("value", [np.nan, np.inf])
def test_from_vector_non_finite(value):
    v = np.ones(6)
    v[2] = value
    with pytest.raises(us.ScrewError, match=r"(?i)nan|inf|finite"):
        us.Screw.from_vector(v)


@pytest.mark.parametrize("value", [np.nan, np.inf])
def test_line_non_finite(value):
    with pytest.raises(us.ScrewError, match=r"(?i)nan|inf|finite"):
        us.line([1.0, value, 0.0], [0.0, 0.0, 0.0])
    with pytest.raises(us.ScrewError, match=r"(?i)nan|inf|finite"):
        us.line([1.0, 0.0, 0.0], [0.0, value, 0.0])


def test_line_zero_direction():
    with pytest.raises(us.ScrewError, match=r"(?i)zero|direction"):
        us.line([0.0, 0.0, 0.0], [1.0, 2.0, 3.0])


def test_line_wrong_shape():
    with pytest.raises(us.ScrewError, match=r"(?i)shape"):
        us.line([1.0, 0.0], [0.0, 0.0, 0.0])


def test_reciprocal_product_wrong_shape():
    with pytest.raises(us.ScrewError, match=r"(?i)shape"):
        us.reciprocal_product(np.zeros(5), np.zeros(6))


def test_revolute_zero_axis():
    with pytest.raises(us.ScrewError):
        us.pairs.revolute([0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
