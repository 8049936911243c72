#include "tools/experiments/json_format_version.h"

#include <fmt/format.h>

#include <optional>
#include <stdexcept>
#include <utility>

namespace utm::experiments {
namespace {

constexpr std::string_view kKey = "format_version";

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// 0-based offset of the value of the top-level member kKey in the JSON text, nullopt when not
// found. Strings are skipped whole (escapes included), so a key or brace inside a value is never
// taken for structure.
std::optional<std::size_t> valueOffset(std::string_view text) {
  int depth = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '{' || c == '[') {
      ++depth;
    } else if (c == '}' || c == ']') {
      --depth;
    } else if (c == '"') {
      const std::size_t start = i + 1;
      for (++i; i < text.size() && text[i] != '"'; ++i) {
        if (text[i] == '\\') ++i;
      }
      if (depth != 1 || text.substr(start, i - start) != kKey) continue;
      std::size_t j = i + 1;
      while (j < text.size() && isSpace(text[j])) ++j;
      if (j >= text.size() || text[j] != ':') continue;  // a value, not a key
      for (++j; j < text.size() && isSpace(text[j]); ++j) {
      }
      return j;
    }
  }
  return std::nullopt;
}

// `what` located at the value of the member in `text`.
FormatVersionProblem problem(std::string_view text, std::string what) {
  FormatVersionProblem p{0, 0, std::move(what)};
  const std::optional<std::size_t> at = valueOffset(text);
  if (!at) return p;
  p.line = 1;
  p.column = 1;
  for (std::size_t i = 0; i < *at; ++i) {
    if (text[i] == '\n') {
      ++p.line;
      p.column = 1;
    } else {
      ++p.column;
    }
  }
  return p;
}

}  // namespace

std::optional<FormatVersionProblem> findFormatVersionProblem(const nlohmann::json& doc,
                                                             std::string_view text, int supported) {
  if (!doc.is_object() || !doc.contains(kKey)) return std::nullopt;
  const nlohmann::json& v = doc[std::string(kKey)];
  if (!v.is_number_integer()) {
    return problem(text, fmt::format("format_version = {}: not an integer", v.dump()));
  }
  const auto version = v.get<long long>();
  if (version > supported) {
    return problem(text, fmt::format("format_version {} is newer than this utm supports ({})",
                                     version, supported));
  }
  if (version < 1) {
    return problem(
        text, fmt::format("format_version = {}: must be >= 1 (this utm supports 1 to {})", version,
                          supported));
  }
  return std::nullopt;
}

void checkJsonFormatVersion(const nlohmann::json& doc, std::string_view text,
                            const std::string& file, int supported) {
  const std::optional<FormatVersionProblem> p = findFormatVersionProblem(doc, text, supported);
  if (!p) return;
  if (p->line == 0) throw std::runtime_error(file + ": error: " + p->detail);
  throw std::runtime_error(fmt::format("{}:{}:{}: error: {}", file, p->line, p->column, p->detail));
}

}  // namespace utm::experiments
