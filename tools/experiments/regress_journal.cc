#include "tools/experiments/regress_journal.h"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "tools/experiments/atomic_file.h"
#include "tools/experiments/journal_parameters.h"
#include "tools/experiments/journal_record.h"

namespace utm::experiments {
namespace {

namespace fs = std::filesystem;

constexpr char kCaseMagic[] = "UTMRGC01";
constexpr char kProvenanceMagic[] = "UTMRGP01";
constexpr char kParametersFile[] = "parameters";
constexpr char kProvenanceFile[] = "provenance";
constexpr std::uint64_t kMaxLines = 1 << 16;

}  // namespace

std::string regressJournalParameters(const std::vector<fs::path>& files, bool update,
                                     const std::string& reason) {
  std::string s = "journal=utm regress 1\n";
  s += fmt::format("update={}\n", update ? 1 : 0);
  if (update) s += fmt::format("reason={}\n", reason);
  for (const fs::path& file : files) {
    const std::string name = file.filename().string();
    s += fmt::format("case {}={}\n", name, checksumOr(file, "none"));
    // The checkpoints and OctoMap it flies: a retrained policy invalidates its journaled run.
    try {
      for (const auto& [path, sum] : caseInputs(file)) {
        s += fmt::format("input {} {}={}\n", name, path, sum);
      }
    } catch (const std::exception&) {
      s += fmt::format("input {}=(does not load)\n", name);
    }
    if (!update) {
      const fs::path golden =
          file.parent_path() / (name.substr(0, name.size() - 6) + ".golden.json");
      s += fmt::format("golden {}={}\n", name, checksumOr(golden, "none"));
    }
  }
  return s;
}

struct RegressJournal::State {
  fs::path dir;
  std::string params;
  std::vector<std::string> names;  ///< case file names, in run order
  GoldenProvenance provenance;
  bool exists = false;  ///< the folder, its parameters and provenance are written

  fs::path caseFile(const std::string& name) const {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw std::logic_error("case " + name + " not in the journal");
    return dir / fmt::format("case_{}.rec", it - names.begin());
  }
};

RegressJournal::RegressJournal(const RegressionOptions& o, bool resume)
    : state_(std::make_shared<State>()) {
  const std::vector<fs::path> files = caseFiles(o.dir);
  state_->dir = o.dir / ".regress.journal";
  state_->params = regressJournalParameters(files, o.update, o.provenance.reason);
  for (const fs::path& f : files) state_->names.push_back(f.filename().string());
  state_->provenance = o.provenance;
  const fs::path params_file = state_->dir / kParametersFile;
  if (resume && fs::exists(params_file)) {
    checkRecordedParameters(params_file, state_->params, "regression");
    RecordReader r(state_->dir / kProvenanceFile, kProvenanceMagic);
    state_->provenance.reason = r.str();
    state_->provenance.commit = r.str();
    state_->provenance.command = r.str();
    r.expectEnd();
    for (const std::string& name : state_->names) {
      if (fs::exists(state_->caseFile(name))) ++recorded_;
    }
    state_->exists = true;
    return;
  }
  fs::remove_all(state_->dir);
}

const fs::path& RegressJournal::dir() const { return state_->dir; }

const GoldenProvenance& RegressJournal::provenance() const { return state_->provenance; }

CaseStore RegressJournal::store() const {
  CaseStore s;
  const std::shared_ptr<State> st = state_;
  s.find = [st](const std::string& name) -> std::optional<std::vector<CaseReport>> {
    const fs::path file = st->caseFile(name);
    if (!st->exists || !fs::exists(file)) return std::nullopt;
    RecordReader r(file, kCaseMagic);
    if (r.str() != name) throw std::runtime_error(file.string() + ": record of another case");
    const std::uint64_t n = r.u64();
    if (n > kMaxLines) throw std::runtime_error(file.string() + ": too many lines");
    std::vector<CaseReport> lines(n);
    for (CaseReport& line : lines) {
      line.name = r.str();
      const std::int64_t status = r.i64();
      if (status < 0 || status > static_cast<std::int64_t>(CaseStatus::kError)) {
        throw std::runtime_error(file.string() + ": bad status");
      }
      line.status = static_cast<CaseStatus>(status);
      line.seconds = r.f64();
      line.detail = r.str();
    }
    r.expectEnd();
    return lines;
  };
  s.save = [st](const std::string& name, const std::vector<CaseReport>& lines) {
    if (!st->exists) {
      fs::create_directories(st->dir);
      // The parameters file last: its presence means a complete journal.
      RecordWriter p(kProvenanceMagic);
      p.str(st->provenance.reason);
      p.str(st->provenance.commit);
      p.str(st->provenance.command);
      writeFileAtomically(st->dir / kProvenanceFile, p.finish());
      writeFileAtomically(st->dir / kParametersFile, st->params);
      st->exists = true;
    }
    RecordWriter w(kCaseMagic);
    w.str(name);
    w.u64(lines.size());
    for (const CaseReport& line : lines) {
      w.str(line.name);
      w.i64(static_cast<std::int64_t>(line.status));
      w.f64(line.seconds);
      w.str(line.detail);
    }
    writeFileAtomically(st->caseFile(name), w.finish());
  };
  return s;
}

void RegressJournal::remove() const { fs::remove_all(state_->dir); }

}  // namespace utm::experiments
