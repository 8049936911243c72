#include "tools/experiments/golden.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "tools/experiments/atomic_file.h"
#include "tools/experiments/json_format_version.h"

namespace utm::experiments {

namespace fs = std::filesystem;

Golden readGolden(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(file.string() + ": not JSON: " + e.what());
  }
  checkJsonFormatVersion(j, text.str(), file.string(), kGoldenFormatVersion);
  if (!j.is_object() || !j.contains("metrics") || !j["metrics"].is_object()) {
    throw std::runtime_error(file.string() + ": no \"metrics\" object");
  }
  Golden g;
  try {
    g.scenario = j.value("scenario", "");
    if (j.contains("tolerance")) {
      g.abs_tol = j["tolerance"].value("abs", g.abs_tol);
      g.rel_tol = j["tolerance"].value("rel", g.rel_tol);
    }
    g.metrics = j["metrics"].get<Metrics>();
    if (j.contains("checkpoints")) {
      g.checkpoints = j["checkpoints"].get<std::map<std::string, std::string>>();
    }
    if (j.contains("provenance")) {
      const nlohmann::json& p = j["provenance"];
      g.provenance =
          GoldenProvenance{p.value("reason", ""), p.value("commit", ""), p.value("command", "")};
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  }
  return g;
}

void writeGolden(const fs::path& file, const Golden& golden) {
  nlohmann::json j;
  j["format_version"] = kGoldenFormatVersion;
  j["scenario"] = golden.scenario;
  j["tolerance"] = {{"abs", golden.abs_tol}, {"rel", golden.rel_tol}};
  j["metrics"] = golden.metrics;
  if (!golden.checkpoints.empty()) j["checkpoints"] = golden.checkpoints;
  if (golden.provenance) {
    j["provenance"] = {{"reason", golden.provenance->reason},
                       {"commit", golden.provenance->commit},
                       {"command", golden.provenance->command}};
  }
  writeFileAtomically(file, j.dump(2) + "\n");
}

MetricComparison compareMetrics(const Golden& golden, const Metrics& actual) {
  MetricComparison c;
  for (const auto& [name, want] : golden.metrics) {
    const auto it = actual.find(name);
    if (it == actual.end()) {
      if (c.moved++ == 0) c.first = name + ": missing";
      continue;
    }
    if (!(std::abs(it->second - want) <= golden.abs_tol + golden.rel_tol * std::abs(want))) {
      if (c.moved++ == 0) c.first = fmt::format("{}: {} -> {}", name, want, it->second);
    }
  }
  return c;
}

}  // namespace utm::experiments
