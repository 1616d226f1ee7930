// The viewer page's template and its bundled script (viewer/src/page.html and viewer.js with
// three.js), compiled in by the build (viewer/CMakeLists.txt writes viewer_assets.cpp).
#pragma once

namespace fragkit::viewer_assets {
extern const char* const kPage;
extern const char* const kScript;
}  // namespace fragkit::viewer_assets
