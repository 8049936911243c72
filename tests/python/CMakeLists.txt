# pytest suite of the Python module utmsim (tools/python, docs/python.md), one ctest test.
# The tests import the module built into <build>/python and run the built `utm` program.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest"
                RESULT_VARIABLE utm_no_pytest OUTPUT_QUIET ERROR_QUIET)
if(utm_no_pytest)
  message(STATUS "utmsim: no pytest for ${Python3_EXECUTABLE}; the Python tests are not registered")
  return()
endif()
add_test(NAME python_utmsim
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(python_utmsim PROPERTIES
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${PROJECT_BINARY_DIR}/python;UTM_BINARY=$<TARGET_FILE:utm>;UTM_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  TIMEOUT 120)
