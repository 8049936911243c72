utm_library(utm_policy policy)
protobuf_generate(TARGET utm_policy LANGUAGE cpp IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                  PROTOC_OUT_DIR ${PROJECT_BINARY_DIR}/policy)
target_link_libraries(utm_policy PUBLIC utm_scenarios protobuf::libprotobuf)
