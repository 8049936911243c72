// BackendCosim: any TraCI backend in lockstep with a ground simulation, drones mirrored.
#include "tools/interop/cosim/backend_cosim.h"

#include <gtest/gtest.h>

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/tools/interop/traci/linear_backend.h"

namespace utm::cosim {
namespace {

/// Ground double that records the mirrored drones; its clock runs `skew` [s] off after step 3.
class MirrorGround final : public GroundSim {
 public:
  explicit MirrorGround(double dt, double skew = 0.0) : dt_(dt), skew_(skew) {}
  double Time() override { return steps_ * dt_ + (steps_ > 3 ? skew_ : 0.0); }
  double DeltaT() override { return dt_; }
  void Step() override { ++steps_; }
  std::optional<Vec3> VehiclePosition(const std::string&) override { return std::nullopt; }
  void ShowDrone(const std::string& id, const Vec3& p) override { shown[id] = p; }
  void HideDrone(const std::string& id) override {
    shown.erase(id);
    ++hidden;
  }
  std::map<std::string, Vec3> shown;
  int hidden = 0;

 private:
  double dt_, skew_;
  int steps_ = 0;
};

TEST(BackendCosim, MirrorsEveryVehicleAtItsPositionEveryStep) {
  traci::testing::LinearBackend backend(12, 0.1);
  MirrorGround ground(0.1);
  BackendCosim sim(backend, ground);
  sim.Start();
  for (int k = 0; k < 80; ++k) {
    sim.Step();
    const std::vector<std::string> ids = backend.VehicleIds();
    ASSERT_EQ(ground.shown.size(), ids.size()) << "step " << k;
    for (const std::string& id : ids) {
      ASSERT_EQ(ground.shown.at(id), backend.Vehicle(id)->position) << id;
    }
    EXPECT_EQ(sim.shown(), static_cast<int>(ids.size()));
  }
  EXPECT_GT(ground.hidden, 0);  // LinearBackend lets some drones arrive within 80 steps
  EXPECT_EQ(sim.peakShown(), 12);
  ASSERT_EQ(sim.lockstep().size(), 81u);
  EXPECT_NEAR(sim.lockstep().back().ground_time, 8.0, 1e-9);
}

TEST(BackendCosim, LostLockstepAndStepLengthMismatchAreErrors) {
  traci::testing::LinearBackend backend(2, 0.1);
  MirrorGround skewed(0.1, 0.05);
  BackendCosim sim(backend, skewed);
  sim.Start();
  for (int k = 0; k < 3; ++k) sim.Step();
  EXPECT_THROW(sim.Step(), std::runtime_error);
  MirrorGround other(0.2);
  BackendCosim mismatched(backend, other);
  EXPECT_THROW(mismatched.Start(), std::runtime_error);
}

}  // namespace
}  // namespace utm::cosim
