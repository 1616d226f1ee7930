#include "crack_data_io.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace fragkit {
namespace {

constexpr double kUnit = 1e-5;  // [m]: midpoints to 0.01 mm, far below a ball's 3 mm

std::string packing_hash(const std::vector<long>& q) {
    std::uint64_t h = 1469598103934665603ull;  // FNV-1a
    for (long v : q)
        for (int k = 0; k < 8; ++k) {
            h ^= static_cast<std::uint64_t>(v >> (8 * k)) & 0xff;
            h *= 1099511628211ull;
        }
    char b[24];
    std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
    return b;
}

// Line reader that names the file and line in its errors.
struct Lines {
    std::ifstream in;
    std::string path, line;
    int number = 0;
    explicit Lines(const std::string& p) : in(p), path(p) {
        if (!in) throw CrackDataError(p + ": cannot open");
    }
    std::istringstream next(const char* what) {
        if (!std::getline(in, line)) fail(std::string("ended before ") + what);
        ++number;
        return std::istringstream(line);
    }
    [[noreturn]] void fail(const std::string& why) const {
        throw CrackDataError(path + ":" + std::to_string(number) + ": " + why);
    }
    std::istringstream keyed(const char* key) {
        std::istringstream s = next(key);
        std::string k;
        s >> k;
        if (k != key) fail(std::string("expected '") + key + "', got '" + line + "'");
        return s;
    }
};

}  // namespace

std::string write_crack_data(const CrackData& d, const std::string& dir, const std::string& name) {
    namespace fs = std::filesystem;
    std::vector<long> q(2 * d.bonds());
    for (int b = 0; b < d.bonds(); ++b) {
        q[2 * b] = std::lround((d.bond_x[b] - d.centre_x) / kUnit);
        q[2 * b + 1] = std::lround((d.bond_y[b] - d.centre_y) / kUnit);
    }
    const std::string hash = packing_hash(q);
    fs::create_directories(fs::path(dir) / "packings");
    const fs::path packing = fs::path(dir) / "packings" / (hash + ".txt");
    if (!fs::exists(packing)) {
        std::ofstream p(packing);
        p << "fragkit-crack-packing 1\nbonds " << d.bonds() << "\n";
        for (int b = 0; b < d.bonds(); ++b) p << q[2 * b] << ' ' << q[2 * b + 1] << '\n';
        if (!p) throw CrackDataError(packing.string() + ": write failed");
    }
    const fs::path file = fs::path(dir) / (name + ".txt");
    std::ofstream o(file);
    char buf[160];
    o << "fragkit-crack-data 1\ncase " << d.case_name << "\ninstant " << d.instant << "\npacking " << hash << "\n";
    std::snprintf(buf, sizeof buf, "grain %.9g %.9g %.9g %.9g\n", d.centre_x, d.centre_y, d.radius, d.ball_diameter);
    o << buf << "contacts";
    for (double a : d.contact_angles_deg) o << ' ' << a;
    o << "\nmain_fractions";
    for (double f : d.main_fractions) o << ' ' << f;
    int broken = 0;
    for (std::uint8_t b : d.broken) broken += b;
    o << "\nbroken " << broken << "\n";
    for (int b = 0; b < d.bonds(); ++b) {
        if (!d.broken[b]) continue;
        const double a = d.normal_deg[b];
        o << b << ' ' << int(d.mode[b]) << ' ' << (std::isfinite(a) ? std::lround(a) : -1) << ' '
          << d.fragment_i[b] << ' ' << d.fragment_j[b] << '\n';
    }
    if (!o) throw CrackDataError(file.string() + ": write failed");
    return file.string();
}

CrackData read_crack_data(const std::string& path) {
    namespace fs = std::filesystem;
    CrackData d;
    Lines r(path);
    if (r.next("the header").str() != "fragkit-crack-data 1") r.fail("not a fragkit crack-data file (format 1)");
    auto rest = [&](const char* key) {
        std::istringstream s = r.keyed(key);
        std::string v;
        std::getline(s >> std::ws, v);
        return v;
    };
    d.case_name = rest("case");
    d.instant = rest("instant");
    const std::string hash = rest("packing");
    {
        std::istringstream s = r.keyed("grain");
        if (!(s >> d.centre_x >> d.centre_y >> d.radius >> d.ball_diameter) || d.radius <= 0 || d.ball_diameter <= 0)
            r.fail("expected grain CX CY RADIUS BALL_DIAMETER, positive sizes");
    }
    auto numbers = [&](const char* key, std::vector<double>& out) {
        std::istringstream s = r.keyed(key);
        for (double v; s >> v;) out.push_back(v);
    };
    numbers("contacts", d.contact_angles_deg);
    numbers("main_fractions", d.main_fractions);
    int broken = 0;
    if (!(r.keyed("broken") >> broken) || broken < 0) r.fail("expected broken K");

    // The packing's bond midpoints.
    const std::string ppath = (fs::path(path).parent_path() / "packings" / (hash + ".txt")).string();
    Lines p(ppath);
    if (p.next("the header").str() != "fragkit-crack-packing 1") p.fail("not a fragkit crack-packing file (format 1)");
    int n = 0;
    if (!(p.keyed("bonds") >> n) || n <= 0) p.fail("expected bonds N");
    d.bond_x.resize(n), d.bond_y.resize(n);
    for (int b = 0; b < n; ++b) {
        long x, y;
        if (!(p.next("all the bonds") >> x >> y)) p.fail("expected x y");
        d.bond_x[b] = d.centre_x + x * kUnit;
        d.bond_y[b] = d.centre_y + y * kUnit;
    }
    d.broken.assign(n, 0);
    d.mode.assign(n, 0);
    d.fragment_i.assign(n, -1);
    d.fragment_j.assign(n, -1);
    d.normal_deg.assign(n, std::numeric_limits<double>::quiet_NaN());
    const int nmain = static_cast<int>(d.main_fractions.size());
    for (int k = 0; k < broken; ++k) {
        int b, mode, angle, fi, fj;
        if (!(r.next("all the broken bonds") >> b >> mode >> angle >> fi >> fj)) r.fail("expected bond mode normal_deg fragment_i fragment_j");
        if (b < 0 || b >= n) r.fail("bond " + std::to_string(b) + " outside the packing's " + std::to_string(n));
        if (mode < 1 || mode > 3) r.fail("mode " + std::to_string(mode) + ": expected 1 (tensile), 2 (shear) or 3 (not recorded)");
        if (fi < -1 || fi >= nmain || fj < -1 || fj >= nmain) r.fail("fragment index outside -1.." + std::to_string(nmain - 1));
        d.broken[b] = 1;
        d.mode[b] = static_cast<std::uint8_t>(mode);
        if (angle >= 0) d.normal_deg[b] = angle;
        d.fragment_i[b] = fi;
        d.fragment_j[b] = fj;
    }
    return d;
}

bool is_crack_data_file(const std::string& path) {
    std::ifstream in(path);
    std::string first;
    return in && std::getline(in, first) && first.rfind("fragkit-crack-data ", 0) == 0;
}

}  // namespace fragkit
