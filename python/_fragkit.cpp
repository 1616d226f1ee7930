// The Python module's native part (`fragkit._fragkit`): histories as numpy arrays, the
// analysis and the pictures of the C++ libraries, case editing with the case file's own checks,
// and runs that release the GIL. Reports come back as the command line's --json text
// (apps/fragkit/reports.h), so Python and the CLI give the same numbers under the same names;
// python/fragkit/__init__.py wraps them into objects (docs/python.md).
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <toml++/toml.h>

#include <atomic>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <optional>
#include <sstream>

#include "analysis/crack_data_io.h"
#include "analysis/crack_modes.h"
#include "analysis/criteria.h"
#include "analysis/fragments.h"
#include "apps/fragkit/reports.h"
#include "apps/fragkit/study.h"
#include "render/film.h"
#include "render/render.h"
#include "render/viewer_page.h"
#include "solver/run/run.h"

namespace py = pybind11;
using namespace fragkit;

namespace {

// ---- histories -----------------------------------------------------------------------------

// A (rows, 3) view of a 3 x N column-major matrix (row-major N x 3: the same bytes), kept
// alive by `owner`: no copy.
py::array_t<double> rows3(const Eigen::Matrix3Xd& m, py::handle owner) {
    return py::array_t<double>({static_cast<py::ssize_t>(m.cols()), py::ssize_t{3}},
                               {static_cast<py::ssize_t>(3 * sizeof(double)), static_cast<py::ssize_t>(sizeof(double))},
                               m.data(), owner);
}

template <class T>
py::array_t<T> column(const std::vector<T>& v, py::handle owner) {
    return py::array_t<T>({static_cast<py::ssize_t>(v.size())}, {static_cast<py::ssize_t>(sizeof(T))}, v.data(), owner);
}

// The time series, one array per dataset of /series (docs/history-format.md). The rows are
// records in memory, so these are copies.
py::dict series_arrays(const History& h) {
    const py::ssize_t t = static_cast<py::ssize_t>(h.series.size()), nw = static_cast<py::ssize_t>(h.walls.size());
    py::array_t<long long> step(t);
    py::array_t<double> time(t), ke(t), ubf(t), rotation(t), drift({t, py::ssize_t{2}});
    py::array_t<int> bt(t), bs(t);
    py::array_t<double> travel({t, nw}), force({t, nw}), fvec({t, nw, py::ssize_t{3}});
    auto st = step.mutable_unchecked<1>();
    auto ti = time.mutable_unchecked<1>(), k = ke.mutable_unchecked<1>(), u = ubf.mutable_unchecked<1>(),
         ro = rotation.mutable_unchecked<1>();
    auto dr = drift.mutable_unchecked<2>();
    auto tb = bt.mutable_unchecked<1>(), sb = bs.mutable_unchecked<1>();
    auto tr = travel.mutable_unchecked<2>(), fo = force.mutable_unchecked<2>();
    auto fv = fvec.mutable_unchecked<3>();
    for (py::ssize_t r = 0; r < t; ++r) {
        const SeriesRow& s = h.series[r];
        st(r) = s.step, ti(r) = s.time, k(r) = s.kinetic_energy, u(r) = s.unbalanced_ratio;
        ro(r) = s.rotation, dr(r, 0) = s.drift_x, dr(r, 1) = s.drift_y;
        tb(r) = s.broken_tensile, sb(r) = s.broken_shear;
        for (py::ssize_t w = 0; w < nw; ++w) {
            tr(r, w) = s.travel[w], fo(r, w) = s.force[w];
            for (int d = 0; d < 3; ++d) fv(r, w, d) = s.force_vector[w][d];
        }
    }
    py::dict d;
    d["step"] = step, d["time"] = time, d["kinetic_energy"] = ke, d["unbalanced_ratio"] = ubf;
    d["broken_tensile"] = bt, d["broken_shear"] = bs, d["wall_travel"] = travel, d["wall_force"] = force;
    d["wall_force_vector"] = fvec, d["grain_drift"] = drift, d["grain_rotation"] = rotation;
    return d;
}

py::dict event_arrays(const History& h) {
    const py::ssize_t e = static_cast<py::ssize_t>(h.events.size());
    py::array_t<long long> step(e);
    py::array_t<double> time(e), sigma(e), tau(e), point({e, py::ssize_t{3}}), normal({e, py::ssize_t{3}});
    py::array_t<int> bond(e), bi(e), bj(e);
    py::array_t<std::uint8_t> mode(e);
    auto st = step.mutable_unchecked<1>();
    auto ti = time.mutable_unchecked<1>(), si = sigma.mutable_unchecked<1>(), ta = tau.mutable_unchecked<1>();
    auto po = point.mutable_unchecked<2>(), no = normal.mutable_unchecked<2>();
    auto bo = bond.mutable_unchecked<1>(), ii = bi.mutable_unchecked<1>(), jj = bj.mutable_unchecked<1>();
    auto mo = mode.mutable_unchecked<1>();
    for (py::ssize_t k = 0; k < e; ++k) {
        const BondBreakEvent& v = h.events[k];
        st(k) = v.step, ti(k) = v.time, si(k) = v.sigma, ta(k) = v.tau;
        bo(k) = v.bond, ii(k) = v.ball_i, jj(k) = v.ball_j, mo(k) = static_cast<std::uint8_t>(v.mode);
        for (int d = 0; d < 3; ++d) po(k, d) = v.point[d], no(k, d) = v.normal[d];
    }
    py::dict d;
    d["step"] = step, d["time"] = time, d["bond"] = bond, d["ball_i"] = bi, d["ball_j"] = bj;
    d["mode"] = mode, d["sigma"] = sigma, d["tau"] = tau, d["point"] = point, d["normal"] = normal;
    return d;
}

struct PyHistory {
    std::shared_ptr<const History> h;
};

Instant instant(const PyHistory& p, const std::string& at) { return resolve_instant(*p.h, at); }

Image picture(const PyHistory& p, const std::string& at, const std::string& view, const std::string& color,
              int width, int height, bool traces, bool map) {
    CrackImageOptions o;
    o.view = view, o.color = color, o.width = width, o.height = height;
    return render_instant(*p.h, instant(p, at), o, traces, map);
}

// ---- cases -----------------------------------------------------------------------------------

// Where a dotted key ("run.max_travel", "walls.0.kind") lives in a case table: the table and
// key, or the array and index, that hold it, and its node (null where it is not set).
struct Slot {
    toml::table* table = nullptr;
    std::string key;
    toml::array* array = nullptr;
    std::size_t index = 0;
    toml::node* node = nullptr;
};

// `create`: make the missing tables on the way (to set a key in a table the case lacks).
Slot locate(toml::table& root, const std::string& key, bool create) {
    std::stringstream s(key);
    std::vector<std::string> parts;
    for (std::string part; std::getline(s, part, '.');) parts.push_back(part);
    if (parts.empty()) throw py::key_error("an empty key");
    toml::node* at = &root;
    for (std::size_t k = 0;; ++k) {
        const bool final = k + 1 == parts.size();
        toml::node* next = nullptr;
        Slot slot;
        if (toml::table* t = at->as_table()) {
            next = t->get(parts[k]);
            if (!next && !final && create) next = &t->insert_or_assign(parts[k], toml::table{}).first->second;
            slot.table = t, slot.key = parts[k];
        } else if (toml::array* a = at->as_array()) {
            std::size_t i = 0;
            try {
                i = std::stoul(parts[k]);
            } catch (const std::exception&) {
                throw py::key_error(key + ": '" + parts[k] + "' is not an index into an array");
            }
            if (i >= a->size()) throw py::key_error(key + ": index " + parts[k] + " past the array's " + std::to_string(a->size()));
            next = a->get(i);
            slot.array = a, slot.index = i;
        } else {
            throw py::key_error(key + ": '" + parts[k - 1] + "' is a value, not a table");
        }
        if (final) {
            slot.node = next;
            return slot;
        }
        if (!next) return {};
        at = next;
    }
}

py::object to_python(const toml::node& n) {
    if (const auto* v = n.as_string()) return py::str(v->get());
    if (const auto* v = n.as_integer()) return py::int_(v->get());
    if (const auto* v = n.as_floating_point()) return py::float_(v->get());
    if (const auto* v = n.as_boolean()) return py::bool_(v->get());
    if (const auto* a = n.as_array()) {
        py::list l;
        for (const toml::node& e : *a) l.append(to_python(e));
        return l;
    }
    if (const auto* t = n.as_table()) {
        py::dict d;
        for (const auto& [k, v] : *t) d[py::str(std::string(k.str()))] = to_python(v);
        return d;
    }
    return py::none();
}

toml::table parse(const std::string& text) { return toml::parse(text); }

std::string dump(const toml::table& t) {
    std::ostringstream s;
    s << t << "\n";
    return s.str();
}

// The text with `key` set to `value`; the caller checks it with parse_case.
std::string with_value(const std::string& text, const std::string& key, const py::object& value) {
    toml::table root = parse(text);
    const Slot slot = locate(root, key, true);
    auto put = [&](auto v) {
        if (slot.table) slot.table->insert_or_assign(slot.key, v);
        else if (slot.array) slot.array->replace(slot.array->cbegin() + static_cast<std::ptrdiff_t>(slot.index), v);
        else throw py::key_error(key);
    };
    if (py::isinstance<py::bool_>(value)) put(value.cast<bool>());
    else if (py::isinstance<py::int_>(value)) put(value.cast<long long>());
    else if (py::isinstance<py::float_>(value)) put(value.cast<double>());
    else if (py::isinstance<py::str>(value)) put(value.cast<std::string>());
    else if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
        toml::array a;
        for (const py::handle e : value) {
            if (py::isinstance<py::bool_>(e)) a.push_back(e.cast<bool>());
            else if (py::isinstance<py::int_>(e)) a.push_back(e.cast<long long>());
            else if (py::isinstance<py::float_>(e)) a.push_back(e.cast<double>());
            else if (py::isinstance<py::str>(e)) a.push_back(e.cast<std::string>());
            else throw py::type_error(key + ": an array holds numbers, text or booleans");
        }
        put(std::move(a));
    } else {
        throw py::type_error(key + ": a case value is a number, text, a boolean or a list of them");
    }
    return dump(root);
}

// ---- runs --------------------------------------------------------------------------------

py::dict progress_dict(const RunProgress& p) {
    py::dict d;
    d["step"] = p.step, d["travel_m"] = p.travel, d["load_N"] = p.load, d["peak_load_N"] = p.peak_load;
    d["broken"] = p.broken, d["fraction_done"] = p.fraction_done, d["elapsed_s"] = p.elapsed;
    d["unbalanced_ratio"] = p.unbalanced;
    return d;
}

// Runs the case with the GIL released. The progress callback and Python's signal check run
// about once a second with the GIL held again; Ctrl-C (or a callback that raises) stops the
// run the way SIGINT stops `fragkit run` (history flushed, stop_reason "interrupted") and the
// Python exception is raised once the run has returned.
std::string run(const std::string& text, const std::string& path, const std::string& out_dir, int threads,
                const py::object& progress) {
    CaseSpec c = parse_case(text, path);
    std::filesystem::create_directories(out_dir);
    RunOptions opt;
    opt.history_path = (std::filesystem::path(out_dir) / "run.h5").string();
    std::atomic<bool> stop{false};
    opt.stop = &stop;
    if (threads > 0) opt.threads = [threads] { return threads; };
    std::optional<py::error_already_set> pending;  // raised once the run has returned
    opt.on_progress = [&](const RunProgress& p) {
        py::gil_scoped_acquire gil;
        if (pending) return;
        try {
            if (!progress.is_none()) progress(progress_dict(p));
            if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        } catch (py::error_already_set& e) {
            pending.emplace(std::move(e));
            stop = true;
        }
    };
    RunSummary s;
    {
        py::gil_scoped_release nogil;
        s = run_case(c, opt);
    }
    if (pending) throw std::move(*pending);
    const nlohmann::json j = reports::summary_json(s, opt.history_path);
    return j.dump();
}

std::atomic<bool> g_study_stop{false};
extern "C" void on_study_signal(int) { g_study_stop = true; }

// Python sees a signal only between bytecodes on its main thread, and a study holds that
// thread for hours. So while it runs (on the main thread), SIGINT goes to a C handler that
// stops the study (StudyArgs::stop: the runs going are flushed as interrupted, and the next
// call goes on with them); afterwards Python's own handler is put back and the signal raised again for
// it, so Ctrl-C raises KeyboardInterrupt (or runs the user's handler) once the study has
// stopped. Rendering stays on the calling thread, where the render context is current.
std::string study_from_python(const std::string& dir, const std::string& out, int jobs, int seeds) {
    study::StudyArgs a;
    a.dir = dir, a.out = out, a.jobs = jobs, a.seeds = seeds;
    const py::module_ threading = py::module_::import("threading");
    const bool main_thread = threading.attr("current_thread")().is(threading.attr("main_thread")());
    struct sigaction ours {}, python {};
    if (main_thread) {
        g_study_stop = false;
        a.stop = &g_study_stop;
        ours.sa_handler = on_study_signal;
        sigemptyset(&ours.sa_mask);
        sigaction(SIGINT, &ours, &python);
    }
    nlohmann::json report;
    std::exception_ptr failure;
    {
        py::gil_scoped_release nogil;
        try {
            report = study::run_study(a);
        } catch (...) {
            failure = std::current_exception();
        }
    }
    if (main_thread) {
        sigaction(SIGINT, &python, nullptr);
        if (g_study_stop) {
            std::raise(SIGINT);
            if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        }
    }
    if (failure) std::rethrow_exception(failure);  // a handler that did not raise: StudyInterrupted
    return report.dump();
}

}  // namespace

PYBIND11_MODULE(_fragkit, m) {
    m.doc() = "fragkit's native module; use the fragkit package (docs/python.md)";
    static py::exception<std::runtime_error> error(m, "Error", PyExc_ValueError);
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const HistoryError& e) {
            error(e.what());
        } catch (const InputError& e) {
            error(e.what());
        } catch (const CrackDataError& e) {
            error(e.what());
        } catch (const toml::parse_error& e) {
            error(e.what());
        }
    });

    py::class_<PyHistory>(m, "_History")
        .def(py::init([](const std::string& path) { return PyHistory{std::make_shared<History>(read_history(path))}; }))
        .def_property_readonly("path", [](const PyHistory& p) { return p.h->path; })
        .def_property_readonly("case_name", [](const PyHistory& p) { return p.h->case_name; })
        .def_property_readonly("case_text", [](const PyHistory& p) { return p.h->case_text; })
        .def_property_readonly("source", [](const PyHistory& p) { return p.h->source; })
        .def_property_readonly("stop_reason", [](const PyHistory& p) { return p.h->stop_reason; })
        .def_property_readonly("seed", [](const PyHistory& p) { return p.h->seed; })
        .def_property_readonly("top_wall", [](const PyHistory& p) { return p.h->top_wall; })
        .def_property_readonly("balls", [](const PyHistory& p) { return p.h->balls(); })
        .def_property_readonly("bonds", [](const PyHistory& p) { return p.h->bonds(); })
        .def_property_readonly("radius", [](py::object self) {
            const auto& r = self.cast<const PyHistory&>().h->radius;
            return py::array_t<double>({r.size()}, {sizeof(double)}, r.data(), self);
        })
        .def_property_readonly("mass", [](py::object self) {
            const auto& r = self.cast<const PyHistory&>().h->mass;
            return py::array_t<double>({r.size()}, {sizeof(double)}, r.data(), self);
        })
        .def_property_readonly("x0", [](py::object self) { return rows3(self.cast<const PyHistory&>().h->x0, self); })
        .def_property_readonly("bond_pairs", [](const PyHistory& p) {
            py::array_t<int> a({static_cast<py::ssize_t>(p.h->bonds()), py::ssize_t{2}});
            auto v = a.mutable_unchecked<2>();
            for (int b = 0; b < p.h->bonds(); ++b) v(b, 0) = p.h->bond_i[b], v(b, 1) = p.h->bond_j[b];
            return a;
        })
        .def_property_readonly("series", [](const PyHistory& p) { return series_arrays(*p.h); })
        .def_property_readonly("events", [](const PyHistory& p) { return event_arrays(*p.h); })
        .def_property_readonly("walls", [](const PyHistory& p) {
            py::list l;
            for (const WallRecord& w : p.h->walls) {
                py::dict d;
                d["name"] = w.name, d["kind"] = w.kind, d["angle_deg"] = w.angle_deg;
                d["normal"] = std::vector<double>{w.normal.x(), w.normal.y(), w.normal.z()};
                d["point"] = std::vector<double>{w.point.x(), w.point.y(), w.point.z()};
                d["radius_m"] = w.radius, d["friction"] = w.friction, d["width_m"] = w.width;
                l.append(d);
            }
            return l;
        })
        .def_property_readonly("snapshots", [](py::object self) {
            const PyHistory& p = self.cast<const PyHistory&>();
            py::list l;
            for (const Snapshot& s : p.h->snapshots) {
                py::dict d;
                d["label"] = s.label, d["step"] = s.step, d["time"] = s.time, d["load_N"] = s.load;
                d["travel_m"] = s.travel, d["x"] = rows3(s.x, self), d["intact"] = column(s.intact, self);
                l.append(d);
            }
            return l;
        })
        .def("instant", [](const PyHistory& p, const std::string& at) {
            const Instant i = instant(p, at);
            py::dict d;
            d["label"] = i.label, d["time"] = i.time, d["step"] = i.step;
            return d;
        })
        .def("fragments_json", [](const PyHistory& p, const std::string& at, double min_fraction) {
            FragmentParams f;
            f.main_fraction = min_fraction;
            return reports::fragments_json(fragments(*p.h, instant(p, at), f)).dump();
        })
        .def("classify_json", [](const PyHistory& p, const std::string& at, double min_fraction) {
            const Instant i = instant(p, at);
            return reports::crack_json(classify(*p.h, i, fragments(*p.h, i, FragmentParams{min_fraction, false}))).dump();
        })
        .def("criteria_json", [](const PyHistory& p, double strength) {
            CriteriaParams c;
            c.grain_strength = strength;
            c.strength_source = "given with --strength";
            return reports::criteria_json(evaluate_criteria(*p.h, c)).dump();
        })
        .def("render", [](const PyHistory& p, const std::string& at, const std::string& view, const std::string& color,
                          int width, int height, bool traces, bool map) {
            Image img;
            {
                py::gil_scoped_release nogil;
                img = picture(p, at, view, color, width, height, traces, map);
            }
            py::array_t<std::uint8_t> a({img.height, img.width, 3});
            std::memcpy(a.mutable_data(), img.rgb.data(), img.rgb.size());
            return a;
        });

    m.def("plot", [](const std::vector<PyHistory>& hs, int width, int height, const std::string& title) {
        std::vector<Curve> curves;
        for (const PyHistory& p : hs) curves.push_back(load_curve(*p.h));
        ChartOptions o;
        o.width = width, o.height = height;
        if (!title.empty()) o.title = title;
        const Image img = render_chart(curves, o);
        py::array_t<std::uint8_t> a({img.height, img.width, 3});
        std::memcpy(a.mutable_data(), img.rgb.data(), img.rgb.size());
        return a;
    });
    m.def("export_paraview", [](const PyHistory& p, const std::string& dir) { return export_paraview(*p.h, dir); });
    m.def("view", [](const PyHistory& p, const std::string& path) {
        const ViewerPageInfo info = write_viewer_page(*p.h, path);
        return py::dict(py::arg("bytes") = info.bytes, py::arg("frames") = info.frames, py::arg("events") = info.events);
    });
    m.def("animate", [](const PyHistory& p, const std::string& path, double fps, double seconds, const std::string& view,
                        const std::string& color, const std::string& pace, int width, int height) {
        FilmOptions o;
        o.fps = fps, o.seconds = seconds, o.view = view, o.color = color, o.pace = pace, o.width = width, o.height = height;
        py::gil_scoped_release nogil;
        write_film(*p.h, path, o);
    });
    m.def("encode_png", [](py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast> rgb) {
        if (rgb.ndim() != 3 || rgb.shape(2) != 3) throw py::value_error("expected an (height, width, 3) array");
        Image img;
        img.height = static_cast<int>(rgb.shape(0)), img.width = static_cast<int>(rgb.shape(1));
        img.rgb.assign(rgb.data(), rgb.data() + rgb.size());
        const std::vector<std::uint8_t> png = encode_png(img);
        return py::bytes(reinterpret_cast<const char*>(png.data()), png.size());
    });
    m.def("resolved_case_text", &resolved_case_text);
    m.def("check_case", [](const std::string& text, const std::string& path) { parse_case(text, path); });
    m.def("check_case_file", [](const std::string& path) { read_case(path); });
    m.def("case_value", [](const std::string& text, const std::string& key) {
        toml::table root = parse(text);
        const toml::node* n = locate(root, key, false).node;
        if (!n) throw py::key_error(key + ": not set in this case (its default applies; docs/case-format.md)");
        return to_python(*n);
    });
    m.def("case_with_value", &with_value);
    m.def("case_table", [](const std::string& text) { return to_python(parse(text)); });
    m.def("study", &study_from_python);
    m.def("run", &run, py::arg("text"), py::arg("path"), py::arg("out_dir"), py::arg("threads"), py::arg("progress"));
}
