# The vocabulary every module shares (types.h, material.h, events.h, laws/): headers only, no
# solver machinery, so the history, analysis and render build without the solver or OpenMP.
add_library(fragkit_vocabulary INTERFACE)
add_library(fragkit::vocabulary ALIAS fragkit_vocabulary)
target_include_directories(fragkit_vocabulary INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(fragkit_vocabulary INTERFACE Eigen3::Eigen fragkit_options)

add_library(fragkit_solver STATIC
  ball_motion.cpp
  bond_lanes.cpp
  bonds.cpp
  isa.cpp
  contact_lanes.cpp
  checkpoint.cpp
  neighbors.cpp
  packing.cpp
  packing_io.cpp
  particles.cpp
  simulation.cpp
  step.cpp
  walls.cpp
  parallel/team.cpp
)
add_library(fragkit::solver ALIAS fragkit_solver)
target_include_directories(fragkit_solver PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fragkit_solver
  PUBLIC fragkit::vocabulary Eigen3::Eigen OpenMP::OpenMP_CXX fragkit_options
  PRIVATE fragkit_warnings)
add_subdirectory(case)
add_subdirectory(history)
add_subdirectory(run)
add_subdirectory(interop)
# The vectorised loops' selects only vectorise if g++ may compute both sides of a branch, which
# floating-point trap semantics forbid. Values are unchanged (no reassociation, no FMA); only
# the FP exception flags, which nothing reads, may differ.
set_source_files_properties(bond_lanes.cpp contact_lanes.cpp ball_motion.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
