# Co-simulation with SUMO (owned by the interop helper): the lockstep delivery co-simulation
# over an abstract ground simulation, and its SUMO link through libtraci (a separate
# translation unit from any libsumo code). Linked into `utm` by tools/CMakeLists.txt.
find_package(SUMO CONFIG QUIET)
if(NOT TARGET SUMO::libtracicpp)
  message(STATUS "SUMO libtraci not found: `utm cosim` disabled")
  set(UTM_COSIM OFF CACHE INTERNAL "")
  return()
endif()
set(UTM_COSIM ON CACHE INTERNAL "")

file(GLOB cosim_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER cosim_srcs EXCLUDE REGEX "_libsumo\\.cc$")
add_library(utm_cosim STATIC ${cosim_srcs} ${CMAKE_CURRENT_SOURCE_DIR}/cosim.proto)
protobuf_generate(TARGET utm_cosim LANGUAGE cpp IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                  PROTOC_OUT_DIR ${PROJECT_BINARY_DIR}/tools/interop/cosim)
target_include_directories(utm_cosim PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}>)
target_link_libraries(utm_cosim PUBLIC utm_traci protobuf::libprotobuf SUMO::libtracicpp)

if(UTM_BUILD_TESTS)
  set(UTM_COSIM_TEST_DIR ${PROJECT_SOURCE_DIR}/tests/tools/interop/cosim CACHE INTERNAL "")
  set(UTM_INTEROP_TRACI_DIR ${PROJECT_SOURCE_DIR}/tests/tools/interop/traci CACHE INTERNAL "")
  find_package(GTest REQUIRED)
  file(GLOB cosim_tests CONFIGURE_DEPENDS ${UTM_COSIM_TEST_DIR}/*_test.cc)
  if(cosim_tests)
    add_executable(utm_cosim_tests ${cosim_tests})
    target_link_libraries(utm_cosim_tests PRIVATE utm_cosim utm_traci GTest::gtest_main)
    target_compile_definitions(utm_cosim_tests PRIVATE UTM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
  # C++ libtraci client of `utm serve`.
  if(EXISTS ${UTM_INTEROP_TRACI_DIR}/serve_libtraci_client.cc)
    add_executable(serve_libtraci_client ${UTM_INTEROP_TRACI_DIR}/serve_libtraci_client.cc)
    target_link_libraries(serve_libtraci_client PRIVATE SUMO::libtracicpp)
  endif()
  # Per-step cost of driving SUMO in-process (libsumo) vs over TCP (libtraci): two TUs.
  if(TARGET SUMO::libsumocpp AND EXISTS ${UTM_COSIM_TEST_DIR}/step_bench_main.cc)
    add_executable(cosim_step_bench ${UTM_COSIM_TEST_DIR}/step_bench_main.cc
                   ${UTM_COSIM_TEST_DIR}/step_bench_libsumo.cc
                   ${UTM_COSIM_TEST_DIR}/step_bench_libtraci.cc)
    target_link_libraries(cosim_step_bench PRIVATE utm_cosim SUMO::libsumocpp SUMO::libtracicpp)
  endif()

  # Registered at the top level (enable_testing() runs after tools/ is added).
  function(utm_interop_register_tests)
    set(env "SUMO_HOME=/usr/share/sumo;PYTHONPATH=/usr/share/sumo/tools")
    if(TARGET utm_cosim_tests)
      # One ctest entry (gtest_discover_tests only works in the target's own directory).
      add_test(NAME utm_cosim_tests COMMAND utm_cosim_tests)
      set_tests_properties(utm_cosim_tests PROPERTIES TIMEOUT 120)
    endif()
    set(py "")
    find_package(Python3 COMPONENTS Interpreter QUIET)
    if(Python3_Interpreter_FOUND AND EXISTS /usr/share/sumo/tools/traci/__init__.py)
      set(py ${Python3_EXECUTABLE})
    endif()
    if(py)
      add_test(NAME interop_serve_python
        COMMAND ${py} ${UTM_INTEROP_TRACI_DIR}/serve_python_test.py --utm $<TARGET_FILE:utm>
                --scenario ${PROJECT_SOURCE_DIR}/scenarios/stock/scenario1.pbtxt)
      set_tests_properties(interop_serve_python PROPERTIES ENVIRONMENT "${env}" TIMEOUT 120)
      add_test(NAME interop_serve_libtraci
        COMMAND ${py} ${UTM_INTEROP_TRACI_DIR}/serve_python_test.py --utm $<TARGET_FILE:utm>
                --scenario ${PROJECT_SOURCE_DIR}/scenarios/stock/scenario1.pbtxt
                --libtraci-client $<TARGET_FILE:serve_libtraci_client>)
      set_tests_properties(interop_serve_libtraci PROPERTIES ENVIRONMENT "${env}" TIMEOUT 120)
      add_test(NAME interop_fcd_traceexporter
        COMMAND ${py} ${UTM_COSIM_TEST_DIR}/fcd_traceexporter_test.py --utm $<TARGET_FILE:utm>
                --scenario ${PROJECT_SOURCE_DIR}/scenarios/stock/phase2.pbtxt)
      set_tests_properties(interop_fcd_traceexporter PROPERTIES ENVIRONMENT "${env}" TIMEOUT 120)
      add_test(NAME interop_cosim_sumo
        COMMAND ${py} ${UTM_COSIM_TEST_DIR}/cosim_sumo_test.py --utm $<TARGET_FILE:utm>
                --scenario ${PROJECT_SOURCE_DIR}/scenarios/cosim/delivery.cosim.pbtxt)
      set_tests_properties(interop_cosim_sumo PROPERTIES ENVIRONMENT "${env}" TIMEOUT 180)
      add_test(NAME interop_cosim_corridor
        COMMAND ${py} ${UTM_COSIM_TEST_DIR}/cosim_corridor_test.py --utm $<TARGET_FILE:utm>
                --corridor ${PROJECT_SOURCE_DIR}/scenarios/corridors/corridor_low.pbtxt
                --sumo-cfg ${PROJECT_SOURCE_DIR}/scenarios/cosim/delivery.sumocfg)
      set_tests_properties(interop_cosim_corridor PROPERTIES ENVIRONMENT "${env}" TIMEOUT 300)
      add_test(NAME interop_serve_bench_smoke
        COMMAND ${py} ${UTM_INTEROP_TRACI_DIR}/serve_bench.py --utm $<TARGET_FILE:utm>
                --steps 100)
      set_tests_properties(interop_serve_bench_smoke PROPERTIES ENVIRONMENT "${env}" TIMEOUT 300)
    endif()
  endfunction()
  cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL utm_interop_register_tests)
endif()
