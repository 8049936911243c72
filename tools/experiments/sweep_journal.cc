#include "tools/experiments/sweep_journal.h"

#include <fmt/format.h>

#include <algorithm>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "tools/experiments/atomic_file.h"
#include "tools/experiments/journal_parameters.h"
#include "tools/experiments/journal_record.h"

namespace utm::experiments {
namespace {

namespace fs = std::filesystem;

constexpr char kCellMagic[] = "UTMSWC02";  // 02: 4-byte floats
constexpr char kParametersFile[] = "parameters";
constexpr char kCellExtension[] = ".cell";
// Decisions per run are bounded by xai_samples; obs sizes by the feature schemas.
constexpr std::uint64_t kMaxStoredDecisions = std::uint64_t{1} << 24;
constexpr std::uint64_t kMaxObsSize = 1 << 16;

bool uses(const std::vector<policy::AvoidanceMode>& modes, policy::AvoidanceMode m) {
  return std::find(modes.begin(), modes.end(), m) != modes.end();
}

fs::path cellFile(const fs::path& dir, const SweepCellKey& k) {
  return dir / fmt::format("d{}_s{}_{}{}", k.density_index, k.seed,
                           policy::avoidanceModeName(k.mode), kCellExtension);
}

void saveCell(const fs::path& file, const SweepCell& cell) {
  RecordWriter w(kCellMagic);
  w.u64(cell.metrics.size());
  for (const double v : cell.metrics) w.f64(v);
  w.u64(cell.decisions.size());
  for (const xai::Decision& d : cell.decisions) {
    w.i64(d.episode);
    w.i64(d.step);
    w.u64(d.obs.size());
    for (const float v : d.obs) w.f32(v);
  }
  writeFileAtomically(file, w.finish());
}

SweepCell loadCell(const fs::path& file) {
  RecordReader r(file, kCellMagic);
  SweepCell cell;
  const std::uint64_t nm = r.u64();
  if (nm != sweepMetricNames().size()) {
    throw std::runtime_error(fmt::format("{}: {} metrics, this build has {}", file.string(), nm,
                                         sweepMetricNames().size()));
  }
  for (std::uint64_t i = 0; i < nm; ++i) cell.metrics.push_back(r.f64());
  const std::uint64_t nd = r.u64();
  if (nd > kMaxStoredDecisions) throw std::runtime_error(file.string() + ": too many decisions");
  cell.decisions.resize(nd);
  for (xai::Decision& d : cell.decisions) {
    d.episode = static_cast<int>(r.i64());
    d.step = static_cast<int>(r.i64());
    const std::uint64_t n = r.u64();
    if (n > kMaxObsSize) throw std::runtime_error(file.string() + ": observation too large");
    d.obs.resize(n);
    for (float& v : d.obs) v = r.f32();
  }
  r.expectEnd();
  return cell;
}

}  // namespace

std::string sweepJournalParameters(const SweepConfig& c) {
  std::string s = "journal=utm sweep 1\n";
  s += "corridor=" + checksumOr(c.corridor, "(not a readable file)") + "\n";
  s += "densities=" + fmt::format("{}", fmt::join(c.densities, ",")) + "\n";
  s += fmt::format("seeds={}\n", c.seeds);
  const std::vector<policy::AvoidanceMode>& modes = c.modes.empty() ? defaultSweepModes() : c.modes;
  std::vector<std::string> names;
  names.reserve(modes.size());
  for (const auto m : modes) names.emplace_back(policy::avoidanceModeName(m));
  s += "controllers=" + fmt::format("{}", fmt::join(names, ",")) + "\n";
  s += std::string("interceptors=") + policy::interceptorModeName(c.interceptors) + "\n";
  if (uses(modes, policy::AvoidanceMode::kHero)) {
    s += "policy=" + checksumOr(c.policy, "(not a readable file)") + "\n";
  }
  if (std::any_of(modes.begin(), modes.end(), policy::fleetPolicyMode)) {
    s += "fleet_policy=" + checksumOr(c.fleet_policy, "(not a readable file)") + "\n";
  }
  if (c.interceptors == policy::InterceptorMode::kPolicy) {
    s += "adversary_policy=" + checksumOr(c.adversary_policy, "(not a readable file)") + "\n";
  }
  s += fmt::format("xai_samples={}\n", c.xai_samples);
  s += fmt::format("steady_fraction={:.17g}\n", c.steady_fraction);
  return s;
}

struct SweepJournal::State {
  fs::path dir;
  std::string params;
  bool exists = false;  ///< the folder and its parameters file are written
  std::mutex mutex;
};

SweepJournal::SweepJournal(const fs::path& out_dir, const SweepConfig& config, bool resume)
    : state_(std::make_shared<State>()) {
  state_->dir = out_dir / "sweep.journal";
  state_->params = sweepJournalParameters(config);
  const fs::path params_file = state_->dir / kParametersFile;
  if (resume && fs::exists(params_file)) {
    checkRecordedParameters(params_file, state_->params, "sweep");
    for (const auto& e : fs::directory_iterator(state_->dir)) {
      if (e.path().extension() == kCellExtension) ++recorded_;
    }
    state_->exists = true;
    return;
  }
  fs::remove_all(state_->dir);
}

const fs::path& SweepJournal::dir() const { return state_->dir; }

SweepCellStore SweepJournal::store() const {
  SweepCellStore s;
  const std::shared_ptr<State> st = state_;
  s.find = [st](const SweepCellKey& k) -> std::optional<SweepCell> {
    const fs::path file = cellFile(st->dir, k);
    if (!st->exists || !fs::exists(file)) return std::nullopt;
    return loadCell(file);
  };
  s.save = [st](const SweepCellKey& k, const SweepCell& cell) {
    {
      const std::lock_guard<std::mutex> lock(st->mutex);
      if (!st->exists) {
        fs::create_directories(st->dir);
        writeFileAtomically(st->dir / kParametersFile, st->params);
        st->exists = true;
      }
    }
    saveCell(cellFile(st->dir, k), cell);
  };
  return s;
}

void SweepJournal::remove() const { fs::remove_all(state_->dir); }

}  // namespace utm::experiments
