find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(fragkit_tests
  solver/bond_law_test.cpp
  solver/ball_motion_test.cpp
  solver/bond_lanes_test.cpp
  solver/contact_law_test.cpp
  solver/contact_lanes_test.cpp
  solver/dynamics_test.cpp
  solver/neighbors_test.cpp
  solver/verlet_test.cpp
  run/case_test.cpp
  run/history_test.cpp
  run/run_test.cpp
  run/interop_test.cpp
  run/reliability_test.cpp
  analysis/analysis_test.cpp
  analysis/modes_test.cpp
)
if(TARGET fragkit_render)
  target_sources(fragkit_tests PRIVATE render/render_test.cpp render/film_test.cpp)
  target_link_libraries(fragkit_tests PRIVATE fragkit::render)
endif()
find_package(HDF5 REQUIRED COMPONENTS C)
target_link_libraries(fragkit_tests PRIVATE fragkit::run fragkit::interop fragkit::analysis hdf5::hdf5 GTest::gtest_main
                      fragkit_warnings)
target_include_directories(fragkit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Export the glewInit shim for VTK (render/egl_context.cpp).
set_target_properties(fragkit_tests PROPERTIES ENABLE_EXPORTS ON)
gtest_discover_tests(fragkit_tests DISCOVERY_TIMEOUT 60)
target_compile_definitions(fragkit_tests PRIVATE FRAGKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(TARGET fragkit)
add_test(NAME cli.end_to_end COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:fragkit>)
add_test(NAME cli.study COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/study_test.sh $<TARGET_FILE:fragkit>)
add_test(NAME cli.study_mpi COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/study_mpi_test.sh $<TARGET_FILE:fragkit>)
add_test(NAME deps.include_direction
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/deps/check_includes.py ${PROJECT_SOURCE_DIR})
# The pair kernels' vector copies exist where g++ builds for x86-64 (solver/isa.h), and are
# vectorised at the release build's -O3.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64"
   AND CMAKE_BUILD_TYPE STREQUAL "Release")
  add_test(NAME deps.kernels_vectorised
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/deps/check_vectorised.py
                   $<TARGET_FILE:fragkit_solver>)
endif()
endif()
if(TARGET _fragkit)
  # Debian's pytest over the module in the build tree, against the fragkit command's --json.
  add_test(NAME python.module
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.module PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;FRAGKIT=$<TARGET_FILE:fragkit>")
  # The worked example of docs/python.md, executed as a user would open it.
  add_test(NAME python.notebook
           COMMAND jupyter-nbconvert --to notebook --execute --ExecutePreprocessor.timeout=300
                   --output-dir ${CMAKE_CURRENT_BINARY_DIR}/notebook ${PROJECT_SOURCE_DIR}/examples/python.ipynb)
  set_tests_properties(python.notebook PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
endif()

# fragkit view's page in headless Chromium, and fragkit animate's films through ffprobe.
if(FRAGKIT_WITH_RENDER)
  foreach(t page:test_view film:test_animate)
    string(REPLACE ":" ";" t ${t})
    list(GET t 0 name)
    list(GET t 1 file)
    add_test(NAME viewer.${name}
             COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/viewer/${file}.py)
    set_tests_properties(viewer.${name} PROPERTIES ENVIRONMENT
      "FRAGKIT=$<TARGET_FILE:fragkit>;VIEWER_NODE_MODULES=${CMAKE_BINARY_DIR}/viewer/node_modules")
  endforeach()
endif()
