"""fragkit from Python: cases, runs, histories, analysis and pictures (docs/python.md).

Everything is computed by fragkit's C++ libraries; the reports are the command line's --json
objects, with their fields as attributes and ``to_dict()``.

    import fragkit
    case = fragkit.Case.load("cases/brazilian.toml")
    case["run.max_travel"] = 0.0005
    summary = fragkit.run(case, "out/py")
    h = fragkit.History("out/py/run.h5")
    h.fragments(at="peak").main_fragments
    fragkit.render(h, at="end")            # an RGB array; Jupyter shows it
"""
import json as _json
import os as _os
import sys as _sys

# The module renders through VTK and EGL, and carries a glewInit shim that VTK must resolve to
# (render/egl_context.cpp): load it with its symbols global, as the fragkit program exports them.
_flags = _sys.getdlopenflags()
_sys.setdlopenflags(_flags | _os.RTLD_GLOBAL)
try:
    from . import _fragkit
finally:
    _sys.setdlopenflags(_flags)

import numpy as _np

Error = _fragkit.Error  # a ValueError: a bad file, a bad case value, an unknown instant

__all__ = ["Case", "History", "Report", "Picture", "Error", "run", "render", "plot", "export", "view", "animate", "study"]


class Report:
    """A report as the command line's --json gives it: its fields are attributes."""

    def __init__(self, data):
        self._data = data

    def __getattr__(self, name):
        try:
            return self._data[name]
        except KeyError:
            raise AttributeError(f"this report has no field {name!r}; it has {sorted(self._data)}") from None

    def __getitem__(self, name):
        return self._data[name]

    def __dir__(self):
        return sorted(set(self._data) | {"to_dict"})

    def to_dict(self):
        return _json.loads(_json.dumps(self._data))

    def __repr__(self):
        keys = ", ".join(f"{k}={v!r}" for k, v in self._data.items() if not isinstance(v, (list, dict)))
        return f"Report({keys})"


class Case:
    """A case file, editable by dotted key ("run.max_travel", "walls.0.kind") with the case
    file's own checks: a value the case file would refuse raises fragkit.Error with the same
    message, and the case keeps its last good text."""

    def __init__(self, text, path):
        _fragkit.check_case(text, path)
        self._text, self._path = text, _os.path.abspath(path)

    @classmethod
    def load(cls, path):
        path = _os.fspath(path)
        _fragkit.check_case_file(path)  # its errors name the file's own lines
        return cls(_fragkit.resolved_case_text(path), path)

    @property
    def text(self):
        """The case as one self-contained TOML text (its base applied)."""
        return self._text

    @property
    def path(self):
        return self._path

    @property
    def name(self):
        return self["name"]

    def __getitem__(self, key):
        return _fragkit.case_value(self._text, key)

    def __setitem__(self, key, value):
        text = _fragkit.case_with_value(self._text, key, value)
        _fragkit.check_case(text, self._path)
        self._text = text

    def get(self, key, default=None):
        try:
            return self[key]
        except KeyError:
            return default

    def to_dict(self):
        return _fragkit.case_table(self._text)

    def save(self, path):
        with open(path, "w") as f:
            f.write(self._text)

    def __repr__(self):
        return f"Case({self.name!r})"


class History:
    """A saved fracture history (docs/history-format.md), read whole; arrays are numpy."""

    def __init__(self, path):
        self._h = _fragkit._History(_os.fspath(path))

    def __getattr__(self, name):
        # path, case_name, case_text, source, stop_reason, seed, top_wall, balls, bonds, radius,
        # mass, x0, bond_pairs, series, events, walls, snapshots
        return getattr(self._h, name)

    def __dir__(self):
        return sorted(set(dir(self._h)) | {"at", "fragments", "classify", "criteria", "render"})

    def at(self, instant="judge"):
        """An instant: "judge", "peak", "end", "start", "snapshot N", or a time in seconds."""
        return Report(self._h.instant(_instant(instant)))

    def fragments(self, at="judge", min_fraction=0.05):
        return Report(_json.loads(self._h.fragments_json(_instant(at), float(min_fraction))))

    def classify(self, at="judge", min_fraction=0.05):
        return Report(_json.loads(self._h.classify_json(_instant(at), float(min_fraction))))

    def criteria(self, strength=None):
        return Report(_json.loads(self._h.criteria_json(0.0 if strength is None else float(strength))))

    def render(self, **options):
        return render(self, **options)

    def __repr__(self):
        return f"History({self.case_name!r}, {self.balls} balls, {len(self._h.events)} breaks)"


class Picture(_np.ndarray):
    """An RGB image (height, width, 3) of uint8, with its PNG bytes; Jupyter shows it."""

    @property
    def png(self):
        return _fragkit.encode_png(_np.ascontiguousarray(self, dtype=_np.uint8))

    def _repr_png_(self):
        return self.png

    def save(self, path):
        with open(path, "wb") as f:
            f.write(self.png)


def render(history, at="judge", view="axial", color="fragment", size=(1200, 1200), traces=False, map=False):
    """The crack image of an instant (fragkit render), or with traces=True / map=True the
    classifier's damage map; a Picture."""
    h = history if isinstance(history, History) else History(history)
    width, height = size
    rgb = h._h.render(_instant(at), view, color, int(width), int(height), bool(traces), bool(map))
    return rgb.view(Picture)


def plot(histories, size=(1200, 800), title=""):
    """Load against travel of one or more runs, peaks marked (fragkit plot); a Picture."""
    hs = [h if isinstance(h, History) else History(h) for h in (histories if isinstance(histories, (list, tuple)) else [histories])]
    width, height = size
    return _fragkit.plot([h._h for h in hs], int(width), int(height), title).view(Picture)


def export(history, out_dir):
    """ParaView files of every snapshot (fragkit export); returns the files written."""
    h = history if isinstance(history, History) else History(history)
    _os.makedirs(out_dir, exist_ok=True)
    return _fragkit.export_paraview(h._h, _os.fspath(out_dir))


def view(history, path):
    """The interactive 3D viewer (fragkit view): one HTML file that opens from disk; returns
    its size in bytes, frames and break events."""
    h = history if isinstance(history, History) else History(history)
    return _fragkit.view(h._h, _os.fspath(path))


def animate(history, path, fps=30, seconds=10, view="axial", color="fragment", pace="breaks", size=(1280, 720)):
    """A crack-growth film (fragkit animate): .mp4 (H.264) or .gif, through ffmpeg."""
    h = history if isinstance(history, History) else History(history)
    width, height = size
    _fragkit.animate(h._h, _os.fspath(path), float(fps), float(seconds), view, color, pace, int(width), int(height))


def run(case, out_dir, threads=None, progress=None):
    """Run a case (a Case or a case file) into OUT_DIR/run.h5 and return its summary (the
    command line's summary.json). The GIL is released while it runs; `progress`, if given, is
    called about once a second with a dict (step, travel_m, load_N, peak_load_N, broken,
    fraction_done, elapsed_s). Ctrl-C stops the run as SIGINT does (the history is flushed,
    stop_reason "interrupted") and raises KeyboardInterrupt."""
    if not isinstance(case, Case):
        case = Case.load(case)
    summary = _fragkit.run(case.text, case.path, _os.fspath(out_dir), int(threads or 0), progress)
    return Report(_json.loads(summary))


def study(cases_dir, out_dir, jobs=None, seeds=3):
    """fragkit study: every case in CASES_DIR (once per packing seed) into OUT_DIR, finished
    cases skipped on a rerun; returns results.json's report (cases, findings, weibull, ...).
    The GIL is released while it runs. Ctrl-C stops it (the runs going are flushed as
    interrupted, no report is written) and raises KeyboardInterrupt; calling it again
    finishes what is missing."""
    if seeds < 1 or (jobs is not None and jobs < 1):
        raise Error("study: jobs and seeds must be at least 1")
    return Report(_json.loads(_fragkit.study(_os.fspath(cases_dir), _os.fspath(out_dir), int(jobs or 0), int(seeds))))


def _instant(at):
    return at if isinstance(at, str) else repr(float(at))
