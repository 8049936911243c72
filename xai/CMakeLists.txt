# Explainability library: attribution methods, policy statistics, metrics, report writer.
# It works against the abstract xai::PolicyModel, so it needs no other project library; the
# adapter from policy::Mlp lives with its user (tools/) or is added here at integration.
utm_library(utm_xai xai)
target_link_libraries(utm_xai PUBLIC nlohmann_json::nlohmann_json)
