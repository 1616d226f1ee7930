#include "checkpoint.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace fragkit {
namespace {

constexpr char kMagic[] = "FRAGKIT-CHECKPOINT";
constexpr std::size_t kMagicSize = sizeof(kMagic) - 1;

std::uint64_t fnv1a(const char* p, std::size_t n) {
    std::uint64_t h = 1469598103934665603ull;
    for (std::size_t k = 0; k < n; ++k) {
        h ^= static_cast<unsigned char>(p[k]);
        h *= 1099511628211ull;
    }
    return h;
}

}  // namespace

void StateWriter::save(const std::string& path) const {
    const std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) throw CheckpointError(path + ": cannot write the checkpoint");
        const std::int32_t version = kCheckpointVersion;
        const std::uint64_t size = buf_.size(), hash = fnv1a(buf_.data(), buf_.size());
        out.write(kMagic, kMagicSize);
        out.write(reinterpret_cast<const char*>(&version), sizeof version);
        out.write(reinterpret_cast<const char*>(&size), sizeof size);
        out.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
        out.write(reinterpret_cast<const char*>(&hash), sizeof hash);
        out.flush();
        if (!out) throw CheckpointError(path + ": writing the checkpoint failed (disk full?)");
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw CheckpointError(path + ": cannot replace the checkpoint: " + ec.message());
}

StateReader::StateReader(const std::string& path) : path_(path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw CheckpointError(path + ": no checkpoint (was checkpoint_every 0, or did the run stop before its first?)");
    const std::vector<char> all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t head = kMagicSize + sizeof(std::int32_t) + sizeof(std::uint64_t);
    if (all.size() < head || std::memcmp(all.data(), kMagic, kMagicSize) != 0)
        throw CheckpointError(path + ": not a fragkit checkpoint");
    std::int32_t version;
    std::uint64_t size;
    std::memcpy(&version, all.data() + kMagicSize, sizeof version);
    std::memcpy(&size, all.data() + kMagicSize + sizeof version, sizeof size);
    if (version != kCheckpointVersion)
        throw CheckpointError(path + ": checkpoint format " + std::to_string(version) +
                              "; this fragkit reads format " + std::to_string(kCheckpointVersion) +
                              " (written by another fragkit version: run the case again from "
                              "the start)");
    if (all.size() != head + size + sizeof(std::uint64_t))
        throw CheckpointError(path + ": truncated checkpoint");
    std::uint64_t hash;
    std::memcpy(&hash, all.data() + head + size, sizeof hash);
    if (hash != fnv1a(all.data() + head, size))
        throw CheckpointError(path + ": corrupted checkpoint (its checksum does not match)");
    buf_.assign(all.begin() + static_cast<std::ptrdiff_t>(head),
                all.begin() + static_cast<std::ptrdiff_t>(head + size));
}

const char* StateReader::take(std::size_t n) {
    if (n > buf_.size() - pos_) fail("data ends early");
    const char* p = buf_.data() + pos_;
    pos_ += n;
    return p;
}

void StateReader::fail(const std::string& what) const {
    throw CheckpointError(path_ + ": inconsistent checkpoint: " + what);
}

}  // namespace fragkit
