#include "training/gae.h"

#include <gtest/gtest.h>

#include <array>
#include <vector>

namespace utm::training {
namespace {

// The worked episode: T = 3 steps, gamma = 0.5, lambda = 0.5 (so gamma * lambda = 0.25; every
// number below is exact in float).
//   rewards r = {1, 2, 3}, values V(s_0..s_2) = {0.5, 1, 1.5}
constexpr std::array<float, 3> kRewards{1.0f, 2.0f, 3.0f};
constexpr std::array<float, 3> kValues{0.5f, 1.0f, 1.5f};

struct Gae {
  std::array<float, 3> adv{}, ret{};
};

Gae run(float bootstrap, double gamma, double lambda) {
  Gae g;
  computeGae(kRewards, kValues, bootstrap, gamma, lambda, g.adv, g.ret);
  return g;
}

void expectEq(const std::array<float, 3>& got, const std::array<float, 3>& want) {
  for (int t = 0; t < 3; ++t) EXPECT_FLOAT_EQ(got[t], want[t]) << "t = " << t;
}

// Terminated: V(s_3) = 0.
//   t=2: delta = 3 + 0.5*0   - 1.5 = 1.5    A = 1.5                  R = A + 1.5 = 3
//   t=1: delta = 2 + 0.5*1.5 - 1   = 1.75   A = 1.75 + 0.25*1.5  = 2.125    R = A + 1 = 3.125
//   t=0: delta = 1 + 0.5*1   - 0.5 = 1      A = 1 + 0.25*2.125 = 1.53125  R = A + 0.5 = 2.03125
TEST(GaeTest, TerminatedEpisodeUsesZeroSuccessorValue) {
  const Gae g = run(0.0f, 0.5, 0.5);
  expectEq(g.adv, {1.53125f, 2.125f, 1.5f});
  expectEq(g.ret, {2.03125f, 3.125f, 3.0f});
}

// Truncated: bootstrap from V(s_3) = 2.
//   t=2: delta = 3 + 0.5*2   - 1.5 = 2.5    A = 2.5                  R = A + 1.5 = 4
//   t=1: delta = 1.75 (as above)            A = 1.75 + 0.25*2.5  = 2.375    R = A + 1 = 3.375
//   t=0: delta = 1                          A = 1 + 0.25*2.375 = 1.59375  R = A + 0.5 = 2.09375
TEST(GaeTest, TruncatedEpisodeBootstrapsFromTheFinalValue) {
  const Gae g = run(2.0f, 0.5, 0.5);
  expectEq(g.adv, {1.59375f, 2.375f, 2.5f});
  expectEq(g.ret, {2.09375f, 3.375f, 4.0f});
}

// lambda = 0: A_t is the one-step TD error delta_t = r_t + gamma V(s_{t+1}) - V(s_t), and R_t
// the one-step target r_t + gamma V(s_{t+1}). With V(s_3) = 2:
//   delta = {1 + 0.5*1 - 0.5, 2 + 0.5*1.5 - 1, 3 + 0.5*2 - 1.5} = {1, 1.75, 2.5}
//   R     = {1 + 0.5*1, 2 + 0.5*1.5, 3 + 0.5*2}                 = {1.5, 2.75, 4}
TEST(GaeTest, LambdaZeroIsOneStepTd) {
  const Gae g = run(2.0f, 0.5, 0.0);
  expectEq(g.adv, {1.0f, 1.75f, 2.5f});
  expectEq(g.ret, {1.5f, 2.75f, 4.0f});
}

// lambda = 1: R_t is the discounted Monte-Carlo return G_t = r_t + gamma G_{t+1}, G_3 = V(s_3),
// and A_t = G_t - V(s_t).
//   truncated, G_3 = 2:  G_2 = 3 + 0.5*2 = 4,  G_1 = 2 + 0.5*4 = 4,    G_0 = 1 + 0.5*4 = 3
//                        A = {3 - 0.5, 4 - 1, 4 - 1.5} = {2.5, 3, 2.5}
//   terminated, G_3 = 0: G_2 = 3,              G_1 = 2 + 0.5*3 = 3.5,  G_0 = 1 + 0.5*3.5 = 2.75
//                        A = {2.75 - 0.5, 3.5 - 1, 3 - 1.5} = {2.25, 2.5, 1.5}
TEST(GaeTest, LambdaOneIsMonteCarloReturnMinusValue) {
  const Gae truncated = run(2.0f, 0.5, 1.0);
  expectEq(truncated.ret, {3.0f, 4.0f, 4.0f});
  expectEq(truncated.adv, {2.5f, 3.0f, 2.5f});
  const Gae terminated = run(0.0f, 0.5, 1.0);
  expectEq(terminated.ret, {2.75f, 3.5f, 3.0f});
  expectEq(terminated.adv, {2.25f, 2.5f, 1.5f});
}

// gamma = 0: only the immediate reward counts, whatever lambda and the bootstrap value.
TEST(GaeTest, GammaZeroIsImmediateRewardMinusValue) {
  const Gae g = run(100.0f, 0.0, 0.95);
  expectEq(g.adv, {0.5f, 1.0f, 1.5f});
  expectEq(g.ret, {1.0f, 2.0f, 3.0f});
}

TEST(GaeTest, EmptyEpisodeWritesNothing) {
  std::vector<float> none;
  computeGae(none, none, 1.0f, 0.99, 0.95, none, none);  // must not touch any memory
  SUCCEED();
}

}  // namespace
}  // namespace utm::training
