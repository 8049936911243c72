find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
include(GoogleTest)

# One test binary per library; tests mirror the source tree (utm/x.cc -> tests/utm/x_test.cc).
function(utm_test_suite name dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cc)
  if(NOT srcs)
    return()
  endif()
  add_executable(${name} ${srcs})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    UTM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" UTM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

utm_test_suite(utm_core_tests utm utm_core)
utm_test_suite(utm_scenarios_tests scenarios utm_scenarios)
utm_test_suite(utm_policy_tests policy utm_policy)
utm_test_suite(utm_training_tests training utm_training)
utm_test_suite(utm_xai_tests xai utm_xai)
utm_test_suite(utm_tools_tests tools utm_training utm_xai nlohmann_json::nlohmann_json)
if(TARGET utm_tools_tests)
  # tests/tools/cli_test.cc runs the real `utm` program.
  target_compile_definitions(utm_tools_tests PRIVATE UTM_BINARY="$<TARGET_FILE:utm>")
  add_dependencies(utm_tools_tests utm)
  # Unit-tested pieces of the utm program itself.
  target_sources(utm_tools_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools/data_paths.cc
                                         ${PROJECT_SOURCE_DIR}/tools/fcd_explainer.cc
                                         ${PROJECT_SOURCE_DIR}/tools/kind_hint.cc
                                         ${PROJECT_SOURCE_DIR}/tools/loaded_scenario.cc)
  # cli_test.cc expects `utm validate` to check co-simulation files when utm links the cosim.
  if(UTM_COSIM)
    target_compile_definitions(utm_tools_tests PRIVATE UTM_HAVE_COSIM=1)
  endif()
endif()

# Google Benchmark programs: one per file under tests/bench (not in sanitizer builds).
if(UTM_BUILD_BENCHMARKS)
  file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*_bench.cc)
endif()
foreach(src ${bench_srcs})
  get_filename_component(bn ${src} NAME_WE)
  add_executable(${bn} ${src})
  target_link_libraries(${bn} PRIVATE utm_training utm_xai benchmark::benchmark)
  target_compile_definitions(${bn} PRIVATE UTM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
utm_test_suite(utm_experiments_tests tools/experiments utm_experiments)
utm_test_suite(utm_viewer_tests tools/viewer utm_viewer)
# The `utm view` page in headless Chromium: loads without console errors, drones move between
# two times (tests/tools/viewer/view_chromium_test.sh; skipped without chromium or the bundle).
if(TARGET utm)
  add_test(NAME viewer_chromium
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/viewer/view_chromium_test.sh
                   $<TARGET_FILE:utm> ${PROJECT_SOURCE_DIR})
  set_tests_properties(viewer_chromium PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 90)
  # `utm view` on bad input: exit codes, located messages, no page.
  add_test(NAME viewer_cli
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/viewer/view_cli_test.sh
                   $<TARGET_FILE:utm> ${PROJECT_SOURCE_DIR})
endif()
if(TARGET utm_traci)
  utm_test_suite(utm_traci_tests tools/interop/traci utm_traci)
endif()

# Batch scenario regression (docs/corridors.md): every scenario under scenarios/regression
# against its golden metrics.
if(TARGET utm)
  add_test(NAME regression_suite
           COMMAND utm regress ${PROJECT_SOURCE_DIR}/scenarios/regression)
  set_tests_properties(regression_suite PROPERTIES TIMEOUT 120)
endif()

# pytest suite of the Python module (tests/python).
if(UTM_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# Fuzz targets (docs/fuzzing.md): replay tests of their regression inputs and seeds in every
# build, the libFuzzer programs themselves with UTM_BUILD_FUZZERS.
add_subdirectory(fuzz)
