# Readers of other DEM codes' output (YADE, LAMMPS) into fragkit histories.
add_library(fragkit_interop STATIC interop.cpp)
add_library(fragkit::interop ALIAS fragkit_interop)
target_link_libraries(fragkit_interop PUBLIC fragkit::history fragkit::solver PRIVATE fragkit_warnings)
