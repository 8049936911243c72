# TraCI server library: SUMO's wire protocol over an abstract Backend, and the backends over
# the simulator (three-agent scenarios) and over corridor fleets (FleetSim + FleetController,
# hence utm_policy). Linked into the `utm` executable by tools/CMakeLists.txt.
find_package(Threads REQUIRED)
utm_library(utm_traci tools/interop/traci)
target_link_libraries(utm_traci PUBLIC utm_policy Threads::Threads)

if(UTM_BUILD_TESTS)
  set(UTM_TRACI_TEST_DIR ${PROJECT_SOURCE_DIR}/tests/tools/interop/traci CACHE INTERNAL "")

  # Server over the LinearBackend test double, for client tests and benchmarks.
  add_executable(utm_traci_testserver ${UTM_TRACI_TEST_DIR}/testserver_main.cc)
  target_link_libraries(utm_traci_testserver PRIVATE utm_traci)

  # C++ clients over SUMO's libtraci (separate translation units from any libsumo code).
  find_package(SUMO CONFIG QUIET)
  if(TARGET SUMO::libtracicpp)
    add_executable(traci_libtraci_client ${UTM_TRACI_TEST_DIR}/libtraci_client.cc)
    target_link_libraries(traci_libtraci_client PRIVATE utm_core SUMO::libtracicpp)
    add_executable(serve_corridor_libtraci_client
      ${UTM_TRACI_TEST_DIR}/serve_corridor_libtraci_client.cc)
    target_link_libraries(serve_corridor_libtraci_client PRIVATE SUMO::libtracicpp)
    add_executable(traci_libtraci_bench ${UTM_TRACI_TEST_DIR}/libtraci_bench.cc)
    target_link_libraries(traci_libtraci_bench PRIVATE SUMO::libtracicpp)
    target_include_directories(traci_libtraci_bench PRIVATE ${PROJECT_SOURCE_DIR})
    set(UTM_TRACI_LIBTRACI ON CACHE INTERNAL "")
  else()
    message(STATUS "SUMO libtraci not found: libtraci client test disabled")
    set(UTM_TRACI_LIBTRACI OFF CACHE INTERNAL "")
  endif()

  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND AND EXISTS /usr/share/sumo/tools/traci/__init__.py)
    set(UTM_TRACI_PYTHON ${Python3_EXECUTABLE} CACHE INTERNAL "")
  else()
    set(UTM_TRACI_PYTHON "" CACHE INTERNAL "")
  endif()

  # The top level calls enable_testing() after add_subdirectory(tools), and tools/ does not
  # list this folder for ctest, so the client tests are registered at the top level.
  function(utm_traci_register_tests)
    set(env "SUMO_HOME=/usr/share/sumo;PYTHONPATH=/usr/share/sumo/tools")
    if(UTM_TRACI_PYTHON)
      add_test(NAME traci_python_client
        COMMAND ${UTM_TRACI_PYTHON} ${UTM_TRACI_TEST_DIR}/python_client_test.py
                $<TARGET_FILE:utm_traci_testserver>)
      set_tests_properties(traci_python_client PROPERTIES ENVIRONMENT "${env}" TIMEOUT 120)
      add_test(NAME traci_python_multiclient
        COMMAND ${UTM_TRACI_PYTHON} ${UTM_TRACI_TEST_DIR}/python_multiclient_test.py
                $<TARGET_FILE:utm_traci_testserver>)
      set_tests_properties(traci_python_multiclient PROPERTIES ENVIRONMENT "${env}" TIMEOUT 120)
      # Acceptance of corridor serving: corridor_low, 300 steps, the shipped policies.
      add_test(NAME traci_serve_corridor
        COMMAND ${UTM_TRACI_PYTHON} ${UTM_TRACI_TEST_DIR}/serve_corridor_test.py
                --utm $<TARGET_FILE:utm>
                --corridor ${PROJECT_SOURCE_DIR}/scenarios/corridors/corridor_low.pbtxt
                --policy ${PROJECT_SOURCE_DIR}/policy/hero_corridor.ckpt
                --adversary-policy ${PROJECT_SOURCE_DIR}/policy/adversary_phase2.ckpt)
      set_tests_properties(traci_serve_corridor PROPERTIES ENVIRONMENT "${env}" TIMEOUT 300)
    endif()
    if(UTM_TRACI_PYTHON AND UTM_TRACI_LIBTRACI)
      # The same corridor acceptance with SUMO's C++ libtraci as the client.
      add_test(NAME traci_serve_corridor_libtraci
        COMMAND ${UTM_TRACI_PYTHON} ${UTM_TRACI_TEST_DIR}/serve_corridor_test.py
                --utm $<TARGET_FILE:utm>
                --corridor ${PROJECT_SOURCE_DIR}/scenarios/corridors/corridor_low.pbtxt
                --libtraci-client $<TARGET_FILE:serve_corridor_libtraci_client>
                --policy ${PROJECT_SOURCE_DIR}/policy/hero_corridor.ckpt
                --adversary-policy ${PROJECT_SOURCE_DIR}/policy/adversary_phase2.ckpt)
      set_tests_properties(traci_serve_corridor_libtraci PROPERTIES ENVIRONMENT "${env}"
                           TIMEOUT 300)
      # Short run of the client-loop benchmark so it keeps working (figures: docs/traci.md).
      add_test(NAME traci_bench_smoke
        COMMAND ${UTM_TRACI_PYTHON} ${UTM_TRACI_TEST_DIR}/traci_bench.py
                --server $<TARGET_FILE:utm_traci_testserver>
                --libtraci-bench $<TARGET_FILE:traci_libtraci_bench> --steps 100)
      set_tests_properties(traci_bench_smoke PROPERTIES ENVIRONMENT "${env}" TIMEOUT 300)
    endif()
    if(UTM_TRACI_LIBTRACI)
      add_test(NAME traci_libtraci_client
        COMMAND traci_libtraci_client $<TARGET_FILE:utm_traci_testserver>)
      set_tests_properties(traci_libtraci_client PROPERTIES ENVIRONMENT "${env}" TIMEOUT 120)
    endif()
  endfunction()
  cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL utm_traci_register_tests)
endif()
