# The viewer's script: viewer/src/viewer.js and three.js (versions pinned by package-lock.json)
# bundled by esbuild into one file, then compiled into fragkit with the page template. npm runs
# in the build tree, so the source tree gets no node_modules. Included from render/.
find_program(FRAGKIT_NPM npm)
find_program(FRAGKIT_NODE NAMES node nodejs)
if(NOT FRAGKIT_NPM OR NOT FRAGKIT_NODE)
  message(FATAL_ERROR "fragkit view needs Node.js and npm at build time to bundle three.js: "
                      "install them (bash scripts/deps.sh does)")
endif()
set(viewer_src ${PROJECT_SOURCE_DIR}/viewer)
set(viewer_bin ${CMAKE_BINARY_DIR}/viewer)
# npm ci runs in the copy of the package, so its folder exists before the build.
file(MAKE_DIRECTORY ${viewer_bin})
add_custom_command(
  OUTPUT ${viewer_bin}/node_modules/.package-lock.json
  COMMAND ${CMAKE_COMMAND} -E copy ${viewer_src}/package.json ${viewer_src}/package-lock.json ${viewer_bin}
  # --ignore-scripts: esbuild's postinstall only checks its binary, which npm's platform
  # package already provides.
  COMMAND ${FRAGKIT_NPM} ci --ignore-scripts --no-audit --no-fund --loglevel=error
  WORKING_DIRECTORY ${viewer_bin}
  DEPENDS ${viewer_src}/package.json ${viewer_src}/package-lock.json
  COMMENT "viewer: npm ci (three.js, esbuild)"
  VERBATIM)
add_custom_command(
  OUTPUT ${viewer_bin}/bundle.js
  COMMAND ${CMAKE_COMMAND} -E copy ${viewer_src}/src/viewer.js ${viewer_bin}/src/viewer.js
  COMMAND ${viewer_bin}/node_modules/.bin/esbuild ${viewer_bin}/src/viewer.js --bundle --minify
          --format=iife --target=es2020 --legal-comments=none --log-level=warning
          --outfile=${viewer_bin}/bundle.js
  DEPENDS ${viewer_src}/src/viewer.js ${viewer_bin}/node_modules/.package-lock.json
  COMMENT "viewer: esbuild bundle.js"
  VERBATIM)
add_custom_command(
  OUTPUT ${viewer_bin}/viewer_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DPAGE=${viewer_src}/src/page.html -DSCRIPT=${viewer_bin}/bundle.js
          -DOUT=${viewer_bin}/viewer_assets.cpp -P ${viewer_src}/embed.cmake
  DEPENDS ${viewer_src}/src/page.html ${viewer_bin}/bundle.js ${viewer_src}/embed.cmake
  COMMENT "viewer: embed the page and its script"
  VERBATIM)
add_library(fragkit_viewer STATIC ${PROJECT_SOURCE_DIR}/render/viewer_page.cpp ${viewer_bin}/viewer_assets.cpp)
add_library(fragkit::viewer ALIAS fragkit_viewer)
target_include_directories(fragkit_viewer PUBLIC ${PROJECT_SOURCE_DIR})
find_package(nlohmann_json REQUIRED)
target_link_libraries(fragkit_viewer PUBLIC fragkit::analysis PRIVATE nlohmann_json::nlohmann_json fragkit_warnings)
