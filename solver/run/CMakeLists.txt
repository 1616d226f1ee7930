add_library(fragkit_run STATIC run.cpp calibrate.cpp)
add_library(fragkit::run ALIAS fragkit_run)
target_link_libraries(fragkit_run PUBLIC fragkit::case fragkit::history PRIVATE fragkit_warnings)
