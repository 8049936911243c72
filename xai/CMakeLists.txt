# Explainability library: attribution methods, policy statistics, metrics, report writer.
# The methods work against the abstract xai::PolicyModel; mlp_policy_model.cc adapts the
# production network (utm_policy) to it.
utm_library(utm_xai xai)
target_link_libraries(utm_xai PUBLIC utm_policy nlohmann_json::nlohmann_json)
