#include "scenarios/text_diagnostics.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/message.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "scenarios/input_limits.h"

namespace utm::scenario {
namespace {

namespace fs = std::filesystem;
namespace pb = google::protobuf;
using ParseInfoTree = pb::TextFormat::ParseInfoTree;

// Longest string value or parser message echoed in a diagnostic [bytes]; keeps messages on one
// short line even for a 1 MB token.
constexpr std::size_t kMaxEcho = 80;
constexpr std::size_t kMaxParserMessage = 300;

// Appends `text` to `out` with non-printable bytes escaped as \xHH (and, when `quotes`, also
// double quotes and backslashes), cut at `limit` bytes of input (an ellipsis marks the cut).
void appendEscaped(std::string& out, std::string_view text, std::size_t limit, bool quotes) {
  static constexpr char kHex[] = "0123456789abcdef";
  const std::size_t n = std::min(text.size(), limit);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (quotes && (c == '"' || c == '\\')) {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 0xf];
    }
  }
  if (text.size() > limit) out += "...";
}

// Keeps the first error the text-format parser reports (0-based line and column).
class FirstErrorCollector : public pb::io::ErrorCollector {
 public:
  void AddError(int line, pb::io::ColumnNumber column, const std::string& message) override {
    if (has_error_) return;
    has_error_ = true;
    line_ = line;
    column_ = column;
    message_ = message;
  }
  void AddWarning(int, pb::io::ColumnNumber, const std::string&) override {}

  bool has_error() const { return has_error_; }
  int line() const { return line_; }
  int column() const { return column_; }
  const std::string& message() const { return message_; }

 private:
  bool has_error_ = false;
  int line_ = -1;
  int column_ = -1;
  std::string message_;
};

class QuietErrorCollector : public pb::io::ErrorCollector {
 public:
  void AddError(int, pb::io::ColumnNumber, const std::string&) override {}
};

// The text-format parser reports some errors only after consuming the offending token, at the
// start of the *next* token. These message fragments identify them; parseText moves their
// location back to the offending token.
constexpr std::string_view kAfterTokenErrors[] = {
    "Unknown enumeration value",        // the enum value
    "has no field named",               // the field name
    "is specified multiple times",      // the field name
    "is specified along with field",    // the field name (second member of a oneof)
    "Invalid value for boolean field",  // the value
};

bool reportedAfterToken(const std::string& message) {
  return std::any_of(
      std::begin(kAfterTokenErrors), std::end(kAfterTokenErrors),
      [&](std::string_view fragment) { return message.find(fragment) != std::string::npos; });
}

// 0-based start of the token that precedes the token starting at (line, column), found by
// re-tokenizing `text` the way the text-format parser does; nullopt when no token starts there.
std::optional<std::pair<int, int>> previousTokenStart(std::string_view text, int line, int column) {
  pb::io::ArrayInputStream input(text.data(), static_cast<int>(text.size()));
  QuietErrorCollector quiet;
  pb::io::Tokenizer tokenizer(&input, &quiet);
  tokenizer.set_allow_f_after_float(true);
  tokenizer.set_comment_style(pb::io::Tokenizer::SH_COMMENT_STYLE);
  tokenizer.set_require_space_after_number(false);
  tokenizer.set_allow_multiline_strings(true);
  std::optional<std::pair<int, int>> previous;
  while (tokenizer.Next()) {
    const pb::io::Tokenizer::Token& t = tokenizer.current();
    if (t.line == line && t.column == column) return previous;
    if (t.line > line || (t.line == line && t.column > column)) return std::nullopt;
    previous = std::make_pair(t.line, t.column);
  }
  const pb::io::Tokenizer::Token& end = tokenizer.current();  // TYPE_END
  if (end.line == line && end.column == column) return previous;
  return std::nullopt;
}

// Throws the ScenarioError of a text-format syntax error.
[[noreturn]] void throwSyntaxError(std::string_view text, const std::string& file,
                                   const FirstErrorCollector& errors) {
  if (!errors.has_error()) throw ScenarioError(file, 0, 0, "", "cannot parse the file");
  std::string message = errors.message();
  if (message.size() >= 5 && message.compare(message.size() - 5, 5, "got: ") == 0) {
    message += "end of file";
  }
  std::string detail;
  appendEscaped(detail, message, kMaxParserMessage, /*quotes=*/false);
  int line = errors.line();
  int column = std::max(errors.column(), 0);
  if (line < 0) throw ScenarioError(file, 0, 0, "", detail);
  if (reportedAfterToken(errors.message())) {
    if (const auto start = previousTokenStart(text, line, column)) {
      std::tie(line, column) = *start;
    }
  }
  throw ScenarioError(file, line + 1, column + 1, "", detail);
}

}  // namespace

std::string readTextFile(const fs::path& file) {
  const std::string name = file.string();
  // Messages and outputs (JSON, XML, reports) name the file: its name must be text.
  if (!isCleanUtf8(name)) {
    throw ScenarioError(quoteText(name), 0, 0, "",
                        "the file name is not valid UTF-8 (or holds control characters); rename "
                        "the file");
  }
  std::error_code ec;
  const fs::file_status st = fs::status(file, ec);
  if (!fs::exists(st)) {
    throw ScenarioError(name, 0, 0, "", "cannot open file: no such file or directory");
  }
  if (fs::is_directory(st)) {
    throw ScenarioError(name, 0, 0, "", "cannot read file: it is a directory");
  }
  if (fs::is_character_file(st) || fs::is_block_file(st)) {
    throw ScenarioError(name, 0, 0, "", "cannot read file: it is a device");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw ScenarioError(
        name, 0, 0, "",
        std::string("cannot open file: ") + (err != 0 ? std::strerror(err) : "unknown error"));
  }
  std::string text;
  char buf[1 << 16];
  while (in.read(buf, sizeof(buf)) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxTextFileBytes) {
      throw ScenarioError(
          name, 0, 0, "",
          "file too large (more than " + std::to_string(kMaxTextFileBytes) + " bytes)");
    }
  }
  if (in.bad()) throw ScenarioError(name, 0, 0, "", "cannot read file: I/O error");
  return text;
}

void checkTextSize(std::string_view text, const std::string& display_name) {
  if (text.size() <= kMaxTextFileBytes) return;
  throw ScenarioError(display_name, 0, 0, "",
                      "file too large (" + std::to_string(text.size()) + " bytes; the limit is " +
                          std::to_string(kMaxTextFileBytes) + ")");
}

void parseText(std::string_view text, const std::string& display_name, pb::Message& out,
               ParseInfoTree& tree) {
  checkTextSize(text, display_name);
  pb::TextFormat::Parser parser;
  FirstErrorCollector errors;
  parser.RecordErrorsTo(&errors);
  parser.WriteLocationsTo(&tree);
  pb::io::ArrayInputStream input(text.data(), static_cast<int>(text.size()));
  if (!parser.Parse(&input, &out)) throwSyntaxError(text, display_name, errors);
}

std::string formatNumber(double v) {
  char buf[64];
  const auto result = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, result.ptr);
}

std::string formatPoint(const utm::Vec3& v) {
  return "(" + formatNumber(v.x()) + ", " + formatNumber(v.y()) + ", " + formatNumber(v.z()) + ")";
}

std::string formatBox(const utm::Aabb& b) {
  return "[" + formatPoint(b.lo) + ", " + formatPoint(b.hi) + "]";
}

std::string quoteText(std::string_view text) {
  std::string out = "\"";
  appendEscaped(out, text, kMaxEcho, /*quotes=*/true);
  out += '"';
  return out;
}

namespace {

bool utf8(std::string_view s, bool allow_controls) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      if (!allow_controls && (c < 0x20 || c == 0x7f)) return false;
      ++i;
      continue;
    }
    int len = 0;
    std::uint32_t cp = 0;
    if ((c & 0xe0) == 0xc0) {
      len = 2;
      cp = c & 0x1f;
    } else if ((c & 0xf0) == 0xe0) {
      len = 3;
      cp = c & 0x0f;
    } else if ((c & 0xf8) == 0xf0) {
      len = 4;
      cp = c & 0x07;
    } else {
      return false;
    }
    if (i + len > s.size()) return false;
    for (int k = 1; k < len; ++k) {
      const auto cc = static_cast<unsigned char>(s[i + k]);
      if ((cc & 0xc0) != 0x80) return false;
      cp = (cp << 6) | (cc & 0x3f);
    }
    static constexpr std::uint32_t kMinCodePoint[] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < kMinCodePoint[len] || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) return false;
    i += len;
  }
  return true;
}

}  // namespace

bool isValidUtf8(std::string_view s) { return utf8(s, /*allow_controls=*/true); }

bool isCleanUtf8(std::string_view s) { return utf8(s, /*allow_controls=*/false); }

// --- FieldPath ----------------------------------------------------------------------------------

FieldPath FieldPath::operator()(std::string_view name, int index) const {
  if (type_ == nullptr) throw std::logic_error("scenario loader: path into a scalar field");
  const pb::FieldDescriptor* f = type_->FindFieldByName(std::string(name));
  if (f == nullptr) {
    throw std::logic_error("scenario loader: no field " + std::string(name) + " in " +
                           type_->full_name());
  }
  return child(f, index);
}

FieldPath FieldPath::child(const pb::FieldDescriptor* f, int index) const {
  FieldPath next = *this;
  next.steps_.push_back({f, f->is_repeated() ? index : -1});
  next.type_ = f->message_type();
  return next;
}

std::string FieldPath::str() const {
  std::string out;
  for (const Step& s : steps_) {
    if (!out.empty()) out += '.';
    out += s.field->name();
    if (s.index >= 0) out += '[' + std::to_string(s.index) + ']';
  }
  return out;
}

TextLocation locateField(const ParseInfoTree& root, const FieldPath& path) {
  TextLocation best;
  const ParseInfoTree* tree = &root;
  for (const FieldPath::Step& s : path.steps()) {
    if (tree == nullptr) break;
    const int index = s.field->is_repeated() ? std::max(s.index, 0) : -1;
    pb::TextFormat::ParseLocation loc = tree->GetLocation(s.field, index);
    if (loc.line < 0 && index > 0) loc = tree->GetLocation(s.field, 0);
    if (loc.line >= 0) best = {loc.line + 1, loc.column + 1};
    const bool whole_list = s.field->is_repeated() && s.index < 0;
    tree = s.field->message_type() != nullptr && !whole_list
               ? tree->GetTreeForNested(s.field, index)
               : nullptr;
    if (loc.line < 0 && tree == nullptr) break;
  }
  return best;
}

std::optional<FieldPath> parseFieldPath(const pb::Descriptor* root, std::string_view path) {
  FieldPath out(root);
  const pb::Descriptor* type = root;
  while (!path.empty()) {
    const std::size_t dot = path.find('.');
    std::string_view token = path.substr(0, dot);
    path = dot == std::string_view::npos ? std::string_view() : path.substr(dot + 1);
    if (dot != std::string_view::npos && path.empty()) return std::nullopt;  // trailing '.'
    int index = -1;
    const std::size_t open = token.find('[');
    if (open != std::string_view::npos) {
      if (token.back() != ']' || open + 2 > token.size() - 1) return std::nullopt;
      index = 0;
      for (const char c : token.substr(open + 1, token.size() - open - 2)) {
        if (c < '0' || c > '9' || index > 100000000) return std::nullopt;
        index = index * 10 + (c - '0');
      }
      token = token.substr(0, open);
    }
    if (type == nullptr) return std::nullopt;
    const pb::FieldDescriptor* f = type->FindFieldByName(std::string(token));
    if (f == nullptr) return std::nullopt;
    out = out.child(f, index);
    type = f->message_type();
  }
  return out;
}

ScenarioError locateBuildError(const ScenarioError& error, const pb::Descriptor* root) {
  if (error.line() > 0 || error.field_path().empty()) return error;
  try {
    const std::optional<FieldPath> path = parseFieldPath(root, error.field_path());
    if (!path) return error;
    const std::string text = readTextFile(error.file());
    std::unique_ptr<pb::Message> message(
        pb::MessageFactory::generated_factory()->GetPrototype(root)->New());
    ParseInfoTree tree;
    parseText(text, error.file(), *message, tree);
    const TextLocation at = locateField(tree, *path);
    return ScenarioError(error.file(), at.line, at.column, error.field_path(), error.detail());
  } catch (...) {
    return error;  // not a readable file of this schema (e.g. in-memory text): keep it unlocated
  }
}

// --- Diagnostics --------------------------------------------------------------------------------

void Diagnostics::fail(const FieldPath& path, const std::string& value, const std::string& what) {
  const std::string p = path.str();
  findings_.push_back({locateField(tree_, path), p, p + " = " + value + ": " + what});
}

void Diagnostics::complain(const FieldPath& path, const std::string& what) {
  const std::string p = path.str();
  findings_.push_back({locateField(tree_, path), p, p + ": " + what});
}

void Diagnostics::throwFirst() const {
  if (findings_.empty()) return;
  const Finding* first = &findings_.front();
  for (const Finding& f : findings_) {
    if (std::pair(f.loc.line, f.loc.column) < std::pair(first->loc.line, first->loc.column)) {
      first = &f;
    }
  }
  throw ScenarioError(file_, first->loc.line, first->loc.column, first->path, first->detail);
}

std::string Diagnostics::defaultMark(const pb::Message& m, const pb::FieldDescriptor* f) {
  return m.GetReflection()->HasField(m, f) ? "" : " (default)";
}

void Diagnostics::checkScalars(const pb::Message& m, const FieldPath& at) {
  const pb::Reflection* r = m.GetReflection();
  std::vector<const pb::FieldDescriptor*> fields;
  r->ListFields(m, &fields);
  for (const pb::FieldDescriptor* f : fields) {
    const int n = f->is_repeated() ? r->FieldSize(m, f) : 1;
    for (int i = 0; i < n; ++i) {
      const int index = f->is_repeated() ? i : -1;
      double v = 0.0;
      switch (f->cpp_type()) {
        case pb::FieldDescriptor::CPPTYPE_MESSAGE:
          checkScalars(f->is_repeated() ? r->GetRepeatedMessage(m, f, i) : r->GetMessage(m, f),
                       at.child(f, index));
          continue;
        case pb::FieldDescriptor::CPPTYPE_STRING: {
          std::string scratch;
          const std::string& text = f->is_repeated()
                                        ? r->GetRepeatedStringReference(m, f, i, &scratch)
                                        : r->GetStringReference(m, f, &scratch);
          if (f->name() == "description") {
            if (!isValidUtf8(text)) fail(at.child(f, index), quoteText(text), "not valid UTF-8");
          } else if (!isCleanUtf8(text)) {
            fail(at.child(f, index), quoteText(text),
                 "must be valid UTF-8 without control characters");
          }
          continue;
        }
        case pb::FieldDescriptor::CPPTYPE_DOUBLE:
          v = f->is_repeated() ? r->GetRepeatedDouble(m, f, i) : r->GetDouble(m, f);
          break;
        case pb::FieldDescriptor::CPPTYPE_FLOAT:
          v = f->is_repeated() ? r->GetRepeatedFloat(m, f, i) : r->GetFloat(m, f);
          break;
        default:
          continue;
      }
      if (!std::isfinite(v)) {
        fail(at.child(f, index), formatNumber(v), "not a finite number");
      } else if (std::abs(v) > kMaxMagnitude) {
        fail(at.child(f, index), formatNumber(v),
             "magnitude above " + formatNumber(kMaxMagnitude) +
                 " (every number of a scenario file lies within +-" + formatNumber(kMaxMagnitude) +
                 ")");
      }
    }
  }
}

void Diagnostics::positive(const pb::Message& m, const FieldPath& at, std::string_view name) {
  checkDouble(
      m, at, name, [](double v) { return v > 0.0; }, "must be > 0");
}

void Diagnostics::nonNegative(const pb::Message& m, const FieldPath& at, std::string_view name) {
  checkDouble(
      m, at, name, [](double v) { return v >= 0.0; }, "must be >= 0");
}

void Diagnostics::atLeast(const pb::Message& m, const FieldPath& at, std::string_view name,
                          int min) {
  const FieldPath p = at(name);
  const int v = m.GetReflection()->GetInt32(m, p.field());
  if (v < min) {
    fail(p, std::to_string(v) + defaultMark(m, p.field()), "must be >= " + std::to_string(min));
  }
}

void Diagnostics::atMost(const pb::Message& m, const FieldPath& at, std::string_view name, int max,
                         const std::string& why) {
  const FieldPath p = at(name);
  const int v = m.GetReflection()->GetInt32(m, p.field());
  if (v > max) {
    fail(p, std::to_string(v) + defaultMark(m, p.field()),
         "must be <= " + std::to_string(max) + " (" + why + ")");
  }
}

void Diagnostics::within(const pb::Message& m, const FieldPath& at, std::string_view name,
                         double lo, double hi, const std::string& why) {
  checkDouble(
      m, at, name, [&](double v) { return v >= lo && v <= hi; },
      "must be in [" + formatNumber(lo) + ", " + formatNumber(hi) + "] (" + why + ")");
}

void Diagnostics::atMostEntries(const pb::Message& m, const FieldPath& at, std::string_view name,
                                int max, const std::string& why) {
  const FieldPath list = at(name);
  const int n = m.GetReflection()->FieldSize(m, list.field());
  if (n <= max) return;
  complain(at(name, max), "beyond the limit of " + std::to_string(max) + " entries (the file has " +
                              std::to_string(n) + "; " + why + ")");
}

bool Diagnostics::checkId(const pb::Message& m, const FieldPath& at, const char* what,
                          std::map<std::string, int>& first_index) {
  const FieldPath p = at("id");
  const pb::Reflection* r = m.GetReflection();
  if (!r->HasField(m, p.field())) {
    complain(p, std::string("missing (every ") + what + " needs a unique id)");
    return false;
  }
  const std::string id = r->GetString(m, p.field());
  if (id.empty()) {
    fail(p, quoteText(id), "must not be empty");
    return false;
  }
  if (!isCleanUtf8(id)) {
    fail(p, quoteText(id), "must be valid UTF-8 without control characters");
    return false;
  }
  const int index = at.steps().back().index;
  const auto [it, inserted] = first_index.emplace(id, index);
  if (!inserted) {
    const std::string list = at.field()->name();
    fail(p, quoteText(id),
         "duplicate " + std::string(what) + " id (first used by " + list + "[" +
             std::to_string(it->second) + "])");
  }
  return true;
}

}  // namespace utm::scenario
