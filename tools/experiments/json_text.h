// JSON text of every output the tools write (stdout tables, reports, goldens): strings that are
// not valid UTF-8 (paths and names given on the command line) are written with U+FFFD in place
// of each bad byte rather than making nlohmann::json throw (and the command abort).
#pragma once

#include <string>

namespace utm::experiments {

/// `j` (nlohmann::json or nlohmann::ordered_json) as text: `indent` spaces per level, -1 for one
/// line; invalid UTF-8 in strings replaced by U+FFFD.
template <class Json>
std::string jsonText(const Json& j, int indent = 2) {
  return j.dump(indent, ' ', false, Json::error_handler_t::replace);
}

}  // namespace utm::experiments
