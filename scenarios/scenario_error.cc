#include "scenarios/scenario_error.h"

#include <utility>

namespace utm::scenario {
namespace {

std::string formatMessage(const std::string& file, int line, int column,
                          const std::string& detail) {
  std::string out = file;
  if (line > 0) {
    out += ':' + std::to_string(line) + ':' + std::to_string(column);
  }
  out += ": error: ";
  out += detail;
  return out;
}

}  // namespace

ScenarioError::ScenarioError(std::string file, int line, int column, std::string field_path,
                             std::string detail)
    : std::runtime_error(formatMessage(file, line, column, detail)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      field_path_(std::move(field_path)),
      detail_(std::move(detail)) {}

}  // namespace utm::scenario
