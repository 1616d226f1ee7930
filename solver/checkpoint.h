// Checkpoints: the complete state of a run in one binary file, so that a killed run resumes
// and produces the history an uninterrupted run would have, bit for bit.
//
// Layout: the magic "FRAGKIT-CHECKPOINT", a format version, the payload, and an FNV-1a hash
// of the payload. Values are stored as their bytes (this machine's doubles, little-endian):
// a checkpoint is for resuming on the machine and build that wrote it, not an exchange
// format (the history is that). Written to a temporary file and renamed over the old one,
// so a kill during the write leaves the previous checkpoint whole.
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "types.h"

namespace fragkit {

// 2: per-ball rebuild move limits. 3: the sums' order a case key, reversed by default. 4: each
// wall's own friction, and the loop's rigid-motion record (escape guard). 5: the loop's
// separation record. 6: sums in pair order only: a format-3 to 5 checkpoint may hold a run
// summed in reversed order, which would resume in the other, so its history would no longer be
// the uninterrupted run's; such a checkpoint is refused with the advice to start again.
inline constexpr int kCheckpointVersion = 6;

class CheckpointError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class StateWriter {
public:
    template <class T>
    void pod(const T& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        const char* p = reinterpret_cast<const char*>(&v);
        buf_.insert(buf_.end(), p, p + sizeof(T));
    }
    template <class T>
    void vec(const std::vector<T>& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        pod<std::uint64_t>(v.size());
        const char* p = reinterpret_cast<const char*>(v.data());
        buf_.insert(buf_.end(), p, p + v.size() * sizeof(T));
    }
    template <class Derived>
    void mat(const Eigen::PlainObjectBase<Derived>& m) {
        pod<std::int64_t>(m.rows());
        pod<std::int64_t>(m.cols());
        const char* p = reinterpret_cast<const char*>(m.data());
        buf_.insert(buf_.end(), p, p + m.size() * sizeof(typename Derived::Scalar));
    }
    void str(const std::string& s) {
        pod<std::uint64_t>(s.size());
        buf_.insert(buf_.end(), s.begin(), s.end());
    }
    /// Write atomically (temporary file + rename); throws CheckpointError.
    void save(const std::string& path) const;

private:
    std::vector<char> buf_;
};

class StateReader {
public:
    /// Read and verify a checkpoint file; throws CheckpointError naming the file and what is
    /// wrong (missing, not a checkpoint, another version, truncated or corrupted).
    explicit StateReader(const std::string& path);

    template <class T>
    T pod() {
        static_assert(std::is_trivially_copyable_v<T>);
        T v;
        std::memcpy(&v, take(sizeof(T)), sizeof(T));
        return v;
    }
    template <class T>
    void vec(std::vector<T>& v) {
        const auto n = pod<std::uint64_t>();
        if (n > buf_.size()) fail("a length beyond the file's end");
        v.resize(n);
        if (n) std::memcpy(v.data(), take(n * sizeof(T)), n * sizeof(T));
    }
    template <class Derived>
    void mat(Eigen::PlainObjectBase<Derived>& m) {
        const auto rows = pod<std::int64_t>(), cols = pod<std::int64_t>();
        if (rows < 0 || cols < 0 || static_cast<std::uint64_t>(rows * cols) > buf_.size())
            fail("a matrix size beyond the file's end");
        m.resize(rows, cols);
        const std::size_t bytes = static_cast<std::size_t>(rows * cols) * sizeof(typename Derived::Scalar);
        if (bytes) std::memcpy(m.data(), take(bytes), bytes);
    }
    std::string str() {
        const auto n = pod<std::uint64_t>();
        if (n > buf_.size()) fail("a length beyond the file's end");
        return std::string(take(n), n);
    }
    bool at_end() const { return pos_ == buf_.size(); }
    [[noreturn]] void fail(const std::string& what) const;

private:
    const char* take(std::size_t n);
    std::string path_;
    std::vector<char> buf_;
    std::size_t pos_ = 0;
};

}  // namespace fragkit
