#!/usr/bin/env python3
"""The HTML report in a real browser (headless Chromium through the DevTools
protocol, scripts/ci/cdp_page.py): bake and diff pages load from file:// with no
console error, the SVG plot's points are the CSV's values, the viewer's canvas
is not blank and differs between plain LBS and corrected, the frame slider
changes the picture, the VAT and rig bakes show the same frame within a pixel
or two, and a diff page shows the verdict and the worst frame.

  test_html_report.py CLI TESTDATA WORK [--images DIR] [--assets DIR]

--images writes the README's screenshots (bake and diff pages of CesiumMan
from --assets, else of testdata's elbow) and prints the page weight and load
time."""

import argparse
import csv
import math
import os
import re
import shutil
import subprocess
import sys

from cdp_page import Browser, find_chromium

READY = "window.volskinViewer && window.volskinViewer.ready"
failures = []


def check(ok, what):
    print(("ok: " if ok else "FAILED: ") + what)
    if not ok:
        failures.append(what)


def run(cli, *args, code=0):
    p = subprocess.run([cli, *args], capture_output=True, text=True)
    if p.returncode != code:
        raise SystemExit("volskin %s: exit %d (expected %d)\n%s%s" % (" ".join(args), p.returncode, code, p.stdout,
                                                                     p.stderr))
    return p.stdout


def svg_series(browser, plot_id):
    """Each series of the plot as the browser parsed it: values (data-values) and the points drawn."""
    return browser.evaluate("""(() => {
      const svg = document.getElementById(%r);
      const d = (k) => +svg.getAttribute('data-' + k);
      const box = svg.getAttribute('data-box').split(' ').map(Number);
      return {x0: d('x0'), x1: d('x1'), y0: d('y0'), y1: d('y1'), scale: d('scale'), box,
              series: [...svg.querySelectorAll('g.series')].map((g) => ({
                name: g.getAttribute('data-name'), values: g.getAttribute('data-values').split(' '),
                points: [...g.querySelectorAll('polyline')].flatMap((p) =>
                  p.getAttribute('points').split(' ').map((xy) => xy.split(',').map(Number)))}))};
    })()""" % plot_id)


def check_plot_against_csv(browser, csv_path):
    rows = list(csv.DictReader(open(csv_path)))
    plot = svg_series(browser, "drift-plot")
    x0, x1, y0, y1, scale = plot["x0"], plot["x1"], plot["y0"], plot["y1"], plot["scale"]
    bx, by, bw, bh = plot["box"]
    columns = {"base skinning": "skinned_drift", "corrected": "corrected_drift", "exact (oracle)": "exact_drift"}
    for s in plot["series"]:
        if s["name"] not in columns:
            continue
        col = columns[s["name"]]
        csv_values = [r[col] for r in rows]
        same = len(s["values"]) == len(rows) and all(
            (a == "" and b == "") or (a != "" and b != "" and float(a) == float(b))
            for a, b in zip(s["values"], csv_values))
        check(same, "plot series '%s' holds volume.csv's %s exactly (%d frames)" % (s["name"], col, len(rows)))
        drawn = [(float(r["frame"]), float(v)) for r, v in zip(rows, csv_values) if v != ""]
        expect = [(bx + (f - x0) / (x1 - x0) * bw, by + bh - (v * scale - y0) / (y1 - y0) * bh) for f, v in drawn]
        close = len(expect) == len(s["points"]) and all(
            abs(a[0] - b[0]) <= 0.006 and abs(a[1] - b[1]) <= 0.006 for a, b in zip(expect, s["points"]))
        check(close, "plot series '%s': its %d points are drawn at the CSV's values" % (s["name"], len(expect)))


def stats(browser, pane, frame=None):
    pre = "" if frame is None else "window.volskinViewer.setFrame(%d);" % frame
    return browser.evaluate(pre + "window.volskinViewer.paneStats(%d)" % pane)


def check_bake_page(browser, page, csv_path, what):
    browser.errors.clear()
    browser.open(page, READY)
    check(not browser.errors, "%s: loads from file:// with no console error %s" % (what, browser.errors or ""))
    check_plot_against_csv(browser, csv_path)
    last = browser.evaluate("window.volskinViewer.frames.length - 1")
    plain, corrected = stats(browser, 0, last), stats(browser, 1, last)  # the bend's end: the most corrected
    check(plain["covered"] > 0.01 and corrected["covered"] > 0.01,
          "%s: the canvas is not blank (the shape covers %.1f %% | %.1f %% of the panes)" %
          (what, 100 * plain["covered"], 100 * corrected["covered"]))
    check(plain["hash"] != corrected["hash"] and plain["mean"] != corrected["mean"],
          "%s: plain LBS and corrected panes differ in frame %d (mean %.3f vs %.3f)" %
          (what, last, plain["mean"], corrected["mean"]))
    before = stats(browser, 1, 0)
    browser.evaluate("(() => { const s = document.getElementById('vsk-frame'); s.value = %d;"
                     "s.dispatchEvent(new Event('input')); })()" % (last // 2))
    after = stats(browser, 1)
    check(after["hash"] != before["hash"], "%s: moving the frame slider to frame %d changes the picture" %
          (what, last // 2))


def bake(cli, src, out, *args):
    shutil.rmtree(out, ignore_errors=True)
    run(cli, "bake", src, "-o", out, "-q", "--html", *args)
    return os.path.join(out, "report.html")


def check_vat_and_rig(cli, browser, src, work):
    """The rig (played by three.js) and the VAT (drawn by the shader) of one bake show the same
    frames, and not plain LBS: the morph targets and the texture are applied."""
    shown = {}
    for fmt in ("rig", "vat"):
        page = bake(cli, src, os.path.join(work, fmt), "--format", fmt)
        browser.errors.clear()
        browser.open(page, READY)
        check(not browser.errors, "%s page loads with no console error %s" % (fmt, browser.errors or ""))
        if fmt == "vat":
            check(browser.evaluate("window.volskinViewer.vat"), "the VAT page draws positions.exr through its shader")
        else:
            check(browser.evaluate("window.volskinViewer.rig"), "the rig page plays the rig glb in three.js")
        last = browser.evaluate("window.volskinViewer.frames.length - 1")
        shown[fmt] = [(stats(browser, 0, f), stats(browser, 1, f)) for f in (last // 2, last)]
    for i, (r, v) in enumerate(zip(shown["rig"], shown["vat"])):
        box_diff = max(abs(a - b) for a, b in zip(r[1]["box"], v[1]["box"]))
        check(box_diff <= 2 and abs(r[1]["covered"] - v[1]["covered"]) < 0.002,
              "VAT and rig show the same %s frame within %d pixel(s) (covered %.4f vs %.4f)" %
              (("middle", "last")[i], box_diff, r[1]["covered"], v[1]["covered"]))
    for fmt in ("rig", "vat"):
        plain, corrected = shown[fmt][1]
        check(abs(plain["covered"] - corrected["covered"]) > 0.001,
              "%s page: the corrected pane is not plain LBS (covered %.4f vs %.4f)" %
              (fmt, corrected["covered"], plain["covered"]))


def check_diff_page(cli, browser, src, work):
    a = os.path.join(work, "a")
    b = os.path.join(work, "b")
    bake(cli, src, a)
    bake(cli, src, b, "--correction", "none")
    page = os.path.join(work, "diff.html")
    out = run(cli, "diff", a, b, "--html", page, code=1)
    worst = re.search(r"worst frame (\d+)", out).group(1)
    browser.errors.clear()
    browser.open(page, READY)
    check(not browser.errors, "diff page loads with no console error %s" % (browser.errors or ""))
    verdict = browser.evaluate("document.getElementById('verdict').textContent")
    check(verdict == "DIFFERENT", "diff page shows the verdict ('%s')" % verdict)
    text = browser.evaluate("document.getElementById('worst').textContent")
    check(text.startswith("Worst frame: %s:" % worst), "diff page names the worst frame %s ('%s')" % (worst, text))
    shown = browser.evaluate("window.volskinViewer.frames")
    check(shown == [int(worst)], "diff viewer shows the worst frame (%s)" % shown)
    s = stats(browser, 0)
    check(s["covered"] > 0.01, "diff viewer's canvas is not blank (%.1f %% covered)" % (100 * s["covered"]))
    return page


def images(cli, browser, src, work, out_dir):
    page = bake(cli, src, os.path.join(work, "shot"), "--quality")
    seconds = browser.open(page, READY)
    print("page weight: %s: %d bytes; load event after %.2f s, viewer ready after %.2f s in headless Chromium" %
          (os.path.basename(src), os.path.getsize(page), browser.load_seconds, seconds))
    os.makedirs(out_dir, exist_ok=True)
    browser.evaluate("window.volskinViewer.setFrame(14)")
    browser.screenshot(os.path.join(out_dir, "report_bake.png"), height=1300)
    run(cli, "bake", src, "-o", os.path.join(work, "shot_none"), "-q", "--force", "--correction", "none")
    diff = os.path.join(work, "shot_diff.html")
    run(cli, "diff", os.path.join(work, "shot"), os.path.join(work, "shot_none"), "--html", diff, code=1)
    browser.open(diff, READY)
    browser.screenshot(os.path.join(out_dir, "report_diff.png"), height=900)
    print("screenshots: %s/report_bake.png, %s/report_diff.png" % (out_dir, out_dir))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("cli")
    ap.add_argument("testdata")
    ap.add_argument("work")
    ap.add_argument("--images")
    ap.add_argument("--assets")
    a = ap.parse_args()
    chromium = find_chromium()
    if not chromium:
        print("SKIPPED: chromium not installed (Debian: apt-get install chromium python3-websocket)")
        return 0
    os.makedirs(a.work, exist_ok=True)
    browser = Browser(chromium)
    try:
        elbow = os.path.join(a.testdata, "elbow.gltf")
        if a.images:
            cesium = os.path.join(a.assets or "", "CesiumMan", "glTF", "CesiumMan.gltf")
            images(a.cli, browser, cesium if a.assets and os.path.exists(cesium) else elbow, a.work, a.images)
            return 0
        page = bake(a.cli, elbow, os.path.join(a.work, "obj"), "--quality")
        check_bake_page(browser, page, os.path.join(a.work, "obj", "volume.csv"), "bake page (OBJ)")
        report = os.path.join(a.work, "obj", "again.html")
        run(a.cli, "report", os.path.join(a.work, "obj"), "-o", report, "--input", elbow, "-q")
        check_bake_page(browser, report, os.path.join(a.work, "obj", "volume.csv"), "volskin report page")
        glb = bake(a.cli, elbow, os.path.join(a.work, "glb"), "--format", "glb")
        check_bake_page(browser, glb, os.path.join(a.work, "glb", "volume.csv"), "bake page (glb frames)")
        check_vat_and_rig(a.cli, browser, elbow, a.work)
        check_diff_page(a.cli, browser, elbow, a.work)
    finally:
        browser.close()
    print("%d check(s) failed" % len(failures) if failures else "all checks passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
