# `import fragkit`: the native module _fragkit and the package around it, laid out in the build
# tree as an importable package (PYTHONPATH=build/release/python) and installed where Debian's
# python3 finds it (cmake --install).
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
# NO_EXTRAS: no link-time optimisation (a minute of serial linking on 2 cores for nothing).
pybind11_add_module(_fragkit MODULE NO_EXTRAS _fragkit.cpp)
target_link_libraries(_fragkit PRIVATE fragkit_reports fragkit::run fragkit::analysis fragkit::render fragkit_warnings)
set(FRAGKIT_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/fragkit)
set_target_properties(_fragkit PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${FRAGKIT_PYTHON_DIR})
configure_file(fragkit/__init__.py ${FRAGKIT_PYTHON_DIR}/__init__.py COPYONLY)
# Where Debian's python3 looks: /usr/lib/python3/dist-packages under the prefix /usr, and
# lib/python3.X/dist-packages under /usr/local (the default) and other prefixes.
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(FRAGKIT_PYTHON_INSTALL lib/python3/dist-packages/fragkit)
else()
  set(FRAGKIT_PYTHON_INSTALL lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages/fragkit)
endif()
install(TARGETS _fragkit LIBRARY DESTINATION ${FRAGKIT_PYTHON_INSTALL})
install(FILES fragkit/__init__.py DESTINATION ${FRAGKIT_PYTHON_INSTALL})
