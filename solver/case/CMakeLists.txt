# Case files: the only code that includes toml++ (a heavy header), in one translation unit.
add_library(fragkit_case STATIC case.cpp)
add_library(fragkit::case ALIAS fragkit_case)
target_link_libraries(fragkit_case PUBLIC fragkit::solver PRIVATE fragkit_warnings)
