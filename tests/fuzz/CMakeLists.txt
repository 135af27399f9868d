# libFuzzer targets of the readers that a user's file reaches (docs/bad_input.md, "Fuzzing").
# In the fuzz build (RGBDLAB_FUZZ=ON, clang; ci/fuzz.sh) each target is a libFuzzer binary in
# build-fuzz/fuzz/, with build-fuzz/fuzz/<target>.seeds listing its seed inputs. In every other
# build each is a replay binary that ctest runs over the same seeds and the crash inputs kept in
# regressions/<target>/, so a fixed crash stays fixed in the plain and the sanitizer build.
function(rgbdlab_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "DEPS;SEEDS;REPLAY_SEEDS" ${ARGN})
  # seeds: the committed ones of seeds/<target>/ and the shipped files of the format
  set(inputs)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${name})
    list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${name})
  endif()
  foreach(pattern ${ARG_SEEDS})
    file(GLOB found ${PROJECT_SOURCE_DIR}/${pattern})
    list(APPEND inputs ${found})
  endforeach()
  if(RGBDLAB_FUZZ)
    add_executable(${name} ${name}.cpp)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    list(JOIN inputs "\n" lines)
    file(WRITE ${PROJECT_BINARY_DIR}/fuzz/${name}.seeds "${lines}\n")
  else()
    add_executable(${name} ${name}.cpp replay_main.cpp)
    foreach(pattern ${ARG_REPLAY_SEEDS})
      file(GLOB found ${PROJECT_SOURCE_DIR}/${pattern})
      list(APPEND inputs ${found})
    endforeach()
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
      list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    endif()
    add_test(NAME ${name}_replay COMMAND ${name} ${inputs} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endif()
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  rgbdlab_target_defaults(${name})
  target_compile_definitions(${name} PRIVATE RGBDLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endfunction()

rgbdlab_add_fuzz_target(fuzz_scenario_yaml DEPS rgbdlab::sim
  SEEDS scenes/scenarios/*.yaml)
# the shipped scenes take 45-115 s each to build under the fuzzer's instrumentation: the fuzzer
# starts from a small scene, the replay (plain and sanitizer builds) reads the shipped ones too
rgbdlab_add_fuzz_target(fuzz_scene_yaml DEPS rgbdlab::scenes REPLAY_SEEDS scenes/*.yaml)
rgbdlab_add_fuzz_target(fuzz_pipeline_yaml DEPS rgbdlab::slam_pipeline SEEDS slam/configs/*.yaml)
rgbdlab_add_fuzz_target(fuzz_sweep_yaml DEPS rgbdlab::evaluation_sweep
  SEEDS evaluation/studies/*.yaml)
rgbdlab_add_fuzz_target(fuzz_calibration_yaml DEPS rgbdlab::core)
rgbdlab_add_fuzz_target(fuzz_tum_trajectory DEPS rgbdlab::core)
rgbdlab_add_fuzz_target(fuzz_kitti_trajectory DEPS rgbdlab::core)
rgbdlab_add_fuzz_target(fuzz_image_list DEPS rgbdlab::core)
rgbdlab_add_fuzz_target(fuzz_depth_png DEPS rgbdlab::core)
rgbdlab_add_fuzz_target(fuzz_label_png DEPS rgbdlab::core)
rgbdlab_add_fuzz_target(fuzz_ply DEPS rgbdlab::core)
rgbdlab_add_fuzz_target(fuzz_obj_mesh DEPS rgbdlab::scenes)
rgbdlab_add_fuzz_target(fuzz_frames_csv DEPS rgbdlab::evaluation_evaluate)
