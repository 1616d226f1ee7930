find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
add_executable(fragkit fragkit/main.cpp fragkit/run_command.cpp fragkit/analysis_commands.cpp
               fragkit/render_commands.cpp fragkit/study.cpp fragkit/import_commands.cpp)
target_link_libraries(fragkit PRIVATE fragkit::run fragkit::interop fragkit::analysis fragkit::render CLI11::CLI11
                      nlohmann_json::nlohmann_json fragkit_warnings)
# Export the glewInit shim (render/egl_context.cpp) so VTK's GLEW calls resolve to it.
set_target_properties(fragkit PROPERTIES ENABLE_EXPORTS ON)
