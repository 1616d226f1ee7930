"""`fragkit animate` as a person uses it: a small run's film decodes (ffprobe) with the frames
and size asked for, in H.264 and as a GIF, and its first and last frames differ where the crack
is: no broken-bond colour on the grain at the start, a band of it at the end. Run by CTest
(viewer.film) with FRAGKIT the command (conftest.py)."""
import json
import subprocess

import matplotlib.colors
import matplotlib.image
import numpy as np
import pytest

from conftest import FRAGKIT, fragkit

W, H = 640, 360


def probe(path):
    out = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-show_entries",
                          "stream=codec_name,width,height,nb_read_frames", "-of", "json", str(path)],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)["streams"][0]


def frame(path, k, out):
    subprocess.run(["ffmpeg", "-v", "error", "-y", "-i", str(path), "-vf", f"select=eq(n\\,{k})",
                    "-vframes", "1", str(out)], check=True)
    return matplotlib.image.imread(str(out))[..., :3]


def tensile(img):
    """Pixels of the tensile-break red (220, 20, 30), loosely: video coding shifts colours."""
    hsv = matplotlib.colors.rgb_to_hsv(img)
    hue = hsv[..., 0] * 360
    return ((hue > 340) | (hue < 15)) & (hsv[..., 1] > 0.6) & (hsv[..., 2] > 0.45)


@pytest.fixture(scope="module")
def film(small_run):
    d, h5 = small_run
    mp4 = d / "crack.mp4"
    printed = fragkit("animate", str(h5), "-o", str(mp4), "--fps", "10", "--seconds", "2", "--size", f"{W}x{H}")
    return d, h5, mp4, printed


def test_the_film_decodes_with_the_frames_and_size_asked_for(film):
    d, h5, mp4, printed = film
    s = probe(mp4)
    assert (s["codec_name"], s["width"], s["height"], int(s["nb_read_frames"])) == ("h264", W, H, 20)
    assert "20 frames" in printed


def test_its_first_and_last_frames_differ_where_the_crack_is(film, tmp_path):
    d, h5, mp4, printed = film
    first, last = frame(mp4, 0, tmp_path / "first.png"), frame(mp4, 19, tmp_path / "last.png")
    # The crack image is the left H x H square; its legend (with a red swatch) is the bottom
    # sixth, and the title the top line.
    grain = (slice(H // 12, 5 * H // 6), slice(0, H))
    red0, red1 = tensile(first[grain]), tensile(last[grain])
    assert red0.sum() == 0
    assert red1.sum() > 0.002 * red1.size, red1.sum()
    # The change between the two frames is where the red is: most red pixels at the end are
    # pixels that changed.
    changed = np.abs(last[grain] - first[grain]).sum(axis=-1) > 0.15
    assert (changed & red1).sum() > 0.9 * red1.sum()
    # The load curve's cursor moved: the chart half differs too.
    assert np.abs(last[:, H:] - first[:, H:]).sum(axis=-1).max() > 0.5


def test_a_gif_too(small_run):
    d, h5 = small_run
    gif = d / "crack.gif"
    fragkit("animate", str(h5), "-o", str(gif), "--fps", "5", "--seconds", "1", "--size", "320x200")
    s = probe(gif)
    assert (s["codec_name"], s["width"], s["height"], int(s["nb_read_frames"])) == ("gif", 320, 200, 5)


@pytest.mark.parametrize("args, message", [
    (["-o", "crack.avi"], ".mp4 (H.264) or .gif"),
    (["-o", "crack.mp4", "--size", "641x360"], "even"),
    (["-o", "crack.mp4", "--fps", "0"], "--fps"),
])
def test_bad_options_are_refused_before_any_work(small_run, args, message):
    d, h5 = small_run
    r = subprocess.run([FRAGKIT, "animate", str(h5), *[str(d / a) if a.startswith("crack") else a for a in args]],
                       capture_output=True, text=True)
    assert r.returncode == 2 and message in r.stderr + r.stdout, (r.returncode, r.stderr)
    assert not list(d.glob("crack.avi*")) and not list(d.glob("crack.mp4.part*"))
