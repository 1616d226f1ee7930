#include "case.h"

#include <toml++/toml.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace fragkit {
namespace {

// A node's own file when it has one: with `base`, keys come from two files.
std::string where(const std::string& path, const toml::source_region& r) {
    const std::string& file = r.path ? *r.path : path;
    return file + ":" + std::to_string(r.begin.line) + ":" + std::to_string(r.begin.column);
}

// Overlay `over` onto `into`: tables merge key by key, anything else (walls included)
// replaces what the base had. Nodes are moved, not copied: toml++ drops a node's source
// location when it is copied, and error messages need the file, line and column.
void overlay(toml::table& into, toml::table& over) {
    for (auto&& [k, v] : over) {
        toml::node* mine = into.get(k.str());
        if (mine && mine->is_table() && v.is_table()) overlay(*mine->as_table(), *v.as_table());
        else into.insert_or_assign(k, std::move(v));
    }
}

toml::table parse_toml(const std::string& text, const std::string& path) {
    try {
        return toml::parse(text, path);
    } catch (const toml::parse_error& e) {
        throw InputError(where(path, e.source()) + ": syntax error: " +
                         std::string(e.description()));
    }
}

std::string read_text(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw InputError(path + ": cannot open the case file");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// The case's table with its `base` chain applied; `io_text` gains each base's text.
toml::table resolve_base(const std::string& text, const std::string& path, int depth,
                         std::string& io_text) {
    toml::table root = parse_toml(text, path);
    const toml::node* base = root.get("base");
    if (!base) return root;
    if (!base->is_string())
        throw InputError(where(path, base->source()) + ": key 'base': expected a file name");
    if (depth > 8)
        throw InputError(where(path, base->source()) + ": key 'base': bases nest too deep");
    namespace fs = std::filesystem;
    fs::path file(*base->value<std::string>());
    if (file.is_relative()) file = fs::path(path).parent_path() / file;
    const std::string base_path = file.lexically_normal().string();
    if (!fs::exists(base_path))
        throw InputError(where(path, base->source()) + ": key 'base': no such file " + base_path);
    const std::string base_text = read_text(base_path);
    io_text += "\n# ---- base case " + base_path + " ----\n" + base_text;
    toml::table merged = resolve_base(base_text, base_path, depth + 1, io_text);
    merged.erase("name");  // a case is named by its own file unless it says otherwise
    root.erase("base");
    overlay(merged, root);
    return merged;
}

std::string describe(const toml::node& n) {
    std::ostringstream s;
    n.visit([&s](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, toml::table>) s << "a table";
        else if constexpr (std::is_same_v<T, toml::array>) s << "an array";
        else if constexpr (std::is_same_v<T, toml::value<std::string>>) s << '"' << v.get() << '"';
        else s << v;
    });
    return s.str();
}

// Reads the keys of one table by name, each with a default and a check, and rejects any key
// it was not asked for (pbrt's "parameters read by name", with the unknown-key check added).
class Keys {
public:
    Keys(const toml::table& t, std::string path, std::string prefix)
        : t_(t), path_(std::move(path)), prefix_(std::move(prefix)) {}

    [[noreturn]] void fail(const toml::node* n, const std::string& key,
                           const std::string& msg) const {
        const toml::source_region r = n ? n->source() : t_.source();
        throw InputError(where(path_, r) + ": key '" + prefix_ + key + "': " + msg);
    }

    const toml::node* get(const std::string& key) {
        allowed_.insert(key);
        return t_.get(key);
    }

    /// A number in [lo, hi] (an integer is accepted where a number is asked for).
    double number(const std::string& key, double fallback, double lo, double hi,
                  bool lo_open = false, const char* unit = "") {
        const toml::node* n = get(key);
        if (!n) return fallback;
        if (!n->is_number())
            fail(n, key, std::string("expected a number") + unit + ", got " + describe(*n));
        const double v = n->value<double>().value();
        if (!std::isfinite(v) || v < lo || v > hi || (lo_open && v == lo)) {
            std::ostringstream s;
            s << "expected a number " << (lo_open ? "> " : ">= ") << lo;
            if (std::isfinite(hi)) s << " and <= " << hi;
            s << unit << ", got " << v;
            fail(n, key, s.str());
        }
        return v;
    }

    long integer(const std::string& key, long fallback, long lo, long hi) {
        const toml::node* n = get(key);
        if (!n) return fallback;
        if (!n->is_integer()) fail(n, key, "expected an integer, got " + describe(*n));
        const long v = n->value<long>().value();
        if (v < lo || v > hi)
            fail(n, key, "expected an integer in [" + std::to_string(lo) + ", " +
                             std::to_string(hi) + "], got " + std::to_string(v));
        return v;
    }

    std::string text(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& choices = {}) {
        const toml::node* n = get(key);
        if (!n) return fallback;
        if (!n->is_string()) fail(n, key, "expected a string, got " + describe(*n));
        std::string v = *n->value<std::string>();
        if (!choices.empty() && std::find(choices.begin(), choices.end(), v) == choices.end()) {
            std::string list;
            for (const auto& c : choices) list += (list.empty() ? "" : " | ") + c;
            fail(n, key, "expected one of " + list + ", got \"" + v + "\"");
        }
        return v;
    }

    std::vector<double> numbers(const std::string& key, double lo) {
        const toml::node* n = get(key);
        std::vector<double> out;
        if (!n) return out;
        const toml::array* a = n->as_array();
        if (!a) fail(n, key, "expected an array of numbers, got " + describe(*n));
        for (const toml::node& e : *a) {
            if (!e.is_number() || e.value<double>().value() < lo)
                fail(&e, key, "expected numbers >= " + std::to_string(lo) + ", got " + describe(e));
            out.push_back(e.value<double>().value());
        }
        return out;
    }

    const toml::table* table(const std::string& key) {
        const toml::node* n = get(key);
        if (!n) return nullptr;
        if (!n->is_table()) fail(n, key, "expected a table, got " + describe(*n));
        return n->as_table();
    }

    /// Reject every key not asked for.
    void finish() const {
        for (const auto& [k, v] : t_) {
            const std::string key(k.str());
            if (allowed_.count(key)) continue;
            std::string list;
            for (const auto& a : allowed_) list += (list.empty() ? "" : ", ") + a;
            throw InputError(where(path_, k.source()) + ": unknown key '" + prefix_ + key +
                             "'; expected one of: " + list);
        }
    }

    const std::string& path() const { return path_; }

    /// "FILE:LINE:COLUMN" of a key that was given, for checks made later (empty if absent).
    std::string location(const std::string& key) const {
        const toml::node* n = t_.get(key);
        return n ? where(path_, n->source()) : std::string();
    }

private:
    const toml::table& t_;
    std::string path_, prefix_;
    std::set<std::string> allowed_;
};

constexpr double kInf = std::numeric_limits<double>::infinity();

void read_grain(Keys& k, CaseSpec& c) {
    PackingParams& p = c.packing;
    const std::string shape = k.text("shape", "cylinder", {"cylinder", "box", "sphere"});
    p.shape = shape == "box" ? GrainShape::Box
              : shape == "sphere" ? GrainShape::Sphere : GrainShape::Cylinder;
    p.diameter = k.number("diameter", p.diameter, 0, 10, true, " [m]");
    p.height = k.number("height", p.height, 0, 10, true, " [m]");
    const double d = k.number("ball_diameter", 2 * p.ball_radius, 0, kInf, true, " [m]");
    if (d >= std::min(p.diameter, p.shape == GrainShape::Sphere ? p.diameter : p.height))
        k.fail(k.get("ball_diameter"), "ball_diameter",
               "the balls must be smaller than the grain (" + std::to_string(d) + " m >= grain)");
    p.ball_radius = d / 2;
    p.radius_spread = k.number("radius_spread", 0.0, 0, 0.9);
    p.density = k.number("density", p.density, 0, kInf, true, " [kg/m^3]");
    p.porosity = k.number("porosity", p.porosity, 0.2, 0.9);
    p.seed = static_cast<std::uint64_t>(k.integer("seed", 1, 0, std::numeric_limits<long>::max()));
    p.target_overlap = k.number("target_overlap", p.target_overlap, 0, d / 10, true, " [m]");
    c.packing_file = k.text("packing", "");
    if (!c.packing_file.empty()) {
        namespace fs = std::filesystem;
        const fs::path file(c.packing_file);
        // Relative to the file that set the key (a base case may have set it).
        const toml::source_region r = k.get("packing")->source();
        const std::string owner = r.path ? *r.path : k.path();
        if (file.is_relative())
            c.packing_file = (fs::path(owner).parent_path() / file).lexically_normal().string();
    }
    c.packing_axes = parse_axis(k.text("packing_axis", "z", {"z", "y", "x"}));
    c.rotation_deg = k.number("rotation_deg", 0.0, -360, 360, false, " [deg]");
    k.finish();
}

void read_material(Keys& k, CaseSpec& c) {
    Material& m = c.material;
    m.contact.effective_modulus = k.number("contact_modulus", 0.14e9, 0, kInf, true, " [Pa]");
    m.contact.stiffness_ratio = k.number("contact_stiffness_ratio", 1.0, 0, kInf, true);
    m.contact.friction = k.number("friction", 0.5, 0, 10);
    m.bond.effective_modulus = k.number("bond_modulus", 0.14e9, 0, kInf, true, " [Pa]");
    m.bond.stiffness_ratio = k.number("bond_stiffness_ratio", 1.0, 0, kInf, true);
    m.bond.tensile_strength = k.number("bond_tensile_strength", 1.3e6, 0, kInf, true, " [Pa]");
    m.bond.cohesion = k.number("bond_cohesion", 7e6, 0, kInf, true, " [Pa]");
    m.bond.friction_angle =
        k.number("bond_friction_angle_deg", 0.0, 0, 89.9, false, " [deg]") * kPi / 180;
    m.bond.radius_multiplier = k.number("bond_radius_multiplier", 1.0, 0, 10, true);
    m.bond.moment_factor = k.number("moment_factor", 1.0, 0, 1);
    c.installation_gap = k.number("installation_gap", 2e-6, 0, kInf, false, " [m]");
    c.damping = k.number("damping", 0.7, 0, 1, false);
    m.wall_contact = m.contact;
    m.wall_contact.effective_modulus =
        k.number("wall_modulus", m.contact.effective_modulus, 0, kInf, true, " [Pa]");
    k.finish();
}

LoadingWall read_wall(Keys& k, double grain_radius) {
    LoadingWall w;
    const std::string kind = k.text("kind", "", {"plate", "cylinder", "linear"});
    if (kind.empty()) k.fail(nullptr, "kind", "missing; expected plate | cylinder | linear");
    w.kind = kind == "cylinder" ? ContactKind::Cylinder
             : kind == "linear" ? ContactKind::Linear : ContactKind::Plate;
    if (!k.get("angle_deg")) k.fail(nullptr, "angle_deg", "missing; expected a number [deg]");
    w.angle_deg = k.number("angle_deg", 90, -360, 360, false, " [deg]");
    w.speed = k.number("speed", 0.01, 0, 100, true, " [m/s]");
    // mission.md: a cylinder contact has the grain's radius; a linear (knife-edge) contact a
    // radius small against the 1.5 mm balls, so that it touches about one ball across.
    const double fallback = w.kind == ContactKind::Cylinder ? grain_radius : 0.5e-3;
    w.radius = k.number("radius", fallback, 0, 10, true, " [m]");
    w.friction = k.number("friction", 0.0, 0, 10);
    k.finish();
    return w;
}

}  // namespace

std::string to_string(ContactKind k) {
    switch (k) {
        case ContactKind::Plate: return "plate";
        case ContactKind::Cylinder: return "cylinder";
        case ContactKind::Linear: return "linear";
    }
    return "?";
}

int CaseSpec::top_wall() const {
    int best = -1;
    double best_d = kInf;
    for (std::size_t w = 0; w < walls.size(); ++w) {
        double d = std::fmod(std::abs(walls[w].angle_deg - 90.0), 360.0);
        d = std::min(d, 360.0 - d);
        if (d < best_d) {
            best_d = d;
            best = static_cast<int>(w);
        }
    }
    return best;
}

CaseSpec parse_case(const std::string& text, const std::string& path) {
    CaseSpec c;
    c.path = path;
    c.text = text;
    toml::table root = resolve_base(text, path, 0, c.text);
    Keys top(root, path, "");
    c.name = top.text("name", std::filesystem::path(path).stem().string());
    if (const toml::table* t = top.table("grain")) {
        Keys k(*t, path, "grain.");
        read_grain(k, c);
    }
    if (const toml::table* t = top.table("material")) {
        Keys k(*t, path, "material.");
        read_material(k, c);
    } else {
        c.material.wall_contact = c.material.contact;
    }
    const toml::node* walls = top.get("walls");
    if (!walls) top.fail(nullptr, "walls", "missing; expected an array of [[walls]] tables");
    const toml::array* list = walls->as_array();
    if (!list || list->empty())
        top.fail(walls, "walls", "expected a non-empty array of [[walls]] tables");
    for (std::size_t w = 0; w < list->size(); ++w) {
        const toml::node& n = (*list)[w];
        const std::string prefix = "walls[" + std::to_string(w) + "].";
        if (!n.is_table()) top.fail(&n, "walls", "expected [[walls]] tables, got " + describe(n));
        Keys k(*n.as_table(), path, prefix);
        c.walls.push_back(read_wall(k, c.packing.diameter / 2));
    }
    if (const toml::table* t = top.table("run")) {
        Keys k(*t, path, "run.");
        RunControl& r = c.run;
        r.stop_load_fraction = k.number("stop_load_fraction", r.stop_load_fraction, 0, 1, true);
        r.min_peak_load = k.number("min_peak_load", r.min_peak_load, 0, kInf, false, " [N]");
        r.max_travel = k.number("max_travel", r.max_travel, 0, 1, true, " [m]");
        r.dt = k.number("dt", 0.0, 0, 1, false, " [s]");
        r.dt_location = k.location("dt");
        // Above 1 the estimate's margin is spent (the measured limit is 1.8-2x it, physics.md);
        // allowed up to 4 so that the instability detector can be shown to work.
        r.safety_factor = k.number("safety_factor", r.safety_factor, 0, 4, true);
        r.sample_every = k.integer("sample_every", r.sample_every, 1, 1000000);
        r.settle_steps = k.integer("settle_steps", r.settle_steps, 0, 100000000);
        k.finish();
    }
    if (const toml::table* t = top.table("output")) {
        Keys k(*t, path, "output.");
        c.output.snapshot_every_travel = k.number("snapshot_every_travel", 0.0, 0, 1, false, " [m]");
        c.output.snapshot_travels = k.numbers("snapshot_travels", 0.0);
        c.output.checkpoint_every = k.integer("checkpoint_every", c.output.checkpoint_every, 0, 1000000000);
        k.finish();
    }
    top.finish();
    return c;
}

CaseSpec read_case(const std::string& path) { return parse_case(read_text(path), path); }

}  // namespace fragkit
