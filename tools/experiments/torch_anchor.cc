#include "tools/experiments/torch_anchor.h"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "policy/categorical.h"

namespace utm::experiments {
namespace {

namespace fs = std::filesystem;

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// The network, the normaliser's float transform (as Normalizer computes it) and the
// observations, in the layout tools/torch_anchor.py reads.
nlohmann::json modelJson(const policy::Actor& actor,
                         const std::vector<std::vector<float>>& observations) {
  const policy::Normalizer& norm = actor.normalizer();
  const std::vector<double> var = norm.variance();
  nlohmann::json m;
  m["clip"] = static_cast<float>(norm.clip());
  for (int i = 0; i < norm.dim(); ++i) {
    m["shift"].push_back(static_cast<float>(norm.mean()[i]));
    m["scale"].push_back(static_cast<float>(1.0 / std::sqrt(var[i] + norm.eps())));
  }
  const policy::Mlp<float>& net = actor.policy();
  for (int l = 0; l < net.numLayers(); ++l) {
    const auto w = net.weight(l);
    nlohmann::json layer;
    for (Eigen::Index r = 0; r < w.rows(); ++r) {
      nlohmann::json row = nlohmann::json::array();
      for (Eigen::Index c = 0; c < w.cols(); ++c) row.push_back(w(r, c));
      layer["weight"].push_back(std::move(row));
    }
    const auto b = net.bias(l);
    layer["bias"] = std::vector<float>(b.data(), b.data() + b.size());
    m["layers"].push_back(std::move(layer));
  }
  m["observations"] = observations;
  return m;
}

// stdout of `cmd` and its exit status (-1 when it could not run).
std::pair<std::string, int> capture(const std::string& cmd) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return {out, -1};
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  const int status = pclose(p);
  return {out, status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1};
}

}  // namespace

std::string torchAnchorPython() {
  if (const char* env = std::getenv("UTM_PYTHON"); env != nullptr && *env != '\0') return env;
  return fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

TorchAnchorResult runTorchAnchor(policy::Actor& actor,
                                 const std::vector<std::vector<float>>& observations, int warmup,
                                 int trials, const std::string& script, const std::string& python) {
  TorchAnchorResult res;
  if (!fs::exists(script)) {
    res.note = "no script " + script;
    return res;
  }
  const fs::path model =
      fs::temp_directory_path() / fmt::format("utm_torch_anchor_{}.json", ::getpid());
  std::ofstream(model) << modelJson(actor, observations).dump();
  const auto [out, code] =
      capture(fmt::format("{} {} {} --warmup {} --trials {} 2>/dev/null", shellQuote(python),
                          shellQuote(script), shellQuote(model.string()), warmup, trials));
  std::error_code ignored;
  fs::remove(model, ignored);
  const nlohmann::json r = nlohmann::json::parse(out, nullptr, /*allow_exceptions=*/false);
  if (code != 0 || !r.is_object()) {
    res.note = fmt::format("{} {} failed (exit status {})", python, script, code);
    return res;
  }
  if (!r.value("available", false)) {
    res.note = r.value("reason", std::string("torch unavailable"));
    return res;
  }
  const int threads = r.at("threads").get<int>();
  res.available = true;
  res.note = fmt::format("torch {}, {} thread{}", r.at("torch").get<std::string>(), threads,
                         threads == 1 ? "" : "s");
  xai::Latency& l = res.single;
  l.warmup = warmup;
  l.trials = trials;
  l.mean_us = r.at("mean_us").get<double>();
  l.std_us = r.at("std_us").get<double>();
  l.min_us = r.at("min_us").get<double>();
  l.median_us = r.at("median_us").get<double>();
  l.p99_us = r.at("p99_us").get<double>();
  l.max_us = r.at("max_us").get<double>();
  l.decision_rate_hz = l.mean_us > 0.0 ? 1e6 / l.mean_us : 0.0;
  l.real_time = l.decision_rate_hz >= 10.0;
  const nlohmann::json& logits = r.at("logits");
  for (std::size_t i = 0; i < observations.size() && i < logits.size(); ++i) {
    const std::vector<float> torch_logits = logits[i].get<std::vector<float>>();
    const std::span<const float> ours = actor.logits(observations[i]);
    for (std::size_t k = 0; k < ours.size() && k < torch_logits.size(); ++k) {
      res.max_logit_diff =
          std::max(res.max_logit_diff, static_cast<double>(std::abs(torch_logits[k] - ours[k])));
    }
    const int ours_greedy = policy::argmax<float>(ours);
    res.agreeing += policy::argmax<float>(torch_logits) == ours_greedy ? 1 : 0;
    ++res.compared;
  }
  return res;
}

}  // namespace utm::experiments
