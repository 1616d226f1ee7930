find_package(CGAL REQUIRED)
add_library(fragkit_analysis STATIC
  crack_data_io.cpp
  crack_modes.cpp
  criteria.cpp
  fragments.cpp
  hull.cpp
  instant.cpp
)
add_library(fragkit::analysis ALIAS fragkit_analysis)
target_include_directories(fragkit_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fragkit_analysis PUBLIC fragkit::history PRIVATE fragkit_warnings)
# CGAL only where the hull is computed: its headers are heavy and it adds -frounding-math.
target_link_libraries(fragkit_analysis PRIVATE CGAL::CGAL)
