#include "tools/kind_hint.h"

namespace utm::tools {

std::string_view commandsFor(scenario::FileKind kind) {
  switch (kind) {
    case scenario::FileKind::kThreeAgent:
      return "`utm run` or `utm serve`";
    case scenario::FileKind::kCorridor:
      return "`utm serve`, `utm cosim`, `utm sweep` (or `utm regress` on its folder)";
    case scenario::FileKind::kCosim:
      return "`utm cosim`";
  }
  return "`utm validate`";
}

std::string loadErrorMessage(const scenario::ScenarioError& e) {
  const auto* wrong = dynamic_cast<const scenario::FileKindError*>(&e);
  if (wrong == nullptr) return e.what();
  const scenario::FileKind kind = wrong->found().kind;
  return std::string(e.what()) + "; use " + std::string(commandsFor(kind)) + " for a " +
         std::string(scenario::fileKindName(kind));
}

}  // namespace utm::tools
