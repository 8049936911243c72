#include "utm/fcd_writer.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace utm {

const char* roleName(Role r) {
  switch (r) {
    case Role::kHero:
      return "hero";
    case Role::kFriend:
      return "friend";
    case Role::kAdversary:
      return "adversary";
  }
  return "unknown";
}

double sumoAngle(const Vec3& heading) {
  double deg = std::atan2(heading.x(), heading.y()) * 180.0 / std::numbers::pi;
  if (deg < 0.0) deg += 360.0;
  return deg >= 360.0 ? 0.0 : deg;
}

FcdWriter::FcdWriter(std::ostream& out) : out_(out) {
  out_ << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
          "<fcd-export xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
          "xsi:noNamespaceSchemaLocation=\"http://sumo.dlr.de/xsd/fcd_file.xsd\">\n";
}

FcdWriter::~FcdWriter() { close(); }

std::string xmlEscape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

int timeDecimals(double dt) {
  int k = 2;
  double scaled = dt * 100.0;
  while (k < 6 && std::abs(scaled - std::round(scaled)) > 1e-6 * std::max(1.0, scaled)) {
    ++k;
    scaled *= 10.0;
  }
  return k;
}

void FcdWriter::writeStep(const World& world, const SimState& state, double time,
                          std::string_view id_suffix,
                          const std::vector<std::string>* extra_attributes) {
  if (closed_) return;
  if (last_status_.size() != state.status.size()) {
    // First step: drones not yet departed (kScheduled) are not written.
    last_status_.assign(state.status.size(), AgentStatus::kFlying);
    for (std::size_t i = 0; i < state.status.size(); ++i) {
      if (state.status[i] == AgentStatus::kScheduled) last_status_[i] = AgentStatus::kScheduled;
    }
  }
  out_ << fmt::format("    <timestep time=\"{:.{}f}\">\n", time, timeDecimals(world.sim.dt));
  for (int i = 0; i < world.size(); ++i) {
    const bool was_flying = last_status_[i] == AgentStatus::kFlying;
    last_status_[i] = state.status[i];
    if (!state.flying(i) && !was_flying) continue;
    const Vec3& p = state.pos[i];
    out_ << fmt::format(
        "        <vehicle id=\"{}{}\" x=\"{:.3f}\" y=\"{:.3f}\" z=\"{:.3f}\" angle=\"{:.2f}\" "
        "type=\"{}\" speed=\"{:.3f}\" pos=\"{:.3f}\"",
        xmlEscape(world.agents[i].id), xmlEscape(id_suffix), p.x(), p.y(), p.z(),
        sumoAngle(state.heading[i]), roleName(world.agents[i].role), state.vel[i].norm(),
        state.flown[i]);
    if (extra_attributes != nullptr && i < static_cast<int>(extra_attributes->size())) {
      out_ << (*extra_attributes)[i];
    }
    out_ << "/>\n";
  }
  out_ << "    </timestep>\n";
}

void FcdWriter::close() {
  if (closed_) return;
  closed_ = true;
  out_ << "</fcd-export>\n";
  out_.flush();
}

}  // namespace utm
