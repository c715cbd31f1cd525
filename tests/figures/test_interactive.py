"""Tests of urdfscrew.figures.interactive and urdfscrew.figures.scene: the drawn data, without a
browser.

Expected counts come from the mechanisms' structure and the seed: the 3-RPS limbs each exert one
constraint force through the spherical joint centre, parallel to the revolute axis (Example 10),
so the platform has 3 DOF; each RPS limb has 5 joint freedoms, one of them prismatic (a
translation: a couple). The 3-UPU limbs each exert one constraint couple (Example 5).
"""

import json
import subprocess
import sys
from html.parser import HTMLParser

import numpy as np
import pytest

import urdfscrew as us
from parallel_geometry import rpr_concurrent_phi
from urdfscrew.figures import scene as view_scene
from urdfscrew.figures.interactive import to_html, view, write_html
from urdfscrew.figures.scene import Scene, SystemSpec, ViewScrew
from urdfscrew.mechanism.pairs import joint_pairs, pair_names
from urdfscrew.screws.wording import fmt_num


@pytest.fixture(scope="module")
def rps_view():
    mech = us.load("3rps")
    return mech, view(mech, show="all")


def screws_part(fig, system):
    """The midpoint trace of a system: one point per drawn screw, its kind in customdata."""
    for tr in fig.data:
        if tr.meta and tr.meta.get("system") == system and tr.meta.get("part") == "screws":
            return tr
    raise AssertionError(f"no screws trace for {system}")


def test_3rps_counts_kinds_and_convention(rps_view):
    mech, fig = rps_view
    sc = fig.urdfscrew.scenes[0]
    for k in (1, 2, 3):
        assert sc.count(f"limb {k} constraint wrenches", "line") == 1
        assert sc.count(f"limb {k} constraint wrenches") == 1
        assert sc.count(f"limb {k} joint twists") == 5
        assert sc.count(f"limb {k} joint twists", "couple") == 1
    assert sc.count("platform motion twists") == 3
    assert sc.count("actuation screws") == 3 and sc.count("elimination screws") == 3
    # The figure's own traces say the same, and carry the seed's line styles.
    for spec in fig.urdfscrew.systems:
        tr = screws_part(fig, spec.name)
        assert list(tr.customdata or []) == [s.kind for s in sc.screws if s.system == spec.name]
        lines = next(t for t in fig.data if t.meta == {"system": spec.name, "part": "lines",
                                                       "role": spec.role})
        assert lines.line.dash == ("dash" if spec.role == "twist" else "solid")
        assert spec.role == ("twist" if "twist" in spec.name or spec.key == "actuation"
                             else "wrench")


def test_3rps_constraint_forces_pass_through_the_spherical_centres(rps_view):
    mech, fig = rps_view
    sc = fig.urdfscrew.scenes[0]
    for k, lb in enumerate(mech.limbs, start=1):
        (s,) = [x for x in sc.screws if x.system == f"limb {k} constraint wrenches"]
        a, b = np.array(s.start), np.array(s.end)
        u = (b - a) / np.linalg.norm(b - a)
        # The force passes through the limb's spherical centre (where its last joint is
        # drawn, for a tree S too: three revolutes at one point) ...
        # (the scene names the S as the pair the three revolutes make: mechanism.pairs)
        (last,) = pair_names([lb.joints[-1]], joint_pairs(mech))
        centre = np.array(next(j.point for j in sc.joints if j.name == last))
        assert np.linalg.norm(np.cross(centre - a, u)) < 1e-9 * mech.length
        # ... parallel to the axis of its revolute joint (the limb's first joint).
        r_twist = next(x for x in sc.screws if x.label == lb.joints[0])
        assert np.linalg.norm(np.cross(u, np.array(r_twist.plucker[:3]))) < 1e-9
        assert s.text.startswith("force along the line through")


def test_drawn_segments_lie_on_their_screws(rps_view):
    _, fig = rps_view
    for s in fig.urdfscrew.scenes[0].screws:
        sc = us.Screw.from_vector(s.plucker)
        a, b = np.array(s.start), np.array(s.end)
        seg = b - a
        np.testing.assert_allclose(seg / np.linalg.norm(seg), sc.direction, atol=1e-12)
        if s.kind != "couple":
            for x in (a, b):
                assert np.linalg.norm(np.cross(x - sc.point, sc.direction)) < 1e-9


def test_hover_shows_words_and_plucker_coordinates(rps_view):
    _, fig = rps_view
    sc = fig.urdfscrew.scenes[0]
    tr = screws_part(fig, "limb 1 constraint wrenches")
    (s,) = [x for x in sc.screws if x.system == "limb 1 constraint wrenches"]
    text = tr.hovertext[0]
    assert "force along the line through" in text
    p = fmt_num
    assert f"(s ; s0) = ({p(s.plucker[0])}, {p(s.plucker[1])}, {p(s.plucker[2])} ;" in text


def test_3upu_constraint_couples_have_hollow_heads():
    fig = view(us.load("3upu"), show="limb-constraints")
    sc = fig.urdfscrew.scenes[0]
    for k in (1, 2, 3):
        assert [s.kind for s in sc.screws if s.system == f"limb {k} constraint wrenches"] == [
            "couple"]
        hollow = next(t for t in fig.data if t.meta["system"] == f"limb {k} constraint wrenches"
                      and t.meta["part"] == "hollow heads")
        solid = next(t for t in fig.data if t.meta["system"] == f"limb {k} constraint wrenches"
                     and t.meta["part"] == "solid heads")
        assert len(hollow.x) > 0 and len(solid.x or ()) == 0


def test_show_sets_what_is_visible_and_everything_is_in_the_legend():
    fig = view(us.load("3rps"), show=["limb-constraints"])
    vis = {t.meta["system"]: t.visible for t in fig.data if t.meta["part"] == "lines"}
    assert vis["limb 1 constraint wrenches"] is True
    assert vis["platform motion twists"] == "legendonly"
    legend = {t.name for t in fig.data if t.showlegend}
    assert {s.name for s in fig.urdfscrew.systems} <= legend
    with pytest.raises(us.UsageError, match="unknown system 'nope'"):
        view(us.load("3rps"), show="nope")


def test_finite_pitch_screws_are_labelled_with_their_pitch():
    spec = SystemSpec("platform motion twists", "twist", "platform-motions", "#000000")
    h = us.screw([0, 0, 1], [0, 0, 0], 0.25)
    s = ViewScrew(spec.name, "twist", "screw", "", (0, 0, -1), (0, 0, 1), tuple(h.vector),
                  0.25, "screw motion")
    from urdfscrew.figures.plotly_traces import TraceBuilder

    b = TraceBuilder([spec], ["revolute"], 1.0, [spec.name], pitched=[spec.name])
    traces = b.traces(Scene((s,), (), (), (), (), ""))
    styles = b.styles()
    i = next(k for k, st in enumerate(styles) if st["meta"]["part"] == "screws")
    assert traces[i]["text"] == ["h=0.25"]


class PageParts(HTMLParser):
    """The tags of a page (script bodies are not parsed: plotly.js may spell anything)."""

    def __init__(self) -> None:
        super().__init__()
        self.tags: list[tuple[str, dict[str, str | None]]] = []
        self.scripts: list[tuple[dict[str, str | None], str]] = []

        self.in_script = False

    def handle_starttag(self, tag, attrs):
        self.tags.append((tag, dict(attrs)))
        if tag == "script":
            self.scripts.append((dict(attrs), ""))
            self.in_script = True

    def handle_endtag(self, tag):
        if tag == "script":
            self.in_script = False

    def handle_data(self, data):
        if self.in_script:
            attrs, body = self.scripts[-1]
            self.scripts[-1] = (attrs, body + data)


def test_html_is_self_contained(tmp_path, rps_view):
    _, fig = rps_view
    out = tmp_path / "v.html"
    write_html(fig, str(out))
    page = PageParts()
    page.feed(out.read_text(encoding="utf-8"))
    # No element of the page loads anything: no script src, no link, no src/href anywhere.
    for tag, attrs in page.tags:
        assert tag != "link" and "src" not in attrs and "href" not in attrs, (tag, attrs)
    # Our figure data, then plotly.js, then our own script that draws the figure.
    data = [body for attrs, body in page.scripts if attrs.get("id") == "urdfscrew-figure"]
    assert len(data) == 1 and len(json.loads(data[0])["data"]) == len(fig.data)
    ours = [body for attrs, body in page.scripts if "window.urdfscrewReady" in body]
    assert len(ours) == 1 and "Plotly.newPlot" in ours[0]
    with pytest.raises(us.UsageError, match=r"\.html"):
        write_html(fig, str(tmp_path / "v.png"))
    assert to_html(fig).startswith("<!DOCTYPE html>")


@pytest.fixture(scope="module")
def rpr_sweep():
    # The planar 3-RPR through its direct singularity (seed Example 8): x = y = 0, the DKS at
    # cos φ = rp / rb; 9 samples with φ* at t = 0.375.
    mech = us.load("3rpr")
    phs = rpr_concurrent_phi()
    path = us.linear_path("pose", [0, 0, 0, 0, 0, phs - 0.15], [0, 0, 0, 0, 0, phs + 0.25], 8)
    return mech, us.sweep(mech, path)


def test_sweep_view_has_one_frame_per_sample_and_the_events(rpr_sweep):
    mech, sw = rpr_sweep
    fig = view(mech, sw)
    d = fig.urdfscrew
    assert len(fig.frames) == len(d.scenes) == sw.t.size == 9
    assert len(fig.layout.sliders[0].steps) == 9
    assert [e[0] for e in d.events] == ["DKS"]
    assert d.events[0][2] == 3  # t* = 0.375 is sample 3 (t = 3/8)
    # The mechanism moves: the platform outline differs between the first and last frames.
    assert d.scenes[0].platform != d.scenes[-1].platform
    # One panel per index, so no curve hides another (the three are all drawn).
    index_axes = [t.yaxis for t in fig.data if t.meta and t.meta.get("part") == "index"]
    assert len(index_axes) == len(set(index_axes)) == 3
    # The current-sample marker moves with the frame, along the path's own coordinate: only
    # yaw changes (phi* - 0.15 .. phi* + 0.25), so the panels are drawn against yaw, not t.
    phs = rpr_concurrent_phi()
    assert fig.layout.xaxis.title.text == "yaw"
    marker = [list(f.data[-1].x) for f in fig.frames]  # (plotly may hold a tuple or a list)
    assert marker[0] == pytest.approx([phs - 0.15] * 2)
    assert marker[-1] == pytest.approx([phs + 0.25] * 2)


def test_view_of_a_sweep_of_another_model_is_refused(rpr_sweep):
    _, sw = rpr_sweep
    with pytest.raises(us.UsageError, match="the sweep is of '3rpr'"):
        view(us.load("3rps"), sw)


def test_planar_normal():
    # The 3-RPR: every joint twist in the planar subgroup about z (seed Example 8).
    mech = us.load("3rpr")
    state = mech.assemble()
    rows = [r for rs in mech.edge_screws(state) for r in rs]
    np.testing.assert_allclose(view_scene.planar_normal(rows, mech.length), [0, 0, 1],
                               atol=1e-9)
    rps = us.load("3rps")
    rows = [r for rs in rps.edge_screws(rps.assemble()) for r in rs]
    assert view_scene.planar_normal(rows, rps.length) is None
    # A screw (pitch 0.1) along z is not planar; a translation along z is not either.
    assert view_scene.planar_normal([us.screw([0, 0, 1], [0, 0, 0], 0.1).vector], 1.0) is None
    assert view_scene.planar_normal([[0, 0, 1, 0, 0, 0], [0, 0, 0, 0, 0, 1]], 1.0) is None


def run(*args):
    return subprocess.run([sys.executable, "-m", "urdfscrew", *args], capture_output=True,
                          text=True, timeout=300)


def test_cli_view(tmp_path):
    out = tmp_path / "v.html"
    res = run("view", "3rrr", "--show", "all", "--html", str(out))
    assert res.returncode == 0, res.stderr
    assert res.stdout.startswith(f"wrote {out}") and "file://" in res.stdout
    assert out.read_text(encoding="utf-8").startswith("<!DOCTYPE html>")
    for args in (["view", "3rrr"], ["view", "3rrr", "--html", str(tmp_path / "x.png")],
                 ["view", "3rrr", "--show", "nope", "--html", str(out)]):
        res = run(*args)
        assert res.returncode == 2 and res.stdout == "", res.stderr
        assert res.stderr.startswith("urdfscrew: error:") and "Traceback" not in res.stderr


def test_cli_sweep_html(tmp_path):
    out = tmp_path / "s.html"
    phs = rpr_concurrent_phi()
    res = run("sweep", "3rpr", "--from-pose", "0", "0", "0", "0", "0", repr(phs - 0.15),
              "--to-pose", "0", "0", "0", "0", "0", repr(phs + 0.25), "--steps", "4",
              "--html", str(out))
    assert res.returncode == 0, res.stderr
    assert "5 frames" in res.stdout and "DKS at t" in res.stdout
    res = run("sweep", "3rpr", "--from-pose", *["0"] * 6, "--to-pose", *["0"] * 6,
              "--html", str(tmp_path / "s.csv"))
    assert res.returncode == 2 and "must be an .html file" in res.stderr


def test_a_linkage_shows_its_skeleton_and_joint_twists():
    # The four-bar: four revolute joints, mobility 1, no platform.
    fig = view(us.load("fourbar"))
    sc = fig.urdfscrew.scenes[0]
    assert [s.name for s in fig.urdfscrew.systems] == ["joint twists"]
    assert sc.count("joint twists", "line") == 4 and len(sc.joints) == 4
    assert sc.summary == "linkage, mobility 1"


def test_map_view_draws_the_mechanism_at_sub_grid_cells():
    # A 5 x 4 map of the 3-RPR over (x, y): every cell drawn (fewer than FRAMES_PER_AXIS
    # along each axis), the heatmap holds every cell, clicking maps each cell to a frame.
    from urdfscrew.figures.map_view import view_map
    from urdfscrew.maps.grids import parse_axis

    mech = us.load("3rpr", {"actuation": "P"})
    res = us.workspace_map(mech, [parse_axis("x=-0.1:0.1:5"), parse_axis("y=-0.1:0.1:4")],
                           over="pose", fixed={"yaw": 0.3})
    fig = view_map(mech, res)
    reach = np.asarray(res.reachable)
    assert len(fig.frames) == int(reach.sum()) == len(fig.urdfscrew.scenes)
    heat = next(t for t in fig.data if t.type == "heatmap")
    assert np.array(heat.z, dtype=float).shape == (4, 5)
    names = {f.name for f in fig.frames}
    assert {c for row in heat.customdata for c in row} <= names
    with pytest.raises(us.UsageError, match="index must be one of"):
        view_map(mech, res, index="bogus")


def test_cli_map_html_usage_error(tmp_path):
    res = run("map", "3rpr", "--over", "pose", "--axis", "x=0:0.1:2", "--html",
              str(tmp_path / "m.png"))
    assert res.returncode == 2 and "must be an .html file" in res.stderr


def test_view_stays_callable_once_the_figures_modules_are_imported(rps_view):
    import importlib

    importlib.import_module("urdfscrew.figures.interactive")
    from urdfscrew.figures.interactive import write_html as _write_html  # noqa: F401

    mech = us.load("3rps")
    fig = us.view(mech, mech.assemble())
    assert callable(us.view)
    assert len(fig.urdfscrew.scenes) == 1
