// The classifier against real full-size runs labelled by eye (tests/data/modes/labels.csv:
// each label and its reason were read from the run's damage map before the classifier ran).
// Prints the confusion matrix and every disagreement; requires 90% agreement.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "analysis/crack_data_io.h"

namespace fragkit {
namespace {

const std::filesystem::path kModes = std::filesystem::path(FRAGKIT_SOURCE_DIR) / "tests/data/modes";

struct Labelled {
    std::string file, label, why;
};

std::vector<Labelled> labels() {
    std::ifstream in(kModes / "labels.csv");
    std::vector<Labelled> out;
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
        const auto a = line.find(','), b = line.find(',', a + 1);
        if (a == std::string::npos || b == std::string::npos) continue;
        out.push_back({line.substr(0, a), line.substr(a + 1, b - a - 1), line.substr(b + 1)});
    }
    return out;
}

TEST(Modes, TheLabelledRealRunsAreNamedAsAPersonNamesThem) {
    const std::vector<Labelled> set = labels();
    ASSERT_GE(set.size(), 40u);
    std::map<std::pair<std::string, std::string>, int> confusion;  // (by eye, classifier)
    std::set<std::string> names;
    int agree = 0;
    std::string disagreements;
    for (const Labelled& l : set) {
        const CrackReport r = classify(read_crack_data((kModes / (l.file + ".txt")).string()));
        ++confusion[{l.label, r.label}];
        names.insert(l.label);
        names.insert(r.label);
        if (r.label == l.label) ++agree;
        else disagreements += "- " + l.file + ": by eye `" + l.label + "` (" + l.why + "); the classifier `" +
                              r.label + "` (" + r.rule + ")\n";
    }
    // Markdown, as docs/crack-modes.md shows it (scripts/modes-table.sh).
    std::string table = "| by eye \\ classifier |", rule = "|---|";
    for (const std::string& c : names) {
        table += ' ';
        table += c;
        table += " |";
        rule += "---|";
    }
    table += "\n" + rule + "\n";
    for (const std::string& row : names) {
        table += "| " + row + " |";
        for (const std::string& c : names) {
            table += ' ';
            table += std::to_string(confusion[{row, c}]);  // appended, not concatenated: g++ 12's -Wrestrict misfires on temporaries
            table += " |";
        }
        table += "\n";
    }
    std::printf("%s\nAgreement %d of %zu (%.0f%%).%s\n%s\n", table.c_str(), agree, set.size(),
                100.0 * agree / set.size(), disagreements.empty() ? "" : " Disagreements:",
                disagreements.c_str());
    EXPECT_GE(agree, 0.9 * set.size()) << disagreements;
}

TEST(Modes, ASavedFileReadsBackWithItsPackingAndABadLineIsNamed) {
    const CrackData d = read_crack_data((kModes / "study_diametral_plate.txt").string());
    EXPECT_EQ(d.bonds(), 18789);
    EXPECT_EQ(d.contact_angles_deg, (std::vector<double>{90, 270}));
    ASSERT_EQ(d.main_fractions.size(), 2u);
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / "fragkit_modes_bad";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    std::filesystem::copy(kModes / "packings", dir / "packings");
    const std::string bad = (dir / "bad.txt").string();
    {
        std::ifstream in(kModes / "study_diametral_plate.txt");
        std::ofstream out(bad);
        std::string line;
        for (int k = 0; std::getline(in, line); ++k) out << (k == 10 ? "12 9 0 0 1" : line) << "\n";
    }
    try {
        read_crack_data(bad);
        FAIL() << "a bad mode was accepted";
    } catch (const CrackDataError& e) {
        EXPECT_NE(std::string(e.what()).find(bad + ":11: mode 9"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace fragkit
