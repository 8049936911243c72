# Fuzz targets (docs/fuzzing.md): one file per target, each defining LLVMFuzzerTestOneInput over
# a real entry point. With UTM_BUILD_FUZZERS (clang) every target is a libFuzzer program
# <target>_fuzzer; in every build each target is also linked with replay_main.cc into
# <target>_replay, and the ctest fuzz_replay_<target> feeds it every committed regression input
# (regressions/<target>/, when there is one) and the target's seeds, so each finding stays fixed under gcc and
# under the ASan CI pass.
set(utm_fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(utm_data ${PROJECT_SOURCE_DIR}/tests/data/scenarios)

# target name -> libraries; seed folders (also replayed) per target.
set(utm_fuzz_targets scenario_loader corridor_loader checkpoint_reader octomap_reader
                     traci_command)
set(scenario_loader_libs utm_scenarios)
set(scenario_loader_seeds ${utm_data}/good ${utm_data}/bad ${utm_data}/bad_run
                          ${PROJECT_SOURCE_DIR}/scenarios/stock)
set(corridor_loader_libs utm_scenarios)
set(corridor_loader_seeds ${utm_data}/bad_corridor ${PROJECT_SOURCE_DIR}/scenarios/corridors)
set(checkpoint_reader_libs utm_policy)
set(checkpoint_reader_seeds ${utm_fuzz_dir}/seeds/checkpoint_reader ${utm_data}/good/fixtures
                            ${utm_data}/bad_run/fixtures)
set(octomap_reader_libs utm_core)
set(octomap_reader_seeds ${utm_data}/good/fixtures ${utm_data}/bad/fixtures)
set(traci_command_libs utm_traci)
set(traci_command_seeds ${utm_fuzz_dir}/seeds/traci_command)

foreach(t ${utm_fuzz_targets})
  set(regressions ${utm_fuzz_dir}/regressions/${t})
  if(UTM_BUILD_FUZZERS)
    add_executable(${t}_fuzzer ${t}_fuzzer.cc)
    target_link_libraries(${t}_fuzzer PRIVATE ${${t}_libs})
    target_link_options(${t}_fuzzer PRIVATE -fsanitize=fuzzer)
    target_compile_definitions(${t}_fuzzer PRIVATE UTM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
  if(UTM_BUILD_TESTS)
    add_executable(${t}_replay ${t}_fuzzer.cc replay_main.cc)
    target_link_libraries(${t}_replay PRIVATE ${${t}_libs})
    target_compile_definitions(${t}_replay PRIVATE UTM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    set(inputs ${${t}_seeds})
    if(EXISTS ${regressions})
      list(PREPEND inputs ${regressions})
    endif()
    add_test(NAME fuzz_replay_${t} COMMAND ${t}_replay ${inputs})
    set_tests_properties(fuzz_replay_${t} PROPERTIES TIMEOUT 120)
  endif()
endforeach()
