# The engine library (everything but main) and the thin vkmarch executable.
set(VKMARCH_COMPUTE_DIR "${PROJECT_SOURCE_DIR}/compute")
file(GLOB_RECURSE VKMARCH_SHADER_FILES CONFIGURE_DEPENDS
  "${VKMARCH_COMPUTE_DIR}/*.glsl" "${VKMARCH_COMPUTE_DIR}/*.comp" "${VKMARCH_COMPUTE_DIR}/*.h")
vkmarch_embed_files(OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp" BASE "${VKMARCH_COMPUTE_DIR}"
  NAMESPACE vkm::shaders FILES ${VKMARCH_SHADER_FILES})
vkmarch_embed_files(OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/embedded_scenes.cpp" BASE "${PROJECT_SOURCE_DIR}/scenes"
  NAMESPACE vkm::builtin_scenes FILES "${PROJECT_SOURCE_DIR}/scenes/default.json")

# Every analytic primitive kind's C++ file (scene/kinds/KIND.cpp, one for each entry of
# compute/shared/primitive_kinds.h): a new kind's file is built without an edit here.
file(GLOB VKMARCH_KIND_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/scene/kinds/*.cpp")

add_library(engine STATIC
  ${VKMARCH_KIND_SOURCES}
  core/image.cpp
  core/large_array.cpp
  core/text.cpp
  core/threads.cpp
  core/cpu_vector_width.cpp
  core/warning.cpp
  vulkan/check.cpp
  vulkan/context.cpp
  vulkan/driver_filter.cpp
  vulkan/resources.cpp
  vulkan/upload_batch.cpp
  vulkan/shader_interface.cpp
  vulkan/compute_program.cpp
  vulkan/pipeline_cache_store.cpp
  shader/compiler.cpp
  gpu/layout.cpp
  gpu/gpu_scene.cpp
  scene/json_reader.cpp
  scene/scene_loader.cpp
  scene/camera_fields.cpp
  scene/scene_build.cpp
  scene/model_scene.cpp
  scene/scene_bounds.cpp
  scene/scene_overrides.cpp
  scene/placement.cpp
  scene/camera_relative.cpp
  scene/features.cpp
  scene/image_textures.cpp
  scene/sdf_parse.cpp
  scene/sdf_bounds.cpp
  scene/sdf_emit.cpp
  scene/sdf_evaluate.cpp
  scene/light_shapes.cpp
  scene/quality_preset.cpp
  mesh/mesh_loader.cpp
  mesh/model_extras.cpp
  mesh/mesh_file_checks.cpp
  mesh/mesh_generator.cpp
  mesh/bvh.cpp
  mesh/bvh_sah_build.cpp
  mesh/bvh_morton_build.cpp
  mesh/bvh_wide.cpp
  mesh/bvh_cache.cpp
  gpu/mesh_packing.cpp
  gpu/wide_node.cpp
  render/mesh_buffers.cpp
  render/ray_query_scene.cpp
  render/accumulator_conversion.cpp
  render/dispatch_plan.cpp
  render/scene_buffers.cpp
  render/texture_set.cpp
  render/renderer.cpp
  accuracy/image_metrics.cpp
  accuracy/knobs.cpp
  accuracy/trade.cpp
  accuracy/pareto_plot.cpp
  accuracy/trade_table.cpp
  accuracy/trade_report.cpp
  batch/job.cpp
  batch/batch_runner.cpp
  cache/disk_cache.cpp
  io/atomic_file.cpp
  io/float_image.cpp
  io/image_library.cpp
  io/png_file.cpp
  io/image_reader.cpp
  io/heat_map.cpp
  io/aov_output.cpp
  io/contact_sheet.cpp
  io/video_writer.cpp
  io/image_writer.cpp
  io/step_heat_map.cpp
  io/progress.cpp
  "${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp"
  "${CMAKE_CURRENT_BINARY_DIR}/embedded_scenes.cpp")
target_include_directories(engine PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}" "${VKMARCH_COMPUTE_DIR}")
target_link_libraries(engine
  PUBLIC Vulkan::Vulkan glm::glm nlohmann_json::nlohmann_json
  PRIVATE vkmarch_warnings Threads::Threads glslang::glslang glslang::SPIRV
          glslang::glslang-default-resource-limits PkgConfig::SPIRV_CROSS PkgConfig::XXHASH PkgConfig::PNG PkgConfig::PLPLOT assimp::assimp TBB::tbb
          ${CMAKE_DL_LIBS})
target_compile_definitions(engine PUBLIC GLM_FORCE_XYZW_ONLY)

# OpenImageIO behind io/image_library.h: a module of its own, beside the executable (installed in
# LIBDIR/vkmarch), that the engine loads on first use (see that header for why). The build tree's
# copy is the loader's last resort, for the tests and benchmarks that run from there.
add_library(vkmarch_image_io MODULE
  image_module/oiio_files.cpp
  image_module/oiio_algorithms.cpp
  image_module/module_entry.cpp)
target_include_directories(vkmarch_image_io PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(vkmarch_image_io PRIVATE vkmarch_warnings PkgConfig::OIIO)
set_target_properties(vkmarch_image_io PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}"
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
add_dependencies(engine vkmarch_image_io)
set_source_files_properties(io/image_library.cpp PROPERTIES
  COMPILE_DEFINITIONS "VKMARCH_IMAGE_LIBRARY_BUILD_PATH=\"$<TARGET_FILE:vkmarch_image_io>\"")

add_library(vkmarch_cli STATIC
  cli/common_options.cpp
  cli/number_checks.cpp
  cli/device_option.cpp
  cli/shard_option.cpp
  cli/set_option.cpp
  cli/stats_json.cpp
  cli/render_command.cpp
  cli/bench_command.cpp
  cli/devices_command.cpp
  cli/batch_command.cpp
  cli/preview_command.cpp
  cli/compare_command.cpp
  cli/trade_command.cpp
  cli/setting_choice.cpp
  cli/suggestions.cpp
  preview/swapchain.cpp
  preview/camera_controller.cpp
  preview/help_overlay.cpp
  preview/preview_window.cpp
  preview/preview_app.cpp)
target_link_libraries(vkmarch_cli PUBLIC engine CLI11::CLI11 PRIVATE vkmarch_warnings glfw PkgConfig::IMGUI)
target_compile_definitions(vkmarch_cli PRIVATE VKMARCH_VERSION="${PROJECT_VERSION}")
target_compile_definitions(engine PRIVATE VKMARCH_VERSION="${PROJECT_VERSION}")

add_executable(vkmarch cli/main.cpp)
target_link_libraries(vkmarch PRIVATE vkmarch_cli vkmarch_warnings)
target_compile_definitions(vkmarch PRIVATE VKMARCH_VERSION="${PROJECT_VERSION}")
set_target_properties(vkmarch PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
if(VKMARCH_FUZZ)
  # libFuzzer's coverage slows hot numeric loops about 4x and guides no fuzz target there: without
  # it in the BVH builder, the mesh generator and the mesh packer, the 2.9M-triangle mesh test
  # takes 21 s, not 80 s, in the sanitize build.
  set_source_files_properties(mesh/bvh.cpp mesh/bvh_sah_build.cpp mesh/bvh_morton_build.cpp
    mesh/bvh_wide.cpp mesh/mesh_generator.cpp gpu/mesh_packing.cpp gpu/wide_node.cpp
    PROPERTIES COMPILE_OPTIONS -fno-sanitize=fuzzer-no-link)
endif()

# cmake --install BUILD [--prefix DIR]: the binary (shaders and the shipped scenes are embedded in
# it) with its image module in LIBDIR/vkmarch, and the shader sources and scenes for reading, editing
# (VKMARCH_SHADER_DIR=PREFIX/share/vkmarch/compute reads shaders from disk) and as examples.
include(GNUInstallDirs)
install(TARGETS vkmarch RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
install(TARGETS vkmarch_image_io LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}/vkmarch")
file(RELATIVE_PATH VKMARCH_IMAGE_LIBRARY_FROM_BINDIR "/${CMAKE_INSTALL_BINDIR}" "/${CMAKE_INSTALL_LIBDIR}/vkmarch")
set_property(SOURCE io/image_library.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  "VKMARCH_IMAGE_LIBRARY_FROM_BINDIR=\"${VKMARCH_IMAGE_LIBRARY_FROM_BINDIR}\"")
install(DIRECTORY "${VKMARCH_COMPUTE_DIR}/" DESTINATION "${CMAKE_INSTALL_DATADIR}/vkmarch/compute")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/scenes/" DESTINATION "${CMAKE_INSTALL_DATADIR}/vkmarch/scenes")
