# Experiment drivers: the density sweep, the scenario regression (goldens and invariants), the
# fleet step benchmark, the Table I evaluation, the Table II decision benchmark and the XAI
# explanation run behind `utm sweep`, `utm regress`, `utm bench-fleet`, `utm evaluate`,
# `utm bench` and `utm explain`. The commands in tools/ only parse arguments, call this library
# and print.
utm_library(utm_experiments tools/experiments)
target_link_libraries(utm_experiments PUBLIC utm_training utm_xai nlohmann_json::nlohmann_json)
