#include "xai/csv.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace utm::xai {

std::string formatNumber(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.10g", v);
  return buf;
}

CsvWriter::CsvWriter(const std::string& path, const std::string& header) : path_(path), out_(path) {
  if (!out_) throw std::runtime_error("cannot write " + path);
  out_ << header << '\n';
}

void CsvWriter::appendRaw(std::string& line, bool& first, const std::string& s) {
  if (!first) line += ',';
  first = false;
  if (s.find_first_of(",\"\n\r") == std::string::npos) {
    line += s;
    return;
  }
  line += '"';
  for (const char c : s) {
    if (c == '"') line += '"';
    line += c;
  }
  line += '"';
}

void CsvWriter::rowFields(const std::vector<std::string>& fields) {
  std::string line;
  bool first = true;
  for (const auto& f : fields) appendRaw(line, first, f);
  out_ << line << '\n';
}

void CsvWriter::close() {
  out_.close();
  if (out_.fail()) throw std::runtime_error("error writing " + path_);
}

namespace {

// Splits one record (RFC 4180: a quoted field may hold commas, doubled quotes and line breaks,
// so further lines are read from `in` while a quote is open; `lineno` counts them). A CR
// outside quotes is dropped. Returns false when the file ends inside a quoted field.
bool splitRecord(std::string line, std::istream& in, int& lineno, std::vector<std::string>& out) {
  out.clear();
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0;; ++i) {
    if (i == line.size()) {
      if (!quoted) break;
      if (!std::getline(in, line)) return false;
      ++lineno;
      cur += '\n';
      i = static_cast<std::size_t>(-1);
      continue;
    }
    const char c = line[i];
    if (quoted) {
      if (c != '"') {
        cur += c;
      } else if (i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else {
        quoted = false;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  out.push_back(cur);
  return true;
}

}  // namespace

int CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  throw std::invalid_argument(path + ": missing column '" + name + "'");
}

double CsvTable::number(std::size_t row, int col) const {
  const std::string& s = rows[row][col];
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    if (used != s.size()) throw std::invalid_argument(s);
    return v;
  } catch (const std::exception&) {
    throw std::invalid_argument(path + ":" + std::to_string(line_of_row[row]) + ": '" + s +
                                "' in column '" + header[col] + "' is not a number");
  }
}

CsvTable readCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot open " + path);
  CsvTable t;
  t.path = path;
  std::string line;
  int lineno = 0;
  std::vector<std::string> fields;
  while (std::getline(in, line)) {
    const int first_line = ++lineno;
    if (line.empty() || line == "\r") continue;
    if (!splitRecord(line, in, lineno, fields)) {
      throw std::invalid_argument(path + ":" + std::to_string(first_line) +
                                  ": quoted field not closed before the end of the file");
    }
    if (t.header.empty()) {
      t.header = std::move(fields);
      continue;
    }
    if (fields.size() != t.header.size()) {
      throw std::invalid_argument(path + ":" + std::to_string(first_line) + ": " +
                                  std::to_string(fields.size()) + " fields, header has " +
                                  std::to_string(t.header.size()));
    }
    t.rows.push_back(std::move(fields));
    t.line_of_row.push_back(first_line);
  }
  if (t.header.empty()) throw std::invalid_argument(path + ": empty file");
  return t;
}

}  // namespace utm::xai
