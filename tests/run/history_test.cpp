// The fracture history: round trip, and clear errors for files that are not (complete)
// histories.
#include <gtest/gtest.h>

#include "test_paths.h"
#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "solver/history/history.h"

namespace fragkit {
namespace {

namespace fs = std::filesystem;

using test::temp_path;

History planted_history() {
    History h;
    h.case_name = "planted";
    h.case_text = "name = \"planted\"\n";
    h.seed = 42;
    h.top_wall = 0;
    h.material.bond.radius_multiplier = 1.6;
    h.installation_gap = 2e-6;
    h.damping = 0.7;
    h.stop_reason = "escaped";
    h.walls = {{"top", "plate", 90, Vec3(0, -1, 0), Vec3(0, 0.03, 0), 0, Vec3(0, -0.01, 0), 0.5, 0.04},
               {"bottom", "cylinder", 270, Vec3(0, 1, 0), Vec3(0, -0.06, 0), 0.03, Vec3(0, 0.01, 0),
                0.0, 0}};
    const int n = 5;
    h.radius = Eigen::VectorXd::Constant(n, 1.5e-3);
    h.mass = Eigen::VectorXd::Constant(n, 3.39e-5);
    h.x0 = Eigen::Matrix3Xd::Random(3, n) * 0.01;
    h.bond_i = {0, 1, 2};
    h.bond_j = {1, 2, 3};
    for (int k = 0; k < 4; ++k) {
        SeriesRow r;
        r.step = 100 * k;
        r.time = 1e-4 * k;
        r.travel = {1e-5 * k, 1e-5 * k};
        r.force = {k == 2 ? 500.0 : 100.0 * k, 90.0 * k};  // the peak is row 2
        r.force_vector = {Vec3(0, -r.force[0], 0), Vec3(0, r.force[1], 0)};
        r.broken_tensile = k;
        r.broken_shear = k / 2;
        r.kinetic_energy = 1e-6 * k;
        r.unbalanced_ratio = 1e-3;
        r.drift_x = 1e-4 * k;
        r.drift_y = -2e-4 * k;
        r.rotation = 0.01 * k;
        h.series.push_back(r);
    }
    h.events.push_back({150, 1.5e-4, 1, 1, 2, BondState::BrokenTensile, Vec3(1, 2, 3),
                        Vec3(0, 0, 1), 1.31e6, 2e5});
    h.events.push_back({250, 2.5e-4, 2, 2, 3, BondState::BrokenShear, Vec3(4, 5, 6),
                        Vec3(1, 0, 0), 1e5, 7.01e6});
    Snapshot s;
    s.label = "peak";
    s.step = 200;
    s.time = 2e-4;
    s.load = 500;
    s.travel = 2e-5;
    s.x = h.x0 * 1.01;
    s.intact = {1, 0, 1};
    s.wall_points = Eigen::Matrix3Xd::Random(3, 2);
    s.contact_wall = {0, 1};
    s.contact_ball = {4, 0};
    s.contact_point = Eigen::Matrix3Xd::Random(3, 2);
    s.contact_force = Eigen::Matrix3Xd::Random(3, 2);
    h.snapshots.push_back(s);
    return h;
}

TEST(History, RoundTripKeepsEverything) {
    const History h = planted_history();
    const std::string path = temp_path("roundtrip.h5");
    write_history(h, path);
    EXPECT_FALSE(fs::exists(path + ".tmp"));  // the temporary was renamed over the target
    const History r = read_history(path);
    EXPECT_EQ(r.case_name, h.case_name);
    EXPECT_EQ(r.case_text, h.case_text);
    EXPECT_EQ(r.seed, 42u);
    EXPECT_EQ(r.material.bond.radius_multiplier, 1.6);
    EXPECT_EQ(r.installation_gap, 2e-6);
    ASSERT_EQ(r.walls.size(), 2u);
    EXPECT_EQ(r.walls[1].kind, "cylinder");
    EXPECT_EQ(r.walls[1].radius, 0.03);
    EXPECT_EQ(r.walls[0].velocity, h.walls[0].velocity);
    EXPECT_EQ(r.walls[0].friction, 0.5);
    EXPECT_EQ(r.walls[0].width, 0.04);
    EXPECT_EQ(r.walls[1].friction, 0.0);
    EXPECT_EQ(r.stop_reason, "escaped");
    EXPECT_EQ(r.series[3].drift_x, h.series[3].drift_x);  // bitwise
    EXPECT_EQ(r.series[3].drift_y, h.series[3].drift_y);
    EXPECT_EQ(r.series[3].rotation, h.series[3].rotation);
    EXPECT_EQ(r.x0, h.x0);  // bitwise
    EXPECT_EQ(r.radius, h.radius);
    EXPECT_EQ(r.bond_j, h.bond_j);
    ASSERT_EQ(r.series.size(), 4u);
    EXPECT_EQ(r.series[3].force, h.series[3].force);
    EXPECT_EQ(r.series[3].force_vector[1], h.series[3].force_vector[1]);
    EXPECT_EQ(r.series[2].broken_shear, 1);
    EXPECT_EQ(r.peak_row(), 2);
    ASSERT_EQ(r.events.size(), 2u);
    EXPECT_EQ(r.events[1].mode, BondState::BrokenShear);
    EXPECT_EQ(r.events[1].point, Vec3(4, 5, 6));
    EXPECT_EQ(r.events[0].sigma, 1.31e6);
    ASSERT_EQ(r.snapshots.size(), 1u);
    const Snapshot* s = r.snapshot("peak");
    ASSERT_NE(s, nullptr);
    EXPECT_EQ(s->x, h.snapshots[0].x);
    EXPECT_EQ(s->intact, h.snapshots[0].intact);
    EXPECT_EQ(s->contact_force, h.snapshots[0].contact_force);
    EXPECT_EQ(r.snapshot("end"), nullptr);
}

void expect_same_snapshot(const Snapshot& a, const Snapshot& b) {
    EXPECT_EQ(a.label, b.label);
    EXPECT_EQ(a.step, b.step);
    EXPECT_EQ(a.load, b.load);
    EXPECT_EQ(a.x, b.x);  // bitwise
    EXPECT_EQ(a.intact, b.intact);
    EXPECT_EQ(a.wall_points, b.wall_points);
    EXPECT_EQ(a.contact_ball, b.contact_ball);
    EXPECT_EQ(a.contact_force, b.contact_force);
}

// A run's writer: snapshots flushed once leave memory and are carried over from the last
// file by later flushes; a provisional snapshot (the best peak so far) is written last and not
// kept. Every file reads as the whole history so far, bit for bit.
TEST(History, TheWriterKeepsOnlyUnwrittenSnapshotsInMemory) {
    const std::string path = temp_path("writer.h5");
    fs::remove(path);
    History full = planted_history();
    full.snapshots.clear();
    HistoryWriter w(path, full);
    auto snapshot = [&](const char* label, int k) {
        Snapshot s = planted_history().snapshots[0];
        s.label = label;
        s.step = 1000 + k;
        s.x = full.x0 * (1 + 0.01 * k);
        s.intact = {1, static_cast<std::uint8_t>(k % 2), 1};
        return s;
    };
    for (int k = 0; k < 4; ++k) {
        const Snapshot s = snapshot(k == 0 ? "start" : "interval", k);
        full.snapshots.push_back(s);
        w.history().snapshots.push_back(s);
        const Snapshot peak = snapshot("peak", 100 + k);
        w.flush(k % 2 ? &peak : nullptr);
        EXPECT_EQ(w.snapshots_on_disk(), static_cast<std::size_t>(k + 1));
        EXPECT_EQ(w.history().snapshots.back().x.size(), 0);      // its arrays left memory,
        EXPECT_EQ(w.history().snapshots.back().label, s.label);  // its label did not
        EXPECT_EQ(w.history().snapshots.back().step, s.step);
        const History r = read_history(path);
        ASSERT_EQ(r.snapshots.size(), static_cast<std::size_t>(k + 1 + k % 2));
        for (int q = 0; q <= k; ++q) expect_same_snapshot(r.snapshots[q], full.snapshots[q]);
        if (k % 2) expect_same_snapshot(r.snapshots.back(), peak);
        EXPECT_EQ(r.x0, full.x0);
    }
    // A history whose last file is gone cannot carry its snapshots over: said, not guessed.
    fs::remove(path);
    try {
        w.flush();
        ADD_FAILURE() << "flushed without the snapshots it no longer holds";
    } catch (const HistoryError& e) {
        EXPECT_NE(std::string(e.what()).find("to carry its snapshots over"), std::string::npos) << e.what();
    }
}

std::string read_error(const std::string& path) {
    try {
        read_history(path);
    } catch (const HistoryError& e) {
        return e.what();
    }
    return "";
}

TEST(History, NotAHistoryFile) {
    const std::string path = temp_path("not_a_history.h5");
    std::ofstream(path) << "x y z r\n0 0 0 1\n";
    const std::string e = read_error(path);
    EXPECT_NE(e.find(path + ": not an HDF5 file"), std::string::npos) << e;
    EXPECT_NE(read_error(temp_path("missing.h5")).find("no such file"), std::string::npos);
}

TEST(History, TruncatedFile) {
    const std::string path = temp_path("truncated.h5");
    write_history(planted_history(), path);
    fs::resize_file(path, fs::file_size(path) / 2);
    const std::string e = read_error(path);
    EXPECT_NE(e.find(path + ": "), std::string::npos) << e;
    EXPECT_FALSE(e.empty());
}

// Rewrite an open history's format_version attribute.
void set_format_version(hid_t file, long long v) {
    const hid_t a = H5Aopen(file, "format_version", H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_LLONG, &v);
    H5Aclose(a);
}

TEST(History, WrongFormatVersionAndForeignHdf5) {
    const std::string path = temp_path("version.h5");
    write_history(planted_history(), path);
    {
        const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
        set_format_version(f, 99);
        H5Fclose(f);
    }
    EXPECT_NE(read_error(path).find("history format version 99; this fragkit reads versions 2 "
                                    "to 3 (written by a newer fragkit)"),
              std::string::npos)
        << read_error(path);
    const std::string foreign = temp_path("foreign.h5");
    H5Fclose(H5Fcreate(foreign.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    EXPECT_NE(read_error(foreign).find("not a fragkit history"), std::string::npos);
}

TEST(History, FormatTwoFilesReadWithoutTheirMissingRecords) {
    // A format-2 file: no rigid motion, no wall friction or width, no stop reason. Made here
    // from a format-3 file by removing what format 3 added.
    const std::string path = temp_path("format2.h5");
    write_history(planted_history(), path);
    {
        const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
        set_format_version(f, 2);
        H5Adelete(f, "stop_reason");
        H5Ldelete(f, "series/grain_drift", H5P_DEFAULT);
        H5Ldelete(f, "series/grain_rotation", H5P_DEFAULT);
        for (const char* w : {"walls/0", "walls/1"}) {
            H5Adelete_by_name(f, w, "friction", H5P_DEFAULT);
            H5Adelete_by_name(f, w, "width", H5P_DEFAULT);
        }
        H5Fclose(f);
    }
    const History r = read_history(path);
    EXPECT_EQ(r.stop_reason, "");
    EXPECT_TRUE(std::isnan(r.walls[0].friction));
    EXPECT_EQ(r.walls[0].width, 0.0);
    ASSERT_EQ(r.series.size(), 4u);
    EXPECT_TRUE(std::isnan(r.series[3].drift_x));
    EXPECT_TRUE(std::isnan(r.series[3].rotation));
    EXPECT_EQ(r.series[3].force, planted_history().series[3].force);  // the rest as written
    // A format-3 file without them is incomplete, and says what is missing.
    write_history(planted_history(), path);
    {
        const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
        H5Ldelete(f, "series/grain_drift", H5P_DEFAULT);
        H5Fclose(f);
    }
    EXPECT_NE(read_error(path).find("missing dataset 'grain_drift'"), std::string::npos)
        << read_error(path);
}

TEST(History, AFlippedBitInTheDataIsReportedNotRead) {
    // HDF5 checksums its metadata but not the data: each dataset carries its own FNV-1a sum.
    const std::string path = temp_path("flipped.h5");
    History h = planted_history();
    write_history(h, path);
    {
        const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
        const hid_t d = H5Dopen2(f, "balls/radius", H5P_DEFAULT);
        h.radius[2] = std::nextafter(h.radius[2], 1.0);  // one ulp: the smallest possible damage
        H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, h.radius.data());
        H5Dclose(d);
        H5Fclose(f);
    }
    EXPECT_NE(read_error(path).find("dataset 'radius' is corrupted (its checksum does not match its data)"),
              std::string::npos)
        << read_error(path);
}

TEST(History, FormatOneAndForeignLayoutsAreRefusedBeforeParsing) {
    // An HDF5 file with the default (version 0) superblock: no metadata checksums.
    const std::string path = temp_path("old_layout.h5");
    H5Fclose(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    const std::string e = read_error(path);
    EXPECT_NE(e.find("an HDF5 file without metadata checksums (superblock version 0): not a fragkit "
                     "history of format 3"),
              std::string::npos)
        << e;
}

TEST(History, MissingDatasetIsNamed) {
    const std::string path = temp_path("missing_dataset.h5");
    write_history(planted_history(), path);
    {
        const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
        H5Ldelete(f, "events/sigma", H5P_DEFAULT);
        H5Fclose(f);
    }
    EXPECT_NE(read_error(path).find("missing dataset 'sigma'"), std::string::npos)
        << read_error(path);
}

}  // namespace
}  // namespace fragkit
