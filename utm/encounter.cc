#include "utm/encounter.h"

#include <algorithm>
#include <cmath>

namespace utm {

Encounter evaluateEncounter(const Vec3& r, const Vec3& v, double collision_radius, double cap,
                            double risk_range) {
  Encounter e;
  e.distance = r.norm();
  const double vv = v.squaredNorm();
  const double rv = r.dot(v);
  e.closing_speed = e.distance > 0.0 ? -rv / e.distance : 0.0;

  const double c = r.squaredNorm() - collision_radius * collision_radius;
  if (c <= 0.0) {
    e.ttc = 0.0;
  } else if (vv < 1e-18 || rv >= 0.0) {
    e.ttc = cap;
  } else {
    const double disc = rv * rv - vv * c;  // quarter discriminant of vv t^2 + 2 rv t + c
    e.ttc = disc < 0.0 ? cap : std::min(cap, (-rv - std::sqrt(disc)) / vv);
  }

  e.t_cpa = vv < 1e-18 ? 0.0 : std::clamp(-rv / vv, 0.0, cap);
  e.d_cpa = (r + e.t_cpa * v).norm();
  e.risk = std::max(0.0, 1.0 - e.d_cpa / risk_range) * (1.0 - e.t_cpa / cap);
  return e;
}

}  // namespace utm
