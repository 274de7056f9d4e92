# Benchmarks (run by hand, never as timed tests).
add_executable(bench_minimal bench_minimal.cpp)
target_link_libraries(bench_minimal PRIVATE engine CLI11::CLI11 vkmarch_warnings)
target_compile_definitions(bench_minimal PRIVATE VKMARCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
