#include "render/film.h"

#include <signal.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "analysis/fragments.h"

namespace fragkit {
namespace {

void put(Image& img, int x, int y, const std::array<int, 3>& c) {
    if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
    for (int k = 0; k < 3; ++k) img.rgb[3 * (static_cast<std::size_t>(y) * img.width + x) + k] = static_cast<std::uint8_t>(c[k]);
}

void fill_disc(Image& img, double cx, double cy, double r, const std::array<int, 3>& c) {
    for (int y = static_cast<int>(cy - r); y <= static_cast<int>(cy + r); ++y)
        for (int x = static_cast<int>(cx - r); x <= static_cast<int>(cx + r); ++x)
            if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) put(img, x, y, c);
}

// The instant's mark on the chart: a vertical line at its travel and a dot on the curve.
constexpr std::array<int, 3> kCursor{213, 68, 0};

void mark_instant(Image& chart, const ChartGeometry& g, double travel_mm, double load_kN) {
    const auto col = [&](double v) { return g.px_min + (v - g.x_min) / (g.x_max - g.x_min) * (g.px_max - g.px_min); };
    const auto row = [&](double v) {
        return chart.height - 1 - (g.py_min + (v - g.y_min) / (g.y_max - g.y_min) * (g.py_max - g.py_min));
    };
    const double x = col(travel_mm);
    for (int y = static_cast<int>(row(g.y_max)); y <= static_cast<int>(row(g.y_min)); ++y)
        for (int dx = -1; dx <= 1; ++dx) put(chart, static_cast<int>(std::lround(x)) + dx, y, kCursor);
    fill_disc(chart, x, row(load_kN), std::max(5.0, chart.height / 90.0), kCursor);
}

// Place `part` into `frame` with its top-left corner at (x0, 0).
void blit(Image& frame, const Image& part, int x0) {
    for (int y = 0; y < std::min(frame.height, part.height); ++y)
        std::copy_n(part.rgb.begin() + 3 * static_cast<std::ptrdiff_t>(y) * part.width,
                    3 * std::min(part.width, frame.width - x0),
                    frame.rgb.begin() + 3 * (static_cast<std::ptrdiff_t>(y) * frame.width + x0));
}

}  // namespace

std::vector<double> film_times(const History& h, int frames, const std::string& pace) {
    if (pace != "time" && pace != "breaks") throw std::invalid_argument("film pace must be time or breaks, got " + pace);
    const std::vector<const Snapshot*> f = position_timeline(h);
    const double t0 = f.front()->time;
    const double t1 = std::max(f.back()->time, h.series.empty() ? t0 : h.series.back().time);
    std::vector<double> t(std::max(frames, 1));
    if (t.size() == 1) return {t1};
    // The breaks after loading began, in time order.
    std::vector<double> breaks;
    for (const BondBreakEvent& e : h.events)
        if (e.time > t0 && e.time <= t1) breaks.push_back(e.time);
    std::sort(breaks.begin(), breaks.end());
    const double span = t1 - t0;
    const bool by_breaks = pace == "breaks" && !breaks.empty() && span > 0;
    // The film's clock u(t) in [0, 1]: the share of the time, or with "breaks" the mean of the
    // shares of the time and of the breaks. Frame k is the first t with u(t) >= k / (n - 1).
    const auto u = [&](double tt) {
        const double time_share = (tt - t0) / span;
        if (!by_breaks) return time_share;
        const double broken = static_cast<double>(std::upper_bound(breaks.begin(), breaks.end(), tt) - breaks.begin());
        return 0.5 * time_share + 0.5 * broken / static_cast<double>(breaks.size());
    };
    for (std::size_t k = 0; k < t.size(); ++k) {
        const double target = static_cast<double>(k) / static_cast<double>(t.size() - 1);
        if (!by_breaks) {
            t[k] = t0 + span * target;
            continue;
        }
        double lo = t0, hi = t1;  // u(lo) < target <= u(hi), by bisection to rounding
        if (u(lo) >= target) {
            t[k] = lo;
            continue;
        }
        for (int it = 0; it < 200 && hi - lo > 1e-12 * span; ++it) {
            const double mid = 0.5 * (lo + hi);
            (u(mid) >= target ? hi : lo) = mid;
        }
        t[k] = hi;
    }
    return t;
}

void render_film(const History& h, const FilmOptions& o, const std::function<void(int, int, const Image&)>& frame) {
    const int n = std::max(1, static_cast<int>(std::lround(o.fps * o.seconds)));
    const std::vector<double> times = film_times(h, n, o.pace);
    // The chart once; each frame copies it and marks its instant.
    const int side = o.height, chart_w = o.width - side;
    ChartOptions co;
    co.width = chart_w;
    co.height = o.height;
    co.title = "Load against displacement";
    ChartGeometry g;
    const bool have_curve = chart_w >= 64 && !h.series.empty() && !h.walls.empty();
    Image chart;
    if (have_curve) chart = render_chart({load_curve(h)}, co, &g);
    const double t_start = times.front();
    Image img;
    img.width = o.width;
    img.height = o.height;
    for (int k = 0; k < n; ++k) {
        Snapshot storage;
        const Instant at = interpolated_instant(h, times[k], storage);
        const FragmentReport fr = fragments(h, at, FragmentParams{0.05, false});
        CrackImageOptions ci;
        ci.view = o.view;
        ci.color = o.color;
        ci.width = have_curve ? side : o.width;
        ci.height = o.height;
        char title[200];
        std::snprintf(title, sizeof title, "%s   t = %.2f ms   travel %.3f mm   load %.2f kN", h.case_name.c_str(),
                      1e3 * (at.time - t_start), 1e3 * at.travel, 1e-3 * at.load);
        ci.title = title;
        const Image crack = render_crack(h, at, fr, ci);
        img.rgb.assign(3 * static_cast<std::size_t>(img.width) * img.height, 255);
        blit(img, crack, 0);
        if (have_curve) {
            Image c = chart;
            mark_instant(c, g, 1e3 * at.travel, 1e-3 * at.load);
            blit(img, c, side);
        }
        frame(k, n, img);
    }
}

void write_film(const History& h, const std::string& path, const FilmOptions& o,
                const std::function<void(int, int)>& progress) {
    namespace fs = std::filesystem;
    const std::string ext = fs::path(path).extension().string();
    if (ext != ".mp4" && ext != ".gif") throw std::invalid_argument(path + ": the film must be .mp4 or .gif");
    if (o.width % 2 || o.height % 2) throw std::invalid_argument("the film's width and height must be even");
    char size[32], rate[32];
    std::snprintf(size, sizeof size, "%dx%d", o.width, o.height);
    std::snprintf(rate, sizeof rate, "%.6g", o.fps);
    const std::string tmp = path + ".part" + ext;
    // Raw RGB frames on ffmpeg's standard input; the output is renamed into place when whole.
    std::string cmd = "ffmpeg -nostdin -hide_banner -loglevel error -y -f rawvideo -pix_fmt rgb24 -s ";
    cmd.append(size).append(" -r ").append(rate).append(" -i - ");
    if (ext == ".mp4")
        cmd += "-c:v libx264 -preset medium -crf 20 -pix_fmt yuv420p -movflags +faststart ";
    else
        cmd += "-vf \"split[a][b];[a]palettegen=stats_mode=diff[p];[b][p]paletteuse=dither=bayer\" ";
    cmd += '\'';  // the path in single quotes, each ' in it as '\''
    for (char c : tmp) {
        if (c == '\'') cmd.append("'\\''");
        else cmd += c;
    }
    cmd.append("' 2>&1");
    // An ffmpeg that dies early would kill this process with SIGPIPE at the next write: ignore it
    // while writing, so that the failure is reported below instead.
    struct sigaction ignore {}, saved{};
    ignore.sa_handler = SIG_IGN;
    sigaction(SIGPIPE, &ignore, &saved);
    struct RestoreSigpipe {
        const struct sigaction& s;
        ~RestoreSigpipe() { sigaction(SIGPIPE, &s, nullptr); }
    } restore{saved};
    FILE* pipe = popen(cmd.c_str(), "w");
    if (!pipe) throw std::runtime_error("cannot start ffmpeg (install Debian's ffmpeg): " + cmd);
    bool ok = true;
    try {
        render_film(h, o, [&](int k, int n, const Image& img) {
            if (ok && std::fwrite(img.rgb.data(), 1, img.rgb.size(), pipe) != img.rgb.size()) ok = false;
            if (progress) progress(k + 1, n);
        });
    } catch (...) {
        pclose(pipe);
        fs::remove(tmp);
        throw;
    }
    const int status = pclose(pipe);
    if (!ok || status != 0) {
        fs::remove(tmp);
        throw std::runtime_error(status == 127 * 256 ? "ffmpeg not found (install Debian's ffmpeg)"
                                                     : "ffmpeg failed writing " + path + ": " + cmd);
    }
    fs::rename(tmp, path);
}

}  // namespace fragkit
