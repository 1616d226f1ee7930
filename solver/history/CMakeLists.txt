# The fracture-history format: the only code that links HDF5.
find_package(HDF5 REQUIRED COMPONENTS C)
add_library(fragkit_history STATIC history.cpp)
add_library(fragkit::history ALIAS fragkit_history)
target_link_libraries(fragkit_history PUBLIC fragkit::vocabulary PRIVATE hdf5::hdf5 fragkit_warnings)
