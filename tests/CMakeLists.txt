find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

add_library(vkmarch_test_support STATIC support/gpu_test.cpp support/mesh_files.cpp)
target_include_directories(vkmarch_test_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(vkmarch_test_support PUBLIC engine GTest::gtest PRIVATE vkmarch_warnings assimp::assimp)
target_compile_definitions(vkmarch_test_support PUBLIC VKMARCH_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# CPU-only tests: parsing, placement, planning, shader compilation.
add_executable(unit_tests unit/scene_parser_test.cpp unit/shader_compile_test.cpp unit/shader_interface_test.cpp
  unit/bvh_test.cpp unit/wide_bvh_test.cpp unit/cache_test.cpp unit/bvh_cache_test.cpp
  unit/metrics_test.cpp unit/accumulator_conversion_test.cpp unit/float_image_test.cpp
  unit/mesh_loader_test.cpp unit/large_array_test.cpp unit/held_array_test.cpp unit/driver_filter_test.cpp)
target_link_libraries(unit_tests PRIVATE vkmarch_test_support GTest::gtest_main PRIVATE vkmarch_warnings)
gtest_discover_tests(unit_tests DISCOVERY_TIMEOUT 60)

# GPU tests on lavapipe with validation: intersections, known answers, golden images.
add_executable(gpu_tests unit/intersection_test.cpp image/known_answer_test.cpp image/golden_test.cpp
  image/full_model_test.cpp image/image_texture_test.cpp robustness/extremes_test.cpp unit/sdf_test.cpp
  unit/mesh_test.cpp image/accuracy_test.cpp image/output_buffers_test.cpp
  image/emission_test.cpp robustness/precision_suite_test.cpp unit/device_memory_test.cpp)
target_link_libraries(gpu_tests PRIVATE vkmarch_test_support GTest::gtest_main PkgConfig::OIIO vkmarch_warnings)
# Its reference roots are long double on purpose: clang's -Wdouble-promotion flags every use.
set_source_files_properties(unit/intersection_test.cpp PROPERTIES COMPILE_OPTIONS -Wno-double-promotion)
gtest_discover_tests(gpu_tests DISCOVERY_TIMEOUT 60)

# The CLI as users run it.
add_executable(cli_tests robustness/bad_input_test.cpp robustness/batch_test.cpp robustness/accuracy_cli_test.cpp
  robustness/hardening_test.cpp robustness/command_line_test.cpp robustness/image_outputs_test.cpp
  robustness/model_import_test.cpp robustness/image_library_test.cpp)
target_link_libraries(cli_tests PRIVATE vkmarch_test_support GTest::gtest_main PkgConfig::OIIO vkmarch_warnings)
target_compile_definitions(cli_tests PRIVATE VKMARCH_EXE="$<TARGET_FILE:vkmarch>")
add_dependencies(cli_tests vkmarch)
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60)

# A real single-node Slurm running a job array of `vkmarch batch` (root; skipped otherwise).
add_test(NAME slurm_job_array
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/robustness/slurm_test.sh" "$<TARGET_FILE:vkmarch>"
                 "${PROJECT_SOURCE_DIR}/scenes")
set_tests_properties(slurm_job_array PROPERTIES SKIP_RETURN_CODE 77 RUN_SERIAL TRUE TIMEOUT 180
                     ENVIRONMENT "VKMARCH_VALIDATION=fatal")

# The preview window under Xvfb: converged screenshot == render, resize, hot reload.
add_test(NAME preview_window
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/robustness/preview_test.sh" "$<TARGET_FILE:vkmarch>"
                 "${PROJECT_SOURCE_DIR}/scenes")
set_tests_properties(preview_window PROPERTIES RUN_SERIAL TRUE TIMEOUT 180)

# The engine's folders are layers: every include points to its own folder or a lower layer.
add_test(NAME engine_layering
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/robustness/layering_test.sh" "${PROJECT_SOURCE_DIR}/engine")
# Functions a screen long: none in the engine or the shaders is over 60 lines.
add_test(NAME function_length
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/robustness/function_length_test.sh" 60
                 "${PROJECT_SOURCE_DIR}/engine" "${PROJECT_SOURCE_DIR}/compute")
