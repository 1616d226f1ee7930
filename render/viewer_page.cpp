#include "render/viewer_page.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numeric>
#include <stdexcept>
#include <string_view>

#include <nlohmann/json.hpp>

#include "analysis/fragments.h"
#include "render/viewer_assets.h"

namespace fragkit {
namespace {

std::string base64(const void* data, std::size_t n) {
    static constexpr char kAlphabet[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const auto* p = static_cast<const unsigned char*>(data);
    std::string out;
    out.reserve(4 * ((n + 2) / 3));
    for (std::size_t k = 0; k < n; k += 3) {
        const std::uint32_t v = (std::uint32_t{p[k]} << 16) | (k + 1 < n ? std::uint32_t{p[k + 1]} << 8 : 0) |
                                (k + 2 < n ? std::uint32_t{p[k + 2]} : 0);
        out += kAlphabet[(v >> 18) & 63];
        out += kAlphabet[(v >> 12) & 63];
        out += k + 1 < n ? kAlphabet[(v >> 6) & 63] : '=';
        out += k + 2 < n ? kAlphabet[v & 63] : '=';
    }
    return out;
}

// Typed arrays in the page are little-endian views of these bytes (x86 and ARM both are).
template <class T>
std::string blob(const std::vector<T>& v) {
    return base64(v.data(), v.size() * sizeof(T));
}

nlohmann::json vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

std::string viewer_page(const History& h, ViewerPageInfo* info) {
    const int n = h.balls(), m = h.bonds(), top = h.top_wall;
    const std::vector<const Snapshot*> frames = position_timeline(h);

    nlohmann::json d;
    d["format"] = 1;
    d["case"] = h.case_name;
    d["source"] = h.source;
    d["stop_reason"] = h.stop_reason;
    d["balls"] = n;
    d["bonds"] = m;
    d["main_fraction"] = FragmentParams{}.main_fraction;
    const GrainExtent g = grain_extent(h);
    d["grain"] = {{"centre", vec(g.centre)}, {"radius", g.radius}, {"z_lo", g.z_lo}, {"z_hi", g.z_hi}};
    nlohmann::json walls = nlohmann::json::array();
    for (const WallRecord& w : h.walls)
        walls.push_back({{"name", w.name}, {"kind", w.kind}, {"normal", vec(w.normal)}, {"radius", w.radius}});
    d["walls"] = walls;

    // Positions: 16 bits per coordinate over the box every frame's balls lie in.
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const Snapshot* s : frames) {
        lo = lo.cwiseMin(s->x.rowwise().minCoeff());
        hi = hi.cwiseMax(s->x.rowwise().maxCoeff());
    }
    const Vec3 scale = ((hi - lo) / 65535.0).cwiseMax(Vec3::Constant(1e-12));
    std::vector<std::uint16_t> q;
    q.reserve(frames.size() * 3 * n);
    std::vector<float> wall_points;
    nlohmann::json fr = nlohmann::json::array();
    for (const Snapshot* s : frames) {
        for (int i = 0; i < n; ++i)
            for (int c = 0; c < 3; ++c)
                q.push_back(static_cast<std::uint16_t>(std::lround((s->x(c, i) - lo[c]) / scale[c])));
        for (std::size_t w = 0; w < h.walls.size(); ++w) {
            const Vec3 p = s->wall_points.cols() > static_cast<long>(w) ? Vec3(s->wall_points.col(w)) : h.walls[w].point;
            for (int c = 0; c < 3; ++c) wall_points.push_back(static_cast<float>(p[c]));
        }
        fr.push_back({{"time", s->time}, {"label", s->label}});
    }
    d["frames"] = fr;
    d["quant"] = {{"lo", vec(lo)}, {"scale", vec(scale)}};

    std::vector<float> radius(n), mass(n);
    for (int i = 0; i < n; ++i) radius[i] = static_cast<float>(h.radius[i]), mass[i] = static_cast<float>(h.mass[i]);
    std::vector<std::uint32_t> bi(h.bond_i.begin(), h.bond_i.end()), bj(h.bond_j.begin(), h.bond_j.end());

    // Break events in time order: instance k of the page's bond discs is event k.
    std::vector<std::size_t> order(h.events.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return h.events[a].time < h.events[b].time; });
    std::vector<double> et;
    std::vector<std::uint32_t> eb;
    std::vector<std::uint8_t> em;
    for (std::size_t k : order) {
        et.push_back(h.events[k].time);
        eb.push_back(static_cast<std::uint32_t>(h.events[k].bond));
        em.push_back(static_cast<std::uint8_t>(h.events[k].mode));
    }
    std::vector<double> st;
    std::vector<float> travel, load;
    for (const SeriesRow& r : h.series) {
        if (top >= static_cast<int>(r.force.size())) break;
        st.push_back(r.time);
        travel.push_back(static_cast<float>(1e3 * r.travel[top]));
        load.push_back(static_cast<float>(1e-3 * r.force[top]));
    }
    if (const int p = h.peak_row(); p >= 0 && top < static_cast<int>(h.series[p].force.size()))
        d["peak"] = {{"time", h.series[p].time}, {"travel_mm", 1e3 * h.series[p].travel[top]},
                     {"load_kN", 1e-3 * h.series[p].force[top]}};
    d["blobs"] = {{"radius", blob(radius)}, {"mass", blob(mass)}, {"bond_i", blob(bi)}, {"bond_j", blob(bj)},
                  {"positions", blob(q)}, {"wall_points", blob(wall_points)},
                  {"event_time", blob(et)}, {"event_bond", blob(eb)}, {"event_mode", blob(em)},
                  {"series_time", blob(st)}, {"series_travel_mm", blob(travel)}, {"series_load_kN", blob(load)}};

    // In a <script> block the text "</" could end it early; JSON allows "<\/" for "</".
    const std::string json = d.dump();
    std::string data;
    data.reserve(json.size() + 16);
    for (std::size_t k = 0; k < json.size(); ++k) {
        data += json[k];
        if (json[k] == '<' && k + 1 < json.size() && json[k + 1] == '/') data += '\\';
    }
    std::string title = h.case_name;
    for (char& c : title)
        if (c == '<' || c == '>' || c == '&') c = '_';

    // The template's three markers, filled in one pass so that no filled-in text is searched.
    const std::string_view tpl = viewer_assets::kPage;
    std::string page;
    page.reserve(tpl.size() + data.size() + std::strlen(viewer_assets::kScript) + title.size());
    std::size_t from = 0;
    for (const auto& [key, value] : {std::pair<std::string_view, std::string_view>{"@TITLE@", title},
                                     {"@DATA@", data}, {"@SCRIPT@", viewer_assets::kScript}}) {
        const std::size_t at = tpl.find(key, from);
        if (at == std::string_view::npos) throw std::logic_error("viewer page template lacks " + std::string(key));
        page.append(tpl.substr(from, at - from)).append(value);
        from = at + key.size();
    }
    page.append(tpl.substr(from));
    if (info) {
        info->bytes = page.size();
        info->frames = static_cast<int>(frames.size());
        info->events = static_cast<int>(h.events.size());
        info->resolution = scale.maxCoeff();
    }
    return page;
}

ViewerPageInfo write_viewer_page(const History& h, const std::string& path) {
    ViewerPageInfo info;
    const std::string page = viewer_page(h, &info);
    std::ofstream f(path, std::ios::binary);
    if (!f.write(page.data(), static_cast<std::streamsize>(page.size())) || !f.flush())
        throw std::runtime_error(path + ": cannot write the viewer page");
    return info;
}

}  // namespace fragkit
