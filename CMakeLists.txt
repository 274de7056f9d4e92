cmake_minimum_required(VERSION 3.25)
project(vkmarch VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(VKMARCH_BUILD_TESTS "Build the test suite" ON)
option(VKMARCH_BUILD_BENCH "Build the benchmarks in tests/bench" ON)
option(VKMARCH_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; the sanitize preset)" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(Warnings)
include(EmbedFiles)

find_package(Threads REQUIRED)          # glslang's config needs Threads::Threads first
find_package(glslang CONFIG REQUIRED)
find_package(Vulkan REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(glfw3 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(assimp CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)        # parallel BVH builds and mesh packing
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)  # its CMake config is broken on Debian 12
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)   # the disk cache's fingerprints
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)         # PNG outputs, without loading OpenImageIO
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot-c++)   # the speed/accuracy plots
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)         # the preview's help overlay
pkg_check_modules(SPIRV_CROSS REQUIRED IMPORTED_TARGET spirv-cross-c-shared)  # shader interface reflection

add_subdirectory(engine)

if(VKMARCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VKMARCH_BUILD_BENCH)
  add_subdirectory(tests/bench)
endif()
if(VKMARCH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
