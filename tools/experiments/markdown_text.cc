#include "tools/experiments/markdown_text.h"

#include <fmt/format.h>

#include <algorithm>

namespace utm::experiments {

std::string markdownCode(std::string_view text) {
  std::string body;
  std::size_t run = 0, longest = 0;
  for (const char c : text) {
    run = c == '`' ? run + 1 : 0;
    longest = std::max(longest, run);
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') {
      body += "\\n";
    } else if (c == '\t') {
      body += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      body += fmt::format("\\x{:02x}", u);
    } else if (c == '|') {
      body += "\\|";
    } else {
      body += c;
    }
  }
  const std::string fence(longest + 1, '`');
  const bool pad = !body.empty() && (body.front() == '`' || body.back() == '`');
  const std::string space = pad ? " " : "";
  return fence + space + body + space + fence;
}

}  // namespace utm::experiments
