"""The compiled gather equals the NumPy reference, and decides alike, on every bundled model."""

import subprocess
import sys

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew.batch import kinematics_kernels as kk
from urdfscrew.batch.plan import BatchPlan
from urdfscrew.formats.models import bundled_model_names
from urdfscrew.screws import rank_decisions as rd

needs_numba = pytest.mark.skipif(not kk.available(), reason="numba not installed")

PLATFORM_MODELS = [n for n in bundled_model_names() if us.load(n).platform is not None]


@pytest.fixture
def backend():
    """Switch backends inside a test; the default rule is restored afterwards."""
    yield rd.set_backend
    rd.set_backend(None)


def rpr_concurrent_phi():
    """3-RPR at x = y = 0: DKS at φ* = arccos(rp / rb) (seed Ex. 8; models/3rpr/README.md)."""
    return float(np.arccos(0.15 / 0.4))


def configurations(mech, n, seed):
    """Assembled configurations near the drawn one; for the 3-RPR also its DKS and its
    neighbours down to 1e-8 (marginal decisions), for the five-bar the events of a sweep."""
    rng = np.random.default_rng(seed)
    q0 = mech.assemble().q
    out = [q0]
    while len(out) < n:
        try:
            out.append(mech.assemble(q=q0 + 0.05 * rng.normal(size=q0.size)).q)
        except us.AssemblyError:
            continue
    if mech.name == "3rpr":
        phi = rpr_concurrent_phi()
        out += [mech.assemble(pose=(0, 0, 0, 0, 0, phi + d)).q for d in (1e-2, 1e-6, 1e-8, 0.0)]
    if mech.name == "fivebar":
        idx = [mech.model.joints[mech.model.getJointId(a)].idx_q for a in mech.actuators]
        t = np.linspace(0.0, 1.0, 24)
        vals = q0[idx] + 0.5 * np.sin(2 * np.pi * t[:, None] + np.array([0.0, np.pi])[None, :])
        sw = us.sweep(mech, us.Path("actuators", t, vals, tuple(mech.actuators)))
        assert sw.events  # DKS where the distal links align
        out += [e.q for e in sw.events]
    return np.array(out)


def both_gathers(plan, qs, backend):
    """(rows, centres, normalised rows, joint bases) from NumPy, then from the compiled kernels."""
    out = []
    for kind in ("numpy", "compiled"):
        assert backend(kind, min_batch=1) == kind
        rows, centres = plan.gather(qs)
        nrows = plan.normalise(rows, centres)
        out.append((rows, centres, nrows, plan.joint_bases(nrows)))
    return out


@needs_numba
@pytest.mark.parametrize("name", PLATFORM_MODELS)
def test_compiled_gather_equals_the_numpy_gather(name, backend):
    mech = us.load(name)
    plan = BatchPlan(mech)
    qs = configurations(mech, 6, seed=len(name))
    (rows, centres, nrows, bases), (crows, ccentres, cnrows, cbases) = both_gathers(plan, qs,
                                                                                    backend)
    np.testing.assert_allclose(crows, rows, rtol=0, atol=1e-12)
    np.testing.assert_allclose(ccentres, centres, rtol=0, atol=1e-12)
    np.testing.assert_allclose(cnrows, nrows, rtol=0, atol=1e-12)
    # joint bases: one-row edges as they were; a multi-row loop joint an orthonormal basis of
    # the same span (its projector), whichever basis each path chose
    for k in range(len(mech.loop_joints)):
        sl = plan.edge_rows[plan.n_tree + k]
        if sl.stop - sl.start > 1:
            proj = np.einsum("nki,nkj->nij", bases[:, sl], bases[:, sl])
            cproj = np.einsum("nki,nkj->nij", cbases[:, sl], cbases[:, sl])
            np.testing.assert_allclose(cproj, proj, rtol=0, atol=1e-12)
            gram = np.einsum("nik,njk->nij", cbases[:, sl], cbases[:, sl])
            np.testing.assert_allclose(gram, np.broadcast_to(np.eye(sl.stop - sl.start),
                                                             gram.shape), atol=1e-12)
            # the span is the joint's: the pseudo-inverse projector of its normalised rows
            x = nrows[:, sl]
            ref = np.einsum("nki,nkl,nlj->nij", x, np.linalg.inv(
                np.einsum("nik,njk->nij", x, x)), x)
            np.testing.assert_allclose(cproj, ref, atol=1e-10)
        else:
            np.testing.assert_allclose(cbases[:, sl], bases[:, sl], rtol=0, atol=1e-12)
    tree = slice(0, plan.n_tree)
    np.testing.assert_allclose(cbases[:, tree], bases[:, tree], rtol=0, atol=1e-12)


@needs_numba
@pytest.mark.parametrize("name", PLATFORM_MODELS)
def test_compiled_batch_decides_as_numpy(name, backend):
    mech = us.load(name)
    qs = configurations(mech, 6, seed=len(name) + 1)
    results = {}
    for kind in ("numpy", "compiled"):
        backend(kind, min_batch=1)
        results[kind] = BatchPlan(mech).analyse(qs)
    ref, got = results["numpy"], results["compiled"]
    for f, v in ref.__dict__.items():
        if isinstance(v, np.ndarray) and v.dtype.kind in "biu":
            np.testing.assert_array_equal(getattr(got, f), v, err_msg=f)
        elif isinstance(v, np.ndarray):
            np.testing.assert_allclose(getattr(got, f), v, rtol=1e-6, atol=1e-12, err_msg=f)
        else:
            assert getattr(got, f) == v, f
    if name == "3rpr":  # the DKS (last configuration) and its 1e-8 neighbour are flagged
        assert got.direct[-1] and got.index_direct[-1] < 1e-9


@needs_numba
def test_spherical_mechanism_centre_is_its_centre_of_rotation(backend):
    # Agile Eye: every joint axis passes through O (models/agileeye/README.md), so O is the
    # point nearest all axes, whatever the configuration.
    mech = us.load("agileeye")
    plan = BatchPlan(mech)
    backend("compiled", min_batch=1)
    _, centres = plan.gather(configurations(mech, 5, seed=3))
    np.testing.assert_allclose(centres, 0.0, atol=1e-12)


@needs_numba
def test_planar_mechanism_centre_takes_the_anchor_along_the_common_axis(backend):
    # 3-RRR: every axis is parallel to z, so the centre's z is not fixed by the axes and is the
    # anchor's (decision_frame module docstring); the anchor from Pinocchio, per configuration.
    mech = us.load("3rrr")
    plan = BatchPlan(mech)
    qs = configurations(mech, 5, seed=4)
    backend("compiled", min_batch=1)
    _, centres = plan.gather(qs)
    for q, c in zip(qs, centres, strict=True):
        mech.update(q)
        assert c[2] == pytest.approx(mech.frame_anchor()[2], abs=1e-12)


def test_orthonormal_rows_of_a_spherical_joint():
    # Lines (e_i ; m × e_i) through a point m: Gram matrix I + |m|² I − m mᵀ (eigenvalues 1 and
    # 1 + |m|², twice), span = the lines through m. Orthonormalised rows keep that span.
    rng = np.random.default_rng(7)
    m = rng.normal(size=(20, 3)) * np.array([[0.0], [1e-9], [1.0], [5.0]]).repeat(5, axis=0)
    rows = np.concatenate([np.broadcast_to(np.eye(3), (20, 3, 3)),
                           np.cross(m[:, None, :], np.eye(3)[None])], axis=-1)
    gram = np.einsum("nik,njk->nij", rows, rows)
    w = np.linalg.eigvalsh(gram)
    n2 = np.sum(m**2, axis=1)
    np.testing.assert_allclose(w, np.stack([np.ones(20), 1 + n2, 1 + n2], axis=1), atol=1e-12)
    q = kk.orthonormal_rows(rows)
    np.testing.assert_allclose(np.einsum("nik,njk->nij", q, q),
                               np.broadcast_to(np.eye(3), (20, 3, 3)), atol=1e-13)
    # the projector of the span from the SVD (the reference the joint bases used before)
    vt = np.linalg.svd(rows)[2][:, :3]
    np.testing.assert_allclose(np.einsum("nki,nkj->nij", q, q),
                               np.einsum("nki,nkj->nij", vt, vt), atol=1e-13)
    if kk.available():
        got = kk.orthonormalise(rows, np.array([0]), np.array([3]))
        # The same Gram-Schmidt, summed in another order (NumPy's einsum, numba's loops; a
        # numba/LLVM release may vectorise differently): a few ulps of the unit rows, grown by
        # the Gram matrix's condition number 1 + |m|², not bit equality.
        tol = 1e-14 * (1.0 + n2)[:, None, None]
        assert np.all(np.abs(got - q) <= tol), np.max(np.abs(got - q) / tol)


def test_small_batches_and_a_missing_compiler_use_numpy(backend, monkeypatch):
    mech = us.load("3rps")
    plan = BatchPlan(mech)
    qs = configurations(mech, 3, seed=5)
    backend("numpy")
    ref = plan.analyse(qs)

    def refuse(*_):
        raise AssertionError("the compiled gather ran")

    monkeypatch.setattr(kk, "gather", refuse)
    backend(None)  # default rule: 3 configurations are below the minimum batch
    assert kk.wanted(3) is False
    small = plan.analyse(qs)
    monkeypatch.setitem(kk._kernels, "fns", None)  # numba missing (or failing to compile)
    monkeypatch.setitem(kk._kernels, "tried", True)
    backend(None, min_batch=1)
    assert kk.wanted(100) is False
    missing = plan.analyse(qs)
    for got in (small, missing):
        np.testing.assert_array_equal(got.dof, ref.dof)
        np.testing.assert_array_equal(got.direct, ref.direct)
        np.testing.assert_allclose(got.index_direct, ref.index_direct, rtol=1e-9)


def test_one_analysis_does_not_import_numba():
    code = ("import sys, urdfscrew as us\n"
            "m = us.load('3rps')\n"
            "us.analyse(m, m.assemble(), finite=False)\n"
            "from urdfscrew.batch.plan import BatchPlan\n"
            "BatchPlan(m).analyse(m.assemble().q[None])\n"
            "print('numba' in sys.modules)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"


# -- no silent compile: the hook the CLI uses ---------------------------------------------------
@needs_numba
def test_prepare_announces_a_compile_only_when_one_is_pending(monkeypatch):
    heard = []
    monkeypatch.setattr(kk, "compile_pending", lambda: True)
    assert kk.prepare(heard.append)  # the kernels run
    assert heard == [kk.COMPILE_SECONDS]
    heard.clear()
    monkeypatch.setattr(kk, "compile_pending", lambda: False)
    assert kk.prepare(heard.append)
    assert heard == []


@needs_numba
def test_once_loaded_every_kernel_is_in_the_cache_and_nothing_is_pending():
    assert kk.prepare()
    assert kk.compile_pending() is False


def test_the_numpy_backend_never_compiles(monkeypatch):
    monkeypatch.setenv("URDFSCREW_KERNELS", "numpy")
    assert kk.compile_pending() is False
