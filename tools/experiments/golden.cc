#include "tools/experiments/golden.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "tools/experiments/atomic_file.h"
#include "tools/experiments/json_format_version.h"
#include "tools/experiments/json_text.h"

namespace utm::experiments {

namespace fs = std::filesystem;

namespace {

// `FILE:LINE:COL: error: not JSON: DETAIL` at the parser's byte position (1-based), DETAIL being
// the parser's reason with bytes outside printable ASCII as \xHH (an ill-formed UTF-8 byte is
// echoed in it).
std::string parseErrorMessage(const std::string& file, const std::string& text,
                              const nlohmann::json::parse_error& e) {
  const std::size_t at = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
  int line = 1, column = 1;
  for (std::size_t i = 0; i < at; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  std::string reason = e.what();
  const std::size_t colon = reason.find(": ", reason.find("parse error"));
  if (colon != std::string::npos) reason = reason.substr(colon + 2);
  std::string detail;
  for (const char c : reason) {
    const auto u = static_cast<unsigned char>(c);
    detail += u >= 0x20 && u < 0x7f ? std::string(1, c) : fmt::format("\\x{:02x}", u);
  }
  return fmt::format("{}:{}:{}: error: not JSON: {}", file, line, column, detail);
}

}  // namespace

Golden readGolden(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(parseErrorMessage(file.string(), text.str(), e));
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
  writeFileAtomically(file, jsonText(j) + "\n");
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
