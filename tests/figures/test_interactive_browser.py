"""The view's HTML in a real browser: headless Chromium (Debian's ``chromium``) via Playwright.

Checks: the page loads with no uncaught error, no console error from our own script and no
network request; the traces the page holds (read from its own ``gd.data``) are the expected
ones, counted per system and kind; the slider's steps move the mechanism; clicking an event
jumps to its sample; a screenshot is not blank. Only plotly's public API is used (``gd.data``,
``gd.layout``, ``Plotly.animate``), never plotly.js internals, and what plotly.js itself logs
to the console is its business (a release may warn about anything).
Skipped when Chromium or Playwright is missing (``.ci/run`` installs Chromium, so CI runs it).
"""

from __future__ import annotations

import io
import os
import shutil
from pathlib import Path

import numpy as np
import pytest

import urdfscrew as us
from parallel_geometry import rpr_concurrent_phi
from urdfscrew.figures.interactive import view, write_html

CHROMIUM = os.environ.get("URDFSCREW_CHROMIUM") or shutil.which("chromium") or "/usr/bin/chromium"
#: Flags that work on a closed network as root: no sandbox, no GPU, no background connections.
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync",
        "--use-angle=swiftshader", "--enable-unsafe-swiftshader"]
HOW = ("headless Chromium is needed for the browser tests: apt-get install -y chromium"
       " (Debian) and pip install playwright (in the test extra)")


def _available() -> str | None:
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return "playwright is not installed; " + HOW
    if not os.path.exists(CHROMIUM):
        return f"{CHROMIUM} not found; " + HOW
    return None


_missing = _available()
if _missing and os.environ.get("CI"):
    raise RuntimeError(f"CI must run the browser tests: {_missing}")
pytestmark = pytest.mark.skipif(_missing is not None, reason=_missing or "")


@pytest.fixture(scope="module")
def browser():
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        yield b
        b.close()


def plotly_lines(path) -> range:
    """The lines of the page at ``path`` that hold the embedded plotly.js (0-based)."""
    from plotly.offline import get_plotlyjs

    text = Path(path).read_text(encoding="utf-8")
    start = text.index(get_plotlyjs())
    first = text.count("\n", 0, start)
    return range(first, first + get_plotlyjs().count("\n") + 1)


def open_page(browser, path):
    """Open ``path``; returns the page, its errors and its non-file requests.

    Errors: every uncaught exception, and every console error that plotly.js did not log
    (ours, the browser's): plotly.js's own console messages are not our contract.
    """
    page = browser.new_page(viewport={"width": 1400, "height": 950})
    errors, requests = [], []
    theirs = plotly_lines(path)

    def console(m):
        loc = m.location or {}
        line = loc.get("lineNumber", loc.get("line"))
        if m.type == "error" and not (line is not None and line in theirs):
            errors.append(m.text)

    page.on("console", console)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on("request", lambda r: requests.append(r.url)
            if not r.url.startswith(("file://", "data:", "blob:")) else None)
    page.goto(f"file://{path}", timeout=180000)  # a shared, loaded machine: minutes
    page.wait_for_function("window.urdfscrewReady === true", timeout=60000)
    return page, errors, requests


COUNTS_JS = """() => {
  const gd = document.getElementById("urdfscrew-view");
  const out = {};
  for (const t of gd.data) {
    if (!t.meta || t.meta.part !== "screws") continue;
    const kinds = {};
    for (const k of (t.customdata || [])) kinds[k] = (kinds[k] || 0) + 1;
    out[t.meta.system] = kinds;
  }
  return out;
}"""


def not_blank(png: bytes) -> bool:
    from PIL import Image

    img = np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).reshape(-1, 3)
    colours = np.unique(img // 16, axis=0).shape[0]
    dark = float(np.mean(img.sum(axis=1) < 200))
    return colours > 20 and dark > 0.002


def test_single_configuration_page(browser, tmp_path):
    mech = us.load("3rps")
    fig = view(mech, show="all")
    path = tmp_path / "3rps.html"
    write_html(fig, str(path))
    page, errors, requests = open_page(browser, path)
    try:
        assert errors == [] and requests == []
        counts = page.evaluate(COUNTS_JS)
        # The seed's Example 10: one constraint force per limb, 3 DOF; RPS limbs have 5 joint
        # freedoms, one a translation (couple); one actuation twist (the P joint, a
        # translation) and one elimination wrench per limb.
        for k in (1, 2, 3):
            assert counts[f"limb {k} constraint wrenches"] == {"line": 1}
            assert counts[f"limb {k} joint twists"] == {"line": 4, "couple": 1}
        assert sum(counts["platform motion twists"].values()) == 3
        assert counts["actuation screws"] == {"couple": 3}
        assert sum(counts["elimination screws"].values()) == 3
        # The same as the Python-side drawing.
        sc = fig.urdfscrew.scenes[0]
        for name, kinds in counts.items():
            for kind, n in kinds.items():
                assert sc.count(name, kind) == n
        png = page.screenshot()
        (tmp_path / "3rps.png").write_bytes(png)
        assert not_blank(png)
    finally:
        page.close()


@pytest.fixture(scope="module")
def rpr_page(browser, tmp_path_factory):
    mech = us.load("3rpr")
    phs = rpr_concurrent_phi()
    path = us.linear_path("pose", [0, 0, 0, 0, 0, phs - 0.15], [0, 0, 0, 0, 0, phs + 0.25], 8)
    fig = view(mech, us.sweep(mech, path))
    out = tmp_path_factory.mktemp("view") / "3rpr-sweep.html"
    write_html(fig, str(out))
    page, errors, requests = open_page(browser, out)
    yield fig, page, errors, requests
    page.close()


PLATFORM_JS = """() => {
  const gd = document.getElementById("urdfscrew-view");
  const t = gd.data.find(t => t.meta && t.meta.system === "platform");
  const m = gd.data.find(t => t.meta && t.meta.system === "current t");
  return {x: Array.from(t.x), y: Array.from(t.y), t: Array.from(m.x),
          active: gd.layout.sliders[0].active};
}"""


def test_sweep_page_loads_clean(rpr_page):
    fig, page, errors, requests = rpr_page
    assert errors == [] and requests == []
    steps = page.evaluate(
        "() => document.getElementById('urdfscrew-view').layout.sliders[0].steps.length")
    assert steps == page.evaluate("() => window.urdfscrewFrames") == len(fig.frames) == 9
    assert not_blank(page.screenshot())


LAST_STEP_JS = """() => {
  const gd = document.getElementById("urdfscrew-view");
  const steps = gd.layout.sliders[0].steps;
  const last = steps[steps.length - 1];
  return Plotly[last.method](gd, ...last.args);
}"""


def test_slider_moves_the_mechanism(rpr_page):
    # What the slider runs at its last step (a step is a Plotly method with its arguments),
    # through plotly's public API; where the slider is drawn is plotly.js's business.
    fig, page, _, _ = rpr_page
    before = page.evaluate(PLATFORM_JS)
    page.evaluate(LAST_STEP_JS)
    page.wait_for_timeout(300)
    after = page.evaluate(PLATFORM_JS)
    # the marker is at the path's coordinate, yaw: phi* - 0.15 first, phi* + 0.25 last
    phs = rpr_concurrent_phi()
    assert after["t"] == pytest.approx([phs + 0.25] * 2)
    assert before["t"] == pytest.approx([phs - 0.15] * 2)
    # The platform outline moved, to where the Python drawing has it at the last sample.
    assert not np.allclose(before["x"], after["x"])
    expected = np.array(fig.urdfscrew.scenes[-1].platform)
    np.testing.assert_allclose(after["x"], expected[:, 0], atol=1e-3 * us.load("3rpr").length)


def test_clicking_an_event_jumps_to_its_sample(rpr_page):
    fig, page, _, _ = rpr_page
    (kind, t, sample, _) = fig.urdfscrew.events[0]
    page.locator("#events button").first.click()
    page.wait_for_function("() => document.getElementById('urdfscrew-view')"
                           f".layout.sliders[0].active === {sample}", timeout=10000)
    page.wait_for_timeout(300)
    state = page.evaluate(PLATFORM_JS)
    phs = rpr_concurrent_phi()  # the marker at the sample's yaw, phi* - 0.15 + 0.4 t
    assert state["t"][0] == pytest.approx(phs - 0.15 + 0.4 * float(fig.urdfscrew.t[sample]))


MESH_JS = """() => {
  const gd = document.getElementById("urdfscrew-view");
  const m = gd.data.filter(t => t.type === "mesh3d");
  return m.map(t => ({n: t.x.length, faces: t.i.length, visible: t.visible === undefined
                      ? true : t.visible, x0: t.x[0], name: t.name}));
}"""


def test_ur5_drawn_with_its_meshes(browser, tmp_path):
    # issue 27 §4: the robot itself, translucent, toggled from the legend; within budget
    try:
        mech = us.load("ur5")
    except Exception:  # noqa: BLE001
        pytest.skip("example-robot-data's ur5 is not available")
    fig = view(mech)
    path = tmp_path / "ur5.html"
    write_html(fig, str(path))
    assert path.stat().st_size < 20e6
    page, errors, requests = open_page(browser, path)
    try:
        assert errors == [] and requests == []
        (mesh,) = page.evaluate(MESH_JS)
        expected = fig.urdfscrew.visuals
        assert mesh["faces"] == expected.faces_kept
        assert mesh["n"] == sum(len(v.vertices) for v in expected.visuals)
        shown = page.screenshot()
        # hidden as a legend click hides it (visible becomes legendonly)
        page.evaluate("() => Plotly.restyle('urdfscrew-view', {visible: 'legendonly'},"
                      " [document.getElementById('urdfscrew-view').data"
                      ".findIndex(t => t.type === 'mesh3d')])")
        assert page.evaluate(MESH_JS)[0]["visible"] == "legendonly"
        page.wait_for_timeout(500)
        hidden = page.screenshot()
        # the meshes cover a good part of the scene: hiding them changes many pixels
        from PIL import Image

        a, b = (np.asarray(Image.open(io.BytesIO(x)).convert("L"), dtype=int)
                for x in (shown, hidden))
        assert float(np.mean(np.abs(a - b) > 8)) > 0.01
    finally:
        page.close()


LAYOUT_JS = """() => {
  const box = s => { const e = document.querySelector(s); if (!e) return null;
                     const b = e.getBoundingClientRect();
                     return [b.left, b.top, b.right, b.bottom]; };
  window.scrollTo(0, 0);  // as the page opens (an earlier test may have scrolled it)
  return {scene: box("#urdfscrew-view #scene"), rail: box(".slider-rail-rect"),
          heat: box(".heatmaplayer"), viewport: [window.innerWidth, window.innerHeight]};
}"""


def _inside(box, viewport) -> bool:
    return box is not None and box[0] >= 0 and box[1] >= 0 and box[2] <= viewport[0] \
        and box[3] <= viewport[1]


def test_a_sweep_page_fits_a_1280_by_720_window(rpr_page):
    # issue 27 §2: at 1280 x 720 the 3D scene and the slider are on screen, not below the fold
    _, page, _, _ = rpr_page
    page.set_viewport_size({"width": 1280, "height": 720})
    try:
        page.wait_for_timeout(1500)  # plotly's responsive resize
        box = page.evaluate(LAYOUT_JS)
        assert _inside(box["scene"], box["viewport"]), box
        assert _inside(box["rail"], box["viewport"]), box
    finally:
        page.set_viewport_size({"width": 1400, "height": 950})


def test_a_map_page_fits_a_1280_by_720_window(browser, tmp_path):
    from urdfscrew.figures.map_view import view_map
    from urdfscrew.maps.grids import parse_axis

    mech = us.load("3rpr", {"actuation": "P"})
    res = us.workspace_map(mech, [parse_axis("x=-0.1:0.1:3"), parse_axis("y=-0.1:0.1:3")],
                           over="pose", fixed={"yaw": 0.3})
    path = tmp_path / "map.html"
    view_map(mech, res, html_path=str(path))
    page, errors, _ = open_page(browser, path)
    try:
        assert errors == []
        page.set_viewport_size({"width": 1280, "height": 720})
        page.wait_for_timeout(1500)  # plotly's responsive resize
        box = page.evaluate(LAYOUT_JS)
        assert _inside(box["scene"], box["viewport"]), box
        assert _inside(box["heat"], box["viewport"]), box
    finally:
        page.close()
