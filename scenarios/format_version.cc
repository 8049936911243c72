#include "scenarios/format_version.h"

#include <fmt/format.h>
#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>

#include <memory>

#include "scenarios/scenario_error.h"
#include "scenarios/text_diagnostics.h"

namespace utm::scenario {
namespace {

namespace pb = google::protobuf;
using ParseInfoTree = pb::TextFormat::ParseInfoTree;

class SilentErrors : public pb::io::ErrorCollector {
 public:
  void AddError(int, pb::io::ColumnNumber, const std::string&) override {}
  void AddWarning(int, pb::io::ColumnNumber, const std::string&) override {}
};

// Throws when `m` has a format_version outside [1, supported]; returns otherwise.
void checkVersion(const pb::Message& m, const ParseInfoTree& tree, const std::string& file,
                  int supported) {
  const pb::FieldDescriptor* f = m.GetDescriptor()->FindFieldByName("format_version");
  if (f == nullptr || !m.GetReflection()->HasField(m, f)) return;
  const int version = m.GetReflection()->GetInt32(m, f);
  const FieldPath path = FieldPath(m.GetDescriptor())("format_version");
  const TextLocation at = locateField(tree, path);
  if (version > supported) {
    throw ScenarioError(
        file, at.line, at.column, path.str(),
        fmt::format("format_version {} is newer than this utm supports ({})", version, supported));
  }
  if (version < 1) {
    throw ScenarioError(file, at.line, at.column, path.str(),
                        fmt::format("format_version = {}: must be >= 1 (versions start at 1; "
                                    "this utm supports 1 to {})",
                                    version, supported));
  }
}

}  // namespace

void parseVersionedText(std::string_view text, const std::string& display_name, pb::Message& out,
                        ParseInfoTree& tree, int supported) {
  try {
    parseText(text, display_name, out, tree);
  } catch (const ScenarioError&) {
    // A newer file may use fields this schema lacks: read its version alone.
    std::unique_ptr<pb::Message> lenient(out.New());
    ParseInfoTree lenient_tree;
    SilentErrors silent;
    pb::TextFormat::Parser parser;
    parser.AllowUnknownField(true);
    parser.AllowPartialMessage(true);
    parser.RecordErrorsTo(&silent);
    parser.WriteLocationsTo(&lenient_tree);
    pb::io::ArrayInputStream input(text.data(), static_cast<int>(text.size()));
    if (parser.Parse(&input, lenient.get())) {
      checkVersion(*lenient, lenient_tree, display_name, supported);
    }
    throw;
  }
  checkVersion(out, tree, display_name, supported);
}

}  // namespace utm::scenario
