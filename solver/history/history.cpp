// HDF5 reading and writing of the fracture history (C API; schema in docs/history-format.md).
#include "history.h"

#include <hdf5.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

namespace fragkit {
namespace {

// Owns one HDF5 identifier and closes it with the right function.
class Handle {
public:
    Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    ~Handle() {
        if (id_ >= 0) close_(id_);
    }
    operator hid_t() const { return id_; }
    bool ok() const { return id_ >= 0; }

private:
    hid_t id_;
    herr_t (*close_)(hid_t);
};

// FNV-1a, 64 bits: each dataset's bytes, stored beside it so that a flipped bit in the data
// (which HDF5 itself does not checksum) is reported instead of read as a wrong number.
std::uint64_t fnv1a(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    std::uint64_t h = 1469598103934665603ull;
    for (std::size_t k = 0; k < n; ++k) {
        h ^= p[k];
        h *= 1099511628211ull;
    }
    return h;
}

constexpr const char* kChecksum = "fnv1a64";

// ---- the per-row datasets ------------------------------------------------------------------
//
// The time series and the break events are records, one per row; each of their datasets is
// one Column below, named once for writing and reading: its name, its HDF5 type, the shape of
// one row's values, and how they are taken from and put into a record. A new dataset is one
// more line in the table (and a line in docs/history-format.md).

enum class Stored { I64, I32, U8, F64 };  // every value passes through a double: exact for all

hid_t native(Stored t) {
    switch (t) {
        case Stored::I64: return H5T_NATIVE_LLONG;
        case Stored::I32: return H5T_NATIVE_INT;
        case Stored::U8: return H5T_NATIVE_UCHAR;
        case Stored::F64: break;
    }
    return H5T_NATIVE_DOUBLE;
}

// The counts a row's shape depends on.
struct Extents {
    hsize_t walls = 0, measures = 0;
};

template <class Rec>
struct Column {
    const char* name;
    Stored type;
    std::vector<hsize_t> (*shape)(const Extents&);  ///< one row's dimensions ({} for a scalar)
    void (*get)(const Rec&, double* out);           ///< a row's values, in row-major order
    void (*set)(Rec&, const double* in, const Extents&);
    /// Whether a file has it: every format from 1, or only later ones (optional columns).
    bool (*present)(long long version, const Extents&) = [](long long, const Extents&) { return true; };
};

std::vector<hsize_t> scalar(const Extents&) { return {}; }
std::vector<hsize_t> vec3(const Extents&) { return {3}; }
std::vector<hsize_t> per_wall(const Extents& e) { return {e.walls}; }
std::vector<hsize_t> per_wall3(const Extents& e) { return {e.walls, 3}; }
bool from_v3(long long v, const Extents&) { return v >= 3; }  // rigid motion

const std::vector<Column<SeriesRow>>& series_columns() {
    using R = SeriesRow;
    static const std::vector<Column<R>> c = {
        {"step", Stored::I64, scalar, [](const R& r, double* o) { *o = static_cast<double>(r.step); },
         [](R& r, const double* i, const Extents&) { r.step = static_cast<long>(*i); }},
        {"time", Stored::F64, scalar, [](const R& r, double* o) { *o = r.time; },
         [](R& r, const double* i, const Extents&) { r.time = *i; }},
        {"kinetic_energy", Stored::F64, scalar, [](const R& r, double* o) { *o = r.kinetic_energy; },
         [](R& r, const double* i, const Extents&) { r.kinetic_energy = *i; }},
        {"unbalanced_ratio", Stored::F64, scalar, [](const R& r, double* o) { *o = r.unbalanced_ratio; },
         [](R& r, const double* i, const Extents&) { r.unbalanced_ratio = *i; }},
        {"broken_tensile", Stored::I32, scalar, [](const R& r, double* o) { *o = r.broken_tensile; },
         [](R& r, const double* i, const Extents&) { r.broken_tensile = static_cast<int>(*i); }},
        {"broken_shear", Stored::I32, scalar, [](const R& r, double* o) { *o = r.broken_shear; },
         [](R& r, const double* i, const Extents&) { r.broken_shear = static_cast<int>(*i); }},
        {"wall_travel", Stored::F64, per_wall,
         [](const R& r, double* o) { std::copy(r.travel.begin(), r.travel.end(), o); },
         [](R& r, const double* i, const Extents& e) { r.travel.assign(i, i + e.walls); }},
        {"wall_force", Stored::F64, per_wall,
         [](const R& r, double* o) { std::copy(r.force.begin(), r.force.end(), o); },
         [](R& r, const double* i, const Extents& e) { r.force.assign(i, i + e.walls); }},
        {"wall_force_vector", Stored::F64, per_wall3,
         [](const R& r, double* o) {
             for (const Vec3& f : r.force_vector) o = std::copy(f.data(), f.data() + 3, o);
         },
         [](R& r, const double* i, const Extents& e) {
             for (hsize_t w = 0; w < e.walls; ++w) r.force_vector.emplace_back(i[3 * w], i[3 * w + 1], i[3 * w + 2]);
         }},
        {"grain_drift", Stored::F64, [](const Extents&) { return std::vector<hsize_t>{2}; },
         [](const R& r, double* o) { o[0] = r.drift_x, o[1] = r.drift_y; },
         [](R& r, const double* i, const Extents&) { r.drift_x = i[0], r.drift_y = i[1]; }, from_v3},
        {"grain_rotation", Stored::F64, scalar, [](const R& r, double* o) { *o = r.rotation; },
         [](R& r, const double* i, const Extents&) { r.rotation = *i; }, from_v3},
        {"measure_stress", Stored::F64, [](const Extents& e) { return std::vector<hsize_t>{e.measures, 6}; },
         [](const R& r, double* o) {
             for (const auto& s : r.stress) o = std::copy(s.begin(), s.end(), o);
         },
         [](R& r, const double* i, const Extents& e) {
             for (hsize_t m = 0; m < e.measures; ++m) {
                 std::array<double, 6> s;
                 std::copy(i + 6 * m, i + 6 * m + 6, s.begin());
                 r.stress.push_back(s);
             }
         },
         [](long long, const Extents& e) { return e.measures > 0; }},  // runs with [[measure]]
    };
    return c;
}

const std::vector<Column<BondBreakEvent>>& event_columns() {
    using E = BondBreakEvent;
    static const std::vector<Column<E>> c = {
        {"step", Stored::I64, scalar, [](const E& e, double* o) { *o = static_cast<double>(e.step); },
         [](E& e, const double* i, const Extents&) { e.step = static_cast<long>(*i); }},
        {"time", Stored::F64, scalar, [](const E& e, double* o) { *o = e.time; },
         [](E& e, const double* i, const Extents&) { e.time = *i; }},
        {"bond", Stored::I32, scalar, [](const E& e, double* o) { *o = e.bond; },
         [](E& e, const double* i, const Extents&) { e.bond = static_cast<int>(*i); }},
        {"ball_i", Stored::I32, scalar, [](const E& e, double* o) { *o = e.ball_i; },
         [](E& e, const double* i, const Extents&) { e.ball_i = static_cast<int>(*i); }},
        {"ball_j", Stored::I32, scalar, [](const E& e, double* o) { *o = e.ball_j; },
         [](E& e, const double* i, const Extents&) { e.ball_j = static_cast<int>(*i); }},
        {"mode", Stored::U8, scalar, [](const E& e, double* o) { *o = static_cast<double>(e.mode); },
         [](E& e, const double* i, const Extents&) { e.mode = static_cast<BondState>(static_cast<int>(*i)); }},
        {"sigma", Stored::F64, scalar, [](const E& e, double* o) { *o = e.sigma; },
         [](E& e, const double* i, const Extents&) { e.sigma = *i; }},
        {"tau", Stored::F64, scalar, [](const E& e, double* o) { *o = e.tau; },
         [](E& e, const double* i, const Extents&) { e.tau = *i; }},
        {"point", Stored::F64, vec3, [](const E& e, double* o) { std::copy(e.point.data(), e.point.data() + 3, o); },
         [](E& e, const double* i, const Extents&) { e.point = Vec3(i[0], i[1], i[2]); }},
        {"normal", Stored::F64, vec3, [](const E& e, double* o) { std::copy(e.normal.data(), e.normal.data() + 3, o); },
         [](E& e, const double* i, const Extents&) { e.normal = Vec3(i[0], i[1], i[2]); }},
    };
    return c;
}

hsize_t count_of(const std::vector<hsize_t>& dims) {
    hsize_t n = 1;
    for (hsize_t d : dims) n *= d;
    return n;
}

template <class T>
std::vector<T> narrowed(const std::vector<double>& v) {
    return std::vector<T>(v.begin(), v.end());
}

// ---- writing -------------------------------------------------------------------------------

struct Writer {
    std::string path;

    [[noreturn]] void fail(const std::string& what) const {
        throw HistoryError(path + ": cannot write the history: " + what);
    }

    void dataset(hid_t loc, const char* name, hid_t type, std::vector<hsize_t> dims,
                 const void* data) const {
        Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                     H5Sclose);
        Handle set(H5Dcreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                   H5Dclose);
        if (!set.ok()) fail(std::string("dataset ") + name);
        hsize_t count = 1;
        for (hsize_t d : dims) count *= d;
        if (count > 0 && H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
            fail(std::string("dataset ") + name);
        const unsigned long long sum = fnv1a(data, count * H5Tget_size(type));
        Handle one(H5Screate(H5S_SCALAR), H5Sclose);
        Handle a(H5Acreate2(set, kChecksum, H5T_NATIVE_ULLONG, one, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
        if (!a.ok() || H5Awrite(a, H5T_NATIVE_ULLONG, &sum) < 0) fail(std::string("checksum of ") + name);
    }
    template <class T>
    void column(hid_t loc, const char* name, hid_t type, const std::vector<T>& v) const {
        dataset(loc, name, type, {v.size()}, v.data());
    }
    void matrix3(hid_t loc, const char* name, const Eigen::Matrix3Xd& m) const {
        // Column-major 3 x N is row-major N x 3: the layout h5py users expect.
        dataset(loc, name, H5T_NATIVE_DOUBLE, {static_cast<hsize_t>(m.cols()), 3}, m.data());
    }
    // Every column of the records as one dataset each, rows first.
    template <class Rec>
    void records(hid_t loc, const std::vector<Column<Rec>>& columns, const std::vector<Rec>& rows,
                 const Extents& e) const {
        for (const Column<Rec>& c : columns) {
            if (!c.present(kHistoryFormatVersion, e)) continue;
            std::vector<hsize_t> dims = c.shape(e);
            const hsize_t per_row = count_of(dims);
            std::vector<double> v(rows.size() * per_row);
            for (std::size_t k = 0; k < rows.size(); ++k) c.get(rows[k], v.data() + k * per_row);
            dims.insert(dims.begin(), rows.size());
            switch (c.type) {
                case Stored::I64: dataset(loc, c.name, native(c.type), dims, narrowed<long long>(v).data()); break;
                case Stored::I32: dataset(loc, c.name, native(c.type), dims, narrowed<int>(v).data()); break;
                case Stored::U8: dataset(loc, c.name, native(c.type), dims, narrowed<unsigned char>(v).data()); break;
                case Stored::F64: dataset(loc, c.name, native(c.type), dims, v.data()); break;
            }
        }
    }
    void attr(hid_t loc, const char* name, double v) const {
        Handle space(H5Screate(H5S_SCALAR), H5Sclose);
        Handle a(H5Acreate2(loc, name, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT),
                 H5Aclose);
        if (!a.ok() || H5Awrite(a, H5T_NATIVE_DOUBLE, &v) < 0) fail(name);
    }
    void attr_int(hid_t loc, const char* name, long long v) const {
        Handle space(H5Screate(H5S_SCALAR), H5Sclose);
        Handle a(H5Acreate2(loc, name, H5T_NATIVE_LLONG, space, H5P_DEFAULT, H5P_DEFAULT),
                 H5Aclose);
        if (!a.ok() || H5Awrite(a, H5T_NATIVE_LLONG, &v) < 0) fail(name);
    }
    void attr_vec(hid_t loc, const char* name, const Vec3& v) const {
        const hsize_t three = 3;
        Handle space(H5Screate_simple(1, &three, nullptr), H5Sclose);
        Handle a(H5Acreate2(loc, name, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT),
                 H5Aclose);
        if (!a.ok() || H5Awrite(a, H5T_NATIVE_DOUBLE, v.data()) < 0) fail(name);
    }
    void attr_str(hid_t loc, const char* name, const std::string& s) const {
        Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
        H5Tset_size(type, std::max<std::size_t>(s.size(), 1));
        H5Tset_strpad(type, H5T_STR_NULLPAD);
        Handle space(H5Screate(H5S_SCALAR), H5Sclose);
        Handle a(H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
        const std::string padded = s.empty() ? std::string(1, '\0') : s;
        if (!a.ok() || H5Awrite(a, type, padded.data()) < 0) fail(name);
    }
    hid_t group(hid_t loc, const char* name) const {
        const hid_t g = H5Gcreate2(loc, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        if (g < 0) fail(std::string("group ") + name);
        return g;
    }
};

void write_material(const Writer& w, hid_t g, const History& h) {
    const Material& m = h.material;
    w.attr(g, "contact_modulus", m.contact.effective_modulus);
    w.attr(g, "contact_stiffness_ratio", m.contact.stiffness_ratio);
    w.attr(g, "friction", m.contact.friction);
    w.attr(g, "wall_modulus", m.wall_contact.effective_modulus);
    w.attr(g, "bond_modulus", m.bond.effective_modulus);
    w.attr(g, "bond_stiffness_ratio", m.bond.stiffness_ratio);
    w.attr(g, "bond_tensile_strength", m.bond.tensile_strength);
    w.attr(g, "bond_cohesion", m.bond.cohesion);
    w.attr(g, "bond_friction_angle", m.bond.friction_angle);
    w.attr(g, "bond_radius_multiplier", m.bond.radius_multiplier);
    w.attr(g, "moment_factor", m.bond.moment_factor);
    w.attr(g, "installation_gap", h.installation_gap);
    w.attr(g, "damping", h.damping);
}

void write_snapshot(const Writer& w, hid_t g, const char* name, const Snapshot& s) {
    Handle sg(w.group(g, name), H5Gclose);
    w.attr_str(sg, "label", s.label);
    w.attr_int(sg, "step", s.step);
    w.attr(sg, "time", s.time);
    w.attr(sg, "load", s.load);
    w.attr(sg, "travel", s.travel);
    w.matrix3(sg, "x", s.x);
    w.column(sg, "intact", H5T_NATIVE_UCHAR, s.intact);
    w.matrix3(sg, "wall_points", s.wall_points);
    w.column(sg, "contact_wall", H5T_NATIVE_INT, s.contact_wall);
    w.column(sg, "contact_ball", H5T_NATIVE_INT, s.contact_ball);
    w.matrix3(sg, "contact_point", s.contact_point);
    w.matrix3(sg, "contact_force", s.contact_force);
}

// The history into a new file at `path`: h's snapshots, then `provisional` when given. The
// first `carried` snapshots are copied, group and checksums as they are, from the complete
// history at `carry_from` (where the same index holds the same snapshot: a history's snapshots
// only grow at the end, and a provisional one is always last).
void write_file(const History& h, const Snapshot* provisional, const std::string& path,
                const std::string& carry_from, std::size_t carried) {
    Writer w{path};
    // Format 1.8 and later: superblock version 2 and version 2 object headers, whose metadata
    // HDF5 checksums and verifies on reading, so a corrupted header is an error instead of
    // being parsed (HDF5 1.10.8 overflows buffers on some corrupted version 0/1 headers:
    // found by tests/fuzz/fuzz_history).
    Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    if (!fapl.ok() || H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_LATEST) < 0)
        w.fail("cannot set the HDF5 format version");
    Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), H5Fclose);
    if (!file.ok()) w.fail("cannot create the file");
    w.attr_str(file, "format", "fragkit-history");
    w.attr_int(file, "format_version", kHistoryFormatVersion);
    w.attr_str(file, "fragkit_version", h.fragkit_version);
    w.attr_str(file, "case_name", h.case_name);
    w.attr_str(file, "units", "SI: m, kg, s, N, Pa");
    w.attr_int(file, "seed", static_cast<long long>(h.seed));
    w.attr_int(file, "top_wall", h.top_wall);
    w.attr_str(file, "case_text", h.case_text);
    w.attr_str(file, "source", h.source);
    if (!h.sum_order.empty()) w.attr_str(file, "sum_order", h.sum_order);
    if (!h.stop_reason.empty()) w.attr_str(file, "stop_reason", h.stop_reason);
    {
        Handle g(w.group(file, "material"), H5Gclose);
        write_material(w, g, h);
    }
    {
        Handle g(w.group(file, "balls"), H5Gclose);
        w.column(g, "radius", H5T_NATIVE_DOUBLE,
                 std::vector<double>(h.radius.data(), h.radius.data() + h.radius.size()));
        w.column(g, "mass", H5T_NATIVE_DOUBLE,
                 std::vector<double>(h.mass.data(), h.mass.data() + h.mass.size()));
        w.matrix3(g, "x0", h.x0);
    }
    {
        Handle g(w.group(file, "bonds"), H5Gclose);
        std::vector<int> pairs;
        for (int b = 0; b < h.bonds(); ++b) {
            pairs.push_back(h.bond_i[b]);
            pairs.push_back(h.bond_j[b]);
        }
        w.dataset(g, "pairs", H5T_NATIVE_INT, {static_cast<hsize_t>(h.bonds()), 2}, pairs.data());
    }
    {
        Handle g(w.group(file, "walls"), H5Gclose);
        w.attr_int(g, "count", static_cast<long long>(h.walls.size()));
        for (std::size_t k = 0; k < h.walls.size(); ++k) {
            const WallRecord& r = h.walls[k];
            Handle wg(w.group(g, std::to_string(k).c_str()), H5Gclose);
            w.attr_str(wg, "name", r.name);
            w.attr_str(wg, "kind", r.kind);
            w.attr(wg, "angle_deg", r.angle_deg);
            w.attr_vec(wg, "normal", r.normal);
            w.attr_vec(wg, "point", r.point);
            w.attr(wg, "radius", r.radius);
            w.attr_vec(wg, "velocity", r.velocity);
            w.attr(wg, "friction", r.friction);
            w.attr(wg, "width", r.width);
        }
    }
    if (!h.measures.empty()) {
        Handle g(w.group(file, "measures"), H5Gclose);
        w.attr_int(g, "count", static_cast<long long>(h.measures.size()));
        for (std::size_t k = 0; k < h.measures.size(); ++k) {
            Handle mg(w.group(g, std::to_string(k).c_str()), H5Gclose);
            w.attr_str(mg, "name", h.measures[k].name);
            w.attr_vec(mg, "centre", h.measures[k].centre);
            w.attr(mg, "radius", h.measures[k].radius);
        }
    }
    const Extents extents{h.walls.size(), h.measures.size()};
    {
        Handle g(w.group(file, "series"), H5Gclose);
        w.records(g, series_columns(), h.series, extents);
    }
    {
        Handle g(w.group(file, "events"), H5Gclose);
        w.records(g, event_columns(), h.events, extents);
    }
    {
        Handle g(w.group(file, "snapshots"), H5Gclose);
        const std::size_t count = h.snapshots.size() + (provisional ? 1 : 0);
        w.attr_int(g, "count", static_cast<long long>(count));
        Handle from(carried > 0 ? H5Fopen(carry_from.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT) : H5I_INVALID_HID,
                    H5Fclose);
        if (carried > 0 && !from.ok())
            w.fail("cannot open the last flushed history " + carry_from + " to carry its snapshots over");
        for (std::size_t k = 0; k < count; ++k) {
            char name[32];
            std::snprintf(name, sizeof name, "%04zu", k);
            if (k < carried) {
                const std::string src = std::string("/snapshots/") + name;
                if (H5Ocopy(from, src.c_str(), g, name, H5P_DEFAULT, H5P_DEFAULT) < 0)
                    w.fail("cannot copy snapshot " + std::string(name) + " from " + carry_from);
            } else {
                write_snapshot(w, g, name, k < h.snapshots.size() ? h.snapshots[k] : *provisional);
            }
        }
    }
    if (H5Fflush(file, H5F_SCOPE_GLOBAL) < 0) w.fail("flush failed");
}

// ---- reading -------------------------------------------------------------------------------

struct Reader {
    std::string path;
    std::uintmax_t file_size = 0;

    [[noreturn]] void fail(const std::string& what) const { throw HistoryError(path + ": " + what); }

    std::vector<hsize_t> dims(hid_t loc, const char* name, hid_t* out_set = nullptr) const {
        if (H5Lexists(loc, name, H5P_DEFAULT) <= 0)
            fail(std::string("missing dataset '") + name + "' (not a complete fragkit history)");
        const hid_t set = H5Dopen2(loc, name, H5P_DEFAULT);
        if (set < 0) fail(std::string("cannot open dataset '") + name + "'");
        Handle space(H5Dget_space(set), H5Sclose);
        std::vector<hsize_t> d(std::max(H5Sget_simple_extent_ndims(space), 0));
        H5Sget_simple_extent_dims(space, d.data(), nullptr);
        if (out_set) *out_set = set;
        else H5Dclose(set);
        return d;
    }

    template <class T>
    std::vector<T> read(hid_t loc, const char* name, hid_t type, std::vector<hsize_t> expect) const {
        hid_t raw = -1;
        const std::vector<hsize_t> d = dims(loc, name, &raw);
        Handle set(raw, H5Dclose);
        if (d.size() != expect.size())
            fail(std::string("dataset '") + name + "' has " + std::to_string(d.size()) +
                 " dimensions, expected " + std::to_string(expect.size()));
        hsize_t count = 1;
        for (std::size_t k = 0; k < d.size(); ++k) {
            if (expect[k] != 0 && d[k] != expect[k])
                fail(std::string("dataset '") + name + "' has shape mismatch in dimension " +
                     std::to_string(k) + ": " + std::to_string(d[k]) + " instead of " +
                     std::to_string(expect[k]));
            count *= d[k];
        }
        // Uncompressed data cannot be larger than its file: a bigger shape is corruption
        // (and would otherwise be an allocation of any size).
        if (count > file_size / sizeof(T) + 1)
            fail(std::string("dataset '") + name + "' claims more data than the file holds (corrupted)");
        std::vector<T> out(count);
        if (count > 0 && H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
            fail(std::string("dataset '") + name + "' is corrupted (read failed)");
        if (!has_attr(set, kChecksum)) fail(std::string("dataset '") + name + "' has no checksum");
        Handle a(H5Aopen(set, kChecksum, H5P_DEFAULT), H5Aclose);
        unsigned long long stored = 0;
        if (!a.ok() || H5Aread(a, H5T_NATIVE_ULLONG, &stored) < 0)
            fail(std::string("dataset '") + name + "': unreadable checksum");
        if (stored != fnv1a(out.data(), out.size() * sizeof(T)))
            fail(std::string("dataset '") + name + "' is corrupted (its checksum does not match its data)");
        return out;
    }

    // The records of a group, column by column: `rows` of them, as long as its first column.
    template <class Rec>
    std::vector<Rec> records(hid_t loc, const std::vector<Column<Rec>>& columns, long long version,
                             const Extents& e) const {
        const hsize_t rows = length(loc, columns.front().name);
        std::vector<Rec> out(rows);
        for (const Column<Rec>& c : columns) {
            if (!c.present(version, e)) continue;
            std::vector<hsize_t> dims = c.shape(e);
            const hsize_t per_row = count_of(dims);
            dims.insert(dims.begin(), rows);
            std::vector<double> v;
            switch (c.type) {
                case Stored::I64: { const auto t = read<long long>(loc, c.name, native(c.type), dims); v.assign(t.begin(), t.end()); break; }
                case Stored::I32: { const auto t = read<int>(loc, c.name, native(c.type), dims); v.assign(t.begin(), t.end()); break; }
                case Stored::U8: { const auto t = read<unsigned char>(loc, c.name, native(c.type), dims); v.assign(t.begin(), t.end()); break; }
                case Stored::F64: v = read<double>(loc, c.name, native(c.type), dims); break;
            }
            for (hsize_t k = 0; k < rows; ++k) c.set(out[k], v.data() + k * per_row, e);
        }
        return out;
    }

    Eigen::Matrix3Xd matrix3(hid_t loc, const char* name, hsize_t rows) const {
        const std::vector<double> v = read<double>(loc, name, H5T_NATIVE_DOUBLE, {rows, 3});
        const hsize_t n = v.size() / 3;
        Eigen::Matrix3Xd m(3, n);
        std::copy(v.begin(), v.end(), m.data());
        return m;
    }

    hsize_t length(hid_t loc, const char* name) const {
        const auto d = dims(loc, name);
        return d.empty() ? 0 : d[0];
    }

    bool has_attr(hid_t loc, const char* name) const { return H5Aexists(loc, name) > 0; }

    double attr(hid_t loc, const char* name) const {
        if (!has_attr(loc, name)) fail(std::string("missing attribute '") + name + "'");
        Handle a(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose);
        double v = 0;
        if (H5Aread(a, H5T_NATIVE_DOUBLE, &v) < 0) fail(std::string("bad attribute ") + name);
        return v;
    }
    long long attr_int(hid_t loc, const char* name) const {
        if (!has_attr(loc, name)) fail(std::string("missing attribute '") + name + "'");
        Handle a(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose);
        long long v = 0;
        if (H5Aread(a, H5T_NATIVE_LLONG, &v) < 0) fail(std::string("bad attribute ") + name);
        return v;
    }
    Vec3 attr_vec(hid_t loc, const char* name) const {
        if (!has_attr(loc, name)) fail(std::string("missing attribute '") + name + "'");
        Handle a(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose);
        Vec3 v;
        if (H5Aread(a, H5T_NATIVE_DOUBLE, v.data()) < 0) fail(std::string("bad attribute ") + name);
        return v;
    }
    std::string attr_str(hid_t loc, const char* name) const {
        if (!has_attr(loc, name)) fail(std::string("missing attribute '") + name + "'");
        Handle a(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose);
        Handle type(H5Aget_type(a), H5Tclose);
        if (H5Tget_class(type) != H5T_STRING) fail(std::string("attribute ") + name + " is not text");
        if (H5Tis_variable_str(type) > 0) {  // as h5py writes a str: a user may have edited one
            char* p = nullptr;
            if (H5Aread(a, type, &p) < 0) fail(std::string("bad attribute ") + name);
            std::string s = p ? p : "";
            H5free_memory(p);
            return s;
        }
        const std::size_t n = H5Tget_size(type);
        std::string s(n, '\0');
        if (H5Aread(a, type, s.data()) < 0) fail(std::string("bad attribute ") + name);
        s.resize(std::strlen(s.c_str()));
        return s;
    }
    hid_t group(hid_t loc, const char* name) const {
        if (H5Lexists(loc, name, H5P_DEFAULT) <= 0)
            fail(std::string("missing group '") + name + "' (not a complete fragkit history)");
        const hid_t g = H5Gopen2(loc, name, H5P_DEFAULT);
        if (g < 0) fail(std::string("cannot open group '") + name + "'");
        return g;
    }
};

}  // namespace

int History::peak_row() const {
    int best = -1;
    for (std::size_t r = 0; r < series.size(); ++r)
        if (best < 0 || series[r].force[top_wall] > series[best].force[top_wall])
            best = static_cast<int>(r);
    return best;
}

const Snapshot* History::snapshot(const std::string& label) const {
    const Snapshot* found = nullptr;
    for (const Snapshot& s : snapshots)
        if (s.label == label) found = &s;
    return found;
}

namespace {

// Write to PATH.tmp, then rename it over PATH (atomic: PATH is always a whole history).
void write_atomically(const History& h, const Snapshot* provisional, const std::string& path,
                      std::size_t carried) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported as exceptions
    const std::string tmp = path + ".tmp";
    write_file(h, provisional, tmp, path, carried);
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw HistoryError(path + ": cannot replace the history: " + ec.message());
}

}  // namespace

void write_history(const History& h, const std::string& path) { write_atomically(h, nullptr, path, 0); }

void HistoryWriter::flush(const Snapshot* provisional) {
    write_atomically(h_, provisional, path_, on_disk_);
    // What the file now holds leaves memory; the label and the scalars stay for lookups (every
    // array, present or added later, is left empty).
    for (std::size_t k = on_disk_; k < h_.snapshots.size(); ++k) {
        Snapshot& s = h_.snapshots[k];
        Snapshot kept;
        kept.label = std::move(s.label);
        kept.step = s.step, kept.time = s.time, kept.load = s.load, kept.travel = s.travel;
        s = std::move(kept);
    }
    on_disk_ = h_.snapshots.size();
}

History read_history(const std::string& path) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    Reader r{path};
    if (!std::filesystem::exists(path)) r.fail("no such file");
    std::error_code size_error;
    r.file_size = std::filesystem::file_size(path, size_error);
    {
        // Before HDF5 parses anything: fragkit writes the superblock at the start, version 2
        // or later, whose metadata carries checksums (write_file). Older layouts are refused
        // here, since HDF5 1.10.8 can overflow its buffers on corrupted ones.
        char head[9] = {};
        std::ifstream in(path, std::ios::binary);
        in.read(head, sizeof head);
        if (in && std::memcmp(head, "\x89HDF\r\n\x1a\n", 8) == 0 && static_cast<unsigned char>(head[8]) < 2)
            r.fail("an HDF5 file without metadata checksums (superblock version " +
                   std::to_string(static_cast<int>(head[8])) +
                   "): not a fragkit history of format " + std::to_string(kHistoryFormatVersion) +
                   " (histories written by fragkit 0.1 are format 1: re-run their case)");
    }
    if (H5Fis_hdf5(path.c_str()) <= 0)
        r.fail("not an HDF5 file (or truncated): not a fragkit history");
    Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (!file.ok()) r.fail("cannot open the HDF5 file (truncated or corrupted?)");
    if (!r.has_attr(file, "format") || r.attr_str(file, "format") != "fragkit-history")
        r.fail("an HDF5 file, but not a fragkit history (no format = \"fragkit-history\")");
    const long long version = r.attr_int(file, "format_version");
    if (version < kOldestHistoryFormat || version > kHistoryFormatVersion)
        r.fail("history format version " + std::to_string(version) + "; this fragkit reads " +
               "versions " + std::to_string(kOldestHistoryFormat) + " to " +
               std::to_string(kHistoryFormatVersion) +
               (version > kHistoryFormatVersion ? " (written by a newer fragkit)" : ""));
    const bool v3 = version >= 3;  // rigid motion, wall friction and width, stop reason
    History h;
    h.path = path;
    h.fragkit_version = r.attr_str(file, "fragkit_version");
    h.case_name = r.attr_str(file, "case_name");
    h.case_text = r.attr_str(file, "case_text");
    // Added within format 1; files written before it are all fragkit runs.
    if (r.has_attr(file, "source")) h.source = r.attr_str(file, "source");
    if (r.has_attr(file, "sum_order")) h.sum_order = r.attr_str(file, "sum_order");
    if (r.has_attr(file, "stop_reason")) h.stop_reason = r.attr_str(file, "stop_reason");
    h.seed = static_cast<std::uint64_t>(r.attr_int(file, "seed"));
    h.top_wall = static_cast<int>(r.attr_int(file, "top_wall"));
    {
        Handle g(r.group(file, "material"), H5Gclose);
        Material& m = h.material;
        m.contact.effective_modulus = r.attr(g, "contact_modulus");
        m.contact.stiffness_ratio = r.attr(g, "contact_stiffness_ratio");
        m.contact.friction = r.attr(g, "friction");
        m.wall_contact = m.contact;
        m.wall_contact.effective_modulus = r.attr(g, "wall_modulus");
        m.bond.effective_modulus = r.attr(g, "bond_modulus");
        m.bond.stiffness_ratio = r.attr(g, "bond_stiffness_ratio");
        m.bond.tensile_strength = r.attr(g, "bond_tensile_strength");
        m.bond.cohesion = r.attr(g, "bond_cohesion");
        m.bond.friction_angle = r.attr(g, "bond_friction_angle");
        m.bond.radius_multiplier = r.attr(g, "bond_radius_multiplier");
        m.bond.moment_factor = r.attr(g, "moment_factor");
        h.installation_gap = r.attr(g, "installation_gap");
        h.damping = r.attr(g, "damping");
    }
    hsize_t n = 0, nb = 0;
    {
        Handle g(r.group(file, "balls"), H5Gclose);
        n = r.length(g, "radius");
        const auto rad = r.read<double>(g, "radius", H5T_NATIVE_DOUBLE, {n});
        const auto mass = r.read<double>(g, "mass", H5T_NATIVE_DOUBLE, {n});
        h.radius = Eigen::Map<const Eigen::VectorXd>(rad.data(), n);
        h.mass = Eigen::Map<const Eigen::VectorXd>(mass.data(), n);
        h.x0 = r.matrix3(g, "x0", n);
    }
    {
        Handle g(r.group(file, "bonds"), H5Gclose);
        nb = r.length(g, "pairs");
        const auto pairs = r.read<int>(g, "pairs", H5T_NATIVE_INT, {nb, 2});
        for (hsize_t b = 0; b < nb; ++b) {
            const int i = pairs[2 * b], j = pairs[2 * b + 1];
            if (i < 0 || j < 0 || i >= static_cast<int>(n) || j >= static_cast<int>(n))
                r.fail("bond " + std::to_string(b) + " names a ball that does not exist");
            h.bond_i.push_back(i);
            h.bond_j.push_back(j);
        }
    }
    hsize_t nw = 0;
    {
        Handle g(r.group(file, "walls"), H5Gclose);
        nw = static_cast<hsize_t>(r.attr_int(g, "count"));
        for (hsize_t k = 0; k < nw; ++k) {
            Handle wg(r.group(g, std::to_string(k).c_str()), H5Gclose);
            WallRecord w;
            w.name = r.attr_str(wg, "name");
            w.kind = r.attr_str(wg, "kind");
            w.angle_deg = r.attr(wg, "angle_deg");
            w.normal = r.attr_vec(wg, "normal");
            w.point = r.attr_vec(wg, "point");
            w.radius = r.attr(wg, "radius");
            w.velocity = r.attr_vec(wg, "velocity");
            if (v3) {
                w.friction = r.attr(wg, "friction");
                w.width = r.attr(wg, "width");
            }
            h.walls.push_back(w);
        }
        if (h.top_wall < 0 || (nw > 0 && h.top_wall >= static_cast<int>(nw)))
            r.fail("top_wall names a wall that does not exist");
    }
    hsize_t nm = 0;
    if (H5Lexists(file, "measures", H5P_DEFAULT) > 0) {  // optional: runs with [[measure]]
        Handle g(r.group(file, "measures"), H5Gclose);
        const long long count = r.attr_int(g, "count");
        if (count < 0 || count > 10000) r.fail("an impossible measurement-sphere count");
        nm = static_cast<hsize_t>(count);
        for (hsize_t k = 0; k < nm; ++k) {
            Handle mg(r.group(g, std::to_string(k).c_str()), H5Gclose);
            h.measures.push_back({r.attr_str(mg, "name"), r.attr_vec(mg, "centre"), r.attr(mg, "radius")});
        }
    }
    const Extents extents{nw, nm};
    {
        Handle g(r.group(file, "series"), H5Gclose);
        h.series = r.records(g, series_columns(), version, extents);
    }
    {
        Handle g(r.group(file, "events"), H5Gclose);
        h.events = r.records(g, event_columns(), version, extents);
        for (std::size_t k = 0; k < h.events.size(); ++k) {
            const BondBreakEvent& e = h.events[k];
            if (e.bond < 0 || e.bond >= static_cast<int>(nb))
                r.fail("event " + std::to_string(k) + " names a bond that does not exist");
            if (e.mode < BondState::BrokenTensile || e.mode > BondState::BrokenUnspecified)
                r.fail("event " + std::to_string(k) + " has an unknown break mode");
        }
    }
    {
        Handle g(r.group(file, "snapshots"), H5Gclose);
        const long long count = r.attr_int(g, "count");
        for (long long k = 0; k < count; ++k) {
            char name[32];
            std::snprintf(name, sizeof name, "%04lld", k);
            Handle sg(r.group(g, name), H5Gclose);
            Snapshot s;
            s.label = r.attr_str(sg, "label");
            s.step = r.attr_int(sg, "step");
            s.time = r.attr(sg, "time");
            s.load = r.attr(sg, "load");
            s.travel = r.attr(sg, "travel");
            s.x = r.matrix3(sg, "x", n);
            s.intact = r.read<unsigned char>(sg, "intact", H5T_NATIVE_UCHAR, {nb});
            s.wall_points = r.matrix3(sg, "wall_points", nw);
            const hsize_t kc = r.length(sg, "contact_ball");
            s.contact_wall = r.read<int>(sg, "contact_wall", H5T_NATIVE_INT, {kc});
            s.contact_ball = r.read<int>(sg, "contact_ball", H5T_NATIVE_INT, {kc});
            s.contact_point = r.matrix3(sg, "contact_point", kc);
            s.contact_force = r.matrix3(sg, "contact_force", kc);
            h.snapshots.push_back(std::move(s));
        }
    }
    return h;
}

}  // namespace fragkit
