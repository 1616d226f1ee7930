// Scratch files for tests, under the system temporary directory.
#pragma once

#include <filesystem>
#include <string>

namespace fragkit::test {

inline std::string temp_path(const std::string& name) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / "fragkit_tests";
    std::filesystem::create_directories(dir);
    return (dir / name).string();
}

}  // namespace fragkit::test
