// Fuzz the case-file parser: any bytes either parse into a checked case or raise InputError
// with a location; anything else (a crash, another exception, a sanitizer report) is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "solver/case/case.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        // "base" keys name files; the fuzzer's cases resolve them beside a directory that
        // does not exist, so they fail as missing files rather than reading the disk.
        fragkit::parse_case(text, "/nonexistent/fuzz.toml");
    } catch (const fragkit::InputError&) {
    }
    return 0;
}
