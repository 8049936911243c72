// Text from users (file paths, names) inside the Markdown reports (tools/experiments/
// sweep_report.h): shown literally, whatever characters it holds.
#pragma once

#include <string>
#include <string_view>

namespace utm::experiments {

/// `text` as a Markdown code span that renders it literally: delimited by one backtick more
/// than its longest run of backticks (padded with a space when it starts or ends with one), so
/// `*`, `|`, `<`, `&` and backticks inside stay text; a `|` is written `\|` so the span can sit
/// in a table cell; line breaks and other ASCII control characters are shown as `\n`, `\t` or
/// `\xHH`, so the span stays on one line.
std::string markdownCode(std::string_view text);

}  // namespace utm::experiments
