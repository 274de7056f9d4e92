# Benchmarks (run by hand, never as timed tests).
add_executable(bench_minimal bench_minimal.cpp)
target_link_libraries(bench_minimal PRIVATE engine vkmarch_cli CLI11::CLI11 vkmarch_warnings)
target_compile_definitions(bench_minimal PRIVATE VKMARCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(bench_mesh_minimal bench_mesh_minimal.cpp)
target_link_libraries(bench_mesh_minimal PRIVATE engine CLI11::CLI11 vkmarch_warnings)
target_compile_definitions(bench_mesh_minimal PRIVATE VKMARCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The meshes for tests/bench/mitsuba_compare.py, written by the tests' Assimp exporter.
add_executable(export_mesh export_mesh.cpp ../support/mesh_files.cpp)
target_include_directories(export_mesh PRIVATE "${PROJECT_SOURCE_DIR}/tests")
target_link_libraries(export_mesh PRIVATE engine assimp::assimp vkmarch_warnings)
add_executable(bench_chart bench_chart.cpp)  # tests/bench/peers.py's bar chart
target_link_libraries(bench_chart PRIVATE nlohmann_json::nlohmann_json PkgConfig::PLPLOT vkmarch_warnings)
add_executable(bench_bvh_build bench_bvh_build.cpp)
target_link_libraries(bench_bvh_build PRIVATE engine CLI11::CLI11 vkmarch_warnings)

# vkmarch against Embree 3 on the same mesh scene: built when Debian's libembree-dev is installed.
find_package(embree 3 CONFIG QUIET)
if(embree_FOUND)
  add_executable(embree_compare embree_compare.cpp)
  target_link_libraries(embree_compare PRIVATE engine embree CLI11::CLI11)
  target_compile_definitions(embree_compare PRIVATE VKMARCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(bench_bvh_build PRIVATE embree)
  target_compile_definitions(bench_bvh_build PRIVATE VKMARCH_HAVE_EMBREE)
else()
  message(STATUS "Embree 3 not found: tests/bench/embree_compare is not built (apt install libembree-dev)")
endif()
