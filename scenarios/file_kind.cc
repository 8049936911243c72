#include "scenarios/file_kind.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>

#include <algorithm>
#include <array>
#include <map>
#include <set>

#include "scenarios/corridor.pb.h"
#include "scenarios/scenario.pb.h"

namespace utm::scenario {
namespace {

namespace pb = google::protobuf;
using Token = pb::io::Tokenizer::Token;
using TokenType = pb::io::Tokenizer::TokenType;

// Top-level fields of message CosimScenario in cosim.proto (see the header for why they are
// listed here; tests/scenarios/file_kind_test.cc keeps the list equal to the schema).
constexpr std::string_view kCosimFields[] = {"name",     "utm_scenario", "sumo_cfg",
                                             "delivery", "poi_type",     "poi_layer"};

constexpr std::size_t kKinds = std::size(kAllFileKinds);

std::vector<std::string> descriptorFields(const pb::Descriptor* d) {
  std::vector<std::string> out;
  out.reserve(d->field_count());
  for (int i = 0; i < d->field_count(); ++i) out.push_back(d->field(i)->name());
  return out;
}

// For every top-level name of any schema: which kinds have it (bit k = kind k).
using KindsByField = std::map<std::string, unsigned, std::less<>>;

const KindsByField& kindsByField() {
  static const KindsByField table = [] {
    KindsByField t;
    for (std::size_t k = 0; k < kKinds; ++k) {
      for (const std::string& f : topLevelFields(kAllFileKinds[k])) t[f] |= 1u << k;
    }
    return t;
  }();
  return table;
}

// The fields that only `kind` has, comma-separated, for messages.
std::string exclusiveFieldList(FileKind kind) {
  const unsigned bit = 1u << static_cast<unsigned>(kind);
  std::string out;
  for (const std::string& f : topLevelFields(kind)) {
    if (kindsByField().at(f) != bit) continue;
    if (!out.empty()) out += ", ";
    out += f;
  }
  return out;
}

class QuietErrors : public pb::io::ErrorCollector {
 public:
  void AddError(int, pb::io::ColumnNumber, const std::string&) override {}
};

// One top-level field name as written.
struct Sighting {
  std::string name;
  TextLocation where;
};

// The top-level field names of `text` in file order (first occurrence each), read with the
// text-format parser's tokenizer settings. Reading stops at the first token that cannot continue
// the top level of a text-format message; `stop` is then its location.
class TopLevelReader {
 public:
  explicit TopLevelReader(std::string_view text)
      : input_(text.data(), static_cast<int>(text.size())), tokenizer_(&input_, &quiet_) {
    tokenizer_.set_allow_f_after_float(true);
    tokenizer_.set_comment_style(pb::io::Tokenizer::SH_COMMENT_STYLE);
    tokenizer_.set_require_space_after_number(false);
    tokenizer_.set_allow_multiline_strings(true);
    tokenizer_.Next();
    while (field()) {
    }
    if (!at(TokenType::TYPE_END)) stop = here();
  }

  std::vector<Sighting> fields;
  std::optional<TextLocation> stop;

 private:
  // (Tokenizer::current() is not const.)
  const Token& cur() { return tokenizer_.current(); }
  bool at(TokenType type) { return cur().type == type; }
  bool atSymbol(std::string_view s) { return at(TokenType::TYPE_SYMBOL) && cur().text == s; }
  TextLocation here() { return {cur().line + 1, cur().column + 1}; }
  void next() { tokenizer_.Next(); }

  // Reads `name [:] value [;|,]` at the top level; false at the end or at a token that does not
  // fit (the reader stops there).
  bool field() {
    if (at(TokenType::TYPE_IDENTIFIER)) {
      if (seen_.insert(cur().text).second) fields.push_back({cur().text, here()});
      next();
    } else if (atSymbol("[")) {  // extension or Any type name: not a schema field name
      if (!skipBalanced()) return false;
    } else {
      return false;
    }
    const bool colon = atSymbol(":");
    if (colon) next();
    if (atSymbol("{") || atSymbol("<") || (colon && atSymbol("["))) {
      if (!skipBalanced()) return false;
    } else if (!colon || !scalar()) {
      return false;
    }
    if (atSymbol(";") || atSymbol(",")) next();
    return true;
  }

  // A scalar value: [-] number or identifier, or one or more adjacent strings.
  bool scalar() {
    if (atSymbol("-")) next();
    if (at(TokenType::TYPE_STRING)) {
      while (at(TokenType::TYPE_STRING)) next();
      return true;
    }
    if (at(TokenType::TYPE_IDENTIFIER) || at(TokenType::TYPE_INTEGER) ||
        at(TokenType::TYPE_FLOAT)) {
      next();
      return true;
    }
    return false;
  }

  // Skips from an opening bracket past its matching close; false when the text ends first or a
  // bracket closes with the wrong kind.
  bool skipBalanced() {
    std::string open;  // the closing brackets still expected, innermost last
    do {
      if (at(TokenType::TYPE_END)) return false;
      if (at(TokenType::TYPE_SYMBOL)) {
        const std::string& s = cur().text;
        if (s == "{") open += '}';
        if (s == "<") open += '>';
        if (s == "[") open += ']';
        if (s == "}" || s == ">" || s == "]") {
          if (open.empty() || open.back() != s[0]) return false;
          open.pop_back();
        }
      }
      next();
    } while (!open.empty());
    return true;
  }

  std::set<std::string> seen_;
  pb::io::ArrayInputStream input_;
  QuietErrors quiet_;
  pb::io::Tokenizer tokenizer_;
};

// What the top level of a file says about its kind.
struct Evidence {
  std::array<std::optional<FileKindMatch>, kKinds> first;  // first exclusive field per kind
  std::optional<Sighting> unknown;                         // first name no schema has
  std::optional<TextLocation> stop;                        // where reading stopped
  bool any_field = false;                                  // a top-level name was read
};

Evidence gather(std::string_view text, const std::string& display_name) {
  checkTextSize(text, display_name);
  TopLevelReader reader(text);
  Evidence e;
  e.stop = reader.stop;
  e.any_field = !reader.fields.empty();
  for (const Sighting& s : reader.fields) {
    const auto it = kindsByField().find(s.name);
    if (it == kindsByField().end()) {
      if (!e.unknown) e.unknown = s;
      continue;
    }
    for (std::size_t k = 0; k < kKinds; ++k) {
      if (it->second == (1u << k) && !e.first[k]) e.first[k] = {kAllFileKinds[k], s.name, s.where};
    }
  }
  return e;
}

bool before(const TextLocation& a, const TextLocation& b) {
  return std::pair(a.line, a.column) < std::pair(b.line, b.column);
}

std::string describe(const FileKindMatch& m) {
  return std::string(m.field) + " (line " + std::to_string(m.where.line) + ")";
}

}  // namespace

std::string_view fileKindName(FileKind kind) {
  switch (kind) {
    case FileKind::kThreeAgent:
      return "three-agent scenario";
    case FileKind::kCorridor:
      return "corridor scenario";
    case FileKind::kCosim:
      return "co-simulation scenario";
  }
  return "unknown kind";
}

std::vector<std::string> topLevelFields(FileKind kind) {
  switch (kind) {
    case FileKind::kThreeAgent:
      return descriptorFields(Scenario::descriptor());
    case FileKind::kCorridor:
      return descriptorFields(CorridorScenario::descriptor());
    case FileKind::kCosim:
      return {std::begin(kCosimFields), std::end(kCosimFields)};
  }
  return {};
}

FileKindError::FileKindError(const std::string& file, const FileKindMatch& found, FileKind expected)
    : ScenarioError(file, found.where.line, found.where.column, found.field,
                    found.field + ": a field of a " + std::string(fileKindName(found.kind)) +
                        ", so this file is a " + std::string(fileKindName(found.kind)) +
                        ", not a " + std::string(fileKindName(expected))),
      found_(found),
      expected_(expected) {}

FileKindMatch decideFileKind(std::string_view text, const std::string& display_name) {
  const Evidence e = gather(text, display_name);
  const FileKindMatch* first = nullptr;   // the kind seen first
  const FileKindMatch* second = nullptr;  // the first field of another kind, seen after it
  for (const auto& m : e.first) {
    if (!m) continue;
    if (first == nullptr || before(m->where, first->where)) {
      second = first;
      first = &*m;
    } else if (second == nullptr || before(m->where, second->where)) {
      second = &*m;
    }
  }
  if (second != nullptr) {
    throw ScenarioError(display_name, second->where.line, second->where.column, second->field,
                        second->field + ": a field of a " +
                            std::string(fileKindName(second->kind)) + " in a " +
                            std::string(fileKindName(first->kind)) + " (by its field " +
                            describe(*first) + "); a file has one kind");
  }
  if (first != nullptr) return *first;
  std::string expected;
  for (const FileKind k : kAllFileKinds) {
    expected += expected.empty() ? "" : k == FileKind::kCosim ? " or " : ", ";
    expected += "a " + std::string(fileKindName(k)) + " (" + exclusiveFieldList(k) + ")";
  }
  const TextLocation where = e.unknown ? e.unknown->where : e.stop.value_or(TextLocation{});
  const std::string what = e.unknown ? e.unknown->name + " is not a field of any scenario kind; "
                           : !e.any_field && !e.stop ? "no fields; "
                                                     : "";
  throw ScenarioError(
      display_name, where.line, where.column, "",
      what + "cannot tell the kind of this file: expected a top-level field of " + expected);
}

FileKindMatch decideFileKindOfFile(const std::filesystem::path& file) {
  return decideFileKind(readTextFile(file), file.string());
}

void requireFileKind(std::string_view text, const std::string& display_name, FileKind expected) {
  const Evidence e = gather(text, display_name);
  if (e.first[static_cast<std::size_t>(expected)]) return;
  const FileKindMatch* other = nullptr;
  for (const auto& m : e.first) {
    if (m && (other == nullptr || before(m->where, other->where))) other = &*m;
  }
  if (other != nullptr) throw FileKindError(display_name, *other, expected);
}

}  // namespace utm::scenario
