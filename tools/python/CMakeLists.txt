# The Python package utmsim (docs/python.md): the compiled core utmsim._core (pybind11) and the
# pure-Python package around it. Built into <build>/python/utmsim, so PYTHONPATH=<build>/python
# imports it; `cmake --install` puts it under UTM_PYTHON_INSTALL_DIR.
set(UTM_PYTHON_INSTALL_DIR "lib/python3/dist-packages"
    CACHE STRING "Install directory of the utmsim package, relative to the prefix")

pybind11_add_module(utmsim_core MODULE NO_EXTRAS
  module.cc hero_env.cc fleet_env.cc checkpoint_policy.cc
  # Helpers of the utm program that the module shares (tools/ has no library of its own).
  ${PROJECT_SOURCE_DIR}/tools/kind_hint.cc ${PROJECT_SOURCE_DIR}/tools/run_summary.cc)
target_link_libraries(utmsim_core PRIVATE utm_experiments utm_training nlohmann_json::nlohmann_json)
target_include_directories(utmsim_core PRIVATE ${PROJECT_SOURCE_DIR})
set(utm_python_dir ${PROJECT_BINARY_DIR}/python/utmsim)
set_target_properties(utmsim_core PROPERTIES OUTPUT_NAME _core
                                             LIBRARY_OUTPUT_DIRECTORY ${utm_python_dir})
configure_file(utmsim/__init__.py ${utm_python_dir}/__init__.py COPYONLY)

install(TARGETS utmsim_core LIBRARY DESTINATION ${UTM_PYTHON_INSTALL_DIR}/utmsim)
install(FILES utmsim/__init__.py DESTINATION ${UTM_PYTHON_INSTALL_DIR}/utmsim)
