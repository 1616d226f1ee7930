// The interactive viewer of a saved run: one self-contained HTML page (`fragkit view`) with the
// balls and broken bonds in WebGL, a time slider, the load curve and the fragment table. The
// page's script is viewer/src/viewer.js with three.js, bundled by the build (viewer/); the run's
// data goes into the page as base64 binary arrays, positions quantised to 16 bits.
#pragma once

#include <string>

#include "solver/history/history.h"

namespace fragkit {

struct ViewerPageInfo {
    std::size_t bytes = 0;  ///< the page's size
    int frames = 0;         ///< snapshots the positions come from
    int events = 0;         ///< break events
    double resolution = 0;  ///< the quantised positions' step [m]
};

/// The page's HTML for a history, opening from disk with no server and no network.
std::string viewer_page(const History& h, ViewerPageInfo* info = nullptr);

/// Write the page to `path`; throws std::runtime_error if the file cannot be written.
ViewerPageInfo write_viewer_page(const History& h, const std::string& path);

}  // namespace fragkit
