# libFuzzer targets (clang; the sanitize preset builds the engine with coverage for them):
# tests/fuzz/run.sh SECONDS runs each with its seed corpus and dictionary.
foreach(target scene_fuzzer job_fuzzer mesh_fuzzer)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE engine)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${target} PRIVATE VKMARCH_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endforeach()
