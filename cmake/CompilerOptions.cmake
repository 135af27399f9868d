function(rgbdlab_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wno-sign-conversion
    $<$<BOOL:${RGBDLAB_WERROR}>:-Werror>)
  # no fused multiply-adds where a clone's instruction set has them (core/vector_clones.hpp):
  # every clone rounds every operation as the x86-64 baseline does, so all give the same bits
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -ffp-contract=off)
  endif()
  if(NOT RGBDLAB_VECTOR_CLONES)
    target_compile_definitions(${target} PRIVATE RGBDLAB_NO_VECTOR_CLONES)
  endif()
  if(RGBDLAB_SANITIZE)
    # a finding stops the program (and fails its test) instead of printing and going on
    target_compile_options(${target} PRIVATE -fsanitize=${RGBDLAB_SANITIZE} -fno-omit-frame-pointer
                           -fno-sanitize-recover=all)
    target_link_options(${target} PRIVATE -fsanitize=${RGBDLAB_SANITIZE})
  endif()
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})   # "slam/icp.hpp"
endfunction()

# one library per module dir: rgbdlab_<name>, alias rgbdlab::<name>
function(rgbdlab_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(rgbdlab_${name} STATIC ${ARG_SOURCES})
  add_library(rgbdlab::${name} ALIAS rgbdlab_${name})
  target_link_libraries(rgbdlab_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  rgbdlab_target_defaults(rgbdlab_${name})
endfunction()

# one gtest binary per <name>.cpp; BINARY: the test runs the rgbdlab command line, whose path it
# gets as RGBDLAB_BINARY
function(rgbdlab_add_test name)
  cmake_parse_arguments(ARG "BINARY" "" "DEPS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest_main GTest::gmock)
  rgbdlab_target_defaults(${name})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  if(ARG_BINARY)
    target_compile_definitions(${name} PRIVATE RGBDLAB_BINARY="$<TARGET_FILE:rgbdlab>")
    add_dependencies(${name} rgbdlab)
  endif()
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

# one Google Benchmark binary per <name>.cpp
function(rgbdlab_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark)
  rgbdlab_target_defaults(${name})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/benchmarks)
  # ctest runs every benchmark once as a smoke test; real numbers come from a quiet machine
  add_test(NAME ${name}_smoke COMMAND ${name} --benchmark_min_time=0.01
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(${name}_smoke PROPERTIES TIMEOUT 600)
endfunction()
