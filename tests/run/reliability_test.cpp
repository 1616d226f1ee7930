// Faults a long study meets: a run that dies and resumes, a time step that cannot work, an
// unstable run, a damaged checkpoint.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "run/small_case.h"
#include "solver/checkpoint.h"
#include "solver/run/run.h"
#include "test_paths.h"

namespace fragkit {
namespace {

namespace fs = std::filesystem;
using test::temp_path;

// Every number in two histories, compared exactly (runs hold no NaN).
void expect_same(const History& a, const History& b) {
    ASSERT_EQ(a.series.size(), b.series.size());
    for (std::size_t k = 0; k < a.series.size(); ++k) {
        EXPECT_EQ(a.series[k].step, b.series[k].step);
        EXPECT_EQ(a.series[k].force, b.series[k].force) << k;
        EXPECT_EQ(a.series[k].travel, b.series[k].travel) << k;
        EXPECT_EQ(a.series[k].kinetic_energy, b.series[k].kinetic_energy) << k;
        EXPECT_EQ(a.series[k].unbalanced_ratio, b.series[k].unbalanced_ratio) << k;
    }
    ASSERT_EQ(a.events.size(), b.events.size());
    for (std::size_t k = 0; k < a.events.size(); ++k) {
        EXPECT_EQ(a.events[k].step, b.events[k].step);
        EXPECT_EQ(a.events[k].bond, b.events[k].bond);
        EXPECT_EQ(a.events[k].sigma, b.events[k].sigma);
        EXPECT_EQ(a.events[k].point, b.events[k].point);
    }
    ASSERT_EQ(a.snapshots.size(), b.snapshots.size());
    for (std::size_t k = 0; k < a.snapshots.size(); ++k) {
        EXPECT_EQ(a.snapshots[k].label, b.snapshots[k].label);
        EXPECT_EQ(a.snapshots[k].step, b.snapshots[k].step);
        EXPECT_EQ(a.snapshots[k].x, b.snapshots[k].x) << a.snapshots[k].label;
        EXPECT_EQ(a.snapshots[k].intact, b.snapshots[k].intact);
        EXPECT_EQ(a.snapshots[k].contact_force, b.snapshots[k].contact_force);
    }
}

CaseSpec checkpointed_case() {
    // A checkpoint every 400 steps (some 15 over the run), interval snapshots on the way, and
    // walls of two frictions (the top one's own, the bottom one Table 1's): a checkpoint that
    // lost a wall's friction would resume with the default and differ.
    std::string text = test::small_case_text(0.05, 0.003);
    const std::string top = "angle_deg = 90\n";
    text.replace(text.find(top), top.size(), top + "friction = 0.3\n");
    const CaseSpec c = parse_case(text + "[output]\ncheckpoint_every = 400\nsnapshot_every_travel = 0.0002\n",
                                  "ckpt.toml");
    EXPECT_EQ(c.walls[0].friction, 0.3);
    EXPECT_EQ(c.walls[1].friction, 0.5);
    return c;
}

struct Died : std::runtime_error {
    Died() : std::runtime_error("died") {}
};

TEST(Resume, KilledThenResumedEqualsTheUninterruptedRunBitwise) {
    const CaseSpec c = checkpointed_case();
    RunOptions whole;
    whole.history_path = temp_path("whole.h5");
    whole.checkpoint_path = temp_path("whole.ckpt");
    const RunSummary s_whole = run_case(c, whole);
    ASSERT_EQ(s_whole.stop_reason, "load_drop");
    EXPECT_FALSE(fs::exists(whole.checkpoint_path));  // a finished run removes its checkpoint

    // The same run dies abruptly halfway (no final flush, as under SIGKILL) just after a
    // checkpoint.
    RunOptions broken;
    broken.history_path = temp_path("broken.h5");
    broken.checkpoint_path = temp_path("broken.ckpt");
    long died_at = 0;
    broken.on_checkpoint = [&](long step) {
        if (step > s_whole.steps / 2) {
            died_at = step;
            throw Died();
        }
    };
    EXPECT_THROW(run_case(c, broken), Died);
    ASSERT_GT(died_at, 0);
    const History before = read_history(broken.history_path);
    EXPECT_EQ(before.snapshot("end"), nullptr);
    EXPECT_EQ(before.series.back().step, died_at);

    RunOptions resume = broken;
    resume.on_checkpoint = nullptr;
    resume.resume = true;
    const RunSummary s_resumed = run_case(c, resume);
    EXPECT_EQ(s_resumed.steps, s_whole.steps);
    EXPECT_EQ(s_resumed.peak_load, s_whole.peak_load);
    EXPECT_EQ(s_resumed.mean_unbalanced_loading, s_whole.mean_unbalanced_loading);
    expect_same(read_history(whole.history_path), read_history(resume.history_path));
}

TEST(Resume, AChangedCaseOrADamagedCheckpointIsRefused) {
    const CaseSpec c = checkpointed_case();
    RunOptions o;
    o.history_path = temp_path("refuse.h5");
    o.checkpoint_path = temp_path("refuse.ckpt");
    o.stop = nullptr;
    std::atomic<bool> stop{false};
    o.stop = &stop;
    // SIGINT-style: a clean stop one sample after the third checkpoint; the history gains
    // that sample, the peak and the end snapshot, and the checkpoint stays for --resume.
    int checkpoints = 0;
    o.on_checkpoint = [&](long) {
        if (++checkpoints == 3) stop = true;
    };
    const RunSummary s = run_case(c, o);
    ASSERT_TRUE(s.interrupted);
    ASSERT_TRUE(fs::exists(o.checkpoint_path));
    // Resumed after the interruption, it finishes as the uninterrupted run does.
    {
        RunOptions whole;
        whole.history_path = temp_path("refuse_whole.h5");
        whole.checkpoint_path = temp_path("refuse_whole.ckpt");
        run_case(c, whole);
        RunOptions again = o;
        again.resume = true;
        again.stop = nullptr;
        again.on_checkpoint = nullptr;
        again.history_path = temp_path("refuse_resumed.h5");
        fs::copy_file(o.history_path, again.history_path, fs::copy_options::overwrite_existing);
        again.checkpoint_path = temp_path("refuse_resumed.ckpt");
        fs::copy_file(o.checkpoint_path, again.checkpoint_path, fs::copy_options::overwrite_existing);
        run_case(c, again);
        expect_same(read_history(whole.history_path), read_history(again.history_path));
    }
    // Another case text.
    CaseSpec other = c;
    other.text += "\n# edited\n";
    RunOptions r = o;
    r.resume = true;
    r.stop = nullptr;
    r.on_checkpoint = nullptr;
    try {
        run_case(other, r);
        ADD_FAILURE() << "expected an error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("changed since the run started"), std::string::npos) << e.what();
    }
    // One flipped byte in the payload.
    {
        std::fstream f(o.checkpoint_path, std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(200);
        char b = 0;
        f.read(&b, 1);
        f.seekp(200);
        b ^= 0x10;
        f.write(&b, 1);
    }
    try {
        run_case(c, r);
        ADD_FAILURE() << "expected an error";
    } catch (const CheckpointError& e) {
        EXPECT_NE(std::string(e.what()).find("corrupted checkpoint"), std::string::npos) << e.what();
    }
    // Another format version (the int32 after the magic "FRAGKIT-CHECKPOINT"): refused by
    // number, before its payload is read.
    auto set_version = [&](std::int32_t version) {
        std::fstream f(o.checkpoint_path, std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(std::string("FRAGKIT-CHECKPOINT").size());
        f.write(reinterpret_cast<const char*>(&version), sizeof version);
    };
    set_version(2);
    try {
        run_case(c, r);
        ADD_FAILURE() << "expected an error";
    } catch (const CheckpointError& e) {
        EXPECT_NE(std::string(e.what()).find("checkpoint format 2; this fragkit reads format"),
                  std::string::npos)
            << e.what();
        EXPECT_NE(std::string(e.what()).find("from the start"), std::string::npos) << e.what();
    }
    set_version(kCheckpointVersion);
    // Truncated.
    fs::resize_file(o.checkpoint_path, 100);
    try {
        run_case(c, r);
        ADD_FAILURE() << "expected an error";
    } catch (const CheckpointError& e) {
        EXPECT_NE(std::string(e.what()).find("truncated checkpoint"), std::string::npos) << e.what();
    }
}

TEST(Reliability, TimeStepAboveTheStabilityLimitStopsBeforeAnyOutput) {
    const CaseSpec c = parse_case(test::small_case_text() + "dt = 1e-4\n", "dt.toml");
    RunOptions o;
    o.history_path = temp_path("dt.h5");
    fs::remove(o.history_path);
    try {
        run_case(c, o);
        FAIL() << "expected an error";
    } catch (const InputError& e) {
        // small_case_text puts [run] last: dt is its 4th key, line 25 of the file.
        const std::string m = e.what();
        EXPECT_EQ(m.rfind("dt.toml:", 0), 0u) << m;
        EXPECT_NE(m.find(": key 'run.dt': 0.0001 s is above this specimen's stability estimate"),
                  std::string::npos)
            << m;
    }
    EXPECT_FALSE(fs::exists(o.history_path));
}

TEST(Reliability, AnUnstableRunStopsWithinAFewStepsWithTheInstabilityMessage) {
    // 2.5 x the estimate: beyond the measured limit (1.8-2 x, physics.md).
    const CaseSpec c = parse_case(test::small_case_text() + "safety_factor = 2.5\n", "unstable.toml");
    RunOptions o;
    o.history_path = temp_path("unstable.h5");
    const RunSummary s = run_case(c, o);
    EXPECT_EQ(s.stop_reason, "error");
    EXPECT_NE(s.error.find("kinetic energy grew without bound"), std::string::npos) << s.error;
    EXPECT_NE(s.error.find("lower run.safety_factor or run.dt"), std::string::npos) << s.error;
    EXPECT_LT(s.steps, 30);  // caught in its first steps, during settling
    const History h = read_history(o.history_path);  // and the history is kept
    EXPECT_NE(h.snapshot("end"), nullptr);
    // The same case at a stable factor runs to its load drop.
    const CaseSpec ok = parse_case(test::small_case_text() + "safety_factor = 0.8\n", "stable.toml");
    EXPECT_EQ(run_case(ok, o).stop_reason, "load_drop");
}

}  // namespace
}  // namespace fragkit
