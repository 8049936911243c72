utm_library(utm_scenarios scenarios)
protobuf_generate(TARGET utm_scenarios LANGUAGE cpp IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                  PROTOC_OUT_DIR ${PROJECT_BINARY_DIR}/scenarios)
target_link_libraries(utm_scenarios PUBLIC utm_core protobuf::libprotobuf)
