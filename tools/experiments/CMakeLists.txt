# Experiment drivers: the density sweep, the scenario regression (goldens and invariants) and
# the fleet step benchmark behind `utm sweep`, `utm regress` and `utm bench-fleet`. The
# commands in tools/ only parse arguments, call this library and print.
utm_library(utm_experiments tools/experiments)
target_link_libraries(utm_experiments PUBLIC utm_xai nlohmann_json::nlohmann_json)
