add_executable(fragkit fragkit/main.cpp)
target_link_libraries(fragkit PRIVATE fragkit::solver fragkit_warnings)
