find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
# The --json reports and the study, shared with the Python module (python/).
find_package(MPI REQUIRED COMPONENTS CXX)
add_library(fragkit_reports STATIC fragkit/reports.cpp fragkit/study.cpp fragkit/ranks.cpp)
target_include_directories(fragkit_reports PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fragkit_reports PUBLIC fragkit::run fragkit::analysis fragkit::render fragkit::viewer nlohmann_json::nlohmann_json
                      PRIVATE MPI::MPI_CXX fragkit_warnings)
add_executable(fragkit fragkit/main.cpp fragkit/run_command.cpp fragkit/analysis_commands.cpp
               fragkit/render_commands.cpp fragkit/study_command.cpp fragkit/import_commands.cpp)
target_link_libraries(fragkit PRIVATE fragkit_reports fragkit::run fragkit::interop fragkit::analysis fragkit::render fragkit::viewer CLI11::CLI11
                      nlohmann_json::nlohmann_json fragkit_warnings)
# Export the glewInit shim (render/egl_context.cpp) so VTK's GLEW calls resolve to it.
set_target_properties(fragkit PROPERTIES ENABLE_EXPORTS ON)
