"""Tests of urdfscrew.figures.pictures: figures from data, the seed's convention, determinism."""

import hashlib
import subprocess
import sys

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew.figures import pictures
from urdfscrew.formats.models import bundled_model_names

PLATFORM_MODELS = [n for n in bundled_model_names() if n not in ("fourbar", "parallelogram")]


@pytest.fixture(scope="module")
def rps():
    mech = us.load("3rps")
    return mech, mech.assemble()


@pytest.mark.parametrize("name", PLATFORM_MODELS)
def test_every_bundled_platform_model_draws(name):
    mech = us.load(name)
    fig = pictures.draw(mech, show="platform-motions")
    # The number of drawn screws is the platform DOF (one per basis screw of the motion system).
    expected = us.analyse(mech, finite=False).mobility.dof
    assert len(fig.urdfscrew.screws) == expected
    assert all(d.role == "twist" for d in fig.urdfscrew.screws)
    w, h = fig.get_size_inches() * fig.dpi
    assert (round(w), round(h)) == (1200, 900)


def test_drawn_counts_match_the_chosen_systems(rps):
    mech, state = rps
    a = us.analyse(mech, state, finite=False)
    n_limb = sum(lb.constraint.order for lb in a.mobility.limbs)  # 3 × 1 force (seed Ex. 10)
    n_motion = a.mobility.dof
    n_elim = len(a.actuation.elimination_screws)
    fig = pictures.draw(mech, state, show="all")
    systems = [d.system for d in fig.urdfscrew.screws]
    assert sum(s.endswith("constraint wrenches") for s in systems) == n_limb == 3
    assert systems.count("platform motion twists") == n_motion == 3
    assert systems.count("elimination screws") == n_elim == 3
    # Every system drawn, and every kind of element, has a legend entry.
    labels = set(fig.urdfscrew.labels)
    assert set(systems) <= labels
    assert {"links", "base", "platform", "revolute joint", "prismatic joint"} <= labels


def test_line_vectors_are_drawn_on_their_axes(rps):
    mech, state = rps
    fig = pictures.draw(mech, state, show="all")
    for d in fig.urdfscrew.screws:
        sc = us.Screw.from_vector(d.plucker)
        start, end = np.array(d.start), np.array(d.end)
        seg = end - start
        if d.kind == "couple":
            # A free vector: drawn along its direction, arrow at `end`.
            np.testing.assert_allclose(seg / np.linalg.norm(seg), sc.direction, atol=1e-12)
            continue
        # Both ends lie on the axis: distance from the line (p, u) is |(x - p) × u|.
        p, u = sc.point, sc.direction
        for x in (start, end):
            assert np.linalg.norm(np.cross(x - p, u)) < 1e-9
        # Arrow along the screw's direction.
        assert seg @ u > 0


def test_wrenches_solid_twists_dashed_and_legend_names_the_convention(rps):
    mech, state = rps
    fig = pictures.draw(mech, state, show="all")
    assert "twists dashed, wrenches solid" in fig.urdfscrew.legend
    assert "hollow arrowhead" in fig.urdfscrew.legend
    ax = fig.axes[0]
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "couple vector (hollow head)" in labels and "line vector (solid head)" in labels
    styles = {ln.get_linestyle() for ln in ax.lines}
    assert "--" in styles and "-" in styles


def test_output_is_deterministic(tmp_path, rps):
    mech, state = rps
    digests = []
    for k in range(2):
        out = tmp_path / f"f{k}.png"
        pictures.save(pictures.draw(mech, state, show="limb-constraints"), str(out))
        digests.append(hashlib.sha256(out.read_bytes()).hexdigest())
    assert digests[0] == digests[1]


def test_couples_are_drawn_hollow_for_the_3upu():
    # 3-UPU limbs each exert one couple (seed Ex. 5): three hollow-headed solid arrows.
    fig = pictures.draw(us.load("3upu"), show="limb-constraints")
    kinds = [d.kind for d in fig.urdfscrew.screws]
    assert kinds == ["couple"] * 3


def test_bad_options():
    mech = us.load("3rps")
    with pytest.raises(us.UsageError, match="show must be one of"):
        pictures.draw(mech, show="everything")
    with pytest.raises(us.UsageError, match=r"\.png"):
        pictures.save(None, "figure.jpg")


def test_cli_draw(tmp_path):
    out = tmp_path / "f.png"
    res = subprocess.run([sys.executable, "-m", "urdfscrew", "draw", "3rrr", "--out", str(out)],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    for args in (["draw", "3rrr"], ["draw", "3rrr", "--out", str(tmp_path / "x.jpg")],
                 ["draw", "3rrr", "--show", "nope", "--out", str(out)]):
        res = subprocess.run([sys.executable, "-m", "urdfscrew", *args], capture_output=True,
                             text=True, timeout=300)
        assert res.returncode == 2 and res.stdout == ""
        assert res.stderr.startswith("urdfscrew: error:") and "Traceback" not in res.stderr


def test_planar_mechanisms_are_drawn_in_their_plane_by_default():
    # The 3-RPR (seed Example 8) moves in the plane z = 0: all revolute axes along z.
    mech = us.load("3rpr")
    fig = pictures.draw(mech)
    assert fig.urdfscrew.plane == pytest.approx((0.0, 0.0, 1.0))
    assert fig.axes[0].name == "rectilinear"
    assert "line vector normal to the plane" in fig.urdfscrew.labels
    fig3 = pictures.draw(mech, projection="3d")
    assert fig3.urdfscrew.plane is None and fig3.axes[0].name == "3d"
    # The 3-RPS is spatial: 3D by default, and "plane" is refused.
    assert pictures.draw(us.load("3rps"), show="limb-constraints").urdfscrew.plane is None
    with pytest.raises(us.UsageError, match="not planar"):
        pictures.draw(us.load("3rps"), projection="plane")
    with pytest.raises(us.UsageError, match="projection must be one of"):
        pictures.draw(mech, projection="flat")


def test_sweep_plot_shows_every_index_in_its_own_panel():
    from parallel_geometry import rpr_concurrent_phi

    mech = us.load("3rpr")
    phs = rpr_concurrent_phi()
    path = us.linear_path("pose", [0, 0, 0, 0, 0, phs - 0.15], [0, 0, 0, 0, 0, phs + 0.25], 8)
    fig = pictures.plot_sweep(us.sweep(mech, path))
    present = [k for k in ("index_inverse", "index_direct", "index_constraint")]
    assert len(fig.axes) == len(present) == 3
    styles = {(ln.get_linestyle(), ln.get_marker()) for ax in fig.axes for ln in ax.get_lines()
              if ln.get_label() in ("inverse (IKS)", "direct (DKS)", "constraint (CS)")}
    assert len(styles) == 3  # three distinct line style and marker pairs
    assert "located event" in fig.urdfscrew.labels


def test_wrapped_text_breaks_only_between_words():
    text = "an elimination screw: a force along the line through (0.1, -0.2, 0.35) with"
    lines = pictures.wrap_words(text, 12).split("\n")
    assert " ".join(lines) == text
    assert all(w in text.split() for ln in lines for w in ln.split())
    long_word = "(0.1234,-0.5678,0.9)"
    assert long_word in pictures.wrap_words(f"through {long_word} here", 8).split("\n")


@pytest.mark.parametrize("name", ["fourbar", "parallelogram"])
def test_a_linkage_draws_its_joints_without_platform_screws(name):
    fig = pictures.draw(us.load(name))
    assert fig.urdfscrew.screws == ()
    assert "linkage, mobility 1" in fig.axes[0].get_title()


def test_drawing_leaves_matplotlib_global_state_as_it_was(rps):
    """us.draw, plot_sweep and plot_map use the object API: no backend switch, no pyplot figure.

    A backend other than Agg is chosen first (the library used to force Agg), then restored.
    """
    import matplotlib
    import matplotlib.pyplot as plt

    mech, state = rps
    before = matplotlib.get_backend()
    try:
        matplotlib.use("pdf", force=True)
        used = matplotlib.get_backend()  # (as matplotlib spells it)
        figures = plt.get_fignums()
        sweep = us.sweep(mech, us.linear_path("actuators", [0.1, 0.1, 0.1], [0.12, 0.1, 0.1],
                                              steps=4))
        grid = us.workspace_map(mech, ["P1=0.1:0.12:3", "P2=0.1:0.12:3"], over="actuators")
        for fig in (us.draw(mech, state), us.plot_sweep(sweep), us.plot_map(grid)):
            assert fig.canvas.figure is fig
            assert matplotlib.get_backend() == used
            assert plt.get_fignums() == figures
    finally:
        matplotlib.use(before, force=True)
