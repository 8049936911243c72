#include "tools/viewer/swept_contacts.h"

#include <algorithm>
#include <set>
#include <utility>
#include <vector>

#include "utm/closest_approach.h"

namespace utm::viewer {

namespace {

// One drone's move between two consecutive frames.
struct Move {
  int drone = 0;
  Vec3 from = Vec3::Zero(), to = Vec3::Zero();
  double lo_x = 0.0, hi_x = 0.0;  // x extent of the segment [m]
};

}  // namespace

void addSweptContacts(Replay& r) {
  const double radius = r.zones.collision_radius_m;
  std::vector<Move> moves;
  for (std::size_t f = 1; f < r.frames.size(); ++f) {
    const ReplayFrame& prev = r.frames[f - 1];
    ReplayFrame& now = r.frames[f];
    moves.clear();
    for (std::size_t k = 0; k < now.drone.size(); ++k) {
      const auto it = std::lower_bound(prev.drone.begin(), prev.drone.end(), now.drone[k]);
      if (it == prev.drone.end() || *it != now.drone[k]) continue;
      const Vec3& a = prev.pos[static_cast<std::size_t>(it - prev.drone.begin())];
      const Vec3& b = now.pos[k];
      moves.push_back({now.drone[k], a, b, std::min(a.x(), b.x()), std::max(a.x(), b.x())});
    }
    std::sort(moves.begin(), moves.end(),
              [](const Move& p, const Move& q) { return p.lo_x < q.lo_x; });
    std::set<std::pair<int, int>> known;
    for (const ReplayContact& c : now.contacts) known.emplace(c.i, c.j);
    for (std::size_t i = 0; i < moves.size(); ++i) {
      const Move& p = moves[i];
      for (std::size_t j = i + 1; j < moves.size() && moves[j].lo_x < p.hi_x + radius; ++j) {
        const Move& q = moves[j];
        if (!(closestApproach(p.from, p.to, q.from, q.to).distance_m < radius)) continue;
        const std::pair<int, int> key(std::min(p.drone, q.drone), std::max(p.drone, q.drone));
        if (!known.insert(key).second) continue;
        now.contacts.push_back({key.first, key.second, 0.5 * (p.to + q.to)});
      }
    }
  }
}

}  // namespace utm::viewer
