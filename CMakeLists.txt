cmake_minimum_required(VERSION 3.25)
project(shoal VERSION 0.1.0 LANGUAGES C CXX)

# ---- Options ------------------------------------------------------------------------------
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SHOAL_WERROR "Treat compiler warnings as errors (CI sets this)" OFF)
option(SHOAL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SHOAL_BUILD_BENCH "Build the Google Benchmark programs" ON)
set(SHOAL_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

add_compile_options(-Wall -Wextra -Wpedantic)
# GCC 12 false positives on std::string concatenation at -O3 (GCC bug 105329, 105651).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-restrict)
endif()
if(SHOAL_WERROR)
  add_compile_options(-Werror)
endif()
if(SHOAL_SANITIZE)
  add_compile_options(-fsanitize=${SHOAL_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${SHOAL_SANITIZE})
  # GCC 12 reports std::regex / std::function internals as maybe-uninitialized when the
  # sanitizers' instrumentation defeats its flow analysis (GCC bug 105562); not our code.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()

# ---- Dependencies (all from Debian packages; see tools/setup.sh) ----------------------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
find_package(CHOLMOD REQUIRED)      # cmake/FindCHOLMOD.cmake (SuiteSparse 5 ships no config)
find_package(HYPRE REQUIRED)        # cmake/FindHYPRE.cmake
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(Bullet MODULE REQUIRED)  # CMake's FindBullet: Debian's BulletConfig has bad paths
find_package(OSMesa REQUIRED)       # cmake/FindOSMesa.cmake
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)
find_package(tomlplusplus REQUIRED)

# ---- Libraries (a DAG: common <- oscillators, field <- engine; field <- render; tools wires) --
foreach(dir common oscillators field engine render)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt")
    add_subdirectory(${dir})
  endif()
endforeach()
add_subdirectory(tools)

if(SHOAL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(SHOAL_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
