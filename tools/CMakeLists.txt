# tools/: the `utm` program (argument wiring, one *_command.cc per sub-command) over the
# tools' libraries: experiments/ (sweep, regression, fleet and decision benchmarks, Table I
# evaluation, XAI explanation run), interop/traci (TraCI server) and interop/cosim (SUMO
# co-simulation, optional) and viewer/ (the 3-D replay page of `utm view`).
add_subdirectory(experiments)
add_subdirectory(interop/traci)
add_subdirectory(interop/cosim)
add_subdirectory(viewer)

file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(utm ${srcs})
target_link_libraries(utm PRIVATE utm_experiments utm_viewer utm_training utm_xai utm_traci
                                  CLI11::CLI11 nlohmann_json::nlohmann_json)
if(UTM_COSIM)
  target_link_libraries(utm PRIVATE utm_cosim)
  target_compile_definitions(utm PRIVATE UTM_HAVE_COSIM=1)
endif()
target_include_directories(utm PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(utm PRIVATE UTM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(UTM_BUILD_PYTHON)
  add_subdirectory(python)
endif()
