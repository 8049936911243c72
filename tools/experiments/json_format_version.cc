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

[[noreturn]] void fail(std::string_view text, const std::string& file, const std::string& what) {
  const std::optional<std::size_t> at = valueOffset(text);
  if (!at) throw std::runtime_error(file + ": error: " + what);
  int line = 1;
  int column = 1;
  for (std::size_t i = 0; i < *at; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  throw std::runtime_error(fmt::format("{}:{}:{}: error: {}", file, line, column, what));
}

}  // namespace

void checkJsonFormatVersion(const nlohmann::json& doc, std::string_view text,
                            const std::string& file, int supported) {
  if (!doc.is_object() || !doc.contains(kKey)) return;
  const nlohmann::json& v = doc[std::string(kKey)];
  if (!v.is_number_integer()) {
    fail(text, file, fmt::format("format_version = {}: not an integer", v.dump()));
  }
  const auto version = v.get<long long>();
  if (version > supported) {
    fail(text, file,
         fmt::format("format_version {} is newer than this utm supports ({})", version, supported));
  }
  if (version < 1) {
    fail(text, file,
         fmt::format("format_version = {}: must be >= 1 (this utm supports 1 to {})", version,
                     supported));
  }
}

}  // namespace utm::experiments
