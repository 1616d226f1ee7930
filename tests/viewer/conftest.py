"""The run the viewer and film tests look at: a Brazilian test on a small grain, with frames."""
import os
import subprocess

import pytest

FRAGKIT = os.environ["FRAGKIT"]

# A Brazilian test on a small grain, with frames for the slider.
CASE = """name = "view_small"
[grain]
diameter = 0.03
height = 0.012
ball_diameter = 0.003
[[walls]]
kind = "plate"
angle_deg = 90
speed = 0.01
[[walls]]
kind = "plate"
angle_deg = 270
speed = 0.01
[run]
max_travel = 0.002
settle_steps = 500
[output]
frames = 40
"""


def fragkit(*args):
    return subprocess.run([FRAGKIT, *args], check=True, capture_output=True, text=True).stdout


@pytest.fixture(scope="session")
def small_run(tmp_path_factory):
    d = tmp_path_factory.mktemp("run")
    (d / "case.toml").write_text(CASE)
    fragkit("run", str(d / "case.toml"), "-o", str(d / "out"), "--threads", "1")
    return d, d / "out" / "run.h5"
