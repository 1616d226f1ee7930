cmake_minimum_required(VERSION 3.20)
# C is required: VTK's MPI link interface needs FindMPI's C support (deps.md, pitfall 1).
project(fragkit VERSION 0.2.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FRAGKIT_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(FRAGKIT_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(FRAGKIT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FRAGKIT_VALIDATE "Enable expensive FRAGKIT_VALIDATE checks" OFF)
# Rendering and the fragkit command (which links it). The sanitizer preset turns it off:
# Mesa's EGL/llvmpipe hangs in initialisation under AddressSanitizer (docs/reliability.md).
option(FRAGKIT_WITH_RENDER "Build render/ and the fragkit command" ON)
# -ffp-contract=off keeps g++ from fusing a*b+c into FMA differently in different inlining
# contexts, so results do not depend on how a function happens to be inlined (Box2D does the same).
option(FRAGKIT_DETERMINISTIC "Disable floating-point contraction" ON)
# libFuzzer targets for the case parser and the history reader (clang only; scripts/fuzz.sh).
# Builds the solver, case and history libraries and the fuzzers, nothing else.
option(FRAGKIT_FUZZ "Build the libFuzzer targets in tests/fuzz" OFF)
# `import fragkit` (python/, docs/python.md): a pybind11 module over the same libraries.
option(FRAGKIT_WITH_PYTHON "Build the Python module (needs FRAGKIT_WITH_RENDER)" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)

add_library(fragkit_warnings INTERFACE)
target_compile_options(fragkit_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow=local
                       -Wno-unknown-pragmas)

add_library(fragkit_options INTERFACE)
# sqrt without the errno branch; results are unchanged (IEEE sqrt either way).
target_compile_options(fragkit_options INTERFACE -fno-math-errno)
if(FRAGKIT_DETERMINISTIC)
  target_compile_options(fragkit_options INTERFACE -ffp-contract=off)
endif()
if(FRAGKIT_VALIDATE)
  target_compile_definitions(fragkit_options INTERFACE FRAGKIT_VALIDATE=1)
endif()
if(FRAGKIT_FUZZ)
  target_compile_options(fragkit_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(fragkit_options INTERFACE -fsanitize=address,undefined)
  add_subdirectory(solver)
  add_subdirectory(tests/fuzz)
  return()
endif()
if(FRAGKIT_WITH_PYTHON AND FRAGKIT_WITH_RENDER)
  # The module is a shared object linking the static libraries, so they are position
  # independent; without semantic interposition g++ still inlines and calls them directly.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  target_compile_options(fragkit_options INTERFACE -fno-semantic-interposition)
endif()
if(FRAGKIT_SANITIZE)
  target_compile_options(fragkit_options INTERFACE -fsanitize=address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(fragkit_options INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(solver)
add_subdirectory(analysis)
if(FRAGKIT_WITH_RENDER)
  add_subdirectory(render)
  add_subdirectory(apps)
  if(FRAGKIT_WITH_PYTHON)
    add_subdirectory(python)
  endif()
endif()

if(FRAGKIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FRAGKIT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
