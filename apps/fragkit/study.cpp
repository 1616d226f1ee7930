// fragkit study DIR -o REPORT/ [--jobs N] [--seeds K]: every case in DIR, packings built once
// and shared, cases run in parallel, finished cases skipped (an interrupted study resumes),
// then a report: tables (HTML, CSV, JSON), load-displacement charts per series, crack images,
// the Brazilian calibration against its target, criteria, and a summary written from the
// numbers.
#include <omp.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <numeric>
#include <thread>

#include "analysis/crack_modes.h"
#include "analysis/criteria.h"
#include "analysis/fragments.h"
#include "ranks.h"
#include "study.h"
#include "reports.h"
#include "render/render.h"
#include "render/viewer_page.h"
#include "solver/checkpoint.h"
#include "solver/run/run.h"

namespace fragkit::study {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;


struct Job {
    CaseSpec spec;
    std::string base_name;  ///< the case's name without the seed suffix
    int seed_index = 0;
    fs::path dir;           ///< REPORT/cases/NAME
};

// A name for a packing's parameters: cases that pack alike share one file.
std::string packing_key(const CaseSpec& c) {
    const PackingParams& p = c.packing;
    char buf[512];
    std::snprintf(buf, sizeof buf, "%d|%.17g|%.17g|%.17g|%.17g|%.17g|%.17g|%llu|%.17g|%.17g|%.17g",
                  static_cast<int>(p.shape), p.diameter, p.height, p.ball_radius, p.radius_spread,
                  p.density, p.porosity, static_cast<unsigned long long>(p.seed), p.target_overlap,
                  c.material.contact.effective_modulus, c.material.contact.stiffness_ratio);
    std::uint64_t h = 1469598103934665603ull;  // FNV-1a
    for (const char* q = buf; *q; ++q) h = (h ^ static_cast<unsigned char>(*q)) * 1099511628211ull;
    char name[64];
    std::snprintf(name, sizeof name, "packing_%016llx.txt", static_cast<unsigned long long>(h));
    return name;
}

// Runs `work(k, threads_now)` for k in [0, n) on `jobs` worker threads sharing `cores` cores.
// Each worker's OpenMP thread count is `threads`, or its share of the cores among the workers
// still busy if that is more, and `threads_now()` tells a running case when that share has
// grown: the last cases of a study then get the cores of the workers that have run out of work,
// instead of leaving them idle (a case's result does not depend on its thread count). Once
// `stop` is set, no worker starts another.
void parallel(int n, int jobs, int threads, int cores, const std::atomic<bool>* stop,
              const std::function<void(int, const std::function<int()>&)>& work) {
    std::atomic<int> next{0};
    const int workers = std::max(1, std::min(jobs, n));
    std::atomic<int> busy{workers};
    const std::function<int()> share = [&] {
        return std::max(threads, cores / std::max(1, busy.load()));
    };
    std::vector<std::thread> pool;
    for (int j = 0; j < workers; ++j)
        pool.emplace_back([&] {
            omp_set_num_threads(share());
            for (int k; !(stop && stop->load()) && (k = next++) < n;) work(k, share);
            --busy;
        });
    for (std::thread& t : pool) t.join();
}

// A CSV field as RFC 4180 has it: quoted, with quotes doubled, when it holds a comma, a quote or
// a line break (series names such as "three contacts, plate: alpha" do).
std::string csv_field(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

struct Row {
    std::string name, base, kind;
    int walls = 0, seed = 0, seed_index = 0;
    double peak = 0, travel = 0;
    std::string stop;         ///< how the run ended (History::stop_reason)
    bool broke = false;       ///< run_outcome: the grain failed, so its peak is a strength
    double drift_at_peak = 0; ///< grain centroid drift at the peak [m]
    double max_drift = 0;     ///< the largest before the load first fell to half its peak [m]
    int main_fragments = 0, tensile = 0, shear = 0;
    std::string mode;
    double tsoungui_ratio = 0;
    /// Per scored criterion (kScored): predicted failure load [N] (NaN: none), verdict, and the
    /// predicted mode where it says more than a load ("no failure").
    struct Prediction {
        double load;
        std::string verdict, mode;
    };
    std::vector<Prediction> predicted;
    std::string strength_basis;
    std::string history, crack_peak, crack_judge, traces, viewer;
    std::string mode_detail;  ///< the label with its secondary patterns and any bridge
    std::string judged_at;    ///< the instant the mode was judged at (resolve_instant "judge")
    Curve curve;
};

// The criteria with a predicted failure load, as the study tabulates them: the row's name
// prefix in CriteriaReport, and the column's.
const std::vector<std::pair<std::string, std::string>> kScored = {
    {"Brazilian 2P", "brazilian"}, {"Tsoungui", "tsoungui"}, {"Sukumaran", "sukumaran"}};

std::string stop_text(const Row& r) {
    char b[96];
    if (r.stop == "load_drop") return "load drop";
    if (r.stop == "escaped") {
        std::snprintf(b, sizeof b, "escaped: drift %.2f mm at the peak", r.drift_at_peak * 1e3);
        return b;
    }
    if (r.stop == "max_travel") return r.broke ? "travel cap, after a load drop" : "travel cap, no load drop";
    return r.stop;
}

std::string series_of(const std::string& name) {
    if (name.rfind("diametral_", 0) == 0) return "diametral: contact type";
    if (name.rfind("three_alpha", 0) == 0)
        return name.find("_plate") != std::string::npos ? "three contacts, plate: alpha"
                                                         : "three contacts, linear: alpha";
    if (name.rfind("four90_", 0) == 0) return "4-90: contact type";
    return "other cases";
}

// Plate cases by coordination number: 2, 3 (alpha = 60, 120 deg apart), 4, 8.
int coordination_of(const std::string& name) {
    if (name == "diametral_plate") return 2;
    if (name == "three_alpha60_plate") return 3;
    if (name == "four90_plate") return 4;
    if (name == "eight_plate") return 8;
    return 0;
}

double mean_of(const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? 0 : s / v.size();
}
double sd_of(const std::vector<double>& v) {
    if (v.size() < 2) return 0;
    const double m = mean_of(v);
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / (v.size() - 1));
}

// A configuration's values over its packing seeds: the mean, the sample standard deviation,
// and the half-width of the 95% interval of the mean, t(0.975, n - 1) sd / sqrt(n) (Student's
// t; 0 for a single value, which has no interval).
struct Spread {
    int n = 0;
    double mean = 0, sd = 0, ci95 = 0;
};

double t975(int dof) {
    static const double t[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                               2.201, 2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                               2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
    return dof >= 1 && dof <= 30 ? t[dof - 1] : 1.96;
}

Spread spread_of(const std::vector<double>& v) {
    Spread s;
    s.n = static_cast<int>(v.size());
    s.mean = mean_of(v);
    s.sd = sd_of(v);
    s.ci95 = s.n >= 2 ? t975(s.n - 1) * s.sd / std::sqrt(static_cast<double>(s.n)) : 0.0;
    return s;
}

json spread_json(const Spread& s, double unit) {
    return {{"n", s.n}, {"mean", s.mean / unit}, {"sd", s.sd / unit}, {"ci95_half_width", s.ci95 / unit}};
}

// Whether two configurations differ by more than their 95% intervals together (a difference
// the seeds resolve); never with fewer than two values on either side.
bool resolved(const Spread& a, const Spread& b) {
    return a.n >= 2 && b.n >= 2 && std::abs(a.mean - b.mean) > a.ci95 + b.ci95;
}

std::string html_escape(const std::string& s) {
    std::string o;
    for (char ch : s) o += ch == '<' ? "&lt;" : ch == '>' ? "&gt;" : ch == '&' ? "&amp;" : std::string(1, ch);
    return o;
}

// What the stages of a study share: its runs, where it writes, and how it uses the cores.
struct Study {
    explicit Study(const StudyArgs& a) : args(a), out(a.out) {}
    const StudyArgs& args;
    std::vector<Job> jobs;
    fs::path out;
    int cores = 1, njobs = 1, threads = 1, total = 0;
    std::atomic<int> skipped{0}, failed{0};
    int done = 0;     ///< jobs finished by this process (under io)
    int rank = -1;    ///< this process's MPI rank, -1 in a one-process study
    std::string who;  ///< " [rank R]" over MPI, else empty: whose progress line it is
    std::mutex io;    ///< one progress line at a time
};

// The report's contents, built stage by stage from the rows.
struct Report {
    std::vector<Row> rows;
    double grain_strength = 0;
    std::map<std::string, std::vector<const Row*>> series;  ///< by series name, first seed
    std::vector<const Row*> by_cn;                          ///< plate cases by coordination number
    std::map<std::string, std::string> chart_of, weibull_chart;
    std::map<std::string, std::vector<double>> peaks_of;    ///< strengths over the seeds, by case
    /// Per case over its seeds: peak and travel of the runs that broke, main fragments and
    /// crack modes of all (seed_statistics).
    std::map<std::string, Spread> peak, travel, fragments;
    std::map<std::string, std::map<std::string, int>> modes;
    std::map<std::string, int> seeds;
    json statistics = json::object();
    json weibull = json::object(), table = json::array();
    std::vector<std::string> findings;
};

// The study's runs: every case in the folder, once per seed. A bad case file stops it here,
// before any work (InputError).
std::vector<Job> plan_study(const StudyArgs& a) {
    std::vector<Job> jobs;
    // Read every case first: a bad one stops the study before any work.
    std::vector<std::string> files;
    if (!fs::is_directory(a.dir)) throw InputError(a.dir + " is not a directory");
    for (const auto& e : fs::directory_iterator(a.dir))
        if (e.path().extension() == ".toml") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    for (const std::string& f : files) {
        const CaseSpec c = read_case(f);
        // A case that reads its packing from a file has that one packing: it runs once.
        const int seeds = c.packing_file.empty() ? a.seeds : 1;
        for (int s = 0; s < seeds; ++s) {
            Job j{c, c.name, s, {}};
            if (seeds > 1) {
                j.spec.name = c.name + "_seed" + std::to_string(c.packing.seed + s);
                j.spec.packing.seed = c.packing.seed + s;
            }
            jobs.push_back(std::move(j));
        }
    }
    if (jobs.empty()) throw InputError("no .toml case files in " + a.dir);
    return jobs;
}

// Packings: one per distinct set of packing parameters, built once and shared through
// REPORT/packings/. Each to build, with the case it is built for; every job that packs its grain
// is pointed at its file.
struct PackingTask {
    fs::path file;
    CaseSpec spec;  ///< a case packed this way (before its packing_file was set)
};

std::vector<PackingTask> assign_packings(Study& st) {
    std::map<std::string, std::vector<int>> by_key;
    for (std::size_t k = 0; k < st.jobs.size(); ++k)
        if (st.jobs[k].spec.packing_file.empty()) by_key[packing_key(st.jobs[k].spec)].push_back(static_cast<int>(k));
    std::vector<PackingTask> tasks;
    for (const auto& [key, members] : by_key) {
        tasks.push_back({st.out / "packings" / key, st.jobs[members.front()].spec});
        for (int k : members) st.jobs[k].spec.packing_file = tasks.back().file.string();
    }
    return tasks;
}

// Build one packing unless its file exists. A failure leaves FILE.failed with the reason, and
// the jobs on it fail naming it (packing_failure); it is not thrown, so the other packings and
// jobs go on.
void build_packing(Study& st, const PackingTask& t) {
    if (fs::exists(t.file)) return;
    const std::string failed = t.file.string() + ".failed";
    fs::remove(failed);  // a previous attempt's
    try {
        const Packing p = make_packing(t.spec.packing, t.spec.material.contact);
        write_ball_list(t.file.string() + ".tmp", BallList{p.centres, p.radii}, "fragkit study packing for " + t.spec.name);
        fs::rename(t.file.string() + ".tmp", t.file);
        std::lock_guard<std::mutex> lock(st.io);
        std::fprintf(stderr, "fragkit study:%s packed %s (%d balls, %.1f s%s)\n", st.who.c_str(),
                     t.file.filename().c_str(), p.report.balls, p.report.seconds,
                     packing_settled(p.report, t.spec.packing) ? "" : "; NOT settled: raise [grain] packing_cycles");
    } catch (const std::exception& e) {
        std::ofstream(failed) << e.what() << "\n";
        std::lock_guard<std::mutex> lock(st.io);
        std::fprintf(stderr, "fragkit study:%s packing %s failed: %s\n", st.who.c_str(), t.file.filename().c_str(),
                     e.what());
    }
}

// Why a study packing the job needs is missing, or empty if it is not (a case's own packing
// file is the run's to read and report).
std::string packing_failure(const std::string& file) {
    if (file.empty() || fs::exists(file) || !fs::exists(file + ".failed")) return {};
    std::ifstream f(file + ".failed");
    std::string why;
    std::getline(f, why);
    return "its packing " + fs::path(file).filename().string() + " failed: " + why;
}

void build_packings(Study& st) {
    const std::vector<PackingTask> tasks = assign_packings(st);
    parallel(static_cast<int>(tasks.size()), st.njobs, st.threads, st.cores, st.args.stop,
             [&](int k, const auto&) { build_packing(st, tasks[k]); });
}

// The progress tag of a finished job (under io): "[3/14]" in one process; over MPI each rank
// counts its own, "[rank 1: 3 done here, 14 in all]".
std::string progress_tag(Study& st) {
    ++st.done;
    char buf[96];
    if (st.rank < 0) std::snprintf(buf, sizeof buf, "[%d/%d]", st.done, st.total);
    else std::snprintf(buf, sizeof buf, "[rank %d: %d done here, %d in all]", st.rank, st.done, st.total);
    return buf;
}

// Run job k; a finished one (its history reads whole, and was made from this case text by
// this fragkit) is skipped, so an interrupted study resumes.
TaskResult run_job(Study& st, int k, const std::function<int()>& threads_now) {
    Job& j = st.jobs[k];
    if (fs::exists(j.dir / "summary.json") && fs::exists(j.dir / "run.h5")) {
        // Finished only if its history reads whole and is this case's by this fragkit: a
        // damaged file, one of an older format, one of a case file edited since, or one that
        // another fragkit version made (its results may differ) is run again rather than
        // reported as a result.
        std::string why;
        try {
            const History old = read_history((j.dir / "run.h5").string());
            if (!old.snapshot("end")) why = "it has no end snapshot";
            else if (old.case_text != j.spec.text) why = "its case file has changed since it ran";
            else if (old.fragkit_version != kFragkitVersion)
                why = "it was made by fragkit " + old.fragkit_version + ", this is " + kFragkitVersion;
        } catch (const HistoryError& e) {
            why = e.what();
        }
        std::lock_guard<std::mutex> lock(st.io);
        if (why.empty()) {
            ++st.skipped;
            std::fprintf(stderr, "fragkit study: %s %s already finished, skipped\n", progress_tag(st).c_str(),
                         j.spec.name.c_str());
            return TaskResult::Skipped;
        }
        std::fprintf(stderr, "fragkit study:%s %s: running it again: %s\n", st.who.c_str(), j.spec.name.c_str(),
                     why.c_str());
    }
    fs::create_directories(j.dir);
    RunOptions opt;
    opt.history_path = (j.dir / "run.h5").string();
    // Checkpoints as `fragkit run` writes them ([output] checkpoint_every; removed when the run
    // ends, kept when it is stopped): a run killed part way goes on from its last one when the
    // study is rerun, and its history is bitwise the uninterrupted run's.
    opt.checkpoint_path = (j.dir / "checkpoint.bin").string();
    opt.resume = fs::exists(opt.checkpoint_path) && fs::exists(opt.history_path);
    opt.threads = threads_now;
    opt.stop = st.args.stop;
    auto say = [&](const std::string& what) {
        std::lock_guard<std::mutex> lock(st.io);
        std::fprintf(stderr, "fragkit study:%s %s: %s\n", st.who.c_str(), j.spec.name.c_str(), what.c_str());
    };
    try {
        if (const std::string why = packing_failure(j.spec.packing_file); !why.empty()) throw std::runtime_error(why);
        // A damaged checkpoint, one of an older fragkit or of a case file edited since, or a
        // history that is not its run's: the run starts again instead.
        auto from_start = [&](const std::exception& e) {
            say(std::string("cannot go on from its checkpoint (") + e.what() + "); running it from the start");
            fs::remove(opt.checkpoint_path);
            opt.resume = false;
            return run_case(j.spec, opt);
        };
        RunSummary s;
        if (opt.resume) {
            say("going on from its checkpoint");
            try {
                s = run_case(j.spec, opt);
            } catch (const CheckpointError& e) {
                s = from_start(e);
            } catch (const HistoryError& e) {
                s = from_start(e);
            } catch (const InputError& e) {
                s = from_start(e);
            }
        } else {
            s = run_case(j.spec, opt);
        }
        if (s.interrupted) {  // no summary: not finished, so a rerun goes on with it
            say("stopped; a rerun finishes it");
            return TaskResult::Failed;  // not counted in `failed`: nothing went wrong
        }
        std::ofstream(j.dir / "summary.json") << reports::summary_json(s, opt.history_path).dump(2) << "\n";
        std::lock_guard<std::mutex> lock(st.io);
        std::fprintf(stderr, "fragkit study: %s %s: peak %.3f kN at %.3f mm, %s (%.0f s)\n", progress_tag(st).c_str(),
                     j.spec.name.c_str(), s.peak_load / 1e3, s.travel_at_peak * 1e3, s.stop_reason.c_str(), s.wall_seconds);
        return TaskResult::Done;
    } catch (const std::exception& e) {
        ++st.failed;
        std::lock_guard<std::mutex> lock(st.io);
        std::fprintf(stderr, "fragkit study: %s %s failed: %s\n", progress_tag(st).c_str(), j.spec.name.c_str(), e.what());
        return TaskResult::Failed;
    }
}

// Every job, in parallel on this machine.
void run_jobs(Study& st) {
    parallel(st.total, st.njobs, st.threads, st.cores, st.args.stop,
             [&](int k, const std::function<int()>& threads_now) { run_job(st, k, threads_now); });
}

// The expected cost of a job, to hand out the longest first: runs load to max_travel at the
// most, and confining walls keep a grain loaded longer after its peak.
double expected_cost(const Job& j) {
    return j.spec.run.max_travel * static_cast<double>(j.spec.walls.size());
}

// A rank's OpenMP threads: OMP_NUM_THREADS where it is set (Slurm's --cpus-per-task), else its
// share of the machine's cores among the ranks on it, and never more than the cores the
// launcher bound it to.
int rank_threads(int cores, int local_ranks) {
    if (const char* v = std::getenv("OMP_NUM_THREADS"); v && std::atoi(v) > 0) return std::atoi(v);
    cpu_set_t mask;
    const int bound = sched_getaffinity(0, sizeof mask, &mask) == 0 ? CPU_COUNT(&mask) : cores;
    return std::max(1, std::min(bound, cores / std::max(1, local_ranks)));
}

// The study over MPI ranks (docs/cluster.md): the packings, then the jobs, each handed out by
// rank 0 as ranks become free, the longest first; between the two the ranks wait for every
// packing. On rank 0 the skipped and failed counts are every rank's.
void run_distributed(Study& st, const Ranks& ranks) {
    const std::vector<PackingTask> tasks = assign_packings(st);
    std::vector<int> order(tasks.size());
    std::iota(order.begin(), order.end(), 0);
    distribute(ranks, order, [&](int k) {
        build_packing(st, tasks[k]);
        return fs::exists(tasks[k].file) ? TaskResult::Done : TaskResult::Failed;
    });
    wait_for_all(ranks);  // every packing built, or its failure written, before any run reads it
    order.resize(st.jobs.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return expected_cost(st.jobs[a]) > expected_cost(st.jobs[b]); });
    const int threads = st.threads;
    const std::vector<TaskResult> results =
        distribute(ranks, order, [&](int k) { return run_job(st, k, [threads] { return threads; }); });
    if (ranks.rank == 0) {
        st.skipped = static_cast<int>(std::count(results.begin(), results.end(), TaskResult::Skipped));
        st.failed = static_cast<int>(std::count(results.begin(), results.end(), TaskResult::Failed));
    }
}

// The grain strength for the criteria: the diametral plate case's own Brazilian stress (0 if
// it has no result).
double calibration_strength(const std::vector<Job>& jobs) {
    double grain_strength = 0;
    for (const Job& j : jobs)
        if (j.base_name == "diametral_plate" && j.seed_index == 0) {
            try {
                const History h = read_history((j.dir / "run.h5").string());
                const CriteriaReport r = evaluate_criteria(h);
                grain_strength = r.grain_strength;
            } catch (const std::exception&) {
            }
        }

    return grain_strength;
}

// One case's row: its numbers from the history, its crack mode at the judging instant, the
// criteria against sigma_c, and its pictures (peak, judged instant, trace map).
Row analyse(const Job& j, const fs::path& out, double grain_strength) {
    Row r;
    r.name = j.spec.name;
    r.base = j.base_name;
    r.seed = static_cast<int>(j.spec.packing.seed);
    r.seed_index = j.seed_index;
    r.walls = static_cast<int>(j.spec.walls.size());
    r.kind = to_string(j.spec.walls.front().kind);
    try {
        const History h = read_history((j.dir / "run.h5").string());
        r.history = fs::relative(j.dir / "run.h5", out).string();
        const int pr = h.peak_row();
        r.peak = h.series[pr].force[h.top_wall];
        r.travel = h.series[pr].travel[h.top_wall];
        const RunOutcome outcome = run_outcome(h);
        r.stop = outcome.stop_reason + (outcome.inferred ? " (inferred)" : "");
        r.broke = outcome.broke;
        r.drift_at_peak = std::hypot(h.series[pr].drift_x, h.series[pr].drift_y);
        r.max_drift = outcome.max_drift;
        const Instant judge = resolve_instant(h, "judge");
        const FragmentReport f = fragments(h, judge, FragmentParams{0.05, false});
        r.main_fragments = f.main_fragments;
        const CrackData data = crack_data(h, judge, f);
        const CrackReport crack = classify(data);
        r.mode = crack.label;
        r.mode_detail = full_label(crack);
        r.judged_at = judge.label;
        for (const BondBreakEvent& e : h.events) (e.mode == BondState::BrokenTensile ? r.tensile : r.shear)++;
        // sigma_c from the calibration case; that case itself is the reference (its own
        // 2P/(pi D T) would agree with it by construction).
        CriteriaParams cp;
        const bool calibration_case = j.base_name == "diametral_plate" && j.seed_index == 0;
        if (grain_strength > 0 && !calibration_case) {
            cp.grain_strength = grain_strength;
            cp.strength_source = "the calibration case diametral_plate: 2P/(pi D T) at its peak";
        }
        const CriteriaReport cr = evaluate_criteria(h, cp);
        for (const auto& [prefix, column] : kScored)
            for (const CriterionRow& row : cr.rows)
                if (row.criterion.rfind(prefix, 0) == 0)
                    r.predicted.push_back({row.predicted_load ? *row.predicted_load
                                                              : std::numeric_limits<double>::quiet_NaN(),
                                           row.verdict,
                                           // "no failure", "no finite crushing force": what a
                                           // row without a load predicts instead
                                           row.predicted_load || row.predicted_mode.rfind("mode ", 0) == 0
                                               ? std::string()
                                               : row.predicted_mode});
        r.strength_basis = cr.grain_strength_source;
        r.tsoungui_ratio = cr.tsoungui.sigma_t / cr.grain_strength;
        r.curve = load_curve(h);
        CrackImageOptions o;
        o.width = o.height = 700;
        for (const char* when : {"peak", "judge"}) {
            const Instant at = resolve_instant(h, when);
            const fs::path png = j.dir / (std::string("crack_") + when + ".png");
            if (!fs::exists(png))
                write_png(render_crack(h, at, fragments(h, at, FragmentParams{0.05, false}), o), png.string());
            (std::string(when) == "peak" ? r.crack_peak : r.crack_judge) = fs::relative(png, out).string();
        }
        const fs::path traces = j.dir / "traces.png";
        TraceMapOptions to;
        to.width = to.height = 700;
        write_png(render_trace_map(data, crack, to), traces.string());
        r.traces = fs::relative(traces, out).string();
        const fs::path viewer = j.dir / "view.html";
        write_viewer_page(h, viewer.string());
        r.viewer = fs::relative(viewer, out).string();
    } catch (const std::exception& e) {
        r.mode = std::string("no result: ") + e.what();
    }
    return r;
}

// The series (first seed; with several seeds tables and charts show each case once) and their
// load-displacement charts, with the coordination-number series of the plate cases.
void chart_series(Report& rep, const fs::path& out) {
    // With several seeds, tables and charts show each case once (first seed, mean +/- sd).
    for (const Row& r : rep.rows)
        if (r.seed_index == 0) rep.series[series_of(r.base)].push_back(&r);
    for (const Row& r : rep.rows)
        if (coordination_of(r.base) > 0 && r.seed_index == 0)
            rep.by_cn.push_back(&r);
    std::sort(rep.by_cn.begin(), rep.by_cn.end(), [](const Row* x, const Row* y) {
        return coordination_of(x->base) < coordination_of(y->base);
    });
    if (!rep.by_cn.empty()) rep.series["coordination number, plate"] = rep.by_cn;
    for (const auto& [name, members] : rep.series) {
        std::vector<Curve> curves;
        for (const Row* r : members)
            if (!r->curve.travel_mm.empty() && r->broke) curves.push_back(r->curve);
        if (curves.empty()) continue;
        std::string file = "chart_" + name + ".png";
        for (char& ch : file) if (ch == ' ' || ch == ':' || ch == ',') ch = '_';
        ChartOptions co;
        co.title = name;
        write_png(render_chart(curves, co), (out / file).string());
        rep.chart_of[name] = file;
    }

}

// The strengths over the seeds (only runs whose load dropped), and with three or more seeds a
// Weibull fit per case of Jaeger's F/d^2 (criteria.md 5, 6.1), with its plot.
void fit_strengths(Report& rep, int seeds, double diameter, const fs::path& out) {
    // Only runs whose load dropped give a strength: an escape or a run that reached its travel
    // cap without a drop is reported as such and kept out of the statistics and findings.
    for (const Row& r : rep.rows) if (r.peak > 0 && r.broke) rep.peaks_of[r.base].push_back(r.peak);
    if (seeds > 1) {
        for (const auto& [base, peaks] : rep.peaks_of) {
            if (peaks.size() < 3) continue;
            const double d = diameter;
            std::vector<double> st;
            for (double f : peaks) st.push_back(characteristic_stress(f, d));
            const WeibullFit w = weibull_fit(st);
            rep.weibull[base] = {{"modulus", w.modulus}, {"sigma0_Pa", w.sigma0},
                             {"characteristic_load_N", w.sigma0 * d * d}, {"estimator", w.estimator}};
            Curve pts;
            pts.name = base;
            for (std::size_t k = 0; k < w.stress.size(); ++k) {
                pts.travel_mm.push_back(std::log(w.stress[k]));
                pts.load_kN.push_back(std::log(std::log(1.0 / w.survival[k])));
            }
            ChartOptions co;
            co.title = "Weibull plot: " + base;
            co.x_title = "ln(F/d^2 [Pa])";
            co.y_title = "ln ln(1/Ps)";
            co.lines = false;
            co.mark_peaks = false;
            const std::string file = "weibull_" + base + ".png";
            write_png(render_chart({pts}, co), (out / file).string());
            rep.weibull_chart[base] = file;
        }
    }

}

// results.csv, and the rows of results.json.
void write_tables(Report& rep, const fs::path& out) {
    std::ofstream csv(out / "results.csv");
    csv << "case,series,walls,contact,seed,stop_reason,broke,peak_load_kN,travel_at_peak_mm,"
           "drift_at_peak_mm,max_drift_before_drop_mm,main_fragments,crack_mode,crack_mode_detail,judged_at,broken_tensile,broken_shear,"
           "tsoungui_sigma_t_over_sigma_c";
    for (const auto& [prefix, column] : kScored) csv << "," << column << "_predicted_kN," << column << "_verdict";
    csv << "\n";
    for (const Row& r : rep.rows) {
        csv << csv_field(r.name) << "," << csv_field(series_of(r.base)) << "," << r.walls << ","
            << csv_field(r.kind) << "," << r.seed << "," << csv_field(r.stop) << ","
            << (r.broke ? "yes" : "no") << "," << r.peak / 1e3 << "," << r.travel * 1e3 << "," << r.drift_at_peak * 1e3 << ","
            << r.max_drift * 1e3 << "," << r.main_fragments << "," << csv_field(r.mode) << "," << csv_field(r.mode_detail) << ","
            << csv_field(r.judged_at) << "," << r.tensile << "," << r.shear
            << "," << r.tsoungui_ratio;
        json criteria = json::array();
        for (std::size_t k = 0; k < r.predicted.size() && k < kScored.size(); ++k) {
            const auto& [load, verdict, mode] = r.predicted[k];
            csv << ",";
            if (std::isfinite(load)) csv << load / 1e3;
            csv << "," << csv_field(verdict);
            criteria.push_back({{"criterion", kScored[k].second},
                                {"predicted_load_N", std::isfinite(load) ? json(load) : json(nullptr)},
                                {"predicted_mode", mode},
                                {"verdict", verdict}});
        }
        csv << "\n";
        rep.table.push_back({{"case", r.name}, {"base", r.base}, {"series", series_of(r.base)},
                         {"walls", r.walls}, {"contact", r.kind}, {"seed", r.seed},
                         {"stop_reason", r.stop}, {"broke", r.broke}, {"drift_at_peak_m", r.drift_at_peak},
                         {"max_drift_before_drop_m", r.max_drift},
                         {"peak_load_N", r.peak}, {"travel_at_peak_m", r.travel},
                         {"main_fragments", r.main_fragments}, {"crack_mode", r.mode},
                         {"crack_mode_detail", r.mode_detail}, {"judged_at", r.judged_at},
                         {"broken_tensile", r.tensile}, {"broken_shear", r.shear},
                         {"tsoungui_sigma_t_over_sigma_c", r.tsoungui_ratio},
                         {"criteria", criteria}, {"grain_strength_source", r.strength_basis},
                         {"history", r.history}});
    }

}

void seed_statistics(Report& rep) {
    std::map<std::string, std::vector<double>> travel, frags;
    for (const Row& r : rep.rows) {
        ++rep.seeds[r.base];
        ++rep.modes[r.base][r.mode];
        frags[r.base].push_back(r.main_fragments);
        if (r.peak > 0 && r.broke) travel[r.base].push_back(r.travel);
    }
    for (const auto& [base, n] : rep.seeds) {
        rep.peak[base] = spread_of(rep.peaks_of.count(base) ? rep.peaks_of.at(base) : std::vector<double>{});
        rep.travel[base] = spread_of(travel[base]);
        rep.fragments[base] = spread_of(frags[base]);
        json modes = json::object();
        for (const auto& [mode, count] : rep.modes[base]) modes[mode] = static_cast<double>(count) / n;
        rep.statistics[base] = {{"seeds", n}, {"broke", rep.peak[base].n},
                                {"peak_load_kN", spread_json(rep.peak[base], 1e3)},
                                {"travel_at_peak_mm", spread_json(rep.travel[base], 1e-3)},
                                {"main_fragments", spread_json(rep.fragments[base], 1)},
                                {"crack_mode_shares", modes}};
    }
}

// A series of configurations in their order, each peak with its interval, joined by "<" or
// ">" where the seeds resolve the step and "~" where they do not.
std::string ordered_peaks(const Report& rep, const std::vector<std::pair<std::string, std::string>>& series,
                          bool* all_up, bool* all_down, bool* any_unresolved) {
    std::string s;
    *all_up = *all_down = true;
    *any_unresolved = false;
    for (std::size_t k = 0; k < series.size(); ++k) {
        const Spread& p = rep.peak.at(series[k].first);
        if (k) {
            const Spread& q = rep.peak.at(series[k - 1].first);
            const bool r = resolved(p, q);
            s.append(!r ? " ~ " : p.mean > q.mean ? " < " : " > ");
            *all_up = *all_up && r && p.mean > q.mean;
            *all_down = *all_down && r && p.mean < q.mean;
            *any_unresolved = *any_unresolved || !r;
        }
        char b[96];
        if (p.n >= 2) std::snprintf(b, sizeof b, "%.2f +/- %.2f kN", p.mean / 1e3, p.ci95 / 1e3);
        else std::snprintf(b, sizeof b, "%.2f kN", p.mean / 1e3);
        s.append(series[k].second).append(" ").append(b);
    }
    return s;
}

// The summary's sentences, written from the numbers: the trends the study's series show, each
// step named only where the seeds resolve it (peaks with their 95% intervals).
void write_findings(Report& rep, int seeds) {
    char unresolved[96];
    std::snprintf(unresolved, sizeof unresolved, " (~: not resolved with %d seed%s)", seeds, seeds == 1 ? "" : "s");
    bool up = false, down = false, open = false;
    {
        std::vector<std::pair<std::string, std::string>> v;
        for (const char* k : {"plate", "cylinder", "linear"})
            if (rep.peaks_of.count(std::string("diametral_") + k)) v.push_back({std::string("diametral_") + k, k});
        std::sort(v.begin(), v.end(), [&](const auto& x, const auto& y) { return rep.peak.at(x.first).mean > rep.peak.at(y.first).mean; });
        if (v.size() >= 2) {
            const std::string s = ordered_peaks(rep, v, &up, &down, &open);
            rep.findings.push_back("Under diametral loading, by contact type, highest first: " + s + (open ? unresolved : "") + ".");
        }
    }
    for (const char* kind : {"plate", "linear"}) {
        std::vector<std::pair<std::string, std::string>> v;
        for (int al : {20, 30, 45, 60}) {
            const std::string b = "three_alpha" + std::to_string(al) + "_" + kind;
            if (rep.peaks_of.count(b)) v.push_back({b, "alpha " + std::to_string(al)});
        }
        if (v.size() >= 2) {
            const std::string s = ordered_peaks(rep, v, &up, &down, &open);
            rep.findings.push_back(std::string("With three ") + kind + " contacts: " + s +
                                   (up     ? ": the peak rises steadily with alpha."
                                    : down ? ": the peak falls steadily with alpha."
                                           : (open ? unresolved : "") + std::string(".")));
        }
    }
    if (rep.by_cn.size() >= 2) {
        std::vector<std::pair<std::string, std::string>> v;
        for (const Row* r : rep.by_cn)
            if (rep.peaks_of.count(r->base)) v.push_back({r->base, "C = " + std::to_string(coordination_of(r->base))});
        if (v.size() >= 2) {
            const std::string s = ordered_peaks(rep, v, &up, &down, &open);
            rep.findings.push_back("With plate contacts, by coordination number: " + s +
                                   (up ? ": the peak rises with the coordination number."
                                       : (open ? unresolved : "") + std::string(".")));
        }
    }
}


// A number as text, in printf's format.
std::string cell(double v, const char* fmt) {
    char b[32];
    std::snprintf(b, sizeof b, fmt, v);
    return std::string(b);
}

// Each series' table and chart; with several seeds, each case's mean and spread.
void html_series(std::ostream& html, const Report& rep) {
    for (const auto& [name, members] : rep.series) {
        html << "<h2>" << html_escape(name) << "</h2>\n<table><tr><th>case</th><th>walls</th><th>contact</th>"
                "<th>how it ended</th><th>peak load (kN)</th><th>travel at peak (mm)</th><th>main fragments</th><th>crack mode</th>"
                "<th>broken tensile / shear</th><th>Tsoungui sigma_t/sigma_c</th></tr>\n";
        for (const Row* r : members) {
            const std::vector<double> none, &pk = rep.peaks_of.count(r->base) ? rep.peaks_of.at(r->base) : none;
            // A run that did not end in a load drop has no strength to show.
            // Appended, not concatenated: g++ 12's -Wrestrict misfires on string temporaries.
            std::string peak;
            const int seeds = rep.seeds.at(r->base);
            if (seeds > 1 && !pk.empty()) {
                peak.append(cell(mean_of(pk) / 1e3, "%.2f")).append(" &plusmn; ").append(cell(sd_of(pk) / 1e3, "%.2f"));
                peak.append(" (").append(std::to_string(pk.size())).append(" of ").append(std::to_string(seeds));
                peak.append(" seeds broke)");
            } else if (r->broke) {
                peak = cell(r->peak / 1e3, "%.2f");
            } else {
                peak.append("(").append(cell(r->peak / 1e3, "%.2f")).append(", not a strength)");
            }
            html << "<tr><td>" << html_escape(seeds > 1 ? r->base : r->name) << "</td><td>" << r->walls << "</td><td>" << r->kind
                 << "</td><td>" << html_escape(stop_text(*r)) << "</td><td>" << peak << "</td><td>" << cell(r->travel * 1e3, "%.3f") << "</td><td>"
                 << r->main_fragments << "</td><td>" << html_escape(r->mode_detail.empty() ? r->mode : r->mode_detail) << "</td><td>" << r->tensile << " / "
                 << r->shear << "</td><td>" << cell(r->tsoungui_ratio, "%.2f") << "</td></tr>\n";
        }
        html << "</table>\n";
        if (rep.chart_of.count(name)) html << "<img src=\"" << rep.chart_of.at(name) << "\" alt=\"" << html_escape(name) << "\">\n";
        std::string left_out;
        for (const Row* r : members)
            if (!r->broke) left_out += (left_out.empty() ? "" : ", ") + r->name + " (" + stop_text(*r) + ")";
        if (!left_out.empty())
            html << "<p>Left out of the chart and the findings: " << html_escape(left_out) << ".</p>\n";
    }
}

// Each configuration over its seeds: mean, standard deviation and 95% interval of the peak and
// the travel at the peak (runs that broke), of the main fragments, and the crack modes' shares.
void html_statistics(std::ostream& html, const StudyArgs& a, const Report& rep) {
    int most = 0;
    for (const auto& [base, n] : rep.seeds) most = std::max(most, n);
    if (most < 2) return;  // one packing a case: the series tables say it all
    auto spread = [](const Spread& s, double unit, const char* fmt) {
        if (s.n == 0) return std::string("-");
        // Peaks, travels and fragment counts are never negative: the interval is shown cut at
        // zero (results.json keeps its half width as computed).
        std::string t = cell(s.mean / unit, fmt);
        t.append(" &plusmn; ").append(cell(s.sd / unit, fmt)).append(" [").append(cell(std::max(0.0, s.mean - s.ci95) / unit, fmt));
        t.append(", ").append(cell((s.mean + s.ci95) / unit, fmt)).append("]");
        return t;
    };
    html << "<h2>Statistics over " << a.seeds << " packing seeds</h2>\n<p>Mean &plusmn; standard deviation "
            "[95% interval of the mean, Student's t, cut at zero]; peaks and travels of the runs that broke. A trend in the "
            "summary is named only where the intervals do not overlap.</p>\n<table><tr><th>case</th><th>seeds "
            "(broke)</th><th>peak load (kN)</th><th>travel at peak (mm)</th><th>main fragments</th><th>crack "
            "modes</th></tr>\n";
    for (const auto& [base, n] : rep.seeds) {
        std::string modes;
        for (const auto& [mode, count] : rep.modes.at(base)) {
            if (!modes.empty()) modes.append(", ");
            modes.append(html_escape(mode)).append(" ").append(std::to_string(count)).append("/").append(std::to_string(n));
        }
        html << "<tr><td>" << html_escape(base) << "</td><td>" << n << " (" << rep.peak.at(base).n << ")</td><td>"
             << spread(rep.peak.at(base), 1e3, "%.2f") << "</td><td>" << spread(rep.travel.at(base), 1e-3, "%.3f")
             << "</td><td>" << spread(rep.fragments.at(base), 1, "%.1f") << "</td><td>" << modes << "</td></tr>\n";
    }
    html << "</table>\n";
}

// The Weibull fits over the seeds, with their plots.
void html_weibull(std::ostream& html, const Report& rep) {
    if (!rep.weibull.empty()) {
        html << "<h2>Weibull statistics (Jaeger F/d^2, median ranks)</h2><table><tr><th>case</th><th>modulus m</th><th>sigma0 (MPa)</th><th>characteristic load (kN)</th></tr>";
        for (auto it = rep.weibull.begin(); it != rep.weibull.end(); ++it)
            html << "<tr><td>" << it.key() << "</td><td>" << cell((*it)["modulus"], "%.2f") << "</td><td>"
                 << cell(double((*it)["sigma0_Pa"]) / 1e6, "%.3f") << "</td><td>"
                 << cell(double((*it)["characteristic_load_N"]) / 1e3, "%.2f") << "</td></tr>";
        html << "</table>\n";
        for (const auto& [base, file] : rep.weibull_chart) html << "<img src=\"" << file << "\" style=\"width:45%\">\n";
    }
}

// Criteria across the study: each criterion's predicted failure load against the observed
// peak, wherever it was scored (the grain broke, and sigma_c is not the case's own).
void html_criteria(std::ostream& html, const Report& rep, const fs::path& out) {
    std::vector<Curve> points;
    for (std::size_t k = 0; k < kScored.size(); ++k) {
        Curve c;
        c.name = kScored[k].second;
        for (const Row& r : rep.rows)
            if (r.seed_index == 0 && k < r.predicted.size() && std::isfinite(r.predicted[k].load) &&
                (r.predicted[k].verdict == "agrees" || r.predicted[k].verdict == "disagrees")) {
                c.travel_mm.push_back(r.peak / 1e3);
                c.load_kN.push_back(r.predicted[k].load / 1e3);
            }
        if (!c.travel_mm.empty()) points.push_back(c);
    }
    html << "<h2>Criteria: predicted against observed peak load</h2>\n<p>sigma_c = "
         << cell(rep.grain_strength / 1e6, "%.3f")
         << " MPa, the calibration case diametral_plate's 2P/(pi D T) at its peak (0: it did not break, "
            "and the 8.4 kN laboratory target was used); that case is the reference, with no verdict. "
            "A prediction agrees within 25% of the observed peak; runs whose grain did not break are not scored. "
            "Ben-Nun &amp; Einav: not evaluated, formula not yet verified; Sukumaran: unverified form.</p>\n"
            "<table><tr><th>case</th><th>how it ended</th><th>observed peak (kN)</th>";
    for (const auto& [prefix, column] : kScored) html << "<th>" << column << ": predicted (kN), verdict</th>";
    html << "</tr>\n";
    for (const Row& r : rep.rows) {
        if (r.seed_index != 0) continue;
        html << "<tr><td>" << html_escape(r.name) << "</td><td>" << html_escape(stop_text(r)) << "</td><td>"
             << cell(r.peak / 1e3, "%.2f") << "</td>";
        for (const auto& [load, verdict, mode] : r.predicted)
            html << "<td>" << (std::isfinite(load) ? cell(load / 1e3, "%.2f") + ", " : std::string())
                 << (mode.empty() ? std::string() : html_escape(mode) + ", ") << html_escape(verdict) << "</td>";
        html << "</tr>\n";
    }
    html << "</table>\n";
    if (!points.empty()) {
        ChartOptions co;
        co.title = "Predicted failure load against the observed peak";
        co.x_title = "observed peak load (kN)";
        co.y_title = "predicted failure load (kN)";
        co.lines = false;
        co.mark_peaks = false;
        co.identity_line = true;
        write_png(render_chart(points, co), (out / "criteria_predicted_vs_observed.png").string());
        html << "<img src=\"criteria_predicted_vs_observed.png\" alt=\"predicted against observed\" style=\"width:60%\">\n";
    }
}

// Each case's crack pictures: at its peak, at its judging instant, and the trace map.
void html_cracks(std::ostream& html, const Report& rep) {
    html << "<h2>Crack patterns</h2>\n<p>Each case at its peak, at the instant its mode is judged "
            "(the first after the peak with the pieces apart, else the end: <code>fragkit classify "
            "--at judge</code>), and the classifier's view of that instant: the damage map in the "
            "loading plane with the traces its label rests on (<code>fragkit render --traces</code>; "
            "docs/crack-modes.md). Each case's 3D viewer (<code>fragkit view</code>) steps through its "
            "breaks along the load curve.</p>\n";
    for (const Row& r : rep.rows)
        if (!r.crack_judge.empty())
            html << "<h3>" << html_escape(r.name) << ": " << html_escape(r.mode_detail)
                 << (r.broke ? "" : " (" + html_escape(stop_text(r)) + ")") << "</h3><p>judged at the instant "
                 << html_escape(r.judged_at.substr(r.judged_at.rfind("judge: ", 0) == 0 ? 7 : 0))
                 << (r.viewer.empty() ? "" : "; <a href=\"" + r.viewer + "\">watch it break in 3D</a> (fragkit view)")
                 << "</p><div class=\"imgs\"><img src=\"" << r.crack_peak
                 << "\"> <img src=\"" << r.crack_judge << "\"> <img src=\"" << r.traces << "\"></div>\n";
}

// index.html: self-contained, the images beside it.
void write_html(const Study& st, const Report& rep) {
    const StudyArgs& a = st.args;
    const fs::path& out = st.out;
    std::ofstream html(out / "index.html");
    html << "<!doctype html><html><head><meta charset=\"utf-8\"><title>fragkit study</title><style>"
            "body{font-family:sans-serif;margin:2em;max-width:1300px}table{border-collapse:collapse;margin:1em 0}"
            "td,th{border:1px solid #bbb;padding:3px 8px;text-align:right}th{background:#eee}"
            "td:first-child{text-align:left}img{max-width:100%}.imgs img{width:32%}</style></head><body>\n";
    int from_file = 0;  // cases that read their packing from a file: one run each
    for (const auto& [base, n] : rep.seeds) from_file += a.seeds > 1 && n == 1;
    std::string plan = std::to_string(rep.seeds.size()) + " cases on " + std::to_string(a.seeds) +
                       (a.seeds == 1 ? " packing" : " packings each");
    if (from_file > 0) plan += ", " + std::to_string(from_file) + " of them on their packing file only";
    html << "<h1>fragkit study: " << html_escape(a.dir) << "</h1>\n<p>" << st.total << " runs (" << plan << "); " << st.failed
         << " failed; " << st.skipped << " reused from an earlier run of this study.</p>\n";
    html << "<h2>Summary</h2><ul>";
    for (const std::string& f : rep.findings) html << "<li>" << html_escape(f) << "</li>";
    html << "</ul>\n";
    if (rep.peaks_of.count("diametral_plate")) {
        // The peak and its travel over the same runs: those whose load dropped.
        const Spread& pk = rep.peak.at("diametral_plate");
        const double tr = rep.travel.at("diametral_plate").mean;
        char b[512];
        std::snprintf(b, sizeof b, "<h2>Brazilian calibration</h2><p>diametral_plate%s: peak %.2f kN at %.3f mm of travel per platen; laboratory target 8.4 kN at 1.1 mm (%+.1f%% and %+.1f%%).</p>\n",
                      pk.n > 1 ? (" (mean of " + std::to_string(pk.n) + " packings)").c_str() : "", pk.mean / 1e3,
                      tr * 1e3, 100 * (pk.mean / 8400 - 1), 100 * (tr / 1.1e-3 - 1));
        html << b;
    }
    if (a.seeds > 1 && static_cast<int>(rep.seeds.size()) > from_file)
        html << "<p>With several packings a case, a series table's peak load is the mean &plusmn; standard "
                "deviation over them; its other columns, the charts and the crack images are the case's "
                "run on its first packing (the case's own [grain] seed). The statistics over the packings follow the series.</p>\n";
    html_series(html, rep);
    html_statistics(html, a, rep);
    html_weibull(html, rep);
    html_criteria(html, rep, out);
    html_cracks(html, rep);
    html << "</body></html>\n";
}

}  // namespace

nlohmann::json run_study(const StudyArgs& a) {
    const auto t0 = std::chrono::steady_clock::now();
    const Ranks ranks = join_ranks();
    Study st(a);
    st.jobs = plan_study(a);
    for (Job& j : st.jobs) j.dir = st.out / "cases" / j.spec.name;
    fs::create_directories(st.out / "packings");
    fs::create_directories(st.out / "cases");
    st.cores = std::max(1u, std::thread::hardware_concurrency());
    st.total = static_cast<int>(st.jobs.size());
    if (ranks.size > 1) {
        // One job at a time per rank, with the rank's share of its machine's cores.
        st.rank = ranks.rank;
        st.who = " [rank " + std::to_string(ranks.rank) + "]";
        st.njobs = 1;
        st.threads = rank_threads(st.cores, ranks.local_size);
        omp_set_num_threads(st.threads);
        run_distributed(st, ranks);
        if (ranks.rank != 0) {
            wait_for_all(ranks);  // until rank 0 has written the report
            return {{"rank", ranks.rank}, {"ranks", ranks.size}};
        }
    } else {
        st.njobs = a.jobs > 0 ? a.jobs : std::min<int>(st.cores, st.jobs.size());
        st.threads = std::max(1, st.cores / st.njobs);
        build_packings(st);
        run_jobs(st);
    }
    if (a.stop && a.stop->load()) throw StudyInterrupted();

    Report rep;
    rep.grain_strength = calibration_strength(st.jobs);
    for (const Job& j : st.jobs) rep.rows.push_back(analyse(j, st.out, rep.grain_strength));  // serially: one EGL context
    chart_series(rep, st.out);
    fit_strengths(rep, a.seeds, st.jobs.front().spec.packing.diameter, st.out);
    seed_statistics(rep);
    write_tables(rep, st.out);
    write_findings(rep, a.seeds);
    write_html(st, rep);
    const json report = {{"cases", rep.table}, {"findings", rep.findings}, {"weibull", rep.weibull},
                         {"statistics", rep.statistics}, {"seeds", a.seeds},
                         {"grain_strength_Pa", rep.grain_strength}, {"runs", st.total}, {"failed", st.failed.load()},
                         {"skipped", st.skipped.load()}, {"ranks", ranks.size},
                         {"wall_seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}};
    std::ofstream(st.out / "results.json") << report.dump(2) << "\n";
    wait_for_all(ranks);  // the report is written: the other ranks may finish
    return report;
}

}  // namespace fragkit::study
