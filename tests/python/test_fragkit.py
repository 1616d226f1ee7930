"""`import fragkit` as a user scripts it: every number equal to the fragkit command's --json on
the same history, the arrays equal to the file's datasets, each error path, the GIL released
while a run goes, and Ctrl-C. Run by CTest (python.module) with PYTHONPATH at the build's
python/ and FRAGKIT the command."""
import inspect
import json
import os
import re
import signal
import subprocess
import threading
import time

import h5py
import numpy as np
import pytest

import fragkit

FRAGKIT = os.environ["FRAGKIT"]

SMALL = """name = "small"
[grain]
diameter = 0.02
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
max_travel = 0.0015
settle_steps = 500
"""


def cli(*args):
    return subprocess.run([FRAGKIT, *args], check=True, capture_output=True, text=True).stdout


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    """A small case run from Python; its history, summary and case."""
    d = tmp_path_factory.mktemp("small")
    (d / "small.toml").write_text(SMALL)
    case = fragkit.Case.load(str(d / "small.toml"))
    summary = fragkit.run(case, d / "out", threads=1)
    return d, case, summary, fragkit.History(d / "out" / "run.h5")


def test_a_run_from_python_is_the_command_line_run(small):
    d, case, summary, h = small
    assert summary.stop_reason == "load_drop" and summary.peak_load_N > 10
    out = d / "cli"
    cli("run", str(d / "small.toml"), "-o", str(out), "--threads", "1")
    cli_summary = json.load(open(out / "summary.json"))
    for k in ("peak_load_N", "travel_at_peak_m", "broken_bonds_tensile", "broken_bonds_shear", "steps", "balls", "bonds"):
        assert summary[k] == cli_summary[k], k


def test_reports_equal_the_command_lines_json(small):
    d, _, _, h = small
    run = str(d / "out" / "run.h5")
    for at in ("peak", "end", "judge"):
        assert h.fragments(at=at).to_dict() == json.loads(cli("fragments", run, "--at", at, "--json"))
        assert h.classify(at=at).to_dict() == json.loads(cli("classify", run, "--at", at, "--json"))
    assert h.criteria().to_dict() == json.loads(cli("criteria", run, "--json"))
    assert h.criteria(strength=2e6).to_dict() == json.loads(cli("criteria", run, "--strength", "2e6", "--json"))
    f = h.fragments(at="peak")
    assert f.main_fragments == f["main_fragments"] and "fragments" in dir(f)
    with pytest.raises(AttributeError, match="no field"):
        f.no_such_field


def test_arrays_are_the_files_datasets(small):
    d, _, _, h = small
    with h5py.File(d / "out" / "run.h5") as f:
        np.testing.assert_array_equal(h.x0, f["balls/x0"][()])
        np.testing.assert_array_equal(h.radius, f["balls/radius"][()])
        np.testing.assert_array_equal(h.bond_pairs, f["bonds/pairs"][()])
        for k in ("step", "time", "wall_force", "wall_travel", "wall_force_vector", "grain_drift", "broken_tensile"):
            np.testing.assert_array_equal(h.series[k], f["series/" + k][()], err_msg=k)
        for k in ("step", "time", "bond", "mode", "point", "normal", "sigma"):
            np.testing.assert_array_equal(h.events[k], f["events/" + k][()], err_msg=k)
        snaps = h.snapshots
        assert [s["label"] for s in snaps][0] == "start"
        np.testing.assert_array_equal(snaps[-1]["x"], f["snapshots/%04d/x" % (len(snaps) - 1)][()])
    # The positions are views of the history, not copies.
    assert not h.x0.flags.owndata and not h.snapshots[0]["x"].flags.owndata
    assert h.at("peak").label == "peak" and h.at("end").time > h.at("peak").time


def test_pictures_are_the_command_lines(small):
    d, _, _, h = small
    run = str(d / "out" / "run.h5")
    for args, kw in ((["--at", "peak", "--view", "oblique"], dict(at="peak", view="oblique")),
                     (["--traces"], dict(traces=True))):
        cli("render", run, *args, "--size", "320x240", "-o", str(d / "cli.png"))
        pic = fragkit.render(h, size=(320, 240), **kw)
        assert pic.shape == (240, 320, 3) and pic.dtype == np.uint8
        assert pic.png == open(d / "cli.png", "rb").read()  # the same pixels, the same encoder
        assert pic._repr_png_().startswith(b"\x89PNG")
    # Broken bonds show in the tensile colour at the end, and only the legend's swatch at the start.
    red = lambda p: int(np.sum((p[..., 0] > 200) & (p[..., 1] < 60) & (p[..., 2] < 60)))
    assert red(fragkit.render(h, at="end", size=(320, 320))) > red(fragkit.render(h, at="start", size=(320, 320))) + 50


def test_the_chart_and_the_paraview_files_are_the_command_lines(small, tmp_path):
    d, _, _, h = small
    run = str(d / "out" / "run.h5")
    cli("plot", run, "--size", "400x300", "-o", str(tmp_path / "fd.png"))
    assert fragkit.plot([h], size=(400, 300)).png == (tmp_path / "fd.png").read_bytes()
    cli("export", run, "-o", str(tmp_path / "cli_vtp"))
    files = fragkit.export(h, tmp_path / "py_vtp")
    assert sorted(os.path.basename(f) for f in files) == sorted(os.listdir(tmp_path / "cli_vtp"))
    for f in files:
        assert open(f, "rb").read() == (tmp_path / "cli_vtp" / os.path.basename(f)).read_bytes(), f


def test_the_viewer_and_the_film_are_the_command_lines(small, tmp_path):
    d, _, _, h = small
    run = str(d / "out" / "run.h5")
    cli("view", run, "-o", str(tmp_path / "cli.html"))
    info = fragkit.view(h, tmp_path / "py.html")
    assert (tmp_path / "py.html").read_bytes() == (tmp_path / "cli.html").read_bytes()
    assert info["bytes"] == (tmp_path / "py.html").stat().st_size and info["events"] == len(h.events["bond"])
    # The film's encoder output depends on ffmpeg alone: equal inputs give equal files.
    cli("animate", run, "-o", str(tmp_path / "cli.gif"), "--fps", "4", "--seconds", "1", "--size", "200x120")
    fragkit.animate(h, tmp_path / "py.gif", fps=4, seconds=1, size=(200, 120))
    assert (tmp_path / "py.gif").read_bytes() == (tmp_path / "cli.gif").read_bytes()


def test_a_case_is_edited_with_the_case_files_checks(small, tmp_path):
    _, case, _, _ = small
    assert case.name == "small" and case["walls.0.kind"] == "plate" and case["grain.ball_diameter"] == 0.003
    c = fragkit.Case(case.text, case.path)
    c["walls.0.kind"] = "linear"
    c["walls.1.kind"] = "linear"
    c["run.max_travel"] = 0.001
    assert c["walls.1.kind"] == "linear" and c["run.max_travel"] == 0.001
    with pytest.raises(fragkit.Error, match=r"key 'material\.friction': expected a number") as e:
        c["material.friction"] = "rough"
    assert isinstance(e.value, ValueError)
    with pytest.raises(fragkit.Error, match=r"walls\.\[0\]\.kind|walls.*kind.*expected one of"):
        c["walls.0.kind"] = "wedge"
    assert c["walls.0.kind"] == "linear"  # a refused value leaves the case as it was
    with pytest.raises(KeyError):
        c["run.no_such_key"]
    c.save(tmp_path / "edited.toml")
    assert fragkit.Case.load(str(tmp_path / "edited.toml"))["walls.0.kind"] == "linear"
    # A base case is applied: the edited case needs nothing beside it.
    (tmp_path / "derived.toml").write_text(f'base = "{case.path}"\nname = "derived"\n[run]\nmax_travel = 0.002\n')
    derived = fragkit.Case.load(str(tmp_path / "derived.toml"))
    assert derived.name == "derived" and derived["run.max_travel"] == 0.002 and derived["walls.1.angle_deg"] == 270


def test_bad_files_raise_the_command_lines_message(tmp_path):
    with pytest.raises(fragkit.Error, match="no such file"):
        fragkit.History(tmp_path / "missing.h5")
    (tmp_path / "junk.h5").write_bytes(b"not a history" * 10)
    with pytest.raises(fragkit.Error, match="not an HDF5 file"):
        fragkit.History(tmp_path / "junk.h5")
    (tmp_path / "bad.toml").write_text(SMALL.replace("ball_diameter = 0.003", "ball_diameter = \"big\""))
    with pytest.raises(fragkit.Error, match=r"bad\.toml:5:\d+: key 'grain\.ball_diameter': expected a number"):
        fragkit.Case.load(str(tmp_path / "bad.toml"))


def test_a_study_from_python_is_the_command_lines(tmp_path):
    cases = tmp_path / "cases"
    cases.mkdir()
    (cases / "diametral_plate.toml").write_text(SMALL.replace('name = "small"', 'name = "diametral_plate"'))
    (cases / "diametral_linear.toml").write_text(
        SMALL.replace('name = "small"', 'name = "diametral_linear"').replace('kind = "plate"', 'kind = "linear"'))
    report = fragkit.study(cases, tmp_path / "py", jobs=2, seeds=1)
    assert report.runs == 2 and report.failed == 0 and len(report.cases) == 2
    cli("study", str(cases), "-o", str(tmp_path / "cli"), "--jobs", "2", "--seeds", "1")
    assert (tmp_path / "py" / "results.csv").read_text() == (tmp_path / "cli" / "results.csv").read_text()
    with pytest.raises(fragkit.Error, match="not a directory"):
        fragkit.study(tmp_path / "nowhere", tmp_path / "x")
    # Both default to the same number of packings per case.
    default = inspect.signature(fragkit.study).parameters["seeds"].default
    assert re.search(r"--seeds INT:INT in \[1 - 1000\]=(\d+)", cli("study", "--help")).group(1) == str(default)


def slow_case(tmp_path, speed=0.002):
    """The small grain loaded slowly: a run of seconds."""
    (tmp_path / "slow.toml").write_text(SMALL.replace("speed = 0.01", f"speed = {speed}"))
    return fragkit.Case.load(str(tmp_path / "slow.toml"))


def test_the_gil_is_released_while_it_runs(tmp_path):
    case = slow_case(tmp_path)
    counts, stop = [0], threading.Event()

    def count():
        while not stop.is_set():
            counts[0] += 1

    t0 = time.perf_counter()
    threading.Thread(target=count).start()
    time.sleep(0.3)  # the counter alone
    alone = counts[0] / (time.perf_counter() - t0)
    counts[0] = 0
    calls = []
    t1 = time.perf_counter()
    fragkit.run(case, tmp_path / "out", threads=1, progress=calls.append)
    during = counts[0] / (time.perf_counter() - t1)
    stop.set()
    # Held, the GIL would leave the counter a few milliseconds a second.
    assert during > 0.3 * alone, (during, alone)
    assert calls and {"step", "load_N", "fraction_done"} <= set(calls[-1])


def test_ctrl_c_stops_the_run_and_raises_keyboard_interrupt(tmp_path):
    # A real SIGINT to this process, sent from the first progress report (about a second in,
    # long before this run, loaded 20 times slower than the others, could end by itself).
    case = slow_case(tmp_path, speed=0.0005)
    sent = []

    def progress(p):
        if not sent:
            sent.append(p["step"])
            os.kill(os.getpid(), signal.SIGINT)

    with pytest.raises(KeyboardInterrupt):
        fragkit.run(case, tmp_path / "out", threads=1, progress=progress)
    assert sent
    h = fragkit.History(tmp_path / "out" / "run.h5")  # flushed and closed
    assert h.stop_reason == "interrupted" and h.snapshots[-1]["label"] == "end"
    assert h.series["time"][-1] < 0.5 * 0.0015 / 0.0005  # stopped long before its travel cap


def test_ctrl_c_stops_a_study_and_the_same_call_finishes_it(tmp_path):
    # A real SIGINT, sent half a second into the study's one run (a run of about 2.5 s).
    cases = tmp_path / "cases"
    cases.mkdir()
    (cases / "slow.toml").write_text(SMALL.replace('name = "small"', 'name = "slow"').replace("speed = 0.01", "speed = 0.001"))
    out = tmp_path / "out"
    run_dir = out / "cases" / "slow"

    def interrupt():
        while not run_dir.exists():
            time.sleep(0.01)
        time.sleep(0.5)
        os.kill(os.getpid(), signal.SIGINT)

    threading.Thread(target=interrupt).start()
    with pytest.raises(KeyboardInterrupt):
        fragkit.study(cases, out, jobs=1, seeds=1)
    h = fragkit.History(run_dir / "run.h5")  # flushed and closed
    assert h.stop_reason == "interrupted" and h.snapshots[-1]["label"] == "end"
    assert not (run_dir / "summary.json").exists() and not (out / "results.json").exists()
    # The same call again runs the stopped run to its end and writes the report.
    report = fragkit.study(cases, out, jobs=1, seeds=1)
    assert report.runs == 1 and report.failed == 0 and report.skipped == 0
    end = fragkit.History(run_dir / "run.h5")
    assert end.stop_reason == "load_drop" and (out / "results.json").exists()
    # The first call stopped when told, long before the run's end.
    assert h.series["time"][-1] < 0.5 * end.series["time"][-1], (h.series["time"][-1], end.series["time"][-1])

