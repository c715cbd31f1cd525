"""Benchmark: the interactive view of a 6-UPS sweep, its HTML size and how fast it opens.

Builds ``urdfscrew.view`` of the bundled 6-UPS over a 200-sample pose sweep, writes the
self-contained HTML, and opens it in headless Chromium (Debian's ``/usr/bin/chromium``, driven
by Playwright) several times, each in a fresh page. "Open" is the time from the navigation's
start to the page's ``window.urdfscrewReady`` (plotly.js parsed, the figure drawn, every frame
added), read from the page's own clock; the median is reported. The same is measured for a
baseline page in the same run: a trivial one-trace 3D plotly figure through the same HTML
writer (the cost of loading plotly.js and starting a WebGL scene), so a loaded machine shows
as a slow baseline rather than a slow view.

With ``--meshes`` the same is measured for a 200-sample sweep of example-robot-data's UR5 drawn
with its links' visual meshes (issue 27: under 20 MB, open in under 3 s), beside the same view
without them (``visuals=False``), so the meshes' own cost shows as a ratio.

Usage::

    python benchmarks/view.py            # 200 samples, 5 loads each
    python benchmarks/view.py --quick    # 20 samples, 2 loads each
    python benchmarks/view.py --meshes   # also the UR5 with and without its meshes
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time

import urdfscrew as us
from urdfscrew.figures.interactive import to_html, view, write_html

CHROMIUM = os.environ.get("URDFSCREW_CHROMIUM", "/usr/bin/chromium")
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync",
        "--use-angle=swiftshader", "--enable-unsafe-swiftshader"]
SIZE_BUDGET_MB = 10.0
OPEN_BUDGET_S = 3.0


def open_times(paths: dict[str, str], loads: int) -> dict[str, list[float]]:
    """Seconds from navigation start to ready, per page, ``loads`` times, interleaved."""
    from playwright.sync_api import sync_playwright

    out: dict[str, list[float]] = {k: [] for k in paths}
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        for _ in range(loads):
            for name, path in paths.items():
                page = browser.new_page(viewport={"width": 1400, "height": 950})
                errors: list[str] = []
                page.on("console", lambda m, e=errors: e.append(m.text)
                        if m.type == "error" else None)
                page.goto(f"file://{path}", timeout=180000)
                page.wait_for_function("window.urdfscrewReady === true", timeout=120000)
                out[name].append(page.evaluate("window.urdfscrewReadyMs") / 1000.0)
                if errors:
                    raise SystemExit(f"{name}: console errors: {errors}")
                page.close()
        browser.close()
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="20 samples, 2 loads")
    ap.add_argument("--meshes", action="store_true",
                    help="also a 200-sample UR5 sweep with and without its visual meshes")
    args = ap.parse_args(argv)
    samples, loads = (20, 2) if args.quick else (200, 5)
    if not os.path.exists(CHROMIUM):
        print(f"{CHROMIUM} not found: apt-get install -y chromium", file=sys.stderr)
        return 2
    try:
        import playwright.sync_api  # noqa: F401
        import plotly  # noqa: F401
    except ImportError as exc:
        print(f"the benchmark needs playwright and plotly ({exc}): pip install '.[test]'",
              file=sys.stderr)
        return 2
    mech = us.load("6ups")
    path = us.linear_path("pose", [0, 0, 0.35, 0, 0, 0], [0.05, 0.02, 0.40, 0.2, 0.1, 0.6],
                          samples - 1)
    t0 = time.perf_counter()
    sw = us.sweep(mech, path)
    t_sweep = time.perf_counter() - t0
    t0 = time.perf_counter()
    fig = view(mech, sw)
    t_view = time.perf_counter() - t0
    with tempfile.TemporaryDirectory() as tmp:
        html = os.path.join(tmp, "6ups-sweep.html")
        t0 = time.perf_counter()
        write_html(fig, html)
        t_write = time.perf_counter() - t0
        size = os.path.getsize(html) / 1e6
        import plotly.graph_objects as go

        base = os.path.join(tmp, "baseline.html")
        with open(base, "w", encoding="utf-8") as fh:
            fh.write(to_html(go.Figure(go.Scatter3d(x=[0, 1], y=[0, 1], z=[0, 1]))))
        base_size = os.path.getsize(base) / 1e6
        times = open_times({"view": html, "baseline": base}, loads)
    v, b = statistics.median(times["view"]), statistics.median(times["baseline"])
    print(f"6ups sweep: {sw.t.size} samples ({len(sw.failed)} failed), sweep {t_sweep:.1f} s,"
          f" view built in {t_view:.1f} s, HTML written in {t_write:.1f} s")
    print(f"HTML size: view {size:.2f} MB (budget {SIZE_BUDGET_MB:g} MB:"
          f" {'within' if size < SIZE_BUDGET_MB else 'OVER'}), baseline {base_size:.2f} MB"
          f" (plotly.js)")
    print(f"open (navigation start to ready, median of {loads}): view {v:.2f} s"
          f" [{', '.join(f'{x:.2f}' for x in times['view'])}], baseline {b:.2f} s"
          f" [{', '.join(f'{x:.2f}' for x in times['baseline'])}], view/baseline {v / b:.2f};"
          f" budget {OPEN_BUDGET_S:g} s: {'within' if v < OPEN_BUDGET_S else 'OVER'}")
    if args.meshes:
        meshes(samples, loads)
    return 0


MESH_SIZE_BUDGET_MB = 20.0


def meshes(samples: int, loads: int) -> None:
    """The UR5 swept with and without its visual meshes: sizes, build and open times."""
    mech = us.load("ur5")
    path = us.linear_path("q", [0, -1, 1, 0, 1, 0], [1, -0.5, 1.5, 1, 1.5, 1], samples - 1)
    sw = us.sweep(mech, path)
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        paths = {}
        for name, visuals in (("meshes", None), ("skeleton", False)):
            t0 = time.perf_counter()
            fig = view(mech, sw, visuals=visuals)
            built = time.perf_counter() - t0
            paths[name] = os.path.join(tmp, f"ur5-{name}.html")
            write_html(fig, paths[name])
            out[name] = (built, os.path.getsize(paths[name]) / 1e6, fig.urdfscrew.visuals)
        times = open_times(paths, loads)
    m, k = statistics.median(times["meshes"]), statistics.median(times["skeleton"])
    geom = out["meshes"][2]
    print(f"ur5 sweep, {sw.t.size} samples: with meshes ({geom.faces_kept:,} of"
          f" {geom.faces_read:,} triangles) built in {out['meshes'][0]:.1f} s, without in"
          f" {out['skeleton'][0]:.1f} s")
    print(f"HTML size: meshes {out['meshes'][1]:.2f} MB (budget {MESH_SIZE_BUDGET_MB:g} MB:"
          f" {'within' if out['meshes'][1] < MESH_SIZE_BUDGET_MB else 'OVER'}), skeleton"
          f" {out['skeleton'][1]:.2f} MB")
    print(f"open (median of {loads}): meshes {m:.2f} s, skeleton {k:.2f} s, ratio {m / k:.2f};"
          f" budget {OPEN_BUDGET_S:g} s: {'within' if m < OPEN_BUDGET_S else 'OVER'}")


if __name__ == "__main__":
    raise SystemExit(main())
