// Pictures and ParaView files from a saved history.
//   fragkit render RUN.h5 [--at INSTANT] -o crack.png [--view axial|oblique]
//                  [--color fragment|damage] [--size WxH]
//   fragkit render RUN.h5 --traces|--map [--at INSTANT] -o map.png [--size WxH]
//   fragkit render CRACKS.txt --traces|--map -o map.png   (a file from classify --save-data)
//   fragkit plot RUN.h5 [RUN2.h5 ...] -o fd.png [--csv FILE] [--title T]
//   fragkit export RUN.h5 -o DIR/
//   fragkit view RUN.h5 -o view.html
//   fragkit animate RUN.h5 -o crack.mp4|crack.gif [--fps 30] [--seconds 10] [--view axial|oblique]
//                   [--color fragment|damage] [--pace breaks|time] [--size WxH]
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <fstream>

#include "analysis/crack_data_io.h"
#include "commands.h"
#include "render/film.h"
#include "render/render.h"
#include "render/viewer_page.h"

namespace fragkit::cli {
namespace {

struct RenderArgs {
    std::string history, at = "judge", out, view = "axial", color = "fragment", size = "1200x1200";
    std::string csv, title;
    double fps = 30, seconds = 10;
    std::string pace = "breaks";
    std::vector<std::string> histories;
    bool traces = false, map = false;
};

bool parse_size(const std::string& s, int& w, int& h) {
    return std::sscanf(s.c_str(), "%dx%d", &w, &h) == 2 && w >= 64 && h >= 64 && w <= 8192 &&
           h <= 8192;
}

void render_command(const RenderArgs& a) {
    CrackImageOptions o;
    o.view = a.view;
    o.color = a.color;
    if (!parse_size(a.size, o.width, o.height)) {
        std::fprintf(stderr, "fragkit render: --size: expected WxH (64..8192), got %s\n", a.size.c_str());
        set_exit_code(2);
        return;
    }
    try {
        const auto t0 = std::chrono::steady_clock::now();
        if (is_crack_data_file(a.history)) {  // saved by `classify --save-data`: one instant
            if (!(a.traces || a.map) || a.at != "judge") {
                std::fprintf(stderr, "fragkit render: %s is a crack-data file, saved at one instant: it "
                                     "draws with --traces or --map, without --at\n", a.history.c_str());
                set_exit_code(2);
                return;
            }
            TraceMapOptions t;
            t.width = o.width, t.height = o.height, t.traces = a.traces;
            write_png(render_trace_map(read_crack_data(a.history), t), a.out);
        } else {
            const History h = read_history(a.history);
            write_png(render_instant(h, resolve_instant(h, a.at), o, a.traces, a.map), a.out);
        }
        std::printf("wrote %s (%dx%d, %s, %.2f s)\n", a.out.c_str(), o.width, o.height,
                    a.traces ? "traces" : a.map ? "damage map" : (o.view + " view").c_str(),
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    } catch (const HistoryError& e) {
        std::fprintf(stderr, "fragkit render: %s\n", e.what());
        set_exit_code(2);
    } catch (const CrackDataError& e) {
        std::fprintf(stderr, "fragkit render: %s\n", e.what());
        set_exit_code(2);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fragkit render: %s\n", e.what());
        set_exit_code(1);
    }
}

void plot_command(const RenderArgs& a) {
    try {
        std::vector<Curve> curves;
        for (const std::string& path : a.histories) curves.push_back(load_curve(read_history(path)));
        ChartOptions o;
        if (!a.title.empty()) o.title = a.title;
        if (!parse_size(a.size, o.width, o.height)) o.width = 1200, o.height = 800;
        write_png(render_chart(curves, o), a.out);
        if (!a.csv.empty()) {
            std::ofstream csv(a.csv);
            csv << "case,travel_mm,load_kN\n";
            for (const Curve& c : curves)
                for (std::size_t k = 0; k < c.travel_mm.size(); ++k)
                    csv << c.name << "," << c.travel_mm[k] << "," << c.load_kN[k] << "\n";
        }
        std::printf("wrote %s%s%s\n", a.out.c_str(), a.csv.empty() ? "" : " and ", a.csv.c_str());
    } catch (const HistoryError& e) {
        std::fprintf(stderr, "fragkit plot: %s\n", e.what());
        set_exit_code(2);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fragkit plot: %s\n", e.what());
        set_exit_code(1);
    }
}

void export_command(const RenderArgs& a) {
    try {
        const auto files = export_paraview(read_history(a.history), a.out);
        std::printf("wrote %zu files in %s (open run.pvd in ParaView)\n", files.size(), a.out.c_str());
    } catch (const HistoryError& e) {
        std::fprintf(stderr, "fragkit export: %s\n", e.what());
        set_exit_code(2);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fragkit export: %s\n", e.what());
        set_exit_code(1);
    }
}

void view_command(const RenderArgs& a) {
    try {
        const ViewerPageInfo info = write_viewer_page(read_history(a.history), a.out);
        std::printf("wrote %s (%.1f MB: %d frames, %d breaks, positions to %.1f um); open it in a "
                    "browser, no server needed\n",
                    a.out.c_str(), static_cast<double>(info.bytes) / 1e6, info.frames, info.events,
                    1e6 * info.resolution);
    } catch (const HistoryError& e) {
        std::fprintf(stderr, "fragkit view: %s\n", e.what());
        set_exit_code(2);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fragkit view: %s\n", e.what());
        set_exit_code(1);
    }
}

// A progress bar on a terminal; a line every 10% otherwise (a log file, a test).
void film_progress(int done, int total, std::chrono::steady_clock::time_point t0) {
    static const bool tty = isatty(fileno(stderr));
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double left = done > 0 ? s / done * (total - done) : 0;
    if (tty) {
        constexpr int kBar = 30;
        const int filled = kBar * done / total;
        std::fprintf(stderr, "\rfragkit animate: [%.*s%*s] frame %d/%d, %.0f s left ", filled,
                     "##############################", kBar - filled, "", done, total, left);
        if (done == total) std::fputc('\n', stderr);
    } else if (done == total || (10 * done) / total != (10 * (done - 1)) / total) {
        std::fprintf(stderr, "fragkit animate: frame %d/%d, %.0f s, %.0f s left\n", done, total, s, left);
    }
}

void animate_command(const RenderArgs& a) {
    FilmOptions o;
    o.fps = a.fps;
    o.seconds = a.seconds;
    o.view = a.view;
    o.color = a.color;
    o.pace = a.pace;
    if (!parse_size(a.size, o.width, o.height) || o.width % 2 || o.height % 2) {
        std::fprintf(stderr, "fragkit animate: --size: expected WxH, even, 64..8192, got %s\n", a.size.c_str());
        set_exit_code(2);
        return;
    }
    const std::string ext = std::filesystem::path(a.out).extension().string();
    if (ext != ".mp4" && ext != ".gif") {
        std::fprintf(stderr, "fragkit animate: -o %s: the film is written as .mp4 (H.264) or .gif\n", a.out.c_str());
        set_exit_code(2);
        return;
    }
    try {
        const History h = read_history(a.history);
        const auto t0 = std::chrono::steady_clock::now();
        write_film(h, a.out, o, [t0](int done, int total) { film_progress(done, total, t0); });
        std::printf("wrote %s (%d frames at %g fps, %dx%d, %.1f s)\n", a.out.c_str(),
                    static_cast<int>(std::lround(o.fps * o.seconds)), o.fps, o.width, o.height,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    } catch (const HistoryError& e) {
        std::fprintf(stderr, "fragkit animate: %s\n", e.what());
        set_exit_code(2);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fragkit animate: %s\n", e.what());
        set_exit_code(1);
    }
}

}  // namespace

void add_render(CLI::App& app) {
    {
        auto a = std::make_shared<RenderArgs>();
        CLI::App* cmd = app.add_subcommand("render", "crack-pattern image of an instant (PNG, headless)");
        cmd->add_option("history", a->history,
                        "fracture history (run.h5), or with --traces/--map a crack-data file "
                        "saved by classify --save-data")->required();
        cmd->add_option("--at", a->at, "judge (the first instant after the peak with the pieces apart; else the end) | peak | end | start | snapshot N | a time in s")->capture_default_str();
        cmd->add_option("-o,--out", a->out, "PNG to write")->required();
        cmd->add_option("--view", a->view, "axial | oblique")
            ->check(CLI::IsMember({"axial", "oblique"}))->capture_default_str();
        cmd->add_option("--color", a->color, "fragment | damage")
            ->check(CLI::IsMember({"fragment", "damage"}))->capture_default_str();
        auto* tr = cmd->add_flag("--traces", a->traces,
                                 "the classifier's view: damage map in the loading plane, the "
                                 "traces it found, its label in the title");
        cmd->add_flag("--map", a->map, "the damage map and contacts alone, no traces or label")->excludes(tr);
        cmd->add_option("--size", a->size, "WxH pixels")->capture_default_str();
        cmd->callback([a] { render_command(*a); });
    }
    {
        auto a = std::make_shared<RenderArgs>();
        a->size = "1200x800";
        CLI::App* cmd = app.add_subcommand("plot", "load against displacement for one or many runs");
        cmd->add_option("histories", a->histories, "fracture histories")->required();
        cmd->add_option("-o,--out", a->out, "PNG to write")->required();
        cmd->add_option("--csv", a->csv, "also write the data behind the chart");
        cmd->add_option("--title", a->title, "chart title");
        cmd->add_option("--size", a->size, "WxH pixels")->capture_default_str();
        cmd->callback([a] { plot_command(*a); });
    }
    {
        auto a = std::make_shared<RenderArgs>();
        CLI::App* cmd = app.add_subcommand("export", "ParaView files (.vtp per snapshot, .pvd)");
        cmd->add_option("history", a->history, "fracture history (run.h5)")->required();
        cmd->add_option("-o,--out", a->out, "directory to write")->required();
        cmd->callback([a] { export_command(*a); });
    }
    {
        auto a = std::make_shared<RenderArgs>();
        CLI::App* cmd = app.add_subcommand(
            "view", "interactive 3D viewer in one HTML file (WebGL; opens from disk, no network)");
        cmd->add_option("history", a->history, "fracture history (run.h5)")->required();
        cmd->add_option("-o,--out", a->out, "HTML file to write")->required();
        cmd->callback([a] { view_command(*a); });
    }
    {
        auto a = std::make_shared<RenderArgs>();
        a->size = "1280x720";
        CLI::App* cmd = app.add_subcommand(
            "animate", "crack-growth film: the crack image beside the load curve, start to end (MP4 or GIF, ffmpeg)");
        cmd->add_option("history", a->history, "fracture history (run.h5)")->required();
        cmd->add_option("-o,--out", a->out, "film to write: .mp4 (H.264) or .gif")->required();
        cmd->add_option("--fps", a->fps, "frames per second")->check(CLI::Range(1.0, 120.0))->capture_default_str();
        cmd->add_option("--seconds", a->seconds, "the film's length; frames = fps x seconds")
            ->check(CLI::Range(0.1, 600.0))->capture_default_str();
        cmd->add_option("--view", a->view, "axial | oblique")
            ->check(CLI::IsMember({"axial", "oblique"}))->capture_default_str();
        cmd->add_option("--color", a->color, "fragment | damage")
            ->check(CLI::IsMember({"fragment", "damage"}))->capture_default_str();
        cmd->add_option("--pace", a->pace, "breaks: half the frames spread in time, half in bonds broken, so the "
                                           "failure is seen | time: evenly in time, the run's own pace")
            ->check(CLI::IsMember({"breaks", "time"}))->capture_default_str();
        cmd->add_option("--size", a->size, "WxH pixels, even (the crack image is HxH, the curve beside it)")
            ->capture_default_str();
        cmd->callback([a] { animate_command(*a); });
    }
}

}  // namespace fragkit::cli
