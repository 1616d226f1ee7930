# The only module that links VTK and EGL (deps.md 2b, 3).
find_package(OpenGL REQUIRED COMPONENTS EGL OpenGL)
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonTransforms FiltersSources FiltersCore FiltersGeneral
  RenderingCore RenderingOpenGL2 RenderingFreeType RenderingContextOpenGL2
  ChartsCore ViewsContext2D InteractionStyle IOImage IOXML)
add_library(fragkit_render STATIC egl_context.cpp render.cpp paraview.cpp film.cpp)
add_library(fragkit::render ALIAS fragkit_render)
target_include_directories(fragkit_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fragkit_render PUBLIC fragkit::analysis
  PRIVATE ${VTK_LIBRARIES} OpenGL::EGL OpenGL::OpenGL ${CMAKE_DL_LIBS} fragkit_warnings)
vtk_module_autoinit(TARGETS fragkit_render MODULES ${VTK_LIBRARIES})

# The browser viewer's page (fragkit view): no VTK, only the history and the analysis.
include(${PROJECT_SOURCE_DIR}/viewer/viewer.cmake)
