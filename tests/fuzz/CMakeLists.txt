# libFuzzer targets (docs/reliability.md, "Fuzzing"): built by scripts/fuzz.sh with clang.
find_package(HDF5 REQUIRED COMPONENTS C)
foreach(target fuzz_case fuzz_history)
  add_executable(${target} ${target}.cpp)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_case PRIVATE fragkit::case)
# HDF5 directly too: the target checks that the reader leaves no object open.
target_link_libraries(fuzz_history PRIVATE fragkit::history hdf5::hdf5)
