cmake_minimum_required(VERSION 3.22)
project(rgbdlab VERSION 0.1.0 LANGUAGES C CXX)

# a default build type only when none is given
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(RGBDLAB_WERROR "Treat warnings as errors" OFF)
option(RGBDLAB_BUILD_TESTS "Build the GoogleTest tests" ON)
option(RGBDLAB_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
option(RGBDLAB_VECTOR_CLONES "Compile the hot per-pixel and search loops for AVX2 too (core/vector_clones.hpp)" ON)
set(RGBDLAB_SANITIZE "" CACHE STRING "Sanitizers to enable, e.g. address,undefined")
option(RGBDLAB_FUZZ "Build only the libFuzzer targets of tests/fuzz and what they need (clang)" OFF)

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(Dependencies)
include(CompilerOptions)

# the fuzz build (ci/fuzz.sh): the readers' libraries instrumented for libFuzzer, ASan and UBSan,
# built only as far as the fuzz targets need them
if(RGBDLAB_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RGBDLAB_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(RGBDLAB_SANITIZE "fuzzer-no-link,address,undefined")
  foreach(dir core scenes sim slam evaluation)
    add_subdirectory(${dir} EXCLUDE_FROM_ALL)
  endforeach()
  add_subdirectory(tests/fuzz)
  return()
endif()

add_subdirectory(core)
add_subdirectory(scenes)
add_subdirectory(sim)
add_subdirectory(slam)
add_subdirectory(evaluation)
add_subdirectory(apps)

if(RGBDLAB_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
  add_subdirectory(tests)
endif()
