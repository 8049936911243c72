#include "xai/trajectory.h"

#include <cmath>
#include <limits>
#include <map>

#include "xai/csv.h"

namespace utm::xai {

void writeTrajectoryCsv(const std::string& path, const std::vector<TrajectoryPoint>& points) {
  CsvWriter w(path, kTrajectoryHeader);
  for (const auto& p : points) w.row(p.episode, p.step, p.agent, p.x, p.y, p.z);
  w.close();
}

std::vector<TrajectoryPoint> readTrajectoryCsv(const std::string& path) {
  const CsvTable t = readCsv(path);
  const int ie = t.column("episode"), is = t.column("step"), ia = t.column("agent"),
            ix = t.column("x"), iy = t.column("y"), iz = t.column("z");
  std::vector<TrajectoryPoint> out;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    out.push_back({static_cast<int>(t.number(r, ie)), static_cast<int>(t.number(r, is)),
                   t.rows[r][ia], t.number(r, ix), t.number(r, iy), t.number(r, iz)});
  }
  return out;
}

double closestApproach(const std::vector<TrajectoryPoint>& points, int episode,
                       const std::string& a, const std::string& b) {
  std::map<int, const TrajectoryPoint*> pa, pb;
  for (const auto& p : points) {
    if (p.episode != episode) continue;
    if (p.agent == a) pa[p.step] = &p;
    if (p.agent == b) pb[p.step] = &p;
  }
  double best = std::numeric_limits<double>::infinity();
  for (const auto& [step, p] : pa) {
    const auto it = pb.find(step);
    if (it == pb.end()) continue;
    const double dx = p->x - it->second->x, dy = p->y - it->second->y, dz = p->z - it->second->z;
    best = std::min(best, std::sqrt(dx * dx + dy * dy + dz * dz));
  }
  return best;
}

}  // namespace utm::xai
