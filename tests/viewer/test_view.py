"""`fragkit view` as a person uses it: the page opened from disk in Debian's headless Chromium,
with no server and no network, at the start and at the end of a real run. Each check is
something a person would see: no broken bond at the start, a band of them at the end, the
fragment colours, the page's own fragment count equal to `fragkit fragments`, and no error on
the page's console. Run by CTest (viewer.page) with FRAGKIT the command (conftest.py)."""
import colorsys
import json
import os
import re
import subprocess
import tempfile
from pathlib import Path

import matplotlib.colors
import matplotlib.image
import numpy as np
import pytest

from conftest import fragkit

CHROMIUM = os.environ.get("CHROMIUM", "/usr/bin/chromium")
WINDOW = (1400, 900)
# The 3D view's part of the window: left of the 440 px side panel, above the controls.
VIEW = (slice(0, 820), slice(0, 940))

def chromium(url, *mode):
    """Run headless Chromium on the page (the flags this machine's closed network needs)."""
    with tempfile.TemporaryDirectory() as profile:
        return subprocess.run(
            [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
             "--disable-background-networking", "--disable-component-update", "--disable-sync",
             f"--user-data-dir={profile}", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
             f"--window-size={WINDOW[0]},{WINDOW[1]}", "--virtual-time-budget=20000", *mode, url],
            check=True, capture_output=True, text=True, timeout=120)


@pytest.fixture(scope="module")
def page(small_run):
    d, h5 = small_run
    printed = fragkit("view", str(h5), "-o", str(d / "view.html"))
    return d, h5, d / "view.html", printed


def status(html, instant):
    """The page's own report of what it shows (#fk-status), read from the DOM after it ran."""
    dom = chromium(f"{html.as_uri()}?t={instant}", "--dump-dom").stdout
    m = re.search(r'<pre id="fk-status">([^<]*)</pre>', dom)
    assert m, "the page wrote no status"
    return json.loads(m.group(1).replace("&quot;", '"').replace("&amp;", "&"))


def screenshot(html, instant, out):
    chromium(f"{html.as_uri()}?t={instant}", f"--screenshot={out}")
    img = matplotlib.image.imread(str(out))[..., :3]
    assert img.shape[:2] == (WINDOW[1], WINDOW[0])
    return img[VIEW]


def hue_mask(img, hue_deg, width=12):
    """Pixels of one saturated hue (shading changes brightness, not hue)."""
    hsv = matplotlib.colors.rgb_to_hsv(img)
    dh = np.abs((hsv[..., 0] * 360 - hue_deg + 180) % 360 - 180)
    return (dh < width) & (hsv[..., 1] > 0.55) & (hsv[..., 2] > 0.25)


def hue_of(rgb):
    return colorsys.rgb_to_hsv(*(c / 255 for c in rgb))[0] * 360


TENSILE, TEAL, AMBER = hue_of((220, 20, 30)), hue_of((27, 158, 119)), hue_of((230, 171, 2))


def test_the_page_is_one_file_that_fetches_nothing(page):
    d, h5, html, printed = page
    text = html.read_text()
    assert "wrote" in printed and "frames" in printed
    # No script, style or image from elsewhere: everything is inline.
    assert not re.search(r"<(script|link|img|iframe)[^>]+(src|href)=", text)
    assert text.count("<script") == 2  # the data block and the bundled viewer
    assert html.stat().st_size < 10e6


def test_the_page_counts_the_fragments_fragkit_counts(page):
    d, h5, html, printed = page
    for instant, at in (("start", "start"), ("end", "end")):
        s = status(html, instant)
        assert s["ready"] and s["errors"] == [], s
        ref = json.loads(fragkit("fragments", str(h5), "--at", at, "--json"))
        assert s["pieces"] == ref["fragments_total"], instant
        assert s["main"] == ref["main_fragments"], instant
        assert s["largest_fraction"] == pytest.approx(ref["largest_mass_fraction"], abs=1e-6), instant
    assert status(html, "start")["broken"] == 0
    assert status(html, "end")["broken"] > 0


def test_the_split_shows_at_the_end_and_not_at_the_start(page, tmp_path):
    d, h5, html, printed = page
    start = screenshot(html, "start", tmp_path / "start.png")
    end = screenshot(html, "end", tmp_path / "end.png")
    view_px = start.shape[0] * start.shape[1]
    # No broken-bond colour before loading; a band of it at the end.
    assert hue_mask(start, TENSILE).sum() == 0
    red = hue_mask(end, TENSILE)
    assert red.sum() > 0.003 * view_px, red.sum()
    # The band: the plates load along y, so the split runs along y through the middle; its
    # broken bonds lie in a narrow strip of columns compared with the grain's width.
    grain_cols = np.nonzero((hue_mask(end, TEAL) | hue_mask(end, AMBER) | red).any(axis=0))[0]
    red_cols = np.nonzero(red)[1]
    q1, q3 = np.percentile(red_cols, [25, 75])
    assert q3 - q1 < 0.35 * (grain_cols.max() - grain_cols.min()), (q1, q3, grain_cols.min(), grain_cols.max())
    # The fragment colours: one piece (teal) at the start; the second (amber) once it is split.
    ref = json.loads(fragkit("fragments", str(h5), "--at", "end", "--json"))
    assert ref["main_fragments"] >= 2
    assert hue_mask(start, TEAL).sum() > 0.05 * view_px and hue_mask(start, AMBER).sum() == 0
    assert hue_mask(end, TEAL).sum() > 0.02 * view_px and hue_mask(end, AMBER).sum() > 0.02 * view_px


def test_an_imported_run_shows_without_a_load_curve(tmp_path):
    """A YADE run (docs/interop.md) has no wall forces: the page says so and shows the rest."""
    data = Path(__file__).resolve().parents[1] / "data" / "yade"
    h5 = tmp_path / "yade.h5"
    fragkit("import", "yade", str(data / "balls.txt"), str(data / "cracks_sample.txt"), "-o", str(h5),
            "--interaction-factor", "1.001", "--contacts", "90,270")
    fragkit("view", str(h5), "-o", str(tmp_path / "yade.html"))
    s = status(tmp_path / "yade.html", "end")
    assert s["ready"] and s["errors"] == [], s
    ref = json.loads(fragkit("fragments", str(h5), "--at", "end", "--json"))
    assert (s["pieces"], s["main"]) == (ref["fragments_total"], ref["main_fragments"])
    summary = json.loads((data / "yade_summary.json").read_text())
    assert s["broken"] == summary["broken_tensile"] + summary["broken_shear"]


def test_a_click_on_the_curve_the_arrow_keys_and_play_move_the_instant(page):
    """Driven as a person drives it (tests/viewer/interact.js, playwright-core and Chromium)."""
    d, h5, html, printed = page
    env = dict(os.environ, NODE_PATH=os.environ["VIEWER_NODE_MODULES"])
    out = subprocess.run(["node", str(Path(__file__).with_name("interact.js")), str(html)], env=env,
                         check=True, capture_output=True, text=True, timeout=180).stdout
    r = json.loads(out)
    assert r["errors"] == [] and all(r[k]["errors"] == [] for k in ("start", "after_click", "after_play")), r
    t0, t1 = r["start"]["time"], status(html, "end")["time"]
    # The click on the peak marker moves the slider to the peak (to within a sample or two).
    assert abs(r["after_click"]["time"] - r["peak_time"]) < 0.02 * (t1 - t0), r
    assert r["after_arrow"]["time"] > r["after_click"]["time"]
    assert r["after_play"]["time"] > r["after_arrow"]["time"]
    assert r["start"]["broken"] == 0 <= r["after_click"]["broken"] <= r["after_arrow"]["broken"] <= r["after_play"]["broken"]
