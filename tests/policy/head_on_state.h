// A head-on state of the template world (tests/utm/test_worlds.h, no Friend): the Hero on its
// cruise leg with the Adversary 2.4 m dead ahead, so flying on collides in this step.
#pragma once

#include "utm/step.h"

namespace utm::policy::testing {

inline SimState headOnState(const World& w) {
  SimState s = resetState(w, 1);
  s.pos[0] = Vec3(5, 5, 10.5);
  s.waypoint[0] = 1;
  s.heading[0] = Vec3(1, 1, 0).normalized();
  s.pos[1] = Vec3(6.7, 6.7, 10.5);
  return s;
}

}  // namespace utm::policy::testing
