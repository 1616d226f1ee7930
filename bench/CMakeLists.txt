add_executable(fragkit_bench_step step_bench.cpp)
target_link_libraries(fragkit_bench_step PRIVATE fragkit::solver fragkit_warnings)
target_compile_definitions(fragkit_bench_step PRIVATE FRAGKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
