// Minimal CSV writer/reader for the XAI data files (comma separated, one header line, RFC 4180
// quoting: a field holding a comma, a double quote or a line break is written in double quotes
// with its quotes doubled, and read back as it was). Numbers are written with 10 significant
// digits; NaN as "nan", inf as "inf".
#pragma once

#include <fstream>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace utm::xai {

/// Formats a number for CSV/HTML (10 significant digits, "nan"/"inf"/"-inf").
std::string formatNumber(double v);

/// Writes one CSV file; the file is complete when the writer is destroyed or close()d.
class CsvWriter {
 public:
  /// Opens `path` and writes `header`. Throws std::runtime_error if it cannot be opened.
  CsvWriter(const std::string& path, const std::string& header);

  /// Writes one row of fields (numbers via formatNumber, strings verbatim or quoted when they
  /// hold a comma, a double quote or a line break).
  template <typename... Ts>
  void row(const Ts&... fields) {
    std::string line;
    bool first = true;
    ((appendField(line, first, fields)), ...);
    out_ << line << '\n';
  }
  /// Writes one row from a prepared vector of fields.
  void rowFields(const std::vector<std::string>& fields);
  void close();

 private:
  static void appendRaw(std::string& line, bool& first, const std::string& s);
  template <typename T>
  static void appendField(std::string& line, bool& first, const T& v) {
    if constexpr (std::is_arithmetic_v<T>) {
      if constexpr (std::is_integral_v<T>) {
        appendRaw(line, first, std::to_string(v));
      } else {
        appendRaw(line, first, formatNumber(static_cast<double>(v)));
      }
    } else {
      appendRaw(line, first, std::string(v));
    }
  }
  std::string path_;
  std::ofstream out_;
};

/// A parsed CSV file.
struct CsvTable {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> line_of_row;  ///< 1-based file line of each row

  /// Index of column `name`; throws std::invalid_argument naming the file if missing.
  int column(const std::string& name) const;
  /// Field (row, col) as a number; throws std::invalid_argument with file:line if not numeric.
  double number(std::size_t row, int col) const;
};

/// Reads `path` (quoted fields as CsvWriter writes them); throws std::invalid_argument if it
/// cannot be opened, is empty, ends inside a quoted field, or a row has a different field count
/// than the header (message names file:line).
CsvTable readCsv(const std::string& path);

}  // namespace utm::xai
