"""The rank rules, and the compiled backend deciding as the NumPy reference on every model."""

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew.batch.plan import BatchPlan
from urdfscrew.closure.freedoms import mechanism_freedoms
from urdfscrew.formats.models import bundled_model_names
from urdfscrew.linalg import small_svd
from urdfscrew.screws import rank_decisions as rd

needs_numba = pytest.mark.skipif(not small_svd.available(), reason="numba not installed")


@pytest.fixture
def backend():
    """Switch backends inside a test; the default rule is restored afterwards."""
    yield rd.set_backend
    rd.set_backend(None)


# -- the rules, on singular values known by construction --------------------------------------
def test_relative_and_absolute_rank():
    sv = np.array([[2.0, 1.0, 1e-10, 0.0], [0.5, 1e-10, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]])
    # relative: σ > 1e-9 σ1 -> 2e-9, 5e-10 (1e-10 is below both), 0 without any value
    assert rd.rank(sv, 1e-9).tolist() == [2, 1, 0]
    # absolute: σ > 1e-9 max(1, σ1) -> thresholds 2e-9, 1e-9, 1e-9
    assert rd.rank(sv, 1e-9, absolute=True).tolist() == [2, 1, 0]
    assert rd.rank(np.array([3.0, 2e-9, 1e-9]), 1e-9) == 1  # 2e-9 < 3e-9: one value
    assert rd.rank(np.zeros((2, 0)), 1e-9).tolist() == [0, 0]


def test_index_ratio_conventions():
    sv = np.array([[4.0, 2.0, 1.0], [0.0, 0.0, 0.0]])
    assert rd.index_ratio(sv, 2).tolist() == [0.5, 0.0]  # σ2/σ1; 0 where σ1 = 0
    assert rd.index_ratio(sv, 0).tolist() == [1.0, 1.0]  # nothing to lose
    assert rd.index_ratio(sv, 4).tolist() == [0.0, 0.0]  # fewer values than g
    assert rd.index_ratio(np.array([0.5, 0.25]), 2, absolute=True) == 0.25  # against max(1, σ1)
    assert rd.index_ratio(sv, np.array([1, 3])).tolist() == [1.0, 0.0]


def test_conditioning_and_direction_threshold():
    sv = np.array([[4.0, 2.0, 1e-3], [1.0, 0.0, 0.0]])
    assert rd.conditioning(sv, np.array([3, 0])).tolist() == [4e3, 1.0]
    eps = np.finfo(float).eps
    assert rd.direction_threshold(1e-9, 1.0) == 1e-9
    assert rd.direction_threshold(1e-9, 1e9) == pytest.approx(100 * eps * 1e9)


def test_marginal_is_a_value_within_a_hundred_times_the_threshold():
    assert not rd.marginal(np.array([1.0, 0.5, 1e-15]), 1e-9)  # 1e-15 < 1e-11: clearly zero
    assert rd.marginal(np.array([1.0, 0.5, 1e-8]), 1e-9)  # 1e-8 < 1e-7: could flip
    assert not rd.marginal(np.array([1.0, 0.5, 1e-6]), 1e-9)  # clearly above
    assert rd.marginal(np.array([1.0]), 1e-9, np.array([1e-8]), 1e-9)  # a direction part


def test_lie_closure_of_known_algebras():
    # rotations about the z axis and translations along x, y: the planar motions se(2), closed
    rz, tx, ty = np.eye(6)[2], np.eye(6)[3], np.eye(6)[4]
    assert rd.lie_closed(np.array([rz, tx, ty]), None, 1e-9)
    # rotations about x and y without z: [ωx, ωy] = ωz leaves the span
    assert not rd.lie_closed(np.eye(6)[:2], None, 1e-9)
    batch = np.stack([np.array([rz, tx, ty]), np.array([np.eye(6)[0], np.eye(6)[1], ty])])
    assert rd.lie_closed(batch, np.ones((2, 3), bool), 1e-9).tolist() == [True, False]


def test_lie_closure_of_one_system_is_the_batched_rule():
    # One system without a mask takes its own path (the same steps on one basis): the same
    # decision, and the same type, as the batched rule (a mask of every row) on known algebras.
    # Closed: se(2) (above); the rotations about a point p (so(3) moved: the lines through p);
    # the three translations; one screw of pitch 0.2; all twists. Not closed: rotations about x
    # and y (above); rotations about two skew lines (their bracket is a third screw); a rotation
    # about z with a translation along x ([ωz, vx] = vy leaves the span).
    p = np.array([0.3, -0.1, 0.2])
    about_p = np.array([np.concatenate([e, np.cross(p, e)]) for e in np.eye(3)])
    skew = np.array([[0, 0, 1, 0, 0, 0], [1, 0, 0, 0, 0.5, 0]], float)
    cases = {"about p": (about_p, True), "translations": (np.eye(6)[3:], True),
             "one screw": (np.array([[0, 0, 1, 0, 0, 0.2]], float), True),
             "all": (np.eye(6), True), "x and y": (np.eye(6)[:2], False),
             "skew lines": (skew, False), "z and x": (np.eye(6)[[2, 3]], False)}
    for name, (rows, closed) in cases.items():
        basis = us.ScrewSystem(rows).normalised_basis
        one = rd.lie_closed(basis, None, 1e-9)
        batched = rd.lie_closed(basis[None], np.ones((1, basis.shape[0]), bool), 1e-9)[0]
        assert bool(one) is closed and bool(batched) is closed, name
        assert type(one) is type(batched) is np.bool_, name


def test_unknown_backend_is_a_usage_error(backend, monkeypatch):
    with pytest.raises(us.UsageError, match="unknown kernel backend 'lapack'"):
        backend("lapack")
    monkeypatch.setenv("URDFSCREW_KERNELS", "fortran")
    with pytest.raises(us.UsageError, match="URDFSCREW_KERNELS='fortran'"):
        backend(None)


def test_a_missing_compiler_falls_back_to_numpy(backend, monkeypatch):
    monkeypatch.setattr(small_svd, "available", lambda: False)
    assert backend("compiled") == "numpy"
    assert rd.svd(np.eye(3)[None], compute_uv=False).tolist() == [[1.0, 1.0, 1.0]]


# -- the compiled SVD against matrices with known singular values -----------------------------
@needs_numba
@pytest.mark.parametrize("shape", [(5, 6), (6, 6), (18, 6), (6, 3), (3, 6), (1, 6)])
def test_compiled_svd_recovers_constructed_singular_values(shape):
    rng = np.random.default_rng(sum(shape))
    m, n = shape
    r = min(m, n)
    known = np.array([3.0, 1.0, 1e-4, 1e-8, 1e-12, 0.0])[:r]
    mats, want = [], []
    for _ in range(50):
        u, _ = np.linalg.qr(rng.normal(size=(m, m)))
        v, _ = np.linalg.qr(rng.normal(size=(n, n)))
        mats.append(u[:, :r] @ np.diag(known) @ v[:, :r].T)
        want.append(known)
    a = np.array(mats)
    u, s, vt = small_svd.svd(a, True, True)
    # backward stable: each σ within a few ε σ1 of the constructed one
    np.testing.assert_allclose(s, np.array(want), rtol=0, atol=50 * np.finfo(float).eps * 3.0)
    np.testing.assert_allclose(np.einsum("nij,nkj->nik", vt, vt),
                               np.broadcast_to(np.eye(n), (50, n, n)), atol=1e-13)
    np.testing.assert_allclose(np.einsum("nij,nj,njk->nik", u, s, vt[:, :r]), a, atol=1e-13)


# -- both backends decide alike on every bundled model ----------------------------------------
def _configurations(mech, n, seed):
    """Assembled configurations near the drawn one, and events of a sweep (near-singular)."""
    rng = np.random.default_rng(seed)
    q0 = mech.assemble().q
    out = [q0]
    while len(out) < n:
        try:
            out.append(mech.assemble(q=q0 + 0.05 * rng.normal(size=q0.size)).q)
        except us.AssemblyError:
            continue
    return out


def _decisions(d, path=""):
    """The decisions inside an analysis dict: (path, value) of every order, count and flag."""
    keys = {"order", "translations", "rotations", "dof", "constraint_order", "marginal",
            "redundant_constraints", "lie_closed", "locked_dof", "inverse", "direct",
            "constraint", "underactuated", "kind"}
    out = []
    if isinstance(d, dict):
        for k, v in d.items():
            if k in keys and isinstance(v, (bool, int, str)):
                out.append((f"{path}/{k}", v))
            elif k == "indices" and isinstance(v, dict):
                out += [(f"{path}/indices/{i}", ("index", x)) for i, x in v.items()]
            else:
                out += _decisions(v, f"{path}/{k}")
    elif isinstance(d, list):
        for i, v in enumerate(d):
            out += _decisions(v, f"{path}[{i}]")
    return out


def _agree(ref, got):
    assert [p for p, _ in ref] == [p for p, _ in got]
    for (p, a), (_, b) in zip(ref, got, strict=True):
        if isinstance(a, tuple):
            assert b[1] == pytest.approx(a[1], rel=1e-6, abs=1e-12), p
        else:
            assert a == b, p


@needs_numba
@pytest.mark.parametrize("name", bundled_model_names())
def test_backends_decide_alike_on_every_bundled_model(name, backend):
    results = {}
    for kind in ("numpy", "compiled"):
        assert backend(kind, min_batch=1) == kind  # single matrices compiled too
        mech = us.load(name)
        qs = _configurations(mech, 2, seed=len(name))
        if mech.platform is not None:
            per = [_decisions(us.analyse(mech, us.Configuration(q, 0.0), finite=False)
                              .to_dict()) for q in qs]
        else:  # no platform (a closed chain alone): its freedoms, from the closure's SVD
            per = [[("freedoms", th.shape[0])] + [(f"sv{i}", ("index", x / sv[0]))
                                                  for i, x in enumerate(sv)]
                   for th, sv in (mechanism_freedoms(mech, q, 1e-9) for q in qs)]
        batch = BatchPlan(mech).analyse(np.array(qs)) if mech.platform is not None else None
        results[kind] = (per, batch)
    for ref, got in zip(results["numpy"][0], results["compiled"][0], strict=True):
        _agree(ref, got)
    rb, cb = results["numpy"][1], results["compiled"][1]
    if rb is not None:
        for f, v in rb.__dict__.items():
            if isinstance(v, np.ndarray) and v.dtype.kind in "biu":
                np.testing.assert_array_equal(v, getattr(cb, f), err_msg=f)
            elif isinstance(v, np.ndarray):
                np.testing.assert_allclose(getattr(cb, f), v, rtol=1e-6, atol=1e-12, err_msg=f)


@needs_numba
@pytest.mark.parametrize("delta", [1e-2, 1e-4, 1e-6, 1e-8, 0.0])
def test_backends_decide_alike_near_a_direct_singularity(delta, backend):
    # 3-RPR at x = y = 0: DKS at φ* = arccos(rp / rb) (seed Ex. 8); the direct index goes to 0
    # linearly in φ − φ*, so δ = 1e-8 puts it near 1e-8, inside the marginal band of 1e-9.
    rp, rb = 0.15, 0.4  # models/3rpr/README.md defaults
    phi = np.arccos(rp / rb) + delta
    out = {}
    for kind in ("numpy", "compiled"):
        backend(kind, min_batch=1)
        mech = us.load("3rpr")
        state = mech.assemble(pose=(0, 0, 0, 0, 0, phi))
        a = us.analyse(mech, state, finite=False)
        out[kind] = (_decisions(a.to_dict()), BatchPlan(mech).analyse(state.q[None]),
                     a.singularity.indices["direct"])
    _agree(out["numpy"][0], out["compiled"][0])
    assert out["numpy"][1].direct[0] == out["compiled"][1].direct[0]
    assert out["compiled"][1].index_direct[0] == pytest.approx(out["numpy"][1].index_direct[0],
                                                               rel=1e-6, abs=1e-13)
    if delta <= 1e-8:
        assert out["numpy"][2] < 1e-7  # the case is as marginal as intended


@needs_numba
def test_compiled_svd_of_degenerate_matrices_in_one_block():
    # by hand: two equal rows (1, 0, ..) give σ = (√2, 0); a zero matrix σ = 0; rows e1, 2 e2,
    # 3 e3 give (3, 2, 1) with right vectors ±e3, ±e2, ±e1 and the complement e4..e6.
    a = np.zeros((40, 3, 6))  # 40 > one block of 32: the remainder block is exercised too
    a[0, 0, 0] = a[0, 1, 0] = 1.0
    a[2] = np.diag([1.0, 2.0, 3.0]) @ np.eye(6)[:3]
    a[3:] = np.random.default_rng(3).normal(size=(37, 3, 6))
    u, s, vt = small_svd.svd(a, True, True)
    # The kernel is compiled with fastmath reassoc/contract: LLVM may reorder and fuse its sums
    # differently in another release, so the hand values hold to a few ulps of each matrix's
    # scale (1e-14 × its largest singular value; vectors are unit), not to the last bit.
    np.testing.assert_allclose(s[0], [np.sqrt(2.0), 0.0, 0.0], atol=1e-14 * np.sqrt(2.0))
    np.testing.assert_allclose(s[1], [0.0, 0.0, 0.0], atol=0)  # zeros stay exact zeros
    np.testing.assert_allclose(s[2], [3.0, 2.0, 1.0], rtol=0, atol=1e-14 * 3.0)
    np.testing.assert_allclose(np.abs(vt[2, :3]), np.eye(6)[[2, 1, 0]], atol=1e-14)
    np.testing.assert_allclose(np.abs(vt[2, 3:]) @ np.eye(6)[:3].T, 0.0, atol=1e-14)
    np.testing.assert_allclose(np.einsum("nij,nkj->nik", vt, vt),
                               np.broadcast_to(np.eye(6), (40, 6, 6)), atol=1e-14)
    scale = float(s.max())
    np.testing.assert_allclose(s[3:], np.linalg.svd(a[3:], compute_uv=False),
                               atol=1e-14 * scale)
    np.testing.assert_allclose(np.einsum("nij,nj,njk->nik", u, s, vt[:, :3]), a,
                               atol=1e-14 * scale)


@needs_numba
@pytest.mark.parametrize("scale", [1e-150, 1e-3, 1e150])
def test_compiled_svd_is_homogeneous_in_the_scale_of_the_matrix(scale):
    # σ(cA) = c σ(A), V unchanged: for matrices of tiny or huge entries too (no NaN, no
    # underflowed reflection). Scales are compared with the unscaled batch decomposed alike.
    rng = np.random.default_rng(11)
    a = rng.normal(size=(20, 5, 6))
    a[:, 4] = a[:, 0] + a[:, 1]  # rank 4: one σ is round-off
    _, s1, vt1 = small_svd.svd(a, True, False)
    _, s2, vt2 = small_svd.svd(a * scale, True, False)
    assert np.all(np.isfinite(s2)) and np.all(np.isfinite(vt2))
    np.testing.assert_allclose(s2[:, :4] / scale, s1[:, :4], rtol=1e-12)
    assert np.all(s2[:, 4] / scale < 1e-14 * s1[:, 0])
    np.testing.assert_allclose(np.abs(np.einsum("nij,nij->ni", vt1[:, :4], vt2[:, :4])), 1.0,
                               atol=1e-10)


def test_index_ratio_of_one_order_is_the_general_rule_to_the_bit():
    # index_ratio reads σ_g directly when one int order applies to every matrix; the values
    # must be those of the general (per-matrix order) rule, bit for bit, for both rules.
    rng = np.random.default_rng(11)
    sv = -np.sort(-rng.uniform(0.0, 3.0, size=(7, 5)), axis=1)
    sv[2] = 0.0
    for g in range(0, 7):
        for absolute in (False, True):
            fast = rd.index_ratio(sv, g, absolute=absolute)
            general = rd.index_ratio(sv, np.full(7, g), absolute=absolute)
            assert np.array_equal(fast, general), (g, absolute)
            assert np.array_equal(rd.index_ratio(sv[0], g, absolute=absolute),
                                  rd.index_ratio(sv[0], np.array(g), absolute=absolute))
