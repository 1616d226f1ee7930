// Fuzz the history reader: any file either reads as a history or raises HistoryError naming
// the file; a crash, a hang or another exception is a bug. Each input is written to a file,
// since HDF5 reads files (an in-memory image would bypass the reader's own checks). After
// every input no HDF5 object may remain open: the reader closes what it opens, on every
// error path too (HDF5's own leaks on corrupted files are suppressed in lsan.supp).
#include <hdf5.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "solver/history/history.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::string path = "/tmp/fragkit_fuzz_history_" + std::to_string(getpid()) + ".h5";
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return 0;
    std::fwrite(data, 1, size, f);
    std::fclose(f);
    try {
        const fragkit::History h = fragkit::read_history(path);
        (void)h.peak_row();
    } catch (const fragkit::HistoryError&) {
    }
    const ssize_t open = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL);
    if (open != 0) {
        std::fprintf(stderr, "fuzz_history: %zd HDF5 objects left open by read_history\n", open);
        std::abort();
    }
    return 0;
}
